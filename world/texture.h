#ifndef VISIM_WORLD_TEXTURE_H_
#define VISIM_WORLD_TEXTURE_H_

// A grey-level texture with its mip pyramid, sampled with trilinear filtering.
//
// Texture coordinates (s, t) span [0, 1] over the image: s grows to the right, t grows DOWN the
// image rows (an OBJ file's `vt` has its v growing up; its loader flips it). Texel (i, j) covers
// [i, i + 1) x [j, j + 1) in level-0 texel units, so its centre is at s = (i + 0.5) / width.
// Intensities are linear radiance in [0, 1], stored as 8-bit, each level in 8 x 8 texel tiles of
// 64 bytes: a bilinear sample's four texels then usually share one cache line, where rows of a
// long wall's texture would be kilobytes apart. All levels live in one array (32-bit offsets),
// so eight samples at different levels can be fetched with one gather per corner.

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
  // Texel (x, y) of a level (0 <= x < level_width, 0 <= y < level_height).
  uint8_t Texel(int level, int x, int y) const {
    return texels_[levels_[level].offset + Index(levels_[level], x, y)];
  }
  // A level as a row-major image (a copy).
  std::vector<uint8_t> LevelImage(int level) const;
  int level_width(int level) const { return levels_[level].width; }
  int level_height(int level) const { return levels_[level].height; }

  // Bilinear sample of one level at (s, t), in [0, 1].
  float SampleLevel(int level, float s, float t) const;
  // Trilinear sample: `lod` is log2 of the sample footprint in level-0 texels (<= 0 is level 0).
  float Sample(float s, float t, float lod) const;

  // Whether SampleAvx2 serves this texture: clamped (a repeating wrap needs a modulo that the
  // lanes do not have), small enough for 32-bit gather offsets, at most 16 levels (32768
  // texels a side).
  bool HasLaneSampling() const { return lane_sampling_; }
  // Eight Sample()s at once with AVX2 gathers, the same bits lane by lane (the same IEEE
  // operations in the same order, no fused multiply-adds). Only where HasLaneSampling() and the
  // processor has AVX2 (simd::ActiveIsa()). Lanes with NaN coordinates read texel 0 and give NaN.
  void SampleAvx2(const float* s, const float* t, const float* lod, float* out) const;

 private:
  struct Level {
    int32_t width = 0, height = 0;
    float width_f = 0, height_f = 0;
    int32_t tiles_x = 0;
    size_t offset = 0;  // of the level's first tile in texels_
  };
  static size_t Index(const Level& l, int x, int y) {
    return ((static_cast<size_t>(y >> 3) * l.tiles_x + (x >> 3)) << 6) + ((y & 7) << 3) + (x & 7);
  }
  int Address(int i, int n) const;

  std::vector<Level> levels_;
  // The levels' fields again, one array of kLaneLevels per field, for the lanes' look-ups (two
  // in-register permutes each, where a gather would cost more).
  static constexpr int kLaneLevels = 16;
  struct LaneLevels {
    int32_t width[kLaneLevels] = {}, height[kLaneLevels] = {}, tiles_x[kLaneLevels] = {},
            offset[kLaneLevels] = {};
    float width_f[kLaneLevels] = {}, height_f[kLaneLevels] = {};
  };
  LaneLevels lane_levels_;
  std::vector<uint8_t> texels_;  // every level, tiled; 3 bytes of padding for 32-bit gathers
  Wrap wrap_ = Wrap::kClamp;
  bool lane_sampling_ = false;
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
  const uint8_t* p = texels_.data() + l.offset;
  const float a = p[Index(l, x0, y0)], b = p[Index(l, x1, y0)];
  const float c = p[Index(l, x0, y1)], d = p[Index(l, x1, y1)];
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
