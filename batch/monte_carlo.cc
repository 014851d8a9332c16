#include "batch/monte_carlo.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "base/echo.h"
#include "base/json_file.h"
#include "base/status_macros.h"
#include "batch/shared_truth.h"
#include "io/atomic_file.h"
#include "io/progress.h"
#include "sim/run.h"
#include "sim/run_budget.h"
#include "sim/scene.h"
#include "sim/simulator.h"
#include "trajectory/trajectory.h"

namespace visim::batch {
namespace {

namespace fs = std::filesystem;

std::string BatchDir(const std::string& out_root, const PlannedBatch& batch) {
  return batch.dir == "." ? out_root : absl::StrCat(out_root, "/", batch.dir);
}

// "run 3" or "runs 3 to 5".
std::string RunRange(int64_t first, int64_t last) {
  return first == last ? absl::StrCat("run ", first) : absl::StrCat("runs ", first, " to ", last);
}

// The run index of a staging leftover of the engine's StagedDirectory ("run_0007.partial-123",
// "run_0007.old-123") or of an atomic file write, or -1 for any other name.
int64_t LeftoverRunIndex(const std::string& name) {
  if (name.rfind("run_", 0) != 0) return -1;
  const size_t dot = name.find('.');
  if (dot == std::string::npos) return -1;
  const std::string suffix = name.substr(dot);
  if (suffix.rfind(".partial-", 0) != 0 && suffix.rfind(".old-", 0) != 0) return -1;
  const std::string digits = name.substr(4, dot - 4);
  if (digits.empty() || digits.size() > 18) return -1;
  int64_t index = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return -1;
    index = index * 10 + (c - '0');
  }
  return index;
}

// Numeric leaves of `json` as "a.b.c" -> value; everything else is ignored (read defensively:
// the engine decides which counts and stages it reports).
void FlattenNumbers(const nlohmann::json& json, const std::string& prefix,
                    std::map<std::string, double>* out) {
  if (json.is_number()) {
    (*out)[prefix] = json.get<double>();
  } else if (json.is_object()) {
    for (auto it = json.begin(); it != json.end(); ++it) {
      FlattenNumbers(*it, prefix.empty() ? it.key() : absl::StrCat(prefix, ".", it.key()), out);
    }
  }
}

nlohmann::json Aggregate(const std::vector<nlohmann::json>& runs, const char* key) {
  std::map<std::string, std::vector<double>> values;
  for (const nlohmann::json& run : runs) {
    if (!run.is_object() || !run.contains(key)) continue;
    std::map<std::string, double> flat;
    FlattenNumbers(run[key], "", &flat);
    for (const auto& [name, value] : flat) values[name].push_back(value);
  }
  nlohmann::json out = nlohmann::json::object();
  for (auto& [name, v] : values) {
    double sum = 0.0;
    for (double x : v) sum += x;
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    const size_t n = sorted.size();
    const double median = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    out[name.empty() ? std::string(key) : name] = {{"runs", n},
                                                   {"sum", sum},
                                                   {"mean", sum / n},
                                                   {"median", median},
                                                   {"min", sorted.front()},
                                                   {"max", sorted.back()}};
  }
  return out;
}

// The first place where scene `asked` differs from the batch's `had`, as a scene path with both
// values ("outputs[0].compression: \"none\" there, \"gzip\" here"), or "" when they are equal.
std::string FirstDifference(const nlohmann::json& had, const nlohmann::json& asked) {
  const nlohmann::json patch = nlohmann::json::diff(had, asked);
  if (patch.empty()) return "";
  const nlohmann::json::json_pointer where(patch[0].value("path", std::string()));
  // "/outputs/0/compression" -> "outputs[0].compression".
  std::string path;
  const std::vector<std::string> parts = absl::StrSplit(where.to_string(), '/', absl::SkipEmpty());
  for (const std::string& part : parts) {
    if (!part.empty() && part.find_first_not_of("0123456789") == std::string::npos) {
      absl::StrAppend(&path, "[", part, "]");
    } else {
      absl::StrAppend(&path, path.empty() ? "" : ".", part);
    }
  }
  const auto value = [&where](const nlohmann::json& scene) {
    return scene.contains(where) ? EchoValue(scene.at(where).dump()) : std::string("absent");
  };
  return absl::StrCat(path.empty() ? "the scene" : path, ": ", value(had), " there, ", value(asked),
                      " here");
}

bool SameBatches(const BatchPlan& a, const BatchPlan& b) {
  if (a.batches.size() != b.batches.size()) return false;
  for (size_t i = 0; i < a.batches.size(); ++i) {
    if (a.batches[i].name != b.batches[i].name || a.batches[i].dir != b.batches[i].dir ||
        a.batches[i].scene != b.batches[i].scene) {
      return false;
    }
  }
  return true;
}

// "sweep setting \"NAME\", " for a setting of a sweep, "" for a batch without one: what a
// message puts before the run it names.
std::string SettingPrefix(const PlannedBatch& batch) {
  return batch.name.empty() ? "" : absl::StrCat("sweep setting \"", batch.name, "\", ");
}

absl::Status PrepareBatchSharedFiles(const BatchPlan& plan, size_t b, const std::string& out_root,
                                     const std::atomic<bool>* cancel) {
  if (plan.layout != RunLayout::kShared) return absl::OkStatus();
  const PlannedBatch& batch = plan.batches[b];
  absl::Status status = EnsureSharedTruth(batch.scene, BatchDir(out_root, batch), cancel);
  if (status.ok() || batch.name.empty() || absl::IsCancelled(status)) return status;
  return absl::Status(status.code(), absl::StrCat(SettingPrefix(batch), status.message()));
}

}  // namespace

