#!/usr/bin/env bash
# bench/overheads.sh - the per-step overheads of issue 13 over a cells sweep of the default deck.
#
#   bench/overheads.sh [-b BIN] [-r RUNS] [-s S.K=V]... [N ...]
#       (default: bin/softlevel, 3 runs, 2048 32768 262144; -s: extra --set overrides, e.g.
#        -s grid.order=2 -s solver.rtol=1e-6)
#
# For each N: RUNS runs of `softlevel run inputs/paper_fig5.deck --set grid.cells=N -q` into a
# scratch directory under build/overheads; prints one row with the solver counters of the
# last run (steps; RHS, J v, preconditioner solves per step; Krylov per Newton; drag
# fixed-point iterations per RHS or J v solve, inner_iters/(rhs_evals + jtimes_evals)), the
# medians of the in-process wall and CPU time (summary.json wall_s, cpu_s), the CPU time per
# step over N log2 N (ns), and the largest peak RSS (summary.json peak_rss_kB, getrusage)
# per cell (bytes).  The 1-minute load average is printed before and after: the machine is
# shared, so quote medians with it.
set -euo pipefail
export LC_ALL=C
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=$ROOT/bin/softlevel
RUNS=3
SETS=()
while getopts b:r:s: o; do
  case $o in
  b) BIN=$OPTARG ;;
  r) RUNS=$OPTARG ;;
  s) SETS+=(--set "$OPTARG") ;;
  *) echo "usage: $0 [-b BIN] [-r RUNS] [-s S.K=V]... [N ...]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -gt 0 ] || set -- 2048 32768 262144
WORK=$ROOT/build/overheads
mkdir -p "$WORK"
echo "# $(basename "$BIN") ${SETS[*]}: load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-8s %6s %7s %7s %8s %7s %8s %9s %9s %13s %10s\n' cells steps rhs/st Jv/st psolve/st K/N inner/sol wall_s cpu_s cpu/st/NlgN_ns rss_B/cell
for n in "$@"; do
  rows=""
  for ((r = 0; r < RUNS; r++)); do
    d=$WORK/fig5_$n
    "$BIN" run "$ROOT/inputs/paper_fig5.deck" "${SETS[@]}" --set grid.cells="$n" -o "$d" --force -q >/dev/null
    rows+="$(python3 -c "
import json; s = json.load(open('$d/summary.json')); v = s['solver']
print(v['steps'], v['rhs_evals'], v['jtimes_evals'], v['prec_solves'], v['krylov_per_newton'],
      v['inner_iters'], s['wall_s'], s['cpu_s'], s['peak_rss_kB'])")"$'\n'
  done
  printf '%s' "$rows" | python3 -c "
import sys, math, statistics as st
r = [list(map(float, l.split())) for l in sys.stdin if l.strip()]
n = $n; s = r[-1]; steps = s[0]
wall = st.median(x[6] for x in r); cpu = st.median(x[7] for x in r); rss = max(x[8] for x in r)
print('%-8d %6d %7.3f %7.3f %8.3f %7.3f %8.3f %9.3f %9.3f %13.2f %10.0f' % (n, steps, s[1] / steps,
      s[2] / steps, s[3] / steps, s[4], s[5] / (s[1] + s[2]), wall, cpu,
      1e9 * cpu / steps / (n * math.log2(n)), 1024 * rss / n))"
done
echo "# load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
