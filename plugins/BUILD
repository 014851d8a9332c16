# The base layer: plugin registries, strict JSON config, status helpers. Depends on nothing else
# in visim.
package(default_visibility = ["//visibility:public"])

cc_library(
    name = "status",
    hdrs = ["status_macros.h"],
    deps = ["@absl"],
)

cc_library(
    name = "config",
    srcs = [
        "config_errors.cc",
        "params.cc",
    ],
    hdrs = [
        "config_errors.h",
        "params.h",
    ],
    deps = [
        "@absl",
        "@eigen",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "registry",
    srcs = ["catalog.cc"],
    hdrs = [
        "catalog.h",
        "registry.h",
    ],
    deps = [
        ":config",
        ":status",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "json_file",
    srcs = ["json_file.cc"],
    hdrs = ["json_file.h"],
    deps = [
        "@absl",
        "@nlohmann_json//:json",
    ],
)

cc_test(
    name = "registry_test",
    srcs = ["test/registry_test.cc"],
    deps = [
        ":registry",
        "@gtest//:gtest_main",
    ],
)

cc_test(
    name = "params_test",
    srcs = ["test/params_test.cc"],
    deps = [
        ":config",
        "@gtest//:gtest_main",
    ],
)

cc_test(
    name = "json_file_test",
    srcs = ["test/json_file_test.cc"],
    deps = [
        ":json_file",
        "@gtest//:gtest_main",
    ],
)
