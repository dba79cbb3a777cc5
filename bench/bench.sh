#!/usr/bin/env bash
# bench/bench.sh - the softlevel benchmark (not a test: nothing here fails on a slow machine).
#
#   make bench                      full benchmark (about 25 min on 2 cores)
#   make bench BENCH_QUICK=1        smoke version: fewer points, 2 reps, coarse references
#   make bench BENCH_ONLY=physics   only the set-aside physics (bench/physics.sh), into
#                                   BENCH_WORK; bench/ and docs/ are left as they are
#
# Environment: BIN (softlevel binary), ERR (the sl_err helper), BENCH_REPS (timed runs per
# point; default 5 for the small sweeps, 3 for the work-precision and cost sweeps, 2 at
# >= 131072 cells), BENCH_QUICK, BENCH_WORK (scratch directory, wiped at the start; default
# build/bench), BENCH_ONLY (empty: everything; physics: only the rows of bench/physics.sh,
# its chart and a docs page merged with the committed bench/results.csv, all written into
# BENCH_WORK), BENCH_DRY_ORDER4=1 (only while `[grid] order` does not exist: run the
# order-4 series with the second-order scheme, labelled as a dry run everywhere, to test
# the tooling).
#
# Series ("scheme" column of results.csv):
#   o2, o4  this softlevel with [grid] order = 2 or 4 written into the deck
#   def     this softlevel on the deck as it is (its default order and tolerances)
#   v010    softlevel 0.1.0 (commit V010_COMMIT of this repository), built from
#           `git archive` into build/v0.1.0-src/; skipped (and said so) when the
#           commit is not in this clone's history (shallow clone, source archive)
# Sweeps ("sweep" column):
#   ref      converged references: order 4 (o2 while order 4 does not exist) at the
#            finest count and REF_RTOL, and the checks of that reference (order 4 at
#            1/2 and 1/4 of the count, order 2 at the finest count)
#   default  each work-precision deck as it is, this softlevel and 0.1.0
#   wp       work-precision: every (cells, rtol) of WP_CELLS x WP_RTOLS (fig5) or
#            WP_CELLS_HARD x WP_RTOLS_HARD (hard decks), o2, o4, v010
#   cost     fig5 at COST_CELLS (up to 262144), outputs COST_OUTPUTS only: cost per
#            step, peak RSS, Krylov/Newton against N
#   tiny     fig5 at TINY_CELLS with COST_OUTPUTS: the RSS and start-up of a run
#            that holds almost no data
#   oref, rtol, cells, linref, io   the earlier sweeps of five variants of the paper's
#            deck (scheme def), kept as they were
#   phys, physref, physdef, physchk   the set-aside physics of issue 18 (compressible
#            layer, full curvature, the layer's response time): bench/physics.sh
#
# Writes bench/results.csv, bench/work_precision.png, bench/work_precision_physics.png,
# bench/cost_vs_cells.png, bench/rtol_sweep.png,
# bench/machine.txt, then runs bench/profile.sh (bench/profile.csv) and
# bench/mkdoc.sh (docs/performance.md).  Everything is regenerated from scratch.
set -euo pipefail
export LC_ALL=C

ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
BIN=${BIN:-$ROOT/bin/softlevel}
ERR=${ERR:-$ROOT/build/sl_err}
SPECTRAL=${SPECTRAL:-$ROOT/build/spectral}
TESTS=${TESTS:-$ROOT/build/test_all}
QUICK=${BENCH_QUICK:-0}
[ "$QUICK" = 0 ] && QUICK=""
ONLY=${BENCH_ONLY:-}
case $ONLY in "" | physics) ;; *) echo "bench: BENCH_ONLY must be empty or physics, got '$ONLY'" >&2; exit 1 ;; esac
DRY4=${BENCH_DRY_ORDER4:-0}
[ "$DRY4" = 0 ] && DRY4=""
WORK=${BENCH_WORK:-$ROOT/build/bench}
OUT=$ROOT/bench
TEMPLATE=$ROOT/inputs/paper_fig5.deck
HARD=$ROOT/inputs/hard
V010_COMMIT=d168b41 # softlevel 0.1.0
V010_DIR=$ROOT/build/v0.1.0-src

[ -x "$BIN" ] || { echo "bench: $BIN not built (make)" >&2; exit 1; }
[ -x "$ERR" ] || { echo "bench: $ERR not built (make $ERR)" >&2; exit 1; }
if [ -n "${BENCH_REPS:-}" ]; then
  [[ "$BENCH_REPS" =~ ^[1-9][0-9]*$ ]] || { echo "bench: BENCH_REPS must be a positive integer" >&2; exit 1; }
  REPS=$BENCH_REPS WP_REPS=$BENCH_REPS BIG_REPS=$BENCH_REPS
elif [ -n "$QUICK" ]; then
  REPS=2 WP_REPS=2 BIG_REPS=1
else
  REPS=5 WP_REPS=3 BIG_REPS=2
fi
BIG_CELLS=131072 # from here on: no warm-up run, BIG_REPS timed runs

# Sweeps.  The full set is what the targets in docs/performance.md refer to.
if [ -n "$QUICK" ]; then
  RTOLS="1e-3 1e-6 1e-9"
  CELLS="256 2048 16384"
  REF_CELLS=8192 REF_RTOL=1e-9
  WP_DECKS="fig5 thin_layer"
  WP_CELLS="256 1024 4096"
  WP_RTOLS="1e-4 1e-7"
  WP_CELLS_HARD=$WP_CELLS WP_RTOLS_HARD=$WP_RTOLS
  CREF_CELLS_FIG5=8192 CREF_CELLS_HARD=8192 CREF_RTOL=1e-9
  COST_CELLS="2048 16384"
else
  RTOLS="1e-3 1e-4 1e-5 1e-6 1e-7 1e-8 1e-9"
  CELLS="256 512 1024 2048 4096 8192 16384"
  REF_CELLS=16384 REF_RTOL=1e-10
  WP_DECKS="fig5 thin_layer very_soft"
  WP_CELLS="256 512 1024 2048 4096 8192 16384"
  WP_RTOLS="1e-3 1e-4 1e-5 1e-6 1e-7 1e-8"
  WP_CELLS_HARD="256 512 1024 2048 4096 8192"
  WP_RTOLS_HARD="1e-3 1e-5 1e-7"
  CREF_CELLS_FIG5=65536 CREF_CELLS_HARD=32768 CREF_RTOL=1e-10
  COST_CELLS="2048 8192 32768 262144"
fi
COST_OUTPUTS="1 s, 1e5 s"
TINY_CELLS=64
RTOL_SWEEP_CELLS=2048
CELL_SWEEP_RTOL=1e-6
CASES="fig5 linearised rigid verysoft dragoff"

rm -rf "$WORK"
mkdir -p "$WORK/decks" "$WORK/runs" "$WORK/plot"
LOG=$WORK/bench.log
: >"$LOG"
T_START=$EPOCHREALTIME
LOAD_MAX=0

