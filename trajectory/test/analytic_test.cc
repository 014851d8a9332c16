// The analytic trajectories: kinematics against independent closed forms (1e-12), against finite
// differences, the default scene's motion envelope, and the convergence order of a spline
// sampled from one.

#include "trajectory/analytic.h"

#include <cmath>
#include <random>

#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/feasibility.h"
#include "trajectory/lie.h"
#include "trajectory/test/spline_test_util.h"

namespace visim {
namespace {

std::unique_ptr<Trajectory> Make(const nlohmann::json& config) {
  auto t = Registry<Trajectory>::Get().Create(config);
  EXPECT_TRUE(t.ok()) << t.status();
  return t.ok() ? *std::move(t) : nullptr;
}

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }

TEST(CircleTest, MatchesClosedFormHelix) {
  auto traj = Make({{"type", "circle"},
                    {"radius_m", 2.5},
                    {"period_s", 8.0},
                    {"climb_rate_m_s", 0.1},
                    {"center", {1.0, -2.0, 0.5}},
                    {"clockwise", true},
                    {"start_time_s", 100.0}});
  ASSERT_NE(traj, nullptr);
  const double rate = -2 * M_PI / 8.0;
  const Eigen::Vector3d center(1.0, -2.0, 0.5);
  for (TimeNs t = traj->valid_range().begin; t <= traj->valid_range().end; t += 123456789) {
    Kinematics k;
    ASSERT_TRUE(traj->Evaluate(t, Derivatives::kAcceleration, &k));
    const double tau = (t - traj->valid_range().begin) * 1e-9;
    const Eigen::Vector3d radial(std::cos(rate * tau), std::sin(rate * tau), 0.0);
    EXPECT_LE((k.p_GI - center - 2.5 * radial - Eigen::Vector3d(0, 0, 0.1 * tau)).norm(),
              1e-12 * 10);
    // Heading follows the horizontal velocity, z stays up.
    const Eigen::Vector3d v_horizontal(k.v_G.x(), k.v_G.y(), 0.0);
    EXPECT_LE((k.R_GI.col(0) - v_horizontal.normalized()).norm(), 1e-12);
    EXPECT_LE((k.R_GI.col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
    EXPECT_NEAR(v_horizontal.norm(), 2.5 * std::abs(rate), 1e-12);
    EXPECT_NEAR(k.v_G.z(), 0.1, 1e-15);
    // Centripetal acceleration, constant yaw rate.
    EXPECT_LE((k.a_G + rate * rate * 2.5 * radial).norm(), 1e-12);
    EXPECT_LE((k.w_I - Eigen::Vector3d(0, 0, rate)).norm(), 1e-15);
    EXPECT_EQ(k.alpha_I, Eigen::Vector3d::Zero());
  }
}

// Body rates of Rz(psi) Ry(theta) Rx(phi) built factor by factor (independent of the
// implementation's expanded formula), and their time derivative.
void ComposedEulerRates(const Eigen::Vector3d& e, const Eigen::Vector3d& de,
                        const Eigen::Vector3d& dde, Eigen::Vector3d* w, Eigen::Vector3d* alpha) {
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(),
                        ez = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d RxT = Rx(e[0]).transpose(), RyT = Ry(e[1]).transpose();
  const Eigen::Vector3d u = RyT * ez * de[2] + ey * de[1];
  *w = RxT * u + ex * de[0];
  const Eigen::Vector3d du = RyT * ez * dde[2] - de[1] * ey.cross(RyT * ez) * de[2] + ey * dde[1];
  *alpha = RxT * du - de[0] * ex.cross(RxT * u) + ex * dde[0];
}

TEST(LissajousTest, MatchesClosedForms) {
  LissajousParams p;
  p.angle_amplitude_rad = Eigen::Vector3d(0.6, 0.9, 1.2);  // large angles, away from small-angle
  p.angle_base_rad = Eigen::Vector3d(0.1, -0.2, 0.3);
  p.phase_rad = Eigen::Vector3d(0.3, 1.0, -0.5);
  auto traj = LissajousTrajectory::Create(p);
  ASSERT_TRUE(traj.ok());
  for (TimeNs t = 0; t <= (*traj)->valid_range().end; t += 98765432) {
    Kinematics k;
    ASSERT_TRUE((*traj)->Evaluate(t, Derivatives::kAcceleration, &k));
    const double tau = t * 1e-9;
    Eigen::Vector3d pos, e, de, dde;
    for (int i = 0; i < 3; ++i) {
      const double wp = 2 * M_PI / p.period_s[i];
      pos[i] = p.center[i] + p.amplitude_m[i] * std::sin(wp * tau + p.phase_rad[i]);
      const double wa = 2 * M_PI / p.angle_period_s[i];
      const double arg = wa * tau + p.angle_phase_rad[i];
      e[i] = p.angle_base_rad[i] + p.angle_amplitude_rad[i] * std::sin(arg);
      de[i] = p.angle_amplitude_rad[i] * wa * std::cos(arg);
      dde[i] = -p.angle_amplitude_rad[i] * wa * wa * std::sin(arg);
    }
    EXPECT_LE((k.p_GI - pos).norm(), 1e-12 * 10);
    EXPECT_LE((k.R_GI - Rz(e[2]) * Ry(e[1]) * Rx(e[0])).norm(), 1e-12);
    Eigen::Vector3d w, alpha;
    ComposedEulerRates(e, de, dde, &w, &alpha);
    EXPECT_LE((k.w_I - w).norm(), 1e-12);
    EXPECT_LE((k.alpha_I - alpha).norm(), 1e-12);
  }
}

TEST(AnalyticTest, DerivativesMatchFiniteDifferences) {
  for (const char* type : {"circle", "lissajous", "static"}) {
    auto traj = Make({{"type", type}});
    ASSERT_NE(traj, nullptr);
    const auto eval = [&](TimeNs t, double, Kinematics* k) {
      return traj->Evaluate(t, Derivatives::kAcceleration, k);
    };
    testing::DerivativeErrors e;
    std::mt19937_64 rng(21);
    std::uniform_int_distribution<TimeNs> pick(traj->valid_range().begin + 100000,
                                               traj->valid_range().end - 100000);
    for (int s = 0; s < 300; ++s) {
      testing::AccumulateDerivativeErrors(eval, pick(rng), 0.0, 1e4, false, &e);
    }
    EXPECT_LE(e.w, 1e-8 * std::max(1.0, e.max_w)) << type;
    EXPECT_LE(e.v, 1e-8 * std::max(1.0, e.max_v)) << type;
    EXPECT_LE(e.alpha, 1e-7 * std::max(1.0, e.max_alpha)) << type;
    EXPECT_LE(e.a, 1e-7 * std::max(1.0, e.max_a)) << type;
  }
}

TEST(AnalyticTest, OutsideTheRangeIsAnError) {
  for (const char* type : {"circle", "lissajous", "static"}) {
    auto traj = Make({{"type", type}, {"start_time_s", 1.0}, {"duration_s", 2.0}});
    ASSERT_NE(traj, nullptr);
    EXPECT_EQ(traj->valid_range().begin, 1000000000);
    EXPECT_EQ(traj->valid_range().end, 3000000000);
    Kinematics k;
    EXPECT_FALSE(traj->Evaluate(999999999, Derivatives::kPose, &k)) << type;
    EXPECT_FALSE(traj->Evaluate(3000000001, Derivatives::kPose, &k)) << type;
    EXPECT_TRUE(traj->Evaluate(3000000000, Derivatives::kAcceleration, &k)) << type;
  }
}

TEST(StaticTest, HoldsThePoseAndRejectsBadQuaternion) {
  auto traj =
      Make({{"type", "static"}, {"position", {1, 2, 3}}, {"orientation_xyzw", {0, 0, 1, 0}}});
  ASSERT_NE(traj, nullptr);
  Kinematics k;
  ASSERT_TRUE(traj->Evaluate(5000000000, Derivatives::kAcceleration, &k));
  EXPECT_EQ(k.p_GI, Eigen::Vector3d(1, 2, 3));
  EXPECT_LE((k.R_GI - Rz(M_PI)).norm(), 1e-15);
  EXPECT_EQ(k.a_G, Eigen::Vector3d::Zero());
  auto bad = Registry<Trajectory>::Get().Create(
      {{"type", "static"}, {"orientation_xyzw", {0, 0, 0, 2}}}, "trajectory");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("trajectory.orientation_xyzw"), std::string::npos);
}

// The embedded default scene uses lissajous with its defaults: a 60 s handheld-like motion.
TEST(LissajousTest, DefaultsGiveAPleasantHandheldMotion) {
  auto traj = Make({{"type", "lissajous"}});
  ASSERT_NE(traj, nullptr);
  const FeasibilityReport report = AnalyzeFeasibility(*traj);
  EXPECT_TRUE(report.ok());
  EXPECT_TRUE(report.warnings.empty());
  EXPECT_DOUBLE_EQ(report.duration_s, 60.0);
  EXPECT_GT(report.max_speed_m_s, 0.7);
  EXPECT_LT(report.max_speed_m_s, 2.0);
  EXPECT_GT(report.max_angular_rate_rad_s, 0.2);  // enough rotation to excite a VIO
  EXPECT_LT(report.max_angular_rate_rad_s, 2.0);
  EXPECT_LT(report.max_acceleration_m_s2, 3.0);
  // The path closes on itself after 60 s (all periods divide 60 s).
  Kinematics a, b;
  ASSERT_TRUE(traj->Evaluate(0, Derivatives::kAcceleration, &a));
  ASSERT_TRUE(traj->Evaluate(60000000000, Derivatives::kAcceleration, &b));
  EXPECT_LE((a.p_GI - b.p_GI).norm(), 1e-12 * 10);
  EXPECT_LE((a.v_G - b.v_G).norm(), 1e-12 * 10);
  std::printf("default lissajous: %s\n", report.ToJson().dump().c_str());
}

// A bspline_se3 built (OpenVINS construction) from poses sampled off the Lissajous converges to
// it as the knot spacing shrinks. Control points on the curve make it an approximating spline,
// so theory predicts second order: halving dt quarters the error.
TEST(ConvergenceTest, SplineOfAnalyticTrajectoryConvergesAtSecondOrder) {
  auto truth = Make({{"type", "lissajous"}});
  ASSERT_NE(truth, nullptr);
  std::vector<StampedPose> poses;
  for (TimeNs t = 0; t <= truth->valid_range().end; t += 1000000) {  // 1 kHz samples
    Kinematics k;
    ASSERT_TRUE(truth->Evaluate(t, Derivatives::kPose, &k));
    StampedPose p;
    p.t = t;
    p.q_GI = Eigen::Quaterniond(k.R_GI);
    p.p_GI = k.p_GI;
    poses.push_back(p);
  }
  std::vector<double> position_error, rotation_error;
  for (double dt : {0.4, 0.2, 0.1, 0.05}) {
    SplineFitOptions options;
    options.knot_spacing_s = dt;
    auto spline = BsplineSe3Trajectory::FromPoses(poses, options);
    ASSERT_TRUE(spline.ok()) << spline.status();
    double ep = 0, er = 0;
    for (TimeNs t = 5000000000; t <= 55000000000; t += 7000000) {
      Kinematics ks, kt;
      ASSERT_TRUE((*spline)->Evaluate(t, Derivatives::kPose, &ks));
      ASSERT_TRUE(truth->Evaluate(t, Derivatives::kPose, &kt));
      ep = std::max(ep, (ks.p_GI - kt.p_GI).norm());
      er = std::max(er, RotationAngleBetween(ks.R_GI, kt.R_GI));
    }
    position_error.push_back(ep);
    rotation_error.push_back(er);
  }
  for (size_t i = 0; i + 1 < position_error.size(); ++i) {
    const double order_p = std::log2(position_error[i] / position_error[i + 1]);
    const double order_r = std::log2(rotation_error[i] / rotation_error[i + 1]);
    std::printf(
        "dt halving %zu: position error %.3g -> %.3g (order %.3f), rotation %.3g -> %.3g "
        "(order %.3f)\n",
        i, position_error[i], position_error[i + 1], order_p, rotation_error[i],
        rotation_error[i + 1], order_r);
    EXPECT_NEAR(order_p, 2.0, 0.15);
    EXPECT_NEAR(order_r, 2.0, 0.15);
  }
}

}  // namespace
}  // namespace visim
