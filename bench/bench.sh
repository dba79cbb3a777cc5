#!/usr/bin/env bash
# bench/bench.sh - the softlevel benchmark (not a test: nothing here fails on a slow machine).
#
#   make bench                      full benchmark (BENCH_REPS timed runs per point, default 5)
#   make bench BENCH_QUICK=1        smoke version: fewer points, 2 reps, coarser reference
#
# Environment: BIN (softlevel binary), ERR (the sl_err helper), BENCH_REPS, BENCH_QUICK,
# BENCH_WORK (scratch directory, wiped at the start; default build/bench).
#
# Writes bench/results.csv, bench/work_precision.png, bench/cost_vs_cells.png,
# bench/machine.txt, then runs bench/profile.sh (bench/profile.csv) and
# bench/mkdoc.sh (docs/performance.md).  Everything is regenerated from scratch.
set -euo pipefail
export LC_ALL=C

ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
BIN=${BIN:-$ROOT/bin/softlevel}
ERR=${ERR:-$ROOT/build/sl_err}
QUICK=${BENCH_QUICK:-0}
[ "$QUICK" = 0 ] && QUICK=""
if [ -n "$QUICK" ]; then REPS=${BENCH_REPS:-2}; else REPS=${BENCH_REPS:-5}; fi
WORK=${BENCH_WORK:-$ROOT/build/bench}
OUT=$ROOT/bench
TEMPLATE=$ROOT/inputs/paper_fig5.deck
H2=1.2e-7 # m, the step height of the template deck (checked below)

[ -x "$BIN" ] || { echo "bench: $BIN not built (make)" >&2; exit 1; }
[ -x "$ERR" ] || { echo "bench: $ERR not built (make $ERR)" >&2; exit 1; }
[[ "$REPS" =~ ^[1-9][0-9]*$ ]] || { echo "bench: BENCH_REPS must be a positive integer" >&2; exit 1; }

# Sweeps.  The full set is what the targets in docs/performance.md refer to.
if [ -n "$QUICK" ]; then
  RTOLS="1e-3 1e-6 1e-9"
  CELLS="256 2048 16384"
  REF_CELLS=8192 REF_RTOL=1e-9
else
  RTOLS="1e-3 1e-4 1e-5 1e-6 1e-7 1e-8 1e-9"
  CELLS="256 512 1024 2048 4096 8192 16384"
  REF_CELLS=16384 REF_RTOL=1e-10
fi
RTOL_SWEEP_CELLS=2048
CELL_SWEEP_RTOL=1e-6
CASES="fig5 linearised rigid verysoft dragoff"

rm -rf "$WORK"
mkdir -p "$WORK/decks" "$WORK/runs" "$WORK/plot"
LOG=$WORK/bench.log
: >"$LOG"
T_START=$EPOCHREALTIME

# ---------------------------------------------------------------- machine
machine() { # $1 = start|end
  if [ "$1" = start ]; then
    {
      echo "date_start=$(date -u '+%Y-%m-%d %H:%M:%S UTC')"
      echo "nproc=$(nproc)"
      echo "cpu_model=$(lscpu | awk -F: '/^Model name/ {gsub(/^[ \t]+/, "", $2); print $2; exit}')"
      echo "mem_total=$(awk '/^MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)"
      echo "kernel=$(uname -sr)"
      echo "load_start=$(cut -d' ' -f1-3 /proc/loadavg)"
      echo "git_commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
      echo "git_dirty=$(git status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo yes || echo no)"
      echo "git_branch=$(git rev-parse --abbrev-ref HEAD 2>/dev/null || echo unknown)"
      echo "softlevel_version=$("$BIN" --version)"
      echo "cc=$(${CC:-cc} --version | head -1)"
      echo "reps=$REPS"
      echo "quick=${QUICK:-0}"
      echo "ref_cells=$REF_CELLS"
      echo "ref_rtol=$REF_RTOL"
    } >"$WORK/machine.txt"
  else
    {
      echo "load_end=$(cut -d' ' -f1-3 /proc/loadavg)"
      echo "date_end=$(date -u '+%Y-%m-%d %H:%M:%S UTC')"
    } >>"$WORK/machine.txt"
  fi
}
machine start

