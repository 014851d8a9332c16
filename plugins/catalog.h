#ifndef VISIM_PLUGINS_CATALOG_H_
#define VISIM_PLUGINS_CATALOG_H_

#include <functional>
#include <string>
#include <vector>

#include "nlohmann/json.hpp"

namespace visim {

// What `--list_plugins` shows of one plugin.
struct PluginInfo {
  std::string name;
  std::string description;
  nlohmann::json default_config;  // includes "type"
};

// A plugin category as seen by tools: its name and a way to list its plugins.
struct CategoryInfo {
  std::string name;
  std::string description;
  std::function<std::vector<PluginInfo>()> list;  // sorted by name
};

// Every category whose registry exists in this binary (every registry announces itself here when
// first used, which static registration does), sorted by name.
std::vector<CategoryInfo> AllCategories();

// Called by each Registry<I> once; not for direct use.
void AnnounceCategory(CategoryInfo info);

// Human-readable listing of every category and plugin with its default config.
std::string DescribeAllPlugins();

}  // namespace visim

#endif  // VISIM_PLUGINS_CATALOG_H_
