// bazel run //tools:evaluate -- --gt=FILE --est=FILE [--est=FILE ...] --align=se3 --out=DIR
//
// Evaluates one or more estimated trajectories (several runs of a Monte Carlo batch) against one
// ground truth: prints a table, writes per-run error series, a run table and a JSON summary, and
// plots error over time (with 3-sigma bounds when the estimates carry covariances).
// Exit codes: 0 ok, 2 bad usage or bad input file, 1 runtime failure.

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "base/status_macros.h"
#include "eval/evaluation.h"
#include "eval/evaluation_report.h"
#include "eval/monte_carlo_stats.h"
#include "eval/trajectory_io.h"
#include "io/atomic_file.h"
#include "io/progress.h"
#include "tools/cli.h"
#include "tools/progress_flags.h"
#include "trajectory/pose_file.h"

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
ABSL_FLAG(std::string, nees_align, "posyaw",
          "alignment before the NEES: posyaw (default; a VIO observes roll and pitch, which a "
          "6-DoF alignment would tilt), se3, sim3, none");
ABSL_FLAG(double, max_dt, 0.02,
          "association window [s]: an estimate stamp takes the nearest ground-truth stamp within "
          "this distance");
ABSL_FLAG(std::string, rpe_lengths, "8,16,24,32,40,48",
          "comma-separated RPE segment lengths [m] (travelled ground-truth distance)");
ABSL_FLAG(double, rpe_tolerance, 0.5,
          "largest mismatch [m] between a segment's travelled distance and its length");
ABSL_FLAG(double, quaternion_norm_tolerance, visim::PoseFileOptions::kSilentQuaternionNormError,
          "a pose whose | |q| - 1 | exceeds this is an error naming its line; smaller defects "
          "are normalised (e.g. 1e-2 for VINS-Mono's files); at most 0.5");
ABSL_FLAG(double, confidence, 0.95, "two-sided probability of the NEES chi-square bounds");
ABSL_FLAG(std::string, out, "",
          "output folder (required), replaced as a whole when the evaluation succeeds; an existing "
          "folder only if it is empty or an earlier result (it holds runs.csv)");
ABSL_FLAG(bool, overwrite, false,
          "replace --out even if it is a non-empty folder that is not an earlier result");
ABSL_FLAG(bool, plot, true, "draw errors.png (needs python3 with matplotlib)");
ABSL_FLAG(std::string, plot_script, "", "plot_errors.py; default: the one shipped with the tool");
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
    "      --align=se3|posyaw|sim3|none [--nees_align=posyaw] --out=DIR\n"
    "      [--format=auto|tum|euroc|ov_path|ov_state]\n"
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

// What one invocation asked for, read and checked from the flags.
struct Invocation {
  std::vector<std::string> est_paths;
  std::vector<std::string> std_paths;
  eval::EvaluationOptions options;
  eval::TrajectoryFormat est_format = eval::TrajectoryFormat::kAuto;
  eval::TrajectoryFormat gt_format = eval::TrajectoryFormat::kAuto;
  // How the files are read: the estimates need 3 poses (an evaluation does), the ground truth 2.
  visim::PoseFileOptions est_reading, gt_reading;
  visim::ProgressOptions progress;
};

