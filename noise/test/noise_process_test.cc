#include "noise/noise_process.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "noise/units.h"
#include "plugins/registry.h"

namespace visim {
namespace {

using ::testing::HasSubstr;

std::unique_ptr<NoiseProcess> Make(const nlohmann::json& config) {
  auto process = Registry<NoiseProcess>::Get().Create(config);
  VISIM_CHECK(process.ok()) << process.status().message();
  return std::move(process).value();
}

// Runs a process alone over `n` samples of a zero signal; returns value and bias of axis 0..2.
struct ProcessRun {
  std::vector<Eigen::Vector3d> values, biases;
};
ProcessRun RunProcess(NoiseProcess* p, double dt, int n, uint64_t seed = 1,
                      Eigen::Vector3d signal = {}) {
  RandomStream stream(seed, "test");
  p->Start(dt, &stream);
  ProcessRun run;
  run.values.resize(n);
  run.biases.resize(n);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d v = signal, b = Eigen::Vector3d::Zero();
    p->AddToSample(&stream, &v, &b);
    p->Propagate(&stream);
    run.values[i] = v;
    run.biases[i] = b;
  }
  return run;
}

double Mean(const std::vector<Eigen::Vector3d>& x, int axis) {
  double s = 0;
  for (const auto& v : x) s += v[axis];
  return s / x.size();
}
double Variance(const std::vector<Eigen::Vector3d>& x, int axis) {
  const double m = Mean(x, axis);
  double s = 0;
  for (const auto& v : x) s += (v[axis] - m) * (v[axis] - m);
  return s / (x.size() - 1);
}

TEST(NoiseRegistryTest, AllBuiltInProcessesAreRegisteredAndBuildFromDefaults) {
  const std::vector<std::string> names = Registry<NoiseProcess>::Get().Names();
  for (const char* name : {"constant_bias", "gauss_markov", "openvins", "quantization",
                           "random_walk", "saturation", "white"}) {
    ASSERT_NE(Registry<NoiseProcess>::Get().Find(name), nullptr) << name;
    auto p = Registry<NoiseProcess>::Get().Create(
        Registry<NoiseProcess>::Get().Find(name)->default_config);
    EXPECT_TRUE(p.ok()) << name << ": " << p.status();
  }
}

// White noise of density sigma at dt: per-sample std sigma / sqrt(dt); 2e5 samples give a
// variance standard error of 0.32 %, so 5 standard errors is 1.6 %.
TEST(WhiteNoiseTest, DiscretisesDensityWithSqrtDt) {
  auto p = Make({{"type", "white"}, {"noise_density", 2e-3}});
  const double dt = 0.005;
  const int n = 200000;
  const ProcessRun run = RunProcess(p.get(), dt, n);
  const double var = 2e-3 * 2e-3 / dt;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(Variance(run.values, a), var, 5 * var * std::sqrt(2.0 / n));
    EXPECT_NEAR(Mean(run.values, a), 0.0, 5 * std::sqrt(var / n));
  }
  EXPECT_EQ(run.biases.back(), Eigen::Vector3d::Zero());  // white noise is not a bias
}

// Bias steps of sigma_b sqrt(dt); the bias is part of the value and of the ground truth.
TEST(RandomWalkTest, StepsWithSqrtDtAndReportsItsBias) {
  auto p = Make({{"type", "random_walk"}, {"random_walk", 1e-3}, {"initial", {0.1, 0.0, -0.2}}});
  const double dt = 0.01;
  const int n = 100000;
  const ProcessRun run = RunProcess(p.get(), dt, n);
  EXPECT_EQ(run.biases[0], Eigen::Vector3d(0.1, 0.0, -0.2));
  std::vector<Eigen::Vector3d> steps(n - 1);
  for (int i = 1; i < n; ++i) steps[i - 1] = run.biases[i] - run.biases[i - 1];
  const double var = 1e-6 * dt;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(Variance(steps, a), var, 5 * var * std::sqrt(2.0 / n));
  }
  for (int i = 0; i < n; ++i) ASSERT_EQ(run.values[i], run.biases[i]);
}

