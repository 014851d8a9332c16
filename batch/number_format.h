#ifndef VISIM_BATCH_NUMBER_FORMAT_H_
#define VISIM_BATCH_NUMBER_FORMAT_H_

// Number formats of the report's files.

#include <string>

#include "absl/strings/str_format.h"
#include "io/text_writer.h"

namespace visim::batch {

// Round-trip exact and shortest (as every visim output), for the CSV files users (and the tests)
// recompute from.
inline std::string ExactNumber(double v) { return DoubleText(v); }

// Three significant digits, for Markdown tables.
inline std::string ShortNumber(double v) { return absl::StrFormat("%.3g", v); }

}  // namespace visim::batch

#endif  // VISIM_BATCH_NUMBER_FORMAT_H_
