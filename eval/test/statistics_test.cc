#include "eval/statistics.h"

#include <cmath>

#include "gtest/gtest.h"

namespace visim::eval {
namespace {

TEST(SummarizeTest, MeanMedianMinMax) {
  const Summary odd = Summarize({5.0, 1.0, 3.0});
  EXPECT_EQ(odd.count, 3u);
  EXPECT_DOUBLE_EQ(odd.mean, 3.0);
  EXPECT_DOUBLE_EQ(odd.median, 3.0);
  EXPECT_DOUBLE_EQ(odd.min, 1.0);
  EXPECT_DOUBLE_EQ(odd.max, 5.0);
  const Summary even = Summarize({4.0, 1.0, 10.0, 2.0});
  EXPECT_DOUBLE_EQ(even.median, 3.0);
  EXPECT_DOUBLE_EQ(even.mean, 4.25);
  EXPECT_EQ(Summarize({}).count, 0u);
}

TEST(SummarizeTest, RmseAndPopulationStd) {
  // evo's statistics: rmse = sqrt(mean(v^2)), std = numpy.std (divided by n, not n - 1).
  const Summary s = Summarize({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  // Two passes keep the std of a tight cluster far from zero.
  const Summary tight = Summarize({1e8 + 1.0, 1e8 - 1.0});
  EXPECT_DOUBLE_EQ(tight.std, 1.0);
}

}  // namespace
}  // namespace visim::eval
