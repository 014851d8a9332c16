#include "noise/allan.h"

#include <cmath>
#include <tuple>
#include <vector>

#include "gtest/gtest.h"
#include "noise/random_stream.h"

namespace visim {
namespace {

TEST(AllanTest, ClusterSizesAreLogSpacedDistinctAndInRange) {
  const std::vector<int64_t> m = LogSpacedClusterSizes(100001, 10);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.front(), 1);
  EXPECT_LE(m.back(), 50000);
  EXPECT_GT(m.back(), 30000);
  for (size_t i = 1; i < m.size(); ++i) ASSERT_GT(m[i], m[i - 1]);
  // Ten per decade once the rounding no longer merges neighbours: 10^3 .. 10^4 holds 10.
  int in_decade = 0;
  for (int64_t v : m) in_decade += v >= 1000 && v < 10000;
  EXPECT_EQ(in_decade, 10);
}

// The cumulative-sum formula against the definition: half the mean squared difference of the
// means of adjacent clusters, over every start index (overlapping).
TEST(AllanTest, MatchesTheDefinitionOnASmallSignal) {
  RandomStream stream(1, "allan");
  std::vector<double> y(257);
  for (double& v : y) v = 5.0 + stream.Normal() + 0.01 * (&v - y.data());
  const double dt = 0.1;
  const std::vector<int64_t> sizes = {1, 2, 3, 7, 50, 128};
  const std::vector<AllanPoint> curve = OverlappingAllanDeviation(y, dt, sizes);
  ASSERT_EQ(curve.size(), sizes.size());
  for (const AllanPoint& p : curve) {
    const int64_t m = p.m, n = y.size();
    double sum = 0;
    int64_t count = 0;
    for (int64_t k = 0; k + 2 * m <= n; ++k) {
      double a = 0, b = 0;
      for (int64_t i = 0; i < m; ++i) a += y[k + i], b += y[k + m + i];
      const double d = (b - a) / m;
      sum += d * d;
      ++count;
    }
    EXPECT_NEAR(p.adev, std::sqrt(sum / (2 * count)), 1e-12) << "m=" << m;
    EXPECT_DOUBLE_EQ(p.tau, m * dt);
  }
  // Sizes beyond (n - 1) / 2 are skipped.
  EXPECT_TRUE(OverlappingAllanDeviation(y, dt, std::vector<int64_t>{129}).empty());
}

// On the exact model curve, the fit returns the model's terms.
TEST(AllanTest, FitRecoversTheTermsOfAnExactCurve) {
  const double n_white = 2e-3, k_walk = 5e-4;
  std::vector<AllanPoint> curve;
  for (double tau = 0.01; tau < 1e4; tau *= 1.3) {
    AllanPoint p;
    p.tau = tau;
    p.m = static_cast<int64_t>(tau * 100);
    p.edf = 1e6 / tau;
    p.adev = std::sqrt(n_white * n_white / tau + k_walk * k_walk * tau / 3);
    curve.push_back(p);
  }
  const AllanNoiseFit fit = FitAllanNoise(curve);
  EXPECT_NEAR(fit.white_density, n_white, 1e-9 * n_white);
  EXPECT_NEAR(fit.random_walk, k_walk, 1e-9 * k_walk);
  // The minimum of N^2 / tau + K^2 tau / 3 lies at tau = sqrt(3) N / K = 6.93 s.
  EXPECT_NEAR(fit.bias_instability_tau, std::sqrt(3.0) * n_white / k_walk, 0.3 * 6.93);
  const double min_adev = std::sqrt(2 * n_white * k_walk / std::sqrt(3.0));
  EXPECT_NEAR(fit.bias_instability * 0.6642824702679600, min_adev, 0.01 * min_adev);
  EXPECT_TRUE(fit.white_resolved);
  EXPECT_TRUE(fit.walk_resolved);
  EXPECT_TRUE(fit.minimum_resolved);
  // Cut at 1 s, well before the terms cross at 6.9 s: the random walk and the minimum are not
  // shown, whatever K the least squares gives the falling curve.
  std::vector<AllanPoint> short_curve;
  for (const AllanPoint& p : curve) {
    if (p.tau < 1.0) short_curve.push_back(p);
  }
  const AllanNoiseFit short_fit = FitAllanNoise(short_curve);
  EXPECT_TRUE(short_fit.white_resolved);
  EXPECT_FALSE(short_fit.walk_resolved);
  EXPECT_FALSE(short_fit.minimum_resolved);
}

// The last points of a record rest on a few clusters: a low one there is chance, not the floor.
TEST(AllanTest, BiasInstabilityIgnoresPointsOfFewDegreesOfFreedom) {
  std::vector<AllanPoint> curve;
  for (const auto& [tau, adev, edf] : std::vector<std::tuple<double, double, double>>{
           {1.0, 3e-4, 1000.0}, {3.0, 2e-4, 300.0}, {30.0, 2.5e-4, 30.0}, {300.0, 1e-4, 3.0}}) {
    AllanPoint p;
    p.tau = tau;
    p.adev = adev;
    p.edf = edf;
    curve.push_back(p);
  }
  const AllanNoiseFit fit = FitAllanNoise(curve);
  EXPECT_EQ(fit.bias_instability_tau, 3.0);
  EXPECT_NEAR(fit.bias_instability * 0.6642824702679600, 2e-4, 1e-12);
  // With no point that well known, the minimum of all.
  for (AllanPoint& p : curve) p.edf = 5.0;
  EXPECT_EQ(FitAllanNoise(curve).bias_instability_tau, 300.0);
}

// White noise alone: slope -1/2 everywhere, so adev(1 s) is the density.
TEST(AllanTest, WhiteNoiseGivesItsDensityAtOneSecond) {
  const double density = 3e-3, dt = 0.005;
  RandomStream stream(2, "white");
  std::vector<double> y(400000);
  for (double& v : y) v = density / std::sqrt(dt) * stream.Normal();
  const auto curve = OverlappingAllanDeviation(y, dt, LogSpacedClusterSizes(y.size()));
  for (const AllanPoint& p : curve) {
    // Each point within 5 of its own relative standard errors (~1 / sqrt(edf)).
    ASSERT_NEAR(p.adev * std::sqrt(p.tau), density, 5 * density / std::sqrt(p.edf)) << p.tau;
  }
  const AllanNoiseFit fit = FitAllanNoise(curve);
  EXPECT_NEAR(fit.white_density, density, 0.01 * density);
  EXPECT_LT(fit.random_walk, 0.05 * density);
}

TEST(GaussMarkovAllanTest, SeriesBranchMeetsTheClosedFormAtItsEdge) {
  const double below = GaussMarkovAllanVariance(1.0, 1.0, 1e-2 * (1 - 1e-12));
  const double above = GaussMarkovAllanVariance(1.0, 1.0, 1e-2 * (1 + 1e-12));
  EXPECT_NEAR(below / above, 1.0, 1e-8);
  // Asymptotes: 2 sigma^2 t / (3 tau) for t << tau, 2 sigma^2 tau / t for t >> tau.
  EXPECT_NEAR(GaussMarkovAllanVariance(2.0, 10.0, 1e-6) / (2 * 4 * 1e-6 / 30), 1.0, 1e-6);
  EXPECT_NEAR(GaussMarkovAllanVariance(2.0, 10.0, 1e6) / (2 * 4 * 10 / 1e6), 1.0, 2e-5);
}

// The sampled-process formula against a direct double sum over the AR(1) covariance.
TEST(GaussMarkovAllanTest, SampledFormulaMatchesDirectSums) {
  const double sigma = 0.3, tau = 0.05, dt = 0.01;
  const double phi = std::exp(-dt / tau);
  for (int64_t m : {1, 2, 5, 17}) {
    double var = 0, cov = 0;
    for (int64_t i = 0; i < m; ++i) {
      for (int64_t j = 0; j < m; ++j) var += std::pow(phi, std::abs(i - j));
      for (int64_t j = m; j < 2 * m; ++j) cov += std::pow(phi, j - i);
    }
    const double direct = sigma * sigma * (var - cov) / (m * m);
    EXPECT_NEAR(SampledGaussMarkovAllanVariance(sigma, tau, dt, m), direct, 1e-12 * direct) << m;
  }
  // Far from the sampling scale it tends to the continuous-time curve.
  EXPECT_NEAR(SampledGaussMarkovAllanVariance(sigma, 1.0, 1e-4, 5000) /
                  GaussMarkovAllanVariance(sigma, 1.0, 0.5),
              1.0, 1e-3);
  // tau >> dt: no cancellation (long double), the small-t asymptote 2 sigma^2 t / (3 tau) holds
  // to O(1 / m) for m >> 1.
  EXPECT_NEAR(SampledGaussMarkovAllanVariance(1.0, 1e9, 0.01, 1000) / (2 * 10.0 / 3e9), 1.0, 2e-3);
}

TEST(GaussMarkovAllanTest, FitRecoversAnExactSampledCurve) {
  const double sigma = 0.02, tau = 3.0, dt = 0.01;
  std::vector<AllanPoint> curve;
  for (int64_t m : LogSpacedClusterSizes(2000000)) {
    AllanPoint p;
    p.m = m;
    p.tau = m * dt;
    p.edf = 2e6 / m;
    p.adev = std::sqrt(SampledGaussMarkovAllanVariance(sigma, tau, dt, m));
    curve.push_back(p);
  }
  const GaussMarkovFit fit = FitGaussMarkov(curve);
  EXPECT_NEAR(fit.tau, tau, 1e-3 * tau);
  EXPECT_NEAR(fit.sigma, sigma, 1e-3 * sigma);
}

}  // namespace
}  // namespace visim
