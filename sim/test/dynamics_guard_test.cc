// The dynamics guard of every run (sim/dynamics_guard.h): a teleport and a 2000 deg/s spin are
// caught on the simulated span, reported in the summary with their peaks, times and counts, and
// handled as asked (warn, error, clip); a saturating IMU warns; an ordinary recorded trajectory
// runs without a word.

#include "sim/dynamics_guard.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "sim/simulator.h"
#include "trajectory/test/walk_trajectory.h"
#include "trajectory/trajectory.h"

namespace visim {
namespace {

using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  const char* dir = std::getenv("TEST_TMPDIR");
  return std::string(dir ? dir : ".") + "/" + name;
}

// 20 s of poses at `rate_hz`: walking along x at 1 m/s, yawing at `yaw_rate` rad/s, and, from
// t = 10 s on, `jump_m` further along x (a teleport between two poses 50 ms apart at 20 Hz).
std::string WritePoses(const std::string& name, double rate_hz, double yaw_rate, double jump_m) {
  const std::string path = TempPath(name);
  std::ofstream out(path);
  out << "# t x y z qx qy qz qw\n";
  const int n = static_cast<int>(20.0 * rate_hz);
  for (int i = 0; i <= n; ++i) {
    const double t = i / rate_hz;
    const double x = t + (t >= 10.0 ? jump_m : 0.0);
    const double yaw = yaw_rate * t;
    out << absl::StrFormat("%.9f %.17g 0 1.5 0 0 %.17g %.17g\n", t, x, std::sin(0.5 * yaw),
                           std::cos(0.5 * yaw));
  }
  return path;
}

SceneParams Scene(const std::string& poses, const nlohmann::json& dynamics,
                  const nlohmann::json& imu = {{"rate_hz", 200}}) {
  nlohmann::json scene = {{"trajectory", {{"type", "bspline_se3"}, {"file", poses}}},
                          {"imu", imu},
                          {"start_distance_m", 0.0},
                          {"outputs", nlohmann::json::array()}};
  if (!dynamics.is_null()) scene["dynamics"] = dynamics;
  auto read = ReadScene(scene, "test scene", "");
  EXPECT_TRUE(read.ok()) << read.status();
  return *read;
}

bool AnyContains(const std::vector<std::string>& lines, const std::string& text) {
  for (const std::string& l : lines) {
    if (l.find(text) != std::string::npos) return true;
  }
  return false;
}

// 1000 m between two poses 50 ms apart: today this wrote 4e5 m/s^2 into imu0 without a word.
TEST(DynamicsGuardTest, TeleportIsWarnedWithItsPeakTimeAndCount) {
  const std::string poses = WritePoses("teleport.txt", 20.0, 0.0, 1000.0);
  auto run = RunScene(Scene(poses, nullptr), RunOptions());
  ASSERT_TRUE(run.ok()) << run.status();
  const nlohmann::json& f = run->json["feasibility"];
  const nlohmann::json& a = f["peaks"]["acceleration"];
  EXPECT_GT(a["peak"].get<double>(), 1e4);
  // The jump is at 10 s (the spline spreads it over the neighbouring knots).
  EXPECT_NEAR(a["peak_t_ns"].get<int64_t>() * 1e-9, 10.0, 0.15);
  EXPECT_GT(a["samples_over"].get<int64_t>(), 0);
  EXPECT_EQ(a["limit"].get<double>(), 50.0);
  EXPECT_TRUE(f["over_limits"].get<bool>());
  EXPECT_EQ(f["platform"], "custom");
  // One warning line per quantity over its limit, the same in the summary and for stderr.
  int acceleration_lines = 0;
  for (const std::string& w : run->warnings) {
    acceleration_lines += w.find("implausible acceleration") != std::string::npos;
  }
  EXPECT_EQ(acceleration_lines, 1);
  EXPECT_TRUE(AnyContains(run->warnings, "check the input poses for jumps"));
  EXPECT_EQ(run->json["warnings"].get<std::vector<std::string>>(), run->warnings);
}

TEST(DynamicsGuardTest, TeleportWithOnViolationErrorIsRefused) {
  const std::string poses = WritePoses("teleport_error.txt", 20.0, 0.0, 1000.0);
  auto run = RunScene(Scene(poses, {{"on_violation", "error"}}), RunOptions());
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(run.status().message()), HasSubstr("implausible acceleration"));
  EXPECT_THAT(std::string(run.status().message()), HasSubstr("on_violation"));
}

