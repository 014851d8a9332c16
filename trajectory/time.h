#ifndef VISIM_TRAJECTORY_TIME_H_
#define VISIM_TRAJECTORY_TIME_H_

#include <cmath>
#include <cstdint>

namespace visim {

// Time inside visim is int64 nanoseconds: an epoch stamp like 1.5e9 s loses precision in a
// double (one ulp is 2.4e-7 s there). Convert only at the edges.
using TimeNs = int64_t;

inline constexpr TimeNs kNanosPerSecond = 1000000000;

inline constexpr double NanosToSeconds(TimeNs t) { return static_cast<double>(t) * 1e-9; }
// Nearest whole nanosecond.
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
