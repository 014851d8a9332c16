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

// Clocks a test advances by hand: the timer's arithmetic, checked without depending on how busy
// the machine is (a check against the real clocks' exact sum failed under load, where preemption
// makes the CPU per wall second differ from one interval to the next).
double fake_wall_s = 0.0, fake_cpu_s = 0.0;
double FakeWall() { return fake_wall_s; }
double FakeCpu() { return fake_cpu_s; }

// Only every `sample_every`-th interval reads the CPU clock (twice); the total is the sampled CPU
// per wall second times all the wall time.
TEST(IntervalTimer, SamplesEveryNthIntervalAndScalesByWallTime) {
  fake_wall_s = 100.0;
  fake_cpu_s = 50.0;
  IntervalTimer timer(4, FakeWall, FakeCpu);
  for (int i = 0; i < 10; ++i) {
    timer.Start();
    fake_wall_s += 0.010;                    // every interval takes 10 ms of wall time ...
    fake_cpu_s += i % 4 == 0 ? 0.006 : 0.5;  // ... and the unsampled ones' CPU is never read
    timer.Stop();
  }
  EXPECT_EQ(timer.intervals(), 10);
  EXPECT_EQ(timer.cpu_clock_reads(), 6);  // intervals 0, 4 and 8, two reads each
  const CpuWall total = timer.Total();
  EXPECT_NEAR(total.wall_s, 0.100, 1e-12);
  EXPECT_NEAR(total.cpu_s, 0.100 * (3 * 0.006) / (3 * 0.010), 1e-12);  // 0.6 CPU per wall second
  EXPECT_EQ(IntervalTimer(4, FakeWall, FakeCpu).Total().cpu_s, 0.0);   // nothing timed
}

// With the real clocks: sleeping intervals use (almost) no CPU, whatever the load.
TEST(IntervalTimer, SleepingIntervalsCountWallTimeButNoCpu) {
  IntervalTimer idle(4);
  for (int i = 0; i < 8; ++i) {
    idle.Start();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    idle.Stop();
  }
  EXPECT_GE(idle.Total().wall_s, 8 * 0.005);
  EXPECT_LT(idle.Total().cpu_s, idle.Total().wall_s);
}

}  // namespace
}  // namespace visim
