#ifndef VISIM_SIMD_SIN_COS_H_
#define VISIM_SIMD_SIN_COS_H_

// sin and cos of a double, or of lanes of doubles (simd/lanes.h), with the same bits for both:
// the spline kernel evaluates four samples at once and must give what it gives for one, and a
// call into libm per lane cost more than the rest of its rotation. Also independent of the
// system's libm, whose last bits differ between versions, so outputs do not change with it.
//
// Error below 1 ulp (//simd:sin_cos_test measures it against long double sinl/cosl). The method
// is fdlibm's (Sun Microsystems, as refined in FreeBSD's msun): x = n pi/2 + (y0 + y1) with pi/2
// in four parts (Cody-Waite; 151 bits, enough for any double near a multiple of pi/2 at this
// range, with the subtractions' rounding errors carried), then the minimax polynomials of sin and
// cos on [-pi/4, pi/4] chosen by n mod 4. |x| up to kSinCosReducedRange takes that path; a larger
// or non-finite x goes to libm lane by lane (the spline's angles are at most pi).
//
// Needs -ffp-contract=off in the including target (DETERMINISTIC_COPTS), as every lane code does.

#include <cmath>
#include <cstdint>

#include "simd/lanes.h"

namespace visim {
namespace simd {

// n pi/2 with n < 2^20 keeps n * kPio2Part1 (33 significant bits) exact.
inline constexpr double kSinCosReducedRange = 0x1p19;

namespace sin_cos_internal {

template <typename T>
struct IntOf {
  using type = int64_t;
};
template <>
struct IntOf<Lanes> {
  using type = LaneMask;
};
template <>
struct IntOf<Lanes4> {
  using type = LaneMask4;
};

inline constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
// pi/2 = kPio2Part1 + kPio2Part2 + kPio2Part3 + kPio2Part3Tail to 151 bits; the first three
// have 33 significant bits each.
inline constexpr double kPio2Part1 = 0x1.921fb544p+0;
inline constexpr double kPio2Part2 = 0x1.0b4611a6p-34;
inline constexpr double kPio2Part3 = 0x1.3198a2ep-69;
inline constexpr double kPio2Part3Tail = 0x1.b839a252049c1p-104;
// Adding and subtracting 1.5 * 2^52 rounds to the nearest integer (ties to even) below 2^51,
// and leaves that integer in the low bits of the sum's significand.
inline constexpr double kRoundingShifter = 0x1.8p52;

// *sum = a + b, and *error what rounding the sum dropped (Knuth's TwoSum: exact for any a, b).
template <typename T>
VISIM_LANES_INLINE void TwoSum(const T& a, const T& b, T* sum, T* error) {
  *sum = a + b;
  const T b_part = *sum - a;
  const T a_part = *sum - b_part;
  *error = (a - a_part) + (b - b_part);
}

// Minimax sin and cos of y = y0 + y1 on [-pi/4, pi/4] (fdlibm's __kernel_sin and __kernel_cos
// coefficients, FreeBSD's evaluation order).
template <typename T>
VISIM_LANES_INLINE void KernelSinCos(const T& y0, const T& y1, T* s, T* c) {
  const T z = y0 * y0;
  const T w = z * z;
  {
    const T r = 0x1.111111110f8a6p-7 + z * (-0x1.a01a019c161d5p-13 + z * 0x1.71de357b1fe7dp-19) +
                z * w * (-0x1.ae5e68a2b9cebp-26 + z * 0x1.5d93a5acfd57cp-33);
    const T v = z * y0;
    *s = y0 - ((z * (0.5 * y1 - v * r) - y1) - v * -0x1.5555555555549p-3);
  }
  {
    const T r =
        z * (0x1.555555555554cp-5 + z * (-0x1.6c16c16c15177p-10 + z * 0x1.a01a019cb1590p-16)) +
        w * w * (-0x1.27e4f809c52adp-22 + z * (0x1.1ee9ebdb4b1c4p-29 + z * -0x1.8fae9be8838d4p-37));
    const T hz = 0.5 * z;
    const T one_minus_hz = 1.0 - hz;
    *c = one_minus_hz + (((1.0 - one_minus_hz) - hz) + (z * r - y0 * y1));
  }
}

}  // namespace sin_cos_internal

template <typename T>
VISIM_LANES_INLINE void SinCos(const T& x, T* sin_x, T* cos_x) {
  using namespace sin_cos_internal;
  const T shifted = x * kTwoOverPi + kRoundingShifter;
  const T n = shifted - kRoundingShifter;
  typename IntOf<T>::type quadrant;
  static_assert(sizeof(quadrant) == sizeof(shifted));
  __builtin_memcpy(&quadrant, &shifted, sizeof(quadrant));
  // y = x - n pi/2. n * kPio2Part1 and the next two products are exact (33-bit parts, n < 2^20),
  // and so is x - n * kPio2Part1 (the two are within a factor of 2). The next two subtractions
  // carry their rounding errors (TwoSum), so y keeps its digits however much cancels near a
  // multiple of pi/2.
  const T r1 = x - n * kPio2Part1;
  T r2, e2, r3, e3;
  TwoSum(r1, -(n * kPio2Part2), &r2, &e2);
  TwoSum(r2, -(n * kPio2Part3), &r3, &e3);
  const T tail = (e2 + e3) - n * kPio2Part3Tail;
  const T y0 = r3 + tail;
  const T y1 = (r3 - y0) + tail;
  T s, c;
  KernelSinCos(y0, y1, &s, &c);
  // n mod 4 picks sin(x) from s, c, -s, -c and cos(x) from c, -s, -c, s.
  const auto odd = (quadrant & 1) != 0;
  const auto sin_negative = (quadrant & 2) != 0;
  const auto cos_negative = ((quadrant + 1) & 2) != 0;
  const T sin_magnitude = odd ? c : s;
  const T cos_magnitude = odd ? s : c;
  *sin_x = sin_negative ? -sin_magnitude : sin_magnitude;
  *cos_x = cos_negative ? -cos_magnitude : cos_magnitude;
  *sin_x = x == 0.0 ? x : *sin_x;  // sin(-0) is -0 (the reduction's sums would give +0)
  // Beyond the reduction's range, and for inf and nan: libm, lane by lane.
  if constexpr (LaneCount<T>() == 1) {
    if (!(x <= kSinCosReducedRange && x >= -kSinCosReducedRange)) {
      *sin_x = std::sin(x);
      *cos_x = std::cos(x);
    }
  } else {
    const auto outside = ~((x <= kSinCosReducedRange) & (x >= -kSinCosReducedRange));
    for (int l = 0; l < LaneCount<T>(); ++l) {
      if (outside[l] == 0) continue;
      (*sin_x)[l] = std::sin(x[l]);
      (*cos_x)[l] = std::cos(x[l]);
    }
  }
}

}  // namespace simd
}  // namespace visim

#endif  // VISIM_SIMD_SIN_COS_H_
