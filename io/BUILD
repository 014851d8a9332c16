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
