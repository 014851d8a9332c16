// The in-process event stream (sim/simulator.h):
// - events come in non-decreasing IMU-clock time; at equal times the IMU sample comes first, then
//   the frames in camera order; a frame's t_imu = t_cam + time_offset;
// - TrueStateAt at an IMU sample time returns that sample's true biases, and the pose, velocity
//   and biases the EuRoC ground truth file holds for it; between samples the biases are linear;
// - an IMU-only scene builds no map and no camera and emits no frame; a camera-only scene builds
//   no IMU and emits no IMU sample;
// - a trajectory plugin that fails mid-run (EvaluateSorted false inside its own valid range) ends
//   the stream with an error status, and RunScene returns it: no abort.

#include <cmath>
#include <limits>
#include <map>

#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "sim/simulator.h"
#include "tests/e2e_util.h"
#include "tests/tool_runner.h"
#include "trajectory/test/walk_trajectory.h"
#include "trajectory/trajectory.h"

namespace visim::e2e {
namespace {

using ::visim::testing::MakeTempDir;

// A buggy user plugin: valid for 10 s, but its batch evaluation refuses every time after 2 s.
class RejectingTrajectory : public ::visim::testing::WalkTrajectory {
 public:
  using Params = ::visim::testing::NoTrajectoryParams;
  static absl::StatusOr<std::unique_ptr<RejectingTrajectory>> Create(const Params&) {
    return std::make_unique<RejectingTrajectory>();
  }
  bool EvaluateSorted(absl::Span<const TimeNs> times, Derivatives order,
                      Kinematics* out) const override {
    if (!times.empty() && times.back() > 2 * kNanosPerSecond) return false;
    return Trajectory::EvaluateSorted(times, order, out);
  }
};

}  // namespace
}  // namespace visim::e2e

VISIM_REGISTER_PLUGIN(visim::Trajectory, visim::e2e::RejectingTrajectory, "test_rejects_times",
                      "test only: EvaluateSorted fails after 2 s");

