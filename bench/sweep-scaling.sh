#!/usr/bin/env bash
# Sweep throughput on 1 thread and on all cores, in one run on this machine, and their ratio.
# Usage: bench/sweep-scaling.sh [RUNS_PER_AXIS]   (default 20: a 20 x 20 grid = 400 runs of 10 s;
# shorter sweeps finish in tens of milliseconds, where start-up and a shared machine's noise blur
# the ratio)
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-20}
cargo build --release --quiet
vdyn=target/release/vdyn
cores=$(nproc)
args=(sweep --model st --vehicle bmw-320i --init 0,0,0,20,0,0,0 --input 0.05,0.5 --duration 10 --step 1ms
      --integrator rk4 --record-every 100 --vary init.v=10m/s..30m/s --vary vehicle.mass=1000kg..1400kg --runs "$n")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
best() { # best of three wall times [ns] of `vdyn sweep ... --threads $1`
  local b=""
  for _ in 1 2 3; do
    local s e
    s=$(date +%s%N)
    "$vdyn" "${args[@]}" --threads "$1" -o "$tmp/out-$1.csv"
    e=$(date +%s%N)
    if [ -z "$b" ] || [ $((e - s)) -lt "$b" ]; then b=$((e - s)); fi
  done
  echo "$b"
}
one=$(best 1)
all=$(best "$cores")
cmp -s "$tmp/out-1.csv" "$tmp/out-$cores.csv" && same=yes || same=no
python3 - "$one" "$all" "$cores" "$n" "$same" <<'PY'
import sys
one, alln, cores, n, same = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
runs = n * n
print(f"{runs} runs of 10 s (st, RK4, 1 ms): 1 thread {one/1e9:.3f} s, {cores} threads {alln/1e9:.3f} s")
print(f"speed-up on {cores} threads: {one/alln:.2f}x; outputs byte-identical: {same}")
PY
