// The long check of WriteShortestDouble against libstdc++'s std::to_chars: `count` random bit
// patterns (default 1e9, seed 1), each with both signs; and of ShortestDoubleTexts (the AVX-512
// lanes, where the processor has them) against WriteShortestDouble, on those values and as many
// of the sinks' kind (|x| log-uniform in 1e-6..1e4, either sign), found 512 at a time. Prints the
// first mismatches and fails if there is any. Minutes long, so a manual target:
//
//   bazel test //io:shortest_double_sweep_test --test_output=all
//   bazel run //io:shortest_double_sweep_test -- 100000000 7   # count, seed

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "io/shortest_double.h"
#include "io/test/to_chars_reference.h"

namespace {

// The found texts of `values`, written whole, against the singles joined by commas.
int64_t FoundTextsMismatches(const std::vector<double>& values, visim::ShortestDoubleTexts* texts,
                             std::vector<char>* out) {
  texts->Find(values.data(), values.size());
  std::string expected;
  char single[visim::kShortestDoubleScratchChars];
  for (size_t i = 0; i < values.size(); ++i) {
    if (i > 0) expected += ',';
    expected.append(single, visim::WriteShortestDouble(values[i], single));
  }
  const std::string found(out->data(), texts->Write(0, values.size(), ',', out->data()));
  if (found == expected) return 0;
  std::printf("found texts: %s\n  instead of %s\n", found.c_str(), expected.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const int64_t count = argc > 1 ? std::strtoll(argv[1], nullptr, 10) : 1000000000;
  const uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  std::mt19937_64 rng(seed);
  // Its own engine, so a seed's bit patterns are those of earlier sweeps.
  std::mt19937_64 measurement_rng(seed + 1);
  std::uniform_real_distribution<double> log10_magnitude(-6.0, 4.0);
  auto texts = std::make_unique<visim::ShortestDoubleTexts>();
  std::vector<char> out(visim::ShortestDoublesScratchChars(visim::ShortestDoubleTexts::kCapacity));
  std::vector<double> patterns, measurements;
  int64_t mismatches = 0;
  for (int64_t i = 0; i < count; ++i) {
    const uint64_t bits = rng();
    for (uint64_t b : {bits, bits ^ (uint64_t{1} << 63)}) {
      double value;
      std::memcpy(&value, &b, sizeof(value));
      const std::string mismatch = visim::MismatchWithToChars(value);
      if (!mismatch.empty() && ++mismatches <= 20) std::printf("%s\n", mismatch.c_str());
      patterns.push_back(value);
      measurements.push_back(std::pow(10.0, log10_magnitude(measurement_rng)) *
                             ((b >> 63) ? -1.0 : 1.0));
    }
    if (patterns.size() == visim::ShortestDoubleTexts::kCapacity) {
      mismatches += FoundTextsMismatches(patterns, texts.get(), &out);
      mismatches += FoundTextsMismatches(measurements, texts.get(), &out);
      patterns.clear();
      measurements.clear();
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
