#ifndef VISIM_GEOMETRY_CAMERA_FROM_WORLD_H_
#define VISIM_GEOMETRY_CAMERA_FROM_WORLD_H_

// The world-to-camera transform of the visibility rule, p_C = R_CW (p_W - p_WC), with one fixed
// order of operations: the offset first, then each row summed left to right. Every exact
// visibility test (a lens's batch kernels, the brute-force reference, tests) applies it through
// this one definition, for a double or for a vector of doubles (simd/lanes.h), so they all round
// the same way and agree bit for bit.

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "Eigen/Core"
#include "absl/types/span.h"
#include "simd/lanes.h"

namespace visim {

struct CameraFromWorld {
  double r[9];  // R_CW, row major
  double t[3];  // p_WC, the camera centre in W

  static CameraFromWorld Of(const Eigen::Matrix3d& R_CW, const Eigen::Vector3d& p_WC) {
    CameraFromWorld c;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) c.r[3 * i + j] = R_CW(i, j);
      c.t[i] = p_WC(i);
    }
    return c;
  }

  template <typename T>
  VISIM_LANES_INLINE void Apply(const T& x_W, const T& y_W, const T& z_W, T* x_C, T* y_C,
                                T* z_C) const {
    const T dx = x_W - t[0], dy = y_W - t[1], dz = z_W - t[2];
    *x_C = r[0] * dx + r[1] * dy + r[2] * dz;
    *y_C = r[3] * dx + r[4] * dy + r[5] * dz;
    *z_C = r[6] * dx + r[7] * dy + r[8] * dz;
  }

  Eigen::Vector3d operator()(const Eigen::Vector3d& p_W) const {
    Eigen::Vector3d p_C;
    Apply(p_W.x(), p_W.y(), p_W.z(), &p_C.x(), &p_C.y(), &p_C.z());
    return p_C;
  }
};

// ProjectFromWorld (map_camera.h, sensors/camera_model.h) for a lens that only has a batch
// projection of camera-frame points, lens.ProjectBatch(absl::Span<const Eigen::Vector3d> p_C,
// Eigen::Vector2d* uv, uint8_t* valid): transforms a chunk at a time into a stack buffer,
// projects it, and applies the depth limits.
template <typename Lens>
void ProjectFromWorldInChunks(const Lens& lens, const CameraFromWorld& to_camera,
                              const Eigen::Vector3d* const* p_W, size_t n, double min_z,
                              double max_z, Eigen::Vector2d* uv, uint8_t* valid) {
  constexpr size_t kChunk = 64;
  Eigen::Vector3d p_C[kChunk];
  for (size_t begin = 0; begin < n; begin += kChunk) {
    const size_t count = std::min(kChunk, n - begin);
    for (size_t i = 0; i < count; ++i) p_C[i] = to_camera(*p_W[begin + i]);
    lens.ProjectBatch(absl::MakeConstSpan(p_C, count), uv + begin, valid + begin);
    for (size_t i = 0; i < count; ++i) {
      valid[begin + i] &= (p_C[i].z() >= min_z) & (p_C[i].z() <= max_z);
    }
  }
}

}  // namespace visim

#endif  // VISIM_GEOMETRY_CAMERA_FROM_WORLD_H_
