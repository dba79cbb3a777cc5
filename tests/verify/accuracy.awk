# accuracy.awk - the a-posteriori error estimate of a run against its true
# error (tests/verify/accuracy.sh).
#
#   awk -v h2=H2_M -f accuracy.awk RUN/summary.json REF/profiles.csv RUN/profiles.csv
#
# Reads error_estimate.outputs[].t_s and .error_h2 and grid.order from the
# summary, the reference profiles (a grid of r times the run's cells, r an
# even integer: the grids nest), then the run's profiles, and prints for
# every output time
#   t_s estimate_h2 true_h2 ratio
# with true = max over x of |h_run - R h_ref| / h2.  Order 2 writes cell
# averages: R h_ref is the average of the r reference cells of a run's cell
# (exact).  Order 4 writes point values at the centres: R h_ref is the
# reference at the run's centre, the face between its reference cells
# r/2 - 1 and r/2, by the 4-point midpoint rule (-f0 + 9 f1 + 9 f2 - f3)/16
# (fourth order; an average would be off by dx^2 h''/24).
FNR == 1 { file++ }
file == 1 && /"error_estimate"/ { inest = 1 }
file == 1 && /"order"/ && !inest && !order { gsub(/[^0-9]/, "", $2); order = $2 + 0 }
file == 1 && inest && /"t_s"/ { gsub(/[^0-9.eE+-]/, "", $2); te[ne] = $2 + 0 }
file == 1 && inest && /"error_h2"/ { gsub(/[^0-9.eE+-]/, "", $2); est[ne++] = $2 + 0 }
file == 1 { next }
FNR == 1 || $0 == "" { next }
{
  split($0, f, ",")
  t = f[1] + 0
  if (file == 2) {
    if (!(t in nr)) { nr[t] = 0; tr[nt++] = t }
    ref[t, nr[t]++] = f[3] + 0
  } else {
    if (!(t in na)) { na[t] = 0; ta[nta++] = t }
    run[t, na[t]++] = f[3] + 0
  }
}
END {
  for (k = 0; k < ne; k++) {
    t = te[k]
    # the output time of the files nearest t (the summary prints 6 digits)
    best = -1
    for (j = 0; j < nta; j++) if (ta[j] > 0 && (best < 0 || abs(ta[j] - t) < abs(ta[best] - t))) best = j
    if (best < 0) { print "accuracy.awk: no profile at t = " t > "/dev/stderr"; exit 1 }
    tt = ta[best]
    if (!(tt in nr)) { print "accuracy.awk: the reference has no t = " tt > "/dev/stderr"; exit 1 }
    n = na[tt]; r = nr[tt] / n
    if (r != int(r) || r < 1) { print "accuracy.awk: grids do not nest" > "/dev/stderr"; exit 1 }
    m = 0
    for (i = 0; i < n; i++) {
      if (order == 4) {
        c = i * r + r / 2 # the reference cell right of the run's centre
        s = r * (-ref[tt, c - 2] + 9 * ref[tt, c - 1] + 9 * ref[tt, c] - ref[tt, c + 1]) / 16
        if (c - 2 < 0 || c + 1 >= nr[tt]) { s = 0; for (j = 0; j < r; j++) s += ref[tt, i * r + j] }
      } else {
        s = 0
        for (j = 0; j < r; j++) s += ref[tt, i * r + j]
      }
      d = run[tt, i] - s / r
      if (d < 0) d = -d
      if (d > m) m = d
    }
    tru = m / h2
    printf "%.6g %.4g %.4g %.3f\n", tt, est[k], tru, (tru > 0 ? est[k] / tru : 0)
  }
}
function abs(x) { return x < 0 ? -x : x }
