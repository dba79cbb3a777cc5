#!/bin/bash
# tests/sweep/e2e.sh BIN - a small sweep end to end (run by test_sweep.c):
#
#   1. bad sweep files are refused (exit 2, file:line and key in the message);
#   2. a 2 x 2 product sweep runs on 2 jobs through GNU parallel; a second
#      sweep into the same directory is refused (exit 1); one run is
#      interrupted mid-way (SIGTERM once it has written two output times):
#      the sweep exits 1, the joblog has 130 for that run, collect lists it;
#   3. --resume reruns that run only, and a second --resume runs nothing;
#   4. sweep.csv equals, cell by cell, the manifest's SI values and the
#      series.csv of the same runs made one by one with --set (the solver
#      is deterministic: FFTW_ESTIMATE plans, no threads), wall_s aside;
#   5. a run deleted afterwards is listed by collect as missing.
#
# BIN must be an absolute path.  Prints what failed and exits 1.
SETUP_NAME=e2e.sh
. "$(dirname "$0")/setup.sh"

# 8192 cells: about 0.9 s a run on an idle machine, long enough to be caught mid-way
# (4096 cells, 0.4 s, was missed once under heavy load)
sed 's/^cells *=.*/cells = 8192/' "$REPO/inputs/paper_fig5.deck" > base.deck

# ------------------------------------------------------------ 1. bad input
expect_bad() { # name, expected message part, sweep file text
  printf '%s\n' "$3" > "$1.ini"
  "$BIN" sweep "$1.ini" -o "bad_$1" --dry-run > "$1.out" 2> "$1.err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$1: exit $rc, expected 2"
  grep -qF -- "$2" "$1.err" || fail "$1: expected '$2' in: $(cat "$1.err")"
  [ ! -e "bad_$1" ] || fail "$1: bad_$1 was created"
}
expect_bad unit "unit.ini:3: [substrate] mu: expected a modulus (pressure) with a unit" \
  $'[sweep]\nbase = base.deck\nsubstrate.mu = 10 kPa, 20'
expect_bad key "key.ini:3: expected base, mode, command, name or a deck key" \
  $'[sweep]\nbase = base.deck\nmoduli = 10 kPa'
expect_bad deckkey "deckkey.ini:3: expected a deck key as section.key (softlevel --help lists them), got unknown key 'substrate.G'" \
  $'[sweep]\nbase = base.deck\nsubstrate.G = 10 kPa'
expect_bad range "range.ini:3: grid.xmin: expected log(FIRST, LAST, COUNT) with FIRST, LAST > 0" \
  $'[sweep]\nbase = base.deck\ngrid.xmin = log(-30 um, -10 um, 3)'
expect_bad count "count.ini:3: film.h2: expected a COUNT of values in [2, 10000], got '1'" \
  $'[sweep]\nbase = base.deck\nfilm.h2 = lin(10 nm, 20 nm, 1)'
expect_bad zip "zip.ini:5: film.h2: mode = zip: expected 2 values like the keys above, got 3" \
  $'[sweep]\nbase = base.deck\nmode = zip\nsubstrate.mu = 1 kPa, 2 kPa\nfilm.h2 = 1 nm, 2 nm, 3 nm'
expect_bad combo "combo.ini: run 0001: --set substrate.mu=3 kPa: [substrate] mu: not allowed with type = rigid" \
  $'[sweep]\nbase = base.deck\nsubstrate.type = rigid\nsubstrate.mu = 3 kPa'
expect_bad nobase "nobase.ini: base: expected the base deck, got none" \
  $'[sweep]\nfilm.h2 = 1 nm'

# a directory that is not empty and not a sweep is refused, untouched
mkdir other && echo keep > other/file
printf '%s\n' '[sweep]' 'base = base.deck' 'film.h2 = 61 nm' > one.ini
"$BIN" sweep one.ini -o other > other.out 2>&1
[ $? -eq 2 ] && grep -qF "other exists, is not empty and holds no sweep" other.out ||
  fail "non-empty directory: $(cat other.out)"
[ "$(ls other)" = file ] || fail "the non-empty directory was written"

# zip, a log range with exact decades, an integer lin range, choice words; a dry run writes nothing
printf '%s\n' '[sweep]' 'base = base.deck' 'mode = zip' 'substrate.mu = log(1 kPa, 100 kPa, 3)' \
  'film.h2 = 75 nm' 'model.drag = nonlinear, linear, off' 'grid.cells = lin(256, 1024, 3)' > zip.ini
