// Hostile scenes and flags: each was a crash, an allocation that exhausted memory, or a silent
// wrong result (a wrapped int64 end time gave an empty dataset with exit 0). Each must now be
// exit 2 with a message naming the problem, before anything large is allocated.

#include <filesystem>
#include <sstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/tool_runner.h"

namespace visim::e2e {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::visim::testing::MakeTempDir;
using ::visim::testing::RunTool;
using ::visim::testing::ToolResult;
using ::visim::testing::WriteTextFile;

std::string TrajectoryFile() {
  return std::filesystem::absolute("trajectory/testdata/tum_corridor1_t0ns_qnorm.txt").string();
}

class LimitsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  // Runs `simulate` on the scene text with extra flags.
  ToolResult Simulate(const std::string& scene, const std::string& flags = "") {
    WriteTextFile(dir_ + "/scene.json", scene);
    return RunTool("tools/simulate --config=" + dir_ + "/scene.json --out=" + dir_ + "/out " +
                   flags);
  }
  // The control of a warning test: the scene with `rest` runs without a warning.
  void ExpectNoWarning(const std::string& rest) {
    const ToolResult ok = Simulate(Scene(rest));
    EXPECT_EQ(ok.exit_code, 0) << ok.output;
    EXPECT_THAT(ok.output, Not(HasSubstr("warning")));
  }
  // A bspline_se3 scene over the test trajectory with `rest` added to the top-level object.
  static std::string Scene(const std::string& rest) {
    return R"({"trajectory": {"type": "bspline_se3", "file": ")" + TrajectoryFile() + "\"}, " +
           rest + "}";
  }
  std::string dir_;
};

TEST_F(LimitsTest, DeeplyNestedJsonIsAnErrorNotACrash) {
  const ToolResult r = Simulate("{\"name\": " + std::string(30000, '[') + std::string(30000, ']') +
                                ", \"trajectory\": {}}");
  EXPECT_EQ(r.exit_code, 2) << r.output.substr(0, 2000);
  EXPECT_THAT(r.output, HasSubstr("scene.json:1:"));
  EXPECT_THAT(r.output, HasSubstr("nested deeper than 256"));
}

TEST_F(LimitsTest, NumberBeyondDoubleRangeIsAnErrorNotAnAbort) {
  const ToolResult r = Simulate(Scene("\"imu\": {},\n\"camera_rate_hz\": 1e999"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("scene.json:2:19: number 1e999 is beyond the range"));
}

TEST_F(LimitsTest, DuplicateKeyIsAnError) {
  const ToolResult r = Simulate(Scene("\"imu\": {\"rate_hz\": 200},\n\"imu\": {}"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("scene.json:2:1: duplicate key \"imu\" (first at "));
  EXPECT_THAT(r.output, HasSubstr("scene.json:1:"));
}

TEST_F(LimitsTest, ConfigThatIsAFolderSaysSo) {
  const ToolResult r = RunTool("tools/simulate --config=" + dir_ + " --out=" + dir_ + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("is a directory"));
}

TEST_F(LimitsTest, SizesHaveUpperBounds) {
  const ToolResult r = Simulate(Scene(
      R"("imu": {"rate_hz": 1e9}, "camera_rate_hz": 1e9,
         "cameras": {"grid_cols": 100000, "grid_rows": 100000, "num_pts": 1e9},
         "feature_map": {"type": "random_rays", "num_pts": 1e9})"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const char* path :
       {"imu.rate_hz: 1e+09", "camera_rate_hz: 1e+09", "cameras.grid_cols: 100000",
        "cameras.grid_rows: 100000", "cameras.num_pts: 1e+09", "feature_map.num_pts: 1e+09"}) {
    EXPECT_THAT(r.output, HasSubstr(std::string(path) + " is out of range")) << path << "\n"
                                                                             << r.output;
  }
}

TEST_F(LimitsTest, DurationThatWouldOverflowNanosecondsIsRefused) {
  // 9.3e9 s is beyond int64 nanoseconds: the end time wrapped negative and the run wrote an
  // empty dataset with exit 0.
  const ToolResult r = Simulate(Scene(R"("imu": {}, "duration_s": 9.3e9)"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("duration_s: 9.3e+09 is out of range"));
  // Just inside the bound, the run is the whole (short) trajectory, not an empty one.
  const ToolResult ok = Simulate(Scene(R"("imu": {}, "duration_s": 4.5e9, "outputs": [])"));
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_THAT(ok.output, Not(HasSubstr(" 0 IMU samples")));
}

TEST_F(LimitsTest, RunTooLargeForTheBudgetIsRefusedWithTheEstimate) {
  const std::string scene =
      R"({"trajectory": {"type": "circle", "duration_s": 1e6}, "start_distance_m": 0,
          "imu": {"rate_hz": 1000}, "outputs": []})";
  const ToolResult r = Simulate(scene);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("the run would write about 400 GB (1000000000 IMU samples"));
  EXPECT_THAT(r.output, HasSubstr("--max_output_gb"));
  // The flag raises the limit: a short scene passes a small limit, and fails a tiny one.
  const std::string small =
      R"({"trajectory": {"type": "circle", "duration_s": 2}, "start_distance_m": 0,
          "imu": {"rate_hz": 1000}, "outputs": []})";
  EXPECT_EQ(Simulate(small, "--max_output_gb=0.001").exit_code, 0);
  const ToolResult tiny = Simulate(small, "--max_output_gb=0.0001");
  EXPECT_EQ(tiny.exit_code, 2) << tiny.output;
  EXPECT_THAT(tiny.output, HasSubstr("0.0008 GB (2000 IMU samples"));
}

