#include "camera/camera_radtan.h"

#include <cmath>
#include <limits>

#include "Eigen/LU"
#include "plugins/registry.h"

namespace visim {
namespace {

constexpr int kMaxNewtonIterations = 50;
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
  // have no root: Newton then stalls and the iteration cap reports failure.
  const Eigen::Vector2d target = ToNormalized(uv);
  const double tolerance = 1e-14 * (1.0 + target.norm());
  Eigen::Vector2d m = target;
  for (int iteration = 0; iteration < kMaxNewtonIterations; ++iteration) {
    const double x = m.x(), y = m.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1_ + r2 * (k2_ + r2 * k3_));
    const double d_radial = k1_ + r2 * (2.0 * k2_ + 3.0 * r2 * k3_);  // d radial / d r2
    const Eigen::Vector2d distorted(x * radial + 2.0 * p1_ * x * y + p2_ * (r2 + 2.0 * x * x),
                                    y * radial + p1_ * (r2 + 2.0 * y * y) + 2.0 * p2_ * x * y);
    const Eigen::Vector2d residual = distorted - target;
    Eigen::Matrix2d J;
    J(0, 0) = radial + 2.0 * x * x * d_radial + 2.0 * p1_ * y + 6.0 * p2_ * x;
    J(0, 1) = 2.0 * x * y * d_radial + 2.0 * p1_ * x + 2.0 * p2_ * y;
    J(1, 0) = J(0, 1);
    J(1, 1) = radial + 2.0 * y * y * d_radial + 6.0 * p1_ * y + 2.0 * p2_ * x;
    if (residual.lpNorm<Eigen::Infinity>() <= tolerance) {
      // One more Newton step takes the root from "within tolerance" to rounding level.
      if (std::abs(J.determinant()) > 1e-12) m -= J.inverse() * residual;
      if (!(m.squaredNorm() < max_r2_)) return false;
      *bearing = Eigen::Vector3d(m.x(), m.y(), 1.0).normalized();
      return true;
    }
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-12)) return false;  // at (or numerically at) the fold
    m -= J.inverse() * residual;
    if (!m.allFinite()) return false;
  }
  return false;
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
