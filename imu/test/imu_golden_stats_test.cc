// The IMU with OpenVINS's noise values reproduces the statistics of OpenVINS's own noisy IMU
// (golden stats of (measured - noise-free) over the TUM corridor run) within sampling error.
// The statistics are of the noise only, so a static trajectory with the same sample count and
// rate stands in for the corridor. The two runs use different generators, so they agree in
// distribution, not bit for bit.
#include <cmath>
#include <string>
#include <vector>

#include "base/json_file.h"
#include "gtest/gtest.h"
#include "imu/imu.h"
#include "imu/imu_static_trajectory.h"

namespace visim {
namespace {

struct AxisStats {
  double mean[3] = {0, 0, 0};
  double std[3] = {0, 0, 0};  // with n - 1
};

AxisStats Stats(const std::vector<Eigen::Vector3d>& x) {
  AxisStats s;
  const double n = static_cast<double>(x.size());
  for (int a = 0; a < 3; ++a) {
    double sum = 0;
    for (const auto& v : x) sum += v[a];
    s.mean[a] = sum / n;
    double ss = 0;
    for (const auto& v : x) ss += (v[a] - s.mean[a]) * (v[a] - s.mean[a]);
    s.std[a] = std::sqrt(ss / (n - 1));
  }
  return s;
}

class ImuGoldenStatsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto golden = ReadJsonFile("imu/testdata/imu_noisy_tum_corridor_t0_stats.json");
    ASSERT_TRUE(golden.ok()) << golden.status();
    golden_ = *golden;
    n_ = golden_["num_samples"].get<int64_t>();
    ImuParams params;  // defaults are the OpenVINS (kalibr_imu_chain.yaml) values
    params.rate_hz = golden_["imu_rate_hz"].get<double>();
    params.gyro_noise = {PluginSpec<NoiseProcess>({{"type", "openvins"},
                                                   {"noise_density", golden_["sigma_w"]},
                                                   {"random_walk", golden_["sigma_wb"]}})};
    params.accel_noise = {PluginSpec<NoiseProcess>({{"type", "openvins"},
                                                    {"noise_density", golden_["sigma_a"]},
                                                    {"random_walk", golden_["sigma_ab"]}})};
    auto imu = Imu::Create(params, RandomStream(0, "imu0"), 0);
    ASSERT_TRUE(imu.ok()) << imu.status();
    dt_ = (*imu)->dt();
    ImuStaticTrajectory still({0, (*imu)->SampleTime(n_ - 1)});
    samples_.resize(n_);
    auto written = (*imu)->Generate(still, absl::MakeSpan(samples_));
    ASSERT_TRUE(written.ok());
    ASSERT_EQ(*written, static_cast<size_t>(n_));
  }

  nlohmann::json golden_;
  int64_t n_ = 0;
  double dt_ = 0;
  std::vector<ImuSample> samples_;
};

TEST_F(ImuGoldenStatsTest, WhiteNoiseMatchesOpenVinsWithinSamplingError) {
  for (const bool gyro : {true, false}) {
    const std::string name = gyro ? "gyro" : "accel";
    std::vector<Eigen::Vector3d> white(n_);
    for (int64_t i = 0; i < n_; ++i) {
      const ImuSample& s = samples_[i];
      white[i] = gyro ? Eigen::Vector3d(s.wm - s.w_true - s.bias_gyro)
                      : Eigen::Vector3d(s.am - s.f_true - s.bias_accel);
    }
    const AxisStats ours = Stats(white);
    const double sigma = golden_["expected_white_std_" + name].get<double>();
    EXPECT_NEAR(sigma, golden_[gyro ? "sigma_w" : "sigma_a"].get<double>() / std::sqrt(dt_),
                1e-15 * sigma);
    const double se_mean = sigma / std::sqrt(double(n_));
    const double se_std = sigma / std::sqrt(2.0 * (n_ - 1));  // 0.2 % of sigma
    for (int a = 0; a < 3; ++a) {
      const double golden_mean = golden_[name + "_white_mean"][a].get<double>();
      const double golden_std = golden_[name + "_white_std"][a].get<double>();
      // Against the theory (4 standard errors) and against OpenVINS's sample (the difference of
      // two independent samples has sqrt(2) times the standard error).
      EXPECT_NEAR(ours.mean[a], 0.0, 4 * se_mean) << name << a;
      EXPECT_NEAR(ours.std[a], sigma, 4 * se_std) << name << a;
      EXPECT_NEAR(ours.mean[a], golden_mean, 4 * std::sqrt(2.0) * se_mean) << name << a;
      EXPECT_NEAR(ours.std[a], golden_std, 4 * std::sqrt(2.0) * se_std) << name << a;
    }
  }
}

