// Speed of the camera path: lens projection per point, and whole camera workloads (map generation
// plus every frame) at the scale of OpenVINS's tum_corridor and udel_neighborhood runs.
//
//   bazel run //rig:camera_benchmark
//
// Figures and the machine they came from: docs/performance/cameras.md.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "Eigen/Geometry"
#include "benchmark/benchmark.h"
#include "camera/camera_model.h"
#include "features/feature_map.h"
#include "features/feature_map_generator.h"
#include "features/visibility.h"
#include "noise/random_stream.h"
#include "plugins/registry.h"
#include "rig/camera_rig.h"
#include "simd/isa.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/trajectory.h"

namespace visim {
namespace {

// With --benchmark_repetitions, also report the fastest repetition: on a shared machine the
// minimum is the figure least disturbed by other jobs.
double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

std::unique_ptr<CameraModel> MakeModel(const char* type) {
  auto model = Registry<CameraModel>::Get().Create({{"type", type}});
  VISIM_CHECK(model.ok()) << model.status().message();
  return std::move(model).value();
}

// 4096 points that project into the image (a grid of pixels unprojected to 1..5 m).
std::vector<Eigen::Vector3d> InImagePoints(const CameraModel& model) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < 64; ++j) {
      Eigen::Vector3d b;
      const Eigen::Vector2d uv((i + 0.5) * model.width() / 64.0, (j + 0.5) * model.height() / 64.0);
      VISIM_CHECK(model.Unproject(uv, &b));
      points.push_back((1.0 + (i * 64 + j) % 5) * b);
    }
  }
  return points;
}

// One virtual Project() call per point (what a generic caller pays).
void BM_ProjectSingle(benchmark::State& state, const char* type) {
  const auto model = MakeModel(type);
  const std::vector<Eigen::Vector3d> points = InImagePoints(*model);
  size_t i = 0;
  Eigen::Vector2d uv;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model->Project(points[i], &uv));
    benchmark::DoNotOptimize(uv);
    i = (i + 1) & 4095;
  }
}

// The hot path: one ProjectBatch() call for 4096 points; reported per point.
void BM_ProjectBatch(benchmark::State& state, const char* type) {
  const auto model = MakeModel(type);
  const std::vector<Eigen::Vector3d> points = InImagePoints(*model);
  std::vector<Eigen::Vector2d> uv(points.size());
  std::vector<uint8_t> valid(points.size());
  for (auto _ : state) {
    model->ProjectBatch(points, uv.data(), valid.data());
    benchmark::DoNotOptimize(uv.data());
    benchmark::ClobberMemory();
  }
  state.counters["per_point"] = benchmark::Counter(
      static_cast<double>(points.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

BENCHMARK_CAPTURE(BM_ProjectSingle, pinhole_radtan, "pinhole_radtan")
    ->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_ProjectSingle, equidistant, "equidistant")->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_ProjectBatch, pinhole, "pinhole")->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_ProjectBatch, pinhole_radtan, "pinhole_radtan")->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_ProjectBatch, equidistant, "equidistant")->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_ProjectBatch, double_sphere, "double_sphere")->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_ProjectBatch, eucm, "eucm")->ComputeStatistics("min", Min);

// 4096 pixels spread over the image (a low-discrepancy sequence), as the random-rays map draws
// them.
std::vector<Eigen::Vector2d> ImagePixels(const CameraModel& model) {
  std::vector<Eigen::Vector2d> pixels;
  for (int i = 0; i < 4096; ++i) {
    const double a = i * 0.6180339887498949 - std::floor(i * 0.6180339887498949);
    const double b = i * 0.7548776662466927 - std::floor(i * 0.7548776662466927);
    pixels.emplace_back(a * model.width(), b * model.height());
  }
  return pixels;
}

