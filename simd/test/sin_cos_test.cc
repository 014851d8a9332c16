// SinCos: within 1 ulp of long double sinl/cosl (64-bit significands, so their own error is a
// thousandth of a double ulp) on the spline's range [-pi, pi], near multiples of pi/2 where the
// reduction cancels, where the quadrant changes, on tiny and subnormal angles and up to the end of
// the reduced range; the signs and specials; and lanes of two and four (compiled for AVX2) give the
// double's bits.

#include "simd/sin_cos.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "gtest/gtest.h"
#include "simd/isa.h"
#include "simd/lanes.h"

namespace visim {
namespace simd {
namespace {

// |got - exact| in ulps of the double nearest `exact`.
double UlpError(double got, long double exact) {
  const double nearest = static_cast<double>(exact);
  const double ulp = std::nextafter(std::abs(nearest), std::numeric_limits<double>::infinity()) -
                     std::abs(nearest);
  if (ulp == 0.0 || !std::isfinite(ulp)) return 0.0;
  return static_cast<double>(std::abs(static_cast<long double>(got) - exact) / ulp);
}

std::vector<double> TestAngles() {
  std::vector<double> x;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> spline(-M_PI, M_PI), wide(-1e5, 1e5);
  for (int i = 0; i < 1000000; ++i) x.push_back(spline(rng));
  for (int i = 0; i < 100000; ++i) x.push_back(wide(rng));
  // The doubles around k pi / 2 (and -k pi / 2), 20 ulps either side, for k up to 2000.
  for (int k = 1; k <= 2000; ++k) {
    double d = static_cast<double>(static_cast<long double>(k) * 1.5707963267948966192313216916L);
    for (int step = 0; step < 20; ++step) d = std::nextafter(d, 0.0);
    for (int step = 0; step < 40; ++step) {
      x.push_back(d);
      x.push_back(-d);
      d = std::nextafter(d, 1e300);
    }
  }
  // Around (k + 1/2) pi / 2, where the quadrant n changes.
  for (int k = 0; k <= 100; ++k) {
    double d = static_cast<double>((k + 0.5L) * 1.5707963267948966192313216916L);
    for (int step = 0; step < 20; ++step) d = std::nextafter(d, 0.0);
    for (int step = 0; step < 40; ++step) {
      x.push_back(d);
      x.push_back(-d);
      d = std::nextafter(d, 1e300);
    }
  }
  for (double e = -1074; e < -1; e += 0.37) x.push_back(std::exp2(e));
  for (double v : {0.0, M_PI_4, M_PI_2, M_PI, 3 * M_PI_2, 1e-8, 0.5, 1.0, 2.0, 3.0,
                   kSinCosReducedRange, std::nextafter(kSinCosReducedRange, 0.0)}) {
    x.push_back(v);
    x.push_back(-v);
  }
  return x;
}

TEST(SinCos, WithinOneUlpOfLongDouble) {
  double worst_sin = 0.0, worst_cos = 0.0;
  double worst_sin_x = 0.0, worst_cos_x = 0.0;
  for (const double x : TestAngles()) {
    double s, c;
    SinCos(x, &s, &c);
    const double es = UlpError(s, sinl(static_cast<long double>(x)));
    const double ec = UlpError(c, cosl(static_cast<long double>(x)));
    if (es > worst_sin) worst_sin = es, worst_sin_x = x;
    if (ec > worst_cos) worst_cos = ec, worst_cos_x = x;
  }
  EXPECT_LT(worst_sin, 1.0) << "at x = " << worst_sin_x;
  EXPECT_LT(worst_cos, 1.0) << "at x = " << worst_cos_x;
  std::printf("worst: sin %.3f ulp at %.17g, cos %.3f ulp at %.17g\n", worst_sin, worst_sin_x,
              worst_cos, worst_cos_x);
}

TEST(SinCos, SignsAndSpecials) {
  double s, c;
  SinCos(0.0, &s, &c);
  EXPECT_EQ(s, 0.0);
  EXPECT_FALSE(std::signbit(s));
  EXPECT_EQ(c, 1.0);
  SinCos(-0.0, &s, &c);
  EXPECT_EQ(s, 0.0);
  EXPECT_TRUE(std::signbit(s));
  EXPECT_EQ(c, 1.0);
  for (const double bad :
       {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::quiet_NaN()}) {
    SinCos(bad, &s, &c);
    EXPECT_TRUE(std::isnan(s)) << bad;
    EXPECT_TRUE(std::isnan(c)) << bad;
  }
  // Beyond the reduced range libm takes over.
  SinCos(1e10, &s, &c);
  EXPECT_EQ(s, std::sin(1e10));
  EXPECT_EQ(c, std::cos(1e10));
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(a)) == 0; }

template <typename L>
void SinCosLanes(const double* x, double* s, double* c) {
  constexpr int kWidth = LaneCount<L>();
  L lx, ls, lc;
  for (int l = 0; l < kWidth; ++l) lx[l] = x[l];
  SinCos(lx, &ls, &lc);
  for (int l = 0; l < kWidth; ++l) s[l] = ls[l], c[l] = lc[l];
}

__attribute__((target("avx2"))) void SinCosAvx2(const double* x, double* s, double* c) {
  SinCosLanes<Lanes4>(x, s, c);
}

// Mixed lanes, some beyond the reduced range or not finite, so a group takes both paths.
TEST(SinCos, LanesGiveTheBitsOfADouble) {
  std::vector<double> x = TestAngles();
  for (int i = 0; i < 64; ++i) {
    x.insert(x.begin() + 13 * i, i % 3 == 0 ? 1e12 : i % 3 == 1 ? -INFINITY : NAN);
  }
  x.resize(x.size() / 4 * 4);
  const bool avx2 = IsaAvailable(Isa::kAvx2);
  for (size_t i = 0; i < x.size(); i += 4) {
    double s[4], c[4], s2[4], c2[4], s4[4], c4[4];
    for (int l = 0; l < 4; ++l) SinCos(x[i + l], &s[l], &c[l]);
    SinCosLanes<Lanes>(&x[i], s2, c2);
    SinCosLanes<Lanes>(&x[i + 2], s2 + 2, c2 + 2);
    if (avx2) SinCosAvx2(&x[i], s4, c4);
    for (int l = 0; l < 4; ++l) {
      ASSERT_TRUE(SameBits(s[l], s2[l]) && SameBits(c[l], c2[l])) << x[i + l];
      if (avx2) {
        ASSERT_TRUE(SameBits(s[l], s4[l]) && SameBits(c[l], c4[l])) << x[i + l];
      }
    }
  }
}

}  // namespace
}  // namespace simd
}  // namespace visim
