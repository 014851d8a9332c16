#include "plugins/plugin_library.h"

#include <dlfcn.h>

#include "absl/strings/str_cat.h"

namespace visim {

absl::Status LoadPluginLibrary(const std::string& path) {
  // RTLD_NOW reports a missing symbol here rather than mid-run.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (handle == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": cannot load plugin library: ", dlerror()));
  }
  return absl::OkStatus();
}

}  // namespace visim
