#ifndef VISIM_SENSORS_CAMERA_PINHOLE_H_
#define VISIM_SENSORS_CAMERA_PINHOLE_H_

#include <memory>

#include "absl/status/statusor.h"
#include "sensors/camera_model_impl.h"

namespace visim {

// Ideal pinhole: u = fx x/z + cx, v = fy y/z + cy; valid for z > 0.
struct PinholeParams : CameraIntrinsicsParams {
  template <typename V>
  void Fields(V& v) {
    CommonFields(v);
    v("distortion", distortion, Field().Size(0).Doc("no distortion: always []"));
  }
};

class PinholeCamera : public CameraModelImpl<PinholeCamera> {
 public:
  using Params = PinholeParams;
  static absl::StatusOr<std::unique_ptr<PinholeCamera>> Create(const Params& params);
  const char* type() const override { return "pinhole"; }

  template <typename T>
  bool ProjectT(const Eigen::Matrix<T, 3, 1>& p, Eigen::Matrix<T, 2, 1>* uv) const {
    if (!(p.z() > T(0.0))) return false;
    const T inv_z = T(1.0) / p.z();
    *uv = ToPixel(T(p.x() * inv_z), T(p.y() * inv_z));
    return true;
  }
  bool UnprojectImpl(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const;

 private:
  explicit PinholeCamera(const Params& p) : CameraModelImpl(p) {}
};

}  // namespace visim

#endif  // VISIM_SENSORS_CAMERA_PINHOLE_H_
