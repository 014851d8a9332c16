// The error-against-run-time report: its table numbers are recomputed here from the files it
// wrote, a finer knot spacing lowers the fit error on a smooth analytic trajectory, the Pareto
// flags are right, and the plots are non-empty PNG images.

#include "batch/fidelity_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "base/json_file.h"
#include "batch/test/tree_compare.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/fit_residual.h"

namespace visim::batch {
namespace {

namespace fs = std::filesystem;
using testing::ReadFileOrDie;
using testing::WriteFileOrDie;

using CsvRow = std::map<std::string, std::string>;

std::vector<CsvRow> ReadCsv(const std::string& path) {
  const std::vector<std::string> lines =
      absl::StrSplit(ReadFileOrDie(path), '\n', absl::SkipEmpty());
  std::vector<CsvRow> rows;
  const std::vector<std::string> header = absl::StrSplit(lines.at(0), ',');
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> cells = absl::StrSplit(lines[i], ',');
    EXPECT_EQ(cells.size(), header.size()) << path << " line " << i + 1;
    CsvRow row;
    for (size_t c = 0; c < header.size() && c < cells.size(); ++c) row[header[c]] = cells[c];
    rows.push_back(row);
  }
  return rows;
}

double Number(const std::string& text) {
  double v = 0.0;
  EXPECT_TRUE(absl::SimpleAtod(text, &v)) << "not a number: \"" << text << "\"";
  return v;
}

// The default Lissajous (smooth, 4 m / 3 m swings, 0.2-0.8 rad angle swings) sampled at 20 Hz
// for 20 s: the "recorded poses" of the test.
std::vector<StampedPose> SampledLissajous() {
  auto truth = Registry<Trajectory>::Get().Create(
      nlohmann::json::parse(R"({"type": "lissajous", "duration_s": 20})"), "t");
  EXPECT_TRUE(truth.ok());
  std::vector<StampedPose> poses;
  for (TimeNs t = 0; t <= 20 * kNanosPerSecond; t += kNanosPerSecond / 20) {
    Kinematics k;
    EXPECT_TRUE((*truth)->Evaluate(t, Derivatives::kPose, &k));
    poses.push_back({t, Eigen::Quaterniond(k.R_GI), k.p_GI});
  }
  return poses;
}

void WriteTum(const std::vector<StampedPose>& poses, const std::string& path) {
  std::string text = "# t x y z qx qy qz qw\n";
  for (const StampedPose& p : poses) {
    text += absl::StrFormat("%d.%09d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                            p.t / kNanosPerSecond, p.t % kNanosPerSecond, p.p_GI.x(), p.p_GI.y(),
                            p.p_GI.z(), p.q_GI.x(), p.q_GI.y(), p.q_GI.z(), p.q_GI.w());
  }
  WriteFileOrDie(path, text);
}

class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* tmp = std::getenv("TEST_TMPDIR");
    dir_ = new std::string(std::string(tmp != nullptr ? tmp : "/tmp") + "/report_test");
    fs::remove_all(*dir_);
    fs::create_directories(*dir_ + "/input");
    WriteTum(SampledLissajous(), *dir_ + "/input/poses.txt");

    ReportOptions options;
    options.scene = nlohmann::json::parse(R"({
      "name": "report_test",
      "trajectory": {"type": "bspline_se3", "file": "poses.txt"},
      "imu": {"rate_hz": 200}
    })");
    options.source = "report_test scene";
    options.base_dir = *dir_ + "/input";
    auto sweep = ParseSweep(nlohmann::json::parse(R"([
      {"name": "knots_0.5", "patch": {"trajectory": {"knot_spacing_s": 0.5}}},
      {"name": "knots_0.1", "patch": {"trajectory": {"knot_spacing_s": 0.1}}},
      {"name": "lsq_0.5", "patch": {"trajectory": {"knot_spacing_s": 0.5, "fit": "least_squares"}}},
      {"name": "knots_0.1_imu400", "patch": {"trajectory": {"knot_spacing_s": 0.1},
                                             "imu": {"rate_hz": 400}}}
    ])"),
                            "sweep");
    ASSERT_TRUE(sweep.ok()) << sweep.status();
    options.sweep = *sweep;
    options.out_dir = *dir_ + "/out";
    options.plot_script = std::string(std::getenv("TEST_SRCDIR")) + "/visim/tools/plot_report.py";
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

  static std::string* dir_;
  static std::vector<ReportRow>* rows_;
};
std::string* ReportTest::dir_ = nullptr;
std::vector<ReportRow>* ReportTest::rows_ = nullptr;

