#!/bin/bash
# bench/sweep_speed.sh BIN [REPS] - 8 runs of the default deck one after the
# other and as a sweep on 2 jobs (GNU parallel), REPS times (default 3),
# alternating; prints each wall time and the ratio sweep/serial.  Not a test:
# on a machine other work loads, the ratio says little (report the load).
set -u
BIN=$1
REPS=${2:-3}
REPO=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d /tmp/sl_sweep_speed_XXXXXX)
trap 'rm -rf "$T"' EXIT
cp "$REPO/inputs/paper_fig5.deck" "$T/"
{ echo '[sweep]'; echo 'base = paper_fig5.deck'
  echo 'substrate.mu = 25 kPa, 25 kPa, 25 kPa, 25 kPa, 25 kPa, 25 kPa, 25 kPa, 25 kPa'; } > "$T/eight.ini"
now() { date +%s.%N; }
echo "rep,serial_s,sweep_s,ratio,load_1min"
for r in $(seq "$REPS"); do
  rm -rf "$T/ser" "$T/sw"
  a=$(now)
  for i in 1 2 3 4 5 6 7 8; do "$BIN" run "$T/paper_fig5.deck" -o "$T/ser/$i" -q || exit 1; done
  b=$(now)
  "$BIN" sweep "$T/eight.ini" -o "$T/sw" --jobs 2 > /dev/null || exit 1
  c=$(now)
  awk -v r="$r" -v a="$a" -v b="$b" -v c="$c" -v l="$(cut -d' ' -f1 /proc/loadavg)" \
    'BEGIN { printf "%d,%.3f,%.3f,%.3f,%s\n", r, b - a, c - b, (c - b) / (b - a), l }'
done
