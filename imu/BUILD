# The IMU model (category-free: one model, configured by noise-process plugin chains).
load("//tools:benchmark.bzl", "visim_benchmark")
load("//noise:build_defs.bzl", "DETERMINISTIC_COPTS")
load("//tools:testing.bzl", "visim_cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "imu",
    srcs = ["imu.cc"],
    hdrs = ["imu.h"],
    copts = DETERMINISTIC_COPTS,
    deps = [
        "//base:status",
        "//noise:noise_process",
        "//noise:random_stream",
        "//plugins:config",
        "//plugins:registry",
        "//trajectory",
        "//trajectory:sample_clock",
        "//trajectory:time",
        "@absl",
        "@eigen",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "imu_csv",
    srcs = ["imu_csv.cc"],
    hdrs = ["imu_csv.h"],
    deps = [
        "//base:parse_double",
        "//io:text_lines",
        "//trajectory:time",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "imu_static_trajectory",
    hdrs = ["imu_static_trajectory.h"],
    deps = [
        "//trajectory",
        "@eigen",
    ],
)

visim_cc_test(
    name = "imu_csv_test",
    srcs = ["test/imu_csv_test.cc"],
    deps = [
        ":imu_csv",
        "@gtest//:gtest_main",
        "@zlib",
    ],
)

visim_cc_test(
    name = "imu_test",
    srcs = ["test/imu_test.cc"],
    deps = [
        ":imu",
        "//noise:all_imu_noise",
        "//noise:seed_set",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "imu_golden_stats_test",
    srcs = ["test/imu_golden_stats_test.cc"],
    data = ["testdata/imu_noisy_tum_corridor_t0_stats.json"],
    deps = [
        ":imu",
        ":imu_static_trajectory",
        "//base:json_file",
        "//noise:all_imu_noise",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "imu_allan_test",
    size = "medium",
    srcs = ["test/imu_allan_test.cc"],
    deps = [
        ":imu",
        ":imu_static_trajectory",
        "//noise:all_imu_noise",
        "//noise:allan",
        "@gtest//:gtest_main",
    ],
)

# `bazel run //imu:imu_benchmark` for the figures (docs/performance/imu.md).
visim_benchmark(
    name = "imu_benchmark",
    srcs = ["benchmark/imu_benchmark.cc"],
    data = ["//trajectory:testdata/tum_corridor1_t0ns_qnorm.txt"],
    deps = [
        ":imu",
        ":imu_static_trajectory",
        "//noise:all_imu_noise",
        "//trajectory:bspline_se3",
        "//trajectory:pose_file",
    ],
)
