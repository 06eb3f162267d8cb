#!/usr/bin/env bash
# The second thread's speed-up, measured so that vCPUs of unequal or varying speed do not skew
# it: each round runs the 1-thread benchmark on CPU 0 and on CPU 1 at the same time (two
# processes, pinned with taskset), then the 2-thread benchmark. The ideal 2-thread time is
# 1 / (1/t0 + 1/t1); efficiency = ideal / t2, and the speed-up over one average CPU is
# 2 x efficiency. Usage: scripts/bench-scaling.sh [ROUNDS] [BENCHMARK ...]
# (default 3 rounds of FillFlat FillTextured SmallTriangles DepthOnly). Builds Release first.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
shift || true
benchmarks=("$@")
[[ ${#benchmarks[@]} -gt 0 ]] || benchmarks=(FillFlat FillTextured SmallTriangles DepthOnly)
bash scripts/setup.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release --target tessera_bench >/dev/null
bench=./build/release/bench/tessera_bench
ms() {  # ms per iteration of one benchmark run (real time)
    "$@" --benchmark_min_time=1.5 --benchmark_format=json 2>/dev/null |
        python3 -c 'import json,sys; r=json.load(sys.stdin)["benchmarks"][0]; print(r["real_time"] * {"ms":1,"us":1e-3,"ns":1e-6}[r["time_unit"]])'
}
echo "| benchmark | round | 1 thread, CPU 0 (ms) | 1 thread, CPU 1 (ms) | 2 threads (ms) | ideal (ms) | efficiency | speed-up |"
echo "|---|---|---|---|---|---|---|---|"
tmp=$(mktemp)
for b in "${benchmarks[@]}"; do
    for ((r = 1; r <= rounds; ++r)); do
        ms taskset -c 0 "$bench" --benchmark_filter="BM_$b/1/" >"$tmp" &
        t1=$(ms taskset -c 1 "$bench" --benchmark_filter="BM_$b/1/")
        wait
        t0=$(cat "$tmp")
        t2=$(ms "$bench" --benchmark_filter="BM_$b/2/")
        python3 -c "t0,t1,t2=$t0,$t1,$t2; i=1/(1/t0+1/t1); print(f'| $b | $r | {t0:.1f} | {t1:.1f} | {t2:.1f} | {i:.1f} | {100*i/t2:.0f}% | {2*i/t2:.2f}x |')"
    done
done
rm -f "$tmp"
