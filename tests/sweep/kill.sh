#!/bin/bash
# tests/sweep/kill.sh BIN [SIGNAL...] - a sweep stopped or killed lives no
# longer than its lock (run by test_sweep.c; tests/stress/sweep_kill.sh runs
# it with more signals and rounds):
#
#   1. kill -9 of the sweep: its GNU parallel and the runs go too (they hold
#      sweep.lock until they are gone), and --resume then does all 4 runs;
#   2. kill -9 of the sweep and of its parallel at once: the orphaned runs
#      still hold sweep.lock, so --resume refuses (exit 1) while they live,
#      and does all 4 runs once they are gone;
#   3. each SIGNAL (default TERM INT HUP) to the sweep: parallel and the runs
#      stop, the sweep exits 130, and --resume does all 4 runs, the joblog
#      whole.
#
# No timing is guessed: the jobs run through a shell of ours (PARALLEL_SHELL)
# that writes its pid into a FIFO and then waits on another FIFO nobody
# writes, so the test knows when both jobs run and that none can finish.
# BIN must be an absolute path.  Prints what failed and exits 1.
set -u
BIN=$1
shift
SIGNALS=${*:-TERM INT HUP}
REPO=$(cd "$(dirname "$0")/../.." && pwd)
T=$(mktemp -d /tmp/sl_test_sweep_kill_XXXXXX)
held=()
cleanup() { # what this test started and is still there: its held jobs, a parallel
  for p in "${held[@]}"; do
    grep -qaE "hold\.sh|parallel" "/proc/$p/cmdline" 2>/dev/null && kill -9 "$p" 2>/dev/null
  done
  rm -rf "$T"
}
trap cleanup EXIT
fail() { echo "kill.sh: $*" >&2; exit 1; }
cd "$T" || exit 1

sed 's/^cells *=.*/cells = 256/' "$REPO/inputs/paper_fig5.deck" > base.deck
printf '%s\n' '[sweep]' 'base = base.deck' 'substrate.mu = 7.3 kPa, 23 kPa' \
  'film.h2 = 65 nm, 135 nm' > k.ini
mkfifo started hold
cat > hold.sh <<'EOF'
#!/bin/bash
# PARALLEL_SHELL of kill.sh: say who we are, then wait for good
echo $$ > "$KILL_DIR/started"
read -r _ < "$KILL_DIR/hold"
EOF
chmod +x hold.sh
exec 3<> started # kept open: the jobs' writes never block

alive() { [ -e "/proc/$1" ] && ! grep -q '^[^ ]* ([^)]*) Z' "/proc/$1/stat" 2>/dev/null; }
gone_within() { # seconds, pids: 0 when every pid is gone in time
  local n=$(($1 * 20)) p
  shift
  for _ in $(seq "$n"); do
    for p in "$@"; do alive "$p" && break; done
    alive "$p" || return 0
    sleep 0.05
  done
  return 1
}

# start the sweep into $1 with its jobs held; sets sweep_pid, par_pid, jobs
start_held() {
  KILL_DIR=$T PARALLEL_SHELL=$T/hold.sh "$BIN" sweep k.ini -o "$1" --jobs 2 \
    > "$1.out" 2> "$1.err" &
  sweep_pid=$!
  local a b
  read -r -t 120 a <&3 || fail "$1: the first job never started: $(cat "$1.err")"
  read -r -t 120 b <&3 || fail "$1: the second job never started: $(cat "$1.err")"
  jobs_pids=("$a" "$b")
  held+=("$a" "$b")
  par_pid=$(ps -o ppid= -p "$a" | tr -d ' ') # the jobs' parent: parallel, the sweep's child
  [ -n "$par_pid" ] && [ "$(ps -o ppid= -p "$par_pid" | tr -d ' ')" = "$sweep_pid" ] ||
    fail "$1: the jobs' parent $par_pid is not the sweep's child"
  held+=("$par_pid")
}

# --resume (jobs not held) must run all 4 runs; the joblog whole
resume_all() {
  "$BIN" sweep k.ini -o "$1" --jobs 2 --resume > "$1.r.out" 2>&1 ||
    fail "$1: resume: exit $?: $(cat "$1.r.out")"
  grep -qF "4 runs (product), 0 done, 4 to run" "$1.r.out" || fail "$1: resume: $(cat "$1.r.out")"
  grep -qF "4 of 4 runs done" "$1.r.out" || fail "$1: resume: $(cat "$1.r.out")"
  awk -F'\t' 'NR == 1 { if ($1 != "Seq" || NF != 9) exit 1; next }
              NF != 9 || $7 != 0 || $8 != 0 || seen[$1]++ { exit 1 }
              END { if (NR != 5) exit 1 }' "$1/joblog" || fail "$1: joblog: $(cat "$1/joblog")"
  for id in 0001 0002 0003 0004; do
    grep -q '"status":[[:space:]]*"ok"' "$1/runs/$id/summary.json" || fail "$1: run $id not ok"
  done
}

# ------------------------------------------------------------ 1. kill -9 the sweep
start_held k9
kill -9 "$sweep_pid"
wait "$sweep_pid" 2>/dev/null
gone_within 30 "$par_pid" "${jobs_pids[@]}" ||
  fail "k9: parallel or the jobs outlived the killed sweep"
resume_all k9

# ------------------------------------------------------------ 2. kill -9 sweep and parallel
start_held k9p
kill -9 "$par_pid" # first: killed after the sweep, it would stop its jobs (PR_SET_PDEATHSIG)
kill -9 "$sweep_pid" 2>/dev/null
wait "$sweep_pid" 2>/dev/null
gone_within 30 "$par_pid" || fail "k9p: parallel survived kill -9"
alive "${jobs_pids[0]}" || fail "k9p: the held job died with parallel"
"$BIN" sweep k.ini -o k9p --jobs 2 --resume > k9p.busy 2>&1
rc=$?
[ $rc -eq 1 ] && grep -qF "k9p is in use by another softlevel sweep" k9p.busy ||
  fail "k9p: resume beside the orphaned runs: exit $rc: $(cat k9p.busy)"
[ ! -e k9p/logs/0003.log ] || fail "k9p: the refused resume started runs"
kill -9 "${jobs_pids[@]}"
gone_within 30 "${jobs_pids[@]}" || fail "k9p: the jobs survived kill -9"
resume_all k9p

# ------------------------------------------------------------ 3. signals
for sig in $SIGNALS; do
  d=s_$sig
  start_held "$d"
  kill -"$sig" "$sweep_pid"
  for _ in $(seq 600); do alive "$sweep_pid" || break; sleep 0.05; done
  alive "$sweep_pid" && fail "$d: the sweep ignored SIG$sig"
  wait "$sweep_pid"
  rc=$?
  [ $rc -eq 130 ] || fail "$d: exit $rc after SIG$sig, expected 130: $(cat "$d.err")"
  grep -qF "was stopped by SIG$sig" "$d.err" || fail "$d: message: $(cat "$d.err")"
  for p in "$par_pid" "${jobs_pids[@]}"; do
    alive "$p" && fail "$d: process $p outlived the sweep stopped by SIG$sig"
  done
  resume_all "$d"
done
exit 0
