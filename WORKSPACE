workspace(name = "visim")

# Everything is offline: Bazel's own helper repositories are mapped to local copies, and the
# system libraries come from Debian's -dev packages (see scripts/setup.sh).

local_repository(
    name = "rules_cc",
    path = "third_party/rules_cc",
)

local_repository(
    name = "rules_java",
    path = "/usr/share/bazel/rules/java",
)

local_repository(
    name = "remote_coverage_tools",
    path = "third_party/remote_coverage_tools",
)

new_local_repository(
    name = "eigen",
    build_file = "//third_party:eigen.BUILD",
    path = "/usr",
)

new_local_repository(
    name = "absl",
    build_file = "//third_party:absl.BUILD",
    path = "/usr",
)

new_local_repository(
    name = "nlohmann_json",
    build_file = "//third_party:nlohmann_json.BUILD",
    path = "/usr",
)

new_local_repository(
    name = "opencv",
    build_file = "//third_party:opencv.BUILD",
    path = "/usr",
)

new_local_repository(
    name = "gtest",
    build_file = "//third_party:gtest.BUILD",
    path = "/usr",
)

new_local_repository(
    name = "benchmark",
    build_file = "//third_party:benchmark.BUILD",
    path = "/usr",
)

# ROS 1 bag libraries, only when installed: @rosbag//:defs.bzl says whether they were found.
load("//third_party/rosbag:rosbag_configure.bzl", "rosbag_configure")

rosbag_configure(name = "rosbag")

new_local_repository(
    name = "embree",
    build_file = "//third_party:embree.BUILD",
    path = "/usr",
)

new_local_repository(
    name = "zlib",
    build_file = "//third_party:zlib.BUILD",
    path = "/usr",
)

new_local_repository(
    name = "libyaml",
    build_file = "//third_party:libyaml.BUILD",
    path = "/usr",
)

new_local_repository(
    name = "libpng",
    build_file = "//third_party:libpng.BUILD",
    path = "/usr",
)

new_local_repository(
    name = "libjpeg",
    build_file = "//third_party:libjpeg.BUILD",
    path = "/usr",
)

new_local_repository(
    name = "tinyobjloader",
    build_file = "//third_party:tinyobjloader.BUILD",
    path = "/usr",
)
