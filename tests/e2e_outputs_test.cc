// End to end on every example scene of configs/: each file a run writes parses back (EuRoC
// imu0, ground truth, camN features, pointcloud0, TUM file, calibration JSON, Kalibr YAML via
// OpenCV FileStorage), and the counts agree with summary.json and with the sample grids the
// engine documents (IMU at start + k/rate for k >= 1, frames at start + k/rate_cam for k >= 1).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "base/json_file.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "opencv2/core.hpp"
#include "plugins/params.h"
#include "tests/e2e_util.h"
#include "tests/tool_runner.h"

namespace visim::e2e {
namespace {

using ::visim::testing::MakeTempDir;
using ::visim::testing::ReadTextFile;

struct ExampleCase {
  std::string scene;
  double duration_s;  // 0: the whole trajectory (cheap for the IMU-only scene)
};

void PrintTo(const ExampleCase& c, std::ostream* os) {
  *os << c.scene << " (duration " << c.duration_s << " s)";
}

std::string CaseName(const ::testing::TestParamInfo<ExampleCase>& info) { return info.param.scene; }

// Number of k >= 1 with start + round(k * 1e9 / rate) <= end.
int64_t GridCount(int64_t start, int64_t end, double rate_hz) {
  int64_t k = 0;
  while (start + std::llround(static_cast<long double>(k + 1) * 1e9L / rate_hz) <= end) ++k;
  return k;
}

nlohmann::json ParseJsonFileOrDie(const std::string& path) {
  auto parsed = ParseJson(ReadTextFile(path), path);
  EXPECT_TRUE(parsed.ok()) << parsed.status();
  return parsed.ok() ? *parsed : nlohmann::json();
}

// A YAML sequence of numbers (flow list) as a vector.
std::vector<double> YamlList(const cv::FileNode& node) {
  std::vector<double> out;
  for (const auto& v : node) out.push_back(v.real());
  return out;
}

// A YAML sequence of rows.
std::vector<std::vector<double>> YamlRows(const cv::FileNode& node) {
  std::vector<std::vector<double>> out;
  for (const auto& row : node) out.push_back(YamlList(row));
  return out;
}

std::vector<std::vector<double>> Rows(const Eigen::Matrix4d& m) {
  std::vector<std::vector<double>> out(4, std::vector<double>(4));
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out[r][c] = m(r, c);
  }
  return out;
}

// Opens a YAML file the way a user's code would (cv::FileStorage, format detected from the file).
// A file OpenCV refuses is a failure; its text is then read with a "%YAML:1.0" line put in front
// (OpenCV needs that directive), so the checks of its contents still run.
cv::FileStorage OpenYaml(const std::string& path) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (fs.isOpened()) return fs;
    ADD_FAILURE() << path << ": cv::FileStorage cannot open it";
  } catch (const cv::Exception& e) {
    ADD_FAILURE() << path << ": cv::FileStorage refuses it: " << e.what()
                  << " (OpenCV reads YAML only after a \"%YAML:1.0\" first line)";
  }
  return cv::FileStorage("%YAML:1.0\n" + ReadTextFile(path),
                         cv::FileStorage::READ | cv::FileStorage::MEMORY);
}

constexpr const char* kDensityKeys[] = {"gyroscope_noise_density", "gyroscope_random_walk",
                                        "accelerometer_noise_density", "accelerometer_random_walk"};

class ExampleSceneTest : public ::testing::TestWithParam<ExampleCase> {
 protected:
  // One run per example scene, shared by the tests of that scene (each checks one output).
  struct Run {
    SceneParams scene;
    std::string dir;
    RunSummary summary;
  };
  static const Run* RunOf(const ExampleCase& param) {
    static auto* runs = new std::map<std::string, std::unique_ptr<Run>>();
    auto it = runs->find(param.scene);
    if (it != runs->end()) return it->second.get();
    nlohmann::json patch = nlohmann::json::object();
    if (param.duration_s > 0) patch["duration_s"] = param.duration_s;
    absl::StatusOr<SceneParams> scene = ExampleScene(param.scene, patch);
    EXPECT_TRUE(scene.ok()) << scene.status();
    if (!scene.ok()) return nullptr;
    auto run = std::make_unique<Run>();
    run->scene = *scene;
    run->dir = MakeTempDir(param.scene) + "/out";
    absl::StatusOr<RunSummary> summary = RunInto(*scene, run->dir);
    EXPECT_TRUE(summary.ok()) << summary.status();
    if (!summary.ok()) return nullptr;
    run->summary = *std::move(summary);
    return runs->emplace(param.scene, std::move(run)).first->second.get();
  }

