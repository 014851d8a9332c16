#ifndef VISIM_BATCH_RUN_TIMER_H_
#define VISIM_BATCH_RUN_TIMER_H_

// Run time a decision can rest on: CPU time of the whole process (user + system, so worker
// threads count; base/stopwatch.h) next to wall time, and repeats summarised by min, median and
// max. CPU time is what other work on a loaded machine steals least from; the median of a few
// repeats is robust to one disturbed run.

#include <vector>

#include "base/stopwatch.h"

namespace visim::batch {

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
