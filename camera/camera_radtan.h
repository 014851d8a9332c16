#ifndef VISIM_CAMERA_CAMERA_RADTAN_H_
#define VISIM_CAMERA_CAMERA_RADTAN_H_

#include <memory>

#include "absl/status/statusor.h"
#include "camera/camera_model_impl.h"

namespace visim {

// Radial-tangential ("plumb bob", OpenCV's default, OpenVINS's `radtan`), on x = X/Z, y = Y/Z
// with r^2 = x^2 + y^2:
//   x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
//   y_d = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y
// Valid for Z > 0 and r below the first radius where d(r_d)/dr = 0, i.e. the first positive
// root of 1 + 3 k1 r^2 + 5 k2 r^4 + 7 k3 r^6: beyond it the lens folds over (a barrel lens with
// k1 = -0.6 maps points at r = 0.9 to the same pixels as points at smaller r).
struct RadtanParams : CameraIntrinsicsParams {
  RadtanParams() { distortion = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}; }
  template <typename V>
  void Fields(V& v) {
    CommonFields(v);
    v("distortion", distortion,
      Field().SizeRange(4, 5).Doc("[k1, k2, p1, p2] or [k1, k2, p1, p2, k3]"));
  }
};

class RadtanCamera : public CameraModelImpl<RadtanCamera> {
 public:
  using Params = RadtanParams;
  static absl::StatusOr<std::unique_ptr<RadtanCamera>> Create(const Params& params);
  const char* type() const override { return "pinhole_radtan"; }
  LensNames names() const override;

  // Largest valid r^2 = (X^2 + Y^2) / Z^2 (infinity when the distortion never folds).
  double max_r2() const { return max_r2_; }

  template <typename T>
  bool ProjectT(const Eigen::Matrix<T, 3, 1>& p, Eigen::Matrix<T, 2, 1>* uv) const {
    if (!(p.z() > T(0.0))) return false;
    T x, y, r2;
    Normalize(p.x(), p.y(), p.z(), &x, &y, &r2);
    if (!(r2 < T(max_r2_))) return false;
    DistortToPixel(x, y, r2, &(*uv)(0), &(*uv)(1));
    return true;
  }
  static constexpr bool kHasProjectLanes = true;
  template <typename L>
  VISIM_LANES_INLINE void ProjectLanes(const L& X, const L& Y, const L& Z, L* u, L* v,
                                       simd::MaskOf<L>* valid) const {
    L x, y, r2;
    Normalize(X, Y, Z, &x, &y, &r2);
    DistortToPixel(x, y, r2, u, v);
    *valid = (Z > 0.0) & (r2 < max_r2_);
  }
  bool UnprojectImpl(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const;

 private:
  explicit RadtanCamera(const Params& p);

  // The two steps of a projection, shared by ProjectT (one point, double or automatic
  // differentiation) and ProjectLanes (lanes of points): one sequence of operations for both.
  template <typename T>
  VISIM_LANES_INLINE static void Normalize(const T& X, const T& Y, const T& Z, T* x, T* y, T* r2) {
    const T inv_z = 1.0 / Z;
    *x = X * inv_z;
    *y = Y * inv_z;
    *r2 = *x * *x + *y * *y;
  }
  template <typename T>
  VISIM_LANES_INLINE void DistortToPixel(const T& x, const T& y, const T& r2, T* u, T* v) const {
    const T radial = 1.0 + r2 * (k1_ + r2 * (k2_ + r2 * k3_));
    const T xy = x * y;
    const T xd = x * radial + (2.0 * p1_) * xy + p2_ * (r2 + 2.0 * x * x);
    const T yd = y * radial + p1_ * (r2 + 2.0 * y * y) + (2.0 * p2_) * xy;
    *u = fx_ * xd + cx_;
    *v = fy_ * yd + cy_;
  }

  double k1_, k2_, p1_, p2_, k3_;
  double max_r2_;
};

}  // namespace visim

#endif  // VISIM_CAMERA_CAMERA_RADTAN_H_
