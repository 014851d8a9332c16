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
  SampleClock(TimeNs start, double rate_hz) : start_(start), rate_hz_(rate_hz) {}

  TimeNs At(int64_t k) const {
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
  TimeNs start_;
  double rate_hz_;
  int64_t whole_hz_;  // 0 when the rate is not a whole number of Hz
};

}  // namespace visim

#endif  // VISIM_TRAJECTORY_SAMPLE_CLOCK_H_
