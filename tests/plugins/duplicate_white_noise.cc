// A plugin library that registers a name the binary links in itself (the white noise), next to
// one of its own: duplicate_white_noise.so.

#include "plugins/registry.h"
#include "tests/plugins/faulty_plugins.h"

VISIM_REGISTER_PLUGIN(visim::NoiseProcess, visim::testing::FaultyNoise, "faulty",
                      "test: a noise process that fails as its `fault` says");
VISIM_REGISTER_PLUGIN(visim::NoiseProcess, visim::testing::FaultyNoise, "white",
                      "test: a second white noise");
