# Output sinks (category "output"): one library per format; linking it registers it.
load("@rosbag//:defs.bzl", "HAVE_ROSBAG")
load("//tools:benchmark.bzl", "visim_benchmark")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "sensor_yaml",
    srcs = ["sensor_yaml.cc"],
    hdrs = ["sensor_yaml.h"],
    deps = [
        "//noise:chain_densities",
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

# The ground-truth rate option shared by the writers that log the truth at IMU samples.
cc_library(
    name = "groundtruth_rate",
    hdrs = ["groundtruth_rate.h"],
    deps = [
        "//base:status",
        "//trajectory:sample_clock",
        "//trajectory:time",
    ],
)

# CSV rows of a stamp and doubles, written a block at a time (their digits found together).
cc_library(
    name = "stamped_rows",
    hdrs = ["stamped_rows.h"],
    deps = [
        "//base:status",
        "//io:shortest_double",
        "//io:text_writer",
    ],
)

cc_library(
    name = "euroc_output",
    srcs = ["euroc_output.cc"],
    deps = [
        ":groundtruth_rate",
        ":sensor_yaml",
        ":stamped_rows",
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

# Only where Debian's ROS 1 bag libraries are installed (third_party/rosbag); elsewhere a scene
# asking for "rosbag" gets the registry's unknown-type error listing the outputs that exist.
[cc_library(
    name = "bag_writer",
    srcs = ["bag_writer.cc"],
    hdrs = ["bag_writer.h"],
    deps = [
        "@absl",
        "@rosbag",
    ],
) for _ in ([1] if HAVE_ROSBAG else [])]

[cc_library(
    name = "rosbag_output",
    srcs = ["rosbag_output.cc"],
    deps = [
        "//noise:chain_densities",
        ":bag_writer",
        ":groundtruth_rate",
        ":sensor_yaml",
        "//plugins:registry",
        "//base:status",
        "//camera:camera_model",
        "//rig:camera_rig",
        "//imu:imu",
        "//sim:camera_frame",
        "//sim:output_sink",
        "//trajectory:decimal_time",
        "@absl",
        "@rosbag",
    ],
    alwayslink = 1,
) for _ in ([1] if HAVE_ROSBAG else [])]

# Memory of the bag sink over long streams (heap growth per MB written); smoke: 60 s only.
[visim_benchmark(
    name = "rosbag_benchmark",
    srcs = ["benchmark/rosbag_benchmark.cc"],
    smoke_args = ["--benchmark_filter=BM_RosbagStreamMemory/60"],
    deps = [
        ":rosbag_output",
        "//plugins:registry",
        "//camera:all_camera_models",
        "//rig:camera_rig",
        "//imu:imu",
        "//sim:camera_frame",
        "//sim:output_sink",
        "//trajectory",
        "//trajectory:analytic",
    ],
) for _ in ([1] if HAVE_ROSBAG else [])]

cc_library(
    name = "euroc_images_output",
    srcs = ["euroc_images_output.cc"],
    linkopts = ["-lpthread"],
    deps = [
        "//plugins:registry",
        "//base:status",
        "//io:atomic_file",
        "//io:png_file",
        "//sim:output_sink",
    ],
    alwayslink = 1,
)

# PNG encoding of a rendered frame: io/png_file against OpenCV's imencode.
visim_benchmark(
    name = "png_benchmark",
    testonly = 1,
    srcs = ["benchmark/png_benchmark.cc"],
    deps = [
        "//base:status",
        "//camera:all_camera_models",
        "//io:png_file",
        "//plugins:registry",
        "//render:embree_renderer",
        "//render:render_test_util",
        "//world:box_worlds",
        "//world",
        "@opencv//:imgcodecs",
    ],
)

cc_library(
    name = "all_outputs",
    deps = [
        ":core_outputs",
        ":optional_outputs",
    ],
)

# The outputs that need no library beyond the core's.
cc_library(
    name = "core_outputs",
    deps = [
        ":calibration_output",
        ":euroc_output",
        ":tum_groundtruth_output",
    ],
)

# The outputs of rendered images (libpng) and ROS bags (the ROS serialisation libraries).
cc_library(
    name = "optional_outputs",
    deps = [":euroc_images_output"] + ([":rosbag_output"] if HAVE_ROSBAG else []),
)