// Unprojection, per pixel: one virtual Unproject() call each, or one UnprojectBatch() call for
// all (radtan runs its Newton iteration on lanes of pixels there).
template <bool kBatch>
void Unproject(benchmark::State& state, const char* type) {
  const auto model = MakeModel(type);
  const std::vector<Eigen::Vector2d> pixels = ImagePixels(*model);
  std::vector<Eigen::Vector3d> bearings(pixels.size());
  std::vector<uint8_t> valid(pixels.size());
  for (auto _ : state) {
    if (kBatch) {
      model->UnprojectBatch(pixels, bearings.data(), valid.data());
    } else {
      for (size_t i = 0; i < pixels.size(); ++i)
        valid[i] = model->Unproject(pixels[i], &bearings[i]);
    }
    benchmark::DoNotOptimize(bearings.data());
    benchmark::ClobberMemory();
  }
  state.counters["per_pixel"] = benchmark::Counter(
      static_cast<double>(pixels.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_UnprojectSingle(benchmark::State& state, const char* type) {
  Unproject<false>(state, type);
}
void BM_UnprojectBatch(benchmark::State& state, const char* type) { Unproject<true>(state, type); }
BENCHMARK_CAPTURE(BM_UnprojectSingle, pinhole_radtan, "pinhole_radtan")
    ->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_UnprojectBatch, pinhole_radtan, "pinhole_radtan")
    ->ComputeStatistics("min", Min);

// A camera's visibility query is set up once per camera and run: the field-of-view bounds it
// finds from the lens (a fixed cost of every run, per camera).
void BM_VisibilityQuerySetup(benchmark::State& state, const char* type) {
  const auto model = MakeModel(type);
  for (auto _ : state) {
    VisibilityQuery query(model.get(), VisibilityLimits{0.1, 40.0});
    benchmark::DoNotOptimize(&query);
  }
}

BENCHMARK_CAPTURE(BM_VisibilityQuerySetup, pinhole_radtan, "pinhole_radtan")
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_VisibilityQuerySetup, equidistant, "equidistant")
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("min", Min);

std::unique_ptr<CameraRig> DefaultMonoRig() {
  auto params = ReadParams<CameraRigParams>(nlohmann::json::object(), "", "rig");
  VISIM_CHECK(params.ok());
  auto rig = CameraRig::Create(*params, 10.0, 0);
  VISIM_CHECK(rig.ok()) << rig.status().message();
  return std::move(rig).value();
}

// Map generation (random_rays, OpenVINS defaults) plus every 10 Hz frame of one camera over the
// whole trajectory: the camera work of an OpenVINS simulator run. With `lookahead`, the frames'
// visibility runs on a second thread (CameraRig::StartLookahead); the per-frame work counters
// then stay 0 (they count this thread's queries).
void RunCameraWorkload(benchmark::State& state, const Trajectory& trajectory,
                       double cell_size = FeatureMap::kDefaultCellSize, bool lookahead = false) {
  auto generator = Registry<FeatureMapGenerator>::Get().Create(
      {{"type", "random_rays"}, {"cell_size", cell_size}});
  VISIM_CHECK(generator.ok());
  size_t frames = 0, observations = 0, map_size = 0, candidates = 0, visible = 0, scanned = 0;
  double map_seconds = 0.0;
  int64_t runs = 0;
  std::vector<CameraObservation> frame;
  frame.reserve(256);
  for (auto _ : state) {
    auto rig = DefaultMonoRig();  // fresh track state; construction is part of the run
    MapGenerationContext context{&trajectory, rig->MapCameras(), 0};
    const auto map_start = std::chrono::steady_clock::now();
    auto map = (*generator)->Generate(context);
    map_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - map_start).count();
    ++runs;
    VISIM_CHECK(map.ok()) << map.status().message();
    const TimeRange range = trajectory.valid_range();
    frames = observations = candidates = visible = scanned = 0;
    const std::vector<TimeNs> stamps = rig->FrameStamps(0, range.begin, range.end);
    if (lookahead) rig->StartLookahead(0, stamps, trajectory, *map);
    for (TimeNs t : stamps) {
      rig->Observe(0, t, trajectory, *map, &frame);
      ++frames;
      observations += frame.size();
      candidates += rig->last_candidates(0);
      visible += rig->last_visible(0);
      scanned += rig->last_scanned(0);
    }
    map_size = map->size();
    benchmark::DoNotOptimize(observations);
  }
  state.counters["frames"] = frames;
  state.counters["observations"] = observations;
  state.counters["map_points"] = map_size;
  // The map generation's share of the time [ms] (the rest is the frames).
  state.counters["map_ms"] = 1e3 * map_seconds / runs;
  state.counters["candidates_per_frame"] = static_cast<double>(candidates) / frames;
  state.counters["visible_per_frame"] = static_cast<double>(visible) / frames;
  state.counters["scanned_per_frame"] = static_cast<double>(scanned) / frames;
}

// tum_corridor1 (299 s, 298 m) through the SE(3) B-spline, as OpenVINS simulates it.
std::unique_ptr<BsplineSe3Trajectory> TumCorridorSpline() {
  BsplineSe3Params params;
  params.input.file = "trajectory/testdata/tum_corridor1_t0ns_qnorm.txt";
  auto spline = BsplineSe3Trajectory::Create(params);
  VISIM_CHECK(spline.ok()) << spline.status().message();
  return std::move(spline).value();
}

