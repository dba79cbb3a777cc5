#!/bin/bash
# tests/sweep/input.sh BIN - what a sweep refuses, records and prints (run by
# test_sweep.c; quick: dry runs, --slurm to make sweep directories, one
# 64-cell run):
#
#   1. sweep file syntax: a ';' (inih would drop the rest of the line),
#      base/mode/command/name given twice (file:line, first line named), a
#      directory as the sweep file: exit 2;
#   2. solver.rtol = auto recorded as auto in the manifest (not nan); a lin
#      or log range over auto refused with a clear message;
#   3. every run's initial state checked before anything runs: a restart
#      base whose swept grid mismatches its source, a profile base swept onto
#      a substrate it cannot start on: exit 2 naming the run, no directory;
#   4. --resume of one sweep reached by differently spelled paths of its
#      sweep file (relative, ./, absolute, a/.., a symbolic link) continues
#      it; a changed value is still refused;
#   5. collect on a directory that is no sweep exits 2;
#   6. a dry run refuses what the real sweep refuses (a non-empty directory
#      that is no sweep); --jobs is capped at the runs to do, and says so;
#   7. control characters in the directory's name reach stdout escaped.
# BIN must be an absolute path.  Prints what failed and exits 1.
SETUP_NAME=input.sh
. "$(dirname "$0")/setup.sh"
sed -e 's/^cells *=.*/cells = 64/' -e 's/^outputs *=.*/outputs = 5e5 s, 2e6 s/' \
  "$REPO/inputs/paper_fig5.deck" > base.deck

expect_bad() { # name, expected message part, sweep file text
  printf '%s\n' "$3" > "$1.ini"
  "$BIN" sweep "$1.ini" -o "bad_$1" --dry-run > "$1.out" 2> "$1.err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$1: exit $rc, expected 2: $(cat "$1.err")"
  grep -qF -- "$2" "$1.err" || fail "$1: expected '$2' in: $(cat "$1.err")"
  [ ! -e "bad_$1" ] || fail "$1: bad_$1 was created"
}

# ------------------------------------------------------------ 1. syntax
expect_bad semi "semi.ini:3: expected values separated by ',' and comments starting with '#', got a ';'" \
  $'[sweep]\nbase = base.deck\nsubstrate.mu = 10 kPa ; 20 kPa'
for k in base mode command name; do
  case $k in base) v=base.deck ;; mode) v=zip ;; command) v=run ;; name) v=nm ;; esac
  expect_bad "twice_$k" "twice_$k.ini:4: $k: expected each key once, got it again (first on line 2)" \
    "[sweep]"$'\n'"$k = $v"$'\n'"substrate.mu = 10 kPa"$'\n'"$k = $v"$'\nbase = base.deck'
done
mkdir dir.ini
"$BIN" sweep dir.ini --dry-run > dir.out 2>&1
rc=$?
[ $rc -eq 2 ] && grep -qF "dir.ini: expected a sweep file, got a directory" dir.out ||
  fail "a directory as the sweep file: exit $rc: $(cat dir.out)"

# ------------------------------------------------------------ 2. rtol = auto
printf '%s\n' '[sweep]' 'base = base.deck' 'solver.rtol = 1e-5, auto' > auto.ini
"$BIN" sweep auto.ini -o auto_sw --dry-run > auto.out 2>&1 || fail "auto: $(cat auto.out)"
grep -qxF '  0002,auto,decks/0002.ini,runs/0002' auto.out || fail "auto in the manifest: $(cat auto.out)"
grep -q nan auto.out && fail "auto recorded as nan: $(cat auto.out)"
expect_bad autolin "autolin.ini:3: solver.rtol: expected lin(FIRST, LAST, COUNT) of two numbers, got 'auto'" \
  $'[sweep]\nbase = base.deck\nsolver.rtol = lin(auto, 1e-6, 3)'
expect_bad autolog "autolog.ini:3: solver.rtol: expected log(FIRST, LAST, COUNT) of two numbers, got 'auto'" \
  $'[sweep]\nbase = base.deck\nsolver.rtol = log(1e-5, auto, 3)'

# ------------------------------------------------------------ 3. initial states
"$BIN" run base.deck -o src -q || fail "the restart source"
printf '%s\n' '[initial]' 'shape = restart' 'from = src' > restart.deck
grep -v '^\[initial\]' base.deck >> restart.deck
expect_bad restart "restart.ini: run 0002 (--set grid.cells=128): " \
  $'[sweep]\nbase = restart.deck\ngrid.cells = 64, 128'
