#include "world/texture.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace visim {
namespace {

// Bytes past the last texel that a 32-bit gather of the last texel reads.
constexpr size_t kGatherPadding = 3;

}  // namespace

Texture::Texture(int width, int height, std::vector<uint8_t> pixels, Wrap wrap) : wrap_(wrap) {
  // The row-major levels, finest first.
  std::vector<std::vector<uint8_t>> images;
  levels_.push_back(Level{width, height, static_cast<float>(width), static_cast<float>(height)});
  images.push_back(std::move(pixels));
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Level& fine = levels_.back();
    const uint8_t* p = images.back().data();
    Level coarse;
    coarse.width = std::max(1, fine.width / 2);
    coarse.height = std::max(1, fine.height / 2);
    coarse.width_f = static_cast<float>(coarse.width);
    coarse.height_f = static_cast<float>(coarse.height);
    std::vector<uint8_t> image(static_cast<size_t>(coarse.width) * coarse.height);
    for (int y = 0; y < coarse.height; ++y) {
      const int y0 = std::min(2 * y, fine.height - 1), y1 = std::min(2 * y + 1, fine.height - 1);
      for (int x = 0; x < coarse.width; ++x) {
        const int x0 = std::min(2 * x, fine.width - 1), x1 = std::min(2 * x + 1, fine.width - 1);
        const int sum = p[y0 * fine.width + x0] + p[y0 * fine.width + x1] +
                        p[y1 * fine.width + x0] + p[y1 * fine.width + x1];
        image[static_cast<size_t>(y) * coarse.width + x] = static_cast<uint8_t>((sum + 2) / 4);
      }
    }
    levels_.push_back(coarse);
    images.push_back(std::move(image));
  }
  size_t total = 0;
  for (Level& level : levels_) {
    level.tiles_x = (level.width + 7) / 8;
    const size_t tiles_y = (level.height + 7) / 8;
    level.offset = total;
    total += static_cast<size_t>(level.tiles_x) * tiles_y * 64;
  }
  lane_sampling_ =
      wrap_ == Wrap::kClamp && levels_.size() <= kLaneLevels &&
      total + kGatherPadding <= static_cast<size_t>(std::numeric_limits<int32_t>::max());
  texels_.assign(total + kGatherPadding, 0);
  for (size_t k = 0; k < levels_.size(); ++k) {
    const Level& level = levels_[k];
    uint8_t* tiled = texels_.data() + level.offset;
    for (int y = 0; y < level.height; ++y) {
      for (int x = 0; x < level.width; ++x) {
        tiled[Index(level, x, y)] = images[k][static_cast<size_t>(y) * level.width + x];
      }
    }
    if (lane_sampling_) {
      lane_levels_.width[k] = level.width;
      lane_levels_.height[k] = level.height;
      lane_levels_.tiles_x[k] = level.tiles_x;
      lane_levels_.offset[k] = static_cast<int32_t>(level.offset);
      lane_levels_.width_f[k] = level.width_f;
      lane_levels_.height_f[k] = level.height_f;
    }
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

#if defined(__x86_64__) || defined(__i386__)

namespace {

#define VISIM_AVX2 __attribute__((target("avx2"))) inline

// min(max(i, 0), n - 1): Address() of a clamped texture.
VISIM_AVX2 __m256i ClampLanes(__m256i i, __m256i n) {
  return _mm256_min_epi32(_mm256_max_epi32(i, _mm256_setzero_si256()),
                          _mm256_sub_epi32(n, _mm256_set1_epi32(1)));
}

// Index() = ((y >> 3) * tiles_x + (x >> 3)) * 64 + (y & 7) * 8 + (x & 7), as a row part (plus
// the level's offset) and a column part.
VISIM_AVX2 __m256i RowPart(__m256i base, __m256i tiles_x, __m256i y) {
  return _mm256_add_epi32(
      base,
      _mm256_add_epi32(_mm256_slli_epi32(_mm256_mullo_epi32(_mm256_srli_epi32(y, 3), tiles_x), 6),
                       _mm256_slli_epi32(_mm256_and_si256(y, _mm256_set1_epi32(7)), 3)));
}
VISIM_AVX2 __m256i ColumnPart(__m256i x) {
  return _mm256_add_epi32(_mm256_slli_epi32(_mm256_srli_epi32(x, 3), 6),
                          _mm256_and_si256(x, _mm256_set1_epi32(7)));
}

// The texels at byte offsets `index`, as floats.
VISIM_AVX2 __m256 FetchLanes(const uint8_t* texels, __m256i index) {
  const __m256i word = _mm256_i32gather_epi32(reinterpret_cast<const int*>(texels), index, 1);
  return _mm256_cvtepi32_ps(_mm256_and_si256(word, _mm256_set1_epi32(0xff)));
}

// floor(x) as truncation, one down where truncation went up (the compare's all-ones lanes are
// -1).
VISIM_AVX2 __m256i FloorLanes(__m256 x) {
  const __m256i i = _mm256_cvttps_epi32(x);
  return _mm256_add_epi32(i,
                          _mm256_castps_si256(_mm256_cmp_ps(x, _mm256_cvtepi32_ps(i), _CMP_LT_OQ)));
}

// table[level] for each lane, levels < 16: two permutes and a blend.
VISIM_AVX2 __m256i LookUpLanes(const int32_t* table, __m256i level) {
  const __m256i low = _mm256_permutevar8x32_epi32(
      _mm256_loadu_si256(reinterpret_cast<const __m256i*>(table)), level);
  const __m256i high = _mm256_permutevar8x32_epi32(
      _mm256_loadu_si256(reinterpret_cast<const __m256i*>(table + 8)), level);
  return _mm256_blendv_epi8(low, high, _mm256_cmpgt_epi32(level, _mm256_set1_epi32(7)));
}
VISIM_AVX2 __m256 LookUpLanes(const float* table, __m256i level) {
  return _mm256_castsi256_ps(LookUpLanes(reinterpret_cast<const int32_t*>(table), level));
}

// The eight lanes of one level each (`level` per lane), bilinear: SampleLevel()'s operations.
// Lanes with NaN coordinates truncate to INT_MIN and clamp to texel 0.
template <typename Levels>
VISIM_AVX2 __m256 SampleLevelLanes(const uint8_t* texels, const Levels& levels, __m256i level,
                                   __m256 s, __m256 t) {
  const __m256 half = _mm256_set1_ps(0.5f);
  const __m256i one = _mm256_set1_epi32(1);
  const __m256i w = LookUpLanes(levels.width, level);
  const __m256i h = LookUpLanes(levels.height, level);
  const __m256i tx = LookUpLanes(levels.tiles_x, level);
  const __m256i base = LookUpLanes(levels.offset, level);
  const __m256 x = _mm256_sub_ps(_mm256_mul_ps(s, LookUpLanes(levels.width_f, level)), half);
  const __m256 y = _mm256_sub_ps(_mm256_mul_ps(t, LookUpLanes(levels.height_f, level)), half);
  const __m256i ix = FloorLanes(x), iy = FloorLanes(y);
  const __m256 ax = _mm256_sub_ps(x, _mm256_cvtepi32_ps(ix));
  const __m256 ay = _mm256_sub_ps(y, _mm256_cvtepi32_ps(iy));
  const __m256i x0 = ClampLanes(ix, w), x1 = ClampLanes(_mm256_add_epi32(ix, one), w);
  const __m256i y0 = ClampLanes(iy, h), y1 = ClampLanes(_mm256_add_epi32(iy, one), h);
  const __m256i r0 = RowPart(base, tx, y0), r1 = RowPart(base, tx, y1);
  const __m256i c0 = ColumnPart(x0), c1 = ColumnPart(x1);
  const __m256 a = FetchLanes(texels, _mm256_add_epi32(r0, c0));
  const __m256 b = FetchLanes(texels, _mm256_add_epi32(r0, c1));
  const __m256 c = FetchLanes(texels, _mm256_add_epi32(r1, c0));
  const __m256 d = FetchLanes(texels, _mm256_add_epi32(r1, c1));
  const __m256 top = _mm256_add_ps(a, _mm256_mul_ps(ax, _mm256_sub_ps(b, a)));
  const __m256 bottom = _mm256_add_ps(c, _mm256_mul_ps(ax, _mm256_sub_ps(d, c)));
  return _mm256_mul_ps(_mm256_add_ps(top, _mm256_mul_ps(ay, _mm256_sub_ps(bottom, top))),
                       _mm256_set1_ps(1.0f / 255.0f));
}

#undef VISIM_AVX2

}  // namespace

__attribute__((target("avx2"))) void Texture::SampleAvx2(const float* s, const float* t,
                                                         const float* lod, float* out) const {
  const __m256 l = _mm256_loadu_ps(lod);
  const int last = num_levels() - 1;
  const __m256 last_f = _mm256_set1_ps(static_cast<float>(last));
  const __m256i last_i = _mm256_set1_epi32(last);
  // Sample()'s three cases: level 0 where !(lod > 0), the last level where lod >= last, else
  // the two levels around lod; blend 0 picks the first level's value exactly (a + 0 * (b - a)).
  const __m256 above_zero = _mm256_cmp_ps(l, _mm256_setzero_ps(), _CMP_GT_OQ);
  const __m256 at_last = _mm256_cmp_ps(l, last_f, _CMP_GE_OQ);
  __m256i fine = _mm256_cvttps_epi32(l);
  __m256 blend = _mm256_sub_ps(l, _mm256_cvtepi32_ps(fine));
  fine = _mm256_castps_si256(
      _mm256_and_ps(_mm256_castsi256_ps(fine), above_zero));  // 0 where !(lod > 0)
  fine = _mm256_castps_si256(
      _mm256_blendv_ps(_mm256_castsi256_ps(fine), _mm256_castsi256_ps(last_i), at_last));
  blend = _mm256_andnot_ps(at_last, _mm256_and_ps(blend, above_zero));
  const __m256i coarse = _mm256_min_epi32(_mm256_add_epi32(fine, _mm256_set1_epi32(1)), last_i);
  const __m256 ss = _mm256_loadu_ps(s), tt = _mm256_loadu_ps(t);
  const __m256 a = SampleLevelLanes(texels_.data(), lane_levels_, fine, ss, tt);
  __m256 value = a;
  if (_mm256_movemask_ps(_mm256_cmp_ps(blend, _mm256_setzero_ps(), _CMP_NEQ_UQ)) != 0) {
    const __m256 b = SampleLevelLanes(texels_.data(), lane_levels_, coarse, ss, tt);
    value = _mm256_add_ps(a, _mm256_mul_ps(blend, _mm256_sub_ps(b, a)));
  }
  _mm256_storeu_ps(out, value);
}

#else

void Texture::SampleAvx2(const float* s, const float* t, const float* lod, float* out) const {
  for (int i = 0; i < 8; ++i) out[i] = Sample(s[i], t[i], lod[i]);
}

#endif

}  // namespace visim
