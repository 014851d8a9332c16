#include "base/parse_double.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "absl/strings/numbers.h"
#include "gtest/gtest.h"
#include "simd/isa.h"

namespace visim {
namespace {

uint64_t Bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

void ExpectSameAsSimpleAtod(const std::string& token) {
  double ours = -123.0, absl_value = -123.0;
  const bool ours_ok = ParseDouble(token, &ours);
  const bool absl_ok = absl::SimpleAtod(token, &absl_value);
  ASSERT_EQ(ours_ok, absl_ok) << '"' << token << '"';
  if (absl_ok && !(std::isnan(ours) && std::isnan(absl_value))) {
    ASSERT_EQ(Bits(ours), Bits(absl_value)) << '"' << token << '"';
  }
}

// Blanks, signs, partial forms, the limits of the range, subnormals, specials, hex and junk.
constexpr const char* kEdgeTokens[] = {"",
                                       " ",
                                       "0",
                                       "-0",
                                       "0.0",
                                       "-0.0",
                                       ".5",
                                       "5.",
                                       "-.5",
                                       "-5.",
                                       ".",
                                       "-",
                                       "+",
                                       "+1",
                                       "+-1",
                                       "-+1",
                                       "--1",
                                       " 1",
                                       "1 ",
                                       "1e",
                                       "e5",
                                       "1e5",
                                       "1E5",
                                       "1e+5",
                                       "1e-5",
                                       "1e400",
                                       "-1e400",
                                       "1e-400",
                                       "-1e-400",
                                       "4.9406564584124654e-324",
                                       "2.4703282292062327e-324",
                                       "2.4703282292062328e-324",
                                       "1.7976931348623157e308",
                                       "1.7976931348623159e308",
                                       "inf",
                                       "-inf",
                                       "+inf",
                                       "infinity",
                                       "nan",
                                       "-nan",
                                       "nan(1)",
                                       "1.5x",
                                       "1,5",
                                       "1.2.3",
                                       "00012",
                                       "-00.0012e-0003",
                                       "123456789012345678901234567890",
                                       "0.1000000000000000055511151231257827",
                                       "9007199254740993",
                                       "1403636579.758555"};

TEST(ParseDouble, EdgeTokensAsSimpleAtod) {
  for (const char* token : kEdgeTokens) {
    ExpectSameAsSimpleAtod(token);
  }
}

// SimpleAtod reads these as 16 and 8; a data file's "0x10" is a slip, and refused.
TEST(ParseDouble, HexadecimalIsRefused) {
  for (const char* token : {"0x10", "0X10", "0x1p3", "-0x1.8p1", "0xg"}) {
    double value = -1;
    EXPECT_FALSE(ParseDouble(token, &value)) << token;
  }
}

TEST(ParseDouble, RandomValuesInEveryNotationAsSimpleAtod) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<uint64_t> any_bits;
  std::uniform_real_distribution<double> log_magnitude(-8.0, 10.0);
  for (int i = 0; i < 300000; ++i) {
    double x;
    if (i % 2 == 0) {
      const uint64_t bits = any_bits(rng);
      std::memcpy(&x, &bits, sizeof x);
      if (!std::isfinite(x)) continue;
    } else {
      x = std::pow(10.0, log_magnitude(rng)) * (i % 4 == 1 ? -1.0 : 1.0);
    }
    char buffer[400];
    for (const std::chars_format format :
         {std::chars_format::general, std::chars_format::scientific, std::chars_format::fixed}) {
      const auto shortest = std::to_chars(buffer, buffer + sizeof buffer, x, format);
      ASSERT_EQ(shortest.ec, std::errc());
      ExpectSameAsSimpleAtod(std::string(buffer, shortest.ptr));
    }
    // More digits than round-trip needs: the correct rounding of a longer decimal.
    const auto long_form =
        std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::scientific, 25);
    ASSERT_EQ(long_form.ec, std::errc());
    ExpectSameAsSimpleAtod(std::string(buffer, long_form.ptr));
  }
}

