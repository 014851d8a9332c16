// The fidelity report on recorded poses (truth unknown): its table numbers are recomputed here
// from the files it wrote, a finer knot spacing lowers the fit error, the dead reckoning of the
// written IMU falls with the IMU rate as a second-order integrator must, a failing setting is a
// row while the others run, the Pareto flags are right and stable across reruns, and the plots
// are PNG images.

#include "batch/fidelity_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "base/json_file.h"
#include "batch/reference_suite.h"
#include "batch/test/report_test_util.h"
#include "batch/test/tree_compare.h"
#include "batch/truth_error.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "io/atomic_file.h"
#include "plugins/registry.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/fit_residual.h"

namespace visim::batch {
namespace {

namespace fs = std::filesystem;
using testing::ReadFileOrDie;
using testing::WriteFileOrDie;

// The default Lissajous (smooth, 4 m / 3 m swings, 0.2-0.8 rad angle swings) sampled at 20 Hz
// for 20 s: the "recorded poses" of the test.
std::vector<StampedPose> SampledLissajous() {
  auto truth = Registry<Trajectory>::Get().Create(
      nlohmann::json::parse(R"({"type": "lissajous", "duration_s": 20})"), "t");
  EXPECT_TRUE(truth.ok());
  PoseSampling sampling;
  sampling.pose_rate_hz = 20.0;
  return SamplePoses(**truth, sampling, "lissajous");
}

ReportOptions RecordedOptions(const std::string& dir) {
  ReportOptions options;
  options.scene = nlohmann::json::parse(R"({
    "name": "report_test",
    "trajectory": {"type": "bspline_se3", "file": "poses.txt"},
    "imu": {"rate_hz": 1000}
  })");
  options.source = "report_test scene";
  options.base_dir = dir + "/input";
  auto sweep = ParseSweep(nlohmann::json::parse(R"([
    {"name": "knots_0.5", "patch": {"trajectory": {"knot_spacing_s": 0.5}}},
    {"name": "knots_0.1", "patch": {"trajectory": {"knot_spacing_s": 0.1}}},
    {"name": "lsq_0.5", "patch": {"trajectory": {"knot_spacing_s": 0.5, "fit": "least_squares"}}},
    {"name": "no_such_file", "patch": {"trajectory": {"file": "missing.txt"}}},
    {"name": "typo", "patch": {"trajectory": {"knot_spacing": 0.1}}},
    {"name": "knots_0.1_imu2000", "patch": {"trajectory": {"knot_spacing_s": 0.1},
                                           "imu": {"rate_hz": 2000}}},
    {"name": "knots_auto_slow_limit", "patch": {"trajectory": {"knot_spacing_s": "auto"},
                                               "dynamics": {"max_speed_m_s": 0.5}}},
    {"name": "knots_0.1_thin_truth", "patch": {"trajectory": {"knot_spacing_s": 0.1},
        "outputs": [{"type": "euroc", "groundtruth_rate_hz": 200,
                     "groundtruth_columns": "pose_velocity"}]}}
  ])"),
                          "sweep");
  EXPECT_TRUE(sweep.ok()) << sweep.status();
  options.sweep = *sweep;
  options.repeat = 3;
  return options;
}

class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(TestDir("report_test"));
    fs::create_directories(*dir_ + "/input");
    WriteFileOrDie(*dir_ + "/input/poses.txt", TumPoseText(SampledLissajous()));
    ReportOptions options = RecordedOptions(*dir_);
    options.out_dir = *dir_ + "/out";
    options.plot_script = PlotScript();
    options.python = {"python3", "/usr/bin/python3"};
    auto rows = RunReport(options);
    ASSERT_TRUE(rows.ok()) << rows.status();
    rows_ = new std::vector<ReportRow>(*std::move(rows));
  }
  static void TearDownTestSuite() {
    delete rows_;
    delete dir_;
  }
  static std::string Out() { return *dir_ + "/out"; }
  static const ReportRow& Row(const std::string& name) {
    for (const ReportRow& r : *rows_) {
      if (r.setting == name) return r;
    }
    ADD_FAILURE() << "no row " << name;
    return rows_->front();
  }

  static std::string* dir_;
  static std::vector<ReportRow>* rows_;
};
std::string* ReportTest::dir_ = nullptr;
std::vector<ReportRow>* ReportTest::rows_ = nullptr;

