#include "batch/reference_report.h"

#include <filesystem>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "io/atomic_file.h"

namespace visim::batch {
namespace {

std::string PoseNoiseText(const PoseSampling& s) {
  if (s.position_sigma_m == 0.0 && s.rotation_sigma_rad == 0.0) return "no pose noise";
  return absl::StrCat("pose noise ", s.position_sigma_m, " m / ", s.rotation_sigma_rad,
                      " rad per axis");
}

// One case: poses, scene, report. The error is the case's own failure (no truth, no poses).
absl::StatusOr<std::vector<ReportRow>> RunCase(const ReferenceReportOptions& options,
                                               const ReferenceCase& reference) {
  VISIM_ASSIGN_OR_RETURN(std::unique_ptr<Trajectory> truth, MakeTruth(reference));
  const std::string dir = absl::StrCat(options.out_dir, "/", reference.name);
  VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(dir + "/input"));
  // Absolute, as the scene's other paths are resolved from report.base_dir: a relative --out
  // would be prefixed twice.
  const std::string poses_path = std::filesystem::absolute(dir + "/input/poses.txt").string();
  VISIM_RETURN_IF_ERROR(WriteFileAtomically(
      poses_path, TumPoseText(SamplePoses(*truth, options.sampling, reference.name))));

  ReportOptions report = options.report;
  if (report.scene.is_null() || report.scene.empty()) {
    report.scene = ReferenceScene(reference, poses_path);
  } else {
    report.scene["name"] = reference.name;
    report.scene["trajectory"]["file"] = poses_path;
  }
  report.source = absl::StrCat("reference case ", reference.name);
  report.base_dir = dir + "/input";
  report.out_dir = dir;
  report.truth = truth.get();
  report.title =
      absl::StrCat(reference.name, " (", reference.description, "; poses at ",
                   options.sampling.pose_rate_hz, " Hz, ", PoseNoiseText(options.sampling), ")");
  return RunReport(report);
}

}  // namespace

bool AnyFailed(const std::vector<ReferenceCaseResult>& results) {
  for (const ReferenceCaseResult& c : results) {
    if (!c.message.empty()) return true;
    for (const ReportRow& r : c.rows) {
      if (r.failed) return true;
    }
  }
  return false;
}

absl::StatusOr<std::vector<ReferenceCaseResult>> RunReferenceReport(
    const ReferenceReportOptions& options) {
  const std::vector<ReferenceCase> all = ReferenceCases(options.duration_s);
  std::vector<ReferenceCase> cases;
  std::vector<std::string> names, unknown;
  for (const ReferenceCase& c : all) names.push_back(c.name);
  for (const std::string& wanted : options.cases) {
    if (std::find(names.begin(), names.end(), wanted) == names.end()) unknown.push_back(wanted);
  }
  if (!unknown.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("unknown reference case(s) ",
                                                   absl::StrJoin(unknown, ", "),
                                                   " (one of: ", absl::StrJoin(names, ", "), ")"));
  }
  for (const ReferenceCase& c : all) {
    if (options.cases.empty() ||
        std::find(options.cases.begin(), options.cases.end(), c.name) != options.cases.end()) {
      cases.push_back(c);
    }
  }
  VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(options.out_dir));

  std::vector<ReferenceCaseResult> results;
  std::string md = absl::StrCat(
      "# Fidelity against run time: reference-motion suite\n\nCases: ", cases.size(), ", each ",
      options.duration_s, " s, poses sampled at ", options.sampling.pose_rate_hz, " Hz (",
      PoseNoiseText(options.sampling),
      "). Every error is what a noise-free run WROTE (IMU, ground truth, true projections) "
      "against the analytic truth at each IMU and camera stamp; in brackets the multiple of "
      "the configured sensor noise per sample. DR: the written IMU dead-reckoned with the "
      "midpoint rule from the true state (an estimator's discretisation error). CPU: getrusage "
      "user + sys, median of ",
      std::max(1, options.report.repeat), " repeats. Each case's folder holds its plots.\n\n");
  std::string csv;
  // One count over every case's settings; a case that fails before its runs still moves it on.
  const double settings_per_case = static_cast<double>(options.report.sweep.size());
  ProgressReporter progress("report", settings_per_case * static_cast<double>(cases.size()),
                            "settings", options.report.progress);
  ReferenceReportOptions per_case = options;
  per_case.report.progress_reporter = &progress;
  for (size_t k = 0; k < cases.size(); ++k) {
    const ReferenceCase& reference = cases[k];
    progress.Note(absl::StrCat("report: reference case ", reference.name));
    ReferenceCaseResult result{reference.name, reference.description, "", {}};
    // The limit is the suite's: what the cases before left on disk counts against it.
    per_case.report.max_output_bytes =
        options.report.max_output_bytes - static_cast<double>(ContentsOf(options.out_dir).bytes);
    absl::StatusOr<std::vector<ReportRow>> rows = RunCase(per_case, reference);
    progress.Set(settings_per_case * static_cast<double>(k + 1));
    absl::StrAppend(&md, "## ", reference.name, ": ", reference.description, "\n\n");
    if (!rows.ok()) {
      result.message = std::string(rows.status().message());
      progress.Note(absl::StrCat("report: case ", reference.name, " failed: ", result.message));
      absl::StrAppend(&md, "FAILED: ", result.message, "\n\n");
    } else {
      result.rows = *std::move(rows);
      absl::StrAppend(&md, ReportMarkdownTable(result.rows, true, options.report), "\n",
                      "Plots: [error against run time](", reference.name,
                      "/error_vs_runtime.png), [error over time](", reference.name,
                      "/error_over_time.png)\n\n");
      std::string part = ReportCsv(result.rows, {{"case", reference.name}});
      if (!csv.empty()) part = part.substr(part.find('\n') + 1);  // one header
      csv += part;
    }
    results.push_back(std::move(result));
  }
  VISIM_RETURN_IF_ERROR(WriteFileAtomically(options.out_dir + "/report.md", md));
  VISIM_RETURN_IF_ERROR(WriteFileAtomically(options.out_dir + "/report.csv", csv));
  return results;
}

}  // namespace visim::batch
