#include "base/json_file.h"

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"

namespace visim {
namespace {

// 1-based line and column of a byte offset (nlohmann reports the offset one past the bad byte).
std::pair<size_t, size_t> LineAndColumn(const std::string& text, size_t byte) {
  size_t line = 1, column = 1;
  const size_t end = std::min(byte == 0 ? 0 : byte - 1, text.size());
  for (size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

}  // namespace

absl::StatusOr<nlohmann::json> ParseJson(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text, /*cb=*/nullptr, /*allow_exceptions=*/true,
                                 /*ignore_comments=*/true);
  } catch (const nlohmann::json::parse_error& e) {
    const auto [line, column] = LineAndColumn(text, e.byte);
    // e.what() is "[json.exception.parse_error.101] parse error at line L, column C: why".
    std::string why = e.what();
    const size_t colon = why.find(": ");
    if (colon != std::string::npos) why = why.substr(colon + 2);
    return absl::InvalidArgumentError(
        absl::StrCat(source, ":", line, ":", column, ": malformed JSON: ", why));
  }
}

absl::StatusOr<nlohmann::json> ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open file"));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return absl::DataLossError(absl::StrCat(path, ": read failed"));
  return ParseJson(text.str(), path);
}

}  // namespace visim
