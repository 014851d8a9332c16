#include "base/parse_double.h"

#include <charconv>
#include <system_error>

#include "absl/strings/numbers.h"

namespace visim {

bool ParseDouble(absl::string_view token, double* out) {
  const char* end = token.data() + token.size();
  double value;
  if (!token.empty() && ParseLeadingDouble(token.data(), end, &value) == end) {
    *out = value;
    return true;
  }
  // SimpleAtod also reads hexadecimal ("0x10" as 16): in a data file that is a slip, not a
  // number, so it is refused like any other malformed token.
  if (token.find_first_of("xX") != absl::string_view::npos) return false;
  return absl::SimpleAtod(token, out);
}

}  // namespace visim
