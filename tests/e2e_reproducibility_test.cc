// Reproducibility of whole output folders:
// - the same scene and seeds give byte-identical folders (every file but timing.json), with or
//   without the camera lookahead thread and the output threads, and with every instruction set;
// - another measurement seed changes the noise (imu0 readings, the biases in the ground truth,
//   the noisy pixels) and nothing else: poses, velocities, the map, the true pixels, the
//   selection of observed points and the calibration stay byte for byte;
// - another perturbation seed changes only the perturbed calibration;
// - adding a camera (or any camera at all) leaves imu0/data.csv byte-identical.

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "simd/isa.h"
#include "tests/e2e_util.h"
#include "tests/tool_runner.h"

namespace visim::e2e {
namespace {

using ::visim::testing::MakeTempDir;

constexpr char kImu[] = "mav0/imu0/data.csv";
constexpr char kGroundTruth[] = "mav0/state_groundtruth_estimate0/data.csv";

std::map<std::string, std::string> RunFolder(const std::string& name, const nlohmann::json& patch,
                                             bool camera_lookahead = true,
                                             int output_threads = RunOptions::kAutoOutputThreads) {
  absl::StatusOr<SceneParams> scene = ExampleScene("tum_corridor_stereo", patch);
  EXPECT_TRUE(scene.ok()) << scene.status();
  if (!scene.ok()) return {};
  const std::string dir = MakeTempDir(name) + "/out";
  absl::StatusOr<RunSummary> run = RunInto(*scene, dir, camera_lookahead, output_threads);
  EXPECT_TRUE(run.ok()) << run.status();
  std::map<std::string, std::string> files = ReadFolder(dir);
  EXPECT_EQ(files.erase("timing.json"), 1u);
  return files;
}

std::vector<std::vector<std::string>> Fields(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  for (absl::string_view line : absl::StrSplit(csv, '\n', absl::SkipEmpty())) {
    rows.push_back(absl::StrSplit(line, ','));
  }
  return rows;
}

nlohmann::json Patch(uint64_t measurements, uint64_t perturb) {
  return {{"duration_s", 10.0},
          {"seeds", {{"measurements", measurements}, {"perturb", perturb}}},
          {"perturbation", {{"enabled", true}}}};
}

TEST(ReproducibilityTest, SameSceneAndSeedsGiveByteIdenticalFolders) {
  const auto a = RunFolder("same_a", Patch(0, 0));
  const auto b = RunFolder("same_b", Patch(0, 0));
  ASSERT_GE(a.size(), 10u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [path, bytes] : a) {
    auto other = b.find(path);
    ASSERT_NE(other, b.end()) << path << " missing in the second run";
    EXPECT_TRUE(bytes == other->second) << path << " differs between identical runs";
  }
}

// Computing the frames' visibility on a second thread changes no byte.
TEST(ReproducibilityTest, CameraLookaheadChangesNothing) {
  const auto a = RunFolder("lookahead_off", Patch(0, 0), /*camera_lookahead=*/false);
  const auto b = RunFolder("lookahead_on", Patch(0, 0), /*camera_lookahead=*/true);
  ASSERT_GE(a.size(), 10u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [path, bytes] : a) {
    ASSERT_TRUE(b.count(path)) << path;
    EXPECT_TRUE(bytes == b.at(path)) << path << " differs with the camera lookahead";
  }
}

// Formatting and writing the outputs on threads of their own changes no byte either, however
// many there are: on the main thread, one thread for every file, or several at once (the scene's
// four parts: the IMU file, the ground truth and each camera's files).
TEST(ReproducibilityTest, OutputThreadsChangeNothing) {
  const auto a = RunFolder("output_threads_0", Patch(0, 0), /*camera_lookahead=*/true,
                           /*output_threads=*/0);
  ASSERT_GE(a.size(), 10u);
  for (const int threads : {1, 2, 4}) {
    const auto b = RunFolder(absl::StrCat("output_threads_", threads), Patch(0, 0),
                             /*camera_lookahead=*/true, threads);
    ASSERT_EQ(a.size(), b.size()) << threads << " output threads";
    for (const auto& [path, bytes] : a) {
      ASSERT_TRUE(b.count(path)) << path;
      EXPECT_TRUE(bytes == b.at(path)) << path << " differs with " << threads << " output threads";
    }
  }
}

// Every instruction set the processor has writes the same bytes (the camera kernels, the spline,
// the number formatter's AVX-512 lanes and its blocks of rows), for each set of ground-truth
// columns (their rows are held back in blocks of different sizes).
TEST(ReproducibilityTest, InstructionSetsChangeNothing) {
  for (const char* columns : {"all", "pose_velocity", "biases"}) {
    nlohmann::json patch = Patch(0, 0);
    patch["outputs"] = {{{"type", "euroc"}, {"groundtruth_columns", columns}}};
    std::map<std::string, std::string> first;
    for (const simd::Isa isa : simd::AvailableIsas()) {
      simd::ScopedIsaCap cap(isa);
      const auto b = RunFolder(absl::StrCat("isa_", static_cast<int>(isa), "_", columns), patch);
      if (first.empty()) {
        first = b;
        ASSERT_GE(first.size(), 5u) << columns;
        continue;
      }
      ASSERT_EQ(first.size(), b.size()) << columns;
      for (const auto& [path, bytes] : first) {
        ASSERT_TRUE(b.count(path)) << path;
        EXPECT_TRUE(bytes == b.at(path)) << path << " differs with instruction set "
                                         << static_cast<int>(isa) << ", columns " << columns;
      }
    }
  }
}

// "true_pixels": false leaves out features.csv's last two columns and changes nothing else: the
// rows are the first four fields of the default's, the other data files byte for byte.
TEST(ReproducibilityTest, TruePixelsOffDropsOnlyTheirColumns) {
  nlohmann::json with = Patch(0, 0), without = Patch(0, 0);
  with["outputs"] = {{{"type", "euroc"}}};
  without["outputs"] = {{{"type", "euroc"}, {"true_pixels", false}}};
  const auto a = RunFolder("true_pixels_on", with);
  const auto b = RunFolder("true_pixels_off", without);
  ASSERT_GE(a.size(), 10u);
  ASSERT_EQ(a.size(), b.size());
  int feature_files = 0;
  for (const auto& [path, bytes] : a) {
    ASSERT_TRUE(b.count(path)) << path;
    if (path == "summary.json" || path == "resolved_config.json") continue;
    if (path.find("features.csv") == std::string::npos) {
      EXPECT_TRUE(bytes == b.at(path)) << path << " differs without the true pixels";
      continue;
    }
    ++feature_files;
    const auto rows = Fields(bytes), short_rows = Fields(b.at(path));
    ASSERT_EQ(rows.size(), short_rows.size()) << path;
    ASSERT_GT(rows.size(), 100u) << path;
    EXPECT_EQ(short_rows[0],
              (std::vector<std::string>{"#timestamp [ns]", "feature_id", "u [px]", "v [px]"}));
    for (size_t r = 1; r < rows.size(); ++r) {
      ASSERT_EQ(rows[r].size(), 6u) << path << " row " << r;
      ASSERT_EQ(short_rows[r], std::vector<std::string>(rows[r].begin(), rows[r].begin() + 4))
          << path << " row " << r;
    }
  }
  EXPECT_EQ(feature_files, 2);
}

// Two summary.json texts are the same but for the files and bytes ("contents") of `entry`, which
// follow the bytes of the files that changed.
void ExpectSummariesDifferOnlyInContentsOf(const std::string& a, const std::string& b,
                                           const std::string& entry) {
  nlohmann::json summary_a = nlohmann::json::parse(a), summary_b = nlohmann::json::parse(b);
  summary_a["contents"].erase(entry);
  summary_b["contents"].erase(entry);
  EXPECT_EQ(summary_a, summary_b);
}

TEST(ReproducibilityTest, MeasurementSeedChangesOnlyTheNoise) {
  const auto a = RunFolder("seed_0", Patch(0, 0));
  const auto b = RunFolder("seed_1", Patch(1, 0));
  ASSERT_EQ(a.size(), b.size());
  std::vector<std::string> noisy = {kImu,
                                    kGroundTruth,
                                    "mav0/cam0/features.csv",
                                    "mav0/cam1/features.csv",
                                    "resolved_config.json",
                                    "summary.json"};
  for (const auto& [path, bytes] : a) {
    ASSERT_TRUE(b.count(path)) << path;
    if (std::find(noisy.begin(), noisy.end(), path) != noisy.end()) continue;
    EXPECT_TRUE(bytes == b.at(path)) << path << " changed with the measurement seed";
  }
  ExpectSummariesDifferOnlyInContentsOf(a.at("summary.json"), b.at("summary.json"), "mav0");

  // IMU readings: every row has its stamp, every row's readings differ.
  const auto imu_a = Fields(a.at(kImu)), imu_b = Fields(b.at(kImu));
  ASSERT_EQ(imu_a.size(), imu_b.size());
  ASSERT_GT(imu_a.size(), 1000u);
  for (size_t i = 1; i < imu_a.size(); ++i) {
    ASSERT_EQ(imu_a[i][0], imu_b[i][0]) << "imu row " << i;
    for (int c = 1; c <= 6; ++c) ASSERT_NE(imu_a[i][c], imu_b[i][c]) << "imu row " << i;
  }

  // Ground truth: stamps, positions, quaternions and velocities identical; the biases (the random
  // walk of the measurement noise) differ after the first sample, whose bias is the initial 0.
  const auto gt_a = Fields(a.at(kGroundTruth)), gt_b = Fields(b.at(kGroundTruth));
  ASSERT_EQ(gt_a.size(), gt_b.size());
  for (size_t i = 1; i < gt_a.size(); ++i) {
    for (int c = 0; c <= 10; ++c)
      ASSERT_EQ(gt_a[i][c], gt_b[i][c]) << "gt row " << i << " col " << c;
    if (i >= 2) {
      for (int c = 11; c <= 16; ++c) ASSERT_NE(gt_a[i][c], gt_b[i][c]) << "gt row " << i;
    }
  }

  // Features: the same observations (stamp, id, true pixel) with other noisy pixels.
  for (const char* cam : {"mav0/cam0/features.csv", "mav0/cam1/features.csv"}) {
    const auto fa = Fields(a.at(cam)), fb = Fields(b.at(cam));
    ASSERT_EQ(fa.size(), fb.size()) << cam;
    ASSERT_GT(fa.size(), 100u) << cam;
    for (size_t i = 1; i < fa.size(); ++i) {
      ASSERT_EQ(fa[i].size(), 6u) << cam << " row " << i;
      for (int c : {0, 1, 4, 5}) ASSERT_EQ(fa[i][c], fb[i][c]) << cam << " row " << i;
      ASSERT_NE(fa[i][2], fb[i][2]) << cam << " row " << i;
      ASSERT_NE(fa[i][3], fb[i][3]) << cam << " row " << i;
    }
  }

  // The resolved configs differ only in the seed.
  auto config_a = nlohmann::json::parse(a.at("resolved_config.json"));
  auto config_b = nlohmann::json::parse(b.at("resolved_config.json"));
  EXPECT_EQ(config_b["seeds"]["measurements"], 1);
  config_b["seeds"]["measurements"] = 0;
  EXPECT_EQ(config_a, config_b);
}

TEST(ReproducibilityTest, PerturbSeedChangesOnlyThePerturbedCalibration) {
  const auto a = RunFolder("perturb_0", Patch(0, 0));
  const auto b = RunFolder("perturb_1", Patch(0, 1));
  ASSERT_EQ(a.size(), b.size());
  int changed = 0;
  for (const auto& [path, bytes] : a) {
    ASSERT_TRUE(b.count(path)) << path;
    if (bytes == b.at(path)) continue;
    ++changed;
    const bool perturbed = path.find("perturbed") != std::string::npos;
    EXPECT_TRUE(perturbed || path == "resolved_config.json" || path == "summary.json")
        << path << " changed with the perturbation seed";
  }
  ExpectSummariesDifferOnlyInContentsOf(a.at("summary.json"), b.at("summary.json"), "calibration");
  EXPECT_GE(changed, 3);  // perturbed.json, imu_perturbed.yaml, camchain-imucam_perturbed.yaml
  EXPECT_NE(a.at("calibration/perturbed.json"), b.at("calibration/perturbed.json"));
}

TEST(ReproducibilityTest, AddingACameraLeavesTheImuStreamByteIdentical) {
  const nlohmann::json patch = {{"duration_s", 10.0}};
  std::map<std::string, std::string> imu_files;
  // The IMU-only scene steps the start rule at 0.1 s, as the cameras' period does.
  for (const char* name :
       {"imu_only", "tum_corridor_mono", "tum_corridor_stereo", "tum_corridor_4cams"}) {
    absl::StatusOr<SceneParams> scene = ExampleScene(name, patch);
    ASSERT_TRUE(scene.ok()) << scene.status();
    const std::string dir = MakeTempDir(name) + "/out";
    ASSERT_TRUE(RunInto(*scene, dir).ok()) << name;
    imu_files[name] = ReadFolder(dir)[kImu];
    ASSERT_GT(imu_files[name].size(), 100000u) << name;
  }
  for (const auto& [name, bytes] : imu_files) {
    EXPECT_TRUE(bytes == imu_files["tum_corridor_mono"]) << name << ": imu0/data.csv differs";
  }
}

}  // namespace
}  // namespace visim::e2e
