#include "io/shortest_double.h"

#include <charconv>
#include <cstdint>
#include <cstring>

#include "base/status_macros.h"
#include "io/shortest_double_pow10.h"
#include "simd/isa.h"

// The layout's digit split runs on SSE2 lanes, which every x86-64 processor has (no run-time
// choice needed; the 64-bit lane moves it uses exist only there); elsewhere, or with
// VISIM_SHORTEST_DOUBLE_PORTABLE (a test builds that copy too), on 64-bit words. Both give the
// same bytes. On x86-64 a third copy of the search and the split, compiled for AVX-512 with IFMA,
// finds eight values' digits at a time where simd::ActiveIsa() allows (rows of six or more,
// ShortestDoubleTexts); it too gives the same bytes.
#if defined(__x86_64__) && !defined(VISIM_SHORTEST_DOUBLE_PORTABLE)
#define VISIM_SHORTEST_DOUBLE_SSE2 1
#include <immintrin.h>
#else
#define VISIM_SHORTEST_DOUBLE_SSE2 0
#endif

// The digit words below are built for a little-endian store (first digit at the lowest address).
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "shortest_double assumes little-endian");

namespace visim {
namespace {

using shortest_double_internal::kMinExponent;
using shortest_double_internal::kPow10;
using shortest_double_internal::Pow10Row;
using uint128 = unsigned __int128;

constexpr uint64_t kHiddenBit = uint64_t{1} << 52;
constexpr int kExponentBias = 1075;                    // value = c * 2^(biased exponent - 1075)
constexpr int kMinBinaryExponent = 1 - kExponentBias;  // of the subnormals and the first binade

constexpr uint64_t kPowersOfTen[18] = {1,
                                       10,
                                       100,
                                       1000,
                                       10000,
                                       100000,
                                       1000000,
                                       10000000,
                                       100000000,
                                       1000000000,
                                       10000000000,
                                       100000000000,
                                       1000000000000,
                                       10000000000000,
                                       100000000000000,
                                       1000000000000000,
                                       10000000000000000,
                                       100000000000000000};

// floor(log10(2^q)) and floor(log10(3/4 * 2^q)) as one multiply and shift;
// shortest_double_table.py proves them exact over every exponent a double has. (floor(log2(10^e))
// comes with the power of ten's row.)
constexpr int64_t kLog10Pow2Mul = 661971961083;
constexpr int kLog10Pow2Shift = 41;
int FloorLog10Pow2(int q) {
  return static_cast<int>((int64_t{q} * kLog10Pow2Mul) >> kLog10Pow2Shift);
}
int FloorLog10ThreeQuartersPow2(int q) {
  return static_cast<int>((int64_t{q} * kLog10Pow2Mul - 274743187321) >> kLog10Pow2Shift);
}

// g * cp / 2^127 rounded to odd: the integer part, with its lowest bit set when a fraction was
// dropped, so comparisons against multiples of 4 tell "exactly on a boundary" from "just past it".
// The bits of g * cp below 2^64 are left out on purpose: g over-estimates the power of ten by less
// than 1, so they hold only that error (less than cp < 2^59), and a value that is exact (a tie
// between two candidates) must come out exact.
inline __attribute__((always_inline)) uint64_t RoundToOdd(const Pow10Row& g, uint64_t cp) {
  const uint128 low = static_cast<uint128>(g.low) * cp;
  const uint128 middle = static_cast<uint128>(g.high) * cp + (low >> 64);  // floor(g cp / 2^64)
  const uint64_t integer = static_cast<uint64_t>(middle >> 63);
  const bool fraction = (static_cast<uint64_t>(middle) << 1) != 0;
  return integer | static_cast<uint64_t>(fraction);
}

// digits * 10^exponent.
struct Decimal {
  uint64_t digits;
  int exponent;
};

// Significant digits as they are laid out: the 16 digits of `block` (10^15 <= block < 10^16),
// then a 17th digit `extra` (1-9, or 0 for none); the first digit is worth 10^lead_exponent.
struct Digits {
  uint64_t block;
  uint64_t extra;
  int lead_exponent;
};

// The shortest decimal in the rounding interval of c * 2^q (c > 0), the nearest of them when
// several are, ties to an even last digit. The interval holds its ends when c is even (round half
// to even reads them back as c). Scaled by 10^-k, the interval is between 1 and 10 units wide, so
// it holds at most one multiple of 10 (the shorter candidate) and at least one of s, s + 1 around
// the value.
__attribute__((noinline)) Decimal ExactShortestDecimal(uint64_t c, int q) {
  const uint64_t open = c & 1;
  // The value and its interval's ends in quarter units of 2^q.
  const uint64_t cb = c << 2;
  const uint64_t cbr = cb + 2;
  uint64_t cbl;
  int k;
  if (c != kHiddenBit || q == kMinBinaryExponent) {
    cbl = cb - 2;
    k = FloorLog10Pow2(q);
  } else {
    // At the bottom of a binade the lower neighbour is half as far away as the upper one.
    cbl = cb - 1;
    k = FloorLog10ThreeQuartersPow2(q);
  }
  const Pow10Row& g = kPow10[-k - kMinExponent];
  const int h = q + static_cast<int>(g.floor_log2) + 2;
  const uint64_t vb = RoundToOdd(g, cb << h);
  const uint64_t vbl = RoundToOdd(g, cbl << h);
  const uint64_t vbr = RoundToOdd(g, cbr << h);
  const uint64_t s = vb >> 2;
  // Which candidate wins is as good as random, so it is chosen with bit arithmetic, not branches
  // (a compiler turns && and ?: into jumps that mispredict half the time).
  // Of s and t = s + 1 around the value: the one in the interval, or the nearer when both are
  // (s on a tie when it is even).
  const uint64_t t = s + 1;
  const uint64_t s_in = vbl + open <= s << 2;
  const uint64_t t_in = (t << 2) + open <= vbr;
  const int64_t above_middle = static_cast<int64_t>(vb - ((s + t) << 1));
  const uint64_t t_nearer = (above_middle > 0) | ((above_middle == 0) & s);
  const uint64_t nearest = s + ((s_in ^ 1) | (t_in & t_nearer));
  // But a multiple of 10 in the interval (at most one fits) has a digit fewer than anything else
  // there. (Below 10 it would have as many digits as s, and the nearest wins instead.)
  const uint64_t sp10 = s / 10 * 10;
  const uint64_t sp10_in = vbl + open <= sp10 << 2;
  const uint64_t tp10_in = ((sp10 + 10) << 2) + open <= vbr;
  const uint64_t shorter = (sp10_in ^ tp10_in) & (s >= 10);
  const uint64_t shorter_value = sp10 + 10 * tp10_in;
  return {nearest ^ ((nearest ^ shorter_value) & (0 - shorter)), k};
}

// FastShortestDigits' margin, in units of 2^-64 of the scaled value (the lanes use it too).
constexpr uint64_t kMargin = 8;

// The digits of ExactShortestDecimal's decimal, found with one product instead of three for a
// normal value that is not at the bottom of its binade (c > 2^52), after Xiang JunBo's observation
// (also used by V. Zverovich's Zmij): scaled by 10^-(k+1) instead of 10^-k (k = floor(log10(2^q))),
// the interval is less than one unit wide. So the integer below or above the scaled value is the
// shorter candidate when it lies inside, and otherwise the answer is the scaled value to one more
// digit, rounded to nearest (inside too: the half-width is at least 0.05); the half-width is the
// same power of ten, shifted. `fraction` and `half_ulp` each fall short of their true values by
// less than one unit of 2^-64 (`fraction` may also exceed its true value by up to 2^-9 units), so a
// comparison of the two is off by less than two units and the tenfold fraction's by less than ten:
// a decision within kMargin (10 kMargin) of its boundary (an exact tie, a value exactly on an
// interval end, a short exact decimal such as 1.25) is left to ExactShortestDecimal, and this
// returns false.
inline __attribute__((always_inline)) bool FastShortestDigits(uint64_t c, int q, Digits* out) {
  const int k = FloorLog10Pow2(q);
  const int scale_exponent = -(k + 1);  // the value is scaled by 10^scale_exponent
  // shift = q + floor(log2(10^scale_exponent)) lies in [-4, -1] (shortest_double_table.py checks
  // it), so the shifted significand keeps below 2^56 and w is the scaled value in units of 2^-65.
  const Pow10Row& g = kPow10[scale_exponent - kMinExponent];
  const int shift = q + static_cast<int>(g.floor_log2);
  const uint64_t cs = c << (shift + 4);
  // w = g * cs / 2^64 (below 2^119), as two 64-bit halves: written as one 128-bit sum, g++ kept
  // it on the stack, and the stores and reloads sat on the value's critical path.
  const uint128 high = static_cast<uint128>(g.high) * cs;
  const uint64_t low_high = static_cast<uint64_t>((static_cast<uint128>(g.low) * cs) >> 64);
  uint64_t w_low;
  const uint64_t carry = __builtin_add_overflow(static_cast<uint64_t>(high), low_high, &w_low);
  const uint64_t w_high = static_cast<uint64_t>(high >> 64) + carry;
  const uint64_t integral = w_high >> 1;
  const uint64_t fraction = (w_low >> 1) | (w_high << 63);
  const uint64_t to_next = 0 - fraction;  // 2^64 - fraction: up to the next integer
  // Half the spacing, 2^(q-1) * 10^scale_exponent, in units of 2^-64 like `fraction`:
  // g / 2^(62 - shift), g < 2^126.
  const uint64_t half_ulp = g.from_bit_62 >> -shift;
  // The digit after the integer part, to nearest (10 * fraction in 64.64 fixed point).
  const uint128 tenfold = static_cast<uint128>(fraction) * 10;
  const uint64_t digit_floor = static_cast<uint64_t>(tenfold >> 64);
  const uint64_t digit_rest = static_cast<uint64_t>(tenfold);
  // |a - b| <= m as one unsigned comparison.
  const auto near = [](uint64_t a, uint64_t b, uint64_t m) { return a - b + m <= 2 * m; };
  // Near 0 or the half-width from either integer: the fraction or 2^64 minus it, whichever is
  // smaller, near 0 or near half_ulp (< 2^63, so the larger one is never the nearer to it).
  const uint64_t to_integer = fraction < to_next ? fraction : to_next;
  if ((to_integer <= kMargin) | near(to_integer, half_ulp, kMargin) |
      near(digit_rest, uint64_t{1} << 63, 10 * kMargin)) {
    return false;
  }
  const uint64_t down = fraction < half_ulp;
  const uint64_t up = to_next < half_ulp;
  // The shorter candidate, or the integer part with the digit after it. That digit is never 0 or
  // 10: a fraction within 0.05 of an integer is within the half-width of it, so `down` or `up`
  // holds (and a 10 would be written as ':'). Either has 15 or 16 digits before that digit, as
  // the scaled value is in [2^52 / 10, 2^53).
  const uint64_t longer = (down | up) ^ 1;
  const uint64_t head = integral + up;
  const uint64_t digit = (digit_floor + (digit_rest >> 63)) & (0 - longer);
  const uint64_t below15 = head < kPowersOfTen[15];
  // Selected with masks: whether the head has 15 digits is as good as random (a branch on it
  // mispredicts).
  const uint64_t mask15 = 0 - below15;
  out->block = head + ((head * 9 + digit) & mask15);
  out->extra = digit & ~mask15;
  out->lead_exponent = k + 16 - static_cast<int>(below15);
  return true;
}

int DecimalLength(uint64_t x) {                                // x >= 1
  const int guess = ((64 - __builtin_clzll(x)) * 1233) >> 12;  // 1233 / 4096 ~ log10(2)
  return guess + (x >= kPowersOfTen[guess] ? 1 : 0);
}

// The digits of digits * 10^exponent (0 < digits < 10^17), padded to 17: for the exact search's
// results and for small integers, out of line because neither is common in the outputs.
__attribute__((noinline)) Digits ToDigits(Decimal decimal) {
  const int length = DecimalLength(decimal.digits);
  const uint64_t padded = decimal.digits * kPowersOfTen[17 - length];
  return {padded / 10, padded % 10, decimal.exponent + length - 1};
}

// What the one-product search leaves: an integer below 2^52 (q < 0) is its own shortest form (the
// spacing there is at most 1/2, so any decimal with fewer digits is at least 1 away, past the
// half-spacing), and anything else takes the exact search (the bottoms of binades, subnormals and
// values too near a decision's boundary).
__attribute__((noinline)) Digits LeftoverShortestDigits(uint64_t c, int q) {
  if (q < 0 && q > -53 && (c << (64 + q)) == 0) return ToDigits(Decimal{c >> -q, 0});
  return ToDigits(ExactShortestDecimal(c, q));
}

// The shortest digits of c * 2^q (c > 0). The one-product search never accepts an integer with
// q < 0 (below 2^52): its scaled value is an integer too, and a fraction that near 0 is inside the
// search's margin; so those are told apart only off the common path. (Integers in [2^52, 2^53),
// q = 0, take the search like any value and come out as their own digits.)
inline __attribute__((always_inline)) Digits ShortestDigits(uint64_t c, int q) {
  Digits digits;
  if (c > kHiddenBit && FastShortestDigits(c, q, &digits)) return digits;
  return LeftoverShortestDigits(c, q);
}

// The 8 decimal digits of x < 10^8 as byte values 0-9, the first digit in the lowest byte: split
// into 4-digit halves in 32-bit lanes, then 2-digit quarters in 16-bit lanes, then digits in bytes,
// each step one multiply by a reciprocal that is exact over the lane's range.
inline __attribute__((always_inline)) uint64_t EightDigits(uint32_t x) {
  const uint64_t halves = (x / 10000) | (static_cast<uint64_t>(x % 10000) << 32);
  const uint64_t hundreds = ((halves * 10486) >> 20) & 0x0000007F0000007F;  // lane / 100
  const uint64_t quarters = hundreds | ((halves - hundreds * 100) << 16);
  const uint64_t tens = ((quarters * 103) >> 10) & 0x000F000F000F000F;  // lane / 10
  return tens | ((quarters - tens * 10) << 8);
}

constexpr uint64_t kAsciiZeros = 0x3030303030303030;

inline __attribute__((always_inline)) void StoreDigits(uint64_t digits, char* out) {
  const uint64_t text = digits + kAsciiZeros;
  std::memcpy(out, &text, 8);
}

char* WriteExponent(int e, char* out) {
  *out++ = 'e';
  *out++ = e < 0 ? '-' : '+';
  if (e < 0) e = -e;
  if (e >= 100) {
    *out++ = static_cast<char>('0' + e / 100);
    e %= 100;
  }
  out[0] = static_cast<char>('0' + e / 10);
  out[1] = static_cast<char>('0' + e % 10);
  return out + 2;
}

// An integer value in [2^53, 10^22), exactly: past 2^53 the shortest digits padded with zeros
// are not the value, and libstdc++ prints the value (2^70 as 1180591620717411303424).
char* WriteExactInteger(uint128 value, char* out) {
  if ((value >> 64) == 0) return std::to_chars(out, out + 20, static_cast<uint64_t>(value)).ptr;
  const uint64_t low = static_cast<uint64_t>(value % kPowersOfTen[16]);
  out = std::to_chars(out, out + 20, static_cast<uint64_t>(value / kPowersOfTen[16])).ptr;
  StoreDigits(EightDigits(static_cast<uint32_t>(low / kPowersOfTen[8])), out);
  StoreDigits(EightDigits(static_cast<uint32_t>(low % kPowersOfTen[8])), out + 8);
  return out + 16;
}

// The digits of Digits as text: the leading one, and the next 16 (the 17th digit last, '0' bytes
// past the last significant digit) for one unaligned 16-byte store.
struct DigitText {
  char lead;
  int significant;  // digits up to the last non-zero one, the leading digit included: 1-17
#if VISIM_SHORTEST_DOUBLE_SSE2
  __m128i rest;
  void StoreRest(char* out) const { _mm_storeu_si128(reinterpret_cast<__m128i*>(out), rest); }
  // Writes the 16 digits with a point after the first e of them (0 <= e < 16) to out[0..16]: the
  // digits one byte further on first (out[1..16], for the last one), then in one store the first
  // e, the point and the others one byte on, merged with masks read from kPointMasks at an offset
  // (no variable shift of a 128-bit value, no reload of stored bytes).
  void StoreRestWithPointAfter(int e, char* out) const {
    const __m128i shifted = _mm_slli_si128(rest, 1);
    const __m128i before = _mm_loadu_si128(reinterpret_cast<const __m128i*>(kPointMasks + 16 - e));
    const __m128i through = _mm_loadu_si128(reinterpret_cast<const __m128i*>(kPointMasks + 15 - e));
    const __m128i point = _mm_and_si128(_mm_andnot_si128(before, through), _mm_set1_epi8('.'));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 1), rest);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out),
                     _mm_or_si128(_mm_or_si128(_mm_and_si128(rest, before), point),
                                  _mm_andnot_si128(through, shifted)));
  }
  // 16 bytes 0xFF, then 16 bytes 0: at 16 - e, a mask of the first e bytes.
  static constexpr unsigned char kPointMasks[32] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
                                                    0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