// The flags beyond the positional ones; InvalidArgument with the message for the user.
absl::StatusOr<Invocation> ReadInvocation(std::vector<std::string> est_paths,
                                          std::vector<std::string> std_paths) {
  Invocation in;
  if (absl::GetFlag(FLAGS_gt).empty()) return absl::InvalidArgumentError("--gt is required");
  if (est_paths.empty()) return absl::InvalidArgumentError("--est is required");
  if (absl::GetFlag(FLAGS_out).empty()) return absl::InvalidArgumentError("--out is required");
  if (!std_paths.empty() && std_paths.size() != est_paths.size()) {
    return absl::InvalidArgumentError(absl::StrCat(std_paths.size(), " --est_std files for ",
                                                   est_paths.size(),
                                                   " --est files; give one per estimate or none"));
  }
  in.est_paths = std::move(est_paths);
  in.std_paths = std::move(std_paths);
  eval::EvaluationOptions& options = in.options;
  VISIM_ASSIGN_OR_RETURN(options.alignment, eval::ParseAlignmentMethod(absl::GetFlag(FLAGS_align)));
  VISIM_ASSIGN_OR_RETURN(options.nees_alignment,
                         eval::ParseAlignmentMethod(absl::GetFlag(FLAGS_nees_align)));
  VISIM_ASSIGN_OR_RETURN(in.progress, visim::cli::ProgressOptionsFromFlags());
  const double max_dt = absl::GetFlag(FLAGS_max_dt);
  if (!(max_dt >= 0.0) || max_dt > 1e3) {
    return absl::InvalidArgumentError("--max_dt must be in [0, 1000] s");
  }
  options.max_time_difference = visim::SecondsToNanos(max_dt);
  VISIM_ASSIGN_OR_RETURN(options.rpe_lengths_m, ParseLengths(absl::GetFlag(FLAGS_rpe_lengths)));
  options.rpe_tolerance_m = absl::GetFlag(FLAGS_rpe_tolerance);
  if (!(options.rpe_tolerance_m > 0.0)) {
    return absl::InvalidArgumentError("--rpe_tolerance must be positive");
  }
  const double tolerance = absl::GetFlag(FLAGS_quaternion_norm_tolerance);
  if (!(tolerance > 0.0 && tolerance <= 0.5)) {
    return absl::InvalidArgumentError("--quaternion_norm_tolerance must be in (0, 0.5]");
  }
  in.gt_reading.quaternion_norm_tolerance = tolerance;
  in.est_reading.quaternion_norm_tolerance = tolerance;
  in.est_reading.min_poses = 3;
  in.est_reading.min_poses_reason = "for an evaluation";
  options.confidence = absl::GetFlag(FLAGS_confidence);
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    return absl::InvalidArgumentError("--confidence must be in (0, 1)");
  }
  VISIM_ASSIGN_OR_RETURN(in.est_format, eval::ParseTrajectoryFormat(absl::GetFlag(FLAGS_format)));
  VISIM_ASSIGN_OR_RETURN(in.gt_format, eval::ParseTrajectoryFormat(absl::GetFlag(FLAGS_gt_format)));
  return in;
}

// Reads every estimate and evaluates it against `ground_truth`; an error names the file.
absl::StatusOr<std::vector<eval::RunEvaluation>> EvaluateEstimates(
    const Invocation& in, const eval::EvalTrajectory& ground_truth) {
  std::vector<eval::RunEvaluation> runs;
  visim::ProgressReporter progress("evaluate", static_cast<double>(in.est_paths.size()),
                                   "estimates", in.progress);
  for (size_t k = 0; k < in.est_paths.size(); ++k) {
    const std::string std_path =
        in.std_paths.empty() ? "" : visim::cli::ResolveUserPath(in.std_paths[k]);
    VISIM_ASSIGN_OR_RETURN(eval::EvalTrajectory estimate,
                           eval::ReadTrajectory(visim::cli::ResolveUserPath(in.est_paths[k]),
                                                in.est_format, std_path, in.est_reading));
    if (const std::string w = visim::NormalisedQuaternionsWarning(in.est_paths[k], estimate.notes);
        !w.empty()) {
      std::fprintf(stderr, "%s: warning: %s\n", kTool, w.c_str());
    }
    auto run = eval::EvaluateRun(ground_truth, estimate, in.options);
    if (!run.ok()) {
      return absl::Status(run.status().code(),
                          absl::StrCat(in.est_paths[k], ": ", run.status().message()));
    }
    for (const std::string& warning : run->warnings) {
      std::fprintf(stderr, "%s: warning: %s: %s\n", kTool, in.est_paths[k].c_str(),
                   warning.c_str());
    }
    runs.push_back(std::move(*run));
    progress.Advance();
  }
  return runs;
}

// The result files in `out` (created if needed); summary.json is replaced atomically.
absl::Status WriteResults(const std::string& out, const Invocation& in,
                          const std::vector<eval::RunEvaluation>& runs,
                          const eval::MonteCarloResult& aggregate,
                          std::vector<std::string>* series_files) {
  for (size_t k = 0; k < runs.size(); ++k) {
    series_files->push_back(absl::StrCat(out, "/errors_", k, ".csv"));
    VISIM_RETURN_IF_ERROR(eval::WriteErrorSeriesCsv(series_files->back(), runs[k]));
  }
  VISIM_RETURN_IF_ERROR(eval::WriteRunsCsv(absl::StrCat(out, "/runs.csv"), in.est_paths, runs));
  if (aggregate.has_nees) {
    VISIM_RETURN_IF_ERROR(eval::WriteAneesCsv(absl::StrCat(out, "/anees.csv"), aggregate.anees));
  }
  return visim::WriteFileAtomically(
      absl::StrCat(out, "/summary.json"),
      eval::SummaryJson(in.est_paths, runs, aggregate, in.options).dump(2) + "\n");
}

