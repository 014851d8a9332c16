#include "importers/openvins_scene.h"

namespace visim {
namespace {

template <int R, int C>
nlohmann::json Rows(const Eigen::Matrix<double, R, C>& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < R; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < C; ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json Camera(const OpenVinsCamera& cam, double pixel_sigma) {
  nlohmann::json model = {
      {"type", cam.distortion_model == "equidistant" ? "equidistant" : "pinhole_radtan"},
      {"width", cam.width},
      {"height", cam.height},
      {"fx", cam.intrinsics[0]},
      {"fy", cam.intrinsics[1]},
      {"cx", cam.intrinsics[2]},
      {"cy", cam.intrinsics[3]},
      {"distortion", cam.distortion}};
  return {{"name", cam.name},
          {"model", model},
          {"T_IC", Rows(cam.T_imu_cam)},
          {"time_offset_s", cam.timeshift_cam_imu},
          {"pixel_noise_sigma", pixel_sigma}};
}

}  // namespace

nlohmann::json SceneFromOpenVins(const OpenVinsConfig& config, const std::string& name,
                                 const std::string& trajectory_file) {
  const OpenVinsImu& imu = config.imu;
  nlohmann::json scene;
  scene["name"] = name;
  scene["trajectory"] = {
      {"type", "bspline_se3"},
      {"file", trajectory_file.empty() ? config.sim_traj_path : trajectory_file}};
  scene["imu"] = {{"rate_hz", config.sim_freq_imu},
                  {"gravity", config.gravity_mag},
                  {"intrinsics",
                   {{"model", imu.model},
                    {"Tw", Rows(imu.Tw)},
                    {"Ta", Rows(imu.Ta)},
                    {"R_IMUtoGYRO", Rows(imu.R_IMUtoGYRO)},
                    {"R_IMUtoACC", Rows(imu.R_IMUtoACC)},
                    {"Tg", Rows(imu.Tg)}}},
                  {"gyro_noise",
                   {{{"type", "openvins"},
                     {"gyroscope_noise_density", imu.gyroscope_noise_density},
                     {"gyroscope_random_walk", imu.gyroscope_random_walk}}}},
                  {"accel_noise",
                   {{{"type", "openvins"},
                     {"accelerometer_noise_density", imu.accelerometer_noise_density},
                     {"accelerometer_random_walk", imu.accelerometer_random_walk}}}}};
  nlohmann::json cameras = nlohmann::json::array();
  for (const OpenVinsCamera& cam : config.cameras) {
    cameras.push_back(Camera(cam, config.up_msckf_sigma_px));
  }
  scene["cameras"] = {{"cameras", cameras},
                      {"use_stereo", config.use_stereo},
                      {"num_pts", config.num_pts},
                      {"max_depth", config.sim_max_feature_gen_dist}};
  scene["camera_rate_hz"] = config.sim_freq_cam;
  scene["feature_map"] = {{"type", "random_rays"},
                          {"num_pts", config.num_pts},
                          {"min_depth", config.sim_min_feature_gen_dist},
                          {"max_depth", config.sim_max_feature_gen_dist}};
  scene["seeds"] = {{"state_init", config.sim_seed_state_init},
                    {"perturb", config.sim_seed_preturb},
                    {"measurements", config.sim_seed_measurements}};
  scene["start_distance_m"] = config.sim_distance_threshold;
  scene["perturbation"] = {{"enabled", config.sim_do_perturbation}};
  return scene;
}

}  // namespace visim
