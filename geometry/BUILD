# Small geometric definitions shared by the map layer and the sensor layer.
load("//tools:testing.bzl", "visim_cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "camera_from_world",
    hdrs = ["camera_from_world.h"],
    deps = [
        "//simd:lanes",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "sphere_directions",
    hdrs = ["sphere_directions.h"],
    deps = ["@eigen"],
)

visim_cc_test(
    name = "sphere_directions_test",
    srcs = ["test/sphere_directions_test.cc"],
    deps = [
        ":sphere_directions",
        "@gtest//:gtest_main",
    ],
)
