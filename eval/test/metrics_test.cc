#include "eval/metrics.h"

#include <cmath>
#include <vector>

#include "eval/evaluation.h"
#include "eval/test/synthetic.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace visim::eval {
namespace {

using testing::Gaussian;
using testing::MakeHelix;
using testing::RotationFromVector;

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr TimeNs kDt = 50'000'000;

EvalTrajectory FromPoses(std::vector<StampedPose> poses) {
  EvalTrajectory trajectory;
  trajectory.poses = std::move(poses);
  return trajectory;
}

// `method` for ATE, RPE and NEES alike.
EvaluationOptions Options(AlignmentMethod method) {
  EvaluationOptions options;
  options.alignment = method;
  options.nees_alignment = method;
  options.max_time_difference = 0;
  return options;
}

TEST(QuaternionLogTest, SmallAndLargeAnglesAreExact) {
  for (double angle : {0.0, 1e-12, 1e-9, 1e-6, 0.5, 3.0, M_PI - 1e-9, M_PI}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
    const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, axis));
    EXPECT_LT((QuaternionLog(q) - angle * axis).norm(), 1e-15 + 1e-14 * angle) << angle;
    // -q is the same rotation.
    const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
    if (angle < M_PI) {
      EXPECT_LT((QuaternionLog(minus_q) - angle * axis).norm(), 1e-15 + 1e-14 * angle);
    }
  }
}

// Poses in antipodal pairs around a centre c (c + u, c - u), each moved radially by +-eps: the
// errors sum to zero and their cross-covariance with the positions is symmetric, so the
// least-squares SE(3) (and position+yaw) alignment is exactly the transform that was applied,
// and every pose keeps a position error of exactly eps. Every orientation is turned by exactly
// `angle` about a random axis.
struct Perturbed {
  std::vector<StampedPose> gt;
  std::vector<StampedPose> est;  // in the ground-truth frame, before the known transform
};
Perturbed MakeAntipodalPerturbation(double eps, double angle, uint64_t seed) {
  Gaussian noise(seed);
  const Eigen::Vector3d centre(2.0, -1.0, 0.5);
  const std::vector<StampedPose> base = MakeHelix(200, kDt);
  Perturbed out;
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d u = base[2 * k].p_GI - centre + Eigen::Vector3d(0.3, 0.1, 0.2);
    const double sign = (k % 2 == 0) ? 1.0 : -1.0;
    for (int side = 0; side < 2; ++side) {
      StampedPose gt = base[2 * k + side];  // stamps and orientations from the helix
      const Eigen::Vector3d offset = side == 0 ? u : Eigen::Vector3d(-u);
      gt.p_GI = centre + offset;
      StampedPose est = gt;
      est.p_GI = gt.p_GI + sign * eps * offset.normalized();
      const Eigen::Vector3d axis = noise.Next3().normalized();
      est.q_GI = gt.q_GI * Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
      out.gt.push_back(gt);
      out.est.push_back(est);
    }
  }
  return out;
}

TEST(AteTest, AlignedAteEqualsTheKnownPerturbation) {
  const double eps = 0.03;
  const double angle = 0.02;  // rad
  const Perturbed p = MakeAntipodalPerturbation(eps, angle, 11);
  struct Case {
    AlignmentMethod method;
    Eigen::Vector3d rotation_vector;
  };
  for (const Case& c : {Case{AlignmentMethod::kSE3, Eigen::Vector3d(0.5, -0.7, 2.2)},
                        Case{AlignmentMethod::kPositionYaw, Eigen::Vector3d(0, 0, -1.3)}}) {
    // The estimate lives in its own frame: est_E = T^-1 est_G.
    const Eigen::Matrix3d R = RotationFromVector(c.rotation_vector);
    const Eigen::Vector3d t(-4.0, 9.0, 1.5);
    const std::vector<StampedPose> est_E =
        testing::Transform(p.est, R.transpose(), -(R.transpose() * t));
    const auto run = EvaluateRun(FromPoses(p.gt), FromPoses(est_E), Options(c.method));
    ASSERT_TRUE(run.ok()) << run.status();
    EXPECT_EQ(run->ate.samples, 200u);
    EXPECT_LT((run->alignment.R - R).norm(), 1e-9) << AlignmentMethodName(c.method);
    EXPECT_LT((run->alignment.t - t).norm(), 1e-9) << AlignmentMethodName(c.method);
    EXPECT_NEAR(run->ate.position_rmse_m, eps, 1e-9) << AlignmentMethodName(c.method);
    EXPECT_NEAR(run->ate.orientation_rmse_deg, angle * kRadToDeg, 1e-9)
        << AlignmentMethodName(c.method);
    for (const ErrorSample& s : run->series) {
      ASSERT_NEAR(s.position_error.norm(), eps, 1e-9);
      ASSERT_NEAR(s.orientation_error.norm(), angle, 1e-11);
    }
  }
}

