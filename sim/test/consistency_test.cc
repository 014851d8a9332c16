// The IMU consistency check: on trajectories whose IMU is right it reaches the integrator's
// accuracy (fourth order), and it flags an angular rate or an acceleration that is off.

#include "sim/consistency.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "plugins/registry.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/trajectory.h"

namespace visim {
namespace {

constexpr double kGravity = 9.81;

std::unique_ptr<Trajectory> Make(const char* json) {
  auto t = Registry<Trajectory>::Get().Create(nlohmann::json::parse(json), "trajectory");
  EXPECT_TRUE(t.ok()) << t.status();
  return t.ok() ? *std::move(t) : nullptr;
}

// The default Lissajous: 4 m / 3 m / 0.3 m amplitudes, roll/pitch/yaw swings of 0.2/0.25/0.8 rad,
// up to about 1.5 m/s^2 and 0.5 rad/s.
std::unique_ptr<Trajectory> Lissajous() { return Make(R"({"type": "lissajous"})"); }

TEST(ImuConsistencyTest, LissajousIntegratesBackToTheTruthAt400Hz) {
  auto trajectory = Lissajous();
  ASSERT_NE(trajectory, nullptr);
  auto report = CheckImuConsistency(*trajectory, {0, 30 * kNanosPerSecond}, 400.0, 1.0, kGravity);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_EQ(report->windows.size(), 30u);
  // Reached: 1.7e-12 m, 1.1e-13 rad, 3e-12 m/s. A sign or frame error in f_I or w_I gives metres
  // and tenths of a radian; a rate bias of 1e-10 rad/s already exceeds the rotation bound.
  EXPECT_LT(report->max_position_error_m, 1e-10);
  EXPECT_LT(report->max_rotation_error_rad, 1e-11);
  EXPECT_LT(report->max_velocity_error_m_s, 1e-10);
  std::printf("lissajous 400 Hz, 1 s windows: max %.3g m, %.3g rad, %.3g m/s\n",
              report->max_position_error_m, report->max_rotation_error_rad,
              report->max_velocity_error_m_s);
}

TEST(ImuConsistencyTest, ErrorFallsWithTheFourthPowerOfTheSamplePeriod) {
  auto trajectory = Lissajous();
  ASSERT_NE(trajectory, nullptr);
  const TimeRange range{0, 20 * kNanosPerSecond};
  auto coarse = CheckImuConsistency(*trajectory, range, 50.0, 1.0, kGravity);
  auto fine = CheckImuConsistency(*trajectory, range, 100.0, 1.0, kGravity);
  ASSERT_TRUE(coarse.ok() && fine.ok());
  // Fourth order: halving dt divides the error by 16; a second-order scheme would give 4.
  const double ratio = coarse->max_position_error_m / fine->max_position_error_m;
  EXPECT_GT(ratio, 12.0);
  EXPECT_LT(ratio, 20.0);
  std::printf("position error 50 Hz / 100 Hz = %.2f\n", ratio);
}

TEST(ImuConsistencyTest, ExampleFigureEightAndCircleAreConsistent) {
  for (const char* json :
       {R"({"type": "figure_eight"})", R"({"type": "circle", "climb_rate_m_s": 0.1})"}) {
    auto trajectory = Make(json);
    ASSERT_NE(trajectory, nullptr);
    auto report = CheckImuConsistency(*trajectory, trajectory->valid_range(), 400.0, 1.0, kGravity);
    ASSERT_TRUE(report.ok()) << report.status();
    EXPECT_LT(report->max_position_error_m, 1e-10) << json;
    EXPECT_LT(report->max_rotation_error_rad, 1e-11) << json;
  }
}

TEST(ImuConsistencyTest, SplineThroughSampledPosesIsConsistent) {
  // A cubic B-spline's acceleration has a kink at every knot, so the fourth-order half-step
  // interpolation loses accuracy there. Reached: 7.4e-7 m and 1.7e-11 rad on 0.1 s knots.
  auto truth = Lissajous();
  ASSERT_NE(truth, nullptr);
  std::vector<StampedPose> poses;
  for (TimeNs t = 0; t <= 20 * kNanosPerSecond; t += kNanosPerSecond / 20) {
    Kinematics k;
    ASSERT_TRUE(truth->Evaluate(t, Derivatives::kPose, &k));
    poses.push_back({t, Eigen::Quaterniond(k.R_GI), k.p_GI});
  }
  SplineFitOptions options;
  options.knot_spacing_s = 0.1;
  auto spline = BsplineSe3Trajectory::FromPoses(poses, options);
  ASSERT_TRUE(spline.ok()) << spline.status();
  auto report = CheckImuConsistency(**spline, (*spline)->valid_range(), 400.0, 1.0, kGravity);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_GE(report->windows.size(), 18u);
  EXPECT_LT(report->max_position_error_m, 1.5e-6);
  EXPECT_LT(report->max_rotation_error_rad, 1e-9);
  std::printf("bspline_se3 0.1 s knots, 400 Hz: max %.3g m, %.3g rad\n",
              report->max_position_error_m, report->max_rotation_error_rad);
}

// A trajectory whose IMU is wrong: the angular rate carries a bias, or the acceleration a
// scale error, as a buggy model would produce.
class CorruptedImu : public Trajectory {
 public:
  CorruptedImu(const Trajectory& base, Eigen::Vector3d w_bias, double a_scale)
      : base_(base), w_bias_(w_bias), a_scale_(a_scale) {}
  TimeRange valid_range() const override { return base_.valid_range(); }
  bool Evaluate(TimeNs t, Derivatives order, Kinematics* out) const override {
    if (!base_.Evaluate(t, order, out)) return false;
    out->w_I += w_bias_;
    out->a_G *= a_scale_;
    return true;
  }

