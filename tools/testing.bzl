"""visim's test macro: tests are unit tests (size "small") unless they say otherwise.

    load("//tools:testing.bzl", "visim_cc_test")

    visim_cc_test(name = "imu_test", srcs = [...], deps = [...])             # unit tier
    visim_cc_test(name = "e2e_outputs_test", tier = "e2e", ...)             # runs tools end to end
    visim_cc_test(name = "slurm_cluster_test", tier = "slurm", ...)         # starts a cluster

Tiers are tags, so each can be selected alone:
    bazel test //... --test_tag_filters=-e2e,-benchmark,-slurm   # unit tests only
    bazel test //... --test_tag_filters=e2e                      # end-to-end tests
    bazel test //... --test_tag_filters=benchmark                # benchmark smoke tests
A tier's default size: unit "small" (60 s), e2e and slurm "medium" (300 s); `size` overrides it.
"""

TIERS = {
    "unit": "small",
    "e2e": "medium",
    "benchmark": "small",
    "slurm": "medium",
}

def visim_cc_test(name, tier = "unit", size = None, tags = [], srcs = [], **kwargs):
    if tier not in TIERS:
        fail("tier must be one of %s, not %s" % (sorted(TIERS.keys()), tier))
    native.cc_test(
        name = name,
        size = size if size else TIERS[tier],
        tags = tags + ([] if tier == "unit" else [tier]),
        # ThreadSanitizer's suppressions for uninstrumented libraries (unused in other builds).
        srcs = srcs + ["//tools:tsan_suppressions.cc"],
        **kwargs
    )
