#ifndef VISIM_BASE_PARSE_DOUBLE_H_
#define VISIM_BASE_PARSE_DOUBLE_H_

#include <charconv>
#include <system_error>

#include "absl/strings/string_view.h"

namespace visim {

// absl::SimpleAtod's answer (the same acceptance and the same double), 2.5x faster on the plain
// decimal tokens of pose, IMU and CSV files: those go through libstdc++'s std::from_chars, which
// rounds correctly as absl does; anything else (a '+', blanks, inf, nan, a malformed or
// out-of-range token) goes to SimpleAtod itself.
bool ParseDouble(absl::string_view token, double* out);

// ParseDouble's fast path at the start of [p, end): the number std::from_chars reads there when p
// begins with a digit, '-' or '.', and the end of its text; null otherwise (nothing readable, out
// of range, or another form, which only ParseDouble's fallback would take). ParseDouble(token)
// gives this number when the returned end is the token's end. For parsers that walk a line
// without splitting it into tokens first.
// Inline: the pose readers call it for every number of a line; out of line, the call was 7 % of
// reading a udel pose file (BM_ReadTumPoseFile).
inline const char* ParseLeadingDouble(const char* p, const char* end, double* out) {
  if (p == end) return nullptr;
  const char c = *p;
  if (!((c >= '0' && c <= '9') || c == '-' || c == '.')) return nullptr;
  const std::from_chars_result result = std::from_chars(p, end, *out);
  return result.ec == std::errc() ? result.ptr : nullptr;
}

}  // namespace visim

#endif  // VISIM_BASE_PARSE_DOUBLE_H_
