#!/usr/bin/env bash
# Runs the common solver benchmark (../shared/bench/README.md) with our solver and, where
# installed, LAMMPS and LIGGGHTS (apt-get install lammps liggghts openmpi-bin), one core, median
# of REPEAT runs each, and prints particle-steps/s, contacts per particle and the ratios.
# Usage: bench/solver_vs_peers.sh [build-dir] [N ...]       (REPEAT=3 THREADS=1 by default)
set -euo pipefail
BUILD=${1:-build}; shift || true
NS=${*:-10000 50000}
REPEAT=${REPEAT:-3}; THREADS=${THREADS:-1}
top=$(cd "$(dirname "$0")/.." && pwd)
shared=""
for s in "$top/../shared/bench" "$top/../../shared/bench"; do [ -d "$s" ] && shared=$s && break; done
if [ -z "$shared" ]; then echo "solver_vs_peers: ../shared/bench absent: skipped"; exit 0; fi
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cp -r "$shared/peers" "$work/peers"; chmod -R u+w "$work"; mkdir -p "$work/peers/data"
steps_for() { case $1 in 2000) echo 50000;; 10000) echo 10000;; *) echo 3000;; esac; }
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
peer() { # name command N -> median rate
  local name=$1 cmd=$2 n=$3 steps; steps=$(steps_for "$n")
  (cd "$work/peers" && [ -f "data/start_$n.data" ] || python3 txt_to_data.py "../start_$n.txt" "data/start_$n.data" >/dev/null) 2>/dev/null || true
  [ -f "$work/start_$n.txt" ] || cp "$shared/start_$n.txt" "$work/"
  (cd "$work/peers" && python3 txt_to_data.py "$work/start_$n.txt" "data/start_$n.data" >/dev/null)
  for r in $(seq "$REPEAT"); do
    (cd "$work/peers" && $cmd -in "${name}_bench.in" -var N "$n" -var NWARM 500 -var NSTEPS "$steps" -log "$work/$name.log" >/dev/null 2>&1) || { echo 0; return; }
    t=$(grep "Loop time" "$work/$name.log" | sed -n 2p | awk '{print $4}')
    awk -v n="$n" -v s="$steps" -v t="$t" 'BEGIN {printf "%.4f\n", n*s/t/1e6}'
  done | median
}
for n in $NS; do
  ours=$("$top/$BUILD/bench/bench_solver" --threads "$THREADS" --repeat "$REPEAT" "$n")
  echo "$ours"
  rate=$(echo "$ours" | sed -n 's/.*: \([0-9.]*\) M particle-steps.*/\1/p')
  for p in lammps:lmp liggghts:liggghts; do
    name=${p%%:*}; cmd=${p##*:}
    if command -v "$cmd" >/dev/null; then
      pr=$(peer "$name" "$cmd" "$n")
      awk -v nm="$name" -v n="$n" -v pr="$pr" -v r="$rate" 'BEGIN {printf "solver_vs_peers: N=%d %s %.2f M particle-steps/s (one core, median); ours / %s = %.2f\n", n, nm, pr, nm, (pr > 0 ? r/pr : 0)}'
    else
      echo "solver_vs_peers: $name not installed: skipped"
    fi
  done
done