  void SetUp() override {
    run_ = RunOf(GetParam());
    ASSERT_NE(run_, nullptr);
    summary_ = ParseJsonFileOrDie(run_->dir + "/summary.json");
  }

  const Run* run_ = nullptr;
  nlohmann::json summary_;
};

// The names every check of one scene's folder reads.
#define VISIM_EXAMPLE_RUN_LOCALS                                                           \
  const ExampleCase& param = GetParam();                                                   \
  (void)param;                                                                             \
  const SceneParams* scene = &run_->scene;                                                 \
  const std::string& dir = run_->dir;                                                      \
  const nlohmann::json& summary = summary_;                                                \
  const nlohmann::json& counts = summary["counts"];                                        \
  const nlohmann::json& outputs = summary["outputs"];                                      \
  const int64_t start = summary["start_ns"].get<int64_t>();                                \
  const int64_t end = summary["end_ns"].get<int64_t>();                                    \
  const int num_cameras = scene->cameras.has_value() ? scene->cameras->cameras.size() : 0; \
  const std::string mav0 = dir + "/mav0";                                                  \
  (void)counts, (void)outputs, (void)start, (void)end, (void)num_cameras, (void)mav0

TEST_P(ExampleSceneTest, SummaryAndResolvedConfig) {
  VISIM_EXAMPLE_RUN_LOCALS;
  // summary.json: the run's summary without the stage times, which live in timing.json.
  nlohmann::json expected_summary = run_->summary.json;
  expected_summary.erase("time_s");
  EXPECT_EQ(summary, expected_summary);
  const nlohmann::json timing = ParseJsonFileOrDie(dir + "/timing.json");
  EXPECT_TRUE(timing.contains("total")) << timing.dump();
  // Every stage has its wall and its CPU time; the stages on the engine's thread add up to no
  // more than the process's CPU (clock granularity aside).
  double stage_cpu_s = 0.0;
  for (const char* stage : {"trajectory", "imu", "map", "cameras", "world", "render", "output"}) {
    ASSERT_TRUE(timing.contains(stage) && timing.contains(std::string(stage) + "_cpu"))
        << stage << ": " << timing.dump();
    stage_cpu_s += timing[std::string(stage) + "_cpu"].get<double>();
  }
  EXPECT_LE(stage_cpu_s, timing["total_cpu"].get<double>() + 1e-3) << timing.dump();
  EXPECT_GE(timing["lookahead_cpu"].get<double>(), 0.0);

  // resolved_config.json reads back into the same scene.
  const nlohmann::json resolved = ParseJsonFileOrDie(dir + "/resolved_config.json");
  absl::StatusOr<SceneParams> reread = ReadScene(resolved, "resolved_config.json", "");
  ASSERT_TRUE(reread.ok()) << reread.status();
  EXPECT_EQ(WriteParams(*reread), WriteParams(*scene));

  const nlohmann::json& built = summary["built"];
  EXPECT_EQ(built["imu"].get<bool>(), scene->imu.has_value());
  EXPECT_EQ(built["cameras"].get<int>(), num_cameras);
  if (param.duration_s > 0) {
    EXPECT_EQ(end - start, std::llround(param.duration_s * 1e9));
  }
}

