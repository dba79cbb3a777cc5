# pair.awk - the size of one relaxed assumption, output by output (make paper: assumptions.sh).
#
#   awk -F, -v name=CASE -v what=ASSUMPTION -f docs/paper/valid.awk -f docs/paper/pair.awk A.csv B.csv
#
# A.csv, B.csv: rows.awk's rows (no header) of the run with the assumption relaxed (A) and of the
# paper's model (B), at the same output times (rows.awk's k). One CSV line per output of B:
#   name, what, k, T_um4, tau, dw, ddip
# dw = w_A/w_B - 1, ddip = (dip_A - dip_B)/h2 with dip = h1 - th_dip (the liquid thickness's dip
# below h1, rows.awk's th_dip_m): positive when the relaxed model's width or dip is larger. Both
# are empty where either run's width is under 4 cells (valid.awk's grid grade 2: not resolved)
# or undefined, and ddip where either run has no thickness dip.
NR == FNR { wa[$15] = $19; da[$15] = $26; ta[$15] = $16; next }
{
  k = $15
  if (!(k in wa) || ta[k] != $16) { printf "pair.awk: %s %s: output %s of B has no match in A\n", name, what, k > "/dev/stderr"; bad = 1; exit 1 }
  ok = ($19 != "" && wa[k] != "")
  if (ok) { vstat("", $19, $6, $33, 1); ok = (VG < 2) }
  if (ok) { vstat("", wa[k], $6, $33, 1); ok = (VG < 2) }
  dw = ok ? sprintf("%.6g", wa[k] / $19 - 1) : ""
  ddip = (ok && $26 != "" && da[k] != "") ? sprintf("%.6g", ($26 - da[k]) / $5) : ""
  printf "%s,%s,%d,%.6g,%s,%s,%s\n", name, what, k, $17, $18, dw, ddip
}