# ---------------------------------------------------------------- machine
# Whether the machine was quiet is judged on the CPU that other processes
# took while the bench ran: the machine's busy time (/proc/stat: user, nice,
# system, irq, softirq, steal) less the bench's own (the shell's and its
# waited-for children's, from `times`, run in this shell: a subshell's are
# zero).  The load average cannot tell: it counts the bench's own running
# point, about 1, and lags by a minute.
busy_s() { # the machine's busy CPU time since boot, s
  awk -v hz="$(getconf CLK_TCK)" '$1 == "cpu" { printf "%.2f", ($2 + $3 + $4 + $7 + $8 + $9) / hz; exit }' /proc/stat
}
own_cpu_s() { # OWN_CPU = this shell's CPU and its reaped children's, s (not in $(...))
  times >"$WORK/times.$$"
  OWN_CPU=$(awk '{ for (i = 1; i <= NF; i++) { split($i, a, /[ms]/); t += 60 * a[1] + a[2] } }
       END { printf "%.2f", t }' "$WORK/times.$$")
  rm -f "$WORK/times.$$"
}
machine() { # $1 = start|end
  if [ "$1" = start ]; then
    {
      echo "date_start=$(date -u '+%Y-%m-%d %H:%M:%S UTC')"
      echo "nproc=$(nproc)"
      echo "cpu_model=$(lscpu | awk -F: '/^Model name/ {gsub(/^[ \t]+/, "", $2); print $2; exit}')"
      echo "mem_total=$(awk '/^MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)"
      echo "kernel=$(uname -sr)"
      echo "load_start=$(cut -d' ' -f1-3 /proc/loadavg)"
      own_cpu_s
      BUSY0=$(busy_s) OWN0=$OWN_CPU WALL0=$EPOCHREALTIME
      echo "git_commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
      echo "git_dirty=$(git status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo yes || echo no)"
      echo "git_branch=$(git rev-parse --abbrev-ref HEAD 2>/dev/null || echo unknown)"
      echo "softlevel_version=$("$BIN" --version)"
      echo "cc=$(${CC:-cc} --version | head -1)"
      echo "reps=$REPS"
      echo "wp_reps=$WP_REPS"
      echo "big_reps=$BIG_REPS"
      echo "big_cells=$BIG_CELLS"
      echo "quick=${QUICK:-0}"
      echo "ref_cells=$REF_CELLS"
      echo "ref_rtol=$REF_RTOL"
      echo "cref_rtol=$CREF_RTOL"
      echo "wp_decks=$WP_DECKS"
      echo "wp_cells=$WP_CELLS"
      echo "wp_rtols=$WP_RTOLS"
      echo "wp_cells_hard=$WP_CELLS_HARD"
      echo "wp_rtols_hard=$WP_RTOLS_HARD"
      echo "cost_cells=$COST_CELLS"
      echo "cost_outputs=$COST_OUTPUTS"
      echo "tiny_cells=$TINY_CELLS"
    } >"$WORK/machine.txt"
  else
    {
      echo "load_end=$(cut -d' ' -f1-3 /proc/loadavg)"
      echo "load_max=$LOAD_MAX"
      local busy own
      own_cpu_s
      busy=$(busy_s) own=$OWN_CPU
      # others' CPU, and over the bench's wall time the mean number of cores they kept busy
      awk -v b0="$BUSY0" -v b1="$busy" -v o0="$OWN0" -v o1="$own" -v w0="$WALL0" \
        -v w1="$EPOCHREALTIME" 'BEGIN { d = (b1 - b0) - (o1 - o0); if (d < 0) d = 0
          printf "others_cpu_s=%.1f\nothers_load=%.3f\nbench_cpu_s=%.1f\n", d, d / (w1 - w0), o1 - o0 }'
      echo "date_end=$(date -u '+%Y-%m-%d %H:%M:%S UTC')"
    } >>"$WORK/machine.txt"
  fi
}
machine start
mach() { echo "$1=$2" >>"$WORK/machine.txt"; }

# ---------------------------------------------------------------- softlevel 0.1.0
# Built once from the repository's own history into build/v0.1.0-src (kept between
# bench runs; rebuilt when the stamp does not name the commit).  No history: skipped.
BIN010=""
if [ -n "$ONLY" ]; then
  mach v010 "not run (BENCH_ONLY=$ONLY)"
elif full=$(git -C "$ROOT" rev-parse --verify --quiet "$V010_COMMIT^{commit}" 2>/dev/null); then
  if [ ! -x "$V010_DIR/bin/softlevel" ] || [ "$(cat "$V010_DIR/.bench_commit" 2>/dev/null)" != "$full" ]; then
    echo "bench: building softlevel 0.1.0 ($V010_COMMIT) in $V010_DIR" | tee -a "$LOG"
    rm -rf "$V010_DIR" "$V010_DIR.tmp"
    mkdir -p "$V010_DIR.tmp"
    git -C "$ROOT" archive "$full" | tar -x -C "$V010_DIR.tmp"
    # its own Makefile's defaults, not this run's environment (BIN, BUILD, make's flags)
    if env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -C "$V010_DIR.tmp" -j"$(nproc)" BIN=bin BUILD=build OPT=-O3 CC=cc \
      bin/softlevel >>"$LOG" 2>&1; then
      echo "$full" >"$V010_DIR.tmp/.bench_commit"
      mv "$V010_DIR.tmp" "$V010_DIR"
    else
      echo "bench: building softlevel 0.1.0 failed (see $LOG); the 0.1.0 series is skipped" | tee -a "$LOG"
      mach v010 "build of $V010_COMMIT failed"
    fi
  fi
  [ -x "$V010_DIR/bin/softlevel" ] && [ -f "$V010_DIR/.bench_commit" ] && BIN010=$V010_DIR/bin/softlevel
  [ -n "$BIN010" ] && mach v010 "$V010_COMMIT: $("$BIN010" --version)"
else
  echo "bench: commit $V010_COMMIT (softlevel 0.1.0) is not in this clone's history (shallow clone or" \
    "source archive): the 0.1.0 series is skipped" | tee -a "$LOG"
  mach v010 "commit $V010_COMMIT not in this clone's history (shallow clone or source archive): skipped"
fi

# ---------------------------------------------------------------- decks
# base_deck CASE [SCHEME] > text: the Fig. 5 template with the case's changes, or a hard
# deck; for v010 the deck of the 0.1.0 tree where it has one (the same physics; a deck
# of today may use keys or values 0.1.0 does not know, such as rtol = auto).
src_deck() { # CASE SCHEME -> path of the deck file
  local f=$TEMPLATE
  case $1 in fig5 | accref | linearised | rigid | verysoft | dragoff | wsl | wsn | nu03 | nu03lin | nu03linm | curvs | curvrs | viscq | viscm | viscs) ;;
  *) f=$HARD/$1.deck ;;
  esac
  if [ "${2:-}" = v010 ] && [ -f "$V010_DIR/${f#"$ROOT"/}" ]; then f=$V010_DIR/${f#"$ROOT"/}; fi
  echo "$f"
}
base_deck() {
  local c=$1 src
  local sedargs=(-e '')
  src=$(src_deck "$c" "${2:-}")
  case $c in
  fig5 | accref) ;;
  linearised) sedargs=(-e 's/^mobility[ =].*/mobility = linear/' -e 's/^drag[ =].*/drag     = linear/') ;;
  rigid) sedargs=(-e 's/^type[ =].*/type  = rigid/' -e '/^mu[ =]/d' -e '/^E[ =]/d' -e '/^s0[ =]/d') ;;
  verysoft) sedargs=(-e 's/^mu[ =].*/mu    = 1 kPa/') ;;
  dragoff) sedargs=(-e 's/^drag[ =].*/drag     = off/') ;;
  wsl) sedargs=(-e '/^drag[ =]/a wall_shear = linear') ;;
  wsn) sedargs=(-e '/^drag[ =]/a wall_shear = nonlinear') ;;
  nu03 | nu03lin | nu03linm | curvs | curvrs | viscq | viscm | viscs) phys_sedargs "$c" ;; # bench/physics.sh
  *)
    [ -f "$src" ] || { echo "bench: unknown case $c (no $HARD/$c.deck)" >&2; exit 1; }
    cat "$src"
    return
    ;;
  esac
  sed "${sedargs[@]}" "$src"
}

