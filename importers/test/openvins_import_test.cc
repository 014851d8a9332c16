// Importing OpenVINS configs: the rpng_sim config gives the same scene as the hand-written one in
// configs/, the other real configs import into valid scenes, and bad files give clear errors
// naming the file (empty files, duplicate blocks); Kalibr files without "%YAML:1.0" are read.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "base/json_file.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "importers/openvins_config.h"
#include "importers/openvins_scene.h"
#include "sim/scene.h"

namespace visim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kTrajectory[] = "trajectory/testdata/tum_corridor1_t0ns_qnorm.txt";

// The resolved form of a scene, with the free-text name and the trajectory path set aside.
nlohmann::json Resolved(const nlohmann::json& scene, const std::string& base_dir) {
  auto params = ReadScene(scene, "scene", base_dir);
  EXPECT_TRUE(params.ok()) << params.status();
  if (!params.ok()) return nullptr;
  nlohmann::json resolved = WriteParams(*params);
  resolved.erase("name");
  resolved["trajectory"].erase("file");
  return resolved;
}

TEST(OpenVinsImportTest, RpngSimEqualsHandWrittenStereoScene) {
  auto config = ReadOpenVinsConfig("importers/testdata/rpng_sim/estimator_config.yaml");
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->cameras.size(), 2u);  // its max_cameras
  const nlohmann::json imported = SceneFromOpenVins(*config, "imported", kTrajectory);
  auto hand_written = ReadJsonFile("configs/tum_corridor_stereo.json");
  ASSERT_TRUE(hand_written.ok()) << hand_written.status();
  EXPECT_EQ(Resolved(imported, ""), Resolved(*hand_written, "configs"));
}

TEST(OpenVinsImportTest, RpngSimWithOneCameraEqualsMonoScene) {
  auto config = ReadOpenVinsConfig("importers/testdata/rpng_sim/estimator_config.yaml");
  ASSERT_TRUE(config.ok()) << config.status();
  config->cameras.resize(1);
  const nlohmann::json imported = SceneFromOpenVins(*config, "imported", kTrajectory);
  auto hand_written = ReadJsonFile("configs/tum_corridor_mono.json");
  ASSERT_TRUE(hand_written.ok()) << hand_written.status();
  EXPECT_EQ(Resolved(imported, ""), Resolved(*hand_written, "configs"));
}

TEST(OpenVinsImportTest, EurocAndTumViImportAsValidScenes) {
  auto euroc = ReadOpenVinsConfig("importers/testdata/euroc_mav/estimator_config.yaml");
  ASSERT_TRUE(euroc.ok()) << euroc.status();
  const nlohmann::json euroc_scene = Resolved(SceneFromOpenVins(*euroc, "euroc", kTrajectory), "");
  ASSERT_FALSE(euroc_scene.is_null());
  EXPECT_EQ(euroc_scene["cameras"]["cameras"][0]["model"]["type"], "pinhole_radtan");
  EXPECT_EQ(euroc_scene["cameras"]["num_pts"], 200);

  auto tum_vi = ReadOpenVinsConfig("importers/testdata/tum_vi/estimator_config.yaml");
  ASSERT_TRUE(tum_vi.ok()) << tum_vi.status();
  const nlohmann::json tum_scene = Resolved(SceneFromOpenVins(*tum_vi, "tum_vi", kTrajectory), "");
  ASSERT_FALSE(tum_scene.is_null());
  EXPECT_EQ(tum_scene["cameras"]["cameras"].size(), 2u);
  EXPECT_EQ(tum_scene["cameras"]["cameras"][1]["model"]["type"], "equidistant");
  EXPECT_EQ(tum_scene["cameras"]["cameras"][1]["model"]["width"], 512);
  // TUM-VI's chain gives Kalibr's T_cam_imu; the scene holds its inverse. Row 0 of cam0's
  // T_cam_imu is [-0.99952504, 0.02961534, -0.00852233, 0.04727988]: that is column 0 of R_IC.
  const nlohmann::json& T = tum_scene["cameras"]["cameras"][0]["T_IC"];
  EXPECT_NEAR(T[0][0].get<double>(), -0.9995250378696743, 1e-15);
  EXPECT_NEAR(T[1][0].get<double>(), 0.029615343885863205, 1e-15);
  Eigen::Matrix4d T_IC;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T_IC(r, c) = T[r][c].get<double>();
  Eigen::Matrix4d T_CI;
  T_CI << -0.9995250378696743, 0.029615343885863205, -0.008522328211654736, 0.04727988224914392,
      0.0075019185074052044, -0.03439736061393144, -0.9993800792498829, -0.047443232143367084,
      -0.02989013031643309, -0.998969345370175, 0.03415885127385616, -0.0681999605066297, 0, 0, 0,
      1;
  EXPECT_LT((T_IC * T_CI - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-6);
}

class BadConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/bad_openvins";
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    for (const char* f :
         {"estimator_config.yaml", "kalibr_imu_chain.yaml", "kalibr_imucam_chain.yaml"}) {
      std::filesystem::copy_file(std::string("importers/testdata/rpng_sim/") + f, dir_ + "/" + f);
    }
  }
  void Replace(const std::string& file, const std::string& from, const std::string& to) {
    std::ifstream in(dir_ + "/" + file);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(dir_ + "/" + file) << text;
  }
  std::string dir_;
};

