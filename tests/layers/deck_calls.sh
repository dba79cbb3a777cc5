#!/bin/sh
# deck_calls.sh BUILD - deck.c is the top of the deck module (src/input/deck.c):
# it calls the steps, and no other file of src/input/ calls a function that
# deck.c defines (the shared context is deck_ctx.c, below the steps).  Reads
# the symbols of the built objects BUILD/input/*.o with nm; prints each call
# back as FILE: SYMBOL and exits 1 if there is one.  Run from the repository
# root after the build (make test).
set -u
B=${1:-build}
[ -f "$B/input/deck.o" ] || { echo "deck_calls: no $B/input/deck.o (build first)" >&2; exit 2; }
top=$(nm -g --defined-only "$B/input/deck.o" | awk '$2 ~ /^[TDBR]$/ { print $3 }')
bad=0
for o in "$B"/input/*.o; do
  [ "$o" = "$B/input/deck.o" ] && continue
  for s in $(nm -u "$o" | awk '{ print $2 }'); do
    if echo "$top" | grep -qx "$s"; then
      echo "src/input/$(basename "$o" .o).c: calls $s of deck.c (the top of the module)"
      bad=1
    fi
  done
done
[ $bad -eq 0 ] && echo "deck_calls: no file of src/input/ calls back into deck.c"
exit $bad
