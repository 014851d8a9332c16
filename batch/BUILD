# Monte Carlo batches (local threads or a Slurm job array), sweeps, and the error-against-run-time
# report.
load("//tools:testing.bzl", "visim_cc_test")
package(default_visibility = ["//visibility:public"])

cc_library(
    name = "sweep",
    srcs = ["sweep.cc"],
    hdrs = ["sweep.h"],
    deps = [
        "//plugins:config",
        "//base:json_file",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "plan",
    srcs = ["plan.cc"],
    hdrs = ["plan.h"],
    deps = [
        ":sweep",
        "//noise:seed_set",
        "//plugins:config",
        "//base:status",
        "//sim:scene",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "progress",
    srcs = ["progress.cc"],
    hdrs = ["progress.h"],
)

cc_library(
    name = "monte_carlo",
    srcs = ["monte_carlo.cc"],
    hdrs = ["monte_carlo.h"],
    deps = [
        ":plan",
        ":progress",
        "//base:json_file",
        "//base:status",
        "//io:atomic_file",
        "//sim:run",
        "//sim:scene",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "slurm",
    srcs = ["slurm.cc"],
    hdrs = ["slurm.h"],
    deps = [
        "//io:subprocess",
        "@absl",
    ],
)

cc_library(
    name = "fidelity_report",
    srcs = ["fidelity_report.cc"],
    hdrs = ["fidelity_report.h"],
    deps = [
        "//io:subprocess",
        ":sweep",
        "//base:status",
        "//io:atomic_file",
        "//sim:consistency",
        "//sim:run",
        "//sim:scene",
        "//trajectory",
        "//trajectory:lie",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

# ---- tests ----

cc_library(
    name = "tree_compare",
    testonly = 1,
    srcs = ["test/tree_compare.cc"],
    hdrs = ["test/tree_compare.h"],
    deps = [
        ":monte_carlo",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

visim_cc_test(
    name = "sweep_test",
    srcs = ["test/sweep_test.cc"],
    deps = [
        ":sweep",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "monte_carlo_test",
    tier = "e2e",
    srcs = ["test/monte_carlo_test.cc"],
    deps = [
        ":monte_carlo",
        ":plan",
        ":slurm",
        ":sweep",
        ":tree_compare",
        "//examples/custom_plugin:figure_eight",
        "//base:json_file",
        "//sim:all_builtin_plugins",
        "//sim:run",
        "//sim:scene",
        "@gtest//:gtest_main",
    ],
)

# The monte_carlo tool with the plugins the tests use, for the Slurm array tasks to call.
cc_binary(
    name = "monte_carlo_for_tests",
    testonly = 1,
    linkopts = ["-rdynamic"],
    deps = [
        "//examples/custom_plugin:figure_eight",
        "//sim:all_builtin_plugins",
        "//tools:monte_carlo_main",
    ],
)

# Brings up munge + slurmctld + slurmd on localhost (as root, outside the sandbox), runs a batch
# as a job array and compares it with the local batch byte for byte.
visim_cc_test(
    name = "slurm_cluster_test",
    tier = "slurm",
    srcs = ["test/slurm_cluster_test.cc"],
    data = [":monte_carlo_for_tests"],
    tags = [
        "exclusive",
        "local",
    ],
    deps = [
        ":tree_compare",
        "@absl",
        "@gtest//:gtest_main",
        "@nlohmann_json//:json",
    ],
)

visim_cc_test(
    name = "fidelity_report_test",
    tier = "e2e",
    srcs = ["test/fidelity_report_test.cc"],
    data = ["//tools:plot_report.py"],
    deps = [
        ":fidelity_report",
        ":sweep",
        ":tree_compare",
        "//base:json_file",
        "//plugins:registry",
        "//sim:all_builtin_plugins",
        "//trajectory:all_trajectories",
        "//trajectory:bspline_se3",
        "//trajectory:fit_residual",
        "//trajectory:pose_file",
        "@absl",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "monte_carlo_kill_test",
    tier = "e2e",
    srcs = ["test/monte_carlo_kill_test.cc"],
    data = [":monte_carlo_for_tests"],
    deps = [
        ":tree_compare",
        "@absl",
        "@gtest//:gtest_main",
    ],
)
