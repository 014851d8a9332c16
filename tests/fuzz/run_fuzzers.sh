#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (-fsanitize=fuzzer,address,undefined; Bazel's default
# toolchain is gcc, which has no libFuzzer) straight from the sources, and runs each over its seed
# corpus in tests/fuzz/corpus/. Any crash, sanitizer report or hang fails.
#   run_fuzzers.sh            the test (//tests:fuzz_smoke_test): a fixed seed and a fixed number of
#                             inputs per target, so the work done does not depend on the machine's
#                             load (a time limit did); the corpus holds every input that found a bug
#   run_fuzzers.sh SECONDS    exploration: a fresh random seed, SECONDS per target; add what it finds
#                             to the corpus (tests/fuzz/README.md)
set -euo pipefail
seconds="${1:-}"
# The sources and the lists of what each target compiles (`cc_sources` in tests/BUILD): the runfiles
# tree, under `bazel test` or `bazel run`.
if [ -n "${TEST_SRCDIR:-}" ]; then
  root="$TEST_SRCDIR/visim"
elif [ -n "${RUNFILES_DIR:-}" ]; then
  root="$RUNFILES_DIR/visim"
else
  root="$0.runfiles/visim"
fi
[ -d "$root/tests/fuzz" ] || { echo "run through Bazel: bazel run //tests:fuzz_smoke_test [-- SECONDS]" >&2; exit 2; }
work="${TEST_TMPDIR:-$(mktemp -d)}/fuzz"
mkdir -p "$work/obj"
cxx="$(command -v clang++-14 || command -v clang++)"
sanitizers=address,undefined
# Inputs that crash or hang: kept with the test's outputs under Bazel (test.outputs/), else here.
artifacts="${TEST_UNDECLARED_OUTPUTS_DIR:-$work}"
echo "fuzzers in $work, failing inputs to $artifacts"

# Compiles one source (path relative to root) with the flags in a file, one per line, unless an
# earlier target compiled it already.
compile_one() {  # flags file, root, source
  local obj="$work/obj/$(echo "$3" | tr / _).o"
  [ -f "$obj" ] && return 0
  local -a flags
  mapfile -t flags <"$1"
  "$cxx" "${flags[@]}" -fsanitize=fuzzer-no-link,"$sanitizers" -c "$2/$3" -o "$obj.tmp"
  mv "$obj.tmp" "$obj"
}
export -f compile_one
export work cxx sanitizers

# Compiles every source a manifest lists (once for all targets, two at a time) and links them
# with the fuzz target's own main file. name: the target, tests/fuzz/<name>.cc.
build() {
  local name="$1" manifest="$root/tests/${1}_sources.txt"
  local -a flags=(-std=c++17 -O1 -gline-tables-only -fno-sanitize-recover=all -I"$root")
  local -a linkopts=()
  local -a srcs=()
  local kind value
  while read -r kind value; do
    case "$kind" in
      src) srcs+=("$value") ;;
      copt) flags+=("$value") ;;
      define) flags+=("-D$value") ;;
      include) flags+=("-isystem" "$value") ;;
      linkopt) linkopts+=("$value") ;;
    esac
  done <"$manifest"
  printf '%s\n' "${flags[@]}" >"$work/$name.flags"
  printf '%s\n' "${srcs[@]}" | xargs -P 2 -n 1 bash -c 'compile_one "$0" "$1" "$2"' "$work/$name.flags" "$root"
  local -a objs=()
  for src in "${srcs[@]}"; do objs+=("$work/obj/$(echo "$src" | tr / _).o"); done
  "$cxx" "${flags[@]}" -fsanitize=fuzzer,"$sanitizers" "$root/tests/fuzz/$name.cc" "${objs[@]}" \
    -o "$work/$name" "${linkopts[@]}"
}
build json_fuzzer
build pose_file_fuzzer
build openvins_config_fuzzer
build scene_fuzzer

run() {  # name, inputs for the fixed-seed run, corpus folders...
  local name="$1" runs="$2"
  shift 2
  local scratch="$work/$name.corpus"
  rm -rf "$scratch"
  mkdir -p "$scratch"
  local budget=(-seed=1 -runs="$runs")
  [ -n "$seconds" ] && budget=(-max_total_time="$seconds")
  # New inputs go to the scratch folder; the seed corpus in the repo is only read.
  "$work/$name" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$artifacts/$name-" "$scratch" "$@" 2>&1 | tail -n 15
}
# Input counts: about 10-20 s per target on an idle machine.
run json_fuzzer 150000 "$root/tests/fuzz/corpus/json"
run pose_file_fuzzer 60000 "$root/tests/fuzz/corpus/tum" "$root/tests/fuzz/corpus/euroc"
run openvins_config_fuzzer 30000 "$root/tests/fuzz/corpus/openvins"
run scene_fuzzer 30000 "$root/tests/fuzz/corpus/scene"
echo "fuzzers passed (${seconds:-fixed-seed} run)"
