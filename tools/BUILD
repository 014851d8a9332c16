# Command-line tools (`bazel run //tools:<name> -- ...`). Flags live here and nowhere else.
load("//tools:simulator.bzl", "visim_simulator")

package(default_visibility = ["//visibility:public"])

exports_files(["simulator.bzl"])

cc_library(
    name = "cli",
    srcs = ["cli.cc"],
    hdrs = ["cli.h"],
    deps = ["@absl"],
)

# ---- simulate ----

# main() of every simulator binary; plugins are added by visim_simulator().
cc_library(
    name = "simulate_main",
    srcs = ["simulate_main.cc"],
    deps = [
        ":cli",
        "//plugins:json_file",
        "//plugins:registry",
        "//sim:default_scene",
        "//sim:plugin_library",
        "//sim:run",
        "//sim:scene",
        "@absl",
    ],
)

# The default simulator: every built-in plugin.
visim_simulator(
    name = "simulate",
    plugins = ["//sim:all_builtin_plugins"],
)

# ---- end simulate ----
