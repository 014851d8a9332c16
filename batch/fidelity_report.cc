#include "batch/fidelity_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "base/json_file.h"
#include "base/status_macros.h"
#include "batch/dataset_csv.h"
#include "batch/dead_reckoning.h"
#include "batch/number_format.h"
#include "io/atomic_file.h"
#include "io/subprocess.h"
#include "sim/run.h"
#include "sim/run_budget.h"
#include "sim/scene.h"
#include "sim/simulator.h"
#include "trajectory/decimal_time.h"
#include "trajectory/lie.h"

namespace visim::batch {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// The time every series of every setting counts from, so that their curves line up: the input's
// first pose (a reference case's motion starts there at t = 0), or where an analytic trajectory
// begins. The settings' spans begin where each one's start rule puts it, tens of ms apart.
TimeNs SeriesOrigin(const Trajectory& trajectory) {
  const absl::Span<const StampedPose> poses = trajectory.SourcePoses();
  return poses.empty() ? trajectory.valid_range().begin : poses.front().t;
}

// The fit error series at every source pose inside the simulated span (and the valid range), in
// seconds since SeriesOrigin, as the run's other series, and its aggregates.
std::string FitErrors(const Trajectory& trajectory, const TimeRange& simulated, ReportRow* row) {
  std::string csv = "t_s,position_error_m,rotation_error_deg\n";
  const absl::Span<const StampedPose> poses = trajectory.SourcePoses();
  const TimeNs t0 = SeriesOrigin(trajectory);
  double sum_p2 = 0.0, sum_r2 = 0.0;
  Kinematics k;
  for (const StampedPose& pose : poses) {
    if (!simulated.Contains(pose.t) || !trajectory.Evaluate(pose.t, Derivatives::kPose, &k)) {
      continue;
    }
    const double ep = (k.p_GI - pose.p_GI).norm();
    const double er = kRadToDeg * RotationAngleBetween(k.R_GI, pose.q_GI.toRotationMatrix());
    absl::StrAppend(&csv, FormatDecimalSeconds(pose.t - t0), ",", ExactNumber(ep), ",",
                    ExactNumber(er), "\n");
    ++row->fit_poses;
    sum_p2 += ep * ep;
    sum_r2 += er * er;
    row->fit_position_max_m = std::max(row->fit_position_max_m, ep);
    row->fit_rotation_max_deg = std::max(row->fit_rotation_max_deg, er);
  }
  if (row->fit_poses > 0) {
    row->fit_position_rmse_m = std::sqrt(sum_p2 / row->fit_poses);
    row->fit_rotation_rmse_deg = std::sqrt(sum_r2 / row->fit_poses);
  }
  return csv;
}

std::string KnotSpacing(const SceneParams& scene) {
  const nlohmann::json& config = scene.trajectory.config;
  if (!config.contains("knot_spacing_s")) return "-";
  const nlohmann::json& k = config["knot_spacing_s"];
  return k.is_number() ? ShortNumber(k.get<double>()) : k.dump();
}

// What the run's summary.json says about the trajectory it simulated: the span, the knot spacing
// used and the dynamics limits exceeded.
absl::Status ReadTrajectoryChecks(const std::string& run_dir, TimeRange* simulated,
                                  ReportRow* row) {
  VISIM_ASSIGN_OR_RETURN(const nlohmann::json summary, ReadJsonFile(run_dir + "/summary.json"));
  if (!summary.contains("start_ns") || !summary["start_ns"].is_number_integer() ||
      !summary.contains("end_ns") || !summary["end_ns"].is_number_integer()) {
    return absl::InternalError(absl::StrCat(run_dir, "/summary.json: no start_ns and end_ns"));
  }
  *simulated = {summary["start_ns"].get<TimeNs>(), summary["end_ns"].get<TimeNs>()};
  const nlohmann::json build = summary.value("trajectory_build", nlohmann::json::object());
  if (build.contains("knot_spacing_s") && build["knot_spacing_s"].is_number()) {
    row->knot_spacing_used_s = build["knot_spacing_s"].get<double>();
  }
  const nlohmann::json peaks = summary.value("feasibility", nlohmann::json::object())
                                   .value("peaks", nlohmann::json::object());
  for (const auto& [quantity, peak] : peaks.items()) {
    if (peak.value("samples_over", int64_t{0}) > 0) row->over_limits.push_back(quantity);
  }
  return absl::OkStatus();
}

// The scene the report runs and reads back: `scene` without noise (NoiseFreeScene), and with an
// `euroc` output that writes the IMU file, the features with their true pixels, the map and the
// ground truth at every IMU sample with all its columns, whatever the setting's own `euroc` output
// asks: the truth errors and the dead reckoning pair each IMU sample with its ground-truth row and
// biases. A scene without a `euroc` output gets one.
nlohmann::json ScoredScene(const nlohmann::json& scene) {
  nlohmann::json out = NoiseFreeScene(scene);
  // Absent, the outputs are the defaults, which include the whole euroc folder; not an array,
  // ReadScene says so.
  if (!out.is_object() || !out.contains("outputs") || !out["outputs"].is_array()) return out;
  bool euroc = false;
  for (nlohmann::json& output : out["outputs"]) {
    if (!output.is_object() || output.value("type", "") != "euroc") continue;
    euroc = true;
    for (const char* file : {"imu", "groundtruth", "features", "map"}) output[file] = true;
    output["groundtruth_rate_hz"] = 0;
    output["groundtruth_columns"] = "all";
    output["true_pixels"] = true;  // the pixel errors are the true pixels' (truth_error.h)
  }
  if (!euroc) out["outputs"].push_back({{"type", "euroc"}});
  return out;
}

// The noise-free run, read back: truth errors and dead reckoning.
absl::Status ScoreWrittenRun(const ReportOptions& options, const SceneParams& scene,
                             const std::string& run_dir, const std::string& dir, TimeNs t0,
                             ReportRow* row) {
  if (options.truth != nullptr) {
    VISIM_ASSIGN_OR_RETURN(TruthErrors truth,
                           CompareRunWithTruth(run_dir, scene, *options.truth, t0));
    VISIM_RETURN_IF_ERROR(WriteFileAtomically(dir + "/truth_errors.csv", truth.series_csv));
    truth.series_csv.clear();
    row->truth = std::move(truth);
  }
  if (!scene.imu.has_value()) return absl::OkStatus();
  VISIM_ASSIGN_OR_RETURN(std::vector<ImuRecord> imu, ReadImuCsv(run_dir + "/mav0/imu0/data.csv"));
  VISIM_ASSIGN_OR_RETURN(
      std::vector<GroundTruthRecord> gt,
      ReadGroundTruthCsv(run_dir + "/mav0/state_groundtruth_estimate0/data.csv"));
  for (double window_s : options.dead_reckoning_windows_s) {
    VISIM_ASSIGN_OR_RETURN(DeadReckoning reckoned,
                           DeadReckon(imu, gt, window_s, scene.imu->gravity));
    VISIM_RETURN_IF_ERROR(WriteFileAtomically(
        absl::StrCat(dir, "/dead_reckoning_", window_s, "s.csv"), DeadReckoningCsv(reckoned, t0)));
    row->dead_reckoning.push_back(
        {window_s, reckoned.position_m, reckoned.rotation_deg, reckoned.velocity_m_s});
  }
  return absl::OkStatus();
}

// The stages the engine times itself (sim/run.h "time_s": wall, and "<stage>_cpu").
constexpr const char* kEngineStages[] = {"trajectory", "imu", "map", "cameras", "output"};

absl::Status TimeRuns(const ReportOptions& options, const SceneParams& scene,
                      const std::string& dir, ReportRow* row) {
  std::vector<CpuWall> build, run, run_output;
  std::map<std::string, std::vector<CpuWall>> engine;  // the engine's own stage clocks
  const std::string scratch = dir + "/.timing_run";
  // One untimed run first: the first run of a setting pays for page faults, file-system
  // caches and lazily loaded code, which would otherwise dominate a short run's time.
  RunOptions warm_up;
  warm_up.out_dir = scratch;
  VISIM_RETURN_IF_ERROR(RunScene(scene, warm_up).status());
  for (int r = 0; r < std::max(1, options.repeat); ++r) {
    {
      const Stopwatch timer(Stopwatch::Cpu::kProcess);
      VISIM_ASSIGN_OR_RETURN(std::unique_ptr<Trajectory> trajectory,
                             scene.trajectory.Create("trajectory"));
      build.push_back(timer.Elapsed());
    }
    // Alternating with and without output spreads a change of machine load over both.
    {
      const Stopwatch timer(Stopwatch::Cpu::kProcess);
      VISIM_RETURN_IF_ERROR(RunScene(scene, RunOptions{}).status());
      run.push_back(timer.Elapsed());
    }
    {
      RunOptions with_output;
      with_output.out_dir = scratch;
      const Stopwatch timer(Stopwatch::Cpu::kProcess);
      VISIM_ASSIGN_OR_RETURN(RunSummary summary, RunScene(scene, with_output));
      run_output.push_back(timer.Elapsed());
      for (const char* stage : kEngineStages) {
        const nlohmann::json& times = summary.json["time_s"];
        const std::string cpu = absl::StrCat(stage, "_cpu");
        if (times.contains(stage) && times[stage].is_number() && times.contains(cpu)) {
          engine[stage].push_back({times[cpu].get<double>(), times[stage].get<double>()});
        }
      }
    }
  }
  std::error_code ignored;
  std::filesystem::remove_all(scratch, ignored);
  row->time_trajectory = Summarize(build);
  row->time_run = Summarize(run);
  row->time_run_with_output = Summarize(run_output);
  for (const auto& [stage, times] : engine) {
    row->engine_stage_time[stage] = Summarize(times);
  }
  return absl::OkStatus();
}

absl::Status MeasureSetting(const ReportOptions& options, const SweepSetting& setting,
                            const std::string& where, ReportRow* row) {
  const nlohmann::json patched = ApplyMergePatch(options.scene, setting.patch);
  VISIM_ASSIGN_OR_RETURN(SceneParams scene, ReadScene(patched, where, options.base_dir));
  const std::string dir = absl::StrCat(options.out_dir, "/", setting.name);
  VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(dir));
  row->trajectory_type = scene.trajectory.type();
  row->knot_spacing = KnotSpacing(scene);
  row->has_imu = scene.imu.has_value();
  row->imu_rate_hz =
      scene.imu.has_value() ? scene.imu->rate_hz : options.dynamics_rate_hz_without_imu;
  const double gravity = scene.imu.has_value() ? scene.imu->gravity : options.gravity_without_imu;

