#include "features/cell_scan.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace visim {
namespace {

// Relative bound on the float test's error, with ~20x to spare: a camera-frame coordinate is a
// rounded centre plus three rounded products of rounded factors, summed in three roundings, each
// at most 2^-24 of max(|centre| + 2 cell sizes).
constexpr double kRelativeMargin = 1e-5;

// One lane of the test; the SIMD version performs exactly these operations in this order.
template <bool kPyramid>
bool PassesScalar(const CellScanFrustum& f, float lx, float ly, float lz) {
  const float x = f.o[0] + f.r[0] * lx + f.r[1] * ly + f.r[2] * lz;
  const float y = f.o[1] + f.r[3] * lx + f.r[4] * ly + f.r[5] * lz;
  const float z = f.o[2] + f.r[6] * lx + f.r[7] * ly + f.r[8] * lz;
  bool in = (z >= f.z_lo) & (z <= f.z_hi);
  if (kPyramid) {
    in &= (x - f.x_hi * z <= f.pyramid_margin) & (f.x_lo * z - x <= f.pyramid_margin) &
          (y - f.y_hi * z <= f.pyramid_margin) & (f.y_lo * z - y <= f.pyramid_margin);
  }
  return in;
}

template <bool kPyramid>
size_t ScanPortable(const CellScanFrustum& f, const float* x, const float* y, const float* z,
                    size_t count, uint32_t* hits) {
  size_t n = 0;
  for (size_t i = 0; i < count; ++i) {
    hits[n] = static_cast<uint32_t>(i);
    n += PassesScalar<kPyramid>(f, x[i], y[i], z[i]);
  }
  return n;
}

#if defined(__SSE2__)
template <bool kPyramid>
size_t ScanSse2(const CellScanFrustum& f, const float* x, const float* y, const float* z,
                size_t count, uint32_t* hits) {
  __m128 r[9];
  for (int k = 0; k < 9; ++k) r[k] = _mm_set1_ps(f.r[k]);
  const __m128 ox = _mm_set1_ps(f.o[0]), oy = _mm_set1_ps(f.o[1]), oz = _mm_set1_ps(f.o[2]);
  const __m128 z_lo = _mm_set1_ps(f.z_lo), z_hi = _mm_set1_ps(f.z_hi);
  const __m128 x_lo = _mm_set1_ps(f.x_lo), x_hi = _mm_set1_ps(f.x_hi);
  const __m128 y_lo = _mm_set1_ps(f.y_lo), y_hi = _mm_set1_ps(f.y_hi);
  const __m128 margin = _mm_set1_ps(f.pyramid_margin);
  auto row = [](__m128 o, __m128 a, __m128 b, __m128 c, __m128 lx, __m128 ly, __m128 lz) {
    return _mm_add_ps(_mm_add_ps(_mm_add_ps(o, _mm_mul_ps(a, lx)), _mm_mul_ps(b, ly)),
                      _mm_mul_ps(c, lz));
  };
  size_t n = 0;
  // Reads whole groups of four: the arrays are padded (with NaN) to a multiple of four.
  for (size_t i = 0; i < count; i += kCellScanLanes) {
    const __m128 lx = _mm_loadu_ps(x + i), ly = _mm_loadu_ps(y + i), lz = _mm_loadu_ps(z + i);
    const __m128 px = row(ox, r[0], r[1], r[2], lx, ly, lz);
    const __m128 py = row(oy, r[3], r[4], r[5], lx, ly, lz);
    const __m128 pz = row(oz, r[6], r[7], r[8], lx, ly, lz);
    __m128 in = _mm_and_ps(_mm_cmpge_ps(pz, z_lo), _mm_cmple_ps(pz, z_hi));
    if (kPyramid) {
      in = _mm_and_ps(in, _mm_cmple_ps(_mm_sub_ps(px, _mm_mul_ps(x_hi, pz)), margin));
      in = _mm_and_ps(in, _mm_cmple_ps(_mm_sub_ps(_mm_mul_ps(x_lo, pz), px), margin));
      in = _mm_and_ps(in, _mm_cmple_ps(_mm_sub_ps(py, _mm_mul_ps(y_hi, pz)), margin));
      in = _mm_and_ps(in, _mm_cmple_ps(_mm_sub_ps(_mm_mul_ps(y_lo, pz), py), margin));
    }
    // Branch-free compaction of the four lanes (about half pass, so a branch would mispredict).
    const unsigned bits = static_cast<unsigned>(_mm_movemask_ps(in));
    for (unsigned lane = 0; lane < kCellScanLanes; ++lane) {
      hits[n] = static_cast<uint32_t>(i + lane);
      n += (bits >> lane) & 1u;
    }
  }
  return n;
}
#endif

}  // namespace

CellScanFrustum CellScanFrustumFor(const Eigen::Matrix3d& R_CG, double cell_size, double min_depth,
                                   double max_depth, bool pyramid, double x_lo, double x_hi,
                                   double y_lo, double y_hi) {
  CellScanFrustum f;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) f.r[3 * i + j] = static_cast<float>(R_CG(i, j));
    f.o[i] = 0.0f;
  }
  f.pyramid = pyramid;
  f.x_lo = static_cast<float>(pyramid ? x_lo : 0.0);
  f.x_hi = static_cast<float>(pyramid ? x_hi : 0.0);
  f.y_lo = static_cast<float>(pyramid ? y_lo : 0.0);
  f.y_hi = static_cast<float>(pyramid ? y_hi : 0.0);
  f.min_depth = min_depth;
  f.max_depth = max_depth;
  f.max_slope =
      pyramid ? std::max({std::abs(x_lo), std::abs(x_hi), std::abs(y_lo), std::abs(y_hi)}) : 0.0;
  f.cell_size = cell_size;
  SetCell(Eigen::Vector3d::Zero(), &f);
  return f;
}

void SetCell(const Eigen::Vector3d& centre_C, CellScanFrustum* f) {
  for (int i = 0; i < 3; ++i) f->o[i] = static_cast<float>(centre_C(i));
  const double e = kRelativeMargin * (centre_C.cwiseAbs().maxCoeff() + 2.0 * f->cell_size);
  f->z_lo = static_cast<float>(f->min_depth - e);
  f->z_hi = static_cast<float>(f->max_depth + e);
  f->pyramid_margin = f->pyramid ? static_cast<float>(e * (1.0 + f->max_slope)) : 0.0f;
}

size_t ScanCellPortable(const CellScanFrustum& f, const float* x, const float* y, const float* z,
                        size_t count, uint32_t* hits) {
  return f.pyramid ? ScanPortable<true>(f, x, y, z, count, hits)
                   : ScanPortable<false>(f, x, y, z, count, hits);
}

size_t ScanCell(const CellScanFrustum& f, const float* x, const float* y, const float* z,
                size_t count, uint32_t* hits) {
#if defined(__SSE2__)
  return f.pyramid ? ScanSse2<true>(f, x, y, z, count, hits)
                   : ScanSse2<false>(f, x, y, z, count, hits);
#else
  return ScanCellPortable(f, x, y, z, count, hits);
#endif
}

}  // namespace visim
