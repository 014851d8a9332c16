// WriteShortestDouble writes exactly what libstdc++'s std::to_chars(first, last, double) writes,
// compared byte for byte on: the specials and extremes, every power of 2 and of 10 and both their
// neighbours, subnormals (the smallest 300 000, the largest, random ones), the integers 0..1e6,
// around 2^53 and up to 1e22 (where fixed notation prints the exact value), random decimals of
// every length 1..17 at every decimal exponent (which exercises the choice between fixed and
// scientific at each (length, exponent)), random bit patterns, and random values of the kinds the
// simulator writes (|x| in 1e-6..1e4, epoch stamps). The long sweep is shortest_double_sweep_test.

#include "io/shortest_double.h"

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "io/test/to_chars_reference.h"
#include "simd/isa.h"

namespace visim {
namespace {

double FromBits(uint64_t bits) {
  double value;
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}

// The instruction sets whose row paths differ: every one this processor has (pairs, or AVX-512
// lanes); one in the portable copy, which has only its own.
std::vector<simd::Isa> IsasToTest() {
#if defined(VISIM_SHORTEST_DOUBLE_PORTABLE)
  return {simd::BestIsa()};
#else
  return simd::AvailableIsas();
#endif
}

// The singles' texts with `separator` between them.
std::string SinglesJoined(const std::vector<double>& values, char separator) {
  std::string text;
  char single[kShortestDoubleScratchChars];
  for (size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text += separator;
    text.append(single, WriteShortestDouble(values[i], single));
  }
  return text;
}

// Empty when WriteShortestDoubles, and ShortestDoubleTexts found and written whole and from the
// second value, write `values` as the singles with commas between them, with every instruction
// set this processor has (the paths differ: pairs, or AVX-512 lanes).
std::string RowMismatch(const std::vector<double>& values) {
  const std::string expected = SinglesJoined(values, ',');
  const std::string expected_tail = SinglesJoined(
      std::vector<double>(values.begin() + (values.empty() ? 0 : 1), values.end()), ',');
  std::vector<char> row(ShortestDoublesScratchChars(values.size()));
  static auto* const texts = new ShortestDoubleTexts;
  for (const simd::Isa isa : IsasToTest()) {
    simd::ScopedIsaCap cap(isa);
    const std::string name = "instruction set " + std::to_string(static_cast<int>(isa));
    const std::string text(row.data(),
                           WriteShortestDoubles(values.data(), values.size(), ',', row.data()));
    if (text != expected) return "row with " + name + ": " + text + " instead of " + expected;
    texts->Find(values.data(), values.size());
    const std::string found(row.data(), texts->Write(0, values.size(), ',', row.data()));
    if (found != expected) {
      return "ShortestDoubleTexts with " + name + ": " + found + " instead of " + expected;
    }
    if (values.empty()) continue;
    const std::string tail(row.data(), texts->Write(1, values.size() - 1, ',', row.data()));
    if (tail != expected_tail) {
      return "ShortestDoubleTexts from the second value with " + name + ": " + tail +
             " instead of " + expected_tail;
    }
  }
  return "";
}

// Checks every value `next` yields (it returns false when done), and both signs of each, one at a
// time against std::to_chars and in rows of 4 to 17 (the pairs, and one or two steps of the
// lanes with each value in every lane in turn) against the singles; reports the first few
// mismatches and how many there were.
void ExpectSameAsToChars(const std::function<bool(double*)>& next) {
  int64_t checked = 0, mismatches = 0;
  std::vector<double> row;
  size_t row_length = 4;
  const auto check_row = [&] {
    const std::string mismatch = RowMismatch(row);
    if (!mismatch.empty() && ++mismatches <= 10) ADD_FAILURE() << mismatch;
    row.clear();
    row_length = row_length == 17 ? 4 : row_length + 1;
  };
  double value;
  while (next(&value)) {
    for (double v : {value, -value}) {
      ++checked;
      const std::string mismatch = MismatchWithToChars(v);
      if (!mismatch.empty() && ++mismatches <= 10) ADD_FAILURE() << mismatch;
      row.push_back(v);
      if (row.size() == row_length) check_row();
    }
  }
  if (!row.empty()) check_row();
  EXPECT_EQ(mismatches, 0) << "of " << checked << " values";
  EXPECT_GT(checked, 0);
}

void ExpectSameAsToChars(const std::vector<double>& values) {
  size_t i = 0;
  ExpectSameAsToChars([&](double* v) {
    if (i == values.size()) return false;
    *v = values[i++];
    return true;
  });
}

TEST(ShortestDouble, SpecialsAndExtremes) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectSameAsToChars({0.0,
                       inf,
                       nan,
                       std::numeric_limits<double>::signaling_NaN(),
                       FromBits(0x7FF0000000000001),
                       FromBits(0x7FFFFFFFFFFFFFFF),
                       DBL_MAX,
                       DBL_MIN,
                       DBL_TRUE_MIN,
                       std::nextafter(DBL_MIN, 0.0),
                       DBL_EPSILON,
                       1.0,
                       0.1,
                       0.3,
                       2.0 / 3.0,
                       M_PI,
                       1e22,
                       1e23,
                       5e-324,
                       1e-323,
                       123456789012345680000.0});
  // The texts themselves, for the record of what libstdc++ 12 prints.
  char buffer[kShortestDoubleScratchChars];
  auto text = [&](double v) { return std::string(buffer, WriteShortestDouble(v, buffer)); };
  EXPECT_EQ(text(-0.0), "-0");
  EXPECT_EQ(text(-nan), "-nan");
  EXPECT_EQ(text(-inf), "-inf");
  EXPECT_EQ(text(1e-4), "1e-04");
  EXPECT_EQ(text(1.2e-4), "0.00012");
  EXPECT_EQ(text(1e4), "10000");
  EXPECT_EQ(text(1e5), "1e+05");
  EXPECT_EQ(text(1e22), "1e+22");
  EXPECT_EQ(text(std::ldexp(1.0, 70)), "1180591620717411303424");
  EXPECT_EQ(text(-DBL_MIN), "-2.2250738585072014e-308");
  EXPECT_EQ(text(1403636579.763555527), "1403636579.7635555");
}

TEST(ShortestDouble, PowersOfTwoAndTenAndTheirNeighbours) {
  std::vector<double> values;
  auto add_with_neighbours = [&](double v) {
    values.push_back(v);
    values.push_back(std::nextafter(v, 0.0));
    values.push_back(std::nextafter(v, DBL_MAX));
  };
  for (int e = -1074; e <= 1023; ++e) add_with_neighbours(std::ldexp(1.0, e));
  for (int e = -323; e <= 308; ++e) {
    char text[16];
    std::snprintf(text, sizeof(text), "1e%d", e);
    add_with_neighbours(std::strtod(text, nullptr));
  }
  ExpectSameAsToChars(values);
}

TEST(ShortestDouble, Subnormals) {
  uint64_t bits = 0;
  ExpectSameAsToChars([&](double* v) {  // the smallest 300 000
    *v = FromBits(++bits);
    return bits <= 300000;
  });
  bits = uint64_t{1} << 52;
  ExpectSameAsToChars([&](double* v) {  // the largest hundred thousand
    *v = FromBits(--bits);
    return bits + 100000 >= uint64_t{1} << 52;
  });
  std::mt19937_64 rng(18);
  int n = 0;
  ExpectSameAsToChars([&](double* v) {
    *v = FromBits(rng() & ((uint64_t{1} << 52) - 1));
    return ++n <= 200000;
  });
}

TEST(ShortestDouble, Integers) {
  int64_t i = -1;
  ExpectSameAsToChars([&](double* v) {
    *v = static_cast<double>(++i);
    return i <= 1000000;
  });
  const double two53 = std::ldexp(1.0, 53);
  i = -100001;
  ExpectSameAsToChars([&](double* v) {  // 2^53 +- 100000: exact below, every other above
    *v = two53 + static_cast<double>(++i);
    return i <= 100000;
  });
  // Random integers in [2^53, 1e22), where a fixed text is the exact value, not padded digits.
  std::mt19937_64 rng(53);
  std::uniform_real_distribution<double> log10_value(std::log10(two53), 22.0);
  int n = 0;
  ExpectSameAsToChars([&](double* v) {
    *v = std::floor(std::pow(10.0, log10_value(rng)));
    return ++n <= 200000;
  });
  // Integers whose shortest digits are few but whose value past 2^53 is not those digits padded.
  n = 0;
  ExpectSameAsToChars([&](double* v) {
    *v = std::ldexp(static_cast<double>(rng() >> (64 - 53)), 1 + n % 21);
    return ++n <= 200000;
  });
}

// For every length 1..17 and every decimal exponent, random decimals with exactly that many
// significant digits, read with std::strtod: the shortest text of the double has that length (or
// less), so every (length, exponent) pair of the fixed-or-scientific choice is met.
TEST(ShortestDouble, EveryDigitCountAtEveryExponent) {
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> digit(0, 9), nonzero(1, 9);
  std::vector<double> values;
  for (int length = 1; length <= 17; ++length) {
    for (int exponent = -324; exponent <= 308; ++exponent) {
      for (int sample = 0; sample < 8; ++sample) {
        std::string text(1, static_cast<char>('0' + nonzero(rng)));
        if (length > 1) {
          text += '.';
          for (int d = 2; d < length; ++d) text += static_cast<char>('0' + digit(rng));
          text += static_cast<char>('0' + nonzero(rng));
        }
        text += "e" + std::to_string(exponent);
        values.push_back(std::strtod(text.c_str(), nullptr));
      }
    }
  }
  ExpectSameAsToChars(values);
}

// Values exactly on a decision's boundary, built with integer arithmetic: the end of the rounding
// interval on an integer of the 10^-(k+1) scale (whether it belongs to the interval depends on the
// significand's parity), and the value scaled by 10^-k exactly halfway between two integers (a tie
// for the last digit). The formatter's one-product path cannot tell these from their neighbours
// and must leave them to the exact search; random values almost never land on them.
TEST(ShortestDouble, ExactIntervalEndsAndTies) {
  std::vector<double> values;
  // c * 2^q with 10^k <= 2^q < 10^(k+1): its interval ends are (2c +- 1) * 2^(q-1), integers of
  // the 10^-(k+1) scale when 2^(k+1) divides 2^(q-1) and 5^(k+1) divides 2c +- 1.
  for (int q = 1; q <= 80; ++q) {
    const int j = static_cast<int>(std::floor(q * std::log10(2.0))) + 1;
    if (q - 1 < j) continue;
    uint64_t five_j = 1;
    bool fits = true;
    for (int i = 0; i < j && fits; ++i) {
      fits = five_j < (uint64_t{1} << 53) / 5;
      five_j *= 5;
    }
    if (!fits) break;
    for (const uint64_t residue : {(five_j - 1) / 2, (five_j + 1) / 2}) {  // 2c + 1, 2c - 1
      uint64_t c = residue + ((uint64_t{1} << 52) - residue + five_j) / five_j * five_j;
      for (int m = 0; m < 6 && c < (uint64_t{1} << 53); ++m, c += five_j) {
        values.push_back(std::ldexp(static_cast<double>(c), q));
      }
    }
  }
  // c * 2^q with q < 0 scaled by 10^-k (k = floor(log10(2^q)) < 0) is c * 5^-k * 2^(q-k), half an
  // odd integer when c is an odd multiple of 2^(k - q - 1).
  std::mt19937_64 rng(5);
  for (int q = -1; q >= -80; --q) {
    const int k = static_cast<int>(std::floor(q * std::log10(2.0)));
    const int z = k - q - 1;
    if (z < 0 || z > 51) continue;
    for (int sample = 0; sample < 6; ++sample) {
      const uint64_t odd = ((uint64_t{1} << (52 - z)) | (rng() >> (12 + z))) | 1;
      values.push_back(std::ldexp(static_cast<double>(odd << z), q));
    }
  }
  EXPECT_GT(values.size(), 400u);
  ExpectSameAsToChars(values);
}

TEST(ShortestDouble, RandomBitPatterns) {
  std::mt19937_64 rng(20261215);
  int n = 0;
  ExpectSameAsToChars([&](double* v) {
    *v = FromBits(rng());
    return ++n <= 2000000;
  });
}

// What the output sinks write: measurements, poses, pixels and biases with |x| in 1e-6..1e4
// (log-uniform), and epoch stamps in seconds like 1403636579.763555527.
TEST(ShortestDouble, SimulatorValues) {
  std::mt19937_64 rng(400);
  std::uniform_real_distribution<double> log10_magnitude(-6.0, 4.0);
  int n = 0;
  ExpectSameAsToChars([&](double* v) {
    *v = std::pow(10.0, log10_magnitude(rng));
    return ++n <= 1000000;
  });
  std::uniform_real_distribution<double> stamp(1403636579.0, 1403636579.0 + 1e5);
  n = 0;
  ExpectSameAsToChars([&](double* v) {
    *v = stamp(rng);
    return ++n <= 300000;
  });
  // Stamps on a 400 Hz grid in ns, as the sinks' seconds columns hold them.
  int64_t ns = 1403636579763555527;
  n = 0;
  ExpectSameAsToChars([&](double* v) {
    ns += 2500000;
    *v = static_cast<double>(ns) * 1e-9;
    return ++n <= 100000;
  });
}

// A row is the singles with the separator between them, with each instruction set (pairs, or
// AVX-512 lanes), for every mix
// of the paths (general values, small integers, zeros, subnormals, infinities, NaNs, both signs),
// and touches no byte beyond its scratch bytes.
TEST(ShortestDouble, RowIsTheSinglesWithSeparators) {
  std::mt19937_64 rng(1224);
  std::uniform_real_distribution<double> log10_magnitude(-6.0, 4.0), pixel(0.0, 752.0);
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> odd = {0.0,    -0.0,     1.0,  -3.0,
                                   1e22,   inf,      -inf, std::numeric_limits<double>::quiet_NaN(),
                                   5e-324, -DBL_MIN, 0.1,  123456789012345680000.0};
  auto draw = [&](int kind) {
    switch (kind) {
      case 0:
        return FromBits(rng());
      case 1:
        return std::pow(10.0, log10_magnitude(rng)) * ((rng() & 1) ? 1.0 : -1.0);
      case 2:
        return pixel(rng);
      default:
        return odd[rng() % odd.size()];
    }
  };
  constexpr char kUntouched = 0x55;
  constexpr size_t kMaxRow = 17;    // a ground-truth row is 16
  constexpr size_t kLongRow = 136;  // over two of WriteShortestDoubles' chunks of 64 on the lanes
  char row[ShortestDoublesScratchChars(kLongRow) + 8];
  char single[kShortestDoubleScratchChars];
  double values[kLongRow];
  int64_t mismatches = 0;
  for (int r = 0; r < 500000; ++r) {
    // 0..17 values (even and odd counts, the empty row), and every 100th row 129..136.
    const size_t n = r % 100 == 99 ? kLongRow - r % 8 : r % (kMaxRow + 1);
    // Each row mixes the kinds (values one at a time and two at a time both see every pairing).
    for (size_t i = 0; i < n; ++i) values[i] = draw((r / (kMaxRow + 1) + i * 3) % 4);
    const char separator = (r & 1) ? ',' : ' ';
    std::string expected;
    for (size_t i = 0; i < n; ++i) {
      if (i > 0) expected += separator;
      expected.append(single, WriteShortestDouble(values[i], single));
    }
    for (const simd::Isa isa : IsasToTest()) {
      simd::ScopedIsaCap cap(isa);
      std::memset(row, kUntouched, sizeof(row));
      const char* const begin = row;
      const char* end = WriteShortestDoubles(values, n, separator, row);
      if (std::string(begin, end) != expected && ++mismatches <= 10) {
        ADD_FAILURE() << "row of " << n << ", instruction set " << static_cast<int>(isa) << ": "
                      << std::string(begin, end) << " instead of " << expected;
      }
      for (size_t i = ShortestDoublesScratchChars(n); i < sizeof(row); ++i) {
        ASSERT_EQ(row[i], kUntouched) << "wrote past the scratch bytes of a row of " << n;
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

// ShortestDoubleTexts over its whole capacity (every lane of every step, the found-bit words'
// boundaries), written in runs of every length at every offset of a stretch of it, against the
// singles, with each instruction set.
TEST(ShortestDouble, FoundTextsAreTheSinglesInEveryRun) {
  std::mt19937_64 rng(2412);
  std::uniform_real_distribution<double> pixel(0.0, 752.0), log10_magnitude(-6.0, 4.0);
  std::vector<double> values(ShortestDoubleTexts::kCapacity);
  for (size_t i = 0; i < values.size(); ++i) {
    switch (i % 5) {
      case 0:
        values[i] = FromBits(rng());
        break;
      case 1:
        values[i] = std::pow(10.0, log10_magnitude(rng)) * ((rng() & 1) ? 1.0 : -1.0);
        break;
      case 2:
        values[i] = i % 7 == 0 ? 0.0 : 1.25;  // values the lanes' search declines
        break;
      default:
        values[i] = pixel(rng);
    }
  }
  std::vector<std::string> singles(values.size());
  char single[kShortestDoubleScratchChars];
  for (size_t i = 0; i < values.size(); ++i) {
    singles[i].assign(single, WriteShortestDouble(values[i], single));
  }
  auto texts = std::make_unique<ShortestDoubleTexts>();
  std::vector<char> out(ShortestDoublesScratchChars(values.size()));
  int64_t mismatches = 0;
  for (const simd::Isa isa : IsasToTest()) {
    simd::ScopedIsaCap cap(isa);
    texts->Find(values.data(), values.size());
    ASSERT_EQ(texts->size(), values.size());
    const auto check = [&](size_t first, size_t count) {
      std::string expected;
      for (size_t i = first; i < first + count; ++i) {
        if (i > first) expected += ' ';
        expected += singles[i];
      }
      const std::string text(out.data(), texts->Write(first, count, ' ', out.data()));
      if (text != expected && ++mismatches <= 10) {
        ADD_FAILURE() << "values " << first << ".." << first + count << ", instruction set "
                      << static_cast<int>(isa) << ": " << text << " instead of " << expected;
      }
    };
    check(0, values.size());
    for (size_t first = 56; first < 72; ++first) {
      for (size_t count = 0; count <= 20; ++count) check(first, count);
    }
  }
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace visim
