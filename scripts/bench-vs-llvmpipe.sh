#!/usr/bin/env bash
# The canonical frame, Tessera against the llvmpipe peer, side by side: builds Release and the
# peer (where its sources are beside the repository, ../shared/peer, or PEER_DIR), then runs
# Tessera's BM_Frame/threads:T/dof:D and the peer (LP_NUM_THREADS=T) one after the other, ROUNDS
# rounds (default 3), full and without depth of field, and prints the per-pass table (medians of
# the rounds) with llvmpipe's time over Tessera's, and the CPUs' distance before each Tessera run
# (BM_CoreToCoreLatency, one-way ns: on a virtual machine it moves with the hypervisor's
# placement, and both renderers' 2-thread times with it).
# usage: scripts/bench-vs-llvmpipe.sh [ROUNDS] [THREADS]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3} threads=${2:-2}
peer_sources=${PEER_DIR:-../shared/peer}
[[ -f $peer_sources/build.sh ]] || { echo "no llvmpipe peer at $peer_sources (set PEER_DIR)" >&2; exit 2; }
bash scripts/setup.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release --target tessera_bench >/dev/null
sh "$peer_sources/build.sh" build/peer >/dev/null
out=$(mktemp -d)
for round in $(seq 1 "$rounds"); do
    for dof in 1 0; do
        ./build/release/bench/tessera_bench --benchmark_filter='^BM_CoreToCoreLatency' --benchmark_format=json \
            2>/dev/null >"$out/latency-$dof-$round.json"
        ./build/release/bench/tessera_bench --benchmark_filter="BM_Frame/threads:$threads/dof:$dof/" \
            --benchmark_format=json --benchmark_out="$out/tessera-$dof-$round.json" >/dev/null
        flag=$([[ $dof == 1 ]] && echo "" || echo "--no-dof")
        # shellcheck disable=SC2086
        LP_NUM_THREADS=$threads ./build/peer/snowfield_gl --assets assets --frames 9 $flag >"$out/peer-$dof-$round.txt" 2>&1
    done
done
python3 - "$out" "$rounds" "$threads" <<'PY'
import json, re, statistics, sys
out, rounds, threads = sys.argv[1], int(sys.argv[2]), sys.argv[3]
passes = [("shadow", "shadow_ms", "shadow"), ("depth", "depth_ms", "depth"), ("scene", "scene_ms", "scene"),
          ("h blur", "hblur_ms", "hblur"), ("v blur", "vblur_ms", "vblur"), ("back buffer", "present_ms", "final")]
def tessera(dof, r):
    b = [x for x in json.load(open(f"{out}/tessera-{dof}-{r}.json"))["benchmarks"] if x.get("run_type") != "aggregate"][0]
    scale = {"ms": 1.0, "us": 1e-3, "ns": 1e-6}[b["time_unit"]]
    return b["real_time"] * scale, {k: b.get(c) for _, c, k in passes}
def peer(dof, r):
    text = open(f"{out}/peer-{dof}-{r}.txt").read()
    frame = float(re.search(r"median ([\d.]+) ms", text).group(1))
    per = {m.group(1): float(m.group(2)) for m in re.finditer(r"^\s+\d (\w+)\s+([\d.]+)", text, re.M)}
    return frame, per
print(f"1280 x 720, {threads} threads, medians of {rounds} rounds (ms; ratio = llvmpipe / Tessera)")
latency = lambda dof, r: round(json.load(open(f"{out}/latency-{dof}-{r}.json"))["benchmarks"][0]["one_way_ns"])
print("core to core before each Tessera run (one-way ns): full " +
      ", ".join(str(latency(1, r)) for r in range(1, rounds + 1)) + "; no DoF " +
      ", ".join(str(latency(0, r)) for r in range(1, rounds + 1)))
print()
print("| frame | renderer | frame | " + " | ".join(p for p, _, _ in passes) + " |")
print("|---|---|---|" + "---|" * len(passes))
for dof, label in ((1, "full"), (0, "no DoF")):
    t = [tessera(dof, r) for r in range(1, rounds + 1)]
    p = [peer(dof, r) for r in range(1, rounds + 1)]
    def med(values):
        values = [v for v in values if v is not None]
        return statistics.median(values) if values else None
    tf, pf = med([x[0] for x in t]), med([x[0] for x in p])
    tp = {k: med([x[1].get(k) for x in t]) for _, _, k in passes}
    pp = {k: med([x[1].get(k) for x in p]) for _, _, k in passes}
    cell = lambda v: "" if v is None else f"{v:.1f}"
    ratio = lambda a, b: "" if a is None or b is None or b == 0 else f"{a / b:.2f}x"
    print(f"| {label} | Tessera | {cell(tf)} | " + " | ".join(cell(tp[k]) for _, _, k in passes) + " |")
    print(f"| {label} | llvmpipe | {cell(pf)} | " + " | ".join(cell(pp[k]) for _, _, k in passes) + " |")
    print(f"| {label} | ratio | {ratio(pf, tf)} | " + " | ".join(ratio(pp[k], tp[k]) for _, _, k in passes) + " |")
PY
rm -rf "$out"