TEST_F(ReportTest, TableNumbersAreRecomputedFromTheWrittenSeries) {
  ASSERT_NE(rows_, nullptr);
  const std::vector<CsvRow> table = ReadCsv(Out() + "/report.csv");
  ASSERT_EQ(table.size(), 8u);
  for (const CsvRow& row : table) {
    if (row.at("status") != "ok") continue;
    const std::string dir = Out() + "/" + row.at("setting");
    SCOPED_TRACE(row.at("setting"));
    // Fit: RMSE and max of the per-pose series.
    const std::vector<CsvRow> fit = ReadCsv(dir + "/fit_errors.csv");
    ASSERT_GT(fit.size(), 300u);
    EXPECT_EQ(Number(row.at("fit_poses")), fit.size());
    const ErrorStats p = StatsOf(fit, "position_error_m"), r = StatsOf(fit, "rotation_error_deg");
    EXPECT_NEAR(Number(row.at("fit_position_rmse_m")), p.rmse, 1e-12 * p.rmse);
    EXPECT_NEAR(Number(row.at("fit_rotation_rmse_deg")), r.rmse, 1e-12 * r.rmse);
    EXPECT_EQ(Number(row.at("fit_position_max_m")), p.max);
    EXPECT_EQ(Number(row.at("fit_rotation_max_deg")), r.max);
    EXPECT_EQ(Number(row.at("error")), Number(row.at("fit_position_rmse_m")));
    // Seconds since the pose file's first pose, for every setting: the poses are 0.05 s apart
    // from there, whichever start the span has (the span itself starts up to about 2 s in, where
    // a 0.5 s spline's first knots and the start rule put it).
    EXPECT_GE(Number(fit.front().at("t_s")), 0.0);
    EXPECT_LE(Number(fit.front().at("t_s")), 2.5);
    for (const CsvRow& pose : fit) {
      const double steps = Number(pose.at("t_s")) / 0.05;
      EXPECT_NEAR(steps, std::round(steps), 1e-6) << pose.at("t_s");
    }
    // Dead reckoning: 1 s windows inside the spline's ~19 s, and 10 s windows.
    for (const char* w : {"1", "10"}) {
      const std::vector<CsvRow> windows =
          ReadCsv(absl::StrCat(dir, "/dead_reckoning_", w, "s.csv"));
      ASSERT_GE(windows.size(), std::string(w) == "1" ? 15u : 1u);
      const ErrorStats s = StatsOf(windows, "position_error_m");
      const std::string prefix = absl::StrCat("dead_reckoning_", w, "s_");
      EXPECT_EQ(Number(row.at(prefix + "windows")), windows.size());
      EXPECT_NEAR(Number(row.at(prefix + "position_rms_m")), s.rmse, 1e-12 * s.rmse);
      EXPECT_EQ(Number(row.at(prefix + "position_max_m")), s.max);
      for (const CsvRow& win : windows) {
        EXPECT_NEAR(Number(win.at("t_end_s")) - Number(win.at("t_begin_s")), std::stod(w), 1e-9);
      }
    }
    // Run time: min <= median, CPU and wall both measured, for every stage.
    for (const char* stage : {"time_trajectory", "time_run", "time_run_with_output"}) {
      const std::string s = stage;
      EXPECT_LE(Number(row.at(s + "_cpu_min_s")), Number(row.at(s + "_cpu_median_s")));
      EXPECT_LE(Number(row.at(s + "_cpu_median_s")), Number(row.at(s + "_cpu_max_s")));
      EXPECT_LE(Number(row.at(s + "_wall_min_s")), Number(row.at(s + "_wall_median_s")));
      EXPECT_GT(Number(row.at(s + "_wall_min_s")), 0.0);
    }
    EXPECT_GT(Number(row.at("time_run_cpu_median_s")), 0.0);
    EXPECT_EQ(Number(row.at("repeats")), 3.0);
    // The engine's own stage clocks (no cameras in this scene: its camera stage takes 0 s).
    EXPECT_GT(Number(row.at("engine_imu_wall_median_s")), 0.0);
    EXPECT_GT(Number(row.at("engine_output_wall_median_s")), 0.0);
    EXPECT_GT(Number(row.at("engine_imu_cpu_median_s")), 0.0);
    EXPECT_GT(Number(row.at("engine_output_cpu_median_s")), 0.0);
    // A stage's CPU on its own thread cannot much exceed the whole run's (clock granularity).
    EXPECT_LE(Number(row.at("engine_imu_cpu_median_s")),
              Number(row.at("time_run_with_output_cpu_max_s")) + 1e-3);
    EXPECT_EQ(Number(row.at("engine_cameras_wall_median_s")), 0.0);
    // The scored run is kept, and it is noise-free.
    EXPECT_TRUE(fs::exists(dir + "/run/mav0/imu0/data.csv"));
  }
  EXPECT_EQ(Number(table[0].at("imu_rate_hz")), 1000.0);
  EXPECT_EQ(Number(table[5].at("imu_rate_hz")), 2000.0);
}

