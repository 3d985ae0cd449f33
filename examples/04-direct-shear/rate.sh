#!/bin/sh
# rate.sh FAST SLOW : the direct shear's rate check over several packings (`make
# direct-shear-rate`): FAST and SLOW are two direct-shear-seeds folders, the same packings sheared
# at the scene's rate and at half of it. rate.csv (in SLOW): per packing both folders hold, both
# runs' peaks at each rate and their change in per cent, then the same on the means over those
# packings. At the small size one realisation's peak scatters as much as the packings' do
# (docs/validation.md), so the check is read on the means.
set -e
. "$(dirname "$0")/../curves.sh"
rate_table rate.sh direct-shear-seeds "$1" "$2" '^mean of' '
  FNR == 1 || $1 ~ /^mean/ { next }
  NR == FNR { ts[$1] = $2; tg[$1] = $4; order[++n] = $1; next }
  $1 in ts { ss[$1] = $2; sg[$1] = $4 }
  END {
    print "packing,tau_soil [Pa],tau_soil_half [Pa],soil_change [%],tau_grid [Pa],tau_grid_half [Pa],grid_change [%]"
    for (i = 1; i <= n; i++) { k = order[i]
      if (!(k in ss)) continue
      m++; a += ts[k]; b += ss[k]; c += tg[k]; d += sg[k]
      printf "%s,%.0f,%.0f,%+.1f,%.0f,%.0f,%+.1f\n", k, ts[k], ss[k], 100 * (ss[k] / ts[k] - 1), tg[k], sg[k], 100 * (sg[k] / tg[k] - 1) }
    if (m) printf "mean of %d,%.0f,%.0f,%+.1f,%.0f,%.0f,%+.1f\n", m, a / m, b / m, 100 * (b / a - 1), c / m, d / m, 100 * (d / c - 1) }'
