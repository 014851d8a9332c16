# Portable fixed-width SIMD values (GCC/Clang vector extension), shared by the hot loops.
package(default_visibility = ["//visibility:public"])

cc_library(
    name = "lanes",
    hdrs = ["lanes.h"],
)
