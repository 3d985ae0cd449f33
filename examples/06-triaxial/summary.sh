#!/bin/sh
# summary.sh OUT CYCLES : the permanent settlement after every cycle of the unreinforced (none)
# and the reinforced (grid) specimens of `make triaxial` (summary.csv) and its figure
# (triaxial.png), from each run's report.csv.
set -e
out=$1; n=$2
csv=$out/summary.csv
get() { awk -F, -v k="$2" '$1 == k { print $2 }' "$1"; }
{
  echo "cycle [-],settlement_none [mm],settlement_grid [mm],difference [mm]"
  c=1
  while [ $c -le $n ]; do
    a=$(get $out/none/report.csv "cycle.$c.settlement [m]"); b=$(get $out/grid/report.csv "cycle.$c.settlement [m]")
    awk -v c=$c -v a=$a -v b=$b 'BEGIN { printf "%d,%.3f,%.3f,%.3f\n", c, 1e3 * a, 1e3 * b, 1e3 * (a - b) }'
    c=$((c + 1))
  done
} > "$csv.tmp"
mv "$csv.tmp" "$csv"
gnuplot <<GP
set terminal pngcairo size 900,600 noenhanced
set output '$out/triaxial.png.tmp'
set datafile separator ','
set key left top
set grid
set xlabel 'load cycle'
set ylabel 'permanent settlement of the top platen [mm]'
set title 'repeated-load triaxial: unreinforced and reinforced'
plot '$csv' using 1:2 every ::1 with linespoints lw 2 title 'unreinforced', \
     '$csv' using 1:3 every ::1 with linespoints lw 2 title 'grid at mid-height'
GP
mv "$out/triaxial.png.tmp" "$out/triaxial.png"
column -s, -t "$csv"
echo "triaxial: wrote $csv and $out/triaxial.png"
