#ifndef VISIM_BASE_PREFETCH_H_
#define VISIM_BASE_PREFETCH_H_

// Hints that ask for memory in this core's cache before a loop reaches it, for buffers handed
// between threads: the lines another core last wrote (or read) cost a round trip to that core
// each, and a loop that meets them one at a time waits for each in turn, while hints issued up
// front fetch them together. They change no value, only when lines arrive.

#include <cstddef>
#include <cstdint>

namespace visim {

// The lines of [data, data + bytes), to be written (PREFETCHW, where the processor has it:
// the line arrives owned, so the first store does not wait for the other core to give it up;
// elsewhere nothing).
void PrefetchForWriting(const void* data, size_t bytes);

// The lines of [data, data + bytes), to be read.
inline void PrefetchForReading(const void* data, size_t bytes) {
  constexpr uintptr_t kLine = 64;
  const uintptr_t begin = reinterpret_cast<uintptr_t>(data);
  for (uintptr_t line = begin & ~(kLine - 1); line < begin + bytes; line += kLine) {
    __builtin_prefetch(reinterpret_cast<const void*>(line), 0, 3);
  }
}

}  // namespace visim

#endif  // VISIM_BASE_PREFETCH_H_
