#include "eval/chi_square.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/status_macros.h"

namespace visim::eval {
namespace {

constexpr double kEpsilon = 1e-16;
constexpr int kMaxIterations = 1000;

// exp(-x) x^a / Gamma(a): the common prefactor of the series and the continued fraction.
double GammaPrefactor(double a, double x) {
  return std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Series of P(a, x): sum_n x^n / (a (a+1) ... (a+n)); converges fast for x < a + 1.
double GammaPSeries(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < kMaxIterations; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEpsilon) break;
  }
  return sum * GammaPrefactor(a, x);
}

// Continued fraction of Q(a, x) = 1 - P(a, x), evaluated by the modified Lentz method; converges
// fast for x > a + 1.
double GammaQContinuedFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < kMaxIterations; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEpsilon) break;
  }
  return h * GammaPrefactor(a, x);
}

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace

double RegularizedGammaP(double a, double x) {
  VISIM_CHECK(a > 0.0) << "a = " << a;
  if (x <= 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  if (x < a + 1.0) return GammaPSeries(a, x);
  return 1.0 - GammaQContinuedFraction(a, x);
}

double NormalQuantile(double p) {
  VISIM_CHECK(p > 0.0 && p < 1.0) << "p = " << p;
  if (p > 0.5) return -NormalQuantile(1.0 - p);
  // Abramowitz & Stegun 26.2.23 (|error| < 4.5e-4) as the start, then Halley steps on the exact
  // CDF, each of which roughly triples the number of correct digits.
  const double t = std::sqrt(-2.0 * std::log(p));
  double z = -(t - (2.515517 + t * (0.802853 + t * 0.010328)) /
                       (1.0 + t * (1.432788 + t * (0.189269 + t * 0.001308))));
  for (int i = 0; i < 4; ++i) {
    const double error = NormalCdf(z) - p;
    const double u = error * std::sqrt(2.0 * M_PI) * std::exp(0.5 * z * z);
    z -= u / (1.0 + 0.5 * z * u);
  }
  return z;
}

double RegularizedGammaQ(double a, double x) {
  VISIM_CHECK(a > 0.0) << "a = " << a;
  if (x <= 0.0) return 1.0;
  if (std::isinf(x)) return 0.0;
  if (x < a + 1.0) return 1.0 - GammaPSeries(a, x);
  return GammaQContinuedFraction(a, x);
}

double ChiSquareCdf(double x, double dof) {
  VISIM_CHECK(dof > 0.0) << "dof = " << dof;
  return RegularizedGammaP(0.5 * dof, 0.5 * x);
}

double ChiSquareQuantile(double p, double dof) {
  VISIM_CHECK(p > 0.0 && p < 1.0) << "p = " << p;
  VISIM_CHECK(dof > 0.0) << "dof = " << dof;
  const double a = 0.5 * dof;
  // Work in y = x / 2, where the CDF is P(a, y) and its derivative is the gamma density.
  const double h = 2.0 / (9.0 * dof);
  const double wh = 1.0 - h + NormalQuantile(p) * std::sqrt(h);
  double y = 0.5 * dof * wh * wh * wh;
  if (!(y > 0.0)) {
    // Wilson-Hilferty fails in the far lower tail of few degrees of freedom; there
    // P(a, y) ~ y^a / Gamma(a + 1).
    y = std::exp((std::log(p) + std::lgamma(a + 1.0)) / a);
  }

  // Bracket the root so that a Newton step that overshoots can fall back to bisection.
  double lo = 0.0;
  double hi = y;
  while (RegularizedGammaP(a, hi) < p) {
    lo = hi;
    hi *= 2.0;
  }
  // In the upper tail 1 - P loses digits; there f = P - p is evaluated as (1 - p) - Q, where
  // 1 - p is exact for p >= 1/2.
  const bool upper_tail = p > 0.5;
  const double q = 1.0 - p;
  for (int i = 0; i < 200; ++i) {
    const double f = upper_tail ? q - RegularizedGammaQ(a, y) : RegularizedGammaP(a, y) - p;
    if (f < 0.0) {
      lo = std::max(lo, y);
    } else {
      hi = std::min(hi, y);
    }
    const double density = std::exp(-y + (a - 1.0) * std::log(y) - std::lgamma(a));
    double next = y - f / density;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::abs(next - y);
    y = next;
    if (step <= 1e-14 * y || hi - lo <= 1e-15 * hi) break;
  }
  return 2.0 * y;
}

NeesBounds AverageNeesBounds(int dim, int samples, double confidence) {
  VISIM_CHECK(dim > 0 && samples > 0) << "dim " << dim << " samples " << samples;
  VISIM_CHECK(confidence > 0.0 && confidence < 1.0) << "confidence " << confidence;
  const double dof = static_cast<double>(dim) * samples;
  const double tail = 0.5 * (1.0 - confidence);
  NeesBounds bounds;
  bounds.lower = ChiSquareQuantile(tail, dof) / samples;
  bounds.upper = ChiSquareQuantile(1.0 - tail, dof) / samples;
  return bounds;
}

}  // namespace visim::eval
