# Files and processes: atomic file writes, the buffered text writer of the output sinks and its
# shortest round-trip double formatter, the progress reporter of the long-running tools, and
# running a subprocess. Depends only on base/.
load("//tools:benchmark.bzl", "visim_benchmark")
load("//tools:testing.bzl", "visim_cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "atomic_file",
    srcs = ["atomic_file.cc"],
    hdrs = ["atomic_file.h"],
    deps = [
        "//base:echo",
        "//base:input_file",
        "//base:status",
        "@absl",
    ],
)

cc_library(
    name = "text_writer",
    srcs = ["text_writer.cc"],
    hdrs = ["text_writer.h"],
    deps = [
        ":shortest_double",
        "@absl",
        "@zlib",
    ],
)

# The 126-bit powers of ten of the shortest-double formatter, computed with Python's exact
# integers at build time (the script also proves the formatter's log formulas exact).
genrule(
    name = "shortest_double_pow10",
    srcs = ["shortest_double_table.py"],
    outs = ["shortest_double_pow10.h"],
    cmd = "python3 $(location shortest_double_table.py) > $@",
)

cc_library(
    name = "shortest_double",
    srcs = [
        "shortest_double.cc",
        ":shortest_double_pow10",
    ],
    hdrs = ["shortest_double.h"],
    deps = [
        "//base:status",
        "//simd:isa",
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
    name = "atomic_file_test",
    srcs = ["test/atomic_file_test.cc"],
    deps = [
        ":atomic_file",
        "@gtest//:gtest_main",
    ],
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

cc_library(
    name = "to_chars_reference",
    testonly = 1,
    srcs = ["test/to_chars_reference.cc"],
    hdrs = ["test/to_chars_reference.h"],
    deps = [
        ":shortest_double",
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

# About 4 s, but 45 s and more under AddressSanitizer (--config=asan) on a busy machine: past a
# small test's 60 s.
visim_cc_test(
    name = "shortest_double_test",
    size = "medium",
    srcs = ["test/shortest_double_test.cc"],
    deps = [
        ":shortest_double",
        ":to_chars_reference",
        "//simd:isa",
        "@gtest//:gtest_main",
    ],
)

# The same checks on the formatter's portable digit split (the one non-x86 builds use): the
# sources compiled again with VISIM_SHORTEST_DOUBLE_PORTABLE, in one binary of their own.
visim_cc_test(
    name = "shortest_double_portable_test",
    srcs = [
        "shortest_double.cc",
        "shortest_double.h",
        "test/shortest_double_test.cc",
        "test/to_chars_reference.cc",
        "test/to_chars_reference.h",
        ":shortest_double_pow10",
    ],
    copts = ["-DVISIM_SHORTEST_DOUBLE_PORTABLE"],
    deps = [
        "//base:status",
        "//simd:isa",
        "@absl",
        "@gtest//:gtest_main",
    ],
)

# 1e9 random bit patterns against std::to_chars: minutes, so only when asked for by name.
visim_cc_test(
    name = "shortest_double_sweep_test",
    size = "enormous",
    srcs = ["test/shortest_double_sweep.cc"],
    linkstatic = 1,  # one file, so a copy of the binary runs anywhere
    tags = ["manual"],
    deps = [
        ":shortest_double",
        ":to_chars_reference",
    ],
)

visim_benchmark(
    name = "shortest_double_benchmark",
    srcs = ["benchmark/shortest_double_benchmark.cc"],
    deps = [
        ":shortest_double",
        "//simd:isa",
    ],
)

# Line-by-line reading of a plain or gzip-compressed text file (zlib), for visim's readers.
cc_library(
    name = "text_lines",
    srcs = ["text_lines.cc"],
    hdrs = ["text_lines.h"],
    deps = [
        "@absl",
        "@zlib",
    ],
)

visim_cc_test(
    name = "text_lines_test",
    srcs = ["test/text_lines_test.cc"],
    deps = [
        ":text_lines",
        "@gtest//:gtest_main",
        "@zlib",
    ],
)
