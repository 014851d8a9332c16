# Tests that cross libraries: tools end to end, golden comparisons, numerical stability and the
# plugin conformance suites.
load("@rosbag//:defs.bzl", "HAVE_ROSBAG")
load("//tests:fuzz/cc_sources.bzl", "cc_sources")
load("//tools:testing.bzl", "visim_cc_test")

cc_library(
    name = "tool_runner",
    testonly = 1,
    srcs = ["tool_runner.cc"],
    hdrs = ["tool_runner.h"],
    deps = ["@gtest//:gtest"],
)

visim_cc_test(
    name = "report_tool_test",
    tier = "e2e",
    srcs = ["report_tool_test.cc"],
    data = ["//tools:report"],
    deps = [
        ":tool_runner",
        "@gtest//:gtest_main",
    ],
)

# User plugin libraries that fail in each way a user's code can (tests/plugins/faulty_plugins.h),
# built as a user builds one (README, "Adding a plugin").
[cc_binary(
    name = name + ".so",
    testonly = 1,
    srcs = [
        "plugins/" + name + ".cc",
        "plugins/faulty_plugins.h",
    ],
    linkopts = ["-Wl,--as-needed"],
    linkshared = 1,
    deps = [
        "//noise:noise_process",
        "//plugins:registry",
        "//sim:output_sink",
        "@absl",
        "@eigen",
    ],
) for name in [
    "faulty_plugins",
    "duplicate_white_noise",
    "euroc_images_named_output",
]]

FAULTY_PLUGIN_LIBRARIES = [
    ":faulty_plugins.so",
    ":duplicate_white_noise.so",
    ":euroc_images_named_output.so",
]

visim_cc_test(
    name = "simulate_tool_test",
    tier = "e2e",
    srcs = ["simulate_tool_test.cc"],
    data = FAULTY_PLUGIN_LIBRARIES + [
        "//examples/custom_plugin:figure_eight_plugin.so",
        "//examples/custom_plugin:simulate_with_figure_eight",
        "//tools:simulate",
    ],
    deps = [
        ":tool_runner",
        "@absl",
        "@gtest//:gtest_main",
    ],
)

# ---- end-to-end correctness of the simulation engine ----

