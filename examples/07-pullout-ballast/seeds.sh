#!/bin/sh
# seeds.sh OUT "SEED..." GRID... : the pullout resistance of each grid over several packings
# (`make pullout-ballast-seeds`; the runs are OUT/seedS/pullout-ballast/GRID/curve.csv).
# seeds.csv: per grid and packing the force per metre at 1.5, 5, 10 and 15 mm and at the end
# of the pull, the mean
# over the pull and the peak, then per grid the mean over the packings; seeds.png: each
# grid's mean curve over the packings (thick) and the packings' own (thin).
set -e
. "$(dirname "$0")/../curves.sh"
out=$1; seeds=$2; shift 2
csv=$out/seeds.csv
# Force per metre at 1.5, 5, 10, 15 mm (the first sample at or beyond) and the last; mean, peak.
stats() {
  awk -F, 'NR > 1 { x = $1 * 1000; f = $2; s += f; n++; if (f > pk) pk = f
                    for (k = 1; k <= 4; k++) if (!(k in v) && x >= at[k]) v[k] = f }
           BEGIN { split("1.5 5 10 15", at, " "); pk = -1e300 }
           END { for (k = 1; k <= 4; k++) printf "%.0f,", v[k]; printf "%.0f,%.0f,%.0f\n", f, s / n, pk }' "$1"
}
for g in "$@"; do
  for s in $seeds; do
    c=$out/seed$s/pullout-ballast/$g/curve.csv
    [ -f "$c" ] || { echo "seeds.sh: $c: missing (run make pullout-ballast-seeds)" >&2; exit 2; }
  done
done
{
  echo "grid,seed,F_1.5mm [N/m],F_5mm [N/m],F_10mm [N/m],F_15mm [N/m],F_end [N/m],mean [N/m],peak [N/m]"
  for g in "$@"; do
    rows=""
    for s in $seeds; do
      r="$g,$s,$(stats "$out/seed$s/pullout-ballast/$g/curve.csv")"
      echo "$r"
      rows="$rows$r
"
    done
    printf '%s' "$rows" | awk -F, -v g="$g" '{ for (k = 3; k <= 9; k++) t[k] += $k; n++ }
      END { printf "%s,mean of %d", g, n; for (k = 3; k <= 9; k++) printf ",%.0f", t[k] / n; printf "\n" }'
  done
} > "$csv.tmp"
mv "$csv.tmp" "$csv"
# Mean curves: each packing's force binned to 0.25 mm, averaged over the packings.
plot=""
colour=1
for g in "$@"; do
  for s in $seeds; do
    bin_curve "$out/seed$s/pullout-ballast/$g/curve.csv" > "$out/seed$s/pullout-ballast/$g/binned.dat"
  done
  files=""
  for s in $seeds; do files="$files $out/seed$s/pullout-ballast/$g/binned.dat"; done
  # shellcheck disable=SC2086
  mean_curves $files > "$out/$g.mean.dat"
  for s in $seeds; do
    plot="$plot${plot:+, }'$out/seed$s/pullout-ballast/$g/binned.dat' using 1:2 with lines lw 1 lc $colour notitle"
  done
  plot="$plot, '$out/$g.mean.dat' using 1:2 with lines lw 4 lc $colour title '$g (mean of packings $seeds)'"
  colour=$((colour + 1))
done
gnuplot <<GP
set terminal pngcairo size 900,600 noenhanced
set output '$out/seeds.png.tmp'
set key left top
set grid
set xlabel 'clamp displacement [mm]'
set ylabel 'pullout force [kN/m]'
set title 'pullout in ballast over several packings, per metre of grid width'
plot $plot
GP
mv "$out/seeds.png.tmp" "$out/seeds.png"
column -s, -t "$csv"
echo "pullout-ballast-seeds: wrote $csv and $out/seeds.png"
