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

// How tools outside visim name a lens. Each lens declares its own; a writer of a format refuses a
// lens whose name for that format is empty rather than writing it as some other model.
struct LensNames {
  // Kalibr's camera_model ("pinhole", "ds", "eucm", ...) and distortion_model ("radtan",
  // "equidistant", "none"). Kalibr lists the projection parameters of ds and eucm (xi alpha;
  // alpha beta) in `intrinsics` before fu fv pu pv: that many leading entries of the distortion
  // array go there instead of into distortion_coeffs.
  std::string kalibr_camera_model;
  std::string kalibr_distortion_model;
  int kalibr_leading_intrinsics = 0;
  // OpenVINS's distortion_model ("radtan" or "equidistant", always four coefficients); empty
  // where OpenVINS has no such lens.
  std::string openvins_distortion_model;
  // EuRoC sensor.yaml's distortion_model ("radial-tangential", "equidistant", ...).
  std::string euroc_distortion_model;
  // ROS sensor_msgs/CameraInfo distortion_model ("plumb_bob", "equidistant"); empty where ROS has
  // no name for the lens.
  std::string ros_distortion_model;
};

// One intrinsic that a calibration perturbation may jitter: a key of the lens's config, the
// element of an array key (-1 for a plain number), and which perturbation magnitude applies.
struct LensIntrinsic {
  enum class Kind { kPixels, kDistortion };
  std::string key;
  int index = -1;
  Kind kind = Kind::kPixels;
};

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

  // Unproject() of each uv[i] with one virtual call: valid[i] is its result and bearing[i] its
  // bearing, bit for bit; bearing[i] is meaningless where valid[i] is 0. A lens with an iterative
  // inverse runs it on lanes of pixels here (radtan does); the default loops.
  virtual void UnprojectBatch(absl::Span<const Eigen::Vector2d> uv, Eigen::Vector3d* bearing,
                              uint8_t* valid) const {
    for (size_t i = 0; i < uv.size(); ++i) valid[i] = Unproject(uv[i], &bearing[i]);
  }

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

  // The lens's names in other tools' files. The default names nothing, so a lens that does not
  // declare them cannot be written to a calibration file (the writer says so).
  virtual LensNames names() const { return {}; }
  // The intrinsics a calibration perturbation jitters, in the order it draws them. The default
  // declares none, so perturbing such a lens is an error rather than a silent no-op.
  virtual std::vector<LensIntrinsic> perturbable_intrinsics() const { return {}; }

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
