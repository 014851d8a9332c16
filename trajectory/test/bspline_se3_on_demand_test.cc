// A spline from poses builds its control points chunk by chunk where it is evaluated: every
// evaluation, in any order and from any thread, must give the bits of the whole construction
// (SampleControlPoints, then the spline from all of them), and its checks the same verdicts.

#include <algorithm>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/control_points.h"
#include "trajectory/lie.h"

namespace visim {
namespace {

using ::testing::HasSubstr;

// Poses at about `rate_hz` with jittered stamps (so the mean spacing is no whole ns), turning by
// up to `max_turn_rad` a pose about random axes, and moving.
std::vector<StampedPose> RandomPoses(int count, double rate_hz, double max_turn_rad,
                                     std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const TimeNs period = SecondsToNanos(1.0 / rate_hz);
  std::vector<StampedPose> poses(count);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  TimeNs t = 1700000000123456789;  // an epoch, as recorded files have
  for (int i = 0; i < count; ++i) {
    poses[i].t = t;
    poses[i].q_GI = q;
    poses[i].p_GI = p;
    t += period + static_cast<TimeNs>(0.2 * uni(rng) * static_cast<double>(period));
    const Eigen::Vector3d axis = Eigen::Vector3d(uni(rng), uni(rng), uni(rng)).normalized();
    q = (q * ExpQuaternion(axis * (max_turn_rad * 0.5 * (1.0 + uni(rng))))).normalized();
    p += Eigen::Vector3d(uni(rng), uni(rng), uni(rng)) * 0.05;
  }
  return poses;
}

// The whole construction: every control point sampled, then the spline from them.
std::unique_ptr<BsplineSe3Trajectory> Reference(const std::vector<StampedPose>& poses,
                                                const UniformKnots& knots) {
  const absl::Span<const StampedPose> table(poses.data(), poses.size() - 1);
  auto spline = BsplineSe3Trajectory::FromControlPoints(
      knots, SampleControlPoints(table, knots, PoseInterpolation::kSE3, false), 10.0);
  EXPECT_TRUE(spline.ok()) << spline.status();
  return *std::move(spline);
}

bool SameBits(const Kinematics& a, const Kinematics& b) {
  return std::memcmp(&a, &b, sizeof(Kinematics)) == 0;
}

// Times at every chunk boundary's neighbouring knots and random times, shuffled.
std::vector<TimeNs> ProbeTimes(const BsplineSe3Trajectory& spline, std::mt19937_64& rng) {
  const TimeRange range = spline.valid_range();
  std::vector<TimeNs> times = {range.begin, range.end};
  for (int64_t k = 2; k + 2 < spline.num_control_points(); ++k) {
    if (k % 256 <= 2 || k % 256 >= 254) {
      for (TimeNs t : {spline.knots().KnotFloor(k), spline.knots().KnotCeil(k)}) {
        if (range.Contains(t)) times.push_back(t);
      }
    }
  }
  std::uniform_int_distribution<TimeNs> any(range.begin, range.end);
  for (int i = 0; i < 3000; ++i) times.push_back(any(rng));
  std::shuffle(times.begin(), times.end(), rng);
  return times;
}

TEST(BsplineSe3OnDemandTest, EvaluationsInAnyOrderGiveTheWholeConstructionsBits) {
  std::mt19937_64 rng(11);
  const std::vector<StampedPose> poses = RandomPoses(1400, 19.0, 0.3, rng);
  auto spline = BsplineSe3Trajectory::FromPoses(poses);
  ASSERT_TRUE(spline.ok()) << spline.status();
  ASSERT_NE((*spline)->knots().denominator(), 1);  // a fractional spacing
  const auto reference = Reference(poses, (*spline)->knots());
  ASSERT_EQ((*spline)->num_control_points(), reference->num_control_points());
  ASSERT_GT((*spline)->num_control_points(), 4 * 256);  // several chunks
  EXPECT_EQ((*spline)->valid_range().begin, reference->valid_range().begin);
  EXPECT_EQ((*spline)->valid_range().end, reference->valid_range().end);
  for (TimeNs t : ProbeTimes(**spline, rng)) {
    Kinematics a, b;
    ASSERT_TRUE((*spline)->Evaluate(t, Derivatives::kAcceleration, &a)) << t;
    ASSERT_TRUE(reference->Evaluate(t, Derivatives::kAcceleration, &b)) << t;
    ASSERT_TRUE(SameBits(a, b)) << "t = " << t;
  }
  // Off the ns grid: exactly at every knot near a chunk boundary (its fraction of a ns) and at
  // the last knot, on a fresh spline.
  auto at_knots = BsplineSe3Trajectory::FromPoses(poses);
  ASSERT_TRUE(at_knots.ok());
  const UniformKnots& knots = reference->knots();
  const int64_t m = reference->num_control_points();
  for (int64_t k = m - 2; k >= 2; --k) {
    if (k % 256 > 3 && k % 256 < 253 && k != m - 2) continue;
    const __int128 n = static_cast<__int128>(k) * knots.numerator();
    const double fraction =
        static_cast<double>(n % knots.denominator()) / static_cast<double>(knots.denominator());
    Kinematics a, b;
    const bool inside =
        reference->EvaluateAt(knots.KnotFloor(k), fraction, Derivatives::kAcceleration, &b);
    ASSERT_EQ((*at_knots)->EvaluateAt(knots.KnotFloor(k), fraction, Derivatives::kAcceleration, &a),
              inside)
        << k;
    if (inside) {
      ASSERT_TRUE(SameBits(a, b)) << "knot " << k;
    }
  }
  // A sorted batch across every chunk (the four-lane kernel's path), on a fresh spline.
  auto fresh = BsplineSe3Trajectory::FromPoses(poses);
  ASSERT_TRUE(fresh.ok());
  std::vector<TimeNs> sorted;
  const TimeRange range = reference->valid_range();
  for (TimeNs t = range.begin; t <= range.end; t += 2500000) sorted.push_back(t);
  std::vector<Kinematics> a(sorted.size()), b(sorted.size());
  ASSERT_TRUE((*fresh)->EvaluateSorted(sorted, Derivatives::kAcceleration, a.data()));
  ASSERT_TRUE(reference->EvaluateSorted(sorted, Derivatives::kAcceleration, b.data()));
  for (size_t i = 0; i < sorted.size(); ++i) ASSERT_TRUE(SameBits(a[i], b[i])) << sorted[i];
  // And the control points themselves.
  const std::vector<SE3d> built = (*spline)->control_points();
  const std::vector<SE3d> whole = reference->control_points();
  ASSERT_EQ(built.size(), whole.size());
  for (size_t j = 0; j < built.size(); ++j) {
    ASSERT_EQ(std::memcmp(&built[j], &whole[j], sizeof(SE3d)), 0) << j;
  }
}

TEST(BsplineSe3OnDemandTest, TwoThreadsBuildingTheSameChunksSeeTheSameBits) {
  std::mt19937_64 rng(12);
  const std::vector<StampedPose> poses = RandomPoses(1200, 19.0, 0.3, rng);
  auto spline = BsplineSe3Trajectory::FromPoses(poses);
  ASSERT_TRUE(spline.ok()) << spline.status();
  const auto reference = Reference(poses, (*spline)->knots());
  const std::vector<TimeNs> times = ProbeTimes(**spline, rng);
  std::vector<Kinematics> first(times.size()), second(times.size());
  const auto run = [&](std::vector<Kinematics>* out, bool backwards) {
    for (size_t n = 0; n < times.size(); ++n) {
      const size_t i = backwards ? times.size() - 1 - n : n;
      (*spline)->Evaluate(times[i], Derivatives::kAcceleration, &(*out)[i]);
    }
  };
  std::thread other(run, &second, true);
  run(&first, false);
  other.join();
  for (size_t i = 0; i < times.size(); ++i) {
    Kinematics expected;
    ASSERT_TRUE(reference->Evaluate(times[i], Derivatives::kAcceleration, &expected));
    ASSERT_TRUE(SameBits(first[i], expected)) << times[i];
    ASSERT_TRUE(SameBits(second[i], expected)) << times[i];
  }
}

TEST(BsplineSe3OnDemandTest, ControlPointCountIsTheWalks) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 200; ++trial) {
    const int count = 2 + static_cast<int>(rng() % 60);
    std::vector<StampedPose> poses =
        RandomPoses(count, 10.0 + static_cast<double>(rng() % 90), 0.1, rng);
    if (trial % 4 == 0) {  // exact pose spacing: knots fall on poses, the last one too
      for (int i = 0; i < count; ++i) poses[i].t = poses[0].t + static_cast<TimeNs>(i) * 50000000;
    }
    const UniformKnots knots =
        trial % 3 == 0
            ? UniformKnots::WholeNanos(poses[0].t, 20000000 + static_cast<TimeNs>(rng() % 80000000))
            : UniformKnots(poses[0].t, poses.back().t - poses[0].t, 1 + rng() % (2 * count));
    const auto sampled = SampleControlPoints(poses, knots, PoseInterpolation::kSE3, false);
    ASSERT_EQ(SampledControlPointCount(poses, knots), static_cast<int64_t>(sampled.size()))
        << "trial " << trial;
    for (size_t k = 0; k < sampled.size(); ++k) {
      const size_t a = LastPoseAtOrBefore(poses, knots, static_cast<int64_t>(k));
      const SE3d c = InterpolateControlPoint(knots, static_cast<int64_t>(k), poses[a], poses[a + 1],
                                             PoseInterpolation::kSE3);
      ASSERT_EQ(std::memcmp(&c, &sampled[k], sizeof(SE3d)), 0) << "trial " << trial << " k " << k;
    }
  }
}