"$BIN" sweep zip.ini -o zsw --dry-run > zip.out 2>&1 || fail "zip dry run: $(cat zip.out)"
[ ! -e zsw ] || fail "a dry run wrote zsw"
printf '%s\n' 'sweep zsw: 3 runs (zip), 0 done, 3 to run (dry run: nothing written)' \
  '  run,mu_Pa,h2_m,drag,cells,deck,output' \
  '  0001,1000,7.5e-08,nonlinear,256,decks/0001.ini,runs/0001' \
  '  0002,10000,7.5e-08,linear,640,decks/0002.ini,runs/0002' \
  '  0003,100000,7.5e-08,off,1024,decks/0003.ini,runs/0003' > zip.want
head -5 zip.out | diff zip.want - > zip.diff || fail "zip dry run: $(cat zip.diff)"

# ------------------------------------------------------------ 2. the sweep
cat > study.ini <<'EOF'
[sweep]
base = base.deck              # relative to this file
substrate.mu = 8.5 kPa, 31 kPa
film.h2 = lin(60 nm, 150 nm, 2)
EOF
# The jobs run through a shell of ours (PARALLEL_SHELL): run 0003's writes
# its pid into the FIFO started and waits for a line on the FIFO go before it
# becomes the run (exec: same pid).  No timing is guessed: while it waits the
# sweep surely runs; after go the run is let on in short slices between
# SIGSTOPs and looked at only while stopped, so it cannot finish unseen.
mkfifo started go
cat > jobshell.sh <<'EOS'
#!/bin/bash
case $2 in
  *" decks/0003.ini "*) echo $$ > "$E2E_DIR/started"; read -r _ < "$E2E_DIR/go" ;;
esac
eval "exec $2"
EOS
chmod +x jobshell.sh
exec 3<> started
E2E_DIR=$T PARALLEL_SHELL=$T/jobshell.sh "$BIN" sweep study.ini -o sw --jobs 2 \
  > sweep1.out 2> sweep1.err &
sweep_pid=$!
read -r -t 200 victim <&3 || fail "run 0003 never started: $(cat sweep1.err)"

# a second sweep on the directory in use is refused while the first runs,
# with --resume or without (exit 1 either way: the lock is checked first)
for opt in --resume ''; do
  "$BIN" sweep study.ini -o sw --jobs 2 $opt > busy.out 2>&1
  rc=$?
  [ $rc -eq 1 ] && grep -qF "sw is in use by another softlevel sweep" busy.out ||
    fail "concurrent sweep ${opt:-without --resume}: exit $rc: $(cat busy.out)"
done
"$BIN" sweep study.ini -o sw --dry-run --resume > busy.out 2>&1
rc=$?
[ $rc -eq 1 ] && grep -qF "in use by another softlevel sweep" busy.out ||
  fail "dry run beside the running sweep: exit $rc: $(cat busy.out)"

# let run 0003 go until it has written two output times (its series.csv
# under its temporary name series.csv.XXXXXXXX.tmp: header and two rows)
stopped() { grep -q '^[^ ]* ([^)]*) T' "/proc/$1/stat" 2>/dev/null; }
echo go > go
mid=
for _ in $(seq 1 20000); do
  kill -STOP "$victim" 2>/dev/null || break
  while ! stopped "$victim"; do [ -e "/proc/$victim" ] || break 2; done
  tmpf=$(ls sw/runs/0003/series.csv.*.tmp 2>/dev/null | head -n 1)
  if [ -n "$tmpf" ] && [ "$(wc -l < "$tmpf")" -ge 3 ]; then mid=1; break; fi
  kill -CONT "$victim"
  sleep 0.01
done
[ -n "$mid" ] || fail "never saw run 0003 mid-way (pid $victim)"
kill -TERM "$victim"
kill -CONT "$victim"
wait $sweep_pid
rc=$?
[ $rc -eq 1 ] || fail "interrupted sweep: exit $rc, expected 1 ($(cat sweep1.err))"
grep -qF "1 of 4 runs did not finish" sweep1.err || fail "sweep message: $(cat sweep1.err)"
awk -F'\t' 'NR > 1 && $1 == 3 { print $7 }' sw/joblog | grep -qx 130 ||
  fail "joblog: run 3 should have exit value 130: $(cat sw/joblog)"
grep -q '"status":[[:space:]]*"interrupted"' sw/runs/0003/summary.json ||
  fail "run 0003 should be interrupted"