TEST_F(ReportTest, TableNumbersAreRecomputedFromTheWrittenSeries) {
  ASSERT_NE(rows_, nullptr);
  const std::vector<CsvRow> table = ReadCsv(Out() + "/report.csv");
  ASSERT_EQ(table.size(), 4u);
  for (const CsvRow& row : table) {
    const std::string dir = Out() + "/" + row.at("setting");
    SCOPED_TRACE(row.at("setting"));
    // Fit: RMSE and max of the per-pose series.
    const std::vector<CsvRow> fit = ReadCsv(dir + "/fit_errors.csv");
    ASSERT_GT(fit.size(), 300u);
    EXPECT_EQ(Number(row.at("fit_poses")), fit.size());
    double sp = 0, sr = 0, mp = 0, mr = 0;
    for (const CsvRow& f : fit) {
      const double p = Number(f.at("position_error_m")), r = Number(f.at("rotation_error_rad"));
      sp += p * p;
      sr += r * r;
      mp = std::max(mp, p);
      mr = std::max(mr, r);
    }
    EXPECT_NEAR(Number(row.at("fit_position_rmse_m")), std::sqrt(sp / fit.size()),
                1e-12 * std::sqrt(sp / fit.size()));
    EXPECT_NEAR(Number(row.at("fit_rotation_rmse_rad")), std::sqrt(sr / fit.size()),
                1e-12 * std::sqrt(sr / fit.size()));
    EXPECT_EQ(Number(row.at("fit_position_max_m")), mp);
    EXPECT_EQ(Number(row.at("fit_rotation_max_rad")), mr);
    EXPECT_EQ(Number(row.at("error_m")), Number(row.at("fit_position_rmse_m")));
    // IMU consistency: max over the windows; 1 s windows inside the spline's ~19 s.
    const std::vector<CsvRow> imu = ReadCsv(dir + "/consistency.csv");
    EXPECT_GE(imu.size(), 18u);
    EXPECT_EQ(Number(row.at("imu_windows")), imu.size());
    double ip = 0, ir = 0;
    for (const CsvRow& w : imu) {
      ip = std::max(ip, Number(w.at("position_error_m")));
      ir = std::max(ir, Number(w.at("rotation_error_rad")));
      EXPECT_NEAR(Number(w.at("t_end_s")) - Number(w.at("t_begin_s")), 1.0, 1e-9);
    }
    EXPECT_EQ(Number(row.at("imu_position_max_m")), ip);
    EXPECT_EQ(Number(row.at("imu_rotation_max_rad")), ir);
    // Run time: the engine's total from the run folder's timing.json, when it writes one.
    if (fs::exists(dir + "/run/timing.json")) {
      auto timing = ReadJsonFile(dir + "/run/timing.json");
      ASSERT_TRUE(timing.ok());
      EXPECT_EQ(Number(row.at("time_total_s")), (*timing)["total"].get<double>());
    }
    EXPECT_GT(Number(row.at("time_total_s")), 0.0);
  }
  EXPECT_EQ(Number(table[0].at("imu_rate_hz")), 200.0);
  EXPECT_EQ(Number(table[3].at("imu_rate_hz")), 400.0);
}

TEST_F(ReportTest, FitErrorAgreesWithTheTrajectoryLibrarysResidual) {
  ASSERT_NE(rows_, nullptr);
  const std::vector<StampedPose> poses = SampledLissajous();
  SplineFitOptions options;
  options.knot_spacing_s = 0.5;
  auto spline = BsplineSe3Trajectory::FromPoses(poses, options);
  ASSERT_TRUE(spline.ok()) << spline.status();
  const SplineFitReport reference = ComputeFitResidual(**spline, poses);
  const ReportRow& row = (*rows_)[0];
  ASSERT_EQ(row.setting, "knots_0.5");
  EXPECT_EQ(row.fit_poses, reference.residual_count);
  EXPECT_NEAR(row.fit_position_rmse_m, reference.rmse_position_m, 1e-9 * reference.rmse_position_m);
  EXPECT_NEAR(row.fit_position_max_m, reference.max_position_m, 1e-9 * reference.max_position_m);
  EXPECT_NEAR(row.fit_rotation_rmse_rad, reference.rmse_rotation_rad,
              1e-9 * reference.rmse_rotation_rad);
}