namespace visim::e2e {
namespace {

TEST(EventStreamTest, AFailingTrajectoryPluginEndsTheStreamWithAnError) {
  const nlohmann::json json = {{"trajectory", {{"type", "test_rejects_times"}}},
                               {"imu", nlohmann::json::object()},
                               {"start_distance_m", 0.0},
                               {"outputs", nlohmann::json::array()}};
  absl::StatusOr<SceneParams> scene = ReadScene(json, "rejecting scene", "");
  ASSERT_TRUE(scene.ok()) << scene.status();
  absl::StatusOr<std::unique_ptr<Simulator>> sim = Simulator::Create(*scene);
  ASSERT_TRUE(sim.ok()) << sim.status();
  Simulator::Event event;
  int64_t samples = 0;
  while ((*sim)->Next(&event)) ++samples;
  EXPECT_FALSE((*sim)->status().ok());
  EXPECT_NE((*sim)->status().message().find("rejected times inside its own valid range"),
            std::string::npos)
      << (*sim)->status();
  EXPECT_LE(samples, 2 * 400 + 1);  // nothing after the failure at 2 s (400 Hz default)
  EXPECT_FALSE((*sim)->Next(&event)) << "the error is sticky";

  absl::StatusOr<RunSummary> run = RunScene(*scene, RunOptions{});
  EXPECT_FALSE(run.ok());
  EXPECT_EQ(run.status().code(), absl::StatusCode::kInternal) << run.status();
}

std::unique_ptr<Simulator> MakeSimulator(const std::string& name, const nlohmann::json& patch) {
  absl::StatusOr<SceneParams> scene = ExampleScene(name, patch);
  EXPECT_TRUE(scene.ok()) << scene.status();
  if (!scene.ok()) return nullptr;
  absl::StatusOr<std::unique_ptr<Simulator>> sim = Simulator::Create(*scene);
  EXPECT_TRUE(sim.ok()) << sim.status();
  return sim.ok() ? *std::move(sim) : nullptr;
}

// Stereo with cam1 on a 30 Hz clock and cam0 shifted by a time offset: ties between the IMU and
// cam0 (every 0.1 s), between the IMU and cam1 (every 1/30 s rounded to ns where it lands on the
// 2.5 ms grid), and between both cameras (every 0.1 s).
nlohmann::json TieScene() {
  nlohmann::json cameras = ExampleSceneJson("tum_corridor_stereo").value().at("cameras")["cameras"];
  cameras[0]["time_offset_s"] = 0.004;
  cameras[1]["rate_hz"] = 30.0;
  return {{"duration_s", 4.0}, {"cameras", {{"cameras", cameras}}}};
}

TEST(EventStreamTest, TimeOrderWithImuFirstAtTiesThenCameraOrder) {
  auto sim = MakeSimulator("tum_corridor_stereo", TieScene());
  ASSERT_NE(sim, nullptr);
  Simulator::Event event;
  TimeNs last_time = std::numeric_limits<TimeNs>::min();
  int last_kind = -1;  // -1 nothing yet, 0 IMU, 1 + camera id
  int64_t imu = 0, frames = 0, imu_camera_ties = 0, camera_camera_ties = 0;
  std::map<int, int64_t> frames_per_camera;
  while (sim->Next(&event)) {
    ASSERT_NE(event.imu == nullptr, event.frame == nullptr) << "exactly one of imu / frame";
    TimeNs t;
    int kind;
    if (event.imu != nullptr) {
      t = event.imu->t;
      kind = 0;
      ++imu;
    } else {
      t = event.frame->t_imu;
      kind = 1 + event.frame->camera_id;
      const int64_t offset = event.frame->camera_id == 0 ? 4000000 : 0;
      ASSERT_EQ(event.frame->t_imu, event.frame->t_cam + offset);
      ++frames;
      ++frames_per_camera[event.frame->camera_id];
    }
    ASSERT_GE(t, last_time) << "event times go back";
    if (t == last_time) {
      // At equal times: IMU first, then camera 0, camera 1, ...
      ASSERT_GT(kind, last_kind) << "tie at " << t << " ns in the wrong order";
      if (last_kind == 0) ++imu_camera_ties;
      if (last_kind >= 1) ++camera_camera_ties;
    }
    last_time = t;
    last_kind = kind;
  }
  EXPECT_EQ(imu, 1600);
  EXPECT_EQ(frames_per_camera[0], 40);
  EXPECT_EQ(frames_per_camera[1], 120);
  // The tie rule was really exercised.
  EXPECT_GE(imu_camera_ties, 40);
  EXPECT_GE(camera_camera_ties, 1);
  const nlohmann::json summary = sim->Summary();
  EXPECT_EQ(summary["counts"]["imu_samples"].get<int64_t>(), imu);
  EXPECT_EQ(summary["counts"]["camera_frames"].get<int64_t>(), frames);
}

TEST(EventStreamTest, TrueStateBiasesAreTheSampleBiasesAndLinearBetween) {
  auto sim = MakeSimulator("imu_only", {{"duration_s", 30.0}});
  ASSERT_NE(sim, nullptr);
  Simulator::Event event;
  ImuSample previous;
  int64_t n = 0;
  double largest_bias = 0.0;
  while (sim->Next(&event)) {
    ASSERT_NE(event.imu, nullptr);
    const ImuSample s = *event.imu;
    absl::StatusOr<TrueState> state = sim->TrueStateAt(s.t);
    ASSERT_TRUE(state.ok()) << state.status();
    ASSERT_EQ(state->bias_gyro, s.bias_gyro) << "sample " << n;
    ASSERT_EQ(state->bias_accel, s.bias_accel) << "sample " << n;
    ASSERT_EQ(state->t, s.t);
    largest_bias = std::max(largest_bias, s.bias_accel.norm());
    if (n > 0) {
      // Halfway between two samples: the mean of their biases.
      const TimeNs mid = previous.t + (s.t - previous.t) / 2;
      absl::StatusOr<TrueState> half = sim->TrueStateAt(mid);
      ASSERT_TRUE(half.ok()) << half.status();
      const double lambda = static_cast<double>(mid - previous.t) / (s.t - previous.t);
      const Eigen::Vector3d want = (1 - lambda) * previous.bias_accel + lambda * s.bias_accel;
      ASSERT_LE((half->bias_accel - want).norm(), 1e-15 * (1.0 + want.norm())) << "sample " << n;
    }
    // Not yet generated: an error, not a guess.
    EXPECT_FALSE(sim->TrueStateAt(s.t + 10 * kNanosPerSecond).ok());
    previous = s;
    ++n;
  }
  EXPECT_EQ(n, 12000);
  EXPECT_GT(largest_bias, 1e-3);  // the random walk moved, so the check above means something
  EXPECT_FALSE(sim->TrueStateAt(sim->start_time() - 1).ok());
  EXPECT_FALSE(sim->TrueStateAt(sim->end_time() + 1).ok());
}

TEST(EventStreamTest, TrueStateMatchesTheWrittenGroundTruth) {
  const nlohmann::json patch = {{"duration_s", 10.0}};
  absl::StatusOr<SceneParams> scene = ExampleScene("imu_only", patch);
  ASSERT_TRUE(scene.ok()) << scene.status();
  const std::string dir = MakeTempDir("groundtruth") + "/out";
  ASSERT_TRUE(RunInto(*scene, dir).ok());
  absl::StatusOr<CsvTable> gt = ReadCsv(dir + "/mav0/state_groundtruth_estimate0/data.csv");
  ASSERT_TRUE(gt.ok()) << gt.status();

  auto sim = MakeSimulator("imu_only", patch);
  ASSERT_NE(sim, nullptr);
  Simulator::Event event;
  size_t row = 0;
  while (sim->Next(&event)) {
    ASSERT_LT(row, gt->rows());
    ASSERT_EQ(event.imu->t, gt->first[row]);
    absl::StatusOr<TrueState> state = sim->TrueStateAt(event.imu->t);
    ASSERT_TRUE(state.ok()) << state.status();
    const std::vector<double>& g = gt->values[row];
    // Biases: the very numbers written (shortest round-trip text).
    ASSERT_EQ(state->bias_gyro, Eigen::Vector3d(g[10], g[11], g[12])) << "row " << row;
    ASSERT_EQ(state->bias_accel, Eigen::Vector3d(g[13], g[14], g[15])) << "row " << row;
    // Pose and velocity: the same evaluation, so equal to rounding (q up to sign).
    ASSERT_LE((state->p_GI - Eigen::Vector3d(g[0], g[1], g[2])).norm(), 1e-12) << "row " << row;
    ASSERT_LE((state->v_G - Eigen::Vector3d(g[7], g[8], g[9])).norm(), 1e-12) << "row " << row;
    const Eigen::Quaterniond q(g[3], g[4], g[5], g[6]);
    ASSERT_LE(std::abs(std::abs(state->q_GI.dot(q)) - 1.0), 1e-14) << "row " << row;
    ++row;
  }
  EXPECT_EQ(row, gt->rows());
}

TEST(EventStreamTest, ImuOnlySceneBuildsNoMapAndNoCamera) {
  auto sim = MakeSimulator("imu_only", {{"duration_s", 2.0}});
  ASSERT_NE(sim, nullptr);
  const nlohmann::json built = sim->Summary()["built"];
  EXPECT_TRUE(built["imu"].get<bool>());
  EXPECT_EQ(built["cameras"].get<int>(), 0);
  EXPECT_FALSE(built["feature_map"].get<bool>());
  EXPECT_EQ(sim->output_context().map, nullptr);
  EXPECT_EQ(sim->output_context().cameras, nullptr);
  Simulator::Event event;
  int64_t imu = 0;
  while (sim->Next(&event)) {
    ASSERT_EQ(event.frame, nullptr);
    ++imu;
  }
  EXPECT_EQ(imu, 800);
  EXPECT_EQ(sim->Summary()["counts"]["map_points"].get<int64_t>(), 0);
}

TEST(EventStreamTest, CameraOnlySceneBuildsNoImu) {
  auto sim = MakeSimulator("camera_only", {{"duration_s", 2.0}});
  ASSERT_NE(sim, nullptr);
  const nlohmann::json built = sim->Summary()["built"];
  EXPECT_FALSE(built["imu"].get<bool>());
  EXPECT_EQ(built["cameras"].get<int>(), 1);
  EXPECT_TRUE(built["feature_map"].get<bool>());
  EXPECT_EQ(sim->output_context().imu, nullptr);
  Simulator::Event event;
  int64_t frames = 0;
  while (sim->Next(&event)) {
    ASSERT_EQ(event.imu, nullptr);
    ASSERT_NE(event.frame, nullptr);
    ++frames;
    // Without an IMU the true biases are zero.
    absl::StatusOr<TrueState> state = sim->TrueStateAt(event.frame->t_imu);
    ASSERT_TRUE(state.ok()) << state.status();
    EXPECT_EQ(state->bias_gyro, Eigen::Vector3d::Zero());
  }
  EXPECT_EQ(frames, 20);
  const nlohmann::json summary = sim->Summary();
  EXPECT_EQ(summary["counts"]["imu_samples"].get<int64_t>(), 0);
  EXPECT_FALSE(summary.contains("imu_report"));
}

}  // namespace
}  // namespace visim::e2e
