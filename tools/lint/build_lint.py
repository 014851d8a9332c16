#!/usr/bin/env python3
"""Checks the BUILD files of the tree for the mistakes a refactor leaves behind.

  build_lint.py ROOT

- every test is a visim_cc_test (tools/testing.bzl), so it has a tier and a size;
- every "//pkg:target" label names a package that exists (a moved library leaves stale labels);
- no dependency is listed twice in one rule;
- every test source (*/test/*_test.cc, */benchmark/*_benchmark.cc) is named by a BUILD file
  (an orphan test never runs).
Prints one line per problem, file:line first, and exits 1 if there is any.
"""
import os
import re
import sys

SKIP_DIRS = {"third_party", ".git", "bazel-bin", "bazel-out", "bazel-testlogs"}


def build_files(root):
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [d for d in dirnames
                       if d not in SKIP_DIRS and not d.startswith("bazel-")]
        for name in filenames:
            if name in ("BUILD", "BUILD.bazel"):
                yield os.path.join(dirpath, name)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    problems = []
    named_sources = set()
    packages = {os.path.relpath(os.path.dirname(f), root) for f in build_files(root)}
    for path in sorted(build_files(root)):
        rel = os.path.relpath(path, root)
        package = os.path.dirname(rel)
        text = open(path, encoding="utf-8").read()
        lines = text.split("\n")
        for number, line in enumerate(lines, 1):
            if re.match(r"\s*cc_test\(", line):
                problems.append(f"{rel}:{number}: cc_test: use visim_cc_test "
                                "(load(\"//tools:testing.bzl\", \"visim_cc_test\"))")
            for label in re.findall(r'"//([A-Za-z0-9_/.-]*):', line):
                if label not in packages and label != "visibility":
                    problems.append(f"{rel}:{number}: //{label}: no such package")
            for source in re.findall(r'"([A-Za-z0-9_/.-]+\.cc)"', line):
                named_sources.add(os.path.normpath(os.path.join(package, source)))
        for rule in re.finditer(r"deps = \[(.*?)\]", text, re.S):
            deps = re.findall(r'"([^"]+)"', rule.group(1))
            seen = set()
            for dep in deps:
                if dep in seen:
                    number = text[:rule.start()].count("\n") + 1
                    problems.append(f"{rel}:{number}: {dep} listed twice")
                seen.add(dep)
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [d for d in dirnames
                       if d not in SKIP_DIRS and not d.startswith("bazel-")]
        for name in filenames:
            rel = os.path.normpath(os.path.relpath(os.path.join(dirpath, name), root))
            is_test = name.endswith("_test.cc") and "/test/" in "/" + rel
            is_benchmark = name.endswith("_benchmark.cc") and "/benchmark/" in "/" + rel
            if (is_test or is_benchmark) and rel not in named_sources:
                problems.append(f"{rel}:1: not named by any BUILD file: it never runs")
    for problem in problems:
        print(problem)
    print(f"build_lint: {len(problems)} problem(s) in {len(packages)} packages")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
