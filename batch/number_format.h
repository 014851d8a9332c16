#ifndef VISIM_BATCH_NUMBER_FORMAT_H_
#define VISIM_BATCH_NUMBER_FORMAT_H_

// Number formats of the report's files.

#include <string>

#include "absl/strings/str_format.h"

namespace visim::batch {

// Round-trip exact, for the CSV files users (and the tests) recompute from.
inline std::string ExactNumber(double v) { return absl::StrFormat("%.17g", v); }

// Three significant digits, for Markdown tables.
inline std::string ShortNumber(double v) { return absl::StrFormat("%.3g", v); }

}  // namespace visim::batch

#endif  // VISIM_BATCH_NUMBER_FORMAT_H_
