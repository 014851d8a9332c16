#include "trajectory/feasibility.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "trajectory/bspline_se3.h"

namespace visim {
namespace {

using ::testing::HasSubstr;

constexpr char kCorridor[] = "trajectory/testdata/tum_corridor1_t0ns_qnorm.txt";

TEST(FeasibilityTest, ReportsTheCorridorSpline) {
  auto traj = Registry<Trajectory>::Get().Create({{"type", "bspline_se3"}, {"file", kCorridor}});
  ASSERT_TRUE(traj.ok()) << traj.status();
  const FeasibilityReport report = AnalyzeFeasibility(**traj);
  EXPECT_TRUE(report.ok());
  // 5983 - 2 knot spacings of 0.0500015 s, the ends rounded inwards to whole ns.
  EXPECT_NEAR(report.duration_s, 5981 * 0.050001546115622388, 2e-9);
  // The raw samples' path length is 298.2 m; the smoothing spline's is a bit shorter.
  EXPECT_GT(report.path_length_m, 280.0);
  EXPECT_LT(report.path_length_m, 298.3);
  // The golden data's largest values: |w| components up to 4.16 rad/s, a up to 10.5 m/s^2.
  EXPECT_GT(report.max_angular_rate_rad_s, 4.0);
  EXPECT_LT(report.max_angular_rate_rad_s, 7.3);
  EXPECT_GT(report.max_acceleration_m_s2, 10.0);
  EXPECT_LT(report.max_acceleration_m_s2, 18.2);
  EXPECT_EQ(report.control_point_count, 5985u);
  EXPECT_GT(report.max_control_point_rotation_rad, 0.0);
  EXPECT_LT(report.max_control_point_rotation_rad, 0.5);
  ASSERT_TRUE(report.fit.has_value());
  EXPECT_GT(report.fit->residual_count, 5900u);
  EXPECT_GT(report.fit->rmse_position_m, 0.0);
  EXPECT_LE(report.fit->rmse_position_m, report.fit->max_position_m);
  EXPECT_LT(report.fit->max_position_m, 0.05);
  EXPECT_LT(report.fit->max_rotation_rad, 0.1);
  const nlohmann::json j = report.ToJson();
  EXPECT_EQ(j["control_point_count"], 5985);
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_TRUE(j.contains("fit"));
  EXPECT_TRUE(j["fit"].contains("rmse_rotation_rad"));
}

// A trajectory whose control points turn by 0.95 pi (a model that does not reject it itself).
class WrongWayTrajectory : public Trajectory {
 public:
  TimeRange valid_range() const override { return {0, 1000000000}; }
  bool Evaluate(TimeNs t, Derivatives, Kinematics* k) const override {
    if (!valid_range().Contains(t)) return false;
    // 100 m/s^2: an implausible acceleration.
    const double s = t * 1e-9;
    k->p_GI = Eigen::Vector3d(50.0 * s * s, 0, 0);
    k->v_G = Eigen::Vector3d(100.0 * s, 0, 0);
    k->a_G = Eigen::Vector3d(100.0, 0, 0);
    return true;
  }
  std::vector<StampedPose> ControlPoses() const override {
    std::vector<StampedPose> c(3);
    c[2].q_GI = Eigen::Quaterniond(Eigen::AngleAxisd(0.95 * M_PI, Eigen::Vector3d::UnitZ()));
    return c;
  }
};

TEST(FeasibilityTest, LargeControlPointRotationIsAnErrorAndHighAccelerationAWarning) {
  const FeasibilityReport report = AnalyzeFeasibility(WrongWayTrajectory());
  EXPECT_FALSE(report.ok());
  ASSERT_EQ(report.errors.size(), 1u);
  EXPECT_THAT(report.errors[0], HasSubstr("control points: "));
  EXPECT_THAT(report.errors[0], HasSubstr("(pose 1, 0.000000 s earlier) is 171.0 deg"));
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_THAT(report.warnings[0], HasSubstr("implausible acceleration 100.0 m/s^2"));
  EXPECT_NEAR(report.path_length_m, 50.0, 1e-9);
  EXPECT_NEAR(report.max_control_point_rotation_rad, 0.95 * M_PI, 1e-12);
  EXPECT_FALSE(report.fit.has_value());
  EXPECT_FALSE(report.ToJson()["ok"].get<bool>());
}

// Control points one second apart, a turn of 0.95 pi between those at 8 and 9 s (by default), and
// source poses
// every 0.5 s: the report's checks and fit see only what shapes the span it is given.
class TurnLateTrajectory : public Trajectory {
 public:
  TurnLateTrajectory() {
    for (int i = 0; i <= 10; ++i) {
      StampedPose c;
      c.t = i * kSecond;
      control_.push_back(c);
    }
    TurnFrom(9);
    for (int i = 0; i <= 20; ++i) {
      StampedPose p;
      p.t = i * kSecond / 2;
      p.p_GI = Eigen::Vector3d(0.5 * i, 0, 0);
      source_.push_back(p);
    }
  }
  TimeRange valid_range() const override { return {0, 10 * kSecond}; }
  bool Evaluate(TimeNs t, Derivatives, Kinematics* k) const override {
    if (!valid_range().Contains(t)) return false;
    k->p_GI = Eigen::Vector3d(t * 1e-9, 0, 0);  // 1 m/s along x, the source poses' path
    k->v_G = Eigen::Vector3d(1.0, 0, 0);
    k->a_G.setZero();
    return true;
  }
  // Control points `first` on are turned by 0.95 pi; the others are not.
  void TurnFrom(int first) {
    for (int i = 0; i <= 10; ++i) {
      control_[i].q_GI =
          i >= first ? Eigen::Quaterniond(Eigen::AngleAxisd(0.95 * M_PI, Eigen::Vector3d::UnitZ()))
                     : Eigen::Quaterniond::Identity();
    }
  }
  std::vector<StampedPose> ControlPoses() const override { return control_; }
  absl::Span<const StampedPose> SourcePoses() const override { return source_; }

