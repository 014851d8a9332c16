#ifndef VISIM_BASE_STOPWATCH_H_
#define VISIM_BASE_STOPWATCH_H_

// Wall and CPU time of a stage, for timing.json and the summaries (never for anything an output
// depends on: outputs must not change with the machine's speed).

#include <chrono>

namespace visim {

using StopwatchClock = std::chrono::steady_clock;

// Seconds of wall time from `start` to now.
inline double SecondsSince(StopwatchClock::time_point start) {
  return std::chrono::duration<double>(StopwatchClock::now() - start).count();
}

// CPU seconds (user + system) used so far by the whole process (every thread), and by the
// calling thread alone.
double ProcessCpuSeconds();
double ThreadCpuSeconds();

struct CpuWall {
  double cpu_s = 0.0;
  double wall_s = 0.0;
  CpuWall& operator+=(const CpuWall& other) {
    cpu_s += other.cpu_s;
    wall_s += other.wall_s;
    return *this;
  }
};

// Wall time and CPU time since construction. The CPU clock is the constructing thread's (a stage
// the caller runs itself: reading it costs a system call, well under a microsecond) or the whole
// process's (work spread over threads).
class Stopwatch {
 public:
  enum class Cpu { kThread, kProcess };
  explicit Stopwatch(Cpu cpu = Cpu::kThread);
  CpuWall Elapsed() const;

 private:
  double CpuNow() const;
  Cpu cpu_;
  double cpu_start_;
  StopwatchClock::time_point wall_start_;
};

}  // namespace visim

#endif  // VISIM_BASE_STOPWATCH_H_
