#ifndef VISIM_BATCH_REFERENCE_SUITE_H_
#define VISIM_BATCH_REFERENCE_SUITE_H_

// The reference-motion suite: analytic motions whose truth is known exactly, so a setting under
// test (spline type, order, knot spacing, fit, IMU rate ...) can be scored by what visim writes
// against the truth rather than against the poses it was given.
//
// Each case is sampled into a TUM pose file at a chosen pose rate (optionally with mocap-like
// noise), a base scene runs a spline through that file (reference_scene below), and the report
// (fidelity_report.h) compares the written IMU, ground truth and true projections with the analytic
// motion at every IMU and camera stamp.
//
// Cases: three of the registered analytic trajectories (circle as a helix, lissajous, and the
// example plugin figure_eight when it is linked) and platform presets built from sums of sines
// (reference_motion.h):
//   handheld_walk    1 m/s walk with 1.8 Hz step bob and sway, slow turns
//   aggressive_mav   2 m circle in 4 s (3.1 m/s, 4.9 m/s^2) with banking and height swings
//   car_cornering    12 m circle at 3 m/s, heading along the path, road vibration at 8-12 Hz
//   fast_spin        2000 deg/s about body z on a slow 0.5 m circle
//   handheld_jitter  near-static hand with 5, 9 and 15 Hz tremor in all six axes

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "batch/reference_motion.h"
#include "nlohmann/json.hpp"
#include "trajectory/pose_file.h"
#include "trajectory/trajectory.h"

namespace visim::batch {

struct ReferenceCase {
  std::string name;
  std::string description;
  // A registered analytic trajectory ({"type": "circle", ...}), used when `motion` is empty.
  nlohmann::json registered;
  std::optional<ReferenceMotionParams> motion;
  double map_depth_m = 6.0;  // the map lies about this far from the path
};

// The built-in suite, each case `duration_s` long.
std::vector<ReferenceCase> ReferenceCases(double duration_s);

// The analytic truth of a case. NotFound when a registered type is not linked.
absl::StatusOr<std::unique_ptr<Trajectory>> MakeTruth(const ReferenceCase& reference);

struct PoseSampling {
  double pose_rate_hz = 100.0;
  double position_sigma_m = 0.0;    // mocap-like white noise per pose and axis
  double rotation_sigma_rad = 0.0;  // per pose and axis, applied on the right
  uint64_t seed = 0;
};

// Poses at begin + round(k * 1e9 / rate) ns over the truth's valid range, with quaternion signs
// kept continuous (as a mocap file has them). The noise draws from the stream
// "reference/<stream_name>/pose_noise" of `sampling.seed`.
std::vector<StampedPose> SamplePoses(const Trajectory& truth, const PoseSampling& sampling,
                                     const std::string& stream_name);

// `t x y z qx qy qz qw` lines, t in seconds with 9 decimals (exact ns), values round-trip exact.
std::string TumPoseText(const std::vector<StampedPose>& poses);

// The base scene of a case: a bspline_se3 through `pose_file`, an IMU at 400 Hz with the default
// (OpenVINS) noise, one camera with the default lens (pinhole_radtan) at 20 Hz with 1 px noise
// looking along body x, a random_rays map at the case's depth, starting at once.
nlohmann::json ReferenceScene(const ReferenceCase& reference, const std::string& pose_file);

}  // namespace visim::batch

#endif  // VISIM_BATCH_REFERENCE_SUITE_H_
