#ifndef VISIM_TRAJECTORY_UNIFORM_KNOTS_H_
#define VISIM_TRAJECTORY_UNIFORM_KNOTS_H_

#include <cstdint>
#include <numeric>

#include "trajectory/time.h"

namespace visim {

// Uniformly spaced times origin + k * spacing, with the spacing an exact rational number of
// nanoseconds (numerator / denominator). A mean input spacing such as 299259253502 / 5985 ns is
// not a whole nanosecond; rounding it would move the 6000th knot by 0.7 us. Every knot time and
// every lookup is integer arithmetic (128-bit), never an accumulated sum.
class UniformKnots {
 public:
  UniformKnots() = default;
  // spacing = numerator / denominator ns; both positive.
  UniformKnots(TimeNs origin, int64_t numerator, int64_t denominator) : origin_(origin) {
    const int64_t g = std::gcd(numerator, denominator);
    num_ = numerator / g;
    den_ = denominator / g;
  }
  static UniformKnots WholeNanos(TimeNs origin, TimeNs spacing) {
    return UniformKnots(origin, spacing, 1);
  }

  TimeNs origin() const { return origin_; }
  int64_t numerator() const { return num_; }
  int64_t denominator() const { return den_; }
  double spacing_ns() const { return static_cast<double>(num_) / static_cast<double>(den_); }
  double spacing_s() const { return spacing_ns() * 1e-9; }

  // Knot k relative to the origin, as (k * num) / den ns: floor and the remainder over den.
  TimeNs KnotFloor(int64_t k) const {
    const __int128 n = static_cast<__int128>(k) * num_;
    __int128 q = n / den_;
    if (n % den_ != 0 && n < 0) --q;
    return origin_ + static_cast<TimeNs>(q);
  }
  // Smallest whole ns at or after knot k.
  TimeNs KnotCeil(int64_t k) const {
    const __int128 n = static_cast<__int128>(k) * num_;
    __int128 q = n / den_;
    if (n % den_ != 0 && n > 0) ++q;
    return origin_ + static_cast<TimeNs>(q);
  }
  // Knot k in seconds relative to the origin (for reports and comparisons).
  double KnotOffsetSeconds(int64_t k) const {
    return static_cast<double>(static_cast<__int128>(k) * num_) / static_cast<double>(den_) * 1e-9;
  }
  // Sign of (knot k) - t: -1, 0 or +1, exactly.
  int CompareKnot(int64_t k, TimeNs t) const {
    const __int128 lhs = static_cast<__int128>(k) * num_;
    const __int128 rhs = static_cast<__int128>(t - origin_) * den_;
    return lhs < rhs ? -1 : (lhs > rhs ? 1 : 0);
  }
  // (knot k - t_a) / (t_b - t_a): where knot k lies between two whole-ns times, exact up to the
  // final division.
  double FractionBetween(int64_t k, TimeNs t_a, TimeNs t_b) const {
    const __int128 offset =
        static_cast<__int128>(k) * num_ - static_cast<__int128>(t_a - origin_) * den_;
    return static_cast<double>(offset) /
           (static_cast<double>(den_) * static_cast<double>(t_b - t_a));
  }

  // Writes the index k with knot k <= t + fraction_ns < knot k+1 and u = (t - knot k) / spacing in
  // [0, 1). `shift_half_spacings` moves every knot by -shift/2 spacings (odd-order splines put
  // their knots half-way between control points). fraction_ns in [0, 1).
  void Locate(TimeNs t, double fraction_ns, int shift_half_spacings, int64_t* k, double* u) const {
    // In units of 1 / (2 den) ns: x = (t - origin) / spacing + shift / 2 = n / (2 num).
    const __int128 n = static_cast<__int128>(t - origin_) * (2 * den_) +
                       static_cast<__int128>(shift_half_spacings) * num_;
    const __int128 d = 2 * static_cast<__int128>(num_);
    __int128 q = n / d;
    __int128 r = n % d;
    if (r < 0) {
      r += d;
      --q;
    }
    double frac = (static_cast<double>(r) + fraction_ns * 2.0 * static_cast<double>(den_)) /
                  static_cast<double>(d);
    if (frac >= 1.0) {
      frac -= 1.0;
      ++q;
    }
    *k = static_cast<int64_t>(q);
    *u = frac;
  }

 private:
  TimeNs origin_ = 0;
  int64_t num_ = 1;
  int64_t den_ = 1;
};

}  // namespace visim

#endif  // VISIM_TRAJECTORY_UNIFORM_KNOTS_H_
