#ifndef VISIM_NOISE_RANDOM_STREAM_H_
#define VISIM_NOISE_RANDOM_STREAM_H_

// Reproducible random streams: no global RNG, one independent generator per (seed, stream name).
//
// Every value is bit-identical on any conforming compiler and standard library:
// - the generator is xoshiro256** (integer arithmetic only);
// - Uniform() scales the top 53 bits by 2^-53 (exact);
// - Normal() is a 256-layer ziggurat (Marsaglia & Tsang 2000) whose tables are hex-float
//   constants generated once (noise/gen_ziggurat_tables.py -> noise/ziggurat_tables.inc); its
//   rare wedge and tail paths use + - * / and a logarithm and exponential implemented here
//   (frexp / floor / ldexp range reduction, which are exact, plus fixed series), all correctly
//   rounded under IEEE 754 and compiled with -ffp-contract=off; no inexact libm function is
//   called.
// std::normal_distribution is avoided on purpose: its algorithm is implementation-defined.
//
// Stream derivation (documented so other tools can reproduce it):
//   name_hash = FNV-1a-64(stream_name)       (offset 0xcbf29ce484222325, prime 0x100000001b3)
//   z         = SplitMix64Mix(seed) ^ name_hash
//   s[0..3]   = four successive SplitMix64 outputs starting from state z
// so two names, or two seeds, give unrelated streams, and adding a stream never shifts another.

#include <cstdint>

#include "absl/strings/string_view.h"

namespace visim {

// The SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
inline constexpr uint64_t SplitMix64Mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The SplitMix64 generator step: advances `state` by the golden gamma and mixes it.
inline constexpr uint64_t SplitMix64Next(uint64_t* state) {
  *state += 0x9e3779b97f4a7c15ULL;
  return SplitMix64Mix(*state);
}

// FNV-1a 64-bit hash of the bytes of `text`.
uint64_t Fnv1a64(absl::string_view text);

// Natural logarithm of a positive finite double, computed only with IEEE-exact operations so the
// result is the same everywhere (std::log is not guaranteed to be). Accurate to ~1 ulp. Returns
// -inf for 0 and NaN for negative or NaN input; +inf for +inf.
double DeterministicLog(double x);

// e^x with IEEE-exact operations only, like DeterministicLog. Accurate to ~1 ulp. Returns +inf
// above ~709.78, 0 below ~-745.2, NaN for NaN.
double DeterministicExp(double x);

namespace ziggurat_internal {
// The ziggurat's wedge test for layer `layer` (1..255), x in [X[layer + 1], X[layer]) and y in
// [F[layer], F[layer + 1]): 1 when y < exp(-x^2 / 2) for certain, -1 when not, 0 when only
// DeterministicExp can tell (exposed for its test).
int WedgeVerdict(int layer, double x, double y);
}  // namespace ziggurat_internal

// Inverse of the standard normal CDF (AS241 PPND16, relative accuracy ~1e-16) for p in (0, 1);
// +-inf at p = 1 / 0 and NaN outside [0, 1].
double NormalQuantile(double p);

class RandomStream {
 public:
  // The stream of `stream_name` (e.g. "imu0", "cam1/pixel_noise") under `seed`.
  RandomStream(uint64_t seed, absl::string_view stream_name);

  // 64 uniformly distributed bits (xoshiro256**, Blackman & Vigna 2018).
  uint64_t NextU64() { return Step(s_[0], s_[1], s_[2], s_[3]); }

  // Uniform in [0, 1), a multiple of 2^-53.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi): lo + (hi - lo) * Uniform().
  double Uniform(double lo, double hi);
  // Standard normal (ziggurat, see above). Consumes a variable number of NextU64() draws: one
  // for 98.5 % of the values, on average about 1.022 (a wedge test takes one more draw, a
  // rejected point restarts, the tail beyond r = 3.654 takes two per attempt). Streams are per
  // sensor, so only the stream's own later values depend on this.
  double Normal();
  // Fills out[0..n) with standard normals: exactly the values of n Normal() calls, in order, but
  // without a call per value.
  void Normals(double* out, int n);
  // Uniform integer in [0, n), without modulo bias (rejection). n must be > 0.
  uint64_t UniformInt(uint64_t n);

  // The generator state, e.g. to check that two streams differ or to snapshot and restore.
  struct State {
    uint64_t s[4];
  };
  State state() const { return State{{s_[0], s_[1], s_[2], s_[3]}}; }
  // A stream resumed from a snapshot. The state must not be all zero.
  static RandomStream FromState(const State& state);

 private:
  RandomStream() = default;
  static constexpr uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  // One xoshiro256** step of the state s0..s3; returns its output.
  static uint64_t Step(uint64_t& s0, uint64_t& s1, uint64_t& s2, uint64_t& s3) {
    const uint64_t result = Rotl(s1 * 5, 7) * 9;
    const uint64_t t = s1 << 17;
    s2 ^= s0;
    s3 ^= s1;
    s1 ^= s2;
    s0 ^= s3;
    s2 ^= t;
    s3 = Rotl(s3, 45);
    return result;
  }
  uint64_t s_[4];
};

}  // namespace visim

#endif  // VISIM_NOISE_RANDOM_STREAM_H_
