// bazel run //tools:evaluate -- --gt=FILE --est=FILE [--est=FILE ...] --align=se3 --out=DIR
//
// Evaluates one or more estimated trajectories (several runs of a Monte Carlo batch) against one
// ground truth: prints a table, writes per-run error series, a run table and a JSON summary, and
// plots error over time (with 3-sigma bounds when the estimates carry covariances).
// Exit codes: 0 ok, 2 bad usage or bad input file, 1 runtime failure.

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "batch/command.h"
#include "eval/evaluation.h"
#include "eval/monte_carlo.h"
#include "eval/report.h"
#include "eval/trajectory_io.h"
#include "tools/cli.h"

ABSL_FLAG(std::string, gt, "", "ground-truth trajectory file (required)");
ABSL_FLAG(std::string, est, "",
          "estimated trajectory file (required); repeat --est for several runs of one scene");
ABSL_FLAG(std::string, est_std, "",
          "OpenVINS state_std.txt of the matching --est (ov_state format only); repeat in the "
          "order of --est");
ABSL_FLAG(std::string, format, "auto",
          "format of the --est files: auto, tum, euroc, ov_path, ov_state");
ABSL_FLAG(std::string, gt_format, "auto", "format of the --gt file (same choices)");
ABSL_FLAG(std::string, align, "se3",
          "alignment of each estimate to the ground truth: se3, posyaw (4-DoF, for VIO), sim3, "
          "none");
ABSL_FLAG(double, max_dt, 0.02,
          "association window [s]: an estimate stamp takes the nearest ground-truth stamp within "
          "this distance");
ABSL_FLAG(std::string, rpe_lengths, "8,16,24,32,40,48",
          "comma-separated RPE segment lengths [m] (travelled ground-truth distance)");
ABSL_FLAG(double, rpe_tolerance, 0.5,
          "largest mismatch [m] between a segment's travelled distance and its length");
ABSL_FLAG(double, confidence, 0.95, "two-sided probability of the NEES chi-square bounds");
ABSL_FLAG(std::string, out, "", "output folder (created if missing; required)");
ABSL_FLAG(bool, plot, true, "draw errors.png (needs python3 with matplotlib)");
ABSL_FLAG(std::string, python, "",
          "python interpreter for the plot; default: python3 on PATH if it has matplotlib, else "
          "the system /usr/bin/python3");

