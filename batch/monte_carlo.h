#ifndef VISIM_BATCH_MONTE_CARLO_H_
#define VISIM_BATCH_MONTE_CARLO_H_

// Runs the work items of a batch plan (see plan.h) and merges their summaries.
//
// Layout of an output root `DIR`:
//   DIR/batch_plan.json                  the plan (scenes, run counts)
//   DIR/<batch>/run_0007/                run 7's dataset folder, with its summary.json
//   DIR/<batch>/batch_summary.json       per run: seeds, counts; aggregates (no times: it is
//                                        byte-identical for a resumed and a clean batch)
//   DIR/<batch>/batch_timing.json        per run and aggregated: the stage times
//   DIR/sweep_summary.json               with a sweep: the batches and their aggregates
//   DIR/<batch>/shared/                  with the shared layout (plan.layout): the files the
//                                        seeds do not change, which every run links to
//                                        (shared_truth.h)
// Without a sweep <batch> is DIR itself.
//
// Each run folder is written by the engine through a staged folder (`run_0007.partial-PID`)
// renamed into place when the run is complete, so "run_0007/summary.json exists" means the run
// is complete. Executing skips complete runs and removes the staging leftovers of a killed run
// before running it again; results do not depend on the number of threads or on how the items
// are split between processes (Slurm array tasks), because every run depends only on its scene.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "base/input_file.h"
#include "batch/plan.h"
#include "io/progress.h"
#include "nlohmann/json.hpp"
#include "sim/run_budget.h"

namespace visim::batch {

// The file in a batch's output folder whose byte ranges lock the work items a process is running
// (BatchLock); empty, and kept.
inline constexpr char kMonteCarloLockFile[] = ".monte_carlo.lock";

// An exclusive lock on work items [first, end) of the batch in `out_root`, so that two processes
// never run the same runs into one folder (each would take the other's staging folders for an
// interrupted run's and remove them), nor rewrite the plan of runs another is running. It is an
// open file description lock on the items' bytes of kMonteCarloLockFile, held while the object
// lives and released by the kernel when the process ends, however it ends. Array tasks own
// disjoint items and do not contend. A file system without such locks runs unlocked.
class BatchLock {
 public:
  // Creates `out_root` if missing. FailedPrecondition naming the runs if another process holds
  // any of them.
  static absl::StatusOr<std::unique_ptr<BatchLock>> Acquire(const std::string& out_root,
                                                            int64_t first, int64_t end);
  ~BatchLock();
  BatchLock(const BatchLock&) = delete;
  BatchLock& operator=(const BatchLock&) = delete;

