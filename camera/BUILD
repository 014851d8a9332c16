# Lens models (category "camera_model"): the one lens interface, used by the map layer, the rig
# and the renderer, and the built-in models, each with its own external (Kalibr, OpenVINS) names.
load("//noise:build_defs.bzl", "DETERMINISTIC_COPTS")
load("//tools:testing.bzl", "visim_cc_test")

package(default_visibility = ["//visibility:public"])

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

LENS_MODELS = [
    "double_sphere",
    "equidistant",
    "eucm",
    "pinhole",
    "radtan",
]

# One library per lens model; linking it registers it.
[cc_library(
    name = "camera_" + model,
    srcs = ["camera_" + model + ".cc"],
    hdrs = ["camera_" + model + ".h"],
    copts = DETERMINISTIC_COPTS,
    deps = [
        ":camera_model_impl",
        "//plugins:registry",
    ],
    alwayslink = 1,
) for model in LENS_MODELS]

# Every built-in lens model; link this to have them all registered.
cc_library(
    name = "all_camera_models",
    deps = [":camera_" + model for model in LENS_MODELS],
)

visim_cc_test(
    name = "camera_model_conformance_test",
    srcs = ["test/camera_model_conformance_test.cc"],
    deps = [
        "//geometry:sphere_directions",
        ":all_camera_models",
        ":camera_model",
        "//geometry:camera_from_world",
        "//plugins:registry",
        "//simd:isa",
        "@eigen",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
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
        "@opencv//:calib3d",
    ],
)
