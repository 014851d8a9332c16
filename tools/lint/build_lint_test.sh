#!/usr/bin/env bash
# Runs build_lint.py over the source tree this test was built from: the runfiles link back to the
# source files, so the script's real location names the tree.
set -euo pipefail
script="$(readlink -f "$0")"
root="$(cd "$(dirname "$script")/../.." && pwd)"
exec python3 "$root/tools/lint/build_lint.py" "$root"
