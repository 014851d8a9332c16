# Rendering camera images of the world (category "renderer"). Only scenes with a "render" block
# build a renderer; the interface carries no ray-tracing dependency.
load("//tools:benchmark.bzl", "visim_benchmark")
load("//tools:testing.bzl", "visim_cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "image_renderer",
    hdrs = ["image_renderer.h"],
    deps = [
        "//camera:camera_model",
        "//features:line_of_sight",
        "//trajectory",
        "//world",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "camera_rays",
    srcs = ["camera_rays.cc"],
    hdrs = ["camera_rays.h"],
    deps = ["//camera:camera_model"],
)

cc_library(
    name = "row_workers",
    srcs = ["row_workers.cc"],
    hdrs = ["row_workers.h"],
    linkopts = ["-lpthread"],
)

cc_library(
    name = "camera_effects",
    hdrs = ["camera_effects.h"],
    deps = [
        "//plugins:config",
        "@absl",
    ],
)

cc_library(
    name = "rectangle_caster",
    srcs = ["rectangle_caster.cc"],
    hdrs = ["rectangle_caster.h"],
    deps = [
        "//world",
        "@eigen",
    ],
)

cc_library(
    name = "embree_scene",
    srcs = ["embree_scene.cc"],
    hdrs = ["embree_scene.h"],
    deps = [
        "//base:status",
        "//features:line_of_sight",
        "//world",
        "@absl",
        "@eigen",
        "@embree",
    ],
)

cc_library(
    name = "embree_renderer",
    srcs = ["embree_renderer.cc"],
    alwayslink = 1,
    deps = [
        ":camera_effects",
        ":camera_rays",
        ":embree_scene",
        ":image_renderer",
        ":rectangle_caster",
        ":row_workers",
        "//noise:random_stream",
        "//simd:isa",
        "//plugins:registry",
        "//base:status",
        "@absl",
        "@embree",
    ],
)

cc_library(
    name = "render_test_util",
    testonly = 1,
    srcs = ["test/render_test_util.cc"],
    hdrs = ["test/render_test_util.h"],
    deps = [
        ":image_renderer",
        "//plugins:registry",
        "//base:status",
        "//world",
        "//world:procedural_texture",
        "@nlohmann_json//:json",
    ],
)

visim_cc_test(
    name = "embree_renderer_test",
    srcs = ["test/embree_renderer_test.cc"],
    deps = [
        ":embree_renderer",
        ":render_test_util",
        "//plugins:registry",
        "//simd:isa",
        "//camera:all_camera_models",
        "//world:box_worlds",
        "@gtest//:gtest_main",
        "@opencv//:imgproc",
    ],
)

visim_cc_test(
    name = "row_workers_test",
    srcs = ["test/row_workers_test.cc"],
    deps = [
        ":row_workers",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "klt_tracking_test",
    size = "medium",
    srcs = ["test/klt_tracking_test.cc"],
    deps = [
        ":embree_renderer",
        ":render_test_util",
        "//plugins:registry",
        "//camera:all_camera_models",
        "//world:box_worlds",
        "@gtest//:gtest_main",
        "@opencv//:video",
    ],
)

visim_benchmark(
    name = "render_benchmark",
    testonly = 1,
    srcs = ["benchmark/render_benchmark.cc"],
    deps = [
        ":camera_rays",
        ":embree_renderer",
        ":embree_scene",
        ":render_test_util",
        "//plugins:registry",
        "//base:status",
        "//camera:all_camera_models",
        "//world:box_worlds",
    ],
)
