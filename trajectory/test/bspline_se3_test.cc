// Properties of the cumulative cubic SE(3) spline: derivatives, the numerical-stability cases,
// exact time handling and the least-squares construction.

#include "trajectory/bspline_se3.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "trajectory/feasibility.h"
#include "trajectory/pose_file.h"
#include "trajectory/test/spline_test_util.h"

namespace visim {
namespace {

using ::testing::HasSubstr;

constexpr char kCorridor[] = "trajectory/testdata/tum_corridor1_t0ns_qnorm.txt";

std::unique_ptr<BsplineSe3Trajectory> Corridor(const SplineFitOptions& options = {}) {
  auto poses = ReadTumPoseFile(kCorridor);
  EXPECT_TRUE(poses.ok()) << poses.status();
  auto spline = BsplineSe3Trajectory::FromPoses(*poses, options);
  EXPECT_TRUE(spline.ok()) << spline.status();
  return *std::move(spline);
}

// Random control points with rotation steps up to ~1.2 rad and 0.5 m (fast motion, far from the
// small-angle branches).
std::vector<SE3d> RandomControlPoints(int count, std::mt19937_64& rng, double max_angle = 1.2) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<SE3d> control(1);
  for (int j = 1; j < count; ++j) {
    Vector6d xi;
    xi << uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng);
    xi.head<3>() *= max_angle / std::sqrt(3.0);
    xi.tail<3>() *= 0.5;
    control.push_back(control.back() * ExpSE3(xi));
  }
  return control;
}

auto Evaluator(const BsplineSe3Trajectory& spline) {
  return [&spline](TimeNs t, double fraction, Kinematics* k) {
    return spline.EvaluateAt(t, fraction, Derivatives::kAcceleration, k);
  };
}

void ExpectDerivativesMatchFiniteDifferences(const BsplineSe3Trajectory& spline, int samples,
                                             std::mt19937_64& rng) {
  testing::DerivativeErrors e;
  const TimeRange r = spline.valid_range();
  const double h_ns = 1e4;  // 10 us
  std::uniform_int_distribution<TimeNs> pick(r.begin + 30000, r.end - 30000);
  for (int s = 0; s < samples; ++s) {
    testing::AccumulateDerivativeErrors(Evaluator(spline), pick(rng), 0.0, h_ns, false, &e);
  }
  // Right at knots (not whole ns: the knot's fraction is passed exactly).
  const UniformKnots& knots = spline.knots();
  for (int64_t k = 3; k + 3 < spline.num_control_points(); k += 7) {
    const __int128 n = static_cast<__int128>(k) * knots.numerator();
    const double fraction =
        static_cast<double>(n % knots.denominator()) / static_cast<double>(knots.denominator());
    testing::AccumulateDerivativeErrors(Evaluator(spline), knots.KnotFloor(k), fraction, h_ns, true,
                                        &e);
  }
  // Second-order differences with a 10 us step: relative errors ~1e-8; a wrong term is O(1).
  EXPECT_LE(e.w, 1e-7 * std::max(1.0, e.max_w)) << e.max_w;
  EXPECT_LE(e.v, 1e-7 * std::max(1.0, e.max_v)) << e.max_v;
  EXPECT_LE(e.alpha, 1e-6 * std::max(1.0, e.max_alpha)) << e.max_alpha;
  EXPECT_LE(e.a, 1e-6 * std::max(1.0, e.max_a)) << e.max_a;
}

TEST(BsplineSe3Test, DerivativesMatchFiniteDifferencesOnCorridor) {
  std::mt19937_64 rng(11);
  ExpectDerivativesMatchFiniteDifferences(*Corridor(), 400, rng);
}

TEST(BsplineSe3Test, DerivativesMatchFiniteDifferencesOnFastRandomMotion) {
  std::mt19937_64 rng(12);
  auto spline = BsplineSe3Trajectory::FromControlPoints(UniformKnots::WholeNanos(1000, 100000000),
                                                        RandomControlPoints(40, rng));
  ASSERT_TRUE(spline.ok()) << spline.status();
  ExpectDerivativesMatchFiniteDifferences(**spline, 400, rng);
}