# ---------------------------------------------------------------- decks
# make_deck CASE CELLS RTOL > file: the Fig. 5 template with the case's changes.
make_deck() {
  local c=$1 n=$2 rt=$3
  local sedargs=(-e "s/^cells[ =].*/cells = $n/" -e "s/^rtol[ =].*/rtol  = $rt/")
  case $c in
  fig5) ;;
  linearised) sedargs+=(-e 's/^mobility[ =].*/mobility = linear/' -e 's/^drag[ =].*/drag     = linear/') ;;
  rigid) sedargs+=(-e 's/^type[ =].*/type  = rigid/' -e '/^mu[ =]/d' -e '/^E[ =]/d' -e '/^s0[ =]/d') ;;
  verysoft) sedargs+=(-e 's/^mu[ =].*/mu    = 1 kPa/') ;;
  dragoff) sedargs+=(-e 's/^drag[ =].*/drag     = off/') ;;
  *) echo "bench: unknown case $c" >&2; exit 1 ;;
  esac
  sed "${sedargs[@]}" "$TEMPLATE"
}

# Check the template still has the lines the cases edit, and h2 = 120 nm.
for k in cells rtol mobility drag type mu s0 h2; do
  grep -q "^$k[ =]" "$TEMPLATE" || { echo "bench: $TEMPLATE has no '$k' line to edit" >&2; exit 1; }
done
chk=$("$BIN" check "$TEMPLATE" 2>&1) || { echo "$chk" >&2; exit 1; }
deck_for() { # CASE CELLS RTOL -> path of the generated deck
  local f="$WORK/decks/$1_n$2_rtol$3.deck"
  [ -f "$f" ] || make_deck "$1" "$2" "$3" >"$f"
  echo "$f"
}
# h2 of the template, from `softlevel check` is awkward to parse; read it from a run's deck.ini.
d=$(deck_for fig5 256 1e-3)
"$BIN" run "$d" -o "$WORK/runs/h2probe" --force -q >>"$LOG" 2>&1
H2=$(awk -F= '/^h2[ =]/ {gsub(/[ \t]/, "", $2); print $2 + 0; exit}' "$WORK/runs/h2probe/deck.ini")
[ -n "$H2" ] || { echo "bench: cannot read h2 from deck.ini" >&2; exit 1; }
echo "bench: h2 = $H2 m, $REPS timed runs per point, work dir $WORK" | tee -a "$LOG"

# ---------------------------------------------------------------- helpers
jget() { # FILE KEY -> value of "KEY": in summary.json (first match)
  awk -v k="\"$2\":" '{ i = index($0, k); if (i) { s = substr($0, i + length(k)); gsub(/^[ \t]+/, "", s);
        sub(/[,}].*$/, "", s); gsub(/"/, "", s); print s; exit } }' "$1"
}

stats() { # list of numbers -> "median min max"
  tr ' ' '\n' | awk 'NF { v[++n] = $1 } END {
    for (i = 2; i <= n; i++) { x = v[i]; j = i - 1; while (j > 0 && v[j] > x) { v[j + 1] = v[j]; j-- } v[j + 1] = x }
    med = (n % 2) ? v[(n + 1) / 2] : 0.5 * (v[n / 2] + v[n / 2 + 1]);
    printf "%.6f %.6f %.6f\n", med, v[1], v[n] }'
}

# run_once CMD DECK DIR -> sets RC, WALL (external, s), CPU (user+sys of the child, s)
TIMEFORMAT='%3U %3S'
run_once() {
  local cmd=$1 deck=$2 dir=$3 t0 t1 tf=$WORK/time.$$
  RC=0
  t0=$EPOCHREALTIME
  { time "$BIN" "$cmd" "$deck" -o "$dir" --force -q >>"$LOG" 2>&1; } 2>"$tf" || RC=$?
  t1=$EPOCHREALTIME
  WALL=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.6f", b - a }')
  CPU=$(awk '{ printf "%.3f", $1 + $2 }' "$tf")
  rm -f "$tf"
}

