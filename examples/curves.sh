# Shell functions the pipelines' several-packing summaries share (sourced by
# examples/04-direct-shear/seeds.sh and rate.sh, examples/07-pullout-ballast/seeds.sh and rate.sh).

# bin_curve CSV: a curve.csv (x in m, y) binned to 0.25 mm: "x_mm y/1000" per bin, sorted.
bin_curve() {
  awk -F, 'NR > 1 { b = int($1 * 4000); t[b] += $2; n[b]++ } END { for (b in t) print (b + 0.5) / 4, t[b] / n[b] / 1000 }' \
    "$1" | sort -g
}

# mean_curves FILE...: the mean of binned curves, "x mean count" over the bins all of them hold.
mean_curves() {
  awk -v m=$# '{ t[$1] += $2; n[$1]++ } END { for (x in t) if (n[x] == m) print x, t[x] / n[x], n[x] }' "$@" | sort -g
}

# The share of its peak at which a curve's mobilisation displacement s90 is read.
s90_fraction=0.9

# smoothed_peak FILE F: a binned curve averaged over a 1 mm centred window (0.25 mm bins):
# "largest x_at_largest x_first" with x_first the first x at which the average reaches F times
# its largest (how far the curve has to go to mobilise that share of its peak: read where a curve
# levels off into a noisy plateau, whose largest value may fall anywhere on it).
smoothed_peak() {
  awk -v f="$2" '{ x[NR] = $1; y[NR] = $2 } END { best = -1e300
         for (i = 3; i <= NR - 2; i++) { m[i] = (y[i-2]/2 + y[i-1] + y[i] + y[i+1] + y[i+2]/2) / 4
           if (m[i] > best) { best = m[i]; at = x[i] } }
         for (i = 3; i <= NR - 2; i++) if (m[i] >= f * best) { first = x[i]; break }
         printf "%.6g %.6g %.6g\n", best, at, first }' "$1"
}

# rate_table SCRIPT TARGET FAST SLOW MARK PROGRAM: a rate check's table (`make TARGET-rate`).
# FAST and SLOW are two TARGET folders of the same packings at the scene's rate and at half of
# it; PROGRAM (awk, -F,) reads FAST's seeds.csv then SLOW's and prints rate.csv, written into
# SLOW only if it holds a line matching MARK (the means over the packings both folders hold).
rate_table() {
  for d in "$3" "$4"; do
    [ -f "$d/seeds.csv" ] || { echo "$1: $d/seeds.csv: missing (run make $2)" >&2; exit 2; }
  done
  awk -F, "$6" "$3/seeds.csv" "$4/seeds.csv" > "$4/rate.csv.tmp"
  grep -q "$5" "$4/rate.csv.tmp" || { rm -f "$4/rate.csv.tmp"; echo "$1: $3 and $4: no packings in common" >&2; exit 2; }
  mv "$4/rate.csv.tmp" "$4/rate.csv"
  column -s, -t "$4/rate.csv"
  echo "${2%-seeds}-rate: wrote $4/rate.csv"
}
