#ifndef VISIM_BATCH_SPLINE_DYNAMICS_H_
#define VISIM_BATCH_SPLINE_DYNAMICS_H_

// The dynamics a built trajectory implies, for recorded inputs whose truth is unknown: a spline
// that copies mocap noise shows it here (higher jerk, more accelerometer power at high
// frequency) even when its fit residual is tiny.
//
// Sampled at `rate_hz` on integer-ns stamps over the valid range:
//   angular rate  |w_I| [rad/s];  acceleration |a_G| (no gravity) [m/s^2];
//   jerk          |a_G(k+1) - a_G(k-1)| / (2 dt) [m/s^3] (central difference);
//   high-frequency share: of the specific force f_I = R_GI^T (a_G + g e_z), per axis its
//   least-squares line removed and a Hann window applied, the share of the power (periodogram,
//   zero-padded FFT) above `high_frequency_hz` (0 when f_I is constant to within 1e-9 m/s^2).

#include "absl/status/statusor.h"
#include "batch/error_stats.h"
#include "trajectory/trajectory.h"

namespace visim::batch {

struct SplineDynamics {
  ErrorStats angular_rate_rad_s, acceleration_m_s2, jerk_m_s3;  // rmse, p99, max (= peak)
  double high_frequency_hz = 0.0;
  double accel_power_above_share = 0.0;  // in [0, 1]
};

// The dynamics of `trajectory` sampled at `rate_hz` over `span` (its valid range where the two
// differ). InvalidArgument for a rate that gives fewer than 8 samples or a cut-off at or above
// Nyquist.
absl::StatusOr<SplineDynamics> AnalyzeDynamics(const Trajectory& trajectory, double rate_hz,
                                               double gravity, double high_frequency_hz,
                                               const TimeRange& span);
// The same over the whole valid range.
absl::StatusOr<SplineDynamics> AnalyzeDynamics(const Trajectory& trajectory, double rate_hz,
                                               double gravity, double high_frequency_hz);

// Share of the power of `x` (its least-squares line removed, Hann-windowed) above `cutoff_hz`
// for samples at `rate_hz`.
double PowerShareAbove(const std::vector<double>& x, double rate_hz, double cutoff_hz);

}  // namespace visim::batch

#endif  // VISIM_BATCH_SPLINE_DYNAMICS_H_
