#!/bin/sh
# examples/07-pullout-ballast/rate.sh on two synthetic seeds.csv with known answers: grid sq on
# packings 1 and 2 and grid tri on packing 1 at the fast rate; sq on 1, 2, 3 and tri on 1 at the
# slow one (sq 3 is not compared). Means over the pull sq 1000 / 2000 -> 900 / 2100 (-10.0,
# +5.0 %), peaks 3000 / 4000 -> 3300 / 4000 (+10.0, +0.0 %); tri 1500 -> 1500 (+0.0 %), peak
# 5000 -> 4000 (-20.0 %); sq on the means of its two packings 1500 -> 1500 (+0.0 %) and 3500 ->
# 3650 (+4.3 %), the folders' own "mean of" rows (deliberately wrong here) ignored. A missing
# seeds.csv ends with one line naming it, exit 2 and nothing written.
set -e
src=$1
name=ballast_rate
. "$src/tests/scripts/rate_common.sh"
h="grid,seed,F_1.5mm [N/m],F_5mm [N/m],F_10mm [N/m],F_15mm [N/m],F_end [N/m],mean [N/m],peak [N/m]"
printf '%s\nsq,1,1,1,1,1,1,1000,3000\nsq,2,1,1,1,1,1,2000,4000\nsq,mean of 2,1,1,1,1,1,1,1\ntri,1,1,1,1,1,1,1500,5000\ntri,mean of 1,1,1,1,1,1,1,1\n' "$h" > "$work/f/seeds.csv"
printf '%s\nsq,1,1,1,1,1,1,900,3300\nsq,2,1,1,1,1,1,2100,4000\nsq,3,1,1,1,1,1,9999,9999\nsq,mean of 3,1,1,1,1,1,1,1\ntri,1,1,1,1,1,1,1500,4000\n' "$h" > "$work/s/seeds.csv"
sh "$src/examples/07-pullout-ballast/rate.sh" "$work/f" "$work/s" > /dev/null
[ "$(sed -n 2p "$csv")" = "sq,1,1000,900,-10.0,3000,3300,+10.0" ] || fail "sq packing 1"
[ "$(sed -n 3p "$csv")" = "sq,2,2000,2100,+5.0,4000,4000,+0.0" ] || fail "sq packing 2"
[ "$(sed -n 4p "$csv")" = "tri,1,1500,1500,+0.0,5000,4000,-20.0" ] || fail "tri packing 1"
[ "$(sed -n 5p "$csv")" = "sq,mean of 2,1500,1500,+0.0,3500,3650,+4.3" ] || fail "sq means"
[ "$(sed -n 6p "$csv")" = "tri,mean of 1,1500,1500,+0.0,5000,4000,-20.0" ] || fail "tri means"
[ "$(wc -l < "$csv")" -eq 6 ] || fail "sq packing 3 compared"
refuses_missing "$src/examples/07-pullout-ballast/rate.sh"
echo "ballast_rate: ok"
