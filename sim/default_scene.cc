#include "sim/default_scene.h"

namespace visim {

const char* DefaultSceneJson() {
  return R"json({
  "name": "default",
  "trajectory": {"type": "lissajous"},
  "seeds": {"state_init": 0, "perturb": 0, "measurements": 0}
})json";
}

}  // namespace visim
