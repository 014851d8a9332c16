#ifndef VISIM_BATCH_FIDELITY_REPORT_H_
#define VISIM_BATCH_FIDELITY_REPORT_H_

// The error-against-run-time report: one scene run over a sweep of settings (knot spacing, spline
// type, OpenVINS sampling vs least-squares fit, IMU rate, map density ...), each a merge patch of
// the scene (see sweep.h). For every setting it measures
//   - the fit error: the trajectory against the recorded poses it was built from (position and
//     rotation, RMSE and max, at every recorded pose inside the valid range); absent for
//     trajectories without source poses (analytic models);
//   - the IMU consistency: the noise-free IMU integrated over windows from the true state
//     (sim/consistency.h), at the scene's IMU rate and gravity;
//   - the run time per stage and in total, from the engine's run summary.
// Outputs in the report folder:
//   report.csv, report.md          one row per setting
//   <setting>/fit_errors.csv       t_s, position_error_m, rotation_error_rad per recorded pose
//   <setting>/consistency.csv      per window: t_begin_s, t_end_s, position/rotation/velocity
//   <setting>/run/                 the dataset folder of the run (its summary and timing)
//   error_vs_runtime.png, error_over_time.png   (plot script, python3-matplotlib)
// The "error" of a setting (the y axis, and what the Pareto front is taken on) is the fit's
// position RMSE when there are recorded poses, else the IMU consistency's max position error.

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "batch/sweep.h"
#include "io/subprocess.h"
#include "nlohmann/json.hpp"

namespace visim::batch {

struct ReportOptions {
  nlohmann::json scene;
  std::string source;    // for messages
  std::string base_dir;  // relative files of the scene are resolved against it
  std::vector<SweepSetting> sweep;
  std::string out_dir;
  double consistency_window_s = 1.0;
  double imu_rate_hz_without_imu = 400.0;  // consistency rate of a scene without an IMU
  double gravity_without_imu = 9.81;
  bool write_datasets = true;  // run the scene into <setting>/run (else without writing)
  std::string plot_script;     // plot_report.py; empty: no plots
  // Interpreters tried in order for the plots.
  std::vector<std::string> python = DefaultPlottingPythons();
};

struct ReportRow {
  std::string setting;
  double imu_rate_hz = 0.0;
  size_t fit_poses = 0;  // 0: no recorded poses, the fit columns are empty
  double fit_position_rmse_m = 0.0;
  double fit_position_max_m = 0.0;
  double fit_rotation_rmse_rad = 0.0;
  double fit_rotation_max_rad = 0.0;
  size_t imu_windows = 0;
  double imu_position_max_m = 0.0;
  double imu_position_rms_m = 0.0;
  double imu_rotation_max_rad = 0.0;
  // Stage times [s]; absent when the engine did not run (report) the stage.
  std::optional<double> time_trajectory_s, time_imu_s, time_map_s, time_cameras_s, time_output_s;
  double time_total_s = 0.0;
  double error_m = 0.0;  // see the header comment
  bool pareto = false;   // no other setting is both faster and more accurate
};

// Pareto flags for (time, error) points: a point is on the front unless another point is no
// worse in both and better in one.
std::vector<bool> ParetoFront(const std::vector<double>& time, const std::vector<double>& error);

// Runs every setting and writes the report. The plots are made last; if no interpreter can make
// them the tables are still written and the error says why.
absl::StatusOr<std::vector<ReportRow>> RunReport(const ReportOptions& options);

}  // namespace visim::batch

#endif  // VISIM_BATCH_FIDELITY_REPORT_H_
