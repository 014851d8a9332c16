// Importing OpenVINS configs: the rpng_sim config gives the same scene as the hand-written one in
// configs/, the other real configs import into valid scenes, and bad files give clear errors.

#include <filesystem>
#include <fstream>

#include "base/json_file.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "importers/openvins_config.h"
#include "importers/openvins_scene.h"
#include "sim/scene.h"

namespace visim {
namespace {

using ::testing::HasSubstr;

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

TEST_F(BadConfigTest, MissingChainFileIsNotFoundAndNamesIt) {
  std::filesystem::remove(dir_ + "/kalibr_imu_chain.yaml");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_EQ(config.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(config.status().message(), HasSubstr("kalibr_imu_chain.yaml"));
}

TEST_F(BadConfigTest, UnknownDistortionModelIsRejected) {
  Replace("kalibr_imucam_chain.yaml", "distortion_model: radtan", "distortion_model: fov");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(config.status().message(), HasSubstr("cam0.distortion_model"));
}

TEST_F(BadConfigTest, WrongValueKindNamesKey) {
  Replace("estimator_config.yaml", "sim_freq_imu: 400", "sim_freq_imu: \"fast\"");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(config.status().message(), HasSubstr("sim_freq_imu: expected a number"));
}

TEST_F(BadConfigTest, MissingExtrinsicsIsAnError) {
  Replace("kalibr_imucam_chain.yaml", "T_imu_cam", "T_other");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(config.status().message(), HasSubstr("cam0.needs T_imu_cam"));
}

TEST_F(BadConfigTest, TooFewCamerasForMaxCameras) {
  Replace("estimator_config.yaml", "max_cameras: 2", "max_cameras: 5");
  auto config = ReadOpenVinsConfig(dir_ + "/estimator_config.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(config.status().message(), HasSubstr("no cam4"));
}

}  // namespace
}  // namespace visim
