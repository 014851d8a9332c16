// A plugin library with an output named like one of optional_plugins.so's, which //tools:simulate
// loads on demand: euroc_images_named_output.so.

#include "plugins/registry.h"
#include "tests/plugins/faulty_plugins.h"

VISIM_REGISTER_PLUGIN(visim::OutputSink, visim::testing::FaultyOutput, "euroc_images",
                      "test: an output named like a built-in one kept in optional_plugins.so");
