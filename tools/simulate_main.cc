// `simulate`: runs one scene end to end. Linked with a chosen set of plugins by the
// visim_simulator() macro (tools/simulator.bzl); //tools:simulate links the built-in ones that
// need no large library and loads the others on demand (tools/optional_plugins_on_demand.cc).

#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "base/echo.h"
#include "base/json_file.h"
#include "plugins/catalog.h"
#include "sim/default_scene.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "tools/cli.h"
#include "tools/progress_flags.h"

ABSL_FLAG(std::string, config, "", "scene JSON file; empty runs the embedded default scene");
ABSL_FLAG(std::string, out, "visim_out",
          "output folder (replaced as a whole when the run succeeds)");
ABSL_FLAG(bool, list_plugins, false, "print every plugin category, name, description and default");
ABSL_FLAG(bool, print_config, false,
          "print the resolved scene config (defaults filled in) and exit");
ABSL_FLAG(std::vector<std::string>, plugin, {}, "shared libraries of extra plugins to load first");
ABSL_FLAG(std::string, seed, "",
          "if given (a whole number >= 0), overrides the scene's measurement seed");
ABSL_FLAG(double, max_output_gb, visim::RunBudget().max_output_bytes / 1e9,
          "refuse a run whose estimated output exceeds this many GB");
ABSL_FLAG(double, max_memory_gb, visim::RunBudget().max_memory_bytes / 1e9,
          "refuse a run whose estimated memory for per-frame buffers exceeds this many GB");
ABSL_FLAG(bool, overwrite, false,
          "replace --out even if it is a non-empty folder that is not an earlier visim output");
ABSL_FLAG(bool, camera_lookahead, true,
          "compute the cameras' frame visibility on a second thread (outputs are identical)");
ABSL_FLAG(bool, output_thread, true,
          "false: format and write the outputs on the main thread (as --output_threads=0)");
ABSL_FLAG(std::string, output_threads, "auto",
          "threads that format and write the outputs, the files shared out among them (the files "
          "are identical): auto (one a core but the first, at least one), or a count; 0 writes "
          "them on the main thread");

