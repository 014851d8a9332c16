#include "camera/camera_equidistant.h"

#include <cmath>

#include "plugins/registry.h"

namespace visim {
namespace {

constexpr int kMaxNewtonIterations = 50;
// theta = pi is the direction straight behind, where (X, Y) / r has no limit.
constexpr double kThetaLimit = M_PI * (1.0 - 1e-9);

}  // namespace

EquidistantCamera::EquidistantCamera(const Params& p)
    : CameraModelImpl(p),
      k1_(p.distortion[0]),
      k2_(p.distortion[1]),
      k3_(p.distortion[2]),
      k4_(p.distortion[3]) {
  const double fold_theta2 = camera_internal::FirstSignChange(
      {1.0, 3.0 * k1_, 5.0 * k2_, 7.0 * k3_, 9.0 * k4_}, kThetaLimit * kThetaLimit);
  max_theta_ = std::sqrt(fold_theta2);
}

absl::StatusOr<std::unique_ptr<EquidistantCamera>> EquidistantCamera::Create(const Params& params) {
  return std::unique_ptr<EquidistantCamera>(new EquidistantCamera(params));
}

bool EquidistantCamera::UnprojectImpl(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const {
  const Eigen::Vector2d m = ToNormalized(uv);
  const double r_d = m.norm();
  if (r_d == 0.0) {
    *bearing = Eigen::Vector3d::UnitZ();
    return true;
  }
  // Newton on theta_d(theta) = r_d from theta = r_d. theta_d is monotonic on [0, max_theta], so
  // a root there is unique; a pixel beyond theta_d(max_theta) has none, and the iterate either
  // leaves the valid range or never meets the tolerance.
  const double tolerance = 1e-14 * (1.0 + r_d);
  double theta = r_d;
  for (int iteration = 0; iteration < kMaxNewtonIterations; ++iteration) {
    const double t2 = theta * theta;
    const double f = theta * (1.0 + t2 * (k1_ + t2 * (k2_ + t2 * (k3_ + t2 * k4_)))) - r_d;
    const double df = 1.0 + t2 * (3.0 * k1_ + t2 * (5.0 * k2_ + t2 * (7.0 * k3_ + t2 * 9.0 * k4_)));
    if (std::abs(f) <= tolerance) {
      // One more Newton step takes the root from "within tolerance" to rounding level.
      if (std::abs(df) > 1e-12) theta -= f / df;
      if (!(theta >= 0.0 && theta < max_theta_)) return false;
      const double s = std::sin(theta) / r_d;
      *bearing = Eigen::Vector3d(s * m.x(), s * m.y(), std::cos(theta));
      return true;
    }
    if (!(std::abs(df) > 1e-12)) return false;
    theta -= f / df;
    if (!std::isfinite(theta)) return false;
  }
  return false;
}

LensNames EquidistantCamera::names() const {
  LensNames names;
  names.kalibr_camera_model = "pinhole";
  names.kalibr_distortion_model = "equidistant";
  names.openvins_distortion_model = "equidistant";
  names.euroc_distortion_model = "equidistant";
  names.ros_distortion_model = "equidistant";
  return names;
}

}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::CameraModel, visim::EquidistantCamera, "equidistant",
                      "Kannala-Brandt equidistant fisheye (k1..k4), valid past 90 degrees");
