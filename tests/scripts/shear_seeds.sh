#!/bin/sh
# examples/04-direct-shear/seeds.sh on synthetic runs with known answers: packing s of the
# aggregate alone rises linearly to a plateau of 30 + 10 (s - 1) kPa over 6.4-9.6 mm, then falls
# to half of it at 20 mm; the interface's plateau is 45 + 10 (s - 1) kPa over 10.4-13.6 mm. The
# reports give the peaks at 8 and 12 mm. Expected per packing a = 1.5 and 1.375, delay 4 mm, their
# means 1.4375 and 4; the mean curves' plateaus 35 and 50 kPa (a = 1.4286), 4 mm apart. Each
# curve mobilises 90 % of its peak on its linear rise, at 0.9 x0: 5.76 and 9.36 mm, 3.6 mm apart
# (to a 0.25 mm bin), on every packing and on the mean curves. A missing
# run ends with one line naming the file, exit 2 and nothing new written.
set -e
src=$1
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
for s in 1 2; do
  for k in soil grid; do
    d=$work/seed$s/direct-shear/$k-50kPa; mkdir -p "$d"
    if [ $k = soil ]; then p=$((30000 + 10000 * (s - 1))); x0=6.4; x1=9.6; xp=8; else p=$((45000 + 10000 * (s - 1))); x0=10.4; x1=13.6; xp=12; fi
    awk -v p=$p -v x0=$x0 -v x1=$x1 'BEGIN { print "shear.displacement [m],shear.stress [Pa]"
      for (i = 0; i <= 400; i++) { x = i * 0.05
        y = x < x0 ? p * x / x0 : (x <= x1 ? p : p * (1 - 0.5 * (x - x1) / (20 - x1)))
        printf "%.6e,%.6f\n", x / 1000, y } }' > "$d/stress.csv"
    printf '# figures\nfigure,value\nshear.peak_stress [Pa],%s\nshear.displacement_at_peak [m],%se-3\n' $p $xp > "$d/report.csv"
  done
done
sh "$src/examples/04-direct-shear/seeds.sh" "$work" "1 2" 50 > /dev/null
csv=$work/seeds.csv
row() { awk -F, -v r="$1" '$1 == r' "$csv"; }
fail() { echo "shear_seeds: $1"; cat "$csv"; exit 1; }
# the mobilisation displacements (columns 8-10) at most 0.3 mm (a bin, read at its centre) after 5.76 and 9.36 mm, 3.6 mm apart
mobilised() { awk -F, 'function after(x, a) { return x >= a && x <= a + 0.3 } { exit !(after($8, 5.76) && after($9, 9.36) && ($10 - 3.6)^2 <= 0.09) }'; }
[ "$(row 1 | cut -d, -f1-7)" = "1,30000,8.00,45000,12.00,1.5000,4.00" ] || fail "packing 1: $(row 1)"
[ "$(row 2 | cut -d, -f1-7)" = "2,40000,8.00,55000,12.00,1.3750,4.00" ] || fail "packing 2: $(row 2)"
[ "$(row 'mean of 2' | cut -d, -f1-7)" = "mean of 2,35000,8.00,50000,12.00,1.4375,4.00" ] || fail "mean: $(row 'mean of 2')"
echo "$(row 'mean curves')" | awk -F, '{ exit !($2 == 35000 && $4 == 50000 && $6 == 1.4286 && $7 == 4.00 &&
  $3 >= 6.4 && $3 <= 9.6 && $5 >= 10.4 && $5 <= 13.6) }' || fail "mean curves: $(row 'mean curves')"
for r in 1 2 'mean of 2' 'mean curves'; do row "$r" | mobilised || fail "mobilisation, $r: $(row "$r")"; done
[ -s "$work/seeds.png" ] || fail "no seeds.png"
rm "$work/seed2/direct-shear/grid-50kPa/report.csv"
if msg=$(sh "$src/examples/04-direct-shear/seeds.sh" "$work" "1 2" 50 2>&1 >/dev/null); then fail "a missing run passed"; fi
[ ! -e "$work/seeds.csv.tmp" ] || fail "a partial seeds.csv.tmp is left"
echo "$msg" | grep -q "seed2/direct-shear/grid-50kPa/report.csv: missing" || fail "message: $msg"
[ "$(echo "$msg" | wc -l)" -eq 1 ] || fail "more than one line: $msg"
echo "shear_seeds: ok"
