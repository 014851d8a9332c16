# Random streams and IMU noise processes.
load("//noise:build_defs.bzl", "DETERMINISTIC_COPTS")

package(default_visibility = ["//visibility:public"])

exports_files(["build_defs.bzl"])

cc_library(
    name = "random_stream",
    srcs = ["random_stream.cc"],
    hdrs = ["random_stream.h"],
    copts = DETERMINISTIC_COPTS,
    deps = [
        "//plugins:status",
        "@absl",
    ],
)

cc_library(
    name = "seed_set",
    srcs = ["seed_set.cc"],
    hdrs = ["seed_set.h"],
    copts = DETERMINISTIC_COPTS,
    deps = [
        ":random_stream",
        "//plugins:config",
        "@absl",
    ],
)

cc_test(
    name = "random_stream_test",
    srcs = ["test/random_stream_test.cc"],
    deps = [
        ":random_stream",
        "@gtest//:gtest_main",
    ],
)

cc_test(
    name = "seed_set_test",
    srcs = ["test/seed_set_test.cc"],
    deps = [
        ":seed_set",
        "//plugins:config",
        "@gtest//:gtest_main",
    ],
)

cc_library(
    name = "units",
    srcs = ["units.cc"],
    hdrs = ["units.h"],
    deps = [
        "//plugins:config",
        "@absl",
    ],
)

cc_library(
    name = "noise_process",
    srcs = ["noise_process.cc"],
    hdrs = ["noise_process.h"],
    copts = DETERMINISTIC_COPTS,
    deps = [
        ":random_stream",
        "//plugins:config",
        "//plugins:registry",
        "//plugins:status",
        "@absl",
        "@eigen",
        "@nlohmann_json//:json",
    ],
)

# One library per built-in noise process; linking it registers it.
[cc_library(
    name = name,
    srcs = [name + ".cc"],
    copts = DETERMINISTIC_COPTS,
    alwayslink = 1,
    deps = [
        ":noise_process",
        ":units",
        "//plugins:registry",
        "@eigen",
    ],
) for name in [
    "white_noise",
    "random_walk_noise",
    "openvins_noise",
    "gauss_markov_noise",
    "constant_bias_noise",
    "quantization_noise",
    "saturation_noise",
]]

# Every built-in imu_noise plugin.
cc_library(
    name = "all_imu_noise",
    deps = [
        ":constant_bias_noise",
        ":gauss_markov_noise",
        ":openvins_noise",
        ":quantization_noise",
        ":random_walk_noise",
        ":saturation_noise",
        ":white_noise",
    ],
)

cc_test(
    name = "noise_process_test",
    srcs = ["test/noise_process_test.cc"],
    deps = [
        ":all_imu_noise",
        ":noise_process",
        ":units",
        "//plugins:registry",
        "@gtest//:gtest_main",
    ],
)

cc_library(
    name = "allan",
    srcs = ["allan.cc"],
    hdrs = ["allan.h"],
    deps = [
        "//plugins:status",
        "@absl",
    ],
)

cc_test(
    name = "allan_test",
    srcs = ["test/allan_test.cc"],
    deps = [
        ":allan",
        ":random_stream",
        "@gtest//:gtest_main",
    ],
)