 private:
  explicit BatchLock(int fd) : fd_(fd) {}
  int fd_;
};

// FailedPrecondition if `out_root` exists and holds anything but a batch (no batch_plan.json: a
// simulate output, a folder of data), whose files a batch would mix with its own.
absl::Status CheckBatchFolder(const std::string& out_root);

// What of a batch's output folder existed before the batch began, so that a new batch that fails
// before any of its runs is in place can be removed again (RemoveUnfinishedNewBatch): the same
// --out then takes the scene once it is fixed, instead of holding a batch of the failed scene.
struct BatchFolderBefore {
  std::string out_root;
  // A batch was there: nothing of it is ever removed. Noted again once the batch's lock is held
  // (another batch may have begun in between).
  bool had_plan = false;
  bool had_lock = false;  // kMonteCarloLockFile (an earlier batch's, left before its plan)
  // `out_root` and the parents of it that did not exist (BatchLock::Acquire creates them),
  // deepest first.
  std::vector<std::string> missing_folders;
};
BatchFolderBefore NoteBatchFolder(const std::string& out_root);

// Removes what the new batch of `plan` wrote into before.out_root (its plan, its lock file, the
// settings' folders and their shared/ folders, and the folders it created) when it holds no run
// folder, finished or not, of any batch: a batch that failed before any run is complete. Nothing
// is removed when a batch was there before or any other entry is found. Returns whether the
// batch was removed; an error names what could not be.
absl::StatusOr<bool> RemoveUnfinishedNewBatch(const BatchPlan& plan,
                                              const BatchFolderBefore& before);

// The files the runs of `plan` read (each batch's SceneParams::inputs, named with its setting's
// name in a sweep), which its output folder must not hold (CheckOutputHoldsNoInput).
absl::StatusOr<std::vector<InputFileRef>> PlanInputs(const BatchPlan& plan);

struct ExecuteOptions {
  int jobs = 1;              // threads running runs concurrently
  ProgressOptions progress;  // runs done, on stderr (io/progress.h); none by default
  int64_t first_item = 0;    // work items [first_item, end_item) of the plan
  int64_t end_item = -1;     // -1: to the end
  // When set (by a signal handler), the runs in progress stop and remove their staging folders,
  // no more start, and ExecuteRuns returns Cancelled; the finished runs stay (RunOptions::cancel).
  const std::atomic<bool>* cancel = nullptr;
  // The caller holds a BatchLock on the items (taken before it wrote the plan); else
  // ExecuteRuns takes one.
  bool items_locked = false;
  // Each run's limits (RunOptions::budget).
  RunBudget run_budget;
};

// An upper estimate of what the plan's runs still to do write: each batch's run estimate
// (EstimateRun over the span its scene simulates) times its runs not yet complete in `out_root`
// (CheckRunFolder; all of them for an empty `out_root`), counted as `simulate` counts a run (also
// for a scene without outputs, whose runs the limit stops from running for hours all the same).
// It is of plain files in the full layout: the shared layout and gzip write less. Builds each
// distinct trajectory once.
struct PlanOutputEstimate {
  double bytes = 0.0;
  int64_t runs_to_do = 0;
  bool compressed = false;  // some output gzips its files
};
absl::StatusOr<PlanOutputEstimate> EstimatePlanOutput(const BatchPlan& plan,
                                                      const std::string& out_root);

struct ExecuteResult {
  int64_t ran = 0;
  int64_t skipped = 0;            // found complete on disk
  int64_t cleaned_leftovers = 0;  // staging folders of interrupted runs removed
  // Run folders found changed since their run wrote them (CheckRunFolder), and made again.
  int64_t damaged = 0;
  std::string first_damage;  // what was wrong with the first of them
};

// Writes (or checks) DIR/batch_plan.json: an existing plan must hold the same batches (names and
// scenes); only the run counts may grow, so a batch can be extended. FailedPrecondition if the
// folder holds a different batch, a batch of more runs (fewer would leave runs outside the
// summary), or anything else but no plan (a folder that is not a batch).
absl::Status WritePlan(const BatchPlan& plan, const std::string& out_root);
absl::StatusOr<BatchPlan> ReadPlan(const std::string& plan_path);

// With the shared layout: writes (or verifies) the shared folder of every batch, so that the runs
// (Slurm array tasks on other nodes too) only read it. Nothing to do for the full layout.
// `cancel` as ExecuteOptions::cancel.
absl::Status PrepareSharedFiles(const BatchPlan& plan, const std::string& out_root,
                                const std::atomic<bool>* cancel = nullptr);

// Runs the selected work items, each into its run folder. With the shared layout the shared
// folder of every batch concerned is written first (or verified, if it exists). FailedPrecondition
// if another process is running any of the same items into `out_root` (kMonteCarloLockFile).
absl::StatusOr<ExecuteResult> ExecuteRuns(const BatchPlan& plan, const std::string& out_root,
                                          const ExecuteOptions& options);

// Reads the summary.json (and timing.json, the stage times) of every run of every batch and writes
// each batch_summary.json, its batch_timing.json (and sweep_summary.json for a sweep).
// FailedPrecondition listing the missing runs if any is not complete, or naming a shared file
// that is missing or changed. The result depends only on
// the run folders, so a local batch and a Slurm batch with the same plan give the same files
// (wall-clock timings aside).
absl::Status MergeSummaries(const BatchPlan& plan, const std::string& out_root);

// The batch summary of one batch from its run summaries (exposed for tests).
nlohmann::json BatchSummaryJson(const PlannedBatch& batch,
                                const std::vector<nlohmann::json>& run_summaries);

// The times of a batch summary (as BatchSummaryJson gives it): per run and aggregated.
nlohmann::json TimingsOnly(const nlohmann::json& batch_summary);

// `json` without any "time_s" member at any depth: what stays identical between two runs of the
// same scene (what the summary files hold; the times go to timing files).
nlohmann::json WithoutTimings(const nlohmann::json& json);

}  // namespace visim::batch

#endif  // VISIM_BATCH_MONTE_CARLO_H_
