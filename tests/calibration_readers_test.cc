// The calibration files a run writes, read by readers visim did not write: PyYAML and OpenCV's
// FileStorage load every YAML file, and check_calibration_files.py holds the Kalibr, OpenVINS and
// EuRoC files to their documented keys and transform directions (a transposed T fails it).
// OpenVINS's own unedited configs import into scenes that run, and OpenVINS's chain files that
// visim writes import back into the scene that wrote them. A lens that names itself in no format
// cannot be written.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "camera/camera_model_impl.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "importers/openvins_config.h"
#include "importers/openvins_scene.h"
#include "plugins/registry.h"
#include "reader/visim_folder.h"
#include "sim/output_sink.h"
#include "tests/e2e_util.h"
#include "tests/tool_runner.h"

namespace visim {
namespace {

using ::testing::HasSubstr;
using testing::MakeTempDir;
using testing::ReadTextFile;
using testing::RunTool;
using testing::WriteTextFile;

constexpr char kTrajectory[] = "trajectory/testdata/tum_corridor1_t0ns_qnorm.txt";

// A python3 that has PyYAML, OpenCV and numpy: the one on PATH, else Debian's. None is a failure.
std::string ReaderPython() {
  for (const char* python : {"python3", "/usr/bin/python3"}) {
    if (RunTool(std::string(python) + " -c 'import yaml, cv2, numpy'").exit_code == 0)
      return python;
  }
  ADD_FAILURE() << "no python3 with yaml, cv2 and numpy (python3-yaml, python3-opencv, "
                   "python3-numpy)";
  return "python3";
}

testing::ToolResult CheckFolder(const std::string& dir) {
  return RunTool(ReaderPython() + " tests/check_calibration_files.py " + dir + " 2>&1");
}

std::string RunExample(const std::string& name, const nlohmann::json& patch) {
  absl::StatusOr<SceneParams> scene = e2e::ExampleScene(name, patch);
  EXPECT_TRUE(scene.ok()) << scene.status();
  const std::string dir = MakeTempDir(name) + "/out";
  if (!scene.ok()) return dir;
  absl::StatusOr<RunSummary> run = e2e::RunInto(*scene, dir);
  EXPECT_TRUE(run.ok()) << run.status();
  return dir;
}

const nlohmann::json kShortPerturbed = {{"duration_s", 2.0}, {"perturbation", {{"enabled", true}}}};

TEST(CalibrationReadersTest, EveryYamlLoadsWithPyYamlAndOpenCvAndMatchesTheFormats) {
  for (const char* scene : {"tum_corridor_4cams", "imu_only", "camera_only"}) {
    const testing::ToolResult result = CheckFolder(RunExample(scene, kShortPerturbed));
    EXPECT_EQ(result.exit_code, 0) << scene << ":\n" << result.output;
    EXPECT_THAT(result.output, HasSubstr(" 0 failures")) << scene;
  }
}

// Shortest round-trip "1e-04" has no point, which YAML 1.1 needs for a float: PyYAML (and so
// Kalibr) read such noise densities as text. check_calibration_files.py fails on any number
// PyYAML reads as text.
TEST(CalibrationReadersTest, NoiseWithoutADecimalPointLoadsAsNumbers) {
  nlohmann::json patch = kShortPerturbed;
  patch["imu"]["gyro_noise"] = {{{"type", "openvins"},
                                 {"gyroscope_noise_density", 0.0001},
                                 {"gyroscope_random_walk", 2e-05}}};
  patch["imu"]["accel_noise"] = {{{"type", "openvins"},
                                  {"accelerometer_noise_density", 0.001},
                                  {"accelerometer_random_walk", 3e-07}}};
  const std::string dir = RunExample("tum_corridor_mono", patch);
  EXPECT_THAT(ReadTextFile(dir + "/mav0/imu0/sensor.yaml"),
              HasSubstr("gyroscope_noise_density: 1.0e-04\n"));
  const testing::ToolResult result = CheckFolder(dir);
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr(" 0 failures"));
}

// Transposes the 4x4 block of rows that follows `key:` (the first occurrence after `from`).
void TransposeMatrixAfter(const std::string& path, const std::string& from,
                          const std::string& key) {
  std::string text = ReadTextFile(path);
  size_t at = text.find(key + ":\n", text.find(from));
  ASSERT_NE(at, std::string::npos) << key;
  at = text.find('\n', at) + 1;
  double m[4][4];
  size_t end = at;
  for (int r = 0; r < 4; ++r) {
    const size_t open = text.find('[', end), close = text.find(']', open);
    std::stringstream row(text.substr(open + 1, close - open - 1));
    std::string value;
    for (int c = 0; c < 4 && std::getline(row, value, ','); ++c) m[r][c] = std::stod(value);
    end = text.find('\n', close) + 1;
  }
  std::string rows;
  for (int r = 0; r < 4; ++r) {
    rows += "    - [";
    for (int c = 0; c < 4; ++c) rows += (c ? ", " : "") + std::to_string(m[c][r]);
    rows += "]\n";
  }
  text.replace(at, end - at, rows);
  WriteTextFile(path, text);
}

TEST(CalibrationReadersTest, ATransposedKalibrTransformFailsTheFormatCheck) {
  const std::string dir = RunExample("tum_corridor_stereo", kShortPerturbed);
  ASSERT_EQ(CheckFolder(dir).exit_code, 0);
  TransposeMatrixAfter(dir + "/calibration/camchain-imucam.yaml", "cam1:", "T_cam_imu");
  const testing::ToolResult transposed = CheckFolder(dir);
  EXPECT_EQ(transposed.exit_code, 1) << transposed.output;
  EXPECT_THAT(transposed.output, HasSubstr("cam1.T_cam_imu"));
}

TEST(CalibrationReadersTest, ATransposedOpenVinsTransformFailsTheFormatCheck) {
  const std::string dir = RunExample("tum_corridor_mono", kShortPerturbed);
  TransposeMatrixAfter(dir + "/calibration/kalibr_imucam_chain.yaml", "cam0:", "T_imu_cam");
  const testing::ToolResult transposed = CheckFolder(dir);
  EXPECT_EQ(transposed.exit_code, 1) << transposed.output;
  EXPECT_THAT(transposed.output, HasSubstr("cam0.T_imu_cam"));
}

// A lens that declares none of its external names.
class NamelessLens : public CameraModelImpl<NamelessLens> {
 public:
  struct Params : CameraIntrinsicsParams {
    template <typename V>
    void Fields(V& v) {
      CommonFields(v);
    }
  };
  static absl::StatusOr<std::unique_ptr<NamelessLens>> Create(const Params& params) {
    return std::unique_ptr<NamelessLens>(new NamelessLens(params));
  }
  const char* type() const override { return "test_nameless"; }
  template <typename T>
  bool ProjectT(const Eigen::Matrix<T, 3, 1>& p, Eigen::Matrix<T, 2, 1>* uv) const {
    if (!(p.z() > T(0.0))) return false;
    *uv = ToPixel(T(p.x() / p.z()), T(p.y() / p.z()));
    return true;
  }
  bool UnprojectImpl(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const {
    *bearing = Eigen::Vector3d(ToNormalized(uv).x(), ToNormalized(uv).y(), 1.0).normalized();
    return true;
  }

 private:
  explicit NamelessLens(const Params& p) : CameraModelImpl(p) {}
};

TEST(CalibrationReadersTest, ALensWithoutNamesIsAnErrorBeforeAnythingIsWritten) {
  nlohmann::json patch = {{"duration_s", 1.0}};
  patch["cameras"]["cameras"] = {{{"model", {{"type", "test_nameless"}}}}};
  absl::StatusOr<SceneParams> scene = e2e::ExampleScene("tum_corridor_mono", patch);
  ASSERT_TRUE(scene.ok()) << scene.status();
  const std::string dir = MakeTempDir("nameless") + "/out";
  absl::StatusOr<RunSummary> run = e2e::RunInto(*scene, dir);
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.status().code(), absl::StatusCode::kFailedPrecondition) << run.status();
  EXPECT_THAT(run.status().message(), HasSubstr("\"test_nameless\" declares no Kalibr"));
  EXPECT_FALSE(std::filesystem::exists(dir));
}

// The reference reader for clients (tools/visim_reader.py, numpy) finds what the run summary
// counts, joins the stereo frames and starts at the ground truth of the first IMU stamp.
TEST(ReferenceReaderTest, PythonReaderLoadsTheFolderAsTheSummaryCountsIt) {
  const std::string dir = RunExample("tum_corridor_stereo", {{"duration_s", 3.0}});
  const testing::ToolResult result =
      RunTool("cd tools && " + ReaderPython() + " visim_reader.py " + dir + " 2>&1");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json read = nlohmann::json::parse(result.output);
  const nlohmann::json counts =
      nlohmann::json::parse(ReadTextFile(dir + "/summary.json"))["counts"];
  EXPECT_EQ(read["imu_samples"], counts["imu_samples"]);
  EXPECT_EQ(read["camera_frames"], counts["camera_frames"]);
  EXPECT_EQ(read["observations"], counts["observations"]);
  // Both cameras run at 10 Hz with equal offsets: every frame event holds a stereo pair.
  EXPECT_EQ(read["frame_events"].get<int64_t>() * 2, counts["camera_frames"].get<int64_t>());
  EXPECT_EQ(read["joined_events"], read["frame_events"]);
  EXPECT_TRUE(read["time_ordered"].get<bool>());
  EXPECT_EQ(read["initial_t_ns"], read["first_imu_t_ns"]);
}

// A line the reader cannot parse is named by its file: numpy's own message gives only the row.
// And a features.csv without the true pixels ("true_pixels": false) reads as one with them.
TEST(ReferenceReaderTest, PythonReaderNamesTheFileOfABadLineAndReadsShortFeatures) {
  const std::string dir =
      RunExample("tum_corridor_stereo",
                 {{"duration_s", 3.0}, {"outputs", {{{"type", "euroc"}, {"true_pixels", false}}}}});
  const testing::ToolResult good =
      RunTool("cd tools && " + ReaderPython() + " visim_reader.py " + dir + " 2>&1");
  ASSERT_EQ(good.exit_code, 0) << good.output;
  const nlohmann::json counts =
      nlohmann::json::parse(ReadTextFile(dir + "/summary.json"))["counts"];
  EXPECT_EQ(nlohmann::json::parse(good.output)["observations"], counts["observations"]);
  std::ofstream(dir + "/mav0/cam0/data.csv", std::ios::app) << "junk\n";
  const testing::ToolResult bad =
      RunTool("cd tools && " + ReaderPython() + " visim_reader.py " + dir + " 2>&1");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr(dir + "/mav0/cam0/data.csv: could not convert string 'junk'"));
}

