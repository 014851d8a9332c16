#ifndef VISIM_TOOLS_CLI_H_
#define VISIM_TOOLS_CLI_H_

// Shared command-line plumbing of the visim tools: strict flag parsing with the documented exit
// codes, and paths relative to where the user ran `bazel run`.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "base/input_file.h"

namespace visim::cli {

// Exit codes of every visim tool.
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntimeFailure = 1;
inline constexpr int kExitBadInput = 2;  // bad usage, bad config, unreadable input

// Parses the flags. An unknown flag or a value that does not parse prints `usage` and returns
// false, so the tool can exit with kExitBadInput (Abseil's own parser would exit with 1).
// Returns the positional arguments (program name excluded) in `positional`.
bool ParseFlags(int argc, char** argv, const char* usage, std::vector<std::string>* positional);

// For tools that take no positional arguments: false (after printing the usage) if there are.
bool CheckNoPositional(const char* tool, const std::vector<std::string>& positional,
                       const char* usage);

// Loads each `--plugin` shared library (paths as the user typed them); the first failure.
absl::Status LoadPlugins(const std::vector<std::string>& libraries);

// `bazel run` starts a tool inside its runfiles tree; a relative path the user typed is meant
// relative to the folder they typed it in (BUILD_WORKING_DIRECTORY).
std::string ResolveUserPath(const std::string& path);

// The files a tool's command line makes it read, which its --out must not hold (InputFileRef): the
// scene file `config` (none when empty: the embedded scene) and the --plugin `libraries`, as the
// user typed them.
std::vector<InputFileRef> CommandInputs(const std::string& config,
                                        const std::vector<std::string>& libraries);

// The path of a data file shipped with the tool, e.g. "tools/plot_errors.py", found through the
// binary's Bazel runfiles (works under bazel run, bazel test and from bazel-bin).
absl::StatusOr<std::string> FindRunfile(const char* argv0, const std::string& workspace_path);

// The plot script a tool runs, found before the tool does its work so that a missing one costs
// nothing: `given` (a --plot_script the user typed) if not empty, else `workspace_path` from the
// tool's runfiles. NotFound names --plot_script and `skip_flag`, the flag that draws no plot
// (a binary copied without its runfiles finds no script of its own).
absl::StatusOr<std::string> FindPlotScript(const char* argv0, const std::string& workspace_path,
                                           const std::string& given, const char* skip_flag);

// The interpreter and script that draw a tool's plot (FindPlotter).
struct Plotter {
  std::string python;
  std::string script;
  // Runs the script with `args`; Internal with its exit status if that is not 0.
  absl::Status Run(const std::vector<std::string>& args) const;
};
// FindPlotScript's script, and `python` if given, else the first default interpreter that has
// matplotlib (DefaultPlottingPythons): both before the tool's work, so a plot that cannot be
// drawn is a usage error (exit 2) rather than a run whose results are lost at the end.
absl::StatusOr<Plotter> FindPlotter(const char* argv0, const std::string& workspace_path,
                                    const std::string& given_script, const std::string& python,
                                    const char* skip_flag);

// The exit code for a failed status: kExitBadInput for problems in what the user gave
// (InvalidArgument, NotFound, OutOfRange, FailedPrecondition), else kExitRuntimeFailure.
int ExitCodeFor(const absl::Status& status);

// Catches SIGINT, SIGTERM and SIGHUP: the returned flag turns true instead of the process dying
// at once, so a run can stop and remove its staging folder (RunOptions::cancel).
const std::atomic<bool>* InstallInterruptFlag();

// After a run stopped for a caught signal: dies of that signal, so the caller (a shell, Slurm)
// sees the usual status. Returns if no signal was caught.
void ReraiseCaughtSignal();

// A size limit given in GB by the flag --`name`, in bytes; InvalidArgument unless it is a finite
// number above 0.
absl::StatusOr<double> GigabytesFlag(const char* name, double gb);

// Prints "tool: message" to stderr and returns ExitCodeFor(status).
int Fail(const char* tool, const absl::Status& status);

// Returns `main_body`'s exit code; an exception that escapes it (a user plugin's, outside a run,
// which RunScene catches itself) is printed as "tool: ..." and exits kExitRuntimeFailure, rather
// than std::terminate aborting.
int CatchExceptions(const char* tool, const std::function<int()>& main_body);

}  // namespace visim::cli

#endif  // VISIM_TOOLS_CLI_H_
