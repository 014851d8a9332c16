# The world category: textured scene geometry that camera images are rendered from.
load("//tools:testing.bzl", "visim_cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "texture",
    srcs = ["texture.cc"],
    hdrs = ["texture.h"],
)

cc_library(
    name = "world",
    srcs = ["world.cc"],
    hdrs = ["world.h"],
    deps = [
        ":texture",
        "//base:status",
        "@eigen",
    ],
)

cc_library(
    name = "procedural_texture",
    srcs = ["procedural_texture.cc"],
    hdrs = ["procedural_texture.h"],
    deps = [
        "//noise:random_stream",
        "//plugins:config",
    ],
)

cc_library(
    name = "box_worlds",
    srcs = ["box_worlds.cc"],
    alwayslink = 1,
    deps = [
        ":procedural_texture",
        ":world",
        "//plugins:registry",
        "@absl",
    ],
)

cc_library(
    name = "obj_world",
    srcs = ["obj_world.cc"],
    alwayslink = 1,
    deps = [
        ":world",
        "//base:status",
        "//plugins:registry",
        "@absl",
        "//io:texture_image_file",
        "@eigen",
        "@tinyobjloader",
    ],
)

# The feature map at texture corners (category feature_map, but it reads a world).
cc_library(
    name = "from_world_map",
    srcs = ["from_world_map.cc"],
    alwayslink = 1,
    deps = [
        ":world",
        "//features:feature_map_generator",
        "//plugins:registry",
        "//base:status",
        "@absl",
        "@opencv//:imgproc",
    ],
)

# Every built-in world; link this to have them all registered.
cc_library(
    name = "all_worlds",
    deps = [
        ":box_worlds",
        ":from_world_map",
        ":obj_world",
    ],
)

visim_cc_test(
    name = "world_test",
    srcs = ["test/world_test.cc"],
    deps = [
        ":all_worlds",
        ":procedural_texture",
        ":texture",
        ":world",
        "//features:feature_map_generator",
        "//plugins:registry",
        "//simd:isa",
        "@gtest//:gtest_main",
        "@opencv//:imgcodecs",
    ],
)
