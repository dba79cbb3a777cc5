#!/usr/bin/env bash
# gen.sh - make paper: every run behind docs/paper.md, its figures and the document itself.
#
#   bash docs/paper/gen.sh [BIN]     (from the repository root; BIN default bin/softlevel)
#
# The decks and sweep files are inputs/paper/*. A sweep file there holds a family's own axes;
# this script makes the runs' sweep files from it (in $WORK/sweeps/) by appending single-valued
# keys, the way `--set` changes a deck: the family's thickness (and times) and its companions:
#   linearised  model.mobility = linear, model.drag = linear
#   rigid       the substrate.* lines removed, substrate.type = rigid (with the nonlinear and
#               the linear mobility: the rigid companion of a linearised run is linearised)
# and runs each with `softlevel sweep --jobs 2`, then `softlevel collect` (which fails when a run
# is not ok). docs/paper/rows.awk turns each run into rows of $WORK/all.csv, docs/paper/plots.sh
# draws the figures, docs/paper/assumptions.sh runs sec. 12's own pairs (each assumption relaxed
# alone; WORK/assume) and draws its two figures, docs/paper/write.sh writes docs/paper.md. Runs and tables stay in $WORK
# (build/paper, about 1 GB of profiles); only docs/paper.md and docs/paper/*.png are kept.
# PAPER_WORK=DIR puts the runs elsewhere; PAPER_REUSE=1 and PAPER_DRY=1: see below.
set -euo pipefail
SL=$(realpath "${1:-bin/softlevel}")
IN=$PWD/inputs/paper
DOC=docs/paper
WORK=${PAPER_WORK:-build/paper}
T0=$(date +%s.%N)
# PAPER_REUSE=1: keep $WORK's runs and rows, redo the figures and the document only.
# PAPER_REUSE=runs: keep the sweeps already run and collected, run the missing ones, redo the rows.
if [ "${PAPER_REUSE:-}" = 1 ] && [ -s "$WORK/all.csv" ]; then
  T1=$T0 T0=$(awk -v t="$T0" '{ printf "%.3f\n", t - $1 }' "$WORK/runs_s") nruns=$(awk -F, 'NR > 1 { r[$3 FS $2] = 1 } END { print length(r) }' "$WORK/all.csv")
else
[ "${PAPER_REUSE:-}" = runs ] || rm -rf "$WORK"
rm -rf "$WORK/sweeps" "$WORK/sweeps.list" "$WORK/rows"
mkdir -p "$WORK/sweeps"

# mk NAME TEMPLATE STRIP_ERE [LINE ...]: $WORK/sweeps/NAME.sweep from inputs/paper/TEMPLATE
mk() {
  local name=$1 tpl=$2 strip=$3 l
  shift 3
  {
    sed -e "s|^base *= *|base = $IN/|" "$IN/$tpl" | { if [ -n "$strip" ]; then grep -Ev "$strip"; else cat; fi; }
    for l in "$@"; do printf '%s\n' "$l"; done
    printf 'name = %s\n' "$name"
  } > "$WORK/sweeps/$name.sweep"
  echo "$name" >> "$WORK/sweeps.list"
}
LIN=("model.mobility = linear" "model.drag = linear")
RIG="^substrate\."

# Fig. 5
mk fig5 fig5.sweep ""
mk fig5_lin fig5.sweep "" "${LIN[@]}"
mk fig5_rig fig5.sweep "$RIG" "substrate.type = rigid"
mk fig5_riglin fig5.sweep "$RIG" "substrate.type = rigid" "${LIN[@]}"
# The Fig. 6 family and the Stokes comparison, h1 = h2 = 120 and 240 nm
for h in 120 240; do
  # outputs from gamma h0^3 t/eta = 1e-3 to 100 um^4 at eta = 2.5e6 Pa s (1e-2 to 1e3 at 2.5e5)
  read -r first last < <(awk -v h="$h" 'BEGIN { h0 = 1.5 * h * 1e-9; s = 2.5e6 / (0.03 * h0 ^ 3) * 1e-24
    printf "%.6g %.6g\n", 1e-3 * s, 100 * s }')
  H=("film.h1 = $h nm" "film.h2 = $h nm" "time.first = $first s" "time.last = $last s")
  mk "fig6_h$h" fig6.sweep "" "${H[@]}"
  mk "fig6_h${h}_lin" fig6.sweep "" "${H[@]}" "${LIN[@]}"
  mk "fig6_h${h}_rig" fig6.sweep "$RIG" "${H[@]}" "substrate.type = rigid"
  mk "fig6_h${h}_riglin" fig6.sweep "$RIG" "${H[@]}" "substrate.type = rigid" "${LIN[@]}"
  mk "stokes_h$h" stokes.sweep "" "${H[@]}"
  mk "stokes_h${h}_ws" stokes.sweep "^model\.liquid" "${H[@]}" "model.liquid = lubrication" "model.wall_shear = linear"
  mk "stokes_h${h}_rig" stokes.sweep "$RIG" "${H[@]}" "substrate.type = rigid"
