#include "io/subprocess.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

extern char** environ;

namespace visim {

absl::StatusOr<int> RunCommand(const std::vector<std::string>& argv, bool quiet) {
  if (argv.empty()) return absl::InvalidArgumentError("empty command");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  }
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    return absl::FailedPreconditionError(
        absl::StrCat("cannot start ", argv[0], ": ", std::strerror(spawned)));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return absl::InternalError(absl::StrCat("waitpid: ", std::strerror(errno)));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

absl::StatusOr<std::string> FindPlottingPython(const std::vector<std::string>& candidates) {
  std::vector<std::string> tried;
  for (const std::string& python : candidates) {
    absl::StatusOr<int> probe = RunCommand({python, "-c", "import matplotlib"}, /*quiet=*/true);
    if (probe.ok() && *probe == 0) return python;
    tried.push_back(probe.ok() ? absl::StrCat(python, " has no matplotlib")
                               : std::string(probe.status().message()));
  }
  return absl::FailedPreconditionError(
      absl::StrCat("no python with matplotlib (install Debian's python3-matplotlib): ",
                   absl::StrJoin(tried, "; ")));
}

}  // namespace visim
