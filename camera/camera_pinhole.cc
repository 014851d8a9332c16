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

}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::CameraModel, visim::PinholeCamera, "pinhole",
                      "ideal pinhole, no distortion");
