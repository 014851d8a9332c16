#include "batch/truth_error.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "batch/dataset_csv.h"
#include "batch/number_format.h"
#include "io/text_lines.h"
#include "noise/chain_densities.h"
#include "plugins/params.h"
#include "trajectory/decimal_time.h"
#include "trajectory/lie.h"

namespace visim::batch {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// Pixel errors of every camera's written true projections.
absl::Status PixelErrors(const std::string& run_dir, const SceneParams& scene,
                         const Trajectory& truth, std::vector<double>* errors) {
  if (!scene.cameras.has_value()) return absl::OkStatus();
  const std::string cloud = run_dir + "/mav0/pointcloud0/data.csv";
  if (!PlainOrGzipExists(cloud)) return absl::OkStatus();
  VISIM_ASSIGN_OR_RETURN(auto map, ReadPointCloudCsv(cloud));
  const int64_t largest_cloud_id = map.empty() ? 0 : map.rbegin()->first;
  const std::vector<CameraParams>& cameras = scene.cameras->cameras;
  for (size_t c = 0; c < cameras.size(); ++c) {
    const std::string path = absl::StrCat(run_dir, "/mav0/cam", c, "/features.csv");
    if (!PlainOrGzipExists(path)) continue;
    VISIM_ASSIGN_OR_RETURN(std::vector<FeatureRecord> features, ReadFeaturesCsv(path));
    VISIM_ASSIGN_OR_RETURN(std::unique_ptr<CameraModel> model,
                           cameras[c].model.Create(absl::StrCat("cameras[", c, "].model")));
    const Eigen::Matrix3d R_IC = cameras[c].T_IC.topLeftCorner<3, 3>();
    const Eigen::Vector3d p_IC = cameras[c].T_IC.topRightCorner<3, 1>();
    const TimeNs offset = SecondsToNanos(cameras[c].time_offset_s);
    // pointcloud0's ids are camera 0's: the map's plus cameras.id_offset. Without use_stereo,
    // camera c reports those plus c times (the largest map id + 1) (CameraRigParams::PointIndex).
    const int64_t largest_map_id =
        largest_cloud_id - static_cast<int64_t>(scene.cameras->id_offset);
    const int64_t camera_shift =
        scene.cameras->use_stereo ? 0 : static_cast<int64_t>(c) * (largest_map_id + 1);
    Kinematics k;
    for (const FeatureRecord& f : features) {
      const auto point = map.find(f.id - camera_shift);
      if (point == map.end()) {
        return absl::InvalidArgumentError(
            absl::StrCat(path, ": feature id ", f.id, " is not in ", cloud));
      }
      if (!truth.Evaluate(f.t_cam + offset, Derivatives::kPose, &k)) continue;
      const Eigen::Vector3d p_I = k.R_GI.transpose() * (point->second - k.p_GI);
      const Eigen::Vector3d p_C = R_IC.transpose() * (p_I - p_IC);
      Eigen::Vector2d uv;
      if (!model->Project(p_C, &uv)) continue;
      errors->push_back((f.uv_true - uv).norm());
    }
  }
  return absl::OkStatus();
}

}  // namespace

nlohmann::json NoiseFreeScene(const nlohmann::json& scene) {
  nlohmann::json out = scene;
  if (out.contains("imu") && out["imu"].is_object()) {
    out["imu"]["gyro_noise"] = nlohmann::json::array();
    out["imu"]["accel_noise"] = nlohmann::json::array();
  }
  if (out.contains("cameras") && out["cameras"].is_object() && out["cameras"].contains("cameras") &&
      out["cameras"]["cameras"].is_array()) {
    for (nlohmann::json& camera : out["cameras"]["cameras"]) {
      if (camera.is_object()) camera["pixel_noise_sigma"] = 0.0;
    }
  }
  return out;
}

double WhiteNoisePerSample(const std::vector<PluginSpec<NoiseProcess>>& chain, double rate_hz) {
  nlohmann::json configs = nlohmann::json::array();
  for (const PluginSpec<NoiseProcess>& process : chain) configs.push_back(process.config);
  return ChainDensities(configs).noise_density * std::sqrt(rate_hz);
}

absl::StatusOr<TruthErrors> CompareRunWithTruth(const std::string& run_dir,
                                                const SceneParams& scene, const Trajectory& truth,
                                                TimeNs t0) {
  TruthErrors out;
  std::vector<double> gyro, accel, position, rotation, pixel;
  if (scene.imu.has_value()) {
    if (!scene.imu->intrinsics.IsIdentity()) {
      return absl::FailedPreconditionError(
          "the truth comparison needs identity IMU intrinsics (the written samples are then "
          "w_I and f_I)");
    }
    out.gyro_noise_rad_s =
        std::sqrt(3.0) * WhiteNoisePerSample(scene.imu->gyro_noise, scene.imu->rate_hz);
    out.accel_noise_m_s2 =
        std::sqrt(3.0) * WhiteNoisePerSample(scene.imu->accel_noise, scene.imu->rate_hz);
    VISIM_ASSIGN_OR_RETURN(std::vector<ImuRecord> imu, ReadImuCsv(run_dir + "/mav0/imu0/data.csv"));
    VISIM_ASSIGN_OR_RETURN(
        std::vector<GroundTruthRecord> gt,
        ReadGroundTruthCsv(run_dir + "/mav0/state_groundtruth_estimate0/data.csv"));
    if (gt.size() != imu.size()) {
      return absl::InternalError(absl::StrCat(run_dir, ": ", imu.size(), " IMU samples but ",
                                              gt.size(), " ground-truth rows"));
    }
    out.series_csv = "t_s,gyro_error_rad_s,accel_error_m_s2,position_error_m,rotation_error_deg\n";
    const Eigen::Vector3d gravity(0.0, 0.0, scene.imu->gravity);
    Kinematics k;
    for (size_t i = 0; i < imu.size(); ++i) {
      if (!truth.Evaluate(imu[i].t, Derivatives::kAcceleration, &k)) {
        return absl::OutOfRangeError(absl::StrCat(run_dir, ": IMU stamp ", imu[i].t,
                                                  " ns lies outside the truth's valid range"));
      }
      const Eigen::Vector3d f_I = k.R_GI.transpose() * (k.a_G + gravity);
      gyro.push_back((imu[i].w - k.w_I).norm());
      accel.push_back((imu[i].a - f_I).norm());
      position.push_back((gt[i].p_GI - k.p_GI).norm());
      rotation.push_back(kRadToDeg * RotationAngleBetween(gt[i].q_GI.toRotationMatrix(), k.R_GI));
      absl::StrAppend(&out.series_csv, FormatDecimalSeconds(imu[i].t - t0), ",",
                      ExactNumber(gyro.back()), ",", ExactNumber(accel.back()), ",",
                      ExactNumber(position.back()), ",", ExactNumber(rotation.back()), "\n");
    }
  }
  VISIM_RETURN_IF_ERROR(PixelErrors(run_dir, scene, truth, &pixel));
  if (scene.cameras.has_value() && !scene.cameras->cameras.empty()) {
    out.pixel_noise_px = std::sqrt(2.0) * scene.cameras->cameras[0].pixel_noise_sigma;
  }
  out.gyro_rad_s = ComputeErrorStats(std::move(gyro));
  out.accel_m_s2 = ComputeErrorStats(std::move(accel));
  out.position_m = ComputeErrorStats(std::move(position));
  out.rotation_deg = ComputeErrorStats(std::move(rotation));
  out.pixel_px = ComputeErrorStats(std::move(pixel));
  return out;
}

}  // namespace visim::batch
