// `monte_carlo`: N runs of one scene (or of every setting of a sweep), locally on several threads
// or as a Slurm job array, each run into its own dataset folder, plus batch summaries.
// See batch/plan.h for the seeds of run k and batch/monte_carlo.h for the output layout.

#include <unistd.h>

#include <atomic>
#include <climits>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "base/input_file.h"
#include "base/json_file.h"
#include "base/status_macros.h"
#include "batch/monte_carlo.h"
#include "batch/plan.h"
#include "batch/slurm.h"
#include "batch/sweep.h"
#include "io/atomic_file.h"
#include "sim/default_scene.h"
#include "sim/run_budget.h"
#include "sim/scene.h"
#include "tools/cli.h"
#include "tools/progress_flags.h"

ABSL_FLAG(std::string, config, "", "scene JSON file; empty runs the embedded default scene");
ABSL_FLAG(int64_t, runs, 10, "runs per batch; run k uses seeds.run_index = k");
ABSL_FLAG(std::string, out, "", "output folder (required); an existing batch there is resumed");
ABSL_FLAG(
    double, max_output_gb, 200,
    "limit of what the whole batch writes [GB], and of each run: estimated from the rates and "
    "durations before any run starts, and a batch above it is refused with the estimate");
ABSL_FLAG(int32_t, jobs, 0, "runs at a time on this machine; 0: one per core");
ABSL_FLAG(std::string, sweep, "",
          "JSON list of merge patches of the scene; each setting becomes one batch");
ABSL_FLAG(std::vector<std::string>, plugin, {}, "shared libraries of extra plugins to load first");
ABSL_FLAG(bool, slurm, false, "run as a Slurm job array instead of on this machine");
ABSL_FLAG(int64_t, runs_per_task, 10, "--slurm: runs per array task");
ABSL_FLAG(int32_t, max_parallel_tasks, 0, "--slurm: array tasks at a time (%K); 0: no limit");
ABSL_FLAG(int32_t, slurm_cpus_per_task, 1, "--slurm: CPUs per task (the task's threads)");
ABSL_FLAG(std::string, slurm_partition, "", "--slurm: partition; empty: the default one");
ABSL_FLAG(std::string, slurm_time, "", "--slurm: time limit per task, e.g. 01:00:00");
ABSL_FLAG(std::vector<std::string>, sbatch_args, {},
          "--slurm: more #SBATCH directives, comma separated (e.g. --mem=2G)");
ABSL_FLAG(std::string, sbatch, "sbatch", "--slurm: the sbatch command");
ABSL_FLAG(bool, slurm_submit, true, "--slurm: submit the script (else only write it)");
ABSL_FLAG(bool, slurm_wait, true,
          "--slurm: wait for the array (sbatch --wait) and merge; else merge later with "
          "--merge_only");
ABSL_FLAG(std::string, layout, "",
          "run folders: shared (what the seeds do not change written once into shared/, every "
          "run linking to it) or full (every run folder complete on its own); empty: shared for "
          "a new batch, the batch's own layout when resuming");
ABSL_FLAG(std::string, csv_compression, "",
          "none or gzip: the \"compression\" of every euroc output of the scene (its CSV files "
          "as <name>.csv.gz); empty: as the batch being resumed has it, else as the scene says");
ABSL_FLAG(bool, merge_only, false, "only build the batch summaries of the batch in --out");
// Worker mode, used by the Slurm array tasks.
ABSL_FLAG(std::string, plan, "", "worker mode: the batch_plan.json to run a block of");
ABSL_FLAG(int64_t, task_index, -1, "worker mode: the array task index");

