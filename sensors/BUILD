# Sensor models.
load("//tools:benchmark.bzl", "visim_benchmark")
load("//noise:build_defs.bzl", "DETERMINISTIC_COPTS")

package(default_visibility = ["//visibility:public"])

# ---- IMU ----

cc_library(
    name = "imu",
    srcs = ["imu.cc"],
    hdrs = ["imu.h"],
    copts = DETERMINISTIC_COPTS,
    deps = [
        "//noise:noise_process",
        "//noise:random_stream",
        "//plugins:config",
        "//plugins:registry",
        "//plugins:status",
        "//trajectory",
        "//trajectory:sample_clock",
        "//trajectory:time",
        "@absl",
        "@eigen",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "imu_csv",
    srcs = ["imu_csv.cc"],
    hdrs = ["imu_csv.h"],
    deps = [
        "//trajectory:time",
        "@absl",
        "@eigen",
    ],
)

cc_test(
    name = "imu_csv_test",
    srcs = ["test/imu_csv_test.cc"],
    deps = [
        ":imu_csv",
        "@gtest//:gtest_main",
    ],
)

cc_library(
    name = "imu_static_trajectory",
    hdrs = ["imu_static_trajectory.h"],
    deps = [
        "//trajectory",
        "@eigen",
    ],
)

cc_test(
    name = "imu_test",
    srcs = ["test/imu_test.cc"],
    deps = [
        ":imu",
        "//noise:all_imu_noise",
        "//noise:seed_set",
        "@gtest//:gtest_main",
    ],
)

cc_test(
    name = "imu_golden_stats_test",
    srcs = ["test/imu_golden_stats_test.cc"],
    data = ["testdata/imu_noisy_tum_corridor_t0_stats.json"],
    deps = [
        ":imu",
        ":imu_static_trajectory",
        "//noise:all_imu_noise",
        "//plugins:json_file",
        "@gtest//:gtest_main",
    ],
)

cc_test(
    name = "imu_allan_test",
    size = "medium",
    srcs = ["test/imu_allan_test.cc"],
    deps = [
        ":imu",
        ":imu_static_trajectory",
        "//noise:all_imu_noise",
        "//noise:allan",
        "@gtest//:gtest_main",
    ],
)

# `bazel run //sensors:imu_benchmark` for the figures (docs/performance/imu.md).
visim_benchmark(
    name = "imu_benchmark",
    srcs = ["test/imu_benchmark.cc"],
    data = ["//trajectory:testdata/tum_corridor1_t0ns_qnorm.txt"],
    deps = [
        ":imu",
        ":imu_static_trajectory",
        "//noise:all_imu_noise",
        "//trajectory:bspline_se3",
        "//trajectory:pose_file",
    ],
)

# ---- end IMU ----

# ---- Cameras: lens models, camera rig, observations ----

cc_library(
    name = "camera_model",
    hdrs = ["camera_model.h"],
    deps = [
        "//geometry:camera_from_world",
        "@absl",
        "@eigen",
    ],
)

# Shared by the built-in lens models: common intrinsics, CRTP base, fold search.
cc_library(
    name = "camera_model_impl",
    srcs = ["camera_model_impl.cc"],
    hdrs = ["camera_model_impl.h"],
    deps = [
        ":camera_model",
        "//plugins:config",
        "//simd:isa",
        "//simd:lanes",
        "@absl",
        "@eigen",
    ],
)

cc_library(
    name = "camera_pinhole",
    srcs = ["camera_pinhole.cc"],
    hdrs = ["camera_pinhole.h"],
    alwayslink = 1,
    copts = DETERMINISTIC_COPTS,
    deps = [
        ":camera_model_impl",
        "//plugins:registry",
    ],
)

cc_library(
    name = "camera_radtan",
    srcs = ["camera_radtan.cc"],
    hdrs = ["camera_radtan.h"],
    alwayslink = 1,
    copts = DETERMINISTIC_COPTS,
    deps = [
        ":camera_model_impl",
        "//plugins:registry",
    ],
)

cc_library(
    name = "camera_equidistant",
    srcs = ["camera_equidistant.cc"],
    hdrs = ["camera_equidistant.h"],
    alwayslink = 1,
    copts = DETERMINISTIC_COPTS,
    deps = [
        ":camera_model_impl",
        "//plugins:registry",
    ],
)

cc_library(
    name = "camera_double_sphere",
    srcs = ["camera_double_sphere.cc"],
    hdrs = ["camera_double_sphere.h"],
    alwayslink = 1,
    copts = DETERMINISTIC_COPTS,
    deps = [
        ":camera_model_impl",
        "//plugins:registry",
    ],
)

cc_library(
    name = "camera_eucm",
    srcs = ["camera_eucm.cc"],
    hdrs = ["camera_eucm.h"],
    alwayslink = 1,
    copts = DETERMINISTIC_COPTS,
    deps = [
        ":camera_model_impl",
        "//plugins:registry",
    ],
)

# Every built-in lens model; link this to have them all registered.
cc_library(
    name = "all_camera_models",
    deps = [
        ":camera_double_sphere",
        ":camera_equidistant",
        ":camera_eucm",
        ":camera_pinhole",
        ":camera_radtan",
    ],
)

cc_test(
    name = "camera_model_conformance_test",
    srcs = ["test/camera_model_conformance_test.cc"],
    deps = [
        ":all_camera_models",
        ":camera_model",
        "//geometry:camera_from_world",
        "//plugins:registry",
        "//simd:isa",
        "@eigen",
        "@gtest//:gtest_main",
    ],
)

cc_test(
    name = "camera_models_test",
    srcs = ["test/camera_models_test.cc"],
    data = [
        "testdata/cam_equi.csv",
        "testdata/cam_radtan.csv",
    ],
    deps = [
        ":all_camera_models",
        ":camera_model",
        "//plugins:registry",
        "@eigen",
        "@gtest//:gtest_main",
        "@opencv",
    ],
)

# The visibility of a camera's upcoming frames, on a second thread.
cc_library(
    name = "frame_lookahead",
    srcs = ["frame_lookahead.cc"],
    hdrs = ["frame_lookahead.h"],
    linkopts = ["-pthread"],
    deps = [
        "//features:feature_map",
        "//features:map_camera",
        "//features:visibility",
        "//plugins:status",
        "//trajectory",
        "//trajectory:time",
        "@eigen",
    ],
)

cc_library(
    name = "camera_rig",
    srcs = ["camera_rig.cc"],
    hdrs = ["camera_rig.h"],
    deps = [
        ":camera_model",
        ":frame_lookahead",
        "//features:feature_map",
        "//features:feature_map_generator",
        "//features:map_camera",
        "//features:visibility",
        "//noise:random_stream",
        "//plugins:config",
        "//plugins:registry",
        "//plugins:status",
        "//trajectory",
        "//trajectory:sample_clock",
        "//trajectory:time",
        "@absl",
        "@eigen",
        "@nlohmann_json//:json",
    ],
)

cc_test(
    name = "camera_rig_test",
    srcs = ["test/camera_rig_test.cc"],
    deps = [
        ":all_camera_models",
        ":camera_rig",
        "//features:all_feature_maps",
        "//features:feature_map_generator",
        "//features:test_scene",
        "//plugins:registry",
        "@gtest//:gtest_main",
    ],
)

# Camera speed: `bazel run //sensors:camera_benchmark` (figures in docs/performance/cameras.md).
visim_benchmark(
    name = "camera_benchmark",
    srcs = ["camera_benchmark.cc"],
    data = ["//trajectory:testdata/tum_corridor1_t0ns_qnorm.txt"],
    deps = [
        ":all_camera_models",
        ":camera_model",
        ":camera_rig",
        "//features:all_feature_maps",
        "//features:feature_map",
        "//features:feature_map_generator",
        "//noise:random_stream",
        "//plugins:registry",
        "//simd:isa",
        "//trajectory",
        "//trajectory:bspline_se3",
        "@eigen",
    ],
)

# ---- end of cameras ----
