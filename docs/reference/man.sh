#!/bin/sh
# docs/reference/man.sh [SOFTLEVEL] - writes the man page softlevel(1) to stdout from the
# program's own help: `softlevel --help` and each `softlevel CMD --help`, shown as they
# print (help2man reflows the synopsis and the key table into one paragraph, so the page
# keeps the text's own lines instead).  `make man` writes build/softlevel.1, `make install`
# installs it; tests/install/install.sh checks that `man -l` renders it.
set -eu
bin=${1:-bin/softlevel}
version=$("$bin" --version)

# roff: a backslash is \e; a line that starts with '.' or "'" would be a request.
esc() { sed -e 's/\\/\\e/g' -e "s/^\\([.']\\)/\\\\\\&\\1/"; }

cat <<EOF
.TH SOFTLEVEL 1 "" "$version" "User Commands"
.SH NAME
softlevel \\- elastocapillary levelling of thin viscous films on soft substrates
.SH SYNOPSIS
.nf
EOF
"$bin" --help | sed -n '/^usage:/,/^$/p' | sed -e 's/^usage: //' -e 's/^       //' -e '/^$/d' | esc
cat <<'EOF'
.fi
.SH DESCRIPTION
.nf
EOF
"$bin" --help | sed -e '/^usage:/,/^$/d' | esc
echo '.fi'
echo '.SH COMMANDS'
for c in run linear check compare sweep collect field plot fit; do
  echo ".SS $c"
  echo '.nf'
  "$bin" "$c" --help | esc
  echo '.fi'
done
cat <<'EOF'
.SH FILES
.TP
.I PREFIX/share/softlevel/inputs/
the example decks and their data (make install); \fBsoftlevel run\fR \fINAME\fR finds
\fINAME\fR or \fINAME\fR.deck there when it is not a file of the current directory
(\fBsoftlevel run paper_fig5\fR)
.TP
.I output/<deck name>/
the default result directory, relative to the current directory
.SH SEE ALSO
The manual: docs/ of the source tree (docs/tutorial.md, docs/reference/cli.md,
docs/reference/deck.md, docs/reference/outputs.md, docs/checks.md).
EOF
