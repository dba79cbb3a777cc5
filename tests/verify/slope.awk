# slope.awk - a difference against a small parameter, for verify.sh.
#
# Input: rows "param,t_s,max_dh_h2,rms_dh_h2,max_ddelta_h2,rms_ddelta_h2";
# t = 0 is skipped.  The difference of one param is max over x and t of
# max(|dh|, |d delta|)/h2.  Prints a markdown table (param, difference, local
# slope to the next row) and the least-squares slope of log(diff) against
# log(param); writes "param diff" rows to dat.  Variables: title, pname
# (column heading), lo, hi (allowed slope; no check when both are empty).
# Exit 1 (with "verify: FAIL" on stderr) when the slope is outside [lo, hi].
BEGIN { FS = ","; n = 0 }
$2 + 0 > 0 {
  x = $1 + 0
  if (!(x in xi)) { xi[x] = ++n; xs[n] = x }
  i = xi[x]
  d = $3 + 0 > $5 + 0 ? $3 + 0 : $5 + 0
  if (d > dmax[i]) dmax[i] = d
  if ($3 + 0 > dh[i]) dh[i] = $3 + 0
  if ($5 + 0 > dd[i]) dd[i] = $5 + 0
}
END {
  printf "| %s | max \\|dh\\|/h2 | max \\|d delta\\|/h2 | max (both) | local slope |\n|---:|---:|---:|---:|---:|\n", pname
  sx = sy = sxx = sxy = 0
  for (i = 1; i <= n; i++) {
    lx = log(xs[i]); ly = log(dmax[i])
    sx += lx; sy += ly; sxx += lx * lx; sxy += lx * ly
    loc = i < n ? sprintf("%.3f", log(dmax[i] / dmax[i + 1]) / log(xs[i] / xs[i + 1])) : "-"
    printf "| %.5g | %.4e | %.4e | %.4e | %s |\n", xs[i], dh[i], dd[i], dmax[i], loc
    if (dat != "") printf "%.8g %.6e\n", xs[i], dmax[i] > dat
  }
  s = (n * sxy - sx * sy) / (n * sxx - sx * sx)
  printf "\nLeast-squares slope of log(max difference) against log(%s): **%.3f**", pname, s
  bad = 0
  if (lo != "" && hi != "") {
    printf " (required in [%g, %g])", lo, hi
    if (!(s >= lo && s <= hi)) {
      printf "verify: FAIL %s: slope %.3f is outside [%g, %g]\n", title, s, lo, hi > "/dev/stderr"
      bad = 1
    }
  }
  printf "\n"
  exit bad
}