# edit_deck CELLS RTOL ORDER OUTPUTS < deck > deck: set [grid] cells and order,
# [solver] rtol and [time] outputs (replacing first/last/count); an empty value keeps
# the deck's own.  The old lines (and their indented continuation lines) are dropped and
# the new ones written right under the section header, or in a new section at the end.
edit_deck() {
  awk -v cells="$1" -v rtol="$2" -v order="$3" -v outs="$4" '
    function emit(s) {
      if (s == "grid") { if (cells != "") print "cells = " cells; if (order != "") print "order = " order; g = 1 }
      if (s == "solver") { if (rtol != "") print "rtol = " rtol; v = 1 }
      if (s == "time") { if (outs != "") print "outputs = " outs; t = 1 }
    }
    /^[ \t]*\[[^]]*\]/ { print; sec = $0; sub(/^[ \t]*\[[ \t]*/, "", sec); sub(/[ \t]*\].*$/, "", sec); emit(sec); cont = 0; next }
    cont && /^[ \t]+[^ \t#;]/ { next }
    { cont = 0; k = "" }
    /^[ \t]*[A-Za-z_0-9]+[ \t]*=/ { k = $0; sub(/^[ \t]*/, "", k); sub(/[ \t]*=.*$/, "", k) }
    (sec == "grid" && ((k == "cells" && cells != "") || (k == "order" && order != ""))) ||
    (sec == "solver" && k == "rtol" && rtol != "") ||
    (sec == "time" && outs != "" && (k == "outputs" || k == "first" || k == "last" || k == "count")) { cont = 1; next }
    { print }
    END {
      if (!g && (cells != "" || order != "")) { print "[grid]"; emit("grid") }
      if (!v && rtol != "") { print "[solver]"; emit("solver") }
      if (!t && outs != "") { print "[time]"; emit("time") }
    }'
}

# Check the template still has the lines the cases edit.
for k in cells rtol mobility drag type mu s0 h2; do
  grep -q "^$k[ =]" "$TEMPLATE" || { echo "bench: $TEMPLATE has no '$k' line to edit" >&2; exit 1; }
done
chk=$("$BIN" check "$TEMPLATE" 2>&1) || { echo "$chk" >&2; exit 1; }

# Is `[grid] order` a key of this softlevel?  yes: o2 and o4 decks say order = 2 | 4.
# no: o2 decks have no order line (the only scheme), o4 is skipped, or with
# BENCH_DRY_ORDER4=1 run as order 2 and labelled "dry" (testing the tooling only).
base_deck fig5 | edit_deck "" "" 4 "" >"$WORK/decks/order_probe.deck"
if "$BIN" check "$WORK/decks/order_probe.deck" >/dev/null 2>&1; then
  ORDER4=yes
elif [ -n "$DRY4" ]; then
  ORDER4=dry
else
  ORDER4=no
fi
mach order4 "$ORDER4"
echo "bench: fourth-order scheme: $ORDER4" | tee -a "$LOG"
# order_of SCHEME -> value of the order line ("" = none); "skip" = not measurable
order_of() {
  case $1 in
  o2) [ "$ORDER4" = yes ] && echo 2 || echo "" ;;
  o4) case $ORDER4 in yes) echo 4 ;; dry) echo "" ;; *) echo skip ;; esac ;;
  def) echo "" ;;
  v010) [ -n "$BIN010" ] && echo "" || echo skip ;;
  esac
}
# The best scheme available: the converged references use it.
if [ "$ORDER4" = no ]; then REFS=o2; else REFS=o4; fi
mach ref_scheme "$REFS"

# ---------------------------------------------------------------- helpers
jget() { # FILE KEY -> value of "KEY": in summary.json (first match)
  awk -v k="\"$2\":" '{ i = index($0, k); if (i) { s = substr($0, i + length(k)); gsub(/^[ \t]+/, "", s);
        sub(/[,}].*$/, "", s); gsub(/"/, "", s); print s; exit } }' "$1"
}

stats() { # list of numbers -> "median min max"
  tr ' ' '\n' | awk 'NF { v[++n] = $1 } END {
    if (!n) { print "  "; exit }
    for (i = 2; i <= n; i++) { x = v[i]; j = i - 1; while (j > 0 && v[j] > x) { v[j + 1] = v[j]; j-- } v[j + 1] = x }
    med = (n % 2) ? v[(n + 1) / 2] : 0.5 * (v[n / 2] + v[n / 2 + 1]);
    printf "%.6f %.6f %.6f\n", med, v[1], v[n] }'
}

wp_axes() { # XLABEL -> the log-log axes of a work-precision chart, as gnuplot lines
  cat <<EOF
set datafile missing '?'
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set grid
set key bottom left font ',9' spacing 1.1
set xlabel '$1'
set ylabel 'max |h - h_{ref}| over x and the output times [h_2]'
EOF
}

load_sample() { # keeps the largest 1-min load average seen at a point
  local l
  l=$(cut -d' ' -f1 /proc/loadavg)
  LOAD_MAX=$(awk -v a="$LOAD_MAX" -v b="$l" 'BEGIN { print (b > a) ? b : a }')
  LOAD_NOW=$l
}

# run_once EXE CMD DECK DIR -> sets RC, WALL (external, s), CPU (user+sys of the child, s)
TIMEFORMAT='%3U %3S'
run_once() {
  local exe=$1 cmd=$2 deck=$3 dir=$4 t0 t1 tf=$WORK/time.$$
  RC=0
  t0=$EPOCHREALTIME
  { time "$exe" "$cmd" "$deck" -o "$dir" --force -q >>"$LOG" 2>&1; } 2>"$tf" || RC=$?
  t1=$EPOCHREALTIME
  WALL=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.6f", b - a }')
  CPU=$(tail -n 1 "$tf" | awk '{ printf "%.3f", $1 + $2 }')
  rm -f "$tf"
}

COLS="case,scheme,sweep,command,cells,rtol,outputs,reps,status,wall_median_s,wall_min_s,wall_max_s,cpu_median_s,inproc_wall_median_s,inproc_cpu_median_s,peak_rss_kB,steps,rhs_evals,newton_iters,krylov_iters,prec_setups,prec_solves,err_test_fails,newton_conv_fails,krylov_conv_fails,jtimes_evals,rhs_evals_jtimes,inner_iters,krylov_per_newton,time_per_step_ms,load_1min,h2_m,err_max_h2,err_rms_h2,err_t_at_max_s,err_reference,err_samegrid_max_h2,grid_order"
CSV=$WORK/results.csv
echo "$COLS" >"$CSV"
declare -A DONE # run id -> "reps|csv fields after the sweep column" (a point asked for twice)