// Gauss-Markov with tau = 1 ms at 200 Hz (dt / tau = 5): stays bounded with the steady-state
// variance (1e6 samples, nearly independent: standard error 0.14 %, bar 1 %) and lag-1
// autocorrelation phi = exp(-5) (standard error 1e-3, bar 0.005).
TEST(GaussMarkovTest, ShortCorrelationTimeIsStableAndStationary) {
  const double sigma = 0.01, tau = 1e-3, dt = 1.0 / 200.0;
  auto p = Make({{"type", "gauss_markov"}, {"sigma", sigma}, {"tau", tau}});
  const int n = 1000000;
  const ProcessRun run = RunProcess(p.get(), dt, n);
  const double phi = std::exp(-dt / tau);
  for (int a = 0; a < 3; ++a) {
    const double var = Variance(run.biases, a);
    EXPECT_NEAR(var, sigma * sigma, 0.01 * sigma * sigma) << a;
    const double m = Mean(run.biases, a);
    double lag1 = 0;
    for (int i = 1; i < n; ++i) lag1 += (run.biases[i][a] - m) * (run.biases[i - 1][a] - m);
    lag1 /= (n - 1) * var;
    EXPECT_NEAR(lag1, phi, 0.005) << a;
  }
}

// tau / dt = 1e15: 1 - phi^2 = 2e-15 would lose most of its digits as 1 - phi * phi; with expm1
// the driving noise is exact and the process is a random walk of density sigma sqrt(2 / tau).
TEST(GaussMarkovTest, HugeCorrelationTimeBehavesAsRandomWalk) {
  const double dt = 0.01, tau = 1e15 * dt, sigma = 3e4;
  auto p =
      Make({{"type", "gauss_markov"}, {"sigma", sigma}, {"tau", tau}, {"stationary_start", false}});
  const int n = 200000;
  const ProcessRun run = RunProcess(p.get(), dt, n);
  EXPECT_EQ(run.biases[0], Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> steps(n - 1);
  for (int i = 1; i < n; ++i) steps[i - 1] = run.biases[i] - run.biases[i - 1];
  const double walk_density = sigma * std::sqrt(2.0 / tau);  // equivalent random walk
  const double step_var = walk_density * walk_density * dt;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(Variance(steps, a), step_var, 5 * step_var * std::sqrt(2.0 / n)) << a;
  }
}

TEST(GaussMarkovTest, StationaryStartDrawsFromSteadyState) {
  // Over many runs the first bias has std sigma (400 runs x 3 axes: standard error 4.1 %).
  const double sigma = 0.5;
  std::vector<Eigen::Vector3d> first;
  for (uint64_t seed = 0; seed < 400; ++seed) {
    auto p = Make({{"type", "gauss_markov"}, {"sigma", sigma}, {"tau", 10.0}});
    first.push_back(RunProcess(p.get(), 0.01, 1, seed).biases[0]);
  }
  double ss = 0;
  for (const auto& b : first) ss += b.squaredNorm();
  EXPECT_NEAR(std::sqrt(ss / (3 * first.size())), sigma, 5 * 0.041 * sigma / 2);
}

TEST(ConstantBiasTest, GivenValueIsAddedUnchanged) {
  auto p = Make({{"type", "constant_bias"}, {"value", {0.01, -0.02, 0.03}}});
  const ProcessRun run = RunProcess(p.get(), 0.01, 10, 1, Eigen::Vector3d(1, 2, 3));
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(run.values[i], Eigen::Vector3d(1.01, 1.98, 3.03));
    ASSERT_EQ(run.biases[i], Eigen::Vector3d(0.01, -0.02, 0.03));
  }
}

TEST(ConstantBiasTest, DrawnOncePerRunWithSigma) {
  // Constant within a run; across 500 runs (1500 values) std sigma within 5 x 1.8 %.
  const double sigma = 0.2;
  double ss = 0;
  for (uint64_t seed = 0; seed < 500; ++seed) {
    auto p = Make({{"type", "constant_bias"}, {"sigma", sigma}});
    const ProcessRun run = RunProcess(p.get(), 0.01, 5, seed);
    for (int i = 1; i < 5; ++i) ASSERT_EQ(run.biases[i], run.biases[0]);
    ss += run.biases[0].squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(ss / 1500), sigma, 5 * 0.018 * sigma);
}

