# valid.awk - where an output of docs/paper's runs stands (make paper; plots.sh and write.sh
# prepend these functions to their programs). Three conditions, each graded 0 (holds),
# 1 (marginal) or 2 (fails):
#   quasi-static layer  tau = E t/eta = 3 mu t/eta  >= 10, 1 to 10, < 1  (the layer's response
#                       time eta/mu against t; a rigid substrate: 0)
#   lubrication         w/h0                        >= 3, 1 to 3, < 1
#   grid                w/dx (cells across w)       >= 8, 4 to 8, < 4 (an undefined w: 2)
# write.sh prints the lubrication model's measured error at the two w/h0 bounds (the Stokes
# runs) and the grid's at the two w/dx bounds (the convergence runs), so the grades are checked
# against the runs, not assumed.
function vgrade(x, lo, hi) { return (x < lo) ? 2 : (x < hi) ? 1 : 0 }
# vstat(tau, w, h0, dx, stokes): sets VT, VL, VG and returns the worst grade; stokes = 1 skips
# the lubrication condition (the Stokes model does not need it)
function vstat(tau, w, h0, dx, stokes,    m) {
  VT = (tau == "") ? 0 : vgrade(tau + 0, 1, 10)
  if (w == "") { VL = 2; VG = 2 } else { VL = stokes ? 0 : vgrade(w / h0, 1, 3); VG = vgrade(w / dx, 4, 8) }
  m = VT; if (VL > m) m = VL; if (VG > m) m = VG
  return m
}
# vrow(): vstat of the current all.csv row (rows.awk's columns: tau $18, w $19, h0 $6, dx $33)
function vrow() { return vstat($18, $19, $6, $33, $13 == "stokes") }
# vwhy(): the conditions graded 2 (else 1) by the last vstat, as "tau < 1, w < h0, w < 4 cells"
function vwhy(   s, g) {
  g = (VT == 2 || VL == 2 || VG == 2) ? 2 : 1; s = ""
  if (VT == g) s = s (s == "" ? "" : ", ") (g == 2 ? "tau < 1" : "tau < 10")
  if (VL == g) s = s (s == "" ? "" : ", ") (g == 2 ? "w < h0" : "w < 3 h0")
  if (VG == g) s = s (s == "" ? "" : ", ") (g == 2 ? "w < 4 cells" : "w < 8 cells")
  return s
}
# vmark(g): the mark the tables put next to a number: "" (holds), "°" (marginal), "✗" (fails)
function vmark(g) { return (g == 2) ? "✗" : (g == 1) ? "°" : "" }
