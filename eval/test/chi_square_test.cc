#include "eval/chi_square.h"

#include <cmath>

#include "gtest/gtest.h"

namespace visim::eval {
namespace {

// Reference quantiles (published chi-square tables, given here to full double precision).
struct QuantileCase {
  double p;
  double dof;
  double expected;
};

TEST(ChiSquareTest, QuantileMatchesTableValues) {
  const QuantileCase cases[] = {
      {0.95, 1, 3.841458820694124},    {0.99, 1, 6.634896601021214},
      {0.975, 3, 9.348403604496147},   {0.025, 3, 0.2157952826238981},
      {0.95, 10, 18.307038053275146},  {0.05, 10, 3.940299136119254},
      {0.99, 100, 135.80672317102676}, {0.01, 100, 70.06489492539978},
  };
  for (const QuantileCase& c : cases) {
    // An implementation without the Newton refinement (Wilson-Hilferty alone) is off by 1e-3
    // relative or more at low dof; the refined one must agree to 1e-9.
    EXPECT_NEAR(ChiSquareQuantile(c.p, c.dof), c.expected, 1e-9 * c.expected)
        << "p " << c.p << " dof " << c.dof;
  }
}

TEST(ChiSquareTest, QuantileMatchesClosedForms) {
  // Two dof: the CDF is 1 - exp(-x/2), so x = -2 ln(1 - p).
  for (double p : {1e-9, 0.01, 0.3, 0.5, 0.9, 0.999999}) {
    EXPECT_NEAR(ChiSquareQuantile(p, 2), -2.0 * std::log1p(-p),
                1e-12 * (1.0 - 2.0 * std::log1p(-p)))
        << p;
  }
  // One dof: the square of the normal quantile at (1 + p) / 2.
  for (double p : {0.1, 0.5, 0.95, 0.9999}) {
    const double z = NormalQuantile(0.5 * (1.0 + p));
    EXPECT_NEAR(ChiSquareQuantile(p, 1), z * z, 1e-10 * z * z) << p;
  }
}

TEST(ChiSquareTest, CdfInvertsQuantileOverAWideRange) {
  for (double dof : {0.5, 1.0, 3.0, 6.0, 30.0, 300.0, 3000.0, 30000.0}) {
    for (double p : {1e-12, 1e-6, 0.001, 0.025, 0.2, 0.5, 0.8, 0.975, 0.999, 1 - 1e-9}) {
      const double x = ChiSquareQuantile(p, dof);
      EXPECT_NEAR(ChiSquareCdf(x, dof), p, 1e-12 + 1e-10 * p) << "dof " << dof << " p " << p;
    }
  }
}

TEST(ChiSquareTest, NormalQuantileIsExact) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(NormalQuantile(0.995), 2.5758293035489004, 1e-14);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(NormalQuantile(1e-10), -6.361340902404056, 1e-12);
}

TEST(ChiSquareTest, RegularizedGammaKnownValues) {
  // P(1, x) = 1 - exp(-x) on both sides of the series / continued-fraction switch at x = a + 1.
  for (double x : {0.1, 1.0, 1.9, 2.1, 10.0, 40.0}) {
    EXPECT_NEAR(RegularizedGammaP(1.0, x), -std::expm1(-x), 1e-15) << x;
  }
  // P(1/2, x) = erf(sqrt(x)).
  for (double x : {0.01, 0.5, 1.49, 1.51, 8.0}) {
    EXPECT_NEAR(RegularizedGammaP(0.5, x), std::erf(std::sqrt(x)), 1e-15) << x;
  }
  EXPECT_EQ(RegularizedGammaP(2.0, 0.0), 0.0);
}

TEST(ChiSquareTest, AverageNeesBoundsScaleWithSamples) {
  const NeesBounds one = AverageNeesBounds(3, 1, 0.95);
  EXPECT_NEAR(one.lower, 0.2157952826238981, 1e-12);
  EXPECT_NEAR(one.upper, 9.348403604496147, 1e-12);
  // 50 runs: chi-square(150) / 50; the bounds tighten around 3.
  const NeesBounds fifty = AverageNeesBounds(3, 50, 0.95);
  EXPECT_NEAR(fifty.lower, ChiSquareQuantile(0.025, 150) / 50, 1e-14);
  EXPECT_NEAR(fifty.upper, ChiSquareQuantile(0.975, 150) / 50, 1e-14);
  EXPECT_LT(fifty.lower, 3.0);
  EXPECT_GT(fifty.upper, 3.0);
  EXPECT_GT(fifty.lower, 2.3);
  EXPECT_LT(fifty.upper, 3.8);
  EXPECT_TRUE(fifty.Contains(3.0));
  EXPECT_FALSE(fifty.Contains(4.0));
}

}  // namespace
}  // namespace visim::eval