cc_library(
    name = "e2e_util",
    testonly = 1,
    srcs = ["e2e_util.cc"],
    hdrs = ["e2e_util.h"],
    deps = [
        "//base:json_file",
        "//sim:run",
        "//sim:scene",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

# Example scenes and the trajectory file they name (relative to configs/).
E2E_SCENE_DATA = [
    "//configs:scenes",
    "//trajectory:testdata/tum_corridor1_t0ns_qnorm.txt",
]

E2E_DEPS = [
    ":e2e_util",
    ":tool_runner",
    "//base:json_file",
    "//plugins:registry",
    "//sim:all_builtin_plugins",
    "//sim:run",
    "//sim:scene",
    "//sim:simulator",
    "@absl",
    "@eigen",
    "@gtest//:gtest_main",
    "@nlohmann_json//:json",
]

visim_cc_test(
    name = "e2e_outputs_test",
    tier = "e2e",
    srcs = ["e2e_outputs_test.cc"],
    data = E2E_SCENE_DATA,
    deps = E2E_DEPS + ["@opencv//:core"],
)

# Calibration files read by PyYAML, OpenCV and the Kalibr/OpenVINS/EuRoC format checks; the
# unedited OpenVINS configs imported and run; the reference readers.
visim_cc_test(
    name = "calibration_readers_test",
    tier = "e2e",
    srcs = ["calibration_readers_test.cc"],
    data = E2E_SCENE_DATA + [
        "check_calibration_files.py",
        "//importers:testdata",
        "//tools:visim_reader.py",
    ],
    deps = E2E_DEPS + [
        "//camera:camera_model_impl",
        "//importers:openvins_config",
        "//importers:openvins_scene",
        "//reader:visim_folder",
    ],
)

visim_cc_test(
    name = "e2e_reproducibility_test",
    tier = "e2e",
    srcs = ["e2e_reproducibility_test.cc"],
    data = E2E_SCENE_DATA,
    deps = E2E_DEPS + ["//simd:isa"],
)

visim_cc_test(
    name = "e2e_consistency_test",
    tier = "e2e",
    srcs = ["e2e_consistency_test.cc"],
    data = E2E_SCENE_DATA,
    deps = E2E_DEPS + [
        "//camera:camera_model",
        "//sim:consistency",
    ],
)

visim_cc_test(
    name = "e2e_golden_test",
    tier = "e2e",
    srcs = ["e2e_golden_test.cc"],
    data = E2E_SCENE_DATA + ["testdata/e2e_imu_noisefree_tum_corridor_golden_trimmed.csv"],
    deps = E2E_DEPS,
)

visim_cc_test(
    name = "e2e_bad_input_test",
    tier = "e2e",
    srcs = ["e2e_bad_input_test.cc"],
    data = E2E_SCENE_DATA + ["//tools:simulate"],
    deps = E2E_DEPS,
)

# resolved_config.json reruns every example scene to the same folder from another working folder.
visim_cc_test(
    name = "e2e_rerun_test",
    size = "large",
    tier = "e2e",
    srcs = ["e2e_rerun_test.cc"],
    data = E2E_SCENE_DATA + ["//tools:simulate"],
    deps = E2E_DEPS,
)

visim_cc_test(
    name = "e2e_large_coordinates_test",
    size = "medium",
    tier = "e2e",
    srcs = ["e2e_large_coordinates_test.cc"],
    data = E2E_SCENE_DATA,
    deps = E2E_DEPS,
)

visim_cc_test(
    name = "e2e_limits_test",
    size = "medium",
    tier = "e2e",
    srcs = ["e2e_limits_test.cc"],
    data = E2E_SCENE_DATA + [
        "//tools:allan",
        "//tools:monte_carlo",
        "//tools:simulate",
    ],
    deps = E2E_DEPS,
)

visim_cc_test(
    name = "e2e_groundtruth_rate_test",
    tier = "e2e",
    srcs = ["e2e_groundtruth_rate_test.cc"],
    data = E2E_SCENE_DATA,
    deps = E2E_DEPS,
)

visim_cc_test(
    name = "e2e_gzip_csv_test",
    tier = "e2e",
    srcs = ["e2e_gzip_csv_test.cc"],
    data = E2E_SCENE_DATA + [
        "check_gzip_csv.py",
        "//tools:visim_reader.py",
    ],
    deps = E2E_DEPS + [
        "//eval:trajectory_io",
        "//reader:visim_folder",
    ],
)

visim_cc_test(
    name = "e2e_span_map_test",
    tier = "e2e",
    srcs = ["e2e_span_map_test.cc"],
    data = E2E_SCENE_DATA,
    deps = E2E_DEPS,
)

visim_cc_test(
    name = "e2e_event_stream_test",
    tier = "e2e",
    srcs = ["e2e_event_stream_test.cc"],
    data = E2E_SCENE_DATA,
    deps = E2E_DEPS + ["//trajectory:test_walk_trajectory"],
)

# The ROS bag output read back by Debian's python3-rosbag; only where the bag libraries are
# installed (third_party/rosbag), as the sink itself.
[visim_cc_test(
    name = "e2e_rosbag_test",
    size = "medium",
    srcs = ["e2e_rosbag_test.cc"],
    data = E2E_SCENE_DATA + [
        "rosbag_check.py",
        "//tools:simulate",
    ],
    tier = "e2e",
    deps = E2E_DEPS + [
        "//rig:camera_rig",
        "//sim:camera_frame",
        "//sim:output_sink",
        "@opencv//:imgcodecs",
    ],
) for _ in ([1] if HAVE_ROSBAG else [])]

# ---- end of end-to-end correctness ----

visim_cc_test(
    name = "plugin_conformance_test",
    size = "medium",
    srcs = ["plugin_conformance_test.cc"],
    data = ["//trajectory:testdata/tum_corridor1_t0ns_qnorm.txt"],
    linkopts = ["-pthread"],
    deps = [
        "//features:feature_map_generator",
        "//features:test_scene",
        "//noise:noise_process",
        "//noise:random_stream",
        "//plugins:registry",
        "//camera:camera_model",
        "//render:image_renderer",
        "//sim:consistency",
        "//sim:all_builtin_plugins",
        "//sim:output_sink",
        "//trajectory",
        "//world",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "allan_tool_test",
    tier = "e2e",
    srcs = ["allan_tool_test.cc"],
    data = ["//tools:allan"],
    deps = [
        ":tool_runner",
        "@absl",
        "@gtest//:gtest_main",
    ],
)

# --progress of the long-running tools, as a log sees it.
visim_cc_test(
    name = "progress_tool_test",
    tier = "e2e",
    srcs = ["progress_tool_test.cc"],
    data = [
        "//tools:allan",
        "//tools:monte_carlo",
        "//tools:simulate",
    ],
    deps = [
        ":tool_runner",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "monte_carlo_tool_test",
    tier = "e2e",
    srcs = ["monte_carlo_tool_test.cc"],
    data = [
        ":faulty_plugins.so",
        "//tools:monte_carlo",
    ],
    deps = [
        ":tool_runner",
        "@gtest//:gtest_main",
    ],
)

# Rendered images through the engine (world, renderer, euroc_images sink, stream).
visim_cc_test(
    name = "e2e_render_test",
    srcs = ["e2e_render_test.cc"],
    data = E2E_SCENE_DATA,
    tier = "e2e",
    deps = E2E_DEPS + [
        "@opencv//:imgcodecs",
        "@opencv//:imgproc",
        "@opencv//:video",
    ],
)

# libFuzzer targets built with clang outside Bazel's gcc toolchain, run with a fixed seed over the
# seed corpus (tests/fuzz/README.md). Part of `bazel test //...`; tag "fuzz" selects it alone.
# What each target compiles comes from the BUILD files (tests/fuzz/cc_sources.bzl).
[cc_sources(
    name = name + "_sources",
    deps = deps,
) for name, deps in [
    ("json_fuzzer", ["//base:json_file"]),
    ("pose_file_fuzzer", ["//trajectory:pose_file"]),
    ("openvins_config_fuzzer", ["//importers:openvins_config"]),
    ("scene_fuzzer", [
        "//base:json_file",
        "//sim:scene",
        "//sim:all_builtin_plugins",
    ]),
]]

sh_test(
    name = "fuzz_smoke_test",
    # Compiling the scene reader and every plugin with clang and the sanitizers takes minutes.
    timeout = "eternal",
    srcs = ["fuzz/run_fuzzers.sh"],
    data = glob(["fuzz/**"]) + [
        ":json_fuzzer_sources",
        ":openvins_config_fuzzer_sources",
        ":pose_file_fuzzer_sources",
        ":scene_fuzzer_sources",
    ],
    tags = ["fuzz"],
)
