#include "io/test/to_chars_reference.h"

#include <charconv>
#include <cstdint>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "io/shortest_double.h"

namespace visim {

std::string MismatchWithToChars(double value) {
  char expected[64];
  const char* expected_end = std::to_chars(expected, expected + sizeof(expected), value).ptr;
  // Guard bytes on both sides of the scratch area catch a store out of bounds.
  constexpr int kGuard = 16;
  constexpr char kGuardByte = '\x5a';
  char buffer[kGuard + kShortestDoubleScratchChars + kGuard];
  std::memset(buffer, kGuardByte, sizeof(buffer));
  char* out = buffer + kGuard;
  const char* end = WriteShortestDouble(value, out);
  const absl::string_view want(expected, expected_end - expected);
  const absl::string_view got(out, end - out);
  bool guards_intact = true;
  for (int i = 0; i < kGuard; ++i) {
    guards_intact &= buffer[i] == kGuardByte;
    guards_intact &= out[kShortestDoubleScratchChars + i] == kGuardByte;
  }
  if (want == got && guards_intact && got.size() <= kShortestDoubleMaxChars) return "";
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  return absl::StrCat("bits 0x", absl::Hex(bits, absl::kZeroPad16), ": std::to_chars \"", want,
                      "\", WriteShortestDouble \"", got, "\"",
                      guards_intact ? "" : " (wrote outside its scratch bytes)");
}

}  // namespace visim
