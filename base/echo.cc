#include "base/echo.h"

#include "absl/strings/str_cat.h"

namespace visim {

std::string EchoValue(absl::string_view value, size_t max_chars) {
  if (value.size() <= max_chars) return std::string(value);
  size_t cut = max_chars;
  // Do not split a multi-byte UTF-8 character (continuation bytes are 10xxxxxx).
  while (cut > 0 && (static_cast<unsigned char>(value[cut]) & 0xC0) == 0x80) --cut;
  return absl::StrCat(value.substr(0, cut), "... (", value.size(), " bytes)");
}

}  // namespace visim