// ParseLeadingDouble and its AVX2 twin against what they promise: the gate on the first
// character, then exactly std::from_chars's end and bits, whichever path read the number.
void ExpectLeadingAsFromChars(const char* p, const char* end) {
  double reference = -123.0;
  const char* reference_end = nullptr;
  if (p != end && ((*p >= '0' && *p <= '9') || *p == '-' || *p == '.')) {
    const std::from_chars_result result = std::from_chars(p, end, reference);
    if (result.ec == std::errc()) reference_end = result.ptr;
  }
  const std::string text(p, end);
  double ours = -123.0;
  ASSERT_EQ(ParseLeadingDouble(p, end, &ours), reference_end) << '"' << text << '"';
  if (reference_end != nullptr) {
    ASSERT_EQ(Bits(ours), Bits(reference)) << '"' << text << '"';
  }
#if defined(__x86_64__)
  if (!simd::IsaAvailable(simd::Isa::kAvx2)) return;
  double vector_ours = -123.0;
  ASSERT_EQ(ParseLeadingDoubleAvx2(p, end, &vector_ours), reference_end) << '"' << text << '"';
  if (reference_end != nullptr) {
    ASSERT_EQ(Bits(vector_ours), Bits(reference)) << '"' << text << '"';
  }
#endif
}

// Plain decimals of every shape around the vector path's limits (0-16 digits before the point,
// 0-16 after, leading zeros, all zeros, all nines, either sign), each followed by every kind of
// character that ends or continues a number, with the text ending there or 24 bytes later.
TEST(ParseLeadingDouble, PlainDecimalsOfEveryShapeAsFromChars) {
  std::mt19937_64 rng(2024);
  const std::string followers[] = {" ", ",", "\t", "\n", "e5", "E-3", ".5", "x", "5", "+", ""};
  for (int integer_digits = 0; integer_digits <= 16; ++integer_digits) {
    for (int fraction_digits = 0; fraction_digits <= 16; ++fraction_digits) {
      for (int draw = 0; draw < 60; ++draw) {
        std::string token = (draw % 3 == 0) ? "-" : "";
        for (int k = 0; k < integer_digits + fraction_digits; ++k) {
          if (k == integer_digits) token += '.';
          const int style = draw % 5;
          token += style == 0 ? '0' : style == 1 ? '9' : static_cast<char>('0' + rng() % 10);
        }
        if (fraction_digits == 0 && draw % 2 == 0) token += '.';
        for (const std::string& follower : followers) {
          const std::string line = token + follower + std::string(24, ' ');
          ExpectLeadingAsFromChars(line.data(), line.data() + token.size() + follower.size());
          ExpectLeadingAsFromChars(line.data(), line.data() + line.size());
        }
      }
    }
  }
}

// Random text over the characters of numbers and separators, at every length up to 20.
TEST(ParseLeadingDouble, RandomTextAsFromChars) {
  std::mt19937_64 rng(17);
  const char alphabet[] = "0123456789.-eE+ x,";
  for (int n = 0; n < 3000000; ++n) {
    char buffer[48];
    std::memset(buffer, ' ', sizeof buffer);
    const int length = 1 + static_cast<int>(rng() % 20);
    const bool digits_only = n % 4 != 0;
    for (int k = 0; k < length; ++k) {
      buffer[k] = digits_only ? static_cast<char>('0' + rng() % 10)
                              : alphabet[rng() % (sizeof alphabet - 1)];
    }
    if (digits_only) {
      const int point = static_cast<int>(rng() % (length + 1));
      if (point < length) buffer[point] = '.';
      if (n % 3 == 0) buffer[0] = '-';
    }
    ExpectLeadingAsFromChars(buffer, buffer + sizeof buffer);
  }
}

// The vector path is really taken for the numbers of a udel pose file, and declines the rest.
TEST(ParseLeadingDouble, PoseFileNumbersTakeTheVectorPath) {
#if !defined(__x86_64__)
  GTEST_SKIP() << "x86-64 only";
#else
  if (!simd::IsaAvailable(simd::Isa::kAvx2)) GTEST_SKIP() << "no AVX2";
  const char* const taken[] = {"-82.9376452730 13.7", "0.8475251289 ", "-0.0000000000,",
                               "1234567890123.4 "};
  for (const char* text : taken) {
    char padded[40] = {};  // the 17 bytes it may read
    std::strncpy(padded, text, sizeof padded - 1);
    double value;
    EXPECT_NE(parse_double_internal::PlainDecimalAvx2(padded, &value), nullptr) << text;
  }
  const char* const declined[] = {
      "12345678901234.5 ", "0.99894087079384375 ", "5 ", "5. ", "1.5e3 ", ".5 "};
  for (const char* text : declined) {
    char padded[40] = {};
    std::strncpy(padded, text, sizeof padded - 1);
    double value;
    EXPECT_EQ(parse_double_internal::PlainDecimalAvx2(padded, &value), nullptr) << text;
  }
#endif
}

}  // namespace
}  // namespace visim