// errors.png from the written series, through the matplotlib script.
absl::Status Plot(const visim::cli::Plotter& plotter, const std::string& out, bool has_nees,
                  const eval::EvaluationOptions& options,
                  const std::vector<std::string>& series_files) {
  std::vector<std::string> args = {
      "--out",        absl::StrCat(out, "/errors.png"),
      "--align",      eval::AlignmentMethodName(options.alignment),
      "--nees_align", eval::AlignmentMethodName(options.nees_alignment)};
  if (has_nees) {
    args.push_back("--anees");
    args.push_back(absl::StrCat(out, "/anees.csv"));
  }
  args.insert(args.end(), series_files.begin(), series_files.end());
  return plotter.Run(args);
}

int Run(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  std::vector<std::string> est_paths = TakeRepeatedFlag("est", &args);
  std::vector<std::string> std_paths = TakeRepeatedFlag("est_std", &args);
  std::vector<std::string> positional;
  if (!visim::cli::ParseFlags(static_cast<int>(args.size()), args.data(), kUsage, &positional)) {
    return kExitBadInput;
  }
  auto usage_error = [](absl::string_view message) {
    std::fprintf(stderr, "%s: %s\n\n%s\n", kTool, std::string(message).c_str(), kUsage);
    return kExitBadInput;
  };
  if (!positional.empty()) return usage_error(absl::StrCat("unexpected argument ", positional[0]));
  absl::StatusOr<Invocation> in = ReadInvocation(std::move(est_paths), std::move(std_paths));
  if (!in.ok()) return usage_error(in.status().message());

  // The plot's interpreter and script before any work: a binary copied without its runfiles
  // has no script, and its results would otherwise be computed only to be lost.
  std::optional<visim::cli::Plotter> plotter;
  if (absl::GetFlag(FLAGS_plot)) {
    absl::StatusOr<visim::cli::Plotter> found =
        visim::cli::FindPlotter(argv[0], "tools/plot_errors.py", absl::GetFlag(FLAGS_plot_script),
                                absl::GetFlag(FLAGS_python), "--noplot");
    if (!found.ok()) return visim::cli::Fail(kTool, found.status());
    plotter = *std::move(found);
  }

  // The output folder is written whole or not at all, and a folder of other files is not
  // replaced (as simulate's --out).
  // An earlier result holds runs.csv (a simulation's output, holding summary.json too, is not
  // one).
  auto staged =
      visim::StagedDirectory::Create(visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_out)),
                                     absl::GetFlag(FLAGS_overwrite), "runs.csv");
  if (!staged.ok()) return visim::cli::Fail(kTool, staged.status());

  // Inputs: any problem here is the user's file (exit 2).
  auto ground_truth = eval::ReadTrajectory(visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_gt)),
                                           in->gt_format, "", in->gt_reading);
  if (!ground_truth.ok()) return visim::cli::Fail(kTool, ground_truth.status());
  if (const std::string w =
          visim::NormalisedQuaternionsWarning(absl::GetFlag(FLAGS_gt), ground_truth->notes);
      !w.empty()) {
    std::fprintf(stderr, "%s: warning: %s\n", kTool, w.c_str());
  }
  auto runs = EvaluateEstimates(*in, *ground_truth);
  if (!runs.ok()) return visim::cli::Fail(kTool, runs.status());
  const eval::MonteCarloResult aggregate = eval::AggregateRuns(*runs, in->options.confidence);

  // Outputs: a failure from here on is a runtime failure (exit 1).
  auto runtime_failure = [](const absl::Status& status) {
    std::fprintf(stderr, "%s: %s\n", kTool, std::string(status.message()).c_str());
    return kExitRuntimeFailure;
  };
  const std::string out = staged->target();
  std::vector<std::string> series_files;
  if (absl::Status s = WriteResults(staged->path(), *in, *runs, aggregate, &series_files);
      !s.ok()) {
    return runtime_failure(s);
  }
  std::printf("alignment %s (ATE, RPE)", eval::AlignmentMethodName(in->options.alignment));
  if (aggregate.has_nees || (!runs->empty() && runs->front().has_nees)) {
    std::printf(
        "; NEES after %s alignment (--nees_align; position covariances turn with it, "
        "orientation covariances are body-frame and unchanged)",
        eval::AlignmentMethodName(in->options.nees_alignment));
  }
  std::printf(", %zu ground-truth poses\n", ground_truth->poses.size());
  std::printf("%s", eval::FormatTable(in->est_paths, *runs, aggregate).c_str());
  // A plot that fails costs the results nothing: they are kept, and the warning says why.
  if (plotter.has_value()) {
    if (absl::Status s =
            Plot(*plotter, staged->path(), aggregate.has_nees, in->options, series_files);
        !s.ok()) {
      std::fprintf(stderr, "%s: warning: no errors.png: %s\n", kTool,
                   std::string(s.message()).c_str());
    }
  }
  if (absl::Status s = staged->Commit(); !s.ok()) return runtime_failure(s);
  std::printf("results in %s\n", out.c_str());
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
