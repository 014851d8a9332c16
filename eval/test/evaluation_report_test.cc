#include "eval/evaluation_report.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "eval/evaluation.h"
#include "eval/test/synthetic.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "trajectory/decimal_time.h"

namespace visim::eval {
namespace {

std::string TempPath(const std::string& name) {
  return std::string(std::getenv("TEST_TMPDIR")) + "/" + name;
}

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::ifstream file(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(file, line)) rows.push_back(absl::StrSplit(line, ','));
  return rows;
}

RunEvaluation MakeRun(bool with_covariance) {
  testing::Gaussian noise(5);
  EvalTrajectory gt, est;
  gt.poses = testing::MakeHelix(50, 100'000'000);
  est.poses = gt.poses;
  for (StampedPose& p : est.poses) p.p_GI += 0.01 * noise.Next3();
  if (with_covariance) {
    est.cov_position.assign(50, 1e-4 * Eigen::Matrix3d::Identity());
    est.cov_orientation.assign(50, 1e-6 * Eigen::Matrix3d::Identity());
  }
  EvaluationOptions options;
  options.rpe_lengths_m = {1.0, 2.0};
  return *EvaluateRun(gt, est, options);
}

TEST(ReportTest, ErrorSeriesCsvReadsBackTheSeries) {
  const RunEvaluation run = MakeRun(true);
  const std::string path = TempPath("errors.csv");
  ASSERT_TRUE(WriteErrorSeriesCsv(path, run).ok());
  const auto rows = ReadCsv(path);
  ASSERT_EQ(rows.size(), run.series.size() + 1);
  ASSERT_EQ(rows[0].size(), 30u);
  EXPECT_EQ(rows[0][0], "t");
  EXPECT_EQ(rows[0][17], "nees_ori");
  EXPECT_EQ(rows[0][18], "gt_x");
  EXPECT_EQ(rows[0][23], "est_z");
  EXPECT_EQ(rows[0][24], "nees_pos_err_x");
  EXPECT_EQ(rows[0][29], "nees_ori_err_z");
  for (size_t i = 0; i < run.series.size(); ++i) {
    const auto& row = rows[i + 1];
    ASSERT_EQ(row.size(), 30u);
    // The positions of the top-down view: the truth and the aligned estimate.
    double x = 0.0, z = 0.0;
    ASSERT_TRUE(absl::SimpleAtod(row[18], &x));
    ASSERT_TRUE(absl::SimpleAtod(row[23], &z));
    EXPECT_EQ(x, run.matched.gt[i].p_GI.x());
    EXPECT_EQ(z, run.matched.est[i].p_GI.z());
    // The errors after the NEES alignment (posyaw by default, se3 for the others here).
    double e = 0.0;
    ASSERT_TRUE(absl::SimpleAtod(row[24], &e));
    EXPECT_EQ(e, run.nees_series[i].position_error.x());
    EXPECT_EQ(row[0], FormatDecimalSeconds(run.series[i].t));
    double v = 0.0;
    // 17 significant digits: the doubles come back bit for bit.
    ASSERT_TRUE(absl::SimpleAtod(row[2], &v));
    EXPECT_EQ(v, run.series[i].position_error.x());
    ASSERT_TRUE(absl::SimpleAtod(row[10], &v));
    EXPECT_EQ(v, run.series[i].position_sigma.x());
    ASSERT_TRUE(absl::SimpleAtod(row[16], &v));
    EXPECT_EQ(v, run.series[i].nees_position);
  }
}

TEST(ReportTest, ErrorSeriesWithoutCovarianceLeavesTheSigmaColumnsEmpty) {
  const RunEvaluation run = MakeRun(false);
  const std::string path = TempPath("plain.csv");
  ASSERT_TRUE(WriteErrorSeriesCsv(path, run).ok());
  const auto rows = ReadCsv(path);
  ASSERT_EQ(rows[1].size(), 30u);
  for (int k = 10; k < 18; ++k) EXPECT_EQ(rows[1][k], "") << k;
  for (int k = 24; k < 30; ++k) EXPECT_EQ(rows[1][k], "") << k;
  EXPECT_NE(rows[1][5], "");
}

TEST(ReportTest, RpeLengthWithoutSegmentsIsNullInSummaryJson) {
  // A 1 km segment does not fit in the 50-pose helix: no segments, so no error values (they
  // were written as zeros, indistinguishable from a perfect estimate).
  testing::Gaussian noise(5);
  EvalTrajectory gt, est;
  gt.poses = testing::MakeHelix(50, 100'000'000);
  est.poses = gt.poses;
  for (StampedPose& p : est.poses) p.p_GI += 0.01 * noise.Next3();
  EvaluationOptions options;
  options.rpe_lengths_m = {1.0, 1000.0};
  const std::vector<RunEvaluation> runs = {*EvaluateRun(gt, est, options)};
  ASSERT_EQ(runs[0].rpe[1].segments, 0);
  const MonteCarloResult mc = AggregateRuns(runs, 0.95);
  const nlohmann::json json = SummaryJson({"a.txt"}, runs, mc, options);
  const nlohmann::json& missing = json["runs"][0]["rpe"][1];
  EXPECT_EQ(missing["segments"], 0);
  for (const char* key :
       {"position_mean_m", "position_rmse_m", "orientation_mean_deg", "orientation_rmse_deg"}) {
    EXPECT_TRUE(missing[key].is_null()) << key << ": " << missing[key];
  }
  EXPECT_TRUE(json["aggregate"]["rpe"][1]["position_rmse_m"].is_null());
  EXPECT_TRUE(json["aggregate"]["rpe"][1]["orientation_rmse_deg"].is_null());
  // The length that has segments keeps its numbers.
  EXPECT_GT(json["runs"][0]["rpe"][0]["position_rmse_m"].get<double>(), 0.0);
  EXPECT_EQ(json["aggregate"]["rpe"][0]["position_rmse_m"]["count"], 1);
}

TEST(ReportTest, SummaryJsonAndRunsCsvCarryTheRunValues) {
  const std::vector<RunEvaluation> runs = {MakeRun(true), MakeRun(false)};
  const std::vector<std::string> names = {"a.txt", "b,c.txt"};
  const MonteCarloResult mc = AggregateRuns(runs, 0.95);
  const nlohmann::json json = SummaryJson(names, runs, mc, EvaluationOptions{});
  ASSERT_EQ(json["runs"].size(), 2u);
  EXPECT_EQ(json["runs"][0]["file"], "a.txt");
  EXPECT_EQ(json["runs"][0]["ate"]["position_rmse_m"].get<double>(), runs[0].ate.position_rmse_m);
  EXPECT_EQ(json["runs"][0]["nees"]["mean_position"].get<double>(), runs[0].nees.mean_position);
  EXPECT_TRUE(json["runs"][1]["nees"].is_null());
  EXPECT_TRUE(json["aggregate"]["anees"].is_null());
  EXPECT_EQ(json["aggregate"]["ate_position_m"]["mean"].get<double>(), mc.ate_position_m.mean);
  EXPECT_EQ(json["options"]["alignment"], "se3");
  // Which alignment the NEES used, and what its bounds assume, are stated.
  EXPECT_EQ(json["options"]["nees_alignment"], "posyaw");
  EXPECT_EQ(json["runs"][0]["nees"]["alignment"], "posyaw");
  EXPECT_EQ(json["runs"][0]["nees"]["alignment_transform"]["scale"].get<double>(), 1.0);
  EXPECT_TRUE(json["runs"][0]["nees"]["bounds_assume_independent_samples"].get<bool>());
  EXPECT_NE(json["runs"][0]["nees"]["note"].get<std::string>().find("correlated"),
            std::string::npos);
  // Per run: the statistics of the ATE and of every RPE length besides the RMSE.
  const nlohmann::json& ate = json["runs"][0]["ate"]["position_m"];
  EXPECT_EQ(ate["mean"].get<double>(), runs[0].ate.position_m.mean);
  EXPECT_EQ(ate["median"].get<double>(), runs[0].ate.position_m.median);
  EXPECT_EQ(ate["std"].get<double>(), runs[0].ate.position_m.std);
  EXPECT_EQ(ate["max"].get<double>(), runs[0].ate.position_m.max);
  EXPECT_EQ(ate["rmse"].get<double>(), runs[0].ate.position_rmse_m);
  EXPECT_EQ(json["runs"][1]["rpe"][0]["orientation_deg"]["std"].get<double>(),
            runs[1].rpe[0].orientation_deg.std);

  const std::string path = TempPath("runs.csv");
  ASSERT_TRUE(WriteRunsCsv(path, names, runs).ok());
  std::ifstream file(path);
  std::string header, first, second;
  std::getline(file, header);
  std::getline(file, first);
  std::getline(file, second);
  EXPECT_EQ(header,
            "run,file,poses,matched,ate_pos_m,ate_ori_deg,scale,rpe_pos_m_1,rpe_ori_deg_1,"
            "rpe_pos_m_2,rpe_ori_deg_2,nees_pos,nees_ori,"
            "ate_pos_m_mean,ate_pos_m_median,ate_pos_m_std,ate_pos_m_max,"
            "ate_ori_deg_mean,ate_ori_deg_median,ate_ori_deg_std,ate_ori_deg_max,"
            "rpe_pos_m_1_mean,rpe_pos_m_1_median,rpe_pos_m_1_std,rpe_pos_m_1_max,"
            "rpe_ori_deg_1_mean,rpe_ori_deg_1_median,rpe_ori_deg_1_std,rpe_ori_deg_1_max,"
            "rpe_pos_m_2_mean,rpe_pos_m_2_median,rpe_pos_m_2_std,rpe_pos_m_2_max,"
            "rpe_ori_deg_2_mean,rpe_ori_deg_2_median,rpe_ori_deg_2_std,rpe_ori_deg_2_max");
  EXPECT_EQ(first.substr(0, 14), "0,a.txt,50,50,");
  // The statistics read back to the run's values.
  const std::vector<std::string> cells = absl::StrSplit(first, ',');
  ASSERT_EQ(cells.size(), 37u);
  double v = 0.0;
  ASSERT_TRUE(absl::SimpleAtod(cells[14], &v));
  EXPECT_EQ(v, runs[0].ate.position_m.median);
  ASSERT_TRUE(absl::SimpleAtod(cells[36], &v));
  EXPECT_EQ(v, runs[0].rpe[1].orientation_deg.max);
  // A comma in a file name is quoted; no NEES leaves the cells empty.
  EXPECT_EQ(second.substr(0, 18), "1,\"b,c.txt\",50,50,");
  EXPECT_NE(second.find(",,,"), std::string::npos);

  const std::string table = FormatTable(names, runs, mc);
  EXPECT_NE(table.find("over 2 runs"), std::string::npos) << table;
}

TEST(ReportTest, ALengthWithoutSegmentsHasNoStatistics) {
  EvalTrajectory gt;
  gt.poses = testing::MakeHelix(50, 100'000'000);
  EvaluationOptions options;
  options.rpe_lengths_m = {1.0, 1e6};  // the second is longer than the path
  const std::vector<RunEvaluation> runs = {*EvaluateRun(gt, gt, options)};
  const nlohmann::json json = SummaryJson({"a.txt"}, runs, AggregateRuns(runs, 0.95), options);
  EXPECT_TRUE(json["runs"][0]["rpe"][0]["position_m"].is_object());
  EXPECT_TRUE(json["runs"][0]["rpe"][1]["position_m"].is_null());
  EXPECT_TRUE(json["runs"][0]["rpe"][1]["orientation_deg"].is_null());
}

TEST(ReportTest, FormatDecimalSecondsIsExact) {
  EXPECT_EQ(FormatDecimalSeconds(1403636579763555584), "1403636579.763555584");
  EXPECT_EQ(FormatDecimalSeconds(0), "0.000000000");
  EXPECT_EQ(FormatDecimalSeconds(-1'500'000'000), "-1.500000000");
  EXPECT_EQ(FormatDecimalSeconds(5), "0.000000005");
}

}  // namespace
}  // namespace visim::eval
