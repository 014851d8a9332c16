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
#include <random>
#include <vector>

#include "benchmark/benchmark.h"
#include "io/shortest_double.h"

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

// Rows of four values with WriteShortestDoubles ("a,b,c,d", as a feature row's pixels), the
// time again per value.
void BM_FormatRows(benchmark::State& state) {
  const std::vector<double> values = Values(static_cast<Kind>(state.range(0)));
  constexpr size_t kRow = 4;
  char buffer[ShortestDoublesScratchChars(kRow)];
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

#define VISIM_FORMAT_KINDS ArgName("kind")->DenseRange(kMeasurement, kBits)
BENCHMARK_TEMPLATE(BM_Format, StdToChars)->VISIM_FORMAT_KINDS;
BENCHMARK_TEMPLATE(BM_Format, Shortest)->VISIM_FORMAT_KINDS;
BENCHMARK(BM_FormatRows)->VISIM_FORMAT_KINDS;

}  // namespace
}  // namespace visim
