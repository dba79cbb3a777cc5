#!/usr/bin/env bash
# verify.sh - verification of softlevel against the paper's linear Fourier
# solutions (run by `make verify`; not part of `make test`).
#
#   1. elastic, linearised model (mobility = drag = linear) against
#      `softlevel linear`: grid convergence, observed order (must be in
#      [1.7, 2.3] in the resolved range);
#   2. the same on a rigid substrate;
#   3. the nonlinear model against the linearised one as h2/h0 -> 0 (h1 fixed):
#      max difference / h2 must fall like (h2/h0)^1 (slope in [0.8, 1.2]);
#   4. the Stokes-elastic linear solution against the lubrication-elastic one
#      as h0 -> 0 at fixed s0, mu and gamma h0^3 t/eta (reported, not checked);
#   5. [model] wall_shear = linear: the linearised run against `softlevel
#      linear` (order in [1.7, 2.3]), and the soft-minus-rigid width change
#      against Stokes (within 1 %; docs/model.md §13);
#   6. `softlevel check`'s effect estimates against full runs (scene.sh:
#      each within a factor of 2, on four scenes);
#   7. the fourth-order scheme: linearised against `softlevel linear`, the
#      nonlinear default deck against a finer run of itself;
#   8. the wall shear at order 4: the default deck with wall_shear = linear,
#      nonlinear against the same deck on 8x the cells at rtol 1e-10 (max |dh|
#      <= WS4_TOL over the outputs t > 0; docs/model.md §13).
#
# Writes output/verify/: verify.md (tables, orders, slopes, commands), the
# filled decks (decks/), the compare --csv tables (csv/), gnuplot data and
# PNG plots.  The runs themselves go to a temporary directory that is removed
# at the end.  Exit status 0 when every check passes, 1 otherwise.
#
# Environment: SOFTLEVEL (the binary, default bin/softlevel), VERIFY_OUT
# (default output/verify), TMPDIR.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
HERE=$ROOT/tests/verify
SL=${SOFTLEVEL:-$ROOT/bin/softlevel}
OUT=${VERIFY_OUT:-$ROOT/output/verify}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/sl_verify.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
[ -x "$SL" ] || { echo "verify: $SL not built (make)" >&2; exit 1; }
command -v gnuplot >/dev/null || { echo "verify: gnuplot not found (make deps)" >&2; exit 1; }
rm -rf "$OUT/decks" "$OUT/csv" "$OUT/verify.md"
mkdir -p "$OUT/decks" "$OUT/csv"
MD=$OUT/verify.md.tmp
: > "$MD"
status=0
t_start=$SECONDS

# The study settings.  Output times 10 s .. 1e5 s (t = 0 is written by every
# run but left out of the studies: the sharp step makes it first order).
OUTPUTS="10 s, 100 s, 1000 s, 1e4 s, 1e5 s"
RTOL=1e-10           # time error well below the spatial error
HALF_WIDE="40 um"    # +-40 um: end floor far below the finest grid's error
CELLS_WIDE="512 1024 2048 4096 8192"   # dx 156 .. 9.8 nm, = 256 .. 4096 on +-20 um
NMIN_WIDE=1024       # resolved range: pairs whose coarse grid has >= 1024 cells (dx <= 78 nm)
CELLS_FIG5="256 512 1024 2048 4096"    # the Fig. 5 domain, +-20 um (informative: end floor)
ORDER_LO=1.7 ORDER_HI=2.3
ORDER4_LO=3.6 ORDER4_HI=4.4 # the fourth-order scheme, linearised
ORDER4_NL_LO=3.5            # the fourth-order scheme, nonlinear, with the initial layer
ORDER4_FLOOR=1e-7           # h2: below, the references' own level (section 7)
SLOPE_LO=0.8 SLOPE_HI=1.2
# Stokes study: base times (s, at h0 = 180 nm), scaled by (180 nm/h0)^3; the
# last three reach the long-wave regime (width w = 2 .. 5 um, more than s0).
STOKES_BASE="10 100 1000 1e4 1e5 1e6 1e7 1e8"

