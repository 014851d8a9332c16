#include "trajectory/sample_clock.h"

#include <cmath>
#include <cstdint>
#include <random>

#include "gtest/gtest.h"

namespace visim {
namespace {

// The definition: start + round(k * 1e9 / rate) ns, computed in long double.
TimeNs Reference(TimeNs start, double rate_hz, int64_t k) {
  return start + static_cast<TimeNs>(std::llround(static_cast<long double>(k) * 1e9L / rate_hz));
}

// Whole rates take the integer path; it must give the long double formula's ns for every k it
// serves, including the exact halves (k * 1e9 = N / 2 mod N) and the largest k it takes.
TEST(SampleClock, WholeRatesMatchTheLongDoubleFormula) {
  std::mt19937_64 rng(7);
  for (const double rate : {1.0, 2.0, 3.0, 7.0, 10.0, 16.0, 20.0, 30.0, 200.0, 400.0, 1000.0,
                            4096.0, 999983.0, 1e6, 123456789.0, 1e9}) {
    const SampleClock clock(1403636579758555392, rate);
    for (int64_t k = 0; k < 200000; ++k) {
      ASSERT_EQ(clock.At(k), Reference(1403636579758555392, rate, k)) << rate << " Hz, k " << k;
    }
    const SampleClock from_zero(0, rate);  // large k from a later start would overflow
    const int64_t max_k = INT64_MAX / 1000000000;
    std::uniform_int_distribution<int64_t> any_k(0, max_k);
    for (int i = 0; i < 200000; ++i) {
      const int64_t k = any_k(rng);
      ASSERT_EQ(from_zero.At(k), Reference(0, rate, k)) << rate << " Hz, k " << k;
    }
    for (int64_t k = max_k - 1000; k <= max_k + 1000; ++k) {
      ASSERT_EQ(from_zero.At(k), Reference(0, rate, k)) << rate << " Hz, k " << k;
    }
  }
}

TEST(SampleClock, HalvesRoundUp) {
  // 400 Hz: 2.5 ms exactly; 16 Hz: 62.5 ms; 2e9 / 3 would not be a whole rate.
  EXPECT_EQ(SampleClock(0, 16.0).At(1), 62500000);
  EXPECT_EQ(SampleClock(0, 3.0).At(1), 333333333);
  EXPECT_EQ(SampleClock(0, 3.0).At(2), 666666667);
  EXPECT_EQ(SampleClock(0, 1e9).At(5), 5);
  // 2e8 Hz at k = 1: 5 ns; 4e8 Hz: 2.5 ns rounds to 3.
  EXPECT_EQ(SampleClock(0, 4e8).At(1), 3);
}

TEST(SampleClock, FractionalRatesAndNegativeSamplesKeepTheFormula) {
  for (const double rate : {29.97, 0.5, 400.0000001, 1e9 + 1.0, 2.5e9}) {
    const SampleClock clock(1000, rate);
    for (int64_t k = -1000; k < 100000; ++k) {
      ASSERT_EQ(clock.At(k), Reference(1000, rate, k)) << rate << " Hz, k " << k;
    }
  }
  const SampleClock clock(1000, 400.0);
  for (int64_t k = -1000; k < 0; ++k) ASSERT_EQ(clock.At(k), Reference(1000, 400.0, k));
}

TEST(SampleClock, FirstAfterIsTheFirstSampleLater) {
  const SampleClock clock(500, 30.0);
  for (TimeNs t = 0; t < 400000000; t += 1234567) {
    const int64_t k = clock.FirstAfter(t);
    EXPECT_GT(clock.At(k), t);
    if (k > 0) {
      EXPECT_LE(clock.At(k - 1), t);
    }
  }
}

}  // namespace
}  // namespace visim