nlohmann::json WithoutTimings(const nlohmann::json& json) {
  if (json.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = json.begin(); it != json.end(); ++it) {
      if (it.key() == "time_s") continue;
      out[it.key()] = WithoutTimings(*it);
    }
    return out;
  }
  if (json.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& e : json) out.push_back(WithoutTimings(e));
    return out;
  }
  return json;
}

absl::StatusOr<std::unique_ptr<BatchLock>> BatchLock::Acquire(const std::string& out_root,
                                                              int64_t first, int64_t end) {
  VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(out_root));
  const std::string path = out_root + "/" + kMonteCarloLockFile;
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    return absl::FailedPreconditionError(
        absl::StrCat(path, ": cannot open the batch's lock file: ", std::strerror(errno)));
  }
  auto lock = std::unique_ptr<BatchLock>(new BatchLock(fd));
  if (end <= first) return lock;
  struct flock range = {};
  range.l_type = F_WRLCK;
  range.l_whence = SEEK_SET;
  range.l_start = first;
  range.l_len = end - first;
  if (fcntl(fd, F_OFD_SETLK, &range) != 0) {
    if (errno == EAGAIN || errno == EACCES) {
      // Which of them: the first lock in the way (an open file description's lock has no pid).
      std::string held = absl::StrCat(RunRange(first, end - 1), " (or some of them)");
      struct flock holder = range;
      if (fcntl(fd, F_OFD_GETLK, &holder) == 0 && holder.l_type != F_UNLCK) {
        const int64_t from = std::max<int64_t>(first, holder.l_start);
        const int64_t to =
            holder.l_len == 0 ? end : std::min<int64_t>(end, holder.l_start + holder.l_len);
        if (to > from) held = RunRange(from, to - 1);
      }
      return absl::FailedPreconditionError(absl::StrCat(
          out_root, ": another process is running ", held,
          " of this batch into this folder; wait for it to end, or stop it, before running them "
          "again (",
          path, " holds its lock)"));
    }
    // ENOLCK, EINVAL: no locks on this file system.
  }
  return lock;
}

BatchLock::~BatchLock() { close(fd_); }

