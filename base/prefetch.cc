#include "base/prefetch.h"

#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace visim {
namespace {

#if defined(__x86_64__)
// PREFETCHW is its own CPUID feature (PRFCHW), which x86-64 does not imply: emitted only in this
// function, and called only where the processor reports it. Written as a volatile asm: GCC
// finds a function of nothing but __builtin_prefetch calls free of effects and drops the call
// to it (the prefetches never ran).
void PrefetchwLines(uintptr_t begin, size_t bytes) {
  constexpr uintptr_t kLine = 64;
  for (uintptr_t line = begin & ~(kLine - 1); line < begin + bytes; line += kLine) {
    __asm__ volatile("prefetchw %0" : : "m"(*reinterpret_cast<const char*>(line)));
  }
}

// CPUID leaf 0x80000001, ECX bit 8 (what __builtin_cpu_supports("prfchw") reads in GCC; clang
// does not know that name).
bool HasPrefetchw() {
  static const bool has = [] {
    unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
    return __get_cpuid(0x80000001, &eax, &ebx, &ecx, &edx) != 0 && (ecx & (1u << 8)) != 0;
  }();
  return has;
}
#endif

}  // namespace

void PrefetchForWriting(const void* data, size_t bytes) {
#if defined(__x86_64__)
  if (HasPrefetchw()) PrefetchwLines(reinterpret_cast<uintptr_t>(data), bytes);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace visim
