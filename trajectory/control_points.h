#ifndef VISIM_TRAJECTORY_CONTROL_POINTS_H_
#define VISIM_TRAJECTORY_CONTROL_POINTS_H_

#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "trajectory/lie.h"
#include "trajectory/pose_file.h"
#include "trajectory/uniform_knots.h"

namespace visim {

// The knot spacing OpenVINS uses: the mean spacing of the input times, (t_last - t_first) /
// (N - 1) kept as an exact fraction of nanoseconds, floored at 0.05 s. `override_s` replaces it
// (rounded to whole ns). The origin is the first input time. InvalidArgument for fewer than two
// poses or a non-positive override.
absl::StatusOr<UniformKnots> MeanSpacingKnots(absl::Span<const StampedPose> poses,
                                              std::optional<double> override_s);

// How a control point between two bracketing input poses a (before) and b (after) is formed.
enum class PoseInterpolation {
  // exp(lambda log(T_b T_a^-1)) T_a, as OpenVINS's BsplineSE3 does (a screw motion).
  kSE3,
  // Rotation R_a exp(lambda log(R_a^T R_b)) and position linear, independently (split splines).
  kSplit,
};

inline SE3d ToSE3(const StampedPose& pose) { return SE3d(pose.q_GI.toRotationMatrix(), pose.p_GI); }

// Control points at knot k = 0, 1, 2, ... of `knots`, each interpolated between the input poses
// that bracket it (t_a <= knot < t_b), until a knot has no bracket. With `include_last_pose` a
// knot exactly at the last input time is kept too (OpenVINS drops it).
std::vector<SE3d> SampleControlPoints(absl::Span<const StampedPose> poses,
                                      const UniformKnots& knots, PoseInterpolation interpolation,
                                      bool include_last_pose);

// The control points as poses stamped with their knot times (control point j at knot j), for
// reports such as the feasibility check.
std::vector<StampedPose> StampedControlPoses(const UniformKnots& knots,
                                             const std::vector<SE3d>& control);

}  // namespace visim

#endif  // VISIM_TRAJECTORY_CONTROL_POINTS_H_
