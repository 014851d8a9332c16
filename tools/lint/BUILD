# Checks of the tree itself.
sh_test(
    name = "build_lint_test",
    size = "small",
    srcs = ["build_lint_test.sh"],
    data = ["build_lint.py"],
)
