#ifndef VISIM_BASE_HUGE_PAGE_SLAB_H_
#define VISIM_BASE_HUGE_PAGE_SLAB_H_

#include <cstddef>

namespace visim {

// Anonymous memory in whole 2 MiB transparent huge pages, for the storage of large arrays that
// outgrow the heap's huge-page region (base/huge_page_heap.h): a map of half a million points
// filled 4 KiB pages one fault at a time beyond it (about 8 us each on the machines visim is
// measured on, against about 0.25 us a 4 KiB share of a huge page).
inline constexpr size_t kHugePageBytes = size_t{2} << 20;

// `bytes` (a multiple of kHugePageBytes) aligned to kHugePageBytes and marked MADV_HUGEPAGE, or
// null if the kernel refuses the mapping. Pages are faulted in when first touched, and zeroed.
// Under AddressSanitizer and ThreadSanitizer, always null: memory the sanitizer does not track
// would hide the errors it looks for, so callers fall back to the heap.
void* AllocateHugePageSlab(size_t bytes);
// Returns a slab from AllocateHugePageSlab with its size.
void FreeHugePageSlab(void* slab, size_t bytes);

}  // namespace visim

#endif  // VISIM_BASE_HUGE_PAGE_SLAB_H_