// Equal increments W between all knots: exp(b0 W) exp(b1 W) exp(b2 W) = exp((1 + u) W), so the
// body twist is exactly W / dt and the angular acceleration is zero.
TEST(BsplineSe3Test, ConstantTwistGivesConstantRateAndZeroAngularAcceleration) {
  Vector6d xi;
  xi << 0.3, -0.2, 0.5, 0.4, 0.1, -0.05;
  std::vector<SE3d> control(1,
                            SE3d(ExpSO3(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(1, 2, 3)));
  for (int j = 1; j < 12; ++j) control.push_back(control.back() * ExpSE3(xi));
  const TimeNs dt = 50000000;
  auto spline = BsplineSe3Trajectory::FromControlPoints(UniformKnots::WholeNanos(0, dt), control);
  ASSERT_TRUE(spline.ok());
  const Eigen::Vector3d w_expected = xi.head<3>() / 0.05;
  const Eigen::Vector3d nu = xi.tail<3>() / 0.05;  // body velocity
  for (TimeNs t = (*spline)->valid_range().begin; t <= (*spline)->valid_range().end; t += 7777777) {
    Kinematics k;
    ASSERT_TRUE((*spline)->Evaluate(t, Derivatives::kAcceleration, &k));
    EXPECT_LE((k.w_I - w_expected).norm(), 1e-12 * w_expected.norm()) << t;
    EXPECT_LE(k.alpha_I.norm(), 1e-12 * w_expected.norm() / 0.05) << t;
    EXPECT_LE((k.R_GI.transpose() * k.v_G - nu).norm(), 1e-12 * nu.norm()) << t;
    EXPECT_LE((k.R_GI.transpose() * k.a_G - w_expected.cross(nu)).norm(),
              1e-12 * w_expected.norm() * nu.norm())
        << t;
  }
}

TEST(BsplineSe3Test, StaticKnotsGiveZeroMotionAndNoNaN) {
  const SE3d pose(ExpSO3(Eigen::Vector3d(0.4, -1.0, 2.0)), Eigen::Vector3d(5, -3, 1));
  auto spline = BsplineSe3Trajectory::FromControlPoints(UniformKnots(7, 1000000001, 3),
                                                        std::vector<SE3d>(6, pose));
  ASSERT_TRUE(spline.ok());
  for (TimeNs t = (*spline)->valid_range().begin; t <= (*spline)->valid_range().end;
       t += 12345677) {
    Kinematics k;
    ASSERT_TRUE((*spline)->Evaluate(t, Derivatives::kAcceleration, &k));
    EXPECT_LE((k.R_GI - pose.R).norm(), 1e-15);
    EXPECT_LE((k.p_GI - pose.p).norm(), 1e-14);
    // Zero up to the rounding of log(R^T R) for equal R (a bug would be O(1)).
    ASSERT_TRUE(k.w_I.allFinite() && k.v_G.allFinite() && k.alpha_I.allFinite() &&
                k.a_G.allFinite());
    EXPECT_LE(k.w_I.norm(), 1e-15);
    EXPECT_LE(k.v_G.norm(), 1e-14);
    EXPECT_LE(k.alpha_I.norm(), 1e-14);
    EXPECT_LE(k.a_G.norm(), 1e-13);
  }
}

// With identity rotations the SE(3) spline is the ordinary uniform cubic B-spline in R^3.
TEST(BsplineSe3Test, PureTranslationEqualsTheR3CubicBSpline) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> uni(-3.0, 3.0);
  std::vector<SE3d> control;
  for (int j = 0; j < 10; ++j) {
    control.push_back(
        SE3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(uni(rng), uni(rng), uni(rng))));
  }
  const double dt = 0.2;
  auto spline =
      BsplineSe3Trajectory::FromControlPoints(UniformKnots::WholeNanos(0, 200000000), control);
  ASSERT_TRUE(spline.ok());
  for (TimeNs t = (*spline)->valid_range().begin; t <= (*spline)->valid_range().end; t += 3333333) {
    const int64_t i = t / 200000000;
    const double u = (t - i * 200000000) * 1e-9 / dt;
    const int64_t seg = std::min<int64_t>(i, 7);  // last segment M - 3
    const double uu = i > 7 ? 1.0 : u;
    // Uniform cubic basis on P_{i-1}, P_i, P_{i+1}, P_{i+2} and its derivatives.
    const double B[4] = {std::pow(1 - uu, 3) / 6, (3 * uu * uu * uu - 6 * uu * uu + 4) / 6,
                         (-3 * uu * uu * uu + 3 * uu * uu + 3 * uu + 1) / 6, uu * uu * uu / 6};
    const double dB[4] = {-std::pow(1 - uu, 2) / 2, (9 * uu * uu - 12 * uu) / 6,
                          (-9 * uu * uu + 6 * uu + 3) / 6, uu * uu / 2};
    const double ddB[4] = {1 - uu, 3 * uu - 2, -3 * uu + 1, uu};
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = p, a = p;
    for (int j = 0; j < 4; ++j) {
      p += B[j] * control[seg - 1 + j].p;
      v += dB[j] / dt * control[seg - 1 + j].p;
      a += ddB[j] / (dt * dt) * control[seg - 1 + j].p;
    }
    Kinematics k;
    ASSERT_TRUE((*spline)->Evaluate(t, Derivatives::kAcceleration, &k));
    EXPECT_LE((k.p_GI - p).norm(), 1e-13 * 10) << t;
    EXPECT_LE((k.v_G - v).norm(), 1e-12 * 10) << t;
    EXPECT_LE((k.a_G - a).norm(), 1e-12 * 100) << t;
    EXPECT_LE((k.R_GI - Eigen::Matrix3d::Identity()).norm(), 0.0);
    EXPECT_EQ(k.w_I, Eigen::Vector3d::Zero());
  }
}