  VISIM_ASSIGN_OR_RETURN(std::unique_ptr<Trajectory> trajectory,
                         scene.trajectory.Create("trajectory"));

  // Scored: the same scene without sensor noise, written and read back.
  VISIM_ASSIGN_OR_RETURN(SceneParams noise_free,
                         ReadScene(ScoredScene(patched), where, options.base_dir));
  const std::string run_dir = dir + (options.write_datasets ? "/run" : "/.scored_run");
  RunOptions run_options;
  run_options.out_dir = run_dir;
  VISIM_RETURN_IF_ERROR(RunScene(noise_free, run_options).status());
  TimeRange simulated;
  VISIM_RETURN_IF_ERROR(ReadTrajectoryChecks(run_dir, &simulated, row));
  // The fit and the dynamics over the span the run simulated (a scene cut by duration_s is
  // scored on what it simulates, not on the whole pose file).
  VISIM_RETURN_IF_ERROR(
      WriteFileAtomically(dir + "/fit_errors.csv", FitErrors(*trajectory, simulated, row)));
  VISIM_ASSIGN_OR_RETURN(SplineDynamics dynamics,
                         AnalyzeDynamics(*trajectory, row->imu_rate_hz, gravity,
                                         options.high_frequency_hz, simulated));
  row->dynamics = dynamics;
  VISIM_RETURN_IF_ERROR(
      ScoreWrittenRun(options, scene, run_dir, dir, SeriesOrigin(*trajectory), row));
  if (!options.write_datasets) std::filesystem::remove_all(run_dir);

