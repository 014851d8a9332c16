#ifndef VISIM_FEATURES_MAP_CAMERA_H_
#define VISIM_FEATURES_MAP_CAMERA_H_

// What the map layer needs to know of a camera, without depending on the sensor layer: a lens it
// can project through (one call per batch) and unproject with. sensors/ adapts its camera models
// to it; tests can implement it directly.

#include <cstddef>
#include <cstdint>

#include "Eigen/Core"
#include "absl/types/span.h"
#include "geometry/camera_from_world.h"

namespace visim {

class MapCamera {
 public:
  virtual ~MapCamera() = default;
  virtual int width() const = 0;
  virtual int height() const = 0;
  // valid[i]: the lens model accepts p_C[i] AND its pixel lies in the image; uv[i] is then set.
  virtual void ProjectBatch(absl::Span<const Eigen::Vector3d> p_C, Eigen::Vector2d* uv,
                            uint8_t* valid) const = 0;
  // The hot path of a visibility query, for the points *p_W[0..n) of the world frame: with
  // p_C = to_camera(*p_W[i]), valid[i] is min_z <= p_C.z() <= max_z AND ProjectBatch's validity
  // of p_C, and uv[i] its pixel. The default transforms and calls ProjectBatch; a lens can fuse
  // the two.
  virtual void ProjectFromWorld(const CameraFromWorld& to_camera, const Eigen::Vector3d* const* p_W,
                                size_t n, double min_z, double max_z, Eigen::Vector2d* uv,
                                uint8_t* valid) const {
    ProjectFromWorldInChunks(*this, to_camera, p_W, n, min_z, max_z, uv, valid);
  }
  // Unit bearing in C of a pixel; false where the lens has none.
  virtual bool Unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing_C) const = 0;
};

}  // namespace visim

#endif  // VISIM_FEATURES_MAP_CAMERA_H_