// Pose, velocity and acceleration are continuous across every knot of the corridor spline:
// evaluated 1e-3 ns either side, they agree to 1e-9 of the largest value.
TEST(BsplineSe3Test, C2ContinuousAcrossEveryKnot) {
  auto spline = Corridor();
  const UniformKnots& knots = spline->knots();
  testing::KnotJumps jumps;
  const int64_t m = spline->num_control_points();
  for (int64_t k = 3; k < m - 2; ++k) {
    const __int128 n = static_cast<__int128>(k) * knots.numerator();
    const double fraction =
        static_cast<double>(n % knots.denominator()) / static_cast<double>(knots.denominator());
    const auto eval = Evaluator(*spline);
    const Kinematics l = testing::At(eval, knots.KnotFloor(k), fraction, -1e-3);
    const Kinematics r = testing::At(eval, knots.KnotFloor(k), fraction, 1e-3);
    jumps.Add(l, r);
  }
  jumps.ExpectContinuous(1e-9);
}

// Epoch-sized stamps (+1.7e9 s) change nothing: time is integer ns and knots are exact.
TEST(BsplineSe3Test, ShiftingAllTimesByEpochGivesTheSameKinematics) {
  auto poses = ReadTumPoseFile(kCorridor);
  ASSERT_TRUE(poses.ok());
  std::vector<StampedPose> shifted = *poses;
  const TimeNs shift = 1700000000LL * kNanosPerSecond;
  for (StampedPose& p : shifted) p.t += shift;
  auto a = BsplineSe3Trajectory::FromPoses(*poses);
  auto b = BsplineSe3Trajectory::FromPoses(shifted);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ((*b)->valid_range().begin, (*a)->valid_range().begin + shift);
  std::mt19937_64 rng(14);
  std::uniform_int_distribution<TimeNs> pick((*a)->valid_range().begin, (*a)->valid_range().end);
  for (int s = 0; s < 2000; ++s) {
    const TimeNs t = pick(rng);
    Kinematics ka, kb;
    ASSERT_TRUE((*a)->Evaluate(t, Derivatives::kAcceleration, &ka));
    ASSERT_TRUE((*b)->Evaluate(t + shift, Derivatives::kAcceleration, &kb));
    EXPECT_LE((ka.p_GI - kb.p_GI).norm(), 1e-9 * 42.0);
    EXPECT_LE((ka.R_GI - kb.R_GI).norm(), 1e-9);
    EXPECT_LE((ka.w_I - kb.w_I).norm(), 1e-9 * 4.2);
    EXPECT_LE((ka.v_G - kb.v_G).norm(), 1e-9 * 1.8);
    EXPECT_LE((ka.alpha_I - kb.alpha_I).norm(), 1e-9 * 29.0);
    EXPECT_LE((ka.a_G - kb.a_G).norm(), 1e-9 * 10.5);
  }
}

