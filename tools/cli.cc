#include "tools/cli.h"

#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/reflection.h"
#include "absl/flags/usage.h"
#include "absl/flags/usage_config.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "base/huge_page_heap.h"
#include "io/subprocess.h"
#include "plugins/catalog.h"
#include "tools/cpp/runfiles/runfiles.h"

// Every tool's: a run on a virtual machine spends a tenth of its CPU on page faults without it.
ABSL_FLAG(bool, huge_page_heap, true,
          "back the start of the heap with transparent huge pages: far fewer page faults, which "
          "cost microseconds each on a virtual machine (base/huge_page_heap.h)");

namespace visim::cli {
namespace {

// Checks one "--name[=value]" argument against the registered flags; an error message or "".
std::string CheckFlagArgument(const std::string& arg) {
  std::string body = arg.substr(arg[1] == '-' ? 2 : 1);
  std::string name = body, value;
  const size_t eq = body.find('=');
  const bool has_value = eq != std::string::npos;
  if (has_value) {
    name = body.substr(0, eq);
    value = body.substr(eq + 1);
  }
  // Abseil's built-in usage flags are handled by ParseCommandLine itself.
  if (name == "help" || name == "helpfull" || name == "helpshort" || name == "helppackage" ||
      name == "version" || name == "only_check_args") {
    return "";
  }
  absl::CommandLineFlag* flag = absl::FindCommandLineFlag(name);
  if (flag == nullptr && absl::StartsWith(name, "no")) {
    absl::CommandLineFlag* negated = absl::FindCommandLineFlag(name.substr(2));
    if (negated != nullptr && negated->IsOfType<bool>() && !has_value) return "";
  }
  if (flag == nullptr) return absl::StrCat("unknown flag --", name);
  if (!has_value) {
    if (flag->IsOfType<bool>()) return "";
    return absl::StrCat("flag --", name, " needs a value (--", name, "=...)");
  }
  std::string error;
  const std::string saved = flag->CurrentValue();
  if (!flag->ParseFrom(value, &error)) {
    return absl::StrCat("bad value for --", name, ": ", error);
  }
  flag->ParseFrom(saved, &error);  // ParseCommandLine sets it for real below
  return "";
}

std::atomic<bool> interrupted{false};
volatile std::sig_atomic_t caught_signal = 0;

void OnInterrupt(int signal_number) {
  caught_signal = signal_number;
  interrupted.store(true);
}

}  // namespace

const std::atomic<bool>* InstallInterruptFlag() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal_number, &action, nullptr);
  return &interrupted;
}

void ReraiseCaughtSignal() {
  const int signal_number = caught_signal;
  if (signal_number == 0) return;
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

// Whether --help lists the flags of `file` for the tool `program`: the tool's own
// (simulate_main.cc for simulate, as Abseil's default), and the shared ones every tool takes
// (--huge_page_heap here, --progress in progress_flags.cc), which Abseil's default shows only
// under --helpfull.
bool ToolOwnsFlagsOf(const std::string& program, absl::string_view file) {
  if (absl::EndsWith(file, "tools/cli.cc") || absl::EndsWith(file, "tools/progress_flags.cc")) {
    return true;
  }
  const absl::string_view base = file.substr(file.find_last_of('/') + 1);
  return absl::StartsWith(base, program + ".") || absl::StartsWith(base, program + "_main.") ||
         absl::StartsWith(base, program + "-main.");
}

bool ParseFlags(int argc, char** argv, const char* usage, std::vector<std::string>* positional) {
  absl::SetProgramUsageMessage(usage);
  const std::string invoked = argc > 0 ? argv[0] : "";
  const std::string program = invoked.substr(invoked.find_last_of('/') + 1);
  absl::FlagsUsageConfig config;
  config.contains_help_flags = [program](absl::string_view file) {
    return ToolOwnsFlagsOf(program, file);
  };
  config.contains_helpshort_flags = config.contains_help_flags;
  absl::SetFlagsUsageConfig(config);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-') continue;
    const std::string error = CheckFlagArgument(arg);
    if (!error.empty()) {
      std::fprintf(stderr, "%s: %s\n\n%s\n", argv[0], error.c_str(), usage);
      return false;
    }
  }
  std::vector<char*> rest = absl::ParseCommandLine(argc, argv);
  // Before the tool's large allocations: see base/huge_page_heap.h.
  if (absl::GetFlag(FLAGS_huge_page_heap)) BackHeapWithHugePages();
  positional->clear();
  for (size_t i = 1; i < rest.size(); ++i) positional->push_back(rest[i]);
  return true;
}

bool CheckNoPositional(const char* tool, const std::vector<std::string>& positional,
                       const char* usage) {
  if (positional.empty()) return true;
  std::fprintf(stderr, "%s: unexpected argument \"%s\"\n\n%s\n", tool, positional[0].c_str(),
               usage);
  return false;
}

