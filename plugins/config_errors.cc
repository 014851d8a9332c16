#include "plugins/config_errors.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace visim {

void ConfigErrors::Add(absl::string_view path, absl::string_view message) {
  entries_.push_back(absl::StrCat(DisplayPath(path), ": ", message));
}

absl::Status ConfigErrors::ToStatus(absl::string_view context) const {
  if (entries_.empty()) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(context, ": ", entries_.size(),
                                                 entries_.size() == 1 ? " error" : " errors",
                                                 "\n  ", absl::StrJoin(entries_, "\n  ")));
}

std::string JoinPath(absl::string_view parent, absl::string_view key) {
  if (parent.empty()) return std::string(key);
  return absl::StrCat(parent, ".", key);
}

std::string IndexPath(absl::string_view parent, size_t index) {
  return absl::StrCat(parent, "[", index, "]");
}

std::string DisplayPath(absl::string_view path) {
  return path.empty() ? std::string("(root)") : std::string(path);
}

}  // namespace visim
