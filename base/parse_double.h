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

namespace parse_double_internal {

// The bytes PlainDecimalAvx2 may read at p.
inline constexpr int kPlainDecimalBytes = 17;

// The common token of pose and CSV files, "[-]D.D" with 14 digits or fewer in all
// ("-82.9376452730", "0.5"), read with vector instructions: its digits in one 64-bit integer m,
// then m / 10^f, which is exact in both operands, so the one IEEE division rounds correctly, to
// std::from_chars's double. Returns the end of the token, or null for any other text (more digits,
// no point, no digit on either side of it, an exponent, a second point right after), which
// std::from_chars then reads. Needs kPlainDecimalBytes readable bytes at p and a processor with
// AVX2 (x86-64 only).
const char* PlainDecimalAvx2(const char* p, double* out);

inline bool HasAvx2() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

}  // namespace parse_double_internal

// ParseDouble's fast path at the start of [p, end): the number std::from_chars reads there when p
// begins with a digit, '-' or '.', and the end of its text; null otherwise (nothing readable, out
// of range, or another form, which only ParseDouble's fallback would take). ParseDouble(token)
// gives this number when the returned end is the token's end. For parsers that walk a line
// without splitting it into tokens first: with at least kPlainDecimalBytes of the line left, a
// plain decimal takes PlainDecimalAvx2 (a pose file's numbers in 40 % less time).
// Inline: the pose readers call it for every number of a line; out of line, the call was 7 % of
// reading a udel pose file (BM_ReadTumPoseFile).
inline const char* ParseLeadingDouble(const char* p, const char* end, double* out) {
  if (p == end) return nullptr;
  const char c = *p;
  if (!((c >= '0' && c <= '9') || c == '-' || c == '.')) return nullptr;
  if (end - p >= parse_double_internal::kPlainDecimalBytes && parse_double_internal::HasAvx2()) {
    if (const char* plain_end = parse_double_internal::PlainDecimalAvx2(p, out)) return plain_end;
  }
  const std::from_chars_result result = std::from_chars(p, end, *out);
  return result.ec == std::errc() ? result.ptr : nullptr;
}

}  // namespace visim

#endif  // VISIM_BASE_PARSE_DOUBLE_H_
