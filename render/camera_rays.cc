#include "render/camera_rays.h"

#include <algorithm>
#include <cmath>

#include "Eigen/Geometry"

namespace visim {
namespace {

// The angle between the bearings of two pixel centres, or -1 when either has none.
double AngleBetween(const CameraModel& lens, double u0, double v0, double u1, double v1) {
  Eigen::Vector3d a, b;
  if (!lens.Unproject(Eigen::Vector2d(u0, v0), &a) ||
      !lens.Unproject(Eigen::Vector2d(u1, v1), &b)) {
    return -1.0;
  }
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

CameraRays::CameraRays(const CameraModel& lens, int supersampling)
    : width_(lens.width()), height_(lens.height()), n_(supersampling) {
  bearings_.assign(3 * static_cast<size_t>(height_) * samples_per_row(), 0.0f);
  pixel_angle_.assign(static_cast<size_t>(width_) * height_, 0.0f);
  radius2_.assign(static_cast<size_t>(width_) * height_, 0.0f);
  const double cx = 0.5 * (width_ - 1), cy = 0.5 * (height_ - 1);
  const double corner2 = cx * cx + cy * cy;
  for (int r = 0; r < height_; ++r) {
    for (int c = 0; c < width_; ++c) {
      for (int j = 0; j < n_; ++j) {
        for (int i = 0; i < n_; ++i) {
          const Eigen::Vector2d uv(c + (i + 0.5) / n_ - 0.5, r + (j + 0.5) / n_ - 0.5);
          Eigen::Vector3d b;
          if (!lens.Unproject(uv, &b)) continue;
          b.normalize();
          float* out = &bearings_[3 * (static_cast<size_t>(r) * samples_per_row() +
                                       (static_cast<size_t>(c) * n_ * n_ + j * n_ + i))];
          out[0] = static_cast<float>(b.x());
          out[1] = static_cast<float>(b.y());
          out[2] = static_cast<float>(b.z());
        }
      }
      // The larger of the angles to the right and down neighbours (the left / up one at the
      // last column / row), so the footprint is never underestimated.
      const double du = c + 1 < width_ ? 1.0 : -1.0, dv = r + 1 < height_ ? 1.0 : -1.0;
      const double angle =
          std::max(AngleBetween(lens, c, r, c + du, r), AngleBetween(lens, c, r, c, r + dv));
      pixel_angle_[static_cast<size_t>(r) * width_ + c] = static_cast<float>(std::max(angle, 0.0));
      radius2_[static_cast<size_t>(r) * width_ + c] =
          static_cast<float>(((c - cx) * (c - cx) + (r - cy) * (r - cy)) / corner2);
    }
  }
}

}  // namespace visim
