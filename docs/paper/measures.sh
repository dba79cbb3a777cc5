# measures.sh - sourced by write.sh (make paper): the study's measures beyond the paper's
# statements, each a shell function that prints a section of docs/paper.md or sets variables
# for it: the validity map (valid.awk), the convergence of the quoted numbers, the step's width,
# the fitted slope over the experiments' window, Fig. 4's definitions, the parameter sets'
# sources and the supplement's long-wave limit. Uses write.sh's q, q2, F, RW, A and WORK.

# conv_f5: the Fig. 5 numbers on the page's run (fig5: 2048 cells, 4 outputs a decade), with
# outputs 16 a decade (conv_f5c2048) and on 4096 and 8192 cells; one line per number:
# key|what|format|page|dense|4096|8192
F5C='
  function crossing(v, L,    i, a) { for (i = 1; i < n[v]; i++) if (d[v, i] >= L && d[v, i + 1] < L) {
      a = log(L / d[v, i]) / log(d[v, i + 1] / d[v, i]); return exp(log(t[v, i]) + a * log(t[v, i + 1] / t[v, i])) }
    return "" }
  function att(v, x, A,    i) { for (i = 1; i <= n[v]; i++) if (abs(t[v, i] / x - 1) < 1e-6) return A[v, i]; return "" }
  ($2 == "fig5" || $2 ~ /^conv_f5c[0-9]+$/) { v = $2; n[v]++; i = n[v]; t[v, i] = $16; d[v, i] = $29 * 1e9; w[v, i] = $19 * 1e9; e[v, i] = $20
    dip[v, i] = ($26 == "") ? "" : ($4 - $26) * 1e9; bump[v, i] = ($28 == "") ? "" : ($28 - $4 - $5) * 1e9 }
  function line(key, what, p,    j, v, x) { printf "%s\t%s\t%s", key, what, p
    for (j = 1; j <= 4; j++) { v = V[j]
      if (key == "t25") x = crossing(v, 25); else if (key == "t22") x = crossing(v, 22); else if (key == "d1") x = att(v, 1, d)
      else if (key == "d100") x = att(v, 100, d); else if (key == "dip1") x = att(v, 1, dip); else if (key == "dip1e4") x = att(v, 1e4, dip)
      else if (key == "bump1") x = att(v, 1, bump); else if (key == "w1") x = att(v, 1, w); else if (key == "w1e4") x = att(v, 1e4, w)
      else if (key == "e100") x = att(v, 100, e); else x = att(v, 1e4, e)
      printf "\t%s", x }
    printf "\n" }
  END { split("fig5 conv_f5c2048 conv_f5c4096 conv_f5c8192", V, " ")
    line("d1", "max\\|δ\\| at 1 s (nm)", "%.2f"); line("d100", "max\\|δ\\| at 100 s (nm)", "%.2f"); line("t25", "time of max\\|δ\\| = 25 nm (s)", "%.1f")
    line("t22", "time of max\\|δ\\| = 22 nm (s)", "%.0f"); line("w1", "w at 1 s (nm)", "%.1f"); line("w1e4", "w at 10^4 s (nm)", "%.1f")
    line("dip1", "thickness dip at 1 s (nm)", "%.2f"); line("dip1e4", "thickness dip at 10^4 s (nm)", "%.2f"); line("bump1", "thickness bump at 1 s (nm)", "%.2f")
    line("e100", "local exponent at 100 s", "%.4f"); line("e1e4", "local exponent at 10^4 s", "%.4f") }'
