#!/usr/bin/env bash
# accuracy.sh - the a-posteriori error estimate against the true error
# (`make verify-accuracy`; not part of `make test`, which runs a small
# version: tests/test_accuracy.c).
#
# For each bench deck (inputs/paper_fig5.deck and two hard decks in the
# asymptotic range, hard/short_domain and hard/very_stiff) and each requested
# accuracy X: `softlevel run --set solver.accuracy=X`, then a reference on
# REF_FACTOR (default 8) times the chosen cells at rtol 1e-10, and at every
# output time the estimate of summary.json against the true error (the run
# against the reference restricted to the run's grid, tests/verify/accuracy.awk).
# Fails unless every ratio estimate/true is within [1/3, 3] and the true
# error is at most X at every output time.  Writes output/verify/accuracy.md
# (the table and the command).
#
# Environment: SOFTLEVEL (default bin/softlevel), VERIFY_OUT (default
# output/verify), ACC_CASES (default "paper_fig5:2e-5 hard/short_domain:1e-5
# hard/very_stiff:1e-4"), ACC_ORDER ([grid] orders, each case is run with
# each; default "2 4"), REF_FACTOR, TMPDIR.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
SL=${SOFTLEVEL:-$ROOT/bin/softlevel}
OUT=${VERIFY_OUT:-$ROOT/output/verify}
CASES=${ACC_CASES:-"paper_fig5:2e-5 hard/short_domain:1e-5 hard/very_stiff:1e-4"}
RF=${REF_FACTOR:-8}
ORDERS=${ACC_ORDER:-"2 4"}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/sl_acc.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
[ -x "$SL" ] || { echo "accuracy: $SL not built (make)" >&2; exit 1; }
mkdir -p "$OUT"
MD=$OUT/accuracy.md.tmp
{
  echo "# The error estimate against the true error"
  echo
  echo "Written by tests/verify/accuracy.sh (make verify-accuracy). Reference: $RF x the"
  echo "chosen cells at rtol 1e-10; true = max over x of |h - R h_ref| / h2."
  echo
  echo "| deck | order | X (h2) | cells | rtol | t (s) | estimate (h2) | true (h2) | estimate/true |"
  echo "|---|---|---|---|---|---|---|---|---|"
} > "$MD"
status=0
for ORD in $ORDERS; do
for c in $CASES; do
  d=${c%%:*}; X=${c##*:}; deck=$ROOT/inputs/$d.deck; n=$(basename "$d").o$ORD
  h2=$("$SL" check "$deck" | awk '/^\[film\]/ { s = 1 } s && $1 == "h2" { print $3; exit }')
  run=$WORK/$n.$X
  "$SL" run "$deck" --set grid.order="$ORD" --set solver.accuracy="$X" -o "$run" -q --force \
    2>/dev/null
  cells=$(awk '/"accuracy"/ { a = 1 } a && /"cells"/ { gsub(/[^0-9]/, "", $2); print $2; exit }' "$run/summary.json")
  rtol=$(awk '/"accuracy"/ { a = 1 } a && /"rtol"/ { gsub(/[^0-9.eE+-]/, "", $2); print $2; exit }' "$run/summary.json")
  "$SL" run "$deck" --set grid.order="$ORD" --set grid.cells=$((cells * RF)) --set solver.rtol=1e-10 \
    -o "$WORK/$n.$X.ref" \
    -q --force 2>/dev/null
  while read -r t est tru ratio; do
    ok=$(awk -v r="$ratio" -v e="$tru" -v x="$X" 'BEGIN { print (r >= 1/3 && r <= 3 && e <= x) ? "" : " **FAIL**" }')
    [ -z "$ok" ] || status=1
    echo "| $d | $ORD | $X | $cells | $rtol | $t | $est | $tru | $ratio$ok |" >> "$MD"
    echo "$d order=$ORD X=$X cells=$cells rtol=$rtol t=$t estimate=$est true=$tru ratio=$ratio$ok"
  done < <(awk -v h2="$h2" -f "$ROOT/tests/verify/accuracy.awk" "$run/summary.json" \
             "$WORK/$n.$X.ref/profiles.csv" "$run/profiles.csv")
done
done
{
  echo
  echo "Reproduce: \`make verify-accuracy\` (ACC_CASES=\"deck:X ...\", ACC_ORDER=\"$ORDERS\", REF_FACTOR=$RF)."
  echo "Load when written: $(uptime | sed 's/.*load/load/')."
} >> "$MD"
mv "$MD" "$OUT/accuracy.md"
exit $status