// The fit columns are the residual at the poses of the simulated span (summary.json's start_ns to
// end_ns): a scene cut by duration_s is scored on what it simulates.
TEST_F(ReportTest, FitErrorAgreesWithTheTrajectoryLibrarysResidual) {
  ASSERT_NE(rows_, nullptr);
  const std::vector<StampedPose> poses = SampledLissajous();
  SplineFitOptions options;
  options.knot_spacing_s = 0.5;
  auto spline = BsplineSe3Trajectory::FromPoses(poses, options);
  ASSERT_TRUE(spline.ok()) << spline.status();
  const nlohmann::json summary =
      nlohmann::json::parse(ReadFileOrDie(Out() + "/knots_0.5/run/summary.json"));
  const TimeNs begin = summary["start_ns"].get<TimeNs>(), end = summary["end_ns"].get<TimeNs>();
  std::vector<StampedPose> simulated;
  for (const StampedPose& pose : poses) {
    if (pose.t >= begin && pose.t <= end) simulated.push_back(pose);
  }
  ASSERT_GT(simulated.size(), 300u);
  ASSERT_LT(simulated.size(), poses.size());  // the start rule skips the first poses
  const SplineFitReport reference = ComputeFitResidual(**spline, simulated);
  const ReportRow& row = Row("knots_0.5");
  EXPECT_EQ(row.fit_poses, reference.residual_count);
  EXPECT_NEAR(row.fit_position_rmse_m, reference.rmse_position_m, 1e-9 * reference.rmse_position_m);
  EXPECT_NEAR(row.fit_position_max_m, reference.max_position_m, 1e-9 * reference.max_position_m);
  EXPECT_NEAR(row.fit_rotation_rmse_deg, reference.rmse_rotation_rad * 180.0 / M_PI,
              1e-9 * row.fit_rotation_rmse_deg);
  EXPECT_EQ(row.knot_spacing, "0.5");
}

TEST_F(ReportTest, FinerKnotSpacingLowersTheFitError) {
  const ReportRow& coarse = Row("knots_0.5");
  const ReportRow& fine = Row("knots_0.1");
  // The interpolating (OpenVINS) spline smooths over a knot interval: its error falls roughly
  // with the square of the spacing, so 5x finer knots must give well under half the error.
  EXPECT_LT(fine.fit_position_rmse_m, 0.5 * coarse.fit_position_rmse_m);
  EXPECT_LT(fine.fit_position_max_m, 0.5 * coarse.fit_position_max_m);
  EXPECT_LT(fine.fit_rotation_rmse_deg, 0.5 * coarse.fit_rotation_rmse_deg);
  // A least-squares fit at the coarse spacing beats interpolation at the same spacing.
  EXPECT_LT(Row("lsq_0.5").fit_position_rmse_m, coarse.fit_position_rmse_m);
}

