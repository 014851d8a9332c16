// `report`: runs a scene over a sweep of settings and writes the fidelity report against run
// time (tables and plots; see batch/fidelity_report.h for what is measured and written), either for
// a user scene (truth unknown) or over the reference-motion suite (--suite=reference, truth known;
// batch/reference_report.h).

#include <unistd.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/json_file.h"
#include "batch/fidelity_report.h"
#include "batch/reference_report.h"
#include "batch/sweep.h"
#include "io/atomic_file.h"
#include "tools/cli.h"
#include "tools/progress_flags.h"

ABSL_FLAG(std::string, config, "", "scene JSON file (required without --suite)");
ABSL_FLAG(std::string, suite, "",
          "\"reference\": run the sweep over the reference-motion suite (analytic truth)");
ABSL_FLAG(std::vector<std::string>, cases, {}, "reference cases to run (default: all)");
ABSL_FLAG(double, duration_s, 12.0, "length of each reference case [s]");
ABSL_FLAG(double, pose_rate_hz, 100.0, "rate the reference motion is sampled into poses [Hz]");
ABSL_FLAG(double, pose_noise_m, 0.0, "mocap-like position noise of the sampled poses [m]");
ABSL_FLAG(double, pose_noise_rad, 0.0, "mocap-like rotation noise of the sampled poses [rad]");
ABSL_FLAG(std::string, sweep, "",
          "JSON list of merge patches of the scene, one per setting (default with --suite: "
          "tools/report_reference_sweep.json)");
ABSL_FLAG(std::string, out, "", "report folder (required)");
ABSL_FLAG(int32_t, repeat, 3, "timed runs per setting (min and median are reported)");
ABSL_FLAG(std::vector<std::string>, windows_s, std::vector<std::string>({"1", "10"}),
          "dead-reckoning windows [s]");
ABSL_FLAG(double, high_frequency_hz, 20.0, "cut-off of the accelerometer power share [Hz]");
ABSL_FLAG(std::string, rank_by, "auto",
          "error of the plot and Pareto front: auto, accel_rmse, gyro_rmse, position_rmse, "
          "pixel_rmse, fit_position_rmse, jerk_p99, dead_reckoning_position");
ABSL_FLAG(double, pareto_time_tolerance, 0.2,
          "relative CPU-time difference below which two settings count as equally fast");
ABSL_FLAG(bool, datasets, true, "keep each setting's scored dataset folder (<setting>/run)");
ABSL_FLAG(double, max_output_gb, 200,
          "limit of what the report's runs hold on disk at once [GB]: estimated before any run "
          "starts, and a report above it is refused with the estimate");
ABSL_FLAG(std::string, plot_script, "", "plot_report.py; default: the one shipped with the tool");
ABSL_FLAG(std::string, python, "", "python interpreter with matplotlib; default: python3");
ABSL_FLAG(bool, plots, true, "draw the plots (needs python3-matplotlib)");
ABSL_FLAG(std::vector<std::string>, plugin, {}, "shared libraries of extra plugins to load first");

