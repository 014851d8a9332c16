#include "base/json_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/echo.h"
#include "base/input_file.h"

namespace visim {
namespace {

// 1-based line and column of the byte at `offset`.
struct TextPosition {
  size_t line = 1;
  size_t column = 1;
};

TextPosition PositionOf(const std::string& text, size_t offset) {
  TextPosition position;
  const size_t end = std::min(offset, text.size());
  for (size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++position.line;
      position.column = 1;
    } else {
      ++position.column;
    }
  }
  return position;
}

std::string Where(const std::string& source, const std::string& text, size_t offset) {
  const TextPosition p = PositionOf(text, offset);
  return absl::StrCat(source, ":", p.line, ":", p.column);
}

// One open object or array while scanning: objects remember where each key was seen.
struct OpenContainer {
  bool is_object = false;
  std::map<std::string, size_t> key_offsets;
};

// Decodes a key's raw text between the quotes; escapes go through the JSON library itself so
// "\u0061" and "a" compare equal, as they do once parsed.
std::string DecodeKey(const std::string& raw) {
  if (raw.find('\\') == std::string::npos) return raw;
  try {
    return nlohmann::json::parse("\"" + raw + "\"").get<std::string>();
  } catch (const nlohmann::json::exception&) {
    return raw;  // the parser reports the bad escape with its position
  }
}

// Checks what nlohmann's parser accepts silently or cannot survive: nesting deeper than
// kMaxJsonDepth (code that walks a value recursively would overflow the stack), duplicate keys
// in one object (the parser keeps the last), and numbers beyond the double range (the parser
// throws without a position). One pass over the text, without recursion, so it is safe on any
// input; syntax errors are left to the parser, which names them precisely.
absl::Status ScanJsonText(const std::string& text, const std::string& source) {
  std::vector<OpenContainer> open;
  const size_t n = text.size();
  size_t i = 0;
  while (i < n) {
    const char c = text[i];
    if (c == '/' && i + 1 < n && text[i + 1] == '/') {
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      const size_t end = text.find("*/", i + 2);
      i = end == std::string::npos ? n : end + 2;
      continue;
    }
    if (c == '"') {
      const size_t start = i;
      ++i;
      while (i < n && text[i] != '"') i += text[i] == '\\' ? 2 : 1;
      const size_t end = std::min(i, n);
      ++i;
      if (open.empty() || !open.back().is_object) continue;
      // A string is a key when a ':' follows it (whitespace and comments aside).
      size_t j = i;
      while (j < n && (text[j] == ' ' || text[j] == '\t' || text[j] == '\n' || text[j] == '\r')) {
        ++j;
      }
      if (j >= n || text[j] != ':') continue;
      const std::string key = DecodeKey(text.substr(start + 1, end - start - 1));
      auto [it, inserted] = open.back().key_offsets.emplace(key, start);
      if (!inserted) {
        return absl::InvalidArgumentError(
            absl::StrCat(Where(source, text, start), ": duplicate key \"", EchoValue(key),
                         "\" (first at ", Where(source, text, it->second), ")"));
      }
      continue;
    }
    if (c == '{' || c == '[') {
      if (open.size() >= kMaxJsonDepth) {
        return absl::InvalidArgumentError(absl::StrCat(
            Where(source, text, i), ": JSON nested deeper than ", kMaxJsonDepth, " levels"));
      }
      open.push_back(OpenContainer{c == '{', {}});
      ++i;
      continue;
    }
    if (c == '}' || c == ']') {
      if (!open.empty()) open.pop_back();
      ++i;
      continue;
    }
    if (c == '-' || (c >= '0' && c <= '9')) {
      const size_t start = i;
      while (i < n && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '-' ||
                       text[i] == '+' || text[i] == '.' || text[i] == 'e' || text[i] == 'E')) {
        ++i;
      }
      const std::string token = text.substr(start, i - start);
      errno = 0;
      const double value = std::strtod(token.c_str(), nullptr);
      if (errno == ERANGE && std::isinf(value)) {
        return absl::InvalidArgumentError(absl::StrCat(Where(source, text, start), ": number ",
                                                       EchoValue(token),
                                                       " is beyond the range of a double"));
      }
      continue;
    }
    ++i;
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<nlohmann::json> ParseJson(const std::string& text, const std::string& source) {
  const absl::Status scanned = ScanJsonText(text, source);
  if (!scanned.ok()) return scanned;
  try {
    return nlohmann::json::parse(text, /*cb=*/nullptr, /*allow_exceptions=*/true,
                                 /*ignore_comments=*/true);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann reports the offset one past the bad byte.
    const std::string where = Where(source, text, e.byte == 0 ? 0 : e.byte - 1);
    // e.what() is "[json.exception.parse_error.101] parse error at line L, column C: why".
    std::string why = e.what();
    const size_t colon = why.find(": ");
    if (colon != std::string::npos) why = why.substr(colon + 2);
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": malformed JSON: ", EchoValue(why, kMaxEchoedMessage)));
  } catch (const nlohmann::json::exception& e) {
    // Any other library error (the scan above should have caught it first) still names the
    // file rather than aborting the tool.
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": malformed JSON: ", EchoValue(e.what(), kMaxEchoedMessage)));
  }
}

absl::StatusOr<nlohmann::json> ReadJsonFile(const std::string& path) {
  const absl::StatusOr<std::string> text = ReadWholeFile(path);
  if (!text.ok()) return text.status();
  return ParseJson(*text, path);
}

}  // namespace visim
