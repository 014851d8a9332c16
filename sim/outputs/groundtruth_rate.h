#ifndef VISIM_SIM_OUTPUTS_GROUNDTRUTH_RATE_H_
#define VISIM_SIM_OUTPUTS_GROUNDTRUTH_RATE_H_

// Which IMU samples a ground-truth writer keeps at a chosen rate: every sample at rate 0, else
// the first sample at or after each tick of a `rate_hz` clock that starts at the first sample.
// The rows are then a subset of the IMU stamps with the full-rate rows' values; with the IMU rate
// a whole multiple of the chosen one (400 Hz and EuRoC's 200 Hz) that is every n-th sample.

#include <optional>

#include "trajectory/sample_clock.h"
#include "trajectory/time.h"

namespace visim {

class GroundTruthRate {
 public:
  explicit GroundTruthRate(double rate_hz) : rate_hz_(rate_hz) {}

  // Whether the sample stamped `t` is written; stamps must increase from call to call.
  bool Take(TimeNs t) {
    if (rate_hz_ <= 0) return true;
    if (!clock_.has_value()) {
      clock_.emplace(t, rate_hz_);
      next_tick_ = clock_->At(1);
      return true;
    }
    if (t < next_tick_) return false;
    next_tick_ = clock_->At(clock_->FirstAfter(t));
    return true;
  }

 private:
  double rate_hz_;
  std::optional<SampleClock> clock_;
  TimeNs next_tick_ = 0;
};

}  // namespace visim

#endif  // VISIM_SIM_OUTPUTS_GROUNDTRUTH_RATE_H_