// Estimate poses the association leaves out are said, with how many were evaluated.
TEST(AteTest, EstimatePosesWithoutGroundTruthAreWarnedAbout) {
  const std::vector<StampedPose> gt = MakeHelix(100, kDt);
  const auto all = EvaluateRun(FromPoses(gt), FromPoses(gt), Options(AlignmentMethod::kNone));
  ASSERT_TRUE(all.ok()) << all.status();
  EXPECT_TRUE(all->warnings.empty());
  std::vector<StampedPose> est = gt;
  for (size_t i = 50; i < est.size(); ++i) est[i].t += 1000000000000;  // 1000 s later
  const auto half = EvaluateRun(FromPoses(gt), FromPoses(est), Options(AlignmentMethod::kNone));
  ASSERT_TRUE(half.ok()) << half.status();
  EXPECT_EQ(half->ate.samples, 50u);
  ASSERT_FALSE(half->warnings.empty());
  EXPECT_THAT(half->warnings.front(),
              ::testing::HasSubstr("only 50 of its 100 poses are evaluated"));
}

TEST(AteTest, UnalignedAteIsTheRmsOfKnownErrors) {
  const std::vector<StampedPose> gt = MakeHelix(100, kDt);
  std::vector<StampedPose> est = gt;
  double sum_p = 0.0, sum_o = 0.0;
  for (size_t i = 0; i < est.size(); ++i) {
    const double e = 0.001 * (i % 7);
    const double a = 0.0001 * (i % 5);
    est[i].p_GI += e * Eigen::Vector3d(0.6, 0.0, 0.8);
    est[i].q_GI = est[i].q_GI * Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()));
    sum_p += e * e;
    sum_o += a * a;
  }
  const auto run = EvaluateRun(FromPoses(gt), FromPoses(est), Options(AlignmentMethod::kNone));
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_NEAR(run->ate.position_rmse_m, std::sqrt(sum_p / 100), 1e-12);
  EXPECT_NEAR(run->ate.orientation_rmse_deg, std::sqrt(sum_o / 100) * kRadToDeg, 1e-10);
  // Sign conventions: position error is truth minus estimate; orientation error is the
  // body-frame rotation from the estimate to the truth.
  EXPECT_NEAR(run->series[3].position_error.x(), -0.003 * 0.6, 1e-12);
  EXPECT_NEAR(run->series[3].orientation_error.y(), -0.0003, 1e-12);
}

// A straight line along x with identity orientation, `count` poses `step` metres apart.
std::vector<StampedPose> StraightLine(int count, double step) {
  std::vector<StampedPose> poses(count);
  for (int i = 0; i < count; ++i) {
    poses[i].t = 1'000'000'000 + i * kDt;
    poses[i].p_GI = Eigen::Vector3d(step * i, 0.0, 0.0);
  }
  return poses;
}

