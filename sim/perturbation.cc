#include "sim/perturbation.h"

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

}  // namespace

void PerturbCalibration(const PerturbationParams& params, RandomStream* stream,
                        nlohmann::json* calibration) {
  if (!params.enabled) return;
  if (calibration->contains("cameras")) {
    for (nlohmann::json& camera : (*calibration)["cameras"]) {
      Jitter(&camera["time_offset_s"], params.time_offset_s, stream);
      nlohmann::json& model = camera["model"];
      for (const char* key : {"fx", "fy", "cx", "cy"}) {
        if (model.contains(key)) Jitter(&model[key], params.focal_center_px, stream);
      }
      if (model.contains("distortion")) {
        for (nlohmann::json& d : model["distortion"]) Jitter(&d, params.distortion, stream);
      }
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
  }
}

}  // namespace visim
