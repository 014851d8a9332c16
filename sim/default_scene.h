#ifndef VISIM_SIM_DEFAULT_SCENE_H_
#define VISIM_SIM_DEFAULT_SCENE_H_

namespace visim {

// The scene `simulate` runs without --config: an analytic trajectory, so it needs no file.
const char* DefaultSceneJson();

}  // namespace visim

#endif  // VISIM_SIM_DEFAULT_SCENE_H_