// Clip: every measurement stays inside the IMU range, and the summary counts the clipped ones.
TEST(DynamicsGuardTest, TeleportWithOnViolationClipClipsToTheImuRange) {
  const std::string poses = WritePoses("teleport_clip.txt", 20.0, 0.0, 1000.0);
  auto sim =
      Simulator::Create(Scene(poses, {{"on_violation", "clip"}, {"accel_range_m_s2", 100.0}}));
  ASSERT_TRUE(sim.ok()) << sim.status();
  Simulator::Event e;
  int64_t over = 0, truth_over = 0;
  while ((*sim)->Next(&e)) {
    if (e.imu == nullptr) continue;
    over += e.imu->am.cwiseAbs().maxCoeff() > 100.0;
    truth_over += e.imu->f_true.cwiseAbs().maxCoeff() > 100.0;
  }
  EXPECT_EQ(over, 0);
  EXPECT_GT(truth_over, 0);  // the ground truth is left as it is
  const nlohmann::json clip = (*sim)->Summary()["feasibility"]["clip"];
  EXPECT_EQ(clip["clipped_samples"].get<int64_t>(), truth_over);
  EXPECT_EQ(clip["accel_range_m_s2"].get<double>(), 100.0);
  // Default gyro range: 2000 deg/s.
  EXPECT_NEAR(clip["gyro_range_rad_s"].get<double>(), 2000.0 * M_PI / 180.0, 1e-12);
}

// A noise process given no density adds nothing, which the user hardly meant: warned with its
// path; one given 0 is what the user asked for and is not.
TEST(DynamicsGuardTest, ANoiseProcessGivenNoDensityIsWarned) {
  const std::string poses = WritePoses("slow_noise.txt", 200.0, 0.5, 0.0);
  const nlohmann::json bare = {{"rate_hz", 200},
                               {"gyro_noise", {{{"type", "white"}}, {{"type", "random_walk"}}}},
                               {"accel_noise", {{{"type", "openvins"}}}}};
  auto run = RunScene(Scene(poses, nlohmann::json::object(), bare), RunOptions());
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_TRUE(AnyContains(run->warnings, "imu.gyro_noise[0] (white): no noise_density"));
  EXPECT_TRUE(AnyContains(run->warnings, "imu.gyro_noise[1] (random_walk): no random_walk"));
  EXPECT_TRUE(AnyContains(run->warnings, "imu.accel_noise[0] (openvins): neither a noise density"));
  EXPECT_TRUE(AnyContains(run->warnings, "leave the chain out for OpenVINS's rpng_sim densities"));
  const nlohmann::json zeros = {
      {"rate_hz", 200},
      {"gyro_noise", {{{"type", "white"}, {"noise_density", 0.0}}}},
      {"accel_noise", {{{"type", "openvins"}, {"accelerometer_random_walk", 0.0}}}}};
  auto quiet = RunScene(Scene(poses, nlohmann::json::object(), zeros), RunOptions());
  ASSERT_TRUE(quiet.ok()) << quiet.status();
  EXPECT_FALSE(AnyContains(quiet->warnings, "imu.")) << quiet->json["warnings"].dump(2);
}

// Clipping most samples is warned, as a saturation process's is (above 1 %).
TEST(DynamicsGuardTest, ClippingAboveOnePercentIsWarned) {
  const std::string poses = WritePoses("spin_clip.txt", 200.0, 2000.0 * M_PI / 180.0, 0.0);
  auto run =
      RunScene(Scene(poses, {{"on_violation", "clip"}, {"gyro_range_rad_s", 10.0}}), RunOptions());
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_TRUE(AnyContains(run->warnings, "dynamics.on_violation \"clip\" clipped "))
      << run->json["warnings"].dump(2);
  EXPECT_TRUE(AnyContains(run->warnings, "% of the IMU samples")) << run->json["warnings"].dump(2);
}

