// The bspline_se3 plugin reproduces OpenVINS's BsplineSE3 on the corridor trajectory (integer-ns
// times, normalised quaternions): control points and pose, w_I, v_G, alpha_I, a_G at the golden
// sample times, within the tolerances of the golden data's README (about 10x the noise floor of
// OpenVINS itself, and below the effect of a time-handling slip).

#include <cmath>
#include <memory>

#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/test/csv.h"

namespace visim {
namespace {

constexpr char kInput[] = "trajectory/testdata/tum_corridor1_t0ns_qnorm.txt";
constexpr char kSamples[] = "trajectory/testdata/bspline_tum_corridor_t0ns_qnorm_every20.csv";
constexpr char kControl[] =
    "trajectory/testdata/bspline_tum_corridor_t0ns_qnorm_control_points_every4.csv";

constexpr double kPositionTol = 3e-10;   // m
constexpr double kRotationTol = 1e-9;    // rad, angle and per entry
constexpr double kOmegaTol = 3e-8;       // rad/s
constexpr double kVelocityTol = 1.5e-8;  // m/s
constexpr double kAlphaTol = 1e-6;       // rad/s^2
constexpr double kAccelTol = 1e-6;       // m/s^2

// A golden time in seconds (a double off the ns grid) as whole ns plus a fraction.
void SplitSeconds(double t, TimeNs* ns, double* fraction) {
  const long double x = static_cast<long double>(t) * 1e9L;
  const long double whole = std::floor(x);
  *ns = static_cast<TimeNs>(whole);
  *fraction = static_cast<double>(x - whole);
}

Eigen::Matrix3d RowMajor(const std::vector<double>& row, int first) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = row[first + 3 * r + c];
  }
  return R;
}

Eigen::Vector3d Vec(const std::vector<double>& row, int first) {
  return Eigen::Vector3d(row[first], row[first + 1], row[first + 2]);
}

class GoldenTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto spline = Registry<Trajectory>::Get().Create({{"type", "bspline_se3"}, {"file", kInput}});
    ASSERT_TRUE(spline.ok()) << spline.status();
    trajectory_ = spline->release();
    spline_ = dynamic_cast<BsplineSe3Trajectory*>(trajectory_);
    ASSERT_NE(spline_, nullptr);
  }
  static Trajectory* trajectory_;
  static BsplineSe3Trajectory* spline_;
};
Trajectory* GoldenTest::trajectory_ = nullptr;
BsplineSe3Trajectory* GoldenTest::spline_ = nullptr;

TEST_F(GoldenTest, KnotSpacingIsTheExactMeanSpacing) {
  // 299259253502 ns / 5985 intervals: not a whole nanosecond.
  EXPECT_EQ(static_cast<__int128>(spline_->knots().numerator()) * 5985,
            static_cast<__int128>(299259253502) * spline_->knots().denominator());
  EXPECT_NEAR(spline_->knots().spacing_s(), 0.050001546115622388, 1e-18);
  EXPECT_EQ(spline_->num_control_points(), 5985);
  // Valid from 2 dt = 0.10000309223124478 s to knot M-2 (first failing golden sample 299.16 s).
  EXPECT_EQ(trajectory_->valid_range().begin, 100003093);
  EXPECT_EQ(trajectory_->valid_range().end, 299159250409);  // floor(5983 dt)
}

