#include "base/prefetch.h"

namespace visim {
namespace {

#if defined(__x86_64__)
// PREFETCHW is its own CPUID feature (PRFCHW), which x86-64 does not imply: emitted only in this
// function, and called only where the processor reports it.
__attribute__((target("prfchw"))) void PrefetchwLines(uintptr_t begin, size_t bytes) {
  constexpr uintptr_t kLine = 64;
  for (uintptr_t line = begin & ~(kLine - 1); line < begin + bytes; line += kLine) {
    __builtin_prefetch(reinterpret_cast<const void*>(line), 1, 3);
  }
}

bool HasPrefetchw() {
  static const bool has = __builtin_cpu_supports("prfchw");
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
