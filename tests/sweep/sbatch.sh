#!/bin/bash
# tests/sweep/sbatch.sh BIN - sweep.sbatch under hostile names (run by
# test_sweep.c; tests/slurm/slurm.sh submits one to a real Slurm):
#
#   1. a sweep directory named with a space, both quotes, $(touch ...), `...`
#      and '#', and a sweep file named so and with a backslash: the script passes bash -n, its
#      #SBATCH --chdir and --job-name read back (as sbatch's directive parser
#      reads them: quotes, backslash escapes, '#' a comment) as the real
#      directory and name, and run as Slurm would (in --chdir, with
#      SLURM_ARRAY_TASK_ID=1) it does run 0001 and nothing else;
#   2. a task id that is no number is refused (exit 2);
#   3. a newline (or another control character) in the directory or the
#      file's name, and a '%' or '\' in the directory (Slurm reads them as
#      patterns in the tasks' log names, which start with it), are refused
#      (exit 2) before anything is written.
# Nothing planted (touch X*) may ever run.  BIN must be an absolute path.
SETUP_NAME=sbatch.sh
. "$(dirname "$0")/setup.sh"
sed 's/^cells *=.*/cells = 64/' "$REPO/inputs/paper_fig5.deck" > base.deck

planted() { # fails when a planted touch ran, anywhere under $T
  local x
  x=$(find "$T" -name 'X[0-9]*' | head -n 1)
  [ -z "$x" ] || fail "$1: a planted command ran: $x exists"
}

# the value of "#SBATCH --KEY=..." in FILE, read the way sbatch reads a
# directive: whitespace ends it outside quotes, "..." and '...' quote, a
# backslash takes the next character as it is, an unescaped '#' ends it
sbatch_value() {
  local line out='' q='' esc='' c i
  line=$(grep -m 1 -- "^#SBATCH --$2=" "$1") || return 1
  line=${line#"#SBATCH --$2="}
  for ((i = 0; i < ${#line}; i++)); do
    c=${line:i:1}
    if [ -n "$esc" ]; then out+=$c; esc=''; continue; fi
    case $c in
      \\) esc=1 ;;
      \" | \') if [ -z "$q" ]; then q=$c; elif [ "$q" = "$c" ]; then q=''; else out+=$c; fi ;;
      '#') break ;;
      ' ' | $'\t') if [ -n "$q" ]; then out+=$c; else break; fi ;;
      *) out+=$c ;;
    esac
  done
  printf '%s' "$out"
}

# ------------------------------------------------------------ 1. quoted
dir=$'sw d"q\'$(touch X1)#h`touch X2`'
name=$'n a\'m"e$(touch X3)#x\\y'
printf '%s\n' '[sweep]' 'base = base.deck' 'substrate.mu = 5.7 kPa, 19 kPa' > "$name.ini"
"$BIN" sweep "$name.ini" -o "$dir" --slurm --jobs 2 > s1.out 2>&1 || fail "--slurm: $(cat s1.out)"
script=$dir/sweep.sbatch
bash -n "$script" || fail "bash -n rejects $script"
planted "writing the script"
want=$(cd "$dir" && pwd -P)
got=$(sbatch_value "$script" chdir) || fail "no --chdir directive"
[ "$got" = "$want" ] || fail "--chdir reads back as '$got', expected '$want'"
got=$(sbatch_value "$script" job-name) || fail "no --job-name directive"
[ "$got" = "$name" ] || fail "--job-name reads back as '$got', expected '$name'"
[ "$(sbatch_value "$script" array)" = "1-2%2" ] || fail "array: $(grep array "$script")"
(cd "$want" && SLURM_ARRAY_TASK_ID=1 bash sweep.sbatch) > task1.out 2>&1 ||
  fail "task 1: exit $?: $(cat task1.out)"
planted "task 1"
grep -q '"status":[[:space:]]*"ok"' "$dir/runs/0001/summary.json" || fail "task 1 did not run 0001"
[ ! -e "$dir/runs/0002/summary.json" ] || fail "task 1 ran 0002 too"
(cd "$want" && SLURM_ARRAY_TASK_ID=1 bash sweep.sbatch) > task1b.out 2>&1 || fail "task 1 again"
grep -qx "run 0001: done" task1b.out || fail "task 1 again: $(cat task1b.out)"

# ------------------------------------------------------------ 2. a bad task id
(cd "$want" && SLURM_ARRAY_TASK_ID='1;touch X4' bash sweep.sbatch) > task2.out 2>&1
rc=$?
[ $rc -eq 2 ] || fail "task id '1;touch X4': exit $rc: $(cat task2.out)"
planted "a bad task id"

# ------------------------------------------------------------ 3. control characters
expect_refused() { # what, sweep file, -o DIR[, message]
  "$BIN" sweep "$2" -o "$3" --slurm > refused.out 2>&1
  local rc=$?
  [ $rc -eq 2 ] || fail "$1: exit $rc, expected 2: $(cat refused.out)"
  grep -qF -- "${4:-holds the control character}" refused.out || fail "$1: message: $(cat refused.out)"
  [ ! -e "$3" ] || fail "$1: $3 was created"
  planted "$1"
}
printf '%s\n' '[sweep]' 'base = base.deck' 'substrate.mu = 5.7 kPa' > plain.ini
expect_refused "a newline in the directory" plain.ini $'nl\ntouch X5\n'
expect_refused "a tab in the directory" plain.ini $'tab\tdir'
nl_name=$'s\ntouch X6\n'
cp plain.ini "$nl_name.ini"
expect_refused "a newline in the file's name" "$nl_name.ini" plain_out
# Slurm reads these in the tasks' log names, which start with the directory
expect_refused "a '%' in the directory" plain.ini 'pct%jdir' "holds a '%', which Slurm reads"
expect_refused "a backslash in the directory" plain.ini 'bs\dir' "holds a '\', which Slurm reads"
exit 0
