#include "plugins/config_errors.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace visim {

void ConfigErrors::Add(absl::string_view path, absl::string_view message) {
  entries_.push_back(Entry{std::string(path), std::string(message)});
}

absl::Status ConfigErrors::ToStatus(absl::string_view context, const PathLocator& locate) const {
  if (entries_.empty()) return absl::OkStatus();
  std::string text =
      absl::StrCat(context, ": ", entries_.size(), entries_.size() == 1 ? " error" : " errors");
  for (const Entry& entry : entries_) {
    absl::StrAppend(&text, "\n  ", DisplayPath(entry.path), ": ", entry.message);
    const std::string where = locate ? locate(entry.path) : "";
    if (!where.empty()) absl::StrAppend(&text, " (", where, ")");
  }
  return absl::InvalidArgumentError(text);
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

absl::Status WithPathPrefix(absl::string_view path, const absl::Status& status,
                            absl::string_view what) {
  if (status.ok() || path.empty() || absl::StartsWith(status.message(), path)) return status;
  const std::string named = what.empty() ? std::string(path) : absl::StrCat(path, " (", what, ")");
  return absl::Status(status.code(), absl::StrCat(named, ": ", status.message()));
}

}  // namespace visim
