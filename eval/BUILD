# Evaluation of estimated trajectories against visim ground truth: readers, association,
# alignment, ATE/RPE/NEES, Monte Carlo aggregation and result files. The tool is
# //tools:evaluate.
load("//tools:benchmark.bzl", "visim_benchmark")
load("//tools:testing.bzl", "visim_cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "chi_square",
    srcs = ["chi_square.cc"],
    hdrs = ["chi_square.h"],
    deps = ["//base:status"],
)

cc_library(
    name = "statistics",
    srcs = ["statistics.cc"],
    hdrs = ["statistics.h"],
)

cc_library(
    name = "trajectory_io",
    srcs = ["trajectory_io.cc"],
    hdrs = ["trajectory_io.h"],
    deps = [
        "//base:parse_double",
        "//io:text_lines",
        "//trajectory:decimal_time",
        "//base:status",
        "//trajectory:pose_file",
        "//trajectory:time",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "association",
    srcs = ["association.cc"],
    hdrs = ["association.h"],
    deps = [
        "//base:status",
        "//trajectory:time",
        "@absl",
    ],
)

cc_library(
    name = "alignment",
    srcs = ["alignment.cc"],
    hdrs = ["alignment.h"],
    deps = [
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "metrics",
    srcs = ["metrics.cc"],
    hdrs = ["metrics.h"],
    deps = [
        ":chi_square",
        ":statistics",
        "//base:status",
        "//trajectory:pose_file",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "evaluation",
    srcs = ["evaluation.cc"],
    hdrs = ["evaluation.h"],
    deps = [
        ":alignment",
        ":association",
        ":metrics",
        ":trajectory_io",
        "//base:status",
        "//trajectory:time",
        "@absl",
    ],
)

cc_library(
    name = "monte_carlo_stats",
    srcs = ["monte_carlo_stats.cc"],
    hdrs = ["monte_carlo_stats.h"],
    deps = [
        ":chi_square",
        ":evaluation",
        ":statistics",
        "//base:status",
        "@absl",
    ],
)

cc_library(
    name = "evaluation_report",
    srcs = ["evaluation_report.cc"],
    hdrs = ["evaluation_report.h"],
    deps = [
        "//io:text_writer",
        "//trajectory:decimal_time",
        ":evaluation",
        ":monte_carlo_stats",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

# ---- tests ----

cc_library(
    name = "synthetic",
    testonly = 1,
    srcs = ["test/synthetic.cc"],
    hdrs = ["test/synthetic.h"],
    deps = [
        ":trajectory_io",
        "//trajectory:pose_file",
        "@eigen",
    ],
)

visim_cc_test(
    name = "chi_square_test",
    srcs = ["test/chi_square_test.cc"],
    deps = [
        ":chi_square",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "statistics_test",
    srcs = ["test/statistics_test.cc"],
    deps = [
        ":statistics",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "association_test",
    srcs = ["test/association_test.cc"],
    deps = [
        ":association",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "alignment_test",
    srcs = ["test/alignment_test.cc"],
    deps = [
        ":alignment",
        ":synthetic",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "metrics_test",
    srcs = ["test/metrics_test.cc"],
    deps = [
        ":evaluation",
        ":metrics",
        ":synthetic",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "monte_carlo_stats_test",
    srcs = ["test/monte_carlo_stats_test.cc"],
    deps = [
        ":evaluation",
        ":monte_carlo_stats",
        ":synthetic",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "trajectory_io_test",
    srcs = ["test/trajectory_io_test.cc"],
    data = glob(["testdata/**"]),
    deps = [
        ":trajectory_io",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "evaluation_report_test",
    srcs = ["test/evaluation_report_test.cc"],
    deps = [
        "//trajectory:decimal_time",
        ":evaluation",
        ":evaluation_report",
        ":synthetic",
        "@gtest//:gtest_main",
        "@nlohmann_json//:json",
    ],
)

# Runs the built tool: exit codes, written files, the plot.
visim_cc_test(
    name = "evaluate_tool_test",
    tier = "e2e",
    srcs = ["test/evaluate_tool_test.cc"],
    data = [
        "//tools:evaluate",
    ] + glob(["testdata/**"]),
    deps = [
        ":evaluation_report",
        ":synthetic",
        "@absl",
        "@bazel_tools//tools/cpp/runfiles",
        "@gtest//:gtest_main",
        "@nlohmann_json//:json",
    ],
)

visim_benchmark(
    name = "metrics_benchmark",
    testonly = 1,
    srcs = ["benchmark/metrics_benchmark.cc"],
    deps = [
        ":evaluation",
        ":synthetic",
    ],
)
