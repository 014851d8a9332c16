#include "sim/run.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/echo.h"
#include "base/json_file.h"
#include "base/status_macros.h"
#include "base/stopwatch.h"
#include "io/atomic_file.h"
#include "io/progress.h"
#include "sim/run_budget.h"
#include "sim/simulator.h"
#include "sim/sink_thread.h"

namespace visim {
namespace {

using Clock = StopwatchClock;

// The output threads to start for RunOptions::output_threads and `parts` parts: no more than the
// parts (a part is fed by one thread at a time), none without parts.
int OutputThreads(int requested, size_t parts) {
  if (requested == RunOptions::kAutoOutputThreads) {
    requested = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) - 1);
  }
  return static_cast<int>(std::min<size_t>(std::max(0, requested), parts));
}

// The names at the top level of `dir`, sorted.
std::vector<std::string> TopLevelEntries(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// An earlier output at `dir` is replaced as a whole, so whatever a user put in it (an
// estimator's results beside the data) would go with it: without --overwrite it is replaced only
// when it holds nothing but what its run wrote, which its summary.json lists as "entries". A
// summary from before that list, or one that cannot be read, leaves the folder to
// StagedDirectory's own check, as before.
absl::Status CheckOnlyRunEntries(const std::string& dir) {
  const std::string marker = dir + "/" + StagedDirectory::kOutputMarker;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(marker, ec)) return absl::OkStatus();
  absl::StatusOr<nlohmann::json> summary = ReadJsonFile(marker);
  if (!summary.ok() || !summary->is_object() || !summary->contains("entries") ||
      !(*summary)["entries"].is_array()) {
    return absl::OkStatus();
  }
  std::set<std::string> written;
  for (const nlohmann::json& name : (*summary)["entries"]) {
    if (name.is_string()) written.insert(name.get<std::string>());
  }
  std::vector<std::string> added;
  for (const std::string& name : TopLevelEntries(dir)) {
    if (written.count(name) == 0) added.push_back(name);
  }
  if (added.empty()) return absl::OkStatus();
  return absl::FailedPreconditionError(absl::StrCat(
      dir, ": is an earlier visim output, but holds ", added.size(),
      added.size() == 1 ? " entry" : " entries", " its run did not write (",
      EchoValue(absl::StrJoin(added, ", ")),
      "); replacing the folder would delete them: move them out, choose another --out, or pass "
      "--overwrite"));
}

// An output's error named by its place in `outputs` and its type: a sink's message ("disk on
// fire") does not say which of the outputs it is.
absl::Status OutputError(const SceneParams& scene, size_t i, const absl::Status& status) {
  return WithPathPrefix(IndexPath("outputs", i), status, scene.outputs[i].type());
}

