#ifndef VISIM_CAMERA_CAMERA_PINHOLE_H_
#define VISIM_CAMERA_CAMERA_PINHOLE_H_

#include <memory>

#include "absl/status/statusor.h"
#include "camera/camera_model_impl.h"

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
  LensNames names() const override;

  template <typename T>
  bool ProjectT(const Eigen::Matrix<T, 3, 1>& p, Eigen::Matrix<T, 2, 1>* uv) const {
    if (!(p.z() > T(0.0))) return false;
    ToPixelOf(p.x(), p.y(), p.z(), &(*uv)(0), &(*uv)(1));
    return true;
  }
  static constexpr bool kHasProjectLanes = true;
  template <typename L>
  VISIM_LANES_INLINE void ProjectLanes(const L& X, const L& Y, const L& Z, L* u, L* v,
                                       simd::MaskOf<L>* valid) const {
    ToPixelOf(X, Y, Z, u, v);
    *valid = Z > 0.0;
  }
  bool UnprojectImpl(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const;

 private:
  explicit PinholeCamera(const Params& p) : CameraModelImpl(p) {}

  // Shared by ProjectT and ProjectLanes, so both round identically.
  template <typename T>
  VISIM_LANES_INLINE void ToPixelOf(const T& X, const T& Y, const T& Z, T* u, T* v) const {
    const T inv_z = 1.0 / Z;
    *u = fx_ * (X * inv_z) + cx_;
    *v = fy_ * (Y * inv_z) + cy_;
  }
};

}  // namespace visim

#endif  // VISIM_CAMERA_CAMERA_PINHOLE_H_
