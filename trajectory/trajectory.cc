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

absl::Status CheckTrajectoryRange(const Trajectory& trajectory, const std::string& what) {
  const TimeRange range = trajectory.valid_range();
  if (range.end < range.begin) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": the model's valid range [", range.begin,
                                                   ", ", range.end, "] ns ends before it begins"));
  }
  return absl::OkStatus();
}

absl::Status CheckTrajectoryKinematics(const Trajectory& trajectory, const TimeRange& span,
                                       const std::string& what) {
  const TimeRange range = trajectory.valid_range();
  // The span's, not the whole range's: a spline from poses builds its control points where it
  // is evaluated, so a run over a tenth of a file should evaluate nothing beyond it.
  const TimeNs end = std::max(span.begin, span.end);  // an empty span: its start alone
  for (const TimeNs t : {span.begin, span.begin + (end - span.begin) / 2, end}) {
    Kinematics k;
    if (!trajectory.Evaluate(t, Derivatives::kAcceleration, &k)) {
      return absl::InvalidArgumentError(absl::StrCat(what, ": the model cannot evaluate t = ", t,
                                                     " ns, inside its valid range [", range.begin,
                                                     ", ", range.end, "] ns"));
    }
    const bool finite = k.R_GI.allFinite() && k.p_GI.allFinite() && k.w_I.allFinite() &&
                        k.v_G.allFinite() && k.alpha_I.allFinite() && k.a_G.allFinite();
    if (!finite) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, ": the model's kinematics at t = ", t, " ns are not finite"));
    }
    // Rotations composed in double stay orthonormal to about 1e-15; 1e-6 is the cameras' T_IC
    // bound, far beyond rounding and far below a scaled or sheared matrix.
    constexpr double kOrthonormal = 1e-6;
    const double defect =
        (k.R_GI.transpose() * k.R_GI - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (defect > kOrthonormal || k.R_GI.determinant() < 0.0) {
      return absl::InvalidArgumentError(absl::StrCat(
          what, ": the model's R_GI at t = ", t, " ns is not a rotation (max |R^T R - I| = ",
          defect, ", det = ", k.R_GI.determinant(), ")"));
    }
  }
  return absl::OkStatus();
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
