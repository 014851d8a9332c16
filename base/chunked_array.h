#ifndef VISIM_BASE_CHUNKED_ARRAY_H_
#define VISIM_BASE_CHUNKED_ARRAY_H_

// An append-only array stored in fixed-size chunks. Unlike std::vector it never moves what it
// holds: growing allocates one more chunk instead of copying everything into a block twice the
// size. So a large array built one element at a time costs no copies, no more memory than one
// chunk beyond its size (a vector holds up to twice its size, and three times while it grows), and
// references to its elements stay valid while it grows.

#include <cstddef>
#include <memory>
#include <vector>

namespace visim {

template <typename T, int kChunkBits = 14>
class ChunkedArray {
 public:
  static constexpr size_t kChunkSize = size_t{1} << kChunkBits;

  ChunkedArray() = default;
  // Moving takes the chunks (elements keep their addresses) and leaves the source empty.
  ChunkedArray(ChunkedArray&& other) noexcept
      : chunks_(std::move(other.chunks_)), size_(other.size_) {
    other.clear();
  }
  ChunkedArray& operator=(ChunkedArray&& other) noexcept {
    if (this != &other) {
      chunks_ = std::move(other.chunks_);
      size_ = other.size_;
      other.clear();
    }
    return *this;
  }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  const T& operator[](size_t i) const { return chunks_[i >> kChunkBits][i & (kChunkSize - 1)]; }
  T& operator[](size_t i) { return chunks_[i >> kChunkBits][i & (kChunkSize - 1)]; }
  const T& back() const { return (*this)[size_ - 1]; }

  void push_back(const T& value) {
    if ((size_ & (kChunkSize - 1)) == 0 && (size_ >> kChunkBits) == chunks_.size()) {
      // new T[] without (): elements are default-initialised, not zeroed; each is written
      // before it is read.
      chunks_.push_back(std::unique_ptr<T[]>(new T[kChunkSize]));
    }
    (*this)[size_++] = value;
  }

  // Drops every element and frees the chunks.
  void clear() {
    chunks_.clear();
    size_ = 0;
  }

 private:
  std::vector<std::unique_ptr<T[]>> chunks_;
  size_t size_ = 0;
};

}  // namespace visim

#endif  // VISIM_BASE_CHUNKED_ARRAY_H_
