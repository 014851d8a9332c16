#include "noise/random_stream.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "gtest/gtest.h"

namespace visim {
namespace {

// Pins the documented algorithms: a change of the generator, the seeding or the normal transform
// would silently change every simulation, so it must show up here.
TEST(RandomStreamTest, Xoshiro256StarStarMatchesReferenceSequence) {
  // Reference outputs of xoshiro256** from the state {1, 2, 3, 4} (Vigna's reference code).
  RandomStream stream = RandomStream::FromState({{1, 2, 3, 4}});
  EXPECT_EQ(stream.NextU64(), 11520u);
  EXPECT_EQ(stream.NextU64(), 0u);
  EXPECT_EQ(stream.NextU64(), 1509978240u);
  EXPECT_EQ(stream.NextU64(), 1215971899390074240u);
}

TEST(RandomStreamTest, Fnv1aMatchesPublishedVectors) {
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(RandomStreamTest, SeedingAndNormalAreFrozen) {
  RandomStream stream(42, "imu0");
  const RandomStream::State s = stream.state();
  EXPECT_EQ(s.s[0], 0xdf6924816985c452ULL);
  EXPECT_EQ(stream.NextU64(), 0x12e5ef3903effdceULL);
  // Exact (bit-for-bit) values: the ziggurat's tables are fixed constants and its rare paths use
  // IEEE-exact operations only.
  EXPECT_EQ(stream.Normal(), -0x1.612bd6b1e068ap+0);
  EXPECT_EQ(stream.Normal(), 0x1.b3ec3b5f7a257p-9);
  EXPECT_EQ(stream.Uniform(), 0x1.8fcbbd36f6e8p-5);
  // A checksum over many values pins the wedge and tail paths too (they are taken by ~1.5 % of
  // the values, so 100000 draws go through both hundreds of times).
  uint64_t hash = 0xcbf29ce484222325ULL;
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double x = stream.Normal();
    uint64_t word;
    std::memcpy(&word, &x, sizeof(word));
    hash = (hash ^ word) * 0x100000001b3ULL;
    sum += x;
  }
  EXPECT_EQ(hash, 0x18488fc99b65edbfULL);
  EXPECT_EQ(sum, 0x1.fd3ded8554572p+2);
  EXPECT_EQ(stream.NextU64(), 0x5fac04be9a69df06ULL);
}

namespace wedge_test {
#include "noise/ziggurat_tables.inc"
}  // namespace wedge_test

// The wedge's squeeze decides only what the exponential would: over every layer, random points
// and points within a few ulps of the density (where it must leave the verdict to
// DeterministicExp), and it decides nearly all random points, or it would save nothing.
TEST(RandomStreamTest, WedgeSqueezeAgreesWithTheExponential) {
  using wedge_test::kZigguratF;
  using wedge_test::kZigguratX;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int64_t decided = 0, points = 0;
  for (int layer = 1; layer <= 255; ++layer) {
    const double a = kZigguratX[layer + 1], b = kZigguratX[layer];
    const double fa = kZigguratF[layer + 1], fb = kZigguratF[layer];
    for (int k = 0; k < 4000; ++k) {
      const double x = a + unit(rng) * (b - a);
      const double density = DeterministicExp(-0.5 * x * x);
      const double y = fb + unit(rng) * (fa - fb);
      const int verdict = ziggurat_internal::WedgeVerdict(layer, x, y);
      ++points;
      decided += verdict != 0;
      if (verdict != 0) ASSERT_EQ(verdict > 0, y < density) << layer << " " << x << " " << y;
      for (const int ulps : {-1000, -2, -1, 0, 1, 2, 1000}) {
        double near = density;
        for (int u = 0; u < std::abs(ulps); ++u) near = std::nextafter(near, ulps < 0 ? 0.0 : 2.0);
        const int v = ziggurat_internal::WedgeVerdict(layer, x, near);
        ASSERT_EQ(v, 0) << layer << " " << x << " " << ulps;
      }
    }
  }
  EXPECT_GT(decided, points * 95 / 100) << decided << " of " << points;
}

TEST(RandomStreamTest, BatchNormalsEqualSingleNormals) {
  RandomStream a(3, "batch"), b(3, "batch");
  // Enough values that the wedge and tail paths (variable draws) occur many times.
  const int n = 200000;
  std::vector<double> batch(n);
  a.Normals(batch.data(), n);
  for (int i = 0; i < n; ++i) ASSERT_EQ(batch[i], b.Normal()) << i;
  EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RandomStreamTest, SameSeedAndNameGiveIdenticalStreams) {
  RandomStream a(7, "cam0"), b(7, "cam0");
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
}

TEST(RandomStreamTest, DifferentNamesOrSeedsGiveDifferentStreams) {
  const uint64_t first_a = RandomStream(7, "cam0").NextU64();
  EXPECT_NE(first_a, RandomStream(7, "cam1").NextU64());
  EXPECT_NE(first_a, RandomStream(8, "cam0").NextU64());
  EXPECT_NE(first_a, RandomStream(7, "").NextU64());
  // Seed 0 with the empty name is still a valid, non-degenerate stream.
  RandomStream zero(0, "");
  EXPECT_NE(zero.NextU64(), zero.NextU64());
}

TEST(DeterministicLogTest, AgreesWithLibmToTwoUlps) {
  RandomStream stream(1, "log_test");
  for (int i = 0; i < 200000; ++i) {
    // Log-uniform over the whole normal range and a few subnormals.
    const double x =
        std::ldexp(1.0 + stream.Uniform(), static_cast<int>(stream.UniformInt(2080)) - 1060);
    const double expected = std::log(x);
    const double got = DeterministicLog(x);
    const double ulp = std::nextafter(std::fabs(expected), INFINITY) - std::fabs(expected);
    ASSERT_LE(std::fabs(got - expected), 2 * ulp) << "x=" << x;
  }
  EXPECT_EQ(DeterministicLog(1.0), 0.0);
  EXPECT_EQ(DeterministicLog(0.0), -INFINITY);
  EXPECT_TRUE(std::isnan(DeterministicLog(-1.0)));
  EXPECT_EQ(DeterministicLog(INFINITY), INFINITY);
}

TEST(DeterministicExpTest, AgreesWithLibmToTwoUlps) {
  RandomStream stream(1, "exp_test");
  for (int i = 0; i < 200000; ++i) {
    // Uniform over the whole finite range (including results in the subnormal range), and
    // densely over the wedge arguments of the ziggurat, [-6.7, 0].
    const double x = i % 2 == 0 ? stream.Uniform(-745.0, 709.7) : stream.Uniform(-6.7, 0.0);
    const double expected = std::exp(x);
    const double got = DeterministicExp(x);
    const double ulp = std::max(std::nextafter(expected, INFINITY) - expected,
                                std::numeric_limits<double>::denorm_min());
    ASSERT_LE(std::fabs(got - expected), 2 * ulp) << "x=" << x;
  }
  EXPECT_EQ(DeterministicExp(0.0), 1.0);
  EXPECT_EQ(DeterministicExp(-0.0), 1.0);
  EXPECT_LE(std::fabs(DeterministicExp(1.0) - M_E), 0x1.0p-51);  // one ulp of e
  EXPECT_EQ(DeterministicExp(710.0), INFINITY);
  EXPECT_EQ(DeterministicExp(INFINITY), INFINITY);
  EXPECT_EQ(DeterministicExp(-746.0), 0.0);
  EXPECT_EQ(DeterministicExp(-INFINITY), 0.0);
  EXPECT_TRUE(std::isnan(DeterministicExp(NAN)));
  // Near the overflow threshold the result is still finite and accurate.
  EXPECT_NEAR(DeterministicExp(709.78) / std::exp(709.78), 1.0, 1e-15);
}

// Phi(NormalQuantile(p)) must return p: this catches a wrong AS241 coefficient anywhere. A
// relative error e of x moves Phi(x) by about x^2 e relative, hence the (1 + x^2) scaling; AS241
// is good to ~1e-16 in x.
TEST(NormalQuantileTest, InvertsTheNormalCdf) {
  auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  for (double p = 1e-300; p < 0.5; p *= 1.37) {
    const double x = NormalQuantile(p);
    EXPECT_NEAR(phi(x) / p, 1.0, (1.0 + x * x) * 1e-15) << "p=" << p;
  }
  for (double p = 0.01; p < 0.99; p += 0.01) {
    EXPECT_NEAR(phi(NormalQuantile(p)), p, 1e-15) << "p=" << p;
  }
  // On the grid (k + 1/2) 2^-52, 1 - p is exact, so the two tails mirror.
  for (double k : {0.0, 1.0, 12345.0, 1e9, 1e15, 2.2e15}) {
    const double p = (k + 0.5) * 0x1.0p-52;
    EXPECT_EQ(NormalQuantile(1.0 - p), -NormalQuantile(p)) << "k=" << k;
  }
  EXPECT_EQ(NormalQuantile(0.5), 0.0);
  EXPECT_EQ(NormalQuantile(0.0), -INFINITY);
  EXPECT_EQ(NormalQuantile(1.0), INFINITY);
  EXPECT_TRUE(std::isnan(NormalQuantile(1.5)));
}

// Sample moments of 1e6 normals within 5 standard errors of N(0, 1): mean 0 (se 1e-3),
// variance 1 (se 1.4e-3), skewness 0 (se 2.4e-3), kurtosis 3 (se 4.9e-3).
TEST(RandomStreamTest, NormalMomentsMatchStandardNormal) {
  RandomStream stream(2024, "moments");
  const int n = 1000000;
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = stream.Normal();
    m1 += x;
    m2 += x * x;
    m3 += x * x * x;
    m4 += x * x * x * x;
  }
  m1 /= n, m2 /= n, m3 /= n, m4 /= n;
  EXPECT_NEAR(m1, 0.0, 5e-3);
  EXPECT_NEAR(m2, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m3, 0.0, 5 * std::sqrt(6.0 / n));
  EXPECT_NEAR(m4, 3.0, 5 * std::sqrt(96.0 / n));
}

double NormalTailProbability(double t) { return 0.5 * std::erfc(t / std::sqrt(2.0)); }

// Counts beyond k sigma, each side separately, for k = 1..6 over 1e8 values against the exact
// normal CDF, within 5 binomial standard errors. Beyond 5 sigma 57 values are expected per side
// (so the band is about +-65 %); beyond 6 sigma only 0.1 per side, so there the check is that at
// most 4 appear (Poisson tail 4e-6). The ziggurat's tail path starts at r = 3.654, so k = 4, 5, 6
// test it and k = 1..3 test the layers.
TEST(RandomStreamTest, NormalTailFractionsMatchTheNormalCdfToSixSigma) {
  RandomStream stream(5, "tails");
  const int64_t n = 100000000;
  int64_t above[7] = {0}, below[7] = {0};
  for (int64_t i = 0; i < n; ++i) {
    const double x = stream.Normal();
    for (int k = 1; k <= 6; ++k) {
      above[k] += x > k;
      below[k] += x < -k;
    }
  }
  for (int k = 1; k <= 5; ++k) {
    const double p = NormalTailProbability(k);
    const double expected = n * p, se = std::sqrt(n * p * (1 - p));
    EXPECT_NEAR(above[k], expected, 5 * se) << "x > " << k;
    EXPECT_NEAR(below[k], expected, 5 * se) << "x < -" << k;
  }
  EXPECT_LE(above[6] + below[6], 4);
}

// The distribution of the tail path itself: among values with |x| > r (the ziggurat's tail
// start), the share beyond t must be Phi(-t) / Phi(-r): chi-square over 5 bins up to 4.7 sigma
// and beyond (about 100 values expected in the last), with 4e7 values (~10000 in the tail).
TEST(RandomStreamTest, NormalTailShapeBeyondTheZigguratBase) {
  const double r = 3.6541528853610088;
  const double edges[] = {r, 3.8, 4.0, 4.3, 4.7, INFINITY};
  const int kBins = 5;  // 4 degrees of freedom: the 99.99 % quantile is 23.5
  RandomStream stream(17, "tail_shape");
  int64_t counts[kBins] = {0};
  int64_t total = 0;
  for (int i = 0; i < 40000000; ++i) {
    const double a = std::fabs(stream.Normal());
    if (a <= r) continue;
    ++total;
    for (int b = 0; b < kBins; ++b) counts[b] += a > edges[b] && a <= edges[b + 1];
  }
  ASSERT_GT(total, 9000);
  double chi2 = 0;
  for (int b = 0; b < kBins; ++b) {
    const double p = (NormalTailProbability(edges[b]) -
                      (std::isinf(edges[b + 1]) ? 0.0 : NormalTailProbability(edges[b + 1]))) /
                     NormalTailProbability(r);
    const double expected = total * p;
    chi2 += (counts[b] - expected) * (counts[b] - expected) / expected;
  }
  EXPECT_LT(chi2, 23.5);
}

// Chi-square goodness of fit of 2e7 values over 92 bins: width 0.1 on [-4.5, 4.5] plus the two
// tails (smallest expected count ~40). 91 degrees of freedom: the 99.99 % quantile is 149.9. A
// wrong table entry moves a layer's mass by far more than the ~0.2 % relative per bin this
// resolves.
TEST(RandomStreamTest, NormalChiSquareGoodnessOfFit) {
  RandomStream stream(77, "chi_square");
  const int n = 20000000;
  const int kInner = 90;
  std::vector<int64_t> counts(kInner + 2, 0);
  for (int i = 0; i < n; ++i) {
    const double x = stream.Normal();
    int bin;
    if (x < -4.5) {
      bin = 0;
    } else if (x >= 4.5) {
      bin = kInner + 1;
    } else {
      bin = 1 + std::min(kInner - 1, static_cast<int>((x + 4.5) * 10.0));
    }
    ++counts[bin];
  }
  auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  double chi2 = 0;
  for (int b = 0; b < kInner + 2; ++b) {
    const double lo = b == 0 ? -INFINITY : -4.5 + 0.1 * (b - 1);
    const double hi = b == kInner + 1 ? INFINITY : -4.5 + 0.1 * b;
    const double expected =
        n * ((std::isinf(hi) ? 1.0 : cdf(hi)) - (std::isinf(lo) ? 0.0 : cdf(lo)));
    chi2 += (counts[b] - expected) * (counts[b] - expected) / expected;
  }
  EXPECT_LT(chi2, 149.9);
}

TEST(RandomStreamTest, UniformMomentsAndRange) {
  RandomStream stream(3, "uniform");
  const int n = 1000000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = stream.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  // Mean 1/2 (se 2.9e-4), second moment 1/3 (se 3e-4).
  EXPECT_NEAR(sum / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(sum2 / n, 1.0 / 3.0, 5 * std::sqrt(4.0 / 45 / n));
  for (int i = 0; i < 1000; ++i) {
    const double v = stream.Uniform(-2.0, 3.0);
    ASSERT_GE(v, -2.0);
    ASSERT_LT(v, 3.0);
  }
}

// Chi-square over 7 bins (6 degrees of freedom): the 99.99% quantile is 27.9.
TEST(RandomStreamTest, UniformIntIsUnbiased) {
  RandomStream stream(11, "ints");
  const int n = 700000;
  std::vector<int> counts(7, 0);
  for (int i = 0; i < n; ++i) {
    const uint64_t k = stream.UniformInt(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / 7.0) * (c - n / 7.0) / (n / 7.0);
  EXPECT_LT(chi2, 27.9);
  EXPECT_EQ(stream.UniformInt(1), 0u);
  // A range just above 2^63 rejects almost half the draws; the values must still be in range
  // and hit both halves.
  const uint64_t big = (uint64_t{1} << 63) + 1;
  int upper = 0;
  for (int i = 0; i < 10000; ++i) {
    const uint64_t k = stream.UniformInt(big);
    ASSERT_LT(k, big);
    upper += k >= (uint64_t{1} << 62);
  }
  EXPECT_NEAR(upper, 5000, 5 * 50);
}

// Two streams of one seed: their normals must be uncorrelated (|rho| < 5 / sqrt(n)), also at
// small lags, so e.g. the IMU and a camera never share noise.
TEST(RandomStreamTest, StreamsOfOneSeedAreIndependent) {
  RandomStream a(9, "imu0"), b(9, "cam0");
  const int n = 400000;
  std::vector<double> x(n), y(n);
  for (int i = 0; i < n; ++i) x[i] = a.Normal(), y[i] = b.Normal();
  for (int lag = 0; lag < 3; ++lag) {
    double cross = 0, auto_x = 0;
    for (int i = lag; i < n; ++i) {
      cross += x[i] * y[i - lag];
      if (lag > 0) auto_x += x[i] * x[i - lag];
    }
    EXPECT_NEAR(cross / n, 0.0, 5 / std::sqrt(n)) << "lag " << lag;
    EXPECT_NEAR(auto_x / n, 0.0, 5 / std::sqrt(n)) << "lag " << lag;
  }
}

// Successive values of one stream are independent in magnitude too, not just uncorrelated: the
// ziggurat draws a variable number of words, so a large value (wedge or tail, extra draws) must
// not make the next one larger or smaller. x^2 - 1 has mean 0 and variance 2, so the lag
// products have standard error 2 / sqrt(n); the sign of the next value must not depend on the
// size of this one either.
TEST(RandomStreamTest, SuccessiveNormalsAreIndependentInMagnitude) {
  RandomStream stream(10, "magnitude");
  const int n = 1000000;
  std::vector<double> x(n);
  stream.Normals(x.data(), n);
  for (int lag = 1; lag <= 3; ++lag) {
    double squares = 0, sign_after_large = 0;
    int64_t large = 0;
    for (int i = lag; i < n; ++i) {
      squares += (x[i] * x[i] - 1.0) * (x[i - lag] * x[i - lag] - 1.0);
      if (std::fabs(x[i - lag]) > 2.0) {
        ++large;
        sign_after_large += x[i] > 0 ? 1.0 : -1.0;
      }
    }
    EXPECT_NEAR(squares / n, 0.0, 5 * 2.0 / std::sqrt(n)) << "lag " << lag;
    // About 45500 values follow one beyond 2 sigma; their signs are fair coins.
    EXPECT_NEAR(sign_after_large / large, 0.0, 5 / std::sqrt(large)) << "lag " << lag;
  }
}

}  // namespace
}  // namespace visim
