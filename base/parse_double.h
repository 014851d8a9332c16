#ifndef VISIM_BASE_PARSE_DOUBLE_H_
#define VISIM_BASE_PARSE_DOUBLE_H_

#include <charconv>
#include <cstdint>
#include <system_error>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "absl/strings/string_view.h"

namespace visim {

// absl::SimpleAtod's answer (the same acceptance, but for hexadecimal, which is refused, and the
// same double), 2.5x faster on the plain decimal tokens of pose, IMU and CSV files: those go
// through libstdc++'s std::from_chars, which rounds correctly as absl does; anything else (a '+',
// blanks, inf, nan, a malformed or out-of-range token) goes to SimpleAtod itself.
bool ParseDouble(absl::string_view token, double* out);

// ParseDouble's fast path at the start of [p, end): the number std::from_chars reads there when p
// begins with a digit, '-' or '.', and the end of its text; null otherwise (nothing readable, out
// of range, or another form, which only ParseDouble's fallback would take). ParseDouble(token)
// gives this number when the returned end is the token's end. For parsers that walk a line
// without splitting it into tokens first.
// Inline: the pose readers call it for every number of a line; out of line, the call was 7 % of
// reading a udel pose file (BM_ReadTumPoseFile).
inline const char* ParseLeadingDouble(const char* p, const char* end, double* out) {
  if (p == end) return nullptr;
  const char c = *p;
  if (!((c >= '0' && c <= '9') || c == '-' || c == '.')) return nullptr;
  const std::from_chars_result result = std::from_chars(p, end, *out);
  return result.ec == std::errc() ? result.ptr : nullptr;
}

#if defined(__x86_64__)
namespace parse_double_internal {

// The bytes PlainDecimalAvx2 may read at p.
inline constexpr int kPlainDecimalBytes = 17;

// The common token of pose and CSV files, "[-]D.D" with 14 digits or fewer in all
// ("-82.9376452730", "0.5"), read with vector instructions: its digits in one 64-bit integer m,
// then m / 10^f, which is exact in both operands, so the one IEEE division rounds correctly, to
// std::from_chars's double (a tie cannot occur: m / 10^f is a binary fraction only when it has
// fewer than 53 bits; -ffast-math's reciprocal multiply would not round so). Returns the end of
// the token, or null for any other text (more digits, no point, no digit on either side of it, an
// exponent, a second point right after), which std::from_chars then reads. Needs
// kPlainDecimalBytes readable bytes at p.
__attribute__((target("avx2"))) inline const char* PlainDecimalAvx2(const char* p, double* out) {
  // Powers of ten up to 10^13, each exactly a double.
  static constexpr double kExactPowersOfTen[14] = {1e0, 1e1, 1e2, 1e3,  1e4,  1e5,  1e6,
                                                   1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13};
  const bool negative = *p == '-';
  const char* const text = p + negative;
  const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(text));
  const __m128i values = _mm_sub_epi8(bytes, _mm_set1_epi8('0'));
  const __m128i is_digit = _mm_cmpeq_epi8(_mm_min_epu8(values, _mm_set1_epi8(9)), values);
  const unsigned digit_bits = static_cast<unsigned>(_mm_movemask_epi8(is_digit));
  // The digits before the point, the point, the digits after it, and the character after them,
  // all within the 16 bytes.
  const int integer_digits = __builtin_ctz(~digit_bits);
  if (integer_digits == 0 || integer_digits > 13 || text[integer_digits] != '.') return nullptr;
  const int fraction_digits = __builtin_ctz(~(digit_bits >> (integer_digits + 1)));
  const int after = integer_digits + 1 + fraction_digits;
  if (fraction_digits == 0 || after >= 16) return nullptr;
  if (text[after] == '.' || (text[after] | 0x20) == 'e') return nullptr;
  // The digits without the point, right-aligned in 16 bytes with zeros in front: output byte j
  // holds digit i = j - (16 - n) of the n, taken from byte i before the point and from byte i + 1
  // after it; a negative index has its top bit set, which the shuffle turns into a 0.
  const int n = integer_digits + fraction_digits;
  const __m128i j = _mm_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m128i i = _mm_sub_epi8(j, _mm_set1_epi8(static_cast<char>(16 - n)));
  const __m128i past_point =
      _mm_cmpgt_epi8(i, _mm_set1_epi8(static_cast<char>(integer_digits - 1)));
  const __m128i before_first = _mm_cmpgt_epi8(_mm_setzero_si128(), i);
  const __m128i index = _mm_or_si128(_mm_sub_epi8(i, past_point), before_first);
  const __m128i digits = _mm_shuffle_epi8(values, index);
  // Pairs, fours, eights of digits by multiply-adds, then the two eights in scalar.
  const __m128i pairs = _mm_maddubs_epi16(
      digits, _mm_setr_epi8(10, 1, 10, 1, 10, 1, 10, 1, 10, 1, 10, 1, 10, 1, 10, 1));
  const __m128i fours = _mm_madd_epi16(pairs, _mm_setr_epi16(100, 1, 100, 1, 100, 1, 100, 1));
  const __m128i packed = _mm_packus_epi32(fours, fours);
  const __m128i eights = _mm_madd_epi16(packed, _mm_setr_epi16(10000, 1, 10000, 1, 0, 0, 0, 0));
  const uint64_t high = static_cast<uint32_t>(_mm_cvtsi128_si32(eights));
  const uint64_t low = static_cast<uint32_t>(_mm_extract_epi32(eights, 1));
  // m < 10^14 < 2^53: exact as a double.
  const double magnitude =
      static_cast<double>(high * 100000000 + low) / kExactPowersOfTen[fraction_digits];
  *out = negative ? -magnitude : magnitude;
  return text + after;
}

}  // namespace parse_double_internal

// ParseLeadingDouble for line parsers compiled for AVX2 (functions with
// __attribute__((target("avx2"))), called only where simd::ActiveIsa() allows, see simd/isa.h):
// the same end and the same double, a plain decimal read by PlainDecimalAvx2 when at least
// kPlainDecimalBytes of the line are left (reading a udel pose file takes a tenth less time,
// BM_ReadTumPoseFile).
__attribute__((target("avx2"))) inline const char* ParseLeadingDoubleAvx2(const char* p,
                                                                          const char* end,
                                                                          double* out) {
  if (end - p >= parse_double_internal::kPlainDecimalBytes) {
    if (const char* plain_end = parse_double_internal::PlainDecimalAvx2(p, out)) return plain_end;
  }
  return ParseLeadingDouble(p, end, out);
}
#endif

}  // namespace visim

#endif  // VISIM_BASE_PARSE_DOUBLE_H_