absl::StatusOr<RunSummary> RunSceneOrThrow(const SceneParams& scene, const RunOptions& options) {
  const auto run_start = Clock::now();
  const double run_start_cpu_s = ProcessCpuSeconds();
  // Before anything is built: replacing out_dir would delete what the run reads.
  if (!options.out_dir.empty()) {
    std::vector<InputFileRef> inputs = options.inputs;
    inputs.insert(inputs.end(), scene.inputs.begin(), scene.inputs.end());
    VISIM_RETURN_IF_ERROR(CheckOutputHoldsNoInput(options.out_dir, inputs));
  }
  VISIM_ASSIGN_OR_RETURN(
      std::unique_ptr<Simulator> sim,
      Simulator::Create(scene, SimulatorOptions{options.camera_lookahead, options.budget}));

  // Outputs are built and opened only when there is somewhere to write.
  std::optional<StagedDirectory> out;
  std::vector<std::unique_ptr<OutputSink>> sinks;
  CpuWall output;
  if (!options.out_dir.empty()) {
    if (!options.overwrite) VISIM_RETURN_IF_ERROR(CheckOnlyRunEntries(options.out_dir));
    VISIM_ASSIGN_OR_RETURN(StagedDirectory staged,
                           StagedDirectory::Create(options.out_dir, options.overwrite));
    out.emplace(std::move(staged));
    OutputContext context = sim->output_context();
    context.dir = out->path();
    for (size_t i = 0; i < scene.outputs.size(); ++i) {
      VISIM_ASSIGN_OR_RETURN(std::unique_ptr<OutputSink> sink,
                             scene.outputs[i].Create(IndexPath("outputs", i)));
      VISIM_RETURN_IF_ERROR(OutputError(scene, i, sink->Open(context)));
      sinks.push_back(std::move(sink));
    }
  }

  // The events go to the sinks' parts, which the output threads may feed at the same time.
  std::vector<EventSink*> parts;
  for (auto& sink : sinks) {
    for (EventSink* part : sink->Parts()) parts.push_back(part);
  }
  // Declared after the sinks, so it is gone (its workers joined) before they are.
  std::optional<SinkThread> sink_thread;
  const int output_threads = OutputThreads(options.output_threads, parts.size());
  if (output_threads > 0) sink_thread.emplace(parts, output_threads);
  const auto on_imu = [&](const ImuSample& s) {
    if (sink_thread.has_value()) return sink_thread->OnImu(s);
    for (EventSink* part : parts) part->OnImu(s);
  };
  const auto on_frame = [&](const CameraFrame& f) {
    if (sink_thread.has_value()) return sink_thread->OnFrame(f);
    for (EventSink* part : parts) part->OnFrame(f);
  };
  const auto on_image = [&](const CameraImage& i) {
    if (sink_thread.has_value()) return sink_thread->OnImage(i);
    for (EventSink* part : parts) part->OnImage(i);
  };

  const TimeNs span = std::max<TimeNs>(1, sim->end_time() - sim->start_time());
  ProgressReporter progress(absl::StrCat("visim ", scene.name), NanosToSeconds(span), "sim s",
                            options.progress);
  const Stopwatch loop_clock;
  Simulator::Event event;
  int64_t events = 0;
  while (sim->Next(&event)) {
    if (options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed)) {
      return absl::CancelledError("interrupted; the partial output was removed");
    }
    if (event.imu != nullptr) {
      on_imu(*event.imu);
      if ((++events & 0xfff) == 0) {
        progress.Set(NanosToSeconds(event.imu->t - sim->start_time()));
      }
    } else {
      on_frame(*event.frame);
      if (event.image != nullptr) on_image(*event.image);
    }
  }
  if (sim->status().ok()) progress.Set(NanosToSeconds(span));
  progress.Finish();
  VISIM_RETURN_IF_ERROR(sim->status());
  const CpuWall loop = loop_clock.Elapsed();

  if (sim->Empty()) {
    return absl::FailedPreconditionError(
        absl::StrCat("scene \"", EchoValue(scene.name),
                     "\": nothing was simulated (0 IMU samples, 0 camera "
                     "frames between ",
                     NanosToSeconds(sim->start_time()), " s and ", NanosToSeconds(sim->end_time()),
                     " s); no output written"));
  }
  RunSummary summary;
  summary.json = sim->Summary();
  summary.warnings = sim->Warnings();
  // Rendering is most of such a run's time, and `outputs` set by hand drops the default image
  // writer.
  if (scene.render.has_value() && ImageWriters(scene) == 0) {
    summary.warnings.push_back(
        "render: no output writes the rendered images (list \"euroc_images\" in outputs, or give "
        "a rosbag output an image_topic): they were rendered only for the features' occlusion "
        "and row times");
  }
  const Stopwatch close_clock;
  double output_thread_cpu_s = 0.0, busiest_output_thread_cpu_s = 0.0;
  if (sink_thread.has_value()) {
    sink_thread->Finish();
    output_thread_cpu_s = sink_thread->worker_cpu_s();
    busiest_output_thread_cpu_s = sink_thread->busiest_worker_cpu_s();
  }
  for (size_t i = 0; i < sinks.size(); ++i) {
    VISIM_RETURN_IF_ERROR(OutputError(scene, i, sinks[i]->Close(&summary.json["outputs"])));
  }
  output = close_clock.Elapsed();
  nlohmann::json& times = summary.json["time_s"];
  // The loop's time beyond what the simulator measured for its own stages is the sinks' share
  // (the sinks run on this thread, so its CPU clock is theirs too).
  auto stage_sum = [&times](const char* suffix) {
    double sum = 0.0;
    for (const char* stage : {"imu", "cameras", "render"}) {
      sum += times.value(absl::StrCat(stage, suffix), 0.0);
    }
    return sum;
  };
  times["output"] = output.wall_s + std::max(0.0, loop.wall_s - stage_sum(""));
  // The stages' CPU is sampled (IntervalTimer) and may exceed the loop's, which holds them, by the
  // sampling's error, most on a loaded machine: scaled down to fit, so that the stages plus output
  // add up to no more than this thread used, and the loop's residual is never negative. (Left as
  // they were, the excess was taken from the output's share, down to 0 s on a busy machine.)
  const double stages_cpu = stage_sum("_cpu");
  if (stages_cpu > loop.cpu_s) {
    const double scale = loop.cpu_s / stages_cpu;
    for (const char* stage : {"imu", "cameras", "render"}) {
      const std::string key = absl::StrCat(stage, "_cpu");
      if (times.contains(key)) times[key] = times[key].get<double>() * scale;
    }
  }
  // With the output thread, the loop's residual is the copying of events for it; its own CPU
  // (the formatting and writing) is added.
  times["output_cpu"] =
      std::max(0.0, output.cpu_s + loop.cpu_s - stage_sum("_cpu") + output_thread_cpu_s);
  if (sink_thread.has_value()) {
    times["output_threads"] = output_threads;
    times["output_thread_cpu"] = output_thread_cpu_s;
    times["output_thread_cpu_max"] = busiest_output_thread_cpu_s;
  }
  times["total"] = SecondsSince(run_start);
  times["total_cpu"] = ProcessCpuSeconds() - run_start_cpu_s;

  const nlohmann::json& counts = summary.json["counts"];
  summary.one_line = absl::StrCat("scene \"", EchoValue(scene.name),
                                  "\": ", counts.value("imu_samples", int64_t{0}), " IMU samples, ",
                                  counts.value("camera_frames", int64_t{0}), " camera frames, ",
                                  counts.value("observations", int64_t{0}), " observations in ",
                                  times["total"].get<double>(), " s");
  if (out.has_value()) {
    VISIM_RETURN_IF_ERROR(WriteFileAtomically(out->path() + "/resolved_config.json",
                                              WriteParams(scene).dump(2) + "\n"));
    if (options.before_commit) {
      VISIM_RETURN_IF_ERROR(options.before_commit(out->path(), &summary.json));
    }
    // What the folder holds at its top level once complete (CheckOnlyRunEntries), and each
    // entry's files and bytes but those of the two files written next (CheckRunFolder).
    std::vector<std::string> entries = TopLevelEntries(out->path());
    nlohmann::json& contents = summary.json["contents"];
    contents = nlohmann::json::object();
    for (const std::string& entry : entries) {
      const TreeContents held = ContentsOf(out->path() + "/" + entry);
      contents[entry] = {{"files", held.files}, {"bytes", held.bytes}};
    }
    for (const char* name : {StagedDirectory::kOutputMarker, "timing.json"}) {
      if (std::find(entries.begin(), entries.end(), name) == entries.end()) entries.push_back(name);
    }
    std::sort(entries.begin(), entries.end());
    summary.json["entries"] = entries;
    // Stage times differ from run to run; they go to their own file so that everything else in
    // the folder is byte-identical for the same scene and seeds.
    nlohmann::json deterministic = summary.json;
    deterministic.erase("time_s");
    VISIM_RETURN_IF_ERROR(
        WriteFileAtomically(out->path() + "/summary.json", deterministic.dump(2) + "\n"));
    VISIM_RETURN_IF_ERROR(
        WriteFileAtomically(out->path() + "/timing.json", summary.json["time_s"].dump(2) + "\n"));
    VISIM_RETURN_IF_ERROR(out->Commit());
  }
  return summary;
}

}  // namespace