#else
  uint64_t rest_low, rest_high;  // the first 8 of the 16, the last 8
  void StoreRest(char* out) const {
    std::memcpy(out, &rest_low, 8);
    std::memcpy(out + 8, &rest_high, 8);
  }
  // The same text, written differently: the 16 digits at out[0..15], then those after the first e
  // again one byte further on (out[e + 1..e + 16], within the scratch bytes), shifted out of the
  // same registers (a reload of the stored bytes would stall on store forwarding), then the point.
  void StoreRestWithPointAfter(int e, char* out) const {
    const uint128 fraction = ((static_cast<uint128>(rest_high) << 64) | rest_low) >> (8 * e);
    StoreRest(out);
    std::memcpy(out + e + 1, &fraction, 16);
    out[e] = '.';
  }
#endif
};

#if VISIM_SHORTEST_DOUBLE_SSE2
// EightDigits on both 8-digit halves of block (< 10^16) at once: the halves in 64-bit lanes, then
// 4-digit halves in 32-bit lanes, 2-digit quarters in 16-bit lanes and digits in bytes, each step
// one multiply by a reciprocal that shortest_double_table.py proves exact over the lane's range.
// Returns the 16 digits as byte values 0-9, the first digit in the lowest byte. It takes about
// half the instructions of two scalar EightDigits, and the count matters: the formatter retires
// over 4 instructions a cycle, so it is bound by their number as much as by their latency.
inline __attribute__((always_inline)) __m128i SixteenDigitBytes(uint64_t block) {
  using shortest_double_internal::kDiv10000Mul;
  using shortest_double_internal::kDiv10000Shift;
  using shortest_double_internal::kDiv100Mul;
  using shortest_double_internal::kDiv100Shift;
  using shortest_double_internal::kDiv10Mul;
  using shortest_double_internal::kDiv10Shift;
  // The 16-bit steps take the high half of each product, a shift of 16.
  static_assert(kDiv100Shift >= 16 && kDiv10Shift == 16, "16-bit lane reciprocals");
  const uint64_t high8 = block / kPowersOfTen[8];
  const __m128i eights = _mm_set_epi64x(static_cast<int64_t>(block - high8 * kPowersOfTen[8]),
                                        static_cast<int64_t>(high8));
  const __m128i fours_high = _mm_srli_epi64(
      _mm_mul_epu32(eights, _mm_set1_epi32(static_cast<int>(kDiv10000Mul))), kDiv10000Shift);
  const __m128i fours_low = _mm_sub_epi32(eights, _mm_mul_epu32(fours_high, _mm_set1_epi32(10000)));
  const __m128i fours = _mm_or_si128(fours_high, _mm_slli_epi64(fours_low, 32));
  const __m128i twos_high = _mm_srli_epi16(
      _mm_mulhi_epu16(fours, _mm_set1_epi32(static_cast<int>(kDiv100Mul))), kDiv100Shift - 16);
  const __m128i twos_low = _mm_sub_epi16(fours, _mm_mullo_epi16(twos_high, _mm_set1_epi32(100)));
  const __m128i twos = _mm_or_si128(twos_high, _mm_slli_epi32(twos_low, 16));
  const __m128i ones_high = _mm_mulhi_epu16(twos, _mm_set1_epi16(static_cast<int16_t>(kDiv10Mul)));
  const __m128i ones_low = _mm_sub_epi16(twos, _mm_mullo_epi16(ones_high, _mm_set1_epi16(10)));
  return _mm_or_si128(ones_high, _mm_slli_epi16(ones_low, 8));
}

