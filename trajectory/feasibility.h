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

#include "Eigen/Core"
#include "absl/types/span.h"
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
  // Above: error, for models that do not bound their control points themselves (see
  // Trajectory::ControlRotationBoundRad; a spline's own bound is used for it).
  double max_control_point_rotation_rad = kMaxRotationStepRad;
  DynamicsLimits limits;  // above: warning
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

// The same report, with the kinematics at its sampling times taken from a caller that evaluates
// the trajectory at those times anyway: a simulation's IMU stream (at 200, 400, 800, 1000 Hz...,
// every 5 ms time is an IMU sample time) passes its kinematics to Observe() as it goes, so the
// check evaluates only the times no IMU sample hit (the span's start and end). For a trajectory
// whose EvaluateSorted gives Evaluate's bits however the times are batched (every built-in one;
// the spline's four-lane kernel is bit-identical to its scalar path), the report is
// AnalyzeFeasibility's to the bit.
class FeasibilitySampler : public KinematicsObserver {
 public:
  // `trajectory` must outlive the sampler.
  FeasibilitySampler(const Trajectory& trajectory, const FeasibilityOptions& options);

  // Kinematics at increasing `times`, each call after the previous one's: those at sampling
  // times are taken; sampling times before times[i] that no call offered are evaluated here.
  void Observe(absl::Span<const TimeNs> times, const Kinematics* kinematics) override;

  // Evaluates the sampling times still to come, then runs the checks that need no sampling.
  FeasibilityReport Finish() &&;

  // The control points' rotation check (run at construction) failed: the report will be an
  // error whatever the sampling finds.
  bool control_points_failed() const { return !control_point_error_.empty(); }
  // The sampling stopped at an error (a time the trajectory cannot evaluate inside its range, or
  // kinematics that are not finite): Finish() would report it now.
  bool sampling_failed() const { return !report_.errors.empty(); }

 private:
  // The control points' rotation steps, at construction: they need no sampling, and their
  // copy of the control poses is freed before a run's larger allocations (the map).
  void CheckControlPoints(double max_step_rad);
  // Evaluates and samples the sampling times before `limit`, a block of them at a time.
  void EvaluateGridBefore(TimeNs limit);
  // Takes `k` as the kinematics at the next sampling time next_, and moves on.
  void Sample(const Kinematics& k);
  void Advance();

  const Trajectory& trajectory_;
  TimeRange range_;
  TimeNs step_;
  TimeNs next_;  // the next sampling time: range_.begin, every step_ after it, then range_.end
  bool finished_sampling_ = false;  // range_.end sampled, or an error stopped the sampling
  FeasibilityReport report_;
  std::string control_point_error_;  // reported after the sampling's errors, as before
  // EvaluateGridBefore's block of times and kinematics, allocated once (a caller such as the
  // IMU stream allocates nothing while it runs).
  std::vector<TimeNs> block_times_;
  std::vector<Kinematics> block_;
  bool have_previous_ = false;
  TimeNs previous_t_ = 0;
  Eigen::Vector3d previous_p_GI_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_a_G_ = Eigen::Vector3d::Zero();
};

}  // namespace visim

#endif  // VISIM_TRAJECTORY_FEASIBILITY_H_
