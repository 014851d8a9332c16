#include "base/parse_double.h"

#include <charconv>
#include <system_error>

#include "absl/strings/numbers.h"

namespace visim {

const char* ParseLeadingDouble(const char* p, const char* end, double* out) {
  if (p == end) return nullptr;
  const char c = *p;
  if (!((c >= '0' && c <= '9') || c == '-' || c == '.')) return nullptr;
  const std::from_chars_result result = std::from_chars(p, end, *out);
  return result.ec == std::errc() ? result.ptr : nullptr;
}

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
