#include "batch/fidelity_report.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "io/atomic_file.h"
#include "io/subprocess.h"
#include "sim/consistency.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "trajectory/lie.h"

namespace visim::batch {
namespace {

// Exact round trip in the CSV files the test (and users) recompute from.
std::string Exact(double v) { return absl::StrFormat("%.17g", v); }
std::string Exact(const std::optional<double>& v) { return v.has_value() ? Exact(*v) : ""; }
// Three significant digits in the Markdown table.
std::string Short(double v) { return absl::StrFormat("%.3g", v); }
std::string Short(const std::optional<double>& v) { return v.has_value() ? Short(*v) : "-"; }

std::optional<double> Stage(const nlohmann::json& times, const char* key) {
  if (times.is_object() && times.contains(key) && times[key].is_number()) {
    return times[key].get<double>();
  }
  return std::nullopt;
}

// The fit error series at every source pose inside the valid range, and its aggregates.
std::string FitErrors(const Trajectory& trajectory, ReportRow* row) {
  std::string csv = "t_s,position_error_m,rotation_error_rad\n";
  double sum_p2 = 0.0, sum_r2 = 0.0;
  Kinematics k;
  for (const StampedPose& pose : trajectory.SourcePoses()) {
    if (!trajectory.Evaluate(pose.t, Derivatives::kPose, &k)) continue;
    const double ep = (k.p_GI - pose.p_GI).norm();
    const double er = RotationAngleBetween(k.R_GI, pose.q_GI.toRotationMatrix());
    absl::StrAppend(&csv, Exact(NanosToSeconds(pose.t)), ",", Exact(ep), ",", Exact(er), "\n");
    ++row->fit_poses;
    sum_p2 += ep * ep;
    sum_r2 += er * er;
    row->fit_position_max_m = std::max(row->fit_position_max_m, ep);
    row->fit_rotation_max_rad = std::max(row->fit_rotation_max_rad, er);
  }
  if (row->fit_poses > 0) {
    row->fit_position_rmse_m = std::sqrt(sum_p2 / row->fit_poses);
    row->fit_rotation_rmse_rad = std::sqrt(sum_r2 / row->fit_poses);
  }
  return csv;
}

std::string ConsistencyCsv(const ConsistencyReport& report) {
  std::string csv = "t_begin_s,t_end_s,position_error_m,rotation_error_rad,velocity_error_m_s\n";
  for (const ConsistencyWindow& w : report.windows) {
    absl::StrAppend(&csv, Exact(NanosToSeconds(w.begin)), ",", Exact(NanosToSeconds(w.end)), ",",
                    Exact(w.position_error_m), ",", Exact(w.rotation_error_rad), ",",
                    Exact(w.velocity_error_m_s), "\n");
  }
  return csv;
}

absl::StatusOr<ReportRow> MeasureSetting(const ReportOptions& options,
                                         const SweepSetting& setting) {
  const std::string where = absl::StrCat(options.source, " with sweep setting ", setting.name);
  const nlohmann::json patched = ApplyMergePatch(options.scene, setting.patch);
  VISIM_ASSIGN_OR_RETURN(SceneParams scene, ReadScene(patched, where, options.base_dir));
  const std::string dir = absl::StrCat(options.out_dir, "/", setting.name);
  VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(dir));

  ReportRow row;
  row.setting = setting.name;

  // Run time: the engine's own stage times.
  RunOptions run_options;
  if (options.write_datasets) run_options.out_dir = dir + "/run";
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<RunSummary> run = RunScene(scene, run_options);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!run.ok()) {
    return absl::Status(run.status().code(), absl::StrCat(where, ": ", run.status().message()));
  }
  const nlohmann::json times =
      run->json.contains("time_s") ? run->json["time_s"] : nlohmann::json::object();
  row.time_trajectory_s = Stage(times, "trajectory");
  row.time_imu_s = Stage(times, "imu");
  row.time_map_s = Stage(times, "map");
  row.time_cameras_s = Stage(times, "cameras");
  row.time_output_s = Stage(times, "output");
  row.time_total_s = Stage(times, "total").value_or(wall_s);