inline __attribute__((always_inline)) DigitText ToText(const Digits& digits) {
  const __m128i block = SixteenDigitBytes(digits.block);
  // Drop the leading digit, and put the 17th in the last byte.
  const __m128i rest =
      _mm_or_si128(_mm_srli_si128(block, 1),
                   _mm_slli_si128(_mm_cvtsi32_si128(static_cast<int>(digits.extra)), 15));
  const unsigned zero_bytes =
      static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(rest, _mm_setzero_si128())));
  const unsigned nonzero = ~zero_bytes & 0xFFFF;  // bit i: the (i + 2)-th digit is not 0
  DigitText text;
  text.lead = static_cast<char>('0' + (_mm_cvtsi128_si32(block) & 0xFF));
  text.significant = nonzero != 0 ? 33 - __builtin_clz(nonzero) : 1;
  text.rest = _mm_add_epi8(rest, _mm_set1_epi8('0'));
  return text;
}
#else
inline __attribute__((always_inline)) DigitText ToText(const Digits& digits) {
  // The leading digit, then two words of 8 (the 17th digit last) whose trailing zero bytes count
  // the trailing zero digits.
  const uint64_t high8 = digits.block / kPowersOfTen[8];
  const uint64_t first = EightDigits(static_cast<uint32_t>(high8));
  const uint64_t second =
      EightDigits(static_cast<uint32_t>(digits.block - high8 * kPowersOfTen[8]));
  const uint64_t upper = (first >> 8) | (second << 56);
  const uint64_t lower = (second >> 8) | (digits.extra << 56);
  const int trailing_zeros = lower != 0 ? __builtin_clzll(lower) / 8
                             : upper != 0 ? 8 + __builtin_clzll(upper) / 8
                                          : 16;
  DigitText text;
  text.lead = static_cast<char>('0' + (first & 0xFF));
  text.significant = 17 - trailing_zeros;
  text.rest_low = upper + kAsciiZeros;
  text.rest_high = lower + kAsciiZeros;
  return text;
}
#endif