// OpenVINS reads cam0's timeshift_cam_imu alone and uses it for every camera: so does the
// imported scene, and each camera's offset traces to that line.
TEST_F(BadConfigTest, EveryCameraTakesCam0sTimeOffsetAsOpenVinsDoes) {
  Replace("kalibr_imucam_chain.yaml", "  rostopic: /cam0/image_raw\n",
          "  rostopic: /cam0/image_raw\n  timeshift_cam_imu: 0.02\n");
  Replace("kalibr_imucam_chain.yaml", "  rostopic: /cam1/image_raw\n",
          "  rostopic: /cam1/image_raw\n  timeshift_cam_imu: -0.013\n");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_TRUE(config.ok()) << config.status();
  ASSERT_GE(config->cameras.size(), 2u);
  EXPECT_EQ(config->cameras[1].timeshift_cam_imu, -0.013);  // read, but not what OpenVINS uses
  const nlohmann::json scene = SceneFromOpenVins(*config, "n", "");
  for (const nlohmann::json& camera : scene["cameras"]["cameras"]) {
    EXPECT_EQ(camera["time_offset_s"].get<double>(), 0.02);
  }
  EXPECT_THAT(ImportedFrom(*config, "cameras.cameras[1].time_offset_s"),
              HasSubstr(": cam0.timeshift_cam_imu"));
}

