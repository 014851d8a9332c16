// Evaluation and construction speed of the trajectory models.
//
//   bazel run -c opt //trajectory:trajectory_benchmark
//
// "per_eval" is the time of one evaluation. Random: independent times in random order (cache
// misses on the control points included). Sorted batch: a 400 Hz IMU stream through
// EvaluateSorted, 1000 times per call.

#include <memory>
#include <random>
#include <vector>

#include "benchmark/benchmark.h"
#include "trajectory/analytic.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/bspline_split.h"
#include "trajectory/pose_file.h"

namespace visim {
namespace {

constexpr char kCorridor[] = "trajectory/testdata/tum_corridor1_t0ns_qnorm.txt";
// 3400 poses at 20 Hz of a recorded MAV flight, for the least-squares construction.
constexpr char kUdelArl[] = "trajectory/testdata/udel_arl_short_3400.txt";

std::vector<StampedPose>* ReadOrDie(const char* path) {
  auto p = ReadTumPoseFile(path);
  if (!p.ok()) {
    std::fprintf(stderr, "%s\n", std::string(p.status().message()).c_str());
    std::abort();
  }
  return new std::vector<StampedPose>(*std::move(p));
}

const std::vector<StampedPose>& CorridorPoses() {
  static const auto* poses = ReadOrDie(kCorridor);
  return *poses;
}

const Trajectory& Se3Spline() {
  static const Trajectory* spline = BsplineSe3Trajectory::FromPoses(CorridorPoses())->release();
  return *spline;
}

template <int K>
const Trajectory& SplitSpline() {
  static const Trajectory* spline =
      BsplineSplitTrajectory::FromPoses(CorridorPoses(), K)->release();
  return *spline;
}

const Trajectory& Lissajous() {
  static const Trajectory* t = LissajousTrajectory::Create(LissajousParams())->release();
  return *t;
}

std::vector<TimeNs> RandomTimes(const Trajectory& trajectory, size_t n) {
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<TimeNs> pick(trajectory.valid_range().begin,
                                             trajectory.valid_range().end);
  std::vector<TimeNs> times(n);
  for (TimeNs& t : times) t = pick(rng);
  return times;
}

void SetPerEval(benchmark::State& state, size_t evals_per_iteration) {
  state.counters["per_eval"] =
      benchmark::Counter(static_cast<double>(state.iterations() * evals_per_iteration),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void RandomEvaluations(benchmark::State& state, const Trajectory& trajectory, Derivatives order) {
  const std::vector<TimeNs> times = RandomTimes(trajectory, 1 << 16);
  Kinematics k;
  size_t i = 0;
  for (auto _ : state) {
    const bool ok = trajectory.Evaluate(times[i], order, &k);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(k);
    i = (i + 1) & (times.size() - 1);
  }
  SetPerEval(state, 1);
}

void SortedBatch(benchmark::State& state, const Trajectory& trajectory, Derivatives order) {
  constexpr size_t kBatch = 1000;
  constexpr TimeNs kImuPeriod = 2500000;  // 400 Hz
  const TimeRange r = trajectory.valid_range();
  std::vector<TimeNs> times(kBatch);
  std::vector<Kinematics> out(kBatch);
  TimeNs start = r.begin;
  for (auto _ : state) {
    if (start + kImuPeriod * static_cast<TimeNs>(kBatch) > r.end) start = r.begin;
    for (size_t i = 0; i < kBatch; ++i) times[i] = start + static_cast<TimeNs>(i) * kImuPeriod;
    start += kImuPeriod * static_cast<TimeNs>(kBatch);
    const bool ok = trajectory.EvaluateSorted(times, order, out.data());
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(out.data());
  }
  SetPerEval(state, kBatch);
}

void BM_BsplineSe3_Pose_Random(benchmark::State& s) {
  RandomEvaluations(s, Se3Spline(), Derivatives::kPose);
}
void BM_BsplineSe3_Velocity_Random(benchmark::State& s) {
  RandomEvaluations(s, Se3Spline(), Derivatives::kVelocity);
}
void BM_BsplineSe3_Full_Random(benchmark::State& s) {
  RandomEvaluations(s, Se3Spline(), Derivatives::kAcceleration);
}
void BM_BsplineSe3_Full_SortedBatch(benchmark::State& s) {
  SortedBatch(s, Se3Spline(), Derivatives::kAcceleration);
}
void BM_BsplineSe3_Pose_SortedBatch(benchmark::State& s) {
  SortedBatch(s, Se3Spline(), Derivatives::kPose);
}
BENCHMARK(BM_BsplineSe3_Pose_Random);
BENCHMARK(BM_BsplineSe3_Velocity_Random);
BENCHMARK(BM_BsplineSe3_Full_Random);
BENCHMARK(BM_BsplineSe3_Pose_SortedBatch);
BENCHMARK(BM_BsplineSe3_Full_SortedBatch);

template <int K>
void BM_BsplineSplit_Pose_Random(benchmark::State& s) {
  RandomEvaluations(s, SplitSpline<K>(), Derivatives::kPose);
}
template <int K>
void BM_BsplineSplit_Full_Random(benchmark::State& s) {
  RandomEvaluations(s, SplitSpline<K>(), Derivatives::kAcceleration);
}
template <int K>
void BM_BsplineSplit_Full_SortedBatch(benchmark::State& s) {
  SortedBatch(s, SplitSpline<K>(), Derivatives::kAcceleration);
}
BENCHMARK_TEMPLATE(BM_BsplineSplit_Pose_Random, 4);
BENCHMARK_TEMPLATE(BM_BsplineSplit_Full_Random, 4);
BENCHMARK_TEMPLATE(BM_BsplineSplit_Full_SortedBatch, 4);
BENCHMARK_TEMPLATE(BM_BsplineSplit_Pose_Random, 5);
BENCHMARK_TEMPLATE(BM_BsplineSplit_Full_Random, 5);
BENCHMARK_TEMPLATE(BM_BsplineSplit_Full_SortedBatch, 5);
BENCHMARK_TEMPLATE(BM_BsplineSplit_Pose_Random, 6);
BENCHMARK_TEMPLATE(BM_BsplineSplit_Full_Random, 6);
BENCHMARK_TEMPLATE(BM_BsplineSplit_Full_SortedBatch, 6);

void BM_Lissajous_Full_Random(benchmark::State& s) {
  RandomEvaluations(s, Lissajous(), Derivatives::kAcceleration);
}
BENCHMARK(BM_Lissajous_Full_Random);

// Construction from the 5986 corridor poses: the file read plus the spline, and the spline alone.
void BM_BsplineSe3_LoadAndBuild(benchmark::State& state) {
  for (auto _ : state) {
    auto spline = BsplineSe3Trajectory::Create(BsplineSe3Params{kCorridor});
    benchmark::DoNotOptimize(spline);
  }
}
// What a run pays before its first evaluation: the checks (the control points are built where
// the run evaluates).
void BM_BsplineSe3_BuildFromPoses(benchmark::State& state) {
  const std::vector<StampedPose>& poses = CorridorPoses();
  for (auto _ : state) {
    auto spline = BsplineSe3Trajectory::FromPoses(poses);
    benchmark::DoNotOptimize(spline);
  }
}
// The same with every control point and increment built, as a run over the whole file pays.
void BM_BsplineSe3_BuildFromPosesWhole(benchmark::State& state) {
  const std::vector<StampedPose>& poses = CorridorPoses();
  for (auto _ : state) {
    auto spline = BsplineSe3Trajectory::FromPoses(poses);
    benchmark::DoNotOptimize((*spline)->control_points());
  }
}
void BM_BsplineSplit4_BuildFromPoses(benchmark::State& state) {
  const std::vector<StampedPose>& poses = CorridorPoses();
  for (auto _ : state) {
    auto spline = BsplineSplitTrajectory::FromPoses(poses, 4);
    benchmark::DoNotOptimize(spline);
  }
}
// The least-squares construction with its defaults (knots at twice the pose spacing, jerk
// regulariser, analytic Jacobians); range(0) = 0: the corridor's 5986 poses, 1: the MAV's 3400.
void BM_BsplineSe3_LeastSquaresBuildFromPoses(benchmark::State& state) {
  static const auto* udel = ReadOrDie(kUdelArl);
  const std::vector<StampedPose>& poses = state.range(0) == 0 ? CorridorPoses() : *udel;
  SplineFitOptions options;
  options.fit = SplineFit::kLeastSquares;
  for (auto _ : state) {
    auto spline = BsplineSe3Trajectory::FromPoses(poses, options);
    benchmark::DoNotOptimize(spline);
    if (!spline.ok()) {
      state.SkipWithError(std::string(spline.status().message()).c_str());
      break;
    }
    state.counters["poses"] = static_cast<double>(poses.size());
    state.counters["iterations"] = (*spline)->fit_report()->iterations;
    state.counters["rmse_mm"] = 1e3 * (*spline)->fit_report()->rmse_position_m;
  }
}
// Arg 0: the corridor's file (17-20 digit quaternions); 1: a udel file (6 decimals).
void BM_ReadTumPoseFile(benchmark::State& state) {
  const char* const path = state.range(0) == 0 ? kCorridor : kUdelArl;
  for (auto _ : state) {
    auto poses = ReadTumPoseFile(path);
    benchmark::DoNotOptimize(poses);
  }
}
BENCHMARK(BM_BsplineSe3_LoadAndBuild)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BsplineSe3_BuildFromPoses)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BsplineSe3_BuildFromPosesWhole)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BsplineSplit4_BuildFromPoses)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BsplineSe3_LeastSquaresBuildFromPoses)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_ReadTumPoseFile)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace visim
