#include "noise/random_stream.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "base/status_macros.h"

// This file is compiled with -ffp-contract=off (see BUILD): every expression below rounds after
// each operation, as written, on every compiler.

namespace visim {
namespace {

// ln 2 split so that e * kLn2Hi is exact for |e| < 2^11 (fdlibm's split).
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kSqrtHalf = 0.70710678118654752440;
constexpr double kInvLn2 = 1.44269504088896338700e+00;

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

double DeterministicExp(double x) {
  if (std::isnan(x)) return x;
  // Beyond these exp overflows to +inf / underflows below half the smallest subnormal.
  if (x > 709.782712893384) return std::numeric_limits<double>::infinity();
  if (x < -745.2) return 0.0;
  // x = k ln2 + r with |r| <= ln2 / 2 (a little more where x * (1/ln2) rounds). kLn2Hi has only
  // 32 significant bits, so k * kLn2Hi and x - k * kLn2Hi are exact for |k| < 2^11.
  const double k = std::floor(x * kInvLn2 + 0.5);  // floor is exact
  const double hi = x - k * kLn2Hi;
  const double lo = k * kLn2Lo;
  const double r = hi - lo;
  // exp(r) = 1 + r + r^2 T(r), T the Taylor tail up to r^14 / 14!: for |r| < 0.35 the first
  // omitted term is below 2^-62 relative. Adding the small terms first keeps the error ~1 ulp.
  double t = 1.0 / 87178291200.0;  // 1 / 14!
  t = 1.0 / 6227020800.0 + r * t;
  t = 1.0 / 479001600.0 + r * t;
  t = 1.0 / 39916800.0 + r * t;
  t = 1.0 / 3628800.0 + r * t;
  t = 1.0 / 362880.0 + r * t;
  t = 1.0 / 40320.0 + r * t;
  t = 1.0 / 5040.0 + r * t;
  t = 1.0 / 720.0 + r * t;
  t = 1.0 / 120.0 + r * t;
  t = 1.0 / 24.0 + r * t;
  t = 1.0 / 6.0 + r * t;
  t = 0.5 + r * t;
  const double e = 1.0 + (hi - (lo - r * r * t));
  // Scaling by 2^k is exact (or one correct rounding in the subnormal range).
  return std::ldexp(e, static_cast<int>(k));
}

namespace {

// The tails of AS241 (|p - 1/2| > 0.425), kept out of line so that the central rational
// function inlines.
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

}  // namespace

double NormalQuantile(double p) {
  if (!(p >= 0.0 && p <= 1.0)) return std::numeric_limits<double>::quiet_NaN();
  return Quantile(p);
}

namespace {

#include "noise/ziggurat_tables.inc"

// The ziggurat's use of one 64-bit draw: bits 0-7 pick the layer, bit 8 is the sign, bits 11-63
// are the uniform position in the layer (as Uniform() would give), so the three are independent.
struct ZigguratDraw {
  explicit ZigguratDraw(uint64_t b)
      : bits(b),
        layer(static_cast<int>(b & 0xff)),
        x(static_cast<double>(b >> 11) * 0x1.0p-53 * kZigguratX[b & 0xff]) {}
  // x below the next layer's width: the point lies under the density everywhere in this layer's
  // rectangle, so it is accepted at once (the fast path).
  bool SurelyUnderTheDensity() const { return x < kZigguratX[layer + 1]; }
  uint64_t bits;
  int layer;
  double x;  // in [0, X[layer])
};

// +x or -x by bit 8 of the draw: flipping the IEEE sign bit keeps the two halves exact mirrors
// and avoids an unpredictable branch.
inline double WithSign(double x, uint64_t bits) {
  uint64_t word;
  std::memcpy(&word, &x, sizeof(word));
  word ^= (bits & 0x100) << 55;
  std::memcpy(&x, &word, sizeof(word));
  return x;
}

// A uniform in (0, 1], a multiple of 2^-53, so its logarithm is finite.
inline double UniformOpenAtZero(RandomStream& stream) {
  return (static_cast<double>(stream.NextU64() >> 11) + 1.0) * 0x1.0p-53;
}

}  // namespace

namespace ziggurat_internal {

int WedgeVerdict(int layer, double x, double y) {
  // On [a, b] = [X[layer + 1], X[layer]] the density f(x) = exp(-x^2 / 2) is convex where x >= 1
  // and concave where x <= 1, so the chord through the layer's corners and the tangents at them
  // bound it: from above and below where convex, the other way round where concave. A point clear
  // of both bounds by kMargin is decided without the exponential. kMargin dwarfs every rounding
  // involved (the tables' ~1e-16, DeterministicExp's ulp, the bounds' own few ulps; f <= 1), so
  // a decided point gets DeterministicExp's verdict; only points within ~1e-12 of the density,
  // or in the one layer around the inflection, are left to it.
  constexpr double kMargin = 1e-12;
  const double a = kZigguratX[layer + 1], b = kZigguratX[layer];
  const double fa = kZigguratF[layer + 1], fb = kZigguratF[layer];
  const double chord = fb + (fa - fb) * ((b - x) / (b - a));
  // f'(p) = -p f(p).
  const double tangent_a = fa * (1.0 - a * (x - a));
  const double tangent_b = fb * (1.0 + b * (b - x));
  double lower, upper;
  if (a >= 1.0) {
    lower = std::max(tangent_a, tangent_b);
    upper = chord;
  } else if (b <= 1.0) {
    lower = chord;
    upper = std::min(tangent_a, tangent_b);
  } else {
    return 0;
  }
  if (y < lower - kMargin) return 1;
  if (y >= upper + kMargin) return -1;
  return 0;
}

}  // namespace ziggurat_internal

namespace {

// The rare paths (about 1.5 % of the first draws): the wedge of a layer (x beyond the next
// layer's width: accept with probability (f(x) - F[i]) / (F[i+1] - F[i]) using one more
// uniform), and the tail beyond r (Marsaglia 1964: x = -ln(U1) / r, y = -ln(U2), accept if
// 2 y > x^2, giving r + x). A rejected wedge point restarts from a fresh draw, as the ziggurat
// requires; the tail reuses the first draw's sign. Kept out of line so that the fast path
// inlines into the sampling loops.
[[gnu::noinline]] double ZigguratSlowPath(RandomStream& stream, ZigguratDraw d) {
  while (true) {
    const int i = d.layer;
    if (i == 0) {
      while (true) {
        const double x = -DeterministicLog(UniformOpenAtZero(stream)) * kZigguratInvR;
        const double y = -DeterministicLog(UniformOpenAtZero(stream));
        if (y + y > x * x) return WithSign(kZigguratR + x, d.bits);
      }
    }
    const double y = kZigguratF[i] + stream.Uniform() * (kZigguratF[i + 1] - kZigguratF[i]);
    const int verdict = ziggurat_internal::WedgeVerdict(i, d.x, y);
    if (verdict > 0 || (verdict == 0 && y < DeterministicExp(-0.5 * d.x * d.x))) {
      return WithSign(d.x, d.bits);
    }
    d = ZigguratDraw(stream.NextU64());
    if (d.SurelyUnderTheDensity()) return WithSign(d.x, d.bits);
  }
}

// 256-layer ziggurat (Marsaglia & Tsang 2000). The fast path (98.5 % of the values) is one draw,
// one table lookup, one multiplication and one comparison: x below the next layer's width lies
// under the density everywhere in this layer's rectangle.
inline double ZigguratNormal(RandomStream& stream) {
  const ZigguratDraw d(stream.NextU64());
  if (d.SurelyUnderTheDensity()) return WithSign(d.x, d.bits);
  return ZigguratSlowPath(stream, d);
}

}  // namespace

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

double RandomStream::Normal() { return ZigguratNormal(*this); }

void RandomStream::Normals(double* out, int n) {
  // ZigguratNormal's fast path on a copy of the state in locals. On s_ itself the compiler keeps
  // the state in memory, because the out-of-line slow path takes the stream by reference: every
  // draw would store the four words and the next load them back, a store-to-load forwarding
  // delay on the chain of every value. The copy is stored to s_ before the slow path and
  // reloaded after it.
  uint64_t s0 = s_[0], s1 = s_[1], s2 = s_[2], s3 = s_[3];
  for (int i = 0; i < n; ++i) {
    const ZigguratDraw d(Step(s0, s1, s2, s3));
    if (d.SurelyUnderTheDensity()) {
      out[i] = WithSign(d.x, d.bits);
      continue;
    }
    s_[0] = s0, s_[1] = s1, s_[2] = s2, s_[3] = s3;
    out[i] = ZigguratSlowPath(*this, d);
    s0 = s_[0], s1 = s_[1], s2 = s_[2], s3 = s_[3];
  }
  s_[0] = s0, s_[1] = s1, s_[2] = s2, s_[3] = s3;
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
