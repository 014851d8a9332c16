# The bottom layer: status helpers and JSON files. Depends on nothing else in visim.
load("//tools:testing.bzl", "visim_cc_test")
package(default_visibility = ["//visibility:public"])

cc_library(
    name = "status",
    hdrs = ["status_macros.h"],
    deps = ["@absl"],
)

cc_library(
    name = "json_file",
    srcs = ["json_file.cc"],
    hdrs = ["json_file.h"],
    deps = [
        "@absl",
        "@nlohmann_json//:json",
    ],
)

visim_cc_test(
    name = "json_file_test",
    srcs = ["test/json_file_test.cc"],
    deps = [
        ":json_file",
        "@gtest//:gtest_main",
    ],
)

cc_library(
    name = "stopwatch",
    srcs = ["stopwatch.cc"],
    hdrs = ["stopwatch.h"],
)

visim_cc_test(
    name = "stopwatch_test",
    srcs = ["test/stopwatch_test.cc"],
    deps = [
        ":stopwatch",
        "@gtest//:gtest_main",
    ],
)