TEST_P(ExampleSceneTest, EurocImuAndGroundTruth) {
  VISIM_EXAMPLE_RUN_LOCALS;
  if (scene->imu.has_value()) {
    absl::StatusOr<CsvTable> imu = ReadCsv(mav0 + "/imu0/data.csv");
    ASSERT_TRUE(imu.ok()) << imu.status();
    EXPECT_EQ(imu->header.size(), 7u);
    const int64_t n = counts["imu_samples"].get<int64_t>();
    EXPECT_EQ(static_cast<int64_t>(imu->rows()), n);
    EXPECT_EQ(outputs["euroc"]["imu_rows"].get<int64_t>(), n);
    EXPECT_EQ(n, GridCount(start, end, scene->imu->rate_hz));
    for (size_t i = 0; i < imu->rows(); ++i) {
      const int64_t want =
          start + std::llround(static_cast<long double>(i + 1) * 1e9L / scene->imu->rate_hz);
      ASSERT_EQ(imu->first[i], want) << "imu row " << i;
      for (double v : imu->values[i]) ASSERT_TRUE(std::isfinite(v)) << "imu row " << i;
    }

    absl::StatusOr<CsvTable> gt = ReadCsv(mav0 + "/state_groundtruth_estimate0/data.csv");
    ASSERT_TRUE(gt.ok()) << gt.status();
    EXPECT_EQ(gt->header.size(), 17u);
    EXPECT_EQ(outputs["euroc"]["groundtruth_rows"].get<int64_t>(), n);
    ASSERT_EQ(gt->first, imu->first);  // one ground-truth row per IMU sample
    for (size_t i = 0; i < gt->rows(); ++i) {
      const std::vector<double>& r = gt->values[i];
      const double norm = std::sqrt(r[3] * r[3] + r[4] * r[4] + r[5] * r[5] + r[6] * r[6]);
      ASSERT_NEAR(norm, 1.0, 1e-12) << "ground truth row " << i;
      ASSERT_GE(r[3], 0.0) << "quaternion sign, row " << i;
    }
    cv::FileStorage yaml = OpenYaml(mav0 + "/imu0/sensor.yaml");
    ASSERT_TRUE(yaml.isOpened());
    EXPECT_EQ(yaml["rate_hz"].real(), scene->imu->rate_hz);
    EXPECT_EQ(yaml["sensor_type"].string(), "imu");
  } else {
    EXPECT_FALSE(std::filesystem::exists(mav0 + "/imu0"));
    EXPECT_FALSE(std::filesystem::exists(mav0 + "/state_groundtruth_estimate0"));
    EXPECT_EQ(counts["imu_samples"].get<int64_t>(), 0);
  }
}