namespace {

constexpr char kTool[] = "monte_carlo";
constexpr char kUsage[] =
    "monte_carlo --out=DIR [--config=scene.json] [--runs=N] [--jobs=K] [--sweep=sweep.json]\n"
    "            [--layout=shared|full] [--csv_compression=none|gzip]\n"
    "            [--slurm [--runs_per_task=R] [--max_parallel_tasks=K] ...] [--merge_only]\n"
    "Runs a scene N times (run k with seeds.run_index = k) into DIR/run_0000 ..., and writes\n"
    "DIR/batch_summary.json. Running it again resumes: complete runs are kept. With the shared\n"
    "layout (the default) what the seeds do not change is written once into DIR/shared/ and every\n"
    "run folder links to it.\n"
    "Exit codes: 0 ok, 2 bad usage / config / input, 1 runtime failure.";

// The scene, and its text in `text` (for the lines its errors name).
absl::StatusOr<nlohmann::json> LoadSceneJson(std::string* source, std::string* base_dir,
                                             std::string* text) {
  const std::string config = absl::GetFlag(FLAGS_config);
  if (config.empty()) {
    *source = "embedded default scene";
    base_dir->clear();
    *text = visim::DefaultSceneJson();
    return visim::ParseJson(*text, *source);
  }
  *source = visim::cli::ResolveUserPath(config);
  const size_t slash = source->find_last_of('/');
  *base_dir = slash == std::string::npos ? "." : source->substr(0, slash);
  return visim::ReadJsonFile(*source, text);
}

std::string SelfPath() {
  char buffer[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) return "";
  return std::string(buffer, n);
}

// --csv_compression, or when it is empty the compression of the batch being resumed (its euroc
// outputs', as its plan records them) when every batch of it has the same one, so that a batch
// resumes as it began without the flag. (A sweep whose settings differ in it resumes as the
// scene and the sweep say.)
absl::StatusOr<std::string> ChooseCsvCompression(const std::string& out_root) {
  const std::string flag = absl::GetFlag(FLAGS_csv_compression);
  const std::string plan_path = out_root + "/batch_plan.json";
  if (!flag.empty() || access(plan_path.c_str(), F_OK) != 0) return flag;
  VISIM_ASSIGN_OR_RETURN(const visim::batch::BatchPlan existing, visim::batch::ReadPlan(plan_path));
  std::set<nlohmann::json> found;  // null where an output sets none
  for (const visim::batch::PlannedBatch& batch : existing.batches) {
    const nlohmann::json outputs = batch.scene.value("outputs", nlohmann::json());
    if (!outputs.is_array()) continue;
    for (const nlohmann::json& output : outputs) {
      if (output.is_object() && output.value("type", std::string()) == "euroc") {
        found.insert(output.value("compression", nlohmann::json()));
      }
    }
  }
  // One value, set by the flag (or the scene) when the batch began; none set, nothing to keep.
  if (found.size() != 1 || !found.begin()->is_string()) return flag;
  return found.begin()->get<std::string>();
}

// `compression` (--csv_compression) applied to the scene (whose default outputs are listed when it
// has none), before the plan is made, so the plan records what the runs write.
absl::Status ApplyCsvCompression(const std::string& compression, nlohmann::json* scene) {
  if (compression.empty()) return absl::OkStatus();
  if (compression != "none" && compression != "gzip") {
    return absl::InvalidArgumentError(
        absl::StrCat("--csv_compression=", compression, ": expected none or gzip"));
  }
  if (!scene->contains("outputs")) {
    (*scene)["outputs"] = visim::SceneParams::DefaultOutputs(scene->contains("render"));
  }
  for (nlohmann::json& output : (*scene)["outputs"]) {
    // A bare "euroc" is that output with its defaults: give it the compression too.
    if (output.is_string() && output.get<std::string>() == "euroc") {
      output = nlohmann::json{{"type", "euroc"}};
    }
    if (output.is_object() && output.value("type", std::string()) == "euroc") {
      output["compression"] = compression;
      // A gzip level the scene gave means nothing without gzip (and would be refused).
      if (compression == "none") output.erase("compression_level");
    }
  }
  return absl::OkStatus();
}

// --layout, or when it is empty the layout of the batch being resumed (shared for a new one).
absl::StatusOr<visim::batch::RunLayout> ChooseLayout(const std::string& out_root) {
  const std::string flag = absl::GetFlag(FLAGS_layout);
  if (!flag.empty()) {
    auto layout = visim::batch::ParseRunLayout(flag);
    if (!layout.ok())
      return absl::InvalidArgumentError(absl::StrCat("--", layout.status().message()));
    return layout;
  }
  const std::string plan_path = out_root + "/batch_plan.json";
  if (access(plan_path.c_str(), F_OK) != 0) return visim::batch::RunLayout::kShared;
  VISIM_ASSIGN_OR_RETURN(const visim::batch::BatchPlan existing, visim::batch::ReadPlan(plan_path));
  return existing.layout;
}

// Refuses a batch whose estimated output is over --max_output_gb, before anything is written,
// and warns when the estimate is more than the disk has free (the estimate is an upper one).
// Runs already complete in `out_root` (a resumed batch) write nothing and are not counted.
absl::Status CheckBatchOutput(const visim::batch::BatchPlan& plan, const std::string& out_root,
                              double max_output_bytes) {
  VISIM_ASSIGN_OR_RETURN(const visim::batch::PlanOutputEstimate estimate,
                         visim::batch::EstimatePlanOutput(plan, out_root));
  if (estimate.runs_to_do == 0) return absl::OkStatus();
  const int64_t runs = plan.TotalRuns();
  std::string what = estimate.runs_to_do == runs
                         ? absl::StrCat(runs, runs == 1 ? " run" : " runs")
                         : absl::StrCat(estimate.runs_to_do, " of ", runs, " runs still to do");
  if (plan.batches.size() > 1) absl::StrAppend(&what, " in ", plan.batches.size(), " batches");
  absl::StrAppend(&what, "; an upper estimate");
  if (plan.layout == visim::batch::RunLayout::kShared || estimate.compressed) {
    absl::StrAppend(&what, " of plain files, which ",
                    plan.layout == visim::batch::RunLayout::kShared && estimate.compressed
                        ? "the shared layout and gzip shrink"
                    : estimate.compressed ? "gzip shrinks"
                                          : "the shared layout shrinks");
  }
  if (estimate.bytes > max_output_bytes) {
    return absl::InvalidArgumentError(
        absl::StrCat("the batch would write about ", visim::Gigabytes(estimate.bytes), " (", what,
                     "), over the limit of ", visim::Gigabytes(max_output_bytes),
                     ": fewer --runs, a shorter duration_s or lower rates, or raise the limit "
                     "(--max_output_gb)"));
  }
  const double free_bytes = visim::FreeBytesAt(out_root);
  if (free_bytes >= 0 && estimate.bytes > free_bytes) {
    std::fprintf(stderr, "%s: warning: the batch may write up to %s (%s), and %s has %s free\n",
                 kTool, visim::Gigabytes(estimate.bytes).c_str(), what.c_str(), out_root.c_str(),
                 visim::Gigabytes(free_bytes).c_str());
  }
  return absl::OkStatus();
}

// A failed batch's exit: the message, then, if a signal stopped it, death by that signal (so a
// shell or Slurm sees the usual status).
int FailOrReraise(const absl::Status& status) {
  const int code = visim::cli::Fail(kTool, status);
  visim::cli::ReraiseCaughtSignal();
  return code;
}

int Worker(const std::string& out_root, const visim::ProgressOptions& progress) {
  const std::string plan_path = visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_plan));
  auto plan = visim::batch::ReadPlan(plan_path);
  if (!plan.ok()) return visim::cli::Fail(kTool, plan.status());
  const int64_t task = absl::GetFlag(FLAGS_task_index);
  const int64_t per_task = absl::GetFlag(FLAGS_runs_per_task);
  if (task < 0 || per_task < 1) {
    return visim::cli::Fail(kTool,
                            absl::InvalidArgumentError("worker mode needs --task_index >= 0 and "
                                                       "--runs_per_task >= 1"));
  }
  const absl::StatusOr<double> max_output_bytes =
      visim::cli::GigabytesFlag("max_output_gb", absl::GetFlag(FLAGS_max_output_gb));
  if (!max_output_bytes.ok()) return visim::cli::Fail(kTool, max_output_bytes.status());
  visim::batch::ExecuteOptions options;
  options.run_budget.max_output_bytes = *max_output_bytes;
  options.jobs = std::max(1, absl::GetFlag(FLAGS_jobs));
  options.first_item = std::min(task * per_task, plan->TotalRuns());
  options.end_item = std::min((task + 1) * per_task, plan->TotalRuns());
  options.progress = progress;
  options.cancel = visim::cli::InstallInterruptFlag();
  auto result = visim::batch::ExecuteRuns(*plan, out_root, options);
  if (!result.ok()) return FailOrReraise(result.status());
  std::fprintf(stderr, "%s: task %lld: %lld run(s) done, %lld already complete\n", kTool,
               static_cast<long long>(task), static_cast<long long>(result->ran),
               static_cast<long long>(result->skipped));
  return visim::cli::kExitOk;
}