  return TimeRuns(options, scene, dir, row);
}

// The ranking error of a row and its name; nullopt when the row lacks that measurement.
std::optional<std::pair<std::string, double>> RankingError(const ReportRow& r, RankBy by) {
  const bool truth = r.truth.has_value();
  switch (by) {
    case RankBy::kAuto:
      if (truth) return RankingError(r, RankBy::kAccelRmse);
      if (r.fit_poses > 0) return RankingError(r, RankBy::kFitPositionRmse);
      return RankingError(r, RankBy::kDeadReckoningPosition);
    case RankBy::kAccelRmse:
      if (!truth) return std::nullopt;
      return std::make_pair("accel RMSE vs truth [m/s^2]", r.truth->accel_m_s2.rmse);
    case RankBy::kGyroRmse:
      if (!truth) return std::nullopt;
      return std::make_pair("gyro RMSE vs truth [rad/s]", r.truth->gyro_rad_s.rmse);
    case RankBy::kPositionRmse:
      if (!truth) return std::nullopt;
      return std::make_pair("position RMSE vs truth [m]", r.truth->position_m.rmse);
    case RankBy::kPixelRmse:
      if (!truth || r.truth->pixel_px.count == 0) return std::nullopt;
      return std::make_pair("true-projection RMSE vs truth [px]", r.truth->pixel_px.rmse);
    case RankBy::kFitPositionRmse:
      if (r.fit_poses == 0) return std::nullopt;
      return std::make_pair("fit position RMSE [m]", r.fit_position_rmse_m);
    case RankBy::kJerkP99:
      if (!r.dynamics.has_value()) return std::nullopt;
      return std::make_pair("p99 jerk [m/s^3]", r.dynamics->jerk_m_s3.p99);
    case RankBy::kDeadReckoningPosition:
      if (r.dead_reckoning.empty() || r.dead_reckoning[0].position_m.count == 0) {
        return std::nullopt;
      }
      return std::make_pair(
          absl::StrCat("dead-reckoning position RMS over ", r.dead_reckoning[0].window_s, " s [m]"),
          r.dead_reckoning[0].position_m.rmse);
  }
  return std::nullopt;
}

// Every numeric column of a row, in table order; nullopt where a row has no value.
using Columns = std::vector<std::pair<std::string, std::optional<double>>>;

void AddStats(const std::string& name, const std::optional<ErrorStats>& s, Columns* out) {
  const bool has = s.has_value() && s->count > 0;
  out->push_back({name + "_rmse", has ? std::optional<double>(s->rmse) : std::nullopt});
  out->push_back({name + "_p99", has ? std::optional<double>(s->p99) : std::nullopt});
  out->push_back({name + "_max", has ? std::optional<double>(s->max) : std::nullopt});
}

