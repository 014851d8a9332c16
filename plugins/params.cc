#include "plugins/params.h"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace visim {
namespace {

std::string FormatNumber(double v) { return absl::StrCat(v); }

}  // namespace

std::string ResolveInputPath(const std::string& path, const std::string& folder) {
  if (path.empty() || folder.empty() || path[0] == '/') return path;
  return std::filesystem::absolute(std::filesystem::path(folder) / path)
      .lexically_normal()
      .string();
}

void CheckNumberBounds(double value, const Field& field, const std::string& path,
                       ConfigErrors* errors) {
  if (!std::isfinite(value)) {
    errors->Add(path, "value must be finite");
    return;
  }
  if (field.min.has_value()) {
    const bool bad = field.min_exclusive ? !(value > *field.min) : !(value >= *field.min);
    if (bad) {
      errors->Add(path, absl::StrCat(FormatNumber(value), " is out of range: must be ",
                                     field.min_exclusive ? "> " : ">= ", FormatNumber(*field.min)));
      return;
    }
  }
  if (field.max.has_value()) {
    const bool bad = field.max_exclusive ? !(value < *field.max) : !(value <= *field.max);
    if (bad) {
      errors->Add(path, absl::StrCat(FormatNumber(value), " is out of range: must be ",
                                     field.max_exclusive ? "< " : "<= ", FormatNumber(*field.max)));
      return;
    }
  }
  if (!field.values.empty() &&
      std::find(field.values.begin(), field.values.end(), value) == field.values.end()) {
    std::vector<std::string> allowed;
    for (double v : field.values) allowed.push_back(FormatNumber(v));
    errors->Add(
        path, absl::StrCat(FormatNumber(value), " is not one of: ", absl::StrJoin(allowed, ", ")));
  }
}

void CheckSizeBounds(size_t size, const Field& field, const std::string& path,
                     ConfigErrors* errors) {
  if (field.min_size.has_value() && field.max_size.has_value() &&
      *field.min_size == *field.max_size && size != *field.min_size) {
    errors->Add(path, absl::StrCat("expected ", *field.min_size, " elements, got ", size));
    return;
  }
  if (field.min_size.has_value() && size < *field.min_size) {
    errors->Add(path, absl::StrCat("expected at least ", *field.min_size, " elements, got ", size));
  }
  if (field.max_size.has_value() && size > *field.max_size) {
    errors->Add(path, absl::StrCat("expected at most ", *field.max_size, " elements, got ", size));
  }
}

std::string JsonTypeName(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return "an array";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float:
      return "a number";
    default:
      return "an unsupported value";
  }
}

}  // namespace visim
