#!/bin/sh
# examples/07-pullout-ballast/seeds.sh on synthetic curves with known answers: packing s of
# grid "a" pulls f = s * 1000 N/m per mm of displacement (0 to 20 mm in 0.05 mm steps), grid "b"
# a constant 500 N/m. Expected: a's force at 10 mm 10000 (s = 1) and 20000 (s = 2), their mean
# 15000; a's mean over the pull s * 10000, peak s * 20000; b 500 everywhere. A missing packing
# ends with one line naming the file, exit 2 and nothing new written.
set -e
src=$1
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
for s in 1 2; do
  for g in a b; do
    d=$work/seed$s/pullout-ballast/$g; mkdir -p "$d"
    awk -v s=$s -v g=$g 'BEGIN { print "pullout.displacement [m],pullout.force_per_m [N/m]"
      for (k = 0; k <= 400; k++) { x = k * 0.05; printf "%.6e,%.6f\n", x / 1000, g == "a" ? s * 1000 * x : 500 } }' > "$d/curve.csv"
  done
done
sh "$src/examples/07-pullout-ballast/seeds.sh" "$work" "1 2" a b > /dev/null
csv=$work/seeds.csv
row() { awk -F, -v g="$1" -v s="$2" '$1 == g && $2 == s' "$csv"; }
fail() { echo "ballast_seeds: $1"; cat "$csv"; exit 1; }
[ "$(row a 1)" = "a,1,1500,5000,10000,15000,20000,10000,20000" ] || fail "a,1: $(row a 1)"
[ "$(row a 2)" = "a,2,3000,10000,20000,30000,40000,20000,40000" ] || fail "a,2: $(row a 2)"
[ "$(row a 'mean of 2')" = "a,mean of 2,2250,7500,15000,22500,30000,15000,30000" ] || fail "a mean: $(row a 'mean of 2')"
[ "$(row b 'mean of 2')" = "b,mean of 2,500,500,500,500,500,500,500" ] || fail "b mean: $(row b 'mean of 2')"
[ -s "$work/seeds.png" ] || fail "no seeds.png"
# The mean curve of a at 10 mm (bin 10.0-10.25 mm): 1.5 * 10.125 kN/m within the bin's spread.
awk '$1 == 10.125 { if ($2 < 15.1 || $2 > 15.3 || $3 != 2) exit 1; found = 1 } END { exit !found }' "$work/a.mean.dat" \
  || fail "mean curve at 10.125 mm: $(grep '^10.125 ' "$work/a.mean.dat")"
rm "$work/seed2/pullout-ballast/b/curve.csv"
if msg=$(sh "$src/examples/07-pullout-ballast/seeds.sh" "$work" "1 2" a b 2>&1 >/dev/null); then fail "a missing packing passed"; fi
[ ! -e "$work/seeds.csv.tmp" ] || fail "a partial seeds.csv.tmp is left"
echo "$msg" | grep -q "seed2/pullout-ballast/b/curve.csv: missing" || fail "message: $msg"
[ "$(echo "$msg" | wc -l)" -eq 1 ] || fail "more than one line: $msg"
echo "ballast_seeds: ok"
