#ifndef VISIM_SIM_OUTPUTS_SENSOR_YAML_H_
#define VISIM_SIM_OUTPUTS_SENSOR_YAML_H_

// YAML text of the calibration files visim writes: EuRoC `sensor.yaml` and Kalibr's `imu.yaml`
// and `camchain-imucam.yaml`. Numbers are written shortest-round-trip.

#include <string>

#include "imu/imu.h"
#include "nlohmann/json.hpp"

namespace visim {

// EuRoC mav0/imu0/sensor.yaml: noise densities from the IMU's noise chains.
std::string ImuSensorYaml(const ImuParams& imu);

// EuRoC mav0/cam<i>/sensor.yaml for one camera's calibration JSON (CameraParams as JSON).
std::string CameraSensorYaml(const nlohmann::json& camera);

// Kalibr imu.yaml for `calibration["imu"]` (the IMU params as JSON).
std::string KalibrImuYaml(const nlohmann::json& imu);

// Kalibr camchain-imucam.yaml for `calibration["cameras"]` (the rig's camera configs as JSON).
std::string KalibrCamchainYaml(const nlohmann::json& cameras);

// The noise densities of a chain as Kalibr names them ({"noise_density": x, "random_walk": y});
// 0 where the chain has no such process.
nlohmann::json ChainDensities(const nlohmann::json& chain);

}  // namespace visim

#endif  // VISIM_SIM_OUTPUTS_SENSOR_YAML_H_
