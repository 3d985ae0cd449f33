#!/usr/bin/env bash
# Prints, for every gridgen preset, the figures the foundation issue asks for: spheres, bonds
# per class, spheres per aperture, the mid-rib and junction sections from the bond discs against
# the nominal rectangle, and the axial stiffness per metre width against the nominal profile.
# Usage: bench/preset_report.sh [build-dir]
set -euo pipefail
BUILD=${1:-build}
G="$BUILD/gridgen/gridgen"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "| preset | spheres | bonds md/cmd/diag/cross/vertical/junction | apertures | spheres/aperture | family | mid area bonds/nominal (mm²) | mid I_in (mm⁴) | mid I_out (mm⁴) | junction area (mm²) | J bonds / nominal (kN/m) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for p in $("$G" --list-presets | awk '{print $1}'); do
  "$G" --preset "$p" -o "$tmp/$p.h5" 2>/dev/null > "$tmp/$p.txt"
  v() { awk -v k="$1" '$1==k {print $2}' "$tmp/$p.txt"; }
  first=1
  for f in MD CMD diagA; do
    [ -n "$(v section.$f.mid.area)" ] || continue
    if [ $first = 1 ]; then
      head="| $p | $(v spheres) | $(v bonds.md)/$(v bonds.cmd)/$(v bonds.diag)/$(v bonds.cross)/$(v bonds.vertical)/$(v bonds.junction) | $(v apertures) | $(printf %.0f "$(v spheres_per_aperture)")"
      first=0
    else head="| | | | |"; fi
    printf '%s | %s | %.2f / %.2f | %.1f / %.1f | %.2f / %.2f | %.2f / %.2f | %.0f / %.0f |\n' "$head" "$f" \
      "$(v section.$f.mid.area)" "$(v section.$f.mid.area_nominal)" \
      "$(v section.$f.mid.I_in_plane)" "$(v section.$f.mid.I_in_plane_nominal)" \
      "$(v section.$f.mid.I_out_of_plane)" "$(v section.$f.mid.I_out_of_plane_nominal)" \
      "$(v section.$f.junction.area)" "$(v section.$f.junction.area_nominal)" \
      "$(v stiffness.$f)" "$(v stiffness.$f.nominal)"
  done
done
