#ifndef VISIM_BASE_JSON_FILE_H_
#define VISIM_BASE_JSON_FILE_H_

#include <string>

#include "absl/status/statusor.h"
#include "nlohmann/json.hpp"

namespace visim {

// Parses JSON text (comments allowed). A syntax error names `source`, the line and the column.
absl::StatusOr<nlohmann::json> ParseJson(const std::string& text, const std::string& source);

// Reads and parses a JSON file; NotFound if it cannot be opened.
absl::StatusOr<nlohmann::json> ReadJsonFile(const std::string& path);

}  // namespace visim

#endif  // VISIM_BASE_JSON_FILE_H_
