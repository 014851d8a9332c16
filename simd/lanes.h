#ifndef VISIM_SIMD_LANES_H_
#define VISIM_SIMD_LANES_H_

// Two doubles as one value, through the GCC/Clang vector extension: one SSE2 register on x86-64,
// one NEON register on ARM, with no intrinsics and no run-time dispatch. Arithmetic on it is the
// same IEEE arithmetic as on a double, lane by lane, so code written once over a template T gives
// bit-identical results for T = double and T = Lanes (with -ffp-contract=off, as everywhere that
// results must be reproducible). Comparisons give a LaneMask: all ones (-1) where true, else 0.

#include <cstdint>

namespace visim {
namespace simd {

typedef double Lanes __attribute__((vector_size(16)));
typedef int64_t LaneMask __attribute__((vector_size(16)));
constexpr int kLanes = sizeof(Lanes) / sizeof(double);

}  // namespace simd
}  // namespace visim

#endif  // VISIM_SIMD_LANES_H_
