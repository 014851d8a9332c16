// Calibration perturbation goes through each lens's declared intrinsics and checks the perturbed
// lens by the lens's own rules.

#include "sim/perturbation.h"

#include <vector>

#include "camera/camera_model.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"

namespace visim {
namespace {

using ::testing::HasSubstr;

nlohmann::json OneCamera(const nlohmann::json& model) {
  const nlohmann::json lens = Registry<CameraModel>::Get().Find(model["type"])->default_config;
  nlohmann::json resolved = lens;
  resolved.merge_patch(model);
  return {{"cameras",
           {{{"model", resolved},
             {"time_offset_s", 0.0},
             {"T_IC", {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}}}}}};
}

PerturbationParams Enabled() {
  PerturbationParams params;
  params.enabled = true;
  return params;
}

TEST(PerturbationTest, JittersEveryDeclaredIntrinsicOfEachBuiltInLens) {
  for (const std::string& type : Registry<CameraModel>::Get().Names()) {
    SCOPED_TRACE(type);
    const nlohmann::json truth = OneCamera({{"type", type}});
    nlohmann::json perturbed = truth;
    RandomStream stream(7, "calibration");
    ASSERT_TRUE(PerturbCalibration(Enabled(), &stream, &perturbed).ok());
    const nlohmann::json& a = truth["cameras"][0]["model"];
    const nlohmann::json& b = perturbed["cameras"][0]["model"];
    for (const char* key : {"fx", "fy", "cx", "cy"}) EXPECT_NE(a[key], b[key]) << key;
    ASSERT_EQ(a["distortion"].size(), b["distortion"].size());
    for (size_t i = 0; i < a["distortion"].size(); ++i) {
      EXPECT_NE(a["distortion"][i], b["distortion"][i]) << i;
      EXPECT_LT(std::abs(a["distortion"][i].get<double>() - b["distortion"][i].get<double>()),
                0.05);  // 10 sigma of the default 0.005
    }
    EXPECT_EQ(a["width"], b["width"]);
    EXPECT_EQ(a["type"], b["type"]);
  }
}

TEST(PerturbationTest, APerturbedEucmAlphaOutsideItsRangeIsAnError) {
  nlohmann::json calibration = OneCamera({{"type", "eucm"}, {"distortion", {1.0, 1.1}}});
  PerturbationParams params = Enabled();
  params.distortion = 0.5;
  // Alpha starts at its upper bound: about half the draws leave [0, 1]. Seeds until one does.
  bool caught = false;
  for (uint64_t seed = 0; seed < 16 && !caught; ++seed) {
    nlohmann::json perturbed = calibration;
    RandomStream stream(seed, "calibration");
    const absl::Status status = PerturbCalibration(params, &stream, &perturbed);
    const double alpha = perturbed["cameras"][0]["model"]["distortion"][0].get<double>();
    EXPECT_EQ(status.ok(), alpha >= 0.0 && alpha <= 1.0 &&
                               perturbed["cameras"][0]["model"]["distortion"][1].get<double>() > 0)
        << status;
    if (!status.ok() && !(alpha <= 1.0)) {
      caught = true;
      EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
      EXPECT_THAT(status.message(), HasSubstr("cameras[0].model.distortion[0]"));
      EXPECT_THAT(status.message(), HasSubstr("alpha must be in [0, 1]"));
    }
  }
  EXPECT_TRUE(caught);
}

// Three cameras with offsets of their own: by default one error moves them all (OpenVINS's one
// calib_camimu_dt); with time_offset_per_camera each gets its own. One camera draws the same
// either way.
TEST(PerturbationTest, TheTimeOffsetErrorIsTheRigsUnlessPerCamera) {
  nlohmann::json truth = OneCamera({{"type", "pinhole_radtan"}});
  const std::vector<double> offsets = {0.0, 0.02, -0.013};
  nlohmann::json rig = truth;
  rig["cameras"] = nlohmann::json::array();
  for (double offset : offsets) {
    nlohmann::json camera = truth["cameras"][0];
    camera["time_offset_s"] = offset;
    rig["cameras"].push_back(camera);
  }
  const auto errors = [&](bool per_camera, const nlohmann::json& calibration) {
    PerturbationParams params = Enabled();
    params.time_offset_per_camera = per_camera;
    nlohmann::json perturbed = calibration;
    RandomStream stream(3, "calibration");
    EXPECT_TRUE(PerturbCalibration(params, &stream, &perturbed).ok());
    std::vector<double> e;
    for (size_t i = 0; i < perturbed["cameras"].size(); ++i) {
      e.push_back(perturbed["cameras"][i]["time_offset_s"].get<double>() -
                  calibration["cameras"][i]["time_offset_s"].get<double>());
    }
    return e;
  };
  const std::vector<double> shared = errors(false, rig);
  EXPECT_NE(shared[0], 0.0);
  EXPECT_NEAR(shared[1], shared[0], 1e-15);
  EXPECT_NEAR(shared[2], shared[0], 1e-15);
  const std::vector<double> own = errors(true, rig);
  EXPECT_NE(own[1], own[0]);
  EXPECT_NE(own[2], own[1]);
  EXPECT_EQ(errors(false, truth), errors(true, truth));
}

TEST(PerturbationTest, DisabledLeavesTheCalibrationAlone) {
  const nlohmann::json truth = OneCamera({{"type", "pinhole_radtan"}});
  nlohmann::json copy = truth;
  RandomStream stream(1, "calibration");
  EXPECT_TRUE(PerturbCalibration(PerturbationParams(), &stream, &copy).ok());
  EXPECT_EQ(copy, truth);
}

}  // namespace
}  // namespace visim