absl::Status CheckBatchFolder(const std::string& out_root) {
  std::error_code ec;
  if (fs::exists(out_root + "/batch_plan.json", ec)) return absl::OkStatus();
  // The lock file is a batch's own, taken before its plan is written.
  const std::string held = DescribeFolderEntries(out_root, kMonteCarloLockFile);
  if (held.empty()) return absl::OkStatus();
  return absl::FailedPreconditionError(absl::StrCat(
      out_root, ": exists and is not a Monte Carlo batch (no batch_plan.json; it holds ", held,
      "); choose another --out, or an empty folder"));
}

BatchFolderBefore NoteBatchFolder(const std::string& out_root) {
  BatchFolderBefore before;
  before.out_root = out_root;
  std::error_code ec;
  before.had_plan = fs::exists(out_root + "/batch_plan.json", ec);
  before.had_lock = fs::exists(absl::StrCat(out_root, "/", kMonteCarloLockFile), ec);
  fs::path folder = fs::absolute(out_root, ec).lexically_normal();
  if (folder.filename().empty()) folder = folder.parent_path();
  while (!folder.empty() && !fs::exists(fs::symlink_status(folder, ec)) &&
         folder != folder.root_path()) {
    before.missing_folders.push_back(folder.string());
    folder = folder.parent_path();
  }
  return before;
}

absl::StatusOr<bool> RemoveUnfinishedNewBatch(const BatchPlan& plan,
                                              const BatchFolderBefore& before) {
  if (before.had_plan) return false;
  const fs::path root(before.out_root);
  // All that the batch writes before its first run is in place; anything else (a run folder, a
  // file someone put there meanwhile) keeps the batch as it is.
  std::set<fs::path> ours = {root / "batch_plan.json", root / kMonteCarloLockFile};
  std::set<fs::path> folders = {root};
  for (const PlannedBatch& batch : plan.batches) {
    const fs::path dir(BatchDir(before.out_root, batch));
    ours.insert(dir);
    ours.insert(dir / kSharedDirName);
    folders.insert(dir);
  }
  std::error_code ec;
  for (const fs::path& folder : folders) {
    for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
      if (ours.count(entry.path()) == 0) return false;
    }
  }
  const auto remove = [&ec](const fs::path& path, bool tree) -> absl::Status {
    if (tree) {
      fs::remove_all(path, ec);
    } else {
      fs::remove(path, ec);
    }
    if (ec && ec != std::errc::no_such_file_or_directory) {
      return absl::FailedPreconditionError(
          absl::StrCat(path.string(), ": cannot remove it: ", ec.message()));
    }
    return absl::OkStatus();
  };
  for (const PlannedBatch& batch : plan.batches) {
    const fs::path dir(BatchDir(before.out_root, batch));
    VISIM_RETURN_IF_ERROR(remove(dir / kSharedDirName, true));
    if (dir != root) VISIM_RETURN_IF_ERROR(remove(dir, false));
  }
  VISIM_RETURN_IF_ERROR(remove(root / "batch_plan.json", false));
  // The lock stays held until the process ends, on a file no other process finds any more.
  if (!before.had_lock) VISIM_RETURN_IF_ERROR(remove(root / kMonteCarloLockFile, false));
  for (const std::string& folder : before.missing_folders) {
    // A folder that holds something else now (another process's) stays, and so do its parents.
    if (!fs::is_empty(folder, ec) || ec) break;
    VISIM_RETURN_IF_ERROR(remove(folder, false));
  }
  return true;
}

absl::StatusOr<std::vector<InputFileRef>> PlanInputs(const BatchPlan& plan) {
  std::vector<InputFileRef> inputs;
  for (const PlannedBatch& batch : plan.batches) {
    const std::string where = batch.name.empty() ? "scene" : batch.name;
    VISIM_ASSIGN_OR_RETURN(const SceneParams scene,
                           ReadScene(SceneJsonForRun(batch.scene, 0), where, ""));
    for (InputFileRef input : scene.inputs) {
      if (!batch.name.empty()) input.given_as = absl::StrCat(batch.name, ": ", input.given_as);
      inputs.push_back(std::move(input));
    }
  }
  return inputs;
}

