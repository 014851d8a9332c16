#include "base/chunked_array.h"

#include <cstdint>
#include <utility>

#include "base/huge_page_slab.h"
#include "gtest/gtest.h"

namespace visim {
namespace {

TEST(ChunkedArray, HoldsWhatWasAppendedAcrossChunkEdges) {
  ChunkedArray<uint64_t, 3> a;  // chunks of 8
  EXPECT_TRUE(a.empty());
  for (uint64_t i = 0; i < 100; ++i) {
    a.push_back(i * i);
    ASSERT_EQ(a.size(), i + 1);
    ASSERT_EQ(a.back(), i * i);
  }
  for (uint64_t i = 0; i < 100; ++i) EXPECT_EQ(a[i], i * i);
  a[17] = 5;
  EXPECT_EQ(a[17], 5u);
}

TEST(ChunkedArray, ElementsDoNotMoveWhenItGrows) {
  ChunkedArray<int, 2> a;
  a.push_back(1);
  const int* first = &a[0];
  for (int i = 0; i < 1000; ++i) a.push_back(i);
  EXPECT_EQ(first, &a[0]);
  EXPECT_EQ(*first, 1);
}

TEST(ChunkedArray, ClearEmptiesAndCanBeRefilled) {
  ChunkedArray<int, 2> a;
  for (int i = 0; i < 9; ++i) a.push_back(i);
  a.clear();
  EXPECT_EQ(a.size(), 0u);
  a.push_back(42);
  EXPECT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0], 42);
}

TEST(ChunkedArray, MovingTakesTheElementsAndEmptiesTheSource) {
  ChunkedArray<int, 2> a;
  for (int i = 0; i < 6; ++i) a.push_back(i);
  const int* third = &a[2];
  ChunkedArray<int, 2> b(std::move(a));
  EXPECT_EQ(a.size(), 0u);  // NOLINT(bugprone-use-after-move): a moved-from array is empty
  ASSERT_EQ(b.size(), 6u);
  EXPECT_EQ(&b[2], third);
  ChunkedArray<int, 2> c;
  c.push_back(9);
  c = std::move(b);
  EXPECT_EQ(b.size(), 0u);  // NOLINT(bugprone-use-after-move)
  ASSERT_EQ(c.size(), 6u);
  EXPECT_EQ(c[5], 5);
}

// Past its first 4 MiB the array takes its chunks from huge-page slabs: the elements, their
// addresses, moving and clearing behave the same, and the first slab chunk starts a huge page.
TEST(ChunkedArray, LargeArraysGrowIntoHugePageSlabs) {
  using Array = ChunkedArray<uint64_t, 10>;  // 8 KiB chunks: 513 from the heap, then slabs
  const size_t n = 3 * (size_t{4} << 20) / sizeof(uint64_t);  // 12 MiB of elements
  Array a;
  for (size_t i = 0; i < n; ++i) a.push_back(i * 3);
  ASSERT_EQ(a.size(), n);
  for (size_t i = 0; i < n; i += 997) ASSERT_EQ(a[i], i * 3) << i;
  EXPECT_EQ(a.back(), (n - 1) * 3);
  const size_t first_slab_element = 513 * Array::kChunkSize;
  void* probe = AllocateHugePageSlab(kHugePageBytes);
  if (probe != nullptr) {  // not under a sanitizer
    FreeHugePageSlab(probe, kHugePageBytes);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(&a[first_slab_element]) % kHugePageBytes, 0u);
  }
  const uint64_t* late = &a[n - 5];
  Array b(std::move(a));
  EXPECT_EQ(a.size(), 0u);  // NOLINT(bugprone-use-after-move)
  ASSERT_EQ(b.size(), n);
  EXPECT_EQ(&b[n - 5], late);
  EXPECT_EQ(b[first_slab_element], first_slab_element * 3);
  Array c;
  c.push_back(1);
  c = std::move(b);
  ASSERT_EQ(c.size(), n);
  EXPECT_EQ(c[n - 1], (n - 1) * 3);
  c.clear();
  EXPECT_TRUE(c.empty());
  for (size_t i = 0; i < n; ++i) c.push_back(i);
  EXPECT_EQ(c[n / 2], n / 2);
}

// Without slabs a large array stays in the heap and holds the same.
TEST(ChunkedArray, LargeArraysWithoutSlabsStayInTheHeap) {
  ChunkedArray<uint64_t, 10, /*kUseSlabs=*/false> a;
  const size_t n = 3 * (size_t{4} << 20) / sizeof(uint64_t);
  for (size_t i = 0; i < n; ++i) a.push_back(i ^ 0x5555);
  for (size_t i = 0; i < n; i += 1009) ASSERT_EQ(a[i], i ^ 0x5555) << i;
}

}  // namespace
}  // namespace visim
