#include "noise/random_stream.h"

#include <cmath>
#include <cstdint>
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
  // Exact (bit-for-bit) values: the normal transform uses IEEE-exact operations only.
  EXPECT_EQ(stream.Normal(), 0x1.74ab93a9b4a47p-3);
  EXPECT_EQ(stream.Normal(), -0x1.7367ae0dbf408p+1);
  EXPECT_EQ(stream.Uniform(), 0x1.8fcbbd36f6e8p-5);
}

TEST(RandomStreamTest, BatchNormalsEqualSingleNormals) {
  RandomStream a(3, "batch"), b(3, "batch");
  std::vector<double> batch(1000);
  a.Normals(batch.data(), 1000);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(batch[i], b.Normal()) << i;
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
  // The grid Normal() draws from is symmetric and 1 - p is exact on it, so the two tails mirror.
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

TEST(RandomStreamTest, NormalTailFractionsMatch) {
  // P(|X| > 3) = 2.6998e-3; with 1e6 draws the count is ~2700 +- 52.
  RandomStream stream(5, "tails");
  int beyond3 = 0;
  for (int i = 0; i < 1000000; ++i) beyond3 += std::fabs(stream.Normal()) > 3.0;
  EXPECT_NEAR(beyond3, 2699.8, 5 * 52.0);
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

}  // namespace
}  // namespace visim
