# Files and processes: atomic file writes, the buffered text writer of the output sinks, the
# progress reporter of the long-running tools, and running a subprocess. Depends only on base/.
load("//tools:testing.bzl", "visim_cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "atomic_file",
    srcs = ["atomic_file.cc"],
    hdrs = ["atomic_file.h"],
    deps = [
        "//base:echo",
        "//base:status",
        "@absl",
    ],
)

cc_library(
    name = "text_writer",
    srcs = ["text_writer.cc"],
    hdrs = ["text_writer.h"],
    deps = [
        "@absl",
        "@zlib",
    ],
)

cc_library(
    name = "progress",
    srcs = ["progress.cc"],
    hdrs = ["progress.h"],
    deps = ["@absl"],
)

cc_library(
    name = "subprocess",
    srcs = ["subprocess.cc"],
    hdrs = ["subprocess.h"],
    deps = ["@absl"],
)

visim_cc_test(
    name = "progress_test",
    srcs = ["test/progress_test.cc"],
    deps = [
        ":progress",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "text_writer_test",
    srcs = ["test/text_writer_test.cc"],
    deps = [
        ":text_writer",
        "@gtest//:gtest_main",
        "@zlib",
    ],
)

cc_library(
    name = "gray_image",
    hdrs = ["gray_image.h"],
)

# PNG encoding (8/16-bit grey and RGB) and decoding to grey, with libpng.
cc_library(
    name = "png_file",
    srcs = ["png_file.cc"],
    hdrs = ["png_file.h"],
    deps = [
        ":gray_image",
        "@absl",
        "@libpng",
        "@zlib",
    ],
)

# JPEG decoding to grey, with libjpeg(-turbo).
cc_library(
    name = "jpeg_file",
    srcs = ["jpeg_file.cc"],
    hdrs = ["jpeg_file.h"],
    deps = [
        ":gray_image",
        "@absl",
        "@libjpeg",
    ],
)

# A texture image file, PNG or JPEG, as grey.
cc_library(
    name = "texture_image_file",
    srcs = ["texture_image_file.cc"],
    hdrs = ["texture_image_file.h"],
    deps = [
        ":gray_image",
        ":jpeg_file",
        ":png_file",
        "@absl",
    ],
)

# Checked against OpenCV's imread / imdecode (a decoder and encoder nobody here wrote).
visim_cc_test(
    name = "image_file_test",
    srcs = ["test/image_file_test.cc"],
    deps = [
        ":jpeg_file",
        ":png_file",
        ":texture_image_file",
        "@gtest//:gtest_main",
        "@opencv//:imgcodecs",
    ],
)