TEST_F(ImuGoldenStatsTest, BiasRandomWalkMatchesOpenVinsModel) {
  EXPECT_EQ(golden_["num_bias_steps"].get<int64_t>(), n_ - 1);
  for (const bool gyro : {true, false}) {
    const std::string name = gyro ? "gyro" : "accel";
    auto bias = [&](int64_t i) { return gyro ? samples_[i].bias_gyro : samples_[i].bias_accel; };
    // The first sample has zero bias, as in OpenVINS.
    EXPECT_EQ(bias(0), Eigen::Vector3d::Zero());
    // Bias steps: std sigma_b sqrt(dt), within 4 standard errors.
    std::vector<Eigen::Vector3d> steps(n_ - 1);
    for (int64_t i = 1; i < n_; ++i) steps[i - 1] = bias(i) - bias(i - 1);
    const double sigma_b = golden_[gyro ? "sigma_wb" : "sigma_ab"].get<double>();
    const double step = sigma_b * std::sqrt(dt_);
    const AxisStats ours = Stats(steps);
    // The final bias after n - 1 steps: same spread formula as the golden's.
    const double final_std = step * std::sqrt(double(n_ - 1));
    EXPECT_NEAR(final_std, golden_["expected_final_bias_std_" + name].get<double>(),
                1e-12 * final_std);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(ours.std[a], step, 4 * step / std::sqrt(2.0 * (n_ - 2))) << name << a;
      EXPECT_NEAR(ours.mean[a], 0.0, 4 * step / std::sqrt(double(n_ - 1))) << name << a;
      // One realisation of the walk; OpenVINS's final bias is another one.
      EXPECT_LT(std::fabs(bias(n_ - 1)[a]), 4 * final_std) << name << a;
      EXPECT_LT(std::fabs(golden_["final_true_bias_" + name][a].get<double>()), 4 * final_std);
    }
    // (measured - noise-free) = white + bias: its variance is the white variance plus the
    // spread of the bias over the run, as in the golden (whose diff std exceeds its white std).
    std::vector<Eigen::Vector3d> diff(n_);
    for (int64_t i = 0; i < n_; ++i) {
      diff[i] = gyro ? Eigen::Vector3d(samples_[i].wm - samples_[i].w_true)
                     : Eigen::Vector3d(samples_[i].am - samples_[i].f_true);
    }
    const AxisStats d = Stats(diff);
    std::vector<Eigen::Vector3d> b(n_);
    for (int64_t i = 0; i < n_; ++i) b[i] = bias(i);
    const AxisStats bs = Stats(b);
    const double white_var = std::pow(golden_["expected_white_std_" + name].get<double>(), 2);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(d.mean[a], bs.mean[a], 4 * std::sqrt(white_var / n_)) << name << a;
      EXPECT_NEAR(
          d.std[a] * d.std[a], white_var + bs.std[a] * bs.std[a],
          4 * white_var * std::sqrt(2.0 / n_) + 4 * std::sqrt(white_var / n_) * bs.std[a] * 2)
          << name << a;
    }
  }
}

}  // namespace
}  // namespace visim