// Ids up to 2^63 - 1 (a large cameras.id_offset) are read exactly by both readers: through a
// double, as they were, ids above 2^53 came out rounded (to a multiple of 1024 near 2^63).
TEST(ReferenceReaderTest, BothReadersReadIdsAbove2To53Exactly) {
  const std::string dir =
      RunExample("tum_corridor_stereo",
                 {{"duration_s", 1.0}, {"cameras", {{"id_offset", 9223372036854000001u}}}});
  uint64_t written = 0;
  for (const char* camera : {"cam0", "cam1"}) {
    std::ifstream features(dir + "/mav0/" + camera + "/features.csv");
    for (std::string line; std::getline(features, line);) {
      if (line.empty() || line[0] == '#') continue;
      written = std::max<uint64_t>(written, std::stoull(line.substr(line.find(',') + 1)));
    }
  }
  ASSERT_GT(written, uint64_t{9223372036854000001u});
  absl::StatusOr<VisimFolder> run = ReadVisimFolder(dir);
  ASSERT_TRUE(run.ok()) << run.status();
  uint64_t read = 0;
  for (const FrameEvent& event : run->frame_events) {
    for (const FrameRecord& frame : event.frames) {
      for (const auto& feature : frame.features) read = std::max(read, feature.id);
    }
  }
  EXPECT_EQ(read, written);
  const testing::ToolResult python =
      RunTool("cd tools && " + ReaderPython() + " visim_reader.py " + dir + " 2>&1");
  ASSERT_EQ(python.exit_code, 0) << python.output;
  EXPECT_EQ(nlohmann::json::parse(python.output)["max_feature_id"].get<uint64_t>(), written);
}