void AddTime(const std::string& name, const RepeatedTime& t, bool has, Columns* out) {
  auto v = [has](double x) { return has ? std::optional<double>(x) : std::nullopt; };
  out->push_back({name + "_cpu_min_s", v(t.cpu_min_s)});
  out->push_back({name + "_cpu_median_s", v(t.cpu_median_s)});
  out->push_back({name + "_cpu_max_s", v(t.cpu_max_s)});
  out->push_back({name + "_wall_min_s", v(t.wall_min_s)});
  out->push_back({name + "_wall_median_s", v(t.wall_median_s)});
}

// The ratio of an error to the configured noise per sample.
std::optional<double> Ratio(const std::optional<TruthErrors>& t,
                            const std::function<double(const TruthErrors&)>& error,
                            const std::function<double(const TruthErrors&)>& noise) {
  if (!t.has_value() || !(noise(*t) > 0.0)) return std::nullopt;
  return error(*t) / noise(*t);
}

Columns NumericColumns(const ReportRow& r, const std::vector<double>& windows) {
  Columns c;
  const bool ok = !r.failed;
  auto opt = [ok](bool has, double v) {
    return ok && has ? std::optional<double>(v) : std::nullopt;
  };
  c.push_back({"imu_rate_hz", opt(r.has_imu, r.imu_rate_hz)});
  auto truth_stats = [&](const std::function<ErrorStats(const TruthErrors&)>& f) {
    return r.truth.has_value() ? std::optional<ErrorStats>(f(*r.truth)) : std::nullopt;
  };
  AddStats("gyro_error_rad_s", truth_stats([](const TruthErrors& t) { return t.gyro_rad_s; }), &c);
  AddStats("accel_error_m_s2", truth_stats([](const TruthErrors& t) { return t.accel_m_s2; }), &c);
  AddStats("position_error_m", truth_stats([](const TruthErrors& t) { return t.position_m; }), &c);
  AddStats("rotation_error_deg", truth_stats([](const TruthErrors& t) { return t.rotation_deg; }),
           &c);
  AddStats("pixel_error_px", truth_stats([](const TruthErrors& t) { return t.pixel_px; }), &c);
  c.push_back({"gyro_noise_per_sample_rad_s", r.truth.has_value()
                                                  ? std::optional<double>(r.truth->gyro_noise_rad_s)
                                                  : std::nullopt});
  c.push_back({"accel_noise_per_sample_m_s2", r.truth.has_value()
                                                  ? std::optional<double>(r.truth->accel_noise_m_s2)
                                                  : std::nullopt});
  c.push_back({"pixel_noise_px", r.truth.has_value()
                                     ? std::optional<double>(r.truth->pixel_noise_px)
                                     : std::nullopt});
  for (const char* stat : {"rmse", "p99", "max"}) {
    auto pick = [stat](const ErrorStats& s) {
      return std::string(stat) == "rmse" ? s.rmse : std::string(stat) == "p99" ? s.p99 : s.max;
    };
    c.push_back({absl::StrCat("gyro_error_", stat, "_in_noise"),
                 Ratio(
                     r.truth, [&](const TruthErrors& t) { return pick(t.gyro_rad_s); },
                     [](const TruthErrors& t) { return t.gyro_noise_rad_s; })});
    c.push_back({absl::StrCat("accel_error_", stat, "_in_noise"),
                 Ratio(
                     r.truth, [&](const TruthErrors& t) { return pick(t.accel_m_s2); },
                     [](const TruthErrors& t) { return t.accel_noise_m_s2; })});
    c.push_back({absl::StrCat("pixel_error_", stat, "_in_noise"),
                 r.truth.has_value() && r.truth->pixel_px.count > 0
                     ? Ratio(
                           r.truth, [&](const TruthErrors& t) { return pick(t.pixel_px); },
                           [](const TruthErrors& t) { return t.pixel_noise_px; })
                     : std::nullopt});
  }
  const bool fit = r.fit_poses > 0;
  c.push_back({"fit_poses", opt(true, static_cast<double>(r.fit_poses))});
  c.push_back({"fit_position_rmse_m", opt(fit, r.fit_position_rmse_m)});
  c.push_back({"fit_position_max_m", opt(fit, r.fit_position_max_m)});
  c.push_back({"fit_rotation_rmse_deg", opt(fit, r.fit_rotation_rmse_deg)});
  c.push_back({"fit_rotation_max_deg", opt(fit, r.fit_rotation_max_deg)});
  const bool dyn = r.dynamics.has_value();
  auto dynamics = [&](const std::function<ErrorStats(const SplineDynamics&)>& f) {
    return dyn ? std::optional<ErrorStats>(f(*r.dynamics)) : std::nullopt;
  };
  AddStats("angular_rate_rad_s",
           dynamics([](const SplineDynamics& d) { return d.angular_rate_rad_s; }), &c);
  AddStats("acceleration_m_s2",
           dynamics([](const SplineDynamics& d) { return d.acceleration_m_s2; }), &c);
  AddStats("jerk_m_s3", dynamics([](const SplineDynamics& d) { return d.jerk_m_s3; }), &c);
  c.push_back({"accel_power_above_share", opt(dyn, dyn ? r.dynamics->accel_power_above_share : 0)});
  for (double w : windows) {
    const DeadReckoningSummary* found = nullptr;
    for (const DeadReckoningSummary& d : r.dead_reckoning) {
      if (d.window_s == w) found = &d;
    }
    const bool has = found != nullptr && found->position_m.count > 0;
    const std::string prefix = absl::StrCat("dead_reckoning_", w, "s_");
    c.push_back({prefix + "windows",
                 opt(found != nullptr, found ? static_cast<double>(found->position_m.count) : 0)});
    c.push_back({prefix + "position_rms_m", opt(has, has ? found->position_m.rmse : 0)});
    c.push_back({prefix + "position_max_m", opt(has, has ? found->position_m.max : 0)});
    c.push_back({prefix + "rotation_max_deg", opt(has, has ? found->rotation_deg.max : 0)});
    c.push_back({prefix + "velocity_max_m_s", opt(has, has ? found->velocity_m_s.max : 0)});
  }
  AddTime("time_trajectory", r.time_trajectory, ok, &c);
  AddTime("time_run", r.time_run, ok, &c);
  AddTime("time_run_with_output", r.time_run_with_output, ok, &c);
  for (const char* stage : kEngineStages) {
    const auto it = r.engine_stage_time.find(stage);
    const bool has = it != r.engine_stage_time.end();
    c.push_back({absl::StrCat("engine_", stage, "_wall_median_s"),
                 opt(has, has ? it->second.wall_median_s : 0.0)});
    c.push_back({absl::StrCat("engine_", stage, "_cpu_median_s"),
                 opt(has, has ? it->second.cpu_median_s : 0.0)});
  }
  c.push_back({"time_output_cpu_median_s",
               opt(true, r.time_run_with_output.cpu_median_s - r.time_run.cpu_median_s)});
  c.push_back({"repeats", opt(true, r.time_run.repeats)});
  c.push_back({"knot_spacing_used_s", r.knot_spacing_used_s});
  c.push_back({"error", opt(!r.error_name.empty(), r.error)});
  return c;
}

