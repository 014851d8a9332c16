#ifndef VISIM_TRAJECTORY_TIME_H_
#define VISIM_TRAJECTORY_TIME_H_

#include <cmath>
#include <cstdint>

namespace visim {

// Time inside visim is int64 nanoseconds: an epoch stamp like 1.5e9 s loses precision in a
// double (one ulp is 2.4e-7 s there). Convert only at the edges.
using TimeNs = int64_t;

inline constexpr TimeNs kNanosPerSecond = 1000000000;

// Largest magnitude of a time or duration in seconds that a user may give (about 146 years):
// half of what int64 nanoseconds hold, so a start time plus a duration cannot wrap around. Time
// fields of params bound themselves with it: Field().Range(-kMaxSeconds, kMaxSeconds).
inline constexpr double kMaxSeconds = 4.6e9;

// a + b, clamped to the int64 range instead of wrapping (a stamp from a file plus a duration).
inline TimeNs AddSaturating(TimeNs a, TimeNs b) {
  TimeNs sum = 0;
  if (!__builtin_add_overflow(a, b, &sum)) return sum;
  return b > 0 ? INT64_MAX : INT64_MIN;
}

inline constexpr double NanosToSeconds(TimeNs t) { return static_cast<double>(t) * 1e-9; }
// The double nearest to t ns in seconds, for reports: a division, so a whole-ns duration prints
// as its decimal (43067217 ns as 0.043067217, where NanosToSeconds' product with the inexact 1e-9
// gives 0.043067217000000005). Exact up to the final rounding for |t| below 2^53 ns (104 days).
// The simulation keeps NanosToSeconds, whose bits its outputs are compared with.
inline constexpr double NanosToReportSeconds(TimeNs t) { return static_cast<double>(t) / 1e9; }
// Nearest whole nanosecond; |seconds| must be within the int64 range (callers bound user input
// with kMaxSeconds).
inline TimeNs SecondsToNanos(double seconds) {
  return static_cast<TimeNs>(std::llround(seconds * 1e9));
}

// A closed interval [begin, end] of valid times.
struct TimeRange {
  TimeNs begin = 0;
  TimeNs end = 0;
  bool Contains(TimeNs t) const { return t >= begin && t <= end; }
  TimeNs duration() const { return end - begin; }
};

}  // namespace visim

#endif  // VISIM_TRAJECTORY_TIME_H_
