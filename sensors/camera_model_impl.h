#ifndef VISIM_SENSORS_CAMERA_MODEL_IMPL_H_
#define VISIM_SENSORS_CAMERA_MODEL_IMPL_H_

// Shared machinery of the built-in lens models: the common intrinsic params and a CRTP base
// that turns one scalar-templated projection (basalt style) into Project(), its Jacobian
// (forward-mode automatic differentiation, so it is exact and cannot drift from the model) and
// the batch projection of the hot path (a loop the compiler inlines: no virtual call per point).

#include <cstdint>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/types/span.h"
#include "plugins/config_errors.h"
#include "plugins/params.h"
#include "sensors/camera_model.h"
#include "simd/lanes.h"
#include "unsupported/Eigen/AutoDiff"

namespace visim {
// Keys every model shares. `distortion`'s length and meaning are model specific; calibration
// perturbation jitters fx, fy, cx, cy and distortion through exactly these names.
struct CameraIntrinsicsParams {
  int width = 752;
  int height = 480;
  double fx = 458.654;
  double fy = 457.296;
  double cx = 367.215;
  double cy = 248.375;
  std::vector<double> distortion;

  template <typename V>
  void CommonFields(V& v) {
    v("width", width, Field().Min(1).Doc("image width [px]"));
    v("height", height, Field().Min(1).Doc("image height [px]"));
    v("fx", fx, Field().Positive().Doc("focal length along u [px]"));
    v("fy", fy, Field().Positive().Doc("focal length along v [px]"));
    v("cx", cx, Field().Doc("principal point u [px]"));
    v("cy", cy, Field().Doc("principal point v [px]"));
  }
};

// A model provides
//   template <typename T> bool ProjectT(const Eigen::Matrix<T, 3, 1>& p_C,
//                                       Eigen::Matrix<T, 2, 1>* uv) const;
// for T = double and for the automatic-differentiation scalar. A model whose projection needs
// only + - * / and comparisons may also set kHasProjectLanes and provide
//   simd::LaneMask ProjectLanes(const Lanes& X, const Lanes& Y, const Lanes& Z,
//                                          Lanes* u, Lanes* v) const;
// (ProjectT's validity per lane, pixels written for every lane), built from the same templated
// steps as ProjectT so that both round identically: ProjectBatch() then gives bit for bit the
// pixels of Project(), four points at a time.
template <typename Derived>
class CameraModelImpl : public CameraModel {
 public:
  static constexpr bool kHasProjectLanes = false;

  bool Project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv,
               Eigen::Matrix<double, 2, 3>* J_p) const final {
    if (J_p == nullptr) return derived().ProjectT(p_C, uv);
    using Jet = Eigen::AutoDiffScalar<Eigen::Vector3d>;
    Eigen::Matrix<Jet, 3, 1> p;
    for (int i = 0; i < 3; ++i) p(i) = Jet(p_C(i), 3, i);
    Eigen::Matrix<Jet, 2, 1> out;
    if (!derived().ProjectT(p, &out)) return false;
    for (int r = 0; r < 2; ++r) {
      (*uv)(r) = out(r).value();
      J_p->row(r) = out(r).derivatives().transpose();
    }
    return true;
  }

  bool Unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const final {
    return derived().UnprojectImpl(uv, bearing);
  }

  void ProjectBatch(absl::Span<const Eigen::Vector3d> p_C, Eigen::Vector2d* uv,
                    uint8_t* valid) const final {
    const Derived& d = derived();
    size_t i = 0;
    if constexpr (Derived::kHasProjectLanes) {
      // Two points at a time, branch-free (about a fifth of a frame's candidates are invalid,
      // at random, so per-point branches mispredict). Invalid lanes get meaningless pixels.
      using simd::kLanes;
      using simd::LaneMask;
      using simd::Lanes;
      static_assert(kLanes == 2, "the loads below fill two lanes");
      const double w = width(), h = height();
      for (; i + kLanes <= p_C.size(); i += kLanes) {
        const Eigen::Vector3d* p = &p_C[i];
        const Lanes X = {p[0].x(), p[1].x()};
        const Lanes Y = {p[0].y(), p[1].y()};
        const Lanes Z = {p[0].z(), p[1].z()};
        Lanes u, v;
        const LaneMask ok =
            d.ProjectLanes(X, Y, Z, &u, &v) & (u >= 0.0) & (u <= w) & (v >= 0.0) & (v <= h);
        for (int l = 0; l < kLanes; ++l) {
          uv[i + l] = Eigen::Vector2d(u[l], v[l]);
          valid[i + l] = ok[l] != 0;
        }
      }
    }
    for (; i < p_C.size(); ++i) valid[i] = d.ProjectT(p_C[i], &uv[i]) && InImage(uv[i]);
  }

  std::vector<double> intrinsics() const final {
    std::vector<double> out = {fx_, fy_, cx_, cy_};
    out.insert(out.end(), distortion_.begin(), distortion_.end());
    return out;
  }

 protected:
  explicit CameraModelImpl(const CameraIntrinsicsParams& p)
      : CameraModel(p.width, p.height),
        fx_(p.fx),
        fy_(p.fy),
        cx_(p.cx),
        cy_(p.cy),
        distortion_(p.distortion) {}

  // Pixel from normalised (distorted) image coordinates and back.
  template <typename T>
  Eigen::Matrix<T, 2, 1> ToPixel(const T& mx, const T& my) const {
    return Eigen::Matrix<T, 2, 1>(T(fx_) * mx + T(cx_), T(fy_) * my + T(cy_));
  }
  Eigen::Vector2d ToNormalized(const Eigen::Vector2d& uv) const {
    return Eigen::Vector2d((uv.x() - cx_) / fx_, (uv.y() - cy_) / fy_);
  }

  double fx_, fy_, cx_, cy_;
  std::vector<double> distortion_;

 private:
  const Derived& derived() const { return static_cast<const Derived&>(*this); }
};

namespace camera_internal {

// Smallest s in (0, s_limit] where the polynomial c[0] + c[1] s + c[2] s^2 + ... changes sign
// (from the positive value c[0] = 1), found by a fine scan plus bisection; `s_limit` if none.
// Used for the first radius where a radial distortion stops being monotonic.
double FirstSignChange(const std::vector<double>& c, double s_limit);

}  // namespace camera_internal
}  // namespace visim

#endif  // VISIM_SENSORS_CAMERA_MODEL_IMPL_H_