// 2000 deg/s: above every platform's angular-rate limit (poses at 200 Hz, 10 deg apart).
TEST(DynamicsGuardTest, FastSpinIsOverThePlatformLimits) {
  const double rate = 2000.0 * M_PI / 180.0;
  const std::string poses = WritePoses("spin.txt", 200.0, rate, 0.0);
  for (const char* platform : {"custom", "handheld", "mav", "car"}) {
    auto run = RunScene(Scene(poses, {{"platform", platform}}), RunOptions());
    ASSERT_TRUE(run.ok()) << run.status();
    const nlohmann::json& w = run->json["feasibility"]["peaks"]["angular_rate"];
    EXPECT_NEAR(w["peak"].get<double>(), rate, 0.02 * rate) << platform;
    EXPECT_GT(w["samples_over"].get<int64_t>(), 3000) << platform;  // nearly all of 20 s at 5 ms
    EXPECT_TRUE(AnyContains(run->warnings, "implausible angular rate")) << platform;
  }
  // An explicit limit above the spin silences it.
  auto allowed =
      RunScene(Scene(poses, {{"platform", "mav"}, {"max_angular_rate_rad_s", 40.0}}), RunOptions());
  ASSERT_TRUE(allowed.ok());
  EXPECT_FALSE(AnyContains(allowed->warnings, "angular rate"));
}

// A saturation range below the motion clips most samples: warned (above 1 %).
TEST(DynamicsGuardTest, SaturationClippingAboveOnePercentIsWarned) {
  const std::string poses = WritePoses("spin_sat.txt", 200.0, 2000.0 * M_PI / 180.0, 0.0);
  const nlohmann::json imu = {{"rate_hz", 200},
                              {"gyro_noise", {{{"type", "saturation"}, {"range", 10.0}}}}};
  auto run = RunScene(Scene(poses, {{"max_angular_rate_rad_s", 40.0}}, imu), RunOptions());
  ASSERT_TRUE(run.ok()) << run.status();
  ASSERT_EQ(run->warnings.size(), 1u) << run->json["warnings"].dump(2);
  EXPECT_THAT(run->warnings[0], HasSubstr("imu.gyro_noise[0] (saturation) clipped"));
  // The clip range for on_violation = "clip" defaults to that saturation range.
  auto clip = Simulator::Create(Scene(poses, {{"on_violation", "clip"}}, imu));
  ASSERT_TRUE(clip.ok());
  EXPECT_EQ((*clip)->Summary()["feasibility"]["clip"]["gyro_range_rad_s"].get<double>(), 10.0);
}

// A recorded handheld trajectory (the TUM-VI corridor) passes its platform's limits silently,
// and the summary says which knot spacing the spline used.
TEST(DynamicsGuardTest, RecordedHandheldTrajectoryRunsWithoutWarnings) {
  nlohmann::json scene = {
      {"trajectory",
       {{"type", "bspline_se3"}, {"file", "trajectory/testdata/tum_corridor1_t0ns_qnorm.txt"}}},
      {"imu", {{"rate_hz", 100}}},
      {"dynamics", {{"platform", "handheld"}}},
      {"outputs", nlohmann::json::array()}};
  auto read = ReadScene(scene, "corridor", "");
  ASSERT_TRUE(read.ok()) << read.status();
  auto run = RunScene(*read, RunOptions());
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_TRUE(run->warnings.empty()) << run->json["warnings"].dump(2) << "\n"
                                     << run->json["feasibility"].dump(2);
  EXPECT_FALSE(run->json["feasibility"]["over_limits"].get<bool>());
  EXPECT_NEAR(run->json["trajectory_build"]["knot_spacing_s"].get<double>(), 0.0500015, 1e-6);
  EXPECT_EQ(run->json["trajectory_build"]["knot_spacing_rule"], "mean_floored");
  // The check covers the simulated span only: it starts where the simulation starts.
  EXPECT_EQ(run->json["feasibility"]["begin_ns"], run->json["start_ns"]);
  EXPECT_EQ(run->json["feasibility"]["end_ns"], run->json["end_ns"]);
}

