#!/usr/bin/env bash
# The solver's two scaling figures (issue 4; docs/performance.md), each a ratio of means over
# rounds in which the runs alternate: this VM's speed drifts by several per cent within minutes,
# and its two-thread speed more than its one-thread speed, so runs minutes apart do not compare.
#   - two threads against one at N (default 10,000; target >= 1.7);
#   - the time per particle-step at BIG (default 10^6) against N = 10,000, one thread (linear
#     cost; target <= 1.5). bench_solver settles the 10^6 bed on first use (~15 min; tiles of the shared
#     50,000 state) and keeps it next to itself. BIG=0 skips it.
# Usage: bench/solver_scaling.sh [build-dir]
#        (ROUNDS=3 STEPS=40000 N=10000 BIG=1000000 BIG_STEPS=300 by default)
set -euo pipefail
BUILD=${1:-build}
ROUNDS=${ROUNDS:-3}; STEPS=${STEPS:-40000}; N=${N:-10000}; BIG=${BIG:-1000000}; BIG_STEPS=${BIG_STEPS:-300}
top=$(cd "$(dirname "$0")/.." && pwd)
bench="$top/$BUILD/bench/bench_solver"
[ -x "$bench" ] || { echo "solver_scaling: $bench absent (make build first)"; exit 1; }
rate() { # threads N steps -> M particle-steps/s, or nothing when the shared states are absent
  BENCH_STEPS=$3 "$bench" --threads "$1" --repeat 1 "$2" 2>/dev/null | sed -n 's/.*: \([0-9.]*\) M particle-steps.*/\1/p'
}
probe=$(rate 1 "$N" 10)
if [ -z "$probe" ]; then echo "solver_scaling: ../shared/bench absent: skipped"; exit 0; fi
mean() { awk 'NF {s += $1; n++} END {printf "%.2f", n ? s / n : 0}'; } # (0: every run skipped)
one=(); two=(); big=(); small=()
for r in $(seq "$ROUNDS"); do
  a=$(rate 1 "$N" "$STEPS"); b=$(rate 2 "$N" "$STEPS")
  one+=("$a"); two+=("$b")
  line="solver_scaling: round $r: N=$N one thread $a, two threads $b"
  if [ "$BIG" != 0 ]; then
    c=$(rate 1 10000 10000); d=$(rate 1 "$BIG" "$BIG_STEPS")
    small+=("$c"); big+=("$d")
    line="$line; one thread N=10000 $c, N=$BIG $d"
  fi
  echo "$line M particle-steps/s"
done
m1=$(printf '%s\n' "${one[@]}" | mean); m2=$(printf '%s\n' "${two[@]}" | mean)
awk -v n="$N" -v a="$m1" -v b="$m2" -v r="$ROUNDS" -v s="$STEPS" 'BEGIN {printf "solver_scaling: N=%d two threads / one = %.3f (means of %d rounds of %d steps: %.2f against %.2f M particle-steps/s; target >= 1.7)\n", n, b / a, r, s, b, a}'
if [ "$BIG" != 0 ]; then
  ms=$(printf '%s\n' "${small[@]}" | mean); mb=$(printf '%s\n' "${big[@]}" | mean)
  awk -v n="$BIG" -v a="$ms" -v b="$mb" -v r="$ROUNDS" 'BEGIN {if (b == 0) {printf "solver_scaling: N=%d skipped (no state)\n", n; exit} printf "solver_scaling: time per particle-step N=%d / N=10000 = %.3f (one thread, means of %d rounds: %.2f against %.2f M particle-steps/s; target <= 1.5)\n", n, a / b, r, b, a}'
fi
