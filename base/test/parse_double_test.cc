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
                                       "0x10",
                                       "0x1p3",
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

}  // namespace
}  // namespace visim
