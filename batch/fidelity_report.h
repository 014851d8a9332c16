#ifndef VISIM_BATCH_FIDELITY_REPORT_H_
#define VISIM_BATCH_FIDELITY_REPORT_H_

// The fidelity report: one scene run over a sweep of settings (spline type and order, knot
// spacing, OpenVINS sampling vs least-squares fit, IMU rate, map density ...), each a merge
// patch of the scene (see sweep.h), scored so that an estimator developer can pick settings.
// For every setting:
//   - truth-referenced error (when the options carry the analytic truth, as the reference suite
//     does, reference_suite.h): a noise-free run is written and read back, and its gyro, accel,
//     ground-truth position and rotation at every IMU stamp and its true projections at every
//     observation are compared with the truth (truth_error.h): RMSE, p99, max, and each as a
//     multiple of the configured sensor noise per sample;
//   - the fit residual against the recorded poses (position, rotation; RMSE and max), when the
//     trajectory was built from poses;
//   - the dynamics the trajectory implies (spline_dynamics.h): peak and p99 angular rate,
//     acceleration and jerk, and the share of accelerometer power above a frequency;
//   - the estimator-facing discretisation error (dead_reckoning.h): the written noise-free IMU
//     dead-reckoned with the midpoint rule over windows (default 1 s and 10 s) from the written
//     true state, against the written ground truth;
//   - run time (run_timer.h), `repeat` times after one warm-up, min and median of CPU (user +
//     sys) and wall, for the stages: trajectory build; simulation without output; the same with
//     output writing; plus the engine's own per-stage wall clocks (median).
// A setting that fails is a row marked failed with its message; the others still run and the
// report is written. The Pareto front is taken on (median CPU time with output, error), where a
// time counts as better only when it is faster by more than `pareto_time_tolerance` (so timing
// noise well inside the tolerance does not flip the flags between reruns; two settings whose
// times differ by about the tolerance can still swap, as any threshold on a measured time can).
// Outputs in the report folder:
//   report.csv, report.md              one row per setting
//   <setting>/fit_errors.csv           t_s (from the first pose), position_error_m,
//                                      rotation_error_deg per recorded pose
//   <setting>/truth_errors.csv         per IMU stamp: t_s, gyro, accel, position, rotation error
//   <setting>/dead_reckoning_<W>s.csv  per window: t_begin_s, t_end_s, position / rotation /
//                                      velocity error
//   <setting>/run/                     the noise-free dataset folder that was scored
//   <setting>/error.txt                a failed setting's message
//   error_vs_runtime.png, error_over_time.png   (plot_report.py, python3-matplotlib)

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "batch/error_stats.h"
#include "batch/run_timer.h"
#include "batch/spline_dynamics.h"
#include "batch/sweep.h"
#include "batch/truth_error.h"
#include "io/progress.h"
#include "io/subprocess.h"
#include "nlohmann/json.hpp"
#include "trajectory/trajectory.h"