TEST_F(BadConfigTest, MissingChainFileIsNotFoundAndNamesIt) {
  std::filesystem::remove(dir_ + "/kalibr_imu_chain.yaml");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_EQ(config.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(config.status().message(), HasSubstr("kalibr_imu_chain.yaml"));
  // With the key and line that named it, and the path it was looked for at.
  EXPECT_THAT(config.status().message(),
              HasSubstr("estimator_config.yaml:112: relative_config_imu: " + dir_ +
                        "/kalibr_imu_chain.yaml: cannot open file"));
}

TEST_F(BadConfigTest, AListOfTheWrongLengthSaysHowLongItIs) {
  Replace("kalibr_imucam_chain.yaml", "intrinsics: [458.654, 457.296, 367.215, 248.375]",
          "intrinsics: [458.654, 457.296, 367.215]");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(config.status().message(),
              HasSubstr("cam0.intrinsics: expected a list of 4 numbers, found a list of 3 values"));
}

TEST_F(BadConfigTest, UnknownDistortionModelIsRejected) {
  Replace("kalibr_imucam_chain.yaml", "distortion_model: radtan", "distortion_model: fov");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(config.status().message(), HasSubstr("cam0.distortion_model"));
}

TEST_F(BadConfigTest, OtherKalibrCameraModelsAreRejected) {
  Replace("kalibr_imucam_chain.yaml", "camera_model: pinhole", "camera_model: omni");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(config.status().message(), HasSubstr("kalibr_imucam_chain.yaml:"));
  EXPECT_THAT(config.status().message(), HasSubstr(": cam0.camera_model: \"omni\" is not pinhole"));
}

TEST_F(BadConfigTest, WrongValueKindNamesKey) {
  Replace("estimator_config.yaml", "sim_freq_imu: 400", "sim_freq_imu: \"fast\"");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(config.status().message(),
              HasSubstr("sim_freq_imu: expected a number, found \"fast\" (quoted or tagged: a "
                        "string)"));
}

// A flag is YAML's word or OpenCV's 0 / 1, quoted or not; anything else names the key.
TEST_F(BadConfigTest, FlagsReadAsWordsOrZeroOneQuotedOrNot) {
  std::string previous = "use_stereo: true";
  for (const auto& [text, expected] :
       std::vector<std::pair<std::string, bool>>{{"false", false},
                                                 {"1", true},
                                                 {"0", false},
                                                 {"\"1\"", true},
                                                 {"'0'", false},
                                                 {"\"False\"", false},
                                                 {"TRUE", true}}) {
    const std::string now = "use_stereo: " + text;
    Replace("estimator_config.yaml", previous, now);
    previous = now;
    auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
    ASSERT_TRUE(config.ok()) << text << ": " << config.status();
    EXPECT_EQ(config->use_stereo, expected) << text;
  }
  Replace("estimator_config.yaml", previous, "use_stereo: yes please");
  auto refused = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(refused.status().message(), HasSubstr("use_stereo: expected true or false"));
}

TEST_F(BadConfigTest, MissingExtrinsicsIsAnError) {
  Replace("kalibr_imucam_chain.yaml", "T_imu_cam", "T_other");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(config.status().message(), HasSubstr("cam0: needs T_imu_cam"));
}

// A key missing from a block is named at the block's key (`cam0:`), not at its first entry.
TEST_F(BadConfigTest, MissingKeyIsNamedAtItsBlocksLine) {
  Replace("kalibr_imucam_chain.yaml", "intrinsics", "intrinsics_not");
  std::ifstream in(dir_ + "/kalibr_imucam_chain.yaml");
  int line = 0, cam0_line = 0;
  for (std::string text; std::getline(in, text) && cam0_line == 0;) {
    ++line;
    if (text.rfind("cam0:", 0) == 0) cam0_line = line;
  }
  ASSERT_GT(cam0_line, 0);
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(std::string(config.status().message()),
              HasSubstr(absl::StrCat("kalibr_imucam_chain.yaml:", cam0_line,
                                     ": cam0.intrinsics is missing")));
}

TEST_F(BadConfigTest, TooFewCamerasForMaxCameras) {
  Replace("estimator_config.yaml", "max_cameras: 2", "max_cameras: 5");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(config.status().message(), HasSubstr("no cam4"));
  // Where the count was given, as well as the chain that falls short.
  EXPECT_THAT(config.status().message(),
              HasSubstr("max_cameras is 5 (" + dir_ + "/estimator_config.yaml:"));
}

// A copy of the EuRoC config set in a fresh folder, with `edit` applied to the files' texts
// (file name -> new text), so each case below changes one thing.
std::string EurocCopy(const std::string& name, const std::map<std::string, std::string>& edit) {
  const std::string dir = std::string(std::getenv("TEST_TMPDIR")) + "/" + name;
  std::filesystem::create_directories(dir);
  for (const char* file :
       {"estimator_config.yaml", "kalibr_imu_chain.yaml", "kalibr_imucam_chain.yaml"}) {
    std::ifstream in(std::string("importers/testdata/euroc_mav/") + file);
    std::stringstream text;
    text << in.rdbuf();
    auto it = edit.find(file);
    std::ofstream(dir + "/" + file) << (it == edit.end() ? text.str() : it->second);
  }
  return dir;
}

std::string Text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Kalibr writes its YAML without OpenCV's "%YAML:1.0" line; OpenVINS reads such files, and so
// does the importer (it was a raw OpenCV parse error).
TEST(OpenVinsImportTest, KalibrYamlWithoutDirectiveIsRead) {
  std::string chain = Text("importers/testdata/euroc_mav/kalibr_imucam_chain.yaml");
  ASSERT_EQ(chain.rfind("%YAML:1.0\n", 0), 0u);
  chain.erase(0, chain.find('\n') + 1);
  const std::string dir = EurocCopy("no_directive", {{"kalibr_imucam_chain.yaml", chain}});
  auto config = ReadOpenVinsConfig(dir + "/estimator_config.yaml");
  ASSERT_TRUE(config.ok()) << config.status();
  auto original = ReadOpenVinsConfig("importers/testdata/euroc_mav/estimator_config.yaml");
  ASSERT_TRUE(original.ok()) << original.status();
  ASSERT_EQ(config->cameras.size(), original->cameras.size());
  EXPECT_EQ(config->cameras[0].intrinsics, original->cameras[0].intrinsics);
  EXPECT_EQ(config->cameras[0].T_imu_cam, original->cameras[0].T_imu_cam);
}

// An empty file was an OpenCV assertion in the message.
TEST(OpenVinsImportTest, EmptyFileIsAVisimError) {
  const std::string dir = EurocCopy("empty", {{"kalibr_imu_chain.yaml", ""}});
  auto config = ReadOpenVinsConfig(dir + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_EQ(config.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(config.status().message()),
              HasSubstr(dir + "/kalibr_imu_chain.yaml: the file is empty"));
  EXPECT_THAT(std::string(config.status().message()), Not(HasSubstr("OpenCV")));
}

// An absolute relative_config_imucam was appended to the config's folder.
TEST(OpenVinsImportTest, AbsoluteChainPathIsTakenAsItIs) {
  const std::string chains = EurocCopy("chains", {});
  std::string estimator = Text("importers/testdata/euroc_mav/estimator_config.yaml");
  const std::string key = "relative_config_imucam: \"kalibr_imucam_chain.yaml\"";
  const size_t at = estimator.find(key);
  ASSERT_NE(at, std::string::npos);
  estimator.replace(at, key.size(),
                    "relative_config_imucam: \"" + chains + "/kalibr_imucam_chain.yaml\"");
  const std::string dir = EurocCopy("absolute", {{"estimator_config.yaml", estimator},
                                                 {"kalibr_imucam_chain.yaml", "not: used"}});
  auto config = ReadOpenVinsConfig(dir + "/estimator_config.yaml");
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->cameras.size(), 2u);  // EuRoC's max_cameras, from the chain in `chains`
}

// OpenCV keeps the last of two cam0: blocks; the importer refuses them, naming both lines.
TEST(OpenVinsImportTest, DuplicateCameraBlockNamesBothLines) {
  std::string chain = Text("importers/testdata/euroc_mav/kalibr_imucam_chain.yaml");
  const size_t cam0 = chain.find("\ncam0:");
  ASSERT_NE(cam0, std::string::npos);
  const int first_line =
      1 + static_cast<int>(std::count(chain.begin(), chain.begin() + cam0 + 1, '\n'));
  const std::string block = chain.substr(cam0 + 1);
  if (chain.back() != '\n') chain += '\n';
  const int lines = static_cast<int>(std::count(chain.begin(), chain.end(), '\n'));
  chain += block;
  const int second_line = lines + 1;
  const std::string dir = EurocCopy("duplicate", {{"kalibr_imucam_chain.yaml", chain}});
  auto config = ReadOpenVinsConfig(dir + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(std::string(config.status().message()),
              HasSubstr(absl::StrCat(dir, "/kalibr_imucam_chain.yaml:", second_line,
                                     ": cam0 is given twice (first at line ", first_line, ")")));
}

}  // namespace

// One file of the EuRoC set replaced by `text`, and the message the import must refuse it with.
struct RefusedCase {
  const char* file;
  const char* text;
  const char* message;
};

// Each case, in a folder of its own (`name` and its index), is refused with its message.
template <size_t N>
void ExpectEachRefused(const std::string& name, const RefusedCase (&cases)[N]) {
  int i = 0;
  for (const RefusedCase& c : cases) {
    const std::string dir = EurocCopy(absl::StrCat(name, i++), {{c.file, c.text}});
    auto config = ReadOpenVinsConfig(dir + "/estimator_config.yaml");
    ASSERT_FALSE(config.ok()) << c.text;
    EXPECT_EQ(config.status().code(), absl::StatusCode::kInvalidArgument) << c.text;
    EXPECT_THAT(std::string(config.status().message()), HasSubstr(c.message)) << c.text;
  }
}

// A scalar or a list where a block of keys belongs (found by the fuzz target) was an uncaught
// OpenCV assertion in FileNode::operator[]: an abort.
TEST(OpenVinsImportTest, ScalarOrListWhereAMappingBelongsIsAnError) {
  const RefusedCase cases[] = {
      {"kalibr_imu_chain.yaml", "imu0: 3\n", "kalibr_imu_chain.yaml:1: imu0: expected a mapping"},
      {"kalibr_imu_chain.yaml", "imu0: [1, 2]\n", "imu0: expected a mapping"},
      {"kalibr_imucam_chain.yaml", "cam0: \"x\"\ncam1: 1\n", "cam0: expected a mapping"},
      {"kalibr_imucam_chain.yaml", "- 1\n- 2\n",
       "kalibr_imucam_chain.yaml:1: expected a mapping of keys at the top (`key: value` lines), "
       "found a list"},
      {"estimator_config.yaml", "- 1\n", "estimator_config.yaml:1: expected a mapping of keys"},
      {"estimator_config.yaml", "# only a comment\n",
       "estimator_config.yaml: expected a mapping of keys at the top (`key: value` lines), found "
       "no value"},
      {"kalibr_imu_chain.yaml", "just text\n",
       "kalibr_imu_chain.yaml:1: expected a mapping of "
       "keys at the top (`key: value` lines), found a "
       "single value"},
  };
  ExpectEachRefused("not_a_mapping_", cases);
}

// Files that OpenCV 4.6's FileStorage never returned on (an indented list followed by a key and a
// list at the left margin, with or without a line that looks like a document marker) or threw
// std::length_error on (found by the fuzz target, when the importer used OpenCV) are YAML errors
// that name the file and the line.
TEST(OpenVinsImportTest, FilesThatHungOrThrewInOpenCvAreYamlErrors) {
  const RefusedCase cases[] = {
      {"kalibr_imucam_chain.yaml", "%YAML:1.0\n  - 1\nTa:\n  - 1\n",
       "kalibr_imucam_chain.yaml:3:1: not valid YAML: did not find expected <document start>"},
      {"kalibr_imucam_chain.yaml", "%YAML:1.0\n    - [ 0.0 ]\n----Y%M\n",
       "kalibr_imucam_chain.yaml:3:1: not valid YAML"},
      {"estimator_config.yaml", " k:)\n :", "estimator_config.yaml:2:2: not valid YAML"},
  };
  ExpectEachRefused("opencv_hang_", cases);
}

// A resolution beyond an int was cast to one (undefined behaviour, found by the fuzz target).
TEST(OpenVinsImportTest, ResolutionMustBeWholePixels) {
  const std::string chain = Text("importers/testdata/euroc_mav/kalibr_imucam_chain.yaml");
  const std::string key = "resolution: [752, 480]";
  const size_t at = chain.find(key);
  ASSERT_NE(at, std::string::npos);
  const int line = 1 + static_cast<int>(std::count(chain.begin(), chain.begin() + at, '\n'));
  int i = 0;
  for (const char* bad : {"[7e37, 480]", "[752.5, 480]", "[0, 480]", "[752, -480]"}) {
    std::string edited = chain;
    edited.replace(at, key.size(), std::string("resolution: ") + bad);
    const std::string dir =
        EurocCopy(absl::StrCat("resolution_", i++), {{"kalibr_imucam_chain.yaml", edited}});
    auto config = ReadOpenVinsConfig(dir + "/estimator_config.yaml");
    ASSERT_FALSE(config.ok()) << bad;
    EXPECT_THAT(std::string(config.status().message()),
                HasSubstr(absl::StrCat("kalibr_imucam_chain.yaml:", line,
                                       ": cam0.resolution: expected a width and a height in whole "
                                       "pixels")))
        << bad;
  }
}

// OpenCV's first line is found after a byte order mark and before a lone "\r"; a file of it alone
// is empty; OpenVINS's "calibrated" IMU model is its "kalibr".
TEST(OpenVinsImportTest, DirectiveLineBomCarriageReturnsAndCalibrated) {
  std::string estimator = Text("importers/testdata/euroc_mav/estimator_config.yaml");
  std::string cr_only = estimator;
  std::replace(cr_only.begin(), cr_only.end(), '\n', '\r');
  std::string imu = Text("importers/testdata/euroc_mav/kalibr_imu_chain.yaml");
  const std::string model = "model: \"kalibr\"";
  const size_t at = imu.find(model);
  ASSERT_NE(at, std::string::npos);
  imu.replace(at, model.size(), "model: calibrated");
  const std::string dir = EurocCopy("bom_cr", {{"estimator_config.yaml", "\xEF\xBB\xBF" + cr_only},
                                               {"kalibr_imu_chain.yaml", imu}});
  auto config = ReadOpenVinsConfig(dir + "/estimator_config.yaml");
  ASSERT_TRUE(config.ok()) << config.status();
  auto original = ReadOpenVinsConfig("importers/testdata/euroc_mav/estimator_config.yaml");
  ASSERT_TRUE(original.ok()) << original.status();
  EXPECT_EQ(config->max_cameras, original->max_cameras);
  EXPECT_EQ(config->num_pts, 200);  // line 81 of the file
  EXPECT_EQ(config->num_pts, original->num_pts);
  EXPECT_EQ(config->imu.model, "kalibr");

  const std::string only = EurocCopy("directive_only", {{"kalibr_imu_chain.yaml", "%YAML:1.0"}});
  auto empty = ReadOpenVinsConfig(only + "/estimator_config.yaml");
  ASSERT_FALSE(empty.ok());
  EXPECT_THAT(std::string(empty.status().message()),
              HasSubstr("kalibr_imu_chain.yaml: the file is empty"));
}

// A value of the wrong kind is named with its line; comments after values are not part of them.
TEST(OpenVinsImportTest, WrongValuesNameTheirLine) {
  std::string estimator = Text("importers/testdata/euroc_mav/estimator_config.yaml");
  const std::string key = "max_cameras: 2";
  const size_t at = estimator.find(key);
  ASSERT_NE(at, std::string::npos);
  const int line =
      1 + static_cast<int>(std::count(estimator.begin(), estimator.begin() + at, '\n'));
  estimator.replace(at, key.size(), "max_cameras: 2.5");
  const std::string dir = EurocCopy("fraction", {{"estimator_config.yaml", estimator}});
  auto config = ReadOpenVinsConfig(dir + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(std::string(config.status().message()),
              HasSubstr(absl::StrCat("estimator_config.yaml:", line,
                                     ": max_cameras: expected a whole number")));
  // The original reads, its inline comments left out of the strings.
  auto original = ReadOpenVinsConfig("importers/testdata/euroc_mav/estimator_config.yaml");
  ASSERT_TRUE(original.ok()) << original.status();
  EXPECT_EQ(original->cameras[0].distortion_model, "radtan");
  EXPECT_EQ(original->max_cameras, 2);
  EXPECT_TRUE(original->use_stereo);
}

// Every value of the imported scene traces back to the line of the key that gave it, for each
// real config set; the values no key gives (names, plugin types, sim_* keys a file leaves to
// OpenVINS's defaults) trace to nothing.
void CollectLeaves(const nlohmann::json& json, const std::string& path,
                   std::vector<std::string>* leaves) {
  if (json.is_object()) {
    for (const auto& [key, value] : json.items()) {
      CollectLeaves(value, path.empty() ? key : path + "." + key, leaves);
    }
  } else if (json.is_array() && !json.empty() && json[0].is_object()) {
    for (size_t i = 0; i < json.size(); ++i) {
      CollectLeaves(json[i], absl::StrCat(path, "[", i, "]"), leaves);
    }
  } else {
    leaves->push_back(path);
  }
}

// Line `line` (from 1) of `file`.
std::string LineOf(const std::string& file, int line) {
  std::ifstream in(file);
  std::string text;
  for (int i = 0; i < line && std::getline(in, text); ++i) {
  }
  return text;
}

TEST(OpenVinsImportTest, EveryImportedValueNamesTheLineThatGaveIt) {
  for (const char* set : {"rpng_sim", "euroc_mav", "tum_vi"}) {
    const std::string folder = absl::StrCat("importers/testdata/", set, "/");
    auto config = ReadOpenVinsConfig(folder + "estimator_config.yaml");
    ASSERT_TRUE(config.ok()) << set << ": " << config.status();
    std::vector<std::string> leaves;
    CollectLeaves(SceneFromOpenVins(*config, "n", ""), "", &leaves);
    std::string files;  // the set's three files, to tell a key left out from one missed
    for (const char* file :
         {"estimator_config.yaml", "kalibr_imu_chain.yaml", "kalibr_imucam_chain.yaml"}) {
      std::ifstream in(folder + file);
      files += std::string(std::istreambuf_iterator<char>(in), {});
    }
    for (const std::string& leaf : leaves) {
      const std::string key = ImportedKey(*config, leaf);
      if (key.empty()) {
        // Only what no key gives: names and plugin types.
        const bool no_key =
            leaf == "name" || absl::EndsWith(leaf, ".type") || absl::EndsWith(leaf, "].name");
        EXPECT_TRUE(no_key) << set << ": " << leaf << " traces to no key";
        continue;
      }
      const std::string from = ImportedFrom(*config, leaf);
      if (from.empty()) {
        // OpenVINS's default: the files do not give the key.
        EXPECT_THAT(files, Not(HasSubstr(key.substr(key.find('.') + 1) + ":")))
            << set << ": " << leaf << " -> " << key << " is in the files but was not traced";
        continue;
      }
      // "file:line: key": that line of that file holds the key (its last part, for a block's).
      const size_t line_at = from.find(':'), key_at = from.find(": ");
      ASSERT_NE(key_at, std::string::npos) << from;
      EXPECT_EQ(from.substr(key_at + 2), key);
      EXPECT_THAT(LineOf(from.substr(0, line_at), std::atoi(from.c_str() + line_at + 1)),
                  HasSubstr(key.substr(key.find('.') + 1) + ":"))
          << set << ": " << leaf << " -> " << from;
    }
  }
  // A value from the Kalibr chain names that file and its block's key.
  auto rpng = ReadOpenVinsConfig("importers/testdata/rpng_sim/estimator_config.yaml");
  ASSERT_TRUE(rpng.ok());
  const std::string distortion = ImportedFrom(*rpng, "cameras.cameras[1].model.distortion[2]");
  EXPECT_THAT(distortion, HasSubstr("kalibr_imucam_chain.yaml:"));
  EXPECT_THAT(distortion, HasSubstr(": cam1.distortion_coeffs"));
  EXPECT_EQ(ImportedFrom(*rpng, "cameras.cameras[7].model.fx"), "");  // no such camera
  EXPECT_EQ(ImportedFrom(*rpng, "imu.rate"), "");                     // not a path of the scene
}

TEST_F(BadConfigTest, SceneErrorsNameTheLineOfTheKeyThatGaveTheValue) {
  Replace("estimator_config.yaml", "sim_freq_imu: 400", "sim_freq_imu: -400");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_TRUE(config.ok()) << config.status();
  const absl::Status traced = ReadScene(SceneFromOpenVins(*config, "n", kTrajectory),
                                        "imported scene", "", ImportedLocator(*config))
                                  .status();
  ASSERT_FALSE(traced.ok());
  EXPECT_EQ(traced.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(traced.message()),
              HasSubstr("imu.rate_hz: -400 is out of range: must be > 0 (given at " + dir_ +
                        "/estimator_config.yaml:"));
  EXPECT_THAT(std::string(traced.message()), HasSubstr(": sim_freq_imu)"));
}

}  // namespace visim
