#pragma once
// The classical RK4 stages, written once for the single-instance integrator (double) and the
// batch rollout (a SIMD batch per state entry): the same operations in the same order.

namespace backsub::detail {

// Step i (1-based) of an n-step run of `duration`: its size (the last one shortened to end
// exactly at `duration`) and the time at its end.
inline double rk4StepSize(long i, long n, double dt, double duration) {
  return i == n ? duration - static_cast<double>(n - 1) * dt : dt;
}
inline double rk4StepEndTime(long i, long n, double dt, double duration) {
  return i == n ? duration : static_cast<double>(i) * dt;
}

// x <- x + h/6 (k1 + 2 k2 + 2 k3 + k4) with f(x, &xDot) evaluating the derivative. Vectors are
// sized by the caller; nothing is allocated.
template <class Vector, class Derivatives>
void rk4Stages(Derivatives&& f, const typename Vector::Scalar& h, Vector* x, Vector* k1,
               Vector* k2, Vector* k3, Vector* k4, Vector* tmp) {
  using S = typename Vector::Scalar;
  f(*x, k1);
  *tmp = *x + (S(0.5) * h) * *k1;
  f(*tmp, k2);
  *tmp = *x + (S(0.5) * h) * *k2;
  f(*tmp, k3);
  *tmp = *x + h * *k3;
  f(*tmp, k4);
  *x += (h / S(6.0)) * (*k1 + S(2.0) * *k2 + S(2.0) * *k3 + *k4);
}

}  // namespace backsub::detail