int Merge(const visim::batch::BatchPlan& plan, const std::string& out_root) {
  const absl::Status merged = visim::batch::MergeSummaries(plan, out_root);
  if (!merged.ok()) return visim::cli::Fail(kTool, merged);
  std::fprintf(stderr, "%s: %lld run(s) in %zu batch(es) -> %s\n", kTool,
               static_cast<long long>(plan.TotalRuns()), plan.batches.size(), out_root.c_str());
  return visim::cli::kExitOk;
}

int RunOnSlurm(const visim::batch::BatchPlan& plan, const std::string& out_root) {
  visim::batch::SlurmJobOptions options;
  options.worker_binary = SelfPath();
  for (const std::string& library : absl::GetFlag(FLAGS_plugin)) {
    options.worker_args.push_back("--plugin=" + visim::cli::ResolveUserPath(library));
  }
  // The tasks' runs get the same limit (the batch was checked against it before submitting).
  options.worker_args.push_back(
      absl::StrCat("--max_output_gb=", absl::GetFlag(FLAGS_max_output_gb)));
  options.runs_per_task = absl::GetFlag(FLAGS_runs_per_task);
  options.max_parallel_tasks = absl::GetFlag(FLAGS_max_parallel_tasks);
  options.cpus_per_task = absl::GetFlag(FLAGS_slurm_cpus_per_task);
  options.partition = absl::GetFlag(FLAGS_slurm_partition);
  options.time_limit = absl::GetFlag(FLAGS_slurm_time);
  options.extra_sbatch = absl::GetFlag(FLAGS_sbatch_args);
  auto script = visim::batch::SbatchScript(options, out_root, plan.TotalRuns());
  if (!script.ok()) return visim::cli::Fail(kTool, script.status());
  const std::string slurm_dir = out_root + "/slurm";
  absl::Status status = visim::EnsureWritableDirectory(slurm_dir);
  if (status.ok()) status = visim::WriteFileAtomically(slurm_dir + "/job.sbatch", *script);
  if (!status.ok()) return visim::cli::Fail(kTool, status);
  if (!absl::GetFlag(FLAGS_slurm_submit)) {
    std::fprintf(stderr, "%s: wrote %s/job.sbatch (not submitted)\n", kTool, slurm_dir.c_str());
    return visim::cli::kExitOk;
  }
  const bool wait = absl::GetFlag(FLAGS_slurm_wait);
  status =
      visim::batch::SubmitJobArray(absl::GetFlag(FLAGS_sbatch), slurm_dir + "/job.sbatch", wait);
  if (!status.ok()) return visim::cli::Fail(kTool, status);
  if (!wait) {
    std::fprintf(stderr, "%s: submitted; when it is done run again with --merge_only --out=%s\n",
                 kTool, out_root.c_str());
    return visim::cli::kExitOk;
  }
  return Merge(plan, out_root);
}

