# stokes.awk - Stokes-elastic against lubrication-elastic per rescaled time,
# for verify.sh.
#
# Input: rows "h0_nm,t_s,max_dh_h2,rms_dh_h2,max_ddelta_h2,rms_ddelta_h2",
# the h0 blocks in decreasing h0, the times of a block being base times
# scaled by (180 nm/h0)^3 (fixed gamma h0^3 t/eta); t = 0 is skipped.  Prints
# a markdown table of max(|dh|, |d delta|)/h2 with a column per base time, and
# under it the least-squares slope of log(diff) against log(h0) over all h0
# and the local slope of the two smallest h0.  Variables: g_over_eta
# (gamma/eta in m/s, for the rescaled time gamma h0^3 t/eta in um^4), dat
# (gnuplot data file: h0 and one column per rescaled time).
BEGIN { FS = ","; n = 0; nt = 0 }
$2 + 0 > 0 {
  x = $1 + 0
  if (!(x in xi)) { xi[x] = ++n; xs[n] = x; k = 0 }
  k++; if (k > nt) { nt = k; tau[k] = g_over_eta * (x * 1e-9) ^ 3 * $2 * 1e24 }
  d[n, k] = $3 + 0 > $5 + 0 ? $3 + 0 : $5 + 0
}
END {
  printf "| h0 (nm) |"; for (k = 1; k <= nt; k++) printf " %.3g um^4 |", tau[k]
  printf "\n|---:|"; for (k = 1; k <= nt; k++) printf "---:|"; printf "\n"
  for (i = 1; i <= n; i++) {
    printf "| %g |", xs[i]; for (k = 1; k <= nt; k++) printf " %.3e |", d[i, k]; printf "\n"
  }
  printf "| slope, all h0 |"
  for (k = 1; k <= nt; k++) {
    sx = sy = sxx = sxy = 0
    for (i = 1; i <= n; i++) { lx = log(xs[i]); ly = log(d[i, k]); sx += lx; sy += ly; sxx += lx * lx; sxy += lx * ly }
    printf " %.3f |", (n * sxy - sx * sy) / (n * sxx - sx * sx)
  }
  printf "\n| slope, %g to %g nm |", xs[n - 1], xs[n]
  for (k = 1; k <= nt; k++) printf " %.3f |", log(d[n - 1, k] / d[n, k]) / log(xs[n - 1] / xs[n])
  printf "\n"
  if (dat != "") {
    printf "# h0_nm, then max difference/h2 per rescaled time (um^4):" > dat
    for (k = 1; k <= nt; k++) printf " %.3g", tau[k] > dat
    printf "\n" > dat
    for (i = 1; i <= n; i++) { printf "%g", xs[i] > dat; for (k = 1; k <= nt; k++) printf " %.6e", d[i, k] > dat; printf "\n" > dat }
  }
}
