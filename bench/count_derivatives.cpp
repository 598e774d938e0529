// Evaluates derivatives of the benchmark's spacecraft (bench_spacecraft.h) a given number of
// times, for counting instructions per evaluation with valgrind (bench/count_instructions.sh):
//   count_derivatives METHOD NS NP CALLS
// METHOD: scalar, sse2, avx2 (back-substitution on that SIMD path), householder_qr, ldlt, or
// mj_forward (MuJoCo 2.2.2 on the MJCF translation). The counted function is count_calls.
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include <backsub/backsub.h>

#include "bench_spacecraft.h"
#include "mjcf.h"

namespace {

// Out of line and not inlined: callgrind's --toggle-collect counts only inside it.
template <class F>
__attribute__((noinline)) double count_calls(long calls, F&& evaluate) {
  double sum = 0;
  for (long i = 0; i < calls; ++i) sum += evaluate();
  return sum;
}

int usage() {
  std::fprintf(stderr, "usage: count_derivatives scalar|sse2|avx2|householder_qr|ldlt|mj_forward NS NP CALLS\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) return usage();
  const std::string method = argv[1];
  std::mt19937_64 rng(backsub::bench::kSeed);
  const backsub::Model sc = backsub::bench::makeSpacecraft(std::atoi(argv[2]), std::atoi(argv[3]), rng);
  const Eigen::VectorXd x = backsub::bench::makeState(sc, rng);
  const long calls = std::atol(argv[4]);
  Eigen::VectorXd xDot(x.size());
  double sum = 0;
  if (method == "mj_forward") {
    backsub::mujoco_peer::MuJoCoSystem mujoco(sc);
    mujoco.setState(x);
    sum = count_calls(calls, [&] {
      mj_forward(mujoco.mjModelPtr(), mujoco.mjDataPtr());
      return mujoco.mjDataPtr()->qacc[0];
    });
  } else {
    backsub::SimdTarget target = backsub::SimdTarget::kScalar;
    backsub::Method m = backsub::Method::kBackSubstitution;
    if (method == "householder_qr") {
      m = backsub::Method::kHouseholderQR;
    } else if (method == "ldlt") {
      m = backsub::Method::kLDLT;
    } else if (!backsub::parseSimdTargetName(method, &target)) {
      return usage();
    }
    backsub::Evaluator evaluator(sc, m, target);
    evaluator.derivatives(x, &xDot);  // sizes the dense methods' temporaries
    sum = count_calls(calls, [&] {
      evaluator.derivatives(x, &xDot);
      return xDot(xDot.size() - 1);
    });
  }
  std::printf("%s %s %s %ld %.17g\n", argv[1], argv[2], argv[3], calls, sum);
  return 0;
}
