#!/bin/sh
# summary.sh OUT STRESS... : one table (summary.csv) and one figure (pullout.png) over the
# normal stresses of `make pullout`, from each run's report.csv and curve.csv.
set -e
out=$1; shift
csv=$out/summary.csv
get() { awk -F, -v k="$2" '$1 == k { print $2 }' "$1"; }
{
  echo "normal_stress [kPa],peak_force_per_m [N/m],displacement_at_peak [m],dry_density [kg/m3],porosity [-],coordination [-],plate_stress [Pa]"
  for s in "$@"; do
    r=$out/${s}kPa/report.csv
    echo "$s,$(get $r 'pullout.peak_force_per_m [N/m]'),$(get $r 'pullout.displacement_at_peak [m]'),$(get $r 'specimen.dry_density [kg/m3]'),$(get $r 'specimen.porosity [-]'),$(get $r 'specimen.coordination [-]'),$(get $r 'specimen.plate_stress [Pa]')"
  done
} > "$csv.tmp"
mv "$csv.tmp" "$csv"
plot=""
for s in "$@"; do
  plot="$plot${plot:+, }'$out/${s}kPa/curve.csv' using (1000*\$1):(\$2/1000) every ::1 with lines lw 2 title '$s kPa'"
done
gnuplot <<GP
set terminal pngcairo size 900,600 noenhanced
set output '$out/pullout.png.tmp'
set datafile separator ','
set key right top
set grid
set xlabel 'clamp displacement [mm]'
set ylabel 'pullout force [kN/m]'
set title 'pullout force per metre of grid width'
plot $plot
GP
mv "$out/pullout.png.tmp" "$out/pullout.png"
column -s, -t "$csv"
echo "pullout: wrote $csv and $out/pullout.png"
