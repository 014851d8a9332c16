# The bottom layer: status helpers and JSON files. Depends on nothing else in visim.
load("//tools:testing.bzl", "visim_cc_test")
package(default_visibility = ["//visibility:public"])

# Sources the fuzz targets compile with clang (//tests:fuzz_smoke_test).
exports_files([
    "echo.cc",
    "echo.h",
    "input_file.cc",
    "input_file.h",
    "json_file.cc",
    "json_file.h",
    "yaml_file.cc",
    "yaml_file.h",
])

cc_library(
    name = "status",
    hdrs = ["status_macros.h"],
    deps = ["@absl"],
)

# Input values echoed in messages are cut to a readable length.
cc_library(
    name = "echo",
    srcs = ["echo.cc"],
    hdrs = ["echo.h"],
    deps = ["@absl"],
)

# How many decimals a message needs to show a value above its limit.
cc_library(
    name = "decimals_above",
    hdrs = ["decimals_above.h"],
)

# Opening a file a user named: folders and missing files get their own messages.
cc_library(
    name = "input_file",
    srcs = ["input_file.cc"],
    hdrs = ["input_file.h"],
    deps = ["@absl"],
)

cc_library(
    name = "json_file",
    srcs = ["json_file.cc"],
    hdrs = ["json_file.h"],
    deps = [
        ":echo",
        ":input_file",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

visim_cc_test(
    name = "json_file_test",
    srcs = ["test/json_file_test.cc"],
    deps = [
        ":json_file",
        "@gtest//:gtest_main",
    ],
)

# YAML documents (OpenVINS and Kalibr configs) read into a tree whose nodes know their line.
cc_library(
    name = "yaml_file",
    srcs = ["yaml_file.cc"],
    hdrs = ["yaml_file.h"],
    deps = [
        ":echo",
        "@absl",
        "@libyaml",
    ],
)

visim_cc_test(
    name = "yaml_file_test",
    srcs = ["test/yaml_file_test.cc"],
    deps = [
        ":yaml_file",
        "@gtest//:gtest_main",
    ],
)

# The main heap's first megabytes on transparent huge pages (fewer, cheaper page faults).
cc_library(
    name = "huge_page_heap",
    srcs = ["huge_page_heap.cc"],
    hdrs = ["huge_page_heap.h"],
    deps = [":huge_page_slab"],
)

visim_cc_test(
    name = "huge_page_heap_test",
    srcs = ["test/huge_page_heap_test.cc"],
    deps = [
        ":huge_page_heap",
        "@absl",
        "@gtest//:gtest_main",
    ],
)

# Decimal tokens to doubles: absl::SimpleAtod's answer, faster.
cc_library(
    name = "parse_double",
    srcs = ["parse_double.cc"],
    hdrs = ["parse_double.h"],
    deps = ["@absl"],
)

visim_cc_test(
    name = "parse_double_test",
    srcs = ["test/parse_double_test.cc"],
    deps = [
        ":parse_double",
        "//simd:isa",
        "@absl",
        "@gtest//:gtest_main",
    ],
)

# Append-only storage in fixed chunks: grows without copying or moving its elements.
cc_library(
    name = "chunked_array",
    hdrs = ["chunked_array.h"],
    deps = [":huge_page_slab"],
)

# Whole transparent huge pages for the storage of large arrays.
cc_library(
    name = "huge_page_slab",
    srcs = ["huge_page_slab.cc"],
    hdrs = ["huge_page_slab.h"],
)

visim_cc_test(
    name = "chunked_array_test",
    srcs = ["test/chunked_array_test.cc"],
    deps = [
        ":chunked_array",
        ":huge_page_slab",
        "@gtest//:gtest_main",
    ],
)

# Cache hints for buffers handed between threads.
cc_library(
    name = "prefetch",
    srcs = ["prefetch.cc"],
    hdrs = ["prefetch.h"],
)

cc_library(
    name = "stopwatch",
    srcs = ["stopwatch.cc"],
    hdrs = ["stopwatch.h"],
)

visim_cc_test(
    name = "stopwatch_test",
    srcs = ["test/stopwatch_test.cc"],
    deps = [
        ":stopwatch",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "echo_test",
    srcs = ["test/echo_test.cc"],
    deps = [
        ":echo",
        "@gtest//:gtest_main",
    ],
)
