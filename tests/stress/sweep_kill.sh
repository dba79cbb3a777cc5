#!/bin/bash
# sweep_kill.sh - a sweep killed or stopped at real, random moments of real
# runs; the slow counterpart of tests/sweep/kill.sh (part of `make stress`):
#
#   tests/stress/sweep_kill.sh    (from the repository root; BIN=bin by default)
#
#   1. tests/sweep/kill.sh ROUNDS times (kill -9 of the sweep, of the sweep
#      and its parallel, SIGTERM, SIGINT, SIGHUP; jobs held at a known point);
#   2. ROUNDS times for each of TERM, INT, HUP and KILL: a 4-run sweep of
#      16384-cell runs on 2 jobs gets the signal at a random moment 0..2 s
#      after both jobs started: the sweep exits 130 (137 for KILL), no
#      parallel nor run outlives it by more than parallel's --termseq, a
#      --resume started at once is either refused (exit 1: the lock is held
#      until the last run is gone) or runs, and a --resume after it ends
#      with 4 of 4 runs done, every run "ok" and the joblog whole (a header
#      and one line per finished attempt, 9 fields each).
# Prints one line per check; exits 1 if any failed.
set -u
BIN=$(cd "$(dirname "${BIN:-bin}/softlevel")" && pwd)/softlevel
REPO=$(cd "$(dirname "$0")/../.." && pwd)
ROUNDS=${ROUNDS:-3}
[ -x "$BIN" ] || { echo "sweep_kill.sh: $BIN not built" >&2; exit 2; }
T=$(mktemp -d /tmp/sl_stress_sweep_XXXXXX)
trap 'rm -rf "$T"' EXIT
bad=0
check() { # 0|1, what
  if [ "$1" -eq 0 ]; then echo "ok    $2"; else echo "FAIL  $2"; bad=1; fi
}

for i in $(seq "$ROUNDS"); do
  bash "$REPO/tests/sweep/kill.sh" "$BIN" TERM INT HUP
  check $? "kill.sh round $i"
done

cd "$T" || exit 1
# 16384 cells: about 2 s a run on a quiet machine, so a 4-run sweep on 2 jobs outlasts the
# random 0..2 s delay (8192 cells finished first on a quiet machine)
sed 's/^cells *=.*/cells = 16384/' "$REPO/inputs/paper_fig5.deck" > base.deck
printf '%s\n' '[sweep]' 'base = base.deck' 'substrate.mu = 9.1 kPa, 27 kPa' \
  'film.h2 = 70 nm, 110 nm' > k.ini
mkfifo started
cat > announce.sh <<'EOF'
#!/bin/bash
# PARALLEL_SHELL: say who we are, then become the job (same pid)
echo $$ > "$STRESS_DIR/started"
eval "exec $2"
EOF
chmod +x announce.sh
exec 3<> started
alive() { [ -n "$1" ] && [ -e "/proc/$1" ] && ! grep -q '^[^ ]* ([^)]*) Z' "/proc/$1/stat" 2>/dev/null; }

n=0
for sig in TERM INT HUP KILL; do
  for i in $(seq "$ROUNDS"); do
    n=$((n + 1))
    d=sw$n
    while read -r -t 0.05 _ <&3; do :; done # no pid of an earlier round's jobs
    STRESS_DIR=$T PARALLEL_SHELL=$T/announce.sh "$BIN" sweep k.ini -o $d --jobs 2 \
      > $d.out 2> $d.err &
    sp=$!
    read -r -t 300 a <&3 && read -r -t 300 b <&3 || { check 1 "$d: jobs never started"; continue; }
    # parallel: the sweep's child (a job that already ended has no parent to ask)
    par=$(pgrep -P "$sp" | head -n 1)
    [ -n "$par" ] || par=$(ps -o ppid= -p "$a" | tr -d ' ')
    sleep "$(awk -v s="$RANDOM" 'BEGIN { printf "%.3f", 2 * s / 32767 }')"
    kill -"$sig" "$sp"
    wait "$sp"
    rc=$?
    want=130
    [ "$sig" = KILL ] && want=137
    check $((rc != want)) "$d: SIG$sig: exit $rc (expected $want)"
    "$BIN" sweep k.ini -o $d --jobs 2 --resume > $d.early 2>&1
    rc=$?
    early_ok=1
    if [ $rc -eq 1 ]; then grep -qF "in use by another softlevel sweep" $d.early && early_ok=0
    elif [ $rc -eq 0 ]; then early_ok=0; fi
    check $early_ok "$d: SIG$sig: --resume at once: exit $rc (refused while held, or done)"
    # every run: the two that started first and any parallel started after them (their pids
    # arrive on the fifo as they start)
    runs="$a $b"
    gone=1
    for _ in $(seq 200); do
      while read -r -t 0.01 p <&3; do runs="$runs $p"; done
      left=0
      for p in $par $runs; do alive "$p" && left=1; done
      [ $left = 0 ] && { gone=0; break; }
      sleep 0.05
    done
    check $gone "$d: SIG$sig: parallel and the runs ($(echo $runs | wc -w)) gone within 10 s"
    "$BIN" sweep k.ini -o $d --jobs 2 --resume > $d.late 2>&1
    rc=$?
    grep -qF "4 of 4 runs done" $d.late || grep -qF "nothing to run" $d.late
    check $((rc != 0 || $? != 0)) "$d: SIG$sig: --resume completes: $(tail -n 1 $d.late)"
    whole=0
    awk -F'\t' 'NR == 1 { if ($1 != "Seq" || NF != 9) exit 1; next } NF != 9 { exit 1 }' \
      $d/joblog || whole=1
    for id in 0001 0002 0003 0004; do
      grep -q '"status":[[:space:]]*"ok"' $d/runs/$id/summary.json || whole=1
    done
    check $whole "$d: SIG$sig: joblog whole, every run ok"
  done
done
exit $bad