TEST_F(ReportTest, FinerKnotSpacingLowersTheFitError) {
  ASSERT_NE(rows_, nullptr);
  const ReportRow& coarse = (*rows_)[0];
  const ReportRow& fine = (*rows_)[1];
  ASSERT_EQ(coarse.setting, "knots_0.5");
  ASSERT_EQ(fine.setting, "knots_0.1");
  // The interpolating (OpenVINS) spline smooths over a knot interval: its error falls roughly
  // with the square of the spacing, so 5x finer knots must give well under half the error.
  EXPECT_LT(fine.fit_position_rmse_m, 0.5 * coarse.fit_position_rmse_m);
  EXPECT_LT(fine.fit_position_max_m, 0.5 * coarse.fit_position_max_m);
  EXPECT_LT(fine.fit_rotation_rmse_rad, 0.5 * coarse.fit_rotation_rmse_rad);
  // A least-squares fit at the coarse spacing beats interpolation at the same spacing.
  EXPECT_LT((*rows_)[2].fit_position_rmse_m, coarse.fit_position_rmse_m);
  std::printf("fit position RMSE: 0.5 s %.3g m, 0.1 s %.3g m, least squares 0.5 s %.3g m\n",
              coarse.fit_position_rmse_m, fine.fit_position_rmse_m,
              (*rows_)[2].fit_position_rmse_m);
}

TEST_F(ReportTest, ParetoFlagsMatchTheTable) {
  const std::vector<CsvRow> table = ReadCsv(Out() + "/report.csv");
  for (size_t i = 0; i < table.size(); ++i) {
    const double ti = Number(table[i].at("time_total_s")), ei = Number(table[i].at("error_m"));
    bool dominated = false;
    for (size_t j = 0; j < table.size(); ++j) {
      const double tj = Number(table[j].at("time_total_s")), ej = Number(table[j].at("error_m"));
      dominated |= j != i && tj <= ti && ej <= ei && (tj < ti || ej < ei);
    }
    EXPECT_EQ(table[i].at("pareto"), dominated ? "0" : "1") << table[i].at("setting");
  }
  EXPECT_EQ(ParetoFront({1, 2, 3, 2}, {3, 2, 1, 3}), (std::vector<bool>{true, true, true, false}));
}

TEST_F(ReportTest, MarkdownShowsTheCsvNumbers) {
  const std::vector<CsvRow> table = ReadCsv(Out() + "/report.csv");
  const std::string md = ReadFileOrDie(Out() + "/report.md");
  const std::vector<std::string> lines = absl::StrSplit(md, '\n');
  const std::vector<std::pair<int, const char*>> columns = {
      {2, "fit_position_rmse_m"},  {3, "fit_position_max_m"}, {4, "fit_rotation_rmse_rad"},
      {5, "fit_rotation_max_rad"}, {6, "imu_position_max_m"}, {7, "imu_rotation_max_rad"},
      {13, "time_total_s"}};
  for (const CsvRow& row : table) {
    const std::string prefix = "| " + row.at("setting") + " |";
    const std::string* line = nullptr;
    for (const std::string& l : lines) {
      if (l.rfind(prefix, 0) == 0) line = &l;
    }
    ASSERT_NE(line, nullptr) << row.at("setting");
    std::vector<std::string> cells = absl::StrSplit(*line, '|');
    cells.erase(cells.begin());  // before the first '|'
    for (const auto& [index, name] : columns) {
      const double csv = Number(row.at(name));
      const double shown = Number(std::string(absl::StripAsciiWhitespace(cells.at(index))));
      EXPECT_NEAR(shown, csv, 5e-3 * std::abs(csv)) << row.at("setting") << " " << name;
    }
    EXPECT_EQ(std::string(absl::StripAsciiWhitespace(cells.at(14))),
              row.at("pareto") == "1" ? "yes" : "");
  }
}

TEST_F(ReportTest, PlotsAreNonEmptyPngImages) {
  for (const char* name : {"error_vs_runtime.png", "error_over_time.png"}) {
    const std::string path = Out() + "/" + name;
    ASSERT_TRUE(fs::exists(path)) << name;
    const std::string bytes = ReadFileOrDie(path);
    EXPECT_GT(bytes.size(), 10000u) << name;  // a drawn figure, not an empty canvas
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name;
  }
}

}  // namespace
}  // namespace visim::batch