namespace visim::batch {

// The error a setting is ranked by (the y axis of the plot, and the Pareto front's).
enum class RankBy {
  kAuto,                   // accel RMSE against the truth; else the fit position RMSE; else the
                           // first dead-reckoning window's position RMS
  kAccelRmse,              // truth: accelerometer RMSE [m/s^2]
  kGyroRmse,               // truth: gyro RMSE [rad/s]
  kPositionRmse,           // truth: ground-truth position RMSE [m]
  kPixelRmse,              // truth: true-projection RMSE [px]
  kFitPositionRmse,        // fit residual [m]
  kJerkP99,                // implied dynamics [m/s^3]
  kDeadReckoningPosition,  // first window length, position RMS [m]
};
absl::StatusOr<RankBy> ParseRankBy(const std::string& name);

struct ReportOptions {
  nlohmann::json scene;
  std::string source;    // for messages
  std::string base_dir;  // relative files of the scene are resolved against it
  std::vector<SweepSetting> sweep;
  std::string out_dir;
  std::string title;                  // report.md heading; default from the scene name
  const Trajectory* truth = nullptr;  // analytic truth, not owned; null: truth unknown
  int repeat = 3;
  std::vector<double> dead_reckoning_windows_s = {1.0, 10.0};
  double high_frequency_hz = 20.0;
  double dynamics_rate_hz_without_imu = 400.0;  // rate of the dynamics without an IMU
  double gravity_without_imu = 9.81;
  double pareto_time_tolerance = 0.2;  // relative
  RankBy rank_by = RankBy::kAuto;
  bool write_datasets = true;  // keep <setting>/run (it is written and scored either way)
  // RunReport refuses a report whose datasets would add up to more (EstimateReportOutput), before
  // any run; it warns when they may not fit on the disk.
  double max_output_bytes = 200e9;
  std::string plot_script;  // plot_report.py; empty: no plots
  // Interpreters tried in order for the plots.
  std::vector<std::string> python = DefaultPlottingPythons();
  // Settings done, on stderr: RunReport reports to `progress_reporter` when one is given (the
  // reference suite counts all its cases' settings together; not owned), else to its own.
  ProgressOptions progress;
  ProgressReporter* progress_reporter = nullptr;
};

// An upper estimate of the most a report's runs hold on disk at once, each counted as `simulate`
// counts a run: every kept dataset (each setting's scored run, with write_datasets) and one
// scratch run (a run being timed, or scored without write_datasets). `scenes` are the settings'
// scenes (the report's with each patch applied); one whose trajectory cannot be built counts
// nothing (its row fails before it writes).
double EstimateReportOutput(const ReportOptions& options, const std::vector<SceneParams>& scenes);

struct DeadReckoningSummary {
  double window_s = 0.0;
  ErrorStats position_m, rotation_deg, velocity_m_s;  // over the windows' end errors
};

struct ReportRow {
  std::string setting;
  bool failed = false;
  std::string message;  // why it failed
  std::string trajectory_type;
  std::string knot_spacing;  // as configured; "-" when not (analytic models, the default)
  // The spacing the spline was built with (from the run's summary.json trajectory_build: "auto"
  // and the floor resolved); nullopt for analytic models.
  std::optional<double> knot_spacing_used_s;
  // The dynamics limits the simulated trajectory exceeds (summary.json feasibility peaks with
  // samples over their limit), e.g. "acceleration"; empty when the motion is within them.
  std::vector<std::string> over_limits;
  bool has_imu = false;      // the setting's scene has an IMU (imu_rate_hz is its rate)
  double imu_rate_hz = 0.0;  // the IMU's rate, or the dynamics' sampling rate without one
  size_t fit_poses = 0;      // 0: no recorded poses, the fit columns are empty
  double fit_position_rmse_m = 0.0, fit_position_max_m = 0.0;
  double fit_rotation_rmse_deg = 0.0, fit_rotation_max_deg = 0.0;
  std::optional<SplineDynamics> dynamics;
  std::optional<TruthErrors> truth;  // series_csv cleared (it is in truth_errors.csv)
  std::vector<DeadReckoningSummary> dead_reckoning;
  RepeatedTime time_trajectory, time_run, time_run_with_output;
  // The engine's own per-stage clocks (trajectory, imu, map, cameras, output: wall, and CPU of
  // the thread that ran the stage) of the runs with output.
  std::map<std::string, RepeatedTime> engine_stage_time;
  std::string error_name;  // what `error` is
  double error = 0.0;
  bool pareto = false;
};

// A measured time: the median of the repeats and their range.
struct TimeSpread {
  double median = 0.0, min = 0.0, max = 0.0;
};

// Pareto flags for (time, error) points: a point is on the front unless another point is no
// worse in both and better in one. Errors are compared exactly (they are bit-identical run to
// run). A time is "better" only when its median is below a factor 1 / (1 + tolerance) of the
// other's AND its slowest repeat is faster than the other's fastest; otherwise the two times
// count as equal. So noise that makes the repeats overlap turns a comparison into a tie that
// the error decides, which keeps the front the same across reruns unless two settings' times
// are both well separated in one run and within noise in the other.
std::vector<bool> ParetoFront(const std::vector<TimeSpread>& time, const std::vector<double>& error,
                              double time_tolerance);
// The same for exact times (no spread).
std::vector<bool> ParetoFront(const std::vector<double>& time, const std::vector<double>& error,
                              double time_tolerance = 0.0);

// Runs every setting and writes the report (also when some settings fail; see ReportRow). The
// plots are made last; if they cannot be made (no interpreter with matplotlib, the script
// failed) the tables are still written, report.md says why in place of the plots, and so does a
// warning on stderr. Errors only for what stops the whole report (no sweep, unwritable folder).
absl::StatusOr<std::vector<ReportRow>> RunReport(const ReportOptions& options);

// Runs options.plot_script on options.out_dir (RunReport does this last).
absl::Status MakeReportPlots(const ReportOptions& options);

// The report's tables (report.csv / report.md) for rows of one scene. `lead` columns come first
// in the CSV (e.g. the reference case), the same for every row.
std::string ReportCsv(const std::vector<ReportRow>& rows,
                      const std::vector<std::pair<std::string, std::string>>& lead = {});
std::string ReportMarkdownTable(const std::vector<ReportRow>& rows, bool with_truth,
                                const ReportOptions& options);

}  // namespace visim::batch

#endif  // VISIM_BATCH_FIDELITY_REPORT_H_