TEST(BsplineSe3Test, AlternatingQuaternionSignsGiveIdenticalOutput) {
  auto poses = ReadTumPoseFile(kCorridor);
  ASSERT_TRUE(poses.ok());
  std::vector<StampedPose> flipped = *poses;
  for (size_t i = 1; i < flipped.size(); i += 2) flipped[i].q_GI.coeffs() *= -1.0;
  auto a = BsplineSe3Trajectory::FromPoses(*poses);
  auto b = BsplineSe3Trajectory::FromPoses(flipped);
  ASSERT_TRUE(a.ok() && b.ok());
  for (TimeNs t = (*a)->valid_range().begin; t < (*a)->valid_range().end; t += 99999989) {
    Kinematics ka, kb;
    ASSERT_TRUE((*a)->Evaluate(t, Derivatives::kAcceleration, &ka));
    ASSERT_TRUE((*b)->Evaluate(t, Derivatives::kAcceleration, &kb));
    EXPECT_EQ(ka.R_GI, kb.R_GI);
    EXPECT_EQ(ka.p_GI, kb.p_GI);
    EXPECT_EQ(ka.w_I, kb.w_I);
    EXPECT_EQ(ka.a_G, kb.a_G);
  }
}

TEST(BsplineSe3Test, RotationStepAboveTheBoundBetweenControlPointsIsRejected) {
  std::vector<SE3d> control(6);
  for (int j = 1; j < 6; ++j) {
    control[j].R = ExpSO3(Eigen::Vector3d(0, 0, (j >= 3 ? 0.95 * M_PI : 0.0) + 0.1 * j));
  }
  auto spline =
      BsplineSe3Trajectory::FromControlPoints(UniformKnots::WholeNanos(0, 50000000), control);
  ASSERT_FALSE(spline.ok());
  EXPECT_EQ(spline.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(spline.status().message()), HasSubstr("control points 2 and 3"));
  EXPECT_THAT(std::string(spline.status().message()), HasSubstr("176.7 deg, above the 120 deg"));

  // The same through recorded poses: a 0.95 pi turn within one knot spacing.
  std::vector<StampedPose> poses(8);
  for (int i = 0; i < 8; ++i) {
    poses[i].t = i * 50000000LL;
    poses[i].q_GI = ExpQuaternion(Eigen::Vector3d(0, 0, i >= 4 ? 0.95 * M_PI : 0.0));
  }
  auto from_poses = BsplineSe3Trajectory::FromPoses(poses);
  ASSERT_FALSE(from_poses.ok());
  EXPECT_THAT(std::string(from_poses.status().message()),
              HasSubstr("the rotation from the previous pose (pose 3, 0.050000 s earlier) is "
                        "171.0 deg, above the 120 deg bound"));
}

// FromPoses checks the control points' rotation steps from its increments' angles, not with
// ControlRotationStep again: both must give the same bits, so that a bound exactly at the
// largest step passes and one a hair below it fails, as for FromControlPoints.
TEST(BsplineSe3Test, ControlStepBoundIsDecidedAtTheLargestStepExactly) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> turn(0.0, 0.35);
  std::vector<StampedPose> poses(400);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (size_t i = 0; i < poses.size(); ++i) {
    poses[i].t = static_cast<TimeNs>(i) * 10000000;  // 100 Hz
    poses[i].p_GI = Eigen::Vector3d(0.01 * i, std::sin(0.05 * i), 0.0);
    q = q * ExpQuaternion(Eigen::Vector3d(turn(rng), turn(rng), turn(rng)) * 0.1);
    poses[i].q_GI = q;
  }
  SplineFitOptions options;
  options.knot_spacing_s = 0.05;  // five poses a knot: control steps well above pose steps
  auto spline = BsplineSe3Trajectory::FromPoses(poses, options);
  ASSERT_TRUE(spline.ok()) << spline.status();
  const std::vector<SE3d> control = (*spline)->control_points();
  double largest = 0.0, largest_pose_step = 0.0;
  for (size_t j = 1; j < control.size(); ++j) {
    largest = std::max(largest, ControlRotationStep(control[j - 1], control[j]));
  }
  for (size_t i = 1; i < poses.size(); ++i) {
    largest_pose_step =
        std::max(largest_pose_step, RotationAngleBetween(poses[i - 1].q_GI.toRotationMatrix(),
                                                         poses[i].q_GI.toRotationMatrix()));
  }
  ASSERT_LT(largest_pose_step, 0.5 * largest);  // the control check decides, not the pose check
  options.max_rotation_step_rad = largest;
  auto at = BsplineSe3Trajectory::FromPoses(poses, options);
  EXPECT_TRUE(at.ok()) << at.status();
  EXPECT_TRUE(BsplineSe3Trajectory::FromControlPoints((*spline)->knots(), control, largest).ok());
  options.max_rotation_step_rad = std::nextafter(largest, 0.0);
  auto below = BsplineSe3Trajectory::FromPoses(poses, options);
  ASSERT_FALSE(below.ok());
  EXPECT_THAT(std::string(below.status().message()), HasSubstr("control points"));
  EXPECT_FALSE(BsplineSe3Trajectory::FromControlPoints((*spline)->knots(), control,
                                                       options.max_rotation_step_rad)
                   .ok());
}