// A batch of 1e6 runs (the most a batch takes) over the disk limit is refused at once: the
// estimate looked for each run's folder first (a stat call each; an hour for 1e9 runs) before the
// refusal. In a new folder and in an empty one that exists. More runs are refused before that:
// with the limit raised, 1e9 runs spent minutes looking at their folders, deaf to Ctrl-C.
TEST_F(LimitsTest, HugeMonteCarloBatchIsRefusedAtOnce) {
  WriteTextFile(dir_ + "/scene.json",
                Scene(R"("imu": {"rate_hz": 100}, "duration_s": 1, "outputs": ["euroc"])"));
  std::filesystem::create_directories(dir_ + "/empty");
  for (const char* out : {"/new", "/empty"}) {
    const ToolResult r =
        RunTool("tools/monte_carlo --config=" + dir_ + "/scene.json --out=" + dir_ + out +
                " --runs=1000000 --max_output_gb=1 --progress=none");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr("(1000000 runs;")) << out;
    EXPECT_THAT(r.output, HasSubstr("over the limit of 1 GB")) << out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/new"));
  const ToolResult more =
      RunTool("tools/monte_carlo --config=" + dir_ + "/scene.json --out=" + dir_ +
              "/more --runs=1000000000 --max_output_gb=1e10 --progress=none");
  EXPECT_EQ(more.exit_code, 2) << more.output;
  EXPECT_THAT(more.output, HasSubstr("--runs is 1000000000, more than the 1000000 run folders"));
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/more"));
}

// The images, depth and flow a render scene writes are part of the estimate (only the CSV
// rows were: 0.12 GB for a scene that wrote 0.8 GB of PNG frames).
TEST_F(LimitsTest, RenderedImagesCountInTheEstimate) {
  const std::string config = std::filesystem::absolute("configs/tum_corridor_images.json").string();
  const ToolResult r =
      RunTool("tools/simulate --config=" + config + " --out=" + dir_ + "/out --max_output_gb=0.5");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("rendered images), over the limit of 0.5 GB"));
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/out"));
}

TEST_F(LimitsTest, RunThatProducesNothingUsefulWarns) {
  // A camera looking straight down at a map built for another camera far away sees nothing; an
  // exit 0 without a word hid that.
  const std::string points = dir_ + "/points.csv";
  WriteTextFile(points, "1000 1000 1000 0\n1000 1001 1000 1\n");
  const ToolResult r = Simulate(Scene(
      R"("imu": {}, "duration_s": 2, "cameras": {}, "outputs": [],
         "feature_map": {"type": "from_file", "path": ")" +
      points + "\"}"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("simulate: warning: camera cam0 made 0 observations"));
  const nlohmann::json summary =
      nlohmann::json::parse(::visim::testing::ReadTextFile(dir_ + "/out/summary.json"));
  ASSERT_EQ(summary["warnings"].size(), 1u) << summary.dump(2);
  EXPECT_THAT(summary["warnings"][0].get<std::string>(), HasSubstr("cam0 made 0 observations"));
}

// Knots closer than the IMU's samples: the samples cannot show the motion, and integrating
// them gave velocities 5 m/s off the ground truth of a 1.5 m/s walk, without a word.
TEST_F(LimitsTest, KnotsCloserThanTheImuSamplesAreWarned) {
  const std::string scene = R"({"trajectory": {"type": "bspline_se3", "file": ")" +
                            TrajectoryFile() + R"(", "knot_spacing_s": 0.002},
      "imu": {"rate_hz": 200}, "duration_s": 1, "outputs": []})";
  const ToolResult r = Simulate(scene);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("knots are 0.002 s apart, closer than the IMU's samples (0.005 s)"));
  EXPECT_THAT(r.output, HasSubstr("knots every 0.002 s are 25 times finer than the poses"));
  ExpectNoWarning(R"("imu": {"rate_hz": 200}, "duration_s": 1, "outputs": [])");
}

