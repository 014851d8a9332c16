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