  // Fidelity, on a trajectory built from the same config.
  VISIM_ASSIGN_OR_RETURN(std::unique_ptr<Trajectory> trajectory,
                         scene.trajectory.Create("trajectory"));
  VISIM_RETURN_IF_ERROR(WriteFileAtomically(dir + "/fit_errors.csv", FitErrors(*trajectory, &row)));
  row.imu_rate_hz = scene.imu.has_value() ? scene.imu->rate_hz : options.imu_rate_hz_without_imu;
  const double gravity = scene.imu.has_value() ? scene.imu->gravity : options.gravity_without_imu;
  VISIM_ASSIGN_OR_RETURN(
      ConsistencyReport consistency,
      CheckImuConsistency(*trajectory, trajectory->valid_range(), row.imu_rate_hz,
                          options.consistency_window_s, gravity));
  VISIM_RETURN_IF_ERROR(WriteFileAtomically(dir + "/consistency.csv", ConsistencyCsv(consistency)));
  row.imu_windows = consistency.windows.size();
  row.imu_position_max_m = consistency.max_position_error_m;
  row.imu_position_rms_m = consistency.rms_position_error_m;
  row.imu_rotation_max_rad = consistency.max_rotation_error_rad;
  row.error_m = row.fit_poses > 0 ? row.fit_position_rmse_m : row.imu_position_max_m;
  return row;
}

std::string CsvTable(const std::vector<ReportRow>& rows) {
  std::string csv =
      "setting,imu_rate_hz,fit_poses,fit_position_rmse_m,fit_position_max_m,"
      "fit_rotation_rmse_rad,fit_rotation_max_rad,imu_windows,imu_position_max_m,"
      "imu_position_rms_m,imu_rotation_max_rad,time_trajectory_s,time_imu_s,time_map_s,"
      "time_cameras_s,time_output_s,time_total_s,error_m,pareto\n";
  for (const ReportRow& r : rows) {
    const bool fit = r.fit_poses > 0;
    absl::StrAppend(
        &csv, r.setting, ",", Exact(r.imu_rate_hz), ",", r.fit_poses, ",",
        fit ? Exact(r.fit_position_rmse_m) : "", ",", fit ? Exact(r.fit_position_max_m) : "", ",",
        fit ? Exact(r.fit_rotation_rmse_rad) : "", ",", fit ? Exact(r.fit_rotation_max_rad) : "",
        ",", r.imu_windows, ",", Exact(r.imu_position_max_m), ",", Exact(r.imu_position_rms_m), ",",
        Exact(r.imu_rotation_max_rad), ",");
    absl::StrAppend(&csv, Exact(r.time_trajectory_s), ",", Exact(r.time_imu_s), ",",
                    Exact(r.time_map_s), ",", Exact(r.time_cameras_s), ",", Exact(r.time_output_s),
                    ",", Exact(r.time_total_s), ",", Exact(r.error_m), ",", r.pareto ? 1 : 0, "\n");
  }
  return csv;
}