TEST(QuantizationTest, RoundsToTheNearestLsb) {
  const double lsb = 0.01;
  auto p = Make({{"type", "quantization"}, {"lsb", lsb}});
  RandomStream stream(1, "q");
  p->Start(0.01, &stream);
  RandomStream values(2, "values");
  for (int i = 0; i < 10000; ++i) {
    const Eigen::Vector3d x(values.Uniform(-3, 3), values.Uniform(-3, 3), values.Uniform(-3, 3));
    Eigen::Vector3d v = x, b = Eigen::Vector3d::Zero();
    p->AddToSample(&stream, &v, &b);
    for (int a = 0; a < 3; ++a) {
      const double k = v[a] / lsb;
      ASSERT_NEAR(k, std::round(k), 1e-9) << "not a multiple of the LSB";
      ASSERT_LE(std::fabs(v[a] - x[a]), lsb / 2 * (1 + 1e-12));
    }
  }
  Eigen::Vector3d v(0.004, 0.006, -0.016), b = Eigen::Vector3d::Zero();
  p->AddToSample(&stream, &v, &b);
  EXPECT_EQ(v, Eigen::Vector3d(0.0, 0.01, -0.02));
}

TEST(SaturationTest, ClipsToTheRangeAndCounts) {
  auto p = Make({{"type", "saturation"}, {"range", 2.0}});
  RandomStream stream(1, "s");
  p->Start(0.01, &stream);
  const Eigen::Vector3d inputs[] = {{1, -1, 0}, {3, 0, 0}, {-5, 2.5, 1}, {2, -2, 1.999}};
  const Eigen::Vector3d expected[] = {{1, -1, 0}, {2, 0, 0}, {-2, 2, 1}, {2, -2, 1.999}};
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d v = inputs[i], b = Eigen::Vector3d::Zero();
    p->AddToSample(&stream, &v, &b);
    EXPECT_EQ(v, expected[i]) << i;
  }
  const nlohmann::json report = p->Report();
  EXPECT_EQ(report["clipped_samples"], 2);
  EXPECT_EQ(report["clipped_values"], 3);
}

// Each datasheet key, converted once: the process built from it draws exactly what the process
// built from the SI value draws (same stream), and the factors are the textbook ones.
TEST(UnitsTest, DatasheetConversionFactors) {
  EXPECT_NEAR(kAngleRandomWalkDegPerSqrtHourToSi, 2.908882086657216e-4, 1e-18);  // pi/180/60
  EXPECT_NEAR(kVelocityRandomWalkMPerSPerSqrtHourToSi, 1.0 / 60.0, 1e-18);
  EXPECT_NEAR(kDegPerHourToRadPerSecond, 4.84813681109536e-6, 1e-19);  // pi/180/3600
  EXPECT_NEAR(kRateRandomWalkDegPerHourPerSqrtHourToSi, 8.080228018492267e-8, 1e-21);
}

void ExpectSameDraws(const nlohmann::json& a, const nlohmann::json& b) {
  auto pa = Make(a), pb = Make(b);
  const ProcessRun ra = RunProcess(pa.get(), 0.0025, 50), rb = RunProcess(pb.get(), 0.0025, 50);
  for (int i = 0; i < 50; ++i) {
    ASSERT_NEAR((ra.values[i] - rb.values[i]).norm(), 0.0, 1e-15 * (1 + ra.values[i].norm()))
        << a.dump() << " vs " << b.dump();
    ASSERT_NEAR((ra.biases[i] - rb.biases[i]).norm(), 0.0, 1e-15 * (1 + ra.biases[i].norm()));
  }
  ASSERT_GT(ra.values.back().norm(), 0.0);
}

