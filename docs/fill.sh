#!/bin/sh
# docs/fill.sh PAGE... - rewrites the output shown in the ```console blocks of each page
# (README.md, docs/tutorial.md, docs/reference/cli.md) with what the commands print now.
# Each `$ ` line runs with /bin/sh, in order, in one scratch directory that holds only
# links to the repository's inputs/ and bin/softlevel (as tests/test_docs.c runs them);
# `$ make run` runs the Makefile's recipe and `$ make test` is left as it is. Run from the
# repository root after `make`; review the diff (timings change on every run) and commit.
set -eu
root=$(pwd)
[ -x bin/softlevel ] || { echo "fill.sh: build bin/softlevel first (make)" >&2; exit 2; }
for page in "$@"; do
  work=$(mktemp -d "${TMPDIR:-/tmp}/sl_fill_XXXXXX")
  ln -s "$root/inputs" "$work/inputs"
  mkdir "$work/bin" && ln -s "$root/bin/softlevel" "$work/bin/softlevel"
  out=$(mktemp "${TMPDIR:-/tmp}/sl_fill_page_XXXXXX")
  inblock=0
  while IFS= read -r line || [ -n "$line" ]; do
    case $inblock:$line in
      0:'```console'*) inblock=1; printf '%s\n' "$line" ;;
      1:'```'*) inblock=0; printf '%s\n' "$line" ;;
      1:'$ make test') printf '%s\n' "$line" ;;
      1:'$ make run')
        printf '%s\n' "$line"
        recipe=$(sed -n '/^run:/{n;s/^\t//;s/\$(BIN)/bin/;p;q;}' Makefile)
        printf '%s\n' "$recipe"
        (cd "$work" && sh -c "$recipe" </dev/null 2>/dev/null) || true ;;
      1:'$ '*)
        printf '%s\n' "$line"
        (cd "$work" && sh -c "${line#\$ }" </dev/null 2>/dev/null) || true ;;
      1:*) ;; # the old output
      *) printf '%s\n' "$line" ;;
    esac
  done <"$page" >"$out"
  cat "$out" >"$page" && rm -f "$out"
  rm -rf "$work"
done
