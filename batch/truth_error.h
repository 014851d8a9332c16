#ifndef VISIM_BATCH_TRUTH_ERROR_H_
#define VISIM_BATCH_TRUTH_ERROR_H_

// Truth-referenced error of a run: what a run folder holds (EuRoC files, read back from disk)
// against the analytic motion it was made from.
//   gyro      |w written - w_I true|                         at every IMU stamp [rad/s]
//   accel     |a written - R_GI^T (a_G + g e_z) true|         at every IMU stamp [m/s^2]
//   position  |p ground truth written - p_GI true|           at every IMU stamp [m]
//   rotation  angle(R written^T R_GI true)                   at every IMU stamp [deg]
//   pixel     |uv_true written - projection of the map point through the true pose| at every
//             observation [px] (camera stamp + time offset on the IMU clock)
// The run should be noise-free (see NoiseFreeScene) so that the errors are the trajectory
// model's alone; each is then compared with the noise a sensor of the configured scene adds per
// sample: the RMS norm of white noise sqrt(3) sigma / sqrt(dt) for a 3-axis IMU channel, and
// sqrt(2) sigma_px for a pixel.

#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "batch/error_stats.h"
#include "nlohmann/json.hpp"
#include "sim/scene.h"
#include "trajectory/trajectory.h"

namespace visim::batch {

struct TruthErrors {
  ErrorStats gyro_rad_s, accel_m_s2, position_m, rotation_deg, pixel_px;
  // The configured sensor noise per sample, as the RMS norm described above (0: none).
  double gyro_noise_rad_s = 0.0, accel_noise_m_s2 = 0.0, pixel_noise_px = 0.0;
  // t_s (since the first IMU sample), gyro, accel, position, rotation errors per IMU stamp.
  std::string series_csv;
};

// The same scene without IMU noise and pixel noise (noise chains emptied, sigma 0), so that the
// written samples are the trajectory's own values.
nlohmann::json NoiseFreeScene(const nlohmann::json& scene);

// White-noise sigma per sample of a noise chain ("openvins" and "white" entries, added in
// quadrature) at `rate_hz`, per axis.
double WhiteNoisePerSample(const std::vector<PluginSpec<NoiseProcess>>& chain, double rate_hz);

// `scene` is the configured scene (for the noise levels, cameras and gravity); `run_dir` the
// folder a noise-free run of it wrote. The series' times are seconds since `t0`.
// FailedPrecondition when the IMU has non-identity intrinsics (the written samples would not be
// w_I, f_I).
absl::StatusOr<TruthErrors> CompareRunWithTruth(const std::string& run_dir,
                                                const SceneParams& scene, const Trajectory& truth,
                                                TimeNs t0);

}  // namespace visim::batch

#endif  // VISIM_BATCH_TRUTH_ERROR_H_
