#ifndef VISIM_IO_SUBPROCESS_H_
#define VISIM_IO_SUBPROCESS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace visim {

// Runs `argv` (argv[0] looked up in PATH) and returns its exit code (128 + signal if it was
// killed); stdout and stderr are inherited, or sent to /dev/null when `quiet`.
// FailedPrecondition if it cannot be started.
absl::StatusOr<int> RunCommand(const std::vector<std::string>& argv, bool quiet = false);

// Where the plot scripts look for matplotlib by default: the python3 on PATH first, then Debian's
// (a pyenv or virtualenv python3 ahead on the PATH often lacks python3-matplotlib).
inline const std::vector<std::string>& DefaultPlottingPythons() {
  static const auto* pythons = new std::vector<std::string>{"python3", "/usr/bin/python3"};
  return *pythons;
}

// The first of `candidates` that can import matplotlib (each probed quietly).
// FailedPrecondition saying what was tried when none can.
absl::StatusOr<std::string> FindPlottingPython(const std::vector<std::string>& candidates);

}  // namespace visim

#endif  // VISIM_IO_SUBPROCESS_H_