 private:
  static constexpr TimeNs kSecond = 1000000000;
  std::vector<StampedPose> control_, source_;
};

TEST(FeasibilityTest, ReportsOnlyTheSpanItIsGiven) {
  const TurnLateTrajectory trajectory;
  FeasibilityOptions early;
  early.range = TimeRange{0, 4000000000};
  const FeasibilityReport first = AnalyzeFeasibility(trajectory, early);
  EXPECT_TRUE(first.ok()) << first.errors[0];
  EXPECT_EQ(first.control_point_count, 11u);
  EXPECT_EQ(first.max_control_point_rotation_rad, 0.0);
  ASSERT_TRUE(first.fit.has_value());
  EXPECT_EQ(first.fit->residual_count, 9u);  // the poses at 0, 0.5, ..., 4 s
  EXPECT_NEAR(first.fit->max_position_m, 0.0, 1e-12);

  // The control points of the last segments turn: an error naming them by their whole-list index.
  FeasibilityOptions late;
  late.range = TimeRange{7000000000, 10000000000};
  const FeasibilityReport last = AnalyzeFeasibility(trajectory, late);
  ASSERT_EQ(last.errors.size(), 1u);
  EXPECT_THAT(last.errors[0], HasSubstr("control points: "));
  EXPECT_THAT(last.errors[0], HasSubstr("(pose 8, 1.000000 s earlier) is 171.0 deg"));
  EXPECT_NEAR(last.max_control_point_rotation_rad, 0.95 * M_PI, 1e-12);
  EXPECT_EQ(last.fit->residual_count, 7u);  // 7, 7.5, ..., 10 s

  // Exactly the control points that shape the span: a turn at the first step (between control
  // points 0 and 1) is outside a span that starts in the segment from knot 2, whose first control
  // point is 1; one more step in is inside it.
  for (const int turned : {1, 2}) {
    TurnLateTrajectory early_turn;
    early_turn.TurnFrom(turned);
    FeasibilityOptions from_knot_2;
    from_knot_2.range = TimeRange{2000000000, 5000000000};
    const FeasibilityReport r = AnalyzeFeasibility(early_turn, from_knot_2);
    EXPECT_EQ(r.ok(), turned == 1) << turned;
  }

  // The whole range sees the turn too, and every pose.
  const FeasibilityReport whole = AnalyzeFeasibility(trajectory);
  EXPECT_FALSE(whole.ok());
  EXPECT_EQ(whole.fit->residual_count, 21u);
}

}  // namespace
}  // namespace visim
