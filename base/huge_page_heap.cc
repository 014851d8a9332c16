#include "base/huge_page_heap.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstdlib>

#include "base/huge_page_slab.h"

namespace visim {
namespace {

// glibc's ceiling for M_MMAP_THRESHOLD on 64-bit (HEAP_MAX_SIZE / 2).
constexpr size_t kMaxMmapThreshold = size_t{32} << 20;

// glibc's bytes per chunk beyond the request (its size field), and its smallest chunk.
constexpr size_t kChunkOverheadBytes = 8;
constexpr size_t kMinChunkBytes = 32;

int ClampToInt(size_t bytes) { return static_cast<int>(std::min<size_t>(bytes, INT_MAX)); }

}  // namespace

bool BackHeapWithHugePages(const HugePageHeapOptions& options) {
  const size_t region = std::min(options.region_bytes, kMaxMmapThreshold - kHugePageBytes);
  if (region < 2 * kHugePageBytes) return false;
  // The region must not be trimmed back to the kernel when the block below is freed, or the next
  // growth of the heap would be a new mapping without the huge-page mark.
  mallopt(M_TRIM_THRESHOLD, ClampToInt(region + kHugePageBytes));
  // A block this large would be mapped on its own at the default threshold: raise it so that the
  // block grows the heap itself.
  mallopt(M_MMAP_THRESHOLD, ClampToInt(kMaxMmapThreshold));
  // The heap's next allocations come from the region's start, so a start inside a 2 MiB page
  // leaves up to 2 MiB of 4 KiB pages in front of the huge ones, and they are used first (the
  // pose table, the first buffers). A block that fills the gap to the next boundary stays
  // allocated; it is never touched beyond its header, so it costs address space, not memory.
  const uintptr_t break_before = reinterpret_cast<uintptr_t>(sbrk(0));
  void* probe = std::malloc(region);
  const uintptr_t start = reinterpret_cast<uintptr_t>(probe);
  const uintptr_t break_after_probe = reinterpret_cast<uintptr_t>(sbrk(0));
  std::free(probe);
  if (probe != nullptr && break_after_probe > break_before && start < break_after_probe) {
    size_t gap = ((start + kHugePageBytes - 1) & ~(kHugePageBytes - 1)) - start;
    if (gap != 0 && gap < kMinChunkBytes) gap += kHugePageBytes;
    // glibc's chunk for a request of n bytes spans n + 8 rounded up to 16, so this one ends at
    // the boundary (were it not to, the region would just start where it does).
    static void* gap_block = nullptr;  // held for the process's life
    if (gap != 0 && gap_block == nullptr) {
      gap_block = std::malloc(gap - kChunkOverheadBytes);
      // Only a block cut from the heap's top, where the probe began, fills the gap: one that
      // came from the allocator's free lists would hold memory for nothing.
      if (reinterpret_cast<uintptr_t>(gap_block) != start) {
        std::free(gap_block);
        gap_block = nullptr;
      }
    }
  }
  void* block = std::malloc(region);
  const uintptr_t break_after = reinterpret_cast<uintptr_t>(sbrk(0));
  const uintptr_t block_begin = reinterpret_cast<uintptr_t>(block);
  bool marked = false;
  // Only a block that grew the heap and lies at its top is marked: an allocator that does not
  // use the program break (a sanitizer's, say) leaves the break alone and is not touched.
  if (block != nullptr && break_after > break_before && block_begin < break_after &&
      break_after - block_begin >= region) {
    const uintptr_t begin = (block_begin + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
    const uintptr_t end = break_after & ~(kHugePageBytes - 1);
    marked =
        end > begin && madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) == 0;
  }
  std::free(block);  // back into the heap's top, untouched: nothing is resident yet
  mallopt(M_MMAP_THRESHOLD, ClampToInt(std::min(options.mmap_threshold_bytes, kMaxMmapThreshold)));
  return marked;
}

}  // namespace visim
