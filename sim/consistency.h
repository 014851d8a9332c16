#ifndef VISIM_SIM_CONSISTENCY_H_
#define VISIM_SIM_CONSISTENCY_H_

// IMU consistency: does the IMU a trajectory implies integrate back to the trajectory?
//
// The noise-free IMU is sampled from the trajectory's own kinematics at `imu_rate_hz`
// (f_I = R_GI^T (a_G + [0, 0, g]), w_I), independently of the IMU sensor library. Over each
// window of `window_s` seconds the stream is integrated from the true state (R_GI, p_GI, v_G) at
// the window's first sample, and the end pose is compared with the ground truth there. A wrong
// angular velocity, acceleration or frame convention anywhere in a trajectory model shows up as a
// large end-pose error.
//
// Integrator: classical fourth-order Runge-Kutta on (q_GI, v_G, p_GI) with
//   q' = 1/2 q (x) [0, w_I],  v' = R_GI f_I - [0, 0, g],  p' = v,
// stepping from sample k to k+1. The stage values at the half step are taken from the samples by
// 4-point Lagrange interpolation ((-s[k-1] + 9 s[k] + 9 s[k+1] - s[k+2]) / 16, one-sided stencils
// at the ends of the valid range), so both the interpolation and the stepping are fourth order
// and the end-pose error falls as dt^4: at 400 Hz over 1 s windows it is of order 1e-9 m / 1e-10
// rad on smooth trajectories (see sim/test/consistency_test.cc).

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "nlohmann/json.hpp"
#include "trajectory/time.h"
#include "trajectory/trajectory.h"

namespace visim {

struct ConsistencyWindow {
  TimeNs begin = 0;  // first and last IMU sample of the window
  TimeNs end = 0;
  double position_error_m = 0.0;    // |p_integrated - p_true| at `end`
  double rotation_error_rad = 0.0;  // angle of R_integrated^T R_true at `end`
  double velocity_error_m_s = 0.0;  // |v_integrated - v_true| at `end`
};

struct ConsistencyReport {
  double imu_rate_hz = 0.0;
  double window_s = 0.0;
  std::vector<ConsistencyWindow> windows;
  double max_position_error_m = 0.0;
  double rms_position_error_m = 0.0;
  double max_rotation_error_rad = 0.0;
  double rms_rotation_error_rad = 0.0;
  double max_velocity_error_m_s = 0.0;

  nlohmann::json ToJson() const;  // the aggregates (not the windows)
};

// Checks the windows that fit into `range` (clipped to the trajectory's valid range), one after
// the other from its start. InvalidArgument for a non-positive rate, window or gravity out of
// [0, 100], or a range shorter than one window; Internal if the trajectory cannot be evaluated
// inside its own valid range.
absl::StatusOr<ConsistencyReport> CheckImuConsistency(const Trajectory& trajectory, TimeRange range,
                                                      double imu_rate_hz, double window_s,
                                                      double gravity);

}  // namespace visim

#endif  // VISIM_SIM_CONSISTENCY_H_
