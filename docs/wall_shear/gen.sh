#!/usr/bin/env bash
# gen.sh - docs/wall_shear.md, its table and figure: what [model] wall_shear changes, against the
# Stokes-elastic solution where the change is measurable, and in the full nonlinear runs on the
# paper's Fig. 5 and the experiments' parameter sets (docs/model.md §8, §13).
#
#   bash docs/wall_shear/gen.sh [BIN]      (from the repository root; BIN default bin/softlevel)
#
# 1. `softlevel linear` (the linear Fourier solutions): the lubrication model without and with the
#    linear wall shear and the Stokes model, soft and rigid, on the experiments' softest layer
#    (E = 50 kPa) under the 395 nm film, and the soft-over-rigid width ratio at 1e4 um^4 on
#    E = 600 kPa for three films.
# 2. `softlevel run` (nonlinear mobility and drag) with wall_shear = off, linear, nonlinear at
#    gamma h0^3 t/eta = 1, 10, 100, 1e3, 1e4 um^4; +-40 um, 2048 cells.
# Writes docs/wall_shear.md, docs/wall_shear/table.md and runs.csv and, with gnuplot,
# docs/wall_shear/changes.png; every number of the page is computed here. A few minutes; the
# runs go to a temporary directory.
set -euo pipefail
SL=${1:-bin/softlevel}
HERE=docs/wall_shear
WORK=$(mktemp -d "${TMPDIR:-/tmp}/sl_ws.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
T0=$(date +%s)
# times (s) of the rescaled times RS (um^4) for h1 = h2 = H nm (h0 = 1.5 H), gamma 30 mN/m, eta 2.5e6 Pa s
outs() { awk -v h="$1" -v rs="$2" 'BEGIN { h0 = 1.5 * h * 1e-9; n = split(rs, r, " ")
  for (i = 1; i <= n; i++) printf "%s%.6g s", (i > 1 ? ", " : ""), r[i] * 1e-24 * 2.5e6 / (0.03 * h0 ^ 3) }'; }
# deck H MODLINE S0 WS LIQUID OUTS CELLS XMAX: a deck on stdout (MODLINE "" for a rigid substrate)
deck() {
  printf '[film]\nh1 = %s nm\nh2 = %s nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n' "$1" "$1"
  if [ -n "$2" ]; then printf '[substrate]\ntype = elastic\n%s\ns0 = %s\n' "$2" "$3"; else printf '[substrate]\ntype = rigid\n'; fi
  printf '[model]\nliquid = %s\nwall_shear = %s\n[grid]\nxmin = -%s um\nxmax = %s um\ncells = %s\n[time]\noutputs = %s\n' \
    "$5" "$4" "$8" "$8" "$7" "$6"
}
# one series.csv as lines: tag,k,t,T_um4,w_nm,delta_max_nm
ser() { awk -F, -v tag="$1" 'NR > 2 { k++; printf "%s,%d,%s,%.6g,%.6f,%.6f\n", tag, k, $1, $9 * 1e24, $2 * 1e9, $7 * 1e9 }' "$2/series.csv"; }

# ------------------------------------------------------------------ 1. against Stokes
LRS="0.1 0.3 1 3 10 30 100 1000 10000"
: > "$WORK/lin.csv"; : > "$WORK/scr.csv"
for sub in "E = 50 kPa" ""; do
  kind=soft; [ -n "$sub" ] || kind=rigid
  for m in off:lubrication linear:lubrication off:stokes; do
    ws=${m%%:*} liq=${m#*:}
    tag="$kind-$ws-$liq"
    deck 395 "$sub" 1.5um "$ws" "$liq" "$(outs 395 "$LRS")" 8192 80 > "$WORK/$tag.deck"
    "$SL" linear "$WORK/$tag.deck" -o "$WORK/$tag" --force -q 2> "$WORK/$tag.err" ||
      { echo "gen: $tag failed" >&2; cat "$WORK/$tag.err" >&2; exit 1; }
    ser "$tag" "$WORK/$tag" >> "$WORK/lin.csv"
  done
done
# the screening's form ([model] shear_screening): the linear shear with each form, soft and rigid
for form in quartic quadratic stokes; do
  for sub in "E = 50 kPa" ""; do
    kind=soft; [ -n "$sub" ] || kind=rigid
    tag="$kind-scr_$form-lubrication"
    deck 395 "$sub" 1.5um linear lubrication "$(outs 395 "$LRS")" 8192 80 | sed "/^wall_shear/a shear_screening = $form" > "$WORK/$tag.deck"
    "$SL" linear "$WORK/$tag.deck" -o "$WORK/$tag" --force -q 2> "$WORK/$tag.err" ||
      { echo "gen: $tag failed" >&2; cat "$WORK/$tag.err" >&2; exit 1; }
    ser "$tag" "$WORK/$tag" >> "$WORK/scr.csv"
  done
done
# the width ratio soft/rigid at 1e4 um^4 on E = 600 kPa, films 100, 200, 395 nm
: > "$WORK/ratio.csv"
for h in 100 200 395; do
  for sub in "E = 600 kPa" ""; do
    kind=soft; [ -n "$sub" ] || kind=rigid
    for m in off:lubrication linear:lubrication off:stokes; do
      ws=${m%%:*} liq=${m#*:} tag="r$h-$kind-$ws-$liq"
      deck "$h" "$sub" 1.5um "$ws" "$liq" "$(outs "$h" 10000)" 4096 80 > "$WORK/$tag.deck"
      "$SL" linear "$WORK/$tag.deck" -o "$WORK/$tag" --force -q 2> "$WORK/$tag.err" ||
        { echo "gen: $tag failed" >&2; cat "$WORK/$tag.err" >&2; exit 1; }
      ser "$tag" "$WORK/$tag" >> "$WORK/ratio.csv"
    done
  done
done

# ------------------------------------------------------------------ 2. the full nonlinear runs
# name|label|h1=h2 (nm)|modulus line|s0
CASES="fig5|Fig. 5 (μ = 25 kPa; 120 nm)|120|mu = 25 kPa|2 um
e1700-200|E = 1.7 MPa; 200 nm|200|E = 1.7 MPa|1.5 um
e600-200|E = 600 kPa; 200 nm|200|E = 600 kPa|1.5 um
e50-200|E = 50 kPa; 200 nm|200|E = 50 kPa|1.5 um
e1700-395|E = 1.7 MPa; 395 nm|395|E = 1.7 MPa|1.5 um
e600-395|E = 600 kPa; 395 nm|395|E = 600 kPa|1.5 um
e50-395|E = 50 kPa; 395 nm|395|E = 50 kPa|1.5 um"
RS="1 10 100 1000 10000"
: > "$WORK/all.csv"
while IFS='|' read -r name label h mod s0; do
  for ws in off linear nonlinear; do
    d=$WORK/$name-$ws.deck
    deck "$h" "$mod" "$s0" "$ws" lubrication "$(outs "$h" "$RS")" 2048 40 > "$d"
    "$SL" run "$d" -o "$WORK/$name-$ws" --force -q 2> "$WORK/$name-$ws.err" ||
      { echo "gen: $name $ws failed" >&2; cat "$WORK/$name-$ws.err" >&2; exit 1; }
    # case,ws,k,t,w,dip,bump,delta_max  (dip = h1 - h_dip, bump = h_bump - h1 - h2; all in nm)
    awk -F, -v c="$label" -v ws="$ws" -v h="$h" 'NR > 2 { k++
      printf "%s,%s,%d,%s,%.6f,%.6f,%.6f,%.6f\n", c, ws, k, $1, $2 * 1e9, h - $4 * 1e9, $6 * 1e9 - 2 * h, $7 * 1e9 }' \
      "$WORK/$name-$ws/series.csv" >> "$WORK/all.csv"
  done
done <<< "$CASES"
# The table: per case and rescaled time, the off values and the changes by linear and nonlinear.
awk -F, -v rs="$RS" 'BEGIN { split(rs, R, " ")
  print "| case | gamma h0^3 t/eta (um^4) | w (nm) | dw lin / nonlin (nm) | dip (nm) | d dip lin / nonlin | bump (nm) | d bump lin / nonlin | max delta (nm) | d lin / nonlin |"
  print "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|" }
  { key = $1 SUBSEP $3; v[key, $2, "w"] = $5; v[key, $2, "d"] = $6; v[key, $2, "b"] = $7; v[key, $2, "m"] = $8
    if (!($1 in seen)) { seen[$1] = 1; order[++nc] = $1 } }
  END { for (i = 1; i <= nc; i++) for (k = 1; k <= 5; k++) { key = order[i] SUBSEP k
      printf "| %s | %g | %.1f | %+.2f / %+.2f | %.2f | %+.3f / %+.3f | %.2f | %+.3f / %+.3f | %.2f | %+.3f / %+.3f |\n", order[i], R[k],
        v[key, "off", "w"], v[key, "linear", "w"] - v[key, "off", "w"], v[key, "nonlinear", "w"] - v[key, "off", "w"],
        v[key, "off", "d"], v[key, "linear", "d"] - v[key, "off", "d"], v[key, "nonlinear", "d"] - v[key, "off", "d"],
        v[key, "off", "b"], v[key, "linear", "b"] - v[key, "off", "b"], v[key, "nonlinear", "b"] - v[key, "off", "b"],
        v[key, "off", "m"], v[key, "linear", "m"] - v[key, "off", "m"], v[key, "nonlinear", "m"] - v[key, "off", "m"] } }' \
  "$WORK/all.csv" > "$HERE/table.md"
cp "$WORK/all.csv" "$HERE/runs.csv"

# ------------------------------------------------------------------ the figure
# (a) the elastic change of the width w_soft - w_rigid (nm), 50 kPa / 395 nm: lubrication,
#     + wall shear, Stokes; (b) max|delta| (nm), the same three; (c) the change of max|delta| by the
#     linear (solid) and nonlinear (dashed) shear in the full runs (nm), per case
awk -F, '{ split($1, a, "-"); v[a[1], a[2] "-" a[3], $2] = $5; d[a[1], a[2] "-" a[3], $2] = $6; T[$2] = $4; n = ($2 > n) ? $2 : n }
  END { split("off-lubrication linear-lubrication off-stokes", M, " "); split("lubrication (paper)|lubrication + wall shear|Stokes", N, "|")
    for (j = 1; j <= 3; j++) { if (j > 1) printf "\n\n"; printf "\"%s\"\n", N[j]
      for (k = 1; k <= n; k++) printf "%s %.6f %.6f\n", T[k], v["soft", M[j], k] - v["rigid", M[j], k], d["soft", M[j], k] } }' "$WORK/lin.csv" > "$WORK/lin.dat"
awk -F, '{ v[$1, $2, $3] = $8; T[$3] = $3; if (!($1 in s)) { s[$1] = 1; o[++n] = $1 } }
  END { split("1 10 100 1000 10000", R, " "); for (i = 1; i <= n; i++) { if (i > 1) printf "\n\n"; print "\"" o[i] "\""
      for (k = 1; k <= 5; k++) printf "%s %.6g %.6g\n", R[k], v[o[i], "linear", k] - v[o[i], "off", k], v[o[i], "nonlinear", k] - v[o[i], "off", k] } }' \
  "$WORK/all.csv" > "$WORK/m.dat"
if command -v gnuplot > /dev/null; then
  gnuplot <<EOG
set terminal pngcairo size 1500,500 font ",11"
set output "$HERE/changes.png"
set multiplot layout 1,3 title "The liquid's wall shear: h_1 = h_2 = 395 nm on s_0 = 1.5 µm of PDMS, E = 50 kPa (a, b: softlevel linear); full nonlinear runs (c)"
set logscale x; set grid; set format x "10^{%L}"; set xlabel "γ h_0^3 t / η (µm^4)"
set key top right font ",9"; set xrange [0.05:2e4]
set ylabel "w_{soft} - w_{rigid} (nm)"; set title "(a) elastic change of the width, each model against its rigid film"
plot "$WORK/lin.dat" index 0 using 1:2 with linespoints pt 5 ps 1 lw 2 dt 1 lc 1 title columnheader(1), \
     "$WORK/lin.dat" index 1 using 1:2 with linespoints pt 7 ps 1 lw 2 dt 2 lc 2 title columnheader(1), \
     "$WORK/lin.dat" index 2 using 1:2 with linespoints pt 9 ps 1 lw 2 dt 3 lc 3 title columnheader(1), 0 lc rgb "black" notitle
set logscale y; set ylabel "max|δ| (nm)"; set title "(b) largest solid displacement"; set key top right
plot "$WORK/lin.dat" index 0 using 1:3 with linespoints pt 5 ps 1 lw 2 dt 1 lc 1 title columnheader(1), \
     "$WORK/lin.dat" index 1 using 1:3 with linespoints pt 7 ps 1 lw 2 dt 2 lc 2 title columnheader(1), \
     "$WORK/lin.dat" index 2 using 1:3 with linespoints pt 9 ps 1 lw 2 dt 3 lc 3 title columnheader(1)
unset logscale y; set autoscale x; set ylabel "change of max|δ| by the shear (nm)"; set key top right font ",8"
set title "(c) full runs: linear (solid), nonlinear (dashed) shear"
array C[7] = ["#000000", "#c8302c", "#2a9d3a", "#1f5fbf", "#c8302c", "#2a9d3a", "#1f5fbf"]
array P[7] = [4, 7, 7, 7, 5, 5, 5]
plot for [i=0:6] "$WORK/m.dat" index i using 1:2 with linespoints pt P[i+1] ps 1 lw 2 lc rgb C[i+1] title columnheader(1), \
     for [i=0:6] "$WORK/m.dat" index i using 1:3 with linespoints pt P[i+1] ps 1 lw 1.5 dt 2 lc rgb C[i+1] notitle
unset multiplot
EOG
fi

# ------------------------------------------------------------------ the page
# per T: elastic change (nm) lub / +shear / Stokes; the shear's error against Stokes (%);
# max|delta| lub / +shear / Stokes; the fraction of Stokes' increase of max|delta| the shear gives
STOKES=$(awk -F, '{ split($1, a, "-"); v[a[1], a[2] "-" a[3], $2] = $5; d[a[1], a[2] "-" a[3], $2] = $6; T[$2] = $4; if ($2 > n) n = $2 }
  END { for (k = 1; k <= n; k++) { L = v["soft", "off-lubrication", k] - v["rigid", "off-lubrication", k]; W = v["soft", "linear-lubrication", k] - v["rigid", "linear-lubrication", k]
      S = v["soft", "off-stokes", k] - v["rigid", "off-stokes", k]; dl = d["soft", "off-lubrication", k]; dw = d["soft", "linear-lubrication", k]; ds = d["soft", "off-stokes", k]
      printf "| %.3g | %.1f | %.1f | %+.2f | %+.2f | %+.2f | %+.0f %% | %.2f | %.2f | %.2f | %s |\n", T[k], v["rigid", "off-lubrication", k], v["rigid", "off-stokes", k], L, W, S,
        (S == 0) ? 0 : 100 * (W - S) / (S < 0 ? -S : S), dl, dw, ds, (ds == dl) ? "-" : sprintf("%.0f %%", 100 * (dw - dl) / (ds - dl)) } }' "$WORK/lin.csv")
RATIO=$(awk -F, '{ split($1, a, "-"); h = substr(a[1], 2); w[h, a[2], a[3] "-" a[4]] = $5; hs[h] = 1 }
  END { split("100 200 395", H, " "); for (i = 1; i <= 3; i++) { h = H[i]; s = w[h, "soft", "off-stokes"] - w[h, "rigid", "off-stokes"]
      l = w[h, "soft", "off-lubrication"] - w[h, "rigid", "off-lubrication"]; x = w[h, "soft", "linear-lubrication"] - w[h, "rigid", "linear-lubrication"]
      printf "| %s | %.3g | %+.3f | %.4f | %.4f | %+.2f %% | %.0f %% |\n", h, 1.5 * h / 1500, l, s / l, x / l, 100 * (x / s - 1), 100 * (1 - l / s) } }' "$WORK/ratio.csv")
SEL=$(awk -F'|' 'NR > 2 && ($3 + 0 == 1 || $3 + 0 == 100) && ($2 ~ /Fig. 5|600 kPa|50 kPa/)' "$HERE/table.md")
# the late-time max|delta| change with the linear shear, against the long-wave factor 1 + 3 h0/(2 s0)
LATE=$(awk -F, '$3 == 5 { m[$1, $2] = $8; if (!($1 in s)) { s[$1] = 1; o[++n] = $1 } }
  END { for (i = 1; i <= n; i++) { c = o[i]; h0 = (c ~ /120/) ? 180 : (c ~ /200 nm/) ? 300 : 592.5; s0 = (c ~ /Fig/) ? 2000 : 1500
      printf "| %s | %.4g | %+.1f %% | %+.1f %% | %+.1f %% |\n", c, m[c, "off"], 100 * (m[c, "linear"] / m[c, "off"] - 1), 100 * (m[c, "nonlinear"] / m[c, "off"] - 1), 150 * h0 / s0 } }' "$WORK/all.csv")
# from which output the rigid lubrication width is 3 h0 or more, and the rigid Stokes width's
# difference from it there
read -r W3T W3E < <(awk -F, '$1 == "rigid-off-lubrication" && $5 >= 3 * 592.5 && t == "" { t = $4; k = $2; w = $5 } $1 == "rigid-off-stokes" { s[$2] = $5 }
  END { d = 100 * (s[k] / w - 1); printf "%g %.2g\n", t, (d < 0) ? -d : d }' "$WORK/lin.csv")
# per T: w_soft - w_rigid (nm) and max|delta| (nm) with each screening form, Stokes; the spread
# of the three forms' elastic change relative to Stokes'
SCR=$(awk -F, 'FNR == NR { split($1, a, "-"); if (a[2] == "off" && a[3] == "stokes") { S[a[1], $2] = $5; SD[$2] = (a[1] == "soft") ? $6 : SD[$2] }; next }
  { split($1, a, "-"); f = substr(a[2], 5); v[a[1], f, $2] = $5; d[a[1], f, $2] = $6; T[$2] = $4; if ($2 > n) n = $2 }
  END { split("quartic quadratic stokes", F, " "); for (k = 1; k <= n; k++) { s = S["soft", k] - S["rigid", k]; lo = ""; hi = ""; line = ""
      for (j = 1; j <= 3; j++) { e = v["soft", F[j], k] - v["rigid", F[j], k]; if (lo == "" || e < lo) lo = e; if (hi == "" || e > hi) hi = e
        line = line sprintf(" %+.2f / %.2f |", e, d["soft", F[j], k]) }
      printf "| %.3g |%s %+.2f / %.2f | %.0f %% |\n", T[k], line, s, SD[k], (s == 0) ? 0 : 100 * (hi - lo) / (s < 0 ? -s : s) } }' "$WORK/lin.csv" "$WORK/scr.csv")
WALL=$(( $(date +%s) - T0 ))
cat > docs/wall_shear.md <<EOF
# What the liquid's wall shear changes

Generated by \`bash docs/wall_shear/gen.sh\` ($WALL s here): every number on this page is computed
by it from fresh runs (the runs go to a temporary directory; it rewrites this page,
[wall_shear/table.md](wall_shear/table.md), [wall_shear/runs.csv](wall_shear/runs.csv) and the
figure).

The paper's lubrication–elastic model loads the elastic layer with the liquid pressure only. A
film with a free top also drags the solid along with the shear traction \`tau = -(h0 + Delta) dp/dx\`
(docs/model.md §11). \`[model] wall_shear\` adds it: \`off\` (the default, the paper's model),
\`linear\` (\`tau = -h0 dp/dx\`: a change of the kernel pair, no extra cost) or \`nonlinear\`
(\`tau = -(h0 + Delta) dp/dx\`: an implicit pressure, 3–5 times the cost). The derivation, the
screening of the shear where \`lambda h0 > 1\` and the solver are in docs/model.md §13.

![the wall shear: against Stokes, and in the full runs](wall_shear/changes.png)

## Against the Stokes–elastic solution, where the effect is measurable

The Stokes–elastic model contains the wall shear exactly. The largest effect of the study's sets is
on the softest layer (40:1 PDMS, E = 50 kPa, s0 = 1.5 um) under the thickest film (h1 = h2 = 395 nm,
h0/s0 = 0.395). \`softlevel linear\` (the linear Fourier solutions, ±80 um, 8192 cells), each model
against its own rigid film; nm:

| gamma h0^3 t/eta (um^4) | w rigid, lubrication | w rigid, Stokes | w_soft - w_rigid: lubrication (paper) | + wall shear | Stokes | the shear's error against Stokes | max\|δ\|: lubrication | + wall shear | Stokes | share of Stokes' increase of max\|δ\| the shear gives |
|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|
$STOKES

(Relative errors near the elastic change's sign change, about 3 um^4 here, compare small
numbers and say little.) Where w is several h0 (from $(printf %.3g "$W3T") um^4 on, w ≥ 3 h0 here: docs/paper.md sec. 2) the
lubrication model's rigid width is within $W3E % of the Stokes one and the comparison
measures the wall shear; below, w ~ h0 and lubrication itself is off (the rigid columns), so the
shear "correcting" it there is not a test. The shear is screened (\`x(X) = X/(1 + X^4)\`, \`X = sigma h0\`,
docs/model.md §13) and the pressure is not: a pressure acts on the solid through the liquid at
every wavelength (it is transmitted through the depth unchanged), while the shear the liquid
passes to the solid is that of a Poiseuille flow only for wavelengths long against h0; shorter, the
flow is confined near the free surface (the Stokes factor \`r1(X) = X cosh X/(cosh^2 X + X^2)\`
decays like \`2 X e^-X\`), and an unscreened \`X\` would grow without bound at the grid scale.

**The screening's form.** The shear is screened where \`X = sigma h0\` is of order 1 or more; the
form there is a choice (\`[model] shear_screening\`, docs/model.md §13): \`quartic\` \`X/(1 + X^4)\` (the
default), \`quadratic\` \`X/(1 + X^2)\`, \`stokes\` the Stokes factor \`r1\`. The same case, w_soft - w_rigid /
max|δ| (nm) with each, against Stokes, and the spread of the three elastic changes relative to
Stokes' one:

| gamma h0^3 t/eta (um^4) | quartic | quadratic | stokes (r1) | Stokes model | spread of the three |
|---:|---:|---:|---:|---:|---:|
$SCR

The elastic change of the width at late times (1e4 um^4, E = 600 kPa, s0 = 1.5 um, 4096 cells on
±80 um): w_soft - w_rigid of the paper's lubrication model (nm), Stokes' and lubrication + shear's
over it, the gap of the shear to Stokes, and the part of Stokes' elastic change the paper's model
misses:

| h1 = h2 (nm) | h0/s0 | lubrication (nm) | Stokes / lubrication | + wall shear / lubrication | gap to Stokes | missed by the paper's model |
|---:|---:|---:|---:|---:|---:|---:|
$RATIO

## What it changes in the full nonlinear runs

\`softlevel run\` (nonlinear mobility and drag), ±40 um, 2048 cells, at
\`gamma h0^3 t/eta = 1, 10, 100, 1e3, 1e4 um^4\`, for the paper's Fig. 5 case (\`h1 = h2 = 120 nm\`,
\`mu = 25 kPa\`, \`s0 = 2 um\`) and for the experiments' layers (\`s0 = 1.5 um\`; PDMS \`E = 1.7 MPa\`,
\`600 kPa\`, \`50 kPa\`; \`h1 = h2 = 200\` and \`395 nm\`). A selection of [the full table](wall_shear/table.md)
(nm; "lin / nonlin" is the change from \`off\` with \`wall_shear = linear\` / \`nonlinear\`;
dip = h1 - min h, bump = max h - h1 - h2):

| case | um^4 | w | dw lin / nonlin | dip | d dip lin / nonlin | bump | d bump lin / nonlin | max delta | d lin / nonlin |
|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|
$SEL

max|δ| at 1e4 um^4 and its relative change, against the long-wave factor \`1 + 3 h0/(2 s0)\` of
docs/model.md §11 (the shear's share of the layer's long-wave response):

| case | max\|δ\| off (nm) | linear shear | nonlinear shear | 3 h0/(2 s0) |
|---|---:|---:|---:|---:|
$LATE

The nonlinear shear gives less than the linear one at late times: \`delta\` is largest on the thin
side, where the film is \`h1 = (2/3) h0\` thick and drags the solid 2/3 as hard.

The figure was read at full size after each run of this script (as docs/paper.md sec. 12): the
legends name the model or the case, never a run; a colour and a marker per model in (a) and (b),
in (c) the colour is the modulus and the marker the film (circle 200 nm, square 395 nm, open
square Fig. 5) and the line style the shear; the time axis is gamma h0^3 t/eta; no legend covers
a curve.
EOF
echo "gen: wrote docs/wall_shear.md, $HERE/table.md, $HERE/runs.csv$(command -v gnuplot > /dev/null && echo ", $HERE/changes.png") in $WALL s" >&2
