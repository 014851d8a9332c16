#ifndef VISIM_BATCH_DEAD_RECKONING_H_
#define VISIM_BATCH_DEAD_RECKONING_H_

// Estimator-facing discretisation error: what an estimator pays for the IMU rate. The IMU
// samples a run WROTE (noise-free, biases removed with the written true biases) are
// dead-reckoned from the written true state at the start of each window and the end state is
// compared with the written ground truth there.
//
// Integrator: the midpoint rule on consecutive samples k, k+1, as estimators commonly propagate
// (e.g. VINS-Mono's midpoint integration):
//   w = (w_k + w_k+1) / 2,              R_k+1 = R_k Exp(w dt)
//   a = (R_k f_k + R_k+1 f_k+1) / 2 - g e_z
//   p_k+1 = p_k + v_k dt + a dt^2 / 2,  v_k+1 = v_k + a dt
// Its error is second order in dt, and it grows with the window: windows of 1 s and 10 s show
// how fast.

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "batch/dataset_csv.h"
#include "batch/error_stats.h"

namespace visim::batch {

struct DeadReckoningWindow {
  TimeNs begin = 0, end = 0;  // first and last sample of the window
  double position_m = 0.0, rotation_deg = 0.0, velocity_m_s = 0.0;
};

struct DeadReckoning {
  double window_s = 0.0;
  std::vector<DeadReckoningWindow> windows;
  ErrorStats position_m, rotation_deg, velocity_m_s;  // over the windows' end errors
};

// Back-to-back windows of `window_s` from the first sample; a window ends at the first sample
// at or after begin + window_s. `imu` and `truth` must hold the same stamps (as a run writes
// them). Empty windows when the log is shorter than one window; InvalidArgument when the stamps
// differ.
absl::StatusOr<DeadReckoning> DeadReckon(const std::vector<ImuRecord>& imu,
                                         const std::vector<GroundTruthRecord>& truth,
                                         double window_s, double gravity);

// The windows as CSV: t_begin_s, t_end_s (since the first sample), position_error_m,
// rotation_error_deg, velocity_error_m_s.
std::string DeadReckoningCsv(const DeadReckoning& result, TimeNs t0);

}  // namespace visim::batch

#endif  // VISIM_BATCH_DEAD_RECKONING_H_
