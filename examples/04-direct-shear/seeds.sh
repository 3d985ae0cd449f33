#!/bin/sh
# seeds.sh OUT "SEED..." STRESS : the aggregate alone and the interface over several packings
# (`make direct-shear-seeds`; the runs are OUT/seedS/direct-shear/{soil,grid}-STRESSkPa/).
# seeds.csv: per packing each run's peak shear stress and its displacement (the run's report:
# the force averaged over peak_window, lag corrected), a = tau_peak(grid) / tau_peak(soil) and
# the reinforced peak's delay; then the same read from the mean curves over the packings (each
# packing's stress binned to 0.25 mm, averaged, then over 1 mm); seeds.png: both mean curves
# (thick) and the packings' own (thin).
set -e
. "$(dirname "$0")/../curves.sh"
out=$1; seeds=$2; sigma=$3
run() { echo "$out/seed$1/direct-shear/$2-${sigma}kPa"; }
for s in $seeds; do
  for k in soil grid; do
    for f in report.csv stress.csv; do
      [ -f "$(run "$s" $k)/$f" ] || { echo "seeds.sh: $(run "$s" $k)/$f: missing (run make direct-shear-seeds)" >&2; exit 2; }
    done
  done
done
fig() { awk -F, -v k="$2" '$1 == k { print $2 }' "$1/report.csv"; }
# The mean curve's peak over a 1 mm centred window of 0.25 mm bins: "stress[kPa] s[mm]".
peak() {
  awk '{ x[NR] = $1; y[NR] = $2 } END { best = -1e300
         for (i = 3; i <= NR - 2; i++) { m = (y[i-2]/2 + y[i-1] + y[i] + y[i+1] + y[i+2]/2) / 4
           if (m > best) { best = m; at = x[i] } }
         printf "%.6g %.6g\n", best, at }' "$1"
}
{
  echo "packing,tau_soil [Pa],s_soil [mm],tau_grid [Pa],s_grid [mm],a [-],peak_delay [mm]"
  for s in $seeds; do
    ts=$(fig "$(run "$s" soil)" "shear.peak_stress [Pa]"); xs=$(fig "$(run "$s" soil)" "shear.displacement_at_peak [m]")
    tg=$(fig "$(run "$s" grid)" "shear.peak_stress [Pa]"); xg=$(fig "$(run "$s" grid)" "shear.displacement_at_peak [m]")
    echo "$s $ts $xs $tg $xg" | awk '{ printf "%s,%.0f,%.2f,%.0f,%.2f,%.4f,%.2f\n", $1, $2, $3 * 1e3, $4, $5 * 1e3, $4 / $2, ($5 - $3) * 1e3 }'
  done
} > "$out/seeds.csv.tmp"
awk -F, 'NR > 1 { for (k = 2; k <= 7; k++) t[k] += $k; n++ }
         END { printf "mean of %d,%.0f,%.2f,%.0f,%.2f,%.4f,%.2f\n", n, t[2] / n, t[3] / n, t[4] / n, t[5] / n, t[6] / n, t[7] / n }' \
  "$out/seeds.csv.tmp" >> "$out/seeds.csv.tmp"
plot=""
colour=1
for k in soil grid; do
  files=""
  for s in $seeds; do
    d=$(run "$s" $k)
    bin_curve "$d/stress.csv" > "$d/binned.dat"
    files="$files $d/binned.dat"
    plot="$plot${plot:+, }'$d/binned.dat' using 1:2 with lines lw 1 lc $colour notitle"
  done
  # shellcheck disable=SC2086
  mean_curves $files > "$out/$k.mean.dat"
  plot="$plot, '$out/$k.mean.dat' using 1:2 with lines lw 4 lc $colour title '$k (mean of packings $seeds)'"
  colour=$((colour + 1))
done
set -- $(peak "$out/soil.mean.dat") $(peak "$out/grid.mean.dat")
echo "$1 $2 $3 $4" | awk '{ printf "mean curves,%.0f,%.2f,%.0f,%.2f,%.4f,%.2f\n", $1 * 1e3, $2, $3 * 1e3, $4, $3 / $1, $4 - $2 }' \
  >> "$out/seeds.csv.tmp"
mv "$out/seeds.csv.tmp" "$out/seeds.csv"
gnuplot <<GP
set terminal pngcairo size 900,600 noenhanced
set output '$out/seeds.png.tmp'
set key left top
set grid
set xlabel 'shear displacement [mm]'
set ylabel 'shear stress [kPa]'
set title 'direct shear at $sigma kPa over several packings: aggregate alone and interface'
plot $plot
GP
mv "$out/seeds.png.tmp" "$out/seeds.png"
column -s, -t "$out/seeds.csv"
echo "direct-shear-seeds: wrote $out/seeds.csv and $out/seeds.png"
