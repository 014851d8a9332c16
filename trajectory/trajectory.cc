#include "trajectory/trajectory.h"

#include <algorithm>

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

Trajectory::ControlPoseWindow Trajectory::ControlPosesShaping(const TimeRange& range) const {
  std::vector<StampedPose> all = ControlPoses();
  const auto [first, last] = ControlPosesShapingWindow(
      all.size(), [&](size_t j) { return all[j].t; }, range);
  ControlPoseWindow window;
  window.first = first;
  window.total = all.size();
  window.poses.assign(all.begin() + first, all.begin() + last);
  return window;
}

std::pair<size_t, size_t> ControlPosesShapingWindow(size_t count,
                                                    absl::FunctionRef<TimeNs(size_t)> stamp,
                                                    const TimeRange& range) {
  // The number of stamps at or before t (the index of the first after it), by bisection.
  const auto after = [&](TimeNs t) {
    size_t lo = 0, hi = count;
    while (lo < hi) {
      const size_t mid = lo + (hi - lo) / 2;
      if (stamp(mid) <= t) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    return lo;
  };
  const size_t begin_after = after(range.begin);
  const size_t from = begin_after > 2 ? begin_after - 2 : 0;
  const size_t to = std::min(count, after(range.end) + 2);
  return {from, std::max(from, to)};
}

}  // namespace visim
