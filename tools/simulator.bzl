"""Builds a `simulate` binary that links a chosen list of plugin libraries.

    load("//tools:simulator.bzl", "visim_simulator")

    visim_simulator(
        name = "my_simulate",
        plugins = ["//trajectory:bspline_se3", ":my_plugin"],
    )

Only the plugins listed are linked, so a binary for one kind of scene carries only the code that
scene needs. Each plugin target must be a cc_library with alwayslink = 1.
"""

def visim_simulator(name, plugins, **kwargs):
    native.cc_binary(
        name = name,
        deps = ["//tools:simulate_main"] + plugins,
        # Exported symbols let --plugin=lib.so libraries register into this binary's registries.
        # --as-needed (before the libraries' -l flags, which follow a binary's own linkopts):
        # record only the shared libraries the binary calls, so the loader does not open the
        # Abseil libraries nothing here uses (Bazel's toolchain links with --no-as-needed).
        linkopts = [
            "-rdynamic",
            "-Wl,--as-needed",
        ],
        **kwargs
    )
