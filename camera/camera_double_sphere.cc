#include "camera/camera_double_sphere.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "plugins/registry.h"

namespace visim {

void DoubleSphereParams::Validate(const std::string& path, ConfigErrors* errors) const {
  const std::string d = JoinPath(path, "distortion");
  if (!(distortion[0] >= -1.0 && distortion[0] <= 1.0)) {
    errors->Add(IndexPath(d, 0), absl::StrCat("xi must be in [-1, 1], got ", distortion[0]));
  }
  if (!(distortion[1] >= 0.0 && distortion[1] < 1.0)) {
    errors->Add(IndexPath(d, 1), absl::StrCat("alpha must be in [0, 1), got ", distortion[1]));
  }
}

DoubleSphereCamera::DoubleSphereCamera(const Params& p)
    : CameraModelImpl(p), xi_(p.distortion[0]), alpha_(p.distortion[1]) {
  const double w1 = alpha_ <= 0.5 ? alpha_ / (1.0 - alpha_) : (1.0 - alpha_) / alpha_;
  w2_ = (w1 + xi_) / std::sqrt(2.0 * w1 * xi_ + xi_ * xi_ + 1.0);
}

absl::StatusOr<std::unique_ptr<DoubleSphereCamera>> DoubleSphereCamera::Create(
    const Params& params) {
  return std::unique_ptr<DoubleSphereCamera>(new DoubleSphereCamera(params));
}

bool DoubleSphereCamera::UnprojectImpl(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const {
  const Eigen::Vector2d m = ToNormalized(uv);
  const double r2 = m.squaredNorm();
  // For alpha > 0.5 the image of the model is a disc of radius^2 1 / (2 alpha - 1).
  if (alpha_ > 0.5 && !(r2 < 1.0 / (2.0 * alpha_ - 1.0))) return false;
  const double mz = (1.0 - alpha_ * alpha_ * r2) /
                    (alpha_ * std::sqrt(1.0 - (2.0 * alpha_ - 1.0) * r2) + 1.0 - alpha_);
  const double mz2 = mz * mz;
  const double k = (mz * xi_ + std::sqrt(mz2 + (1.0 - xi_ * xi_) * r2)) / (mz2 + r2);
  const Eigen::Vector3d b(k * m.x(), k * m.y(), k * mz - xi_);
  // The closed form also answers outside the projection's valid region; keep the two consistent.
  const double norm = b.norm();
  if (!(norm > 0.0) || !(b.z() > -w2_ * norm)) return false;
  *bearing = b / norm;
  return true;
}

LensNames DoubleSphereCamera::names() const {
  // OpenVINS and ROS have no double-sphere lens: those names stay empty.
  LensNames names;
  names.kalibr_camera_model = "ds";
  names.kalibr_distortion_model = "none";
  names.kalibr_leading_intrinsics = 2;
  names.euroc_distortion_model = "none";
  return names;
}

}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::CameraModel, visim::DoubleSphereCamera, "double_sphere",
                      "double sphere wide-angle model (xi, alpha)");
