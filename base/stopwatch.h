#ifndef VISIM_BASE_STOPWATCH_H_
#define VISIM_BASE_STOPWATCH_H_

// Wall and CPU time of a stage, for timing.json and the summaries (never for anything an output
// depends on: outputs must not change with the machine's speed).

#include <chrono>
#include <cstdint>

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
// The steady clock in seconds (from an arbitrary origin).
double WallSeconds();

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

// The total wall and CPU time of many short intervals of one thread (a camera frame, an IMU
// chunk). The wall clock is cheap (vDSO, ~0.1 us) and read for every interval; the thread CPU
// clock is a system call (~4.5 us in this project's VMs, a third of a camera frame's work), so it
// is read only for every `sample_every`-th interval, and the CPU total is the sampled intervals'
// CPU per wall second times the total wall time: exact in sum when the intervals are alike, and
// never more than one CPU clock read per `sample_every` intervals.
class IntervalTimer {
 public:
  // Seconds on some clock; the default clocks are WallSeconds and ThreadCpuSeconds (a test gives
  // its own, so that the arithmetic is checked without depending on the machine's load).
  using Clock = double (*)();
  explicit IntervalTimer(int sample_every = 16, Clock wall = WallSeconds,
                         Clock cpu = ThreadCpuSeconds)
      : sample_every_(sample_every), wall_(wall), cpu_(cpu) {}
  void Start();
  void Stop();  // after Start, on the same thread
  CpuWall Total() const;
  int64_t intervals() const { return intervals_; }
  int64_t cpu_clock_reads() const { return cpu_clock_reads_; }

 private:
  int sample_every_;
  Clock wall_, cpu_;
  int64_t intervals_ = 0, cpu_clock_reads_ = 0;
  bool sampling_ = false;
  double wall_start_ = 0.0, cpu_start_ = 0.0;
  double wall_s_ = 0.0;
  double sampled_wall_s_ = 0.0, sampled_cpu_s_ = 0.0;
};

}  // namespace visim

#endif  // VISIM_BASE_STOPWATCH_H_
