# Portable fixed-width SIMD values (GCC/Clang vector extension) and the run-time choice of
# instruction set, shared by the hot loops.
load("//noise:build_defs.bzl", "DETERMINISTIC_COPTS")
load("//tools:testing.bzl", "visim_cc_test")
package(default_visibility = ["//visibility:public"])

cc_library(
    name = "lanes",
    hdrs = ["lanes.h"],
)

cc_library(
    name = "isa",
    srcs = ["isa.cc"],
    hdrs = ["isa.h"],
)

visim_cc_test(
    name = "isa_test",
    srcs = ["test/isa_test.cc"],
    deps = [
        ":isa",
        "@gtest//:gtest_main",
    ],
)

cc_library(
    name = "sin_cos",
    hdrs = ["sin_cos.h"],
    deps = [":lanes"],
)

visim_cc_test(
    name = "sin_cos_test",
    srcs = ["test/sin_cos_test.cc"],
    copts = DETERMINISTIC_COPTS,
    deps = [
        ":isa",
        ":lanes",
        ":sin_cos",
        "@gtest//:gtest_main",
    ],
)
