#ifndef VISIM_NOISE_CHAIN_DENSITIES_H_
#define VISIM_NOISE_CHAIN_DENSITIES_H_

#include "nlohmann/json.hpp"

namespace visim {

// What a chain of noise processes adds up to in the two figures Kalibr, OpenVINS and the EuRoC
// sensor.yaml describe an IMU axis with: the white-noise density and the bias random-walk
// density. The processes are independent, so their variances add and each figure is the root of
// the sum of squares over the processes that have such a term: "openvins" has both, "white" the
// first, "random_walk" the second. The others (Gauss-Markov, constant bias, quantisation,
// saturation) have neither and add nothing.
struct NoiseDensities {
  double noise_density = 0.0;  // [rad/s/sqrt(Hz)] or [m/s^2/sqrt(Hz)]
  double random_walk = 0.0;    // [rad/s^2/sqrt(Hz)] or [m/s^3/sqrt(Hz)]
};

// `chain`: the noise configs as a scene holds them, an array of objects with a "type" (already
// checked by the registry: a density given under any of its keys, noise/units.h, is read).
NoiseDensities ChainDensities(const nlohmann::json& chain);

}  // namespace visim

#endif  // VISIM_NOISE_CHAIN_DENSITIES_H_
