# Portable fixed-width SIMD values (GCC/Clang vector extension) and the run-time choice of
# instruction set, shared by the hot loops.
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
