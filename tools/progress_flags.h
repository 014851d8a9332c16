#ifndef VISIM_TOOLS_PROGRESS_FLAGS_H_
#define VISIM_TOOLS_PROGRESS_FLAGS_H_

// The --progress and --progress_interval_s flags, shared by every long-running tool (linking this
// library is what gives a tool the flags).

#include "absl/status/statusor.h"
#include "io/progress.h"

namespace visim::cli {

// The progress options the user asked for; InvalidArgument (exit code 2 through Fail) for an
// unknown mode or a negative interval.
absl::StatusOr<ProgressOptions> ProgressOptionsFromFlags();

}  // namespace visim::cli

#endif  // VISIM_TOOLS_PROGRESS_FLAGS_H_