TEST(UnitsTest, AngleRandomWalkKey) {
  ExpectSameDraws({{"type", "white"}, {"angle_random_walk_deg_per_sqrt_h", 0.15}},
                  {{"type", "white"}, {"noise_density", 0.15 * M_PI / 180 / 60}});
}
TEST(UnitsTest, VelocityRandomWalkKey) {
  ExpectSameDraws({{"type", "white"}, {"velocity_random_walk_m_per_s_per_sqrt_h", 0.03}},
                  {{"type", "white"}, {"noise_density", 0.03 / 60}});
}
TEST(UnitsTest, BiasInstabilityKey) {
  ExpectSameDraws({{"type", "gauss_markov"}, {"bias_instability_deg_per_h", 3.0}, {"tau", 50.0}},
                  {{"type", "gauss_markov"}, {"sigma", 3.0 * M_PI / 180 / 3600}, {"tau", 50.0}});
}
TEST(UnitsTest, RateRandomWalkKey) {
  ExpectSameDraws({{"type", "random_walk"}, {"rate_random_walk_deg_per_h_per_sqrt_h", 2.0}},
                  {{"type", "random_walk"}, {"random_walk", 2.0 * M_PI / 180 / 3600 / 60}});
}
TEST(UnitsTest, KalibrKeys) {
  ExpectSameDraws({{"type", "openvins"},
                   {"gyroscope_noise_density", 1.6968e-4},
                   {"gyroscope_random_walk", 1.9393e-5}},
                  {{"type", "openvins"}, {"noise_density", 1.6968e-4}, {"random_walk", 1.9393e-5}});
  ExpectSameDraws({{"type", "openvins"},
                   {"accelerometer_noise_density", 2e-3},
                   {"accelerometer_random_walk", 3e-3}},
                  {{"type", "openvins"}, {"noise_density", 2e-3}, {"random_walk", 3e-3}});
}

TEST(NoiseConfigTest, RejectsBadValuesWithTheirPath) {
  struct Case {
    nlohmann::json config;
    std::string expected;
  } cases[] = {
      {{{"type", "white"}, {"noise_density", -1.0}}, "noise_density: -1 is out of range"},
      {{{"type", "random_walk"}, {"gyroscope_random_walk", -1e-5}}, "gyroscope_random_walk"},
      {{{"type", "gauss_markov"}, {"tau", 0.0}}, "tau"},
      {{{"type", "gauss_markov"}, {"sigma", 1.0}, {"bias_instability_deg_per_h", 1.0}},
       "several keys"},
      {{{"type", "quantization"}, {"lsb", 0.0}}, "lsb"},
      {{{"type", "saturation"}, {"range", -3.0}}, "range"},
      {{{"type", "constant_bias"}, {"value", {1, 2, 3}}, {"sigma", 1.0}}, "not both"},
      {{{"type", "constant_bias"}, {"value", {1, 2}}}, "value"},
      {{{"type", "white"}, {"noise_densty", 1.0}}, "noise_densty: unknown key"},
      {{{"type", "white"}, {"noise_density", std::numeric_limits<double>::quiet_NaN()}},
       "noise_density: value must be finite"},
  };
  for (const Case& c : cases) {
    auto p = Registry<NoiseProcess>::Get().Create(c.config, "imu.gyro_noise[2]");
    ASSERT_FALSE(p.ok()) << c.config.dump();
    EXPECT_THAT(std::string(p.status().message()), HasSubstr("imu.gyro_noise[2]"))
        << c.config.dump();
    EXPECT_THAT(std::string(p.status().message()), HasSubstr(c.expected)) << c.config.dump();
  }
}

// The two-phase chain keeps the order of draws: white noise drawn in AddToSample, bias steps in
// Propagate, so [openvins] == [white, random_walk] with the same densities only if the walk's
// step is drawn after the white noise of the same sample, which is what the phases guarantee.
TEST(NoiseChainTest, TwoPhasesReproduceTheCombinedProcess) {
  std::vector<std::unique_ptr<NoiseProcess>> split;
  split.push_back(Make({{"type", "random_walk"}, {"random_walk", 1e-3}}));
  split.push_back(Make({{"type", "white"}, {"noise_density", 1e-2}}));
  NoiseChain chain(std::move(split));
  auto combined = Make({{"type", "openvins"}, {"noise_density", 1e-2}, {"random_walk", 1e-3}});
  RandomStream s1(4, "x"), s2(4, "x");
  chain.Start(0.005, &s1);
  combined->Start(0.005, &s2);
  for (int i = 0; i < 100; ++i) {
    Eigen::Vector3d v1(1, 2, 3), v2(1, 2, 3), b1 = Eigen::Vector3d::Zero(), b2 = b1;
    chain.AddToSample(&s1, &v1, &b1);
    combined->AddToSample(&s2, &v2, &b2);
    chain.Propagate(&s1);
    combined->Propagate(&s2);
    ASSERT_NEAR((v1 - v2).norm(), 0.0, 1e-15) << i;
    ASSERT_EQ(b1, b2) << i;
  }
}

}  // namespace
}  // namespace visim
