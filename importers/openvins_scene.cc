#include "importers/openvins_scene.h"

#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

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

// `time_offset_s` is cam0's timeshift_cam_imu for every camera: OpenVINS reads that one alone
// (its calib_camimu_dt) and uses it for all.
nlohmann::json Camera(const OpenVinsCamera& cam, double pixel_sigma, double time_offset_s) {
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
          {"time_offset_s", time_offset_s},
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
    cameras.push_back(
        Camera(cam, config.up_msckf_sigma_px, config.cameras.front().timeshift_cam_imu));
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

namespace {

// The config key each scene value above comes from (a scene path names the value or a part of
// it: "cameras.cameras[0].model.distortion[2]" is cam0's distortion_coeffs). Camera paths are
// below "cameras.cameras[i]." and their keys below "cam<i>.".
const std::vector<std::pair<const char*, const char*>>& SceneKeys() {
  static const auto* keys = new std::vector<std::pair<const char*, const char*>>{
      {"trajectory.file", "sim_traj_path"},
      {"imu.rate_hz", "sim_freq_imu"},
      {"imu.gravity", "gravity_mag"},
      {"imu.intrinsics.model", "imu0.model"},
      {"imu.intrinsics.Tw", "imu0.Tw"},
      {"imu.intrinsics.Ta", "imu0.Ta"},
      {"imu.intrinsics.R_IMUtoGYRO", "imu0.R_IMUtoGYRO"},
      {"imu.intrinsics.R_IMUtoACC", "imu0.R_IMUtoACC"},
      {"imu.intrinsics.Tg", "imu0.Tg"},
      {"imu.gyro_noise[0].gyroscope_noise_density", "imu0.gyroscope_noise_density"},
      {"imu.gyro_noise[0].gyroscope_random_walk", "imu0.gyroscope_random_walk"},
      {"imu.accel_noise[0].accelerometer_noise_density", "imu0.accelerometer_noise_density"},
      {"imu.accel_noise[0].accelerometer_random_walk", "imu0.accelerometer_random_walk"},
      {"cameras.use_stereo", "use_stereo"},
      {"cameras.num_pts", "num_pts"},
      {"cameras.max_depth", "sim_max_feature_gen_dist"},
      {"camera_rate_hz", "sim_freq_cam"},
      {"feature_map.num_pts", "num_pts"},
      {"feature_map.min_depth", "sim_min_feature_gen_dist"},
      {"feature_map.max_depth", "sim_max_feature_gen_dist"},
      {"seeds.state_init", "sim_seed_state_init"},
      {"seeds.perturb", "sim_seed_preturb"},
      {"seeds.measurements", "sim_seed_measurements"},
      {"start_distance_m", "sim_distance_threshold"},
      {"perturbation.enabled", "sim_do_perturbation"},
  };
  return *keys;
}
const std::vector<std::pair<const char*, const char*>>& CameraKeys() {
  static const auto* keys = new std::vector<std::pair<const char*, const char*>>{
      {"model.type", "distortion_model"},
      {"model.width", "resolution"},
      {"model.height", "resolution"},
      {"model.fx", "intrinsics"},
      {"model.fy", "intrinsics"},
      {"model.cx", "intrinsics"},
      {"model.cy", "intrinsics"},
      {"model.distortion", "distortion_coeffs"},
      {"T_IC", "T_imu_cam"},
  };
  return *keys;
}

// `path` is `prefix` or a part of it ("prefix.x", "prefix[3]").
bool Within(absl::string_view path, absl::string_view prefix) {
  return absl::StartsWith(path, prefix) &&
         (path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[');
}

}  // namespace

std::string ImportedKey(const OpenVinsConfig& config, const std::string& scene_path) {
  std::string key;
  constexpr absl::string_view kCamera = "cameras.cameras[";
  if (absl::StartsWith(scene_path, kCamera)) {
    const size_t close = scene_path.find("].", kCamera.size());
    if (close == std::string::npos) return "";
    const std::string index(scene_path.substr(kCamera.size(), close - kCamera.size()));
    const std::string rest = scene_path.substr(close + 2);
    const std::string camera = absl::StrCat("cam", index, ".");
    if (Within(rest, "pixel_noise_sigma")) key = "up_msckf_sigma_px";
    if (Within(rest, "time_offset_s")) key = "cam0.timeshift_cam_imu";  // every camera's
    for (const auto& [path, camera_key] : CameraKeys()) {
      if (!Within(rest, path)) continue;
      key = camera + camera_key;
      // Kalibr's chains give the transform the other way round.
      if (std::string(camera_key) == "T_imu_cam" && config.lines.count(key) == 0) {
        key = camera + "T_cam_imu";
      }
    }
  } else {
    for (const auto& [path, config_key] : SceneKeys()) {
      if (Within(scene_path, path)) key = config_key;
    }
  }
  return key;
}

std::string ImportedFrom(const OpenVinsConfig& config, const std::string& scene_path) {
  const std::string key = ImportedKey(config, scene_path);
  const auto line = config.lines.find(key);
  if (key.empty() || line == config.lines.end()) return "";
  return absl::StrCat(line->second, ": ", key);
}

PathLocator ImportedLocator(const OpenVinsConfig& config) {
  return [&config](absl::string_view path) -> std::string {
    const std::string from = ImportedFrom(config, std::string(path));
    return from.empty() ? "" : absl::StrCat("given at ", from);
  };
}

}  // namespace visim
