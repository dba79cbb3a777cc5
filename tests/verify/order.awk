# order.awk - grid-convergence table of one study for verify.sh.
#
# Input: rows "cells,t_s,max_dh_h2,rms_dh_h2,max_ddelta_h2,rms_ddelta_h2"
# (softlevel compare --csv with the cell count in front), grids in increasing
# order.  t = 0 is skipped (the sharp step: first order, see verify.md).
# Variables: title, len_um (domain length, for dx), nmin (pairs whose coarse
# grid has at least nmin cells are "resolved" and checked), lo, hi (allowed
# order), dat (gnuplot data file), efloor (a per-time order is not checked, and marked *,
# when the finer grid's error is below it: the reference's own level; default 0).
# Output: markdown on stdout; "verify: FAIL ..." lines on stderr and exit 1
# when an observed order in the resolved range is outside [lo, hi].
# The error of a grid at a time is max over x of max(|dh|, |d delta|)/h2;
# its order between grids N and M is log(e_N/e_M)/log(M/N).
BEGIN { FS = ","; ng = 0; nt = 0; bad = 0; efloor += 0 }
$2 + 0 > 0 {
  n = $1 + 0; t = $2 + 0
  if (!(n in gi)) { gi[n] = ++ng; gn[ng] = n }
  if (!(t in ti)) { ti[t] = ++nt; tt[nt] = t }
  g = gi[n]; k = ti[t]
  eh[g, k] = $3 + 0; ed[g, k] = $5 + 0
  e[g, k] = eh[g, k] > ed[g, k] ? eh[g, k] : ed[g, k]
  if (eh[g, k] > mh[g]) mh[g] = eh[g, k]
  if (ed[g, k] > md[g]) md[g] = ed[g, k]
  if (e[g, k] > me[g]) me[g] = e[g, k]
}
function order(a, b) { return log(a / b) / log(gn[g + 1] / gn[g]) }
function check(p, what) {
  if (gn[g] >= nmin && !(p >= lo && p <= hi)) {
    printf "verify: FAIL %s: order %.3f between %d and %d cells (%s) is outside [%g, %g]\n",
           title, p, gn[g], gn[g + 1], what, lo, hi > "/dev/stderr"
    bad = 1
  }
}
END {
  printf "| cells | dx (nm) | max \\|dh\\|/h2 | max \\|d delta\\|/h2 | max (both) | order of max |\n"
  printf "|---:|---:|---:|---:|---:|---:|\n"
  for (g = 1; g <= ng; g++) {
    ord = "-"
    if (g < ng) {
      p = order(me[g], me[g + 1]); ord = sprintf("%.3f", p)
      if (gn[g] >= nmin) ord = ord " (checked)"
      check(p, "max over x and t")
    }
    printf "| %d | %.3f | %.4e | %.4e | %.4e | %s |\n", gn[g], 1e3 * len_um / gn[g], mh[g], md[g], me[g], ord
  }
  printf "\nPer output time, max over x of max(|dh|, |d delta|)/h2, and the order to the next grid:\n\n"
  printf "| t (s) |"; for (g = 1; g <= ng; g++) printf " %d |", gn[g]; printf "\n|---:|"
  for (g = 1; g <= ng; g++) printf "---:|"; printf "\n"
  for (k = 1; k <= nt; k++) {
    printf "| %g |", tt[k]
    for (g = 1; g <= ng; g++) {
      if (g < ng) {
        p = order(e[g, k], e[g + 1, k])
        if (e[g + 1, k] >= efloor) check(p, sprintf("t = %g s", tt[k]))
        printf " %.3e (%.2f%s) |", e[g, k], p, (e[g + 1, k] >= efloor ? "" : "*")
      }
      else printf " %.3e |", e[g, k]
    }
    printf "\n"
  }
  if (dat != "") {
    printf "# cells dx_nm max_both" > dat
    for (k = 1; k <= nt; k++) printf " t=%gs", tt[k] > dat
    printf "\n" > dat
    for (g = 1; g <= ng; g++) {
      printf "%d %.6g %.6e", gn[g], 1e3 * len_um / gn[g], me[g] > dat
      for (k = 1; k <= nt; k++) printf " %.6e", e[g, k] > dat
      printf "\n" > dat
    }
  }
  exit bad
}
