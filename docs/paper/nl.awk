# nl.awk - the nonlinear study's effects from all.csv (make paper; see gen.sh, rows.awk).
#
#   awk -F, [-v set=SET] -f nl.awk all.csv > nl.csv
#
# SET: the rows' set, nl (the page's runs) unless given (convnl: their companions, gen.sh).
# For every h2/h0 (r), substrate (mu; "rigid") and output time k, compares each variant with the
# linearised run (mobility = linear, drag = linear) of the same case. Variants: NL = nonlinear
# mobility alone, LN = nonlinear drag alone, NN = both (rigid: NL only). dip = h1 - min thickness,
# bump = max thickness - h1 - h2 (the liquid thickness's extrema nearest the step), asym =
# (bump - dip)/h2 (0 for the linear equation on a rigid substrate, whose profile is odd).
# Columns: r,mu_Pa,k,t_s,T_um4,tau,var,dw_rel,ddip_h2,dbump_h2,asym,asym_lin,ddmax_rel,dexpo,expo,expo_lin
$1 == ((set == "") ? "nl" : set) {
  r = sprintf("%.4g", $5 / $6); mu = ($10 == "rigid") ? "rigid" : $7
  v = (($11 == "nonlinear") ? "N" : "L") (($10 == "rigid") ? "L" : (($12 == "nonlinear") ? "N" : "L"))
  key = r SUBSEP mu SUBSEP $15
  if (!(key in seen)) { seen[key] = 1; order[++n] = key; R[key] = r; M[key] = mu; K[key] = $15; t[key] = $16; T[key] = $17; tau[key] = $18 }
  h1[key] = $4; h2[key] = $5
  w[key, v] = $19; ex[key, v] = $20; dm[key, v] = $29
  dip[key, v] = ($26 == "") ? "" : $4 - $26; bump[key, v] = ($28 == "") ? "" : $28 - $4 - $5
}
function rel(a, b) { return (a == "" || b == "" || b == 0) ? "" : sprintf("%.6g", a / b - 1) }
function dif(a, b, s) { return (a == "" || b == "") ? "" : sprintf("%.6g", (a - b) / s) }
function asy(key, v) { return (dip[key, v] == "" || bump[key, v] == "") ? "" : sprintf("%.6g", (bump[key, v] - dip[key, v]) / h2[key]) }
BEGIN { print "r,mu_Pa,k,t_s,T_um4,tau,var,dw_rel,ddip_h2,dbump_h2,asym,asym_lin,ddmax_rel,dexpo,expo,expo_lin" }
END {
  for (i = 1; i <= n; i++) {
    key = order[i]
    for (j = 1; j <= 3; j++) {
      v = (j == 1) ? "NL" : (j == 2) ? "LN" : "NN"
      if (!((key, v) in w)) continue
      printf "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", R[key], M[key], K[key], t[key], T[key], tau[key], v,
        rel(w[key, v], w[key, "LL"]), dif(dip[key, v], dip[key, "LL"], h2[key]), dif(bump[key, v], bump[key, "LL"], h2[key]),
        asy(key, v), asy(key, "LL"), (M[key] == "rigid") ? "" : rel(dm[key, v], dm[key, "LL"]),
        dif(ex[key, v], ex[key, "LL"], 1), ex[key, v], ex[key, "LL"]
    }
  }
}