void BM_TumCorridorMono(benchmark::State& state) {
  RunCameraWorkload(state, *TumCorridorSpline(), state.range(0) / 10.0);
}
// The same at 5 m cells with the visibility of the frames on a second thread: wall-clock time, as
// the CPU time of this thread alone would leave out the worker's.
void BM_TumCorridorMonoLookahead(benchmark::State& state) {
  RunCameraWorkload(state, *TumCorridorSpline(), FeatureMap::kDefaultCellSize,
                    /*lookahead=*/true);
}
BENCHMARK(BM_TumCorridorMonoLookahead)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->ComputeStatistics("min", Min);

// The same at 5 m cells with the hot loops held to SSE2 (what a processor without AVX2 runs).
void BM_TumCorridorMonoSse2(benchmark::State& state) {
  simd::ScopedIsaCap cap(simd::Isa::kSse2);
  BM_TumCorridorMono(state);
}
BENCHMARK(BM_TumCorridorMonoSse2)
    ->Arg(50)
    ->ArgName("cell_dm")
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", Min);
// Argument: the map's grid cell size [dm] (5 m is the default).
BENCHMARK(BM_TumCorridorMono)
    ->Arg(30)
    ->Arg(40)
    ->Arg(50)
    ->Arg(60)
    ->ArgName("cell_dm")
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", Min);

// A udel_neighborhood-scale drive (1017 s, 9.2 km): a slowly winding road at ~9 m/s, the IMU
// facing along it (x forward, z up). Synthetic because the real file is 4 MB; what matters for
// the camera cost is the path length (map size) and the number of frames.
class WindingRoad : public Trajectory {
 public:
  TimeRange valid_range() const override { return {0, 1017000000000LL}; }
  bool Evaluate(TimeNs t_ns, Derivatives, Kinematics* out) const override {
    if (t_ns < 0 || t_ns > valid_range().end) return false;
    const double t = NanosToSeconds(t_ns);
    out->p_GI = Eigen::Vector3d(9.0 * t, 40.0 * std::sin(0.02 * t), 1.2);
    const double yaw = std::atan2(0.8 * std::cos(0.02 * t), 9.0);
    out->R_GI = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return true;
  }
};

void BM_UdelScaleMono(benchmark::State& state) {
  WindingRoad road;
  RunCameraWorkload(state, road, state.range(0) / 10.0);
}
BENCHMARK(BM_UdelScaleMono)
    ->Arg(30)
    ->Arg(50)
    ->ArgName("cell_dm")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->ComputeStatistics("min", Min);

// Per-frame cost against map size: maps of 1e4 .. 1e6 points at the same density (a 10 x 6 m
// corridor, 100 points per metre, so 0.1 .. 10 km long); the camera looks down the corridor from
// a different place every frame.
void BM_FrameCostVsMapSize(benchmark::State& state) {
  const int64_t n = state.range(0);
  const double length = n / 100.0;
  FeatureMap map(state.range(1) / 10.0);
  RandomStream random(1, "benchmark_map");
  for (int64_t i = 0; i < n; ++i) {
    VISIM_CHECK(map.Add(i, Eigen::Vector3d(random.Uniform(0, length), random.Uniform(-5, 5),
                                           random.Uniform(-3, 3)))
                    .ok());
  }
  auto rig = DefaultMonoRig();
  // Turn the IMU so that the camera's optical axis points down the corridor (+x).
  Eigen::Matrix3d R_GC;
  R_GC.col(0) = -Eigen::Vector3d::UnitY();
  R_GC.col(1) = -Eigen::Vector3d::UnitZ();
  R_GC.col(2) = Eigen::Vector3d::UnitX();
  const Eigen::Matrix3d R_GI_look = R_GC * rig->camera(0).R_IC().transpose();
  std::vector<CameraObservation> frame;
  double x = 1.0;
  size_t observations = 0, frames = 0, candidates = 0, scanned = 0;
  for (auto _ : state) {
    rig->ObserveAtPose(0, 0, R_GI_look, Eigen::Vector3d(x, 0, 0), map, &frame);
    observations += frame.size();
    candidates += rig->last_candidates(0);
    scanned += rig->last_scanned(0);
    ++frames;
    x += 0.37;
    if (x > length - 8.0) x = 1.0;
  }
  state.counters["obs_per_frame"] = static_cast<double>(observations) / frames;
  state.counters["candidates_per_frame"] = static_cast<double>(candidates) / frames;
  state.counters["scanned_per_frame"] = static_cast<double>(scanned) / frames;
}
BENCHMARK(BM_FrameCostVsMapSize)
    ->ArgsProduct({{10000, 100000, 1000000}, {30, 50}})
    ->ArgNames({"points", "cell_dm"})
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("min", Min);

}  // namespace
}  // namespace visim
