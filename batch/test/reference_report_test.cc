// The reference-motion suite with the analytic truth known: the truth comparison is exact (zero)
// when the setting under test IS the analytic motion, its columns are recomputed from the
// written series, the fast spin shows the split order-6 spline far ahead of the interpolating
// bspline_se3 on accelerometer error, and on noisy mocap poses a least-squares fit that beats
// interpolation on the fit residual shows its overfitting in jerk and in truth error.

#include "batch/reference_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "batch/reference_suite.h"
#include "batch/test/report_test_util.h"
#include "batch/test/tree_compare.h"
#include "batch/truth_error.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/scene.h"

namespace visim::batch {
namespace {

namespace fs = std::filesystem;

std::vector<SweepSetting> Sweep(const std::string& json) {
  auto sweep = ParseSweep(nlohmann::json::parse(json), "sweep");
  EXPECT_TRUE(sweep.ok()) << sweep.status();
  return sweep.ok() ? *sweep : std::vector<SweepSetting>{};
}

const ReportRow& Row(const std::vector<ReportRow>& rows, const std::string& name) {
  for (const ReportRow& r : rows) {
    if (r.setting == name) return r;
  }
  ADD_FAILURE() << "no row " << name;
  return rows.front();
}

class ReferenceReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(TestDir("reference_report_test"));
    ReferenceReportOptions options;
    options.out_dir = *dir_ + "/suite";
    options.duration_s = 6.0;
    options.cases = {"helix", "fast_spin"};
    options.report.repeat = 1;
    options.report.sweep = Sweep(R"([
      {"name": "se3_0.05", "patch": {"trajectory": {"knot_spacing_s": 0.05}}},
      {"name": "split_k6_0.05", "patch": {"trajectory": {"type": "bspline_split", "order": 6,
                                                         "knot_spacing_s": 0.05}}}
    ])");
    options.report.plot_script = PlotScript();
    options.report.python = {"python3", "/usr/bin/python3"};
    auto results = RunReferenceReport(options);
    ASSERT_TRUE(results.ok()) << results.status();
    results_ = new std::vector<ReferenceCaseResult>(*std::move(results));
  }
  static void TearDownTestSuite() {
    delete results_;
    delete dir_;
  }
  static const std::vector<ReportRow>& Case(const std::string& name) {
    for (const ReferenceCaseResult& c : *results_) {
      if (c.name == name) return c.rows;
    }
    ADD_FAILURE() << "no case " << name;
    return results_->front().rows;
  }

  static std::string* dir_;
  static std::vector<ReferenceCaseResult>* results_;
};
std::string* ReferenceReportTest::dir_ = nullptr;
std::vector<ReferenceCaseResult>* ReferenceReportTest::results_ = nullptr;

TEST_F(ReferenceReportTest, FastSpinSplitOrder6BeatsInterpolatingSe3OnAccelerometerError) {
  ASSERT_NE(results_, nullptr);
  const std::vector<ReportRow>& rows = Case("fast_spin");
  const ReportRow& se3 = Row(rows, "se3_0.05");
  const ReportRow& split = Row(rows, "split_k6_0.05");
  ASSERT_FALSE(se3.failed) << se3.message;
  ASSERT_FALSE(split.failed) << split.message;
  std::printf("fast spin accel RMSE / max: se3 %.3g / %.3g m/s^2, split k6 %.3g / %.3g m/s^2\n",
              se3.truth->accel_m_s2.rmse, se3.truth->accel_m_s2.max, split.truth->accel_m_s2.rmse,
              split.truth->accel_m_s2.max);
  // The SE(3) spline couples rotation into translation: at 2000 deg/s and 50 ms knots it
  // writes metres per second squared of false specific force; the split spline does not.
  EXPECT_GT(se3.truth->accel_m_s2.max, 1.0);
  EXPECT_LT(20.0 * split.truth->accel_m_s2.rmse, se3.truth->accel_m_s2.rmse);
  EXPECT_LT(20.0 * split.truth->accel_m_s2.max, se3.truth->accel_m_s2.max);
  // And the table says so.
  const std::string md = testing::ReadFileOrDie(*dir_ + "/suite/report.md");
  EXPECT_THAT(md, ::testing::HasSubstr("## fast_spin"));
  EXPECT_THAT(md, ::testing::HasSubstr("## helix"));
}

