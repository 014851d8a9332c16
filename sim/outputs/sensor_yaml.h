#ifndef VISIM_SIM_OUTPUTS_SENSOR_YAML_H_
#define VISIM_SIM_OUTPUTS_SENSOR_YAML_H_

// YAML text of the calibration files visim writes, each in the layout of the tool that reads it:
// EuRoC `sensor.yaml`, Kalibr's `imu.yaml` and `camchain-imucam.yaml`, and OpenVINS's
// `kalibr_imu_chain.yaml` and `kalibr_imucam_chain.yaml`. Every file starts with `%YAML 1.1`
// and `---`, a header that PyYAML (both its Python and its libyaml loader, which rejects 1.0) and
// OpenCV's FileStorage (any `%YAML 1.x`) read. Numbers are written shortest-round-trip, with a
// point before any exponent (YAML 1.1's float needs one). A camera's lens names itself
// (CameraModel::names()); a lens without the name a format needs is an error, never written as
// another model.

#include <string>

#include "absl/status/statusor.h"
#include "imu/imu.h"
#include "nlohmann/json.hpp"

namespace visim {

// The first lines of every YAML file visim writes.
inline constexpr char kYamlHeader[] = "%YAML 1.1\n---\n";

// EuRoC mav0/imu0/sensor.yaml: noise densities from the IMU's noise chains.
std::string ImuSensorYaml(const ImuParams& imu);

// EuRoC mav0/cam<i>/sensor.yaml for one camera's calibration JSON (CameraParams as JSON), the
// scene's camera `index` (errors name it).
absl::StatusOr<std::string> CameraSensorYaml(const nlohmann::json& camera, size_t index);

// Kalibr's imu.yaml (noise densities at the top level) for `calibration["imu"]`.
std::string KalibrImuYaml(const nlohmann::json& imu);

// Kalibr's camchain-imucam.yaml for `calibration["cameras"]`: T_cam_imu (IMU to camera),
// T_cn_cnm1 for every camera after the first, cam_overlaps, Kalibr's lens names.
absl::StatusOr<std::string> KalibrCamchainYaml(const nlohmann::json& cameras);

// OpenVINS's kalibr_imu_chain.yaml (imu0 with noise, IMU intrinsics and Tg) for
// `calibration["imu"]`.
std::string OpenVinsImuChainYaml(const nlohmann::json& imu);

// OpenVINS's kalibr_imucam_chain.yaml (T_imu_cam, OpenVINS's distortion names, always four
// coefficients). FailedPrecondition when a lens has no OpenVINS model.
absl::StatusOr<std::string> OpenVinsImucamChainYaml(const nlohmann::json& cameras);

}  // namespace visim

#endif  // VISIM_SIM_OUTPUTS_SENSOR_YAML_H_
