#!/usr/bin/env bash
# The test suite under ThreadSanitizer (the CMake preset `tsan`): sets up, builds into
# build/tsan, runs every test; extra arguments go to ctest (e.g. -R determinism).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset tsan >/dev/null
cmake --build --preset tsan
ctest --preset tsan "$@"
