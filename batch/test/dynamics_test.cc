// The measurements behind the report's columns, each against a value known in closed form:
// error statistics (RMSE, p99, max), the spectral share of power above a cut-off, the dynamics of
// a circle, and the midpoint dead reckoning's second-order error.

#include <cmath>

#include "batch/dead_reckoning.h"
#include "batch/error_stats.h"
#include "batch/spline_dynamics.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "trajectory/lie.h"

namespace visim::batch {
namespace {

TEST(ErrorStatsTest, RmseP99AndMax) {
  std::vector<double> v;
  for (int i = 1; i <= 200; ++i) v.push_back(i);
  const ErrorStats s = ComputeErrorStats(v);
  EXPECT_EQ(s.count, 200u);
  EXPECT_EQ(s.max, 200.0);
  EXPECT_EQ(s.p99, 198.0);  // rank ceil(0.99 * 200) = 198
  EXPECT_NEAR(s.rmse, std::sqrt(200.0 * 201.0 * 401.0 / 6.0 / 200.0), 1e-12);
  EXPECT_EQ(ComputeErrorStats({}).count, 0u);
  EXPECT_EQ(ComputeErrorStats({3.0}).p99, 3.0);
}

TEST(SplineDynamicsTest, PowerShareOfTwoSines) {
  // 5 Hz of amplitude 1 and 50 Hz of amplitude 0.5, whole periods in 4 s at 400 Hz (1600
  // samples, zero-padded to 2048): power 1/2 and 1/8, so 0.2 of it lies above 20 Hz (the window
  // scales both alike). The window's main lobe spreads each over a few neighbouring bins, none
  // across 15 Hz.
  std::vector<double> x;
  for (int i = 0; i < 1600; ++i) {
    const double t = i / 400.0;
    x.push_back(3.0 + std::sin(2 * M_PI * 5 * t) + 0.5 * std::sin(2 * M_PI * 50 * t));
  }
  EXPECT_NEAR(PowerShareAbove(x, 400.0, 20.0), 0.2, 2e-3);
  EXPECT_NEAR(PowerShareAbove(x, 400.0, 100.0), 0.0, 2e-3);
  EXPECT_NEAR(PowerShareAbove(x, 400.0, 1.0), 1.0, 2e-3);
}

// A record is not periodic: a slow drift and a slow sine whose ends do not meet have no power
// above 20 Hz (without the window the jump between the ends leaked 7e-4 of it there).
TEST(SplineDynamicsTest, ARecordsEndsLeakNoPowerToHighFrequencies) {
  std::vector<double> x;
  for (int i = 0; i < 1720; ++i) {
    const double t = i / 400.0;
    x.push_back(0.3 * t + std::sin(2 * M_PI * 0.37 * t));
  }
  EXPECT_LT(PowerShareAbove(x, 400.0, 20.0), 1e-9);
}

TEST(SplineDynamicsTest, SmoothMotionHasNoHighFrequencyPower) {
  // The default Lissajous moves with periods of 4 s and longer.
  auto lissajous = Registry<Trajectory>::Get().Create(
      nlohmann::json::parse(R"({"type": "lissajous", "duration_s": 60})"), "lissajous");
  ASSERT_TRUE(lissajous.ok());
  auto d = AnalyzeDynamics(**lissajous, 400.0, 9.81, 20.0);
  ASSERT_TRUE(d.ok()) << d.status();
  EXPECT_LT(d->accel_power_above_share, 1e-4);
  auto low = AnalyzeDynamics(**lissajous, 400.0, 9.81, 0.02);
  ASSERT_TRUE(low.ok());
  EXPECT_GT(low->accel_power_above_share, 0.5);
}

TEST(SplineDynamicsTest, CircleHasConstantRateAccelerationAndJerk) {
  // r = 2 m, one loop in 4 s: w = pi/2 rad/s, |a| = r w^2, |jerk| = r w^3.
  auto circle = Registry<Trajectory>::Get().Create(
      nlohmann::json::parse(R"({"type": "circle", "radius_m": 2, "period_s": 4,
                                "duration_s": 8})"),
      "circle");
  ASSERT_TRUE(circle.ok()) << circle.status();
  auto d = AnalyzeDynamics(**circle, 400.0, 9.81, 20.0);
  ASSERT_TRUE(d.ok()) << d.status();
  const double w = M_PI / 2;
  EXPECT_NEAR(d->angular_rate_rad_s.max, w, 1e-12);
  EXPECT_NEAR(d->angular_rate_rad_s.p99, w, 1e-12);
  EXPECT_NEAR(d->acceleration_m_s2.max, 2 * w * w, 1e-9);
  // Central difference of a sinusoid: r w^3 sin(w dt) / (w dt), relative error (w dt)^2 / 6.
  const double wdt = w / 400.0;
  EXPECT_NEAR(d->jerk_m_s3.max, 2 * w * w * w * std::sin(wdt) / wdt, 1e-9);
  // Flown heading-first, the specific force is constant in the body: no spectrum at all.
  EXPECT_EQ(d->accel_power_above_share, 0.0);
  EXPECT_FALSE(AnalyzeDynamics(**circle, 400.0, 9.81, 200.0).ok());  // at Nyquist
}

// The exact IMU and true state of a trajectory at `rate_hz`, as a run writes them.
void SampleExactly(const Trajectory& t, double rate_hz, std::vector<ImuRecord>* imu,
                   std::vector<GroundTruthRecord>* gt) {
  Kinematics k;
  for (int64_t i = 0;; ++i) {
    const TimeNs time = static_cast<TimeNs>(std::llround(i * 1e9 / rate_hz));
    if (!t.Evaluate(time, Derivatives::kAcceleration, &k)) break;
    imu->push_back({time, k.w_I, k.R_GI.transpose() * (k.a_G + Eigen::Vector3d(0, 0, 9.81))});
    GroundTruthRecord g;
    g.t = time;
    g.p_GI = k.p_GI;
    g.q_GI = Eigen::Quaterniond(k.R_GI);
    g.v_G = k.v_G;
    gt->push_back(g);
  }
}

TEST(DeadReckoningTest, MidpointErrorIsSecondOrderInTheSampleInterval) {
  auto lissajous = Registry<Trajectory>::Get().Create(
      nlohmann::json::parse(R"({"type": "lissajous", "duration_s": 6})"), "lissajous");
  ASSERT_TRUE(lissajous.ok());
  double previous = 0.0;
  for (double rate : {100.0, 200.0, 400.0}) {
    std::vector<ImuRecord> imu;
    std::vector<GroundTruthRecord> gt;
    SampleExactly(**lissajous, rate, &imu, &gt);
    auto r = DeadReckon(imu, gt, 1.0, 9.81);
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(r->windows.size(), 6u);
    EXPECT_GT(r->position_m.max, 0.0);
    if (previous > 0.0) {
      // Halving dt divides a second-order error by about 4.
      EXPECT_NEAR(previous / r->position_m.rmse, 4.0, 0.6) << rate;
    }
    previous = r->position_m.rmse;
  }
  // Stamps that differ are refused.
  std::vector<ImuRecord> imu;
  std::vector<GroundTruthRecord> gt;
  SampleExactly(**lissajous, 100.0, &imu, &gt);
  gt[3].t += 1;
  EXPECT_FALSE(DeadReckon(imu, gt, 1.0, 9.81).ok());
}

}  // namespace
}  // namespace visim::batch
