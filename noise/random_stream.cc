#include "noise/random_stream.h"

#include <cmath>
#include <limits>

#include "plugins/status_macros.h"

// This file is compiled with -ffp-contract=off (see BUILD): every expression below rounds after
// each operation, as written, on every compiler.

namespace visim {
namespace {

// ln 2 split so that e * kLn2Hi is exact for |e| < 2^11 (fdlibm's split).
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kSqrtHalf = 0.70710678118654752440;

// R(z) = sum_{k=1..11} 2 z^k / (2k + 1), the tail of 2 atanh(s) / s - 2 with z = s^2. For
// |s| <= 3 - 2 sqrt(2) the first omitted term is below 2^-60 relative.
double AtanhTail(double z) {
  double r = 2.0 / 23.0;
  r = 2.0 / 21.0 + z * r;
  r = 2.0 / 19.0 + z * r;
  r = 2.0 / 17.0 + z * r;
  r = 2.0 / 15.0 + z * r;
  r = 2.0 / 13.0 + z * r;
  r = 2.0 / 11.0 + z * r;
  r = 2.0 / 9.0 + z * r;
  r = 2.0 / 7.0 + z * r;
  r = 2.0 / 5.0 + z * r;
  r = 2.0 / 3.0 + z * r;
  return z * r;
}

// Wichura (1988), Algorithm AS241 PPND16: rational approximations of the normal quantile.
constexpr double kA[8] = {3.3871328727963666080e0,  1.3314166789178437745e+2,
                          1.9715909503065514427e+3, 1.3731693765509461125e+4,
                          4.5921953931549871457e+4, 6.7265770927008700853e+4,
                          3.3430575583588128105e+4, 2.5090809287301226727e+3};
constexpr double kB[8] = {1.0,
                          4.2313330701600911252e+1,
                          6.8718700749205790830e+2,
                          5.3941960214247511077e+3,
                          2.1213794301586595867e+4,
                          3.9307895800092710610e+4,
                          2.8729085735721942674e+4,
                          5.2264952788528545610e+3};
constexpr double kC[8] = {1.42343711074968357734e0,  4.63033784615654529590e0,
                          5.76949722146069140550e0,  3.64784832476320460504e0,
                          1.27045825245236838258e0,  2.41780725177450611770e-1,
                          2.27238449892691845833e-2, 7.74545014278341407640e-4};
constexpr double kD[8] = {1.0,
                          2.05319162663775882187e0,
                          1.67638483018380384940e0,
                          6.89767334985100004550e-1,
                          1.48103976427480074590e-1,
                          1.51986665636164571966e-2,
                          5.47593808499534494600e-4,
                          1.05075007164441684324e-9};
constexpr double kE[8] = {6.65790464350110377720e0,  5.46378491116411436990e0,
                          1.78482653991729133580e0,  2.96560571828504891230e-1,
                          2.65321895265761230930e-2, 1.24266094738807843860e-3,
                          2.71155556874348757815e-5, 2.01033439929228813265e-7};
constexpr double kF[8] = {1.0,
                          5.99832206555887937690e-1,
                          1.36929880922735805310e-1,
                          1.48753612908506148525e-2,
                          7.86869131145613259100e-4,
                          1.84631831751005468180e-5,
                          1.42151175831644588870e-7,
                          2.04426310338993978564e-15};

// Horner evaluation of c[0] + c[1] x + ... + c[7] x^7.
inline double Poly7(const double (&c)[8], double x) {
  double r = c[7];
  for (int i = 6; i >= 0; --i) r = r * x + c[i];
  return r;
}

}  // namespace

uint64_t Fnv1a64(absl::string_view text) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<uint8_t>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

double DeterministicLog(double x) {
  if (std::isnan(x) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  // x = m 2^e with m in [sqrt(1/2), sqrt(2)); frexp and ldexp-style scaling by 2 are exact.
  int e = 0;
  double m = std::frexp(x, &e);  // m in [0.5, 1)
  if (m < kSqrtHalf) {
    m *= 2.0;
    --e;
  }
  // log(m) = log(1 + f) = 2 atanh(s), s = f / (2 + f), arranged as in fdlibm so that the large
  // terms are added last: log(1 + f) = f - (hfsq - s (hfsq + R)).
  const double f = m - 1.0;  // exact (Sterbenz)
  const double s = f / (2.0 + f);
  const double hfsq = 0.5 * f * f;
  const double r = AtanhTail(s * s);
  const double dk = static_cast<double>(e);
  return dk * kLn2Hi - ((hfsq - (s * (hfsq + r) + dk * kLn2Lo)) - f);
}

namespace {

// The tails of AS241 (|p - 1/2| > 0.425, 15 % of the draws), kept out of line so that the
// central rational function inlines into the sampling loops.
[[gnu::noinline]] double NormalQuantileTail(double p, double q) {
  double r = q < 0.0 ? p : 1.0 - p;  // 1 - p is exact for p in [0.5, 1]
  if (r == 0.0) {
    return q < 0.0 ? -std::numeric_limits<double>::infinity()
                   : std::numeric_limits<double>::infinity();
  }
  r = std::sqrt(-DeterministicLog(r));
  double value;
  if (r <= 5.0) {
    r -= 1.6;
    value = Poly7(kC, r) / Poly7(kD, r);
  } else {
    r -= 5.0;
    value = Poly7(kE, r) / Poly7(kF, r);
  }
  return q < 0.0 ? -value : value;
}

// p in [0, 1].
inline double Quantile(double p) {
  const double q = p - 0.5;
  if (std::fabs(q) <= 0.425) {
    const double r = 0.180625 - q * q;
    return q * Poly7(kA, r) / Poly7(kB, r);
  }
  return NormalQuantileTail(p, q);
}

// p = (k + 1/2) 2^-52 with k the top 52 bits: exact, strictly inside (0, 1), symmetric about
// 1/2, so the quantile is finite (|value| < 8.3) and the sign is unbiased.
inline double UniformForQuantile(uint64_t bits) {
  return (static_cast<double>(bits >> 12) + 0.5) * 0x1.0p-52;
}

}  // namespace

double NormalQuantile(double p) {
  if (!(p >= 0.0 && p <= 1.0)) return std::numeric_limits<double>::quiet_NaN();
  return Quantile(p);
}

RandomStream::RandomStream(uint64_t seed, absl::string_view stream_name) {
  uint64_t z = SplitMix64Mix(seed) ^ Fnv1a64(stream_name);
  for (uint64_t& word : s_) word = SplitMix64Next(&z);
  // SplitMix64 is a bijection over four distinct counter values, so the state is never all zero.
}

RandomStream RandomStream::FromState(const State& state) {
  VISIM_CHECK((state.s[0] | state.s[1] | state.s[2] | state.s[3]) != 0)
      << "xoshiro256** state must not be all zero";
  RandomStream stream;
  for (int i = 0; i < 4; ++i) stream.s_[i] = state.s[i];
  return stream;
}

double RandomStream::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

double RandomStream::Normal() { return Quantile(UniformForQuantile(NextU64())); }

void RandomStream::Normals(double* out, int n) {
  for (int i = 0; i < n; ++i) out[i] = Quantile(UniformForQuantile(NextU64()));
}

uint64_t RandomStream::UniformInt(uint64_t n) {
  VISIM_CHECK(n > 0) << "UniformInt needs n > 0";
  // Accept only r >= 2^64 mod n: the accepted range then holds a whole number of copies of
  // [0, n), so r % n is exactly uniform. Fewer than half of the draws are ever rejected.
  const uint64_t threshold = (0 - n) % n;
  while (true) {
    const uint64_t r = NextU64();
    if (r >= threshold) return r % n;
  }
}

}  // namespace visim
