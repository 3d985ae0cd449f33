# Shell functions the pipelines' several-packing summaries share (sourced by
# examples/04-direct-shear/seeds.sh and examples/07-pullout-ballast/seeds.sh).

# bin_curve CSV: a curve.csv (x in m, y) binned to 0.25 mm: "x_mm y/1000" per bin, sorted.
bin_curve() {
  awk -F, 'NR > 1 { b = int($1 * 4000); t[b] += $2; n[b]++ } END { for (b in t) print (b + 0.5) / 4, t[b] / n[b] / 1000 }' \
    "$1" | sort -g
}

# mean_curves FILE...: the mean of binned curves, "x mean count" over the bins all of them hold.
mean_curves() {
  awk -v m=$# '{ t[$1] += $2; n[$1]++ } END { for (x in t) if (n[x] == m) print x, t[x] / n[x], n[x] }' "$@" | sort -g
}
