#!/bin/sh
# tests/install/install.sh - `make install PREFIX=...` (run from the repository root by
# test_cli's cli/make_install_ships_examples_and_a_man_page): the binary, the example decks
# with their data under share/softlevel/inputs/ and the man page; `softlevel run NAME` and
# `check NAME` find a shipped example from another directory (the AFM deck's CSV resolves
# from the installed copy); `man -l` renders the page; uninstall removes it all.
set -eu
fail() { echo "install.sh: $*" >&2; exit 1; }
d=$(mktemp -d /tmp/sl_test_inst_XXXXXX)
trap 'rm -rf "$d"' EXIT
pre=$d/pre
MAKEFLAGS= MFLAGS= make -s install PREFIX="$pre" >"$d/make.txt" 2>&1 || { cat "$d/make.txt" >&2; fail "make install failed"; }
b=$pre/bin/softlevel
[ -x "$b" ] || fail "no $b"
for f in paper_fig5.deck afm_example.deck afm_example.csv sweep_example.sweep \
         fit_example/example.fit fit_example/scans.csv paper/fig5.deck; do
  cmp -s "inputs/$f" "$pre/share/softlevel/inputs/$f" || fail "share/softlevel/inputs/$f missing or different"
done
[ "$(find inputs -type f | wc -l)" = "$(find "$pre/share/softlevel/inputs" -type f | wc -l)" ] ||
  fail "not every file of inputs/ was installed"
mkdir "$d/elsewhere"
cd "$d/elsewhere"
# by name, from a directory with no deck: the shipped one, said on stderr
"$b" run paper_fig5 --set grid.cells=256 --set 'time.outputs=1 s, 10 s' -q 2>err.txt ||
  { cat err.txt >&2; fail "run paper_fig5 by name failed"; }
grep -q "paper_fig5: the shipped example $(cd "$pre" && pwd -P)/share/softlevel/inputs/paper_fig5.deck" err.txt ||
  fail "no note of the shipped deck: $(cat err.txt)"
[ -f output/paper_fig5.cells=256.outputs=1s_10s/summary.json ] || fail "no result: $(ls -R output)"
# a directory of that name here (output/'s, say) does not hide the example
mkdir -p sub/paper_fig5 && (cd sub && "$b" check paper_fig5 >/dev/null 2>&1) ||
  fail "a directory paper_fig5 hid the shipped deck"
# the AFM deck's 'file = afm_example.csv' is relative to the installed deck
"$b" check afm_example >check.txt 2>&1 || { cat check.txt >&2; fail "check afm_example failed"; }
# a local file of that name wins over the shipped one
printf '[film]\nh1 = x\n' > paper_fig5.deck
if "$b" check paper_fig5 >/dev/null 2>&1; then fail "the local paper_fig5.deck was not taken"; fi
# not found: exit 2, the places looked in named
st=0; "$b" run no_such_example -q 2>err.txt || st=$?
[ "$st" = 2 ] || fail "an unknown name: exit $st"
grep -q "share/softlevel/inputs/" err.txt || fail "the message does not say where: $(cat err.txt)"
# the man page renders, with the synopsis and a command's options on their own lines
man -l "$pre/share/man/man1/softlevel.1" >man.txt 2>man.err || { cat man.err >&2; fail "man -l failed"; }
[ ! -s man.err ] || fail "man -l warns: $(cat man.err)"
grep -q '^ *softlevel run DECK \[--set S.K=V\]' man.txt || fail "no synopsis in the man page"
grep -q '^ *--all  *every output time' man.txt || fail "no field options in the man page"
grep -q 'share/softlevel/inputs/' man.txt || fail "the man page does not name the examples"
cd - >/dev/null
MAKEFLAGS= MFLAGS= make -s uninstall PREFIX="$pre" >/dev/null 2>&1 || fail "make uninstall failed"
[ -z "$(find "$pre" -type f)" ] || fail "uninstall left $(find "$pre" -type f | head -3)"
echo "install.sh: ok"
