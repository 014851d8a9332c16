#include "simd/isa.h"

#include <algorithm>
#include <atomic>

namespace visim {
namespace simd {
namespace {

// The cap, as an int (std::atomic of an enum is fine too, but this keeps the loads trivial).
std::atomic<int> isa_cap{static_cast<int>(Isa::kAvx512)};

}  // namespace

bool IsaAvailable(Isa isa) {
#if defined(__x86_64__) || defined(__i386__)
  // Normally done by a constructor in libgcc; explicit, in case this runs during static
  // initialisation, before that constructor.
  __builtin_cpu_init();
#endif
  switch (isa) {
    case Isa::kPortable:
      return true;
#if defined(__x86_64__) || defined(__i386__)
    case Isa::kSse2:
      return __builtin_cpu_supports("sse2");
    case Isa::kAvx2:
      return __builtin_cpu_supports("avx2");
    case Isa::kAvx512:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512ifma");
#endif
    default:
      return false;
  }
}

Isa BestIsa() {
  // Once: the answer cannot change while the process runs.
  static const Isa best = IsaAvailable(Isa::kAvx512) ? Isa::kAvx512
                          : IsaAvailable(Isa::kAvx2) ? Isa::kAvx2
                          : IsaAvailable(Isa::kSse2) ? Isa::kSse2
                                                     : Isa::kPortable;
  return best;
}

std::vector<Isa> AvailableIsas() {
  std::vector<Isa> out;
  for (const Isa isa : {Isa::kPortable, Isa::kSse2, Isa::kAvx2, Isa::kAvx512}) {
    if (IsaAvailable(isa)) out.push_back(isa);
  }
  return out;
}

Isa ActiveIsa() {
  return static_cast<Isa>(
      std::min(static_cast<int>(BestIsa()), isa_cap.load(std::memory_order_relaxed)));
}

ScopedIsaCap::ScopedIsaCap(Isa cap)
    : previous_(static_cast<Isa>(isa_cap.exchange(static_cast<int>(cap)))) {}

ScopedIsaCap::~ScopedIsaCap() { isa_cap.store(static_cast<int>(previous_)); }

}  // namespace simd
}  // namespace visim
