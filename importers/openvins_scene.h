#ifndef VISIM_IMPORTERS_OPENVINS_SCENE_H_
#define VISIM_IMPORTERS_OPENVINS_SCENE_H_

#include <string>

#include "importers/openvins_config.h"
#include "nlohmann/json.hpp"

namespace visim {

// The visim scene that simulates what an OpenVINS config describes: its sim_* keys (rates,
// seeds, start distance, feature depths, perturbation), the Kalibr IMU noise and intrinsics, and
// the first max_cameras cameras. `trajectory_file` replaces sim_traj_path when not empty
// (OpenVINS's path is relative to a catkin workspace).
nlohmann::json SceneFromOpenVins(const OpenVinsConfig& config, const std::string& name,
                                 const std::string& trajectory_file);

}  // namespace visim

#endif  // VISIM_IMPORTERS_OPENVINS_SCENE_H_
