#ifndef VISIM_BASE_JSON_FILE_H_
#define VISIM_BASE_JSON_FILE_H_

#include <string>

#include "absl/status/statusor.h"
#include "nlohmann/json.hpp"

namespace visim {

// Deepest nesting of objects and arrays a JSON input may have; deeper input is refused before
// any code walks it recursively.
inline constexpr size_t kMaxJsonDepth = 256;

// Parses JSON text (comments allowed). Every problem is an InvalidArgument naming `source`, the
// line and the column: a syntax error, nesting deeper than kMaxJsonDepth, a key given twice in
// one object (both places are named), a number beyond the range of a double.
absl::StatusOr<nlohmann::json> ParseJson(const std::string& text, const std::string& source);

// Reads and parses a JSON file; NotFound if it cannot be opened, InvalidArgument for a folder.
absl::StatusOr<nlohmann::json> ReadJsonFile(const std::string& path);

}  // namespace visim

#endif  // VISIM_BASE_JSON_FILE_H_