std::optional<double> Find(const Columns& c, const std::string& name) {
  for (const auto& [n, v] : c) {
    if (n == name) return v;
  }
  return std::nullopt;
}

// A CSV cell without separators (the message of a failed setting).
std::string CsvText(const std::string& text) {
  return absl::StrReplaceAll(text, {{",", ";"}, {"\n", " "}, {"\r", " "}});
}

std::string Cell(const std::optional<double>& v) { return v.has_value() ? ShortNumber(*v) : "-"; }

// "value (ratio sigma)".
std::string WithRatio(const Columns& c, const std::string& value, const std::string& ratio) {
  const std::optional<double> v = Find(c, value), q = Find(c, ratio);
  if (!v.has_value()) return "-";
  if (!q.has_value()) return ShortNumber(*v);
  return absl::StrCat(ShortNumber(*v), " (", ShortNumber(*q), "σ)");
}

}  // namespace

absl::Status MakeReportPlots(const ReportOptions& options) {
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

namespace {

const std::vector<std::pair<std::string, RankBy>>& RankByNames() {
  static const auto* names = new std::vector<std::pair<std::string, RankBy>>{
      {"auto", RankBy::kAuto},
      {"accel_rmse", RankBy::kAccelRmse},
      {"gyro_rmse", RankBy::kGyroRmse},
      {"position_rmse", RankBy::kPositionRmse},
      {"pixel_rmse", RankBy::kPixelRmse},
      {"fit_position_rmse", RankBy::kFitPositionRmse},
      {"jerk_p99", RankBy::kJerkP99},
      {"dead_reckoning_position", RankBy::kDeadReckoningPosition}};
  return *names;
}

std::string RankByName(RankBy by) {
  for (const auto& [name, value] : RankByNames()) {
    if (value == by) return name;
  }
  return "?";
}

}  // namespace

absl::StatusOr<RankBy> ParseRankBy(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& [n, v] : RankByNames()) {
    if (n == name) return v;
    names.push_back(n);
  }
  return absl::InvalidArgumentError(absl::StrCat("unknown ranking error \"", name,
                                                 "\" (one of: ", absl::StrJoin(names, ", "), ")"));
}

