#ifndef VISIM_CAMERA_CAMERA_MODEL_IMPL_H_
#define VISIM_CAMERA_CAMERA_MODEL_IMPL_H_

// Shared machinery of the built-in lens models: the common intrinsic params and a CRTP base
// that turns one scalar-templated projection (basalt style) into Project(), its Jacobian
// (forward-mode automatic differentiation, so it is exact and cannot drift from the model) and
// the batch projection of the hot path (a loop the compiler inlines: no virtual call per point).

#include <cstdint>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/types/span.h"
#include "camera/camera_model.h"
#include "plugins/config_errors.h"
#include "plugins/params.h"
#include "simd/isa.h"
#include "simd/lanes.h"
#include "unsupported/Eigen/AutoDiff"

namespace visim {
// Keys every model shares. `distortion`'s length and meaning are model specific; the built-in
// models declare fx, fy, cx, cy and every distortion entry as their perturbable intrinsics.
struct CameraIntrinsicsParams {
  static constexpr int kMaxImageSide = 100000;  // [px]
  static constexpr double kMinFocalPx = 1e-2, kMaxFocalPx = 1e7;
  int width = 752;
  int height = 480;
  double fx = 458.654;
  double fy = 457.296;
  double cx = 367.215;
  double cy = 248.375;
  std::vector<double> distortion;

  template <typename V>
  void CommonFields(V& v) {
    // Bounds no camera comes near, which keep the lens arithmetic finite: a focal length of
    // 1e-300 px overflows the unprojection, one of 1e300 px collapses every pixel onto the
    // principal point.
    v("width", width, Field().Range(1, kMaxImageSide).Doc("image width [px]"));
    v("height", height, Field().Range(1, kMaxImageSide).Doc("image height [px]"));
    v("fx", fx, Field().Range(kMinFocalPx, kMaxFocalPx).Doc("focal length along u [px]"));
    v("fy", fy, Field().Range(kMinFocalPx, kMaxFocalPx).Doc("focal length along v [px]"));
    v("cx", cx, Field().Doc("principal point u [px]"));
    v("cy", cy, Field().Doc("principal point v [px]"));
  }
};

// A model provides
//   template <typename T> bool ProjectT(const Eigen::Matrix<T, 3, 1>& p_C,
//                                       Eigen::Matrix<T, 2, 1>* uv) const;
// for T = double and for the automatic-differentiation scalar. A model whose projection needs
// only + - * / and comparisons may also set kHasProjectLanes and provide, for the lane types of
// simd/lanes.h,
//   template <typename L> VISIM_LANES_INLINE void ProjectLanes(
//       const L& X, const L& Y, const L& Z, L* u, L* v, simd::MaskOf<L>* valid) const;
// (ProjectT's validity per lane, pixels written for every lane), built from the same templated
// steps as ProjectT so that both round identically: ProjectBatch() and ProjectFromWorld() then
// give bit for bit the pixels of Project(), two points at a time, or four where the processor
// has AVX2.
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

  // A lens that sets this has UnprojectLanes<L>(uv, bearing, valid) for LaneCount<L>() pixels
  // from uv[0], with the bits of UnprojectImpl on each.
  static constexpr bool kHasUnprojectLanes = false;

  void UnprojectBatch(absl::Span<const Eigen::Vector2d> uv, Eigen::Vector3d* bearing,
                      uint8_t* valid) const final {
    if constexpr (Derived::kHasUnprojectLanes) {
      if (simd::ActiveIsa() >= simd::Isa::kAvx2) return UnprojectAvx2(uv, bearing, valid);
      return UnprojectLoop<simd::Lanes>(uv, bearing, valid);
    }
    for (size_t i = 0; i < uv.size(); ++i) valid[i] = derived().UnprojectImpl(uv[i], &bearing[i]);
  }

  void ProjectBatch(absl::Span<const Eigen::Vector3d> p_C, Eigen::Vector2d* uv,
                    uint8_t* valid) const final {
    const PointsInCamera points{p_C.data()};
    if constexpr (Derived::kHasProjectLanes) {
      if (simd::ActiveIsa() >= simd::Isa::kAvx2) return ProjectAvx2(points, p_C.size(), uv, valid);
      return ProjectLoop<simd::Lanes>(points, p_C.size(), uv, valid);
    }
    ProjectLoop<double>(points, p_C.size(), uv, valid);
  }

