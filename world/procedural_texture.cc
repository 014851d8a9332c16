#include "world/procedural_texture.h"

#include <algorithm>

#include "noise/random_stream.h"

namespace visim {
namespace {

// Uniform in [0, 1) from a lattice point: one SplitMix64 mix of the key.
float LatticeValue(uint64_t key, int64_t ix, int64_t iy) {
  const uint64_t h = SplitMix64Mix(key ^ (static_cast<uint64_t>(ix) * 0x9e3779b97f4a7c15ULL) ^
                                   (static_cast<uint64_t>(iy) * 0xc2b2ae3d27d4eb4fULL));
  return static_cast<float>(h >> 40) * (1.0f / 16777216.0f);
}

float SmoothStep(float a) { return a * a * (3.0f - 2.0f * a); }

// Value noise of one octave with lattice cells of `cell` texels, at texel centre (x, y).
float ValueNoise(uint64_t key, int cell, int x, int y) {
  const int64_t ix = x / cell, iy = y / cell;
  const float ax = SmoothStep((static_cast<float>(x - ix * cell) + 0.5f) / cell);
  const float ay = SmoothStep((static_cast<float>(y - iy * cell) + 0.5f) / cell);
  const float v00 = LatticeValue(key, ix, iy), v10 = LatticeValue(key, ix + 1, iy);
  const float v01 = LatticeValue(key, ix, iy + 1), v11 = LatticeValue(key, ix + 1, iy + 1);
  const float top = v00 + ax * (v10 - v00), bottom = v01 + ax * (v11 - v01);
  return top + ay * (bottom - top);
}

// Octave cell sizes in texels: 1 m, halving, down to 4 texels.
std::vector<int> OctaveCells(double texels_per_m) {
  std::vector<int> cells;
  for (double cell = texels_per_m; cell >= 4.0; cell *= 0.5)
    cells.push_back(static_cast<int>(cell));
  if (cells.empty()) cells.push_back(4);
  return cells;
}

void FillNoise(uint64_t key, double texels_per_m, int width, int height, std::vector<float>* v) {
  const std::vector<int> cells = OctaveCells(texels_per_m);
  const float scale = 1.0f / static_cast<float>(cells.size());
  for (size_t o = 0; o < cells.size(); ++o) {
    const uint64_t octave_key = SplitMix64Mix(key + o);
    for (int y = 0; y < height; ++y) {
      float* row = v->data() + static_cast<size_t>(y) * width;
      for (int x = 0; x < width; ++x) row[x] += scale * ValueNoise(octave_key, cells[o], x, y);
    }
  }
  // A sum of octaves clusters around 0.5: stretch it back to most of [0, 1].
  const float stretch = 0.9f * static_cast<float>(cells.size() > 1 ? 2.0 : 1.0);
  for (float& value : *v) value = std::clamp(0.5f + stretch * (value - 0.5f), 0.02f, 0.98f);
}

void PaintBlobs(RandomStream* random, double texels_per_m, int width, int height,
                std::vector<float>* v) {
  const double area_m2 = static_cast<double>(width) * height / (texels_per_m * texels_per_m);
  constexpr double kCoverage = 0.12;  // of the surface, per size octave
  for (double size_m = 0.8; size_m * texels_per_m >= 4.0; size_m *= 0.5) {
    const int64_t count = static_cast<int64_t>(kCoverage * area_m2 / (size_m * size_m) + 0.5);
    for (int64_t b = 0; b < count; ++b) {
      const double cx = random->Uniform(0.0, width), cy = random->Uniform(0.0, height);
      const double hw = 0.5 * size_m * texels_per_m * random->Uniform(0.4, 1.0);
      const double hh = 0.5 * size_m * texels_per_m * random->Uniform(0.4, 1.0);
      const float grey = static_cast<float>(random->Uniform(0.05, 0.95));
      const bool disk = random->Uniform() < 0.3;
      const int x0 = std::max(0, static_cast<int>(cx - hw)),
                x1 = std::min(width, static_cast<int>(cx + hw) + 1);
      const int y0 = std::max(0, static_cast<int>(cy - hh)),
                y1 = std::min(height, static_cast<int>(cy + hh) + 1);
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          const double dx = (x + 0.5 - cx) / hw, dy = (y + 0.5 - cy) / hh;
          const bool inside =
              disk ? dx * dx + dy * dy <= 1.0 : (dx >= -1.0 && dx < 1.0 && dy >= -1.0 && dy < 1.0);
          if (inside) (*v)[static_cast<size_t>(y) * width + x] = grey;
        }
      }
    }
  }
}

}  // namespace

std::vector<uint8_t> MakeProceduralTexture(const ProceduralTextureParams& params, uint64_t seed,
                                           const std::string& surface_name, int width, int height) {
  const size_t n = static_cast<size_t>(width) * height;
  const std::string& pattern = params.pattern;
  const uint64_t key = SplitMix64Mix(seed) ^ Fnv1a64(surface_name);
  std::vector<float> v(n, pattern == "blobs" || pattern == "checker" ? 0.5f : 0.0f);
  if (pattern == "noise" || pattern == "mixed")
    FillNoise(key, params.texels_per_m, width, height, &v);
  if (pattern == "blobs" || pattern == "mixed") {
    RandomStream random(seed, "world/" + surface_name + "/blobs");
    PaintBlobs(&random, params.texels_per_m, width, height, &v);
  }
  if (pattern == "checker" || pattern == "mixed") {
    const double square = params.checker_m * params.texels_per_m;
    const float low = pattern == "checker" ? 0.1f : 0.7f, high = pattern == "checker" ? 0.9f : 1.0f;
    for (int y = 0; y < height; ++y) {
      const int64_t cy = static_cast<int64_t>((y + 0.5) / square);
      for (int x = 0; x < width; ++x) {
        const int64_t cx = static_cast<int64_t>((x + 0.5) / square);
        float& value = v[static_cast<size_t>(y) * width + x];
        const float factor = ((cx + cy) & 1) ? low : high;
        value = pattern == "checker" ? factor : value * factor;
      }
    }
  }
  std::vector<uint8_t> texels(n);
  for (size_t i = 0; i < n; ++i) {
    texels[i] = static_cast<uint8_t>(std::clamp(v[i], 0.0f, 1.0f) * 255.0f + 0.5f);
  }
  return texels;
}

}  // namespace visim
