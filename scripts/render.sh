#!/usr/bin/env bash
# Sets up, builds Release and renders the default frame to frame.png (extra arguments go to
# `tessera render`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DTESSERA_TESTS=OFF >/dev/null
cmake --build build/release --target tessera
./build/release/tessera render "$@"
