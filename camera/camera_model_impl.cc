#include "camera/camera_model_impl.h"

#include <algorithm>
#include <cmath>

namespace visim::camera_internal {
namespace {

double EvaluatePolynomial(const std::vector<double>& c, double s) {
  double value = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) value = value * s + *it;
  return value;
}

}  // namespace

double FirstSignChange(const std::vector<double>& c, double s_limit) {
  // Log-spaced scan: a fold at small radius (strong distortion) is found as precisely as one at
  // large radius; two roots closer than the scan step are not expected of a real lens.
  constexpr int kSteps = 8000;
  constexpr double kFirst = 1e-8;
  const double ratio = std::pow(s_limit / kFirst, 1.0 / kSteps);
  double lo = 0.0;  // last sample where the polynomial was positive
  double s = kFirst;
  for (int i = 0; i <= kSteps; ++i, s *= ratio) {
    const double hi = std::min(s, s_limit);
    if (EvaluatePolynomial(c, hi) <= 0.0) {
      // Bisect down to adjacent doubles; return the positive side so the valid region stays
      // strictly inside the monotonic one.
      double a = lo, b = hi;
      for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (a + b);
        if (mid <= a || mid >= b) break;
        (EvaluatePolynomial(c, mid) > 0.0 ? a : b) = mid;
      }
      return a;
    }
    lo = hi;
  }
  return s_limit;
}

}  // namespace visim::camera_internal
