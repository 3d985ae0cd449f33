# Sourced by the rate-check tests (shear_rate.sh, ballast_rate.sh): a work folder with f/ (the
# fast rate's seeds.csv) and s/ (the slow one's), and the refusal every rate script owes.
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
mkdir -p "$work/f" "$work/s"
csv=$work/s/rate.csv
fail() { echo "$name: $1"; cat "$csv" 2>/dev/null; exit 1; }

# refuses_missing SCRIPT: with f/seeds.csv gone, SCRIPT ends with one line naming it, a non-zero
# exit and no rate.csv.
refuses_missing() {
  rm -f "$work/f/seeds.csv" "$csv"
  if msg=$(sh "$1" "$work/f" "$work/s" 2>&1 >/dev/null); then fail "a missing seeds.csv passed"; fi
  [ ! -e "$csv" ] && [ ! -e "$csv.tmp" ] || fail "a rate.csv was written"
  echo "$msg" | grep -q "f/seeds.csv: missing" || fail "message: $msg"
  [ "$(echo "$msg" | wc -l)" -eq 1 ] || fail "more than one line: $msg"
}
