# Plugin registries, strict JSON config, and loading plugins from shared libraries. Depends only
# on base/.
load("//tools:testing.bzl", "visim_cc_test")
package(default_visibility = ["//visibility:public"])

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
        "//base:echo",
        "//base:input_file",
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
        ":plugin_library",
        "//base:echo",
        "//base:status",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

visim_cc_test(
    name = "registry_test",
    srcs = ["test/registry_test.cc"],
    deps = [
        ":registry",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "params_test",
    srcs = ["test/params_test.cc"],
    deps = [
        ":config",
        "@gtest//:gtest_main",
    ],
)

# dlopen of user plugin libraries (--plugin=lib.so): their registration lines land in the host's
# registries.
cc_library(
    name = "plugin_library",
    srcs = ["plugin_library.cc"],
    hdrs = ["plugin_library.h"],
    linkopts = ["-ldl"],
    deps = ["@absl"],
)
