#include "tools/progress_flags.h"

#include <string>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"

ABSL_FLAG(std::string, progress, "auto",
          "progress on stderr: auto (a bar on a terminal, else lines), bar, lines (one line with "
          "percentage, rate and time left every --progress_interval_s), none");
ABSL_FLAG(double, progress_interval_s, 5.0, "seconds between progress lines (--progress=lines)");

namespace visim::cli {

absl::StatusOr<ProgressOptions> ProgressOptionsFromFlags() {
  ProgressOptions options;
  VISIM_ASSIGN_OR_RETURN(options.mode, ParseProgressMode(absl::GetFlag(FLAGS_progress)));
  options.line_interval_s = absl::GetFlag(FLAGS_progress_interval_s);
  if (!(options.line_interval_s >= 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--progress_interval_s=", options.line_interval_s, ": must be >= 0"));
  }
  return options;
}

}  // namespace visim::cli