COLS="case,sweep,command,cells,rtol,reps,status,wall_median_s,wall_min_s,wall_max_s,cpu_median_s,inproc_wall_median_s,inproc_cpu_median_s,peak_rss_kB,steps,rhs_evals,newton_iters,krylov_iters,prec_setups,prec_solves,err_test_fails,newton_conv_fails,krylov_conv_fails,jtimes_evals,inner_iters,krylov_per_newton,time_per_step_ms,err_max_h2,err_rms_h2,err_t_at_max_s,err_reference,err_samegrid_max_h2"
CSV=$WORK/results.csv
echo "$COLS" >"$CSV"

# point CASE SWEEP CMD CELLS RTOL NREPS -> measures one point, leaves its outputs in
# $WORK/runs/<id>/ and sets PDIR; appends a row (errors filled in later by add_errors).
point() {
  local c=$1 sw=$2 cmd=$3 n=$4 rt=$5 nr=$6
  local deck id dir walls="" cpus="" iwalls="" icpus="" rss=0 st=ok r rr v
  deck=$(deck_for "$c" "$n" "$rt")
  id="${c}_${cmd}_n${n}_rtol${rt}"
  dir=$WORK/runs/$id
  PDIR=$dir
  # warm-up run (page cache, libraries); its outputs are kept for the error and counters
  run_once "$cmd" "$deck" "$dir"
  [ "$RC" = 0 ] || st="exit$RC"
  for ((r = 0; r < nr; r++)); do
    run_once "$cmd" "$deck" "$dir.t"
    [ "$RC" = 0 ] || st="exit$RC"
    walls+=" $WALL"
    cpus+=" $CPU"
    if [ -f "$dir.t/summary.json" ]; then
      iwalls+=" $(jget "$dir.t/summary.json" wall_s)"
      icpus+=" $(jget "$dir.t/summary.json" cpu_s)"
      rr=$(jget "$dir.t/summary.json" peak_rss_kB)
      [ "${rr:-0}" -gt "$rss" ] && rss=$rr
    fi
  done
  rm -rf "$dir.t"
  local sj=$dir/summary.json w c_ iw ic
  w=$(echo "$walls" | stats)
  c_=$(echo "$cpus" | stats | cut -d' ' -f1)
  iw=$(echo "$iwalls" | stats | cut -d' ' -f1)
  ic=$(echo "$icpus" | stats | cut -d' ' -f1)
  [ -f "$sj" ] && [ "$(jget "$sj" status)" != ok ] && st=$(jget "$sj" status)
  local k vals=""
  for k in steps rhs_evals newton_iters krylov_iters prec_setups prec_solves err_test_fails \
    newton_conv_fails krylov_conv_fails jtimes_evals inner_iters krylov_per_newton; do
    v=""
    [ -f "$sj" ] && v=$(jget "$sj" "$k")
    vals+=",${v}"
  done
  local steps
  steps=$([ -f "$sj" ] && jget "$sj" steps || true)
  local tps=""
  [ -n "$steps" ] && [ "$steps" != 0 ] && tps=$(awk -v w="${w%% *}" -v s="$steps" 'BEGIN { printf "%.6f", 1e3 * w / s }')
  echo "$c,$sw,$cmd,$n,$rt,$nr,$st,${w// /,},$c_,$iw,$ic,$rss$vals,$tps,,,,," >>"$CSV"
  printf 'bench: %-10s %-6s %-6s %6s cells rtol %-6s wall %s s (%s)\n' "$c" "$sw" "$cmd" "$n" "$rt" "${w%% *}" "$st" | tee -a "$LOG"
}

