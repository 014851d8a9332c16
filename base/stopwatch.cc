#include "base/stopwatch.h"

#include <sys/resource.h>
#include <time.h>

namespace visim {
namespace {

double Seconds(const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec; }

}  // namespace

double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return Seconds(usage.ru_utime) + Seconds(usage.ru_stime);
}

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

Stopwatch::Stopwatch(Cpu cpu)
    : cpu_(cpu), cpu_start_(CpuNow()), wall_start_(StopwatchClock::now()) {}

double Stopwatch::CpuNow() const {
  return cpu_ == Cpu::kThread ? ThreadCpuSeconds() : ProcessCpuSeconds();
}

CpuWall Stopwatch::Elapsed() const { return {CpuNow() - cpu_start_, SecondsSince(wall_start_)}; }

double WallSeconds() {
  return std::chrono::duration<double>(StopwatchClock::now().time_since_epoch()).count();
}

void IntervalTimer::Start() {
  sampling_ = intervals_ % sample_every_ == 0;
  if (sampling_) {
    cpu_start_ = cpu_();
    ++cpu_clock_reads_;
  }
  wall_start_ = wall_();
}

void IntervalTimer::Stop() {
  const double wall_s = wall_() - wall_start_;
  wall_s_ += wall_s;
  if (sampling_) {
    sampled_cpu_s_ += cpu_() - cpu_start_;
    ++cpu_clock_reads_;
    sampled_wall_s_ += wall_s;
  }
  ++intervals_;
}

CpuWall IntervalTimer::Total() const {
  const double cpu_per_wall = sampled_wall_s_ > 0.0 ? sampled_cpu_s_ / sampled_wall_s_ : 0.0;
  return {wall_s_ * cpu_per_wall, wall_s_};
}

}  // namespace visim
