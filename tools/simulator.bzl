"""Builds a `simulate` binary that links a chosen list of plugin libraries.

    load("//tools:simulator.bzl", "visim_simulator")

    visim_simulator(
        name = "my_simulate",
        plugins = ["//trajectory:bspline_se3", ":my_plugin"],
    )

Only the plugins listed are linked, so a binary for one kind of scene carries only the code that
scene needs. Each plugin target must be a cc_library with alwayslink = 1.
"""

load("//third_party:absl_libs.bzl", "ABSL_LIBRARIES")

def visim_simulator(name, plugins, **kwargs):
    native.cc_binary(
        name = name,
        deps = ["//tools:simulate_main"] + plugins,
        # Exported symbols let --plugin=lib.so libraries register into this binary's registries.
        # --as-needed (before the libraries' -l flags, which follow a binary's own linkopts):
        # record only the shared libraries the binary calls (Bazel's toolchain links with
        # --no-as-needed).
        #
        # Abseil is linked from its static archives, whole, ahead of the -labsl_ flags the
        # libraries bring, which --as-needed then drops: loading 40 shared Abseil libraries was
        # most of a run's start-up (the loader and the kernel's mappings, about 5 ms of 8). Whole,
        # and exported with the rest (-rdynamic), so that a plugin library's Abseil calls bind to
        # this one copy, as its visim calls do, whichever Abseil function it calls.
        linkopts = [
            "-rdynamic",
            "-Wl,--as-needed",
            "-Wl,-Bstatic",
            "-Wl,--whole-archive",
        ] + ["-labsl_" + library for library in ABSL_LIBRARIES] + [
            "-Wl,--no-whole-archive",
            "-Wl,-Bdynamic",
        ],
        **kwargs
    )
