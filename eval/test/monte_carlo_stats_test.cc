#include "eval/monte_carlo_stats.h"

#include <vector>

#include "eval/evaluation.h"
#include "eval/test/synthetic.h"
#include "gtest/gtest.h"

namespace visim::eval {
namespace {

using testing::Gaussian;
using testing::MakeHelix;
using testing::RotationFromVector;

constexpr TimeNs kDt = 50'000'000;

// Run r: the ground truth with errors from N(0, P) (P random per pose), reporting scale * P.
EvalTrajectory NoisyRun(const std::vector<StampedPose>& gt, double scale, uint64_t seed) {
  Gaussian noise(seed);
  EvalTrajectory est;
  for (const StampedPose& truth : gt) {
    const Eigen::Matrix3d P_p = noise.Covariance(1e-4, 1e-2);
    const Eigen::Matrix3d P_o = noise.Covariance(1e-6, 1e-4);
    StampedPose pose = truth;
    pose.p_GI -= P_p.llt().matrixL() * noise.Next3();
    pose.q_GI =
        truth.q_GI * Eigen::Quaterniond(RotationFromVector(-(P_o.llt().matrixL() * noise.Next3())));
    est.poses.push_back(pose);
    est.cov_position.push_back(scale * P_p);
    est.cov_orientation.push_back(scale * P_o);
  }
  return est;
}

std::vector<RunEvaluation> EvaluateRuns(const std::vector<StampedPose>& gt, int runs,
                                        double scale) {
  EvalTrajectory truth;
  truth.poses = gt;
  EvaluationOptions options;
  options.alignment = AlignmentMethod::kNone;
  options.nees_alignment = AlignmentMethod::kNone;
  options.rpe_lengths_m = {2.0, 1000.0};
  std::vector<RunEvaluation> out;
  for (int r = 0; r < runs; ++r) {
    auto run = EvaluateRun(truth, NoisyRun(gt, scale, 100 + r), options);
    EXPECT_TRUE(run.ok()) << run.status();
    out.push_back(std::move(*run));
  }
  return out;
}

TEST(MonteCarloTest, ConsistentRunsStayWithinTheAneesBounds) {
  const std::vector<StampedPose> gt = MakeHelix(300, kDt);
  const std::vector<RunEvaluation> runs = EvaluateRuns(gt, 25, 1.0);
  const MonteCarloResult mc = AggregateRuns(runs, 0.95);
  ASSERT_TRUE(mc.has_nees);
  EXPECT_EQ(mc.runs, 25u);
  EXPECT_EQ(mc.anees.t.size(), 300u);
  // chi-square(75) table quantiles at 2.5 % and 97.5 % (52.942, 100.839), divided by 25.
  EXPECT_NEAR(mc.anees.per_time_bounds.lower, 52.942 / 25, 0.001 / 25);
  EXPECT_NEAR(mc.anees.per_time_bounds.upper, 100.839 / 25, 0.001 / 25);
  // About 95 % of the stamps inside (binomial spread over 300 stamps: 1.3 %).
  EXPECT_GT(mc.anees.position_inside_fraction, 0.9);
  EXPECT_GT(mc.anees.orientation_inside_fraction, 0.9);
  EXPECT_TRUE(mc.anees.mean_bounds.Contains(mc.anees.mean_position)) << mc.anees.mean_position;
  EXPECT_TRUE(mc.anees.mean_bounds.Contains(mc.anees.mean_orientation))
      << mc.anees.mean_orientation;
}

TEST(MonteCarloTest, OverconfidentRunsFallOutsideTheAneesBounds) {
  const std::vector<StampedPose> gt = MakeHelix(300, kDt);
  const MonteCarloResult mc = AggregateRuns(EvaluateRuns(gt, 25, 0.5), 0.95);
  ASSERT_TRUE(mc.has_nees);
  EXPECT_LT(mc.anees.position_inside_fraction, 0.2);
  EXPECT_LT(mc.anees.orientation_inside_fraction, 0.2);
  EXPECT_FALSE(mc.anees.mean_bounds.Contains(mc.anees.mean_position));
  EXPECT_FALSE(mc.anees.mean_bounds.Contains(mc.anees.mean_orientation));
}

TEST(MonteCarloTest, AggregatesAteAndRpeOverRuns) {
  const std::vector<StampedPose> gt = MakeHelix(200, kDt);
  const std::vector<RunEvaluation> runs = EvaluateRuns(gt, 5, 1.0);
  const MonteCarloResult mc = AggregateRuns(runs, 0.95);
  std::vector<double> ate;
  for (const RunEvaluation& run : runs) ate.push_back(run.ate.position_rmse_m);
  const Summary expected = Summarize(ate);
  EXPECT_DOUBLE_EQ(mc.ate_position_m.mean, expected.mean);
  EXPECT_DOUBLE_EQ(mc.ate_position_m.median, expected.median);
  ASSERT_EQ(mc.rpe.size(), 2u);
  EXPECT_EQ(mc.rpe[0].position_rmse_m.count, 5u);
  // No run is 1 km long: that length has no run to aggregate.
  EXPECT_EQ(mc.rpe[1].position_rmse_m.count, 0u);
}

TEST(MonteCarloTest, AneesUsesOnlyStampsEveryRunHas) {
  const std::vector<StampedPose> gt = MakeHelix(100, kDt);
  EvalTrajectory truth;
  truth.poses = gt;
  EvaluationOptions options;
  options.alignment = AlignmentMethod::kNone;
  std::vector<RunEvaluation> runs;
  for (int r = 0; r < 3; ++r) {
    EvalTrajectory est = NoisyRun(gt, 1.0, r);
    // Run r starts 10 r poses late.
    est.poses.erase(est.poses.begin(), est.poses.begin() + 10 * r);
    est.cov_position.erase(est.cov_position.begin(), est.cov_position.begin() + 10 * r);
    est.cov_orientation.erase(est.cov_orientation.begin(), est.cov_orientation.begin() + 10 * r);
    runs.push_back(*EvaluateRun(truth, est, options));
  }
  const MonteCarloResult mc = AggregateRuns(runs, 0.95);
  ASSERT_TRUE(mc.has_nees);
  ASSERT_EQ(mc.anees.t.size(), 80u);
  EXPECT_EQ(mc.anees.t.front(), gt[20].t);
  const double expected = (runs[0].series[20].nees_position + runs[1].series[10].nees_position +
                           runs[2].series[0].nees_position) /
                          3.0;
  EXPECT_NEAR(mc.anees.position.front(), expected, 1e-12);
}

TEST(MonteCarloTest, NoAneesWhenARunHasNoCovariance) {
  const std::vector<StampedPose> gt = MakeHelix(100, kDt);
  std::vector<RunEvaluation> runs = EvaluateRuns(gt, 2, 1.0);
  EvalTrajectory truth;
  truth.poses = gt;
  EvalTrajectory plain;
  plain.poses = gt;
  EvaluationOptions options;
  options.alignment = AlignmentMethod::kNone;
  options.nees_alignment = AlignmentMethod::kNone;
  options.rpe_lengths_m = {2.0, 1000.0};
  runs.push_back(*EvaluateRun(truth, plain, options));
  EXPECT_FALSE(AggregateRuns(runs, 0.95).has_nees);
}

}  // namespace
}  // namespace visim::eval
