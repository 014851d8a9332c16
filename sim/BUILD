# The simulation engine: scene config -> components, event loop, output sinks.
package(default_visibility = ["//visibility:public"])

cc_library(
    name = "scene",
    srcs = ["scene.cc"],
    hdrs = ["scene.h"],
    deps = [
        "//plugins:registry",
        "//trajectory",
        "@nlohmann_json//:json",
    ],
)

cc_library(
    name = "default_scene",
    srcs = ["default_scene.cc"],
    hdrs = ["default_scene.h"],
)

cc_library(
    name = "plugin_library",
    srcs = ["plugin_library.cc"],
    hdrs = ["plugin_library.h"],
    linkopts = ["-ldl"],
    deps = ["@absl"],
)

cc_library(
    name = "atomic_file",
    srcs = ["atomic_file.cc"],
    hdrs = ["atomic_file.h"],
    deps = [
        "//plugins:status",
        "@absl",
    ],
)

cc_library(
    name = "run",
    srcs = ["run.cc"],
    hdrs = ["run.h"],
    deps = [
        ":atomic_file",
        ":scene",
        "//plugins:status",
        "//trajectory",
        "@absl",
        "@nlohmann_json//:json",
    ],
)

# Every built-in plugin: what //tools:simulate links.
cc_library(
    name = "all_builtin_plugins",
    deps = [
    ],
)
