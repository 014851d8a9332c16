#include "camera/camera_radtan.h"

#include <cmath>
#include <limits>

#include "Eigen/LU"
#include "plugins/registry.h"

namespace visim {
namespace {

// Fold search range: r up to 1e3 (89.94 degrees off axis) covers every real lens.
constexpr double kMaxSearchedR2 = 1e6;

}  // namespace

RadtanCamera::RadtanCamera(const Params& p)
    : CameraModelImpl(p),
      k1_(p.distortion[0]),
      k2_(p.distortion[1]),
      p1_(p.distortion[2]),
      p2_(p.distortion[3]),
      k3_(p.distortion.size() > 4 ? p.distortion[4] : 0.0) {
  const double fold =
      camera_internal::FirstSignChange({1.0, 3.0 * k1_, 5.0 * k2_, 7.0 * k3_}, kMaxSearchedR2);
  max_r2_ = fold < kMaxSearchedR2 ? fold : std::numeric_limits<double>::infinity();
}

absl::StatusOr<std::unique_ptr<RadtanCamera>> RadtanCamera::Create(const Params& params) {
  return std::unique_ptr<RadtanCamera>(new RadtanCamera(params));
}

bool RadtanCamera::UnprojectImpl(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const {
  // Newton on the 2D distortion map, from the distorted point itself. Converged when the
  // residual reaches a few ulps of the target; the root must also lie in the monotonic region
  // (a root past the fold is the wrong branch). Pixels outside the image of the valid region
  // have no root: Newton then stalls and the iteration cap reports failure. UnprojectLanes takes
  // the same steps.
  const Eigen::Vector2d target = ToNormalized(uv);
  const double tolerance = NewtonTolerance(target);
  double x = target.x(), y = target.y();
  for (int iteration = 0; iteration < kMaxNewtonIterations; ++iteration) {
    double rx, ry, j00, j01, j11;
    NewtonTerms(x, y, target.x(), target.y(), &rx, &ry, &j00, &j01, &j11);
    const double det = j00 * j11 - j01 * j01;
    const bool good_det = std::abs(det) > 1e-12;  // false at (or numerically at) the fold
    if (std::abs(rx) <= tolerance && std::abs(ry) <= tolerance) {
      // One more Newton step takes the root from "within tolerance" to rounding level.
      if (good_det) NewtonUpdate(rx, ry, j00, j01, j11, det, &x, &y);
      return FinishUnproject(x, y, bearing);
    }
    if (!good_det) return false;
    NewtonUpdate(rx, ry, j00, j01, j11, det, &x, &y);
    if (!(x - x == 0.0 && y - y == 0.0)) return false;  // not finite
  }
  return false;
}

double RadtanCamera::NewtonTolerance(const Eigen::Vector2d& target) {
  return 1e-14 * (1.0 + target.norm());
}

bool RadtanCamera::FinishUnproject(double x, double y, Eigen::Vector3d* bearing) const {
  if (!(Eigen::Vector2d(x, y).squaredNorm() < max_r2_)) return false;
  *bearing = Eigen::Vector3d(x, y, 1.0).normalized();
  return true;
}

LensNames RadtanCamera::names() const {
  LensNames names;
  names.kalibr_camera_model = "pinhole";
  names.kalibr_distortion_model = "radtan";
  names.openvins_distortion_model = "radtan";
  names.euroc_distortion_model = "radial-tangential";
  names.ros_distortion_model = "plumb_bob";
  return names;
}

}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::CameraModel, visim::RadtanCamera, "pinhole_radtan",
                      "pinhole with radial-tangential distortion (k1, k2, p1, p2[, k3])");
