# setup.sh - the common start of the sweep test scripts, sourced as
#   SETUP_NAME=NAME; . "$(dirname "$0")/setup.sh"
# (NAME: the script's name in messages and its scratch directory's).  Sets
# BIN (the script's first argument, an absolute path), REPO (the repository's root)
# and T (a scratch directory, removed at exit, also the working directory),
# and defines fail MESSAGE (print it, exit 1).
set -u
BIN=$1
REPO=$(cd "$(dirname "$0")/../.." && pwd)
T=$(mktemp -d "/tmp/sl_test_${SETUP_NAME%.sh}_XXXXXX")
trap 'rm -rf "$T"' EXIT
fail() { echo "$SETUP_NAME: $*" >&2; exit 1; }
cd "$T" || exit 1
