#!/bin/sh
# stress.sh - run the numerical hard cases (inputs/hard/*.deck) and check them.
#
#   tests/stress/stress.sh [CASE ...]      (from the repository root; `make stress`)
#
# For every case, three runs of bin/softlevel at N, 2N, 4N cells (for decks with
# 16384 cells or more: N/4, N/2, N, to stay affordable), each checked for:
# exit 0 and "status": "ok" (no CVODE error), every output number finite (the
# width w_m excepted: it is NaN by contract when the profile has no crossing,
# e.g. a levelled film), liquid thickness h - delta > 0 everywhere, mass
# (volume_m2 in series.csv) conserved to 1e-12 relative at every output.
# Refinement: e1 = |coarse - restricted(2x finer)| and e2 the same one level up
# (max over outputs t > 0 and cells, in units of h2); the check is e2 < e1.
# The table shows, per case, the finest run's cells, wall time and steps, the
# worst mass error and smallest thickness over the three runs, e_N and e_2N.
# Extra checks: very_stiff agrees with reference/very_stiff_rigid.deck to
# 1e-4 h2 (softlevel compare); complete_levelling ends flat to 1e-6 h2;
# short_domain warns on stderr.  Prints one table row per case; exits 1 if
# any check failed.  Runs are sequential (the machine is shared); results
# are kept in $STRESS_DIR (default build/stress, or build/stress-$WALL_SHEAR).
#
#   WALL_SHEAR=off|linear|nonlinear tests/stress/stress.sh   (make stress WALL_SHEAR=...)
# runs every case with that [model] wall_shear (docs/model.md §13) put into
# its deck (any wall_shear line of the deck replaced).
#   CURVATURE=small_slope|full tests/stress/stress.sh   (make stress CURVATURE=...)
# likewise with that [model] curvature (docs/model.md §15); results in
# build/stress-curvature-$CURVATURE unless STRESS_DIR says.
set -u
BIN=${BIN:-bin}/softlevel
WALL_SHEAR=${WALL_SHEAR:-}
case $WALL_SHEAR in
''|off|linear|nonlinear) ;;
*) echo "stress: WALL_SHEAR must be off, linear or nonlinear (got '$WALL_SHEAR')" >&2; exit 2 ;;
esac
CURVATURE=${CURVATURE:-}
case $CURVATURE in
''|small_slope|full) ;;
*) echo "stress: CURVATURE must be small_slope or full (got '$CURVATURE')" >&2; exit 2 ;;
esac
OUT=${STRESS_DIR:-build/stress${WALL_SHEAR:+-$WALL_SHEAR}${CURVATURE:+-curvature-$CURVATURE}}
HERE=$(dirname "$0")
AWK="awk -f $HERE/check.awk"
[ -x "$BIN" ] || { echo "stress: $BIN not built" >&2; exit 2; }
mkdir -p "$OUT"