 private:
  const Trajectory& base_;
  Eigen::Vector3d w_bias_;
  double a_scale_;
};

TEST(ImuConsistencyTest, FlagsAWrongRateOrAcceleration) {
  auto truth = Lissajous();
  ASSERT_NE(truth, nullptr);
  const TimeRange range{0, 10 * kNanosPerSecond};
  // 1e-4 rad/s of rate bias: 1e-4 rad after 1 s.
  CorruptedImu biased(*truth, Eigen::Vector3d(0.0, 1e-4, 0.0), 1.0);
  auto r1 = CheckImuConsistency(biased, range, 400.0, 1.0, kGravity);
  ASSERT_TRUE(r1.ok());
  EXPECT_NEAR(r1->max_rotation_error_rad, 1e-4, 1e-5);
  // 1% acceleration scale error: millimetres after 1 s.
  CorruptedImu scaled(*truth, Eigen::Vector3d::Zero(), 1.01);
  auto r2 = CheckImuConsistency(scaled, range, 400.0, 1.0, kGravity);
  ASSERT_TRUE(r2.ok());
  EXPECT_GT(r2->max_position_error_m, 1e-3);
}

TEST(ImuConsistencyTest, ReportsItsAggregatesAsJson) {
  auto trajectory = Lissajous();
  auto report = CheckImuConsistency(*trajectory, {0, 5 * kNanosPerSecond}, 200.0, 1.0, kGravity);
  ASSERT_TRUE(report.ok());
  const nlohmann::json j = report->ToJson();
  EXPECT_EQ(j["windows"].get<size_t>(), 5u);
  EXPECT_DOUBLE_EQ(j["max_position_error_m"].get<double>(), report->max_position_error_m);
  double max_p = 0.0, sum = 0.0;
  for (const ConsistencyWindow& w : report->windows) {
    max_p = std::max(max_p, w.position_error_m);
    sum += w.position_error_m * w.position_error_m;
    EXPECT_EQ(w.end - w.begin, kNanosPerSecond);
  }
  EXPECT_DOUBLE_EQ(max_p, report->max_position_error_m);
  EXPECT_NEAR(std::sqrt(sum / 5), report->rms_position_error_m, 1e-18);
}

TEST(ImuConsistencyTest, BadArgumentsAreErrors) {
  auto trajectory = Lissajous();
  EXPECT_EQ(CheckImuConsistency(*trajectory, {0, kNanosPerSecond / 2}, 400.0, 1.0, kGravity)
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(CheckImuConsistency(*trajectory, {0, kNanosPerSecond * 5}, 0.0, 1.0, kGravity).ok());
  EXPECT_FALSE(
      CheckImuConsistency(*trajectory, {0, kNanosPerSecond * 5}, 400.0, -1.0, kGravity).ok());
  EXPECT_FALSE(CheckImuConsistency(*trajectory, {0, kNanosPerSecond * 5}, 400.0, 1.0, -9.81).ok());
}

}  // namespace
}  // namespace visim
