#ifndef VISIM_BATCH_PLAN_H_
#define VISIM_BATCH_PLAN_H_

// What a Monte Carlo job runs: one or more batches (one per sweep setting), each a scene and a run
// count. The plan is written as `batch_plan.json` into the output folder so that Slurm array
// tasks, a resumed batch and the merge step all work from exactly the same scenes.
//
// Run k of a batch is the batch's scene with `seeds.run_index = k`; the engine then derives every
// seed as RunSeed(base, k) = base + k * 0x9e3779b97f4a7c15 (mod 2^64), see noise/seed_set.h.
// Run 0 is therefore the single simulation of the scene.
//
// Work items: the runs of all batches in order (batch 0 runs 0..N-1, then batch 1, ...). A Slurm
// array task t runs items [t * runs_per_task, (t + 1) * runs_per_task).

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "batch/sweep.h"
#include "nlohmann/json.hpp"
#include "sim/scene.h"

namespace visim::batch {

struct PlannedBatch {
  std::string name;      // the sweep setting's name; empty for a batch without a sweep
  std::string dir;       // folder of its runs, relative to the output root ("." without a sweep)
  nlohmann::json scene;  // the scene to run: patch applied, relative files resolved
  int64_t runs = 0;
};

// How a batch lays out its run folders (batch/shared_truth.h): every run complete on its own
// ("full"), or the files the seeds do not change written once into `<batch>/shared/` and linked
// from every run ("shared").
enum class RunLayout { kFull, kShared };
absl::StatusOr<RunLayout> ParseRunLayout(const std::string& name);  // "full" or "shared"
const char* RunLayoutName(RunLayout layout);

struct BatchPlan {
  std::vector<PlannedBatch> batches;
  // A plan file without "layout" (written before the shared layout existed) is "full", so such a
  // batch resumes as it began.
  RunLayout layout = RunLayout::kFull;

  int64_t TotalRuns() const;
  // Item `item` (0 <= item < TotalRuns()) as (batch index, run index).
  std::pair<size_t, int64_t> Locate(int64_t item) const;
};

// The most runs of one batch: each start, resume and merge of a batch looks at every run folder.
inline constexpr int64_t kMaxRunsPerBatch = 1000000;

// Builds the plan of `runs` runs of `scene` (one batch), or of every sweep setting applied to it
// (one batch each). The scene is stored resolved (ResolveSceneInputs: relative input paths against
// `base_dir`). Each batch's scene is read once here so that every config error is reported before
// anything runs. `locate` places the scene's errors in its file (JsonLines), except for the
// values a sweep setting sets.
absl::StatusOr<BatchPlan> MakePlan(const nlohmann::json& scene, const std::string& source,
                                   const std::string& base_dir,
                                   const std::vector<SweepSetting>* sweep, int64_t runs,
                                   const PathLocator& locate = nullptr);

nlohmann::json PlanToJson(const BatchPlan& plan);
absl::StatusOr<BatchPlan> PlanFromJson(const nlohmann::json& json, const std::string& source);

// "run_0007": at least four digits, more when the batch has more runs, so names sort.
std::string RunFolderName(int64_t run_index, int64_t runs);

// One line per batch (of MakePlan's `scene` and `sweep`) whose scene sets `seeds.run_index` itself,
// in the scene file or a sweep patch: SceneJsonForRun replaces it with each run's index, which the
// user should hear of.
std::vector<std::string> RunIndexWarnings(const nlohmann::json& scene,
                                          const std::vector<SweepSetting>* sweep);

// The scene JSON of run `run_index` of a batch (`seeds.run_index` set).
nlohmann::json SceneJsonForRun(const nlohmann::json& scene, int64_t run_index);

// The seeds run `run_index` uses: {"run_index", "state_init", "perturb", "measurements"}, the
// last three already derived with RunSeed. `scene` is the batch's scene JSON.
nlohmann::json RunSeedsJson(const nlohmann::json& scene, int64_t run_index);

}  // namespace visim::batch

#endif  // VISIM_BATCH_PLAN_H_
