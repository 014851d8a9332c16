# Small geometric definitions shared by the map layer and the sensor layer.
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
