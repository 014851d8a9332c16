#ifndef VISIM_BASE_HUGE_PAGE_HEAP_H_
#define VISIM_BASE_HUGE_PAGE_HEAP_H_

#include <cstddef>

namespace visim {

// Backs the start of the process's main heap with transparent huge pages (2 MiB), so that a run
// touches its working memory with hundreds of page faults instead of thousands.
//
// Why: on the virtual machines visim is measured on, the first touch of a 4 KiB page costs about
// 7-9 us (the hypervisor's shadow page tables), against about 0.25 us a 4 KiB share of a 2 MiB
// page. A tum_corridor run without outputs faulted about 2000 times, a tenth of its CPU time.
//
// How: the heap is grown once by `region_bytes`, that range is marked MADV_HUGEPAGE, and the
// trim threshold keeps it from being handed back. Allocations the heap's free space holds come
// from it; one it does not hold is mapped on its own (and returned on free) when it is at least
// `mmap_threshold_bytes`. Pages are still faulted in only when touched, so the resident size grows
// by the rounding to 2 MiB and by what freed blocks inside the region keep (at most the region).
// Only the main thread's heap is affected: other threads allocate from their own arenas. Large
// arrays that outgrow the region take their storage from huge-page slabs (huge_page_slab.h).
//
// Call it early in main(), before large allocations (cli::ParseFlags does, for every tool).
// Returns false, having changed nothing that matters, when the heap cannot grow from the program
// break (a sanitizer's allocator) or the kernel has no transparent huge pages built in. With them
// built in but switched off (".../transparent_hugepage/enabled" is "never") the mark is accepted
// and has no effect.
struct HugePageHeapOptions {
  size_t region_bytes = size_t{16} << 20;
  size_t mmap_threshold_bytes = size_t{4} << 20;
};
bool BackHeapWithHugePages(const HugePageHeapOptions& options = {});

}  // namespace visim

#endif  // VISIM_BASE_HUGE_PAGE_HEAP_H_