grep -qF "[grid] cells" restart.err || fail "restart: the key: $(cat restart.err)"
cp "$REPO/inputs/afm_example.csv" .
sed 's/^cells *=.*/cells = 256/' "$REPO/inputs/afm_example.deck" > afm.deck
expect_bad profile "profile.ini: run 0002 (--set substrate.mu=2 Pa): " \
  $'[sweep]\nbase = afm.deck\nsubstrate.mu = 25 kPa, 2 Pa'
grep -qF "expected a film thicker than zero" profile.err || fail "profile: $(cat profile.err)"
"$BIN" sweep profile.ini -o bad_profile > profile2.out 2>&1
[ $? -eq 2 ] && [ ! -e bad_profile ] || fail "profile, not a dry run: $(cat profile2.out)"

# ------------------------------------------------------------ 4. path spellings
mkdir -p study/sub
cp afm.deck afm_example.csv study/
printf '%s\n' '[sweep]' 'base = afm.deck  # its profile is relative to it' \
  'substrate.mu = 25 kPa, 40 kPa' > study/s.ini
ln -s study link
"$BIN" sweep study/s.ini -o sp --slurm > sp.out 2>&1 || fail "spelling: $(cat sp.out)"
for f in study/s.ini ./study/s.ini "$T/study/s.ini" study/sub/../s.ini link/s.ini; do
  "$BIN" sweep "$f" -o sp --slurm --resume > sp2.out 2>&1 || fail "--resume via $f: $(cat sp2.out)"
  grep -qF "2 runs (product), 0 done, 2 to run" sp2.out || fail "--resume via $f: $(cat sp2.out)"
done
(cd study && "$BIN" sweep s.ini -o ../sp --slurm --resume > ../sp3.out 2>&1) ||
  fail "--resume from the sweep file's directory: $(cat sp3.out)"
sed -i 's/40 kPa/41 kPa/' study/s.ini
"$BIN" sweep study/s.ini -o sp --slurm --resume > sp4.out 2>&1
[ $? -eq 2 ] && grep -qF "not the sweep this sweep file makes" sp4.out ||
  fail "a changed value: $(cat sp4.out)"

# ------------------------------------------------------------ 5. collect
mkdir plain && echo keep > plain/file
"$BIN" collect plain > collect.out 2>&1
rc=$?
[ $rc -eq 2 ] && grep -qF "plain: not a sweep directory" collect.out ||
  fail "collect on no sweep: exit $rc: $(cat collect.out)"
"$BIN" collect missing_dir > collect.out 2>&1
[ $? -eq 2 ] || fail "collect on a missing directory: $(cat collect.out)"

# ------------------------------------------------------------ 6. dry run, --jobs
printf '%s\n' '[sweep]' 'base = base.deck' 'film.h2 = 61 nm, 73 nm' > two.ini
"$BIN" sweep two.ini -o plain --dry-run > dry.out 2>&1
rc=$?
[ $rc -eq 2 ] && grep -qF "plain exists, is not empty and holds no sweep" dry.out ||
  fail "dry run into a non-empty directory: exit $rc: $(cat dry.out)"
[ "$(ls plain)" = file ] || fail "the dry run wrote into plain"
"$BIN" sweep two.ini -o capped --dry-run --jobs 100000 > cap.out 2>&1 || fail "cap: $(cat cap.out)"
grep -qF "sweep capped: --jobs 100000: 2 at once (the runs to do)" cap.out || fail "cap: $(cat cap.out)"

# ------------------------------------------------------------ 7. control characters
esc=$'\e'
cdir=$'c\e[31m\nd'
printf '%s\n' '[sweep]' 'base = base.deck' 'film.h2 = 61 nm' > one.ini
"$BIN" sweep one.ini -o "$cdir" > ctl.out 2> ctl.err || fail "control characters: $(cat ctl.err)"
"$BIN" collect "$cdir" >> ctl.out 2>> ctl.err || fail "collect: $(cat ctl.err)"
rm -rf "$cdir/runs/0001"
"$BIN" collect "$cdir" >> ctl.out 2>> ctl.err && fail "collect with a missing run: exit 0"
grep -q "$esc" ctl.out ctl.err && fail "a raw ESC reached stdout or stderr: $(cat -v ctl.out ctl.err)"
grep -c '' ctl.out | grep -qx 5 || fail "a raw newline split a line: $(cat -v ctl.out)"
grep -qF 'sweep c\x1B[31m\x0Ad: 1 of 1 runs done' ctl.out || fail "escaped name: $(cat -v ctl.out)"
grep -qF 'run 0001: missing' ctl.out || fail "collect: $(cat -v ctl.out)"
exit 0