  void ProjectFromWorld(const CameraFromWorld& to_camera, const Eigen::Vector3d* const* p_W,
                        size_t n, double min_z, double max_z, Eigen::Vector2d* uv,
                        uint8_t* valid) const final {
    const PointsInWorld points{&to_camera, p_W, min_z, max_z};
    if constexpr (Derived::kHasProjectLanes) {
      if (simd::ActiveIsa() >= simd::Isa::kAvx2) return ProjectAvx2(points, n, uv, valid);
      return ProjectLoop<simd::Lanes>(points, n, uv, valid);
    }
    ProjectLoop<double>(points, n, uv, valid);
  }

  std::vector<double> intrinsics() const final {
    std::vector<double> out = {fx_, fy_, cx_, cy_};
    out.insert(out.end(), distortion_.begin(), distortion_.end());
    return out;
  }

  // fx, fy, cx, cy (pixels), then every distortion coefficient: the config's own keys.
  std::vector<LensIntrinsic> perturbable_intrinsics() const final {
    std::vector<LensIntrinsic> out;
    for (const char* key : {"fx", "fy", "cx", "cy"})
      out.push_back({key, -1, LensIntrinsic::Kind::kPixels});
    for (size_t i = 0; i < distortion_.size(); ++i) {
      out.push_back({"distortion", static_cast<int>(i), LensIntrinsic::Kind::kDistortion});
    }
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

  // X, Y, Z lanes of the points at(0), at(1), ... (at(l) returns a const Eigen::Vector3d&).
  template <typename L, typename At>
  VISIM_LANES_INLINE static void Gather(const At& at, L* X, L* Y, L* Z) {
    if constexpr (simd::LaneCount<L>() == 1) {
      *X = at(0).x(), *Y = at(0).y(), *Z = at(0).z();
    } else if constexpr (simd::LaneCount<L>() == 2) {
      *X = L{at(0).x(), at(1).x()}, *Y = L{at(0).y(), at(1).y()}, *Z = L{at(0).z(), at(1).z()};
    } else {
      *X = L{at(0).x(), at(1).x(), at(2).x(), at(3).x()};
      *Y = L{at(0).y(), at(1).y(), at(2).y(), at(3).y()};
      *Z = L{at(0).z(), at(1).z(), at(2).z(), at(3).z()};
    }
  }

  // The two inputs of the batch loop. Each loads one point, or lanes of consecutive points, into
  // camera-frame X, Y, Z, and gives the depth limits (none for camera-frame points).
  struct PointsInCamera {
    const Eigen::Vector3d* p_C;
    static constexpr bool kDepthLimits = false;
    template <typename L>
    VISIM_LANES_INLINE void Load(size_t i, L* X, L* Y, L* Z) const {
      Gather([&](int l) -> const Eigen::Vector3d& { return p_C[i + l]; }, X, Y, Z);
    }
  };
  struct PointsInWorld {
    const CameraFromWorld* to_camera;
    const Eigen::Vector3d* const* p_W;
    double min_z, max_z;
    static constexpr bool kDepthLimits = true;
    template <typename L>
    VISIM_LANES_INLINE void Load(size_t i, L* X, L* Y, L* Z) const {
      L x, y, z;
      Gather([&](int l) -> const Eigen::Vector3d& { return *p_W[i + l]; }, &x, &y, &z);
      to_camera->Apply(x, y, z, X, Y, Z);
    }
  };

  // One point (L = double: ProjectT, so Project()'s pixel by construction) or one group of lanes
  // (ProjectLanes, the same templated steps), with the image bounds and the depth limits.
  // Branch-free for lanes: about a fifth of a frame's candidates are invalid, at random, so
  // per-point branches would mispredict. Invalid lanes may get meaningless pixels.
  template <typename L, typename Points>
  VISIM_LANES_INLINE void ProjectGroup(const Points& points, size_t i,
                                       Eigen::Vector2d* __restrict uv,
                                       uint8_t* __restrict valid) const {
    L X, Y, Z;
    points.template Load<L>(i, &X, &Y, &Z);
    if constexpr (simd::LaneCount<L>() == 1) {
      Eigen::Vector2d pixel(0.0, 0.0);
      bool ok = derived().ProjectT(Eigen::Vector3d(X, Y, Z), &pixel) && InImage(pixel);
      if constexpr (Points::kDepthLimits) ok = ok && Z >= points.min_z && Z <= points.max_z;
      uv[i] = pixel;
      valid[i] = ok;
    } else {
      const double w = width(), h = height();
      L u, v;
      simd::MaskOf<L> ok;
      derived().ProjectLanes(X, Y, Z, &u, &v, &ok);
      ok &= (u >= 0.0) & (u <= w) & (v >= 0.0) & (v <= h);
      if constexpr (Points::kDepthLimits) ok &= (Z >= points.min_z) & (Z <= points.max_z);
      simd::StoreInterleaved(u, v, uv[i].data());
      for (int l = 0; l < simd::LaneCount<L>(); ++l) valid[i + l] = ok[l] != 0;
    }
  }

  // Whole groups of lanes, then the remaining points one at a time. `uv` and `valid` are
  // __restrict: they alias nothing the loop reads.
  template <typename L, typename Points>
  VISIM_LANES_INLINE void ProjectLoop(const Points& points, size_t n,
                                      Eigen::Vector2d* __restrict uv,
                                      uint8_t* __restrict valid) const {
    constexpr size_t kWidth = simd::LaneCount<L>();
    size_t i = 0;
    // Two groups per iteration: their long dependency chains (a division, then the distortion
    // polynomial) interleave.
    for (; i + 2 * kWidth <= n; i += 2 * kWidth) {
      ProjectGroup<L>(points, i, uv, valid);
      ProjectGroup<L>(points, i + kWidth, uv, valid);
    }
    for (; i + kWidth <= n; i += kWidth) ProjectGroup<L>(points, i, uv, valid);
    for (; i < n; ++i) ProjectGroup<double>(points, i, uv, valid);
  }

  // Whole groups of lanes of pixels, then the rest one at a time.
  template <typename L>
  VISIM_LANES_INLINE void UnprojectLoop(absl::Span<const Eigen::Vector2d> uv,
                                        Eigen::Vector3d* __restrict bearing,
                                        uint8_t* __restrict valid) const {
    constexpr size_t kWidth = simd::LaneCount<L>();
    size_t i = 0;
    for (; i + kWidth <= uv.size(); i += kWidth) {
      derived().template UnprojectLanes<L>(&uv[i], &bearing[i], &valid[i]);
    }
    for (; i < uv.size(); ++i) valid[i] = derived().UnprojectImpl(uv[i], &bearing[i]);
  }
  __attribute__((target("avx2"))) void UnprojectAvx2(absl::Span<const Eigen::Vector2d> uv,
                                                     Eigen::Vector3d* bearing,
                                                     uint8_t* valid) const {
    UnprojectLoop<simd::Lanes4>(uv, bearing, valid);
  }

  // The loop compiled for AVX2, four points at a time (chosen at run time, simd/isa.h).
  template <typename Points>
  __attribute__((target("avx2"))) void ProjectAvx2(const Points& points, size_t n,
                                                   Eigen::Vector2d* uv, uint8_t* valid) const {
    ProjectLoop<simd::Lanes4>(points, n, uv, valid);
  }
};

namespace camera_internal {

// Smallest s in (0, s_limit] where the polynomial c[0] + c[1] s + c[2] s^2 + ... changes sign
// (from the positive value c[0] = 1), found by a fine scan plus bisection; `s_limit` if none.
// Used for the first radius where a radial distortion stops being monotonic.
double FirstSignChange(const std::vector<double>& c, double s_limit);

}  // namespace camera_internal
}  // namespace visim

#endif  // VISIM_CAMERA_CAMERA_MODEL_IMPL_H_
