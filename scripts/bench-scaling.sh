#!/usr/bin/env bash
# The second thread's speed-up, measured so that vCPUs of unequal or varying speed do not skew
# it: each round runs the 1-thread benchmark on CPU 0 and on CPU 1 at the same time (two
# processes, pinned with taskset), then the 2-thread benchmark. The ideal 2-thread time is
# 1 / (1/t0 + 1/t1); efficiency = ideal / t2, and the speed-up over one average CPU is
# 2 x efficiency. Usage: scripts/bench-scaling.sh [ROUNDS] [BENCHMARK ...]
# (default 3 rounds of FillFlat FillTextured SmallTriangles DepthOnly). Builds Release first.
# A BENCHMARK is a name without BM_ and the thread count, then any further arguments: FillFlat
# is BM_FillFlat/1/ and /2/; for benchmarks whose threads are named (BM_Frame/threads:N/dof:D,
# the shaders' BM_*PixelShader/threads:N) the thread count goes in as threads:N, so Frame/dof:0
# is BM_Frame/threads:1/dof:0/ and threads:2; Frame alone is the full frame, Frame/dof:1.
# Say `scripts/bench-scaling.sh 3 Frame` for the canonical frame's figure. The last column is the
# CPUs' distance just before and after the 2-thread run (BM_CoreToCoreLatency, one-way ns): on
# a virtual machine it moves with the hypervisor's placement, and the 2-thread time with it.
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
filter() {  # the filter of benchmark $1 (see above) at $2 threads
    local name=${1%%/*} rest=""
    [[ $1 == */* ]] && rest=/${1#*/}
    [[ $name == Frame && -z $rest ]] && rest=/dof:1
    if "$bench" --benchmark_list_tests --benchmark_filter="^BM_$name/threads:" 2>/dev/null | grep -q .; then
        echo "^BM_$name/threads:$2$rest/"
    else
        echo "^BM_$name/$2$rest/"
    fi
}
ms() {  # ms per iteration of one benchmark run (real time)
    "$@" --benchmark_min_time=1.5 --benchmark_format=json 2>/dev/null |
        python3 -c 'import json,sys; r=json.load(sys.stdin)["benchmarks"][0]; print(r["real_time"] * {"ms":1,"us":1e-3,"ns":1e-6}[r["time_unit"]])'
}
latency() {  # one-way ns between CPUs 0 and 1
    "$bench" --benchmark_filter='^BM_CoreToCoreLatency' --benchmark_format=json 2>/dev/null |
        python3 -c 'import json,sys; print(round(json.load(sys.stdin)["benchmarks"][0]["one_way_ns"]))'
}
echo "| benchmark | round | 1 thread, CPU 0 (ms) | 1 thread, CPU 1 (ms) | 2 threads (ms) | ideal (ms) | efficiency | speed-up | core to core (ns) |"
echo "|---|---|---|---|---|---|---|---|---|"
tmp=$(mktemp)
for b in "${benchmarks[@]}"; do
    for ((r = 1; r <= rounds; ++r)); do
        one=$(filter "$b" 1)
        two=$(filter "$b" 2)
        for f in "$one" "$two"; do
            "$bench" --benchmark_list_tests --benchmark_filter="$f" | grep -q . ||
                { echo "bench-scaling.sh: no benchmark matches $f" >&2; exit 1; }
        done
        ms taskset -c 0 "$bench" --benchmark_filter="$one" >"$tmp" &
        t1=$(ms taskset -c 1 "$bench" --benchmark_filter="$one")
        wait
        t0=$(cat "$tmp")
        l0=$(latency)
        t2=$(ms "$bench" --benchmark_filter="$two")
        l1=$(latency)
        python3 -c "t0,t1,t2=$t0,$t1,$t2; i=1/(1/t0+1/t1); print(f'| $b | $r | {t0:.1f} | {t1:.1f} | {t2:.1f} | {i:.1f} | {100*i/t2:.0f}% | {2*i/t2:.2f}x | $l0, $l1 |')"
    done
done
rm -f "$tmp"