done
# The experiments: outputs from gamma h0^3 t/eta = 0.01 to 1e4 um^4 (eta and gamma of exp.deck)
for h in 200 395; do
  read -r first last < <(awk -v h="$h" 'BEGIN { h0 = 1.5 * h * 1e-9; s = 2.5e6 / (0.03 * h0 ^ 3) * 1e-24
    printf "%.6g %.6g\n", 0.01 * s, 1e4 * s }')
  H=("film.h1 = $h nm" "film.h2 = $h nm" "time.first = $first s" "time.last = $last s")
  mk "exp_h$h" exp.sweep "" "${H[@]}"
  mk "exp_h${h}_lin" exp.sweep "" "${H[@]}" "${LIN[@]}"
  mk "exp_h${h}_ws" exp.sweep "" "${H[@]}" "model.wall_shear = linear"
  mk "exp_h${h}_rig" exp.sweep "$RIG" "${H[@]}" "substrate.type = rigid"
  mk "exp_h${h}_riglin" exp.sweep "$RIG" "${H[@]}" "substrate.type = rigid" "${LIN[@]}"
done
# The nonlinear study: h2/h0 = 0.1, 0.25, 0.5, 2/3, 1, 1.5 at h0 = 180 nm
for r in 0.1 0.25 0.5 0.666667 1 1.5; do
  read -r h1 h2 < <(awk -v r="$r" 'BEGIN { h0 = 180; if (r == 0.666667) { print 120, 120; exit }
    printf "%.6g %.6g\n", h0 * (1 - r / 2), h0 * r }')
  H=("film.h1 = $h1 nm" "film.h2 = $h2 nm")
  mk "nl_r$r" nonlinear.sweep "" "${H[@]}"
  mk "nl_r${r}_rig" nonlinear.sweep "^substrate\.|^model\.drag" "${H[@]}" "substrate.type = rigid"
done

# The step's width (sec. 2 of docs/paper.md): Fig. 5 from a tanh step, h1 + (h2/2)(1 + tanh(x/width)),
# with its rigid companions; outputs 16 a decade (the 25 nm time without the sampling's error)
DENSE="time.count = 81"
SMOOTH=("initial.shape = smooth_step" "initial.width = 50 nm, 100 nm, 200 nm, 500 nm")
mk step fig5.sweep "" "${SMOOTH[@]}" "$DENSE"
mk step_rig fig5.sweep "$RIG" "substrate.type = rigid" "${SMOOTH[@]}" "$DENSE"
# Convergence (sec. 3): Fig. 5 with outputs 16 a decade on its grid (2048 cells) and on 4096 and
# 8192 (the sharp step's member of the step study is the first, its rigid companion the second
# line); the Fig. 6 family at h0 = 180 nm, eta = 2.5e6 Pa s on 8192 cells; the experiments' sets
# with outputs 8 a decade on their grid (4096 cells) and on 8192.
mk conv_f5c2048 fig5.sweep "" "$DENSE"
mk conv_f5c2048_rig fig5.sweep "$RIG" "substrate.type = rigid" "$DENSE"
mk conv_f5c4096 fig5.sweep "" "$DENSE" "grid.cells = 4096"
mk conv_f5c8192 fig5.sweep "" "$DENSE" "grid.cells = 8192"
read -r first last < <(awk 'BEGIN { h0 = 180e-9; s = 2.5e6 / (0.03 * h0 ^ 3) * 1e-24; printf "%.6g %.6g\n", 1e-3 * s, 100 * s }')
H=("film.h1 = 120 nm" "film.h2 = 120 nm" "time.first = $first s" "time.last = $last s" "film.eta = 2.5e6 Pa s" "grid.cells = 8192")
mk conv6_c8192 fig6.sweep "^film\.eta" "${H[@]}"
mk conv6_c8192_rig fig6.sweep "$RIG|^film\.eta" "${H[@]}" "substrate.type = rigid"
for h in 200 395; do
  read -r first last < <(awk -v h="$h" 'BEGIN { h0 = 1.5 * h * 1e-9; s = 2.5e6 / (0.03 * h0 ^ 3) * 1e-24
    printf "%.6g %.6g\n", 0.01 * s, 1e4 * s }')
  H=("film.h1 = $h nm" "film.h2 = $h nm" "time.first = $first s" "time.last = $last s" "time.count = 49")
  mk "convx_h${h}_c4096" exp.sweep "" "${H[@]}"
  mk "convx_h${h}_c8192" exp.sweep "" "${H[@]}" "grid.cells = 8192"
