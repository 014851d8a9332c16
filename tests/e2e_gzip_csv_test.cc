// euroc.compression = "gzip": the same run written plainly and gzipped gives the same folder
// except that every .csv is a .csv.gz, which pandas and numpy (Debian's python3-pandas,
// python3-numpy) open directly with the plain file's values (tests/check_gzip_csv.py), and which
// is the same bytes from run to run.

#include <filesystem>
#include <map>
#include <string>

#include "eval/trajectory_io.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "reader/visim_folder.h"
#include "sim/output_sink.h"
#include "tests/e2e_util.h"
#include "tests/tool_runner.h"

namespace visim::e2e {
namespace {

using ::testing::HasSubstr;
using ::visim::testing::RunTool;

std::string RunWith(const std::string& name, const std::string& compression) {
  const nlohmann::json patch = {
      {"duration_s", 10.0},
      {"outputs", {{{"type", "euroc"}, {"compression", compression}}, "calibration"}}};
  absl::StatusOr<SceneParams> scene = ExampleScene("tum_corridor_stereo", patch);
  EXPECT_TRUE(scene.ok()) << scene.status();
  if (!scene.ok()) return "";
  const std::string dir = ::visim::testing::MakeTempDir(name) + "/out";
  absl::StatusOr<RunSummary> run = RunInto(*scene, dir);
  EXPECT_TRUE(run.ok()) << run.status();
  return dir;
}

TEST(GzipCsvTest, PandasAndNumpyReadTheSameValues) {
  const std::string plain = RunWith("plain", "none");
  const std::string packed = RunWith("gzip", "gzip");
  // Debian's python3 has pandas and numpy (scripts/setup.sh installs them).
  const auto check =
      RunTool("/usr/bin/python3 tests/check_gzip_csv.py " + plain + " " + packed + " 2>&1");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("OK "), std::string::npos) << check.output;

  // Everything but the CSV files is the same, and a second gzip run gives the same bytes.
  std::map<std::string, std::string> a = ReadFolder(plain), b = ReadFolder(packed);
  const std::map<std::string, std::string> c = ReadFolder(RunWith("gzip_again", "gzip"));
  for (auto* folder : {&a, &b}) folder->erase("timing.json");
  int csv = 0;
  for (const auto& [path, bytes] : a) {
    if (path.size() > 4 && path.compare(path.size() - 4, 4, ".csv") == 0) {
      ++csv;
      ASSERT_TRUE(b.count(path + ".gz")) << path;
      EXPECT_TRUE(b.at(path + ".gz") == c.at(path + ".gz")) << path << ".gz differs between runs";
      EXPECT_LT(b.at(path + ".gz").size(), bytes.size()) << path;
    } else if (path != "resolved_config.json" && path != "summary.json") {
      ASSERT_TRUE(b.count(path)) << path;
      EXPECT_TRUE(b.at(path) == bytes) << path;
    }
  }
  EXPECT_GE(csv, 6);  // imu0, ground truth, map, two cameras' features and frame lists
}

// visim's own readers open the gzipped folder as the plain one: the C++ reference reader
// (reader/visim_folder.h) and the Python one (tools/visim_reader.py) find the same records, and
// the trajectory reader of `evaluate` reads the gzipped ground truth.
TEST(GzipCsvTest, VisimsReadersReadTheGzippedFolderAsThePlainOne) {
  const std::string plain = RunWith("plain_read", "none");
  const std::string packed = RunWith("gzip_read", "gzip");
  ASSERT_FALSE(std::filesystem::exists(packed + "/mav0/imu0/data.csv"));
  absl::StatusOr<VisimFolder> a = ReadVisimFolder(plain), b = ReadVisimFolder(packed);
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok()) << b.status();
  ASSERT_EQ(a->imu.size(), b->imu.size());
  ASSERT_GT(a->imu.size(), 3000u);
  ASSERT_EQ(a->groundtruth.size(), b->groundtruth.size());
  ASSERT_EQ(a->frame_events.size(), b->frame_events.size());
  for (size_t i = 0; i < a->imu.size(); ++i) {
    ASSERT_EQ(a->imu[i].t_ns, b->imu[i].t_ns);
    ASSERT_EQ(a->imu[i].w, b->imu[i].w);
    ASSERT_EQ(a->imu[i].a, b->imu[i].a);
    ASSERT_EQ(a->groundtruth[i].p_GI, b->groundtruth[i].p_GI);
  }
  size_t features = 0;
  for (size_t e = 0; e < a->frame_events.size(); ++e) {
    ASSERT_EQ(a->frame_events[e].frames.size(), b->frame_events[e].frames.size());
    for (size_t f = 0; f < a->frame_events[e].frames.size(); ++f) {
      const FrameRecord &fa = a->frame_events[e].frames[f], &fb = b->frame_events[e].frames[f];
      ASSERT_EQ(fa.features.size(), fb.features.size());
      for (size_t k = 0; k < fa.features.size(); ++k) {
        ASSERT_EQ(fa.features[k].id, fb.features[k].id);
        ASSERT_EQ(fa.features[k].uv, fb.features[k].uv);
      }
      features += fa.features.size();
    }
  }
  EXPECT_GT(features, 10000u);

