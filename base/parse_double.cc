#include "base/parse_double.h"

#include <charconv>
#include <system_error>

#include "absl/strings/numbers.h"

namespace visim {

bool ParseDouble(absl::string_view token, double* out) {
  if (!token.empty()) {
    const char c = token.front();
    if ((c >= '0' && c <= '9') || c == '-' || c == '.') {
      double value;
      const char* end = token.data() + token.size();
      const std::from_chars_result result = std::from_chars(token.data(), end, value);
      if (result.ec == std::errc() && result.ptr == end) {
        *out = value;
        return true;
      }
    }
  }
  return absl::SimpleAtod(token, out);
}

}  // namespace visim
