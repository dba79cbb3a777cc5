#!/bin/sh
# params.sh - sl_params holds its output times and paths as pointers
# (include/base/sl_params.h), so in src/ and tests/ nothing may take the size
# of one of those fields (sizeof p->deck_path was a 4096-byte buffer before and
# is 8 bytes now: a buffer sized so would truncate or overflow; use
# SL_PATH_CAP), and no sl_params variable may be static (it is small: a local
# keeps every function reentrant).  Prints each violation as FILE:LINE: ...
# and exits 1 if there is one.  Run from the repository root (make layers).
set -u
bad=0
files=$(ls src/*/*.c src/*/*.h include/*/*.h tests/*.c tests/*.h tests/*/*.c 2>/dev/null)
hits=$(grep -nE 'sizeof[[:space:](]*[A-Za-z_][A-Za-z_0-9]*(\.|->)(deck_path|initial_file|from_dir|t_out)([^[A-Za-z_0-9]|$)' $files)
if [ -n "$hits" ]; then
  echo "$hits" | sed 's/$/  <- the size of a pointer field of sl_params (use SL_PATH_CAP)/'
  bad=1
fi
hits=$(grep -nE '^[[:space:]]*static[[:space:]]+(const[[:space:]]+)?sl_params[[:space:]]+[A-Za-z_][A-Za-z_0-9]*[[:space:]]*([;,=[]|$)' $files |
       grep -v 'static const sl_params')
if [ -n "$hits" ]; then
  echo "$hits" | sed 's/$/  <- a static sl_params (a local is small enough and reentrant)/'
  bad=1
fi
[ $bad -eq 0 ] && echo "params: no static sl_params, no sizeof of its pointer fields"
exit $bad