TEST_P(ExampleSceneTest, EurocMapFramesAndFeatures) {
  VISIM_EXAMPLE_RUN_LOCALS;
  std::map<int64_t, Eigen::Vector3d> map;
  if (num_cameras > 0) {
    absl::StatusOr<CsvTable> cloud = ReadCsv(mav0 + "/pointcloud0/data.csv");
    ASSERT_TRUE(cloud.ok()) << cloud.status();
    EXPECT_EQ(static_cast<int64_t>(cloud->rows()), counts["map_points"].get<int64_t>());
    EXPECT_EQ(outputs["euroc"]["map_rows"].get<int64_t>(), counts["map_points"].get<int64_t>());
    EXPECT_GT(cloud->rows(), 0u);
    for (size_t i = 0; i < cloud->rows(); ++i) {
      const auto& r = cloud->values[i];
      EXPECT_TRUE(map.emplace(cloud->first[i], Eigen::Vector3d(r[0], r[1], r[2])).second)
          << "duplicate map id " << cloud->first[i];
    }
  } else {
    EXPECT_FALSE(std::filesystem::exists(mav0 + "/pointcloud0"));
    EXPECT_EQ(counts["map_points"].get<int64_t>(), 0);
  }
  int64_t observations = 0;
  int64_t frames_with_rows = 0;
  int64_t full_frames = 0;  // frames with num_pts observations
  const int64_t max_id = map.empty() ? 0 : map.rbegin()->first;
  for (int cam = 0; cam < num_cameras; ++cam) {
    const CameraParams& camera = scene->cameras->cameras[cam];
    const std::string cam_dir = mav0 + "/cam" + std::to_string(cam);
    absl::StatusOr<CsvTable> features = ReadCsv(cam_dir + "/features.csv");
    ASSERT_TRUE(features.ok()) << features.status();
    EXPECT_EQ(features->header.size(), 6u);
    observations += static_cast<int64_t>(features->rows());
    const double rate = camera.rate_hz.value_or(scene->camera_rate_hz);
    const int64_t offset = std::llround(camera.time_offset_s * 1e9);
    // Every stamp is on the frame grid (IMU clock start + k / rate, minus the time offset).
    std::set<int64_t> grid;
    for (int64_t k = 1; k <= GridCount(start, end, rate); ++k) {
      grid.insert(start + std::llround(static_cast<long double>(k) * 1e9L / rate) - offset);
    }
    // data.csv lists every frame of the grid, also frames in which nothing was seen.
    {
      std::ifstream frame_list(cam_dir + "/data.csv");
      ASSERT_TRUE(frame_list.is_open()) << cam_dir << "/data.csv";
      std::string line;
      ASSERT_TRUE(std::getline(frame_list, line));
      EXPECT_EQ(line, "#timestamp [ns],filename");
      std::vector<int64_t> listed;
      while (std::getline(frame_list, line)) {
        const size_t comma = line.find(',');
        ASSERT_NE(comma, std::string::npos) << line;
        const std::string stamp = line.substr(0, comma);
        EXPECT_EQ(line.substr(comma + 1), stamp + ".png");
        listed.push_back(std::stoll(stamp));
      }
      EXPECT_EQ(std::set<int64_t>(listed.begin(), listed.end()), grid) << "cam" << cam;
      EXPECT_EQ(listed.size(), grid.size());
      EXPECT_TRUE(std::is_sorted(listed.begin(), listed.end()));
      EXPECT_EQ(
          outputs["euroc"]["frame_rows"].get<int64_t>() >= static_cast<int64_t>(listed.size()),
          true);
    }
    const int width = camera.model.config["width"].get<int>();
    const int height = camera.model.config["height"].get<int>();
    std::map<int64_t, std::set<int64_t>> ids_per_frame;
    for (size_t i = 0; i < features->rows(); ++i) {
      const int64_t t = features->first[i];
      if (i > 0) {
        ASSERT_GE(t, features->first[i - 1]) << "cam" << cam << " row " << i;
      }
      ASSERT_TRUE(grid.count(t)) << "cam" << cam << " stamp " << t << " is off the frame grid";
      const std::vector<double>& r = features->values[i];
      const int64_t id = static_cast<int64_t>(r[0]);
      ASSERT_EQ(static_cast<double>(id), r[0]);
      ASSERT_TRUE(ids_per_frame[t].insert(id).second) << "id " << id << " twice in a frame";
      // u_true, v_true inside the image; the id names a point of the map (pointcloud0).
      EXPECT_GE(r[3], 0.0);
      EXPECT_LE(r[3], width);
      EXPECT_GE(r[4], 0.0);
      EXPECT_LE(r[4], height);
      const int64_t map_id = scene->cameras->use_stereo ? id : id - cam * (max_id + 1);
      auto point = map.find(map_id);
      ASSERT_NE(point, map.end()) << "cam" << cam << " id " << id << " is not in the map";
    }
    for (const auto& [t, ids] : ids_per_frame) {
      EXPECT_LE(static_cast<int>(ids.size()), scene->cameras->num_pts) << "frame " << t;
      if (static_cast<int>(ids.size()) == scene->cameras->num_pts) ++full_frames;
    }
    frames_with_rows += static_cast<int64_t>(ids_per_frame.size());
    EXPECT_GT(ids_per_frame.size(), grid.size() / 2) << "cam" << cam << ": most frames see points";

    cv::FileStorage yaml = OpenYaml(cam_dir + "/sensor.yaml");
    ASSERT_TRUE(yaml.isOpened());
    EXPECT_EQ(yaml["sensor_type"].string(), "camera");
    EXPECT_EQ(yaml["rate_hz"].real(), rate);
    const std::vector<double> t_bs = YamlList(yaml["T_BS"]["data"]);
    ASSERT_EQ(t_bs.size(), 16u);
    for (int k = 0; k < 16; ++k) EXPECT_EQ(t_bs[k], camera.T_IC(k / 4, k % 4));
  }
  EXPECT_EQ(observations, counts["observations"].get<int64_t>());
  if (num_cameras > 0) {
    EXPECT_EQ(outputs["euroc"]["feature_rows"].get<int64_t>(), observations);
    int64_t expected_frames = 0;
    for (const CameraParams& camera : scene->cameras->cameras) {
      expected_frames += GridCount(start, end, camera.rate_hz.value_or(scene->camera_rate_hz));
    }
    EXPECT_EQ(counts["camera_frames"].get<int64_t>(), expected_frames);
    EXPECT_LE(frames_with_rows, expected_frames);
    EXPECT_EQ(counts["frames_below_num_pts"].get<int64_t>(), expected_frames - full_frames);
  } else {
    EXPECT_EQ(counts["camera_frames"].get<int64_t>(), 0);
  }
  for (int cam = num_cameras; cam < 5; ++cam) {
    EXPECT_FALSE(std::filesystem::exists(mav0 + "/cam" + std::to_string(cam)));
  }
}

