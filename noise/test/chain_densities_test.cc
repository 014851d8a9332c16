#include "noise/chain_densities.h"

#include <cmath>

#include "gtest/gtest.h"
#include "noise/units.h"

namespace visim {
namespace {

nlohmann::json Chain(const char* text) { return nlohmann::json::parse(text); }

TEST(ChainDensities, OneOpenVinsProcessGivesItsTwoDensities) {
  const NoiseDensities d = ChainDensities(Chain(
      R"([{"type": "openvins", "gyroscope_noise_density": 1.6968e-4,
           "gyroscope_random_walk": 1.9393e-5}])"));
  EXPECT_EQ(d.noise_density, 1.6968e-4);  // exactly: sqrt(x * x) is x
  EXPECT_EQ(d.random_walk, 1.9393e-5);
}

TEST(ChainDensities, IndependentProcessesAddInVariance) {
  // Two white noises of 3 and 4 are one of 5, not 7; the walk likewise.
  const NoiseDensities d = ChainDensities(Chain(
      R"([{"type": "openvins", "noise_density": 3e-3, "random_walk": 6e-5},
          {"type": "white", "noise_density": 4e-3},
          {"type": "random_walk", "random_walk": 8e-5}])"));
  EXPECT_NEAR(d.noise_density, 5e-3, 1e-18);
  EXPECT_NEAR(d.random_walk, 1e-4, 1e-19);
}

TEST(ChainDensities, DatasheetUnitsAreConverted) {
  const NoiseDensities d =
      ChainDensities(Chain(R"([{"type": "white", "angle_random_walk_deg_per_sqrt_h": 0.15}])"));
  EXPECT_NEAR(d.noise_density, 0.15 * kAngleRandomWalkDegPerSqrtHourToSi, 1e-18);
  EXPECT_EQ(d.random_walk, 0.0);
}

TEST(ChainDensities, ProcessesWithoutSuchTermsAddNothing) {
  const NoiseDensities d = ChainDensities(Chain(
      R"([{"type": "gauss_markov", "sigma": 0.01, "tau_s": 100},
          {"type": "constant_bias", "bias": [0.1, 0, 0]},
          {"type": "quantization", "step": 0.001}])"));
  EXPECT_EQ(d.noise_density, 0.0);
  EXPECT_EQ(d.random_walk, 0.0);
  EXPECT_EQ(ChainDensities(nlohmann::json::array()).noise_density, 0.0);
  EXPECT_EQ(ChainDensities(nlohmann::json()).random_walk, 0.0);
}

}  // namespace
}  // namespace visim