// Lays out the digits as std::to_chars does; the first is worth 10^e, and c * 2^q is the value.
inline __attribute__((always_inline)) char* WriteText(const DigitText& text, int e, uint64_t c,
                                                      int q, char* out) {
  const int n = text.significant;
  if (static_cast<unsigned>(e) < static_cast<unsigned>(n - 1)) {
    // The point after e + 1 digits (fixed is always the shorter form here, and this is the
    // common case, so it is tested first).
    out[0] = text.lead;
    text.StoreRestWithPointAfter(e, out + 1);
    return out + n + 1;
  }
  // Fixed unless scientific is strictly shorter (the standard's tie rule): scientific takes n
  // digits, a point when n > 1 and an exponent of 4 characters (5 from |e| = 100 on, where fixed
  // is far longer anyway).
  const int point = n > 1 ? 1 : 0;
  if (e < 0) {
    if (-e <= 3 + point) {  // fixed is n + 1 - e long: "0.", -e - 1 zeros (at most 3), the digits
      std::memcpy(out, "0.000000", 8);
      char* first_digit = out + 1 - e;
      first_digit[0] = text.lead;
      text.StoreRest(first_digit + 1);
      return first_digit + n;
    }
  } else if (e <= n + point + 3) {  // fixed is e + 1 long: an integer (e >= n - 1)
    // Below 2^53 the zero-padded digits are exact.
    if (q > 0) return WriteExactInteger(static_cast<uint128>(c) << q, out);
    out[0] = text.lead;
    text.StoreRest(out + 1);
    return out + e + 1;
  }
  out[0] = text.lead;
  if (n == 1) return WriteExponent(e, out + 1);
  out[1] = '.';
  text.StoreRest(out + 2);
  return WriteExponent(e, out + n + 1);
}

inline __attribute__((always_inline)) char* WriteDigits(Digits digits, uint64_t c, int q,
                                                        char* out) {
  return WriteText(ToText(digits), digits.lead_exponent, c, q, out);
}

// A finite non-zero value's c and q (value = +-c * 2^q; subnormals share the first binade's
// exponent).
struct Split {
  uint64_t c;
  int q;
};
inline __attribute__((always_inline)) Split SplitFinite(int biased_exponent, uint64_t fraction) {
  Split s;
  s.c = biased_exponent == 0 ? fraction : kHiddenBit | fraction;
  s.q = biased_exponent == 0 ? kMinBinaryExponent : biased_exponent - kExponentBias;
  return s;
}