TEST_F(ReferenceReportTest, TruthColumnsAreRecomputedFromTheWrittenSeries) {
  const std::vector<CsvRow> table = ReadCsv(*dir_ + "/suite/report.csv");
  ASSERT_EQ(table.size(), 4u);  // 2 cases x 2 settings
  for (const CsvRow& row : table) {
    SCOPED_TRACE(row.at("case") + "/" + row.at("setting"));
    ASSERT_EQ(row.at("status"), "ok") << row.at("message");
    const std::string dir = *dir_ + "/suite/" + row.at("case") + "/" + row.at("setting");
    const std::vector<CsvRow> series = ReadCsv(dir + "/truth_errors.csv");
    ASSERT_GT(series.size(), 1500u);  // ~5 s at 400 Hz
    for (const auto& [column, name] : std::vector<std::pair<std::string, std::string>>{
             {"accel_error_m_s2", "accel_error_m_s2"},
             {"gyro_error_rad_s", "gyro_error_rad_s"},
             {"position_error_m", "position_error_m"},
             {"rotation_error_deg", "rotation_error_deg"}}) {
      const ErrorStats s = StatsOf(series, column);
      EXPECT_NEAR(Number(row.at(name + "_rmse")), s.rmse, 1e-12 * s.rmse) << name;
      EXPECT_EQ(Number(row.at(name + "_p99")), s.p99) << name;
      EXPECT_EQ(Number(row.at(name + "_max")), s.max) << name;
    }
    // The noise per sample of the default IMU at 400 Hz: sqrt(3) * density * sqrt(400).
    const double accel_noise = std::sqrt(3.0) * 2.0e-3 * 20.0;
    EXPECT_NEAR(Number(row.at("accel_noise_per_sample_m_s2")), accel_noise, 1e-12);
    EXPECT_NEAR(Number(row.at("accel_error_rmse_in_noise")),
                Number(row.at("accel_error_m_s2_rmse")) / accel_noise, 1e-9);
    EXPECT_NEAR(Number(row.at("pixel_noise_px")), std::sqrt(2.0), 1e-12);
    EXPECT_GT(Number(row.at("pixel_error_px_rmse")), 0.0);
    ExpectPng(*dir_ + "/suite/" + row.at("case") + "/error_vs_runtime.png");
  }
}