absl::Status WritePlan(const BatchPlan& plan, const std::string& out_root) {
  const std::string path = out_root + "/batch_plan.json";
  std::error_code ec;
  VISIM_RETURN_IF_ERROR(CheckBatchFolder(out_root));
  VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(out_root));
  if (fs::exists(path, ec)) {
    absl::StatusOr<BatchPlan> existing = ReadPlan(path);
    if (!existing.ok() || !SameBatches(*existing, plan)) {
      // Where they differ, when the same batches differ only in their scenes (a flag such as
      // --csv_compression changes the outputs, a sweep file the patches).
      std::string differs;
      if (existing.ok() && existing->batches.size() == plan.batches.size()) {
        for (size_t i = 0; i < plan.batches.size() && differs.empty(); ++i) {
          if (existing->batches[i].name != plan.batches[i].name) break;
          differs = FirstDifference(existing->batches[i].scene, plan.batches[i].scene);
          if (!differs.empty() && !plan.batches[i].name.empty()) {
            differs = absl::StrCat(plan.batches[i].name, ": ", differs);
          }
        }
      }
      return absl::FailedPreconditionError(absl::StrCat(
          out_root, ": holds a batch of a different scene or sweep (see its batch_plan.json",
          differs.empty() ? "" : absl::StrCat("; ", differs),
          "); resume only with the same scene, sweep and --csv_compression, or choose another "
          "--out"));
    }
    for (size_t i = 0; i < plan.batches.size(); ++i) {
      const int64_t had = existing->batches[i].runs, asked = plan.batches[i].runs;
      if (asked >= had) continue;  // more runs extend the batch
      return absl::FailedPreconditionError(
          absl::StrCat(BatchDir(out_root, plan.batches[i]), ": holds a batch planned for ", had,
                       " runs; --runs=", asked, " cannot shrink it (", RunRange(asked, had - 1),
                       " would fall outside its summary): resume with --runs=", had,
                       " (or more), or choose another --out"));
    }
    if (existing->layout != plan.layout) {
      return absl::FailedPreconditionError(
          absl::StrCat(out_root, ": holds a batch of the ", RunLayoutName(existing->layout),
                       " layout (see its batch_plan.json); resume it with --layout=",
                       RunLayoutName(existing->layout), ", or choose another --out"));
    }
  }
  for (const PlannedBatch& batch : plan.batches) {
    VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(BatchDir(out_root, batch)));
  }
  return WriteFileAtomically(path, PlanToJson(plan).dump(2) + "\n");
}

absl::StatusOr<BatchPlan> ReadPlan(const std::string& plan_path) {
  VISIM_ASSIGN_OR_RETURN(nlohmann::json json, ReadJsonFile(plan_path));
  return PlanFromJson(json, plan_path);
}

absl::Status PrepareSharedFiles(const BatchPlan& plan, const std::string& out_root,
                                const std::atomic<bool>* cancel) {
  for (size_t b = 0; b < plan.batches.size(); ++b) {
    VISIM_RETURN_IF_ERROR(PrepareBatchSharedFiles(plan, b, out_root, cancel));
  }
  return absl::OkStatus();
}

