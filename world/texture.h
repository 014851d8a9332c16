#ifndef VISIM_WORLD_TEXTURE_H_
#define VISIM_WORLD_TEXTURE_H_

// A grey-level texture with its mip pyramid, sampled with trilinear filtering.
//
// Texture coordinates (s, t) span [0, 1] over the image: s grows to the right, t grows DOWN the
// image rows (an OBJ file's `vt` has its v growing up; its loader flips it). Texel (i, j) covers
// [i, i + 1) x [j, j + 1) in level-0 texel units, so its centre is at s = (i + 0.5) / width.
// Intensities are linear radiance in [0, 1], stored as 8-bit.

#include <cstdint>
#include <vector>

namespace visim {

class Texture {
 public:
  enum class Wrap { kClamp, kRepeat };

  Texture() = default;
  // `pixels` is width x height, row-major. Builds the mip pyramid (2x2 box filter, odd sizes
  // keep their last row / column) down to 1 x 1.
  Texture(int width, int height, std::vector<uint8_t> pixels, Wrap wrap);

  int width() const { return levels_.empty() ? 0 : levels_[0].width; }
  int height() const { return levels_.empty() ? 0 : levels_[0].height; }
  int num_levels() const { return static_cast<int>(levels_.size()); }
  Wrap wrap() const { return wrap_; }
  const uint8_t* level_pixels(int level) const { return levels_[level].pixels.data(); }
  int level_width(int level) const { return levels_[level].width; }
  int level_height(int level) const { return levels_[level].height; }

  // Bilinear sample of one level at (s, t), in [0, 1].
  float SampleLevel(int level, float s, float t) const;
  // Trilinear sample: `lod` is log2 of the sample footprint in level-0 texels (<= 0 is level 0).
  float Sample(float s, float t, float lod) const;

 private:
  struct Level {
    int width = 0, height = 0;
    std::vector<uint8_t> pixels;
  };
  int Address(int i, int n) const;

  std::vector<Level> levels_;
  Wrap wrap_ = Wrap::kClamp;
};

}  // namespace visim

#endif  // VISIM_WORLD_TEXTURE_H_
