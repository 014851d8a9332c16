#include "camera/camera_pinhole.h"

#include "plugins/registry.h"

namespace visim {

absl::StatusOr<std::unique_ptr<PinholeCamera>> PinholeCamera::Create(const Params& params) {
  return std::unique_ptr<PinholeCamera>(new PinholeCamera(params));
}

bool PinholeCamera::UnprojectImpl(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const {
  const Eigen::Vector2d m = ToNormalized(uv);
  *bearing = Eigen::Vector3d(m.x(), m.y(), 1.0).normalized();
  return true;
}

LensNames PinholeCamera::names() const {
  // To OpenVINS, EuRoC and ROS a pinhole is radial-tangential with zero coefficients.
  LensNames names;
  names.kalibr_camera_model = "pinhole";
  names.kalibr_distortion_model = "none";
  names.openvins_distortion_model = "radtan";
  names.euroc_distortion_model = "radial-tangential";
  names.ros_distortion_model = "plumb_bob";
  return names;
}

}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::CameraModel, visim::PinholeCamera, "pinhole",
                      "ideal pinhole, no distortion");
