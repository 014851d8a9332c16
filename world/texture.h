#ifndef VISIM_WORLD_TEXTURE_H_
#define VISIM_WORLD_TEXTURE_H_

// A grey-level texture with its mip pyramid, sampled with trilinear filtering.
//
// Texture coordinates (s, t) span [0, 1] over the image: s grows to the right, t grows DOWN the
// image rows (an OBJ file's `vt` has its v growing up; its loader flips it). Texel (i, j) covers
// [i, i + 1) x [j, j + 1) in level-0 texel units, so its centre is at s = (i + 0.5) / width.
// Intensities are linear radiance in [0, 1], stored as 8-bit.

#include <cstddef>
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
    float width_f = 0, height_f = 0;
    std::vector<uint8_t> pixels;
  };
  int Address(int i, int n) const;

  std::vector<Level> levels_;
  Wrap wrap_ = Wrap::kClamp;
};

// Inline: the renderer calls these once or twice per ray.

inline int Texture::Address(int i, int n) const {
  if (static_cast<unsigned>(i) < static_cast<unsigned>(n)) return i;  // the common case
  if (wrap_ == Wrap::kRepeat) {
    i %= n;
    return i < 0 ? i + n : i;
  }
  return i < 0 ? 0 : n - 1;
}

inline float Texture::SampleLevel(int level, float s, float t) const {
  const Level& l = levels_[level];
  const float x = s * l.width_f - 0.5f;
  const float y = t * l.height_f - 0.5f;
  // floor() without the library call: truncation, one down for negatives.
  int ix = static_cast<int>(x), iy = static_cast<int>(y);
  ix -= x < static_cast<float>(ix);
  iy -= y < static_cast<float>(iy);
  const float ax = x - static_cast<float>(ix), ay = y - static_cast<float>(iy);
  const int x0 = Address(ix, l.width), x1 = Address(ix + 1, l.width);
  const int y0 = Address(iy, l.height), y1 = Address(iy + 1, l.height);
  const uint8_t* row0 = l.pixels.data() + static_cast<size_t>(y0) * l.width;
  const uint8_t* row1 = l.pixels.data() + static_cast<size_t>(y1) * l.width;
  const float a = row0[x0], b = row0[x1], c = row1[x0], d = row1[x1];
  const float top = a + ax * (b - a);
  const float bottom = c + ax * (d - c);
  return (top + ay * (bottom - top)) * (1.0f / 255.0f);
}

inline float Texture::Sample(float s, float t, float lod) const {
  if (!(lod > 0.0f)) return SampleLevel(0, s, t);
  const int last = num_levels() - 1;
  if (lod >= static_cast<float>(last)) return SampleLevel(last, s, t);
  const int fine = static_cast<int>(lod);
  const float blend = lod - static_cast<float>(fine);
  const float a = SampleLevel(fine, s, t);
  if (blend == 0.0f) return a;
  return a + blend * (SampleLevel(fine + 1, s, t) - a);
}

}  // namespace visim

#endif  // VISIM_WORLD_TEXTURE_H_