"$BIN" collect sw > collect1.out 2>&1 && fail "collect with an interrupted run: exit 0"
grep -qF "run 0003: interrupted" collect1.out || fail "collect list: $(cat collect1.out)"
grep -q '^0003,.*,interrupted,' sw/sweep.csv || fail "sweep.csv lacks the interrupted run"

# ------------------------------------------------------------ 3. resume
for id in 0001 0002 0004; do stat -c %Y.%y "sw/runs/$id/summary.json"; done > before
"$BIN" sweep study.ini -o sw --jobs 2 --resume > sweep2.out 2>&1 || fail "resume: $(cat sweep2.out)"
grep -qF "4 runs (product), 3 done, 1 to run" sweep2.out || fail "resume: $(cat sweep2.out)"
for id in 0001 0002 0004; do stat -c %Y.%y "sw/runs/$id/summary.json"; done > after
cmp -s before after || fail "resume touched runs that were done"
[ "$(wc -l < sw/joblog)" -eq 6 ] || fail "joblog after resume: $(cat sw/joblog)"
"$BIN" sweep study.ini -o sw --jobs 2 --resume > sweep3.out 2>&1 || fail "2nd resume failed"
grep -qF "nothing to run" sweep3.out || fail "2nd resume: $(cat sweep3.out)"
[ "$(wc -l < sw/joblog)" -eq 6 ] || fail "2nd resume ran something: $(cat sw/joblog)"
"$BIN" sweep study.ini -o sw > sweep4.out 2>&1
[ $? -eq 2 ] || fail "a sweep into an existing sweep without --resume must exit 2"
sed -i 's/31 kPa/32 kPa/' study.ini
"$BIN" sweep study.ini -o sw --resume > sweep5.out 2>&1
[ $? -eq 2 ] && grep -qF "not the sweep this sweep file makes" sweep5.out ||
  fail "resume with a changed sweep file: $(cat sweep5.out)"
sed -i 's/32 kPa/31 kPa/' study.ini
"$BIN" collect sw > collect2.out 2>&1 || fail "collect: $(cat collect2.out)"

# ------------------------------------------------------------ 4. one by one
# manifest: run,mu_Pa,h2_m,deck,output
[ "$(head -1 sw/manifest.csv)" = "run,mu_Pa,h2_m,deck,output" ] || fail "manifest header"
[ "$(sed -n 2p sw/manifest.csv)" = "0001,8500,6e-08,decks/0001.ini,runs/0001" ] ||
  fail "manifest row 1: $(sed -n 2p sw/manifest.csv)"
[ "$(sed -n 5p sw/manifest.csv | cut -d, -f1-3)" = "0004,31000,1.5e-07" ] ||
  fail "manifest row 4: $(sed -n 5p sw/manifest.csv)"
: > expected.csv
i=0
for mu in "8.5 kPa" "31 kPa"; do
  for h2 in "60 nm" "150 nm"; do
    i=$((i + 1))
    id=$(printf '%04d' $i)
    "$BIN" run base.deck --set "substrate.mu=$mu" --set "film.h2=$h2" -o "ref/$id" -q ||
      fail "reference run $id"
    si=$(awk -F, -v id="$id" '$1 == id { print $2 "," $3 }' sw/manifest.csv)
    tail -n +2 "ref/$id/series.csv" | sed "s/^/$id,$si,ok,/" >> expected.csv
  done
done
[ "$(head -1 sw/sweep.csv)" = "run,mu_Pa,h2_m,status,wall_s,$(head -1 ref/0001/series.csv)" ] ||
  fail "sweep.csv header: $(head -1 sw/sweep.csv)"
tail -n +2 sw/sweep.csv | cut -d, -f1-4,6- > got.csv
diff expected.csv got.csv > diff.txt || fail "sweep.csv differs from the runs one by one: $(head diff.txt)"
awk -F, 'NR > 1 && !($5 > 0) { exit 1 }' sw/sweep.csv || fail "wall_s must be > 0"

# ------------------------------------------------------------ 5. missing
rm -rf sw/runs/0002
"$BIN" collect sw > collect3.out 2>&1 && fail "collect with a missing run: exit 0"
grep -qF "run 0002: missing" collect3.out || fail "collect: $(cat collect3.out)"
[ "$(grep -c '^0002,.*,missing,,' sw/sweep.csv)" -eq 1 ] || fail "sweep.csv: missing run row"
exit 0