std::string MarkdownTable(const ReportOptions& options, const std::vector<ReportRow>& rows) {
  std::string md = absl::StrCat(
      "# Error against run time\n\n", "Scene: `", options.scene.value("name", std::string("scene")),
      "`, ", rows.size(),
      " settings. Fit: the trajectory against its recorded poses (RMSE / max). ",
      "IMU: the noise-free IMU integrated over ", options.consistency_window_s,
      " s windows from the true state (RK4), max end-pose error. Times in seconds, from the "
      "run summary. Error = fit position RMSE, or the IMU position error without recorded "
      "poses. Pareto: no other setting is both faster and more accurate.\n\n");
  md +=
      "| setting | IMU Hz | fit pos RMSE [m] | fit pos max [m] | fit rot RMSE [rad] | "
      "fit rot max [rad] | IMU pos max [m] | IMU rot max [rad] | trajectory [s] | imu [s] | "
      "map [s] | cameras [s] | output [s] | total [s] | Pareto |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ReportRow& r : rows) {
    const bool fit = r.fit_poses > 0;
    md += absl::StrCat("| ", r.setting, " | ", Short(r.imu_rate_hz), " | ",
                       fit ? Short(r.fit_position_rmse_m) : "-", " | ",
                       fit ? Short(r.fit_position_max_m) : "-", " | ",
                       fit ? Short(r.fit_rotation_rmse_rad) : "-", " | ",
                       fit ? Short(r.fit_rotation_max_rad) : "-", " | ",
                       Short(r.imu_position_max_m), " | ", Short(r.imu_rotation_max_rad), " | ");
    md += absl::StrCat(Short(r.time_trajectory_s), " | ", Short(r.time_imu_s), " | ",
                       Short(r.time_map_s), " | ", Short(r.time_cameras_s), " | ",
                       Short(r.time_output_s), " | ", Short(r.time_total_s), " | ",
                       r.pareto ? "yes" : "", " |\n");
  }
  md += "\n![error against run time](error_vs_runtime.png)\n\n";
  md += "![error over trajectory time](error_over_time.png)\n";
  return md;
}

absl::Status MakePlots(const ReportOptions& options) {
  absl::StatusOr<std::string> python = FindPlottingPython(options.python);
  if (!python.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat("the tables are written, but no plots: ", python.status().message()));
  }
  absl::StatusOr<int> code = RunCommand({*python, options.plot_script, "--dir", options.out_dir});
  if (!code.ok()) return code.status();
  if (*code != 0) {
    return absl::FailedPreconditionError(
        absl::StrCat("the tables are written, but the plot script exited with ", *code));
  }
  return absl::OkStatus();
}

}  // namespace

std::vector<bool> ParetoFront(const std::vector<double>& time, const std::vector<double>& error) {
  std::vector<bool> front(time.size(), true);
  for (size_t i = 0; i < time.size(); ++i) {
    for (size_t j = 0; j < time.size() && front[i]; ++j) {
      const bool no_worse = time[j] <= time[i] && error[j] <= error[i];
      const bool better = time[j] < time[i] || error[j] < error[i];
      if (j != i && no_worse && better) front[i] = false;
    }
  }
  return front;
}

absl::StatusOr<std::vector<ReportRow>> RunReport(const ReportOptions& options) {
  if (options.sweep.empty()) return absl::InvalidArgumentError("the report needs a sweep");
  VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(options.out_dir));
  // Every setting must read before any runs, so a typo in the last one costs no run time.
  std::vector<std::string> errors;
  for (const SweepSetting& setting : options.sweep) {
    absl::StatusOr<SceneParams> scene = ReadScene(
        ApplyMergePatch(options.scene, setting.patch),
        absl::StrCat(options.source, " with sweep setting ", setting.name), options.base_dir);
    if (!scene.ok()) errors.push_back(std::string(scene.status().message()));
  }
  if (!errors.empty()) return absl::InvalidArgumentError(absl::StrJoin(errors, "\n"));

  std::vector<ReportRow> rows;
  for (const SweepSetting& setting : options.sweep) {
    VISIM_ASSIGN_OR_RETURN(ReportRow row, MeasureSetting(options, setting));
    rows.push_back(std::move(row));
  }
  std::vector<double> time, error;
  for (const ReportRow& r : rows) {
    time.push_back(r.time_total_s);
    error.push_back(r.error_m);
  }
  const std::vector<bool> front = ParetoFront(time, error);
  for (size_t i = 0; i < rows.size(); ++i) rows[i].pareto = front[i];

  VISIM_RETURN_IF_ERROR(WriteFileAtomically(options.out_dir + "/report.csv", CsvTable(rows)));
  VISIM_RETURN_IF_ERROR(
      WriteFileAtomically(options.out_dir + "/report.md", MarkdownTable(options, rows)));
  if (!options.plot_script.empty()) VISIM_RETURN_IF_ERROR(MakePlots(options));
  return rows;
}

}  // namespace visim::batch
