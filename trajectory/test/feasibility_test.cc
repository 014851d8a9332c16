#include "trajectory/feasibility.h"

#include <cmath>
#include <string>
#include <vector>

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

// Creeping along x at 0.0123 m/s.
class CreepingTrajectory : public Trajectory {
 public:
  TimeRange valid_range() const override { return {0, 1000000000}; }
  bool Evaluate(TimeNs t, Derivatives, Kinematics* k) const override {
    if (!valid_range().Contains(t)) return false;
    k->p_GI = Eigen::Vector3d(0.0123 * t * 1e-9, 0, 0);
    k->v_G = Eigen::Vector3d(0.0123, 0, 0);
    k->a_G = Eigen::Vector3d::Zero();
    return true;
  }
};

// A small limit is printed as configured and the peak with the decimals that show it above
// (they read "0.0 m/s (limit 0.0" with one decimal each).
TEST(FeasibilityTest, ASmallLimitAndThePeakOverItArePrintedReadably) {
  FeasibilityOptions options;
  options.limits.max_speed_m_s = 0.01;
  const FeasibilityReport report = AnalyzeFeasibility(CreepingTrajectory(), options);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_THAT(report.warnings[0], HasSubstr("implausible speed 0.012 m/s at t = "));
  EXPECT_THAT(report.warnings[0], HasSubstr("(limit 0.01; "));
  options.limits.max_speed_m_s = 0.012;
  const FeasibilityReport closer = AnalyzeFeasibility(CreepingTrajectory(), options);
  ASSERT_EQ(closer.warnings.size(), 1u);
  EXPECT_THAT(closer.warnings[0], HasSubstr("implausible speed 0.0123 m/s at t = "));
  EXPECT_THAT(closer.warnings[0], HasSubstr("(limit 0.012; "));
}