// The sign (without a branch, as below) and the digits of a finite non-zero value.
inline __attribute__((always_inline)) char* WriteSignedDigits(uint64_t bits, Digits digits,
                                                              Split split, char* out) {
  *out = '-';
  out += bits >> 63;
  return WriteDigits(digits, split.c, split.q, out);
}

}  // namespace

char* WriteShortestDouble(double value, char* out) {
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  *out = '-';  // kept only for a negative value; a branch here would mispredict on mixed signs
  out += bits >> 63;
  const int biased_exponent = static_cast<int>((bits >> 52) & 0x7FF);
  const uint64_t fraction = bits & (kHiddenBit - 1);
  if (biased_exponent == 0x7FF) {
    std::memcpy(out, fraction == 0 ? "inf" : "nan", 3);
    return out + 3;
  }
  if (biased_exponent == 0 && fraction == 0) {
    *out = '0';
    return out + 1;
  }
  const Split s = SplitFinite(biased_exponent, fraction);
  const Digits digits = ShortestDigits(s.c, s.q);
  return WriteDigits(digits, s.c, s.q, out);
}

namespace {

// "a,b" (`separator` between them), as WriteShortestDouble(a), the separator and
// WriteShortestDouble(b) write it.
inline __attribute__((always_inline)) char* WriteShortestDoublePair(double a, double b,
                                                                    char separator, char* out) {
  uint64_t bits_a, bits_b;
  std::memcpy(&bits_a, &a, sizeof(bits_a));
  std::memcpy(&bits_b, &b, sizeof(bits_b));
  const int exponent_a = static_cast<int>((bits_a >> 52) & 0x7FF);
  const int exponent_b = static_cast<int>((bits_b >> 52) & 0x7FF);
  const uint64_t fraction_a = bits_a & (kHiddenBit - 1), fraction_b = bits_b & (kHiddenBit - 1);
  const Split sa = SplitFinite(exponent_a, fraction_a), sb = SplitFinite(exponent_b, fraction_b);
  // Both finite and non-zero: both digit searches first, as two independent chains of multiplies
  // the processor overlaps; one value after another, each chain waits on its own results.
  // Anything else goes one by one.
  if (exponent_a == 0x7FF || exponent_b == 0x7FF || (exponent_a | fraction_a) == 0 ||
      (exponent_b | fraction_b) == 0) {
    out = WriteShortestDouble(a, out);
    *out++ = separator;
    return WriteShortestDouble(b, out);
  }
  const Digits da = ShortestDigits(sa.c, sa.q);
  const Digits db = ShortestDigits(sb.c, sb.q);
  out = WriteSignedDigits(bits_a, da, sa, out);
  *out++ = separator;
  return WriteSignedDigits(bits_b, db, sb, out);
}

#if VISIM_SHORTEST_DOUBLE_SSE2
// GCC 12's AVX-512 headers give some intrinsics a self-initialised placeholder operand
// (`__m512i __Y = __Y;`), which -Wmaybe-uninitialized reports in every caller.
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#define VISIM_SHORTEST_DOUBLE_AVX512 \
  __attribute__((target("avx2,avx512f,avx512vl,avx512dq,avx512bw,avx512ifma")))

using shortest_double_internal::LaneText;

// Where the lanes' search leaves each value's text, for WriteLaneTexts: arrays of the values'
// count rounded up to a multiple of 8 (a step writes all eight lanes), texts 16-byte aligned.
struct LaneTexts {
  LaneText* texts;
  int64_t* lead_exponents;  // the first digit's power of ten
  uint16_t* zero_rest;      // bit i: the rest's byte i is '0'
  uint64_t* found;          // bit j of word j / 64: values[j] was found (else WriteShortestDouble)
};

// Rows `low` and `high` of kPow10 (32 bytes each) in the two halves of a register.
VISIM_SHORTEST_DOUBLE_AVX512 inline __attribute__((always_inline)) __m512i LoadPow10Rows(
    int64_t low, int64_t high) {
  const auto row = [](int64_t index) {  // only the address: no intrinsic, so no target needed
    return reinterpret_cast<const __m256i*>(kPow10 + index);
  };
  return _mm512_inserti64x4(_mm512_castsi256_si512(_mm256_load_si256(row(low))),
                            _mm256_load_si256(row(high)), 1);
}

// FastShortestDigits' |a - b| <= m as one unsigned comparison, lane by lane (a lambda calling
// intrinsics would not inherit the target).
VISIM_SHORTEST_DOUBLE_AVX512 inline __attribute__((always_inline)) __mmask8 NearLanes(__m512i a,
                                                                                      __m512i b,
                                                                                      int64_t m) {
  return _mm512_cmple_epu64_mask(_mm512_add_epi64(_mm512_sub_epi64(a, b), _mm512_set1_epi64(m)),
                                 _mm512_set1_epi64(2 * m));
}

// Stores the value texts of 128-bit lane kLane.
template <int kLane>
VISIM_SHORTEST_DOUBLE_AVX512 inline __attribute__((always_inline)) void StoreLaneText(
    __m512i digit_text, __m512i rest_text, LaneText* text) {
  _mm_store_si128(reinterpret_cast<__m128i*>(text->digits),
                  _mm512_extracti32x4_epi32(digit_text, kLane));
  _mm_store_si128(reinterpret_cast<__m128i*>(text->rest),
                  _mm512_extracti32x4_epi32(rest_text, kLane));
}

// Stores a register pair's texts: each 128-bit lane holds a value's, every other value's in one
// register, so these are texts[0], [2], [4] and [6].
VISIM_SHORTEST_DOUBLE_AVX512 inline __attribute__((always_inline)) void StoreLaneTexts(
    __m512i digit_text, __m512i rest_text, uint64_t zero_rest, LaneText* texts,
    uint16_t* zero_rests) {
  StoreLaneText<0>(digit_text, rest_text, &texts[0]);
  StoreLaneText<1>(digit_text, rest_text, &texts[2]);
  StoreLaneText<2>(digit_text, rest_text, &texts[4]);
  StoreLaneText<3>(digit_text, rest_text, &texts[6]);
  for (int lane = 0; lane < 4; ++lane) {
    zero_rests[2 * lane] = static_cast<uint16_t>(zero_rest >> (16 * lane));
  }
}

// FastShortestDigits and SixteenDigitBytes for values[0..count) (count <= 8) on the 64-bit lanes
// of 512-bit registers, the same integer operations lane by lane, into `out` from `first` (a
// multiple of 8). The 64 x 128-bit product is formed exactly from 52-bit limbs with IFMA
// (52 x 52 -> 104-bit products), so the digits are the scalar path's bit for bit. The values the
// one-product search declines (a zero, a special, a subnormal, the bottom of a binade, a value
// near a decision's boundary) are left out of `out.found`, for WriteShortestDouble.
VISIM_SHORTEST_DOUBLE_AVX512 inline __attribute__((always_inline)) void EightShortestDigits(
    const double* values, int count, size_t first, const LaneTexts& out) {
  using shortest_double_internal::kDiv10000Mul;
  using shortest_double_internal::kDiv10000Shift;
  using shortest_double_internal::kDiv100Mul;
  using shortest_double_internal::kDiv100Shift;
  using shortest_double_internal::kDiv10Mul;
  using shortest_double_internal::kDiv390625Mul;
  using shortest_double_internal::kDiv390625Shift;
  static_assert(sizeof(Pow10Row) == 32 && alignof(Pow10Row) <= 32,
                "a row of kPow10 is one 256-bit load: high, low, from_bit_62, floor_log2");
  const __m512i zero = _mm512_setzero_si512();
  const __m512i low52 = _mm512_set1_epi64((int64_t{1} << 52) - 1);
  const __mmask8 lanes = static_cast<__mmask8>((1u << count) - 1);
  const __m512i bits = _mm512_maskz_loadu_epi64(lanes, values);
  const __m512i biased = _mm512_and_si512(_mm512_srli_epi64(bits, 52), _mm512_set1_epi64(0x7FF));
  const __m512i fraction_bits = _mm512_and_si512(bits, _mm512_set1_epi64(kHiddenBit - 1));
  // Normal (biased exponent 1..2046) and above the bottom of its binade (c > 2^52).
  __mmask8 fast = _mm512_mask_cmpneq_epu64_mask(lanes, fraction_bits, zero) &
                  _mm512_cmpneq_epu64_mask(biased, zero) &
                  _mm512_cmpneq_epu64_mask(biased, _mm512_set1_epi64(0x7FF));
  const __m512i c = _mm512_or_si512(fraction_bits, _mm512_set1_epi64(kHiddenBit));
  const __m512i q = _mm512_sub_epi64(biased, _mm512_set1_epi64(kExponentBias));
  const __m512i k = _mm512_srai_epi64(_mm512_mullo_epi64(q, _mm512_set1_epi64(kLog10Pow2Mul)),
                                      kLog10Pow2Shift);  // FloorLog10Pow2
  // The row of 10^-(k+1); other lanes read row 0 (their results are not used).
  const __m512i row = _mm512_maskz_sub_epi64(fast, _mm512_set1_epi64(-1 - kMinExponent), k);
  // The eight lanes' rows (32 bytes each) as eight loads, two to a 512-bit register, and
  // transposed to a register per word (gathers would cost several times the latency).
  const __m128i rows01 = _mm512_castsi512_si128(row);
  const __m128i rows23 = _mm512_extracti64x2_epi64(row, 1);
  const __m128i rows45 = _mm512_extracti64x2_epi64(row, 2);
  const __m128i rows67 = _mm512_extracti64x2_epi64(row, 3);
  const __m512i z0 = LoadPow10Rows(_mm_cvtsi128_si64(rows01), _mm_cvtsi128_si64(rows45));
  const __m512i z1 = LoadPow10Rows(_mm_extract_epi64(rows01, 1), _mm_extract_epi64(rows45, 1));
  const __m512i z2 = LoadPow10Rows(_mm_cvtsi128_si64(rows23), _mm_cvtsi128_si64(rows67));
  const __m512i z3 = LoadPow10Rows(_mm_extract_epi64(rows23, 1), _mm_extract_epi64(rows67, 1));
  // unpacklo: [h0 h1 | f0 f1 | h4 h5 | f4 f5] and [h2 h3 | f2 f3 | h6 h7 | f6 f7] (h: high,
  // f: from_bit_62); unpackhi the same of low and floor_log2.
  const __m512i a_low = _mm512_unpacklo_epi64(z0, z1), b_low = _mm512_unpacklo_epi64(z2, z3);
  const __m512i a_high = _mm512_unpackhi_epi64(z0, z1), b_high = _mm512_unpackhi_epi64(z2, z3);
  const __m512i first_words = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i second_words = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  const __m512i g_high = _mm512_permutex2var_epi64(a_low, first_words, b_low);
  const __m512i from_bit_62 = _mm512_permutex2var_epi64(a_low, second_words, b_low);
  const __m512i g_low = _mm512_permutex2var_epi64(a_high, first_words, b_high);
  const __m512i floor_log2 = _mm512_permutex2var_epi64(a_high, second_words, b_high);
  const __m512i shift = _mm512_add_epi64(q, floor_log2);  // in [-4, -1] on fast lanes
  const __m512i cs = _mm512_sllv_epi64(c, _mm512_add_epi64(shift, _mm512_set1_epi64(4)));
  // g * cs in 52-bit limbs: cs = a0 + a1 2^52 (a1 < 2^4), g = b0 + b1 2^52 + b2 2^104
  // (b2 < 2^22). Every product on its own (a chain through IFMA's accumulator would add its
  // latency per product), then each column the low halves of its products and the high halves of
  // the column before's, and the carries. The lowest column (bits 0..51) is below the 2^64 that w
  // drops, and carries nothing: its one product's low half is below 2^52.
  const __m512i a0 = _mm512_and_si512(cs, low52);
  const __m512i a1 = _mm512_srli_epi64(cs, 52);
  const __m512i b0 = _mm512_and_si512(g_low, low52);
  const __m512i b1 = _mm512_and_si512(
      _mm512_or_si512(_mm512_srli_epi64(g_low, 52), _mm512_slli_epi64(g_high, 12)), low52);
  const __m512i b2 = _mm512_srli_epi64(g_high, 40);
  const __m512i col1 = _mm512_add_epi64(
      _mm512_madd52hi_epu64(zero, a0, b0),
      _mm512_add_epi64(_mm512_madd52lo_epu64(zero, a0, b1), _mm512_madd52lo_epu64(zero, a1, b0)));
  const __m512i col2_sum = _mm512_add_epi64(
      _mm512_add_epi64(_mm512_madd52hi_epu64(zero, a0, b1), _mm512_madd52hi_epu64(zero, a1, b0)),
      _mm512_add_epi64(_mm512_madd52lo_epu64(zero, a0, b2), _mm512_madd52lo_epu64(zero, a1, b1)));
  const __m512i col3_sum = _mm512_add_epi64(
      _mm512_add_epi64(_mm512_madd52hi_epu64(zero, a0, b2), _mm512_madd52hi_epu64(zero, a1, b1)),
      _mm512_madd52lo_epu64(zero, a1, b2));  // a1 b2 < 2^26: no high half
  const __m512i col2 = _mm512_add_epi64(col2_sum, _mm512_srli_epi64(col1, 52));
  const __m512i col3 = _mm512_add_epi64(col3_sum, _mm512_srli_epi64(col2, 52));
  const __m512i p1 = _mm512_and_si512(col1, low52);
  const __m512i p2 = _mm512_and_si512(col2, low52);
  // w = floor(g cs / 2^64): bits 64..127 and 128..181 of the product (below 2^182).
  const __m512i w_low = _mm512_or_si512(_mm512_srli_epi64(p1, 12), _mm512_slli_epi64(p2, 40));
  const __m512i w_high = _mm512_or_si512(_mm512_srli_epi64(p2, 24), _mm512_slli_epi64(col3, 28));
  // From here on FastShortestDigits, lane by lane.
  const __m512i integral = _mm512_srli_epi64(w_high, 1);
  const __m512i fraction =
      _mm512_or_si512(_mm512_srli_epi64(w_low, 1), _mm512_slli_epi64(w_high, 63));
  const __m512i to_next = _mm512_sub_epi64(zero, fraction);
  const __m512i half_ulp = _mm512_srlv_epi64(from_bit_62, _mm512_sub_epi64(zero, shift));
  // 10 * fraction in 64.64 fixed point, from 32-bit halves.
  const __m512i ten = _mm512_set1_epi64(10);
  const __m512i low_tenfold = _mm512_mul_epu32(fraction, ten);
  const __m512i middle = _mm512_add_epi64(_mm512_mul_epu32(_mm512_srli_epi64(fraction, 32), ten),
                                          _mm512_srli_epi64(low_tenfold, 32));
  const __m512i digit_floor = _mm512_srli_epi64(middle, 32);
  const __m512i digit_rest = _mm512_or_si512(
      _mm512_slli_epi64(middle, 32), _mm512_and_si512(low_tenfold, _mm512_set1_epi64(0xFFFFFFFF)));
  const __m512i to_integer = _mm512_min_epu64(fraction, to_next);
  fast &= ~(_mm512_cmple_epu64_mask(to_integer, _mm512_set1_epi64(kMargin)) |
            NearLanes(to_integer, half_ulp, kMargin) |
            NearLanes(digit_rest, _mm512_set1_epi64(INT64_MIN), 10 * kMargin));
  const __mmask8 down = _mm512_cmplt_epu64_mask(fraction, half_ulp);
  const __mmask8 up = _mm512_cmplt_epu64_mask(to_next, half_ulp);
  const __m512i head = _mm512_mask_add_epi64(integral, up, integral, _mm512_set1_epi64(1));
  const __m512i digit = _mm512_maskz_add_epi64(static_cast<__mmask8>(~(down | up)), digit_floor,
                                               _mm512_srli_epi64(digit_rest, 63));
  const __mmask8 below15 =
      _mm512_cmplt_epu64_mask(head, _mm512_set1_epi64(static_cast<int64_t>(kPowersOfTen[15])));
  // A 15-digit head takes the digit as its 16th (head * 10 + digit), a 16-digit one keeps it as
  // the 17th.
  const __m512i block = _mm512_mask_add_epi64(head, below15, _mm512_mullo_epi64(head, ten), digit);
  const __m512i extra = _mm512_maskz_mov_epi64(static_cast<__mmask8>(~below15), digit);
  const __m512i exponent = _mm512_add_epi64(k, _mm512_set1_epi64(16));
  _mm512_storeu_si512(reinterpret_cast<__m512i*>(out.lead_exponents + first),
                      _mm512_mask_sub_epi64(exponent, below15, exponent, _mm512_set1_epi64(1)));
  out.found[first / 64] |= static_cast<uint64_t>(fast) << (first % 64);
  // SixteenDigitBytes for the eight blocks: their 8-digit halves, values 0, 2, 4 and 6 in one
  // register and the odd ones in the other, one value to each 128-bit lane as the SSE2 split has
  // it. (The steps are SixteenDigitBytes' on wider registers: a template over both widths would
  // be compiled without this function's target.)
  const __m512i high8 = _mm512_srli_epi64(
      _mm512_madd52hi_epu64(zero, _mm512_srli_epi64(block, 8),
                            _mm512_set1_epi64(static_cast<int64_t>(kDiv390625Mul))),
      kDiv390625Shift - 52);
  const __m512i low8 =
      _mm512_sub_epi64(block, _mm512_mullo_epi64(high8, _mm512_set1_epi64(100000000)));
  const __m512i extra_byte = _mm512_slli_epi64(extra, 56);  // the last byte of its lane
  const __m512i ascii = _mm512_set1_epi8('0');
  for (int half = 0; half < 2; ++half) {
    // Values half, half + 2, half + 4, half + 6, one to each 128-bit lane.
    const __m512i eights =
        half == 0 ? _mm512_unpacklo_epi64(high8, low8) : _mm512_unpackhi_epi64(high8, low8);
    const __m512i fours_high = _mm512_srli_epi64(
        _mm512_mul_epu32(eights, _mm512_set1_epi32(static_cast<int>(kDiv10000Mul))),
        kDiv10000Shift);
    const __m512i fours_low =
        _mm512_sub_epi32(eights, _mm512_mul_epu32(fours_high, _mm512_set1_epi32(10000)));
    const __m512i fours = _mm512_or_si512(fours_high, _mm512_slli_epi64(fours_low, 32));
    const __m512i twos_high = _mm512_srli_epi16(
        _mm512_mulhi_epu16(fours, _mm512_set1_epi32(static_cast<int>(kDiv100Mul))),
        kDiv100Shift - 16);
    const __m512i twos_low =
        _mm512_sub_epi16(fours, _mm512_mullo_epi16(twos_high, _mm512_set1_epi32(100)));
    const __m512i twos = _mm512_or_si512(twos_high, _mm512_slli_epi32(twos_low, 16));
    const __m512i ones_high =
        _mm512_mulhi_epu16(twos, _mm512_set1_epi16(static_cast<int16_t>(kDiv10Mul)));
    const __m512i ones_low =
        _mm512_sub_epi16(twos, _mm512_mullo_epi16(ones_high, _mm512_set1_epi16(10)));
    const __m512i digits = _mm512_or_si512(ones_high, _mm512_slli_epi16(ones_low, 8));
    const __m512i extras = half == 0 ? _mm512_unpacklo_epi64(zero, extra_byte)
                                     : _mm512_unpackhi_epi64(zero, extra_byte);
    const __m512i rest = _mm512_or_si512(_mm512_bsrli_epi128(digits, 1), extras);
    const uint64_t zero_rest = _mm512_cmpeq_epi8_mask(rest, zero);
    const __m512i digit_text = _mm512_add_epi8(digits, ascii);
    const __m512i rest_text = _mm512_add_epi8(rest, ascii);
    StoreLaneTexts(digit_text, rest_text, zero_rest, &out.texts[first + half],
                   &out.zero_rest[first + half]);
  }
}

// The digits of values[0..n) into `lanes` (room for n rounded up to a multiple of 8), eight values
// a step: the steps are
// independent, so the processor overlaps them (one step alone is a chain of about 150 cycles).
VISIM_SHORTEST_DOUBLE_AVX512 void FindLaneTexts(const double* values, size_t n,
                                                const LaneTexts& lanes) {
  for (size_t i = 0; i < n; i += 64) lanes.found[i / 64] = 0;
  for (size_t i = 0; i < n; i += 8) {
    EightShortestDigits(values + i, n - i < 8 ? static_cast<int>(n - i) : 8, i, lanes);
  }
}

// values[first..first + count) as WriteShortestDoubles writes them, from what FindLaneTexts
// found: each value laid out by WriteText as the scalar path does, or written by
// WriteShortestDouble where the search declined it.
char* WriteLaneTexts(const double* values, size_t first, size_t count, char separator,
                     const LaneText* texts, const int64_t* lead_exponents,
                     const uint16_t* zero_rest, const uint64_t* found, char* out) {
  for (size_t j = first; j < first + count; ++j) {
    if (j > first) *out++ = separator;
    if (((found[j / 64] >> (j % 64)) & 1) == 0) {
      out = WriteShortestDouble(values[j], out);
      continue;
    }
    uint64_t bits;
    std::memcpy(&bits, values + j, sizeof(bits));
    *out = '-';
    out += bits >> 63;
    const LaneText& lane = texts[j];
    DigitText text;
    text.lead = lane.digits[0];
    const unsigned nonzero = ~static_cast<unsigned>(zero_rest[j]) & 0xFFFF;
    text.significant = nonzero != 0 ? 33 - __builtin_clz(nonzero) : 1;
    text.rest = _mm_load_si128(reinterpret_cast<const __m128i*>(lane.rest));
    const Split split =
        SplitFinite(static_cast<int>((bits >> 52) & 0x7FF), bits & (kHiddenBit - 1));
    out = WriteText(text, static_cast<int>(lead_exponents[j]), split.c, split.q, out);
  }
  return out;
}

// WriteShortestDoubles on AVX-512 lanes: the digits of up to 64 values before any is laid out.
char* WriteShortestDoublesWithLanes(const double* values, size_t n, char separator, char* out) {
  constexpr size_t kChunk = 64;
  static_assert(kChunk % 8 == 0, "a step writes eight lanes");
  alignas(64) LaneText texts[kChunk];
  alignas(64) int64_t lead_exponents[kChunk];
  uint16_t zero_rest[kChunk];
  uint64_t found[kChunk / 64];
  const LaneTexts lanes{texts, lead_exponents, zero_rest, found};
  for (size_t begin = 0; begin < n; begin += kChunk) {
    const size_t count = n - begin < kChunk ? n - begin : kChunk;
    if (begin > 0) *out++ = separator;
    FindLaneTexts(values + begin, count, lanes);
    out = WriteLaneTexts(values + begin, 0, count, separator, texts, lead_exponents, zero_rest,
                         found, out);
  }
  return out;
}
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

}  // namespace

