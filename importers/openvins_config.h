#ifndef VISIM_IMPORTERS_OPENVINS_CONFIG_H_
#define VISIM_IMPORTERS_OPENVINS_CONFIG_H_

// Reads an OpenVINS estimator config (YAML, with or without OpenCV's "%YAML:1.0" first line) with
// the two Kalibr chain files it names (`relative_config_imu`, `relative_config_imucam`), keeping
// what a simulation needs.

#include <map>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"

namespace visim {

struct OpenVinsCamera {
  std::string name;                                      // cam0, cam1, ...
  std::string distortion_model;                          // radtan | equidistant
  Eigen::Vector4d intrinsics = Eigen::Vector4d::Zero();  // fu, fv, cu, cv
  std::vector<double> distortion;
  int width = 0;
  int height = 0;
  Eigen::Matrix4d T_imu_cam = Eigen::Matrix4d::Identity();  // from T_imu_cam or Kalibr's T_cam_imu
  double timeshift_cam_imu = 0.0;  // Kalibr's; OpenVINS reads it as calib_camimu_dt
};

struct OpenVinsImu {
  double gyroscope_noise_density = 0.0;
  double gyroscope_random_walk = 0.0;
  double accelerometer_noise_density = 0.0;
  double accelerometer_random_walk = 0.0;
  std::string model = "kalibr";  // kalibr | rpng
  Eigen::Matrix3d Tw = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d Ta = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_IMUtoGYRO = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_IMUtoACC = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d Tg = Eigen::Matrix3d::Zero();
};

struct OpenVinsConfig {
  std::string source;  // the estimator config's path
  double gravity_mag = 9.81;
  bool use_stereo = true;
  int max_cameras = 1;
  int num_pts = 200;
  double up_msckf_sigma_px = 1.0;  // the pixel noise the estimator assumes, and the simulator adds
  // Simulation keys (OpenVINS's defaults where a key is absent).
  int sim_seed_state_init = 0;
  int sim_seed_preturb = 0;
  int sim_seed_measurements = 0;
  bool sim_do_perturbation = false;
  std::string sim_traj_path;
  double sim_distance_threshold = 1.2;
  double sim_freq_cam = 10.0;
  double sim_freq_imu = 400.0;
  double sim_min_feature_gen_dist = 5.0;
  double sim_max_feature_gen_dist = 10.0;
  OpenVinsImu imu;
  std::vector<OpenVinsCamera> cameras;  // the first max_cameras of the chain
  // Where each key read was given, "file:line" by the key as errors name it ("sim_freq_imu",
  // "imu0.gyroscope_noise_density", "cam0.intrinsics"), so that a value the scene refuses can be
  // traced to its line (ImportedFrom in openvins_scene.h).
  std::map<std::string, std::string> lines;
};

// Errors name the file, the line and the key. NotFound when a file cannot be opened.
absl::StatusOr<OpenVinsConfig> ReadOpenVinsConfig(const std::string& estimator_config_path);

}  // namespace visim

#endif  // VISIM_IMPORTERS_OPENVINS_CONFIG_H_