TEST_F(ReportTest, DeadReckoningOfTheWrittenImuFallsWithTheRateSquared) {
  // Same trajectory, IMU at 1000 and 2000 Hz: the midpoint rule's error falls about 4x.
  const ReportRow& slow = Row("knots_0.1");
  const ReportRow& fast = Row("knots_0.1_imu2000");
  ASSERT_EQ(slow.dead_reckoning.size(), 2u);
  ASSERT_EQ(fast.dead_reckoning.size(), 2u);
  const double ratio =
      slow.dead_reckoning[0].position_m.rmse / fast.dead_reckoning[0].position_m.rmse;
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
  std::printf("dead reckoning 1 s: 1000 Hz %.3g m, 2000 Hz %.3g m\n",
              slow.dead_reckoning[0].position_m.rmse, fast.dead_reckoning[0].position_m.rmse);
}

// A setting whose own ground truth is thinned or cut to some columns is scored all the same, on
// the full ground truth of its noise-free run: the same errors as without those options.
TEST_F(ReportTest, TheSettingsGroundTruthOptionsDoNotChangeWhatIsScored) {
  const ReportRow& full = Row("knots_0.1");
  const ReportRow& thin = Row("knots_0.1_thin_truth");
  ASSERT_FALSE(thin.failed) << thin.message;
  ASSERT_EQ(thin.dead_reckoning.size(), full.dead_reckoning.size());
  for (size_t i = 0; i < full.dead_reckoning.size(); ++i) {
    EXPECT_EQ(thin.dead_reckoning[i].position_m.rmse, full.dead_reckoning[i].position_m.rmse);
    EXPECT_EQ(thin.dead_reckoning[i].rotation_deg.max, full.dead_reckoning[i].rotation_deg.max);
  }
  EXPECT_EQ(thin.error, full.error);
}

// A setting without an IMU has no IMU rate to show (the dynamics' own sampling rate was shown as
// one), and a knot spacing left to the default is no "-" in a numeric column: the CSV leaves both
// empty, the table shows the spacing used.
TEST(ReportTableTest, NoImuAndDefaultKnotsAreNotNumbers) {
  ReportRow no_imu, with_imu;
  no_imu.setting = "no_imu";
  no_imu.trajectory_type = with_imu.trajectory_type = "bspline_se3";
  no_imu.imu_rate_hz = 400.0;  // the dynamics' rate
  no_imu.knot_spacing = "-";
  no_imu.knot_spacing_used_s = 0.05;
  with_imu.setting = "with_imu";
  with_imu.has_imu = true;
  with_imu.imu_rate_hz = 1000.0;
  with_imu.knot_spacing = "0.1";
  with_imu.knot_spacing_used_s = 0.1;
  const std::string path = TestDir("report_table") + "/report.csv";
  WriteFileOrDie(path, ReportCsv({no_imu, with_imu}));
  const std::vector<CsvRow> table = ReadCsv(path);
  ASSERT_EQ(table.size(), 2u);
  EXPECT_EQ(table[0].at("imu_rate_hz"), "");
  EXPECT_EQ(table[0].at("knot_spacing_s"), "");
  EXPECT_EQ(Number(table[1].at("imu_rate_hz")), 1000.0);
  EXPECT_EQ(Number(table[1].at("knot_spacing_s")), 0.1);
  const std::string md = ReportMarkdownTable({no_imu, with_imu}, false, ReportOptions());
  EXPECT_THAT(md, ::testing::HasSubstr("| 1 | no_imu | 0.05 | - |"));
  EXPECT_THAT(md, ::testing::HasSubstr("| 2 | with_imu | 0.1 | 1000 |"));
}

