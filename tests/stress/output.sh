#!/bin/sh
# output.sh - the output directory contract (sl_output.h, issue 8 sec. 2) under
# real processes, real timing and (as root) a really full disk; the slow
# counterpart of tests/test_output.c and tests/test_cli.c.
#
#   tests/stress/output.sh        (from the repository root; part of `make stress`)
#
#   1. two runs on one directory, the second started 0.05 s after the first
#      (A h1 = 120 nm, B h1 = 60 nm, 4096 cells, 12 log-spaced outputs):
#      B exits 1 "in use by process N" and A's result is A's throughout;
#   2. kill -9 at KILLS random moments of a --force rerun over a complete
#      result of the other deck: after each, either summary.json is not "ok"
#      or deck.ini, summary.json and profiles.csv all belong to one run;
#   3. `run | head -2` exits 1 with every output time complete; kill -HUP
#      exits 130 with "interrupted";
#   5. kill -9 at KILLS random moments of a --resume of an interrupted run:
#      after each, either the interrupted result is there byte for byte, or
#      (the instant of the renames) "running" with whole blocks only, or a
#      complete "ok"; a last --resume ends "ok" with every output time once
#      and agrees with the uninterrupted run (compare, 1e-5 h2);
#   4. (root, tmpfs) a 200 kB disk with 256 cells and a 2 MB disk with 4096
#      cells fill up mid-run: exit 1, summary.json "failed" with the reason,
#      the completed output times complete, no temporary file.
# Prints one line per check; exits 1 if any failed.  Work in $OUTPUT_STRESS_DIR
# (default build/stress-output).
set -u
BIN=$(cd "$(dirname "${BIN:-bin}/softlevel")" && pwd)/softlevel
W=${OUTPUT_STRESS_DIR:-build/stress-output}
KILLS=${KILLS:-20}
[ -x "$BIN" ] || { echo "output.sh: $BIN not built" >&2; exit 2; }
rm -rf "$W" && mkdir -p "$W" && cd "$W" || exit 2
fails=0
pass() { echo "ok    $*"; }
fail() { echo "FAIL  $*"; fails=$((fails + 1)); }

deck() { # deck NAME H1 CELLS (rtol 1e-6: the kills' timing and the resume's 1e-5 h2 assume it)
  sed "s/^h1 *=.*/h1 = $2/; s/^cells *=.*/cells = $3/; s/^rtol *=.*/rtol = 1e-6/; s/^outputs *=.*/first = 1 s\nlast = 1e5 s\ncount = 12/" \
    "$OLDPWD/inputs/paper_fig5.deck" > "$1"
}
deck A.deck "120 nm" 4096
deck B.deck "60 nm" 4096
deck S.deck "120 nm" 256

status() { sed -n 's/^[[:space:]]*"status":[[:space:]]*"\([a-z]*\)".*/\1/p' "$1/summary.json" 2>/dev/null; }
# h1 in m as deck.ini, summary.json and the first profile row (x = xmin,
# t = 0, where h = h1 to 1e-6) have it; "same" when all three agree to 1e-4
same_run() {
  d=$(sed -n 's/^h1 *= *\([^ ]*\) m.*/\1/p' "$1/deck.ini")
  s=$(sed -n 's/.*"h1_m":[[:space:]]*\([-0-9.e+]*\).*/\1/p' "$1/summary.json")
  p=$(sed -n '2{s/^[^,]*,[^,]*,\([^,]*\),.*/\1/p;q}' "$1/profiles.csv")
  awk -v d="$d" -v s="$s" -v p="$p" 'BEGIN { ok = d != "" && s != "" && p != "" &&
    (d - s) ^ 2 < (1e-4 * d) ^ 2 && (d - p) ^ 2 < (1e-4 * d) ^ 2; exit !ok }'
}
# the completed times: series rows, and profile rows = cells x that, two
# empty lines between two blocks (none at the end: the last line is a row)
complete() { # DIR CELLS -> prints the number of times, fails if inconsistent
  n=$(($(wc -l < "$1/series.csv") - 1))
  r=$(($(grep -c . "$1/profiles.csv") - 1))
  e=$(grep -c '^$' "$1/profiles.csv")
  echo "$n"
  [ "$r" -eq $((n * $2)) ] && [ "$e" -eq $((n > 0 ? 2 * (n - 1) : 0)) ] &&
    [ -n "$(tail -n 1 "$1/profiles.csv")" ] &&
    [ "$(tail -c 1 "$1/profiles.csv" | od -An -c | tr -d ' ')" = '\n' ]
}
no_tmp() { ! ls "$1" | grep -q '\.tmp$'; }

