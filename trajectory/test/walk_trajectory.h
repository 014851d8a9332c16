#ifndef VISIM_TRAJECTORY_TEST_WALK_TRAJECTORY_H_
#define VISIM_TRAJECTORY_TEST_WALK_TRAJECTORY_H_

// A test trajectory to build buggy plugins on: a 10 s walk along x at 0.5 m/s, nothing else
// moving. A test derives from it, overrides the part it breaks and registers the result with
// VISIM_REGISTER_PLUGIN (the registry wants the class's own Params and Create).

#include "trajectory/time.h"
#include "trajectory/trajectory.h"

namespace visim {
namespace testing {

// The parameters of a plugin that takes none.
struct NoTrajectoryParams {
  template <typename V>
  void Fields(V&) {}
};

class WalkTrajectory : public Trajectory {
 public:
  static constexpr TimeNs kEnd = 10 * kNanosPerSecond;
  TimeRange valid_range() const override { return {0, kEnd}; }
  bool Evaluate(TimeNs t, Derivatives, Kinematics* out) const override {
    if (t < 0 || t > kEnd) return false;
    *out = Kinematics();
    out->p_GI.x() = 0.5 * NanosToSeconds(t);
    out->v_G.x() = 0.5;
    return true;
  }
};

}  // namespace testing
}  // namespace visim

#endif  // VISIM_TRAJECTORY_TEST_WALK_TRAJECTORY_H_
