#include "trajectory/control_points.h"

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace visim {

absl::StatusOr<UniformKnots> MeanSpacingKnots(absl::Span<const StampedPose> poses,
                                              std::optional<double> override_s) {
  if (poses.size() < 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("a spline needs at least 2 poses, got ", poses.size()));
  }
  const TimeNs origin = poses.front().t;
  if (override_s.has_value()) {
    if (!(*override_s > 0.0) || !std::isfinite(*override_s)) {
      return absl::InvalidArgumentError(
          absl::StrCat("knot spacing must be positive, got ", *override_s, " s"));
    }
    const TimeNs spacing = SecondsToNanos(*override_s);
    if (spacing < 1) return absl::InvalidArgumentError("knot spacing is below 1 ns");
    return UniformKnots::WholeNanos(origin, spacing);
  }
  // OpenVINS's floor of 0.05 s on the mean spacing.
  constexpr TimeNs kMinSpacing = 50000000;
  const TimeNs span = poses.back().t - origin;
  const int64_t intervals = static_cast<int64_t>(poses.size()) - 1;
  if (static_cast<__int128>(span) < static_cast<__int128>(kMinSpacing) * intervals) {
    return UniformKnots::WholeNanos(origin, kMinSpacing);
  }
  return UniformKnots(origin, span, intervals);
}

std::vector<SE3d> SampleControlPoints(absl::Span<const StampedPose> poses,
                                      const UniformKnots& knots, PoseInterpolation interpolation,
                                      bool include_last_pose) {
  std::vector<SE3d> control;
  if (poses.empty()) return control;
  size_t a = 0;  // index of the bracketing pose before (or at) the knot
  for (int64_t k = 0;; ++k) {
    // Advance to the last pose at or before the knot.
    while (a + 1 < poses.size() && knots.CompareKnot(k, poses[a + 1].t) >= 0) ++a;
    if (knots.CompareKnot(k, poses[a].t) < 0) break;  // knot before the first pose
    if (a + 1 == poses.size()) {
      if (include_last_pose && knots.CompareKnot(k, poses[a].t) == 0) {
        control.push_back(ToSE3(poses[a]));
      }
      break;
    }
    const double lambda = knots.FractionBetween(k, poses[a].t, poses[a + 1].t);
    const SE3d T_a = ToSE3(poses[a]);
    const SE3d T_b = ToSE3(poses[a + 1]);
    if (interpolation == PoseInterpolation::kSE3) {
      control.push_back(ExpSE3(lambda * LogSE3(T_b * T_a.inverse())) * T_a);
    } else {
      const Eigen::Matrix3d R = T_a.R * ExpSO3(lambda * LogSO3(T_a.R.transpose() * T_b.R));
      control.push_back(SE3d(R, (1.0 - lambda) * T_a.p + lambda * T_b.p));
    }
  }
  return control;
}

std::vector<StampedPose> StampedControlPoses(const UniformKnots& knots,
                                             const std::vector<SE3d>& control) {
  std::vector<StampedPose> poses(control.size());
  for (size_t j = 0; j < control.size(); ++j) {
    poses[j].t = knots.KnotFloor(static_cast<int64_t>(j));
    poses[j].q_GI = Eigen::Quaterniond(control[j].R).normalized();
    poses[j].p_GI = control[j].p;
  }
  return poses;
}

}  // namespace visim
