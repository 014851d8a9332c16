// Per-sample cost of the IMU and of each noise process.
//
//   bazel run -c opt //imu:imu_benchmark
//
// "ns_per_sample" is the time of one IMU sample (both channels). BM_Imu* run the whole IMU
// (kinematics from the trajectory via EvaluateSorted, specific force, intrinsics, noise chains)
// in batches of 400 samples into a reused buffer; BM_ImuOnCorridorSpline uses the OpenVINS
// cumulative B-spline (//trajectory:bspline_se3) of the TUM corridor. BM_NoiseProcess runs one
// process on one channel (3 axes) per sample, both phases.

#include <memory>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "imu/imu.h"
#include "imu/imu_static_trajectory.h"
#include "noise/noise_process.h"
#include "noise/random_stream.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/pose_file.h"

namespace visim {
namespace {

constexpr char kCorridor[] = "trajectory/testdata/tum_corridor1_t0ns_qnorm.txt";

const Trajectory& CorridorSpline() {
  static const Trajectory* spline = [] {
    auto poses = ReadTumPoseFile(kCorridor);
    VISIM_CHECK(poses.ok()) << poses.status().message();
    auto s = BsplineSe3Trajectory::FromPoses(*std::move(poses));
    VISIM_CHECK(s.ok()) << s.status().message();
    return s->release();
  }();
  return *spline;
}

const Trajectory& Still() {
  static const Trajectory* still = new ImuStaticTrajectory({0, 1000000 * kNanosPerSecond});
  return *still;
}

ImuParams WithIntrinsics(ImuParams params) {
  params.intrinsics.Tw << 1.01, 0, 0, 0.002, 0.99, 0, -0.003, 0.001, 1.02;
  params.intrinsics.Ta << 0.98, 0, 0, 0.004, 1.03, 0, 0.001, -0.002, 1.005;
  params.intrinsics.Tg << 1e-3, 2e-4, 0, 0, -1e-3, 3e-4, 5e-4, 0, 2e-3;
  return params;
}

ImuParams NoiseFree() {
  ImuParams params;
  params.gyro_noise.clear();
  params.accel_noise.clear();
  return params;
}

void RunImu(benchmark::State& state, const Trajectory& trajectory, const ImuParams& params) {
  std::vector<ImuSample> buffer(400);
  auto make = [&] {
    auto imu = Imu::Create(params, RandomStream(0, "imu0"), trajectory.valid_range().begin);
    VISIM_CHECK(imu.ok()) << imu.status().message();
    return std::move(imu).value();
  };
  std::unique_ptr<Imu> imu = make();
  int64_t samples = 0;
  for (auto _ : state) {
    auto n = imu->Generate(trajectory, absl::MakeSpan(buffer));
    if (*n < buffer.size()) {
      state.PauseTiming();
      imu = make();  // end of the trajectory: start over
      state.ResumeTiming();
    }
    samples += static_cast<int64_t>(*n);
    benchmark::DoNotOptimize(buffer.data());
  }
  state.SetItemsProcessed(samples);
  state.counters["ns_per_sample"] =
      benchmark::Counter(static_cast<double>(samples) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ImuOnCorridorSpline(benchmark::State& state) {
  RunImu(state, CorridorSpline(), ImuParams());
}
void BM_ImuOnCorridorSplineWithIntrinsics(benchmark::State& state) {
  RunImu(state, CorridorSpline(), WithIntrinsics(ImuParams()));
}
void BM_ImuOnCorridorSplineNoiseFree(benchmark::State& state) {
  RunImu(state, CorridorSpline(), NoiseFree());
}
void BM_ImuStatic(benchmark::State& state) { RunImu(state, Still(), ImuParams()); }
void BM_ImuStaticNoiseFree(benchmark::State& state) { RunImu(state, Still(), NoiseFree()); }
BENCHMARK(BM_ImuOnCorridorSpline);
BENCHMARK(BM_ImuOnCorridorSplineWithIntrinsics);
BENCHMARK(BM_ImuOnCorridorSplineNoiseFree);
BENCHMARK(BM_ImuStatic);
BENCHMARK(BM_ImuStaticNoiseFree);

const std::vector<nlohmann::json>& ProcessConfigs() {
  static const auto* configs = new std::vector<nlohmann::json>{
      {{"type", "white"}, {"noise_density", 1e-3}},
      {{"type", "random_walk"}, {"random_walk", 1e-4}},
      {{"type", "openvins"}, {"noise_density", 1e-3}, {"random_walk", 1e-4}},
      {{"type", "gauss_markov"}, {"sigma", 1e-3}, {"tau", 10.0}},
      {{"type", "constant_bias"}, {"sigma", 1e-3}},
      {{"type", "quantization"}, {"lsb", 1e-4}},
      {{"type", "saturation"}, {"range", 0.5}},
  };
  return *configs;
}

void BM_NoiseProcess(benchmark::State& state) {
  const nlohmann::json& config = ProcessConfigs()[state.range(0)];
  state.SetLabel(config["type"].get<std::string>());
  auto process = Registry<NoiseProcess>::Get().Create(config);
  VISIM_CHECK(process.ok()) << process.status().message();
  RandomStream stream(1, "bench");
  (*process)->Start(0.0025, &stream);
  RandomStream signal(2, "signal");
  Eigen::Vector3d base(signal.Normal(), signal.Normal(), signal.Normal());
  for (auto _ : state) {
    Eigen::Vector3d value = base, bias = Eigen::Vector3d::Zero();
    (*process)->AddToSample(&stream, &value, &bias);
    (*process)->Propagate(&stream);
    benchmark::DoNotOptimize(value);
    benchmark::DoNotOptimize(bias);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NoiseProcess)->DenseRange(0, 6);

void BM_RandomStreamNormal(benchmark::State& state) {
  RandomStream stream(1, "bench");
  for (auto _ : state) benchmark::DoNotOptimize(stream.Normal());
}
void BM_RandomStreamNextU64(benchmark::State& state) {
  RandomStream stream(1, "bench");
  for (auto _ : state) benchmark::DoNotOptimize(stream.NextU64());
}
// Blocks of 3 (a noise process's axes) and of 256 (the rig's pixel noise).
void BM_RandomStreamNormals(benchmark::State& state) {
  RandomStream stream(1, "bench");
  const int n = static_cast<int>(state.range(0));
  std::vector<double> values(n);
  for (auto _ : state) {
    stream.Normals(values.data(), n);
    benchmark::DoNotOptimize(values.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(n * state.iterations());
}
BENCHMARK(BM_RandomStreamNormal);
BENCHMARK(BM_RandomStreamNormals)->Arg(3)->Arg(256);
BENCHMARK(BM_RandomStreamNextU64);

}  // namespace
}  // namespace visim
