#ifndef VISIM_BATCH_REFERENCE_REPORT_H_
#define VISIM_BATCH_REFERENCE_REPORT_H_

// The fidelity report over the reference-motion suite (reference_suite.h): for every case, its
// analytic motion is sampled into <out>/<case>/input/poses.txt, the case's base scene (or a
// user scene, with its trajectory's "file" pointed at the poses) is run over the sweep, and the
// report of report.h is written to <out>/<case>/ with the truth known. <out>/report.md and
// <out>/report.csv gather every case's table.

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "batch/fidelity_report.h"
#include "batch/reference_suite.h"

namespace visim::batch {

struct ReferenceReportOptions {
  // Template of each case's report: sweep, repeat, windows, plots ... (scene, source, base_dir,
  // out_dir and truth are set per case). An empty `report.scene` uses ReferenceScene().
  ReportOptions report;
  std::string out_dir;
  double duration_s = 12.0;
  PoseSampling sampling;
  std::vector<std::string> cases;  // names to run; empty: all
};

struct ReferenceCaseResult {
  std::string name;
  std::string description;
  std::string message;  // why the case could not run at all (its rows are then empty)
  std::vector<ReportRow> rows;
};

// Runs every case; a case or setting that fails is marked and the rest still runs.
// InvalidArgument for an unknown case name.
absl::StatusOr<std::vector<ReferenceCaseResult>> RunReferenceReport(
    const ReferenceReportOptions& options);

// True when any case or setting failed.
bool AnyFailed(const std::vector<ReferenceCaseResult>& results);

}  // namespace visim::batch

#endif  // VISIM_BATCH_REFERENCE_REPORT_H_
