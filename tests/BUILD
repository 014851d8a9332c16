# Tests that cross libraries: tools end to end, golden comparisons, numerical stability and the
# plugin conformance suites.

cc_library(
    name = "tool_runner",
    testonly = 1,
    srcs = ["tool_runner.cc"],
    hdrs = ["tool_runner.h"],
    deps = ["@gtest//:gtest"],
)

cc_test(
    name = "simulate_tool_test",
    srcs = ["simulate_tool_test.cc"],
    data = [
        "//examples/custom_plugin:figure_eight_plugin.so",
        "//examples/custom_plugin:simulate_with_figure_eight",
        "//tools:simulate",
    ],
    deps = [
        ":tool_runner",
        "@gtest//:gtest_main",
    ],
)
