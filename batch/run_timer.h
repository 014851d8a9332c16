#ifndef VISIM_BATCH_RUN_TIMER_H_
#define VISIM_BATCH_RUN_TIMER_H_

// Run time a decision can rest on: CPU time of the whole process (getrusage RUSAGE_SELF, user +
// system, so worker threads count) next to wall time, and repeats summarised by min and median.
// CPU time is what other work on a loaded machine steals least from; the median of a few
// repeats is robust to one disturbed run.

#include <chrono>
#include <vector>

namespace visim::batch {

struct CpuWall {
  double cpu_s = 0.0;
  double wall_s = 0.0;
};

// Process CPU seconds (user + system) so far.
double ProcessCpuSeconds();

class StageTimer {
 public:
  StageTimer();
  CpuWall Elapsed() const;

 private:
  double cpu_start_;
  std::chrono::steady_clock::time_point wall_start_;
};

struct RepeatedTime {
  int repeats = 0;
  double cpu_min_s = 0.0, cpu_median_s = 0.0, cpu_max_s = 0.0;
  double wall_min_s = 0.0, wall_median_s = 0.0;
};

// Min and median (the mean of the middle two for an even count) of each clock, and the CPU
// maximum (the spread of the repeats, which the Pareto front treats as noise).
RepeatedTime Summarize(const std::vector<CpuWall>& runs);

}  // namespace visim::batch

#endif  // VISIM_BATCH_RUN_TIMER_H_