TEST(RpeTest, ScaleDriftGivesAnErrorProportionalToTheSegmentLength) {
  const double step = 0.125;  // exact in binary, so travelled distances are exact
  const std::vector<StampedPose> gt = StraightLine(401, step);
  const double drift = 0.02;  // the estimate travels 2 % too far
  std::vector<StampedPose> est = gt;
  for (StampedPose& p : est) p.p_GI *= 1.0 + drift;
  MatchedTrajectories matched{gt, est, {}, {}};
  const std::vector<double> lengths = {1.0, 5.0, 20.0, 100.0};
  // A tolerance below the step: a segment near the end may not stop short of its length.
  const std::vector<RpeResult> rpe = ComputeRpe(matched, lengths, 0.05);
  ASSERT_EQ(rpe.size(), 4u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(rpe[k].length_m, lengths[k]);
    // Every start whose end is on the line: 401 - length / step segments.
    EXPECT_EQ(rpe[k].segments, 401u - static_cast<size_t>(lengths[k] / step));
    EXPECT_NEAR(rpe[k].position_mean_m, drift * lengths[k], 1e-12);
    EXPECT_NEAR(rpe[k].position_rmse_m, drift * lengths[k], 1e-12);
    EXPECT_NEAR(rpe[k].orientation_rmse_deg, 0.0, 1e-12);
  }
  // The line is 50 m long: no segment of 100 m.
  EXPECT_EQ(rpe[3].segments, 0u);
}

TEST(RpeTest, HeadingDriftGivesARotationErrorProportionalToTheSegmentLength) {
  const double step = 0.125;
  const std::vector<StampedPose> gt = StraightLine(401, step);
  const double rate = 0.001;  // rad of yaw error per metre travelled
  std::vector<StampedPose> est = gt;
  for (size_t i = 0; i < est.size(); ++i) {
    est[i].q_GI = Eigen::AngleAxisd(rate * step * i, Eigen::Vector3d::UnitZ());
  }
  MatchedTrajectories matched{gt, est, {}, {}};
  const std::vector<double> lengths = {2.0, 10.0};
  const std::vector<RpeResult> rpe = ComputeRpe(matched, lengths, 0.05);
  for (size_t k = 0; k < lengths.size(); ++k) {
    EXPECT_NEAR(rpe[k].orientation_mean_deg, rate * lengths[k] * kRadToDeg, 1e-10);
    EXPECT_NEAR(rpe[k].orientation_rmse_deg, rate * lengths[k] * kRadToDeg, 1e-10);
  }
}

TEST(RpeTest, SegmentEndsAreTheClosestDistanceWithinTheTolerance) {
  // Steps of 0.3 m: a 1 m segment ends 0.9 or 1.2 m away; 0.9 is closer (0.1 vs 0.2 mismatch).
  const std::vector<StampedPose> gt = StraightLine(11, 0.3);
  std::vector<StampedPose> est = gt;
  for (StampedPose& p : est) p.p_GI *= 2.0;  // error = travelled gt distance of the segment
  MatchedTrajectories matched{gt, est, {}, {}};
  const std::vector<double> one = {1.0};
  // Starts 0..7 end 3 poses later (0.1 m short); start 8 could only reach 0.6 m (0.4 m short).
  std::vector<RpeResult> rpe = ComputeRpe(matched, one, 0.15);
  EXPECT_EQ(rpe[0].segments, 8u);
  EXPECT_NEAR(rpe[0].position_mean_m, 0.9, 1e-12);
  // A tolerance below the best mismatch (0.1 m) leaves no segment.
  rpe = ComputeRpe(matched, one, 0.05);
  EXPECT_EQ(rpe[0].segments, 0u);
}

