#ifndef VISIM_PLUGINS_PLUGIN_LIBRARY_H_
#define VISIM_PLUGINS_PLUGIN_LIBRARY_H_

#include <string>

#include "absl/status/status.h"

namespace visim {

// Loads a shared object whose static initialisers register plugins (`--plugin=lib.so`). The
// host binary must export its symbols (`-rdynamic`, as `visim_simulator` binaries do) so the
// library's registrations land in the host's registries. The library stays loaded.
absl::Status LoadPluginLibrary(const std::string& path);

}  // namespace visim

#endif  // VISIM_PLUGINS_PLUGIN_LIBRARY_H_
