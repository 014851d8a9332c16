#ifndef VISIM_EVAL_ALIGNMENT_H_
#define VISIM_EVAL_ALIGNMENT_H_

#include <string>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace visim::eval {

enum class AlignmentMethod {
  kNone,         // identity: the estimate is already in the ground-truth frame
  kSE3,          // rotation + translation (6 DoF)
  kPositionYaw,  // rotation about gravity (z) + translation (4 DoF): what a VIO can observe
  kSim3,         // rotation + translation + scale (7 DoF): monocular visual odometry
};

// "none", "se3", "posyaw", "sim3"; InvalidArgument otherwise.
absl::StatusOr<AlignmentMethod> ParseAlignmentMethod(const std::string& name);
const char* AlignmentMethodName(AlignmentMethod method);

// x_G = s * R * x_E + t: maps the estimate's frame E into the ground-truth frame G.
struct SimilarityTransform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1.0;

  Eigen::Vector3d operator*(const Eigen::Vector3d& x_E) const { return s * (R * x_E) + t; }
};

// The least-squares alignment of Umeyama (1991): minimises sum_i |gt_i - (s R est_i + t)|^2 over
// the transforms `method` allows, using the positions only. The 4-DoF case maximises
// trace(Rz(yaw) * sum est_i gt_i^T) in closed form: yaw = atan2(M10 - M01, M00 + M11) with
// M = sum (gt_i - mean) (est_i - mean)^T.
// InvalidArgument when the points cannot fix the transform: different counts, fewer than 3 (2 for
// position+yaw), or a degenerate spread (all points on a line for SE(3)/Sim(3), no horizontal
// extent for position+yaw).
absl::StatusOr<SimilarityTransform> AlignPositions(absl::Span<const Eigen::Vector3d> est,
                                                   absl::Span<const Eigen::Vector3d> gt,
                                                   AlignmentMethod method);

// How well `positions` fix a rotation: the RMS extent across their main direction over that along
// it (the square root of the positions' covariance's second eigenvalue over its first; 0 for
// collinear points, 1 for a round cloud, and 1 for fewer than two points). An SE(3) or Sim(3)
// alignment leaves its rotation about the main direction poorly fixed when this is small.
double AcrossOverAlong(absl::Span<const Eigen::Vector3d> positions);

}  // namespace visim::eval

#endif  // VISIM_EVAL_ALIGNMENT_H_