TEST_F(ReferenceReportTest, TheAnalyticMotionItselfScoresZero) {
  // The helix case's scene with the trajectory replaced by the same analytic circle: every
  // written value then equals the truth up to rounding, which proves the comparison (time
  // stamps, frames, gravity, the camera model and extrinsics) is aligned; the spline settings
  // are orders of magnitude away from that.
  const ReferenceCase helix = ReferenceCases(6.0)[0];
  ASSERT_EQ(helix.name, "helix");
  auto truth = MakeTruth(helix);
  ASSERT_TRUE(truth.ok()) << truth.status();
  ReportOptions options;
  options.scene = ReferenceScene(helix, "unused.txt");
  options.source = "helix scene";
  options.base_dir = *dir_;
  options.out_dir = *dir_ + "/exact";
  options.truth = truth->get();
  options.repeat = 1;
  nlohmann::json exact = helix.registered;
  exact["file"] = nullptr;  // merge patch: remove the spline's key
  options.sweep = {SweepSetting{"analytic", {{"trajectory", exact}}}};
  auto rows = RunReport(options);
  ASSERT_TRUE(rows.ok()) << rows.status();
  const ReportRow& r = rows->front();
  ASSERT_FALSE(r.failed) << r.message;
  ASSERT_TRUE(r.truth.has_value());
  EXPECT_GT(r.truth->gyro_rad_s.count, 2000u);
  EXPECT_GT(r.truth->pixel_px.count, 1000u);
  EXPECT_LT(r.truth->gyro_rad_s.max, 1e-12);
  EXPECT_LT(r.truth->accel_m_s2.max, 1e-12);
  EXPECT_LT(r.truth->position_m.max, 1e-12);
  EXPECT_LT(r.truth->rotation_deg.max, 1e-5);  // acos near 1: ~1e-8 rad resolution
  EXPECT_LT(r.truth->pixel_px.max, 1e-6);
  EXPECT_EQ(r.knot_spacing, "-");
  EXPECT_EQ(r.fit_poses, 0u);
  // A helix flown heading-first is a screw motion, a constant twist in SE(3), which the SE(3)
  // spline reproduces exactly; the split spline (R3 x SO(3)) cannot.
  const ReportRow& se3 = Row(Case("helix"), "se3_0.05");
  EXPECT_LT(se3.truth->accel_m_s2.max, 1e-9);
  EXPECT_LT(se3.truth->position_m.max, 1e-9);
  const ReportRow& split = Row(Case("helix"), "split_k6_0.05");
  EXPECT_GT(split.truth->accel_m_s2.rmse, 1e-6);
  EXPECT_GT(split.truth->position_m.rmse, 1e-7);
}

TEST(ReferenceReportOverfitTest, LeastSquaresOnNoisyMocapFitsBetterButIsWorseInJerkAndTruth) {
  // Lissajous poses at 100 Hz with 1 mm / 1 mrad mocap noise. A least-squares fit at 50 ms knots
  // without the smoothness term follows the poses more closely than the OpenVINS sampling, i.e.
  // it copies more of the noise: the report must show that as higher jerk and a larger error
  // against the truth.
  const std::string dir = TestDir("reference_overfit_test");
  ReferenceReportOptions options;
  options.out_dir = dir;
  options.duration_s = 6.0;
  options.cases = {"lissajous"};
  options.sampling.position_sigma_m = 1e-3;
  options.sampling.rotation_sigma_rad = 1e-3;
  options.report.repeat = 1;
  options.report.sweep = Sweep(R"([
    {"name": "interpolate", "patch": {"trajectory": {"knot_spacing_s": 0.05}}},
    {"name": "least_squares", "patch": {"trajectory": {"knot_spacing_s": 0.05,
                                                       "fit": "least_squares",
                                                       "fit_smoothness_weight": 0}}}
  ])");
  auto results = RunReferenceReport(options);
  ASSERT_TRUE(results.ok()) << results.status();
  ASSERT_EQ(results->size(), 1u);
  const ReportRow& sampled = Row(results->front().rows, "interpolate");
  const ReportRow& fitted = Row(results->front().rows, "least_squares");
  ASSERT_FALSE(sampled.failed) << sampled.message;
  ASSERT_FALSE(fitted.failed) << fitted.message;
  std::printf(
      "fit RMSE %.3g vs %.3g m; p99 jerk %.3g vs %.3g m/s^3; accel RMSE vs truth %.3g vs "
      "%.3g m/s^2\n",
      sampled.fit_position_rmse_m, fitted.fit_position_rmse_m, sampled.dynamics->jerk_m_s3.p99,
      fitted.dynamics->jerk_m_s3.p99, sampled.truth->accel_m_s2.rmse,
      fitted.truth->accel_m_s2.rmse);
  EXPECT_LT(fitted.fit_position_rmse_m, sampled.fit_position_rmse_m);
  EXPECT_GT(fitted.dynamics->jerk_m_s3.p99, 1.2 * sampled.dynamics->jerk_m_s3.p99);
  EXPECT_GT(fitted.truth->accel_m_s2.rmse, sampled.truth->accel_m_s2.rmse);
  // Noisy poses are reproducible: the same seed gives the same file.
  const std::string poses = testing::ReadFileOrDie(dir + "/lissajous/input/poses.txt");
  auto again = RunReferenceReport(options);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(testing::ReadFileOrDie(dir + "/lissajous/input/poses.txt"), poses);
}

