#!/bin/sh
# strength.sh OUT : the monotonic triaxial of `make triaxial-strength` — the peak deviator, the
# axial strain at it, the peak friction angle and the volumetric strain of the unreinforced (none)
# and the reinforced (grid) specimens (strength.csv), and the deviator and the volumetric strain
# against the axial strain (strength.png), from each run's run.h5 and report.csv.
set -e
out=$1
pp=${POSTPROC:-build/postproc/postproc}
csv=$out/strength.csv
get() { awk -F, -v k="$2" '$1 == k { print $2 }' "$1"; }
{
  echo "specimen,peak_deviator [kPa],strain_at_peak [%],friction_angle [deg],volumetric_strain_at_peak [%],final_volumetric_strain [%],dry_density [kg/m3]"
  for s in none grid; do
    r=$out/$s/report.csv
    awk -v s=$s -v q="$(get $r 'compression.peak_deviator [Pa]')" -v e="$(get $r 'compression.strain_at_peak [-]')" \
      -v f="$(get $r 'compression.friction_angle [deg]')" -v v="$(get $r 'compression.volumetric_strain_at_peak [-]')" \
      -v w="$(get $r 'compression.final_volumetric_strain [-]')" -v d="$(get $r 'specimen.dry_density [kg/m3]')" \
      'BEGIN { printf "%s,%.1f,%.2f,%.1f,%.2f,%.2f,%.0f\n", s, q / 1e3, 100 * e, f, 100 * v, 100 * w, d }'
    "$pp" curves "$out/$s/run.h5" --x triaxial.axial_strain --y triaxial.deviator --stage compress -o "$out/$s/q" -q
    "$pp" curves "$out/$s/run.h5" --x triaxial.axial_strain --y triaxial.volumetric_strain --stage compress -o "$out/$s/v" -q
  done
} > "$csv.tmp"
mv "$csv.tmp" "$csv"
gnuplot <<GP
set terminal pngcairo size 1200,500 noenhanced
set output '$out/strength.png.tmp'
set datafile separator ','
set grid
set multiplot layout 1,2 title 'monotonic triaxial: unreinforced and reinforced'
set key right bottom
set xlabel 'axial strain [%]'
set ylabel 'deviator stress [kPa]'
plot '$out/none/q/curve.csv' using (100*\$1):(\$2/1e3) every ::1 with lines lw 2 title 'unreinforced', \
     '$out/grid/q/curve.csv' using (100*\$1):(\$2/1e3) every ::1 with lines lw 2 title 'grid at mid-height'
set key left bottom
set ylabel 'volumetric strain [%] (compression +)'
plot '$out/none/v/curve.csv' using (100*\$1):(100*\$2) every ::1 with lines lw 2 title 'unreinforced', \
     '$out/grid/v/curve.csv' using (100*\$1):(100*\$2) every ::1 with lines lw 2 title 'grid at mid-height'
unset multiplot
GP
mv "$out/strength.png.tmp" "$out/strength.png"
column -s, -t "$csv"
echo "triaxial-strength: wrote $csv and $out/strength.png"