namespace {

constexpr char kTool[] = "report";
constexpr char kUsage[] =
    "report --config=scene.json --sweep=settings.json --out=DIR [--repeat=3]\n"
    "report --suite=reference [--sweep=settings.json] [--cases=fast_spin,...] --out=DIR\n"
    "Runs the scene (or every reference case) once per sweep setting and writes DIR/report.md,\n"
    "DIR/report.csv and the plots (per case in DIR/<case>/ with --suite).\n"
    "Exit codes: 0 ok, 2 bad usage / config / input, 1 runtime failure or some setting failed.";

absl::StatusOr<std::vector<double>> Windows() {
  std::vector<double> out;
  for (const std::string& w : absl::GetFlag(FLAGS_windows_s)) {
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (end == w.c_str() || *end != '\0' || !(v > 0.0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--windows_s: \"", w, "\" is not a positive number of seconds"));
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  if (!visim::cli::ParseFlags(argc, argv, kUsage, &positional)) return visim::cli::kExitBadInput;
  const std::string suite = absl::GetFlag(FLAGS_suite);
  if (!suite.empty() && suite != "reference") {
    std::fprintf(stderr, "%s: --suite=%s: the only suite is \"reference\"\n", kTool, suite.c_str());
    return visim::cli::kExitBadInput;
  }
  const bool reference = !suite.empty();
  if (!positional.empty() || absl::GetFlag(FLAGS_out).empty() ||
      (!reference && (absl::GetFlag(FLAGS_config).empty() || absl::GetFlag(FLAGS_sweep).empty()))) {
    std::fprintf(stderr,
                 "%s: --out and either --suite or --config and --sweep are required\n\n%s\n", kTool,
                 kUsage);
    return visim::cli::kExitBadInput;
  }
  const absl::Status loaded = visim::cli::LoadPlugins(absl::GetFlag(FLAGS_plugin));
  if (!loaded.ok()) return visim::cli::Fail(kTool, loaded);

  visim::batch::ReportOptions options;
  if (!absl::GetFlag(FLAGS_config).empty()) {
    options.source = visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_config));
    auto scene = visim::ReadJsonFile(options.source);
    if (!scene.ok()) return visim::cli::Fail(kTool, scene.status());
    options.scene = *std::move(scene);
    const size_t slash = options.source.find_last_of('/');
    options.base_dir = slash == std::string::npos ? "." : options.source.substr(0, slash);
  }
  std::string sweep_path = absl::GetFlag(FLAGS_sweep);
  if (sweep_path.empty()) {
    absl::StatusOr<std::string> shipped =
        visim::cli::FindRunfile(argv[0], "tools/report_reference_sweep.json");
    if (!shipped.ok()) return visim::cli::Fail(kTool, shipped.status());
    sweep_path = *shipped;
  } else {
    sweep_path = visim::cli::ResolveUserPath(sweep_path);
  }
  auto sweep = visim::batch::ReadSweepFile(sweep_path);
  if (!sweep.ok()) return visim::cli::Fail(kTool, sweep.status());
  options.sweep = *std::move(sweep);
  options.out_dir = visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_out));
  options.repeat = absl::GetFlag(FLAGS_repeat);
  if (options.repeat < 1) {
    return visim::cli::Fail(kTool, absl::InvalidArgumentError("--repeat must be at least 1"));
  }
  auto windows = Windows();
  if (!windows.ok()) return visim::cli::Fail(kTool, windows.status());
  options.dead_reckoning_windows_s = *windows;
  options.high_frequency_hz = absl::GetFlag(FLAGS_high_frequency_hz);
  auto rank_by = visim::batch::ParseRankBy(absl::GetFlag(FLAGS_rank_by));
  if (!rank_by.ok()) return visim::cli::Fail(kTool, rank_by.status());
  options.rank_by = *rank_by;
  options.pareto_time_tolerance = absl::GetFlag(FLAGS_pareto_time_tolerance);
  options.write_datasets = absl::GetFlag(FLAGS_datasets);
  const absl::StatusOr<double> max_output =
      visim::cli::GigabytesFlag("max_output_gb", absl::GetFlag(FLAGS_max_output_gb));
  if (!max_output.ok()) return visim::cli::Fail(kTool, max_output.status());
  options.max_output_bytes = *max_output;
  auto progress = visim::cli::ProgressOptionsFromFlags();
  if (!progress.ok()) return visim::cli::Fail(kTool, progress.status());
  options.progress = *progress;
  if (absl::GetFlag(FLAGS_plots)) {
    absl::StatusOr<std::string> script = visim::cli::FindPlotScript(
        argv[0], "tools/plot_report.py", absl::GetFlag(FLAGS_plot_script), "--noplots");
    if (!script.ok()) return visim::cli::Fail(kTool, script.status());
    options.plot_script = *script;
    if (!absl::GetFlag(FLAGS_python).empty()) {
      options.python = {absl::GetFlag(FLAGS_python)};
    } else {
      options.python = visim::DefaultPlottingPythons();
    }
  }

  std::vector<std::string> failed;
  size_t settings = 0;
  if (reference) {
    visim::batch::ReferenceReportOptions suite_options;
    suite_options.report = options;
    suite_options.out_dir = options.out_dir;
    suite_options.duration_s = absl::GetFlag(FLAGS_duration_s);
    suite_options.sampling.pose_rate_hz = absl::GetFlag(FLAGS_pose_rate_hz);
    suite_options.sampling.position_sigma_m = absl::GetFlag(FLAGS_pose_noise_m);
    suite_options.sampling.rotation_sigma_rad = absl::GetFlag(FLAGS_pose_noise_rad);
    suite_options.cases = absl::GetFlag(FLAGS_cases);
    auto results = visim::batch::RunReferenceReport(suite_options);
    if (!results.ok()) return visim::cli::Fail(kTool, results.status());
    for (const auto& c : *results) {
      if (!c.message.empty()) failed.push_back(c.name);
      for (const auto& r : c.rows) {
        ++settings;
        if (r.failed) failed.push_back(c.name + "/" + r.setting);
      }
    }
  } else {
    auto rows = visim::batch::RunReport(options);
    if (!rows.ok()) return visim::cli::Fail(kTool, rows.status());
    for (const auto& r : *rows) {
      ++settings;
      if (r.failed) failed.push_back(r.setting);
    }
  }
  std::fprintf(stderr, "%s: %zu settings -> %s/report.md\n", kTool, settings,
               options.out_dir.c_str());
  if (options.write_datasets) {
    // The datasets are most of the folder, and a sweep's add up to gigabytes: say so.
    std::fprintf(stderr,
                 "%s: the folder holds %.3g GB, most of it each setting's dataset (<setting>/run); "
                 "--nodatasets keeps only the scores\n",
                 kTool, static_cast<double>(visim::ContentsOf(options.out_dir).bytes) / 1e9);
  }
  if (!failed.empty()) {
    std::fprintf(stderr, "%s: %zu failed: %s (their rows say why)\n", kTool, failed.size(),
                 absl::StrJoin(failed, ", ").c_str());
    return visim::cli::kExitRuntimeFailure;
  }
  return visim::cli::kExitOk;
}
