#include "world/texture.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace visim {
namespace {

constexpr float kInv255 = 1.0f / 255.0f;

}  // namespace

Texture::Texture(int width, int height, std::vector<uint8_t> pixels, Wrap wrap) : wrap_(wrap) {
  levels_.push_back(Level{width, height, std::move(pixels)});
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Level& fine = levels_.back();
    Level coarse;
    coarse.width = std::max(1, fine.width / 2);
    coarse.height = std::max(1, fine.height / 2);
    coarse.pixels.resize(static_cast<size_t>(coarse.width) * coarse.height);
    for (int y = 0; y < coarse.height; ++y) {
      const int y0 = std::min(2 * y, fine.height - 1), y1 = std::min(2 * y + 1, fine.height - 1);
      for (int x = 0; x < coarse.width; ++x) {
        const int x0 = std::min(2 * x, fine.width - 1), x1 = std::min(2 * x + 1, fine.width - 1);
        const uint8_t* p = fine.pixels.data();
        const int sum = p[y0 * fine.width + x0] + p[y0 * fine.width + x1] +
                        p[y1 * fine.width + x0] + p[y1 * fine.width + x1];
        coarse.pixels[static_cast<size_t>(y) * coarse.width + x] =
            static_cast<uint8_t>((sum + 2) / 4);
      }
    }
    levels_.push_back(std::move(coarse));
  }
}

int Texture::Address(int i, int n) const {
  if (wrap_ == Wrap::kRepeat) {
    i %= n;
    return i < 0 ? i + n : i;
  }
  return std::clamp(i, 0, n - 1);
}

float Texture::SampleLevel(int level, float s, float t) const {
  const Level& l = levels_[level];
  const float x = s * static_cast<float>(l.width) - 0.5f;
  const float y = t * static_cast<float>(l.height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  const int x0 = Address(ix, l.width), x1 = Address(ix + 1, l.width);
  const int y0 = Address(iy, l.height), y1 = Address(iy + 1, l.height);
  const uint8_t* row0 = l.pixels.data() + static_cast<size_t>(y0) * l.width;
  const uint8_t* row1 = l.pixels.data() + static_cast<size_t>(y1) * l.width;
  const float top = row0[x0] + ax * (static_cast<float>(row0[x1]) - row0[x0]);
  const float bottom = row1[x0] + ax * (static_cast<float>(row1[x1]) - row1[x0]);
  return (top + ay * (bottom - top)) * kInv255;
}

float Texture::Sample(float s, float t, float lod) const {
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
