#!/bin/sh
# check.sh LAYER... - the include rule of src/README.md: a file in src/L/ or
# include/L/ may include the headers of L and of the layers before L in the
# list (lowest first), nothing above; a private header (no sl_ prefix) only
# from its own folder.  Every header must live in a layer's folder, and
# src/README.md must list the same layers in the same order.  Prints each
# violation as FILE:LINE: ... and exits 1 if there is one.  Run from the
# repository root (make layers, part of make test).
set -u
[ $# -gt 0 ] || { echo "usage: check.sh LAYER..." >&2; exit 2; }
layers="$*"
rank() { i=0; for l in $layers; do [ "$l" = "$1" ] && { echo $i; return; }; i=$((i + 1)); done; echo -1; }

bad=0
# README's table rows "| `L/` | ..." in order
doc=$(sed -n 's/^| `\([a-z_]*\)\/` |.*/\1/p' src/README.md | tr '\n' ' ' | sed 's/ $//')
if [ "$doc" != "$layers" ]; then
  echo "src/README.md: its table lists the layers '$doc', the Makefile's LAYERS are '$layers'"
  bad=1
fi
for f in include/*.h src/*.c src/*.h; do
  [ -e "$f" ] || continue
  echo "$f: outside every layer's folder (src/LAYER/, include/LAYER/: src/README.md)"
  bad=1
done
for l in $layers; do
  r=$(rank "$l")
  for f in src/$l/*.[ch] include/$l/*.h; do
    [ -e "$f" ] || continue
    grep -n '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$f" |
      sed 's/^\([0-9]*\):[^"]*"\([^"]*\)".*/\1 \2/' > "${TMPDIR:-/tmp}/layers.$$"
    while read -r line h; do
      if [ -e "src/$l/$h" ]; then continue; fi
      base=$(basename "$h")
      hits=$(ls include/*/"$base" 2>/dev/null)
      if [ -z "$hits" ]; then
        echo "$f:$line: includes \"$h\", which is in no layer's include/ folder (nor a private header of src/$l/)"
        bad=1
        continue
      fi
      m=$(echo "$hits" | head -1 | cut -d/ -f2)
      rm_=$(rank "$m")
      if [ "$rm_" -gt "$r" ]; then
        echo "$f:$line: layer $l includes \"$h\" of layer $m, which is above it ($layers: lowest first)"
        bad=1
      fi
    done < "${TMPDIR:-/tmp}/layers.$$"
    rm -f "${TMPDIR:-/tmp}/layers.$$"
  done
done
[ $bad -eq 0 ] && echo "layers: every include follows src/README.md ($layers)"
exit $bad