std::vector<bool> ParetoFront(const std::vector<TimeSpread>& time, const std::vector<double>& error,
                              double time_tolerance) {
  const double f = 1.0 + time_tolerance;
  // a's time is better than b's: faster beyond the tolerance and beyond the repeats' spread.
  auto faster = [f](const TimeSpread& a, const TimeSpread& b) {
    return a.median * f < b.median && a.max < b.min;
  };
  std::vector<bool> front(time.size(), true);
  for (size_t i = 0; i < time.size(); ++i) {
    for (size_t j = 0; j < time.size() && front[i]; ++j) {
      const bool no_worse = !faster(time[i], time[j]) && error[j] <= error[i];
      const bool better = faster(time[j], time[i]) || error[j] < error[i];
      if (j != i && no_worse && better) front[i] = false;
    }
  }
  return front;
}

std::vector<bool> ParetoFront(const std::vector<double>& time, const std::vector<double>& error,
                              double time_tolerance) {
  std::vector<TimeSpread> spread;
  for (double t : time) spread.push_back({t, t, t});
  return ParetoFront(spread, error, time_tolerance);
}

std::string ReportCsv(const std::vector<ReportRow>& rows,
                      const std::vector<std::pair<std::string, std::string>>& lead) {
  if (rows.empty()) return "";
  const std::vector<double> windows = [&] {
    std::vector<double> w;
    for (const ReportRow& r : rows) {
      for (const DeadReckoningSummary& d : r.dead_reckoning) {
        if (std::find(w.begin(), w.end(), d.window_s) == w.end()) w.push_back(d.window_s);
      }
    }
    return w;
  }();
  std::string csv;
  for (const auto& [name, value] : lead) absl::StrAppend(&csv, name, ",");
  absl::StrAppend(&csv, "setting,status,trajectory_type,knot_spacing_s");
  for (const auto& [name, value] : NumericColumns(rows[0], windows))
    absl::StrAppend(&csv, ",", name);
  absl::StrAppend(&csv, ",error_name,pareto,over_limits,message\n");
  for (const ReportRow& r : rows) {
    for (const auto& [name, value] : lead) absl::StrAppend(&csv, value, ",");
    absl::StrAppend(&csv, r.setting, ",", r.failed ? "failed" : "ok", ",", r.trajectory_type, ",",
                    r.knot_spacing == "-" ? "" : r.knot_spacing);
    for (const auto& [name, value] : NumericColumns(r, windows)) {
      absl::StrAppend(&csv, ",", value.has_value() ? ExactNumber(*value) : "");
    }
    absl::StrAppend(&csv, ",", r.error_name, ",", r.pareto ? 1 : 0, ",",
                    absl::StrJoin(r.over_limits, ";"), ",", CsvText(r.message), "\n");
  }
  return csv;
}

// The configured knot spacing, and the one used where they differ ("auto", the floor); the one
// used alone where none was configured (the default).
std::string KnotCell(const ReportRow& r) {
  if (!r.knot_spacing_used_s.has_value()) return r.knot_spacing;
  if (r.knot_spacing == "-") return ShortNumber(*r.knot_spacing_used_s);
  const std::string used = ShortNumber(*r.knot_spacing_used_s);
  return used == r.knot_spacing ? used : absl::StrCat(r.knot_spacing, " → ", used);
}