absl::StatusOr<PlanOutputEstimate> EstimatePlanOutput(const BatchPlan& plan,
                                                      const std::string& out_root) {
  RunEstimator estimator;  // a sweep's settings mostly share the trajectory, built once
  PlanOutputEstimate estimate;
  for (const PlannedBatch& batch : plan.batches) {
    // The finished runs are found among the folder's entries, not by a look for each run's
    // folder: a new batch of 1e9 runs is refused at once, not after an hour of stat calls.
    int64_t done = 0;
    if (!out_root.empty()) {
      const std::string batch_dir = BatchDir(out_root, batch);
      std::error_code ec;
      for (const fs::directory_entry& entry : fs::directory_iterator(batch_dir, ec)) {
        const std::string name = entry.path().filename().string();
        int64_t k = -1;
        if (!absl::StartsWith(name, "run_") || !absl::SimpleAtoi(name.substr(4), &k) || k < 0 ||
            k >= batch.runs || name != RunFolderName(k, batch.runs)) {
          continue;
        }
        if (CheckRunFolder(entry.path().string()).ok()) ++done;
      }
    }
    const int64_t to_do = batch.runs - done;
    estimate.runs_to_do += to_do;
    for (const nlohmann::json& output : batch.scene.value("outputs", nlohmann::json::array())) {
      if (output.is_object() && output.value("compression", std::string()) == "gzip") {
        estimate.compressed = true;
      }
    }
    if (to_do == 0) continue;
    const std::string where = batch.name.empty() ? "scene" : batch.name;
    VISIM_ASSIGN_OR_RETURN(const SceneParams scene,
                           ReadScene(SceneJsonForRun(batch.scene, 0), where, ""));
    VISIM_ASSIGN_OR_RETURN(const RunEstimate run, estimator.Estimate(scene));
    estimate.bytes += run.output_bytes * static_cast<double>(to_do);
  }
  return estimate;
}

absl::StatusOr<ExecuteResult> ExecuteRuns(const BatchPlan& plan, const std::string& out_root,
                                          const ExecuteOptions& options) {
  const int64_t total = plan.TotalRuns();
  const int64_t end = options.end_item < 0 ? total : std::min(options.end_item, total);
  if (options.first_item < 0 || options.first_item > end) {
    return absl::InvalidArgumentError(absl::StrCat("work items [", options.first_item, ", ", end,
                                                   ") are not within the plan's ", total));
  }
  ExecuteResult result;
  std::unique_ptr<BatchLock> lock;
  if (!options.items_locked) {
    VISIM_RETURN_IF_ERROR(CheckBatchFolder(out_root));
    VISIM_ASSIGN_OR_RETURN(lock, BatchLock::Acquire(out_root, options.first_item, end));
  }

  // Leftovers of interrupted runs, only of the runs this call owns (another array task may be
  // writing its own runs into the same folder right now).
  std::map<size_t, std::set<int64_t>> owned;
  for (int64_t item = options.first_item; item < end; ++item) {
    const auto [b, k] = plan.Locate(item);
    owned[b].insert(k);
  }
  for (const auto& [b, runs] : owned) {
    const std::string dir = BatchDir(out_root, plan.batches[b]);
    VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(dir));
    std::error_code ec;
    std::vector<fs::path> leftovers;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
      const int64_t k = LeftoverRunIndex(entry.path().filename().string());
      if (k >= 0 && runs.count(k)) leftovers.push_back(entry.path());
    }
    for (const fs::path& p : leftovers) {
      fs::remove_all(p, ec);
      if (ec) {
        return absl::FailedPreconditionError(
            absl::StrCat(p.string(), ": cannot remove an interrupted run: ", ec.message()));
      }
      ++result.cleaned_leftovers;
    }
  }

  // The shared files first, before any run links to them.
  for (const auto& [b, runs] : owned) {
    VISIM_RETURN_IF_ERROR(PrepareBatchSharedFiles(plan, b, out_root, options.cancel));
  }

  struct Todo {
    size_t batch;
    int64_t run;
    std::string dir;
  };
  std::vector<Todo> todo;
  for (int64_t item = options.first_item; item < end; ++item) {
    const auto [b, k] = plan.Locate(item);
    const std::string run_dir = absl::StrCat(BatchDir(out_root, plan.batches[b]), "/",
                                             RunFolderName(k, plan.batches[b].runs));
    const absl::Status folder = CheckRunFolder(run_dir);
    if (folder.ok()) {
      ++result.skipped;
      continue;
    }
    // Files of someone's own in it: making the run again would delete them.
    if (absl::IsFailedPrecondition(folder)) return folder;
    // Not there, or no longer what its run wrote (a file deleted or cut short since): the run
    // is made again, to the same bytes.
    if (!absl::IsNotFound(folder)) {
      if (result.damaged == 0) result.first_damage = std::string(folder.message());
      ++result.damaged;
    }
    todo.push_back({b, k, run_dir});
  }

  ProgressReporter progress("monte_carlo", static_cast<double>(end - options.first_item), "runs",
                            options.progress);
  progress.Skip(static_cast<double>(result.skipped));

  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  absl::Status first_error;
  const int threads = static_cast<int>(
      std::max<size_t>(1, std::min<size_t>(std::max(options.jobs, 1), todo.size())));
  const auto cancelled = [&options] {
    return options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed);
  };
  auto worker = [&] {
    while (!failed.load() && !cancelled()) {
      const size_t i = next.fetch_add(1);
      if (i >= todo.size()) return;
      const Todo& t = todo[i];
      const PlannedBatch& batch = plan.batches[t.batch];
      const std::string where = absl::StrCat(SettingPrefix(batch), "run ", t.run);
      absl::Status status;
      absl::StatusOr<SceneParams> scene = ReadScene(SceneJsonForRun(batch.scene, t.run), where, "");
      if (!scene.ok()) {
        status = scene.status();
      } else {
        RunOptions run_options;
        run_options.out_dir = t.dir;
        run_options.budget = options.run_budget;
        if (plan.layout == RunLayout::kShared) {
          SelectOutputs(OutputShare::kPerRun, &*scene);
          const std::string batch_dir = BatchDir(out_root, batch);
          run_options.before_commit = [batch_dir](const std::string& staging,
                                                  nlohmann::json* summary) {
            return LinkSharedFiles(batch_dir, staging, summary);
          };
        }
        // Parallel runs already use the cores; a lone run may use the second one.
        run_options.camera_lookahead = threads == 1;
        run_options.output_threads = threads == 1 ? RunOptions::kAutoOutputThreads : 0;
        run_options.cancel = options.cancel;
        status = RunScene(*scene, run_options).status();
      }
      if (!status.ok()) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (first_error.ok()) {
          first_error = absl::Status(status.code(), absl::StrCat(where, ": ", status.message()));
        }
        failed.store(true);
        return;
      }
      progress.Advance();
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  progress.Finish();
  if (cancelled()) {
    return absl::CancelledError(
        "interrupted: the runs in progress were removed and the finished ones kept; the same "
        "command again resumes the batch");
  }
  if (!first_error.ok()) return first_error;
  result.ran = static_cast<int64_t>(todo.size());
  return result;
}

