#include "batch/plan.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "noise/seed_set.h"
#include "plugins/config_errors.h"
#include "plugins/params.h"

namespace visim::batch {
namespace {

constexpr const char* kSeedKeys[] = {"state_init", "perturb", "measurements"};

// Whether the engine's scene reads `seeds.run_index` (the SeedSet form). Older scenes only know
// the three base seeds; runs are then expressed by deriving the seeds here, which gives the same
// numbers since RunSeed(RunSeed(b, k), 0) == RunSeed(b, k).
bool SceneHasRunIndex() {
  static const bool has = [] {
    const nlohmann::json defaults = WriteParams(SceneParams());
    return defaults.contains("seeds") && defaults["seeds"].contains("run_index");
  }();
  return has;
}

uint64_t BaseSeed(const nlohmann::json& scene, const char* key) {
  if (scene.contains("seeds") && scene["seeds"].is_object()) {
    const nlohmann::json& seeds = scene["seeds"];
    if (seeds.contains(key) && seeds[key].is_number_unsigned()) return seeds[key].get<uint64_t>();
    if (seeds.contains(key) && seeds[key].is_number_integer()) {
      return static_cast<uint64_t>(seeds[key].get<int64_t>());
    }
  }
  const nlohmann::json defaults = WriteParams(SceneParams());
  if (defaults.contains("seeds") && defaults["seeds"].contains(key)) {
    return defaults["seeds"][key].get<uint64_t>();
  }
  return 0;
}

}  // namespace

absl::StatusOr<RunLayout> ParseRunLayout(const std::string& name) {
  if (name == "full") return RunLayout::kFull;
  if (name == "shared") return RunLayout::kShared;
  return absl::InvalidArgumentError(
      absl::StrCat("layout \"", name, "\": expected \"full\" or \"shared\""));
}

const char* RunLayoutName(RunLayout layout) {
  return layout == RunLayout::kShared ? "shared" : "full";
}

int64_t BatchPlan::TotalRuns() const {
  int64_t total = 0;
  for (const PlannedBatch& b : batches) total += b.runs;
  return total;
}

std::pair<size_t, int64_t> BatchPlan::Locate(int64_t item) const {
  VISIM_CHECK(item >= 0 && item < TotalRuns()) << "work item " << item << " out of range";
  for (size_t b = 0; b < batches.size(); ++b) {
    if (item < batches[b].runs) return {b, item};
    item -= batches[b].runs;
  }
  return {0, 0};  // unreachable, see the check above
}

std::string RunFolderName(int64_t run_index, int64_t runs) {
  int digits = 4;
  for (int64_t limit = 10000; runs > limit && digits < 18; limit *= 10) ++digits;
  return absl::StrFormat("run_%0*d", digits, run_index);
}

std::vector<std::string> RunIndexWarnings(const nlohmann::json& scene,
                                          const std::vector<SweepSetting>* sweep) {
  std::vector<std::string> warnings;
  auto check = [&](const std::string& who, const nlohmann::json& batch_scene) {
    if (!batch_scene.is_object() || !batch_scene.contains("seeds")) return;
    const nlohmann::json& seeds = batch_scene["seeds"];
    if (!seeds.is_object() || !seeds.contains("run_index")) return;
    warnings.push_back(absl::StrCat(
        who, " sets seeds.run_index to ", seeds["run_index"].dump(),
        ", which the batch replaces: run k uses seeds.run_index = k (a different base seed is "
        "set with seeds.measurements, state_init or perturb)"));
  };
  if (sweep == nullptr) {
    check("the scene", scene);
  } else {
    for (const SweepSetting& setting : *sweep) {
      check(absl::StrCat("sweep setting ", setting.name), ApplyMergePatch(scene, setting.patch));
    }
  }
  return warnings;
}

nlohmann::json SceneJsonForRun(const nlohmann::json& scene, int64_t run_index) {
  nlohmann::json out = scene;
  if (!out["seeds"].is_object()) out["seeds"] = nlohmann::json::object();
  if (SceneHasRunIndex()) {
    out["seeds"]["run_index"] = static_cast<uint64_t>(run_index);
  } else {
    for (const char* key : kSeedKeys) {
      out["seeds"][key] = RunSeed(BaseSeed(scene, key), static_cast<uint64_t>(run_index));
    }
  }
  return out;
}

nlohmann::json RunSeedsJson(const nlohmann::json& scene, int64_t run_index) {
  nlohmann::json seeds = {{"run_index", run_index}};
  for (const char* key : kSeedKeys) {
    seeds[key] = RunSeed(BaseSeed(scene, key), static_cast<uint64_t>(run_index));
  }
  return seeds;
}

absl::StatusOr<BatchPlan> MakePlan(const nlohmann::json& scene, const std::string& source,
                                   const std::string& base_dir,
                                   const std::vector<SweepSetting>* sweep, int64_t runs,
                                   const PathLocator& locate) {
  if (runs < 1) return absl::InvalidArgumentError("--runs must be at least 1");
  if (runs > kMaxRunsPerBatch) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--runs is ", runs, ", more than the ", kMaxRunsPerBatch,
        " run folders a batch holds in one folder (each start, resume and merge looks at every "
        "one, and a Ctrl-C waits for that look to end); split it into batches of their own"));
  }
  if (!scene.is_object()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": a scene is a JSON object"));
  }
  BatchPlan plan;
  std::vector<std::string> errors;
  auto add = [&](std::string name, std::string dir, const nlohmann::json& patched,
                 const PathLocator& locate_in_scene) {
    PlannedBatch batch;
    batch.name = std::move(name);
    batch.dir = std::move(dir);
    batch.runs = runs;
    const std::string where =
        batch.name.empty() ? source : absl::StrCat(source, " with sweep setting ", batch.name);
    // Each run reads the batch's scene as its resolved config (input paths absolute), so where
    // the runs execute does not matter.
    absl::StatusOr<nlohmann::json> resolved =
        ResolveSceneInputs(patched, where, base_dir, locate_in_scene);
    batch.scene = resolved.ok() ? *resolved : patched;
    absl::StatusOr<SceneParams> read =
        resolved.ok() ? ReadScene(SceneJsonForRun(batch.scene, 0), where, "") : resolved.status();
    if (!read.ok()) errors.push_back(std::string(read.status().message()));
    plan.batches.push_back(std::move(batch));
  };
  if (sweep == nullptr) {
    add("", ".", scene, locate);
  } else {
    for (const SweepSetting& setting : *sweep) {
      // A value the setting sets is not on the scene file's line.
      const PathLocator locate_unswept = [&](absl::string_view path) -> std::string {
        return !locate || PatchSets(setting.patch, path) ? "" : locate(path);
      };
      add(setting.name, setting.name, ApplyMergePatch(scene, setting.patch), locate_unswept);
    }
  }
  if (!errors.empty()) return absl::InvalidArgumentError(absl::StrJoin(errors, "\n"));
  return plan;
}

