#include "trajectory/trajectory.h"

#include "absl/strings/str_cat.h"

namespace visim {

absl::StatusOr<Kinematics> Trajectory::KinematicsAt(TimeNs t, Derivatives order) const {
  Kinematics k;
  if (!Evaluate(t, order, &k)) {
    const TimeRange r = valid_range();
    return absl::OutOfRangeError(absl::StrCat("trajectory evaluated at t = ", t,
                                              " ns, outside its valid range [", r.begin, ", ",
                                              r.end, "] ns"));
  }
  return k;
}

}  // namespace visim