// The check takes the IMU stream's kinematics when the stream samples every time the check does
// (5 ms apart from the span's start), and its report is then the one it computes on its own.
TEST(DynamicsGuardTest, TheImuStreamFeedsTheCheckWhenItSamplesEveryCheckTime) {
  constexpr TimeNs kStep = 5000000;
  EXPECT_TRUE(ImuSamplesEveryCheckTime({200.0, 7 + kStep}, 7, kStep));
  EXPECT_TRUE(ImuSamplesEveryCheckTime({400.0, 2500000}, 0, kStep));
  EXPECT_TRUE(ImuSamplesEveryCheckTime({1000.0, 1000000}, 0, kStep));
  EXPECT_FALSE(ImuSamplesEveryCheckTime({300.0, 3333333}, 0, kStep));   // 1/300 s: not whole ns
  EXPECT_FALSE(ImuSamplesEveryCheckTime({250.0, 4000000}, 0, kStep));   // 4 ms does not divide 5
  EXPECT_FALSE(ImuSamplesEveryCheckTime({100.0, 10000000}, 0, kStep));  // every other check time
  EXPECT_FALSE(ImuSamplesEveryCheckTime({400.0, 2500001}, 0, kStep));   // off the grid
  EXPECT_FALSE(ImuSamplesEveryCheckTime({400.0, 0}, 0, kStep));         // not after the start

  // A teleport and a yaw, so that peaks, counts and the first times over a limit are compared.
  // A span ending off the IMU's grid too (duration_s), so that the check's end time is one the
  // sampler evaluates itself.
  const std::string poses = WritePoses("teleport_stream.txt", 20.0, 0.3, 1000.0);
  for (const double rate : {200.0, 400.0, 300.0, -400.0}) {
    SceneParams scene = Scene(poses, nullptr, {{"rate_hz", std::abs(rate)}});
    if (rate < 0) scene.duration_s = 13.0001237;
    auto sim = Simulator::Create(scene);
    ASSERT_TRUE(sim.ok()) << sim.status();
    // Fed by the stream (not at 300 Hz), the check is pending until the run ends.
    EXPECT_EQ((*sim)->Summary()["feasibility"].contains("pending"), rate != 300.0) << rate;
    Simulator::Event e;
    while ((*sim)->Next(&e)) {
    }
    EXPECT_FALSE((*sim)->Summary()["feasibility"].contains("pending"));
    ASSERT_TRUE((*sim)->status().ok()) << (*sim)->status();
    FeasibilityOptions options;
    options.range = TimeRange{(*sim)->start_time(), (*sim)->end_time()};
    options.limits = DynamicsGuardParams().Limits();
    const nlohmann::json expected = AnalyzeFeasibility((*sim)->trajectory(), options).ToJson();
    const nlohmann::json got = (*sim)->Summary()["feasibility"];
    ASSERT_GT(expected["peaks"]["acceleration"]["samples_over"].get<int64_t>(), 0);
    for (const auto& [key, value] : expected.items())
      EXPECT_EQ(got[key], value) << rate << " " << key;
  }
}

// A plugin's bug the check catches: a 10 s walk whose acceleration is NaN at 6 s.
class NanAtSixSecondsTrajectory : public testing::WalkTrajectory {
 public:
  using Params = testing::NoTrajectoryParams;
  static constexpr TimeNs kNanAt = 6 * kNanosPerSecond;
  static absl::StatusOr<std::unique_ptr<NanAtSixSecondsTrajectory>> Create(const Params&) {
    return std::make_unique<NanAtSixSecondsTrajectory>();
  }
  bool Evaluate(TimeNs t, Derivatives order, Kinematics* out) const override {
    if (!WalkTrajectory::Evaluate(t, order, out)) return false;
    if (t == kNanAt) out->a_G.x() = std::nan("");
    return true;
  }
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::Trajectory, visim::NanAtSixSecondsTrajectory, "test_nan_at_6s",
                      "test only: NaN acceleration at 6 s");

