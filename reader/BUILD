# Readers of visim's own output folders, for clients (an estimator's file-based runner).
package(default_visibility = ["//visibility:public"])

cc_library(
    name = "visim_folder",
    srcs = ["visim_folder.cc"],
    hdrs = ["visim_folder.h"],
    deps = [
        "//base:parse_double",
        "//base:status",
        "//io:text_lines",
        "@absl",
        "@eigen",
    ],
)