TEST_F(GoldenTest, ControlPointsMatchOpenVins) {
  const testing::NumericCsv golden = testing::ReadNumericCsv(kControl);
  ASSERT_EQ(golden.rows.size(), 1497u);
  const int r00 = golden.Column("R00"), px = golden.Column("px");
  const std::vector<SE3d> control = spline_->control_points();
  double max_dt = 0, max_dp = 0, max_dr = 0;
  for (size_t row = 0; row < golden.rows.size(); ++row) {
    const size_t j = 4 * row;
    const std::vector<double>& g = golden.rows[row];
    const SE3d& c = control[j];
    max_dt = std::max(max_dt, std::abs(spline_->knots().KnotOffsetSeconds(j) - g[0]));
    max_dp = std::max(max_dp, (c.p - Vec(g, px)).cwiseAbs().maxCoeff());
    const Eigen::Matrix3d R_GI_golden = RowMajor(g, r00).transpose();
    max_dr = std::max(max_dr, RotationAngleBetween(c.R, R_GI_golden));
    max_dr = std::max(max_dr, (c.R - R_GI_golden).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(max_dt, 1.5e-9);
  EXPECT_LE(max_dp, kPositionTol);
  EXPECT_LE(max_dr, kRotationTol);
}

TEST_F(GoldenTest, KinematicsMatchOpenVinsAtEveryGoldenSample) {
  const testing::NumericCsv golden = testing::ReadNumericCsv(kSamples);
  ASSERT_EQ(golden.rows.size(), 1497u);
  const int r00 = golden.Column("R00"), px = golden.Column("px"), wx = golden.Column("wx"),
            vx = golden.Column("vx"), alx = golden.Column("alphax"), ax = golden.Column("ax");
  double max_dp = 0, max_dr = 0, max_dw = 0, max_dv = 0, max_dal = 0, max_da = 0;
  for (const std::vector<double>& g : golden.rows) {
    TimeNs t;
    double fraction;
    SplitSeconds(g[0], &t, &fraction);
    Kinematics k;
    ASSERT_TRUE(spline_->EvaluateAt(t, fraction, Derivatives::kAcceleration, &k)) << g[0];
    const Eigen::Matrix3d R_GI_golden = RowMajor(g, r00).transpose();
    max_dr = std::max(max_dr, RotationAngleBetween(k.R_GI, R_GI_golden));
    max_dr = std::max(max_dr, (k.R_GI - R_GI_golden).cwiseAbs().maxCoeff());
    max_dp = std::max(max_dp, (k.p_GI - Vec(g, px)).cwiseAbs().maxCoeff());
    max_dw = std::max(max_dw, (k.w_I - Vec(g, wx)).cwiseAbs().maxCoeff());
    max_dv = std::max(max_dv, (k.v_G - Vec(g, vx)).cwiseAbs().maxCoeff());
    max_dal = std::max(max_dal, (k.alpha_I - Vec(g, alx)).cwiseAbs().maxCoeff());
    max_da = std::max(max_da, (k.a_G - Vec(g, ax)).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(max_dp, kPositionTol);
  EXPECT_LE(max_dr, kRotationTol);
  EXPECT_LE(max_dw, kOmegaTol);
  EXPECT_LE(max_dv, kVelocityTol);
  EXPECT_LE(max_dal, kAlphaTol);
  EXPECT_LE(max_da, kAccelTol);
  std::printf("max |diff| vs golden: p %.3g m, R %.3g rad, w %.3g, v %.3g, alpha %.3g, a %.3g\n",
              max_dp, max_dr, max_dw, max_dv, max_dal, max_da);
}

TEST_F(GoldenTest, FirstFailingGoldenTimeIsOutsideTheRange) {
  TimeNs t;
  double fraction;
  SplitSeconds(299.16000309223125, &t, &fraction);
  Kinematics k;
  EXPECT_FALSE(spline_->EvaluateAt(t, fraction, Derivatives::kPose, &k));
  SplitSeconds(299.15000309223126, &t, &fraction);
  EXPECT_TRUE(spline_->EvaluateAt(t, fraction, Derivatives::kPose, &k));
  EXPECT_FALSE(trajectory_->Evaluate(trajectory_->valid_range().begin - 1, Derivatives::kPose, &k));
  EXPECT_FALSE(trajectory_->KinematicsAt(trajectory_->valid_range().end + 1).ok());
}

}  // namespace
}  // namespace visim
