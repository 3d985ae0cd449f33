#!/bin/sh
# summary.sh OUT GRID... : the pullout resistance of each grid of `make pullout-ballast`
# (summary.csv: peak, force at 10 and 20 mm, per metre of grid width) and one figure
# (pullout-ballast.png), from each run's report.csv and curve.csv.
set -e
out=$1; shift
csv=$out/summary.csv
get() { awk -F, -v k="$2" '$1 == k { print $2 }' "$1"; }
at() { awk -F, -v d="$2" 'NR > 1 && $1 >= d { print $2; exit }' "$1"; }
{
  echo "grid,peak_force_per_m [N/m],displacement_at_peak [m],force_per_m_at_10mm [N/m],force_per_m_at_end [N/m],dry_density [kg/m3],plate_stress [Pa]"
  for g in "$@"; do
    r=$out/$g/report.csv; c=$out/$g/curve.csv
    end=$(tail -1 "$c" | cut -d, -f2)
    echo "$g,$(get $r 'pullout.peak_force_per_m [N/m]'),$(get $r 'pullout.displacement_at_peak [m]'),$(at $c 0.01),$end,$(get $r 'specimen.dry_density [kg/m3]'),$(get $r 'specimen.plate_stress [Pa]')"
  done
} > "$csv.tmp"
mv "$csv.tmp" "$csv"
plot=""
for g in "$@"; do
  plot="$plot${plot:+, }'$out/$g/curve.csv' using (1000*\$1):(\$2/1000) every ::1 with lines lw 2 title '$g'"
done
gnuplot <<GP
set terminal pngcairo size 900,600 noenhanced
set output '$out/pullout-ballast.png.tmp'
set datafile separator ','
set key left top
set grid
set xlabel 'clamp displacement [mm]'
set ylabel 'pullout force [kN/m]'
set title 'pullout in ballast, per metre of grid width'
plot $plot
GP
mv "$out/pullout-ballast.png.tmp" "$out/pullout-ballast.png"
column -s, -t "$csv"
echo "pullout-ballast: wrote $csv and $out/pullout-ballast.png"