# deck TEMPLATE OUT KEY=VALUE...: fill @KEY@ placeholders of tests/verify/decks/TEMPLATE.
deck() {
  local tpl=$1 out=$2 kv args=()
  shift 2
  for kv in "$@"; do args+=(-e "s|@${kv%%=*}@|${kv#*=}|g"); done
  args+=(-e "s|@ORDER@|2|g") # the second-order studies unless ORDER= was given
  sed "${args[@]}" "$HERE/decks/$tpl" > "$out"
  if grep -q '@[A-Z0-9_]*@' "$out"; then
    echo "verify: unfilled placeholder in $out" >&2
    exit 1
  fi
}

# solve run|linear DECK DIR
solve() {
  if ! "$SL" "$1" "$2" -o "$3" --force -q > "$3.log" 2>&1; then
    echo "verify: softlevel $1 $2 failed:" >&2
    cat "$3.log" >&2
    exit 1
  fi
}

# compare_csv A B PREFIX: the compare --csv rows of A against B, PREFIX in front.
compare_csv() {
  local rc=0
  "$SL" compare "$1" "$2" --csv --tol 1e300 > "$WORK/cmp.csv" || rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "verify: softlevel compare $1 $2 failed ($rc)" >&2
    exit 1
  fi
  tail -n +2 "$WORK/cmp.csv" | sed "s/^/$3,/"
}

HEAD_CSV="t_s,max_dh_h2,rms_dh_h2,max_ddelta_h2,rms_ddelta_h2"

# conv NAME TEMPLATE HALF "CELLS..." [WALL_SHEAR]: linearised run against linear per grid
# (WALL_SHEAR: a [model] wall_shear put into the deck, docs/model.md §13).
conv() {
  local name=$1 tpl=$2 half=$3 n d
  echo "cells,$HEAD_CSV" > "$OUT/csv/$name.csv"
  for n in $4; do
    d=$OUT/decks/$name-$n.deck
    deck "$tpl" "$d" H1="120 nm" H2="120 nm" MOBILITY=linear DRAG=linear LIQUID=lubrication \
      HALF="$half" CELLS="$n" OUTPUTS="$OUTPUTS" RTOL="$RTOL" ORDER="${CONV_ORDER:-2}"
    if [ -n "${5:-}" ]; then sed -i "/^liquid/a wall_shear = $5" "$d"; fi
    solve run "$d" "$WORK/$name-$n-run"
    solve linear "$d" "$WORK/$name-$n-lin"
    compare_csv "$WORK/$name-$n-run" "$WORK/$name-$n-lin" "$n" >> "$OUT/csv/$name.csv"
  done
}

# order_table NAME TITLE LEN_UM NMIN [check [LO HI]]: markdown from order.awk; checks when
# asked, against [ORDER_LO, ORDER_HI] or [LO, HI]; FLOOR=e: per-time orders whose finer error
# is below e are shown (marked *) but not checked.
order_table() {
  local rc=0 lo=-1e300 hi=1e300
  if [ "${5:-}" = check ]; then lo=${6:-$ORDER_LO} hi=${7:-$ORDER_HI}; fi
  tail -n +2 "$OUT/csv/$1.csv" |
    awk -v title="$2" -v len_um="$3" -v nmin="$4" -v lo="$lo" -v hi="$hi" -v efloor="${FLOOR:-0}" \
      -v dat="$OUT/$1.dat" -f "$HERE/order.awk" >> "$MD" || rc=$?
  [ "$rc" -eq 0 ] || status=1
}

cat >> "$MD" <<EOM
# softlevel verification against the linear Fourier solutions