done
# The uncertainty of secs. 7 and 9: the Stokes comparison on 8192 cells (the solution's points
# twice as dense: the width's crossings) and on +-80 um with 8192 cells (the same points, twice the
# quadrature nodes where their spacing is set by the domain, sl_linear.h); the nonlinear study on
# 4096 cells with outputs 16 a decade (every page output among them)
for h in 120 240; do
  read -r first last < <(awk -v h="$h" 'BEGIN { h0 = 1.5 * h * 1e-9; s = 2.5e6 / (0.03 * h0 ^ 3) * 1e-24
    printf "%.6g %.6g\n", 1e-3 * s, 100 * s }')
  H=("film.h1 = $h nm" "film.h2 = $h nm" "time.first = $first s" "time.last = $last s")
  for g in c8192 q2; do
    G=("grid.cells = 8192")
    [ "$g" = q2 ] && G+=("grid.xmin = -80 um" "grid.xmax = 80 um")
    mk "convs_h${h}_$g" stokes.sweep "" "${H[@]}" "${G[@]}"
    mk "convs_h${h}_${g}_ws" stokes.sweep "^model\.liquid" "${H[@]}" "${G[@]}" "model.liquid = lubrication" "model.wall_shear = linear"
    mk "convs_h${h}_${g}_rig" stokes.sweep "$RIG" "${H[@]}" "${G[@]}" "substrate.type = rigid"
  done
done
for r in 0.1 0.25 0.5 0.666667 1 1.5; do
  read -r h1 h2 < <(awk -v r="$r" 'BEGIN { h0 = 180; if (r == 0.666667) { print 120, 120; exit }
    printf "%.6g %.6g\n", h0 * (1 - r / 2), h0 * r }')
  H=("film.h1 = $h1 nm" "film.h2 = $h2 nm" "grid.cells = 4096" "$DENSE")
  mk "convnl_r$r" nonlinear.sweep "" "${H[@]}"
  mk "convnl_r${r}_rig" nonlinear.sweep "^substrate\.|^model\.drag" "${H[@]}" "substrate.type = rigid"
done

# PAPER_DRY=1: check every sweep (softlevel sweep --dry-run: each combination loaded as a deck
# would be) and stop; what the test suite does (tests/test_paper.c).
if [ "${PAPER_DRY:-}" = 1 ]; then
  while read -r s; do
    "$SL" sweep "$WORK/sweeps/$s.sweep" -o "$WORK/$s" --dry-run > "$WORK/$s.dry" 2>&1 ||
      { echo "paper: sweep $s: bad" >&2; cat "$WORK/$s.dry" >&2; exit 1; }
  done < "$WORK/sweeps.list"
  echo "paper: $(wc -l < "$WORK/sweeps.list") sweeps, $(cat "$WORK"/*.dry | grep -c '^  [0-9]') runs (dry run)" >&2
  exit 0
fi
# Run every sweep on both cores; collect fails (exit 1) when a run is not ok.
while read -r s; do
  [ "${PAPER_REUSE:-}" = runs ] && [ -e "$WORK/$s.ok" ] && continue
  rm -rf "${WORK:?}/$s"
  "$SL" sweep "$WORK/sweeps/$s.sweep" -o "$WORK/$s" --jobs 2 > "$WORK/$s.log" 2>&1 ||
    { echo "paper: sweep $s failed, see $WORK/$s.log" >&2; cat "$WORK/$s.log" >&2; exit 1; }
  "$SL" collect "$WORK/$s" >> "$WORK/$s.log" 2>&1 ||
    { echo "paper: collect $s: some run is not ok, see $WORK/$s.log" >&2; exit 1; }
  touch "$WORK/$s.ok"
