#ifndef VISIM_SIMD_ISA_H_
#define VISIM_SIMD_ISA_H_

// Which instruction set the hot loops use, chosen at run time. The build targets plain x86-64
// (SSE2), so a loop that can use AVX2 has a second copy compiled for it (a function with
// __attribute__((target("avx2")))), and calls it when ActiveIsa() allows. Every copy performs the
// same IEEE operations in the same order and none uses fused multiply-adds, so all give the same
// bits; tests check that by running each.

#include <vector>

namespace visim {
namespace simd {

// Ordered by width. kAvx512 is AVX2 plus AVX-512 F, VL, DQ, BW and IFMA (52-bit integer
// multiplies), which the shortest-double formatter's lanes use; the other hot loops take their AVX2
// copy there.
enum class Isa { kPortable = 0, kSse2 = 1, kAvx2 = 2, kAvx512 = 3 };

// Whether this processor can run `isa`'s code (kPortable always; the x86 ones only on x86).
bool IsaAvailable(Isa isa);
// The widest available.
Isa BestIsa();
// Every available one, narrowest first (tests run each).
std::vector<Isa> AvailableIsas();
// BestIsa(), or less under a ScopedIsaCap. Cheap enough to ask once per batch.
Isa ActiveIsa();

// While alive, ActiveIsa() is at most `cap` (process-wide; for tests that compare the
// implementations, and for measuring what each one is worth).
class ScopedIsaCap {
 public:
  explicit ScopedIsaCap(Isa cap);
  ~ScopedIsaCap();
  ScopedIsaCap(const ScopedIsaCap&) = delete;
  ScopedIsaCap& operator=(const ScopedIsaCap&) = delete;

 private:
  Isa previous_;
};

}  // namespace simd
}  // namespace visim

#endif  // VISIM_SIMD_ISA_H_
