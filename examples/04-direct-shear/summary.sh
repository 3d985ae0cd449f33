#!/bin/sh
# summary.sh OUT STRESS... : the table (summary.csv) and figure (direct-shear.png) of `make
# direct-shear`: at each normal stress the peak shear stress of the aggregate alone (soil) and of
# the grid-aggregate interface (grid), the shear strength coefficient a = tau(s-g)/tau(s), and
# how much later the reinforced peak comes, each curve's mobilisation displacement s90 (the first
# at which its stress, binned to 0.25 mm and averaged over 1 mm, reaches 90 % of its largest such
# average; examples/curves.sh) and its delay, the shear band's thickness of both, and the
# interface's passive resistance PR_g (seed 001).
set -e
. "$(dirname "$0")/../curves.sh"
out=$1; shift
csv=$out/summary.csv
get() { awk -F, -v k="$2" '$1 == k { print $2 }' "$1"; }
# The shear band's thickness in mm and in D50 (postproc shear-band's summary line).
band() { sed -n 's/.*thickness \([0-9.e+-]*\) mm = \([0-9.e+-]*\) D50.*/\1,\2/p' "$1/shear_band.csv"; }
# The mobilisation displacement of a run's stress curve, mm.
s90() { bin_curve "$1/stress.csv" > "$1/binned.dat"; smoothed_peak "$1/binned.dat" $s90_fraction | awk '{ printf "%.2f", $3 }'; }
# PR_g at its largest over the shear's frames, and its share of the total where the total is largest.
prg() { awk -F, '/^[0-9-]/ { if (n++ == 0 || $2 > m) m = $2; if (n == 1 || $5 > t) { t = $5; sh = $6 } } END { printf "%.6g,%.4f", m, sh }' "$1/resistance.csv"; }
{
  echo "normal_stress [kPa],peak_soil [Pa],peak_grid [Pa],a [-],s_peak_soil [mm],s_peak_grid [mm],peak_delay [mm],s90_soil [mm],s90_grid [mm],s90_delay [mm],dry_density_soil [kg/m3],dry_density_grid [kg/m3],plate_stress_grid [Pa],band_soil [mm],band_soil [D50],band_grid [mm],band_grid [D50],PR_g_max [N],PR_g_share_at_max_total [-]"
  for s in "$@"; do
    rs=$out/soil-${s}kPa/report.csv; rg=$out/grid-${s}kPa/report.csv
    ts=$(get $rs 'shear.peak_stress [Pa]'); tg=$(get $rg 'shear.peak_stress [Pa]')
    ds=$(get $rs 'shear.displacement_at_peak [m]'); dg=$(get $rg 'shear.displacement_at_peak [m]')
    ms=$(s90 $out/soil-${s}kPa); mg=$(s90 $out/grid-${s}kPa)
    awk -v s=$s -v ts=$ts -v tg=$tg -v ds=$ds -v dg=$dg -v ms=$ms -v mg=$mg -v rs="$(get $rs 'specimen.dry_density [kg/m3]')" \
        -v rg="$(get $rg 'specimen.dry_density [kg/m3]')" -v pg="$(get $rg 'specimen.plate_stress [Pa]')" \
        -v rest="$(band $out/soil-${s}kPa),$(band $out/grid-${s}kPa),$(prg $out/grid-${s}kPa)" \
      'BEGIN { printf "%s,%.6g,%.6g,%.4f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.1f,%.1f,%.6g,%s\n", s, ts, tg, tg / ts, 1e3 * ds, 1e3 * dg, 1e3 * (dg - ds), ms, mg, mg - ms, rs, rg, pg, rest }'
  done
} > "$csv.tmp"
mv "$csv.tmp" "$csv"
plot=""; plotv=""
for s in "$@"; do
  for k in soil grid; do
    plot="$plot${plot:+, }'$out/$k-${s}kPa/stress.csv' using (1000*\$1):(\$2/1000) every ::1 with lines lw 2 title '$k $s kPa'"
    plotv="$plotv${plotv:+, }'$out/$k-${s}kPa/vertical.csv' using (1000*\$1):(1000*\$2) every ::1 with lines lw 2 title '$k $s kPa'"
  done
done
gnuplot <<GP
set terminal pngcairo size 900,900 noenhanced
set output '$out/direct-shear.png.tmp'
set datafile separator ','
set multiplot layout 2,1
set key right bottom
set grid
set xlabel 'shear displacement [mm]'
set ylabel 'shear stress [kPa]'
set title 'direct shear: aggregate alone (soil) and grid-aggregate interface (grid)'
plot $plot
set ylabel 'vertical displacement of the top plate [mm] (dilation > 0)'
set title ''
plot $plotv
unset multiplot
GP
mv "$out/direct-shear.png.tmp" "$out/direct-shear.png"
column -s, -t "$csv"
echo "direct-shear: wrote $csv and $out/direct-shear.png"
