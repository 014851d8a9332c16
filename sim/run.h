#ifndef VISIM_SIM_RUN_H_
#define VISIM_SIM_RUN_H_

#include <string>

#include "absl/status/statusor.h"
#include "nlohmann/json.hpp"
#include "sim/scene.h"

namespace visim {

struct RunOptions {
  std::string out_dir;    // replaced as a whole on success; empty writes nothing
  bool progress = false;  // progress bar on stderr when it is a terminal
};

struct RunSummary {
  nlohmann::json json;    // also written as summary.json
  std::string one_line;   // for the terminal
};

// Builds the scene's components and runs it, writing the outputs into options.out_dir.
absl::StatusOr<RunSummary> RunScene(const SceneParams& scene, const RunOptions& options);

}  // namespace visim

#endif  // VISIM_SIM_RUN_H_
