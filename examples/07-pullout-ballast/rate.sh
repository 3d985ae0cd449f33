#!/bin/sh
# rate.sh FAST SLOW : the ballast pullout's rate check over several packings (`make
# pullout-ballast-rate`): FAST and SLOW are two pullout-ballast-seeds folders, the same grids and
# packings pulled at the scene's rate and at half of it. rate.csv (in SLOW): per grid and packing
# that both folders hold, the mean force over the pull and its largest value at each rate and
# their change in per cent, then per grid the same on the means over those packings. The check
# is read on the means over the pull (a curve's largest value falls wherever its stick-slip
# puts it; docs/validation.md).
set -e
. "$(dirname "$0")/../curves.sh"
# seeds.csv: grid,seed,F_1.5mm,F_5mm,F_10mm,F_15mm,F_end,mean,peak
rate_table rate.sh pullout-ballast-seeds "$1" "$2" ',mean of' '
  FNR == 1 || $2 ~ /^mean/ { next }
  NR == FNR { k = $1 "," $2; mf[k] = $8; pf[k] = $9; order[++n] = k; next }
  ($1 "," $2) in mf { k = $1 "," $2; ms[k] = $8; ps[k] = $9 }
  function pc(a, b) { return 100 * (b / a - 1) }
  END {
    print "grid,packing,mean [N/m],mean_half [N/m],mean_change [%],peak [N/m],peak_half [N/m],peak_change [%]"
    for (i = 1; i <= n; i++) { k = order[i]
      if (!(k in ms)) continue
      split(k, gs, ","); g = gs[1]
      if (!(g in cnt)) grids[++ng] = g
      cnt[g]++; a[g] += mf[k]; b[g] += ms[k]; c[g] += pf[k]; d[g] += ps[k]
      printf "%s,%.0f,%.0f,%+.1f,%.0f,%.0f,%+.1f\n", k, mf[k], ms[k], pc(mf[k], ms[k]), pf[k], ps[k], pc(pf[k], ps[k]) }
    for (i = 1; i <= ng; i++) { g = grids[i]; m = cnt[g]
      printf "%s,mean of %d,%.0f,%.0f,%+.1f,%.0f,%.0f,%+.1f\n", g, m, a[g] / m, b[g] / m, pc(a[g], b[g]),
             c[g] / m, d[g] / m, pc(c[g], d[g]) } }'