TEST(RpeTest, SE3AlignmentDoesNotChangeTheRpe) {
  Gaussian noise(3);
  const std::vector<StampedPose> gt = MakeHelix(400, kDt);
  std::vector<StampedPose> est = gt;
  for (StampedPose& p : est) {
    p.p_GI += 0.02 * noise.Next3();
    p.q_GI = p.q_GI * Eigen::Quaterniond(RotationFromVector(0.01 * noise.Next3()));
  }
  const std::vector<StampedPose> moved = testing::Transform(
      est, RotationFromVector(Eigen::Vector3d(1.0, 2.0, -0.5)), Eigen::Vector3d(5, 6, 7));
  EvaluationOptions options = Options(AlignmentMethod::kNone);
  options.rpe_lengths_m = {1.0, 4.0};
  const auto direct = EvaluateRun(FromPoses(gt), FromPoses(est), options);
  options.alignment = AlignmentMethod::kSE3;
  const auto aligned = EvaluateRun(FromPoses(gt), FromPoses(moved), options);
  ASSERT_TRUE(direct.ok() && aligned.ok());
  for (size_t k = 0; k < 2; ++k) {
    ASSERT_GT(direct->rpe[k].segments, 100u);
    EXPECT_EQ(direct->rpe[k].segments, aligned->rpe[k].segments);
    EXPECT_NEAR(direct->rpe[k].position_rmse_m, aligned->rpe[k].position_rmse_m, 1e-10);
    EXPECT_NEAR(direct->rpe[k].orientation_rmse_deg, aligned->rpe[k].orientation_rmse_deg, 1e-8);
  }
}

// An estimate whose errors are drawn from N(0, P) with a random P per pose; it reports
// `reported_scale` * P.
EvalTrajectory NoisyEstimate(const std::vector<StampedPose>& gt, double reported_scale,
                             uint64_t seed) {
  Gaussian noise(seed);
  EvalTrajectory est;
  for (const StampedPose& truth : gt) {
    const Eigen::Matrix3d P_p = noise.Covariance(1e-4, 1e-2);
    const Eigen::Matrix3d P_o = noise.Covariance(1e-6, 1e-4);
    const Eigen::Vector3d e_p = P_p.llt().matrixL() * noise.Next3();
    const Eigen::Vector3d e_o = P_o.llt().matrixL() * noise.Next3();
    StampedPose pose = truth;
    pose.p_GI = truth.p_GI - e_p;  // e_p = p_true - p_est
    // R_true = R_est Exp(e_o)  =>  R_est = R_true Exp(-e_o).
    pose.q_GI = truth.q_GI * Eigen::Quaterniond(RotationFromVector(-e_o));
    est.poses.push_back(pose);
    est.cov_position.push_back(reported_scale * P_p);
    est.cov_orientation.push_back(reported_scale * P_o);
  }
  return est;
}

TEST(NeesTest, ConsistentEstimateAveragesToTheDimensionWithinTheBounds) {
  const std::vector<StampedPose> gt = MakeHelix(2000, kDt);
  const EvalTrajectory est = NoisyEstimate(gt, 1.0, 21);
  const auto run = EvaluateRun(FromPoses(gt), est, Options(AlignmentMethod::kNone));
  ASSERT_TRUE(run.ok()) << run.status();
  ASSERT_TRUE(run->has_nees);
  EXPECT_EQ(run->nees.samples, 2000u);
  // chi-square(6000) / 2000 at 95 %: about [2.89, 3.11].
  EXPECT_NEAR(run->nees.bounds.lower, 2.893, 0.002);
  EXPECT_NEAR(run->nees.bounds.upper, 3.109, 0.002);
  EXPECT_TRUE(run->nees.bounds.Contains(run->nees.mean_position)) << run->nees.mean_position;
  EXPECT_TRUE(run->nees.bounds.Contains(run->nees.mean_orientation)) << run->nees.mean_orientation;
}

TEST(NeesTest, SE3AlignmentKeepsAConsistentEstimateConsistent) {
  // The estimate in its own frame with covariances rotated with it; after alignment the NEES
  // must still pass.
  const std::vector<StampedPose> gt = MakeHelix(2000, kDt);
  EvalTrajectory est = NoisyEstimate(gt, 1.0, 22);
  const Eigen::Matrix3d R = RotationFromVector(Eigen::Vector3d(0.2, 1.0, -2.0));
  est.poses = testing::Transform(est.poses, R.transpose(), Eigen::Vector3d(1, -2, 3));
  for (Eigen::Matrix3d& P : est.cov_position) P = R.transpose() * P * R;
  const auto run = EvaluateRun(FromPoses(gt), est, Options(AlignmentMethod::kSE3));
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_TRUE(run->nees.bounds.Contains(run->nees.mean_position)) << run->nees.mean_position;
  EXPECT_TRUE(run->nees.bounds.Contains(run->nees.mean_orientation)) << run->nees.mean_orientation;
}

