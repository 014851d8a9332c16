#include "features/cell_scan.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "base/status_macros.h"
#include "simd/lanes.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace visim {
namespace {

// Relative bound on the float test's error, with ~20x to spare: a camera-frame coordinate is a
// rounded centre plus three rounded products of rounded factors, summed in three roundings, each
// at most 2^-24 of max(|centre| + 2 cell sizes).
constexpr double kRelativeMargin = 1e-5;

// Float lanes (simd/lanes.h): the same IEEE arithmetic as on a float, lane by lane.
using simd::Floats4;
using simd::Floats8;

// The test, written once for T = float (one point) and T = FloatsN (N points): the same
// operations in the same order for every T, so every implementation makes the same decisions.
// Always inlined, so that the vector instantiations are compiled for their caller's instruction
// set (and never passed by value between functions compiled for different ones). `Mask` is bool
// for a float, an integer vector for a vector.
template <bool kPyramid, typename T, typename Mask>
__attribute__((always_inline)) inline void Inside(const CellScanFrustum& f, const T& lx,
                                                  const T& ly, const T& lz, Mask* inside) {
  const T x = f.o[0] + f.r[0] * lx + f.r[1] * ly + f.r[2] * lz;
  const T y = f.o[1] + f.r[3] * lx + f.r[4] * ly + f.r[5] * lz;
  const T z = f.o[2] + f.r[6] * lx + f.r[7] * ly + f.r[8] * lz;
  Mask in = (z >= f.z_lo) & (z <= f.z_hi);
  if (kPyramid) {
    in &= (x - f.x_hi * z <= f.pyramid_margin) & (f.x_lo * z - x <= f.pyramid_margin) &
          (y - f.y_hi * z <= f.pyramid_margin) & (f.y_lo * z - y <= f.pyramid_margin);
  }
  *inside = in;
}

template <bool kPyramid>
size_t ScanPortable(const CellScanFrustum& f, const int16_t* x, const int16_t* y, const int16_t* z,
                    size_t count, uint32_t* hits) {
  size_t n = 0;
  for (size_t i = 0; i < count; ++i) {
    bool in;
    Inside<kPyramid>(f, static_cast<float>(x[i]), static_cast<float>(y[i]),
                     static_cast<float>(z[i]), &in);
    hits[n] = static_cast<uint32_t>(i);
    n += in;
  }
  return n;
}

// Lanes of a comparison result, one bit each. By reference: ScanLanes is a template without a
// target attribute, and clang refuses to pass a 32-byte vector by value from it (the AVX calling
// convention differs); inlined, the reference costs nothing.
#if defined(__x86_64__) || defined(__i386__)
inline unsigned LaneBits(const Floats4& mask) {
  return _mm_movemask_ps(reinterpret_cast<const __m128&>(mask));
}
__attribute__((target("avx2"))) inline unsigned LaneBits(const Floats8& mask) {
  return _mm256_movemask_ps(reinterpret_cast<const __m256&>(mask));
}
#endif

// Compaction of four lanes without a branch per lane: for each 4-bit mask, the indices of its set
// lanes, first, and how many there are.
struct QuadCompaction {
  uint32_t lanes[16][4];
  uint32_t count[16];
};
constexpr QuadCompaction MakeQuadCompaction() {
  QuadCompaction c{};
  for (unsigned mask = 0; mask < 16; ++mask) {
    for (unsigned lane = 0; lane < 4; ++lane) {
      if (mask & (1u << lane)) c.lanes[mask][c.count[mask]++] = lane;
    }
  }
  return c;
}
constexpr QuadCompaction kQuadCompaction = MakeQuadCompaction();
typedef uint32_t Indices4 __attribute__((vector_size(16)));

// N quantised offsets as floats (exact: they are 16-bit integers). Written with intrinsics: the
// generic vector conversion compiles to two 4-lane halves and an insert. By pointer, as LaneBits
// takes its vector by reference.
#if defined(__x86_64__) || defined(__i386__)
inline void LoadOffsets(const int16_t* q, Floats4* out) {
  const __m128i s = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q));
  const __m128i wide = _mm_srai_epi32(_mm_unpacklo_epi16(s, s), 16);  // sign-extended
  const __m128 f = _mm_cvtepi32_ps(wide);
  std::memcpy(out, &f, sizeof(f));
}
__attribute__((target("avx2"))) inline void LoadOffsets(const int16_t* q, Floats8* out) {
  const __m256 f = _mm256_cvtepi32_ps(
      _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(q))));
  std::memcpy(out, &f, sizeof(f));
}
#endif

