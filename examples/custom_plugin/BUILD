# An example user plugin kept outside the built-in set (see README.md, "Adding a plugin").
load("//tools:simulator.bzl", "visim_simulator")

package(default_visibility = ["//visibility:public"])

# Step 1: the plugin as its own library. alwayslink keeps its registration in the binary.
cc_library(
    name = "figure_eight",
    srcs = ["figure_eight_trajectory.cc"],
    deps = [
        "//plugins:registry",
        "//trajectory",
        "@absl",
        "@eigen",
    ],
    alwayslink = 1,
)

# Step 2: a simulator that links it next to the built-in plugins.
visim_simulator(
    name = "simulate_with_figure_eight",
    plugins = [
        ":figure_eight",
        "//sim:all_builtin_plugins",
    ],
)

# Alternative: the same plugin as a shared object for `simulate --plugin=...`. Its visim symbols
# resolve to the host binary's at load time, so it registers into the host's registries.
cc_binary(
    name = "figure_eight_plugin.so",
    srcs = ["figure_eight_trajectory.cc"],
    linkshared = 1,
    # Only the shared libraries it calls (Abseil's few resolve to the host's copy at load time).
    linkopts = ["-Wl,--as-needed"],
    deps = [
        "//plugins:registry",
        "//trajectory",
        "@absl",
        "@eigen",
    ],
)
