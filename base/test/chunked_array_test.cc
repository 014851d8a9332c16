#include "base/chunked_array.h"

#include <cstdint>
#include <utility>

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

}  // namespace
}  // namespace visim
