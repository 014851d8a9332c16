#ifndef VISIM_TRAJECTORY_DECIMAL_TIME_H_
#define VISIM_TRAJECTORY_DECIMAL_TIME_H_

#include <cstddef>
#include <optional>
#include <string>

#include "absl/strings/string_view.h"
#include "trajectory/time.h"

namespace visim {

// Parses a decimal number of seconds ("1520621175.986759", "-0.5", "1.5e9", "0.050001859664916992")
// exactly into nanoseconds: the digits are shifted as text, never through a double, so 9-decimal
// stamps come out exact. More than 9 decimals round to the nearest nanosecond (ties away from
// zero). Returns nullopt for anything that is not a finite number or does not fit in int64 ns.
std::optional<TimeNs> ParseDecimalSecondsToNanos(absl::string_view text);

// Parses a decimal integer (EuRoC nanosecond stamps); nullopt if malformed or out of range.
std::optional<TimeNs> ParseIntegerNanos(absl::string_view text);

// The inverse of ParseDecimalSecondsToNanos for whole nanoseconds: seconds with exactly nine
// decimals ("-1.500000000"), so a stamp survives the text round trip. Every int64 fits in
// kMaxDecimalSecondsChars characters; FormatDecimalSeconds(t, out) writes that many at most to
// `out` and returns how many it wrote.
inline constexpr size_t kMaxDecimalSecondsChars = 21;
size_t FormatDecimalSeconds(TimeNs t, char* out);
std::string FormatDecimalSeconds(TimeNs t);

}  // namespace visim

#endif  // VISIM_TRAJECTORY_DECIMAL_TIME_H_