// A spline built with a raised rotation bound (max_rotation_step_deg) is checked against that
// bound, not the default 120 degrees: 150 degree steps between poses 0.05 s apart pass.
TEST(FeasibilityTest, ASplinesOwnRotationBoundIsTheOneChecked) {
  std::vector<StampedPose> poses(40);
  for (size_t i = 0; i < poses.size(); ++i) {
    poses[i].t = static_cast<TimeNs>(i) * 50000000;
    poses[i].p_GI = Eigen::Vector3d(0.05 * i, 0.0, 1.0);
    poses[i].q_GI =
        Eigen::Quaterniond(Eigen::AngleAxisd(i * 150.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  }
  SplineFitOptions options;
  options.max_rotation_step_rad = 160.0 * M_PI / 180.0;
  auto spline = BsplineSe3Trajectory::FromPoses(poses, options);
  ASSERT_TRUE(spline.ok()) << spline.status();
  EXPECT_EQ((*spline)->ControlRotationBoundRad(), options.max_rotation_step_rad);
  const FeasibilityReport report = AnalyzeFeasibility(**spline);
  EXPECT_TRUE(report.ok()) << (report.errors.empty() ? "" : report.errors[0]);
  EXPECT_GT(report.max_control_point_rotation_rad, 140.0 * M_PI / 180.0);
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

// Kinematics the way a simulation's IMU stream offers them: at first + k * period up to the span's
// end, in batches of `batch` (with a last, shorter one).
void OfferImuStream(const Trajectory& trajectory, TimeNs first, TimeNs period, TimeNs end,
                    size_t batch, FeasibilitySampler* sampler) {
  std::vector<TimeNs> times;
  for (TimeNs t = first; t <= end; t += period) times.push_back(t);
  std::vector<Kinematics> kinematics(times.size());
  for (size_t begin = 0; begin < times.size(); begin += batch) {
    const size_t n = std::min(batch, times.size() - begin);
    const absl::Span<const TimeNs> block(times.data() + begin, n);
    ASSERT_TRUE(trajectory.EvaluateSorted(block, Derivatives::kAcceleration, &kinematics[begin]));
    sampler->Observe(block, &kinematics[begin]);
  }
}

// The report from kinematics a stream offers is AnalyzeFeasibility's, to the bit, however the
// stream's times meet the sampling grid: 400 and 1000 Hz hit every sampling time, 300 Hz and a
// stream starting off the grid hit few or none (those are evaluated by the sampler), and the
// stream's batches cut the grid's blocks anywhere.
TEST(FeasibilityTest, SamplerFedByAStreamReportsWhatAnalyzeFeasibilityDoes) {
  auto traj = Registry<Trajectory>::Get().Create({{"type", "bspline_se3"}, {"file", kCorridor}});
  ASSERT_TRUE(traj.ok()) << traj.status();
  const TimeRange valid = (*traj)->valid_range();
  FeasibilityOptions options;
  // A span starting off the knots and the 5 ms grid, and a limit the corridor exceeds, so that
  // samples_over and first_over_t are compared too.
  options.range = TimeRange{valid.begin + 1234567, valid.begin + 40 * 1000000000LL + 891};
  options.limits.max_angular_rate_rad_s = 1.0;
  const std::string expected = AnalyzeFeasibility(**traj, options).ToJson().dump();
  ASSERT_THAT(expected, HasSubstr("\"samples_over\""));
  struct Stream {
    TimeNs lead, period;
    size_t batch;
  };
  for (const Stream& s : {Stream{2500000, 2500000, 64}, Stream{1000000, 1000000, 7},
                          Stream{3333333, 3333333, 64}, Stream{1250000, 2500000, 64},
                          Stream{5000000, 5000000, 1}, Stream{2500000, 2500000, 1000000}}) {
    FeasibilitySampler sampler(**traj, options);
    OfferImuStream(**traj, options.range->begin + s.lead, s.period, options.range->end, s.batch,
                   &sampler);
    EXPECT_EQ(std::move(sampler).Finish().ToJson().dump(), expected)
        << "lead " << s.lead << " period " << s.period << " batch " << s.batch;
  }
  // Offered nothing, it evaluates everything itself.
  EXPECT_EQ(FeasibilitySampler(**traj, options).Finish().ToJson().dump(), expected);
}

// A trajectory that fails to evaluate at one time inside its range, and gives NaN at another.
class HoleTrajectory : public Trajectory {
 public:
  static constexpr TimeNs kFails = 300000000, kNan = 600000000;
  explicit HoleTrajectory(TimeNs hole) : hole_(hole) {}
  TimeRange valid_range() const override { return {0, 1000000000}; }
  bool Evaluate(TimeNs t, Derivatives, Kinematics* k) const override {
    if (!valid_range().Contains(t) || (hole_ == kFails && t == kFails)) return false;
    *k = Kinematics();
    k->p_GI = Eigen::Vector3d(t * 1e-9, 0, 0);
    k->v_G = Eigen::Vector3d(1.0, 0, 0);
    if (hole_ == kNan && t == kNan) k->a_G.x() = std::nan("");
    return true;
  }
  std::vector<StampedPose> ControlPoses() const override { return {}; }

 private:
  TimeNs hole_;
};

// The errors are the same too, and sampling stops at them, whether the bad time was offered or
// evaluated by the sampler.
TEST(FeasibilitySampler, StopsAtTheSameErrorAsAnalyzeFeasibility) {
  for (const TimeNs hole : {HoleTrajectory::kFails, HoleTrajectory::kNan}) {
    const HoleTrajectory trajectory(hole);
    const FeasibilityReport expected = AnalyzeFeasibility(trajectory);
    ASSERT_EQ(expected.errors.size(), 1u);
    EXPECT_THAT(expected.errors[0], HasSubstr(hole == HoleTrajectory::kFails
                                                  ? "evaluation failed at t = 300000000 ns"
                                                  : "non-finite kinematics at t = 0.600000000 s"));
    for (const TimeNs period : {2500000, 3000000}) {
      FeasibilitySampler sampler(trajectory, {});
      std::vector<TimeNs> times;
      std::vector<Kinematics> kinematics;
      for (TimeNs t = period; t <= 1000000000; t += period) {
        Kinematics k;
        // A stream that cannot evaluate a time does not offer it.
        if (!trajectory.Evaluate(t, Derivatives::kAcceleration, &k)) continue;
        times.push_back(t);
        kinematics.push_back(k);
      }
      sampler.Observe(times, kinematics.data());
      const FeasibilityReport report = std::move(sampler).Finish();
      EXPECT_EQ(report.ToJson().dump(), expected.ToJson().dump()) << hole << " " << period;
      EXPECT_EQ(report.samples, expected.samples);
    }
  }
}

}  // namespace
}  // namespace visim
