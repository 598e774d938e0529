#include <backsub/poses.h>

#include <type_traits>

#include <backsub/dynamics.h>
#include <backsub/mrp.h>
#include <backsub/paths.h>

namespace backsub {
namespace {

template <class M>
double entry(const M& m, int j) {
  return m(0, j);
}

Mat3 rowMajor(const Eigen::Matrix<double, 9, 1>& v) {
  Mat3 m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = v(3 * i + j);
  }
  return m;
}

}  // namespace

std::size_t numBodies(const Model& model) {
  std::size_t n = 0;
  model.forEachStore([&](const auto& s) {
    using Type = typename std::decay_t<decltype(s)>::Type;
    n += s.params.size() * static_cast<std::size_t>(Type::kNumBodies);
  });
  return n;
}

std::vector<BodyPose> bodyPoses(const Model& model, const Eigen::VectorXd& x) {
  checkStateSize(model, x.size());
  const Vec3 r_BN_N = x.segment<3>(StateLayout::kPosition);
  const Mat3 dcm_BN = dcmFromMrp(x.segment<3>(StateLayout::kAttitude));
  std::vector<BodyPose> out;
  out.reserve(numBodies(model));
  forEachBodyState(model, x, [&](const auto& s, std::size_t i, const auto& q, const auto&) {
    using Type = typename std::decay_t<decltype(s)>::Type;
    typename Type::BodyPoses poses;
    Type::bodyPoses(s.params[i], q, &poses);
    const bool hub = std::decay_t<decltype(s)>::kBlock == 0;
    const std::string effector =
        hub ? std::string(kHubSection) : elementPath(Type::kListName, i);
    for (int j = 0; j < Type::kNumBodies; ++j) {
      BodyPose b;
      b.effector = effector;
      b.body = Type::kBodyNames[static_cast<std::size_t>(j)];
      b.mass = entry(poses.mass, j);
      b.I_F = rowMajor(poses.I_F.col(j));
      b.pointMass = b.I_F.isZero(0);
      b.r_B = poses.r_B.col(j);
      b.dcm_FB = rowMajor(poses.dcm_FB.col(j));
      b.axis_B = poses.axis_B.col(j);
      b.axisPoint_B = poses.axisPoint_B.col(j);
      b.r_cN_N = r_BN_N + dcm_BN.transpose() * b.r_B;
      b.dcm_FN = b.dcm_FB * dcm_BN;
      out.push_back(std::move(b));
    }
  });
  return out;
}

}  // namespace backsub