TEST(ReferenceReaderTest, CppReaderReplaysTheFolderInTimeOrderWithStereoJoined) {
  const std::string dir = RunExample("tum_corridor_stereo", {{"duration_s", 3.0}});
  absl::StatusOr<VisimFolder> run = ReadVisimFolder(dir);
  ASSERT_TRUE(run.ok()) << run.status();
  const nlohmann::json counts =
      nlohmann::json::parse(ReadTextFile(dir + "/summary.json"))["counts"];
  EXPECT_EQ(static_cast<int64_t>(run->imu.size()), counts["imu_samples"].get<int64_t>());
  int64_t frames = 0, observations = 0, last_t = INT64_MIN;
  bool ordered = true, last_was_frame = false;
  run->Replay(
      [&](const ImuRecord& imu) {
        // An IMU sample never follows a frame event of the same time.
        ordered = ordered && (imu.t_ns > last_t || (imu.t_ns == last_t && !last_was_frame));
        last_t = imu.t_ns;
        last_was_frame = false;
      },
      [&](const FrameEvent& event) {
        ordered = ordered && event.t_imu_ns >= last_t;
        last_t = event.t_imu_ns;
        last_was_frame = true;
        EXPECT_EQ(event.frames.size(), 2u) << "stereo pair at " << event.t_imu_ns;
        for (const FrameRecord& frame : event.frames) {
          ++frames;
          observations += static_cast<int64_t>(frame.features.size());
        }
      });
  EXPECT_TRUE(ordered);
  EXPECT_EQ(frames, counts["camera_frames"].get<int64_t>());
  EXPECT_EQ(observations, counts["observations"].get<int64_t>());
  absl::StatusOr<TrueStateRecord> initial = run->InitialState();
  ASSERT_TRUE(initial.ok()) << initial.status();
  EXPECT_EQ(initial->t_ns, run->imu.front().t_ns);
  EXPECT_NEAR(initial->q_GI.norm(), 1.0, 1e-9);
}