std::string ReportMarkdownTable(const std::vector<ReportRow>& rows, bool with_truth,
                                const ReportOptions& options) {
  const std::vector<double>& windows = options.dead_reckoning_windows_s;
  std::vector<std::string> header = {"#", "setting", "knots [s]", "IMU Hz"};
  if (with_truth) {
    for (const char* h : {"gyro RMSE [rad/s]", "accel RMSE [m/s²]", "accel p99 [m/s²]",
                          "accel max [m/s²]", "pos RMSE [m]", "rot RMSE [deg]", "px RMSE"}) {
      header.push_back(h);
    }
  } else {
    for (const char* h : {"fit pos RMSE [m]", "fit rot RMSE [deg]", "ang rate peak / p99 [rad/s]",
                          "accel peak / p99 [m/s²]", "jerk peak / p99 [m/s³]"}) {
      header.push_back(h);
    }
    header.push_back(absl::StrCat("accel power > ", options.high_frequency_hz, " Hz"));
  }
  for (double w : windows) header.push_back(absl::StrCat("DR ", w, " s pos RMS [m]"));
  for (const char* h :
       {"CPU med [s]", "CPU med, no output [s]", "wall med [s]", "Pareto", "status"}) {
    header.push_back(h);
  }
  std::string md = absl::StrCat("| ", absl::StrJoin(header, " | "), " |\n|");
  for (size_t i = 0; i < header.size(); ++i) md += "---|";
  md += "\n";
  std::string failures;
  for (size_t i = 0; i < rows.size(); ++i) {
    const ReportRow& r = rows[i];
    const Columns c = NumericColumns(r, windows);
    std::vector<std::string> cells = {absl::StrCat(i + 1), r.setting, KnotCell(r),
                                      r.failed || !r.has_imu ? "-" : absl::StrCat(r.imu_rate_hz)};
    if (with_truth) {
      cells.push_back(WithRatio(c, "gyro_error_rad_s_rmse", "gyro_error_rmse_in_noise"));
      cells.push_back(WithRatio(c, "accel_error_m_s2_rmse", "accel_error_rmse_in_noise"));
      cells.push_back(WithRatio(c, "accel_error_m_s2_p99", "accel_error_p99_in_noise"));
      cells.push_back(WithRatio(c, "accel_error_m_s2_max", "accel_error_max_in_noise"));
      cells.push_back(Cell(Find(c, "position_error_m_rmse")));
      cells.push_back(Cell(Find(c, "rotation_error_deg_rmse")));
      cells.push_back(WithRatio(c, "pixel_error_px_rmse", "pixel_error_rmse_in_noise"));
    } else {
      cells.push_back(Cell(Find(c, "fit_position_rmse_m")));
      cells.push_back(Cell(Find(c, "fit_rotation_rmse_deg")));
      for (const char* n : {"angular_rate_rad_s", "acceleration_m_s2", "jerk_m_s3"}) {
        cells.push_back(absl::StrCat(Cell(Find(c, absl::StrCat(n, "_max"))), " / ",
                                     Cell(Find(c, absl::StrCat(n, "_p99")))));
      }
      cells.push_back(Cell(Find(c, "accel_power_above_share")));
    }
    for (double w : windows) {
      cells.push_back(Cell(Find(c, absl::StrCat("dead_reckoning_", w, "s_position_rms_m"))));
    }
    cells.push_back(Cell(Find(c, "time_run_with_output_cpu_median_s")));
    cells.push_back(Cell(Find(c, "time_run_cpu_median_s")));
    cells.push_back(Cell(Find(c, "time_run_with_output_wall_median_s")));
    cells.push_back(r.pareto ? "yes" : "");
    cells.push_back(r.failed ? "FAILED"
                    : r.over_limits.empty()
                        ? "ok"
                        : absl::StrCat("over limits: ", absl::StrJoin(r.over_limits, ", ")));
    md += absl::StrCat("| ", absl::StrJoin(cells, " | "), " |\n");
    if (r.failed) absl::StrAppend(&failures, "- **", r.setting, "** failed: ", r.message, "\n");
  }
  if (!failures.empty()) absl::StrAppend(&md, "\n", failures);
  return md;
}

double EstimateReportOutput(const ReportOptions& options, const std::vector<SceneParams>& scenes) {
  RunEstimator estimator;
  double kept = 0.0, scratch = 0.0;
  for (const SceneParams& scene : scenes) {
    const absl::StatusOr<RunEstimate> run = estimator.Estimate(scene);
    if (!run.ok()) continue;  // the setting fails before it writes
    if (options.write_datasets) kept += run->output_bytes;
    scratch = std::max(scratch, run->output_bytes);
  }
  return kept + scratch;
}

