#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (-fsanitize=fuzzer,address,undefined; Bazel's default
# toolchain is gcc, which has no libFuzzer) straight from the sources, and runs each for a short,
# bounded time over its seed corpus in tests/fuzz/corpus/. Any crash, sanitizer report or
# timeout fails. Usage: run_fuzzers.sh [SECONDS_PER_TARGET] (default 20).
# As a test: //tests:fuzz_smoke_test. Longer local runs: bash tests/fuzz/run_fuzzers.sh 600
set -euo pipefail
seconds="${1:-20}"
# The sources: the Bazel runfiles tree under `bazel test`, else the checkout this script is in.
if [ -n "${TEST_SRCDIR:-}" ]; then
  root="$TEST_SRCDIR/visim"
else
  root="$(cd "$(dirname "$0")/../.." && pwd)"
fi
work="${TEST_TMPDIR:-$(mktemp -d)}/fuzz"
mkdir -p "$work"
cxx="$(command -v clang++-14 || command -v clang++)"
abseil=$(ls /usr/lib/x86_64-linux-gnu/libabsl_*.so | sed 's|.*/lib\(absl_[^.]*\)\.so|-l\1|')
flags=(-std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
       -I"$root" -I/usr/include/eigen3)

build() {  # name, sources and libraries...
  local name="$1"
  shift
  "$cxx" "${flags[@]}" "$@" -o "$work/$name" -Wl,--as-needed $abseil
}
build json_fuzzer "$root/tests/fuzz/json_fuzzer.cc" "$root/base/json_file.cc" \
  "$root/base/echo.cc" "$root/base/input_file.cc"
build pose_file_fuzzer "$root/tests/fuzz/pose_file_fuzzer.cc" "$root/trajectory/pose_file.cc" \
  "$root/trajectory/decimal_time.cc" "$root/base/echo.cc" "$root/base/input_file.cc"
build openvins_config_fuzzer "$root/tests/fuzz/openvins_config_fuzzer.cc" \
  "$root/importers/openvins_config.cc" "$root/base/echo.cc" "$root/base/input_file.cc" \
  -I/usr/include/opencv4 -lopencv_core

run() {  # name, corpus folders...
  local name="$1"
  shift
  local scratch="$work/$name.corpus"
  mkdir -p "$scratch"
  # New inputs go to the scratch folder; the seed corpus in the repo is only read.
  "$work/$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 "$scratch" "$@" 2>&1 | tail -n 15
}
run json_fuzzer "$root/tests/fuzz/corpus/json"
run pose_file_fuzzer "$root/tests/fuzz/corpus/tum" "$root/tests/fuzz/corpus/euroc"
run openvins_config_fuzzer "$root/tests/fuzz/corpus/openvins"
echo "fuzzers passed ($seconds s each)"
