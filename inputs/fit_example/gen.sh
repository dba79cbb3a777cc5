#!/bin/sh
# gen.sh [BIN] [RUN_DIR] - regenerate the SYNTHETIC scans.csv of this example: a run of
# truth.deck (BIN default bin/softlevel, its result in RUN_DIR, default
# build/fit_example_truth), sampled at every 4th cell within +-6 um at each output time,
# each scan shifted by an x offset uniform in +-50 nm and given Gaussian noise of 0.5 nm
# (Park-Miller generator s <- 16807 s mod (2^31 - 1), s0 = 2385, exact in any awk;
# Box-Muller).  Writes scans.csv next to this script.
set -eu
here=$(dirname "$0")
bin=${1:-bin/softlevel}
run=${2:-build/fit_example_truth}
"$bin" run "$here/truth.deck" -o "$run" --force -q
awk -F, 'function u() { s = (16807 * s) % 2147483647; return s / 2147483647 }
function g() { return sqrt(-2 * log(u())) * cos(6.283185307179586 * u()) }
BEGIN { s = 2385
  print "# SYNTHETIC scans (not a measurement) made by gen.sh from truth.deck:"
  print "# eta = 2.5e6 Pa s, mu = 25 kPa, Gaussian noise 0.5 nm, an x offset per scan."
  print "t [s],x [um],h [nm]" }
NR > 1 && $1 + 0 > 0 {
  if ($1 != tprev) { off = (u() - 0.5) * 100e-9; tprev = $1; i = 0 }
  if (i++ % 4 == 0 && $2 >= -6e-6 && $2 <= 6e-6)
    printf "%.6g,%.6f,%.4f\n", $1, ($2 - off) * 1e6, $3 * 1e9 + 0.5 * g() }' \
  "$run/profiles.csv" > "$here/scans.csv"
