#ifndef VISIM_SIMD_LANES_H_
#define VISIM_SIMD_LANES_H_

// Doubles as one value, through the GCC/Clang vector extension, with no intrinsics: Lanes holds
// two (one SSE2 register on x86-64, one NEON register on ARM), Lanes4 four (one AVX register,
// for code compiled for AVX2 and chosen at run time, see isa.h). Arithmetic on them is the same
// IEEE arithmetic as on a double, lane by lane, so code written once over a template T gives
// bit-identical results for T = double, Lanes and Lanes4 (with -ffp-contract=off, as everywhere
// that results must be reproducible, and with no fused multiply-add instructions). Comparisons
// give a mask of the same width: all ones (-1) where true, else 0.

#include <cstdint>

namespace visim {
namespace simd {

typedef double Lanes __attribute__((vector_size(16)));
typedef int64_t LaneMask __attribute__((vector_size(16)));

typedef double Lanes4 __attribute__((vector_size(32)));
typedef int64_t LaneMask4 __attribute__((vector_size(32)));

// The same for floats: 4 (one SSE register) and 8 (one AVX register), for single-precision first
// passes that only need to be conservative.
typedef float Floats4 __attribute__((vector_size(16)));
typedef float Floats8 __attribute__((vector_size(32)));

// The mask type of a lane type (bool for a plain double).
template <typename L>
using MaskOf = decltype(L() < L());

// Number of doubles in a lane type.
template <typename L>
constexpr int LaneCount() {
  return sizeof(L) / sizeof(double);
}

// For the small templated steps of a lane loop: forces inlining into the caller, so that they are
// compiled for the caller's instruction set (a loop compiled for AVX2 would otherwise call a copy
// compiled for the baseline, and 32-byte vectors would cross that call in memory).
#define VISIM_LANES_INLINE __attribute__((always_inline)) inline

// Picks lanes of a and b (index i < n from a, n + i from b): gcc's __builtin_shuffle takes a
// mask vector, clang's __builtin_shufflevector constant indices; both give the same lanes.
#if defined(__clang__)
#define VISIM_SHUFFLE2(a, b, i, j) __builtin_shufflevector(a, b, i, j)
#define VISIM_SHUFFLE4(a, b, i, j, k, l) __builtin_shufflevector(a, b, i, j, k, l)
#else
#define VISIM_SHUFFLE2(a, b, i, j) __builtin_shuffle(a, b, LaneMask{i, j})
#define VISIM_SHUFFLE4(a, b, i, j, k, l) __builtin_shuffle(a, b, LaneMask4{i, j, k, l})
#endif

// Stores lanes a and b interleaved, a[0] b[0] a[1] b[1] ..., to out (e.g. u and v lanes as
// consecutive pixels): two shuffles and whole-register stores instead of one store per lane.
VISIM_LANES_INLINE void StoreInterleaved(const Lanes& a, const Lanes& b, double* out) {
  const Lanes lo = VISIM_SHUFFLE2(a, b, 0, 2);
  const Lanes hi = VISIM_SHUFFLE2(a, b, 1, 3);
  __builtin_memcpy(out, &lo, sizeof(lo));
  __builtin_memcpy(out + 2, &hi, sizeof(hi));
}
VISIM_LANES_INLINE void StoreInterleaved(const Lanes4& a, const Lanes4& b, double* out) {
  const Lanes4 lo = VISIM_SHUFFLE4(a, b, 0, 4, 1, 5);
  const Lanes4 hi = VISIM_SHUFFLE4(a, b, 2, 6, 3, 7);
  __builtin_memcpy(out, &lo, sizeof(lo));
  __builtin_memcpy(out + 4, &hi, sizeof(hi));
}

#undef VISIM_SHUFFLE2
#undef VISIM_SHUFFLE4

}  // namespace simd
}  // namespace visim

#endif  // VISIM_SIMD_LANES_H_