done < "$WORK/sweeps.list"
# The profile panels: Fig. 5 at the paper's output times, nonlinear, linearised, rigid.
OUTS='time.outputs=1 s, 10 s, 100 s, 1000 s, 1e4 s, 1e5 s'
"$SL" run "$IN/fig5.deck" --set "$OUTS" -o "$WORK/prof/fig5" --force -q
"$SL" run "$IN/fig5.deck" --set "$OUTS" --set model.mobility=linear --set model.drag=linear \
  -o "$WORK/prof/fig5_linearised" --force -q
"$SL" run "$IN/fig5.deck" --set "$OUTS" --set substrate.type=rigid -o "$WORK/prof/fig5_rigid" --force -q 2> /dev/null
T1=$(date +%s.%N)
awk -v a="$T0" -v b="$T1" 'BEGIN { printf "%.3f\n", b - a }' > "$WORK/runs_s"    # for PAPER_REUSE=1

# Rows: every run, with its rigid companion (same film, mobility, liquid, grid and times; the
# grid's scheme may differ: a wall-shear run is order 2, its rigid companion order 4).
sig() { awk '/^\[/ { s = $0 } (s ~ /film|grid|time|initial/ || /^(mobility|liquid) /) && !/^(order|initial_layer) / { print s, $0 }' "$1" | md5sum | cut -c1-32; }
declare -A RIGID
while read -r s; do
  for d in "$WORK/$s"/runs/*/; do
    grep -q '^type *= *rigid' "$d/deck.ini" && RIGID[$(sig "$d/deck.ini")]=$d
  done
done < "$WORK/sweeps.list"
mkdir -p "$WORK/rows"
n=0
while read -r s; do
  for d in "$WORK/$s"/runs/*/; do
    rig=-
    grep -q '^type *= *rigid' "$d/deck.ini" || rig=${RIGID[$(sig "$d/deck.ini")]:--}
    n=$((n + 1))
    printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$d" "$rig" "${s%%_*}" "$s" "$(basename "$d")" "$(printf %05d $n)"
  done
done < "$WORK/sweeps.list" > "$WORK/rows.jobs"
# on both cores; a rig of - is none
parallel --jobs 2 --colsep '\t' --halt now,fail=1 \
  "awk -v dir={1} -v rig={2} -v set={3} -v variant={4} -v run={5} -f $DOC/rows.awk {1}/deck.ini > $WORK/rows/{6}.csv" \
  < "$WORK/rows.jobs"
{ awk -v header=1 -f "$DOC/rows.awk" /dev/null; cat "$WORK"/rows/*.csv; } > "$WORK/all.csv"
T2=$(date +%s.%N)
nruns=$(awk -F, 'NR > 1 { r[$3 FS $2] = 1 } END { print length(r) }' "$WORK/all.csv")
echo "paper: $nruns runs in $(awk -v a="$T0" -v b="$T1" 'BEGIN { printf "%.0f", b - a }') s, rows in $(awk -v a="$T1" -v b="$T2" 'BEGIN { printf "%.0f", b - a }') s" >&2
fi

bash "$DOC/plots.sh" "$SL" "$WORK"
# sec. 12, the paper's other assumptions: its own runs (WORK/assume), rows and two figures
bash "$DOC/assumptions.sh" run "$SL" "$WORK"
T3=$(date +%s.%N)
WALL=$(awk -v a="$T0" -v b="$T3" 'BEGIN { printf "%.0f", b - a }')
# the whole target's time of the full run, for PAPER_REUSE=1's page
if [ "${PAPER_REUSE:-}" = 1 ] && [ -s "$WORK/wall_s" ]; then WALL=$(cat "$WORK/wall_s"); else echo "$WALL" > "$WORK/wall_s"; fi
RUNS_S=$(awk -v a="$T0" -v b="$T1" 'BEGIN { printf "%.0f", b - a }')
REDRAWN=$([ "${PAPER_REUSE:-}" = 1 ] && echo 1 || true) WALL=$WALL RUNS_S=$RUNS_S NRUNS=$nruns bash "$DOC/write.sh" "$WORK" > docs/paper.md.tmp
mv docs/paper.md.tmp docs/paper.md
echo "paper: wrote docs/paper.md and $DOC/*.png in $WALL s" >&2
