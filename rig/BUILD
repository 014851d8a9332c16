# The camera rig: which map points each camera sees at a frame (visibility, selection), pixel
# noise, and the lookahead thread that computes upcoming frames' visibility.
load("//tools:benchmark.bzl", "visim_benchmark")
load("//tools:testing.bzl", "visim_cc_test")

package(default_visibility = ["//visibility:public"])

# The visibility of a camera's upcoming frames, on a second thread.
cc_library(
    name = "frame_lookahead",
    srcs = ["frame_lookahead.cc"],
    hdrs = ["frame_lookahead.h"],
    linkopts = ["-pthread"],
    deps = [
        "//base:prefetch",
        "//base:status",
        "//base:stopwatch",
        "//camera:camera_model",
        "//features:feature_map",
        "//features:visibility",
        "//trajectory",
        "//trajectory:time",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "camera_rig",
    srcs = ["camera_rig.cc"],
    hdrs = ["camera_rig.h"],
    deps = [
        ":frame_lookahead",
        "//base:status",
        "//camera:camera_model",
        "//features:feature_map",
        "//features:feature_map_generator",
        "//features:line_of_sight",
        "//features:visibility",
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

visim_cc_test(
    name = "camera_rig_test",
    srcs = ["test/camera_rig_test.cc"],
    deps = [
        ":camera_rig",
        "//camera:all_camera_models",
        "//features:all_feature_maps",
        "//features:feature_map_generator",
        "//features:test_scene",
        "//plugins:registry",
        "@gtest//:gtest_main",
    ],
)

# Camera speed: `bazel run //rig:camera_benchmark` (figures in docs/performance/cameras.md).
visim_benchmark(
    name = "camera_benchmark",
    srcs = ["benchmark/camera_benchmark.cc"],
    data = ["//trajectory:testdata/tum_corridor1_t0ns_qnorm.txt"],
    deps = [
        ":camera_rig",
        "//camera:all_camera_models",
        "//camera:camera_model",
        "//features:all_feature_maps",
        "//features:feature_map",
        "//features:feature_map_generator",
        "//features:visibility",
        "//noise:random_stream",
        "//plugins:registry",
        "//simd:isa",
        "//trajectory",
        "//trajectory:bspline_se3",
        "@eigen",
    ],
)
