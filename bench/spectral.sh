#!/usr/bin/env bash
# spectral.sh - the pseudo-spectral peer (bench/spectral.c) on the work-precision decks,
# against the same converged references as softlevel's points: error against work.
#
#   SPECTRAL=build/spectral ROOT=. bash bench/spectral.sh OUT.csv DECK=REFDIR...
#
# DECK is a bench case (fig5 -> inputs/paper_fig5.deck, linearised -> inputs/fig5_linearised.deck,
# the peer's check against the exact linear solution, else inputs/hard/DECK.deck), REFDIR
# a softlevel result of it (its profiles.csv: point values, order 4, as bench.sh's
# converged reference).  For every MODES in SPECTRAL_MODES and RTOL in SPECTRAL_RTOLS
# (defaults "256 512 1024" and "1e-4 1e-6"), with SPECTRAL_JAC (dense, or band with
# SPECTRAL_BW), one row of OUT.csv:
#   case,modes,rtol,jac,bw,status,wall_s,cpu_s,steps,rhs_evals,jac_evals,err_max_h2,err_t_at_max_s,load_1min
# (wall and cpu: the peer's set-up and solve, as it reports them, without reading the
# reference or evaluating the error).  bench.sh calls it
# after the work-precision points; mkdoc.sh and the work-precision plot read OUT.csv.
set -euo pipefail
ROOT=${ROOT:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
SP=${SPECTRAL:-$ROOT/build/spectral}
MODES=${SPECTRAL_MODES:-"256 512 1024"}
RTOLS=${SPECTRAL_RTOLS:-"1e-4 1e-6"}
JAC=${SPECTRAL_JAC:-dense}
BW=${SPECTRAL_BW:-96}
[ $# -ge 2 ] || { echo "usage: spectral.sh OUT.csv DECK=REFDIR..." >&2; exit 2; }
[ -x "$SP" ] || { echo "spectral.sh: $SP not built (make build/spectral)" >&2; exit 1; }
out=$1
shift
echo "case,modes,rtol,jac,bw,status,wall_s,cpu_s,steps,rhs_evals,jac_evals,err_max_h2,err_t_at_max_s,load_1min" > "$out.tmp"
for arg in "$@"; do
  d=${arg%%=*} ref=${arg#*=}
  deck=$ROOT/inputs/hard/$d.deck
  [ "$d" = fig5 ] && deck=$ROOT/inputs/paper_fig5.deck
  [ "$d" = linearised ] && deck=$ROOT/inputs/fig5_linearised.deck # REF: `softlevel linear`
  for n in $MODES; do
    for rt in $RTOLS; do
      load=$(cut -d' ' -f1 /proc/loadavg)
      if line=$("$SP" "$deck" "$n" "$rt" "$ref/profiles.csv" --jac "$JAC" --bw "$BW" 2>/dev/null); then
        read -r err tmax cpu wall steps nf nje <<< "$line"
        echo "$d,$n,$rt,$JAC,$BW,ok,$wall,$cpu,$steps,$nf,$nje,$err,$tmax,$load" >> "$out.tmp"
        echo "spectral: $d $n modes rtol $rt ($JAC): error $err h2, $cpu s CPU"
      else
        echo "$d,$n,$rt,$JAC,$BW,failed,,,,,,,,$load" >> "$out.tmp"
        echo "spectral: $d $n modes rtol $rt ($JAC): failed"
      fi
    done
  done
done
mv "$out.tmp" "$out"
