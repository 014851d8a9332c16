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
    name = "shared_truth",
    srcs = ["shared_truth.cc"],
    hdrs = ["shared_truth.h"],
    deps = [
        ":plan",
        "//base:input_file",
        "//base:json_file",
        "//base:status",
        "//io:atomic_file",
        "//sim:run",
        "//sim:scene",
        "@absl",
        "@nlohmann_json//:json",
        "@zlib",
    ],
)

cc_library(
    name = "monte_carlo",
    srcs = ["monte_carlo.cc"],
    hdrs = ["monte_carlo.h"],
    deps = [
        ":plan",
        ":shared_truth",
        "//base:echo",
        "//base:json_file",
        "//base:status",
        "//io:atomic_file",
        "//io:progress",
        "//sim:run",
        "//sim:run_budget",
        "//sim:scene",
        "//sim:simulator",
        "//trajectory",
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
    name = "error_stats",
    srcs = ["error_stats.cc"],
    hdrs = ["error_stats.h"],
)

cc_library(
    name = "number_format",
    hdrs = ["number_format.h"],
    deps = [
        "//io:text_writer",
        "@absl",
    ],
)

cc_library(
    name = "run_timer",
    srcs = ["run_timer.cc"],
    hdrs = ["run_timer.h"],
    deps = ["//base:stopwatch"],
)

cc_library(
    name = "dataset_csv",
    srcs = ["dataset_csv.cc"],
    hdrs = ["dataset_csv.h"],
    deps = [
        "//base:parse_double",
        "//io:text_lines",
        "//trajectory:time",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "reference_motion",
    srcs = ["reference_motion.cc"],
    hdrs = ["reference_motion.h"],
    deps = [
        "//trajectory",
        "@eigen",
    ],
)

cc_library(
    name = "reference_suite",
    srcs = ["reference_suite.cc"],
    hdrs = ["reference_suite.h"],
    deps = [
        "//io:text_writer",
        ":reference_motion",
        "//noise:random_stream",
        "//plugins:registry",
        "//trajectory",
        "//trajectory:lie",
        "//trajectory:pose_file",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "truth_error",
    srcs = ["truth_error.cc"],
    hdrs = ["truth_error.h"],
    deps = [
        "//trajectory:decimal_time",
        "//noise:chain_densities",
        "//io:text_lines",
        ":dataset_csv",
        ":error_stats",
        ":number_format",
        "//plugins:config",
        "//base:status",
        "//sim:scene",
        "//trajectory",
        "//trajectory:lie",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "dead_reckoning",
    srcs = ["dead_reckoning.cc"],
    hdrs = ["dead_reckoning.h"],
    deps = [
        "//trajectory:decimal_time",
        ":dataset_csv",
        ":error_stats",
        ":number_format",
        "//trajectory:lie",
        "@absl",
    ],
)

cc_library(
    name = "spline_dynamics",
    srcs = ["spline_dynamics.cc"],
    hdrs = ["spline_dynamics.h"],
    deps = [
        ":error_stats",
        "//trajectory",
        "@absl",
    ],
)

cc_library(
    name = "fidelity_report",
    srcs = ["fidelity_report.cc"],
    hdrs = ["fidelity_report.h"],
    deps = [
        "//trajectory:decimal_time",
        "//io:subprocess",
        ":dataset_csv",
        ":dead_reckoning",
        ":error_stats",
        ":number_format",
        ":run_timer",
        ":spline_dynamics",
        ":sweep",
        ":truth_error",
        "//base:status",
        "//io:atomic_file",
        "//io:progress",
        "//sim:run",
        "//sim:run_budget",
        "//sim:simulator",
        "//sim:scene",
        "//trajectory",
        "//trajectory:lie",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "reference_report",
    srcs = ["reference_report.cc"],
    hdrs = ["reference_report.h"],
    deps = [
        ":reference_suite",
        ":fidelity_report",
        "//base:status",
        "//io:atomic_file",
        "//io:progress",
        "@absl",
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

visim_cc_test(
    name = "shared_truth_test",
    tier = "e2e",
    srcs = ["test/shared_truth_test.cc"],
    data = ["//tools:visim_reader.py"],
    deps = [
        ":monte_carlo",
        ":plan",
        ":shared_truth",
        ":tree_compare",
        "//base:input_file",
        "//base:json_file",
        "//base:status",
        "//eval:evaluation",
        "//eval:evaluation_report",
        "//eval:monte_carlo_stats",
        "//eval:trajectory_io",
        "//reader:visim_folder",
        "//sim:all_builtin_plugins",
        "@absl",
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

cc_library(
    name = "report_test_util",
    testonly = 1,
    srcs = ["test/report_test_util.cc"],
    hdrs = ["test/report_test_util.h"],
    deps = [
        ":error_stats",
        ":tree_compare",
        "@absl",
        "@gtest//:gtest",
    ],
)

visim_cc_test(
    name = "fidelity_report_test",
    tier = "e2e",
    srcs = ["test/fidelity_report_test.cc"],
    data = ["//tools:plot_report.py"],
    deps = [
        "//io:atomic_file",
        ":fidelity_report",
        ":reference_suite",
        ":report_test_util",
        ":sweep",
        ":tree_compare",
        ":truth_error",
        "//sim:run",
        "//sim:scene",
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

visim_cc_test(
    name = "reference_motion_test",
    srcs = ["test/reference_motion_test.cc"],
    deps = [
        ":reference_motion",
        ":reference_suite",
        "//trajectory:lie",
        "//trajectory:all_trajectories",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "dynamics_test",
    srcs = ["test/dynamics_test.cc"],
    deps = [
        ":dead_reckoning",
        ":error_stats",
        ":spline_dynamics",
        "//plugins:registry",
        "//trajectory:all_trajectories",
        "//trajectory:lie",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "reference_report_test",
    tier = "e2e",
    srcs = ["test/reference_report_test.cc"],
    data = ["//tools:plot_report.py"],
    deps = [
        ":reference_report",
        ":reference_suite",
        ":report_test_util",
        ":tree_compare",
        ":truth_error",
        "//sim:all_builtin_plugins",
        "//sim:scene",
        "//trajectory:all_trajectories",
        "@absl",
        "@gtest//:gtest_main",
    ],
)
