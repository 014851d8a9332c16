#include "sim/perturbation.h"

#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "camera/camera_model.h"
#include "imu/imu.h"
#include "plugins/registry.h"
#include "trajectory/lie.h"

namespace visim {
namespace {

void Jitter(nlohmann::json* value, double sigma, RandomStream* stream) {
  if (value->is_number()) *value = value->get<double>() + sigma * stream->Normal();
}

// Left-multiplies the rotation in the top-left 3x3 of a JSON matrix (rows) by exp(sigma * n).
void JitterRotation(nlohmann::json* rows, double sigma, RandomStream* stream) {
  Eigen::Vector3d w;
  for (int i = 0; i < 3; ++i) w[i] = sigma * stream->Normal();
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = (*rows)[i][j].get<double>();
  r = ExpSO3(w) * r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) (*rows)[i][j] = r(i, j);
}

// Jitters the intrinsics the lens of `model` declares, then builds the perturbed lens through
// the registry so that its own checks run on the new values.
absl::Status PerturbLens(const PerturbationParams& params, const std::string& path,
                         RandomStream* stream, nlohmann::json* model) {
  const Registry<CameraModel>& registry = Registry<CameraModel>::Get();
  VISIM_ASSIGN_OR_RETURN(const std::unique_ptr<CameraModel> lens, registry.Create(*model, path));
  const std::vector<LensIntrinsic> intrinsics = lens->perturbable_intrinsics();
  if (intrinsics.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        path, ": lens \"", lens->type(),
        "\" declares no perturbable intrinsics (CameraModel::perturbable_intrinsics())"));
  }
  for (const LensIntrinsic& intrinsic : intrinsics) {
    const double sigma =
        intrinsic.kind == LensIntrinsic::Kind::kPixels ? params.focal_center_px : params.distortion;
    nlohmann::json& value =
        intrinsic.index < 0 ? (*model)[intrinsic.key] : (*model)[intrinsic.key][intrinsic.index];
    Jitter(&value, sigma, stream);
  }
  const absl::StatusOr<std::unique_ptr<CameraModel>> perturbed = registry.Create(*model, path);
  if (!perturbed.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("the perturbed calibration is not a valid lens (lower "
                     "perturbation.focal_center_px / distortion): ",
                     perturbed.status().message()));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status PerturbCalibration(const PerturbationParams& params, RandomStream* stream,
                                nlohmann::json* calibration) {
  if (!params.enabled) return absl::OkStatus();
  if (calibration->contains("cameras")) {
    nlohmann::json& cameras = (*calibration)["cameras"];
    // Drawn first either way, so a one-camera rig's draws are the same with both settings.
    const double rig_offset_error =
        params.time_offset_per_camera ? 0.0 : params.time_offset_s * stream->Normal();
    for (size_t i = 0; i < cameras.size(); ++i) {
      nlohmann::json& camera = cameras[i];
      if (params.time_offset_per_camera) {
        Jitter(&camera["time_offset_s"], params.time_offset_s, stream);
      } else if (camera["time_offset_s"].is_number()) {
        camera["time_offset_s"] = camera["time_offset_s"].get<double>() + rig_offset_error;
      }
      VISIM_RETURN_IF_ERROR(
          PerturbLens(params, absl::StrCat("cameras[", i, "].model"), stream, &camera["model"]));
      // T_IC's rotation, then its translation (OpenVINS perturbs R_ItoC on the left; for T_IC
      // that is a right perturbation of R_IC, equivalent in distribution).
      nlohmann::json& t = camera["T_IC"];
      JitterRotation(&t, params.extrinsic_rotation_rad, stream);
      for (int i = 0; i < 3; ++i) Jitter(&t[i][3], params.extrinsic_translation_m, stream);
    }
  }
  if (calibration->contains("imu")) {
    nlohmann::json& intrinsics = (*calibration)["imu"]["intrinsics"];
    const bool lower = intrinsics.value("model", std::string("kalibr")) != "rpng";
    for (const char* key : {"Tw", "Ta"}) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
          if (lower ? c <= r : c >= r)
            Jitter(&intrinsics[key][r][c], params.imu_intrinsics, stream);
        }
      }
    }
    JitterRotation(&intrinsics["R_IMUtoGYRO"], params.imu_intrinsics, stream);
    JitterRotation(&intrinsics["R_IMUtoACC"], params.imu_intrinsics, stream);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        Jitter(&intrinsics["Tg"][r][c], params.gravity_sensitivity, stream);
    const absl::StatusOr<ImuParams> perturbed = ReadParams<ImuParams>((*calibration)["imu"], "imu");
    if (!perturbed.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "the perturbed calibration is not a valid IMU: ", perturbed.status().message()));
    }
  }
  return absl::OkStatus();
}

}  // namespace visim
