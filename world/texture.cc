#include "world/texture.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace visim {

Texture::Texture(int width, int height, std::vector<uint8_t> pixels, Wrap wrap) : wrap_(wrap) {
  levels_.push_back(Level{width, height, static_cast<float>(width), static_cast<float>(height), 0,
                          std::move(pixels)});
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Level& fine = levels_.back();
    Level coarse;
    coarse.width = std::max(1, fine.width / 2);
    coarse.height = std::max(1, fine.height / 2);
    coarse.width_f = static_cast<float>(coarse.width);
    coarse.height_f = static_cast<float>(coarse.height);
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
  for (Level& level : levels_) {
    level.tiles_x = (level.width + 7) / 8;
    const int tiles_y = (level.height + 7) / 8;
    std::vector<uint8_t> tiled(static_cast<size_t>(level.tiles_x) * tiles_y * 64, 0);
    for (int y = 0; y < level.height; ++y) {
      for (int x = 0; x < level.width; ++x) {
        tiled[Index(level, x, y)] = level.pixels[static_cast<size_t>(y) * level.width + x];
      }
    }
    level.pixels = std::move(tiled);
  }
}

std::vector<uint8_t> Texture::LevelImage(int level) const {
  const Level& l = levels_[level];
  std::vector<uint8_t> image(static_cast<size_t>(l.width) * l.height);
  for (int y = 0; y < l.height; ++y) {
    for (int x = 0; x < l.width; ++x)
      image[static_cast<size_t>(y) * l.width + x] = Texel(level, x, y);
  }
  return image;
}

}  // namespace visim