char* WriteShortestDoubles(const double* values, size_t n, char separator, char* out) {
#if VISIM_SHORTEST_DOUBLE_SSE2
  // Six or more: a step of the lanes costs what eight values take, and it is slower than the
  // pairs for four or five (docs/performance/formatting.md).
  if (n >= 6 && simd::ActiveIsa() >= simd::Isa::kAvx512) {
    return WriteShortestDoublesWithLanes(values, n, separator, out);
  }
#endif
  size_t i = 0;
  for (; i + 1 < n; i += 2) {
    if (i > 0) *out++ = separator;
    out = WriteShortestDoublePair(values[i], values[i + 1], separator, out);
  }
  if (i < n) {
    if (i > 0) *out++ = separator;
    out = WriteShortestDouble(values[i], out);
  }
  return out;
}

void ShortestDoubleTexts::Find(const double* values, size_t n) {
  VISIM_CHECK(n <= kCapacity) << "ShortestDoubleTexts::Find of " << n << " values";
  std::memcpy(values_, values, n * sizeof(double));
  Find(n);
}

void ShortestDoubleTexts::Find(size_t n) {
  VISIM_CHECK(n <= kCapacity) << "ShortestDoubleTexts::Find of " << n << " values";
  size_ = n;
#if VISIM_SHORTEST_DOUBLE_SSE2
  lanes_ = simd::ActiveIsa() >= simd::Isa::kAvx512;
  if (lanes_) FindLaneTexts(values_, n, LaneTexts{texts_, lead_exponents_, zero_rest_, found_});
#endif
}

char* ShortestDoubleTexts::Write(size_t first, size_t count, char separator, char* out) const {
  VISIM_CHECK(first + count <= size_) << "ShortestDoubleTexts::Write of values " << first << ".."
                                      << first + count << " of " << size_;
#if VISIM_SHORTEST_DOUBLE_SSE2
  if (lanes_) {
    return WriteLaneTexts(values_, first, count, separator, texts_, lead_exponents_, zero_rest_,
                          found_, out);
  }
#endif
  return WriteShortestDoubles(values_ + first, count, separator, out);
}

}  // namespace visim
