#ifndef VISIM_CAMERA_CAMERA_MODEL_H_
#define VISIM_CAMERA_CAMERA_MODEL_H_

// The lens-model category: maps points in the camera frame C (x right, y down, z forward) to
// pixels and back. Pixel coordinates follow OpenCV/OpenVINS: (0, 0) is the centre of the top-left
// pixel's corner region, u grows right, v grows down.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/types/span.h"
#include "geometry/camera_from_world.h"

namespace visim {

//
// This is the one lens interface: the map layer (visibility queries, map generators), the rig and
// the renderer all use it directly. A lens plugin implements it (camera_model_impl.h does most of
// the work for scalar-templated models; features/test/test_scene.h shows a lens written on it
// directly).
//
// Thread safety: once built, a lens is read concurrently. Its const methods are called from
// several threads at once (each camera's lookahead thread, the main thread, the renderer's rows),
// so they must not modify shared state. //tests:plugin_conformance_test drives every registered
// lens from two threads; run it under ThreadSanitizer
// (`bazel test --config=tsan //tests:plugin_conformance_test`).
class CameraModel {
 public:
  static constexpr char kCategory[] = "camera_model";
  static constexpr char kCategoryDescription[] =
      "lens models: project 3D points in the camera frame to pixels (with Jacobian) and back";

  virtual ~CameraModel() = default;

  // Projects `p_C`. Returns the model's own validity (in front where the model needs it, inside
  // the region where the distortion is one-to-one); image bounds are NOT part of it, see
  // InImage(). `uv` (and `J_p` = d uv / d p_C when not null) are written only when valid.
  virtual bool Project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv,
                       Eigen::Matrix<double, 2, 3>* J_p = nullptr) const = 0;

  // The unit bearing in C that projects to `uv`. False when `uv` is outside the model's image
  // of its valid region, or when an iterative inverse does not converge.
  virtual bool Unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const = 0;

  // Hot path: projects every point with one virtual call. `valid[i]` is Project()'s validity
  // AND InImage(); `uv[i]` is Project()'s pixel (bit for bit) wherever the model validity holds,
  // and may be overwritten with a meaningless value elsewhere.
  virtual void ProjectBatch(absl::Span<const Eigen::Vector3d> p_C, Eigen::Vector2d* uv,
                            uint8_t* valid) const = 0;

  // The hot path of a visibility query, for the points *p_W[0..n) of a world frame: with
  // p_C = to_camera(*p_W[i]), valid[i] is min_z <= p_C.z() <= max_z AND ProjectBatch's validity
  // of p_C, and uv[i] its pixel (bit for bit what ProjectBatch gives for that p_C). The default
  // transforms and calls ProjectBatch; the built-in models fuse the two.
  virtual void ProjectFromWorld(const CameraFromWorld& to_camera, const Eigen::Vector3d* const* p_W,
                                size_t n, double min_z, double max_z, Eigen::Vector2d* uv,
                                uint8_t* valid) const {
    ProjectFromWorldInChunks(*this, to_camera, p_W, n, min_z, max_z, uv, valid);
  }

  // Intrinsics in the order of the config: fx, fy, cx, cy, then the distortion array.
  virtual std::vector<double> intrinsics() const = 0;
  // The registered type name ("pinhole_radtan", ...).
  virtual const char* type() const = 0;

  int width() const { return width_; }
  int height() const { return height_; }
  // Inside the image rectangle [0, width] x [0, height] (closed, as OpenVINS's simulator).
  bool InImage(const Eigen::Vector2d& uv) const {
    return uv.x() >= 0.0 && uv.x() <= width_ && uv.y() >= 0.0 && uv.y() <= height_;
  }

 protected:
  CameraModel(int width, int height) : width_(width), height_(height) {}

 private:
  int width_;
  int height_;
};

}  // namespace visim

#endif  // VISIM_CAMERA_CAMERA_MODEL_H_