// N points at a time over the padded arrays. About half the points pass, at random, so the
// compaction is table-driven rather than a branch per lane: a whole quad of indices is stored and
// the count advances by the quad's passing lanes (`hits` has room for the padded count).
template <bool kPyramid, typename Floats>
__attribute__((always_inline)) inline size_t ScanLanes(const CellScanFrustum& f, const int16_t* x,
                                                       const int16_t* y, const int16_t* z,
                                                       size_t count, uint32_t* hits) {
  constexpr size_t kWidth = sizeof(Floats) / sizeof(float);
  static_assert(kCellScanLanes % kWidth == 0 && kWidth % 4 == 0, "whole quads, whole groups");
  size_t n = 0;
  for (size_t i = 0; i < count; i += kWidth) {
    Floats lx, ly, lz;
    LoadOffsets(x + i, &lx);
    LoadOffsets(y + i, &ly);
    LoadOffsets(z + i, &lz);
    decltype(lx < lx) in;
    Inside<kPyramid>(f, lx, ly, lz, &in);
    const Floats in_floats = reinterpret_cast<Floats>(in);
    // The lanes past `count` are tested too, and dropped here.
    const unsigned lanes_left = static_cast<unsigned>(std::min<size_t>(count - i, kWidth));
    const unsigned bits = LaneBits(in_floats) & ((1u << lanes_left) - 1u);
    for (unsigned quad = 0; quad < kWidth / 4; ++quad) {
      const unsigned mask = (bits >> (4 * quad)) & 15u;
      Indices4 lanes;
      std::memcpy(&lanes, kQuadCompaction.lanes[mask], sizeof(lanes));
      lanes += static_cast<uint32_t>(i + 4 * quad);
      std::memcpy(hits + n, &lanes, sizeof(lanes));
      n += kQuadCompaction.count[mask];
    }
  }
  return n;
}

#if defined(__x86_64__) || defined(__i386__)
template <bool kPyramid>
size_t ScanSse2(const CellScanFrustum& f, const int16_t* x, const int16_t* y, const int16_t* z,
                size_t count, uint32_t* hits) {
  return ScanLanes<kPyramid, Floats4>(f, x, y, z, count, hits);
}
template <bool kPyramid>
__attribute__((target("avx2"))) size_t ScanAvx2(const CellScanFrustum& f, const int16_t* x,
                                                const int16_t* y, const int16_t* z, size_t count,
                                                uint32_t* hits) {
  return ScanLanes<kPyramid, Floats8>(f, x, y, z, count, hits);
}
#endif

}  // namespace

CellScanFrustum CellScanFrustumFor(const Eigen::Matrix3d& R_CG, double cell_size, double min_depth,
                                   double max_depth, bool pyramid, double x_lo, double x_hi,
                                   double y_lo, double y_hi) {
  CellScanFrustum f;
  // The quantisation step folded into the rotation: a point's offsets enter as whole steps.
  const double step = cell_size * kCellLocalStepFraction;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) f.r[3 * i + j] = static_cast<float>(R_CG(i, j) * step);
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
  // Rounding, plus the quantisation: an offset is at most half a step off per axis, so the point
  // at most sqrt(3) / 2 steps, and so is each of its camera-frame coordinates (R_CG is a rotation).
  const double quantisation = 0.5 * std::sqrt(3.0) * f->cell_size * kCellLocalStepFraction;
  const double e =
      kRelativeMargin * (centre_C.cwiseAbs().maxCoeff() + 2.0 * f->cell_size) + quantisation;
  f->z_lo = static_cast<float>(f->min_depth - e);
  f->z_hi = static_cast<float>(f->max_depth + e);
  f->pyramid_margin = f->pyramid ? static_cast<float>(e * (1.0 + f->max_slope)) : 0.0f;
}

namespace {

size_t Dispatch(simd::Isa isa, const CellScanFrustum& f, const int16_t* x, const int16_t* y,
                const int16_t* z, size_t count, uint32_t* hits) {
  switch (isa) {
#if defined(__x86_64__) || defined(__i386__)
    case simd::Isa::kAvx512:  // the AVX2 copy: the scan has no AVX-512 one
    case simd::Isa::kAvx2:
      return f.pyramid ? ScanAvx2<true>(f, x, y, z, count, hits)
                       : ScanAvx2<false>(f, x, y, z, count, hits);
    case simd::Isa::kSse2:
      return f.pyramid ? ScanSse2<true>(f, x, y, z, count, hits)
                       : ScanSse2<false>(f, x, y, z, count, hits);
#endif
    default:
      return f.pyramid ? ScanPortable<true>(f, x, y, z, count, hits)
                       : ScanPortable<false>(f, x, y, z, count, hits);
  }
}

}  // namespace

size_t ScanCellWith(simd::Isa isa, const CellScanFrustum& f, const int16_t* x, const int16_t* y,
                    const int16_t* z, size_t count, uint32_t* hits) {
  VISIM_CHECK(simd::IsaAvailable(isa)) << "cell scan instruction set not available here";
  return Dispatch(isa, f, x, y, z, count, hits);
}

size_t ScanCell(const CellScanFrustum& f, const int16_t* x, const int16_t* y, const int16_t* z,
                size_t count, uint32_t* hits) {
  return Dispatch(simd::ActiveIsa(), f, x, y, z, count, hits);
}

}  // namespace visim