int Main(int argc, char** argv) {
  std::vector<std::string> positional;
  if (!visim::cli::ParseFlags(argc, argv, kUsage, &positional)) return visim::cli::kExitBadInput;
  if (!visim::cli::CheckNoPositional(kTool, positional, kUsage)) return visim::cli::kExitBadInput;
  const absl::Status loaded = visim::cli::LoadPlugins(absl::GetFlag(FLAGS_plugin));
  if (!loaded.ok()) return visim::cli::Fail(kTool, loaded);
  if (absl::GetFlag(FLAGS_out).empty()) {
    std::fprintf(stderr, "%s: --out is required\n\n%s\n", kTool, kUsage);
    return visim::cli::kExitBadInput;
  }
  const std::string out_root = visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_out));
  const auto progress = visim::cli::ProgressOptionsFromFlags();
  if (!progress.ok()) return visim::cli::Fail(kTool, progress.status());

  if (!absl::GetFlag(FLAGS_plan).empty()) return Worker(out_root, *progress);
  if (absl::GetFlag(FLAGS_merge_only)) {
    auto plan = visim::batch::ReadPlan(out_root + "/batch_plan.json");
    if (!plan.ok()) return visim::cli::Fail(kTool, plan.status());
    return Merge(*plan, out_root);
  }

  std::string source, base_dir;
  std::string scene_text;
  auto scene = LoadSceneJson(&source, &base_dir, &scene_text);
  if (!scene.ok()) return visim::cli::Fail(kTool, scene.status());
  auto compression = ChooseCsvCompression(out_root);
  if (!compression.ok()) return visim::cli::Fail(kTool, compression.status());
  const absl::Status compressed = ApplyCsvCompression(*compression, &*scene);
  if (!compressed.ok()) return visim::cli::Fail(kTool, compressed);
  std::vector<visim::batch::SweepSetting> sweep;
  const bool has_sweep = !absl::GetFlag(FLAGS_sweep).empty();
  if (has_sweep) {
    auto read =
        visim::batch::ReadSweepFile(visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_sweep)));
    if (!read.ok()) return visim::cli::Fail(kTool, read.status());
    sweep = *std::move(read);
  }
  const visim::JsonLines scene_lines(scene_text);
  auto plan = visim::batch::MakePlan(
      *scene, source, base_dir, has_sweep ? &sweep : nullptr, absl::GetFlag(FLAGS_runs),
      [&scene_lines](absl::string_view path) { return scene_lines.Describe(path); });
  if (!plan.ok()) return visim::cli::Fail(kTool, plan.status());
  // The runs read these files again and again, and a failed new batch removes what it wrote:
  // --out must hold none of them.
  std::vector<visim::InputFileRef> inputs =
      visim::cli::CommandInputs(absl::GetFlag(FLAGS_config), absl::GetFlag(FLAGS_plugin));
  if (has_sweep) {
    inputs.push_back({"--sweep", visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_sweep))});
  }
  auto scene_inputs = visim::batch::PlanInputs(*plan);
  if (!scene_inputs.ok()) return visim::cli::Fail(kTool, scene_inputs.status());
  inputs.insert(inputs.end(), scene_inputs->begin(), scene_inputs->end());
  const absl::Status inputs_kept = visim::CheckOutputHoldsNoInput(out_root, inputs);
  if (!inputs_kept.ok()) return visim::cli::Fail(kTool, inputs_kept);
  for (const std::string& warning :
       visim::batch::RunIndexWarnings(*scene, has_sweep ? &sweep : nullptr)) {
    std::fprintf(stderr, "%s: warning: %s\n", kTool, warning.c_str());
  }
  auto layout = ChooseLayout(out_root);
  if (!layout.ok()) return visim::cli::Fail(kTool, layout.status());
  plan->layout = *layout;
  const absl::StatusOr<double> max_output_bytes =
      visim::cli::GigabytesFlag("max_output_gb", absl::GetFlag(FLAGS_max_output_gb));
  if (!max_output_bytes.ok()) return visim::cli::Fail(kTool, max_output_bytes.status());
  const absl::Status fits = CheckBatchOutput(*plan, out_root, *max_output_bytes);
  if (!fits.ok()) return visim::cli::Fail(kTool, fits);
  // The runs are locked before the plan is written, so that a second batch started on the same
  // folder is refused before it can change the plan of runs this one is running. A Slurm
  // submission holds the lock only while it writes the plan: its array tasks lock their own runs.
  const absl::Status folder = visim::batch::CheckBatchFolder(out_root);
  if (!folder.ok()) return visim::cli::Fail(kTool, folder);
  // A new batch whose scene fails before any run is in place (a dynamics check, a scene that
  // simulates nothing) is removed again, so that the same --out takes the fixed scene.
  visim::batch::BatchFolderBefore before = visim::batch::NoteBatchFolder(out_root);
  auto lock = visim::batch::BatchLock::Acquire(out_root, 0, plan->TotalRuns());
  if (!lock.ok()) return visim::cli::Fail(kTool, lock.status());
  // Looked at again under the lock: a plan written since (by a batch that has released its lock)
  // is another batch's, never removed.
  before.had_plan = visim::batch::NoteBatchFolder(out_root).had_plan;
  const auto fail = [&](const absl::Status& status) {
    if (absl::IsCancelled(status)) return FailOrReraise(status);  // Ctrl-C: resumable as it is
    const absl::StatusOr<bool> removed = visim::batch::RemoveUnfinishedNewBatch(*plan, before);
    if (!removed.ok()) {
      return FailOrReraise(absl::Status(
          status.code(), absl::StrCat(status.message(), "; removing the new batch again failed: ",
                                      removed.status().message())));
    }
    if (!*removed) return FailOrReraise(status);
    return FailOrReraise(absl::Status(
        status.code(),
        absl::StrCat(status.message(), "; no run had finished, so ", out_root, " is as it was")));
  };
  // From here on Ctrl-C stops the batch with its staging folders removed (the shared folder's
  // too), and says so.
  const std::atomic<bool>* cancel = visim::cli::InstallInterruptFlag();
  absl::Status written = visim::batch::WritePlan(*plan, out_root);
  // Written here, before any run or array task starts, so that the runs only read it.
  if (written.ok()) written = visim::batch::PrepareSharedFiles(*plan, out_root, cancel);
  if (!written.ok()) return fail(written);

  if (absl::GetFlag(FLAGS_slurm)) {
    lock->reset();
    return RunOnSlurm(*plan, out_root);
  }

  visim::batch::ExecuteOptions options;
  options.items_locked = true;
  options.run_budget.max_output_bytes = *max_output_bytes;
  const int jobs = absl::GetFlag(FLAGS_jobs);
  options.jobs = jobs > 0 ? jobs : std::max(1u, std::thread::hardware_concurrency());
  options.progress = *progress;
  options.cancel = cancel;
  auto result = visim::batch::ExecuteRuns(*plan, out_root, options);
  if (!result.ok()) return fail(result.status());
  if (result->skipped > 0 || result->cleaned_leftovers > 0 || result->damaged > 0) {
    std::fprintf(stderr, "%s: resumed: %lld run(s) were complete, %lld interrupted run(s) redone\n",
                 kTool, static_cast<long long>(result->skipped),
                 static_cast<long long>(result->cleaned_leftovers));
  }
  if (result->damaged > 0) {
    std::fprintf(stderr,
                 "%s: %lld run folder(s) had changed since they were written, and were made "
                 "again (the first: %s)\n",
                 kTool, static_cast<long long>(result->damaged), result->first_damage.c_str());
  }
  return Merge(*plan, out_root);
}

}  // namespace

int main(int argc, char** argv) {
  return visim::cli::CatchExceptions(kTool, [&] { return Main(argc, argv); });
}
