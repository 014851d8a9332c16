#include "base/huge_page_heap.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "gtest/gtest.h"

namespace visim {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizerAllocator = true;  // it replaces malloc and never uses the break
#else
constexpr bool kSanitizerAllocator = false;
#endif

std::string ReadFile(const char* path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool HugePagesOffered() {
  const std::string mode = ReadFile("/sys/kernel/mm/transparent_hugepage/enabled");
  return !mode.empty() && !absl::StrContains(mode, "[never]");
}

// The VmFlags line of the mapping that holds `address` in /proc/self/smaps ("" if none).
std::string VmFlagsOf(const void* address) {
  const uintptr_t a = reinterpret_cast<uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    const std::string range = line.substr(0, line.find(' '));
    const std::vector<std::string> ends = absl::StrSplit(range, '-');
    uint64_t begin = 0, end = 0;
    if (ends.size() == 2 && absl::SimpleHexAtoi(ends[0], &begin) &&
        absl::SimpleHexAtoi(ends[1], &end)) {
      inside = begin <= a && a < end;
      continue;
    }
    if (inside && absl::StartsWith(line, "VmFlags:")) return line;
  }
  return "";
}

TEST(HugePageHeap, MarksTheHeapWhereMidSizedAllocationsLand) {
  if (kSanitizerAllocator) GTEST_SKIP() << "a sanitizer's allocator does not use the heap";
  if (!HugePagesOffered()) GTEST_SKIP() << "this kernel offers no transparent huge pages";
  ASSERT_TRUE(BackHeapWithHugePages());
  // 3 MiB is below the 4 MiB threshold, so it comes from the heap's top; the region's first
  // 2 MiB boundary is less than 2 MiB into the block, so the allocation's end lies past it.
  const size_t bytes = size_t{3} << 20;
  char* block = static_cast<char*>(std::malloc(bytes));
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, bytes);
  EXPECT_TRUE(absl::StrContains(VmFlagsOf(block + bytes - 1), " hg"))
      << VmFlagsOf(block + bytes - 1);
  // The region starts on a 2 MiB boundary, so the heap's next allocations, from its start, are
  // in huge pages from their first byte (not in 4 KiB pages before the first boundary).
  EXPECT_TRUE(absl::StrContains(VmFlagsOf(block), " hg")) << VmFlagsOf(block);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(block) % (size_t{2} << 20), 0u);
  std::free(block);
  // One larger than the region's free space, and above the threshold, is mapped on its own.
  const size_t large = size_t{24} << 20;
  char* big = static_cast<char*>(std::malloc(large));
  ASSERT_NE(big, nullptr);
  big[0] = 1;
  EXPECT_FALSE(absl::StrContains(VmFlagsOf(big), " hg")) << VmFlagsOf(big);
  std::free(big);
}

TEST(HugePageHeap, RefusesARegionTooSmallToHoldAHugePage) {
  EXPECT_FALSE(BackHeapWithHugePages({.region_bytes = size_t{1} << 20}));
}

}  // namespace
}  // namespace visim