// The screen proves only steps that are within the bound, so the spline's verdict (and message)
// is the whole construction's, at the largest step's bound, one ulp below it, either side of the
// screen's margin, and at steps in between.
TEST(BsplineSe3OnDemandTest, RotationStepVerdictIsTheWholeConstructions) {
  std::mt19937_64 rng(14);
  int proven = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // Poses at 100 Hz under knots of 0.05 s: five poses a knot, so control steps sum pose steps.
    const std::vector<StampedPose> poses = RandomPoses(300, 100.0, 0.12, rng);
    SplineFitOptions options;
    options.knot_spacing_s = 0.05;
    options.max_rotation_step_rad = 10.0;
    auto loose = BsplineSe3Trajectory::FromPoses(poses, options);
    ASSERT_TRUE(loose.ok()) << loose.status();
    const std::vector<SE3d> control = (*loose)->control_points();
    std::vector<double> step(control.size(), 0.0);
    for (size_t j = 1; j < control.size(); ++j) {
      step[j] = ControlRotationStep(control[j - 1], control[j]);
    }
    double largest_pose_step = 0.0;
    for (size_t i = 1; i < poses.size(); ++i) {
      largest_pose_step =
          std::max(largest_pose_step, RotationAngleBetween(poses[i - 1].q_GI.toRotationMatrix(),
                                                           poses[i].q_GI.toRotationMatrix()));
    }
    const double largest = *std::max_element(step.begin(), step.end());
    std::vector<double> bounds = {largest, std::nextafter(largest, 0.0), largest + 0.9e-6,
                                  largest + 1.1e-6};
    for (int b = 0; b < 3; ++b) bounds.push_back(step[1 + rng() % (step.size() - 1)]);
    for (double bound : bounds) {
      if (bound <= largest_pose_step) continue;  // the pose check would decide, not this one
      SplineFitOptions checked = options;
      checked.max_rotation_step_rad = bound;
      const absl::Status whole =
          CheckControlRotationSteps(control, (*loose)->knots(), bound, "", poses);
      auto spline = BsplineSe3Trajectory::FromPoses(poses, checked);
      ASSERT_EQ(spline.ok(), whole.ok()) << "bound " << bound;
      if (!whole.ok()) {
        EXPECT_EQ(spline.status().message(), whole.message());
      }
    }
    const absl::Span<const StampedPose> table(poses.data(), poses.size() - 1);
    ControlStepScreen at_largest(table, (*loose)->knots(), largest);
    ControlStepScreen loosely(table, (*loose)->knots(), 2.0);
    for (size_t j = 1; j < control.size(); ++j) {
      const bool within = at_largest.ProvenWithin(static_cast<int64_t>(j));
      EXPECT_TRUE(!within || step[j] <= largest) << j;
      proven += within;
      // Five pose steps of at most 0.12 rad each: every step is proven within 2 rad.
      EXPECT_TRUE(loosely.ProvenWithin(static_cast<int64_t>(j))) << j;
    }
  }
  EXPECT_GT(proven, 0);
}

