#include "batch/reference_suite.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "io/text_writer.h"
#include "noise/random_stream.h"
#include "plugins/registry.h"
#include "trajectory/lie.h"

namespace visim::batch {
namespace {

constexpr double kDeg = M_PI / 180.0;

MotionChannel Sines(double base, double rate, std::vector<Sine> sines) {
  return MotionChannel{base, rate, std::move(sines)};
}

ReferenceCase Preset(std::string name, std::string description, ReferenceMotionParams motion,
                     double map_depth_m) {
  ReferenceCase c;
  c.name = std::move(name);
  c.description = std::move(description);
  c.motion = std::move(motion);
  c.map_depth_m = map_depth_m;
  return c;
}

ReferenceCase Registered(std::string name, std::string description, nlohmann::json config) {
  ReferenceCase c;
  c.name = std::move(name);
  c.description = std::move(description);
  c.registered = std::move(config);
  return c;
}

}  // namespace

std::vector<ReferenceCase> ReferenceCases(double duration_s) {
  std::vector<ReferenceCase> cases;
  cases.push_back(Registered("helix", "circle of 3 m in 10 s climbing 0.2 m/s",
                             {{"type", "circle"},
                              {"duration_s", duration_s},
                              {"radius_m", 3.0},
                              {"period_s", 10.0},
                              {"climb_rate_m_s", 0.2}}));
  cases.push_back(Registered("lissajous", "the default scene's 3D Lissajous path",
                             {{"type", "lissajous"}, {"duration_s", duration_s}}));
  cases.push_back(Registered("figure_eight", "figure eight of 3 m in 10 s, yaw 0.3 rad/s",
                             {{"type", "figure_eight"},
                              {"duration_s", duration_s},
                              {"period_s", 10.0},
                              {"yaw_rate_rad_s", 0.3}}));
  {
    ReferenceMotionParams m;
    m.duration_s = duration_s;
    m.x = Sines(0.0, 1.0, {{0.02, 1.8, 0.0}});
    m.y = Sines(0.0, 0.0, {{0.04, 0.9, 0.5}, {0.5, 0.05, 0.0}});
    m.z = Sines(0.0, 0.0, {{0.03, 1.8, 1.0}});
    m.roll = Sines(0.0, 0.0, {{0.04, 0.9, 0.0}});
    m.pitch = Sines(0.0, 0.0, {{0.05, 1.8, 0.3}});
    m.yaw = Sines(0.0, 0.0, {{0.5, 0.05, 0.0}, {0.03, 0.9, 0.2}});
    cases.push_back(
        Preset("handheld_walk", "1 m/s walk, 1.8 Hz step bob and sway, slow turns", m, 4.0));
  }
  {
    ReferenceMotionParams m;
    m.duration_s = duration_s;
    m.circle_radius_m = 2.0;
    m.circle_period_s = 4.0;
    m.z = Sines(0.0, 0.0, {{0.5, 0.5, 0.0}});
    m.roll = Sines(0.0, 0.0, {{0.5, 0.25, 0.0}});
    m.pitch = Sines(0.0, 0.0, {{0.3, 0.5, 0.7}});
    // Heading along the circle (a quarter turn ahead of the radius) plus a 1 Hz yaw swing.
    m.yaw = Sines(M_PI / 2, 2.0 * M_PI / m.circle_period_s, {{0.3, 1.0, 0.0}});
    cases.push_back(
        Preset("aggressive_mav", "2 m circle in 4 s, banking 0.5 rad, height swings", m, 6.0));
  }
  {
    ReferenceMotionParams m;
    m.duration_s = duration_s;
    m.center = Eigen::Vector3d(0.0, 0.0, 1.2);
    m.circle_radius_m = 12.0;
    m.circle_period_s = 25.0;
    m.z = Sines(0.0, 0.0, {{0.005, 8.0, 0.0}});
    m.roll = Sines(0.03, 0.0, {{0.002, 12.0, 0.0}});
    m.pitch = Sines(0.0, 0.0, {{0.002, 9.0, 0.4}});
    m.yaw = Sines(M_PI / 2, 2.0 * M_PI / m.circle_period_s, {});
    cases.push_back(Preset("car_cornering",
                           "12 m circle at 3 m/s, heading along the path, 8-12 Hz vibration", m,
                           8.0));
  }
  {
    ReferenceMotionParams m;
    m.duration_s = duration_s;
    m.circle_radius_m = 0.5;
    m.circle_period_s = 5.0;
    m.roll = Sines(0.0, 0.0, {{0.1, 0.5, 0.0}});
    m.pitch = Sines(0.0, 0.0, {{0.1, 0.3, 1.0}});
    m.yaw = Sines(0.0, 2000.0 * kDeg, {});
    cases.push_back(Preset("fast_spin", "2000 deg/s about body z on a slow 0.5 m circle", m, 5.0));
  }
  {
    ReferenceMotionParams m;
    m.duration_s = duration_s;
    const std::vector<Sine> tremor_m = {{0.001, 5.0, 0.0}, {0.0007, 9.0, 1.0}, {0.0005, 15.0, 2.0}};
    const std::vector<Sine> tremor_rad = {{0.01, 5.0, 0.5}, {0.006, 9.0, 1.5}, {0.004, 15.0, 2.5}};
    m.x = Sines(0.0, 0.0, tremor_m);
    m.y = Sines(0.0, 0.0, tremor_m);
    m.z = Sines(0.0, 0.0, tremor_m);
    m.roll = Sines(0.0, 0.0, tremor_rad);
    m.pitch = Sines(0.0, 0.0, tremor_rad);
    m.yaw = Sines(0.0, 0.0, {{0.3, 0.1, 0.0}, {0.01, 5.0, 0.0}, {0.006, 9.0, 1.0}});
    cases.push_back(
        Preset("handheld_jitter", "near-static hand, 5/9/15 Hz tremor, slow pan", m, 3.0));
  }
  return cases;
}

absl::StatusOr<std::unique_ptr<Trajectory>> MakeTruth(const ReferenceCase& reference) {
  if (reference.motion.has_value()) return std::make_unique<ReferenceMotion>(*reference.motion);
  return Registry<Trajectory>::Get().Create(reference.registered, reference.name);
}

std::vector<StampedPose> SamplePoses(const Trajectory& truth, const PoseSampling& sampling,
                                     const std::string& stream_name) {
  RandomStream noise(sampling.seed, absl::StrCat("reference/", stream_name, "/pose_noise"));
  const TimeRange range = truth.valid_range();
  std::vector<StampedPose> poses;
  Kinematics k;
  for (int64_t i = 0;; ++i) {
    const TimeNs t =
        range.begin + static_cast<TimeNs>(std::llround(i * 1e9 / sampling.pose_rate_hz));
    if (!truth.Evaluate(t, Derivatives::kPose, &k)) break;
    StampedPose pose{t, Eigen::Quaterniond(k.R_GI), k.p_GI};
    if (sampling.position_sigma_m > 0.0) {
      for (int a = 0; a < 3; ++a) pose.p_GI[a] += sampling.position_sigma_m * noise.Normal();
    }
    if (sampling.rotation_sigma_rad > 0.0) {
      Eigen::Vector3d d;
      for (int a = 0; a < 3; ++a) d[a] = sampling.rotation_sigma_rad * noise.Normal();
      pose.q_GI = (pose.q_GI * ExpQuaternion(d)).normalized();
    }
    if (!poses.empty() && poses.back().q_GI.dot(pose.q_GI) < 0.0) {
      pose.q_GI.coeffs() = -pose.q_GI.coeffs();
    }
    poses.push_back(pose);
  }
  return poses;
}

std::string TumPoseText(const std::vector<StampedPose>& poses) {
  std::string text = "# t x y z qx qy qz qw\n";
  for (const StampedPose& p : poses) {
    const TimeNs s = p.t / kNanosPerSecond, ns = p.t % kNanosPerSecond;
    absl::StrAppendFormat(&text, "%s%d.%09d", p.t < 0 ? "-" : "", std::abs(s), std::abs(ns));
    for (const double v :
         {p.p_GI.x(), p.p_GI.y(), p.p_GI.z(), p.q_GI.x(), p.q_GI.y(), p.q_GI.z(), p.q_GI.w()}) {
      text += ' ';
      AppendDouble(&text, v);
    }
    text += '\n';
  }
  return text;
}

nlohmann::json ReferenceScene(const ReferenceCase& reference, const std::string& pose_file) {
  // The default lens (the EuRoC cam0 radtan model), looking along body x.
  nlohmann::json camera = {
      {"name", "cam0"},
      {"T_IC", {{0, 0, 1, 0.05}, {-1, 0, 0, 0}, {0, -1, 0, 0.02}, {0, 0, 0, 1}}},
      {"pixel_noise_sigma", 1.0}};
  return {
      {"name", reference.name},
      {"trajectory", {{"type", "bspline_se3"}, {"file", pose_file}}},
      {"imu", {{"rate_hz", 400}}},
      {"cameras", {{"cameras", {camera}}, {"num_pts", 100}}},
      {"camera_rate_hz", 20},
      {"feature_map",
       {{"type", "random_rays"},
        {"num_pts", 400},
        {"min_depth", 0.8 * reference.map_depth_m},
        {"max_depth", 1.2 * reference.map_depth_m}}},
      {"start_distance_m", 0.0},
  };
}

}  // namespace visim::batch