# point CASE SCHEME SWEEP CMD CELLS RTOL NREPS
# Globals read: P_NOWARM (non-empty: no warm-up run, the timed runs leave the outputs),
# P_OUTS (outputs to set, "" = the deck's; reported as "deck" or "few"),
# P_DECK (use this deck file as it is: the default runs; CELLS and RTOL are then read
# from summary.json), P_EREF (a run directory: error of h against it, restricted to this
# grid), P_SREF (a run directory on the same grid: the time error alone).
# Measures the point, leaves its outputs in $WORK/runs/<id>/ (PDIR, "" if skipped) and
# appends a row to results.csv.
#
# points_alternating "ARGS OF POINT" "ARGS OF POINT" ...: the same for several points,
# with their timed runs taken in turn (A B A B ...) after the warm-ups, so that a change
# of the machine's load falls on all of them alike: for the ratios of the targets.
#
# Phases, per slot i: pt_prep (deck, directory; skipped or already measured?), pt_warm,
# pt_rep (one timed run), pt_emit (statistics, counters, error; the row).
declare -A PT
pt_prep() { # SLOT CASE SCHEME SWEEP CMD CELLS RTOL NREPS -> PT[i,state] = run|done|skip
  local i=$1 c=$2 sch=$3 sw=$4 cmd=$5 n=$6 rt=$7 nr=$8 ord exe id deck dir key otag=deck
  PT[$i,c]=$c PT[$i,sch]=$sch PT[$i,sw]=$sw PT[$i,cmd]=$cmd PT[$i,n]=$n PT[$i,rt]=$rt PT[$i,nr]=$nr
  PT[$i,dir]="" PT[$i,state]=skip
  ord=$(order_of "$sch")
  if [ "$ord" = skip ]; then
    printf 'bench: %-10s %-4s %-7s %6s cells rtol %-6s skipped (scheme not available)\n' "$c" "$sch" "$sw" "$n" "$rt" | tee -a "$LOG"
    return 0
  fi
  exe=$BIN
  [ "$sch" = v010 ] && exe=$BIN010
  [ -n "${P_OUTS:-}" ] && otag=few
  if [ -n "${P_DECK:-}" ]; then
    id="${c}_${sch}_${cmd}_asis"
    deck=$WORK/decks/$id.deck
    cp "$P_DECK" "$deck"
  else
    id="${c}_${sch}_${cmd}_n${n}_rtol${rt}_${otag}"
    deck=$WORK/decks/$id.deck
    # rtol "-": the deck's own (softlevel linear has none)
    [ -f "$deck" ] || base_deck "$c" "$sch" | edit_deck "$n" "${rt#-}" "$ord" "${P_OUTS:-}" >"$deck"
  fi
  dir=$WORK/runs/$id
  key="$id|${P_EREF:-}|${P_SREF:-}"
  PT[$i,exe]=$exe PT[$i,deck]=$deck PT[$i,dir]=$dir PT[$i,key]=$key PT[$i,otag]=$otag
  PT[$i,walls]="" PT[$i,cpus]="" PT[$i,iwalls]="" PT[$i,icpus]="" PT[$i,rss]=0 PT[$i,st]=ok
  PT[$i,eref]=${P_EREF:-} PT[$i,sref]=${P_SREF:-} PT[$i,asis]=${P_DECK:+1}
  if [ -n "${DONE[$key]:-}" ] && [ "${DONE[$key]%%|*}" -ge "$nr" ]; then
    PT[$i,state]=done
    return 0
  fi
  PT[$i,state]=run
  # warm-up run (page cache, libraries); its outputs are kept for the error and counters.
  # From BIG_CELLS on there is none: the timed runs write into the point's directory.
  PT[$i,warm]=1 PT[$i,tdir]=$dir.t
  if [ -n "${P_NOWARM:-}" ] || { [ -z "${P_DECK:-}" ] && [ "$n" -ge "$BIG_CELLS" ]; }; then
    PT[$i,warm]=0 PT[$i,tdir]=$dir
  fi
}
pt_warm() {
  local i=$1
  [ "${PT[$i,state]}" = run ] && [ "${PT[$i,warm]}" = 1 ] || return 0
  run_once "${PT[$i,exe]}" "${PT[$i,cmd]}" "${PT[$i,deck]}" "${PT[$i,dir]}"
  [ "$RC" = 0 ] || PT[$i,st]="exit$RC"
  return 0
}
pt_rep() {
  local i=$1 td rr
  [ "${PT[$i,state]}" = run ] || return 0
  td=${PT[$i,tdir]}
  run_once "${PT[$i,exe]}" "${PT[$i,cmd]}" "${PT[$i,deck]}" "$td"
  [ "$RC" = 0 ] || PT[$i,st]="exit$RC"
  PT[$i,walls]+=" $WALL"
  PT[$i,cpus]+=" $CPU"
  if [ -f "$td/summary.json" ]; then
    PT[$i,iwalls]+=" $(jget "$td/summary.json" wall_s)"
    PT[$i,icpus]+=" $(jget "$td/summary.json" cpu_s)"
    rr=$(jget "$td/summary.json" peak_rss_kB)
    rr=${rr%.*}
    if [ "${rr:-0}" -gt "${PT[$i,rss]}" ]; then PT[$i,rss]=$rr; fi
  fi
  return 0
}
pt_emit() {
  local i=$1 c=${PT[$1,c]} sch=${PT[$1,sch]} sw=${PT[$1,sw]} cmd=${PT[$1,cmd]} n=${PT[$1,n]} rt=${PT[$1,rt]} nr=${PT[$1,nr]}
  local dir=${PT[$1,dir]} key=${PT[$1,key]:-} st=${PT[$1,st]:-} eref=${PT[$1,eref]:-} sref=${PT[$1,sref]:-}
  PDIR=$dir
  case ${PT[$i,state]} in
  skip) return 0 ;;
  done)
    echo "$c,$sch,$sw,${DONE[$key]#*|}" >>"$CSV"
    printf 'bench: %-10s %-4s %-7s %6s cells rtol %-6s (measured above)\n' "$c" "$sch" "$sw" "$n" "$rt" | tee -a "$LOG"
    return 0
    ;;
  esac
  [ "${PT[$i,warm]}" = 1 ] && rm -rf "$dir.t"
  local sj=$dir/summary.json w c_ iw ic k v vals=""
  w=$(echo "${PT[$i,walls]}" | stats)
  c_=$(echo "${PT[$i,cpus]}" | stats | cut -d' ' -f1)
  iw=$(echo "${PT[$i,iwalls]}" | stats | cut -d' ' -f1)
  ic=$(echo "${PT[$i,icpus]}" | stats | cut -d' ' -f1)
  if [ -f "$sj" ]; then
    [ "$(jget "$sj" status)" != ok ] && st=$(jget "$sj" status)
    if [ -n "${PT[$i,asis]}" ]; then
      n=$(jget "$sj" cells)
      rt=$(awk -v r="$(jget "$sj" rtol)" 'BEGIN { printf "%g", r }')
    fi
  else
    st=${st/#ok/nosummary}
  fi
  for k in steps rhs_evals newton_iters krylov_iters prec_setups prec_solves err_test_fails \
    newton_conv_fails krylov_conv_fails jtimes_evals rhs_evals_jtimes inner_iters krylov_per_newton; do
    v=""
    [ -f "$sj" ] && v=$(jget "$sj" "$k")
    vals+=",${v}"
  done
  local steps tps="" h2="" e="" ref="" same="" ecols=",," go pa=()
  # order-4 runs write point values: sl_err turns them back into cell averages
  go=$([ -f "$sj" ] && jget "$sj" order || true)
  go=${go:-2}
  [ "$go" = 4 ] && pa+=(--a-points)
  [ -n "$eref" ] && [ "$(jget "$eref/summary.json" order)" = 4 ] && pa+=(--ref-points)
  steps=$([ -f "$sj" ] && jget "$sj" steps || true)
  [ -n "$steps" ] && [ "$steps" != 0 ] && tps=$(awk -v w="${w%% *}" -v s="$steps" 'BEGIN { printf "%.6f", 1e3 * w / s }')
  [ -f "$dir/deck.ini" ] && h2=$(awk -F= '/^h2[ =]/ {gsub(/[ \t]/, "", $2); print $2 + 0; exit}' "$dir/deck.ini")
  if [ -n "$h2" ] && [ -f "$dir/profiles.csv" ]; then
    if [ -n "$eref" ]; then
      ref=${eref##*/}
      e=$("$ERR" "$dir/profiles.csv" "$eref/profiles.csv" "$h2" "${pa[@]}" 2>>"$LOG" || true)
      # shellcheck disable=SC2086
      [ -n "$e" ] && ecols=$(set -- $e && echo "$1,$2,$3")
    fi
    if [ -n "$sref" ]; then
      local ps=()
      [ "$go" = 4 ] && ps=(--a-points --ref-points) # same grid, same scheme
      same=$("$ERR" "$dir/profiles.csv" "$sref/profiles.csv" "$h2" "${ps[@]}" 2>>"$LOG" | cut -d' ' -f1 || true)
    fi
  fi
  local rest="$cmd,$n,$rt,${PT[$i,otag]},$nr,$st,${w// /,},$c_,$iw,$ic,${PT[$i,rss]}$vals,$tps,$LOAD_NOW,$h2,$ecols,$ref,$same,$go"
  echo "$c,$sch,$sw,$rest" >>"$CSV"
  DONE[$key]="$nr|$rest"
  printf 'bench: %-10s %-4s %-7s %6s cells rtol %-6s wall %s s (%s)%s\n' "$c" "$sch" "$sw" "$n" "$rt" "${w%% *}" "$st" \
    "${e:+, err $(echo "$e" | cut -d' ' -f1) h2}" | tee -a "$LOG"
}
point() {
  points_alternating "$*"
}
points_alternating() {
  local i=0 spec
  for spec in "$@"; do
    # shellcheck disable=SC2086
    pt_prep "$i" $spec
    i=$((i + 1))
  done
  points_prepared "$i"
}
points_prepared() { # NSLOTS: slots 0 .. NSLOTS-1 prepared by pt_prep (each with its own P_*)
  local i r nmax=0 np=$1
  load_sample
  for ((i = 0; i < np; i++)); do
    if [ "${PT[$i,state]}" = run ] && [ "${PT[$i,nr]}" -gt "$nmax" ]; then nmax=${PT[$i,nr]}; fi
  done
  for ((i = 0; i < np; i++)); do pt_warm "$i"; done
  for ((r = 0; r < nmax; r++)); do
    for ((i = 0; i < np; i++)); do if [ "$r" -lt "${PT[$i,nr]}" ]; then pt_rep "$i"; fi; done
  done
  for ((i = 0; i < np; i++)); do pt_emit "$i"; done
}
reset_p() { P_OUTS="" P_DECK="" P_EREF="" P_SREF="" P_NOWARM=""; }

# ref_points CASE SWEEP NREF: the converged reference of CASE (REFS on NREF cells at
# CREF_RTOL, no warm-up) into REFDIR, then its checks against it: the same scheme on NREF/2
# and NREF/4 cells and the other order on NREF (mkdoc's ref_line reads the four).
ref_points() {
  local c=$1 sw=$2 nref=$3
  echo "bench: converged reference of $c ($REFS, $nref cells, rtol $CREF_RTOL)" | tee -a "$LOG"
  reset_p
  P_NOWARM=1
  point "$c" "$REFS" "$sw" run "$nref" "$CREF_RTOL" 1
  REFDIR=$PDIR
  P_EREF=$REFDIR
  point "$c" "$REFS" "$sw" run $((nref / 2)) "$CREF_RTOL" 1
  point "$c" "$REFS" "$sw" run $((nref / 4)) "$CREF_RTOL" 1
  if [ "$REFS" != o2 ]; then point "$c" o2 "$sw" run "$nref" "$CREF_RTOL" 1; fi
}
reset_p

# The set-aside physics of issue 18: its decks (phys_sedargs), rows (run_physics) and
# chart (plot_physics).
# shellcheck source=bench/physics.sh
. "$OUT/physics.sh"

if [ -z "$ONLY" ]; then
# ---------------------------------------------------------------- converged references
# Per work-precision deck: the best scheme at CREF cells and CREF_RTOL is the reference
# of every error of that deck.  Its checks: the same scheme at 1/2 and 1/4 of the cells
# (their differences to the reference fall at the scheme's observed order if the
# reference is converged) and the second-order scheme at the finest count.
declare -A CREF
for d in $WP_DECKS; do
  nref=$CREF_CELLS_HARD
  [ "$d" = fig5 ] && nref=$CREF_CELLS_FIG5
  ref_points "$d" ref "$nref"
  CREF[$d]=$REFDIR
done
mach cref_cells_fig5 "$CREF_CELLS_FIG5"
mach cref_cells_hard "$CREF_CELLS_HARD"

# ---------------------------------------------------------------- default runs, work-precision
for d in $WP_DECKS; do
  reset_p
  P_EREF=${CREF[$d]}
  # each version on its own default deck (0.1.0's as of its commit)
  P_DECK=$(src_deck "$d" def)
  pt_prep 0 "$d" def default run 0 0 "$WP_REPS"
  P_DECK=$(src_deck "$d" v010)
  pt_prep 1 "$d" v010 default run 0 0 "$WP_REPS"
  points_prepared 2
  P_DECK=""
  for sch in o2 o4 v010; do
    wc=$WP_CELLS_HARD wr=$WP_RTOLS_HARD
    [ "$d" = fig5 ] && wc=$WP_CELLS wr=$WP_RTOLS
    for n in $wc; do
      for rt in $wr; do point "$d" "$sch" wp run "$n" "$rt" "$WP_REPS"; done
    done
  done
done

# ---------------------------------------------------------------- wall shear at order 4
# fig5 with [model] wall_shear = linear (case wsl) and nonlinear (wsn), the deck otherwise as
# it is (order 4, rtol auto): the error against a converged run of the same physics (REFS at
# SHEAR_REF_CELLS = 8x the deck's cells, CREF_RTOL), and the wall against the deck with
# wall_shear = off (case fig5off: inputs/paper_fig5.deck itself), the three timed in turn.
SHEAR_REF_CELLS=16384
[ -n "$QUICK" ] && SHEAR_REF_CELLS=8192
mach shear_ref_cells "$SHEAR_REF_CELLS"
declare -A SHREF
for c in wsl wsn; do
  reset_p
  P_NOWARM=1
  point "$c" "$REFS" ref run "$SHEAR_REF_CELLS" "$CREF_RTOL" 1
  SHREF[$c]=$PDIR
  base_deck "$c" >"$WORK/decks/${c}_src.deck"
done
reset_p
P_DECK=$TEMPLATE P_EREF=${CREF[fig5]:-}
pt_prep 0 fig5off def shear run 0 0 "$REPS"
P_DECK=$WORK/decks/wsl_src.deck P_EREF=${SHREF[wsl]}
pt_prep 1 wsl def shear run 0 0 "$REPS"
P_DECK=$WORK/decks/wsn_src.deck P_EREF=${SHREF[wsn]}
pt_prep 2 wsn def shear run 0 0 "$REPS"
points_prepared 3
reset_p

# ---------------------------------------------------------------- accuracy = X, check
# [solver] accuracy = X on the default physics (fig5 without its cells and rtol lines:
# accuracy picks them), pilots included (sweep acc, case accN for X = 1e-N); mkdoc compares
# each with the cheapest wp point that meets X.  Their error is against a reference of the
# same physics on ACC_REF_CELLS (case accref): sl_err averages the reference onto the run's
# grid, which must divide it, and the plans' grids are 2^k x 7-smooth (3360 and 7680 cells
# on the default deck: 53760 = 16 x 3360 = 7 x 7680); a plan on another grid gets no error.
ACC_REF_CELLS=53760
mach acc_ref_cells "$ACC_REF_CELLS"
reset_p
P_NOWARM=1
point accref "$REFS" accref run "$ACC_REF_CELLS" "$CREF_RTOL" 1
ACCREF=$PDIR
for x in 4 5 6; do
  sed -e '/^cells[ =]/d' -e '/^rtol[ =]/d' -e "s/^\[solver\]/[solver]\naccuracy = 1e-$x/" \
    "$TEMPLATE" >"$WORK/decks/acc${x}_src.deck"
  reset_p
  P_DECK=$WORK/decks/acc${x}_src.deck P_EREF=$ACCREF
  point "acc$x" def acc run 0 0 "$REPS"
done
reset_p
# `softlevel check` (the effects report) and `check --no-effects` against one default run,
# CPU time (user + sys of the process), the three timed in turn REPS times.
echo "bench: check against one run" | tee -a "$LOG"
CK_RUN="" CK_PAR="" CK_ALL=""
for r in $(seq 0 "$REPS"); do # run 0 is the warm-up
  ckt() { { time "$BIN" "$@" >>"$LOG" 2>&1; } 2>"$WORK/time.ck" || { echo "bench: $* failed" >&2; exit 1; }
    tail -n 1 "$WORK/time.ck" | awk '{ printf "%.3f", $1 + $2 }'; }
  a=$(ckt run "$TEMPLATE" -o "$WORK/runs/check_run" --force -q)
  b=$(ckt check "$TEMPLATE" --no-effects)
  c=$(ckt check "$TEMPLATE")
  [ "$r" -gt 0 ] && CK_RUN="$CK_RUN $a" CK_PAR="$CK_PAR $b" CK_ALL="$CK_ALL $c"
done
rm -f "$WORK/time.ck"
mach check_run_cpu "$(echo "$CK_RUN" | stats)"
mach check_params_cpu "$(echo "$CK_PAR" | stats)"
mach check_effects_cpu "$(echo "$CK_ALL" | stats)"
# series.csv's w and w_exponent from the order-4 reconstruction against the exact linear
# solution: tests/test_series.c (width_at_fourth_order_against_the_linear_solution) runs the
# linearised deck on 2048 cells, computes the exact values itself and prints each output's
# errors; the bench keeps those of `softlevel run` (the "run" lines) and the test's verdict.
echo "bench: w against the exact linear solution (tests/test_series.c)" | tee -a "$LOG"
W_RC=0
"$TESTS" --filter 'series/width_at_fourth_order_against_the_linear_solution' -j1 \
  >"$WORK/wrow.log" 2>&1 || W_RC=$?
cat "$WORK/wrow.log" >>"$LOG"
read -r W_N W_1 W_MAX W_EXP < <(awk '/^series: run t = / {
    s = $0; sub(/.*rel\. error /, "", s); we = s + 0
    s = $0; sub(/.*\), error /, "", s); ne = s + 0
    n++; if ($5 + 0 == 1) w1 = we; if (we > wm) wm = we; if (ne > nm) nm = ne }
  END { printf "%d %s %s %s\n", n, (w1 == "" ? "nan" : w1), wm + 0, nm + 0 }' "$WORK/wrow.log")