namespace {

using visim::cli::kExitBadInput;
using visim::cli::kExitOk;
using visim::cli::kExitRuntimeFailure;
namespace eval = visim::eval;

constexpr char kTool[] = "evaluate";
constexpr char kUsage[] =
    "Evaluates estimated trajectories against ground truth.\n"
    "  bazel run //tools:evaluate -- --gt=FILE --est=FILE [--est=FILE ...]\n"
    "      --align=se3|posyaw|sim3|none --out=DIR [--format=auto|tum|euroc|ov_path|ov_state]\n"
    "Writes DIR/summary.json, DIR/runs.csv, DIR/errors_<k>.csv, DIR/anees.csv (with\n"
    "covariances) and DIR/errors.png. Exit codes: 0 ok, 2 bad usage or input, 1 runtime failure.";

// Abseil keeps only the last value of a repeated flag; --est and --std may repeat, so they are
// taken out of argv (in order) before the regular parse.
std::vector<std::string> TakeRepeatedFlag(const std::string& name, std::vector<char*>* args) {
  std::vector<std::string> values;
  std::vector<char*> kept;
  const std::string eq_single = absl::StrCat("-", name, "=");
  const std::string eq_double = absl::StrCat("--", name, "=");
  const std::string bare_single = absl::StrCat("-", name);
  const std::string bare_double = absl::StrCat("--", name);
  bool after_terminator = false;
  for (size_t i = 0; i < args->size(); ++i) {
    const std::string arg = (*args)[i];
    if (i == 0 || after_terminator) {
      kept.push_back((*args)[i]);
      after_terminator = after_terminator || arg == "--";
      continue;
    }
    if (arg == "--") {
      after_terminator = true;
      kept.push_back((*args)[i]);
    } else if (arg.rfind(eq_double, 0) == 0) {
      values.push_back(arg.substr(eq_double.size()));
    } else if (arg.rfind(eq_single, 0) == 0) {
      values.push_back(arg.substr(eq_single.size()));
    } else if ((arg == bare_double || arg == bare_single) && i + 1 < args->size()) {
      values.push_back((*args)[++i]);
    } else {
      kept.push_back((*args)[i]);
    }
  }
  *args = kept;
  return values;
}

absl::StatusOr<std::vector<double>> ParseLengths(const std::string& text) {
  std::vector<double> lengths;
  for (absl::string_view part : absl::StrSplit(text, ',', absl::SkipWhitespace())) {
    double length = 0.0;
    if (!absl::SimpleAtod(part, &length) || !(length > 0.0) || !std::isfinite(length)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--rpe_lengths: '", part, "' is not a positive length"));
    }
    lengths.push_back(length);
  }
  return lengths;
}

absl::Status MakeDirectories(const std::string& path) {
  std::string partial;
  for (absl::string_view part : absl::StrSplit(path, '/')) {
    absl::StrAppend(&partial, part, "/");
    if (part.empty() || part == ".") continue;
    if (mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) {
      return absl::PermissionDeniedError(
          absl::StrCat("cannot create ", partial, ": ", std::strerror(errno)));
    }
  }
  struct stat info;
  if (stat(path.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)) {
    return absl::PermissionDeniedError(absl::StrCat("--out=", path, " is not a folder"));
  }
  return absl::OkStatus();
}

int Run(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  std::vector<std::string> est_paths = TakeRepeatedFlag("est", &args);
  std::vector<std::string> std_paths = TakeRepeatedFlag("est_std", &args);
  std::vector<std::string> positional;
  if (!visim::cli::ParseFlags(static_cast<int>(args.size()), args.data(), kUsage, &positional)) {
    return kExitBadInput;
  }
  auto usage_error = [](const std::string& message) {
    std::fprintf(stderr, "%s: %s\n\n%s\n", kTool, message.c_str(), kUsage);
    return kExitBadInput;
  };
  if (!positional.empty()) return usage_error(absl::StrCat("unexpected argument ", positional[0]));
  if (absl::GetFlag(FLAGS_gt).empty()) return usage_error("--gt is required");
  if (est_paths.empty()) return usage_error("--est is required");
  if (absl::GetFlag(FLAGS_out).empty()) return usage_error("--out is required");
  if (!std_paths.empty() && std_paths.size() != est_paths.size()) {
    return usage_error(absl::StrCat(std_paths.size(), " --est_std files for ", est_paths.size(),
                                    " --est files; give one per estimate or none"));
  }

  eval::EvaluationOptions options;
  auto align = eval::ParseAlignmentMethod(absl::GetFlag(FLAGS_align));
  if (!align.ok()) return usage_error(std::string(align.status().message()));
  options.alignment = *align;
  const double max_dt = absl::GetFlag(FLAGS_max_dt);
  if (!(max_dt >= 0.0) || max_dt > 1e3) return usage_error("--max_dt must be in [0, 1000] s");
  options.max_time_difference = visim::SecondsToNanos(max_dt);
  auto lengths = ParseLengths(absl::GetFlag(FLAGS_rpe_lengths));
  if (!lengths.ok()) return usage_error(std::string(lengths.status().message()));
  options.rpe_lengths_m = *lengths;
  options.rpe_tolerance_m = absl::GetFlag(FLAGS_rpe_tolerance);
  if (!(options.rpe_tolerance_m > 0.0)) return usage_error("--rpe_tolerance must be positive");
  options.confidence = absl::GetFlag(FLAGS_confidence);
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    return usage_error("--confidence must be in (0, 1)");
  }
  auto est_format = eval::ParseTrajectoryFormat(absl::GetFlag(FLAGS_format));
  if (!est_format.ok()) return usage_error(std::string(est_format.status().message()));
  auto gt_format = eval::ParseTrajectoryFormat(absl::GetFlag(FLAGS_gt_format));
  if (!gt_format.ok()) return usage_error(std::string(gt_format.status().message()));

