# Time, Lie groups, pose files and trajectory models.
load("//noise:build_defs.bzl", "DETERMINISTIC_COPTS")
load("//tools:benchmark.bzl", "visim_benchmark")
load("//tools:testing.bzl", "visim_cc_test")

exports_files([
    "testdata/tum_corridor1_t0ns_qnorm.txt",
    # Sources the fuzz targets compile with clang (//tests:fuzz_smoke_test).
    "decimal_time.cc",
    "decimal_time.h",
    "pose_file.cc",
    "pose_file.h",
    "time.h",
])

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "time",
    hdrs = ["time.h"],
)

cc_library(
    name = "sample_clock",
    hdrs = ["sample_clock.h"],
    deps = [":time"],
)

visim_cc_test(
    name = "sample_clock_test",
    srcs = ["test/sample_clock_test.cc"],
    deps = [
        ":sample_clock",
        "@gtest//:gtest_main",
    ],
)

cc_library(
    name = "trajectory",
    srcs = ["trajectory.cc"],
    hdrs = ["trajectory.h"],
    deps = [
        ":pose_file",
        ":time",
        "@absl",
        "@eigen",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "lie",
    srcs = ["lie.cc"],
    hdrs = ["lie.h"],
    deps = ["@eigen"],
)

cc_library(
    name = "decimal_time",
    srcs = ["decimal_time.cc"],
    hdrs = ["decimal_time.h"],
    deps = [
        ":time",
        "@absl",
    ],
)

cc_library(
    name = "pose_file",
    srcs = ["pose_file.cc"],
    hdrs = ["pose_file.h"],
    deps = [
        ":decimal_time",
        "//base:echo",
        "//base:input_file",
        "//base:parse_double",
        "//io:text_lines",
        "//simd:isa",
        ":time",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "fit_residual",
    srcs = ["fit_residual.cc"],
    hdrs = ["fit_residual.h"],
    deps = [
        ":lie",
        ":pose_file",
        ":trajectory",
        "@absl",
        "@eigen",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "spline_basis",
    hdrs = ["spline_basis.h"],
    deps = ["@eigen"],
)

# The pose-file keys, knot-spacing choice, checks and notes both spline plugins share.
cc_library(
    name = "spline_input",
    srcs = ["spline_input.cc"],
    hdrs = ["spline_input.h"],
    deps = [
        ":control_points",
        ":pose_file",
        ":uniform_knots",
        "//plugins:config",
        "//base:status",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "bspline_split",
    srcs = ["bspline_split.cc"],
    hdrs = ["bspline_split.h"],
    alwayslink = 1,
    deps = [
        ":control_points",
        ":lie",
        ":pose_file",
        ":spline_basis",
        ":spline_input",
        ":trajectory",
        ":uniform_knots",
        "//plugins:config",
        "//plugins:registry",
        "//base:status",
        "@absl",
        "@eigen",
    ],
)

# circle, lissajous and static.
cc_library(
    name = "analytic",
    srcs = ["analytic.cc"],
    hdrs = ["analytic.h"],
    alwayslink = 1,
    deps = [
        ":trajectory",
        "//plugins:config",
        "//plugins:registry",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "feasibility",
    srcs = ["feasibility.cc"],
    hdrs = ["feasibility.h"],
    deps = [
        ":control_points",
        "//base:decimals_above",
        ":fit_residual",
        ":lie",
        ":trajectory",
        "@absl",
        "@eigen",
        "@nlohmann_json//:json",
    ],
)

# Every built-in trajectory plugin; linking this registers them all.
cc_library(
    name = "all_trajectories",
    deps = [
        ":analytic",
        ":bspline_se3",
        ":bspline_split",
    ],
)

# ---- tests ----

visim_cc_test(
    name = "lie_test",
    srcs = ["test/lie_test.cc"],
    deps = [
        ":lie",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "pose_file_test",
    srcs = ["test/pose_file_test.cc"],
    data = glob(["testdata/*.txt", "testdata/*.csv"]),
    deps = [
        ":decimal_time",
        ":pose_file",
        "//simd:isa",
        "@gtest//:gtest_main",
    ],
)

cc_library(
    name = "uniform_knots",
    hdrs = ["uniform_knots.h"],
    deps = [":time"],
)

cc_library(
    name = "control_points",
    srcs = ["control_points.cc"],
    hdrs = ["control_points.h"],
    deps = [
        ":lie",
        "//base:decimals_above",
        ":pose_file",
        ":uniform_knots",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "se3_segment_jacobian",
    srcs = ["se3_segment_jacobian.cc"],
    hdrs = ["se3_segment_jacobian.h"],
    deps = [
        ":lie",
        "@eigen",
    ],
)

cc_library(
    name = "bspline_se3",
    srcs = [
        "bspline_se3.cc",
        "bspline_se3_fit.cc",
    ],
    hdrs = [
        "bspline_se3.h",
        "bspline_se3_kernel.h",
    ],
    alwayslink = 1,
    # -Wno-psabi: see bspline_se3_kernel.h (no 32-byte vector crosses a real call).
    copts = DETERMINISTIC_COPTS + ["-Wno-psabi"],
    deps = [
        "//simd:isa",
        "//simd:lanes",
        "//simd:sin_cos",
        ":control_points",
        ":fit_residual",
        ":lie",
        ":pose_file",
        ":se3_segment_jacobian",
        ":spline_input",
        ":trajectory",
        ":uniform_knots",
        "//plugins:config",
        "//plugins:registry",
        "//base:status",
        "@absl",
        "@eigen",
    ],
)

# Test helper: a 10 s walk to build deliberately broken trajectory plugins on.
cc_library(
    name = "test_walk_trajectory",
    testonly = 1,
    hdrs = ["test/walk_trajectory.h"],
    deps = [
        ":time",
        ":trajectory",
    ],
)

cc_library(
    name = "test_csv",
    testonly = 1,
    srcs = ["test/csv.cc"],
    hdrs = ["test/csv.h"],
    deps = ["@absl"],
)

visim_cc_test(
    name = "bspline_se3_golden_test",
    srcs = ["test/bspline_se3_golden_test.cc"],
    data = [
        "testdata/bspline_tum_corridor_t0ns_qnorm_control_points_every4.csv",
        "testdata/bspline_tum_corridor_t0ns_qnorm_every20.csv",
        "testdata/tum_corridor1_t0ns_qnorm.txt",
    ],
    deps = [
        ":bspline_se3",
        ":test_csv",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "bspline_se3_kernel_test",
    srcs = ["test/bspline_se3_kernel_test.cc"],
    copts = DETERMINISTIC_COPTS,
    deps = [
        ":bspline_se3",
        ":lie",
        "//simd:isa",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "bspline_se3_on_demand_test",
    srcs = ["test/bspline_se3_on_demand_test.cc"],
    deps = [
        ":bspline_se3",
        ":control_points",
        ":lie",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "bspline_se3_test",
    srcs = [
        "test/bspline_se3_test.cc",
        "test/spline_test_util.h",
    ],
    data = ["testdata/tum_corridor1_t0ns_qnorm.txt"],
    deps = [
        ":bspline_se3",
        ":feasibility",
        ":pose_file",
        "//plugins:registry",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "analytic_test",
    srcs = [
        "test/analytic_test.cc",
        "test/spline_test_util.h",
    ],
    deps = [
        ":all_trajectories",
        ":analytic",
        ":bspline_se3",
        ":feasibility",
        ":lie",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "bspline_split_test",
    srcs = [
        "test/bspline_split_test.cc",
        "test/spline_test_util.h",
    ],
    data = ["testdata/tum_corridor1_t0ns_qnorm.txt"],
    deps = [
        ":analytic",
        ":bspline_se3",
        ":bspline_split",
        ":spline_basis",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "feasibility_test",
    srcs = ["test/feasibility_test.cc"],
    data = ["testdata/tum_corridor1_t0ns_qnorm.txt"],
    deps = [
        ":all_trajectories",
        ":bspline_se3",
        ":feasibility",
        "@gtest//:gtest_main",
    ],
)

# ---- benchmarks ----

visim_benchmark(
    name = "trajectory_benchmark",
    srcs = ["benchmark/trajectory_benchmark.cc"],
    data = [
        "testdata/tum_corridor1_t0ns_qnorm.txt",
        "testdata/udel_arl_short_3400.txt",
    ],
    deps = [
        ":analytic",
        ":bspline_se3",
        ":bspline_split",
        ":pose_file",
    ],
)

visim_cc_test(
    name = "spline_input_test",
    srcs = ["test/spline_input_test.cc"],
    deps = [
        ":all_trajectories",
        ":bspline_se3",
        ":bspline_split",
        ":control_points",
        ":spline_input",
        "//plugins:registry",
        "@absl",
        "@gtest//:gtest_main",
        "@zlib",
    ],
)

visim_cc_test(
    name = "se3_segment_jacobian_test",
    srcs = ["test/se3_segment_jacobian_test.cc"],
    deps = [
        ":se3_segment_jacobian",
        "@gtest//:gtest_main",
    ],
)