mach w_outputs "$W_N"
mach w_err_1s "$W_1"
mach w_err_max "$W_MAX"
mach w_exponent_err_max "$W_EXP"
mach w_test "$([ "$W_RC" = 0 ] && echo passed || echo "failed ($W_RC)")"

# ---------------------------------------------------------------- the pseudo-spectral peer
# The same equations by a cosine-series method of lines (bench/spectral.c, CVODE BDF with
# a dense modal Jacobian), against the same converged references: bench/spectral.csv.
# Its check: the linearised deck against the linear Fourier solution (softlevel linear).
"$BIN" linear "$ROOT/inputs/fig5_linearised.deck" --set grid.cells=8192 -o "$WORK/spec_linref" \
  -q --force
spec_args=("linearised=$WORK/spec_linref")
for d in $WP_DECKS; do spec_args+=("$d=${CREF[$d]}"); done
echo "bench: the pseudo-spectral peer" | tee -a "$LOG"
SPECTRAL_MODES=${SPECTRAL_MODES:-$([ -n "$QUICK" ] && echo "256 512" || echo "256 512 1024")} \
  SPECTRAL_RTOLS=${SPECTRAL_RTOLS:-$([ -n "$QUICK" ] && echo "1e-6" || echo "1e-4 1e-6")} \
  SPECTRAL=$SPECTRAL ROOT=$ROOT bash "$OUT/spectral.sh" "$WORK/spectral.csv" "${spec_args[@]}" |
  tee -a "$LOG"

