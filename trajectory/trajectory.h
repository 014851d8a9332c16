#ifndef VISIM_TRAJECTORY_TRAJECTORY_H_
#define VISIM_TRAJECTORY_TRAJECTORY_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "absl/functional/function_ref.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "nlohmann/json.hpp"
#include "trajectory/pose_file.h"
#include "trajectory/time.h"

namespace visim {

// How much of the kinematics an evaluation must produce; a scene without an IMU never pays for
// second derivatives.
enum class Derivatives { kPose = 0, kVelocity = 1, kAcceleration = 2 };

// The state of the IMU frame I in the global frame G at one time (monogram notation).
struct Kinematics {
  Eigen::Matrix3d R_GI = Eigen::Matrix3d::Identity();  // orientation of I in G
  Eigen::Vector3d p_GI = Eigen::Vector3d::Zero();      // position of I in G [m]
  Eigen::Vector3d w_I = Eigen::Vector3d::Zero();       // angular velocity, in I [rad/s]
  Eigen::Vector3d v_G = Eigen::Vector3d::Zero();       // velocity, in G [m/s]
  Eigen::Vector3d alpha_I = Eigen::Vector3d::Zero();   // angular acceleration, in I [rad/s^2]
  Eigen::Vector3d a_G = Eigen::Vector3d::Zero();       // acceleration, in G, no gravity [m/s^2]
};

// Receives kinematics a caller has evaluated anyway, so that another user of the same times need
// not evaluate them again (the dynamics check takes the IMU stream's, trajectory/feasibility.h).
class KinematicsObserver {
 public:
  virtual ~KinematicsObserver() = default;
  // kinematics[i] is the trajectory's at times[i] (increasing), up to Derivatives::kAcceleration.
  virtual void Observe(absl::Span<const TimeNs> times, const Kinematics* kinematics) = 0;
};

// A continuous-time trajectory of the IMU frame: the ground truth of a simulation.
//
// Thread safety: once built, a trajectory is read concurrently. The engine calls its const
// methods from several threads at once (the IMU stream on the main thread while each camera's
// lookahead thread, and the renderer's rows, evaluate poses), so a const method must not modify
// shared state (no unsynchronised caches or mutable scratch). //tests:plugin_conformance_test
// drives every registered trajectory from two threads; run it under ThreadSanitizer
// (`bazel test --config=tsan //tests:plugin_conformance_test`).
class Trajectory {
 public:
  static constexpr char kCategory[] = "trajectory";
  static constexpr char kCategoryDescription[] =
      "continuous-time IMU trajectories (splines through recorded poses, analytic paths)";

  virtual ~Trajectory() = default;

  // Times at which the trajectory (with all derivatives) is defined.
  virtual TimeRange valid_range() const = 0;

  // Hot-path evaluation. Fills `out` up to `order` (fields beyond it are left untouched) and
  // returns false, writing nothing, when `t` is outside valid_range().
  virtual bool Evaluate(TimeNs t, Derivatives order, Kinematics* out) const = 0;

  // The same for a non-decreasing run of times (an IMU stream); implementations reuse segment
  // work between neighbouring times. Returns false if any time is outside the valid range. Each
  // time should get exactly Evaluate()'s bits, however the times are batched: the dynamics
  // check takes the IMU stream's kinematics for its own times (trajectory/feasibility.h), and its
  // report then equals the check run on its own only if they agree.
  virtual bool EvaluateSorted(absl::Span<const TimeNs> times, Derivatives order,
                              Kinematics* out) const {
    for (size_t i = 0; i < times.size(); ++i) {
      if (!Evaluate(times[i], order, &out[i])) return false;
    }
    return true;
  }

  // For reports (see feasibility.h): a spline's control poses, at their knot times rounded to
  // whole ns (empty for analytic models), and the recorded poses it was built from (empty if
  // none).
  virtual std::vector<StampedPose> ControlPoses() const { return {}; }
  virtual absl::Span<const StampedPose> SourcePoses() const { return {}; }
  // The control poses that shape `range` (ControlPosesShapingWindow below), for a report on a
  // span without the whole file's: a spline that builds its control points where it is evaluated
  // builds only these. The default takes them from ControlPoses().
  struct ControlPoseWindow {
    std::vector<StampedPose> poses;
    size_t first = 0;  // the index of poses[0] among all control poses
    size_t total = 0;  // the number of all control poses
  };
  virtual ControlPoseWindow ControlPosesShaping(const TimeRange& range) const;
  // The largest rotation between neighbouring control points the model's own construction
  // allowed (a spline's max_rotation_step_deg), for models that check it; the dynamics check
  // then holds the control points to that bound rather than to its default.
  virtual std::optional<double> ControlRotationBoundRad() const { return std::nullopt; }
  // What a construction from data chose and noticed, for summary.json: e.g. the knot spacing and
  // {"warnings": [...]}, one line each. Empty for models with nothing to say.
  virtual nlohmann::json BuildReport() const { return nlohmann::json::object(); }

  // Checked evaluation: OutOfRange names the time and the valid range.
  absl::StatusOr<Kinematics> KinematicsAt(TimeNs t,
                                          Derivatives order = Derivatives::kAcceleration) const;
};

// What every model must give, checked before a run of any model, the built-in ones and a user's
// plugin alike: a valid range that does not end before it begins, and, at the start, middle and
// end of `span` (within it), an evaluation with finite values and R_GI a rotation. The error
// names the time and the value (`what` leads it, e.g. "trajectory").
absl::Status CheckTrajectoryRange(const Trajectory& trajectory, const std::string& what);
absl::Status CheckTrajectoryKinematics(const Trajectory& trajectory, const TimeRange& span,
                                       const std::string& what);

// The control points that shape `range`, as indices [first, last) among `count` control points
// stamped `stamp(j)` (non-decreasing): a time in the segment from knot i to i + 1 blends the
// control points i - 1 to i + 2. With u(t) the index of the first stamp after t, that segment's i
// is u(t) - 1, so the range needs u(begin) - 2 to u(end) + 1.
std::pair<size_t, size_t> ControlPosesShapingWindow(size_t count,
                                                    absl::FunctionRef<TimeNs(size_t)> stamp,
                                                    const TimeRange& range);

}  // namespace visim

#endif  // VISIM_TRAJECTORY_TRAJECTORY_H_
