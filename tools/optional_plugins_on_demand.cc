// Linked into //tools:simulate only: registers optional_plugins.so (//sim:optional_builtin_plugins
// as a shared library) to be loaded when a scene names one of its plugins (plugins/catalog.h).
// A binary that links those plugins itself must not link this.

#include <unistd.h>

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "plugins/catalog.h"
#include "tools/cli.h"

namespace visim {
namespace {

constexpr char kLibrary[] = "optional_plugins.so";

bool Readable(const std::string& path) { return access(path.c_str(), R_OK) == 0; }

// Next to the binary (bazel-bin/tools/ holds both), else in its runfiles (`bazel run`, tests).
absl::StatusOr<std::string> LocateOptionalPlugins() {
  std::string exe(4096, '\0');
  const ssize_t n = readlink("/proc/self/exe", exe.data(), exe.size() - 1);
  if (n <= 0) return absl::NotFoundError("cannot read /proc/self/exe to find the binary");
  exe.resize(static_cast<size_t>(n));
  const std::string beside = absl::StrCat(exe.substr(0, exe.find_last_of('/') + 1), kLibrary);
  if (Readable(beside)) return beside;
  absl::StatusOr<std::string> in_runfiles =
      cli::FindRunfile(exe.c_str(), absl::StrCat("tools/", kLibrary));
  if (in_runfiles.ok()) return in_runfiles;
  return absl::NotFoundError(absl::StrCat(
      kLibrary, " is neither beside ", exe,
      " nor in its runfiles (it holds the renderer, the worlds and the image and ROS bag "
      "outputs; build //tools:simulate, which brings it, or copy it beside the binary)"));
}

[[maybe_unused]] const bool registered = [] {
  AddOnDemandPluginLibrary(kLibrary, LocateOptionalPlugins);
  return true;
}();

}  // namespace
}  // namespace visim