fi # [ -z "$ONLY" ]

run_physics

if [ -z "$ONLY" ]; then
# ---------------------------------------------------------------- cost against N
# fig5 with two output times: cost per step, memory and Krylov/Newton up to 262144 cells.
reset_p
P_OUTS=$COST_OUTPUTS
for sch in o2 o4; do
  point fig5 "$sch" tiny run "$TINY_CELLS" "$CELL_SWEEP_RTOL" "$REPS"
  for n in $COST_CELLS; do
    nr=$WP_REPS
    [ "$n" -ge "$BIG_CELLS" ] && nr=$BIG_REPS
    point fig5 "$sch" cost run "$n" "$CELL_SWEEP_RTOL" "$nr"
  done
done

# ---------------------------------------------------------------- earlier sweeps
# Five variants of the paper's deck with this softlevel's defaults (scheme def).
# References: the linear Fourier solution on the same grid (linearised), the converged
# reference above (fig5), else a run at REF_RTOL on REF_CELLS cells; the time error
# alone against a run at REF_RTOL on the same grid (column err_samegrid_max_h2).
echo "bench: earlier sweeps (five variants of the paper's deck, default scheme)" | tee -a "$LOG"
reset_p
declare -A OREF SREF
for n in $(echo "$CELLS $RTOL_SWEEP_CELLS" | tr ' ' '\n' | sort -un); do
  reps=1
  [ "$n" = "${CELLS##* }" ] && reps=$REPS
  point linearised def linref linear "$n" "$CELL_SWEEP_RTOL" "$reps"
  OREF[linearised_$n]=$PDIR
