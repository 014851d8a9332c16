# The simulation engine: scene config -> components, time-ordered event loop, output sinks.
load("//tools:benchmark.bzl", "visim_benchmark")
load("//tools:testing.bzl", "visim_cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "scene",
    srcs = ["scene.cc"],
    hdrs = ["scene.h"],
    deps = [
        ":dynamics_guard",
        ":output_sink",
        ":perturbation",
        "//base:echo",
        "//features:feature_map_generator",
        "//noise:seed_set",
        "//plugins:registry",
        "//rig:camera_rig",
        "//imu:imu",
        "//render:image_renderer",
        "//trajectory",
        "//trajectory:time",
        "//world",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

# The dynamics check every run makes on the simulated span (limits, warn / error / clip).
cc_library(
    name = "dynamics_guard",
    srcs = ["dynamics_guard.cc"],
    hdrs = ["dynamics_guard.h"],
    deps = [
        "//base:status",
        "//plugins:config",
        "//plugins:registry",
        "//imu:imu",
        "//trajectory",
        "//trajectory:feasibility",
        "@absl",
        "@eigen",
        "@nlohmann_json//:json",
    ],
)

# configs/default.json compiled in, so `simulate` without --config needs no file.
genrule(
    name = "default_scene_source",
    srcs = ["//configs:default.json"],
    outs = ["default_scene.cc"],
    cmd = "$(location embed_json.sh) $(location //configs:default.json) $@ DefaultSceneJson",
    tools = ["embed_json.sh"],
)

cc_library(
    name = "default_scene",
    srcs = [":default_scene_source"],
    hdrs = ["default_scene.h"],
)

cc_library(
    name = "start_rule",
    srcs = ["start_rule.cc"],
    hdrs = ["start_rule.h"],
    deps = [
        "//trajectory",
        "@absl",
    ],
)

cc_library(
    name = "perturbation",
    srcs = ["perturbation.cc"],
    hdrs = ["perturbation.h"],
    deps = [
        "//noise:random_stream",
        "//plugins:config",
        "//plugins:registry",
        "//base:status",
        "//camera:camera_model",
        "//imu:imu",
        "//trajectory:lie",
        "//trajectory:time",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

visim_cc_test(
    name = "perturbation_test",
    srcs = ["test/perturbation_test.cc"],
    deps = [
        ":perturbation",
        "//plugins:registry",
        "//camera:all_camera_models",
        "//camera:camera_model",
        "@gtest//:gtest_main",
    ],
)

cc_library(
    name = "output_sink",
    hdrs = ["output_sink.h"],
    deps = [
        "//trajectory",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "camera_frame",
    hdrs = ["camera_frame.h"],
    deps = [
        "//rig:camera_rig",
        "//trajectory:time",
    ],
)

cc_library(
    name = "simulator",
    srcs = ["simulator.cc"],
    hdrs = ["simulator.h"],
    deps = [
        "//base:stopwatch",
        ":camera_frame",
        ":dynamics_guard",
        "//trajectory:sample_clock",
        ":output_sink",
        "//features:feature_map",
        "//features:feature_map_generator",
        "//rig:camera_rig",
        ":run_budget",
        ":scene",
        ":start_rule",
        "//noise:seed_set",
        "//base:status",
        "//imu:imu",
        "//trajectory",
        "@absl",
        "@eigen",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "run_budget",
    srcs = ["run_budget.cc"],
    hdrs = ["run_budget.h"],
    deps = [
        ":scene",
        "//trajectory:time",
        "@absl",
    ],
)

# Output sinks on a thread of their own, fed copies of the events in order (same files).
cc_library(
    name = "sink_thread",
    srcs = ["sink_thread.cc"],
    hdrs = ["sink_thread.h"],
    linkopts = ["-pthread"],
    deps = [
        ":camera_frame",
        ":output_sink",
        "//base:stopwatch",
        "//imu",
        "//rig:camera_rig",
    ],
)

visim_cc_test(
    name = "sink_thread_test",
    srcs = ["test/sink_thread_test.cc"],
    deps = [
        ":sink_thread",
        "@gtest//:gtest_main",
    ],
)

cc_library(
    name = "run",
    srcs = ["run.cc"],
    hdrs = ["run.h"],
    deps = [
        ":sink_thread",
        "//base:stopwatch",
        "//io:atomic_file",
        "//io:progress",
        ":scene",
        ":simulator",
        "//base:status",
        ":run_budget",
        "//base:echo",
        "//base:json_file",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

# Every built-in plugin, linked in (the tests and tools other than simulate link this).
cc_library(
    name = "all_builtin_plugins",
    deps = [
        ":core_builtin_plugins",
        ":optional_builtin_plugins",
    ],
)

# The plugins that need nothing beyond the core's libraries: what //tools:simulate links.
cc_library(
    name = "core_builtin_plugins",
    deps = [
        "//camera:all_camera_models",
        "//features:all_feature_maps",
        "//noise:all_imu_noise",
        "//sim/outputs:core_outputs",
        "//trajectory:all_trajectories",
    ],
)

# The plugins that bring large libraries: the renderer (Embree, TBB), the worlds (tinyobjloader,
# image files, OpenCV for from_world's corners), the image and ROS bag outputs. //tools:simulate
# loads them from a shared library only when a scene names one (plugins/catalog.h, on demand).
cc_library(
    name = "optional_builtin_plugins",
    deps = [
        "//render:embree_renderer",
        "//sim/outputs:optional_outputs",
        "//world:all_worlds",
    ],
)

# ---- IMU consistency check (noise-free IMU integrated back to the trajectory) ----

cc_library(
    name = "consistency",
    srcs = ["consistency.cc"],
    hdrs = ["consistency.h"],
    deps = [
        "//trajectory",
        "//trajectory:lie",
        "@absl",
        "@eigen",
        "@nlohmann_json//:json",
    ],
)

visim_cc_test(
    name = "consistency_test",
    srcs = ["test/consistency_test.cc"],
    deps = [
        ":consistency",
        "//examples/custom_plugin:figure_eight",
        "//plugins:registry",
        "//trajectory:all_trajectories",
        "//trajectory:bspline_se3",
        "@gtest//:gtest_main",
    ],
)

# ---- end IMU consistency check ----

# ---- engine benchmark ----

# Its own main() takes --udel_file and --duration_s; the smoke test runs 5 s of each scene.
visim_benchmark(
    name = "engine_benchmark",
    srcs = ["benchmark/engine_benchmark.cc"],
    data = [
        "//configs:scenes",
        "//trajectory:testdata/tum_corridor1_t0ns_qnorm.txt",
    ],
    main = False,
    smoke_args = ["--duration_s=5"],
    deps = [
        ":all_builtin_plugins",
        ":output_sink",
        ":run",
        ":scene",
        "//base:json_file",
        "//plugins:registry",
    ],
)

visim_cc_test(
    name = "dynamics_guard_test",
    srcs = ["test/dynamics_guard_test.cc"],
    data = ["//trajectory:testdata/tum_corridor1_t0ns_qnorm.txt"],
    deps = [
        ":all_builtin_plugins",
        ":dynamics_guard",
        ":run",
        ":scene",
        ":simulator",
        "//plugins:registry",
        "//trajectory",
        "//trajectory:test_walk_trajectory",
        "@absl",
        "@gtest//:gtest_main",
    ],
)

visim_cc_test(
    name = "start_rule_test",
    srcs = ["test/start_rule_test.cc"],
    deps = [
        ":start_rule",
        "@gtest//:gtest_main",
    ],
)
