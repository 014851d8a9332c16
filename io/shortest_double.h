#ifndef VISIM_IO_SHORTEST_DOUBLE_H_
#define VISIM_IO_SHORTEST_DOUBLE_H_

#include <cstddef>
#include <cstdint>

namespace visim {

// The longest text WriteShortestDouble writes: "-2.2250738585072014e-308".
inline constexpr int kShortestDoubleMaxChars = 24;
// The bytes at `out` WriteShortestDouble may overwrite: it stores whole 8- and 16-byte words,
// some past the end of the text it returns.
inline constexpr int kShortestDoubleScratchChars = 40;

// Writes the shortest decimal text that reads back as exactly `value`, character for character
// what libstdc++'s std::to_chars(first, last, value) writes (the overload without a format):
// the fewest significant digits that round-trip, the one nearest the value when several do
// (ties to even), and fixed notation unless scientific is strictly shorter ("0.001", "1e-04",
// "12345", "1e+05", "1.2e+300"). Fixed integers above 2^53 are printed exactly, as libstdc++
// does ("123456789012345683968"), and the specials are "inf", "-inf", "nan", "-nan", "-0".
// `out` must have kShortestDoubleScratchChars writable bytes; returns the end of the text.
//
// Schubfach (R. Giulietti, "The Schubfach way to render doubles", 2020) with Xiang JunBo's
// scaling: one 126-bit scaled power of ten and one 64x128-bit product find the digits of nearly
// every value, three products those within a few units of a tie or an interval end; no loop over
// digits and no big-number fallback. 1.7-2.7x the speed of libstdc++'s Ryu-based std::to_chars
// (docs/performance/formatting.md).
char* WriteShortestDouble(double value, char* out);

// The bytes at `out` WriteShortestDoubles may overwrite for n values.
constexpr size_t ShortestDoublesScratchChars(size_t n) {
  return n * (kShortestDoubleMaxChars + 1) + kShortestDoubleScratchChars;
}

// Writes values[0..n) with `separator` between them: exactly WriteShortestDouble of each, the
// separator after all but the last. Two values at a time (both values' digits are found before
// either is laid out, so their chains of multiplies overlap), or, for six values or more on a
// processor with AVX-512 and IFMA, eight at a time on vector lanes; in one call for the row (no
// call and register saving per value): docs/performance/formatting.md. `out` must have
// ShortestDoublesScratchChars(n) writable bytes; returns the end of the text.
char* WriteShortestDoubles(const double* values, size_t n, char separator, char* out);

namespace shortest_double_internal {
// A value's digits as the AVX-512 search leaves them for the layout.
struct LaneText {
  char digits[16];  // the 16-digit block: the leading digit, then 15
  char rest[16];    // the block's last 15 digits, then the 17th ('0' if none)
};
}  // namespace shortest_double_internal

// Many values' shortest texts, found before they are laid out: on a processor with AVX-512 and
// IFMA the digit search runs eight values a step over all of them, and the steps overlap, so rows
// of a few values each (a camera frame's feature rows, IMU rows) cost what one long row does;
// elsewhere Write() is WriteShortestDoubles. The same characters either way.
class ShortestDoubleTexts {
 public:
  static constexpr size_t kCapacity = 512;
  static_assert(kCapacity % 64 == 0, "the lanes write steps of 8 and found-bits words of 64");

  // Where the values to find go, kCapacity of them: a caller that fills them here saves a copy.
  double* values() { return values_; }
  // Finds the texts of values()[0..n), n <= kCapacity.
  void Find(size_t n);
  // Copies values[0..n) to values() and finds them.
  void Find(const double* values, size_t n);
  size_t size() const { return size_; }
  // Writes the found values [first, first + count) with `separator` between them, exactly as
  // WriteShortestDoubles(values + first, count, separator, out). `out` must have
  // ShortestDoublesScratchChars(count) writable bytes; returns the end of the text.
  char* Write(size_t first, size_t count, char separator, char* out) const;

 private:
  alignas(64) shortest_double_internal::LaneText texts_[kCapacity];
  alignas(64) int64_t lead_exponents_[kCapacity];
  double values_[kCapacity];
  uint16_t zero_rest_[kCapacity];
  uint64_t found_[kCapacity / 64];
  size_t size_ = 0;
  bool lanes_ = false;  // found on the lanes (else Write formats values_ itself)
};

}  // namespace visim

#endif  // VISIM_IO_SHORTEST_DOUBLE_H_
