#include "trajectory/decimal_time.h"

#include <cstdint>
#include <limits>
#include <string>

namespace visim {

namespace {

// The common form: an optional sign, at most 10 digits, optionally a point and more digits; in
// integers, with the same rounding as the general parser below (which keeps every digit in a
// string: an allocation for every long stamp). False for any other text, which the general
// parser then reads.
bool ParsePlainDecimalSeconds(absl::string_view text, TimeNs* out) {
  constexpr int64_t kMaxSeconds = 9223372035;  // with any fraction, still below INT64_MAX ns
  const size_t n = text.size();
  size_t i = 0;
  const bool negative = i < n && text[i] == '-';
  if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
  const auto digit = [&](size_t k) { return text[k] >= '0' && text[k] <= '9'; };
  int64_t seconds = 0;
  int integer_digits = 0;
  for (; i < n && digit(i); ++i) {
    if (++integer_digits > 10) return false;
    seconds = seconds * 10 + (text[i] - '0');
  }
  int64_t nanos = 0;
  int fraction_digits = 0;
  bool round_up = false;  // the first dropped digit, the tenth after the point, is 5 or more
  if (i < n && text[i] == '.') {
    for (++i; i < n && digit(i); ++i, ++fraction_digits) {
      if (fraction_digits < 9) {
        nanos = nanos * 10 + (text[i] - '0');
      } else if (fraction_digits == 9) {
        round_up = text[i] >= '5';
      }
    }
  }
  if (i != n || integer_digits + fraction_digits == 0 || seconds > kMaxSeconds) return false;
  for (int k = fraction_digits; k < 9; ++k) nanos *= 10;
  const TimeNs value = seconds * 1000000000 + nanos + (round_up ? 1 : 0);
  *out = negative ? -value : value;
  return true;
}

}  // namespace

std::optional<TimeNs> ParseDecimalSecondsToNanos(absl::string_view text) {
  if (TimeNs plain; ParsePlainDecimalSeconds(text, &plain)) return plain;
  size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
    negative = text[i] == '-';
    ++i;
  }
  // Collect the significant digits and where the decimal point sits.
  std::string digits;
  int point_position = -1;  // number of digits before the point
  bool any_digit = false;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c >= '0' && c <= '9') {
      digits.push_back(c);
      any_digit = true;
    } else if (c == '.' && point_position < 0) {
      point_position = static_cast<int>(digits.size());
    } else {
      break;
    }
  }
  if (!any_digit) return std::nullopt;
  if (point_position < 0) point_position = static_cast<int>(digits.size());
  int exponent = 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool exp_negative = false;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
      exp_negative = text[i] == '-';
      ++i;
    }
    if (i >= text.size()) return std::nullopt;
    for (; i < text.size(); ++i) {
      if (text[i] < '0' || text[i] > '9') return std::nullopt;
      exponent = exponent * 10 + (text[i] - '0');
      if (exponent > 100000) return std::nullopt;
    }
    if (exp_negative) exponent = -exponent;
  }
  if (i != text.size()) return std::nullopt;

  // The value is 0.d1d2d3... * 10^(point_position + exponent) seconds; nanoseconds shift by 9.
  const int integer_digits = point_position + exponent + 9;
  __int128 value = 0;
  const __int128 limit = static_cast<__int128>(std::numeric_limits<TimeNs>::max());
  for (int d = 0; d < integer_digits; ++d) {
    const int digit = d < static_cast<int>(digits.size()) ? digits[d] - '0' : 0;
    value = value * 10 + digit;
    if (value > limit) return std::nullopt;
  }
  // Round to nearest on the first dropped digit (ties away from zero).
  const int first_dropped = integer_digits < 0 ? -1 : integer_digits;
  if (first_dropped >= 0 && first_dropped < static_cast<int>(digits.size()) &&
      digits[first_dropped] >= '5') {
    value += 1;
    if (value > limit) return std::nullopt;
  }
  return static_cast<TimeNs>(negative ? -value : value);
}

std::optional<TimeNs> ParseIntegerNanos(absl::string_view text) {
  size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
    negative = text[i] == '-';
    ++i;
  }
  if (i == text.size()) return std::nullopt;
  __int128 value = 0;
  for (; i < text.size(); ++i) {
    if (text[i] < '0' || text[i] > '9') return std::nullopt;
    value = value * 10 + (text[i] - '0');
    if (value > static_cast<__int128>(std::numeric_limits<TimeNs>::max())) return std::nullopt;
  }
  return static_cast<TimeNs>(negative ? -value : value);
}

size_t FormatDecimalSeconds(TimeNs t, char* out) {
  char* p = out;
  // In unsigned, so that INT64_MIN has a magnitude too.
  uint64_t magnitude = static_cast<uint64_t>(t);
  if (t < 0) {
    *p++ = '-';
    magnitude = 0 - magnitude;
  }
  const uint64_t ns_per_s = static_cast<uint64_t>(kNanosPerSecond);
  uint64_t whole = magnitude / ns_per_s;
  uint64_t fraction = magnitude % ns_per_s;
  char reversed[20];
  int n = 0;
  do {
    reversed[n++] = static_cast<char>('0' + whole % 10);
    whole /= 10;
  } while (whole > 0);
  while (n > 0) *p++ = reversed[--n];
  *p++ = '.';
  for (int i = 8; i >= 0; --i) {
    p[i] = static_cast<char>('0' + fraction % 10);
    fraction /= 10;
  }
  p += 9;
  return static_cast<size_t>(p - out);
}

std::string FormatDecimalSeconds(TimeNs t) {
  char text[kMaxDecimalSecondsChars];
  return std::string(text, FormatDecimalSeconds(t, text));
}

}  // namespace visim