// A relative output folder (the tool run from a shell, not through bazel run): the cases' pose
// files were looked for at the folder's path twice over, and every setting failed.
TEST(ReferenceReportCasesTest, ARelativeOutputFolderWorks) {
  const std::string dir = TestDir("reference_relative_out");
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  ReferenceReportOptions options;
  options.out_dir = "rel/out";
  options.duration_s = 2.0;
  options.cases = {"helix"};
  options.report.repeat = 1;
  options.report.sweep = Sweep(R"([{"name": "se3", "patch": {}}])");
  auto results = RunReferenceReport(options);
  std::filesystem::current_path(before);
  ASSERT_TRUE(results.ok()) << results.status();
  ASSERT_EQ(results->size(), 1u);
  ASSERT_EQ(results->front().rows.size(), 1u);
  EXPECT_FALSE(results->front().rows[0].failed) << results->front().rows[0].message;
  EXPECT_TRUE(std::filesystem::exists(dir + "/rel/out/helix/input/poses.txt"));
}

TEST(ReferenceReportCasesTest, UnknownCaseIsAnError) {
  ReferenceReportOptions options;
  options.out_dir = TestDir("reference_unknown_case");
  options.cases = {"moon_landing"};
  options.report.sweep = Sweep(R"([{"name": "a", "patch": {}}])");
  auto results = RunReferenceReport(options);
  ASSERT_FALSE(results.ok());
  EXPECT_THAT(results.status().message(), ::testing::HasSubstr("fast_spin"));
}

}  // namespace
}  // namespace visim::batch

namespace visim::batch {
namespace {

TEST(TruthErrorNoiseTest, WhiteNoisePerSampleReadsEveryDensityKey) {
  // Kalibr keys (as configs/tum_corridor_mono.json has them), the SI key, and a white process
  // added in quadrature; bias-only processes add nothing.
  auto scene = ReadScene(nlohmann::json::parse(R"({
    "trajectory": {"type": "lissajous"},
    "imu": {"rate_hz": 400,
            "gyro_noise": [{"type": "openvins", "gyroscope_noise_density": 3e-4,
                            "gyroscope_random_walk": 1e-5},
                           {"type": "white", "noise_density": 4e-4},
                           {"type": "random_walk", "random_walk": 1e-3}],
            "accel_noise": [{"type": "openvins", "noise_density": 2e-3, "random_walk": 3e-3}]}
  })"),
                         "scene", ".");
  ASSERT_TRUE(scene.ok()) << scene.status();
  EXPECT_NEAR(WhiteNoisePerSample(scene->imu->gyro_noise, 400.0), 5e-4 * 20.0, 1e-15);
  EXPECT_NEAR(WhiteNoisePerSample(scene->imu->accel_noise, 400.0), 2e-3 * 20.0, 1e-15);
  // The noise-free copy empties both chains and zeroes pixel noise.
  const nlohmann::json quiet = NoiseFreeScene(nlohmann::json::parse(
      R"({"imu": {"gyro_noise": [{"type": "white"}]}, "cameras": {"cameras": [{}, {}]}})"));
  EXPECT_TRUE(quiet["imu"]["gyro_noise"].empty());
  EXPECT_TRUE(quiet["imu"]["accel_noise"].empty());
  EXPECT_EQ(quiet["cameras"]["cameras"][1]["pixel_noise_sigma"], 0.0);
}

}  // namespace
}  // namespace visim::batch
