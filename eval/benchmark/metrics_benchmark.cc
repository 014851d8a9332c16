// Speed of one evaluation (association, SE(3) alignment for ATE and RPE, the position+yaw
// alignment and second error series of the NEES, ATE and RPE statistics over six lengths) and of
// reading an OpenVINS path file with covariances.

#include <cstdlib>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "eval/evaluation.h"
#include "eval/test/synthetic.h"

namespace visim::eval {
namespace {

// n poses at 100 Hz with noise and covariances; the ground truth has the same stamps.
void MakeInputs(int n, EvalTrajectory* gt, EvalTrajectory* est) {
  testing::Gaussian noise(1);
  gt->poses = testing::MakeHelix(n, 10'000'000);
  est->poses = gt->poses;
  for (StampedPose& p : est->poses) p.p_GI += 0.01 * noise.Next3();
  est->cov_position.assign(n, 1e-4 * Eigen::Matrix3d::Identity());
  est->cov_orientation.assign(n, 1e-6 * Eigen::Matrix3d::Identity());
}

void BM_EvaluateRun(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  EvalTrajectory gt, est;
  MakeInputs(n, &gt, &est);
  EvaluationOptions options;  // se3, NEES after posyaw, six RPE lengths
  options.rpe_lengths_m = {1.0, 2.0, 4.0, 8.0, 16.0, 32.0};
  for (auto _ : state) {
    auto run = EvaluateRun(gt, est, options);
    benchmark::DoNotOptimize(run);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_EvaluateRun)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_ReadOpenVinsPathFile(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  EvalTrajectory gt, est;
  MakeInputs(n, &gt, &est);
  const char* tmp = std::getenv("TEST_TMPDIR");
  const std::string path = std::string(tmp != nullptr ? tmp : "/tmp") + "/bench_path_est.txt";
  testing::WriteOpenVinsPathFile(path, est);
  for (auto _ : state) {
    auto read = ReadOpenVinsPathFile(path);
    benchmark::DoNotOptimize(read);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_ReadOpenVinsPathFile)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace visim::eval