TEST(BsplineSe3Test, TooFewPosesIsAnError) {
  std::vector<StampedPose> poses(5);
  for (int i = 0; i < 5; ++i) poses[i].t = i * 50000000LL;
  auto spline = BsplineSe3Trajectory::FromPoses(poses);
  ASSERT_FALSE(spline.ok());
  EXPECT_THAT(std::string(spline.status().message()),
              HasSubstr("too few poses for a cubic spline: 5 poses over 0.200000 s give 3 control "
                        "points"));
  EXPECT_THAT(std::string(spline.status().message()), HasSubstr("needs 5 control points"));
}

// Every pose count too small for a spline of positive length gives the same reason, whether the
// file reader or the spline construction refuses it (1-3 poses used to say 4 are needed, 4 poses
// then asked for 4 control points, and 5 or 6 gave a spline of 0 s and an empty run).
TEST(BsplineSe3Test, TooFewPosesAllGiveTheSameReason) {
  const std::string reason =
      "a cubic spline of positive length needs 5 control points, and OpenVINS's construction "
      "samples them only before the second-to-last pose";
  for (int n = 1; n <= 7; ++n) {
    const std::string path = ::testing::TempDir() + "/poses_" + std::to_string(n) + ".txt";
    {
      std::ofstream file(path);
      for (int i = 0; i < n; ++i) file << 0.05 * i << " " << 0.1 * i << " 0 0 0 0 0 1\n";
    }
    auto spline = Registry<Trajectory>::Get().Create({{"type", "bspline_se3"}, {"file", path}});
    if (n == 7) {  // 5 control points at the exact 0.05 s spacing
      ASSERT_TRUE(spline.ok()) << spline.status();
      const TimeRange range = (*spline)->valid_range();
      EXPECT_EQ(range.end - range.begin, 50000000);
      continue;
    }
    ASSERT_FALSE(spline.ok()) << n;
    const std::string message(spline.status().message());
    EXPECT_THAT(message, HasSubstr(reason)) << n;
    // Below 6 the reader refuses the file; 6 poses at an exact spacing give 4 control points.
    EXPECT_THAT(message, HasSubstr(n < 6 ? "need at least 6" : "6 poses over 0.250000 s give 4"))
        << n;
  }
}

TEST(BsplineSe3Test, EvaluationOutsideTheRangeIsAnError) {
  auto spline = Corridor();
  Kinematics k;
  k.p_GI = Eigen::Vector3d(7, 7, 7);
  EXPECT_FALSE(spline->Evaluate(0, Derivatives::kPose, &k));
  EXPECT_EQ(k.p_GI, Eigen::Vector3d(7, 7, 7));  // untouched
  auto checked = spline->KinematicsAt(spline->valid_range().end + 1);
  EXPECT_EQ(checked.status().code(), absl::StatusCode::kOutOfRange);
  std::vector<TimeNs> times = {spline->valid_range().begin, spline->valid_range().end + 1};
  std::vector<Kinematics> out(2);
  EXPECT_FALSE(spline->EvaluateSorted(times, Derivatives::kPose, out.data()));
}

TEST(BsplineSe3Test, SortedBatchEqualsSingleEvaluations) {
  auto spline = Corridor();
  std::vector<TimeNs> times;
  for (TimeNs t = spline->valid_range().begin; t < spline->valid_range().begin + 2000000000;
       t += 2500000) {
    times.push_back(t);
  }
  std::vector<Kinematics> batch(times.size());
  ASSERT_TRUE(spline->EvaluateSorted(times, Derivatives::kAcceleration, batch.data()));
  for (size_t i = 0; i < times.size(); ++i) {
    Kinematics k;
    ASSERT_TRUE(spline->Evaluate(times[i], Derivatives::kAcceleration, &k));
    EXPECT_EQ(k.p_GI, batch[i].p_GI);
    EXPECT_EQ(k.a_G, batch[i].a_G);
  }
}

