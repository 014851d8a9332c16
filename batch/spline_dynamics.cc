#include "batch/spline_dynamics.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include "absl/strings/str_cat.h"

namespace visim::batch {
namespace {

// In-place iterative radix-2 FFT; x.size() is a power of two.
void Fft(std::vector<std::complex<double>>& x) {
  const size_t n = x.size();
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * M_PI / static_cast<double>(len);
    const std::complex<double> step(std::cos(angle), std::sin(angle));
    for (size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0, 0.0);
      for (size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = x[i + k], v = x[i + k + len / 2] * w;
        x[i + k] = u + v;
        x[i + k + len / 2] = u - v;
        w *= step;
      }
    }
  }
}

}  // namespace

double PowerShareAbove(const std::vector<double>& x, double rate_hz, double cutoff_hz) {
  const size_t count = x.size();
  if (count < 2) return 0.0;
  // The least-squares line removed and a Hann window applied: a record is not periodic, and the
  // jump between its ends would otherwise leak power into every bin (a slow drive's 1e-3 "above
  // 20 Hz", more for smoother splines, whose records end further apart).
  double mean_i = 0.5 * static_cast<double>(count - 1), mean_x = 0.0;
  for (double v : x) mean_x += v;
  mean_x /= static_cast<double>(count);
  double sxy = 0.0, sxx = 0.0;
  for (size_t i = 0; i < count; ++i) {
    const double di = static_cast<double>(i) - mean_i;
    sxy += di * (x[i] - mean_x);
    sxx += di * di;
  }
  const double slope = sxy / sxx;
  size_t n = 1;
  while (n < count) n <<= 1;
  std::vector<std::complex<double>> spectrum(n, 0.0);
  for (size_t i = 0; i < count; ++i) {
    const double hann =
        0.5 - 0.5 * std::cos(2.0 * M_PI * static_cast<double>(i) / static_cast<double>(count - 1));
    spectrum[i] = hann * (x[i] - mean_x - slope * (static_cast<double>(i) - mean_i));
  }
  Fft(spectrum);
  double total = 0.0, above = 0.0;
  // One-sided: bins 1 .. n/2 (bin 0 holds what is left of the mean under the window).
  for (size_t k = 1; k <= n / 2; ++k) {
    const double power = std::norm(spectrum[k]);
    total += power;
    if (static_cast<double>(k) * rate_hz / static_cast<double>(n) > cutoff_hz) above += power;
  }
  return total > 0.0 ? above / total : 0.0;
}

absl::StatusOr<SplineDynamics> AnalyzeDynamics(const Trajectory& trajectory, double rate_hz,
                                               double gravity, double high_frequency_hz) {
  return AnalyzeDynamics(trajectory, rate_hz, gravity, high_frequency_hz, trajectory.valid_range());
}

absl::StatusOr<SplineDynamics> AnalyzeDynamics(const Trajectory& trajectory, double rate_hz,
                                               double gravity, double high_frequency_hz,
                                               const TimeRange& span) {
  const TimeRange valid = trajectory.valid_range();
  const TimeRange range{std::max(valid.begin, span.begin), std::min(valid.end, span.end)};
  const double span_s = NanosToSeconds(range.end - range.begin);
  if (!(rate_hz > 0.0) || span_s * rate_hz < 8.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("dynamics at ", rate_hz, " Hz over ", span_s, " s: fewer than 8 samples"));
  }
  if (!(high_frequency_hz > 0.0) || high_frequency_hz >= 0.5 * rate_hz) {
    return absl::InvalidArgumentError(absl::StrCat("the high-frequency cut-off ", high_frequency_hz,
                                                   " Hz must lie in (0, ", 0.5 * rate_hz,
                                                   ") Hz (Nyquist)"));
  }
  std::vector<TimeNs> times;
  for (int64_t k = 0;; ++k) {
    const TimeNs t = range.begin + static_cast<TimeNs>(std::llround(k * 1e9 / rate_hz));
    if (!range.Contains(t)) break;
    times.push_back(t);
  }
  std::vector<Kinematics> k(times.size());
  if (!trajectory.EvaluateSorted(times, Derivatives::kAcceleration, k.data())) {
    return absl::InternalError("the trajectory cannot be evaluated inside its valid range");
  }
  std::vector<double> rate, accel, jerk;
  std::vector<double> f[3];
  const Eigen::Vector3d g(0.0, 0.0, gravity);
  for (size_t i = 0; i < k.size(); ++i) {
    rate.push_back(k[i].w_I.norm());
    accel.push_back(k[i].a_G.norm());
    const Eigen::Vector3d f_I = k[i].R_GI.transpose() * (k[i].a_G + g);
    for (int a = 0; a < 3; ++a) f[a].push_back(f_I[a]);
    if (i > 0 && i + 1 < k.size()) {
      const double dt2 = NanosToSeconds(times[i + 1] - times[i - 1]);
      jerk.push_back((k[i + 1].a_G - k[i - 1].a_G).norm() / dt2);
    }
  }
  SplineDynamics out;
  out.angular_rate_rad_s = ComputeErrorStats(std::move(rate));
  out.acceleration_m_s2 = ComputeErrorStats(std::move(accel));
  out.jerk_m_s3 = ComputeErrorStats(std::move(jerk));
  out.high_frequency_hz = high_frequency_hz;
  // Power-weighted over the axes: the share of the summed power.
  double total = 0.0, above = 0.0;
  for (int a = 0; a < 3; ++a) {
    double mean = 0.0, power = 0.0;
    for (double v : f[a]) mean += v;
    mean /= static_cast<double>(f[a].size());
    for (double v : f[a]) power += (v - mean) * (v - mean);
    total += power;
    above += power * PowerShareAbove(f[a], rate_hz, high_frequency_hz);
  }
  // A constant specific force (e.g. a circle flown heading-first) has only rounding left after
  // the mean is removed; its "spectrum" says nothing, so it counts as no high-frequency power.
  const double kNegligibleVariance = 1e-18;  // (1e-9 m/s^2)^2 per sample
  out.accel_power_above_share =
      total > kNegligibleVariance * static_cast<double>(k.size()) ? above / total : 0.0;
  return out;
}

}  // namespace visim::batch
