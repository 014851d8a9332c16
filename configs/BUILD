# Example scenes (see README.md, "Writing a scene"). default.json is compiled into the tools.
package(default_visibility = ["//visibility:public"])

exports_files(glob(["*.json"]))

filegroup(
    name = "scenes",
    srcs = glob(["*.json"]),
)