# ---------------------------------------------------------------- references
# Nonlinear cases: one run at REF_RTOL on REF_CELLS cells (all errors of the nonlinear
# cases are against it).  Every case: one at REF_RTOL on the rtol-sweep grid (the
# time-integration error alone, column err_samegrid_max_h2).
echo "bench: reference runs ($REF_CELLS cells, rtol $REF_RTOL)" | tee -a "$LOG"
for c in $CASES; do
  [ "$c" != linearised ] && point "$c" ref run "$REF_CELLS" "$REF_RTOL" 1
  point "$c" ref run "$RTOL_SWEEP_CELLS" "$REF_RTOL" 1
done

# ---------------------------------------------------------------- sweeps
for c in $CASES; do
  for rt in $RTOLS; do point "$c" rtol run "$RTOL_SWEEP_CELLS" "$rt" "$REPS"; done
  for n in $CELLS; do point "$c" cells run "$n" "$CELL_SWEEP_RTOL" "$REPS"; done
done
# The linear Fourier solution on each grid (reference of the linearised case), and the
# cost of `softlevel linear` at the largest grid: it writes the same files at the same
# times, so its wall time bounds the output cost from above (see docs/performance.md).
for n in $(echo "$CELLS $RTOL_SWEEP_CELLS" | tr ' ' '\n' | sort -un); do
  reps=1
  [ "$n" = "${CELLS##* }" ] && reps=$REPS
  point linearised linref linear "$n" "$CELL_SWEEP_RTOL" "$reps"
done
point fig5 io linear "${CELLS##* }" "$CELL_SWEEP_RTOL" "$REPS"

# ---------------------------------------------------------------- errors
echo "bench: errors" | tee -a "$LOG"
add_errors() {
  local tmp=$CSV.tmp line c sw cmd n rt a ref e same
  {
    IFS= read -r line
    echo "$line"
    while IFS= read -r line; do
      IFS=, read -r c sw cmd n rt _ <<<"$line"
      a=$WORK/runs/${c}_${cmd}_n${n}_rtol${rt}/profiles.csv
      e="" ref="" same=""
      if [ "$cmd" = run ] && [ -f "$a" ]; then
        if [ "$c" = linearised ]; then
          ref=linear_n$n
          e=$("$ERR" "$a" "$WORK/runs/linearised_linear_n${n}_rtol${CELL_SWEEP_RTOL}/profiles.csv" "$H2" 2>>"$LOG" || true)
        elif [ "$n" -lt "$REF_CELLS" ] || { [ "$n" = "$REF_CELLS" ] && [ "$rt" != "$REF_RTOL" ]; }; then
          ref=run_n${REF_CELLS}_rtol$REF_RTOL
          e=$("$ERR" "$a" "$WORK/runs/${c}_run_n${REF_CELLS}_rtol${REF_RTOL}/profiles.csv" "$H2" 2>>"$LOG" || true)
        fi
        # time-integration error alone: against a run at REF_RTOL on the same grid
        local sref=$WORK/runs/${c}_run_n${n}_rtol${REF_RTOL}/profiles.csv
        if [ -f "$sref" ] && [ "$rt" != "$REF_RTOL" ]; then
          same=$("$ERR" "$a" "$sref" "$H2" 2>>"$LOG" | cut -d' ' -f1 || true)
        fi
      fi
      if [ -n "$e" ]; then
        set -- $e
        echo "${line%,,,,,},$1,$2,$3,$ref,$same"
      else
        echo "${line%,,,,,},,,,$ref,$same"
      fi
    done
  } <"$CSV" >"$tmp"
  mv "$tmp" "$CSV"
}
add_errors
cp "$CSV" "$OUT/results.csv"

