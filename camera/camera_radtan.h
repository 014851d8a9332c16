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
  // UnprojectImpl on lanes of pixels: the same Newton steps lane by lane (a lane that has
  // converged or failed keeps its value while the others go on), so the same bits.
  static constexpr bool kHasUnprojectLanes = true;
  template <typename L>
  VISIM_LANES_INLINE void UnprojectLanes(const Eigen::Vector2d* uv, Eigen::Vector3d* bearing,
                                         uint8_t* valid) const;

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

  static constexpr int kMaxNewtonIterations = 50;
  // Converged when both residuals are within a few ulps of the target's size.
  static double NewtonTolerance(const Eigen::Vector2d& target);
  // Newton on the distortion map, one step's terms: the residual (x_d, y_d) - target and the
  // symmetric Jacobian [j00 j01; j01 j11] at (x, y). One sequence of operations for a pixel and
  // for lanes of pixels.
  template <typename T>
  VISIM_LANES_INLINE void NewtonTerms(const T& x, const T& y, const T& target_x, const T& target_y,
                                      T* rx, T* ry, T* j00, T* j01, T* j11) const {
    const T r2 = x * x + y * y;
    const T radial = 1.0 + r2 * (k1_ + r2 * (k2_ + r2 * k3_));
    const T d_radial = k1_ + r2 * (2.0 * k2_ + 3.0 * r2 * k3_);  // d radial / d r2
    *rx = (x * radial + 2.0 * p1_ * x * y + p2_ * (r2 + 2.0 * x * x)) - target_x;
    *ry = (y * radial + p1_ * (r2 + 2.0 * y * y) + 2.0 * p2_ * x * y) - target_y;
    *j00 = radial + 2.0 * x * x * d_radial + 2.0 * p1_ * y + 6.0 * p2_ * x;
    *j01 = 2.0 * x * y * d_radial + 2.0 * p1_ * x + 2.0 * p2_ * y;
    *j11 = radial + 2.0 * y * y * d_radial + 6.0 * p1_ * y + 2.0 * p2_ * x;
  }
  // The Newton update (x, y) -= J^-1 r, with J^-1 by cofactors over the determinant `det`, as
  // Eigen's 2x2 inverse forms it.
  template <typename T>
  VISIM_LANES_INLINE static void NewtonUpdate(const T& rx, const T& ry, const T& j00, const T& j01,
                                              const T& j11, const T& det, T* x, T* y) {
    const T inv_det = 1.0 / det;
    const T i00 = j11 * inv_det, i01 = -j01 * inv_det, i10 = -j01 * inv_det, i11 = j00 * inv_det;
    *x = *x - (i00 * rx + i01 * ry);
    *y = *y - (i10 * rx + i11 * ry);
  }
  // The converged (x, y): in the monotonic region, and then its unit bearing.
  bool FinishUnproject(double x, double y, Eigen::Vector3d* bearing) const;

  double k1_, k2_, p1_, p2_, k3_;
  double max_r2_;
};

template <typename L>
void RadtanCamera::UnprojectLanes(const Eigen::Vector2d* uv, Eigen::Vector3d* bearing,
                                  uint8_t* valid) const {
  constexpr int kWidth = simd::LaneCount<L>();
  L target_x, target_y, tolerance;
  for (int l = 0; l < kWidth; ++l) {
    const Eigen::Vector2d target = ToNormalized(uv[l]);
    target_x[l] = target.x();
    target_y[l] = target.y();
    tolerance[l] = NewtonTolerance(target);
  }
  using Mask = simd::MaskOf<L>;
  const L zero = L() + 0.0;
  L x = target_x, y = target_y;
  Mask active = zero == zero, converged = zero != zero;
  for (int iteration = 0; iteration < kMaxNewtonIterations; ++iteration) {
    L rx, ry, j00, j01, j11;
    NewtonTerms(x, y, target_x, target_y, &rx, &ry, &j00, &j01, &j11);
    const L det = j00 * j11 - j01 * j01;
    // |a| <= b as (a <= b) & (-a <= b): no vector-returning helper, and false for NaN alike.
    const Mask now_converged =
        active & (rx <= tolerance) & (-rx <= tolerance) & (ry <= tolerance) & (-ry <= tolerance);
    const Mask good_det = (det > 1e-12) | (-det > 1e-12);
    // A converged lane takes one more step if it can; an iterating one must.
    const Mask step = active & good_det;
    L next_x = x, next_y = y;
    NewtonUpdate(rx, ry, j00, j01, j11, det, &next_x, &next_y);
    x = step ? next_x : x;
    y = step ? next_y : y;
    const Mask finite = (x - x == 0.0) & (y - y == 0.0);
    converged |= now_converged;
    active &= ~now_converged & good_det & finite;
    bool any = false;
    for (int l = 0; l < kWidth; ++l) any |= active[l] != 0;
    if (!any) break;
  }
  for (int l = 0; l < kWidth; ++l) {
    valid[l] = converged[l] != 0 && FinishUnproject(x[l], y[l], &bearing[l]);
  }
}

}  // namespace visim

#endif  // VISIM_CAMERA_CAMERA_RADTAN_H_
