# check.awk - measurements on softlevel output files, for tests/stress/stress.sh.
#
#   awk -v mode=run  -v h2=H  -f check.awk DIR/series.csv DIR/profiles.csv
#       prints: mass_rel_err min_thickness_m nonfinite_count flat_end_h2
#       mass error = max_t |V(t) - V(0)| / V(0) (volume_m2, series.csv);
#       thickness = h_m - delta_m (profiles.csv); flat_end = (max h - min h)/h2
#       at the last output time.
#   awk -v mode=refine -v h2=H -f check.awk COARSE/profiles.csv FINE/profiles.csv
#       prints the max over output times t > 0 and coarse cells i of
#       |h_c(i) - (h_f(2i) + h_f(2i+1))/2| / h2 (fine cells averaged onto the
#       coarse ones: the finite-volume restriction), i.e. the coarse grid's error
#       measured against the grid twice as fine.
BEGIN { FS = ","; nonfinite = 0; maxerr = 0 }
FNR == 1 { file++; next }
# profiles.csv: two empty lines between two time blocks (gnuplot's index)
NF == 0 { next }
# w_m (series.csv column 2) is empty (undefined) by contract when the profile has no crossing
{
  for (k = 1; k <= NF; k++) if (!(mode == "run" && file == 1 && k == 2)) if ($k ~ /[nN][aA][nN]|[iI][nN][fF]/) nonfinite++
}
mode == "run" && file == 1 {
  v = $8 + 0
  if (!seen_v0) { v0 = v; seen_v0 = 1 }
  e = (v - v0) / v0; if (e < 0) e = -e
  if (e > mass) mass = e
  next
}
mode == "run" && file == 2 {
  th = $3 - $4
  if (!seen_th || th < minth) { minth = th; seen_th = 1 }
  if ($1 != tlast) { tlast = $1; hmax = $3; hmin = $3 }
  if ($3 > hmax) hmax = $3
  if ($3 < hmin) hmin = $3
  next
}
mode == "refine" && file == 1 {
  if ($1 != tc) { tc = $1; nt++; i = 0 }
  hc[nt, i++] = $3
  next
}
mode == "refine" && file == 2 {
  if ($1 != tf) { tf = $1; mt++; j = 0 }
  if (j % 2 == 0) first = $3
  else if ($1 + 0 > 0) {
    d = hc[mt, (j - 1) / 2] - 0.5 * (first + $3); if (d < 0) d = -d
    if (d > maxerr) maxerr = d
  }
  j++
  next
}
END {
  if (mode == "run")
    printf "%.3g %.6g %d %.3g\n", mass, minth, nonfinite, (hmax - hmin) / h2
  else
    printf "%.3g %d\n", maxerr / h2, nonfinite
}