TEST(NeesTest, Sim3AlignmentScalesThePositionCovariance) {
  // A monocular-like estimate at 0.4 times the true scale, its position covariance shrunk with
  // it (0.4^2): the aligned NEES must pass only if alignment scales the covariance back.
  const std::vector<StampedPose> gt = MakeHelix(2000, kDt);
  EvalTrajectory est = NoisyEstimate(gt, 1.0, 23);
  const double s = 0.4;
  const Eigen::Matrix3d R = RotationFromVector(Eigen::Vector3d(-1.0, 0.3, 0.4));
  est.poses = testing::Transform(est.poses, R.transpose(), Eigen::Vector3d(0.5, 0.5, 0.5), s);
  for (Eigen::Matrix3d& P : est.cov_position) P = s * s * R.transpose() * P * R;
  const auto run = EvaluateRun(FromPoses(gt), est, Options(AlignmentMethod::kSim3));
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_NEAR(run->alignment.s, 1.0 / s, 1e-3);
  EXPECT_TRUE(run->nees.bounds.Contains(run->nees.mean_position)) << run->nees.mean_position;
  EXPECT_TRUE(run->nees.bounds.Contains(run->nees.mean_orientation)) << run->nees.mean_orientation;
}

TEST(NeesTest, InconsistentEstimatesFallOutsideTheBounds) {
  const std::vector<StampedPose> gt = MakeHelix(2000, kDt);
  // Over-confident (reports half the true covariance: NEES ~ 6) and under-confident (reports
  // twice: NEES ~ 1.5).
  for (double scale : {0.5, 2.0}) {
    const auto run =
        EvaluateRun(FromPoses(gt), NoisyEstimate(gt, scale, 21), Options(AlignmentMethod::kNone));
    ASSERT_TRUE(run.ok()) << run.status();
    EXPECT_FALSE(run->nees.bounds.Contains(run->nees.mean_position)) << scale;
    EXPECT_FALSE(run->nees.bounds.Contains(run->nees.mean_orientation)) << scale;
    EXPECT_NEAR(run->nees.mean_position, 3.0 / scale, 0.15 * 3.0 / scale) << scale;
  }
}

// A VIO-like estimate: level orientations (yaw only), roll and pitch known to 0.3 mrad, yaw to
// 0.2 rad, and a height that drifts by 1 cm per metre of x (positions reported to 10 cm). The
// errors are drawn from the reported covariances except for that drift, which a 6-DoF
// alignment removes by tilting the estimate by 10 mrad -- 30 times the roll/pitch sigma.
struct VioLike {
  std::vector<StampedPose> gt;
  EvalTrajectory est;
};
VioLike MakeVioLikeEstimate() {
  VioLike out;
  out.gt = MakeHelix(2000, kDt);
  for (StampedPose& pose : out.gt) {
    const Eigen::Vector3d forward = pose.q_GI * Eigen::Vector3d::UnitX();
    pose.q_GI = Eigen::AngleAxisd(std::atan2(forward.y(), forward.x()), Eigen::Vector3d::UnitZ());
  }
  double mean_x = 0.0;
  for (const StampedPose& pose : out.gt) mean_x += pose.p_GI.x() / out.gt.size();
  Gaussian noise(31);
  const Eigen::Matrix3d P_o = Eigen::Vector3d(9e-8, 9e-8, 0.04).asDiagonal();
  const Eigen::Matrix3d P_p = 0.01 * Eigen::Matrix3d::Identity();
  for (const StampedPose& truth : out.gt) {
    StampedPose pose = truth;
    pose.p_GI += Eigen::Vector3d(0.0, 0.0, 0.01 * (truth.p_GI.x() - mean_x));
    pose.q_GI = truth.q_GI * Eigen::Quaterniond(
                                 RotationFromVector(-(P_o.llt().matrixL() * noise.Next3()).eval()));
    out.est.poses.push_back(pose);
    out.est.cov_position.push_back(P_p);
    out.est.cov_orientation.push_back(P_o);
  }
  return out;
}