nlohmann::json TimingsOnly(const nlohmann::json& batch_summary) {
  nlohmann::json per_run = nlohmann::json::array();
  for (const auto& run : batch_summary["per_run"]) {
    per_run.push_back({{"run_index", run["run_index"]},
                       {"dir", run["dir"]},
                       {"time_s", run.value("time_s", nlohmann::json::object())}});
  }
  return {{"batch", batch_summary["batch"]},
          {"per_run", std::move(per_run)},
          {"aggregates", {{"time_s", batch_summary["aggregates"]["time_s"]}}}};
}

nlohmann::json BatchSummaryJson(const PlannedBatch& batch,
                                const std::vector<nlohmann::json>& run_summaries) {
  nlohmann::json per_run = nlohmann::json::array();
  for (int64_t k = 0; k < static_cast<int64_t>(run_summaries.size()); ++k) {
    const nlohmann::json& s = run_summaries[k];
    nlohmann::json entry = {{"run_index", k},
                            {"dir", RunFolderName(k, batch.runs)},
                            {"seeds", RunSeedsJson(batch.scene, k)}};
    for (const char* key : {"counts", "time_s", "built"}) {
      if (s.is_object() && s.contains(key)) entry[key] = s[key];
    }
    per_run.push_back(std::move(entry));
  }
  nlohmann::json out;
  out["batch"] = batch.name;
  out["scene"] = batch.scene.value("name", std::string());
  out["runs"] = batch.runs;
  out["seed_rule"] = "run k: seed = base + k * 0x9e3779b97f4a7c15 (mod 2^64)";
  out["base_seeds"] = RunSeedsJson(batch.scene, 0);
  out["base_seeds"].erase("run_index");
  out["per_run"] = std::move(per_run);
  out["aggregates"] = {{"counts", Aggregate(run_summaries, "counts")},
                       {"time_s", Aggregate(run_summaries, "time_s")}};
  return out;
}