  const auto python = [](const std::string& dir) {
    return RunTool("cd tools && /usr/bin/python3 visim_reader.py " + dir + " 2>&1");
  };
  const auto read_plain = python(plain), read_packed = python(packed);
  ASSERT_EQ(read_plain.exit_code, 0) << read_plain.output;
  EXPECT_EQ(read_packed.exit_code, 0) << read_packed.output;
  EXPECT_EQ(read_plain.output, read_packed.output);

  const std::string gt = "/mav0/state_groundtruth_estimate0/data.csv";
  using eval::TrajectoryFormat;
  absl::StatusOr<eval::EvalTrajectory> truth_plain =
      eval::ReadTrajectory(plain + gt, TrajectoryFormat::kAuto);
  absl::StatusOr<eval::EvalTrajectory> truth_packed =
      eval::ReadTrajectory(packed + gt + ".gz", TrajectoryFormat::kAuto);
  ASSERT_TRUE(truth_plain.ok()) << truth_plain.status();
  ASSERT_TRUE(truth_packed.ok()) << truth_packed.status();
  ASSERT_EQ(truth_plain->poses.size(), truth_packed->poses.size());
  EXPECT_EQ(truth_plain->poses.back().p_GI, truth_packed->poses.back().p_GI);
}

// A folder whose ground truth was cut to some columns (groundtruth_columns "biases" or
// "pose_velocity" alone) is read by neither reader, and both say what is missing instead of
// failing on a column count.
TEST(GzipCsvTest, ReadersSayWhatAGroundTruthCutToSomeColumnsLacks) {
  for (const std::string columns : {"biases", "pose_velocity"}) {
    const nlohmann::json patch = {
        {"duration_s", 1.0},
        {"outputs", {{{"type", "euroc"}, {"groundtruth_columns", columns}}, "calibration"}}};
    absl::StatusOr<SceneParams> scene = ExampleScene("tum_corridor_stereo", patch);
    ASSERT_TRUE(scene.ok()) << scene.status();
    const std::string dir = ::visim::testing::MakeTempDir("cut_" + columns) + "/out";
    ASSERT_TRUE(RunInto(*scene, dir).ok());
    const absl::StatusOr<VisimFolder> read = ReadVisimFolder(dir);
    ASSERT_FALSE(read.ok()) << columns;
    const auto python = RunTool("cd tools && /usr/bin/python3 visim_reader.py " + dir + " 2>&1");
    EXPECT_NE(python.exit_code, 0) << python.output;
    if (columns == "biases") {
      EXPECT_NE(read.status().message().find("biases.csv without data.csv"), std::string::npos)
          << read.status();
      EXPECT_NE(python.output.find("biases.csv without data.csv"), std::string::npos)
          << python.output;
    } else {
      EXPECT_NE(read.status().message().find("data.csv:2: expected 17 numeric fields"),
                std::string::npos)
          << read.status();
      EXPECT_NE(python.output.find("holds the 11 pose and velocity columns only"),
                std::string::npos)
          << python.output;
    }
  }
}

// A gzip level without gzip was accepted and did nothing.
TEST(GzipCsvTest, ALevelWithoutGzipIsAnError) {
  auto sink = Registry<OutputSink>::Get().Create({{"type", "euroc"}, {"compression_level", 6}},
                                                 "outputs[0]");
  ASSERT_FALSE(sink.ok());
  EXPECT_THAT(std::string(sink.status().message()),
              HasSubstr("outputs[0].compression_level: 6 has no effect with compression \"none\""));
  for (const nlohmann::json& params :
       {nlohmann::json{{"type", "euroc"}, {"compression", "gzip"}, {"compression_level", 6}},
        nlohmann::json{{"type", "euroc"}, {"compression_level", 1}}}) {
    EXPECT_TRUE(Registry<OutputSink>::Get().Create(params, "outputs[0]").ok()) << params;
  }
}

}  // namespace
}  // namespace visim::e2e
