#ifndef VISIM_PLUGINS_PLUGIN_LIBRARY_H_
#define VISIM_PLUGINS_PLUGIN_LIBRARY_H_

#include <string>

#include "absl/status/status.h"

namespace visim {

// Loads a shared object whose static initialisers register plugins (`--plugin=lib.so`). The
// host binary must export its symbols (`-rdynamic`, as `visim_simulator` binaries do) so the
// library's registrations land in the host's registries. The library stays loaded. A plugin it
// could not register (a name the category already has) is an InvalidArgument naming the library
// and the plugin; its other plugins are registered.
absl::Status LoadPluginLibrary(const std::string& path);

// For the registries: the path of the library whose static initialisers are running inside
// LoadPluginLibrary, or "" (the plugins linked into the binary).
const std::string& PluginLibraryBeingLoaded();
// For the registries: a plugin of PluginLibraryBeingLoaded() could not be registered, for
// LoadPluginLibrary to return instead of the process stopping in a static initialiser.
void AddPluginLibraryError(std::string message);

}  // namespace visim

#endif  // VISIM_PLUGINS_PLUGIN_LIBRARY_H_