TEST_P(ExampleSceneTest, TumGroundTruth) {
  VISIM_EXAMPLE_RUN_LOCALS;
  // ---- TUM ground truth: 100 Hz from the start; equal to the EuRoC ground truth where their
  // times coincide. ----
  absl::StatusOr<std::vector<TumPose>> tum = ReadTum(dir + "/groundtruth_tum.txt");
  ASSERT_TRUE(tum.ok()) << tum.status();
  EXPECT_EQ(static_cast<int64_t>(tum->size()), outputs["tum_groundtruth"]["rows"].get<int64_t>());
  EXPECT_EQ(static_cast<int64_t>(tum->size()), GridCount(start, end, 100.0) + 1);
  absl::StatusOr<CsvTable> gt = scene->imu.has_value()
                                    ? ReadCsv(mav0 + "/state_groundtruth_estimate0/data.csv")
                                    : absl::StatusOr<CsvTable>(CsvTable());
  ASSERT_TRUE(gt.ok());
  std::map<int64_t, size_t> gt_row;
  for (size_t i = 0; i < gt->rows(); ++i) gt_row[gt->first[i]] = i;
  int64_t compared = 0;
  for (size_t k = 0; k < tum->size(); ++k) {
    const TumPose& pose = (*tum)[k];
    ASSERT_EQ(pose.t_ns, start + static_cast<int64_t>(k) * 10000000) << "TUM row " << k;
    const double* v = pose.values;
    ASSERT_NEAR(std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]), 1.0, 1e-12);
    auto it = gt_row.find(pose.t_ns);
    if (it == gt_row.end()) continue;
    const std::vector<double>& g = gt->values[it->second];  // p, q (w x y z), ...
    const double tum_in_gt_order[7] = {v[0], v[1], v[2], v[6], v[3], v[4], v[5]};
    for (int c = 0; c < 7; ++c) {
      ASSERT_NEAR(tum_in_gt_order[c], g[c], 1e-12) << "t " << pose.t_ns << " column " << c;
    }
    ++compared;
  }
  if (scene->imu.has_value()) {
    EXPECT_GE(compared, static_cast<int64_t>(tum->size()) - 2);
  }
}

