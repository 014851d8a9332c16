"""A Google Benchmark binary plus the smoke test that proves it still runs.

    load("//tools:benchmark.bzl", "visim_benchmark")

    visim_benchmark(
        name = "imu_benchmark",          # bazel run //pkg:imu_benchmark for the figures
        srcs = ["test/imu_benchmark.cc"],
        deps = [...],                    # @benchmark is added
        smoke_args = [...],              # extra flags for the smoke test only
    )

The smoke test `<name>_smoke_test` runs every case once (--benchmark_min_time=0.001); it never
checks a time, figures come from the binary.
"""

load("//tools:testing.bzl", "visim_cc_test")

def visim_benchmark(name, srcs, deps, data = [], smoke_args = [], testonly = 0, main = True):
    benchmark = ["@benchmark//:benchmark_main" if main else "@benchmark"]
    native.cc_binary(
        name = name,
        srcs = srcs,
        data = data,
        testonly = testonly,
        deps = deps + benchmark,
    )
    visim_cc_test(
        name = name + "_smoke_test",
        tier = "benchmark",
        srcs = srcs,
        args = ["--benchmark_min_time=0.001"] + smoke_args,
        data = data,
        deps = deps + benchmark,
    )
