// Memory of the rosbag sink over long runs: the sink alone, fed a synthetic stream (400 Hz IMU
// with ground-truth pose and odometry from an analytic trajectory, a 20 Hz camera with 150
// observations a frame), for 60 s and 600 s of simulated time. Counters:
//   heap_growth_bytes      heap in use at the end of the stream minus half-way through
//   growth_per_written_mb  that growth per MB of bag written in between
//   bag_mb, messages       the bag's size and message count
// The sink keeps one chunk buffer, its compressed copy and the open chunk's index; what grows is
// one chunk-info entry (~100 bytes) per finished chunk (768 KiB before compression).
//
//   bazel run //sim/outputs:rosbag_benchmark

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "imu/imu.h"
#include "plugins/registry.h"
#include "rig/camera_rig.h"
#include "sim/camera_frame.h"
#include "sim/output_sink.h"
#include "trajectory/trajectory.h"

namespace visim {
namespace {

size_t HeapInUse() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

void BM_RosbagStreamMemory(benchmark::State& state) {
  const int64_t seconds = state.range(0);
  const std::string dir = std::filesystem::temp_directory_path().string() + "/visim_bag_bench";
  auto trajectory = Registry<Trajectory>::Get().Create({{"type", "lissajous"}});
  if (!trajectory.ok()) return state.SkipWithError("no lissajous trajectory");
  CameraRigParams rig;
  ImuParams imu;
  const nlohmann::json calibration = {{"cameras", {WriteParams(rig.cameras[0])}}};
  std::vector<CameraObservation> observations(150);
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    auto sink = Registry<OutputSink>::Get().Create({{"type", "rosbag"}});
    if (!sink.ok()) return state.SkipWithError(std::string(sink.status().message()).c_str());
    OutputContext context;
    context.dir = dir;
    context.trajectory = trajectory->get();
    context.imu = &imu;
    context.cameras = &rig;
    context.calibration_true = calibration;
    if (absl::Status opened = (*sink)->Open(context); !opened.ok()) {
      return state.SkipWithError(std::string(opened.message()).c_str());
    }
    const int64_t samples = seconds * 400;
    size_t heap_at_half = 0;
    double bag_bytes_at_half = 0;
    ImuSample s;
    for (int64_t i = 0; i < samples; ++i) {
      s.t = 1000000000 + i * 2500000;  // 400 Hz, integer ns
      // The truth comes with the sample, as the IMU stream writes it.
      Kinematics truth;
      (*trajectory)->Evaluate(s.t, Derivatives::kVelocity, &truth);
      s.R_GI = truth.R_GI;
      s.p_GI = truth.p_GI;
      s.v_G = truth.v_G;
      s.w_true = truth.w_I;
      s.wm = Eigen::Vector3d(std::sin(i * 1e-3), std::cos(i * 1e-3), 0.1);
      s.am = Eigen::Vector3d(0.2, std::sin(i * 2e-3), 9.81);
      (*sink)->OnImu(s);
      if (i % 20 == 0) {  // a 20 Hz frame
        for (size_t k = 0; k < observations.size(); ++k) {
          CameraObservation& o = observations[k];
          o.feature_id = (static_cast<uint64_t>(i / 20) + k) % 5000;  // ids recur across frames
          o.uv_true = Eigen::Vector2d(100 + 3.0 * k, 50 + (i / 20 + k) % 380);
          o.uv_noisy = o.uv_true + Eigen::Vector2d(0.3, -0.2);
        }
        (*sink)->OnFrame({0, s.t, s.t, &observations});
      }
      if (i == samples / 2) {
        heap_at_half = HeapInUse();
        bag_bytes_at_half = static_cast<double>(std::filesystem::file_size(dir + "/dataset.bag"));
      }
    }
    const double heap_growth = static_cast<double>(HeapInUse()) - static_cast<double>(heap_at_half);
    nlohmann::json summary;
    if (!(*sink)->Close(&summary).ok()) return state.SkipWithError("close failed");
    const double bag_bytes = static_cast<double>(std::filesystem::file_size(dir + "/dataset.bag"));
    state.counters["heap_growth_bytes"] = heap_growth;
    state.counters["bag_mb"] = bag_bytes / 1e6;
    state.counters["messages"] = summary["rosbag"]["messages"].get<double>();
    state.counters["growth_per_written_mb"] =
        heap_growth / std::max(1e-9, (bag_bytes - bag_bytes_at_half) / 1e6);
  }
  std::filesystem::remove_all(dir);
}

BENCHMARK(BM_RosbagStreamMemory)
    ->Arg(60)
    ->Arg(600)
    ->Arg(1800)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace visim
