#include "plugins/plugin_library.h"

#include <dlfcn.h>

#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace visim {
namespace {

// Never destroyed: registrations may run from any static initialiser.
std::string& LoadingPath() {
  static auto* path = new std::string();
  return *path;
}

std::vector<std::string>& LoadErrors() {
  static auto* errors = new std::vector<std::string>();
  return *errors;
}

}  // namespace

absl::Status LoadPluginLibrary(const std::string& path) {
  // A library's initialisers may load another library; that one's errors are its own.
  const std::string outer_path = std::exchange(LoadingPath(), path);
  std::vector<std::string> outer_errors = std::exchange(LoadErrors(), {});
  // RTLD_NOW reports a missing symbol here rather than mid-run.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  const std::vector<std::string> errors = std::exchange(LoadErrors(), std::move(outer_errors));
  LoadingPath() = outer_path;
  if (handle == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": cannot load plugin library: ", dlerror()));
  }
  if (!errors.empty()) return absl::InvalidArgumentError(absl::StrJoin(errors, "; "));
  return absl::OkStatus();
}

const std::string& PluginLibraryBeingLoaded() { return LoadingPath(); }

void AddPluginLibraryError(std::string message) { LoadErrors().push_back(std::move(message)); }

}  // namespace visim
