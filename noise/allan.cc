#include "noise/allan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "base/status_macros.h"

namespace visim {

std::vector<int64_t> LogSpacedClusterSizes(int64_t n, int per_decade) {
  VISIM_CHECK(per_decade > 0) << "per_decade must be positive";
  std::vector<int64_t> sizes;
  const int64_t max_m = (n - 1) / 2;
  for (int i = 0;; ++i) {
    const int64_t m = static_cast<int64_t>(std::llround(std::pow(10.0, double(i) / per_decade)));
    if (m > max_m) break;
    if (sizes.empty() || m != sizes.back()) sizes.push_back(m);
  }
  return sizes;
}

std::vector<AllanPoint> OverlappingAllanDeviation(absl::Span<const double> samples, double dt,
                                                  absl::Span<const int64_t> cluster_sizes) {
  const int64_t n = static_cast<int64_t>(samples.size());
  std::vector<AllanPoint> curve;
  if (n < 3) return curve;
  // Allan variance ignores a constant offset; removing the mean keeps theta small, and long
  // double sums keep the second differences accurate for long runs.
  long double mean = 0;
  for (double y : samples) mean += y;
  mean /= n;
  std::vector<long double> theta(n + 1);
  theta[0] = 0;
  for (int64_t i = 0; i < n; ++i) theta[i + 1] = theta[i] + (samples[i] - mean) * dt;
  for (const int64_t m : cluster_sizes) {
    if (m < 1 || 2 * m > n - 1) continue;
    long double sum = 0;
    const int64_t terms = n + 1 - 2 * m;
    for (int64_t k = 0; k < terms; ++k) {
      const long double d = theta[k + 2 * m] - 2 * theta[k + m] + theta[k];
      sum += d * d;
    }
    const double tau = m * dt;
    AllanPoint p;
    p.m = m;
    p.tau = tau;
    p.adev = std::sqrt(static_cast<double>(sum / (2.0L * tau * tau * terms)));
    p.edf = std::max(1.0, double(n) / double(m) - 1.0);
    curve.push_back(p);
  }
  return curve;
}

namespace {

constexpr double kFlickerFactor = 0.6642824702679600;  // sqrt(2 ln 2 / pi)

// Solves the weighted least-squares problem avar ~ sum_j c_j basis_j(tau) over the `active`
// subset of the three terms; returns false if singular.
bool SolveSubset(absl::Span<const AllanPoint> curve, const std::vector<double>& weights,
                 const std::array<bool, 3>& active, std::array<double, 3>* coef) {
  auto basis = [](int j, double tau) { return j == 0 ? 1.0 / tau : (j == 1 ? 1.0 : tau / 3.0); };
  std::array<int, 3> idx{};
  int k = 0;
  for (int j = 0; j < 3; ++j) {
    if (active[j]) idx[k++] = j;
  }
  // Normal equations, at most 3x3, solved by Gaussian elimination with partial pivoting.
  double a[3][4] = {};
  for (size_t i = 0; i < curve.size(); ++i) {
    const double y = curve[i].adev * curve[i].adev;
    for (int r = 0; r < k; ++r) {
      const double br = basis(idx[r], curve[i].tau);
      for (int c = 0; c < k; ++c) a[r][c] += weights[i] * br * basis(idx[c], curve[i].tau);
      a[r][k] += weights[i] * br * y;
    }
  }
  for (int c = 0; c < k; ++c) {
    int pivot = c;
    for (int r = c + 1; r < k; ++r) {
      if (std::fabs(a[r][c]) > std::fabs(a[pivot][c])) pivot = r;
    }
    if (!(std::fabs(a[pivot][c]) > 0)) return false;
    for (int j = 0; j <= k; ++j) std::swap(a[c][j], a[pivot][j]);
    for (int r = 0; r < k; ++r) {
      if (r == c) continue;
      const double f = a[r][c] / a[c][c];
      for (int j = c; j <= k; ++j) a[r][j] -= f * a[c][j];
    }
  }
  *coef = {0, 0, 0};
  for (int r = 0; r < k; ++r) (*coef)[idx[r]] = a[r][k] / a[r][r];
  return true;
}

double Model(const std::array<double, 3>& c, double tau) {
  return c[0] / tau + c[1] + c[2] * tau / 3.0;
}

}  // namespace

AllanNoiseFit FitAllanNoise(absl::Span<const AllanPoint> curve) {
  AllanNoiseFit fit;
  if (curve.empty()) return fit;
  // Bias instability: the flat minimum, among the points known to about 20 % (an Allan deviation
  // from edf degrees of freedom scatters by about 1 / sqrt(2 edf)): the last few points of a
  // record rest on a handful of clusters, and the lowest of those is low by chance (the three
  // axes of one IMU gave minima at 3 s and at 500 s). All points when none is that well known.
  constexpr double kMinEdfForMinimum = 10.0;
  const bool any_known = std::any_of(
      curve.begin(), curve.end(), [&](const AllanPoint& p) { return p.edf >= kMinEdfForMinimum; });
  const auto min_it =
      std::min_element(curve.begin(), curve.end(), [&](const AllanPoint& a, const AllanPoint& b) {
        const bool a_known = !any_known || a.edf >= kMinEdfForMinimum;
        const bool b_known = !any_known || b.edf >= kMinEdfForMinimum;
        if (a_known != b_known) return a_known;  // a known point before any unknown one
        return a.adev < b.adev;
      });
  fit.bias_instability = min_it->adev / kFlickerFactor;
  fit.bias_instability_tau = min_it->tau;

  // Variance of an AVAR estimate ~ 2 AVAR^2 / edf: weights edf / model^2, iterated so that the
  // weights come from the fitted curve rather than from the noisy points themselves.
  std::vector<double> weights(curve.size());
  for (size_t i = 0; i < curve.size(); ++i) {
    weights[i] = curve[i].edf / std::pow(curve[i].adev, 4);
  }
  std::array<double, 3> best{0, 0, 0};
  for (int iteration = 0; iteration < 4; ++iteration) {
    // Non-negative least squares over 3 terms: the best feasible subset.
    double best_cost = std::numeric_limits<double>::infinity();
    for (int mask = 1; mask < 8; ++mask) {
      const std::array<bool, 3> active{(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
      std::array<double, 3> c;
      if (!SolveSubset(curve, weights, active, &c)) continue;
      if (c[0] < 0 || c[1] < 0 || c[2] < 0) continue;
      double cost = 0;
      for (size_t i = 0; i < curve.size(); ++i) {
        const double r = curve[i].adev * curve[i].adev - Model(c, curve[i].tau);
        cost += weights[i] * r * r;
      }
      if (cost < best_cost) {
        best_cost = cost;
        best = c;
      }
    }
    for (size_t i = 0; i < curve.size(); ++i) {
      const double model = std::max(Model(best, curve[i].tau), 1e-300);
      weights[i] = curve[i].edf / (model * model);
    }
  }
  fit.white_density = std::sqrt(best[0]);  // sigma(1 s) on the N / sqrt(tau) line
  fit.random_walk = std::sqrt(best[2]);    // sigma(3 s) on the K sqrt(tau / 3) line
  bool known_before_minimum = false, known_after_minimum = false;
  for (const AllanPoint& p : curve) {
    if (p.edf < kMinEdfForMinimum) continue;
    const double white = best[0] / p.tau, flat = best[1], walk = best[2] * p.tau / 3.0;
    fit.white_resolved |= best[0] > 0.0 && white > flat && white > walk;
    fit.walk_resolved |= best[2] > 0.0 && walk > flat && walk > white;
    known_before_minimum |= p.tau < min_it->tau;
    known_after_minimum |= p.tau > min_it->tau;
  }
  fit.minimum_resolved = known_before_minimum && known_after_minimum;
  return fit;
}

double GaussMarkovAllanVariance(double sigma, double tau, double t) {
  const double x = t / tau;
  if (x < 1e-2) {
    // Series of the bracket, x^3/3 - x^4/4 + 7x^5/60 - x^6/24 + 31x^7/2520 - ...: the closed
    // form cancels catastrophically for small x (its O(1) terms sum to ~x^3).
    return 2.0 * sigma * sigma * x *
           (1.0 / 3.0 +
            x * (-1.0 / 4.0 + x * (7.0 / 60.0 + x * (-1.0 / 24.0 + x * 31.0 / 2520.0))));
  }
  const double bracket = x - 1.5 + 2.0 * std::exp(-x) - 0.5 * std::exp(-2.0 * x);
  return 2.0 * sigma * sigma * bracket / (x * x);
}

double SampledGaussMarkovAllanVariance(double sigma, double tau, double dt, int64_t m) {
  // Long double: the bracket cancels to ~m^3 (1 - phi) when tau >> dt.
  const long double one_minus_phi = -std::expm1(-static_cast<long double>(dt) / tau);
  const long double phi = 1.0L - one_minus_phi;
  const long double one_minus_phi_m = -std::expm1(-static_cast<long double>(m) * dt / tau);
  const long double d2 = one_minus_phi * one_minus_phi;
  const long double s = phi * (m * one_minus_phi - one_minus_phi_m) / d2;
  const long double bracket = m + 2.0L * s - phi * one_minus_phi_m * one_minus_phi_m / d2;
  return static_cast<double>(static_cast<long double>(sigma) * sigma * bracket /
                             (static_cast<long double>(m) * m));
}

GaussMarkovFit FitGaussMarkov(absl::Span<const AllanPoint> curve) {
  GaussMarkovFit best;
  if (curve.empty()) return best;
  double best_cost = std::numeric_limits<double>::infinity();
  const double dt = curve.front().tau / static_cast<double>(curve.front().m);
  auto evaluate = [&](double tau) {
    // AVAR is linear in sigma^2: closed-form weighted least squares for each tau, with weights
    // edf / AVAR^2 (relative errors).
    double num = 0, den = 0;
    for (const AllanPoint& p : curve) {
      const double w = p.edf / std::pow(p.adev, 4);
      const double g = SampledGaussMarkovAllanVariance(1.0, tau, dt, p.m);
      num += w * g * p.adev * p.adev;
      den += w * g * g;
    }
    const double s2 = num / den;
    double cost = 0;
    for (const AllanPoint& p : curve) {
      const double w = p.edf / std::pow(p.adev, 4);
      const double r = p.adev * p.adev - s2 * SampledGaussMarkovAllanVariance(1.0, tau, dt, p.m);
      cost += w * r * r;
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = {std::sqrt(s2), tau};
    }
  };
  // Coarse log grid over a wide range, then a finer one around the best.
  const double lo = curve.front().tau / 100.0, hi = curve.back().tau * 100.0;
  for (double tau = lo; tau <= hi; tau *= 1.05) evaluate(tau);
  const double center = best.tau;
  for (double f = 0.95; f <= 1.05; f += 0.0005) evaluate(center * f);
  return best;
}

}  // namespace visim
