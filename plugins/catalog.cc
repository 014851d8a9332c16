#include "plugins/catalog.h"

#include <algorithm>
#include <map>

#include "absl/strings/str_cat.h"

namespace visim {
namespace {

// Never destroyed, so registrations from static initialisers and lookups from static
// destructors are both safe.
std::map<std::string, CategoryInfo>& Categories() {
  static auto* categories = new std::map<std::string, CategoryInfo>();
  return *categories;
}

}  // namespace

void AnnounceCategory(CategoryInfo info) {
  std::string name = info.name;
  Categories().emplace(std::move(name), std::move(info));
}

std::vector<CategoryInfo> AllCategories() {
  std::vector<CategoryInfo> out;
  for (const auto& [name, info] : Categories()) out.push_back(info);
  return out;
}

std::string DescribeAllPlugins() {
  std::string out;
  for (const CategoryInfo& category : AllCategories()) {
    absl::StrAppend(&out, category.name, " -- ", category.description, "\n");
    for (const PluginInfo& plugin : category.list()) {
      absl::StrAppend(&out, "  ", plugin.name, ": ", plugin.description, "\n",
                      "    default: ", plugin.default_config.dump(), "\n");
    }
  }
  return out;
}

}  // namespace visim