TEST(BsplineSe3OnDemandTest, ShapingWindowIsTheDefaultsFromAllControlPoses) {
  std::mt19937_64 rng(15);
  const std::vector<StampedPose> poses = RandomPoses(900, 20.0, 0.2, rng);
  auto spline = BsplineSe3Trajectory::FromPoses(poses);
  ASSERT_TRUE(spline.ok()) << spline.status();
  const TimeRange valid = (*spline)->valid_range();
  const TimeNs length = valid.end - valid.begin;
  const std::vector<TimeRange> ranges = {valid,
                                         {valid.begin, valid.begin + length / 10},
                                         {valid.begin + length / 3, valid.end},
                                         {valid.begin + length / 2, valid.begin + length / 2},
                                         {valid.begin - 1000, valid.end + 1000}};
  for (const TimeRange& range : ranges) {
    const Trajectory::ControlPoseWindow built = (*spline)->ControlPosesShaping(range);
    const Trajectory::ControlPoseWindow all = (*spline)->Trajectory::ControlPosesShaping(range);
    EXPECT_EQ(built.first, all.first);
    EXPECT_EQ(built.total, all.total);
    ASSERT_EQ(built.poses.size(), all.poses.size());
    for (size_t j = 0; j < all.poses.size(); ++j) {
      EXPECT_EQ(built.poses[j].t, all.poses[j].t);
      EXPECT_EQ(built.poses[j].q_GI.coeffs(), all.poses[j].q_GI.coeffs());
      EXPECT_EQ(built.poses[j].p_GI, all.poses[j].p_GI);
    }
  }
}

