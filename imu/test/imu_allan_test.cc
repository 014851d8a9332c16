// Allan-variance self-check of the whole IMU path (static trajectory -> IMU -> noise chains):
// the configured noise terms come back out of the overlapping Allan deviation.
//
// Why these durations are statistically sound: with white density N = 1e-3 and random walk
// K = 1e-2 the two lines cross at tau* = sqrt(3) N / K = 0.17 s, so a 1000 s run holds ~5800
// independent clusters at the crossing. Over 30 seeds the fitted N then scatters by 0.3 % (at
// 100 Hz; 0.08 % at 1000 Hz) and the fitted K by 2.1 % (1 sigma), so the bars (3 % and 15 %)
// are 10 and 7 standard deviations away: a correct simulator passes with any seed and a wrong
// discretisation (a sqrt(dt) slip is a factor >= 3 here) fails. The Gauss-Markov run (tau = 1 s,
// 5000 s at 100 Hz) scatters by 1 % in sigma and 2 % in tau.
#include <cmath>
#include <memory>
#include <vector>

#include "gtest/gtest.h"
#include "imu/imu.h"
#include "imu/imu_static_trajectory.h"
#include "noise/allan.h"

namespace visim {
namespace {

// Simulates a static IMU and returns its six channels (gyro x, y, z, accel x, y, z).
std::vector<std::vector<double>> StaticImuChannels(const ImuParams& params, double duration_s,
                                                   uint64_t seed) {
  auto imu = Imu::Create(params, RandomStream(seed, "imu0"), 0);
  VISIM_CHECK(imu.ok()) << imu.status().message();
  const int64_t n = static_cast<int64_t>(duration_s * params.rate_hz);
  ImuStaticTrajectory still({0, (*imu)->SampleTime(n - 1)});
  std::vector<std::vector<double>> channels(6, std::vector<double>(n));
  std::vector<ImuSample> batch(4096);
  int64_t done = 0;
  while (done < n) {
    const size_t want = static_cast<size_t>(std::min<int64_t>(batch.size(), n - done));
    auto written = (*imu)->Generate(still, absl::MakeSpan(batch.data(), want));
    VISIM_CHECK(written.ok() && *written == want);
    for (size_t i = 0; i < want; ++i) {
      for (int a = 0; a < 3; ++a) {
        channels[a][done + i] = batch[i].wm[a];
        channels[3 + a][done + i] = batch[i].am[a];
      }
    }
    done += want;
  }
  return channels;
}

class ImuAllanTest : public ::testing::TestWithParam<double> {};

TEST_P(ImuAllanTest, RecoversWhiteNoiseAndRandomWalk) {
  const double rate = GetParam();
  const double n_white = 1e-3, k_walk = 1e-2;
  ImuParams params;
  params.rate_hz = rate;
  const nlohmann::json chain = {
      {{"type", "openvins"}, {"noise_density", n_white}, {"random_walk", k_walk}}};
  params.gyro_noise = {PluginSpec<NoiseProcess>(chain[0])};
  params.accel_noise = {PluginSpec<NoiseProcess>(chain[0])};
  const auto channels = StaticImuChannels(params, 1000.0, /*seed=*/11);
  for (int c = 0; c < 6; ++c) {
    const auto curve = OverlappingAllanDeviation(channels[c], 1.0 / rate,
                                                 LogSpacedClusterSizes(channels[c].size()));
    const AllanNoiseFit fit = FitAllanNoise(curve);
    EXPECT_NEAR(fit.white_density, n_white, 0.03 * n_white) << "channel " << c;
    EXPECT_NEAR(fit.random_walk, k_walk, 0.15 * k_walk) << "channel " << c;
  }
}

INSTANTIATE_TEST_SUITE_P(Rates, ImuAllanTest, ::testing::Values(100.0, 1000.0));

TEST(ImuAllanGaussMarkovTest, RecoversCorrelationTimeAndVariance) {
  const double sigma = 0.01, tau = 1.0;
  ImuParams params;
  params.rate_hz = 100;
  params.gyro_noise = {
      PluginSpec<NoiseProcess>({{"type", "gauss_markov"}, {"sigma", sigma}, {"tau", tau}})};
  params.accel_noise.clear();
  const auto channels = StaticImuChannels(params, 5000.0, /*seed=*/12);
  for (int c = 0; c < 3; ++c) {
    const auto curve =
        OverlappingAllanDeviation(channels[c], 0.01, LogSpacedClusterSizes(channels[c].size()));
    const GaussMarkovFit fit = FitGaussMarkov(curve);
    EXPECT_NEAR(fit.tau, tau, 0.10 * tau) << "axis " << c;
    EXPECT_NEAR(fit.sigma * fit.sigma, sigma * sigma, 0.10 * sigma * sigma) << "axis " << c;
  }
}

}  // namespace
}  // namespace visim