TEST(PluginShorthandTest, ABareOutputNameIsThatOutputWithItsDefaults) {
  absl::StatusOr<SceneParams> scene = e2e::ExampleScene(
      "tum_corridor_mono", {{"duration_s", 1.0}, {"outputs", {"euroc", "calibration"}}});
  ASSERT_TRUE(scene.ok()) << scene.status();
  ASSERT_EQ(scene->outputs.size(), 2u);
  EXPECT_EQ(scene->outputs[1].config,
            Registry<OutputSink>::Get().Find("calibration")->default_config);
  const std::string dir = MakeTempDir("shorthand") + "/out";
  ASSERT_TRUE(e2e::RunInto(*scene, dir).ok());
  EXPECT_TRUE(std::filesystem::exists(dir + "/mav0/cam0/sensor.yaml"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/calibration/camchain-imucam.yaml"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/groundtruth_tum.txt"));
}

// The resolved scene, without the name and the trajectory file (which an import sets itself).
nlohmann::json Resolved(const nlohmann::json& scene, const std::string& base_dir) {
  absl::StatusOr<SceneParams> params = ReadScene(scene, "scene", base_dir);
  EXPECT_TRUE(params.ok()) << params.status();
  if (!params.ok()) return nullptr;
  nlohmann::json resolved = WriteParams(*params);
  resolved.erase("name");
  resolved["trajectory"].erase("file");
  return resolved;
}

TEST(OpenVinsConfigsTest, EachUneditedConfigImportsIntoASceneThatRuns) {
  for (const char* name : {"rpng_sim", "euroc_mav", "tum_vi"}) {
    SCOPED_TRACE(name);
    absl::StatusOr<OpenVinsConfig> config =
        ReadOpenVinsConfig(absl::StrCat("importers/testdata/", name, "/estimator_config.yaml"));
    ASSERT_TRUE(config.ok()) << config.status();
    nlohmann::json scene = SceneFromOpenVins(*config, name, kTrajectory);
    scene["duration_s"] = 2.0;
    absl::StatusOr<SceneParams> params = ReadScene(scene, "scene", "");
    ASSERT_TRUE(params.ok()) << params.status();
    const std::string dir = MakeTempDir(name) + "/out";
    absl::StatusOr<RunSummary> run = e2e::RunInto(*params, dir);
    ASSERT_TRUE(run.ok()) << run.status();
    EXPECT_GT(run->json["counts"]["observations"].get<int64_t>(), 0) << run->json.dump();
    const testing::ToolResult check = CheckFolder(dir);
    EXPECT_EQ(check.exit_code, 0) << check.output;
  }
}

// OpenVINS's estimator_config.yaml of rpng_sim, pointed at the chain files visim wrote.
absl::StatusOr<OpenVinsConfig> ImportVisimCalibration(const std::string& calib,
                                                      const std::string& suffix) {
  std::string config = ReadTextFile("importers/testdata/rpng_sim/estimator_config.yaml");
  for (const char* key : {"relative_config_imu: \"", "relative_config_imucam: \""}) {
    const size_t at = config.find(key) + std::string(key).size();
    const size_t end = config.find('"', at);
    const std::string file = config.substr(at, end - at);  // kalibr_imu(cam)_chain.yaml
    config.replace(at, end - at, file.substr(0, file.size() - 5) + suffix + ".yaml");
  }
  WriteTextFile(calib + "/estimator_config.yaml", config);
  return ReadOpenVinsConfig(calib + "/estimator_config.yaml");
}

TEST(OpenVinsConfigsTest, VisimsOpenVinsChainFilesImportBackIntoTheSameScene) {
  const std::string dir = RunExample("tum_corridor_stereo", {{"duration_s", 2.0}});
  absl::StatusOr<OpenVinsConfig> config = ImportVisimCalibration(dir + "/calibration", "");
  ASSERT_TRUE(config.ok()) << config.status();
  const nlohmann::json imported = SceneFromOpenVins(*config, "imported", kTrajectory);
  absl::StatusOr<nlohmann::json> original = e2e::ExampleSceneJson("tum_corridor_stereo");
  ASSERT_TRUE(original.ok()) << original.status();
  const nlohmann::json a = Resolved(imported, ""), b = Resolved(*original, "configs");
  EXPECT_EQ(a["cameras"], b["cameras"]);
  EXPECT_EQ(a["imu"], b["imu"]);
}

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::CameraModel, visim::NamelessLens, "test_nameless",
                      "a test lens that declares no external names");
