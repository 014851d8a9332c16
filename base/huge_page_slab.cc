#include "base/huge_page_slab.h"

#include <sys/mman.h>

#include <cstdint>

namespace visim {

void* AllocateHugePageSlab(size_t bytes) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  (void)bytes;
  return nullptr;
#else
  if (bytes == 0 || bytes % kHugePageBytes != 0) return nullptr;
  // A mapping is aligned to 4 KiB only: map one huge page more and cut the ends off, so that the
  // slab is whole huge pages.
  const size_t mapped = bytes + kHugePageBytes;
  void* raw = mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const uintptr_t begin = reinterpret_cast<uintptr_t>(raw);
  const uintptr_t aligned = (begin + kHugePageBytes - 1) & ~(uintptr_t{kHugePageBytes} - 1);
  if (aligned > begin) munmap(raw, aligned - begin);
  const uintptr_t end = begin + mapped;
  if (end > aligned + bytes)
    munmap(reinterpret_cast<void*>(aligned + bytes), end - aligned - bytes);
  void* slab = reinterpret_cast<void*>(aligned);
  madvise(slab, bytes, MADV_HUGEPAGE);  // without transparent huge pages: plain pages, still fine
  return slab;
#endif
}

void FreeHugePageSlab(void* slab, size_t bytes) {
  if (slab != nullptr) munmap(slab, bytes);
}

}  // namespace visim