namespace visim {
namespace {

// Fed by the IMU stream, the check still refuses such a trajectory with the message the up-front
// check gave (on_violation "error" checks up front, so both paths are compared), and the stream
// stops before handing out the samples of the chunk that holds the NaN.
TEST(DynamicsGuardTest, NonFiniteKinematicsFailTheRunWithTheCheckMessageEitherWay) {
  for (const char* on_violation : {"warn", "error"}) {
    const nlohmann::json json = {{"trajectory", {{"type", "test_nan_at_6s"}}},
                                 {"imu", {{"rate_hz", 400}}},
                                 {"dynamics", {{"on_violation", on_violation}}},
                                 {"start_distance_m", 0.0},
                                 {"outputs", nlohmann::json::array()}};
    absl::StatusOr<SceneParams> scene = ReadScene(json, "nan scene", "");
    ASSERT_TRUE(scene.ok()) << scene.status();
    absl::StatusOr<std::unique_ptr<Simulator>> sim = Simulator::Create(*scene);
    absl::Status status = sim.ok() ? absl::OkStatus() : sim.status();
    TimeNs last_sample = 0;
    if (sim.ok()) {
      EXPECT_STREQ(on_violation, "warn");  // "error" is refused up front
      Simulator::Event e;
      while ((*sim)->Next(&e)) {
        if (e.imu != nullptr) last_sample = e.imu->t;
      }
      status = (*sim)->status();
      EXPECT_LT(last_sample, NanAtSixSecondsTrajectory::kNanAt);
      EXPECT_GT(last_sample, NanAtSixSecondsTrajectory::kNanAt - kNanosPerSecond);
    }
    EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition) << on_violation;
    EXPECT_THAT(std::string(status.message()),
                HasSubstr("the trajectory fails the dynamics check: non-finite kinematics at t = "
                          "6.000000000 s"))
        << on_violation;
  }
}

}  // namespace
}  // namespace visim

namespace visim {
namespace {

// Plugins that break the trajectory contract (CheckTrajectoryRange / CheckTrajectoryKinematics):
// an orientation scaled by 2, and a valid range that ends before it begins.
class ScaledRotationTrajectory : public testing::WalkTrajectory {
 public:
  using Params = testing::NoTrajectoryParams;
  static absl::StatusOr<std::unique_ptr<ScaledRotationTrajectory>> Create(const Params&) {
    return std::make_unique<ScaledRotationTrajectory>();
  }
  bool Evaluate(TimeNs t, Derivatives order, Kinematics* out) const override {
    if (!WalkTrajectory::Evaluate(t, order, out)) return false;
    out->R_GI *= 2.0;
    return true;
  }
};

class InvertedRangeTrajectory : public testing::WalkTrajectory {
 public:
  using Params = testing::NoTrajectoryParams;
  static absl::StatusOr<std::unique_ptr<InvertedRangeTrajectory>> Create(const Params&) {
    return std::make_unique<InvertedRangeTrajectory>();
  }
  TimeRange valid_range() const override { return {kEnd, 0}; }
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::Trajectory, visim::ScaledRotationTrajectory, "test_scaled_rotation",
                      "test only: R_GI = 2 R");
VISIM_REGISTER_PLUGIN(visim::Trajectory, visim::InvertedRangeTrajectory, "test_inverted_range",
                      "test only: valid range [10 s, 0]");

namespace visim {
namespace {

TEST(DynamicsGuardTest, APluginBreakingTheTrajectoryContractIsRefusedBeforeTheRun) {
  const auto create = [](const std::string& type) {
    const nlohmann::json json = {{"trajectory", {{"type", type}}},
                                 {"imu", {{"rate_hz", 100}}},
                                 {"start_distance_m", 0.0},
                                 {"outputs", nlohmann::json::array()}};
    absl::StatusOr<SceneParams> scene = ReadScene(json, "contract scene", "");
    EXPECT_TRUE(scene.ok()) << scene.status();
    absl::StatusOr<std::unique_ptr<Simulator>> sim = Simulator::Create(*scene);
    return sim.ok() ? absl::OkStatus() : sim.status();
  };
  const absl::Status scaled = create("test_scaled_rotation");
  EXPECT_EQ(scaled.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(scaled.message()),
              HasSubstr("trajectory (\"test_scaled_rotation\"): the model's R_GI at t = 0 ns is "
                        "not a rotation (max |R^T R - I| = 3, det = 8)"));
  const absl::Status inverted = create("test_inverted_range");
  EXPECT_EQ(inverted.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(inverted.message()),
              HasSubstr("trajectory (\"test_inverted_range\"): the model's valid range "
                        "[10000000000, 0] ns ends before it begins"));
}

}  // namespace
}  // namespace visim
