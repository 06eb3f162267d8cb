#!/usr/bin/env bash
# Builds Release and runs the microbenchmarks (extra arguments go to Google Benchmark, e.g.
# --benchmark_filter=Fill, --benchmark_repetitions=5 for medians), then prints a Markdown table
# with the 2-thread over 1-thread ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release --target tessera_bench
out=$(mktemp)
./build/release/bench/tessera_bench --benchmark_format=json --benchmark_out="$out" "$@" >/dev/null
python3 - "$out" <<'PY'
import json, re, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
rows, by = [], {}
# With --benchmark_repetitions, only the median of the repetitions is reported.
repeated = any(r.get("run_type") == "aggregate" for r in runs)
for r in runs:
    if (r.get("aggregate_name") != "median") if repeated else r.get("run_type") == "aggregate":
        continue
    m = re.match(r"(BM_\w+)/(\d+)", r["name"])
    if not m:
        continue
    name, threads = m.group(1), int(m.group(2))
    by[(name, threads)] = r
    rows.append((name, threads, r))
print("| benchmark | threads | ms/iter | Mpixels/s | Mtriangles/s | allocs/iter | vs 1 thread |")
print("|---|---|---|---|---|---|---|")
for name, threads, r in rows:
    ms = r["real_time"] if r["time_unit"] == "ms" else r["real_time"] / 1e6
    one = by.get((name, 1))
    ratio = f"{one['real_time'] / r['real_time']:.2f}x" if one and threads != 1 else ""
    def counter(key, scale=1.0):
        return f"{r[key] * scale:.1f}" if key in r else ""
    print(f"| {name[3:]} | {threads} | {ms:.1f} | {counter('Mpixels/s')} | {counter('Mtriangles/s')} | "
          f"{counter('allocs/iter')} | {ratio} |")
PY
rm -f "$out"
