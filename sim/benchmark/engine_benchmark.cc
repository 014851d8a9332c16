// End-to-end cost of a scene: build (spline, map), IMU, cameras, and optionally writing the
// EuRoC folder. Scenes are the example configs with their trajectory file replaced as needed.
//
//   bazel run //sim:engine_benchmark -- [--udel_file=udel_neighborhood.txt] [--duration_s=S]
//
// --udel_file adds the udel_neighborhood case (a 4 MB file not kept in the repo); --duration_s
// shortens every scene (the smoke test uses it).

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "base/json_file.h"
#include "benchmark/benchmark.h"
#include "plugins/registry.h"
#include "sim/output_sink.h"
#include "sim/run.h"
#include "sim/scene.h"

namespace visim {
namespace {

std::string g_udel_file;
double g_duration_s = 0.0;

// `outputs` replaces the scene's outputs unless null; `patch` is merged in last (RFC 7386).
SceneParams LoadScene(const std::string& config, const std::string& trajectory_file,
                      const nlohmann::json& outputs = nullptr,
                      const nlohmann::json& patch = nlohmann::json::object()) {
  auto json = ReadJsonFile(config);
  if (!json.ok()) std::abort();
  if (!trajectory_file.empty()) (*json)["trajectory"]["file"] = trajectory_file;
  if (!outputs.is_null()) (*json)["outputs"] = outputs;
  if (g_duration_s > 0) (*json)["duration_s"] = g_duration_s;
  json->merge_patch(patch);
  auto scene = ReadScene(*json, config, "configs");
  if (!scene.ok()) {
    std::fprintf(stderr, "%s\n", std::string(scene.status().message()).c_str());
    std::abort();
  }
  return *scene;
}

void RunOnce(benchmark::State& state, const SceneParams& scene, bool write) {
  RunOptions options;
  const std::string out = std::filesystem::temp_directory_path().string() + "/visim_engine_bench";
  if (write) options.out_dir = out;
  int64_t observations = 0, imu = 0;
  for (auto _ : state) {
    auto summary = RunScene(scene, options);
    if (!summary.ok()) {
      state.SkipWithError(std::string(summary.status().message()).c_str());
      return;
    }
    observations = summary->json["counts"]["observations"].get<int64_t>();
    imu = summary->json["counts"]["imu_samples"].get<int64_t>();
    const nlohmann::json& t = summary->json["time_s"];
    for (const char* stage : {"trajectory", "map", "imu", "cameras", "world", "render", "output"}) {
      state.counters[std::string("s_") + stage] = t.value(stage, 0.0);
    }
  }
  state.counters["imu_samples"] = static_cast<double>(imu);
  state.counters["observations"] = static_cast<double>(observations);
  std::error_code ec;
  std::filesystem::remove_all(out, ec);
}

void BM_TumCorridorMono_NoWrite(benchmark::State& state) {
  RunOnce(state, LoadScene("configs/tum_corridor_mono.json", ""), false);
}
void BM_TumCorridorMono_WriteEuroc(benchmark::State& state) {
  RunOnce(state, LoadScene("configs/tum_corridor_mono.json", ""), true);
}
// The EuRoC folder alone against a bag of the same measurements (IMU, ground truth at every
// IMU sample, features, plus per-frame CameraInfo), each compression.
void BM_TumCorridorMono_WriteEurocFolderOnly(benchmark::State& state) {
  RunOnce(state, LoadScene("configs/tum_corridor_mono.json", "", {{{"type", "euroc"}}}), true);
}
void WriteRosbag(benchmark::State& state, const char* compression) {
  if (Registry<OutputSink>::Get().Find("rosbag") == nullptr) {
    state.SkipWithError("built without the rosbag output (no ROS bag libraries)");
    return;
  }
  // Ground truth as a pose (odometry off): the EuRoC folder writes no second copy either.
  const nlohmann::json bag = {
      {"type", "rosbag"}, {"compression", compression}, {"odometry_topic", ""}};
  RunOnce(state, LoadScene("configs/tum_corridor_mono.json", "", nlohmann::json::array({bag})),
          true);
}
void BM_TumCorridorMono_WriteRosbagLz4(benchmark::State& state) { WriteRosbag(state, "lz4"); }
void BM_TumCorridorMono_WriteRosbagNone(benchmark::State& state) { WriteRosbag(state, "none"); }
void BM_TumCorridorMono_WriteRosbagBz2(benchmark::State& state) { WriteRosbag(state, "bz2"); }
// The tum_corridor trajectory in a textured room with cam0 images at 10 Hz, PNGs written.
void BM_TumCorridorImages_WriteEuroc(benchmark::State& state) {
  RunOnce(state, LoadScene("configs/tum_corridor_images.json", ""), true);
}
void BM_TumCorridorStereo_NoWrite(benchmark::State& state) {
  RunOnce(state, LoadScene("configs/tum_corridor_stereo.json", ""), false);
}
void BM_ImuOnly_NoWrite(benchmark::State& state) {
  RunOnce(state, LoadScene("configs/imu_only.json", ""), false);
}
void BM_UdelNeighborhoodMono_NoWrite(benchmark::State& state) {
  if (g_udel_file.empty()) {
    state.SkipWithError("no --udel_file given");
    return;
  }
  RunOnce(state, LoadScene("configs/tum_corridor_mono.json", g_udel_file), false);
}
// The first tenth of udel_neighborhood (101.7 s of 1017 s), the map stepped over the whole file
// (extent "trajectory", OpenVINS's way) or only as far as the simulated span sees ("simulated").
void UdelTenth(benchmark::State& state, const char* extent) {
  if (g_udel_file.empty()) {
    state.SkipWithError("no --udel_file given");
    return;
  }
  const nlohmann::json patch = {{"duration_s", g_duration_s > 0 ? g_duration_s : 101.7},
                                {"feature_map", {{"extent", extent}}}};
  RunOnce(state, LoadScene("configs/tum_corridor_mono.json", g_udel_file, nullptr, patch), false);
}
void BM_UdelNeighborhoodMono_Tenth_WholeMap_NoWrite(benchmark::State& state) {
  UdelTenth(state, "trajectory");
}
void BM_UdelNeighborhoodMono_Tenth_SpanMap_NoWrite(benchmark::State& state) {
  UdelTenth(state, "simulated");
}

BENCHMARK(BM_TumCorridorMono_NoWrite)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TumCorridorMono_WriteEuroc)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TumCorridorMono_WriteEurocFolderOnly)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TumCorridorMono_WriteRosbagLz4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TumCorridorMono_WriteRosbagNone)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TumCorridorMono_WriteRosbagBz2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TumCorridorImages_WriteEuroc)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_TumCorridorStereo_NoWrite)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ImuOnly_NoWrite)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_UdelNeighborhoodMono_NoWrite)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_UdelNeighborhoodMono_Tenth_WholeMap_NoWrite)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_UdelNeighborhoodMono_Tenth_SpanMap_NoWrite)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace visim

int main(int argc, char** argv) {
  // Our own flags first; the rest goes to Google Benchmark.
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--udel_file=", 12) == 0) {
      visim::g_udel_file = argv[i] + 12;
    } else if (std::strncmp(argv[i], "--duration_s=", 13) == 0) {
      visim::g_duration_s = std::atof(argv[i] + 13);
    } else {
      rest.push_back(argv[i]);
    }
  }
  // `bazel run` starts in the runfiles tree; the configs are there, a user's file is not.
  if (const char* cwd = std::getenv("BUILD_WORKING_DIRECTORY");
      cwd != nullptr && !visim::g_udel_file.empty() && visim::g_udel_file[0] != '/') {
    visim::g_udel_file = std::string(cwd) + "/" + visim::g_udel_file;
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
