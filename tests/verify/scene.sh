#!/usr/bin/env bash
# scene.sh - `softlevel check`'s effect estimates (src/analysis/scene.c) against the
# effects measured by full runs of the deck's grid (run by `make verify`, and
# alone: bash tests/verify/scene.sh).
#
# For each scene below: `check --json`, then full runs with one term switched:
#   elasticity          run vs run substrate.type = rigid
#   drag                run drag = linear vs off
#   drag_nonlinear      run drag = nonlinear vs linear
#   mobility_nonlinear  run mobility = nonlinear vs linear
#   wall_shear          run wall_shear = linear vs off
#   domain              run vs run on the domain doubled (same dx, same cells)
#   grid                run vs run on 4x the cells (4 fine cells averaged)
# each the max over the output times t > 0 and the cells of |dh| / h2 (stokes
# is a linear solution in both: nothing to compare).  The ratio estimate /
# measured must lie in [1/2, 2] for every effect measured above FLOOR h2 (below
# it both are round-off and tolerance noise); smaller ones must be estimated
# below 2 FLOOR.
# Writes a markdown table to stdout (verify.sh appends it to verify.md).
# Exit 0 when every ratio passes, 1 otherwise.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
SL=${SOFTLEVEL:-$ROOT/bin/softlevel}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/sl_scene.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
DECK=$ROOT/inputs/paper_fig5.deck
FLOOR=1e-4
status=0

# name and --set list of each scene (on top of inputs/paper_fig5.deck)
SCENES=(
  "fig5|"
  "thick_on_thin_soft|film.h1=395nm film.h2=395nm substrate.s0=1.5um substrate.E=600kPa"
  "stiff|substrate.mu=1MPa"
  "rigid|substrate.type=rigid"
)

# maxdiff A B F OFF: max over t > 0 of |h_A(i) - mean h_B(OFF + F i .. + F - 1)| / h2,
# A with n cells, B with F n (+ 2 OFF) cells; h2 from A's summary.json.
maxdiff() {
  local h2
  h2=$(sed -n 's/.*"h2_m":[[:space:]]*\([0-9.eE+-]*\).*/\1/p' "$1/summary.json" | head -1)
  awk -F, -v f="$3" -v off="$4" -v h2="$h2" '
    FNR == 1 { file++; next }
    NF < 3 { next }
    file == 1 { if ($1 > 0) { key = $1 SUBSEP (na[$1]++); a[key] = $3 } next }
    file == 2 { if ($1 > 0) { j = nb[$1]++; i = int((j - off) / f);
                  if (j >= off && i < na[$1]) { s[$1 SUBSEP i] += $3 / f } } }
    END { m = 0; for (k in a) { if (!(k in s)) continue; d = a[k] - s[k]; if (d < 0) d = -d;
            if (d / h2 > m) m = d / h2 } printf "%.6g\n", m }' "$1/profiles.csv" "$2/profiles.csv"
}

run() { # run DIR SETS...
  local dir=$1
  shift
  local args=()
  for s in "$@"; do args+=(--set "$s"); done
  "$SL" run "$DECK" "${args[@]}" -o "$WORK/$dir" --force -q > /dev/null
}

est() { # est JSON EFFECT
  sed -n "/\"$2\":[[:space:]]*{/,/}/p" "$1" | sed -n 's/.*"max_h2":[[:space:]]*\([0-9.eE+-]*\|null\).*/\1/p' | head -1
}

echo "| scene | effect | estimate [h2] | measured [h2] | ratio | |"
echo "|---|---|---|---|---|---|"
for sc in "${SCENES[@]}"; do
  name=${sc%%|*}
  read -r -a sets <<< "${sc#*|}"
  args=()
  for s in "${sets[@]}"; do args+=(--set "$s"); done
  "$SL" check "$DECK" "${args[@]}" --json > "$WORK/$name.json"
  rigid=0
  for s in "${sets[@]}"; do [ "$s" = substrate.type=rigid ] && rigid=1; done
  run "$name.base" "${sets[@]}"
  declare -A meas=()
  if [ $rigid = 0 ]; then
    film=()
    for s in "${sets[@]}"; do [ "${s#substrate.}" = "$s" ] && film+=("$s"); done
    run "$name.rigid" "${film[@]}" substrate.type=rigid
    run "$name.dlin" "${sets[@]}" model.drag=linear
    run "$name.doff" "${sets[@]}" model.drag=off
    run "$name.ws" "${sets[@]}" model.wall_shear=linear
    meas[elasticity]=$(maxdiff "$WORK/$name.base" "$WORK/$name.rigid" 1 0)
    meas[drag]=$(maxdiff "$WORK/$name.dlin" "$WORK/$name.doff" 1 0)
    meas[drag_nonlinear]=$(maxdiff "$WORK/$name.base" "$WORK/$name.dlin" 1 0)
    meas[wall_shear]=$(maxdiff "$WORK/$name.ws" "$WORK/$name.base" 1 0)
  fi
  run "$name.mlin" "${sets[@]}" model.mobility=linear
  meas[mobility_nonlinear]=$(maxdiff "$WORK/$name.base" "$WORK/$name.mlin" 1 0)
  run "$name.wide" "${sets[@]}" "grid.xmin=-40 um" "grid.xmax=40 um" grid.cells=4096
  meas[domain]=$(maxdiff "$WORK/$name.base" "$WORK/$name.wide" 1 1024)
  run "$name.fine" "${sets[@]}" grid.cells=8192
  meas[grid]=$(maxdiff "$WORK/$name.base" "$WORK/$name.fine" 4 0)
  for eff in elasticity drag drag_nonlinear mobility_nonlinear wall_shear domain grid; do
    [ -n "${meas[$eff]:-}" ] || continue
    e=$(est "$WORK/$name.json" "$eff")
    verdict=$(awk -v e="$e" -v m="${meas[$eff]}" -v fl="$FLOOR" 'BEGIN {
      if (e == "null" || e == "") { print "-|FAIL (not estimated)"; exit }
      if (m < fl) { if (e < 2 * fl) print "-|ok (both below the floor)"; else print "-|FAIL (floor)"; exit }
      r = e / m; printf "%.3g|%s\n", r, (r >= 0.5 && r <= 2) ? "ok" : "FAIL" }')
    ef=$(awk -v e="$e" 'BEGIN { if (e == "" || e == "null") print "-"; else printf "%.3g", e }')
    printf '| %s | %s | %s | %.3g | %s | %s |\n' "$name" "$eff" "$ef" "${meas[$eff]}" \
      "${verdict%%|*}" "${verdict#*|}"
    case $verdict in *FAIL*) status=1 ;; esac
  done
  unset meas
done
exit $status
