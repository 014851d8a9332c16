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
  return absl::SimpleAtod(token, out);
}

}  // namespace visim
