#ifndef VISIM_BASE_CHUNKED_ARRAY_H_
#define VISIM_BASE_CHUNKED_ARRAY_H_

// An append-only array stored in fixed-size chunks. Unlike std::vector it never moves what it
// holds: growing allocates one more chunk instead of copying everything into a block twice the
// size. So a large array built one element at a time costs no copies, no more memory than one
// chunk beyond its size (a vector holds up to twice its size, and three times while it grows), and
// references to its elements stay valid while it grows.
//
// With kUseSlabs, the first 4 MiB of chunks come from the heap and later ones are cut from slabs of
// whole 2 MiB huge pages (base/huge_page_slab.h), so that a large array (a long drive's map) is
// faulted in a huge page at a time instead of 4 KiB at a time. The price is resident memory: up
// to one huge page beyond the last element (the rest of the page it is in). Slab chunks need an
// element type that is trivially destructible; others always come from the heap.

#include <cstddef>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "base/huge_page_slab.h"

namespace visim {

template <typename T, int kChunkBits = 14, bool kUseSlabs = true>
class ChunkedArray {
 public:
  static constexpr size_t kChunkSize = size_t{1} << kChunkBits;

  ChunkedArray() = default;
  ~ChunkedArray() { clear(); }
  ChunkedArray(const ChunkedArray&) = delete;
  ChunkedArray& operator=(const ChunkedArray&) = delete;
  // Moving takes the chunks (elements keep their addresses) and leaves the source empty.
  ChunkedArray(ChunkedArray&& other) noexcept { TakeFrom(other); }
  ChunkedArray& operator=(ChunkedArray&& other) noexcept {
    if (this != &other) {
      clear();
      TakeFrom(other);
    }
    return *this;
  }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  const T& operator[](size_t i) const { return chunks_[i >> kChunkBits][i & (kChunkSize - 1)]; }
  T& operator[](size_t i) { return chunks_[i >> kChunkBits][i & (kChunkSize - 1)]; }
  const T& back() const { return (*this)[size_ - 1]; }

  void push_back(const T& value) {
    if ((size_ & (kChunkSize - 1)) == 0 && (size_ >> kChunkBits) == chunks_.size()) AddChunk();
    (*this)[size_++] = value;
  }

  // Drops every element and frees the chunks.
  void clear() {
    heap_chunks_.clear();
    for (const Slab& slab : slabs_) FreeHugePageSlab(slab.memory, slab.bytes);
    slabs_.clear();
    chunks_.clear();
    slab_chunks_left_ = 0;
    size_ = 0;
  }

 private:
  static constexpr size_t kChunkBytes = kChunkSize * sizeof(T);
  // Chunks from the heap before slabs are used: a small array stays in the heap's pages.
  static constexpr size_t kHeapChunks = (size_t{4} << 20) / kChunkBytes + 1;
  // Whole huge pages for `chunks` chunks.
  static constexpr size_t SlabBytesFor(size_t chunks) {
    return (chunks * kChunkBytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
  }
  // Chunks per slab: as many as fit in 8 MiB, or, for chunks of 128 KiB and more (where that
  // could leave much of the slab's last huge page unused, zeroed and resident all the same), the
  // count up to 8 MiB of chunks with the least unused space per chunk: e.g. 16 chunks of 384 KiB
  // in exactly 6 MiB.
  static constexpr size_t BestChunksPerSlab() {
    constexpr size_t kTarget = size_t{8} << 20;
    if (kChunkBytes >= kTarget) return 1;
    const size_t most = kTarget / kChunkBytes;
    if (kChunkBytes < (size_t{128} << 10)) return most;
    size_t best = most;
    for (size_t k = 1; k <= most; ++k) {
      // waste(k) / k < waste(best) / best, without division.
      if ((SlabBytesFor(k) - k * kChunkBytes) * best <
          (SlabBytesFor(best) - best * kChunkBytes) * k) {
        best = k;
      }
    }
    return best;
  }
  static constexpr size_t kChunksPerSlab = BestChunksPerSlab();
  static constexpr size_t kSlabBytes = SlabBytesFor(kChunksPerSlab);
  struct Slab {
    void* memory;
    size_t bytes;
  };

  void AddChunk() {
    if constexpr (kUseSlabs && std::is_trivially_destructible_v<T>) {
      if (chunks_.size() >= kHeapChunks) {
        if (slab_chunks_left_ == 0) {
          void* memory = AllocateHugePageSlab(kSlabBytes);
          if (memory != nullptr) {
            slabs_.push_back({memory, kSlabBytes});
            next_slab_chunk_ = static_cast<T*>(memory);
            slab_chunks_left_ = kChunksPerSlab;
          }
        }
        if (slab_chunks_left_ > 0) {
          // Default-initialised, as new T[] does below (no zeroing for plain types).
          T* chunk = next_slab_chunk_;
          std::uninitialized_default_construct_n(chunk, kChunkSize);
          next_slab_chunk_ += kChunkSize;
          --slab_chunks_left_;
          chunks_.push_back(chunk);
          return;
        }
      }
    }
    // new T[] without (): elements are default-initialised, not zeroed; each is written before
    // it is read.
    heap_chunks_.push_back(std::unique_ptr<T[]>(new T[kChunkSize]));
    chunks_.push_back(heap_chunks_.back().get());
  }

  void TakeFrom(ChunkedArray& other) {
    chunks_ = std::move(other.chunks_);
    heap_chunks_ = std::move(other.heap_chunks_);
    slabs_ = std::move(other.slabs_);
    next_slab_chunk_ = other.next_slab_chunk_;
    slab_chunks_left_ = other.slab_chunks_left_;
    size_ = other.size_;
    other.chunks_.clear();
    other.heap_chunks_.clear();
    other.slabs_.clear();
    other.slab_chunks_left_ = 0;
    other.size_ = 0;
  }

  std::vector<T*> chunks_;  // every chunk, in order
  std::vector<std::unique_ptr<T[]>> heap_chunks_;
  std::vector<Slab> slabs_;
  T* next_slab_chunk_ = nullptr;
  size_t slab_chunks_left_ = 0;
  size_t size_ = 0;
};

}  // namespace visim

#endif  // VISIM_BASE_CHUNKED_ARRAY_H_