# ---------------------------------------------------------------- plots
col() { head -1 "$CSV" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
for c in $CASES; do
  awk -F, -v c="$c" -v W="$(col wall_median_s)" -v E="$(col err_max_h2)" -v R="$(col rtol)" -v S="$(col err_samegrid_max_h2)" \
    '$1 == c && $2 == "rtol" && $E != "" { print $W, $E, $R, ($S == "" ? "?" : $S) }' "$CSV" >"$WORK/plot/wp_$c.dat"
  awk -F, -v c="$c" -v W="$(col wall_median_s)" -v T="$(col time_per_step_ms)" -v N="$(col cells)" \
    '$1 == c && $2 == "cells" { print $N, $W, $T }' "$CSV" >"$WORK/plot/cc_$c.dat"
done
ref_w=$(awk '$1 == 2048 { print $2 }' "$WORK/plot/cc_fig5.dat")
ref_t=$(awk '$1 == 2048 { print $3 }' "$WORK/plot/cc_fig5.dat")
tag=""
[ -n "$QUICK" ] && tag=" (quick smoke run)"
gnuplot <<EOF
set terminal pngcairo size 900,650 enhanced font 'Sans,11'
set datafile missing '?'
set output '$OUT/work_precision.png'
set logscale xy
set format y '10^{%L}'
set grid
set key outside right top
set xlabel 'median wall time, end to end [s]'
set ylabel 'max |h - h_{ref}| over x and output times [h_2]'
set title "Work-precision, ${RTOL_SWEEP_CELLS} cells, rtol ${RTOLS// /, }${tag}\nsolid: against the linear Fourier solution (linearised) or rtol $REF_RTOL on $REF_CELLS cells (others)\ndashed: time error alone, against rtol $REF_RTOL on the same grid"
plot for [i=1:words("$CASES")] '$WORK/plot/wp_'.word("$CASES", i).'.dat' using 1:2 with linespoints lw 2 pt 7 lc i title word("$CASES", i), \
     for [i=1:words("$CASES")] '$WORK/plot/wp_'.word("$CASES", i).'.dat' using 1:4 with linespoints lw 1 dt 2 pt 6 lc i notitle
set output '$OUT/cost_vs_cells.png'
set terminal pngcairo size 1300,550 enhanced font 'Sans,11'
set multiplot layout 1,2 title "Cost vs grid, rtol $CELL_SWEEP_RTOL${tag}"
set xlabel 'cells N'
set logscale xy
set format y '%g'
set key inside left top font ",9"
set xrange [128:32768]
set ylabel 'median wall time, end to end [s]'
set title 'wall time'
nlogn(x, a) = a * (x * log(x)) / (2048 * log(2048))
plot for [c in "$CASES"] '$WORK/plot/cc_'.c.'.dat' using 1:2 with linespoints lw 2 pt 7 title c, \
     nlogn(x, $ref_w) with lines dt 2 lc rgb 'black' title 'N log N (through fig5 at 2048)'
set ylabel 'wall time per step [ms]'
set title 'time per step'
plot for [c in "$CASES"] '$WORK/plot/cc_'.c.'.dat' using 1:3 with linespoints lw 2 pt 7 title c, \
     nlogn(x, $ref_t) with lines dt 2 lc rgb 'black' title 'N log N (through fig5 at 2048)'
unset multiplot
EOF

# ---------------------------------------------------------------- profile, doc
BIN=$BIN WORK=$WORK "$OUT/profile.sh" | tee -a "$LOG"
machine end
T_END=$EPOCHREALTIME
echo "bench_elapsed_s=$(awk -v a="$T_START" -v b="$T_END" 'BEGIN { printf "%.0f", b - a }')" >>"$WORK/machine.txt"
cp "$WORK/machine.txt" "$OUT/machine.txt"
mkdir -p "$ROOT/docs"
"$OUT/mkdoc.sh" "$OUT/results.csv" "$OUT/profile.csv" "$OUT/machine.txt" >"$ROOT/docs/performance.md"
echo "bench: wrote bench/results.csv, bench/work_precision.png, bench/cost_vs_cells.png," \
  "bench/profile.csv, docs/performance.md in $(grep bench_elapsed_s "$OUT/machine.txt" | cut -d= -f2) s" | tee -a "$LOG"
