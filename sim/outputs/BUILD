# Output sinks (category "output"): one library per format; linking it registers it.
package(default_visibility = ["//visibility:public"])

cc_library(
    name = "sensor_yaml",
    srcs = ["sensor_yaml.cc"],
    hdrs = ["sensor_yaml.h"],
    deps = [
        "//noise:units",
        "//sensors:imu",
        "//sim:text_writer",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "euroc_output",
    srcs = ["euroc_output.cc"],
    deps = [
        ":sensor_yaml",
        "//features:feature_map",
        "//sensors:camera_rig",
        "//sim:camera_frame",
        "//plugins:registry",
        "//plugins:status",
        "//sensors:imu",
        "//sim:atomic_file",
        "//sim:output_sink",
        "//sim:text_writer",
    ],
    alwayslink = 1,
)

cc_library(
    name = "tum_groundtruth_output",
    srcs = ["tum_groundtruth_output.cc"],
    deps = [
        "//plugins:registry",
        "//plugins:status",
        "//sim:output_sink",
        "//trajectory:sample_clock",
        "//sim:text_writer",
    ],
    alwayslink = 1,
)

cc_library(
    name = "calibration_output",
    srcs = ["calibration_output.cc"],
    deps = [
        ":sensor_yaml",
        "//plugins:registry",
        "//plugins:status",
        "//sim:atomic_file",
        "//sim:output_sink",
    ],
    alwayslink = 1,
)

cc_library(
    name = "all_outputs",
    deps = [
        ":calibration_output",
        ":euroc_output",
        ":tum_groundtruth_output",
    ],
)