done
for c in $CASES; do
  if [ "$c" = fig5 ]; then
    OREF[$c]=${CREF[fig5]:-}
  elif [ "$c" != linearised ]; then
    P_NOWARM=1
    point "$c" def oref run "$REF_CELLS" "$REF_RTOL" 1
    OREF[$c]=$PDIR
  fi
  P_NOWARM=1
  point "$c" def oref run "$RTOL_SWEEP_CELLS" "$REF_RTOL" 1
  P_NOWARM=""
  SREF[$c]=$PDIR
done
for c in $CASES; do
  for rt in $RTOLS; do
    P_EREF=${OREF[$c]:-} P_SREF=${SREF[$c]}
    [ "$c" = linearised ] && P_EREF=${OREF[linearised_$RTOL_SWEEP_CELLS]}
    [ "$rt" = "$REF_RTOL" ] && P_SREF=""
    point "$c" def rtol run "$RTOL_SWEEP_CELLS" "$rt" "$REPS"
  done
  for n in $CELLS; do
    P_EREF=${OREF[$c]:-} P_SREF=""
    [ "$c" = linearised ] && P_EREF=${OREF[linearised_$n]}
    point "$c" def cells run "$n" "$CELL_SWEEP_RTOL" "$REPS"
  done
done
# The cost of `softlevel linear` at the largest grid: it writes the same files at the
# same times, so its wall time bounds the output cost from above (docs/performance.md).
reset_p
point fig5 def io linear "${CELLS##* }" "$CELL_SWEEP_RTOL" "$REPS"
cp "$CSV" "$OUT/results.csv"
cp "$WORK/spectral.csv" "$OUT/spectral.csv"
fi # [ -z "$ONLY" ]

tag=""
[ -n "$QUICK" ] && tag=" (quick smoke run)"
[ "$ORDER4" = dry ] && tag="$tag (DRY: order-4 series run with the second-order scheme)"
plot_physics
if [ -z "$ONLY" ]; then
# ---------------------------------------------------------------- plots
col() { head -1 "$CSV" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
CW=$(col wall_median_s) CE=$(col err_max_h2) CN=$(col cells) CR=$(col rtol) CS=$(col err_samegrid_max_h2)
CT=$(col time_per_step_ms) CK=$(col krylov_per_newton) CM=$(col peak_rss_kB)
# Work-precision: all points of a series, its front (the points no cheaper point beats),
# and the default runs.
for d in $WP_DECKS; do
  for sch in o2 o4 v010; do
    awk -F, -v d="$d" -v s="$sch" -v W="$CW" -v E="$CE" -v N="$CN" -v R="$CR" \
      '$1 == d && $2 == s && $3 == "wp" && $E != "" && $9 == "ok" { print $W, $E, $N, $R }' "$CSV" |
      sort -g >"$WORK/plot/wp_${d}_$sch.dat"
    awk 'BEGIN { best = 1e300 } $2 < best { best = $2; print }' "$WORK/plot/wp_${d}_$sch.dat" >"$WORK/plot/front_${d}_$sch.dat"
  done
  for sch in def v010; do
    awk -F, -v d="$d" -v s="$sch" -v W="$CW" -v E="$CE" -v N="$CN" -v R="$CR" \
      '$1 == d && $2 == s && $3 == "default" && $E != "" { print $W, $E, $N, $R }' "$CSV" >"$WORK/plot/def_${d}_$sch.dat"
  done
  # the pseudo-spectral peer: wall, error, modes, rtol
  awk -F, -v d="$d" 'NR > 1 && $1 == d && $6 == "ok" { print $7, $12, $2, $3 }' "$OUT/spectral.csv" |
    sort -g >"$WORK/plot/spec_${d}.dat"
done
for sch in o2 o4; do
  awk -F, -v s="$sch" -v N="$CN" -v T="$CT" -v K="$CK" -v M="$CM" \
    '$1 == "fig5" && $2 == s && $3 == "cost" { print $N, $T, $K, 1.024 * $M / $N }' "$CSV" >"$WORK/plot/cost_$sch.dat"
done
for c in $CASES; do
  awk -F, -v c="$c" -v W="$CW" -v E="$CE" -v R="$CR" -v S="$CS" \
    '$1 == c && $2 == "def" && $3 == "rtol" && $E != "" { print $W, $E, $R, ($S == "" ? "?" : $S) }' "$CSV" >"$WORK/plot/rtol_$c.dat"
done
tag=""
[ -n "$QUICK" ] && tag=" (quick smoke run)"
[ "$ORDER4" = dry ] && tag="$tag (DRY: order-4 series run with the second-order scheme)"
ndeck=$(echo "$WP_DECKS" | wc -w)
{
  cat <<EOF
set terminal pngcairo size $((560 * ndeck)),620 enhanced font 'Sans,10'
set output '$OUT/work_precision.png'
$(wp_axes 'median wall time, end to end [s]')
set multiplot layout 1,$ndeck title "Work-precision: fig5 cells {${WP_CELLS// /, }} x rtol {${WP_RTOLS// /, }}; hard decks cells {${WP_CELLS_HARD// /, }} x rtol {${WP_RTOLS_HARD// /, }}${tag}\\nsmall points: every (cells, rtol); lines: the front of each series (no cheaper point is more accurate); large: each deck's default run\\ndotted vertical: 1 s; reference: ${REFS/o/order-} scheme, rtol $CREF_RTOL, finest grid (cell averages compared)"
EOF
  for d in $WP_DECKS; do
    plot="plot"
    sep=" "
    i=0
    for sch in o2 o4 v010; do
      i=$((i + 1))
      f=$WORK/plot/wp_${d}_$sch.dat fr=$WORK/plot/front_${d}_$sch.dat
      case $sch in o2) lab="order 2" ;; o4) lab="order 4" ;; v010) lab="softlevel 0.1.0" ;; esac
      [ "$sch" = o4 ] && [ "$ORDER4" = dry ] && lab="order 4 (DRY: order 2)"
      if [ -s "$f" ]; then
        plot+="$sep'$f' using 1:2 with points pt 6 ps 0.6 lc $i notitle, '$fr' using 1:2 with linespoints lw 2 pt 7 ps 0.8 lc $i title '$lab'"
        sep=", "
      fi
    done
    f=$WORK/plot/spec_${d}.dat
    if [ -s "$f" ]; then
      plot+="$sep'$f' using 1:2 with linespoints lw 2 dt 4 pt 13 ps 1.2 lc rgb 'dark-orange' title 'pseudo-spectral peer (dense modal Jacobian)'"
      sep=", "
    fi
    for sch in def v010; do
      f=$WORK/plot/def_${d}_$sch.dat
      case $sch in def) lab="default run, this softlevel" lc=4 pt=9 ;; v010) lab="default run, 0.1.0" lc=3 pt=5 ;; esac
      if [ -s "$f" ]; then
        plot+="$sep'$f' using 1:2 with points pt $pt ps 2.2 lc $lc title '$lab'"
        sep=", "
      fi
    done
    if [ "$d" = fig5 ]; then
      plot+="$sep 2e-5 with lines dt 2 lc rgb 'gray40' title '2e-5 h_2', 1e-6 with lines dt 3 lc rgb 'gray40' title '1e-6 h_2'"
      echo "set arrow 1 from 1, graph 0 to 1, graph 1 nohead dt 3 lc rgb 'gray40'"
    else
      echo "unset arrow 1"
    fi
    echo "set title '$d' noenhanced"
    [ "$plot" = plot ] && plot="plot 1 with lines notitle"
    echo "$plot"
  done
  echo "unset multiplot"
  cat <<EOF