namespace {

constexpr char kTool[] = "simulate";
constexpr char kUsage[] =
    "simulate [--config=scene.json] [--out=DIR] [--list_plugins] [--print_config] "
    "[--plugin=lib.so,...] [--seed=N] [--camera_lookahead=false] [--output_threads=N]\n"
    "Exit codes: 0 ok, 2 bad usage / config / input, 1 runtime failure.";

// RunOptions::output_threads from --output_threads and --output_thread.
absl::StatusOr<int> OutputThreadsFromFlags() {
  const std::string text = absl::GetFlag(FLAGS_output_threads);
  int threads = visim::RunOptions::kAutoOutputThreads;
  if (text != "auto" && (!absl::SimpleAtoi(text, &threads) || threads < 0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--output_threads=", text, ": expected auto or a count of threads (0 or more)"));
  }
  if (!absl::GetFlag(FLAGS_output_thread)) {
    if (threads > 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--output_thread=false and --output_threads=", text, " contradict each other"));
    }
    threads = 0;
  }
  return threads;
}

absl::StatusOr<visim::SceneParams> LoadScene(std::string* source) {
  const std::string config = absl::GetFlag(FLAGS_config);
  nlohmann::json scene;
  std::string text;  // the scene's, for the lines its errors name
  std::string base_dir;
  if (config.empty()) {
    *source = "embedded default scene";
    text = visim::DefaultSceneJson();
    auto parsed = visim::ParseJson(text, *source);
    if (!parsed.ok()) return parsed.status();
    scene = *std::move(parsed);
  } else {
    *source = visim::cli::ResolveUserPath(config);
    auto parsed = visim::ReadJsonFile(*source, &text);
    if (!parsed.ok()) return parsed.status();
    scene = *std::move(parsed);
    const size_t slash = source->find_last_of('/');
    base_dir = slash == std::string::npos ? "." : source->substr(0, slash);
  }
  const std::string seed_flag = absl::GetFlag(FLAGS_seed);
  if (!seed_flag.empty()) {
    // The seeds' own type: seeds.measurements takes the same values.
    uint64_t seed = 0;
    if (!absl::SimpleAtoi(seed_flag, &seed)) {
      return absl::InvalidArgumentError(absl::StrCat("--seed=", visim::EchoValue(seed_flag),
                                                     ": expected a whole number from 0 to ",
                                                     std::numeric_limits<uint64_t>::max()));
    }
    if (scene.is_object()) scene["seeds"]["measurements"] = seed;
  }
  const visim::JsonLines lines(text);
  return visim::ReadScene(scene, *source, base_dir,
                          [&lines](absl::string_view path) { return lines.Describe(path); });
}

int Main(int argc, char** argv) {
  std::vector<std::string> positional;
  if (!visim::cli::ParseFlags(argc, argv, kUsage, &positional)) return visim::cli::kExitBadInput;
  if (!visim::cli::CheckNoPositional(kTool, positional, kUsage)) return visim::cli::kExitBadInput;
  const absl::Status loaded = visim::cli::LoadPlugins(absl::GetFlag(FLAGS_plugin));
  if (!loaded.ok()) return visim::cli::Fail(kTool, loaded);
  if (absl::GetFlag(FLAGS_list_plugins)) {
    std::fputs(visim::DescribeAllPlugins().c_str(), stdout);
    return visim::cli::kExitOk;
  }

  std::string source;
  auto scene = LoadScene(&source);
  if (!scene.ok()) return visim::cli::Fail(kTool, scene.status());
  if (absl::GetFlag(FLAGS_print_config)) {
    std::printf("%s\n", visim::WriteParams(*scene).dump(2).c_str());
    return visim::cli::kExitOk;
  }

  visim::RunOptions options;
  if (absl::GetFlag(FLAGS_out).empty()) {
    return visim::cli::Fail(
        kTool, absl::InvalidArgumentError("--out is empty: give the output folder (a scene with "
                                          "\"outputs\": [] writes only its summary files)"));
  }
  options.out_dir = visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_out));
  auto progress = visim::cli::ProgressOptionsFromFlags();
  if (!progress.ok()) return visim::cli::Fail(kTool, progress.status());
  options.progress = *progress;
  options.camera_lookahead = absl::GetFlag(FLAGS_camera_lookahead);
  auto output_threads = OutputThreadsFromFlags();
  if (!output_threads.ok()) return visim::cli::Fail(kTool, output_threads.status());
  options.output_threads = *output_threads;
  options.overwrite = absl::GetFlag(FLAGS_overwrite);
  options.inputs =
      visim::cli::CommandInputs(absl::GetFlag(FLAGS_config), absl::GetFlag(FLAGS_plugin));
  options.cancel = visim::cli::InstallInterruptFlag();
  const auto max_output =
      visim::cli::GigabytesFlag("max_output_gb", absl::GetFlag(FLAGS_max_output_gb));
  if (!max_output.ok()) return visim::cli::Fail(kTool, max_output.status());
  const auto max_memory =
      visim::cli::GigabytesFlag("max_memory_gb", absl::GetFlag(FLAGS_max_memory_gb));
  if (!max_memory.ok()) return visim::cli::Fail(kTool, max_memory.status());
  options.budget.max_output_bytes = *max_output;
  options.budget.max_memory_bytes = *max_memory;
  auto summary = visim::RunScene(*scene, options);
  if (!summary.ok() && absl::IsCancelled(summary.status())) {
    // Said before the signal ends the process: what is on disk now.
    std::error_code ignored;
    std::string message(summary.status().message());
    if (std::filesystem::exists(options.out_dir, ignored)) {
      absl::StrAppend(&message, "; ", options.out_dir, " is as it was");
    }
    std::fprintf(stderr, "%s: %s\n", kTool, message.c_str());
  }
  visim::cli::ReraiseCaughtSignal();  // the staging folder is gone by now
  if (!summary.ok()) return visim::cli::Fail(kTool, summary.status());
  for (const std::string& warning : summary->warnings) {
    std::fprintf(stderr, "%s: warning: %s\n", kTool, warning.c_str());
  }
  std::fprintf(stderr, "%s: %s -> %s\n", kTool, summary->one_line.c_str(), options.out_dir.c_str());
  return visim::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return visim::cli::CatchExceptions(kTool, [&] { return Main(argc, argv); });
}
