// Registers the faulty plugins under names of their own: faulty_plugins.so.

#include "tests/plugins/faulty_plugins.h"

#include "plugins/registry.h"

VISIM_REGISTER_PLUGIN(visim::NoiseProcess, visim::testing::FaultyNoise, "faulty",
                      "test: a noise process that fails as its `fault` says");
VISIM_REGISTER_PLUGIN(visim::OutputSink, visim::testing::FaultyOutput, "faulty",
                      "test: an output that fails as its `fault` says");
