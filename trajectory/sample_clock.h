#ifndef VISIM_TRAJECTORY_SAMPLE_CLOCK_H_
#define VISIM_TRAJECTORY_SAMPLE_CLOCK_H_

#include <cmath>
#include <cstdint>

#include "trajectory/time.h"

namespace visim {

// Sample k of a sensor running at `rate_hz` from `start`: start + round(k * 1e9 / rate_hz) ns.
// Computed from k each time (never an accumulated t += dt), so 400 Hz is exactly 2.5 ms per
// sample and a 30 Hz camera does not drift.
class SampleClock {
 public:
  SampleClock(TimeNs start, double rate_hz)
      : start_(start), rate_hz_(rate_hz), whole_hz_(WholeHz(rate_hz)) {}

  TimeNs At(int64_t k) const {
    // A whole rate N in integers: k * 1e9 = q N + r, rounded up from r >= N / 2. It is the long
    // double formula's result (the test compares them), without the x87 llroundl that was 1.5 %
    // of a run: while k * 1e9 < 2^63, the quotient's rounding error (below q 2^-64 < 1 / 2N) is
    // smaller than its distance 1 / 2N from any half that it does not sit on exactly.
    if (whole_hz_ > 0 && k >= 0 && k <= kMaxWholeRateSample) {
      const int64_t a = k * kNanosPerSecond;
      const int64_t q = a / whole_hz_, r = a % whole_hz_;
      return start_ + q + (2 * r >= whole_hz_ ? 1 : 0);
    }
    return start_ +
           static_cast<TimeNs>(std::llround(static_cast<long double>(k) * 1e9L / rate_hz_));
  }
  // The first k with At(k) > t.
  int64_t FirstAfter(TimeNs t) const {
    if (t < start_) return 0;
    int64_t k =
        static_cast<int64_t>(std::floor(static_cast<long double>(t - start_) * rate_hz_ / 1e9L));
    while (At(k) <= t) ++k;
    while (k > 0 && At(k - 1) > t) --k;
    return k;
  }
  TimeNs start() const { return start_; }
  double rate_hz() const { return rate_hz_; }

 private:
  // The largest k with k * 1e9 < 2^63.
  static constexpr int64_t kMaxWholeRateSample = INT64_MAX / kNanosPerSecond;

  // The rate as a whole number of Hz in [1, 1e9], or 0 when it is not one.
  static int64_t WholeHz(double rate_hz) {
    if (!(rate_hz >= 1.0 && rate_hz <= 1e9) || rate_hz != std::floor(rate_hz)) return 0;
    return static_cast<int64_t>(rate_hz);
  }

  TimeNs start_;
  double rate_hz_;
  int64_t whole_hz_;  // 0 when the rate is not a whole number of Hz
};

}  // namespace visim

#endif  // VISIM_TRAJECTORY_SAMPLE_CLOCK_H_
