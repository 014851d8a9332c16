#ifndef VISIM_BATCH_COMMAND_H_
#define VISIM_BATCH_COMMAND_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace visim::batch {

// Runs `argv` (argv[0] looked up in PATH) and returns its exit code (128 + signal if it was
// killed); stdout and stderr are inherited, or sent to /dev/null when `quiet`.
// FailedPrecondition if it cannot be started.
absl::StatusOr<int> RunCommand(const std::vector<std::string>& argv, bool quiet = false);

}  // namespace visim::batch

#endif  // VISIM_BATCH_COMMAND_H_