// Calibration: JSON and OpenVINS chain YAML (the Kalibr layout: check_calibration_files.py).
TEST_P(ExampleSceneTest, Calibration) {
  VISIM_EXAMPLE_RUN_LOCALS;
  const std::string calib = dir + "/calibration";
  const nlohmann::json truth = ParseJsonFileOrDie(calib + "/true.json");
  const nlohmann::json perturbed = ParseJsonFileOrDie(calib + "/perturbed.json");
  if (!scene->perturbation.enabled) {
    EXPECT_EQ(truth, perturbed);
  }
  EXPECT_EQ(truth.contains("imu"), scene->imu.has_value());
  EXPECT_EQ(std::filesystem::exists(calib + "/imu.yaml"), scene->imu.has_value());
  EXPECT_EQ(std::filesystem::exists(calib + "/camchain-imucam.yaml"), num_cameras > 0);
  if (scene->imu.has_value()) {
    EXPECT_EQ(truth["imu"], WriteParams(*scene->imu));
    cv::FileStorage kalibr = OpenYaml(calib + "/kalibr_imu_chain.yaml");  // OpenVINS layout
    ASSERT_TRUE(kalibr.isOpened());
    const cv::FileNode imu0 = kalibr["imu0"];
    EXPECT_EQ(imu0["update_rate"].real(), scene->imu->rate_hz);
    EXPECT_EQ(YamlRows(imu0["T_i_b"]), Rows(Eigen::Matrix4d::Identity()));
    const auto& intrinsics = scene->imu->intrinsics;
    for (const auto& [key, m] :
         {std::pair<const char*, const Eigen::Matrix3d*>{"Tw", &intrinsics.Tw},
          {"Ta", &intrinsics.Ta},
          {"R_IMUtoGYRO", &intrinsics.R_IMUtoGYRO},
          {"R_IMUtoACC", &intrinsics.R_IMUtoACC},
          {"Tg", &intrinsics.Tg}}) {
      const auto rows = YamlRows(imu0[key]);
      ASSERT_EQ(rows.size(), 3u) << key;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) EXPECT_EQ(rows[r][c], (*m)(r, c)) << key;
      }
    }
    // The noise densities, where the scene states them (one "openvins" process per chain).
    const nlohmann::json imu_json = WriteParams(*scene->imu);
    for (const auto& [chain, keys] :
         {std::pair<const char*, std::vector<const char*>>{
              "gyro_noise", {"gyroscope_noise_density", "gyroscope_random_walk"}},
          {"accel_noise", {"accelerometer_noise_density", "accelerometer_random_walk"}}}) {
      const nlohmann::json& processes = imu_json[chain];
      if (processes.size() != 1 || processes[0]["type"] != "openvins") continue;
      for (const char* key : keys) {
        if (!processes[0].contains(key)) continue;
        EXPECT_EQ(imu0[key].real(), processes[0][key].get<double>()) << key;
      }
    }
    // The same densities as imu0/sensor.yaml.
    cv::FileStorage sensor = OpenYaml(mav0 + "/imu0/sensor.yaml");
    for (const char* key : kDensityKeys) EXPECT_EQ(sensor[key].real(), imu0[key].real()) << key;
  }
  if (num_cameras > 0) {
    ASSERT_EQ(truth["cameras"].size(), static_cast<size_t>(num_cameras));
    cv::FileStorage kalibr = OpenYaml(calib + "/kalibr_imucam_chain.yaml");  // OpenVINS layout
    ASSERT_TRUE(kalibr.isOpened());
    for (int cam = 0; cam < num_cameras; ++cam) {
      const CameraParams& camera = scene->cameras->cameras[cam];
      const cv::FileNode node = kalibr["cam" + std::to_string(cam)];
      ASSERT_FALSE(node.empty()) << "cam" << cam;
      EXPECT_EQ(YamlRows(node["T_imu_cam"]), Rows(camera.T_IC));
      const nlohmann::json& model = camera.model.config;
      EXPECT_EQ(YamlList(node["intrinsics"]),
                (std::vector<double>{model["fx"], model["fy"], model["cx"], model["cy"]}));
      if (model.contains("distortion")) {
        EXPECT_EQ(YamlList(node["distortion_coeffs"]),
                  model["distortion"].get<std::vector<double>>());
      }
      EXPECT_EQ(YamlList(node["resolution"]),
                (std::vector<double>{model["width"].get<double>(), model["height"].get<double>()}));
      EXPECT_EQ(node["timeshift_cam_imu"].real(), camera.time_offset_s);
      EXPECT_EQ(truth["cameras"][cam]["T_IC"], WriteParams(camera)["T_IC"]);
    }
    EXPECT_TRUE(kalibr["cam" + std::to_string(num_cameras)].empty());
  }
  if (!scene->perturbation.enabled) {
    for (const char* name : {"imu", "camchain-imucam", "kalibr_imu_chain", "kalibr_imucam_chain"}) {
      const std::string a = ReadTextFile(calib + "/" + name + ".yaml");
      EXPECT_EQ(a, ReadTextFile(calib + "/" + name + "_perturbed.yaml")) << name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Configs, ExampleSceneTest,
                         ::testing::Values(ExampleCase{"default", 20.0},
                                           ExampleCase{"imu_only", 0.0},
                                           ExampleCase{"camera_only", 20.0},
                                           ExampleCase{"tum_corridor_mono", 20.0},
                                           ExampleCase{"tum_corridor_stereo", 20.0},
                                           ExampleCase{"tum_corridor_4cams", 20.0},
                                           ExampleCase{"tum_corridor_images", 1.0},
                                           ExampleCase{"tum_corridor_stereo_fisheye_images", 1.0}),
                         CaseName);

// Every scene in configs/ is covered above (a new example scene must be added to the list).
TEST(ExampleSceneList, CoversEveryConfig) {
  std::set<std::string> configs;
  for (const auto& entry : std::filesystem::directory_iterator("configs")) {
    if (entry.path().extension() == ".json") configs.insert(entry.path().stem().string());
  }
  EXPECT_EQ(configs,
            (std::set<std::string>{"default", "imu_only", "camera_only", "tum_corridor_mono",
                                   "tum_corridor_stereo", "tum_corridor_4cams",
                                   "tum_corridor_images", "tum_corridor_stereo_fisheye_images"}));
}

}  // namespace
}  // namespace visim::e2e
