#!/usr/bin/env bash
# gen.sh - the runs behind docs/wall_shear.md: what [model] wall_shear changes on the paper's
# Fig. 5 and on the experiments' parameter sets (docs/model.md §8, §13).
#
#   bash docs/wall_shear/gen.sh [BIN]      (from the repository root; BIN default bin/softlevel)
#
# For each case, `softlevel run` (nonlinear mobility and drag) with wall_shear = off, linear,
# nonlinear at gamma h0^3 t/eta = 1, 10, 100, 1e3, 1e4 um^4; +-40 um, 2048 cells. Writes
# docs/wall_shear/table.md (the observables and their changes) and, with gnuplot,
# docs/wall_shear/changes.png. A few minutes; the runs go to a temporary directory.
set -euo pipefail
SL=${1:-bin/softlevel}
HERE=docs/wall_shear
WORK=$(mktemp -d "${TMPDIR:-/tmp}/sl_ws.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
# name h1=h2 (nm) mu-or-E s0
CASES="fig5:120:mu=25kPa:2um e1700-200:200:E=1.7MPa:1.5um e600-200:200:E=600kPa:1.5um
e50-200:200:E=50kPa:1.5um e1700-395:395:E=1.7MPa:1.5um e600-395:395:E=600kPa:1.5um
e50-395:395:E=50kPa:1.5um"
RS="1 10 100 1000 10000"
: > "$WORK/all.csv"
for c in $CASES; do
  IFS=: read -r name h mod s0 <<< "$c"
  key=${mod%%=*} val=${mod#*=}
  val=$(echo "$val" | sed 's/kPa/ kPa/; s/MPa/ MPa/')
  outs=$(awk -v h="$h" -v rs="$RS" 'BEGIN { h0 = 1.5 * h * 1e-9; n = split(rs, r, " ")
    for (i = 1; i <= n; i++) printf "%s%.6g s", (i > 1 ? ", " : ""), r[i] * 1e-24 * 2.5e6 / (0.03 * h0 ^ 3) }')
  for ws in off linear nonlinear; do
    d=$WORK/$name-$ws.deck
    cat > "$d" <<EOD
[film]
h1 = $h nm
h2 = $h nm
gamma = 30 mN/m
eta = 2.5e6 Pa s
[substrate]
type = elastic
$key = $val
s0 = ${s0%um} um
[model]
wall_shear = $ws
[grid]
xmin = -40 um
xmax = 40 um
cells = 2048
[time]
outputs = $outs
EOD
    "$SL" run "$d" -o "$WORK/$name-$ws" --force -q 2> "$WORK/$name-$ws.err" ||
      { echo "gen: $name $ws failed" >&2; cat "$WORK/$name-$ws.err" >&2; exit 1; }
    # case,ws,k,t,w,dip,bump,delta_max  (dip = h1 - h_dip, bump = h_bump - h1 - h2; all in nm)
    awk -F, -v c="$name" -v ws="$ws" -v h="$h" 'NR > 2 { k++
      printf "%s,%s,%d,%s,%.6f,%.6f,%.6f,%.6f\n", c, ws, k, $1, $2 * 1e9, h - $4 * 1e9, $6 * 1e9 - 2 * h, $7 * 1e9 }' \
      "$WORK/$name-$ws/series.csv" >> "$WORK/all.csv"
  done
done
# The table: per case and rescaled time, the off values and the changes by linear and nonlinear.
awk -F, -v rs="$RS" 'BEGIN { split(rs, R, " ")
  print "| case | gamma h0^3 t/eta (um^4) | w (nm) | dw lin / nonlin (nm) | dip (nm) | d dip lin / nonlin | bump (nm) | d bump lin / nonlin | max delta (nm) | d lin / nonlin |"
  print "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|" }
  { key = $1 SUBSEP $3; v[key, $2, "w"] = $5; v[key, $2, "d"] = $6; v[key, $2, "b"] = $7; v[key, $2, "m"] = $8
    if (!($1 in seen)) { seen[$1] = 1; order[++nc] = $1 } }
  END { for (i = 1; i <= nc; i++) for (k = 1; k <= 5; k++) { key = order[i] SUBSEP k
      printf "| %s | %g | %.1f | %+.2f / %+.2f | %.2f | %+.3f / %+.3f | %.2f | %+.3f / %+.3f | %.2f | %+.3f / %+.3f |\n", order[i], R[k],
        v[key, "off", "w"], v[key, "linear", "w"] - v[key, "off", "w"], v[key, "nonlinear", "w"] - v[key, "off", "w"],
        v[key, "off", "d"], v[key, "linear", "d"] - v[key, "off", "d"], v[key, "nonlinear", "d"] - v[key, "off", "d"],
        v[key, "off", "b"], v[key, "linear", "b"] - v[key, "off", "b"], v[key, "nonlinear", "b"] - v[key, "off", "b"],
        v[key, "off", "m"], v[key, "linear", "m"] - v[key, "off", "m"], v[key, "nonlinear", "m"] - v[key, "off", "m"] } }' \
  "$WORK/all.csv" > "$HERE/table.md"
cp "$WORK/all.csv" "$HERE/runs.csv"
# Relative change of the width and of max|delta| against the rescaled time (linear shear).
for q in w m; do
  awk -F, -v q="$q" 'BEGIN { col = (q == "w") ? 5 : 8 }
    { v[$1, $2, $3] = $col; t[$1, $3] = $3; if (!($1 in s)) { s[$1] = 1; o[++n] = $1 } }
    END { for (i = 1; i <= n; i++) { print "\"" o[i] "\""; for (k = 1; k <= 5; k++)
        printf "%g %.6g %.6g\n", 10 ^ (k - 1), 100 * (v[o[i], "linear", k] / v[o[i], "off", k] - 1),
               100 * (v[o[i], "nonlinear", k] / v[o[i], "off", k] - 1); print ""; print "" } }' \
    "$WORK/all.csv" > "$WORK/$q.dat"
done
if command -v gnuplot > /dev/null; then
  gnuplot <<EOG
set terminal pngcairo size 1100,450 font ",10"
set output "$HERE/changes.png"
set multiplot layout 1,2
set logscale x; set grid; set key outside right top
set xlabel "gamma h0^3 t / eta (um^4)"
set ylabel "change of the width w with wall shear (%)"
set title "width: linear (lines), nonlinear (points)"
plot for [i=0:6] "$WORK/w.dat" index i using 1:2 with lines lw 2 lc i+1 title columnheader(1), \
     for [i=0:6] "$WORK/w.dat" index i using 1:3 with points pt 7 lc i+1 notitle
set ylabel "change of max|delta| with wall shear (%)"
set title "max |delta|: linear (lines), nonlinear (points)"
plot for [i=0:6] "$WORK/m.dat" index i using 1:2 with lines lw 2 lc i+1 title columnheader(1), \
     for [i=0:6] "$WORK/m.dat" index i using 1:3 with points pt 7 lc i+1 notitle
unset multiplot
EOG
fi
echo "gen: wrote $HERE/table.md, $HERE/runs.csv$(command -v gnuplot > /dev/null && echo ", $HERE/changes.png")" >&2
