#ifndef VISIM_PLUGINS_CATALOG_H_
#define VISIM_PLUGINS_CATALOG_H_

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "nlohmann/json.hpp"

namespace visim {

// What `--list_plugins` shows of one plugin.
struct PluginInfo {
  std::string name;
  std::string description;
  nlohmann::json default_config;  // includes "type"
  // (key, text) of each documented parameter, in declaration order.
  std::vector<std::pair<std::string, std::string>> field_docs;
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

// On-demand plugin libraries: plugins a binary keeps in a shared library that it loads only when
// a config names a plugin the binary does not have, or when every plugin is listed.
// //tools:simulate keeps the renderer, the worlds and the image and ROS bag outputs there, so a
// scene without them never loads Embree, OpenCV or the ROS libraries (start-up and memory).
// `locate` finds the library's path when it is first needed. A binary must not link a plugin
// that such a library also holds: the library would then fail to load, naming the plugin.
void AddOnDemandPluginLibrary(std::string name,
                              std::function<absl::StatusOr<std::string>()> locate);
// Loads every on-demand library not tried yet (registries call this before they report an
// unknown plugin): true if one was loaded now, so a second lookup may succeed. Not thread-safe,
// as config resolution is not: call it from one thread.
bool LoadOnDemandPluginLibraries();
// Why an on-demand library failed to load (empty if none did), for the unknown-plugin message.
std::string OnDemandPluginLibraryErrors();
// Loads a user's plugin library (`--plugin=lib.so`, plugin_library.h) after the on-demand ones,
// so that a plugin it names like one of theirs is refused now, naming both libraries, rather
// than when a later scene or listing loads them (and a scene would otherwise get the user's
// plugin under that name or the on-demand one depending on what else it names).
absl::Status LoadUserPluginLibrary(const std::string& path);

}  // namespace visim

#endif  // VISIM_PLUGINS_CATALOG_H_
