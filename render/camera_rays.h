#ifndef VISIM_RENDER_CAMERA_RAYS_H_
#define VISIM_RENDER_CAMERA_RAYS_H_

// A camera's primary rays, computed once: for each pixel n x n sample bearings from the lens
// model's own Unproject (so every lens renders, fisheye beyond 90 degrees included), and the
// angle one pixel spans there (for the texture's mip level).
//
// Pixel (c, r) has its centre at uv = (c, r) (the lens convention); sample (i, j) of n x n sits
// at uv = (c + (i + 0.5) / n - 0.5, r + (j + 0.5) / n - 0.5).

#include <cstdint>
#include <vector>

#include "camera/camera_model.h"

namespace visim {

class CameraRays {
 public:
  CameraRays(const CameraModel& lens, int supersampling);

  int width() const { return width_; }
  int height() const { return height_; }
  int samples_per_pixel() const { return n_ * n_; }
  int samples_per_row() const { return width_ * n_ * n_; }
  // Sample k of row r (pixel k / samples_per_pixel()): a unit bearing in C, or all zero where
  // the lens has no ray.
  const float* bearing(int r, int k) const {
    return &bearings_[3 * (static_cast<size_t>(r) * samples_per_row() + k)];
  }
  // The angle [rad] between the rays of neighbouring pixels at pixel (c, r).
  float pixel_angle(int c, int r) const {
    return pixel_angle_[static_cast<size_t>(r) * width_ + c];
  }
  // Row r's pixel angles, indexed by column.
  const float* pixel_angle_row(int r) const {
    return &pixel_angle_[static_cast<size_t>(r) * width_];
  }
  // Squared distance of pixel (c, r) from the image centre over that of a corner (for
  // vignetting), in [0, 1].
  float radius2(int c, int r) const { return radius2_[static_cast<size_t>(r) * width_ + c]; }
  const float* radius2_row(int r) const { return &radius2_[static_cast<size_t>(r) * width_]; }

 private:
  int width_, height_, n_;
  std::vector<float> bearings_;
  std::vector<float> pixel_angle_;
  std::vector<float> radius2_;
};

}  // namespace visim

#endif  // VISIM_RENDER_CAMERA_RAYS_H_
