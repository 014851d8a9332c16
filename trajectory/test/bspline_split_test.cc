// The split SO(3) x R^3 spline of orders 4 to 6: basis, derivatives, linear precision (which
// checks the knot placement of odd orders), continuity and agreement with the SE(3) spline where
// the two must coincide.

#include "trajectory/bspline_split.h"

#include <cmath>
#include <random>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/pose_file.h"
#include "trajectory/spline_basis.h"
#include "trajectory/test/spline_test_util.h"

namespace visim {
namespace {

constexpr char kCorridor[] = "trajectory/testdata/tum_corridor1_t0ns_qnorm.txt";

template <int K>
void ExpectBasisIsPartitionOfUnity() {
  using B = SplineBasis<K>;
  for (double u = 0.0; u <= 1.0; u += 0.125) {
    typename B::Vector w, dw, ddw, c;
    B::Evaluate(B::Blending(), u, &w, &dw, &ddw);
    B::Evaluate(B::Cumulative(), u, &c, nullptr, nullptr);
    EXPECT_NEAR(w.sum(), 1.0, 1e-15) << K;
    EXPECT_NEAR(dw.sum(), 0.0, 1e-14) << K;
    EXPECT_NEAR(ddw.sum(), 0.0, 1e-13) << K;
    EXPECT_NEAR(c[0], 1.0, 1e-15) << K;
    EXPECT_GE(w.minCoeff(), -1e-16) << K;
    // Linear precision: sum_j j B_j(u) = u + (K - 2) / 2 with control j at its Greville time.
    double first_moment = 0.0;
    for (int j = 0; j < K; ++j) first_moment += j * w[j];
    EXPECT_NEAR(first_moment, u + (K - 2) / 2.0, 1e-14) << K;
  }
}

TEST(SplineBasisTest, PartitionOfUnityAndLinearPrecision) {
  ExpectBasisIsPartitionOfUnity<4>();
  ExpectBasisIsPartitionOfUnity<5>();
  ExpectBasisIsPartitionOfUnity<6>();
}

TEST(SplineBasisTest, CubicCumulativeBasisIsOpenVinsBasis) {
  using B = SplineBasis<4>;
  for (double u = 0.0; u <= 1.0; u += 0.1) {
    B::Vector c;
    B::Evaluate(B::Cumulative(), u, &c, nullptr, nullptr);
    EXPECT_NEAR(c[1], (5 + 3 * u - 3 * u * u + u * u * u) / 6, 1e-15);
    EXPECT_NEAR(c[2], (1 + 3 * u + 3 * u * u - 2 * u * u * u) / 6, 1e-15);
    EXPECT_NEAR(c[3], u * u * u / 6, 1e-15);
  }
}

std::unique_ptr<BsplineSplitTrajectory> CorridorSplit(int order) {
  auto poses = ReadTumPoseFile(kCorridor);
  EXPECT_TRUE(poses.ok());
  auto spline = BsplineSplitTrajectory::FromPoses(*poses, order);
  EXPECT_TRUE(spline.ok()) << spline.status();
  return *std::move(spline);
}

class SplitOrderTest : public ::testing::TestWithParam<int> {};

TEST_P(SplitOrderTest, DerivativesMatchFiniteDifferences) {
  auto spline = CorridorSplit(GetParam());
  EXPECT_EQ(spline->order(), GetParam());
  const auto eval = [&](TimeNs t, double, Kinematics* k) {
    return spline->Evaluate(t, Derivatives::kAcceleration, k);
  };
  testing::DerivativeErrors e;
  std::mt19937_64 rng(31);
  std::uniform_int_distribution<TimeNs> pick(spline->valid_range().begin + 30000,
                                             spline->valid_range().end - 30000);
  for (int s = 0; s < 400; ++s)
    testing::AccumulateDerivativeErrors(eval, pick(rng), 0.0, 1e4, false, &e);
  EXPECT_LE(e.w, 1e-7 * std::max(1.0, e.max_w));
  EXPECT_LE(e.v, 1e-7 * std::max(1.0, e.max_v));
  EXPECT_LE(e.alpha, 1e-6 * std::max(1.0, e.max_alpha));
  EXPECT_LE(e.a, 1e-6 * std::max(1.0, e.max_a));
}

// Poses moving at constant velocity and constant rate about a fixed axis are reproduced exactly
// by every order: the control points sit at their Greville times, also for the odd order whose
// knots lie half-way between them.
TEST_P(SplitOrderTest, ReproducesConstantVelocityAndRateExactly) {
  const Eigen::Vector3d velocity(0.7, -0.3, 0.2), rate(0.2, 0.5, -0.4);
  const Eigen::Vector3d p0(1.0, 2.0, 3.0);
  std::vector<StampedPose> poses;
  const TimeNs t0 = 1700000000LL * kNanosPerSecond;
  for (int i = 0; i <= 200; ++i) {
    StampedPose p;
    p.t = t0 + i * 33333333LL;
    const double tau = (p.t - t0) * 1e-9;
    p.p_GI = p0 + velocity * tau;
    p.q_GI = ExpQuaternion(rate * tau);
    poses.push_back(p);
  }
  auto spline = BsplineSplitTrajectory::FromPoses(poses, GetParam(), 0.1);
  ASSERT_TRUE(spline.ok()) << spline.status();
  for (TimeNs t = (*spline)->valid_range().begin; t <= (*spline)->valid_range().end;
       t += 12345678) {
    Kinematics k;
    ASSERT_TRUE((*spline)->Evaluate(t, Derivatives::kAcceleration, &k));
    const double tau = (t - t0) * 1e-9;
    EXPECT_LE((k.p_GI - p0 - velocity * tau).norm(), 1e-12 * 10) << t;
    EXPECT_LE(RotationAngleBetween(k.R_GI, ExpSO3(rate * tau)), 1e-12 * 10) << t;
    EXPECT_LE((k.v_G - velocity).norm(), 1e-12 * 10) << t;
    EXPECT_LE((k.w_I - rate).norm(), 1e-12 * 10) << t;
    EXPECT_LE(k.a_G.norm(), 1e-10) << t;
    EXPECT_LE(k.alpha_I.norm(), 1e-10) << t;
  }
}

// Pose, velocity and acceleration agree 1e-3 ns either side of every knot to 1e-9 of the largest
// value (orders 5 and 6 are smoother still).
TEST_P(SplitOrderTest, C2ContinuousAcrossEveryKnot) {
  const int K = GetParam();
  auto spline = CorridorSplit(K);
  const UniformKnots& knots = spline->knots();
  const auto eval = [&](TimeNs t, double fraction, Kinematics* k) {
    return spline->EvaluateAt(t, fraction, Derivatives::kAcceleration, k);
  };
  testing::KnotJumps jumps;
  const int64_t m = static_cast<int64_t>(spline->control_points().size());
  for (int64_t s = K; s < m - 1; ++s) {
    // Knot s is at origin + (2 s - K) / 2 spacings.
    const __int128 n = static_cast<__int128>(2 * s - K) * knots.numerator();
    const __int128 d = 2 * static_cast<__int128>(knots.denominator());
    const TimeNs t = knots.origin() + static_cast<TimeNs>(n / d);
    const double fraction = static_cast<double>(n % d) / static_cast<double>(d);
    const Kinematics l = testing::At(eval, t, fraction, -1e-3);
    const Kinematics r = testing::At(eval, t, fraction, 1e-3);
    jumps.Add(l, r);
  }
  jumps.ExpectContinuous(1e-9);
}

INSTANTIATE_TEST_SUITE_P(Orders, SplitOrderTest, ::testing::Values(4, 5, 6));

// Order 4 with identity rotations is the R^3 cubic spline, and with zero translation the SO(3)
// cumulative spline: in both cases the coupled SE(3) spline coincides with it.
TEST(BsplineSplitTest, CubicMatchesSe3SplineForPureTranslationAndPureRotation) {
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (bool rotation : {false, true}) {
    std::vector<SE3d> control(1);
    for (int j = 1; j < 12; ++j) {
      SE3d next = control.back();
      if (rotation) {
        next.R = next.R * ExpSO3(Eigen::Vector3d(uni(rng), uni(rng), uni(rng)));
      } else {
        next.p += Eigen::Vector3d(uni(rng), uni(rng), uni(rng));
      }
      control.push_back(next);
    }
    const UniformKnots knots(5, 100000001, 3);
    auto split = BsplineSplitTrajectory::FromControlPoints(4, knots, control);
    auto se3 = BsplineSe3Trajectory::FromControlPoints(knots, control);
    ASSERT_TRUE(split.ok() && se3.ok());
    for (TimeNs t = (*se3)->valid_range().begin; t <= (*se3)->valid_range().end; t += 3333337) {
      Kinematics a, b;
      ASSERT_TRUE((*split)->Evaluate(t, Derivatives::kAcceleration, &a));
      ASSERT_TRUE((*se3)->Evaluate(t, Derivatives::kAcceleration, &b));
      EXPECT_LE((a.p_GI - b.p_GI).norm(), 1e-12 * 10);
      EXPECT_LE((a.R_GI - b.R_GI).norm(), 1e-12 * 10);
      EXPECT_LE((a.v_G - b.v_G).norm(), 1e-12 * 100);
      EXPECT_LE((a.w_I - b.w_I).norm(), 1e-12 * 100);
      EXPECT_LE((a.a_G - b.a_G).norm(), 1e-12 * 1000);
      EXPECT_LE((a.alpha_I - b.alpha_I).norm(), 1e-12 * 1000);
    }
  }
}

TEST(BsplineSplitTest, RejectsBadOrderAndLargeRotation) {
  std::vector<SE3d> control(8);
  EXPECT_FALSE(
      BsplineSplitTrajectory::FromControlPoints(3, UniformKnots::WholeNanos(0, 1000), control)
          .ok());
  EXPECT_FALSE(
      BsplineSplitTrajectory::FromControlPoints(7, UniformKnots::WholeNanos(0, 1000), control)
          .ok());
  control[5].R = ExpSO3(Eigen::Vector3d(0.95 * M_PI, 0, 0));
  auto spline =
      BsplineSplitTrajectory::FromControlPoints(5, UniformKnots::WholeNanos(0, 1000), control);
  ASSERT_FALSE(spline.ok());
  EXPECT_THAT(std::string(spline.status().message()),
              ::testing::HasSubstr("171.0 deg, above the 120 deg bound"));
  auto from_json = Registry<Trajectory>::Get().Create(
      {{"type", "bspline_split"}, {"file", kCorridor}, {"order", 7}}, "trajectory");
  ASSERT_FALSE(from_json.ok());
  EXPECT_THAT(std::string(from_json.status().message()), ::testing::HasSubstr("trajectory.order"));
}

TEST(BsplineSplitTest, BuildsFromJson) {
  auto traj = Registry<Trajectory>::Get().Create(
      {{"type", "bspline_split"}, {"file", kCorridor}, {"order", 5}, {"knot_spacing_s", 0.1}});
  ASSERT_TRUE(traj.ok()) << traj.status();
  EXPECT_EQ(dynamic_cast<BsplineSplitTrajectory*>(traj->get())->order(), 5);
  EXPECT_EQ((*traj)->SourcePoses().size(), 5986u);
}

}  // namespace
}  // namespace visim