absl::Status LoadPlugins(const std::vector<std::string>& libraries) {
  for (const std::string& library : libraries) {
    const absl::Status loaded = LoadUserPluginLibrary(ResolveUserPath(library));
    if (!loaded.ok()) return loaded;
  }
  return absl::OkStatus();
}

std::string ResolveUserPath(const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const char* cwd = std::getenv("BUILD_WORKING_DIRECTORY");
  if (cwd == nullptr || *cwd == '\0') return path;
  return absl::StrCat(cwd, "/", path);
}

std::vector<InputFileRef> CommandInputs(const std::string& config,
                                        const std::vector<std::string>& libraries) {
  std::vector<InputFileRef> inputs;
  if (!config.empty()) inputs.push_back({"--config", ResolveUserPath(config)});
  for (const std::string& library : libraries) {
    inputs.push_back({"--plugin", ResolveUserPath(library)});
  }
  return inputs;
}

absl::StatusOr<std::string> FindRunfile(const char* argv0, const std::string& workspace_path) {
  std::string error;
  std::unique_ptr<bazel::tools::cpp::runfiles::Runfiles> runfiles(
      bazel::tools::cpp::runfiles::Runfiles::Create(argv0, &error));
  if (runfiles == nullptr) {
    return absl::InternalError(absl::StrCat("cannot find the tool's runfiles: ", error));
  }
  const std::string path = runfiles->Rlocation("visim/" + workspace_path);
  if (path.empty() || access(path.c_str(), R_OK) != 0) {
    return absl::InternalError(absl::StrCat(workspace_path, " is missing from the runfiles"));
  }
  return path;
}

absl::StatusOr<std::string> FindPlotScript(const char* argv0, const std::string& workspace_path,
                                           const std::string& given, const char* skip_flag) {
  if (!given.empty()) {
    const std::string path = ResolveUserPath(given);
    if (access(path.c_str(), R_OK) != 0) {
      return absl::NotFoundError(absl::StrCat("--plot_script=", given, ": cannot read it"));
    }
    return path;
  }
  absl::StatusOr<std::string> shipped = FindRunfile(argv0, workspace_path);
  if (shipped.ok()) return shipped;
  return absl::NotFoundError(absl::StrCat(
      workspace_path, " not found with the tool (not in its runfiles: a binary copied out of ",
      "bazel-bin has none); pass --plot_script=PATH to it, or ", skip_flag, " to draw no plot"));
}

absl::StatusOr<Plotter> FindPlotter(const char* argv0, const std::string& workspace_path,
                                    const std::string& given_script, const std::string& python,
                                    const char* skip_flag) {
  Plotter plotter;
  absl::StatusOr<std::string> script =
      FindPlotScript(argv0, workspace_path, given_script, skip_flag);
  if (!script.ok()) return script.status();
  plotter.script = *std::move(script);
  absl::StatusOr<std::string> interpreter = FindPlottingPython(
      python.empty() ? DefaultPlottingPythons() : std::vector<std::string>{python});
  if (!interpreter.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat(interpreter.status().message(), "; ", skip_flag, " draws no plot"));
  }
  plotter.python = *std::move(interpreter);
  return plotter;
}

absl::Status Plotter::Run(const std::vector<std::string>& args) const {
  std::vector<std::string> command = {python, script};
  command.insert(command.end(), args.begin(), args.end());
  absl::StatusOr<int> exit_code = RunCommand(command);
  if (!exit_code.ok()) return exit_code.status();
  if (*exit_code != 0) {
    return absl::InternalError(
        absl::StrCat("the plot script failed (exit status ", *exit_code, ")"));
  }
  return absl::OkStatus();
}

int ExitCodeFor(const absl::Status& status) {
  switch (status.code()) {
    case absl::StatusCode::kOk:
      return kExitOk;
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kNotFound:
    case absl::StatusCode::kOutOfRange:
    case absl::StatusCode::kFailedPrecondition:
      return kExitBadInput;
    default:
      return kExitRuntimeFailure;
  }
}

absl::StatusOr<double> GigabytesFlag(const char* name, double gb) {
  if (!(gb > 0) || !std::isfinite(gb)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--", name, "=", gb, ": expected a number of GB above 0"));
  }
  return gb * 1e9;
}

int Fail(const char* tool, const absl::Status& status) {
  std::fprintf(stderr, "%s: %s\n", tool, std::string(status.message()).c_str());
  return ExitCodeFor(status);
}

int CatchExceptions(const char* tool, const std::function<int()>& main_body) {
  try {
    return main_body();
  } catch (const std::exception& e) {
    return Fail(tool, absl::InternalError(absl::StrCat("uncaught exception: ", e.what())));
  } catch (...) {
    return Fail(tool, absl::InternalError("uncaught exception (not a std::exception)"));
  }
}

}  // namespace visim::cli
