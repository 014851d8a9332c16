#ifndef VISIM_TRAJECTORY_FIT_RESIDUAL_H_
#define VISIM_TRAJECTORY_FIT_RESIDUAL_H_

#include <cstddef>

#include "absl/types/span.h"
#include "nlohmann/json.hpp"
#include "trajectory/pose_file.h"
#include "trajectory/trajectory.h"

namespace visim {

// Residual of a trajectory against recorded poses inside its valid range.
struct SplineFitReport {
  int iterations = 0;  // least-squares iterations run (0 when not a fit)
  size_t residual_count = 0;
  double rmse_position_m = 0.0;
  double max_position_m = 0.0;
  double rmse_rotation_rad = 0.0;  // angle of R_trajectory^T R_recorded
  double max_rotation_rad = 0.0;

  nlohmann::json ToJson() const;
};

// Residual of `trajectory` at every pose of `poses` inside its valid range.
SplineFitReport ComputeFitResidual(const Trajectory& trajectory,
                                   absl::Span<const StampedPose> poses);

}  // namespace visim

#endif  // VISIM_TRAJECTORY_FIT_RESIDUAL_H_
