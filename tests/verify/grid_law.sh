#!/usr/bin/env bash
# grid_law.sh - the measurements behind rtol = auto's grid error law
# E = C (dx/w1)^q (src/model/grid_error.c, docs/accuracy.md); not run by any
# target (about 5 minutes per order here).
#
#   bash tests/verify/grid_law.sh [ORDER]     ORDER 2 (default) or 4
#
# For each bench deck: a reference on 16384 cells at rtol 1e-10, runs on
# 512 .. 4096 cells at rtol 1e-9, and per run the largest error over x and
# the output times (in h2, tests/verify/accuracy.awk with an estimate of 1),
# the observed order against the run on half the cells, and the constant
# C = E/(dx/w1)^q for the q of the law (Q, default 2.25 for order 2, 2 for
# order 4: what it shows from the sharp step).  Prints a table; writes
# nothing else (the runs go to TMPDIR).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
SL=${SOFTLEVEL:-$ROOT/bin/softlevel}
ORDER=${1:-2}
Q=${Q:-$([ "$ORDER" = 4 ] && echo 2 || echo 2.25)}
DECKS=${DECKS:-"paper_fig5 hard/short_domain hard/thick_layer hard/very_soft hard/very_stiff hard/thin_layer hard/thin_residual"}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/sl_law.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
# a summary with every output time and an estimate of 1 (accuracy.awk reads it)
fake() {
  printf '"order": %s,\n"error_estimate": {\n' "$ORDER"
  grep '"output_times_s"' "$1" | sed 's/.*\[//; s/\].*//' | tr ',' '\n' |
    awk '{ print "\"t_s\": " $1 ",\n\"error_h2\": 1," }'
}
printf '%-16s %6s %10s %8s %8s %10s %10s\n' deck cells dx/w1 err_h2 order C t_at_max_s
for d in $DECKS; do
  deck=$ROOT/inputs/$d.deck; n=$(basename "$d")
  chk=$("$SL" check "$deck" --set grid.order="$ORDER")
  h2=$(echo "$chk" | awk '/^\[film\]/ { s = 1 } s && $1 == "h2" { print $3; exit }')
  "$SL" run "$deck" --set grid.order="$ORDER" --set grid.cells=16384 --set solver.rtol=1e-10 \
    -o "$WORK/$n.ref" -q --force 2>/dev/null
  prev=""
  for N in 512 1024 2048 4096; do
    "$SL" run "$deck" --set grid.order="$ORDER" --set grid.cells=$N --set solver.rtol=1e-9 \
      -o "$WORK/$n.$N" -q --force 2>/dev/null
    # dx/w1 from the deck: (xmax - xmin)/N over 0.53 (gamma h0^3 t1/eta)^(1/4)
    r=$(echo "$chk" | awk -v N=$N '
      $2 != "=" { next }  # the key lines only (not "gamma h0^3/eta = ...")
      $1 == "xmin" { a = $3 } $1 == "xmax" { b = $3 } $1 == "h1" { h1 = $3 } $1 == "h2" { h2 = $3 }
      $1 == "gamma" { g = $3 } $1 == "eta" { e = $3 } $1 == "outputs" { t = $3 + 0 }
      END { h0 = h1 + h2 / 2; print (b - a) / N / (0.53 * (g * h0 ^ 3 * t / e) ^ 0.25) }')
    line=$(awk -v h2="$h2" -f "$ROOT/tests/verify/accuracy.awk" <(fake "$WORK/$n.$N/summary.json") \
      "$WORK/$n.ref/profiles.csv" "$WORK/$n.$N/profiles.csv" | sort -g -k3 | tail -1)
    err=$(echo "$line" | awk '{ print $3 }'); t=$(echo "$line" | awk '{ print $1 }')
    ord=$([ -n "$prev" ] && awk -v a="$prev" -v b="$err" 'BEGIN { printf "%.2f", log(a / b) / log(2) }' || echo -)
    C=$(awk -v e="$err" -v r="$r" -v q="$Q" 'BEGIN { printf "%.3g", e / r ^ q }')
    printf '%-16s %6d %10.4g %8.3g %8s %10s %10s\n' "$n" $N "$r" "$err" "$ord" "$C" "$t"
    prev=$err
  done
done