  // Inputs: any problem here is the user's file.
  auto ground_truth =
      eval::ReadTrajectory(visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_gt)), *gt_format);
  if (!ground_truth.ok()) return visim::cli::Fail(kTool, ground_truth.status());
  std::vector<eval::RunEvaluation> runs;
  for (size_t k = 0; k < est_paths.size(); ++k) {
    const std::string std_path = std_paths.empty() ? "" : visim::cli::ResolveUserPath(std_paths[k]);
    auto estimate =
        eval::ReadTrajectory(visim::cli::ResolveUserPath(est_paths[k]), *est_format, std_path);
    if (!estimate.ok()) return visim::cli::Fail(kTool, estimate.status());
    auto run = eval::EvaluateRun(*ground_truth, *estimate, options);
    if (!run.ok()) {
      return visim::cli::Fail(
          kTool, absl::Status(run.status().code(),
                              absl::StrCat(est_paths[k], ": ", run.status().message())));
    }
    runs.push_back(std::move(*run));
  }
  const eval::MonteCarloResult aggregate = eval::AggregateRuns(runs, options.confidence);

  // Outputs: a failure from here on is a runtime failure (exit 1).
  const std::string out = visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_out));
  auto runtime_failure = [](const absl::Status& status) {
    std::fprintf(stderr, "%s: %s\n", kTool, std::string(status.message()).c_str());
    return kExitRuntimeFailure;
  };
  if (absl::Status s = MakeDirectories(out); !s.ok()) return runtime_failure(s);
  std::vector<std::string> series_files;
  for (size_t k = 0; k < runs.size(); ++k) {
    series_files.push_back(absl::StrCat(out, "/errors_", k, ".csv"));
    if (absl::Status s = eval::WriteErrorSeriesCsv(series_files.back(), runs[k].series); !s.ok()) {
      return runtime_failure(s);
    }
  }
  if (absl::Status s = eval::WriteRunsCsv(absl::StrCat(out, "/runs.csv"), est_paths, runs);
      !s.ok()) {
    return runtime_failure(s);
  }
  const std::string anees_file = absl::StrCat(out, "/anees.csv");
  if (aggregate.has_nees) {
    if (absl::Status s = eval::WriteAneesCsv(anees_file, aggregate.anees); !s.ok()) {
      return runtime_failure(s);
    }
  }
  {
    const std::string summary_file = absl::StrCat(out, "/summary.json");
    std::FILE* f = std::fopen(summary_file.c_str(), "w");
    if (f == nullptr) {
      return runtime_failure(
          absl::PermissionDeniedError(absl::StrCat("cannot write ", summary_file)));
    }
    const std::string text = eval::SummaryJson(est_paths, runs, aggregate, options).dump(2) + "\n";
    const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) != 0 || !written) {
      return runtime_failure(absl::DataLossError(absl::StrCat("error writing ", summary_file)));
    }
  }
  std::printf("alignment %s, %zu ground-truth poses\n",
              eval::AlignmentMethodName(options.alignment), ground_truth->poses.size());
  std::printf("%s", eval::FormatTable(est_paths, runs, aggregate).c_str());

  if (absl::GetFlag(FLAGS_plot)) {
    const std::string requested = absl::GetFlag(FLAGS_python);
    auto python =
        visim::batch::FindPlottingPython(requested.empty() ? visim::batch::DefaultPlottingPythons()
                                                           : std::vector<std::string>{requested});
    if (!python.ok()) return runtime_failure(python.status());
    auto script = visim::cli::FindRunfile(argv[0], "tools/plot_errors.py");
    if (!script.ok()) return runtime_failure(script.status());
    std::vector<std::string> command = {*python, *script, "--out",
                                        absl::StrCat(out, "/errors.png")};
    if (aggregate.has_nees) {
      command.push_back("--anees");
      command.push_back(anees_file);
    }
    for (const std::string& file : series_files) command.push_back(file);
    const absl::StatusOr<int> status = visim::batch::RunCommand(command);
    if (!status.ok()) return runtime_failure(status.status());
    if (*status != 0) {
      return runtime_failure(
          absl::InternalError(absl::StrCat("the plot script failed (exit status ", *status, ")")));
    }
  }
  std::printf("results in %s\n", out.c_str());
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
