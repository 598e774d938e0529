#include <backsub/control.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <variant>

#include <backsub/detail/energy_balance.h>
#include <backsub/diagnostics.h>
#include <backsub/dynamics.h>
#include <backsub/errors.h>
#include <backsub/linearize.h>
#include <unsupported/Eigen/AutoDiff>
#include <backsub/mrp.h>
#include <backsub/number_format.h>
#include <backsub/paths.h>

namespace backsub {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& why) {
  throw InputError("control." + field + ": " + why);
}

std::string list(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return "[" + s + "]";
}

// Indices of `names` among `known`; an unknown one is refused, listing the known names.
std::vector<Eigen::Index> indicesOf(const std::vector<std::string>& names,
                                    const std::vector<std::string>& known, const std::string& field,
                                    const char* what) {
  std::vector<Eigen::Index> out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto it = std::find(known.begin(), known.end(), names[i]);
    if (it == known.end()) {
      fail(elementPath(field, i),
           "unknown " + std::string(what) + " \"" + names[i] + "\" (the model's " + what + "s: " + list(known) + ")");
    }
    const auto index = static_cast<Eigen::Index>(it - known.begin());
    if (std::find(out.begin(), out.end(), index) != out.end()) {
      fail(elementPath(field, i), "\"" + names[i] + "\" is named twice");
    }
    out.push_back(index);
  }
  return out;
}

// The system's inertia about B at state x, B components.
Eigen::Matrix3d inertiaAboutB(const Model& model, const Eigen::VectorXd& x) {
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  forEachBodyState(model, x, [&](const auto& s, std::size_t i, const auto& q, const auto& qDot) {
    using Type = typename std::decay_t<decltype(s)>::Type;
    gen::MassProperties<double> props;
    Type::massProperties(s.params[i], q, qDot, &props);
    I += props.I_B;
  });
  return I;
}

}  // namespace

const char* controlTypeName(ControlSettings::Kind kind) {
  switch (kind) {
    case ControlSettings::Kind::kLinearStateFeedback: return "linear_state_feedback";
    case ControlSettings::Kind::kMrpPd: return "mrp_pd";
    case ControlSettings::Kind::kNone: break;
  }
  return "none";
}