absl::StatusOr<std::vector<ReportRow>> RunReport(const ReportOptions& options) {
  if (options.sweep.empty()) return absl::InvalidArgumentError("the report needs a sweep");
  std::vector<ReportRow> rows(options.sweep.size());
  std::optional<ProgressReporter> own_progress;
  ProgressReporter* progress = options.progress_reporter;
  if (progress == nullptr) {
    progress = &own_progress.emplace("report", static_cast<double>(options.sweep.size()),
                                     "settings", options.progress);
  }
  // Every setting is read before any runs, so config mistakes are all listed up front; they
  // fail their rows without costing run time.
  std::vector<SceneParams> scenes;
  for (size_t i = 0; i < options.sweep.size(); ++i) {
    const SweepSetting& setting = options.sweep[i];
    rows[i].setting = setting.name;
    const std::string where = absl::StrCat(options.source, " with sweep setting ", setting.name);
    absl::StatusOr<SceneParams> scene =
        ReadScene(ApplyMergePatch(options.scene, setting.patch), where, options.base_dir);
    if (!scene.ok()) {
      rows[i].failed = true;
      rows[i].message = std::string(scene.status().message());
      progress->Note(absl::StrCat("report: ", rows[i].message));
      progress->Advance();
      continue;
    }
    scenes.push_back(*std::move(scene));
  }
  const double output_bytes = EstimateReportOutput(options, scenes);
  const std::string what = absl::StrCat(
      "an upper estimate: ", options.write_datasets ? "every setting's dataset and " : "",
      "one run being timed");
  if (output_bytes > options.max_output_bytes) {
    return absl::InvalidArgumentError(
        absl::StrCat("the report would write about ", Gigabytes(output_bytes), " (", what,
                     "), over the limit of ", Gigabytes(options.max_output_bytes), ": ",
                     options.write_datasets ? "--nodatasets keeps only the scores; or " : "",
                     "fewer settings, a shorter duration_s or lower rates, or raise the limit "
                     "(--max_output_gb)"));
  }
  if (const double free_bytes = FreeBytesAt(options.out_dir);
      free_bytes >= 0 && output_bytes > free_bytes) {
    progress->Note(absl::StrCat("report: warning: the report may write up to ",
                                Gigabytes(output_bytes), " (", what, "), and ", options.out_dir,
                                " has ", Gigabytes(free_bytes), " free"));
  }
  VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(options.out_dir));
  for (size_t i = 0; i < options.sweep.size(); ++i) {
    ReportRow& row = rows[i];
    if (row.failed) continue;
    const std::string where = absl::StrCat(options.source, " with sweep setting ", row.setting);
    const absl::Status measured = MeasureSetting(options, options.sweep[i], where, &row);
    if (!measured.ok()) {
      const std::string setting = row.setting;
      row = ReportRow();
      row.setting = setting;
      row.failed = true;
      row.message = std::string(measured.message());
      progress->Note(absl::StrCat("report: setting ", setting, " failed: ", row.message));
    }
    progress->Advance();
  }
  own_progress.reset();  // ends the bar's line before the report's own messages
  std::vector<TimeSpread> time;
  std::vector<double> error;
  std::vector<size_t> ranked;
  std::vector<std::string> unranked;  // ok, but without the ranking error
  for (size_t i = 0; i < rows.size(); ++i) {
    ReportRow& r = rows[i];
    if (r.failed) continue;
    const auto e = RankingError(r, options.rank_by);
    if (!e.has_value()) {
      unranked.push_back(r.setting);
      continue;
    }
    r.error_name = e->first;
    r.error = e->second;
    ranked.push_back(i);
    const RepeatedTime& t = r.time_run_with_output;
    time.push_back({t.cpu_median_s, t.cpu_min_s, t.cpu_max_s});
    error.push_back(r.error);
  }
  const std::vector<bool> front = ParetoFront(time, error, options.pareto_time_tolerance);
  for (size_t k = 0; k < ranked.size(); ++k) rows[ranked[k]].pareto = front[k];
  // A setting without the ranking error (no truth to rank by, no dead-reckoning window as long as
  // the run) is in the tables but not on the plot or the front: say so, or it looks like a bug.
  std::string unranked_note;
  if (!unranked.empty()) {
    unranked_note = absl::StrCat(
        "not ranked, for want of the ranking error (--rank_by=", RankByName(options.rank_by),
        "): ", absl::StrJoin(unranked, ", "),
        options.rank_by == RankBy::kDeadReckoningPosition
            ? " (a run shorter than the first dead-reckoning window, --windows_s, has none)"
            : "");
    progress->Note(absl::StrCat("report: warning: ", unranked_note));
  }

  for (const ReportRow& r : rows) {
    if (!r.failed) continue;
    const std::string dir = absl::StrCat(options.out_dir, "/", r.setting);
    VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(dir));
    VISIM_RETURN_IF_ERROR(WriteFileAtomically(dir + "/error.txt", r.message + "\n"));
  }
  VISIM_RETURN_IF_ERROR(WriteFileAtomically(options.out_dir + "/report.csv", ReportCsv(rows)));
  const bool with_truth = options.truth != nullptr;
  const std::string title =
      options.title.empty() ? options.scene.value("name", std::string("scene")) : options.title;
  std::string md = absl::StrCat("# Fidelity against run time: ", title, "\n\n");
  absl::StrAppend(&md, ReportMarkdownTable(rows, with_truth, options), "\n");
  absl::StrAppend(
      &md,
      with_truth
          ? "Errors against the analytic truth of a noise-free run read back from its files, "
            "with (in brackets) the multiple of the configured sensor noise per sample. "
          : "Truth unknown: fit residual against the recorded poses and the dynamics the "
            "trajectory implies. ",
      "DR: the written noise-free IMU dead-reckoned (midpoint rule) from the written true state, "
      "an estimator's discretisation error, not the simulator's. CPU: getrusage user + sys of "
      "the run with output, median of ",
      std::max(1, options.repeat), " repeats. Pareto on (median CPU, ",
      rows.empty() || ranked.empty() ? "error" : rows[ranked[0]].error_name, "), times within ",
      options.pareto_time_tolerance * 100,
      " % of each other, or whose repeats overlap, counting as equal.\n\n");
  if (!unranked_note.empty()) absl::StrAppend(&md, "Settings ", unranked_note, ".\n\n");
  // The plots read the tables written above. report.md shows them only if they were drawn, and
  // a plot that failed costs the report nothing else: it says why, as a warning does.
  if (!options.plot_script.empty()) {
    if (const absl::Status plots = MakeReportPlots(options); plots.ok()) {
      md += "![error against run time](error_vs_runtime.png)\n\n";
      md += "![error over time](error_over_time.png)\n";
    } else {
      md += absl::StrCat("No plots: ", plots.message(), ".\n");
      std::fprintf(stderr, "report: warning: %s: %s\n", options.out_dir.c_str(),
                   std::string(plots.message()).c_str());
    }
  }
  VISIM_RETURN_IF_ERROR(WriteFileAtomically(options.out_dir + "/report.md", md));
  return rows;
}

}  // namespace visim::batch
