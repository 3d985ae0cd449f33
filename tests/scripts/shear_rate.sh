#!/bin/sh
# examples/04-direct-shear/rate.sh on two synthetic seeds.csv with known answers: packings 1 and
# 2 at the fast rate, 1, 2 and 3 at the slow one (3 is not compared); peaks soil 40 / 44 kPa ->
# 42 / 44 (+5.0, +0.0 %), interface 50 / 60 -> 45 / 55 (-10.0, -8.3 %); on the means of the two
# common packings 42 -> 43 (+2.4 %) and 55 -> 50 kPa (-9.1 %), the folders' own "mean" rows
# (deliberately wrong here) ignored. A missing seeds.csv ends with one line naming it, exit 2 and
# nothing written.
set -e
src=$1
name=shear_rate
. "$src/tests/scripts/rate_common.sh"
h="packing,tau_soil [Pa],s_soil [mm],tau_grid [Pa],s_grid [mm],a [-],peak_delay [mm]"
printf '%s\n1,40000,8,50000,12,1.25,4\n2,44000,8,60000,12,1.36,4\nmean of 2,1,1,1,1,1,1\nmean curves,1,1,1,1,1,1\n' "$h" > "$work/f/seeds.csv"
printf '%s\n1,42000,8,45000,12,1.07,4\n2,44000,8,55000,12,1.25,4\n3,99000,8,99000,12,1,4\nmean of 3,1,1,1,1,1,1\n' "$h" > "$work/s/seeds.csv"
sh "$src/examples/04-direct-shear/rate.sh" "$work/f" "$work/s" > /dev/null
[ "$(sed -n 2p "$csv")" = "1,40000,42000,+5.0,50000,45000,-10.0" ] || fail "packing 1"
[ "$(sed -n 3p "$csv")" = "2,44000,44000,+0.0,60000,55000,-8.3" ] || fail "packing 2"
[ "$(sed -n 4p "$csv")" = "mean of 2,42000,43000,+2.4,55000,50000,-9.1" ] || fail "means"
[ "$(wc -l < "$csv")" -eq 4 ] || fail "packing 3 compared"
refuses_missing "$src/examples/04-direct-shear/rate.sh"
echo "shear_rate: ok"
