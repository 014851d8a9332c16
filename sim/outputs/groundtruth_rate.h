#ifndef VISIM_SIM_OUTPUTS_GROUNDTRUTH_RATE_H_
#define VISIM_SIM_OUTPUTS_GROUNDTRUTH_RATE_H_

// Which IMU samples a ground-truth writer keeps at a chosen rate: every sample at rate 0, else
// the first sample (the initial state an estimator and visim's readers start from) and then the
// first sample at or after each later tick of a `rate_hz` clock that ticks from the start of the
// simulated span, as the camera frames do. The rows are then a subset of the IMU stamps with the
// full-rate rows' values; with the IMU rate a whole multiple of the chosen one (400 Hz and
// EuRoC's 200 Hz) that is every n-th sample after the first, and a camera whose rate divides the
// chosen one (10 Hz into 200 Hz) finds a row at each frame.

#include <optional>

#include "base/status_macros.h"
#include "trajectory/sample_clock.h"
#include "trajectory/time.h"

namespace visim {

class GroundTruthRate {
 public:
  explicit GroundTruthRate(double rate_hz) : rate_hz_(rate_hz) {}

  // The clock's first tick: the start of the simulated span (OutputContext::simulated), where
  // the frame clocks start. Before the first Take.
  void Start(TimeNs origin) {
    if (rate_hz_ > 0) clock_.emplace(origin, rate_hz_);
  }

  // Whether the sample stamped `t` is written; stamps must increase from call to call.
  bool Take(TimeNs t) {
    if (rate_hz_ <= 0) return true;
    VISIM_CHECK(clock_.has_value()) << "GroundTruthRate::Take before Start";
    // The first sample is kept whatever the ticks; then the first at or after each tick.
    if (next_tick_.has_value() && t < *next_tick_) return false;
    next_tick_ = clock_->At(clock_->FirstAfter(t));
    return true;
  }

 private:
  double rate_hz_;
  std::optional<SampleClock> clock_;
  std::optional<TimeNs> next_tick_;
};

}  // namespace visim

#endif  // VISIM_SIM_OUTPUTS_GROUNDTRUTH_RATE_H_