TEST_F(ReportTest, FailingSettingsAreRowsAndTheOthersRun) {
  const ReportRow& missing = Row("no_such_file");
  EXPECT_TRUE(missing.failed);
  EXPECT_THAT(missing.message, ::testing::HasSubstr("missing.txt"));
  const ReportRow& typo = Row("typo");
  EXPECT_TRUE(typo.failed);
  EXPECT_THAT(typo.message, ::testing::HasSubstr("knot_spacing"));
  int ok = 0;
  for (const ReportRow& r : *rows_) ok += r.failed ? 0 : 1;
  EXPECT_EQ(ok, 6);
  const std::vector<CsvRow> table = ReadCsv(Out() + "/report.csv");
  EXPECT_EQ(table[3].at("status"), "failed");
  EXPECT_EQ(table[3].at("pareto"), "0");
  EXPECT_THAT(ReadFileOrDie(Out() + "/no_such_file/error.txt"),
              ::testing::HasSubstr("missing.txt"));
  const std::string md = ReadFileOrDie(Out() + "/report.md");
  EXPECT_THAT(md, ::testing::HasSubstr("**no_such_file** failed: "));
  EXPECT_THAT(md, ::testing::HasSubstr("| FAILED |"));
}

TEST_F(ReportTest, TheOutputEstimateBoundsWhatTheReportWroteAndItsLimitRefusesFirst) {
  ReportOptions options = RecordedOptions(*dir_);
  std::vector<SceneParams> scenes;
  for (const SweepSetting& setting : options.sweep) {
    auto scene = ReadScene(ApplyMergePatch(options.scene, setting.patch), "s", options.base_dir);
    if (scene.ok()) scenes.push_back(*std::move(scene));
  }
  ASSERT_EQ(scenes.size(), 7u);  // no_such_file reads, then fails to build: it counts nothing
  const double kept = EstimateReportOutput(options, scenes);
  options.write_datasets = false;
  const double scratch_only = EstimateReportOutput(options, scenes);
  // Six datasets and one scratch run against one scratch run; each at least what was written.
  EXPECT_GT(kept, 6.0 * scratch_only / 2.0);
  EXPECT_GE(kept, static_cast<double>(ContentsOf(Out()).bytes));
  EXPECT_GE(scratch_only, static_cast<double>(ContentsOf(Out() + "/knots_0.1/run").bytes));

  options.write_datasets = true;
  options.out_dir = *dir_ + "/over_the_limit";
  options.max_output_bytes = scratch_only;  // room for one run, not for six kept
  auto refused = RunReport(options);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(refused.status().message()), ::testing::HasSubstr("over the limit"));
  EXPECT_THAT(std::string(refused.status().message()), ::testing::HasSubstr("--nodatasets"));
  EXPECT_FALSE(fs::exists(options.out_dir));  // refused before anything was written
}

TEST_F(ReportTest, TheKnotSpacingUsedAndTheLimitsExceededAreInTheTables) {
  // "auto" is the input's median spacing (20 Hz poses: 0.05 s); the Lissajous reaches about
  // 2 m/s, over the 0.5 m/s limit of that setting only.
  const std::vector<CsvRow> table = ReadCsv(Out() + "/report.csv");
  std::map<std::string, CsvRow> by_name;
  for (const CsvRow& row : table) by_name[row.at("setting")] = row;
  EXPECT_EQ(by_name.at("knots_auto_slow_limit").at("knot_spacing_s"), "\"auto\"");
  EXPECT_NEAR(Number(by_name.at("knots_auto_slow_limit").at("knot_spacing_used_s")), 0.05, 1e-12);
  EXPECT_EQ(by_name.at("knots_auto_slow_limit").at("over_limits"), "speed");
  EXPECT_EQ(Number(by_name.at("knots_0.5").at("knot_spacing_used_s")), 0.5);
  EXPECT_EQ(by_name.at("knots_0.5").at("over_limits"), "");
  const std::string md = ReadFileOrDie(Out() + "/report.md");
  EXPECT_THAT(md, ::testing::HasSubstr("| \"auto\" → 0.05 |"));
  EXPECT_THAT(md, ::testing::HasSubstr("| over limits: speed |"));
}

