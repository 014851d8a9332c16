# Command-line tools (`bazel run //tools:<name> -- ...`). Flags live here and nowhere else.
load("//tools:simulator.bzl", "visim_simulator")

package(default_visibility = ["//visibility:public"])

exports_files([
    "benchmark.bzl",
    "simulator.bzl",
])

cc_library(
    name = "cli",
    srcs = ["cli.cc"],
    hdrs = ["cli.h"],
    deps = [
        "//base:huge_page_heap",
        "//base:input_file",
        "//io:subprocess",
        "//plugins:registry",
        "@absl",
        "@bazel_tools//tools/cpp/runfiles",
    ],
)

# --progress and --progress_interval_s of the long-running tools.
cc_library(
    name = "progress_flags",
    srcs = ["progress_flags.cc"],
    hdrs = ["progress_flags.h"],
    deps = [
        "//base:status",
        "//io:progress",
        "@absl",
    ],
)

# ---- simulate ----

# main() of every simulator binary; plugins are added by visim_simulator().
cc_library(
    name = "simulate_main",
    srcs = ["simulate_main.cc"],
    deps = [
        ":cli",
        ":progress_flags",
        "//base:echo",
        "//base:json_file",
        "//plugins:registry",
        "//sim:default_scene",
        "//sim:run",
        "//sim:scene",
        "@absl",
    ],
)

# The default simulator: every built-in plugin, the ones that bring large libraries (Embree,
# OpenCV, the ROS libraries) in optional_plugins.so, loaded only when a scene names one of them:
# a scene without images or bags starts in half the CPU time and maps 8 MB less.
visim_simulator(
    name = "simulate",
    plugins = [
        "//sim:core_builtin_plugins",
        ":optional_plugins_on_demand",
    ],
)

cc_binary(
    name = "optional_plugins.so",
    linkshared = 1,
    # Record only the shared libraries it calls: of Abseil's, the few it calls (whose symbols bind
    # to the simulate binary's own copy at load time, tools/simulator.bzl), not all 59: the others
    # would bind there too, but loading them costs start-up.
    linkopts = ["-Wl,--as-needed"],
    deps = ["//sim:optional_builtin_plugins"],
)

cc_library(
    name = "optional_plugins_on_demand",
    srcs = ["optional_plugins_on_demand.cc"],
    data = [":optional_plugins.so"],
    deps = [
        ":cli",
        "//plugins:registry",
        "@absl",
    ],
    alwayslink = 1,
)

cc_binary(
    name = "import_openvins",
    srcs = ["import_openvins_main.cc"],
    deps = [
        ":cli",
        "//base:input_file",
        "//importers:openvins_config",
        "//importers:openvins_scene",
        "//sim:all_builtin_plugins",
        "//io:atomic_file",
        "//sim:scene",
        "@absl",
    ],
)

# ---- end simulate ----

# ---- evaluate ----

# Estimator evaluation against ground truth: ATE, RPE, NEES, Monte Carlo aggregate, plots.
cc_binary(
    name = "evaluate",
    srcs = ["evaluate_main.cc"],
    data = ["plot_errors.py"],
    deps = [
        ":cli",
        ":progress_flags",
        "//eval:evaluation",
        "//eval:monte_carlo_stats",
        "//eval:evaluation_report",
        "//eval:trajectory_io",
        "//base:status",
        "//io:atomic_file",
        "//io:progress",
        "//trajectory:pose_file",
        "@absl",
    ],
)

# ---- end evaluate ----

# ---- monte_carlo, report (batch/) ----

# main() of monte_carlo; //tools:monte_carlo links it with every built-in plugin, tests link it
# with their own plugins.
cc_library(
    name = "monte_carlo_main",
    srcs = ["monte_carlo_main.cc"],
    deps = [
        ":cli",
        ":progress_flags",
        "//batch:monte_carlo",
        "//batch:plan",
        "//batch:slurm",
        "//batch:sweep",
        "//base:json_file",
        "//base:status",
        "//io:atomic_file",
        "//sim:default_scene",
        "//sim:run_budget",
        "//sim:scene",
        "@absl",
    ],
)

cc_binary(
    name = "monte_carlo",
    linkopts = ["-rdynamic"],
    deps = [
        ":monte_carlo_main",
        "//sim:all_builtin_plugins",
    ],
)

exports_files([
    "plot_report.py",
    "visim_reader.py",
])

exports_files(["report_reference_sweep.json"])

# The reference suite's figure_eight case uses the example user plugin, so it is linked here.
cc_binary(
    name = "report",
    srcs = ["report_main.cc"],
    data = [
        "plot_report.py",
        "report_reference_sweep.json",
    ],
    linkopts = ["-rdynamic"],
    deps = [
        ":cli",
        ":progress_flags",
        "//base:json_file",
        "//batch:fidelity_report",
        "//batch:reference_report",
        "//batch:sweep",
        "//examples/custom_plugin:figure_eight",
        "//io:atomic_file",
        "//sim:all_builtin_plugins",
        "@absl",
    ],
)

# ---- end monte_carlo, report ----

# ---- allan ----

# Overlapping Allan deviation of a simulated static IMU or of an IMU log, with fits and a plot.
cc_binary(
    name = "allan",
    srcs = ["allan_main.cc"],
    data = ["allan_plot.py"],
    deps = [
        ":cli",
        ":progress_flags",
        "//noise:all_imu_noise",
        "//noise:allan",
        "//noise:chain_densities",
        "//noise:random_stream",
        "//noise:units",
        "//plugins:config",
        "//base:json_file",
        "//base:status",
        "//imu:imu",
        "//imu:imu_csv",
        "//imu:imu_static_trajectory",
        "@absl",
        "//io:progress",
        "//io:text_writer",
    ],
)

# ---- end allan ----

# Compiled into every visim_cc_test (tools/testing.bzl): ThreadSanitizer's suppressions for the
# uninstrumented libraries Embree, TBB and GDAL. (A source, not a library: the runtime's own weak
# definition would win over one in a shared library, so it must be in the executable.)
exports_files(["tsan_suppressions.cc"])