TEST(NeesTest, DefaultNeesAlignmentKeepsTheRollAndPitchOfAVioEstimate) {
  const VioLike vio = MakeVioLikeEstimate();
  EvaluationOptions options;  // ATE after se3, NEES after posyaw: the defaults
  options.max_time_difference = 0;
  ASSERT_EQ(options.alignment, AlignmentMethod::kSE3);
  ASSERT_EQ(options.nees_alignment, AlignmentMethod::kPositionYaw);
  const auto run = EvaluateRun(FromPoses(vio.gt), vio.est, options);
  ASSERT_TRUE(run.ok()) << run.status();
  // The NEES alignment turns about z only; the ATE alignment tilts by about 10 mrad.
  EXPECT_NEAR(run->nees_alignment.R(2, 2), 1.0, 1e-15);
  EXPECT_NEAR(std::acos(run->alignment.R(2, 2)), 0.01, 0.002);
  // Roll and pitch untouched: the orientation NEES is what the filter's errors give, about 3.
  EXPECT_NEAR(run->nees.mean_orientation, 3.0, 0.25);
  // The se3 alignment was still used for the ATE: it removes most of the drift (a shear, which a
  // rotation cannot remove entirely), posyaw none of it.
  options.alignment = AlignmentMethod::kPositionYaw;
  const auto posyaw = EvaluateRun(FromPoses(vio.gt), vio.est, options);
  ASSERT_TRUE(posyaw.ok()) << posyaw.status();
  EXPECT_LT(run->ate.position_rmse_m, 0.3 * posyaw->ate.position_rmse_m);
  EXPECT_EQ(posyaw->nees.mean_orientation, run->nees.mean_orientation);

  // Asked for the 6-DoF alignment before the NEES, the tilt lands in roll and pitch.
  options.alignment = AlignmentMethod::kSE3;
  options.nees_alignment = AlignmentMethod::kSE3;
  const auto se3 = EvaluateRun(FromPoses(vio.gt), vio.est, options);
  ASSERT_TRUE(se3.ok()) << se3.status();
  EXPECT_GT(se3->nees.mean_orientation, 100.0);
}

TEST(AteTest, PerRunStatisticsAreThoseOfTheErrorNorms) {
  const std::vector<StampedPose> gt = MakeHelix(101, kDt);
  std::vector<StampedPose> est = gt;
  std::vector<double> norms, angles_deg;
  for (size_t i = 0; i < est.size(); ++i) {
    const double e = 0.001 * (i % 7);
    const double a = 0.0001 * (i % 5);
    est[i].p_GI += e * Eigen::Vector3d(0.0, 0.6, 0.8);
    est[i].q_GI = est[i].q_GI * Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()));
    norms.push_back(e);
    angles_deg.push_back(a * kRadToDeg);
  }
  const auto run = EvaluateRun(FromPoses(gt), FromPoses(est), Options(AlignmentMethod::kNone));
  ASSERT_TRUE(run.ok()) << run.status();
  // 101 samples of (i mod 7) mm, i = 0..100: 15 each of 0..2 mm and 14 each of 3..6 mm, so the
  // median (the 51st) is 3 mm. Positions of ~5 m carry ~1e-15 m of rounding into each error.
  double mean = 0.0;
  for (double v : norms) mean += v / norms.size();
  double var = 0.0;
  for (double v : norms) var += (v - mean) * (v - mean) / norms.size();
  const Summary& p = run->ate.position_m;
  EXPECT_EQ(p.count, 101u);
  EXPECT_NEAR(p.mean, mean, 1e-13);
  EXPECT_NEAR(p.std, std::sqrt(var), 1e-13);  // population std, as numpy and evo
  EXPECT_NEAR(p.median, 0.003, 1e-13);
  EXPECT_NEAR(p.max, 0.006, 1e-13);
  EXPECT_NEAR(p.min, 0.0, 1e-13);
  EXPECT_EQ(p.rmse, run->ate.position_rmse_m);
  EXPECT_NEAR(run->ate.orientation_deg.max, 0.0004 * kRadToDeg, 1e-13);
  EXPECT_NEAR(run->ate.orientation_deg.median, 0.0002 * kRadToDeg, 1e-13);
  EXPECT_EQ(run->ate.orientation_deg.rmse, run->ate.orientation_rmse_deg);
}

