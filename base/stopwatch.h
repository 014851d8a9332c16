#ifndef VISIM_BASE_STOPWATCH_H_
#define VISIM_BASE_STOPWATCH_H_

// Wall time of a stage, for timing.json and the summaries (never for anything an output depends
// on: outputs must not change with the machine's speed).

#include <chrono>

namespace visim {

using StopwatchClock = std::chrono::steady_clock;

// Seconds of wall time from `start` to now.
inline double SecondsSince(StopwatchClock::time_point start) {
  return std::chrono::duration<double>(StopwatchClock::now() - start).count();
}

}  // namespace visim

#endif  // VISIM_BASE_STOPWATCH_H_