if [ $# -gt 0 ]; then cases="$*"; else
  cases=$(for f in inputs/hard/*.deck; do basename "$f" .deck; done)
fi

# h2 in m from the effective deck a run wrote
h2_of() { sed -n 's/^h2 *= *\([^ ]*\) m.*/\1/p' "$1/deck.ini"; }
num() { sed -n "s/.*\"$2\":[[:space:]]*\([-0-9.e+]*\).*/\1/p" "$1/summary.json" | head -1; }

# the deck on stdout, with [model] wall_shear = $WALL_SHEAR when that is set
with_shear() {
  if [ -z "$WALL_SHEAR" ]; then cat "$1"
  elif grep -q '^\[model\]' "$1"; then
    sed -e '/^wall_shear *=/d' -e "/^\[model\]/a wall_shear = $WALL_SHEAR" "$1"
  else
    cat "$1"; printf '[model]\nwall_shear = %s\n' "$WALL_SHEAR"
  fi
}

# the deck on stdin to stdout, with [model] curvature = $CURVATURE when that is set
with_curvature() {
  if [ -z "$CURVATURE" ]; then cat
  else
    t=$(cat)
    if printf '%s\n' "$t" | grep -q '^\[model\]'; then
      printf '%s\n' "$t" | sed -e '/^curvature *=/d' -e "/^\[model\]/a curvature = $CURVATURE"
    else
      printf '%s\n[model]\ncurvature = %s\n' "$t" "$CURVATURE"
    fi
  fi
}

fail_all=0
printf '%-20s %6s %8s %6s %10s %11s %10s %10s %6s  %s\n' case cells wall_s steps mass_err \
  min_thick_m e_N e_2N ratio verdict
for c in $cases; do
  deck=inputs/hard/$c.deck
  [ -f "$deck" ] || { echo "stress: no deck $deck" >&2; fail_all=1; continue; }
  n=$(sed -n 's/^cells *= *\([0-9]*\).*/\1/p' "$deck")
  if [ "$n" -ge 16384 ]; then levels="$((n / 4)) $((n / 2)) $n"; else levels="$n $((2 * n)) $((4 * n))"; fi
  why=""
  row_mass="" row_min=""
  prev=""
  errs=""
  for m in $levels; do
    d=$OUT/$c.$m
    with_shear "$deck" | with_curvature | sed "s/^cells *=.*/cells = $m/" > "$OUT/$c.$m.deck"
    rm -rf "$d"
    "$BIN" run "$OUT/$c.$m.deck" -o "$d" -q > "$d.stdout" 2> "$d.stderr"
    rc=$?
    [ $rc -eq 0 ] || why="$why exit=$rc@$m"
    [ -f "$d/summary.json" ] && grep -q '"status":[[:space:]]*"ok"' "$d/summary.json" ||
      why="$why status@$m"
    grep -qi 'cvode\|error' "$d.stderr" && why="$why cvode-msg@$m"
    [ -f "$d/profiles.csv" ] || { why="$why no-profiles@$m"; continue; }
    h2=$(h2_of "$d")
    set -- $($AWK -v mode=run -v h2="$h2" "$d/series.csv" "$d/profiles.csv")
    mass=$1 minth=$2 nonfin=$3 flat=$4
    [ "$nonfin" -eq 0 ] || why="$why nonfinite@$m"
    awk -v x="$minth" 'BEGIN { exit !(x > 0) }' || why="$why thickness@$m"
    awk -v x="$mass" 'BEGIN { exit !(x <= 1e-12) }' || why="$why mass@$m"
    if [ -n "$prev" ]; then
      set -- $($AWK -v mode=refine -v h2="$h2" "$prev/profiles.csv" "$d/profiles.csv")
      errs="$errs $1"
    fi
    prev=$d
    # the row shows the finest run's cells, wall time and steps (from its
    # summary.json), and the worst mass error and thinnest film of the three
    row_cells=$m row_wall=$(num "$d" wall_s) row_steps=$(num "$d" steps) row_flat=$flat
    row_mass=$(awk -v a="${row_mass:-0}" -v b="$mass" 'BEGIN { print (b > a ? b : a) }')
    row_min=$(awk -v a="${row_min:-}" -v b="$minth" 'BEGIN { print (a == "" || b < a ? b : a) }')
  done
  set -- $errs
  e1=${1:-nan} e2=${2:-nan}
  if awk -v a="$e1" -v b="$e2" 'BEGIN { exit !(b < a || (a == 0 && b == 0)) }'; then :; else why="$why refinement"; fi
  ratio=$(awk -v a="$e1" -v b="$e2" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "inf" }')
  case $c in
  very_stiff)
    r=$OUT/very_stiff_rigid
    rm -rf "$r"
    # t = 0 is left out: the sharp step has grid-scale pressure gamma h2/dx^2,
    # so even mu = 1 GPa deforms it by ~gamma/(mu dx) (4e-4 h2 at 2048 cells,
    # growing under refinement); the rigid limit is not uniform at t = 0.
    with_curvature < inputs/hard/reference/very_stiff_rigid.deck > "$r.deck"
    "$BIN" run "$r.deck" -o "$r" -q > /dev/null 2>&1
    "$BIN" compare "$OUT/$c.$n" "$r" --tol 1e-4 > "$OUT/$c.compare" 2>&1
    awk '!/^#/ && $1 > 0 { n++; if ($2 > 1e-4 || $6 > 1e-4) bad++ } END { exit !(n > 0 && !bad) }' \
      "$OUT/$c.compare" || why="$why rigid-limit"
    ;;
  complete_levelling)
    awk -v x="$row_flat" 'BEGIN { exit !(x <= 1e-6) }' || why="$why not-flat($row_flat)" ;;
  short_domain)
    grep -q '^warning:.*elastic ranges' "$OUT/$c.$n.stderr" || why="$why no-warning" ;;
  esac
  verdict=${why:-ok}
  # With the full curvature every deck here starts from a sharp step, whose
  # start converges to the continuum one (an undeformed layer) only as
  # 1/ln(1/dx) (docs/model.md §15, measured on thin_residual); a refinement
  # failure then says so, and still fails.
  case "$CURVATURE:$why" in
  full:*refinement*) verdict="$verdict (sharp step, full curvature: docs/model.md §15)" ;;
  esac
  [ -z "$why" ] || fail_all=1
  printf '%-20s %6s %8.2f %6s %10s %11s %10s %10s %6s  %s\n' "$c" "$row_cells" "$row_wall" \
    "$row_steps" "$row_mass" "$row_min" "$e1" "$e2" "$ratio" "$verdict"
done
if [ $fail_all -eq 0 ]; then echo "stress: all cases passed"; else echo "stress: FAILED (see $OUT)"; fi
exit $fail_all