// Poses sampled from a known spline are reproduced by the least-squares construction (same knot
// spacing): the residual drops to rounding, far below the interpolating construction's.
TEST(BsplineSe3Test, LeastSquaresFitRecoversTheGeneratingSpline) {
  std::mt19937_64 rng(15);
  const TimeNs dt = 100000000;
  auto source = BsplineSe3Trajectory::FromControlPoints(UniformKnots::WholeNanos(0, dt),
                                                        RandomControlPoints(30, rng, 0.3));
  ASSERT_TRUE(source.ok());
  std::vector<StampedPose> poses;
  // Start on a knot so the fitted spline's knots coincide with the source's.
  for (TimeNs t = 2 * dt; t <= (*source)->valid_range().end; t += dt / 10) {
    Kinematics k;
    ASSERT_TRUE((*source)->Evaluate(t, Derivatives::kPose, &k));
    StampedPose p;
    p.t = t;
    p.q_GI = Eigen::Quaterniond(k.R_GI);
    p.p_GI = k.p_GI;
    poses.push_back(p);
  }
  SplineFitOptions options;
  options.knot_spacing_s = 0.1;
  auto interpolated = BsplineSe3Trajectory::FromPoses(poses, options);
  ASSERT_TRUE(interpolated.ok()) << interpolated.status();
  options.fit = SplineFit::kLeastSquares;
  options.max_iterations = 20;
  options.smoothness_weight = 0.0;  // the data alone: the generating spline is the minimum
  auto fitted = BsplineSe3Trajectory::FromPoses(poses, options);
  ASSERT_TRUE(fitted.ok()) << fitted.status();
  const SplineFitReport before = ComputeFitResidual(**interpolated, poses);
  ASSERT_TRUE((*fitted)->fit_report().has_value());
  const SplineFitReport& after = *(*fitted)->fit_report();
  EXPECT_GT(after.residual_count, 150u);
  EXPECT_GT(before.max_position_m, 1e-3);  // interpolation smooths
  EXPECT_LE(after.max_position_m, 1e-8);
  EXPECT_LE(after.max_rotation_rad, 1e-8);
  EXPECT_LE(after.rmse_position_m, after.max_position_m);
}

// On real data the fit lowers the residual against the recorded poses.
TEST(BsplineSe3Test, LeastSquaresFitReducesCorridorResidual) {
  auto poses = ReadTumPoseFile(kCorridor);
  ASSERT_TRUE(poses.ok());
  std::vector<StampedPose> head(poses->begin(), poses->begin() + 600);  // 30 s keeps it quick
  // Two poses per knot, so the fit is over-determined.
  SplineFitOptions options;
  options.knot_spacing_s = 0.1;
  auto interpolated = BsplineSe3Trajectory::FromPoses(head, options);
  options.fit = SplineFit::kLeastSquares;
  auto fitted = BsplineSe3Trajectory::FromPoses(head, options);
  ASSERT_TRUE(interpolated.ok() && fitted.ok());
  const SplineFitReport before = ComputeFitResidual(**interpolated, head);
  const SplineFitReport& after = *(*fitted)->fit_report();
  EXPECT_LT(after.rmse_position_m, 0.5 * before.rmse_position_m);
  EXPECT_LT(after.rmse_rotation_rad, 0.5 * before.rmse_rotation_rad);
  std::printf("corridor head: interpolate rmse %.3g m %.3g rad; least squares %.3g m %.3g rad\n",
              before.rmse_position_m, before.rmse_rotation_rad, after.rmse_position_m,
              after.rmse_rotation_rad);
}

