#ifndef VISIM_TRAJECTORY_SPLINE_BASIS_H_
#define VISIM_TRAJECTORY_SPLINE_BASIS_H_

// Uniform B-spline basis of order K (degree K-1) on one segment, u in [0, 1]: the weights of the
// K active control points, in plain and cumulative form, with their u-derivatives.

#include "Eigen/Core"

namespace visim {

template <int K>
struct SplineBasis {
  using Matrix = Eigen::Matrix<double, K, K>;  // row j: coefficients of u^0 .. u^{K-1}
  using Vector = Eigen::Matrix<double, K, 1>;

  // B_j(u) = sum_n M(j, n) u^n, from the closed form for uniform knots:
  // M(j, n) = C(K-1, n) / (K-1)! * sum_{s=j}^{K-1} (-1)^{s-j} C(K, s-j) (K-1-s)^{K-1-n}.
  static const Matrix& Blending() {
    static const Matrix m = [] {
      Matrix out;
      double factorial = 1.0;
      for (int i = 2; i < K; ++i) factorial *= i;
      for (int j = 0; j < K; ++j) {
        for (int n = 0; n < K; ++n) {
          double sum = 0.0;
          for (int s = j; s < K; ++s) {
            sum +=
                ((s - j) % 2 == 0 ? 1.0 : -1.0) * Binomial(K, s - j) * IntPow(K - 1 - s, K - 1 - n);
          }
          out(j, n) = Binomial(K - 1, n) / factorial * sum;
        }
      }
      return out;
    }();
    return m;
  }
  // Cumulative weights Bc_j = sum_{m >= j} B_m (Bc_0 = 1).
  static const Matrix& Cumulative() {
    static const Matrix m = [] {
      Matrix out = Blending();
      for (int j = K - 2; j >= 0; --j) out.row(j) += out.row(j + 1);
      return out;
    }();
    return m;
  }

  // Weights (rows of `coefficients` applied to u powers) and their first two u-derivatives.
  static void Evaluate(const Matrix& coefficients, double u, Vector* w, Vector* dw, Vector* ddw) {
    Vector powers, dpowers, ddpowers;
    powers[0] = 1.0;
    for (int n = 1; n < K; ++n) powers[n] = powers[n - 1] * u;
    dpowers[0] = 0.0;
    ddpowers[0] = 0.0;
    for (int n = 1; n < K; ++n) {
      dpowers[n] = n * powers[n - 1];
      ddpowers[n] = n >= 2 ? n * (n - 1) * powers[n - 2] : 0.0;
    }
    *w = coefficients * powers;
    if (dw != nullptr) *dw = coefficients * dpowers;
    if (ddw != nullptr) *ddw = coefficients * ddpowers;
  }

 private:
  static double Binomial(int n, int k) {
    if (k < 0 || k > n) return 0.0;
    double r = 1.0;
    for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
    return r;
  }
  static double IntPow(int base, int exponent) {
    double r = 1.0;
    for (int i = 0; i < exponent; ++i) r *= base;
    return r;
  }
};

}  // namespace visim

#endif  // VISIM_TRAJECTORY_SPLINE_BASIS_H_