TEST_F(ReportTest, ParetoFlagsMatchTheTable) {
  const std::vector<CsvRow> table = ReadCsv(Out() + "/report.csv");
  const double f = 1.2;  // the default tolerance of 20 %
  auto time = [](const CsvRow& row, const std::string& stat) {
    return Number(row.at("time_run_with_output_cpu_" + stat + "_s"));
  };
  // a faster than b: by more than the tolerance in the median and beyond the repeats' spread.
  auto faster = [&](const CsvRow& a, const CsvRow& b) {
    return time(a, "median") * f < time(b, "median") && time(a, "max") < time(b, "min");
  };
  for (size_t i = 0; i < table.size(); ++i) {
    if (table[i].at("status") != "ok") continue;
    const double ei = Number(table[i].at("error"));
    bool dominated = false;
    for (size_t j = 0; j < table.size(); ++j) {
      if (j == i || table[j].at("status") != "ok") continue;
      const double ej = Number(table[j].at("error"));
      dominated |=
          !faster(table[i], table[j]) && ej <= ei && (faster(table[j], table[i]) || ej < ei);
    }
    EXPECT_EQ(table[i].at("pareto"), dominated ? "0" : "1") << table[i].at("setting");
  }
  EXPECT_EQ(ParetoFront({1, 2, 3, 2}, {3, 2, 1, 3}), (std::vector<bool>{true, true, true, false}));
  // Within the tolerance, the slightly slower but more accurate point wins; beyond it both stay.
  EXPECT_EQ(ParetoFront({1.0, 1.1}, {2, 1}, 0.2), (std::vector<bool>{false, true}));
  EXPECT_EQ(ParetoFront({1.0, 1.5}, {2, 1}, 0.2), (std::vector<bool>{true, true}));
  // Medians 1.5x apart, but the repeats overlap: a tie in time, so the error decides.
  const std::vector<TimeSpread> overlapping = {{1.0, 0.9, 1.6}, {1.5, 1.4, 2.0}};
  EXPECT_EQ(ParetoFront(overlapping, {2, 1}, 0.2), (std::vector<bool>{false, true}));
  // Separated repeats: the faster, less accurate point stays on the front.
  const std::vector<TimeSpread> separated = {{1.0, 0.9, 1.1}, {1.5, 1.4, 2.0}};
  EXPECT_EQ(ParetoFront(separated, {2, 1}, 0.2), (std::vector<bool>{true, true}));
}

// The flags of one run, recomputed from that run's own median CPU times and errors.
std::vector<bool> FrontFromRows(const std::vector<ReportRow>& rows) {
  std::vector<TimeSpread> time;
  std::vector<double> error;
  for (const ReportRow& r : rows) {
    if (r.failed) continue;
    const RepeatedTime& t = r.time_run_with_output;
    time.push_back({t.cpu_median_s, t.cpu_min_s, t.cpu_max_s});
    error.push_back(r.error);
  }
  return ParetoFront(time, error, ReportOptions().pareto_time_tolerance);
}

std::vector<bool> FlagsOfOkRows(const std::vector<ReportRow>& rows) {
  std::vector<bool> flags;
  for (const ReportRow& r : rows) {
    if (!r.failed) flags.push_back(r.pareto);
  }
  return flags;
}

TEST_F(ReportTest, ARerunGivesBitIdenticalErrorsAndAFrontTrueToItsOwnTimes) {
  // The same sweep again. The errors are bit-identical; the times are measured and differ, so
  // the flags are checked against each run's own times (a setting whose time lies about the
  // tolerance from another's may swap between runs), and the most accurate setting, which no
  // time can dominate, is on the front in both.
  ReportOptions options = RecordedOptions(*dir_);
  options.out_dir = *dir_ + "/rerun";
  options.write_datasets = false;
  auto rerun = RunReport(options);
  ASSERT_TRUE(rerun.ok()) << rerun.status();
  ASSERT_EQ(rerun->size(), rows_->size());
  size_t most_accurate = rows_->size();
  for (size_t i = 0; i < rows_->size(); ++i) {
    SCOPED_TRACE((*rows_)[i].setting);
    EXPECT_EQ((*rerun)[i].failed, (*rows_)[i].failed);
    EXPECT_EQ((*rerun)[i].error, (*rows_)[i].error);
    if ((*rows_)[i].failed) continue;
    if (most_accurate == rows_->size() || (*rows_)[i].error < (*rows_)[most_accurate].error) {
      most_accurate = i;
    }
  }
  ASSERT_LT(most_accurate, rows_->size());
  EXPECT_TRUE((*rows_)[most_accurate].pareto);
  EXPECT_TRUE((*rerun)[most_accurate].pareto);
  EXPECT_EQ(FlagsOfOkRows(*rows_), FrontFromRows(*rows_));
  EXPECT_EQ(FlagsOfOkRows(*rerun), FrontFromRows(*rerun));
  EXPECT_FALSE(fs::exists(*dir_ + "/rerun/knots_0.5/run"));  // --nodatasets
}

