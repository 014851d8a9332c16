// Nanoseconds per double of WriteShortestDouble against libstdc++'s std::to_chars (the text the
// output sinks used to be written with, and still must match byte for byte), on the kinds of
// values the sinks write:
//   Measurement  |x| log-uniform in 1e-6..1e4, either sign (IMU, poses, velocities, biases)
//   Pixel        u, v in [0, 752) (features.csv)
//   Stamp        epoch seconds like 1403636579.763555527 (TUM ground truth)
//   Bits         random 64-bit patterns (any double: subnormals, huge exponents)
// The `per_double` counter is CPU seconds per value (printed as e.g. "25.3n": 25.3 ns).
//
//   bazel run //io:shortest_double_benchmark -- --benchmark_repetitions=5

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "benchmark/benchmark.h"
#include "io/shortest_double.h"
#include "simd/isa.h"

namespace visim {
namespace {

enum Kind { kMeasurement, kPixel, kStamp, kBits };

std::vector<double> Values(Kind kind) {
  std::mt19937_64 rng(kind + 1);
  std::uniform_real_distribution<double> log10_magnitude(-6.0, 4.0), pixel(0.0, 752.0),
      stamp(1403636579.0, 1403636579.0 + 1e4);
  std::vector<double> values(4096);
  for (double& v : values) {
    switch (kind) {
      case kMeasurement:
        v = std::pow(10.0, log10_magnitude(rng)) * ((rng() & 1) ? 1.0 : -1.0);
        break;
      case kPixel:
        v = pixel(rng);
        break;
      case kStamp:
        v = stamp(rng);
        break;
      case kBits: {
        const uint64_t bits = rng();
        std::memcpy(&v, &bits, sizeof(v));
        break;
      }
    }
  }
  return values;
}

struct StdToChars {
  static char* Write(double v, char* out) {
    return std::to_chars(out, out + kShortestDoubleScratchChars, v).ptr;
  }
};
struct Shortest {
  static char* Write(double v, char* out) { return WriteShortestDouble(v, out); }
};

// CPU time per value, and characters per value, over the iterations of `values_per_iteration`.
void SetCounters(size_t values_per_iteration, int64_t chars, benchmark::State* state) {
  const double doubles = static_cast<double>(state->iterations()) * values_per_iteration;
  state->counters["per_double"] =
      benchmark::Counter(doubles, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state->counters["chars_per_double"] = static_cast<double>(chars) / doubles;
}

template <typename Formatter>
void BM_Format(benchmark::State& state) {
  const std::vector<double> values = Values(static_cast<Kind>(state.range(0)));
  char buffer[kShortestDoubleScratchChars];
  int64_t chars = 0;
  for (auto _ : state) {
    for (double v : values) {
      chars += Formatter::Write(v, buffer) - buffer;
      // Not DoNotOptimize(end): gcc's code for its "+m,r" operand with -fsanitize=address left
      // garbage in the pointer. The count depends on every write, and the buffer escapes here.
      benchmark::DoNotOptimize(buffer);
    }
    benchmark::ClobberMemory();
  }
  SetCounters(values.size(), chars, &state);
}

// Rows of `row` values with WriteShortestDoubles ("a,b,c,d", as a feature row's pixels), with
// the instruction sets up to `isa` (2: AVX2, pairs of values; 3: AVX-512 lanes), the time again
// per value.
// The instruction set a row benchmark's argument "isa" asks for, or null (and the benchmark
// skipped) where this processor lacks it.
std::unique_ptr<simd::ScopedIsaCap> CapIsa(benchmark::State& state) {
  const simd::Isa isa = static_cast<simd::Isa>(state.range(2));
  if (simd::IsaAvailable(isa)) return std::make_unique<simd::ScopedIsaCap>(isa);
  state.SkipWithError("instruction set not available here");
  return nullptr;
}

void BM_FormatRows(benchmark::State& state) {
  const std::vector<double> values = Values(static_cast<Kind>(state.range(0)));
  const size_t kRow = static_cast<size_t>(state.range(1));
  const auto cap = CapIsa(state);
  if (cap == nullptr) return;
  std::vector<char> row_buffer(ShortestDoublesScratchChars(kRow));
  char* const buffer = row_buffer.data();
  int64_t chars = 0;
  for (auto _ : state) {
    for (size_t i = 0; i + kRow <= values.size(); i += kRow) {
      chars += WriteShortestDoubles(&values[i], kRow, ',', buffer) - buffer;
      benchmark::DoNotOptimize(buffer);
    }
    benchmark::ClobberMemory();
  }
  SetCounters(values.size(), chars, &state);
}

// The same rows as the sinks write them: a block of ShortestDoubleTexts::kCapacity values found
// together, then written `row` at a time.
void BM_FormatFoundRows(benchmark::State& state) {
  const std::vector<double> values = Values(static_cast<Kind>(state.range(0)));
  const size_t kRow = static_cast<size_t>(state.range(1));
  const auto cap = CapIsa(state);
  if (cap == nullptr) return;
  const size_t block = ShortestDoubleTexts::kCapacity / kRow * kRow;
  auto texts = std::make_unique<ShortestDoubleTexts>();
  std::vector<char> row_buffer(ShortestDoublesScratchChars(kRow));
  char* const buffer = row_buffer.data();
  int64_t chars = 0;
  for (auto _ : state) {
    for (size_t begin = 0; begin + block <= values.size(); begin += block) {
      texts->Find(&values[begin], block);
      for (size_t i = 0; i < block; i += kRow) {
        chars += texts->Write(i, kRow, ',', buffer) - buffer;
        benchmark::DoNotOptimize(buffer);
      }
    }
    benchmark::ClobberMemory();
  }
  SetCounters(values.size() / block * block, chars, &state);
}

#define VISIM_FORMAT_KINDS ArgName("kind")->DenseRange(kMeasurement, kBits)
BENCHMARK_TEMPLATE(BM_Format, StdToChars)->VISIM_FORMAT_KINDS;
BENCHMARK_TEMPLATE(BM_Format, Shortest)->VISIM_FORMAT_KINDS;
BENCHMARK(BM_FormatRows)
    ->ArgNames({"kind", "row", "isa"})
    ->ArgsProduct({benchmark::CreateDenseRange(kMeasurement, kBits, 1),
                   {4, 5, 6, 16, 64},
                   {static_cast<int>(simd::Isa::kAvx2), static_cast<int>(simd::Isa::kAvx512)}});
BENCHMARK(BM_FormatFoundRows)
    ->ArgNames({"kind", "row", "isa"})
    ->ArgsProduct({benchmark::CreateDenseRange(kMeasurement, kBits, 1),
                   {4, 6, 16},
                   {static_cast<int>(simd::Isa::kAvx2), static_cast<int>(simd::Isa::kAvx512)}});

}  // namespace
}  // namespace visim
