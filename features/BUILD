# The 3D point map: storage with a spatial index, the shared visibility rule, and map generators.
load("//noise:build_defs.bzl", "DETERMINISTIC_COPTS")
load("//tools:testing.bzl", "visim_cc_test")

package(default_visibility = ["//visibility:public"])

# The conservative single-precision first pass of a visibility query (SSE2 or AVX2, chosen at
# run time).
cc_library(
    name = "cell_scan",
    srcs = ["cell_scan.cc"],
    hdrs = ["cell_scan.h"],
    copts = DETERMINISTIC_COPTS,
    deps = [
        "//simd:lanes",
        "//base:status",
        "//simd:isa",
        "@eigen",
    ],
)

cc_library(
    name = "feature_map",
    srcs = ["feature_map.cc"],
    hdrs = ["feature_map.h"],
    deps = [
        ":cell_scan",
        "//base:chunked_array",
        "//base:status",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "map_camera",
    hdrs = ["map_camera.h"],
    deps = [
        "//geometry:camera_from_world",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "line_of_sight",
    hdrs = ["line_of_sight.h"],
    deps = [
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "visibility",
    srcs = ["visibility.cc"],
    hdrs = ["visibility.h"],
    copts = DETERMINISTIC_COPTS,
    deps = [
        "//geometry:sphere_directions",
        ":cell_scan",
        ":feature_map",
        ":line_of_sight",
        "//camera:camera_model",
        "//geometry:camera_from_world",
        "//base:prefetch",
        "//base:status",
        "@absl",
        "@eigen",
    ],
)

# The `feature_map` plugin category.
cc_library(
    name = "feature_map_generator",
    hdrs = ["feature_map_generator.h"],
    deps = [
        ":feature_map",
        ":visibility",
        "//camera:camera_model",
        "//trajectory",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "random_rays",
    srcs = ["random_rays.cc"],
    hdrs = ["random_rays.h"],
    alwayslink = 1,
    deps = [
        ":feature_map_generator",
        ":visibility",
        "//noise:random_stream",
        "//plugins:config",
        "//plugins:registry",
        "//base:status",
        "//trajectory:time",
        "@absl",
    ],
)

cc_library(
    name = "map_file",
    srcs = ["map_file.cc"],
    hdrs = ["map_file.h"],
    alwayslink = 1,
    deps = [
        "//base:parse_double",
        ":feature_map",
        ":feature_map_generator",
        "//plugins:config",
        "//plugins:registry",
        "@absl",
    ],
)

# Every built-in map generator; link this to have them all registered.
cc_library(
    name = "all_feature_maps",
    deps = [
        ":map_file",
        ":random_rays",
    ],
)

# Test helpers: a circular analytic trajectory and two simple lenses written on the lens interface.
cc_library(
    name = "test_scene",
    testonly = 1,
    hdrs = ["test/test_scene.h"],
    deps = [
        "//camera:camera_model",
        "//base:status",
        "//trajectory",
        "@absl",
        "@eigen",
    ],
)

visim_cc_test(
    name = "cell_scan_test",
    srcs = ["test/cell_scan_test.cc"],
    deps = [
        ":cell_scan",
        "//noise:random_stream",
        "@eigen",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "feature_map_test",
    srcs = ["test/feature_map_test.cc"],
    deps = [
        ":feature_map",
        ":test_scene",
        ":visibility",
        "//noise:random_stream",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "random_rays_test",
    srcs = ["test/random_rays_test.cc"],
    deps = [
        ":all_feature_maps",
        ":feature_map_generator",
        ":test_scene",
        ":visibility",
        "//plugins:registry",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "map_file_test",
    srcs = ["test/map_file_test.cc"],
    deps = [
        ":all_feature_maps",
        ":map_file",
        "//plugins:registry",
        "@gtest//:gtest_main",
    ],
)
