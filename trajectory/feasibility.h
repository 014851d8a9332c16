#ifndef VISIM_TRAJECTORY_FEASIBILITY_H_
#define VISIM_TRAJECTORY_FEASIBILITY_H_

// A report on a built trajectory, to catch bad inputs before a simulation runs on them: how long
// and how fast it is, whether a spline's control points are too far apart in rotation (an error:
// the spline would turn the wrong way), implausible accelerations (a warning), and how closely it
// follows the poses it was built from.

#include <optional>
#include <string>
#include <vector>

#include "nlohmann/json.hpp"
#include "trajectory/fit_residual.h"
#include "trajectory/trajectory.h"

namespace visim {

struct FeasibilityOptions {
  TimeNs sample_step_ns = 5000000;                     // 5 ms sampling of the kinematics
  double max_control_point_rotation_rad = 0.9 * M_PI;  // above: error
  double plausible_acceleration_m_s2 = 50.0;           // above: warning (about 5 g)
  double plausible_angular_rate_rad_s = 15.0;          // above: warning
};

struct FeasibilityReport {
  double duration_s = 0.0;
  double path_length_m = 0.0;
  double max_speed_m_s = 0.0;
  double max_angular_rate_rad_s = 0.0;
  double max_acceleration_m_s2 = 0.0;
  double max_angular_acceleration_rad_s2 = 0.0;
  size_t control_point_count = 0;  // 0 for analytic models
  double max_control_point_rotation_rad = 0.0;
  std::optional<SplineFitReport> fit;  // against the source poses, if any
  std::vector<std::string> errors;
  std::vector<std::string> warnings;

  bool ok() const { return errors.empty(); }
  nlohmann::json ToJson() const;
};

FeasibilityReport AnalyzeFeasibility(const Trajectory& trajectory,
                                     const FeasibilityOptions& options = {});

}  // namespace visim

#endif  // VISIM_TRAJECTORY_FEASIBILITY_H_
