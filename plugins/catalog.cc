#include "plugins/catalog.h"

#include <algorithm>
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "plugins/plugin_library.h"

namespace visim {
namespace {

// Never destroyed, so registrations from static initialisers and lookups from static
// destructors are both safe.
std::map<std::string, CategoryInfo>& Categories() {
  static auto* categories = new std::map<std::string, CategoryInfo>();
  return *categories;
}

struct OnDemandLibrary {
  std::string name;
  std::function<absl::StatusOr<std::string>()> locate;
  bool tried = false;
};

std::vector<OnDemandLibrary>& OnDemandLibraries() {
  static auto* libraries = new std::vector<OnDemandLibrary>();
  return *libraries;
}

std::vector<std::string>& OnDemandErrors() {
  static auto* errors = new std::vector<std::string>();
  return *errors;
}

}  // namespace

void AddOnDemandPluginLibrary(std::string name,
                              std::function<absl::StatusOr<std::string>()> locate) {
  OnDemandLibraries().push_back(OnDemandLibrary{std::move(name), std::move(locate)});
}

bool LoadOnDemandPluginLibraries() {
  bool loaded = false;
  // By index: a library's static initialisers may add another on-demand library.
  for (size_t i = 0; i < OnDemandLibraries().size(); ++i) {
    if (OnDemandLibraries()[i].tried) continue;
    OnDemandLibraries()[i].tried = true;
    const std::string name = OnDemandLibraries()[i].name;
    absl::StatusOr<std::string> path = OnDemandLibraries()[i].locate();
    absl::Status status = path.ok() ? LoadPluginLibrary(*path) : path.status();
    if (status.ok()) {
      loaded = true;
    } else {
      OnDemandErrors().push_back(
          absl::StrCat("plugin library ", name, " did not load: ", status.message()));
    }
  }
  return loaded;
}

std::string OnDemandPluginLibraryErrors() { return absl::StrJoin(OnDemandErrors(), "; "); }

absl::Status LoadUserPluginLibrary(const std::string& path) {
  LoadOnDemandPluginLibraries();  // one that fails says why when a scene names its plugins
  return LoadPluginLibrary(path);
}

void AnnounceCategory(CategoryInfo info) {
  std::string name = info.name;
  Categories().emplace(std::move(name), std::move(info));
}

std::vector<CategoryInfo> AllCategories() {
  LoadOnDemandPluginLibraries();  // a listing shows every plugin the binary can use
  std::vector<CategoryInfo> out;
  for (const auto& [name, info] : Categories()) out.push_back(info);
  return out;
}

std::string DescribeAllPlugins() {
  std::string out;
  LoadOnDemandPluginLibraries();  // so that a failure is reported first
  if (const std::string errors = OnDemandPluginLibraryErrors(); !errors.empty()) {
    absl::StrAppend(&out, "(not listed: ", errors, ")\n");
  }
  for (const CategoryInfo& category : AllCategories()) {
    absl::StrAppend(&out, category.name, " -- ", category.description, "\n");
    for (const PluginInfo& plugin : category.list()) {
      absl::StrAppend(&out, "  ", plugin.name, ": ", plugin.description, "\n");
      for (const auto& [key, doc] : plugin.field_docs) {
        absl::StrAppend(&out, "    ", key, ": ", doc, "\n");
      }
      absl::StrAppend(&out, "    default: ", plugin.default_config.dump(), "\n");
    }
  }
  return out;
}

}  // namespace visim
