# Time, Lie groups, pose files and trajectory models.
package(default_visibility = ["//visibility:public"])

cc_library(
    name = "time",
    hdrs = ["time.h"],
)

cc_library(
    name = "trajectory",
    srcs = ["trajectory.cc"],
    hdrs = ["trajectory.h"],
    deps = [
        ":time",
        "@absl",
        "@eigen",
    ],
)
