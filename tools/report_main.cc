// `report`: runs a scene over a sweep of settings and writes the error-against-run-time report
// (tables and plots; see batch/report.h for what is measured and written).

#include <unistd.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "base/json_file.h"
#include "batch/fidelity_report.h"
#include "batch/sweep.h"
#include "tools/cli.h"

ABSL_FLAG(std::string, config, "", "scene JSON file (required)");
ABSL_FLAG(std::string, sweep, "", "JSON list of merge patches of the scene, one per setting");
ABSL_FLAG(std::string, out, "", "report folder (required)");
ABSL_FLAG(double, window_s, 1.0, "IMU consistency window [s]");
ABSL_FLAG(bool, datasets, true, "write each setting's dataset folder (<setting>/run)");
ABSL_FLAG(std::string, plot_script, "", "plot_report.py; default: the one shipped with the tool");
ABSL_FLAG(std::string, python, "", "python interpreter with matplotlib; default: python3");
ABSL_FLAG(bool, plots, true, "draw the plots (needs python3-matplotlib)");
ABSL_FLAG(std::vector<std::string>, plugin, {}, "shared libraries of extra plugins to load first");

namespace {

constexpr char kTool[] = "report";
constexpr char kUsage[] =
    "report --config=scene.json --sweep=settings.json --out=DIR [--window_s=1] [--nodatasets]\n"
    "Runs the scene once per sweep setting and writes DIR/report.md, DIR/report.csv,\n"
    "DIR/error_vs_runtime.png and DIR/error_over_time.png.\n"
    "Exit codes: 0 ok, 2 bad usage / config / input, 1 runtime failure.";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  if (!visim::cli::ParseFlags(argc, argv, kUsage, &positional)) return visim::cli::kExitBadInput;
  if (!positional.empty() || absl::GetFlag(FLAGS_config).empty() ||
      absl::GetFlag(FLAGS_sweep).empty() || absl::GetFlag(FLAGS_out).empty()) {
    std::fprintf(stderr, "%s: --config, --sweep and --out are required\n\n%s\n", kTool, kUsage);
    return visim::cli::kExitBadInput;
  }
  const absl::Status loaded = visim::cli::LoadPlugins(absl::GetFlag(FLAGS_plugin));
  if (!loaded.ok()) return visim::cli::Fail(kTool, loaded);
  visim::batch::ReportOptions options;
  options.source = visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_config));
  auto scene = visim::ReadJsonFile(options.source);
  if (!scene.ok()) return visim::cli::Fail(kTool, scene.status());
  options.scene = *std::move(scene);
  const size_t slash = options.source.find_last_of('/');
  options.base_dir = slash == std::string::npos ? "." : options.source.substr(0, slash);
  auto sweep = visim::batch::ReadSweepFile(visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_sweep)));
  if (!sweep.ok()) return visim::cli::Fail(kTool, sweep.status());
  options.sweep = *std::move(sweep);
  options.out_dir = visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_out));
  options.consistency_window_s = absl::GetFlag(FLAGS_window_s);
  options.write_datasets = absl::GetFlag(FLAGS_datasets);
  if (absl::GetFlag(FLAGS_plots)) {
    absl::StatusOr<std::string> script = visim::cli::FindRunfile(argv[0], "tools/plot_report.py");
    options.plot_script = !absl::GetFlag(FLAGS_plot_script).empty()
                              ? visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_plot_script))
                              : script.value_or("");
    if (options.plot_script.empty()) {
      return visim::cli::Fail(
          kTool, absl::NotFoundError("plot_report.py not found next to the binary; pass "
                                     "--plot_script=... or --noplots"));
    }
    if (!absl::GetFlag(FLAGS_python).empty()) {
      options.python = {absl::GetFlag(FLAGS_python)};
    } else {
      options.python = visim::DefaultPlottingPythons();
    }
  }
  auto rows = visim::batch::RunReport(options);
  if (!rows.ok()) return visim::cli::Fail(kTool, rows.status());
  std::fprintf(stderr, "%s: %zu settings -> %s/report.md\n", kTool, rows->size(),
               options.out_dir.c_str());
  return visim::cli::kExitOk;
}