TEST_F(LimitsTest, ADurationPastTheTrajectorysEndIsWarned) {
  const ToolResult r =
      Simulate(Scene(R"("imu": {"rate_hz": 100}, "duration_s": 1e6, "outputs": [])"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(
      r.output,
      HasSubstr(
          "warning: duration_s is 1e+06 s, but the trajectory ends 292.259 s after the start"));
}

// Times before 0 are valid poses, but the EuRoC folder's unsigned-nanosecond stamps then come out
// negative, which Kalibr's bag maker and uint64 readers refuse.
TEST_F(LimitsTest, NegativeStampsAreWarned) {
  std::istringstream poses(::visim::testing::ReadTextFile(TrajectoryFile()));
  std::string shifted, line;
  for (int i = 0; i < 200 && std::getline(poses, line); ++i) {
    if (line.empty() || line[0] == '#') continue;
    const size_t space = line.find(' ');
    shifted += std::to_string(std::stod(line.substr(0, space)) - 20.0) + line.substr(space) + "\n";
  }
  WriteTextFile(dir_ + "/negative.txt", shifted);
  const ToolResult r = Simulate(R"({"trajectory": {"type": "bspline_se3", "file": ")" + dir_ +
                                R"(/negative.txt"}, "imu": {"rate_hz": 100}, "outputs": []})");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("warning: the run's first stamp is -13.1 s"));
  EXPECT_THAT(r.output, HasSubstr("negative stamps are written as they are"));
  ExpectNoWarning(R"("imu": {"rate_hz": 100}, "duration_s": 1, "outputs": [])");
}

// The first frame comes one camera period after the start: a camera clock behind the IMU's by
// less than that stamps nothing before a trajectory's 0, so neither the warning nor the bag's
// refusal applies; a larger offset does stamp the first frame before 0.
TEST_F(LimitsTest, CameraOffsetsWarnOnlyWhereAFrameIsStampedBeforeZero) {
  const auto scene = [](double offset_s) {
    return absl::StrCat(
        R"({"trajectory": {"type": "lissajous", "duration_s": 10}, "start_distance_m": 0,
            "duration_s": 1, "cameras": {"cameras": [{"model": "pinhole", "time_offset_s": )",
        offset_s, R"(}], "num_pts": 50}, "outputs": ["euroc", {"type": "rosbag"}]})");
  };
  const ToolResult small = Simulate(scene(0.003));
  EXPECT_EQ(small.exit_code, 0) << small.output;
  EXPECT_THAT(small.output, Not(HasSubstr("first stamp")));
  const ToolResult large = Simulate(scene(0.25));
  EXPECT_EQ(large.exit_code, 2) << large.output;
  EXPECT_THAT(large.output, HasSubstr("the run's stamps span -0.150000000 to"));
}

// A radtan lens with k3 is legal, but EuRoC's sensor.yaml, Kalibr's and OpenVINS's chain files
// take four coefficients: the error names the camera, the file and its output, and the way out
// (Kalibr's camchain took all five silently).
TEST_F(LimitsTest, FiveCoefficientRadtanNamesTheCameraAndTheOutput) {
  const std::string cameras = R"("cameras": {"cameras": [{"model": {"type": "pinhole_radtan",
      "width": 752, "height": 480, "fx": 458, "fy": 457, "cx": 367, "cy": 248,
      "distortion": [-0.28, 0.07, 0.0002, 1.7e-5, 0.01]}}]}, "imu": {}, "duration_s": 1, )";
  const ToolResult euroc = Simulate(Scene(cameras + R"("outputs": ["euroc"])"));
  EXPECT_EQ(euroc.exit_code, 2) << euroc.output;
  EXPECT_THAT(euroc.output,
              HasSubstr("cameras[0].model (camera \"cam0\"): lens \"pinhole_radtan\" has 5 "
                        "distortion coefficients, and EuRoC's sensor.yaml (the euroc output) takes "
                        "four"));
  EXPECT_THAT(euroc.output, HasSubstr("the rosbag output's CameraInfo takes five"));
  const ToolResult kalibr =
      Simulate(Scene(cameras + R"("outputs": [{"type": "calibration", "openvins": false}])"));
  EXPECT_EQ(kalibr.exit_code, 2) << kalibr.output;
  EXPECT_THAT(kalibr.output, HasSubstr("calibration output: cameras[0].model (camera \"cam0\")"));
  EXPECT_THAT(kalibr.output, HasSubstr("Kalibr's camchain-imucam.yaml takes four"));
  EXPECT_THAT(kalibr.output, HasSubstr("(set \"kalibr\": false to skip Kalibr's files)"));
  EXPECT_EQ(Simulate(Scene(cameras + R"("outputs": ["tum_groundtruth"])")).exit_code, 0);
}

TEST_F(LimitsTest, RunThatSimulatesNothingIsAnError) {
  const ToolResult r = Simulate(Scene(R"("outputs": [])"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("nothing was simulated (0 IMU samples, 0 camera frames"));
}

TEST_F(LimitsTest, AllanSampleCountIsBounded) {
  const ToolResult r = RunTool(
      "tools/allan --rate_hz=1e5 --duration_s=1e6 --plot= --out_csv=" + dir_ + "/allan.csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("1e+11 samples, about 4.8e+03 GB in memory"));
  const ToolResult rate =
      RunTool("tools/allan --rate_hz=1e9 --duration_s=10 --plot= --out_csv=" + dir_ + "/allan.csv");
  EXPECT_EQ(rate.exit_code, 2) << rate.output;
  EXPECT_THAT(rate.output, HasSubstr("rate_hz: 1e+09 is out of range"));
}

}  // namespace
}  // namespace visim::e2e
