#ifndef VISIM_SIM_SCENE_H_
#define VISIM_SIM_SCENE_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "nlohmann/json.hpp"
#include "plugins/registry.h"
#include "trajectory/trajectory.h"

namespace visim {

// OpenVINS's three seeds; Monte Carlo run k derives its seeds from these and k.
struct SceneSeeds {
  uint64_t state_init = 0;
  uint64_t perturb = 0;
  uint64_t measurements = 0;
  template <typename V>
  void Fields(V& v) {
    v("state_init", state_init, Field().Doc("seed of the initial-state draws"));
    v("perturb", perturb, Field().Doc("seed of the calibration perturbation"));
    v("measurements", measurements, Field().Doc("seed of every measurement noise stream"));
  }
};

// The whole scene a simulation runs: read strictly from JSON (see README, "Writing a scene").
struct SceneParams {
  std::string name = "scene";
  PluginSpec<Trajectory> trajectory;
  SceneSeeds seeds;

  template <typename V>
  void Fields(V& v) {
    v("name", name, Field().Doc("free text used in summaries"));
    v("trajectory", trajectory, Field().Required());
    v("seeds", seeds);
  }
};

// Reads a scene, reporting every problem at once (InvalidArgument naming `source` and the JSON
// paths). Relative file names inside it are resolved against `base_dir` first.
absl::StatusOr<SceneParams> ReadScene(const nlohmann::json& scene, const std::string& source,
                                      const std::string& base_dir);

// Turns a relative file entry (`"file": "x.txt"`) of every object into `base_dir/x.txt`, so a
// scene is independent of the directory a tool runs from.
nlohmann::json ResolveRelativeFiles(const nlohmann::json& scene, const std::string& base_dir);

}  // namespace visim

#endif  // VISIM_SIM_SCENE_H_