set terminal pngcairo size 1500,520 enhanced font 'Sans,10'
set output '$OUT/cost_vs_cells.png'
unset arrow 1
set format x '%g'
set format y '%g'
set xlabel 'cells N'
set key top left font ',9'
set multiplot layout 1,3 title "fig5 with outputs {$COST_OUTPUTS}, rtol $CELL_SWEEP_RTOL${tag}"
set title 'wall time per step, end to end'
set ylabel 'ms per step'
nlogn(x) = x * log(x)
EOF
  c2=$(awk '$1 == 2048 { print $2 }' "$WORK/plot/cost_o2.dat")
  c4=$(awk '$1 == 2048 { print $2 }' "$WORK/plot/cost_o4.dat")
  p="plot '$WORK/plot/cost_o2.dat' using 1:2 with linespoints lw 2 pt 7 lc 1 title 'order 2'"
  [ -s "$WORK/plot/cost_o4.dat" ] && p+=", '$WORK/plot/cost_o4.dat' using 1:2 with linespoints lw 2 pt 7 lc 2 title 'order 4'"
  [ -n "$c2" ] && p+=", $c2 * nlogn(x) / nlogn(2048) with lines dt 2 lc 1 title 'N log N through order 2 at 2048', 1.3 * $c2 * nlogn(x) / nlogn(2048) with lines dt 3 lc 1 title '1.3 x that (the target)'"
  [ -n "$c4" ] && p+=", $c4 * nlogn(x) / nlogn(2048) with lines dt 2 lc 2 title 'N log N through order 4 at 2048'"
  echo "$p"
  echo "set title 'Krylov iterations per Newton iteration'; set ylabel 'Krylov/Newton'; unset logscale y; set yrange [0:4]"
  p="plot '$WORK/plot/cost_o2.dat' using 1:3 with linespoints lw 2 pt 7 lc 1 title 'order 2'"
  [ -s "$WORK/plot/cost_o4.dat" ] && p+=", '$WORK/plot/cost_o4.dat' using 1:3 with linespoints lw 2 pt 7 lc 2 title 'order 4'"
  echo "$p, 3 with lines dt 2 lc rgb 'gray40' title 'target 3'"
  echo "set title 'peak RSS per cell (getrusage)'; set ylabel 'kB (1000 B) per cell'; set logscale y; set yrange [*:*]"
  p="plot '$WORK/plot/cost_o2.dat' using 1:4 with linespoints lw 2 pt 7 lc 1 title 'order 2'"
  [ -s "$WORK/plot/cost_o4.dat" ] && p+=", '$WORK/plot/cost_o4.dat' using 1:4 with linespoints lw 2 pt 7 lc 2 title 'order 4'"
  echo "$p, 0.6 with lines dt 2 lc rgb 'gray40' title 'target 0.6 kB'"
  echo "unset multiplot"
  cat <<EOF
set terminal pngcairo size 900,650 enhanced font 'Sans,11'
set output '$OUT/rtol_sweep.png'
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set key outside right top
set xlabel 'median wall time, end to end [s]'
set ylabel 'max |h - h_{ref}| over x and output times [h_2]'
set title "rtol sweep, ${RTOL_SWEEP_CELLS} cells, rtol ${RTOLS// /, }, this softlevel's default scheme${tag}\nsolid: against the linear Fourier solution (linearised), the converged reference (fig5) or rtol $REF_RTOL on $REF_CELLS cells\ndashed: time error alone, against rtol $REF_RTOL on the same grid"
plot for [c in "$CASES"] '$WORK/plot/rtol_'.c.'.dat' using 1:2 with linespoints lw 2 pt 7 title c, \\
     for [c in "$CASES"] '$WORK/plot/rtol_'.c.'.dat' using 1:4 with linespoints lw 1 dt 2 pt 6 notitle
EOF
} >"$WORK/plot/plots.gp"
gnuplot "$WORK/plot/plots.gp"

# ---------------------------------------------------------------- profile, doc
BIN=$BIN WORK=$WORK "$OUT/profile.sh" | tee -a "$LOG"
fi # [ -z "$ONLY" ]
machine end
T_END=$EPOCHREALTIME
echo "bench_elapsed_s=$(awk -v a="$T_START" -v b="$T_END" 'BEGIN { printf "%.0f", b - a }')" >>"$WORK/machine.txt"
if [ -n "$ONLY" ]; then
  # the committed results (less any physics rows of theirs) with this run's rows, the page
  # written into WORK only
  { awk -F, 'NR == 1 || $3 !~ /^phys/' "$OUT/results.csv"; tail -n +2 "$CSV"; } >"$WORK/results_merged.csv"
  "$OUT/mkdoc.sh" "$WORK/results_merged.csv" "$OUT/profile.csv" "$WORK/machine.txt" "$OUT/spectral.csv" \
    >"$WORK/performance.md"
  echo "bench: BENCH_ONLY=$ONLY: wrote $CSV, $WORK/work_precision_physics.png and" \
    "$WORK/performance.md (bench/ and docs/ untouched) in $(grep bench_elapsed_s "$WORK/machine.txt" | cut -d= -f2) s" |
    tee -a "$LOG"
  exit 0
fi
cp "$WORK/machine.txt" "$OUT/machine.txt"
mkdir -p "$ROOT/docs"
"$OUT/mkdoc.sh" "$OUT/results.csv" "$OUT/profile.csv" "$OUT/machine.txt" "$OUT/spectral.csv" \
  >"$WORK/performance.md"
mv "$WORK/performance.md" "$ROOT/docs/performance.md"
echo "bench: wrote bench/results.csv, bench/work_precision.png, bench/cost_vs_cells.png," \
  "bench/profile.csv, docs/performance.md in $(grep bench_elapsed_s "$OUT/machine.txt" | cut -d= -f2) s" | tee -a "$LOG"