# 1. two runs on one directory
"$BIN" run A.deck -o c --force -q & a=$!
sleep 0.05
"$BIN" run B.deck -o c --force -q 2> b.err; rb=$?
wait $a; ra=$?
if [ $ra -eq 0 ] && [ $rb -eq 1 ] && grep -q "is in use by process $a" b.err && [ "$(status c)" = ok ] &&
   same_run c && grep -q '^h1 *= *1.2e-07 m' c/deck.ini; then
  pass "two runs: A exit 0 with its own files, B exit 1: $(cat b.err)"
else
  fail "two runs: A exit $ra, B exit $rb ($(cat b.err)), status $(status c)"
fi

# 2. kill -9 at random moments of a --force rerun
"$BIN" run A.deck -o k --force -q || fail "kill -9: the first run failed"
bad=0 seen=""
i=0
while [ $i -lt "$KILLS" ]; do
  if [ $((i % 2)) -eq 0 ]; then d=B.deck; else d=A.deck; fi
  delay=$(awk -v s="$i" 'BEGIN { srand(2385 + s); printf "%.3f", 1.2 * rand() }')
  "$BIN" run $d -o k --force -q 2>/dev/null & p=$!
  sleep "$delay"
  kill -9 $p 2>/dev/null
  wait $p 2>/dev/null
  st=$(status k)
  seen="$seen ${st:-none}"
  if [ "$st" = ok ] && ! same_run k; then bad=$((bad + 1)); echo "  kill at $delay s: ok but mixed"; fi
  if [ "$st" != ok ] && [ -f k/profiles.csv ] && ! grep -q '"status":[[:space:]]*"\(failed\|interrupted\)"' k/summary.json; then
    # "running": the old profiles must be gone
    bad=$((bad + 1)); echo "  kill at $delay s: $st beside a profiles.csv"
  fi
  i=$((i + 1))
done
if [ $bad -eq 0 ]; then pass "kill -9 x $KILLS: never a mixed directory (statuses:$seen)"
else fail "kill -9: $bad of $KILLS mixed (statuses:$seen)"; fi
"$BIN" run A.deck -o k --force -q && [ "$(status k)" = ok ] && same_run k && no_tmp k &&
  pass "kill -9: a --force run afterwards is complete and leaves no temporary file" ||
  fail "kill -9: the run afterwards"

# 3. a closed pipe and SIGHUP
{ "$BIN" run A.deck -o h --force 2> h.err; echo $? > h.rc; } | head -2 > /dev/null
rh=$(cat h.rc)
n=$(complete h 4096) && [ "$rh" -eq 1 ] && [ "$n" -eq 13 ] && [ "$(status h)" = ok ] &&
  grep -q "cannot write to standard output" h.err &&
  pass "run | head -2: exit 1, 13 of 13 output times complete, status ok" ||
  fail "run | head -2: exit $rh, $n times, status $(status h)"
"$BIN" run A.deck -o u --force -q 2>/dev/null & p=$!
sleep 0.3
kill -HUP $p
wait $p; ru=$?
n=$(complete u 4096) && [ $ru -eq 130 ] && [ "$(status u)" = interrupted ] && no_tmp u &&
  pass "kill -HUP: exit 130, interrupted, $n output times complete" ||
  fail "kill -HUP: exit $ru, status $(status u)"

