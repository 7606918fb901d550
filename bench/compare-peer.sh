#!/usr/bin/env bash
# Measures vdyn against the CommonRoad Python package (commonroad-vehicle-models 3.0.2), side by
# side in one run on this machine: the single-track model `st` of the BMW 320i, plain RK4 at a
# fixed step of 1 ms, the same initial state and inputs. Prints both throughputs, their ratio, and
# how far apart the two final states are after the peer's run length; then the throughput of a
# batch of 4096 such vehicles on one core against the package's, as a paired median.
#
# Usage: bench/compare-peer.sh [PEER_SECONDS] [VDYN_SECONDS]
#   PEER_SECONDS  simulated time for the Python run (default 10 s = 10,000 steps)
#   VDYN_SECONDS  simulated time for the vdyn run (default 1000 s, so that start-up is negligible)
# Needs python3 with venv and network access to PyPI for the first run; the virtual environment is
# kept in target/peer-venv.
set -euo pipefail
cd "$(dirname "$0")/.."
peer_seconds=${1:-10}
vdyn_seconds=${2:-1000}
step=0.001
venv=target/peer-venv

if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet commonroad-vehicle-models==3.0.2
fi
cargo build --release --quiet
vdyn=target/release/vdyn

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
peer=$("$venv/bin/python" bench/commonroad_st_rk4.py "$peer_seconds" "$step")
peer_rate=$(python3 -c "import json,sys; print(json.loads(sys.argv[1])['steps_per_second'])" "$peer")

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
common=(--model st --vehicle bmw-320i --init 0,0,0,15,0,0,0 --input 0.05,0.5 --step "$step" --integrator rk4)
# Agreement: the same run length as the peer, every step recorded only at the end.
"$vdyn" simulate "${common[@]}" --duration "$peer_seconds" --record-every 1000000000 -o "$tmp/short.csv"
# Throughput: a long run, best of three, recording only the first and last rows.
best=""
for _ in 1 2 3; do
  start=$(date +%s%N)
  "$vdyn" simulate "${common[@]}" --duration "$vdyn_seconds" --record-every 1000000000 -o "$tmp/long.csv"
  end=$(date +%s%N)
  ns=$((end - start))
  if [ -z "$best" ] || [ "$ns" -lt "$best" ]; then best=$ns; fi
done

python3 - "$peer" "$tmp/short.csv" "$best" "$vdyn_seconds" "$step" <<'PY'
import csv, json, sys
peer = json.loads(sys.argv[1])
rows = list(csv.reader(open(sys.argv[2])))
header, last = rows[0], rows[-1]
vdyn_final = [float(v) for v in last[1:1 + len(peer["final_state"])]]
best_ns, seconds, step = int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
steps = round(seconds / step)
vdyn_rate = steps / (best_ns * 1e-9)
diff = max(abs(a - b) / max(1.0, abs(b)) for a, b in zip(vdyn_final, peer["final_state"]))
print(f"CommonRoad Python st + RK4: {peer['steps_per_second']:,.0f} steps/s ({peer['steps']} steps)")
print(f"vdyn st + RK4:              {vdyn_rate:,.0f} steps/s ({steps} steps, wall time incl. start-up)")
print(f"ratio vdyn / CommonRoad:    {vdyn_rate / peer['steps_per_second']:,.0f}x")
print(f"final states after {peer['steps']} steps agree to {diff:.2e} (max relative difference)")
PY

# Batch throughput per core: 4096 `st` vehicles on one thread (the lane engine at this CPU's best
# level, or the level VDYN_SIMD names) against the package's single RK4 loop, as a paired median:
# five pairs, each a package run straight before a vdyn run, since the package's speed moves by
# about ±15 % between runs. The ratio of each pair, then their median and range.
cargo build --release --quiet -p vdyn --example batch_rate
pairs=()
for _ in 1 2 3 4 5; do
  p=$("$venv/bin/python" bench/commonroad_st_rk4.py "$peer_seconds" "$step")
  b=$(target/release/examples/batch_rate 2)
  pairs+=("$p" "$b")
done
python3 - "${pairs[@]}" <<'PY'
import json, statistics, sys
runs = [json.loads(a) for a in sys.argv[1:]]
ratios = []
for peer, batch in zip(runs[0::2], runs[1::2]):
    ratios.append(batch["steps_per_second"] / peer["steps_per_second"])
    print(f"pair: CommonRoad {peer['steps_per_second']:,.0f} steps/s, vdyn batch ({batch['engine']}) "
          f"{batch['steps_per_second']:,.0f} vehicle-steps/s: {ratios[-1]:,.0f}x")
print(f"batch / CommonRoad per core, paired median of {len(ratios)}: {statistics.median(ratios):,.0f}x "
      f"(range {min(ratios):,.0f}-{max(ratios):,.0f}x)")
PY