TEST(EvaluateRunTest, TooFewAssociatedStampsIsAnError) {
  const std::vector<StampedPose> gt = MakeHelix(100, kDt);
  std::vector<StampedPose> est = gt;
  for (StampedPose& p : est) p.t += 1'000'000'000'000;  // another time base
  const auto run = EvaluateRun(FromPoses(gt), FromPoses(est), Options(AlignmentMethod::kSE3));
  EXPECT_EQ(run.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(run.status().message().find("do the files share a time base?"), std::string::npos);
  // Two poses that both match: the estimate is short, not on another time base.
  const std::vector<StampedPose> two(gt.begin(), gt.begin() + 2);
  const auto short_run = EvaluateRun(FromPoses(gt), FromPoses(two), Options(AlignmentMethod::kSE3));
  EXPECT_EQ(short_run.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(short_run.status().message(), "the estimate has 2 poses; an evaluation needs 3");
}

// An SE(3) alignment over a nearly straight stretch with noisy positions leaves its rotation
// about the line poorly fixed: the run says so; not without noise (nothing to misfit), not for
// the helix (spread in every axis), and not for the yaw-only alignment.
TEST(EvaluateRunTest, PoorlyFixedAlignmentIsWarnedAbout) {
  std::vector<StampedPose> straight = testing::MakeHelix(10, kDt);
  for (size_t i = 0; i < straight.size(); ++i) {
    straight[i].p_GI = Eigen::Vector3d(0.05 * static_cast<double>(i), 0.005 * std::sin(0.7 * i), 0);
  }
  testing::Gaussian noise(7);
  std::vector<StampedPose> noisy = straight;
  for (StampedPose& p : noisy) p.p_GI += 0.005 * noise.Next3();
  const auto line =
      EvaluateRun(FromPoses(straight), FromPoses(noisy), Options(AlignmentMethod::kSE3));
  ASSERT_TRUE(line.ok()) << line.status();
  ASSERT_EQ(line->warnings.size(), 1u);
  EXPECT_NE(line->warnings[0].find("rotation about the positions' main direction is uncertain"),
            std::string::npos)
      << line->warnings[0];
  EXPECT_NE(line->warnings[0].find("--align=posyaw"), std::string::npos);
  const auto exact =
      EvaluateRun(FromPoses(straight), FromPoses(straight), Options(AlignmentMethod::kSE3));
  ASSERT_TRUE(exact.ok()) << exact.status();
  EXPECT_TRUE(exact->warnings.empty());
  std::vector<StampedPose> helix = testing::MakeHelix(200, kDt), helix_noisy = helix;
  for (StampedPose& p : helix_noisy) p.p_GI += 0.005 * noise.Next3();
  const auto spread =
      EvaluateRun(FromPoses(helix), FromPoses(helix_noisy), Options(AlignmentMethod::kSE3));
  ASSERT_TRUE(spread.ok()) << spread.status();
  EXPECT_TRUE(spread->warnings.empty());
  const auto yaw =
      EvaluateRun(FromPoses(straight), FromPoses(noisy), Options(AlignmentMethod::kPositionYaw));
  ASSERT_TRUE(yaw.ok()) << yaw.status();
  EXPECT_TRUE(yaw->warnings.empty());
}

}  // namespace
}  // namespace visim::eval
