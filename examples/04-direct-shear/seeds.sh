#!/bin/sh
# seeds.sh OUT "SEED..." STRESS : the aggregate alone and the interface over several packings
# (`make direct-shear-seeds`; the runs are OUT/seedS/direct-shear/{soil,grid}-STRESSkPa/).
# seeds.csv: per packing each run's peak shear stress and its displacement (the run's report:
# the force averaged over peak_window, lag corrected), a = tau_peak(grid) / tau_peak(soil) and
# the reinforced peak's delay, and each curve's mobilisation displacement s90 (the first at which
# its stress binned to 0.25 mm and averaged over 1 mm reaches 90 % of its largest such average)
# and its delay; then the same read from the mean curves over the packings (each packing's binned
# stress averaged); seeds.png: both mean curves (thick) and the packings' own (thin).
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
for s in $seeds; do
  for k in soil grid; do bin_curve "$(run "$s" $k)/stress.csv" > "$(run "$s" $k)/binned.dat"; done
done
# first x at which a binned curve's 1 mm average reaches s90_fraction of its largest
mobilised() { smoothed_peak "$1" $s90_fraction | awk '{ print $3 }'; }
{
  echo "packing,tau_soil [Pa],s_soil [mm],tau_grid [Pa],s_grid [mm],a [-],peak_delay [mm],s90_soil [mm],s90_grid [mm],s90_delay [mm]"
  for s in $seeds; do
    ts=$(fig "$(run "$s" soil)" "shear.peak_stress [Pa]"); xs=$(fig "$(run "$s" soil)" "shear.displacement_at_peak [m]")
    tg=$(fig "$(run "$s" grid)" "shear.peak_stress [Pa]"); xg=$(fig "$(run "$s" grid)" "shear.displacement_at_peak [m]")
    ms=$(mobilised "$(run "$s" soil)/binned.dat"); mg=$(mobilised "$(run "$s" grid)/binned.dat")
    echo "$s $ts $xs $tg $xg $ms $mg" | awk '{ printf "%s,%.0f,%.2f,%.0f,%.2f,%.4f,%.2f,%.2f,%.2f,%.2f\n", $1, $2, $3 * 1e3, $4, $5 * 1e3, $4 / $2, ($5 - $3) * 1e3, $6, $7, $7 - $6 }'
  done
} > "$out/seeds.csv.tmp"
awk -F, 'NR > 1 { for (k = 2; k <= 10; k++) t[k] += $k; n++ }
         END { printf "mean of %d,%.0f,%.2f,%.0f,%.2f,%.4f,%.2f,%.2f,%.2f,%.2f\n", n, t[2] / n, t[3] / n, t[4] / n, t[5] / n, t[6] / n, t[7] / n, t[8] / n, t[9] / n, t[10] / n }' \
  "$out/seeds.csv.tmp" >> "$out/seeds.csv.tmp"
plot=""
colour=1
for k in soil grid; do
  files=""
  for s in $seeds; do
    d=$(run "$s" $k)
    files="$files $d/binned.dat"
    plot="$plot${plot:+, }'$d/binned.dat' using 1:2 with lines lw 1 lc $colour notitle"
  done
  # shellcheck disable=SC2086
  mean_curves $files > "$out/$k.mean.dat"
  plot="$plot, '$out/$k.mean.dat' using 1:2 with lines lw 4 lc $colour title '$k (mean of packings $seeds)'"
  colour=$((colour + 1))
done
set -- $(smoothed_peak "$out/soil.mean.dat" $s90_fraction) $(smoothed_peak "$out/grid.mean.dat" $s90_fraction)
echo "$1 $2 $3 $4 $5 $6" | awk '{ printf "mean curves,%.0f,%.2f,%.0f,%.2f,%.4f,%.2f,%.2f,%.2f,%.2f\n", $1 * 1e3, $2, $4 * 1e3, $5, $4 / $1, $5 - $2, $3, $6, $6 - $3 }' \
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