bool parseControlTypeName(std::string_view name, ControlSettings::Kind* kind) {
  for (const auto k : {ControlSettings::Kind::kLinearStateFeedback, ControlSettings::Kind::kMrpPd}) {
    if (name == controlTypeName(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

// ---- linear state feedback

LinearStateFeedback::LinearStateFeedback(const Model& model, std::vector<Eigen::Index> states,
                                         std::vector<Eigen::Index> inputs, Eigen::MatrixXd K,
                                         Eigen::VectorXd x_ref, Eigen::VectorXd u_ref)
    : states_(std::move(states)), inputs_(std::move(inputs)), K_(std::move(K)),
      xRef_(std::move(x_ref)), uRef_(std::move(u_ref)) {
  const auto n = static_cast<Eigen::Index>(states_.size());
  const auto m = static_cast<Eigen::Index>(inputs_.size());
  if (K_.rows() != m || K_.cols() != n) {
    fail("K", "is " + std::to_string(K_.rows()) + "x" + std::to_string(K_.cols()) + ", expected " +
                  std::to_string(m) + "x" + std::to_string(n) + " (one row per input, one column per state)");
  }
  if (xRef_.size() == 0) xRef_ = Eigen::VectorXd::Zero(n);
  if (uRef_.size() == 0) {
    uRef_.resize(m);
    for (Eigen::Index j = 0; j < m; ++j) uRef_(j) = model.inputDefaults()(inputs_[static_cast<std::size_t>(j)]);
  }
  if (xRef_.size() != n) fail("x_ref", "has " + std::to_string(xRef_.size()) + " entries, expected " + std::to_string(n) + " (one per state)");
  if (uRef_.size() != m) fail("u_ref", "has " + std::to_string(uRef_.size()) + " entries, expected " + std::to_string(m) + " (one per input)");
  int attitude = 0;
  for (std::size_t c = 0; c < states_.size(); ++c) {
    const Eigen::Index k = states_[c] - StateLayout::kAttitude;
    if (k >= 0 && k < 3) {
      attitude_[static_cast<std::size_t>(k)] = static_cast<Eigen::Index>(c);
      ++attitude;
    }
  }
  if (attitude != 0 && attitude != 3) {
    fail("states", "names " + std::to_string(attitude) +
                       " of sigma_BN_0..2: the attitude error is an MRP set, name all three or none");
  }
  dx_.resize(n);
}

void LinearStateFeedback::stateError(const Eigen::VectorXd& x, Eigen::VectorXd* dx) const {
  for (std::size_t c = 0; c < states_.size(); ++c) {
    const auto i = static_cast<Eigen::Index>(c);
    (*dx)(i) = x(states_[c]) - xRef_(i);
  }
  if (attitude_[0] >= 0) {
    const Eigen::Vector3d sigma_RN(xRef_(attitude_[0]), xRef_(attitude_[1]), xRef_(attitude_[2]));
    const Eigen::Vector3d sigma_BR = mrpDifference<double>(x.segment<3>(StateLayout::kAttitude), sigma_RN);
    for (int k = 0; k < 3; ++k) (*dx)(attitude_[static_cast<std::size_t>(k)]) = sigma_BR(k);
  }
}

void LinearStateFeedback::sample(double, const Eigen::VectorXd& x, Eigen::VectorXd* u) {
  stateError(x, &dx_);
  // Each row's sum left to right from 0, so that another implementation of the same law (a
  // Python callback summing in a loop) reproduces it bit for bit; no blocked product.
  for (Eigen::Index i = 0; i < K_.rows(); ++i) {
    double sum = 0;
    for (Eigen::Index j = 0; j < K_.cols(); ++j) sum += K_(i, j) * dx_(j);
    (*u)(inputs_[static_cast<std::size_t>(i)]) = uRef_(i) - sum;
  }
}

Eigen::MatrixXd closedLoopMatrix(const LinearModel& lin, const LinearStateFeedback& c) {
  const Eigen::Index n = lin.A.rows();
  const auto named = static_cast<Eigen::Index>(c.states().size());
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(named, n);  // d(x - x_ref)/dx
  for (Eigen::Index k = 0; k < named; ++k) D(k, c.states()[static_cast<std::size_t>(k)]) = 1;
  const auto& att = c.attitudePositions();
  if (att[0] >= 0) {
    using AD = Eigen::AutoDiffScalar<Eigen::Vector3d>;
    Eigen::Matrix<AD, 3, 1> b, r;
    for (int i = 0; i < 3; ++i) {
      b(i) = AD(lin.x(StateLayout::kAttitude + i), Eigen::Vector3d::Unit(i));
      r(i) = AD(c.stateReference()(att[static_cast<std::size_t>(i)]), Eigen::Vector3d::Zero());
    }
    const Eigen::Matrix<AD, 3, 1> d = mrpDifference<AD>(b, r);
    for (int i = 0; i < 3; ++i) {
      D.row(att[static_cast<std::size_t>(i)]).setZero();
      D.block<1, 3>(att[static_cast<std::size_t>(i)], StateLayout::kAttitude) = d(i).derivatives().transpose();
    }
  }
  Eigen::MatrixXd Bu(n, static_cast<Eigen::Index>(c.inputs().size()));
  for (std::size_t j = 0; j < c.inputs().size(); ++j) Bu.col(static_cast<Eigen::Index>(j)) = lin.B.col(c.inputs()[j]);
  return lin.A - Bu * c.gain() * D;
}

// ---- MRP PD

MrpPd::MrpPd(const Model& model, double gainK, double gainP, const Eigen::Vector3d& sigma_RN,
             const Eigen::Vector3d& omega_RN_N, std::vector<Eigen::Index> inputs)
    : K_(gainK), P_(gainP), sigma_RN_(sigma_RN), omega_RN_N_(omega_RN_N), inputs_(std::move(inputs)) {
  const std::vector<std::string> names = model.inputs().names();
  const bool torque = inputs_.size() == 3 && inputs_[0] == InputLayout::kTorque &&
                      inputs_[1] == InputLayout::kTorque + 1 && inputs_[2] == InputLayout::kTorque + 2;
  if (!torque) {
    // Reaction wheels: every input a spinning body's motor torque; G's columns their spin axes.
    const auto& wheels = model.effectors<gen::SpinningBody>();
    const int block = detail::blockOf<gen::SpinningBody>();
    Eigen::MatrixXd G(3, static_cast<Eigen::Index>(inputs_.size()));
    for (std::size_t j = 0; j < inputs_.size(); ++j) {
      bool found = false;
      for (std::size_t w = 0; w < wheels.size(); ++w) {
        if (model.inputs().perEffector(block) == 1 && model.inputs().offset(block, w) == inputs_[j]) {
          G.col(static_cast<Eigen::Index>(j)) = wheels[w].dcm_MB.row(2).transpose();
          found = true;
        }
      }
      if (!found) {
        fail("inputs", "mrp_pd commands torque_B[0..2] (all three, in order) or spinning_bodies[i].motor_torque "
                       "inputs (reaction wheels), not \"" + names[static_cast<std::size_t>(inputs_[j])] + "\"");
      }
    }
    const Eigen::Matrix3d GGt = G * G.transpose();
    if (Eigen::FullPivLU<Eigen::Matrix3d>(GGt).rank() < 3) {
      fail("inputs", "the wheels' spin axes do not span three dimensions: they cannot produce every torque");
    }
    split_ = -G.transpose() * GGt.inverse();  // -G u = L with the least |u|
    wheels_ = true;
  }
  inertia_ = inertiaAboutB(model, Eigen::VectorXd::Zero(model.layout().size()));
}

Eigen::Vector3d turningReference(const Eigen::Vector3d& sigma_RN, const Eigen::Vector3d& omega_RN_N, double t) {
  // An exact rotation by angle |w| t about w, composed onto sigma_RN(0).
  Eigen::Matrix3d dcm_RN = dcmFromMrp(sigma_RN);
  const double rate = omega_RN_N.norm();
  if (rate > 0) {
    const Eigen::Vector3d axis = omega_RN_N / rate;
    // R turns about axis (N components): dcm_RN(t) = dcm_RN(0) * rot(axis, angle)^T.
    const Eigen::Matrix3d turned = Eigen::AngleAxisd(rate * t, axis).toRotationMatrix();
    dcm_RN = dcm_RN * turned.transpose();
  }
  const Eigen::Quaterniond q(dcm_RN.transpose());  // the rotation taking N to R's axes
  // MRPs of dcm_RN: sigma = e tan(phi/4), from the quaternion of R relative to N.
  Eigen::Vector3d sigmaR(q.x(), q.y(), q.z());
  sigmaR /= (1 + q.w());
  if (sigmaR.squaredNorm() > 1) sigmaR = mrpShadow(sigmaR);
  return sigmaR;
}

Eigen::Vector3d referenceAttitude(const ControlSettings& c, double t) {
  switch (c.type) {
    case ControlSettings::Kind::kMrpPd: return turningReference(c.sigma_RN, c.omega_RN_N, t);
    case ControlSettings::Kind::kLinearStateFeedback: {
      static const std::vector<std::string> hubNames = StateLayout().stateNames();
      Eigen::Vector3d sigma = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < c.states.size() && static_cast<Eigen::Index>(k) < c.x_ref.size(); ++k) {
        for (int j = 0; j < 3; ++j) {
          if (c.states[k] == hubNames[static_cast<std::size_t>(StateLayout::kAttitude + j)]) {
            sigma(j) = c.x_ref(static_cast<Eigen::Index>(k));
          }
        }
      }
      return sigma;
    }
    case ControlSettings::Kind::kNone: break;
  }
  return Eigen::Vector3d::Zero();
}

double pointingErrorDeg(const Eigen::Vector3d& sigma_BN, const Eigen::Vector3d& sigma_RN) {
  return pointingErrorDegFromSquared(mrpDifference<double>(sigma_BN, sigma_RN).squaredNorm());
}

double pointingErrorDegFromSquared(double squaredNorm_BR) {
  return 4 * std::atan(std::sqrt(squaredNorm_BR)) * 180 / M_PI;
}

Eigen::Vector3d MrpPd::torque(double t, const Eigen::VectorXd& x) const {
  const Eigen::Vector3d sigmaR = turningReference(sigma_RN_, omega_RN_N_, t);
  const Eigen::Vector3d sigma_BN = x.segment<3>(StateLayout::kAttitude);
  const Eigen::Vector3d omega_BN_B = x.segment<3>(StateLayout::kRate);
  const Eigen::Matrix3d dcm_BN = dcmFromMrp(sigma_BN);
  const Eigen::Vector3d sigma_BR = mrpDifference<double>(sigma_BN, sigmaR);
  const Eigen::Vector3d omega_RN_B = dcm_BN * omega_RN_N_;
  const Eigen::Vector3d omega_BR_B = omega_BN_B - omega_RN_B;
  // L = -K s - P dw + I (dw_RN/dt - w x w_RN) + w x H, with dw_RN/dt = 0 (constant in N).
  return -K_ * sigma_BR - P_ * omega_BR_B - inertia_ * omega_BN_B.cross(omega_RN_B) +
         omega_BN_B.cross(inertia_ * omega_BN_B);
}

void MrpPd::sample(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) {
  const Eigen::Vector3d L = torque(t, x);
  if (!wheels_) {
    u->segment<3>(InputLayout::kTorque) = L;
    return;
  }
  const Eigen::VectorXd w = split_ * L;
  for (std::size_t j = 0; j < inputs_.size(); ++j) (*u)(inputs_[j]) = w(static_cast<Eigen::Index>(j));
}

// ---- the zero-order hold's sample

Eigen::Index sampleControl(const ControlLoop& loop, double t, double hold, const Eigen::VectorXd& x,
                           Eigen::VectorXd* u, double* saturatedTime) {
  loop.controller->sample(t, x, u);
  for (Eigen::Index i = 0; i < u->size(); ++i) {
    if (!std::isfinite((*u)(i))) return i;
  }
  if (loop.lower.size() != 0) {
    for (Eigen::Index i = 0; i < u->size(); ++i) {
      const double clipped = std::clamp((*u)(i), loop.lower(i), loop.upper(i));
      if (clipped != (*u)(i) && saturatedTime) saturatedTime[i] += hold;
      (*u)(i) = clipped;
    }
  }
  return -1;
}

// ---- from a scenario

ScenarioControl makeControl(const ControlSettings& c, const Model& model) {
  ScenarioControl out;
  if (c.type == ControlSettings::Kind::kNone) return out;
  const std::vector<std::string> inputNames = model.inputs().names();
  const std::vector<Eigen::Index> inputs = indicesOf(c.inputs, inputNames, "inputs", "input");
  const auto m = static_cast<Eigen::Index>(inputs.size());
  if (m == 0) fail("inputs", "names no input");
  if (c.type == ControlSettings::Kind::kLinearStateFeedback) {
    if (c.states.empty()) fail("states", "missing (linear_state_feedback needs the states K multiplies)");
    const std::vector<std::string> stateNames = model.layout().stateNames();
    const std::vector<Eigen::Index> states = indicesOf(c.states, stateNames, "states", "state");
    const auto n = static_cast<Eigen::Index>(states.size());
    if (c.K.size() == 0) fail("K", "missing (give K inline or K_file)");
    if (c.K.rows() != m || c.K.cols() != n) {
      fail(c.K_source.empty() ? "K" : "K_file",
           "K is " + std::to_string(c.K.rows()) + "x" + std::to_string(c.K.cols()) + ", expected " +
               std::to_string(m) + "x" + std::to_string(n) + ": rows " + list(c.inputs) +
               " (control.inputs), columns " + list(c.states) + " (control.states)" +
               (c.K_source.empty() ? "" : " (K read from '" + c.K_source + "')"));
    }
    out.controller = std::make_unique<LinearStateFeedback>(model, states, inputs, c.K, c.x_ref, c.u_ref);
  } else {
    if (!c.states.empty() || c.K.size() != 0 || !c.K_file.empty() || c.x_ref.size() != 0 || c.u_ref.size() != 0) {
      fail(!c.states.empty() ? "states" : c.K.size() != 0 ? "K" : !c.K_file.empty() ? "K_file"
                                         : c.x_ref.size() != 0 ? "x_ref" : "u_ref",
           "is a linear_state_feedback field, not one of mrp_pd");
    }
    out.controller = std::make_unique<MrpPd>(model, c.gain_K, c.gain_P, c.sigma_RN, c.omega_RN_N, inputs);
  }
  out.loop.controller = out.controller.get();
  out.loop.period = c.period;
  out.loop.names = inputNames;
  if (c.limits.size() != 0) {
    if (c.limits.size() != m) {
      fail("limits", "has " + std::to_string(c.limits.size()) + " entries, expected " + std::to_string(m) +
                         " (one per input: " + list(c.inputs) + ")");
    }
    const double inf = std::numeric_limits<double>::infinity();
    out.loop.lower = Eigen::VectorXd::Constant(model.inputs().size(), -inf);
    out.loop.upper = Eigen::VectorXd::Constant(model.inputs().size(), inf);
    for (Eigen::Index j = 0; j < m; ++j) {
      out.loop.lower(inputs[static_cast<std::size_t>(j)]) = -c.limits(j);
      out.loop.upper(inputs[static_cast<std::size_t>(j)]) = c.limits(j);
    }
  }
  return out;
}

}  // namespace backsub

// ---- gain files: .npz (numpy.savez, stored) and MATLAB v5 .mat (uncompressed)

namespace backsub {
namespace {

struct Reader {
  const std::string& bytes;
  const std::string& what;  // "control.K_file: 'path'"
  std::size_t at = 0;
  template <typename T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  std::string take(std::size_t n) {
    need(n);
    std::string s = bytes.substr(at, n);
    at += n;
    return s;
  }
  void need(std::size_t n) const {
    if (n > bytes.size() - std::min(at, bytes.size())) throw InputError(what + ": truncated file");
  }
};

using Variables = std::vector<std::pair<std::string, std::variant<Eigen::MatrixXd, std::vector<std::string>>>>;

// One .npy array: '<f8' (1-D or 2-D, either order) or '<U<n>' (1-D).
std::variant<Eigen::MatrixXd, std::vector<std::string>> parseNpy(const std::string& data, const std::string& what) {
  Reader r{data, what};
  if (r.take(6) != "\x93NUMPY") throw InputError(what + ": not a .npy array inside the archive");
  const auto major = r.get<std::uint8_t>();
  r.get<std::uint8_t>();
  const std::size_t headerLength = major == 1 ? r.get<std::uint16_t>() : r.get<std::uint32_t>();
  const std::string header = r.take(headerLength);
  const auto field = [&](const std::string& key) {
    const std::size_t k = header.find("'" + key + "'");
    if (k == std::string::npos) throw InputError(what + ": .npy header without '" + key + "'");
    std::size_t v = header.find(':', k) + 1;
    while (v < header.size() && header[v] == ' ') ++v;
    return header.substr(v);
  };
  std::string descr = field("descr");
  descr = descr.substr(1, descr.find('\'', 1) - 1);
  const bool fortran = field("fortran_order").rfind("True", 0) == 0;
  std::string shapeText = field("shape");
  shapeText = shapeText.substr(1, shapeText.find(')') - 1);
  std::vector<long> shape;
  for (std::size_t p = 0; p < shapeText.size();) {
    const std::size_t comma = shapeText.find(',', p);
    const std::string item = shapeText.substr(p, comma == std::string::npos ? std::string::npos : comma - p);
    if (item.find_first_not_of(' ') != std::string::npos) shape.push_back(std::stol(item));
    if (comma == std::string::npos) break;
    p = comma + 1;
  }
  if (descr == "<f8") {
    if (shape.empty() || shape.size() > 2) throw InputError(what + ": K must be a 1-D or 2-D array");
    const long rows = shape[0], cols = shape.size() == 2 ? shape[1] : 1;
    Eigen::MatrixXd m(rows, cols);
    for (long i = 0; i < rows * cols; ++i) {
      const double v = r.get<double>();
      const long row = fortran ? i % rows : i / cols, col = fortran ? i / rows : i % cols;
      m(row, col) = v;
    }
    return m;
  }
  if (descr.rfind("<U", 0) == 0 && shape.size() == 1) {
    const long width = std::stol(descr.substr(2));
    std::vector<std::string> names;
    for (long i = 0; i < shape[0]; ++i) {
      std::string s;
      for (long k = 0; k < width; ++k) {
        const auto c = r.get<std::uint32_t>();
        if (c != 0) s.push_back(static_cast<char>(c));
      }
      names.push_back(s);
    }
    return names;
  }
  throw InputError(what + ": array of type " + descr + " (expected float64 or a string list)");
}

Variables readNpz(const std::string& bytes, const std::string& what) {
  Variables out;
  Reader r{bytes, what};
  while (r.at + 4 <= bytes.size()) {
    if (r.get<std::uint32_t>() != 0x04034b50) break;  // the central directory follows the entries
    r.get<std::uint16_t>();
    const auto flags = r.get<std::uint16_t>();
    const auto method = r.get<std::uint16_t>();
    r.get<std::uint32_t>();
    r.get<std::uint32_t>();
    const auto size = r.get<std::uint32_t>();
    r.get<std::uint32_t>();
    const auto nameLength = r.get<std::uint16_t>();
    const auto extraLength = r.get<std::uint16_t>();
    std::string name = r.take(nameLength);
    r.take(extraLength);
    if (method != 0) throw InputError(what + ": a compressed archive (numpy.savez_compressed); write it with numpy.savez");
    if ((flags & 8) != 0 && size == 0) throw InputError(what + ": a streamed zip archive; write it with numpy.savez");
    const std::string data = r.take(size);
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0) name.resize(name.size() - 4);
    out.emplace_back(name, parseNpy(data, what));
  }
  return out;
}

Variables readMat(const std::string& bytes, const std::string& what) {
  enum : std::uint32_t { kMiInt8 = 1, kMiUint8 = 2, kMiUint16 = 4, kMiInt32 = 5, kMiUint32 = 6, kMiDouble = 9,
                         kMiMatrix = 14, kMiCompressed = 15, kMiUtf8 = 16 };
  Variables out;
  Reader r{bytes, what};
  r.take(128);
  // A data element: its type and bytes (the small format packs both in one word).
  const auto element = [&](Reader& in, std::uint32_t* type) {
    const auto word = in.get<std::uint32_t>();
    if ((word >> 16) != 0) {
      *type = word & 0xFFFF;
      std::string d = in.take(4);
      d.resize(word >> 16);
      return d;
    }
    *type = word;
    const auto size = in.get<std::uint32_t>();
    std::string d = in.take(size);
    in.take((8 - size % 8) % 8);
    return d;
  };
  while (r.at + 8 <= bytes.size()) {
    std::uint32_t type = 0;
    const std::string matrix = element(r, &type);
    if (type == kMiCompressed) throw InputError(what + ": a compressed MAT-file (MATLAB's default -v7); save it with -v6");
    if (type != kMiMatrix) continue;
    Reader m{matrix, what};
    std::uint32_t t = 0;
    const std::string flags = element(m, &t);
    const std::uint32_t cls = static_cast<std::uint8_t>(flags[0]);
    const std::string dims = element(m, &t);
    std::int32_t rows = 0, cols = 0;
    std::memcpy(&rows, dims.data(), 4);
    std::memcpy(&cols, dims.data() + 4, 4);
    const std::string name = element(m, &t);
    const std::string real = element(m, &t);
    if (cls == 6) {  // double
      if (t != kMiDouble) throw InputError(what + ": variable " + name + " is not stored as double");
      Eigen::MatrixXd v(rows, cols);
      std::memcpy(v.data(), real.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
      out.emplace_back(name, v);
    } else if (cls == 4) {  // char, column-major, one name per row
      const std::size_t unit = t == kMiUint16 ? 2 : (t == kMiUtf8 || t == kMiUint8 || t == kMiInt8) ? 1 : 0;
      if (unit == 0) throw InputError(what + ": variable " + name + " has an unsupported character type");
      std::vector<std::string> names(static_cast<std::size_t>(rows));
      for (std::int32_t c = 0; c < cols; ++c) {
        for (std::int32_t row = 0; row < rows; ++row) {
          const std::size_t k = (static_cast<std::size_t>(c) * static_cast<std::size_t>(rows) + static_cast<std::size_t>(row)) * unit;
          names[static_cast<std::size_t>(row)].push_back(real[k]);
        }
      }
      for (std::string& s : names) s.erase(s.find_last_not_of(' ') + 1);
      out.emplace_back(name, names);
    }
  }
  return out;
}

}  // namespace

GainFile readGainFile(const std::string& path, const std::string& field) {
  const std::string what = field + ": '" + path + "'";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(what + ": cannot open: " + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();
  const auto ends = [&](const char* ext) {
    const std::size_t n = std::strlen(ext);
    return path.size() >= n && path.compare(path.size() - n, n, ext) == 0;
  };
  Variables vars;
  if (ends(".npz")) {
    vars = readNpz(bytes, what);
  } else if (ends(".mat")) {
    vars = readMat(bytes, what);
  } else {
    throw InputError(what + ": must be a .npz or .mat file");
  }
  GainFile out;
  bool haveK = false;
  for (auto& [name, value] : vars) {
    if (name == "K") {
      if (!std::holds_alternative<Eigen::MatrixXd>(value)) throw InputError(what + ": K is not a matrix");
      out.K = std::get<Eigen::MatrixXd>(value);
      haveK = true;
    } else if ((name == "state_names" || name == "input_names") &&
               std::holds_alternative<std::vector<std::string>>(value)) {
      (name == "state_names" ? out.states : out.inputs) = std::get<std::vector<std::string>>(value);
    }
  }
  if (!haveK) throw InputError(what + ": has no variable K");
  if (!out.K.allFinite()) throw InputError(what + ": K has a non-finite entry");
  return out;
}

}  // namespace backsub

// ---- work of the inputs and dampers

namespace backsub {

struct InputWork::Impl {
  const Model& model;
  detail::InputParams<double> inputs;  // the parameters with u's actuator entries, as the derivative path reads them
  explicit Impl(const Model& m) : model(m), inputs(m) {}
};

InputWork::InputWork(const Model& model) : impl_(std::make_unique<Impl>(model)) {}
InputWork::~InputWork() = default;

void InputWork::powers(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double* input, double* damper) {
  Impl& m = *impl_;
  checkStateSize(m.model, x.size());
  detail::checkInputSize(m.model, u.size());
  detail::applyInputs(m.model, m.inputs, u);
  detail::loadPowers(m.model, m.inputs, x, u, input, damper);
}

}  // namespace backsub