absl::StatusOr<RunSummary> RunScene(const SceneParams& scene, const RunOptions& options) {
  // A plugin's exception (from a noise process, a lens, an output; an output thread's comes
  // here through SinkThread) unwinds RunSceneOrThrow, whose staging folder then goes, as on
  // any failed run, instead of std::terminate leaving it behind.
  try {
    return RunSceneOrThrow(scene, options);
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat(
        "a plugin threw an exception during the run: ", e.what(), "; no output written"));
  } catch (...) {
    return absl::InternalError(
        "a plugin threw an exception (not a std::exception) during the run; no output written");
  }
}

absl::Status CheckRunFolder(const std::string& dir) {
  const std::string marker = dir + "/" + StagedDirectory::kOutputMarker;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(marker, ec)) {
    return absl::NotFoundError(absl::StrCat(dir, ": no ", StagedDirectory::kOutputMarker));
  }
  absl::StatusOr<nlohmann::json> summary = ReadJsonFile(marker);
  if (!summary.ok()) return absl::DataLossError(summary.status().message());
  if (!summary->is_object() || !summary->contains("contents")) return absl::OkStatus();
  const nlohmann::json& listed = (*summary)["contents"];
  if (!listed.is_object()) {
    return absl::DataLossError(absl::StrCat(marker, ": \"contents\" is not an object"));
  }
  for (const auto& [entry, expected] : listed.items()) {
    const TreeContents held = ContentsOf(dir + "/" + entry);
    const int64_t files = expected.value("files", int64_t{-1});
    const int64_t bytes = expected.value("bytes", int64_t{-1});
    if (held.files != files || held.bytes != bytes) {
      const std::string differs =
          absl::StrCat(dir, "/", entry, " holds ", held.files, " file(s) of ", held.bytes,
                       " bytes; its run wrote ", files, " of ", bytes, " (summary.json)");
      // More files than the run wrote: someone put theirs there, which making the run again
      // would delete.
      if (held.files > files) {
        return absl::FailedPreconditionError(
            absl::StrCat(differs,
                         ": files were added there; move yours out, or remove the run "
                         "folder to have it made again"));
      }
      return absl::DataLossError(differs);
    }
    if (!held.broken_link.empty()) {
      return absl::DataLossError(absl::StrCat(held.broken_link, ": a link to a file that is gone"));
    }
  }
  return absl::OkStatus();
}

}  // namespace visim