nlohmann::json PlanToJson(const BatchPlan& plan) {
  nlohmann::json batches = nlohmann::json::array();
  for (const PlannedBatch& b : plan.batches) {
    batches.push_back({{"name", b.name}, {"dir", b.dir}, {"runs", b.runs}, {"scene", b.scene}});
  }
  nlohmann::json out = {
      {"batches", batches},
      {"run_seed",
       "run k uses seeds.run_index = k: seed = base + k * 0x9e3779b97f4a7c15 (mod 2^64)"}};
  // Only the shared layout is named, so a full-layout plan is byte-identical to older ones.
  if (plan.layout != RunLayout::kFull) out["layout"] = RunLayoutName(plan.layout);
  return out;
}

absl::StatusOr<BatchPlan> PlanFromJson(const nlohmann::json& json, const std::string& source) {
  auto bad = [&](const std::string& what) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": not a batch plan: ", what));
  };
  if (!json.is_object() || !json.contains("batches") || !json["batches"].is_array()) {
    return bad("no \"batches\" array");
  }
  BatchPlan plan;
  for (size_t i = 0; i < json["batches"].size(); ++i) {
    const nlohmann::json& b = json["batches"][i];
    const std::string at = absl::StrCat("batches[", i, "]");
    if (!b.is_object() || !b.contains("name") || !b["name"].is_string() || !b.contains("dir") ||
        !b["dir"].is_string() || !b.contains("runs") || !b["runs"].is_number_integer() ||
        !b.contains("scene") || !b["scene"].is_object()) {
      return bad(at + " needs name, dir, runs and scene");
    }
    PlannedBatch batch;
    batch.name = b["name"].get<std::string>();
    batch.dir = b["dir"].get<std::string>();
    batch.runs = b["runs"].get<int64_t>();
    batch.scene = b["scene"];
    if (batch.runs < 1) return bad(at + ".runs must be at least 1");
    plan.batches.push_back(std::move(batch));
  }
  if (plan.batches.empty()) return bad("no batches");
  if (json.contains("layout")) {
    if (!json["layout"].is_string()) return bad("\"layout\" must be a string");
    absl::StatusOr<RunLayout> layout = ParseRunLayout(json["layout"].get<std::string>());
    if (!layout.ok()) return bad(std::string(layout.status().message()));
    plan.layout = *layout;
  }
  return plan;
}

}  // namespace visim::batch