TEST_F(ReportTest, MarkdownShowsTheCsvNumbers) {
  const std::vector<CsvRow> table = ReadCsv(Out() + "/report.csv");
  const std::string md = ReadFileOrDie(Out() + "/report.md");
  // Columns of the table without truth: #, setting, knots, IMU Hz, fit pos RMSE, fit rot RMSE,
  // 3 peak / p99, HF share, DR 1 s, DR 10 s, CPU, CPU no output, wall, Pareto, status.
  const std::vector<std::pair<int, const char*>> columns = {
      {4, "fit_position_rmse_m"},
      {5, "fit_rotation_rmse_deg"},
      {9, "accel_power_above_share"},
      {10, "dead_reckoning_1s_position_rms_m"},
      {12, "time_run_with_output_cpu_median_s"},
      {13, "time_run_cpu_median_s"},
      {14, "time_run_with_output_wall_median_s"}};
  for (const CsvRow& row : table) {
    if (row.at("status") != "ok") continue;
    const std::vector<std::string> cells = TableCells(md, row.at("setting"));
    ASSERT_FALSE(cells.empty()) << row.at("setting");
    for (const auto& [index, name] : columns) {
      const double csv = Number(row.at(name));
      EXPECT_NEAR(Number(cells.at(index)), csv, 5e-3 * std::abs(csv))
          << row.at("setting") << " " << name;
    }
    EXPECT_EQ(cells.at(15), row.at("pareto") == "1" ? "yes" : "");
  }
}

TEST_F(ReportTest, PlotsAreNonEmptyPngImages) {
  for (const char* name : {"error_vs_runtime.png", "error_over_time.png"}) {
    ExpectPng(Out() + "/" + name);
  }
}

}  // namespace
}  // namespace visim::batch

namespace visim::batch {
namespace {

// The pixel errors find each written feature's map point through the ids the run wrote: the
// map's, shifted by cameras.id_offset and, without use_stereo, by each camera's share. Two
// cameras with an id offset were refused as "feature id ... is not in" the point cloud.
TEST(TruthErrorTest, PixelErrorsFollowTheIdOffsetAndTheCamerasShare) {
  const nlohmann::json json = nlohmann::json::parse(R"({
    "trajectory": {"type": "lissajous", "duration_s": 3},
    "start_distance_m": 0,
    "imu": {"rate_hz": 200, "gyro_noise": [], "accel_noise": []},
    "cameras": {"cameras": [{"model": "pinhole", "pixel_noise_sigma": 0},
                            {"name": "cam1", "model": "pinhole", "pixel_noise_sigma": 0}],
                "id_offset": 1000, "use_stereo": false, "num_pts": 30}
  })");
  auto scene = ReadScene(json, "id offset scene", "");
  ASSERT_TRUE(scene.ok()) << scene.status();
  RunOptions run;
  run.out_dir = TestDir("truth_error_id_offset") + "/run";
  ASSERT_TRUE(RunScene(*scene, run).ok());
  auto truth = scene->trajectory.Create("trajectory");
  ASSERT_TRUE(truth.ok()) << truth.status();
  auto errors = CompareRunWithTruth(run.out_dir, *scene, **truth, (*truth)->valid_range().begin);
  ASSERT_TRUE(errors.ok()) << errors.status();
  EXPECT_GT(errors->pixel_px.count, 100u);
  EXPECT_LT(errors->pixel_px.max, 1e-9);
}

}  // namespace
}  // namespace visim::batch
