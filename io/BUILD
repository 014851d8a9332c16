# Files and processes: atomic file writes, the buffered text writer of the output sinks, the
# progress bar, and running a subprocess. Depends only on base/.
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
    deps = ["@absl"],
)

cc_library(
    name = "progress_bar",
    srcs = ["progress_bar.cc"],
    hdrs = ["progress_bar.h"],
)

cc_library(
    name = "subprocess",
    srcs = ["subprocess.cc"],
    hdrs = ["subprocess.h"],
    deps = ["@absl"],
)
