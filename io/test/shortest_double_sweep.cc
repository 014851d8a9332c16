// The long check of WriteShortestDouble against libstdc++'s std::to_chars: `count` random bit
// patterns (default 1e9, seed 1), each with both signs. Prints the first mismatches and fails if
// there is any. Minutes long, so a manual target:
//
//   bazel test //io:shortest_double_sweep_test --test_output=all
//   bazel run //io:shortest_double_sweep_test -- 100000000 7   # count, seed

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "io/test/to_chars_reference.h"

int main(int argc, char** argv) {
  const int64_t count = argc > 1 ? std::strtoll(argv[1], nullptr, 10) : 1000000000;
  const uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  std::mt19937_64 rng(seed);
  int64_t mismatches = 0;
  for (int64_t i = 0; i < count; ++i) {
    const uint64_t bits = rng();
    for (uint64_t b : {bits, bits ^ (uint64_t{1} << 63)}) {
      double value;
      std::memcpy(&value, &b, sizeof(value));
      const std::string mismatch = visim::MismatchWithToChars(value);
      if (!mismatch.empty() && ++mismatches <= 20) std::printf("%s\n", mismatch.c_str());
    }
    if ((i + 1) % 100000000 == 0) {
      std::printf("%lld patterns, %lld mismatches\n", static_cast<long long>(i + 1),
                  static_cast<long long>(mismatches));
      std::fflush(stdout);
    }
  }
  std::printf("seed %llu: %lld random bit patterns x 2 signs, %lld mismatches\n",
              static_cast<unsigned long long>(seed), static_cast<long long>(count),
              static_cast<long long>(mismatches));
  return mismatches == 0 ? 0 : 1;
}
