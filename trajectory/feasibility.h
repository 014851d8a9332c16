#ifndef VISIM_TRAJECTORY_FEASIBILITY_H_
#define VISIM_TRAJECTORY_FEASIBILITY_H_

// A report on a built trajectory, to catch bad inputs before (or while) a simulation runs on
// them: how long and how fast it is, the peaks of its dynamics and where they occur, how many
// samples exceed the limits of the platform it is meant to be, whether a spline's control points
// are too far apart in rotation (an error: the spline would turn the wrong way), and how closely
// it follows the poses it was built from.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "nlohmann/json.hpp"
#include "trajectory/control_points.h"
#include "trajectory/fit_residual.h"
#include "trajectory/trajectory.h"

namespace visim {

// What a platform can plausibly do; infinity means no limit.
struct DynamicsLimits {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  double max_speed_m_s = kNone;
  double max_angular_rate_rad_s = 15.0;
  double max_acceleration_m_s2 = 50.0;  // about 5 g, gravity not included
  double max_angular_acceleration_rad_s2 = kNone;
  double max_jerk_m_s3 = kNone;
};

struct FeasibilityOptions {
  TimeNs sample_step_ns = 5000000;  // 5 ms sampling of the kinematics
  // The span to check (e.g. what a simulation actually runs); default the whole valid range.
  // Everything the report says is about this span, so checking a tenth of a file costs about a
  // tenth (the kinematics, the control points' rotation steps and the fit to the poses alike).
  std::optional<TimeRange> range;
  double max_control_point_rotation_rad = kMaxRotationStepRad;  // above: error
  DynamicsLimits limits;                                        // above: warning
};

// The peak of one kinematic quantity over the sampled span.
struct DynamicsPeak {
  std::string name;  // "speed", "angular_rate", "acceleration", "angular_acceleration", "jerk"
  std::string unit;
  double peak = 0.0;
  TimeNs peak_t = 0;  // where it occurs
  double limit = DynamicsLimits::kNone;
  int64_t samples_over = 0;  // samples above the limit
  TimeNs first_over_t = 0;   // the first of them

  nlohmann::json ToJson() const;
};

struct FeasibilityReport {
  double duration_s = 0.0;
  double path_length_m = 0.0;
  double max_speed_m_s = 0.0;
  double max_angular_rate_rad_s = 0.0;
  double max_acceleration_m_s2 = 0.0;
  double max_angular_acceleration_rad_s2 = 0.0;
  double max_jerk_m_s3 = 0.0;  // finite differences of the acceleration over sample_step_ns
  int64_t samples = 0;
  TimeNs begin = 0, end = 0;        // the span checked
  std::vector<DynamicsPeak> peaks;  // one per quantity, in the order above
  size_t control_point_count = 0;   // all of them; 0 for analytic models
  // Over the control points that shape the span (two beyond it on each side).
  double max_control_point_rotation_rad = 0.0;
  // Against the source poses within the span, if any.
  std::optional<SplineFitReport> fit;
  std::vector<std::string> errors;
  std::vector<std::string> warnings;  // one per quantity over its limit

  bool ok() const { return errors.empty(); }
  // Whether some quantity exceeds its limit.
  bool over_limits() const;
  nlohmann::json ToJson() const;
};

FeasibilityReport AnalyzeFeasibility(const Trajectory& trajectory,
                                     const FeasibilityOptions& options = {});

}  // namespace visim

#endif  // VISIM_TRAJECTORY_FEASIBILITY_H_
