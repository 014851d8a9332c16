# Readers of other tools' configuration files (OpenVINS), turned into visim scenes by tools.
package(default_visibility = ["//visibility:public"])

cc_library(
    name = "openvins_config",
    srcs = ["openvins_config.cc"],
    hdrs = ["openvins_config.h"],
    deps = [
        "@absl",
        "@eigen",
        "@opencv",
    ],
)