Produced by \`make verify\` (tests/verify/verify.sh) with $("$SL" --version) at commit
$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)$(git -C "$ROOT" diff --quiet HEAD 2>/dev/null || echo " (with uncommitted changes)").
Errors are in units of h2 (each deck's own h2), max over the cells and over the output times
10 s, 100 s, 1e3 s, 1e4 s, 1e5 s unless a table is per time; "|dh|" is the surface height h,
"|d delta|" the solid displacement delta. The filled decks are in \`decks/\`, the raw
\`softlevel compare --csv\` tables in \`csv/\`. To reproduce one row, e.g.

    bin/softlevel run    output/verify/decks/elastic-2048.deck -o /tmp/a --force -q
    bin/softlevel linear output/verify/decks/elastic-2048.deck -o /tmp/b --force -q
    bin/softlevel compare /tmp/a /tmp/b --csv

Common settings: Fig. 5 film (h1 = h2 = 120 nm, gamma = 30 mN/m, eta = 2.5e6 Pa s; mu = 25 kPa,
s0 = 2 um when elastic), rtol = $RTOL, atol = 1e-6 nm. The time t = 0 (the sharp step, whose
surface on an elastic layer has a log-singular slope) converges at first order only and is left
out; it is in the csv files.

EOM

# ---- 1. elastic -------------------------------------------------------------
echo "verify: 1/5 elastic, linearised run vs linear" >&2
conv elastic elastic.deck.in "$HALF_WIDE" "$CELLS_WIDE"
conv elastic-fig5domain elastic.deck.in "20 um" "$CELLS_FIG5"
cat >> "$MD" <<EOM
## 1. Elastic substrate: linearised run against \`softlevel linear\`

\`[model] mobility = linear, drag = linear\`, domain +-40 um (the cell sizes of 256 .. 4096
cells on the Fig. 5 domain +-20 um). Orders of pairs whose coarse grid has >= $NMIN_WIDE cells
are checked to lie in [$ORDER_LO, $ORDER_HI].

EOM
order_table elastic "elastic +-40 um" 80 "$NMIN_WIDE" check
cat >> "$MD" <<EOM

For comparison, the Fig. 5 domain itself (+-20 um, 256 .. 4096 cells; not checked): at late times
the error stops at the domain-end floor of about 1.5e-5 h2 (docs/model.md §4, §9).

EOM
order_table elastic-fig5domain "elastic +-20 um" 40 1e300

# ---- 2. rigid ---------------------------------------------------------------
echo "verify: 2/5 rigid, linearised run vs linear" >&2
conv rigid rigid.deck.in "$HALF_WIDE" "$CELLS_WIDE"
cat >> "$MD" <<EOM

## 2. Rigid substrate: linearised run against \`softlevel linear\` (h = h1 + h2 F(U))

\`[substrate] type = rigid\`, \`mobility = linear\`, same grids and checks as in 1. (On +-20 um the
rigid solution also has a floor, 2.5e-6 h2 at 1e5 s: F(U) - 1 is still 9e-6 at U = 15.)

EOM
order_table rigid "rigid +-40 um" 80 "$NMIN_WIDE" check

# ---- 3. nonlinear -> linear as h2/h0 -> 0 ------------------------------------
echo "verify: 3/5 nonlinear vs linearised as h2/h0 -> 0" >&2
echo "h2_over_h0,$HEAD_CSV" > "$OUT/csv/nonlinear.csv"
echo "h2_over_h0,$HEAD_CSV" > "$OUT/csv/nonlinear-vs-fourier.csv"
for h2 in 120 60 30 15 7.5; do
  r=$(awk -v h2="$h2" 'BEGIN { printf "%.10g", h2 / (120 + h2 / 2) }')
  for m in nonlinear linear; do
    d=$OUT/decks/nonlinear-h2_${h2}nm-$m.deck
    deck elastic.deck.in "$d" H1="120 nm" H2="$h2 nm" MOBILITY=$m DRAG=$m LIQUID=lubrication \
      HALF="20 um" CELLS=2048 OUTPUTS="$OUTPUTS" RTOL="$RTOL"
    solve run "$d" "$WORK/nl-$h2-$m"
  done
  solve linear "$d" "$WORK/nl-$h2-fourier"
  compare_csv "$WORK/nl-$h2-nonlinear" "$WORK/nl-$h2-linear" "$r" >> "$OUT/csv/nonlinear.csv"
  compare_csv "$WORK/nl-$h2-nonlinear" "$WORK/nl-$h2-fourier" "$r" >> "$OUT/csv/nonlinear-vs-fourier.csv"
done
cat >> "$MD" <<EOM

## 3. Nonlinear model against the linear one as h2/h0 -> 0

h1 = 120 nm fixed, h2 = 120, 60, 30, 15, 7.5 nm, Fig. 5 domain +-20 um with 2048 cells. The
nonlinear run (mobility and drag nonlinear) against the linearised run on the same grid (so that
the discretisation error, the same in both, cancels); the slope is checked to lie in
[$SLOPE_LO, $SLOPE_HI].

EOM
rc=0
tail -n +2 "$OUT/csv/nonlinear.csv" |
  awk -v title="nonlinear vs linearised" -v pname="h2/h0" -v lo="$SLOPE_LO" -v hi="$SLOPE_HI" \
    -v dat="$OUT/nonlinear.dat" -f "$HERE/slope.awk" >> "$MD" || rc=$?
[ "$rc" -eq 0 ] || status=1
cat >> "$MD" <<EOM

The same nonlinear runs against \`softlevel linear\` (includes the discretisation error of 2048
cells, about 8e-4 h2 at 10 s, which flattens the curve at small h2/h0; not checked):

EOM
tail -n +2 "$OUT/csv/nonlinear-vs-fourier.csv" |
  awk -v pname="h2/h0" -v dat="$OUT/nonlinear-fourier.dat" -f "$HERE/slope.awk" >> "$MD"

# ---- 4. Stokes -> lubrication as h0 -> 0 ------------------------------------
echo "verify: 4/5 Stokes-elastic vs lubrication-elastic linear solutions as h0 -> 0" >&2
echo "h0_nm,$HEAD_CSV" > "$OUT/csv/stokes.csv"
for h0 in 180 90 45 22.5 11.25; do
  h=$(awk -v h0="$h0" 'BEGIN { printf "%.10g", h0 / 1.5 }')
  outs=$(awk -v h0="$h0" -v base="$STOKES_BASE" 'BEGIN { f = (180 / h0) ^ 3; n = split(base, b, " ")
    for (i = 1; i <= n; i++) printf "%s%.10g s", (i > 1 ? ", " : ""), b[i] * f }')
  for liq in stokes lubrication; do
    d=$OUT/decks/stokes-h0_${h0}nm-$liq.deck
    deck elastic.deck.in "$d" H1="$h nm" H2="$h nm" MOBILITY=linear DRAG=linear LIQUID=$liq \
      HALF="20 um" CELLS=2048 OUTPUTS="$outs" RTOL="$RTOL"
    solve linear "$d" "$WORK/st-$h0-$liq"
  done
  compare_csv "$WORK/st-$h0-stokes" "$WORK/st-$h0-lubrication" "$h0" >> "$OUT/csv/stokes.csv"
done
cat >> "$MD" <<EOM

## 4. Stokes-elastic linear solution against the lubrication-elastic one as h0 -> 0

\`[model] liquid = stokes\` against \`liquid = lubrication\`, both by \`softlevel linear\` (2048
points on +-20 um), h1 = h2 = h0/1.5, h0 = 180 .. 11.25 nm, s0 = 2 um and mu = 25 kPa fixed,
output times ($STOKES_BASE) s times (180 nm/h0)^3, i.e. at fixed rescaled times
gamma h0^3 t/eta (the column headings). Reported, not checked. Max over x of
max(|dh|, |d delta|)/h2 per rescaled time, and the slope of log(diff) against log(h0):

EOM
tail -n +2 "$OUT/csv/stokes.csv" |
  awk -v g_over_eta="$(awk 'BEGIN { print 0.03 / 2.5e6 }')" -v dat="$OUT/stokes.dat" \
    -f "$HERE/stokes.awk" >> "$MD"
cat >> "$MD" <<EOM

Reading: the two models differ at first order in h0 only through the wall-shear term
lambda h0 (i k_s~) (docs/model.md §5 and §11: long-wave elastic term s0^3/3 + h0 s0^2 + h0^2 s0,
i.e. s0^2 (s0/3 + h0) at first order in h0, against the paper's s0^2 (s0/3 + h0/2)), and i k_s~ is exponentially small for lambda s0 >> 1. At the two
earliest rescaled times (w = 0.18 and 0.24 um, lambda s0 ~ 10) that term is negligible and the
difference is the O((lambda h0)^2) remainder: local slope 2 at the smallest h0. From 0.7 um^4 on
(w >= 0.5 um) the local slope of the two smallest h0 is 1.00 .. 1.06: first order in h0, as
expected. The least-squares slopes over all h0 include h0 = 180 and 90 nm, where lambda h0 is not
small at the early times and the late-time difference has not reached its asymptote.
EOM

# ---- 5. wall shear -----------------------------------------------------------
echo "verify: 5/5 wall shear: linearised run vs linear, and against Stokes" >&2
conv wallshear elastic.deck.in "$HALF_WIDE" "1024 2048 4096" linear
cat >> "$MD" <<EOM

## 5. Wall shear (docs/model.md §11, §13)

### 5a. Linearised run with \`wall_shear = linear\` against \`softlevel linear\` (same setting)

As in 1 (+-40 um), on 1024, 2048, 4096 cells; the orders are checked to lie in
[$ORDER_LO, $ORDER_HI].

EOM
order_table wallshear "wall_shear = linear, +-40 um" 80 1024 check
# 5b. soft-minus-rigid width change, Stokes against lubrication without and with the shear, for
# the experiments' layer (s0 = 1.5 um, E = 600 kPa) and h1 = h2 = 100, 200, 395 nm, at
# gamma h0^3 t/eta = 1e4 um^4 (8192 points on +-20 um, `softlevel linear`).
ws_deck() { # H2_NM LIQUID TYPE WALL_SHEAR OUT
  local t
  t=$(awk -v h="$1" 'BEGIN { h0 = 1.5 * h * 1e-9; printf "%.10g", 1e-20 * 2.5e6 / (0.03 * h0 ^ 3) }')
  {
    printf '[film]\nh1 = %s nm\nh2 = %s nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n' "$1" "$1"
    if [ "$3" = elastic ]; then printf '[substrate]\ntype = elastic\nE = 600 kPa\ns0 = 1.5 um\n'
    else printf '[substrate]\ntype = rigid\n'; fi
    printf '[model]\nliquid = %s\nwall_shear = %s\n' "$2" "$4"
    printf '[grid]\nxmin = -20 um\nxmax = 20 um\ncells = 8192\norder = 2\n[time]\noutputs = %s s\n' "$t"
  } > "$5"
}
width_of() { tail -n 1 "$1/series.csv" | cut -d, -f2; }
cat >> "$MD" <<EOM

### 5b. Soft-minus-rigid width change: Stokes against lubrication, without and with the shear

\`softlevel linear\`, h1 = h2, s0 = 1.5 um, E = 600 kPa, +-20 um, 8192 points, at
gamma h0^3 t/eta = 1e4 um^4; dw = w(elastic) - w(rigid) of each liquid model, as a ratio to the
shear-free lubrication dw. Checked: with the shear the ratio matches Stokes to 1 %, without it
does not (the paper's kernels miss the shear, §11).

| h2 (nm) | h0/s0 | Stokes | lubrication + wall shear | Stokes / (lubrication + shear) - 1 |
|---:|---:|---:|---:|---:|
EOM
for h2 in 100 200 395; do
  for c in "lubrication elastic off" "lubrication elastic linear" "lubrication rigid off" \
           "stokes elastic off" "stokes rigid off"; do
    set -- $c
    d=$OUT/decks/wallshear-w-${h2}nm-$1-$2-$3.deck
    ws_deck "$h2" "$1" "$2" "$3" "$d"
    solve linear "$d" "$WORK/ws-$h2-$1-$2-$3"
  done
  row=$(awk -v h2="$h2" -v lo="$(width_of "$WORK/ws-$h2-lubrication-elastic-off")" \
    -v lw="$(width_of "$WORK/ws-$h2-lubrication-elastic-linear")" \
    -v lr="$(width_of "$WORK/ws-$h2-lubrication-rigid-off")" \
    -v so="$(width_of "$WORK/ws-$h2-stokes-elastic-off")" \
    -v sr="$(width_of "$WORK/ws-$h2-stokes-rigid-off")" 'BEGIN {
      s = (so - sr) / (lo - lr); w = (lw - lr) / (lo - lr)
      printf "| %s | %.3f | %.4f | %.4f | %.2e |", h2, 1.5 * h2 / 1500, s, w, s / w - 1
      bad = (s / w - 1 > 0.01 || s / w - 1 < -0.01 || s - 1 < 0.1); exit bad }') || status=1
  echo "$row" >> "$MD"
done

# ---- plots -------------------------------------------------------------------
cd "$OUT"
TW=$(echo "$OUTPUTS" | sed 's/ s//g; s/,//g')
cat > "$WORK/plots.gp" <<'EOG'
set terminal pngcairo size 900,650 font "sans,11"
set logscale xy
set format y "10^{%L}"
set format x "%g"
set grid
set key bottom left opaque box
set ylabel "max over x of max(|dh|, |d delta|) / h2"
nt = words(TW)
do for [s in "elastic rigid"] {
  set output s.".png"
  set title s." substrate: linearised run vs linear Fourier solution, +-40 um"
  set xlabel "cells on the +-40 um domain (the Fig. 5 domain +-20 um has half as many for the same dx)"
  stats s.".dat" using 1:3 nooutput
  N0 = STATS_max_x; E0 = STATS_min_y
  set xrange [400:10000]
  set yrange [1e-7:0.3]
  if (s eq "elastic") {
    plot for [k=1:nt] s.".dat" using 1:(column(3+k)) with linespoints lw 1.5 pt 7 ps 0.8 \
           title sprintf("t = %s s", word(TW, k)), \
         s.".dat" using 1:3 with lines lw 4 lc rgb "gray70" title "max over t", \
         E0 * 2 * (N0 / x)**2 with lines dt 2 lw 2 lc rgb "gray40" title "slope -2", \
         "elastic-fig5domain.dat" using (2*$1):(column(3+nt)) with linespoints dt 3 lw 2 pt 4 \
           lc rgb "red" title sprintf("+-20 um domain, t = %s s (end floor)", word(TW, nt))
  } else {
    plot for [k=1:nt] s.".dat" using 1:(column(3+k)) with linespoints lw 1.5 pt 7 ps 0.8 \
           title sprintf("t = %s s", word(TW, k)), \
         s.".dat" using 1:3 with lines lw 4 lc rgb "gray70" title "max over t", \
         E0 * 2 * (N0 / x)**2 with lines dt 2 lw 2 lc rgb "gray40" title "slope -2"
  }
}
unset xrange
unset yrange
set output "nonlinear.png"
set title "nonlinear vs linear model: h1 = 120 nm, h2 = 7.5 .. 120 nm, 2048 cells on +-20 um"
set xlabel "h2 / h0"
set ylabel "max over x and t of max(|dh|, |d delta|) / h2"
set key top left
stats "nonlinear.dat" using 1:2 nooutput
X0 = STATS_min_x; Y0 = STATS_min_y
plot "nonlinear.dat" using 1:2 with linespoints lw 2 pt 7 title "nonlinear vs linearised run (same grid)", \
     "nonlinear-fourier.dat" using 1:2 with linespoints lw 2 pt 6 title "nonlinear run vs softlevel linear", \
     Y0 * (x / X0) with lines dt 2 lw 2 lc rgb "gray40" title "slope 1"
set output "stokes.png"
set title "Stokes-elastic vs lubrication-elastic linear solutions at fixed gamma h0^3 t / eta" noenhanced
set xlabel "h0 (nm)   (s0 = 2 um, mu = 25 kPa; t scaled as h0^-3; key: t at h0 = 180 nm)" noenhanced
set ylabel "max over x of max(|dh|, |d delta|) / h2"
set key bottom right opaque box
set xrange [8:250]
ns = words(SB)
plot for [k=1:ns] "stokes.dat" using 1:(column(1+k)) with linespoints lw 1.5 pt 7 ps 0.8 \
       title sprintf("t = %s s", word(SB, k)), \
     3e-4 * (x / 11.25) with lines dt 2 lw 2 lc rgb "gray40" title "slope 1", \
     3e-4 * (x / 11.25)**2 with lines dt 4 lw 2 lc rgb "gray20" title "slope 2"
EOG
gnuplot -e "TW = '$TW'; SB = '$STOKES_BASE'" "$WORK/plots.gp"
cd - >/dev/null

# 6. `check`'s scene estimates against full runs (tests/verify/scene.sh)
cat >> "$MD" <<EOM

## 6. \`softlevel check\`: each effect's estimate against full runs

Estimate (src/analysis/scene.c: linear solutions, coarse run pairs, Richardson) over the effect measured
by full runs of the deck's grid with the term switched (4x the cells for the grid, the domain
doubled for the ends); every ratio must lie in [1/2, 2] (effects below 1e-4 h2 on both sides are
tolerance noise and only reported).

EOM
if ! SOFTLEVEL="$SL" bash "$HERE/scene.sh" >> "$MD" 2> "$WORK/scene.err"; then
  echo "verify: FAIL: check's scene estimates (see section 6)" >&2
  cat "$WORK/scene.err" >&2
  status=1
fi

# ---------------------------------------------------------------- 7. order 4
CONV_ORDER=4 conv elastic4 elastic.deck.in "$HALF_WIDE" "512 1024 2048 4096"
cat >> "$MD" <<EOM

## 7. The fourth-order scheme (\`[grid] order = 4\`, the default)

### 7a. Linearised run against \`softlevel linear\`

As in 1 (elastic, +-40 um, output times 10 s .. 1e5 s, rtol 1e-10) with \`order = 4\`; orders of
pairs whose coarse grid has >= 2048 cells (dx <= 39 nm) are checked to lie in
[$ORDER4_LO, $ORDER4_HI] (1024 cells is not yet asymptotic), per output time only where the finer
error is above $ORDER4_FLOOR h2 (marked * otherwise): below it the comparison meets the floor of the
linear solution's quadrature on this domain and the time error, about 1e-8 to 3e-8 h2.

EOM
FLOOR=$ORDER4_FLOOR order_table elastic4 "order 4, elastic +-40 um" 80 2048 check "$ORDER4_LO" "$ORDER4_HI"

# 7b: the nonlinear default deck from the sharp step against a finer run of itself, with
# and without the initial layer (README, The scheme): compare interpolates the finer run.
NL4_CELLS="1024 2048 4096 8192" NL4_REF=32768
nl4() { # NAME LAYER: runs and the table rows against the reference
  local name=$1 layer=$2 n d
  echo "cells,$HEAD_CSV" > "$OUT/csv/$name.csv"
  for n in $NL4_CELLS; do
    d=$OUT/decks/$name-$n.deck
    deck elastic.deck.in "$d" H1="120 nm" H2="120 nm" MOBILITY=nonlinear DRAG=nonlinear \
      LIQUID=lubrication HALF="20 um" CELLS="$n" OUTPUTS="1 s, $OUTPUTS" RTOL="$RTOL" ORDER=4
    sed -i "/^order/a initial_layer = $layer" "$d"
    solve run "$d" "$WORK/$name-$n"
    compare_csv "$WORK/$name-$n" "$WORK/nl4-ref" "$n" >> "$OUT/csv/$name.csv"
  done
}
d=$OUT/decks/nl4-ref.deck
deck elastic.deck.in "$d" H1="120 nm" H2="120 nm" MOBILITY=nonlinear DRAG=nonlinear \
  LIQUID=lubrication HALF="20 um" CELLS="$NL4_REF" OUTPUTS="1 s, $OUTPUTS" RTOL="$RTOL" ORDER=4
sed -i "/^order/a initial_layer = 4" "$d"
solve run "$d" "$WORK/nl4-ref"
nl4 nl4-layer 4
nl4 nl4-plain 1
cat >> "$MD" <<EOM

### 7b. The nonlinear default deck (Fig. 5, +-20 um) from the sharp step

Against a run of $NL4_REF cells (with \`initial_layer = 4\`) interpolated to each grid's centres by
\`softlevel compare\`; output times 1 s .. 1e5 s, rtol 1e-10. With \`initial_layer = 4\` (the
first instants on a grid four times finer, README "The scheme"); the orders of pairs whose coarse
grid has >= 2048 cells are checked to be >= $ORDER4_NL_LO (per output time only where the finer
error is above $ORDER4_FLOOR h2: below it, the reference's own error, about 1.5e-8 h2, and the time
error take over):

EOM
FLOOR=$ORDER4_FLOOR order_table nl4-layer "order 4 + initial layer, nonlinear" 40 2048 check "$ORDER4_NL_LO" 1e300
cat >> "$MD" <<EOM

Without it (\`initial_layer = 1\`, the default; not checked): what the unresolved first instants
leave in the long waves converges at second order, and takes over from about 4096 cells:

EOM
order_table nl4-plain "order 4, nonlinear" 40 1e300

# ---------------------------------------------------------------- 8. wall shear, order 4
WS4_TOL=2e-5 WS4_REF=${WS4_REF:-16384}
echo "verify: 8 wall shear at order 4: the default deck against $WS4_REF cells" >&2
cat >> "$MD" <<EOM

## 8. The wall shear at order 4 (docs/model.md §13)

\`inputs/paper_fig5.deck\` as it is (order 4, rtol auto, 2048 cells) with \`[model] wall_shear\`
set, against the same deck on $WS4_REF cells at rtol 1e-10, whose cell averages \`softlevel
compare\` averages onto the 2048 cells; max |dh| over the outputs t > 0 must be <= $WS4_TOL h2.

| wall_shear | max \|dh\| [h2] | at t [s] | check |
|---|---:|---:|---|
EOM
for ws in linear nonlinear; do
  d=$OUT/decks/ws4-$ws.deck
  sed "/^drag[ =]/a wall_shear = $ws" "$ROOT/inputs/paper_fig5.deck" > "$d"
  sed -e "s/^cells[ =].*/cells = $WS4_REF/" -e "s/^rtol[ =].*/rtol  = 1e-10/" "$d" > "$OUT/decks/ws4-$ws-ref.deck"
  solve run "$d" "$WORK/ws4-$ws"
  solve run "$OUT/decks/ws4-$ws-ref.deck" "$WORK/ws4-$ws-ref"
  echo "$HEAD_CSV" > "$OUT/csv/ws4-$ws.csv"
  compare_csv "$WORK/ws4-$ws" "$WORK/ws4-$ws-ref" "" | sed 's/^,//' >> "$OUT/csv/ws4-$ws.csv"
  row=$(awk -F, -v tol="$WS4_TOL" 'NR > 1 && $1 > 0 { if ($2 + 0 > m) { m = $2 + 0; t = $1 } }
    END { printf "%.3e | %s | %s", m, t, (m <= tol) ? "pass" : "FAIL" }' "$OUT/csv/ws4-$ws.csv")
  echo "| $ws | $row |" >> "$MD"
  case $row in *FAIL*) status=1; echo "verify: FAIL wall_shear = $ws at order 4: $row" >&2 ;; esac
done

cat >> "$MD" <<EOM

## Plots

![elastic](elastic.png) ![rigid](rigid.png) ![nonlinear](nonlinear.png) ![stokes](stokes.png)

## Verdict

$([ "$status" -eq 0 ] && echo "All checks passed" || echo "**FAILED** (see the lines starting with verify: FAIL)")
(observed orders in the resolved range within [$ORDER_LO, $ORDER_HI], h2/h0 slope within
[$SLOPE_LO, $SLOPE_HI]); $((SECONDS - t_start)) s wall.
EOM
mv "$MD" "$OUT/verify.md"
echo "verify: $([ "$status" -eq 0 ] && echo passed || echo FAILED); see $OUT/verify.md" >&2
exit "$status"