conv_f5() { q "$F$F5C"; }
# unc VALUE FINE FINEST FMT: "VALUE ± U" with U = |VALUE - FINEST| + |FINE - FINEST| (the page's
# value against the finest run, plus the finest run's own change from the grid before it)
unc() { awk -v a="$1" -v b="$2" -v c="$3" -v p="$4" 'function abs(x) { return x < 0 ? -x : x }
  BEGIN { if (a == "" || c == "") { print "-"; exit } printf p " ± " p "\n", a, abs(a - c) + abs(b - c) }'; }
# nl_u COND SPEC: sec. 9's grid and sampling uncertainty of a table: over the rows of nl.csv
# (nl.awk) that the awk condition COND selects, the largest |page - companion| of each column of
# SPEC ("col:scale:label;..."), the companion the same case, effect and time in nl_conv.csv
# (gen.sh's convnl_*: 4096 cells, 16 outputs a decade). Prints "label U (at the page's value
# there), ... (N page entries)"
nl_u() {
  awk -F, -v spec="$2" 'function abs(x) { return x < 0 ? -x : x }
    BEGIN { ns = split(spec, S, ";"); for (j = 1; j <= ns; j++) { split(S[j], y, ":"); c[j] = y[1]; sc[j] = y[2]; lab[j] = y[3] } }
    NR == FNR { if (FNR > 1) C[$1, $2, sprintf("%.6g", $4), $7] = $0; next }
    FNR == 1 { next }
    '"$1"' { key = $1 SUBSEP $2 SUBSEP sprintf("%.6g", $4) SUBSEP $7; if (!(key in C)) { miss++; next }
      split(C[key], z, ","); nm++
      for (j = 1; j <= ns; j++) if ($c[j] != "" && z[c[j]] != "") { d = abs($c[j] - z[c[j]]) * sc[j]; if (d > m[j]) { m[j] = d; at[j] = $c[j] * sc[j] } } }
    END { for (j = 1; j <= ns; j++) printf "%s%s %.2g%s", (j > 1) ? ", " : "", lab[j], m[j], (m[j] > 0) ? sprintf(" (at %+.3g)", at[j]) : ""
      printf " (%d page entries%s)", nm, miss ? sprintf("; %d without a companion", miss) : "" }' "$WORK/nl_conv.csv" "$WORK/nl.csv"
}
# nl_spans SET: sec. 9's table of the longest stretch of the local exponent within 1/6 +- 0.02,
# per case of the set (nl: the page's runs; convnl: their companions)
nl_spans() {
  q "$F"'
  $1 == "'"$1"'" { key = $2 SUBSEP $3; if (!(key in n)) o[++m] = key; n[key]++; TT[key, n[key]] = $17; EE[key, n[key]] = $20
    sub_[key] = ($10 == "rigid") ? "rigid" : $7; r_[key] = sprintf("%.3g", $5 / $6); v_[key] = (($11 == "nonlinear") ? "N" : "L") (($10 == "rigid") ? "L" : (($12 == "nonlinear") ? "N" : "L")) }
  END { for (i = 1; i <= m; i++) { key = o[i]; for (j = 1; j <= n[key]; j++) { TT[j] = TT[key, j]; EE[j] = EE[key, j] }
      span(n[key], '"$BAND_LO, $BAND_HI"'); c = sub_[key] SUBSEP r_[key]; if (!(c in cs)) { cs[c] = 1; co[++nc] = c }
      val[c, v_[key]] = spantxt() }
    for (i = 1; i <= nc; i++) { split(co[i], p, SUBSEP)
      printf "| %s | %s | %s | %s | %s | %s |\n", (p[1] == "rigid") ? "rigid" : sprintf("%g kPa", p[1] / 1e3), p[2],
        ((co[i], "LL") in val) ? val[co[i], "LL"] : "-", ((co[i], "NL") in val) ? val[co[i], "NL"] : "-",
        ((co[i], "LN") in val) ? val[co[i], "LN"] : "-", ((co[i], "NN") in val) ? val[co[i], "NN"] : "-" } }' | sort -t'|' -k2,2 -k3,3g
}
# nl_spans_u: the page's table (nl_spans nl) against its companion's (nl_spans convnl), entry by
# entry: "U N K" the largest difference in decades over the N entries that are a stretch in both,
# K entries that are "never" in one and a stretch in the other
nl_spans_u() {
  awk -F'|' 'function abs(x) { return x < 0 ? -x : x } function num(x) { gsub(/[* ]/, "", x); return x }
    NR == FNR { for (j = 4; j <= 7; j++) C[$2, $3, j] = num($j); next }
    { for (j = 4; j <= 7; j++) { a = num($j); b = C[$2, $3, j]; if (a == "-" || b == "-" || a == "" || b == "") continue
        if (a == "never" && b == "never") continue
        if (a == "never" || b == "never") { k++; continue }
        n++; if (abs(a - b) > m) m = abs(a - b) } }
    END { printf "%.2g %d %d\n", m, n, k }' <(nl_spans convnl) <(nl_spans nl)
}

# The Stokes table's uncertainty (sec. 7): stokes.dat (p) against its companions on 8192 cells (c)
# and on +-80 um with 8192 cells (q); u(name, k, T) = |p - c| + |p - q| of quantity k (s: the
# Stokes change of w, e: of w/w_rigid, w: the wall shear's) at T, "" when a companion has no
# resolved value; UC, UQ its two parts
STOKES_U='BEGIN { RS = ""; FS = "\n" }
  function abs(x) { return x < 0 ? -x : x }
  { name = $1; gsub(/"/, "", name); src = (FILENAME ~ /_c8192/) ? "c" : (FILENAME ~ /_q2/) ? "q" : "p"
    for (i = 2; i <= NF; i++) { split($i, v, " "); T = sprintf("%.4g", v[1]); V[src, name, "s", T] = v[2]; V[src, name, "w", T] = v[3]
      V[src, name, "e", T] = v[6]; if (src == "p") { tq[name, T] = v[8]; TS[name, T] = 1 } }
    if (src == "p") o[++n] = name }
  function u(name, k, T,    a, b, c) { a = V["p", name, k, T]; b = V["c", name, k, T]; c = V["q", name, k, T]
    if (b == "" || c == "" || b == "NaN" || c == "NaN") return ""; UC = abs(a - b); UQ = abs(a - c); return UC + UQ }'

# stokes_quad_dh: the largest |h(page) - h(quadrature doubled)|/h2 over every output and common
# point of the h0 = 180 nm Stokes comparison (stokes_h120 against convs_h120_q2, run by run: the
# same sweep, so the same case; the points coincide, dx being the same)
stokes_quad_dh() {
  local r m=0 x
  for r in "$WORK"/stokes_h120/runs/*/; do
    x=$(awk -F, 'NR == FNR { if ($1 + 0 > 0) a[$1, sprintf("%.3f", $2 * 1e9)] = $3; next }
      $1 + 0 > 0 && (($1, sprintf("%.3f", $2 * 1e9)) in a) { d = $3 - a[$1, sprintf("%.3f", $2 * 1e9)]; d = d < 0 ? -d : d; if (d > m) m = d }
      END { printf "%.3g\n", m / 120e-9 }' "$r/profiles.csv" "$WORK/convs_h120_q2/runs/$(basename "$r")/profiles.csv")
    m=$(awk -v a="$m" -v b="$x" 'BEGIN { print (b > a) ? b : a }')
  done
  echo "$m"
}
# conv_exp: per experiments' set, on the page's run (4096 cells, 4 outputs a decade), with 8
# outputs a decade (convx_*_c4096) and on 8192 cells: the fitted slope over 5 to 5000 um^4, the
# band span, the exponent at 5 um^4. Lines: name|fit page|fit dense|fit 8192|span page|dense|
# 8192|e5 page|dense|8192|fit's standard error (page)|points in the window (page)
FIT='
# fit(n, lo, hi): least squares ln w = a + b ln T over TT[i], WW[i] (1..n) with lo <= T <= hi;
# sets FIT (b), FITSE (its standard error from the residuals) and FITN (the points used)
function fit(n, lo, hi,    i, m, sx, sy, sxx, sxy, x, y, a, b, r, ss) {
  m = 0; sx = sy = sxx = sxy = 0
  for (i = 1; i <= n; i++) if (TT[i] >= lo && TT[i] <= hi && WW[i] > 0) { x = log(TT[i]); y = log(WW[i]); m++; X_[m] = x; Y_[m] = y
      sx += x; sy += y; sxx += x * x; sxy += x * y }
  FITN = m; if (m < 3) { FIT = ""; FITSE = ""; return }
  b = (m * sxy - sx * sy) / (m * sxx - sx * sx); a = (sy - b * sx) / m
  ss = 0; for (i = 1; i <= m; i++) { r = Y_[i] - a - b * X_[i]; ss += r * r }
  FIT = b; FITSE = sqrt(ss / (m - 2) / (sxx - sx * sx / m))
}
'
FITLO=5 FITHI=5000
conv_exp() { q "$F$FIT"'
  ($2 == "exp_h200" || $2 == "exp_h395" || $2 ~ /^convx_h/) { src = ($2 ~ /c8192/) ? 3 : ($2 ~ /c4096/) ? 2 : 1; key = 3 * $7 SUBSEP $5 SUBSEP src
    n[key]++; T_[key, n[key]] = $17; W_[key, n[key]] = $19; E_[key, n[key]] = $20; cs[3 * $7 SUBSEP $5] = 1 }
  END { for (c in cs) { split(c, p, SUBSEP); printf "E = %s, %g nm", (p[1] >= 1e6) ? sprintf("%.3g MPa", p[1] / 1e6) : sprintf("%.3g kPa", p[1] / 1e3), p[2] * 1e9
      for (s = 1; s <= 3; s++) { key = c SUBSEP s; for (j = 1; j <= n[key]; j++) { TT[j] = T_[key, j]; WW[j] = W_[key, j]; EE[j] = E_[key, j] }
        fit(n[key], '"$FITLO, $FITHI"'); fs_[s] = FIT; if (s == 1) { se = FITSE; fn = FITN }
        span(n[key], '"$BAND_LO, $BAND_HI"'); sp[s] = (SPAN_A == "") ? 0 : SPAN; e5[s] = at(n[key], 5) }
      printf "|%.4f|%.4f|%.4f|%.2f|%.2f|%.2f|%.4f|%.4f|%.4f|%.4f|%d|%g\n", fs_[1], fs_[2], fs_[3], sp[1], sp[2], sp[3], e5[1], e5[2], e5[3], se, fn, p[1] } }' | sort -t'|' -k13,13gr -k1,1; }

# ------------------------------------------------------------------ the validity map
# the measured errors at the grade bounds: the lubrication model's rigid width against the
# Stokes one at w/h0 = 1 and 3 (interpolated in ln(w/h0)); the grid's, |w/w_finest - 1| of the
# Fig. 6 family (4096 against 8192 cells, h0 = 180 nm) and of Fig. 5 (2048 against 8192), the
# largest among the outputs with w/dx in [4, 8) and with w/dx >= 8
valid_bounds() {
  q2 "$F"'NR == FNR { if ($1 == "stokes" && $10 == "rigid" && $13 == "stokes") ws[$6, $15] = $19
      if ($2 == "conv6_c8192" || $2 == "conv6_c8192_rig") wf[$7, $15] = $19; if ($2 == "conv_f5c8192") wf5[sprintf("%.6g", $16)] = $19; next }
    $1 == "stokes" && $10 == "rigid" && $13 == "lubrication" && $14 == "off" && (($6, $15) in ws) { m++; R[m] = $19 / $6; Er[m] = ws[$6, $15] / $19 - 1 }
    $1 == "fig6" && $6 == 1.8e-07 && $8 == 2.5e6 && $11 == "nonlinear" && (($7, $15) in wf) { x = $19 / $33; y = abs($19 / wf[$7, $15] - 1); if (x >= 4 && x < 8 && y > g1) g1 = y; if (x >= 8 && y > g0) g0 = y }
    $2 == "fig5" && (sprintf("%.6g", $16) in wf5) { x = $19 / $33; y = abs($19 / wf5[sprintf("%.6g", $16)] - 1); if (x >= 4 && x < 8 && y > g1) g1 = y; if (x >= 8 && y > g0) g0 = y; if (x < mx5 || mx5 == "") mx5 = x }
    function lerr(r,    i, j, a, best) { for (i = 1; i <= m; i++) for (j = 1; j <= m; j++) if (R[i] <= r && r <= R[j] && R[j] / R[i] < 2 && (best == "" || R[j] / R[i] < best)) {
          best = R[j] / R[i]; a = (R[j] == R[i]) ? Er[i] : Er[i] + (Er[j] - Er[i]) * log(r / R[i]) / log(R[j] / R[i]) }
      return a }
    END { printf "%.3g %.3g %.3g %.3g\n", -100 * lerr(1), -100 * lerr(3), 100 * g1, 100 * g0 }'
}
# the counts: per family, outputs graded 0 / 1 / 2
valid_counts() {
  q "$F"'$1 == "fig5" || $1 == "fig6" || $1 == "exp" || $1 == "nl" || ($1 == "stokes") { g = vrow(); c[$1, g]++; if (g == 2) why[$1, vwhy()]++ }
    END { split("fig5 fig6 exp nl stokes", S, " "); split("Fig. 5|the Fig. 6 family|the experiments|the nonlinear study|the Stokes comparison", N, "|")
      for (i = 1; i <= 5; i++) { s = ""; for (k in why) { split(k, p, SUBSEP); if (p[1] == S[i]) s = s (s == "" ? "" : "; ") p[2] ": " why[k] }
        printf "| %s | %d | %d | %d | %s |\n", N[i], c[S[i], 0], c[S[i], 1], c[S[i], 2], (s == "") ? "-" : s } }'
}

sec_validity() {
  read -r LUB1 LUB3 GRID1 GRID0 < <(valid_bounds)
  cat <<EOF

## 2. Where each number stands: the validity map

![validity map](paper/validity.png)

Three conditions bound what the runs can say, each graded at every output by
\`docs/paper/valid.awk\` (the tables mark a number ° where one is marginal and ✗ where one
fails; the figures draw a failing stretch thin and dotted, and leave out an unresolved width):

- **quasi-static layer**: the model drops \`(eta/mu) d delta/dt\` against \`delta\`, so it needs
  \`tau = E t/eta = 3 mu t/eta >> 1\`: holds from 10, marginal from 1 to 10, fails below 1.
  $(q '$2 == "fig5" && $18 < 1 { s = sprintf("%.3g s (tau = %.2g)", $16, $18) } END { printf "Fig. 5'"'"'s outputs up to %s fail it", s }'); the Fig. 6 family's
  earliest outputs start at tau = $(q '$1 == "fig6" && $18 != "" && (m == "" || $18 < m) { m = $18 } END { printf "%.2g", m }').
- **lubrication**: \`w >> h0\`: holds from w = 3 h0, marginal from h0 to 3 h0, fails below h0.
  Measured on the rigid films of the Stokes comparison (both h0): the lubrication width is off
  the Stokes one by $LUB1 % at w = h0 and by $LUB3 % at w = 3 h0.
- **grid**: w several cells wide: holds from 8 cells, marginal from 4 to 8, fails below 4 (the
  width is then not resolved: such a point is not a result). Measured (Fig. 6 family at
  h0 = 180 nm on 4096 against 8192 cells, Fig. 5 on 2048 against 8192): the width is off by at
  most $GRID1 % at 4 to 8 cells and $GRID0 % from 8 cells on.

Outputs per grade (a run's every output; the Stokes comparison without the lubrication condition):

| family | hold | marginal | fail | what fails |
|---|---:|---:|---:|---|
$(valid_counts)

What this flags in the paper's comparison (sec. 1): the 1 s and 10 s rows of Fig. 5 (tau < 1), the
Stokes column at 1e-3 um^4 (the Stokes widths are under 4 cells there: the large changes printed
there before were the width definition failing, not physics; sec. 7 leaves them out), and the
largest Fig. 4 values on the Fig. 6 family (at tau < 1, sec. 8).
EOF
}

sec_convergence() {
  local L
  cat <<EOF

## 3. Convergence: each quoted number with its grid and output-sampling uncertainty

The page's runs use modest grids and 4 outputs a decade. Fig. 5 again with 16 outputs a decade on
its grid (2048 cells), and on 4096 and 8192 cells (\`conv_f5c*\`); the experiments' sets with 8 a
decade on their grid (4096) and on 8192 (\`convx_*\`); the Fig. 6 family at h0 = 180 nm on 8192 cells
(\`conv6_*\`). "± U": U = |page - finest| + |second finest - finest| (the page's value against the
finest run, plus the finest run's own last change); the finest value is the converged estimate.

| number (Fig. 5) | page (2048 cells, 4/decade) | 2048, 16/decade | 4096 | 8192 | page ± U |
|---|---:|---:|---:|---:|---:|
EOF
  conv_f5 > "$WORK/conv_f5.txt"
  while IFS=$'\t' read -r key what p a b c d; do
    printf '| %s | %s | %s | %s | %s | %s |\n' "$what" "$(printf "$p" "$a" 2> /dev/null || echo -)" "$(printf "$p" "$b")" "$(printf "$p" "$c")" "$(printf "$p" "$d")" "$(unc "$a" "$c" "$d" "$p")"
  done < "$WORK/conv_f5.txt"
  cat <<EOF

The experiments' sets (the fitted slope over $FITLO to $FITHI um^4, sec. 8; the longest stretch of
the local exponent within 1/6 ± 0.02, in decades; the local exponent at 5 um^4):

| set | fitted slope: page / 8 a decade / 8192 cells | page ± U | 1/6 ± 0.02 stretch: page / 8 a decade / 8192 | page ± U | exponent at 5 um^4: page / 8 a decade / 8192 |
|---|---|---:|---|---:|---|
EOF
  conv_exp > "$WORK/conv_exp.txt"
  while IFS='|' read -r name f1 f2 f3 s1 s2 s3 e1 e2 e3 se fn _; do
    printf '| %s | %s / %s / %s | %s | %s / %s / %s | %s | %s / %s / %s |\n' "$name" "$f1" "$f2" "$f3" "$(unc "$f1" "$f2" "$f3" %.4f)" \
      "$s1" "$s2" "$s3" "$(unc "$s1" "$s2" "$s3" %.2f)" "$e1" "$e2" "$e3"
  done < "$WORK/conv_exp.txt"
  L=$(q2 "$F"'NR == FNR { if ($2 ~ /^conv6_c8192/) wf[$7, $15] = $19; next }
    $1 == "fig6" && $6 == 1.8e-07 && $8 == 2.5e6 && $11 == "nonlinear" && (($7, $15) in wf) { y = abs($19 / wf[$7, $15] - 1); if (y > m) { m = y; atT = $17; k = $7 } }
    END { printf "%.2g %% (%s at %.3g um^4)", 100 * m, (k == "") ? "rigid" : sprintf("%g kPa", k / 1e3), atT }')
  cat <<EOF

The Fig. 6 family (4096 against 8192 cells, h0 = 180 nm, eta = 2.5e6 Pa s): the width differs by
at most $L; the tables of sec. 6 carry that as their uncertainty.

The Stokes comparison (sec. 7) on 8192 cells and on ±80 um with 8192 cells (the quadrature's
nodes doubled; \`convs_*\`): each entry of its table carries its U. The nonlinear study (sec. 9)
on 4096 cells with 16 outputs a decade (\`convnl_*\`): a line under each of its tables states the
largest difference from the page's value.
EOF
}

# ------------------------------------------------------------------ the step's width
sec_step() {
  cat <<EOF

## 4. Sensitivity to the unresolved step

![the step's width](paper/step.png)

The sharp step is an idealisation (a real film's edge is rounded, and no grid resolves a jump). Fig. 5's case
from \`[initial] shape = smooth_step\`, h = h1 + (h2/2)(1 + tanh(x/width)) (docs/input.md), for
the widths below, each with its rigid companion from the same step, outputs 16 a decade
(\`step*\`; the sharp step's runs are \`conv_f5c2048*\`). Validity marks as in sec. 2:

| step width (nm) | max\|δ\| at 1 s (nm) | at 100 s | largest max\|δ\| (nm) at t (s) | time of max\|δ\| = 25 nm (s) | w/w_rigid at 1 s | at 100 s | local exponent at 100 s | at 10^4 s |
|---:|---:|---:|---|---:|---:|---:|---:|---:|
EOF
  local TAB
  TAB=$(q2 "$F"'NR == FNR { if ($10 == "rigid" && ($1 == "step" || $2 == "conv_f5c2048_rig")) wr[$36, $15] = $19; next }
    ($1 == "step" || $2 == "conv_f5c2048") && $10 != "rigid" { v = $36 + 0; if (!(v in s)) { s[v] = 1; o[++m] = v }; n[v]++; i = n[v]
      t[v, i] = $16; d[v, i] = $29 * 1e9; r[v, i] = !(($36, $15) in wr) ? "-" : (wr[$36, $15] < 4 * $33) ? "unresolved (rigid w under 4 cells)" : sprintf("%.3f", $19 / wr[$36, $15]); e[v, i] = $20; g[v, i] = vrow() }
    function att(v, x, A,    i) { for (i = 1; i <= n[v]; i++) if (abs(t[v, i] / x - 1) < 1e-6) return A[v, i]; return "" }
    function mk(v, x,    i) { for (i = 1; i <= n[v]; i++) if (abs(t[v, i] / x - 1) < 1e-6) return vmark(g[v, i]); return "" }
    END { for (i = 1; i <= m; i++) for (j = i + 1; j <= m; j++) if (o[j] < o[i]) { z = o[i]; o[i] = o[j]; o[j] = z }
      for (j = 1; j <= m; j++) { v = o[j]; pk = 0; for (i = 1; i <= n[v]; i++) if (d[v, i] > pk) { pk = d[v, i]; pt = t[v, i] }
        c = ""; for (i = 1; i < n[v]; i++) if (d[v, i] >= 25 && d[v, i + 1] < 25) { a = log(25 / d[v, i]) / log(d[v, i + 1] / d[v, i]); c = exp(log(t[v, i]) + a * log(t[v, i + 1] / t[v, i])); ci = i }
        printf "| %g | %.2f%s | %.2f%s | %.2f at %.3g%s | %s | %s%s | %s%s | %.3f%s | %.3f%s |\n", v * 1e9, att(v, 1, d), mk(v, 1), att(v, 100, d), mk(v, 100), pk, pt, (pt == t[v, 1]) ? " (the first output)" : "",
          (c == "") ? "never (the largest is under 25 nm)" : sprintf("%.0f (τ = %.2g)", c, 3 * 25e3 * c / 2.5e6), att(v, 1, r), mk(v, 1), att(v, 100, r), mk(v, 100), att(v, 100, e), mk(v, 100), att(v, 1e4, e), mk(v, 1e4) } }')
  printf '%s\n' "$TAB"
  printf '%s\n' "$TAB" | awk -F'|' 'function n(x) { gsub(/[^0-9.eE+-]/, "", x); return x + 0 }
    { w = n($2); d100[w] = n($4); t25[w] = $6; e4[w] = n($10); pk[w] = n(substr($5, 1, index($5, " at "))); r1[w] = $7; r100[w] = n($8) }
    END { printf "\nFrom the sharp step to a 200 nm tanh step, max|δ| at 100 s falls from %.1f to %.1f nm and the time of 25 nm moves from %.0f to %.0f s;", d100[0], d100[200], n(substr(t25[0], 1, index(t25[0], " ("))), n(substr(t25[200], 1, index(t25[200], " (")))
      printf " at 500 nm, max|δ| never exceeds %.1f nm and the local exponent at 10^4 s is %.3f against %.3f.", pk[500], e4[500], e4[0]
      printf " w/w_rigid at 100 s is %.3f (sharp) and %.3f (500 nm); at 1 s (tau < 1) the sharp step'"'"'s rigid width is not resolved on this grid.", r100[0], r100[500]
      printf " The 25 nm time the paper quotes is therefore a property of the unresolved edge as much as of the model.\n" }' 
}

# ------------------------------------------------------------------ the parameter sets
sec_sources() {
  local VALS K
  VALS=$(q 'function kpa(p) { return (p >= 1e6) ? sprintf("%.3g MPa", p / 1e6) : sprintf("%.3g kPa", p / 1e3) }
    $1 == "fig5" && $10 != "rigid" { f5 = sprintf("h1 = h2 = %g nm, mu = %s, s0 = %g um, eta = %g Pa s", $4 * 1e9, kpa($7), $9 * 1e6, $8) }
    $1 == "fig6" && $10 != "rigid" { m6[kpa($7)] = 1; e6[$8] = 1; h6[$6 * 1e9] = 1; s6 = $9 * 1e6 }
    $1 == "exp" && $10 != "rigid" { ex[kpa(3 * $7)] = 1; hx[$5 * 1e9] = 1; sx = $9 * 1e6; etx = $8 }
    function keys(A,    k, s) { s = ""; for (k in A) s = s (s == "" ? "" : ", ") k; return s }
    END { printf "%s\t%s\t%s\t%s\t%g\t%s\t%s\t%g\t%g\n", f5, keys(m6), keys(e6), keys(h6), s6, keys(ex), keys(hx), sx, etx }')
  IFS=$'\t' read -r V5 M6 E6 H6 S6 EX HX SX ETX <<< "$VALS"
  # the supplement's long-wave limit, from its formulas (k: Eq. k, k_s: Eq. k_s; k_2, k_s2: the
  # Stokes-elastic model), at lambda s0 = 1e-3, against 1 + 3 h0/(2 s0) and 1 + 2 h0/s0
  K=$(q 'function ch(x) { return (exp(x) + exp(-x)) / 2 } function sh(x) { return (exp(x) - exp(-x)) / 2 }
    ($1 == "fig5" || $1 == "exp" || $1 == "fig6") && $10 != "rigid" { r[sprintf("%.4g", $6 / $9)] = 1 }
    END { for (k in r) { a = k + 0; s0 = 1; h0 = a; l = 1e-3; S = l * s0; H = l * h0
        kk = (sh(S) * ch(S) - S) / (2 * l * (ch(S) ^ 2 + S ^ 2)); ks = l * s0 ^ 2 / (2 * (ch(S) ^ 2 + S ^ 2))
        den = (ch(H) ^ 2 + H ^ 2) * (ch(S) ^ 2 + S ^ 2)
        k2 = (S ^ 2 * H * ch(H) + (sh(H) * H + ch(H)) * (ch(S) * sh(S) - S)) / (2 * l * den)
        ks2 = (H * ch(H) * (ch(S) * sh(S) + S) + (ch(H) + sh(H) * H) * S ^ 2) / (2 * l * den)
        printf "| %.3g | %.4f | %.4f | %.4f | %.4f |\n", a, k2 / kk, 1 + 1.5 * a, ks2 / ks, 1 + 2 * a } }' | sort -t'|' -k2,2g)
  cat <<EOF

## 10. The parameter sets and where each number comes from

The paper has no parameter table. What it states, and what the study had to reconstruct:

| set | in the runs | source |
|---|---|---|
| Fig. 5 | $V5, gamma = 30 mN/m | **stated**: Fig. 5's caption and Sec. IV (eta "adapted to the PS viscosity at 120 °C"; gamma from Brandrup 1989) |
| Fig. 6 family | mu = $M6; eta = $E6 Pa s; h0 = $H6 nm (h1 = h2); s0 = $S6 um; gamma as Fig. 5 | **reconstruction**: the caption says only "different shear moduli, viscosities and liquid-film thicknesses"; the values are chosen around Fig. 5 (mu ×/÷ 10, eta ÷ 10, h0 × 2). eta drops out (sec. 6), so only mu and h0 matter |
| the experiments: s0 | $SX um | **stated**: 1.5 ± 0.2 um (Sec. II, AFM) |
| the experiments: E | $EX | **stated**: 1.7 ± 0.2 MPa (10:1), 600 ± 100 kPa (20:1), 50 ± 20 kPa (40:1) (Sec. II, from the literature, not measured on these layers) |
| the experiments: h1, h2 | h1 = h2 = $HX nm, each on every E | **stated**: h1 = h2 in all experiments (Fig. 4's caption); 395 nm on 10:1 (Fig. 1c) and 200 nm on 40:1 (Fig. 1d). **Reconstructed**: the other four pairs (200 nm on 10:1 and 20:1, 395 nm on 20:1 and 40:1); the paper's other film thicknesses are not given |
| the experiments: gamma, eta | 30 mN/m, $ETX Pa s | gamma **stated** (Sec. IV); eta **reconstructed** (the experiments ran at 120–160 °C, viscosities not given); in the quasi-static model eta drops out of w against gamma h0^3 t/eta and of tau at a given gamma h0^3 t/eta, so it does not matter |

**The supplement's lubrication limit.** The supplement says k_2 → k and k_s2 → k_s "in the
lubrication limit where lambda h0 → 0". From its own formulas, as lambda → 0 at a fixed h0/s0
the ratios tend to 1 + 3 h0/(2 s0) and 1 + 2 h0/s0, not 1: the limit holds only for h0 << s0.
Evaluated here from the supplement's formulas at lambda s0 = 1e-3, on the h0/s0 of the study's sets:

| h0/s0 | k_2/k | 1 + 3 h0/(2 s0) | k_s2/k_s | 1 + 2 h0/s0 |
|---:|---:|---:|---:|---:|
$K

At the experiments' thicker film (h0/s0 = $(printf '%s\n' "$K" | awk -F'|' '{ x = $2 + 0; if (x > m) m = x } END { printf "%.3g", m }')) the Stokes-elastic layer responds at long waves
by these factors more than the lubrication-elastic one: the missing wall shear
(docs/wall_shear.md), not a small correction.
EOF
}

# step_t25 WIDTH_NM: the time max|delta| falls through 25 nm from a tanh step WIDTH_NM wide (0: sharp)
step_t25() { q '($1 == "step" || $2 == "conv_f5c2048") && $10 != "rigid" && sprintf("%g", $36 * 1e9) == "'"$1"'" { n++; t[n] = $16; d[n] = $29 }
  END { for (i = 1; i < n; i++) if (d[i] >= 25e-9 && d[i + 1] < 25e-9) { a = log(25e-9 / d[i]) / log(d[i + 1] / d[i]); c = exp(log(t[i]) + a * log(t[i + 1] / t[i])) }
    if (c == "") printf "no time (max|delta| stays under 25 nm)"; else printf "%.0f s", c }'; }

# ------------------------------------------------------------------ how the figures were checked
sec_figcheck() {
  cat <<'EOT'

## 13. How the figures were checked

Each PNG of `docs/paper/` was opened at full size in an image viewer after `make paper` and read
against this list (issue 23, sec. 8); `docs/paper/plots.sh` keeps the rules in code, so a rerun keeps
them:

- **legends name physics, never a path or a run id**: every curve's title is built from the run's
  deck values (modulus, film, model, time); no `build/paper/...`, `runs/0001` or case codes.
- **series distinguishable**: colour is the modulus (blue 2.5 kPa / 50 kPa, green 25 / 600 kPa,
  red 250 kPa / 1.7 MPa, black rigid), the time (profiles) or the step's width; the line style is the
  other parameter (h0 or the film, linearised, wall shear, rigid) and is named in the panel's title
  or legend; no panel has more than 8 curves (the Fig. 6 family, the Stokes comparison, Fig. 4 and
  the nonlinear study are small multiples).
- **time labels**: every profile panel labels each curve with its time (t, gamma h0^3 t/eta, tau).
- **one time axis per family**: gamma h0^3 t/eta (um^4) for every width, exponent and validity
  panel; Fig. 4 uses tau = E t/eta, as the paper's Fig. 4 does.
- **units**: µm, µm^4, kPa / MPa, Pa s printed as such (E = 1.7 MPa, not 1.7e+03 kPa).
- **guides off the data**: the slope guides are drawn at half the rigid width, over 1–100 or
  5–5000 um^4; the 1/4 and 1/6 lines of the exponent panels are drawn first, in grey, under the
  curves; the legends sit where there are no curves (checked panel by panel: Fig. 5 (a) and the
  395 nm panel (a) bottom right, Fig. 6 (a) bottom right, Fig. 4 (a) and (c) under the −1 % line,
  (b) and (d) inside the tau < 1 shading).
- **unresolved points not drawn as data**: an output whose width is under 4 cells is a gap, not a
  point (the Stokes widths at 1e-3 um^4, the rigid width of the sharp step at 1 s); an output outside
  the model's validity (valid.awk grade 2: tau < 1 or w < h0) is drawn thin and dotted; tau < 1 is
  shaded grey on the Fig. 4 panels; the validity map (sec. 2) shows every output's grade.
EOT
}
