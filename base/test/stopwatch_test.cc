#include "base/stopwatch.h"

#include <chrono>
#include <cmath>
#include <thread>

#include "gtest/gtest.h"

namespace visim {
namespace {

// Busy work the optimiser cannot drop, for about `seconds` of wall time.
double Spin(double seconds) {
  double x = 0.0;
  const auto start = StopwatchClock::now();
  while (SecondsSince(start) < seconds) {
    for (int i = 0; i < 1000; ++i) x += std::sqrt(static_cast<double>(i) + x);
  }
  return x;
}

TEST(Stopwatch, ThreadCpuCountsWorkButNotSleep) {
  const Stopwatch clock;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const CpuWall slept = clock.Elapsed();
  EXPECT_GE(slept.wall_s, 0.05);
  EXPECT_LT(slept.cpu_s, 0.02);  // a sleeping thread uses (almost) no CPU

  const Stopwatch busy_clock;
  EXPECT_GT(Spin(0.05), 0.0);
  const CpuWall busy = busy_clock.Elapsed();
  EXPECT_GT(busy.cpu_s, 0.0);
  EXPECT_LE(busy.cpu_s, busy.wall_s + 1e-3);  // one thread: CPU cannot exceed wall
}

TEST(Stopwatch, ProcessCpuCountsOtherThreadsAndThreadCpuDoesNot) {
  const Stopwatch process(Stopwatch::Cpu::kProcess);
  const Stopwatch thread;
  std::thread worker([] { EXPECT_GT(Spin(0.1), 0.0); });
  worker.join();
  const double thread_cpu_s = thread.Elapsed().cpu_s;
  const double process_cpu_s = process.Elapsed().cpu_s;
  EXPECT_LT(thread_cpu_s, 0.02);  // this thread only waited for the join
  EXPECT_GT(process_cpu_s, thread_cpu_s);
}

TEST(Stopwatch, CpuWallAdds) {
  CpuWall sum{1.0, 2.0};
  sum += CpuWall{0.5, 0.25};
  EXPECT_EQ(sum.cpu_s, 1.5);
  EXPECT_EQ(sum.wall_s, 2.25);
}

// Busy intervals count their CPU, sleeping ones do not; the total is within the sampling error
// of the exact sum, and only one interval in `sample_every` reads the CPU clock.
TEST(IntervalTimer, SampledCpuTracksTheExactSum) {
  IntervalTimer busy(4);
  double exact_cpu_s = 0.0;
  for (int i = 0; i < 40; ++i) {
    const Stopwatch exact;
    busy.Start();
    EXPECT_GT(Spin(0.002), 0.0);
    busy.Stop();
    exact_cpu_s += exact.Elapsed().cpu_s;
  }
  EXPECT_EQ(busy.intervals(), 40);
  const CpuWall total = busy.Total();
  EXPECT_GE(total.wall_s, 40 * 0.002);
  EXPECT_NEAR(total.cpu_s, exact_cpu_s, 0.25 * exact_cpu_s);

  IntervalTimer idle(4);
  for (int i = 0; i < 8; ++i) {
    idle.Start();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    idle.Stop();
  }
  EXPECT_GE(idle.Total().wall_s, 8 * 0.005);
  EXPECT_LT(idle.Total().cpu_s, 0.01);
  EXPECT_EQ(IntervalTimer().Total().cpu_s, 0.0);  // nothing timed
}

}  // namespace
}  // namespace visim
