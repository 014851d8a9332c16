# Output sinks (category "output"): one library per format; linking it registers it.
package(default_visibility = ["//visibility:public"])

cc_library(
    name = "sensor_yaml",
    srcs = ["sensor_yaml.cc"],
    hdrs = ["sensor_yaml.h"],
    deps = [
        "//noise:units",
        "//base:status",
        "//camera:camera_model",
        "//imu:imu",
        "//io:text_writer",
        "//plugins:registry",
        "@absl",
        "@eigen",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "euroc_output",
    srcs = ["euroc_output.cc"],
    deps = [
        ":sensor_yaml",
        "//features:feature_map",
        "//rig:camera_rig",
        "//sim:camera_frame",
        "//plugins:registry",
        "//base:status",
        "//imu:imu",
        "//io:atomic_file",
        "//sim:output_sink",
        "//io:text_writer",
    ],
    alwayslink = 1,
)

cc_library(
    name = "tum_groundtruth_output",
    srcs = ["tum_groundtruth_output.cc"],
    deps = [
        "//plugins:registry",
        "//base:status",
        "//sim:output_sink",
        "//trajectory:decimal_time",
        "//trajectory:sample_clock",
        "//io:text_writer",
    ],
    alwayslink = 1,
)

cc_library(
    name = "calibration_output",
    srcs = ["calibration_output.cc"],
    deps = [
        ":sensor_yaml",
        "//plugins:registry",
        "//base:status",
        "//io:atomic_file",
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