// A least-squares fit at a chosen spacing starts from control points built on demand and replaces
// them all: the fitted spline evaluates as one built whole from its control points.
TEST(BsplineSe3OnDemandTest, LeastSquaresFitReplacesTheChunksBuiltOnDemand) {
  std::mt19937_64 rng(17);
  const std::vector<StampedPose> poses = RandomPoses(700, 50.0, 0.05, rng);
  SplineFitOptions options;
  options.fit = SplineFit::kLeastSquares;
  options.knot_spacing_s = 0.06;
  options.max_iterations = 2;
  auto fitted = BsplineSe3Trajectory::FromPoses(poses, options);
  ASSERT_TRUE(fitted.ok()) << fitted.status();
  ASSERT_TRUE((*fitted)->fit_report().has_value());
  auto whole = BsplineSe3Trajectory::FromControlPoints((*fitted)->knots(),
                                                       (*fitted)->control_points(), 10.0);
  ASSERT_TRUE(whole.ok()) << whole.status();
  for (TimeNs t : ProbeTimes(**fitted, rng)) {
    Kinematics a, b;
    ASSERT_TRUE((*fitted)->Evaluate(t, Derivatives::kAcceleration, &a));
    ASSERT_TRUE((*whole)->Evaluate(t, Derivatives::kAcceleration, &b));
    ASSERT_TRUE(SameBits(a, b)) << t;
  }
}

TEST(BsplineSe3OnDemandTest, PosesOutOfOrderAreAnError) {
  std::mt19937_64 rng(16);
  std::vector<StampedPose> poses = RandomPoses(40, 20.0, 0.1, rng);
  std::swap(poses[20].t, poses[21].t);
  auto spline = BsplineSe3Trajectory::FromPoses(poses);
  ASSERT_FALSE(spline.ok());
  EXPECT_THAT(spline.status().message(), HasSubstr("pose 21"));
  EXPECT_THAT(spline.status().message(), HasSubstr("times must increase"));
  poses[21].t = poses[20].t;
  EXPECT_FALSE(BsplineSe3Trajectory::FromPoses(poses).ok());
}

}  // namespace
}  // namespace visim
