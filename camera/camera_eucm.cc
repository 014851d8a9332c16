#include "camera/camera_eucm.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "plugins/registry.h"

namespace visim {

void EucmParams::Validate(const std::string& path, ConfigErrors* errors) const {
  const std::string d = JoinPath(path, "distortion");
  if (!(distortion[0] >= 0.0 && distortion[0] <= 1.0)) {
    errors->Add(IndexPath(d, 0), absl::StrCat("alpha must be in [0, 1], got ", distortion[0]));
  }
  if (!(distortion[1] > 0.0)) {
    errors->Add(IndexPath(d, 1), absl::StrCat("beta must be > 0, got ", distortion[1]));
  }
}

EucmCamera::EucmCamera(const Params& p)
    : CameraModelImpl(p), alpha_(p.distortion[0]), beta_(p.distortion[1]) {
  w_ = alpha_ <= 0.5 ? alpha_ / (1.0 - alpha_) : (1.0 - alpha_) / alpha_;
}

absl::StatusOr<std::unique_ptr<EucmCamera>> EucmCamera::Create(const Params& params) {
  return std::unique_ptr<EucmCamera>(new EucmCamera(params));
}

bool EucmCamera::UnprojectImpl(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const {
  const Eigen::Vector2d m = ToNormalized(uv);
  const double r2 = m.squaredNorm();
  const double gamma = 1.0 - alpha_;
  // For alpha > 0.5 the image of the model is a disc of radius^2 1 / (beta (2 alpha - 1)).
  if (alpha_ > 0.5 && !(r2 * beta_ * (alpha_ - gamma) < 1.0)) return false;
  const double mz = (1.0 - alpha_ * alpha_ * beta_ * r2) /
                    (alpha_ * std::sqrt(1.0 - (alpha_ - gamma) * beta_ * r2) + gamma);
  const Eigen::Vector3d b(m.x(), m.y(), mz);
  const double norm = b.norm();
  // Keep unprojection consistent with the projection's validity.
  const double rho = std::sqrt(beta_ * r2 + mz * mz);
  if (!(norm > 0.0) || !(mz > -w_ * rho)) return false;
  *bearing = b / norm;
  return true;
}

LensNames EucmCamera::names() const {
  // OpenVINS and ROS have no EUCM lens: those names stay empty.
  LensNames names;
  names.kalibr_camera_model = "eucm";
  names.kalibr_distortion_model = "none";
  names.kalibr_leading_intrinsics = 2;
  names.euroc_distortion_model = "none";
  return names;
}

}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::CameraModel, visim::EucmCamera, "eucm",
                      "extended unified camera model (alpha, beta)");