# 5. kill -9 at random moments of a --resume
"$BIN" run A.deck -o r0 --force -q 2>/dev/null & p=$!
i=0 # until three output times (t = 0, 1 s, 2.2 s) are written
while [ $i -lt 3000 ]; do
  t=$(ls r0/series.csv.*.tmp 2>/dev/null | head -1)
  [ -n "$t" ] && [ "$(wc -l < "$t")" -ge 4 ] && break
  sleep 0.02; i=$((i + 1))
done
kill -INT $p
wait $p; r0=$?
n0=$(complete r0 4096)
if [ $r0 -ne 130 ] || [ "$(status r0)" != interrupted ]; then
  fail "kill -9 of --resume: the run to resume did not stop as interrupted (exit $r0)"
else
  bad=0 seen="" i=0
  while [ $i -lt "$KILLS" ]; do
    rm -rf r && cp -r r0 r
    delay=$(awk -v s="$i" 'BEGIN { srand(9385 + s); printf "%.3f", 1.0 * rand() }')
    "$BIN" run A.deck -o r --resume -q 2>/dev/null & p=$!
    sleep "$delay"
    kill -9 $p 2>/dev/null
    wait $p 2>/dev/null
    st=$(status r)
    seen="$seen ${st:-none}"
    case "$st" in
      interrupted)
        for f in profiles.csv series.csv summary.json deck.ini; do
          cmp -s r0/$f r/$f || { bad=$((bad + 1)); echo "  kill at $delay s: $f changed"; }
        done ;;
      running|ok)
        n=$(complete r 4096) || { bad=$((bad + 1)); echo "  kill at $delay s: $st, rows not whole"; }
        [ "$st" = running ] || [ "$n" -eq 13 ] || { bad=$((bad + 1)); echo "  kill at $delay s: ok with $n times"; } ;;
      *) bad=$((bad + 1)); echo "  kill at $delay s: status '$st'" ;;
    esac
    i=$((i + 1))
  done
  if [ $bad -eq 0 ]; then pass "kill -9 of --resume x $KILLS ($n0 times kept): never a mixed directory (statuses:$seen)"
  else fail "kill -9 of --resume: $bad bad of $KILLS (statuses:$seen)"; fi
  rm -rf r && cp -r r0 r && "$BIN" run A.deck -o r --resume -q 2>/dev/null &&
    "$BIN" run A.deck -o r --resume -q 2>/dev/null &&
    ! ls r/*.tmp >/dev/null 2>&1 && [ "$(status r)" = ok ] && [ "$(complete r 4096)" -eq 13 ] &&
    "$BIN" compare k r --tol 1e-5 > r.cmp &&
    pass "--resume to the end: ok, 13 times once, as the uninterrupted run to 1e-5 h2 ($(tail -1 r.cmp))" ||
    fail "--resume to the end: status $(status r) ($(tail -1 r.cmp 2>/dev/null))"
fi

# 4. a full disk (root: a small tmpfs)
full() { # SIZE DECK CELLS
  mkdir -p mnt
  if ! mount -t tmpfs -o size="$1" tmpfs mnt 2>/dev/null; then
    echo "skip  full disk $1: cannot mount a tmpfs (needs root)"; return
  fi
  "$BIN" run "$2" -o mnt/r -q 2> f.err; rf=$?
  n=$(complete mnt/r "$3"); c=$?
  if [ $rf -eq 1 ] && [ $c -eq 0 ] && [ "$n" -ge 1 ] && [ "$(status mnt/r)" = failed ] &&
     grep -q "No space left on device" mnt/r/summary.json && no_tmp mnt/r; then
    pass "full disk $1, $3 cells: exit 1, failed with the reason, $n of 13 output times kept"
  else
    fail "full disk $1, $3 cells: exit $rf, status $(status mnt/r), $n times ($(cat f.err))"
  fi
  umount mnt
}
full 200k S.deck 256
full 2m A.deck 4096

[ $fails -eq 0 ] && echo "output.sh: all checks passed" || echo "output.sh: $fails check(s) failed"
[ $fails -eq 0 ]