// Yaw steps of 60 to 115 degrees per 50 ms pose (all below the bound): the least-squares fit
// must not die on them. Its default knots (twice the pose spacing) would alias the turn, so it
// falls back to the pose spacing with a warning; and its iterations never leave the bound.
TEST(BsplineSe3Test, LeastSquaresSurvivesFastTurnsThePosesResolve) {
  std::vector<StampedPose> poses(60);
  double yaw = 0.0;
  for (int i = 0; i < 60; ++i) {
    poses[i].t = i * 50000000LL;
    poses[i].q_GI = ExpQuaternion(Eigen::Vector3d(0, 0, yaw));
    poses[i].p_GI = Eigen::Vector3d(0.1 * i, 0, 0);
    yaw += (87.5 + 27.5 * std::sin(0.7 * i)) * M_PI / 180.0;
  }
  SplineFitOptions options;
  options.fit = SplineFit::kLeastSquares;
  auto fitted = BsplineSe3Trajectory::FromPoses(poses, options);
  ASSERT_TRUE(fitted.ok()) << fitted.status();
  EXPECT_NEAR((*fitted)->knots().spacing_s(), 0.05, 1e-12);
  const nlohmann::json report = (*fitted)->BuildReport();
  ASSERT_EQ(report["warnings"].size(), 1u) << report.dump(2);
  EXPECT_THAT(report["warnings"][0].get<std::string>(), HasSubstr("using the pose spacing"));
  const std::vector<SE3d> control = (*fitted)->control_points();
  for (size_t j = 1; j < control.size(); ++j) {
    EXPECT_LE(RotationAngleBetween(control[j - 1].R, control[j].R), kMaxRotationStepRad);
  }
  ASSERT_TRUE(report.contains("fit"));
  EXPECT_LT(report["fit"]["rmse_rotation_rad"].get<double>(), 0.05);
}

// Noisy "mocap" poses of a smooth circle at 100 Hz: the jerk regulariser lowers the spline's
// jerk, and the fit still follows the poses to about the noise.
TEST(BsplineSe3Test, JerkRegulariserSmoothsNoisyPoses) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.001);
  std::vector<StampedPose> poses;
  for (int i = 0; i <= 1000; ++i) {
    const double t = 0.01 * i;
    StampedPose p;
    p.t = 10000000LL * i;
    p.p_GI = Eigen::Vector3d(2.0 * std::cos(0.5 * t) + noise(rng),
                             2.0 * std::sin(0.5 * t) + noise(rng), 1.0 + noise(rng));
    p.q_GI = ExpQuaternion(Eigen::Vector3d(noise(rng), noise(rng), 0.5 * t + noise(rng)));
    poses.push_back(p);
  }
  SplineFitOptions options;
  options.fit = SplineFit::kLeastSquares;
  options.knot_spacing_s = 0.05;
  double previous_jerk = INFINITY;
  for (double weight : {0.0, 0.1, 1.0, 10.0}) {
    options.smoothness_weight = weight;
    auto fitted = BsplineSe3Trajectory::FromPoses(poses, options);
    ASSERT_TRUE(fitted.ok()) << fitted.status();
    const FeasibilityReport f = AnalyzeFeasibility(**fitted);
    std::printf("smoothness weight %g: max jerk %.3g m/s^3, rmse %.3g m\n", weight, f.max_jerk_m_s3,
                (*fitted)->fit_report()->rmse_position_m);
    EXPECT_LT(f.max_jerk_m_s3, 0.8 * previous_jerk) << weight;
    EXPECT_LT((*fitted)->fit_report()->rmse_position_m, 0.003) << weight;
    previous_jerk = f.max_jerk_m_s3;
  }
}

// Quaternion signs need no unwrapping: the fit works on rotation matrices, so a file whose
// every other quaternion is negated (q and -q, as some exporters write them) fits identically.
TEST(BsplineSe3Test, LeastSquaresIgnoresQuaternionSigns) {
  auto poses = ReadTumPoseFile(kCorridor);
  ASSERT_TRUE(poses.ok());
  std::vector<StampedPose> head(poses->begin(), poses->begin() + 400);
  std::vector<StampedPose> flipped = head;
  for (size_t i = 0; i < flipped.size(); i += 2) flipped[i].q_GI.coeffs() *= -1.0;
  SplineFitOptions options;
  options.fit = SplineFit::kLeastSquares;
  auto a = BsplineSe3Trajectory::FromPoses(head, options);
  auto b = BsplineSe3Trajectory::FromPoses(flipped, options);
  ASSERT_TRUE(a.ok() && b.ok());
  const std::vector<SE3d> control_a = (*a)->control_points();
  const std::vector<SE3d> control_b = (*b)->control_points();
  ASSERT_EQ(control_a.size(), control_b.size());
  for (size_t j = 0; j < control_a.size(); ++j) {
    EXPECT_LT((control_a[j].matrix() - control_b[j].matrix()).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace visim