absl::Status MergeSummaries(const BatchPlan& plan, const std::string& out_root) {
  std::vector<std::string> missing;
  std::string first_damage;
  std::vector<nlohmann::json> batch_summaries;
  for (const PlannedBatch& batch : plan.batches) {
    const std::string dir = BatchDir(out_root, batch);
    // The runs' links must still lead to the files they were written against.
    if (plan.layout == RunLayout::kShared) VISIM_RETURN_IF_ERROR(VerifySharedTruth(dir));
    std::vector<nlohmann::json> runs;
    for (int64_t k = 0; k < batch.runs; ++k) {
      const std::string run = RunFolderName(k, batch.runs);
      const std::string path = absl::StrCat(dir, "/", run, "/summary.json");
      const absl::Status folder = CheckRunFolder(absl::StrCat(dir, "/", run));
      absl::StatusOr<nlohmann::json> summary =
          folder.ok() ? ReadJsonFile(path) : absl::StatusOr<nlohmann::json>(folder);
      if (!summary.ok()) {
        missing.push_back(batch.dir == "." ? run : absl::StrCat(batch.dir, "/", run));
        if (!folder.ok() && !absl::IsNotFound(folder) && first_damage.empty()) {
          first_damage = std::string(folder.message());
        }
        continue;
      }
      // Stage times live in timing.json beside the reproducible summary.json.
      if (!summary->contains("time_s")) {
        absl::StatusOr<nlohmann::json> timing =
            ReadJsonFile(absl::StrCat(dir, "/", run, "/timing.json"));
        if (timing.ok()) (*summary)["time_s"] = *std::move(timing);
      }
      runs.push_back(*std::move(summary));
    }
    if (!missing.empty()) continue;
    nlohmann::json summary = BatchSummaryJson(batch, runs);
    // Times differ from run to run (and between a resumed and a clean batch): they go to their
    // own file, so batch_summary.json is reproducible byte for byte like every other output.
    VISIM_RETURN_IF_ERROR(
        WriteFileAtomically(dir + "/batch_timing.json", TimingsOnly(summary).dump(2) + "\n"));
    summary = WithoutTimings(summary);
    VISIM_RETURN_IF_ERROR(WriteFileAtomically(dir + "/batch_summary.json", summary.dump(2) + "\n"));
    batch_summaries.push_back(std::move(summary));
  }
  if (!missing.empty()) {
    const size_t shown = std::min<size_t>(missing.size(), 10);
    return absl::FailedPreconditionError(
        absl::StrCat(out_root, ": ", missing.size(), " run(s) not complete (",
                     absl::StrJoin(missing.begin(), missing.begin() + shown, ", "),
                     missing.size() > shown ? ", ..." : "", "); run the batch again to finish them",
                     first_damage.empty() ? "" : absl::StrCat(" (", first_damage, ")")));
  }
  if (plan.batches.size() > 1 || plan.batches[0].dir != ".") {
    nlohmann::json batches = nlohmann::json::array();
    for (size_t i = 0; i < plan.batches.size(); ++i) {
      batches.push_back({{"name", plan.batches[i].name},
                         {"dir", plan.batches[i].dir},
                         {"runs", plan.batches[i].runs},
                         {"aggregates", batch_summaries[i]["aggregates"]}});
    }
    VISIM_RETURN_IF_ERROR(WriteFileAtomically(
        out_root + "/sweep_summary.json", nlohmann::json({{"batches", batches}}).dump(2) + "\n"));
  }
  return absl::OkStatus();
}

}  // namespace visim::batch
