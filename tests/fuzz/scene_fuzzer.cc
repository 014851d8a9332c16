// libFuzzer target: the scene reader (every section, every registered plugin's fields, input-path
// resolution, the resolved config written back) must return a Status for any JSON text, never
// crash, hang, allocate without bound or read out of bounds.

#include <cstddef>
#include <cstdint>
#include <string>

#include "base/json_file.h"
#include "sim/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto parsed = visim::ParseJson(text, "fuzz.json");
  if (!parsed.ok()) return 0;
  // Relative input paths resolve below a folder that does not exist, so no input is ever read
  // from wherever the fuzzer runs.
  const auto resolved = visim::ResolveSceneInputs(*parsed, "fuzz.json", "/nonexistent-fuzz-dir");
  if (resolved.ok()) (void)resolved->dump();
  return 0;
}
