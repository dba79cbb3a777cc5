#!/usr/bin/env bash
# plots.sh - the figures of docs/paper.md from the runs of gen.sh (make paper).
#
#   bash docs/paper/plots.sh SOFTLEVEL WORK
#
# WORK/all.csv (rows.awk) and WORK/prof/ (the Fig. 5 runs at the paper's output times) in,
# docs/paper/*.png out, all by gnuplot from data files made here in WORK/plot (one gnuplot index
# per curve, its title the first line). The rules every figure keeps (docs/paper.md, "How the
# figures were checked"): legends name the physics, never a path or a run; a colour is a
# modulus (or a time, or a step width), a line style the other parameter, and a panel has at
# most 8 curves; the time axis of a family is gamma h0^3 t/eta (Fig. 4: tau, as the paper's);
# an output outside the model's validity (valid.awk grade 2) is drawn thin and dotted, an
# unresolved one (w under 4 cells) not at all; the slope guides sit below the curves.
set -euo pipefail
SL=$1 WORK=$2 DOC=docs/paper
D=$WORK/plot
mkdir -p "$D"
A=$WORK/all.csv
V=$(cat "$DOC/valid.awk")
awk -F, -f "$DOC/nl.awk" "$A" > "$WORK/nl.csv"
# its companion on 4096 cells, 16 outputs a decade (gen.sh's convnl_*: sec. 9's uncertainty)
awk -F, -v set=convnl -f "$DOC/nl.awk" "$A" > "$WORK/nl_conv.csv"

# Labels: the modulus as the paper prints it (mu for the Fig. 6 family and Fig. 5, E for the
# experiments), kPa below 1 MPa.
L='function kpa(p) { return (p >= 1e6) ? sprintf("%.3g MPa", p / 1e6) : sprintf("%.3g kPa", p / 1e3) }
function modl(   e) { if ($10 == "rigid") return "rigid"; return ($1 == "exp" || $1 == "convx") ? "E = " kpa(3 * $7) : "μ = " kpa($7 + 0) }
'
# curves FILE SEL_AWK XCOL YEXPR TITLE_EXPR [STOKES]: one block per run of the rows SEL selects;
# columns x, y where valid or marginal, y where the model fails (valid.awk); the point where the
# grade changes is in both, so the solid and the dotted line meet; an unresolved output (w under
# 4 cells) or an undefined y is a gap in both
curves() {
  awk -F, "$V$L"'
  NR > 1 && ('"$2"') { key = $2 "," $3; if (key != last) { if (last != "") printf "\n\n"; print "\"" ('"$5"') "\""; last = key; po = -1 }
    y = ('"$4"'); g = vrow(); if (y == "" || VG == 2) { print $'"$3"', "NaN NaN"; po = -1; next }
    o = (g < 2); if (po != -1 && o != po) print px, py, py
    print $'"$3"', (o ? y : "NaN"), (o ? "NaN" : y); po = o; px = $'"$3"'; py = y }' "$A" > "$1"
}
count() { grep -c '^"' "$1"; }
# the gnuplot plot clause of FILE's NTH block: valid part (lw 2) and failing part (thin, dotted)
# with colour LC and dash DT
pl() { printf '"%s" index %d using 1:2 with lines lw 2 lc %s dt %s title columnheader(1), "%s" index %d using 1:3 with lines lw 1 lc %s dt 3 notitle' "$1" "$2" "$3" "$4" "$1" "$2" "$3"; }
# the colour of a modulus: 2.5 kPa / 50 kPa (softest) blue, 25 kPa / 600 kPa green, 250 kPa / 1.7
# MPa red, rigid black; a step width, time: a sequential palette
COL='function col(   m) { if ($10 == "rigid") return "#000000"; m = $7 + 0
  return (m < 5e3 || (m > 1e4 && m < 2e4)) ? "#1f5fbf" : (m < 1e5 || (m > 1.5e5 && m < 2.5e5)) ? "#2a9d3a" : "#c8302c" }
'
HEAD='set terminal pngcairo size 1500,560 font ",11"
set grid; set mxtics 10; set format x "10^{%L}"
UM4 = "γ h_0^3 t / η (µm^4)"'
# plot clauses for every block of FILE, colour and dash from the block's title (the title
# words "rigid", "2.5 kPa" ... pick the colour; "h0 = 360", "395 nm", "linearised" the dash)
auto() {
  local f=$1 n i t c d out=""
  n=$(count "$f")
  for ((i = 0; i < n; i++)); do
    t=$(grep '^"' "$f" | sed -n "$((i + 1))p")
    case $t in
      *rigid*) c='rgb "#000000"' ;; *"= 2.5 kPa"* | *"= 50 kPa"*) c='rgb "#1f5fbf"' ;;
      *"= 25 kPa"* | *"= 600 kPa"*) c='rgb "#2a9d3a"' ;; *"= 250 kPa"* | *"= 1.7 MPa"*) c='rgb "#c8302c"' ;; *) c=$((i + 1)) ;;
    esac
    case $t in *360*|*395*|*"= 240 nm"*|*linearised*|*"wall shear"*) d=2 ;; *) d=1 ;; esac
    out="$out${out:+, }$(pl "$f" "$i" "$c" "$d")"
  done
  printf '%s' "$out"
}

# ------------------------------------------------------------------ profiles (Fig. 5, Fig. 1c)
# prof DIR H1_NM FILE: the profiles of a run, one block per output time t > 0: x (µm), h (nm),
# delta (nm); the title "t = ... s (T = ... µm^4)"
prof() {
  awk -F, -v h0="$2" 'NR == 1 || $1 == "" || $1 + 0 == 0 { next }
    $1 != t { if (t != "") printf "\n\n"; t = $1; printf "\"t = %g s (%s)\"\n", t, lab[t] }
    { printf "%.6g %.6g %.6g\n", $2 * 1e6, $3 * 1e9, $4 * 1e9 }' "$1/profiles.csv" > "$3"
}
# Fig. 5: the nonlinear run, its linearised and rigid companions at 1 s to 1e5 s; labels carry
# the rescaled time and tau
for v in fig5 fig5_linearised fig5_rigid; do
  awk -F, 'NR == 1 || $1 == "" || $1 + 0 == 0 { next }
    $1 != t { if (t != "") printf "\n\n"; t = $1; T = 0.03 * (1.8e-7) ^ 3 * t / 2.5e6 * 1e24; tau = 3 * 25e3 * t / 2.5e6
      printf "\"t = %g s, γh_0^3t/η = %.2g µm^4, τ = %.2g%s\"\n", t, T, tau, (tau < 1) ? " (< 1)" : "" }
    { printf "%.6g %.6g %.6g\n", $2 * 1e6, $3 * 1e9, $4 * 1e9 }' "$WORK/prof/$v/profiles.csv" > "$D/p_$v.dat"
done
# the deck's own values for the labels above, checked: the profile runs are Fig. 5's deck
awk '/^h1 /{h=$3} /^eta /{e=$3} /^mu /{m=$3} END { if (h != 1.2e-07 || e != 2500000 || m != 25000) { print "plots: fig5 deck changed: relabel" > "/dev/stderr"; exit 1 } }' \
  "$WORK/prof/fig5/deck.ini"
np=$(count "$D/p_fig5.dat")
PAL='"#440154" "#3b528b" "#21918c" "#5ec962" "#c8a000" "#e05a00"'
gnuplot <<EOG
set terminal pngcairo size 1500,1100 font ",11"
set output "$DOC/fig5_profiles.png"
set multiplot layout 2,2 title "Fig. 5 case (h_1 = h_2 = 120 nm, μ = 25 kPa, s_0 = 2 µm, η = 2.5·10^6 Pa s): colour = time; solid: nonlinear model, dashed: linearised, dotted: rigid substrate"
array C[6] = [$(echo $PAL | tr ' ' ',')]
set grid; set xlabel "x (µm)"
set key bottom right font ",9"
set ylabel "surface height h (nm)"; set title "(a) surface h(x, t)"
set xrange [-12:12]
plot for [i=0:$np-1] "$D/p_fig5.dat" index i using 1:2 with lines lw 2 lc rgb C[i+1] title columnheader(1), \
     for [i=0:$np-1] "$D/p_fig5_rigid.dat" index i using 1:2 with lines lw 1.5 dt 3 lc rgb C[i+1] notitle
set ylabel "vertical displacement of the solid δ (nm)"; set title "(b) solid surface δ(x, t): nonlinear (solid), linearised (dashed)"
set xrange [-6:6]; set key off
plot for [i=0:$np-1] "$D/p_fig5.dat" index i using 1:3 with lines lw 2 lc rgb C[i+1] notitle, \
     for [i=0:$np-1] "$D/p_fig5_linearised.dat" index i using 1:3 with lines lw 1.5 dt 2 lc rgb C[i+1] notitle
set ylabel "h (nm)"; set title "(c) close-up: the dip on the thin side (the step is at x = 0)"
set xrange [-6.2:0]; set yrange [112.5:125.5]
plot for [i=0:$np-1] "$D/p_fig5.dat" index i using 1:2 with lines lw 2 lc rgb C[i+1] notitle, \
     for [i=0:$np-1] "$D/p_fig5_linearised.dat" index i using 1:2 with lines lw 1.5 dt 2 lc rgb C[i+1] notitle, \
     for [i=0:$np-1] "$D/p_fig5_rigid.dat" index i using 1:2 with lines lw 1.5 dt 3 lc rgb C[i+1] notitle
set title "(d) close-up: the bump on the thick side"
set xrange [0:7]; set yrange [230:251]
plot for [i=0:$np-1] "$D/p_fig5.dat" index i using 1:2 with lines lw 2 lc rgb C[i+1] notitle, \
     for [i=0:$np-1] "$D/p_fig5_linearised.dat" index i using 1:2 with lines lw 1.5 dt 2 lc rgb C[i+1] notitle, \
     for [i=0:$np-1] "$D/p_fig5_rigid.dat" index i using 1:2 with lines lw 1.5 dt 3 lc rgb C[i+1] notitle
unset multiplot
EOG

# The experiments' 395 nm film on 10:1 PDMS (the paper's Fig. 1c) and on a rigid substrate:
# every 4th output (a decade apart), labelled with the rescaled time and tau
for v in exp_h395 exp_h395_rig; do
  r=$(awk -F, -v v="$v" '$2 == v && $7 != "" && $7 * 3 > 1e6 { print $3; exit } $2 == v && $10 == "rigid" { print $3; exit }' "$A")
  awk -F, -v v="$v" -v r="$r" 'NR == FNR { if ($2 == v && $3 == r) { T[$16 + 0] = $17; tau[$16 + 0] = $18 }; next }
    FNR == 1 || $1 == "" || $1 + 0 == 0 { next }
    $1 != t { t = $1; k++; on = ((k - 1) % 4 == 0); if (on) { if (nb++) printf "\n\n"
        printf "\"γh_0^3t/η = %.3g µm^4%s\"\n", T[t + 0], (tau[t + 0] == "") ? "" : sprintf(", τ = %.2g", tau[t + 0]) } }
    on { printf "%.6g %.6g %.6g\n", $2 * 1e6, $3 * 1e9, $4 * 1e9 }' "$A" "$WORK/$v/runs/$r/profiles.csv" > "$D/p_$v.dat"
done
ne=$(count "$D/p_exp_h395.dat")
gnuplot <<EOG
set terminal pngcairo size 1500,560 font ",11"
set output "$DOC/exp395_profiles.png"
set multiplot layout 1,3 title "h_1 = h_2 = 395 nm on s_0 = 1.5 µm of 10:1 PDMS (E = 1.7 MPa; the paper's Fig. 1c), γ = 30 mN/m: colour = time; solid: PDMS, dotted: rigid substrate"
array C[7] = ["#440154", "#443983", "#31688e", "#21918c", "#35b779", "#90d743", "#c8a000"]
set grid; set xlabel "x (µm)"; set key top left font ",9"
set ylabel "surface height h (nm)"; set title "(a) surface h(x, t)"; set xrange [-40:40]
plot for [i=0:$ne-1] "$D/p_exp_h395.dat" index i using 1:2 with lines lw 2 lc rgb C[i+1] title columnheader(1), \
     for [i=0:$ne-1] "$D/p_exp_h395_rig.dat" index i using 1:2 with lines lw 1.5 dt 3 lc rgb C[i+1] notitle
set key off; set ylabel "δ (nm)"; set title "(b) solid surface δ(x, t)"; set xrange [-10:10]
plot for [i=0:$ne-1] "$D/p_exp_h395.dat" index i using 1:3 with lines lw 2 lc rgb C[i+1] notitle
set ylabel "h (nm)"; set title "(c) close-up: the dip on the thin side"; set xrange [-40:0]; set yrange [370:400]
plot for [i=0:$ne-1] "$D/p_exp_h395.dat" index i using 1:2 with lines lw 2 lc rgb C[i+1] notitle, \
     for [i=0:$ne-1] "$D/p_exp_h395_rig.dat" index i using 1:2 with lines lw 1.5 dt 3 lc rgb C[i+1] notitle
unset multiplot
EOG

# ------------------------------------------------------------------ Fig. 6 family
# w (µm) against T at eta = 2.5e6 Pa s (the viscosity drops out, docs/paper.md sec. 3); and
# w/w_rigid per h0, nonlinear (solid) and linearised (dashed)
curves "$D/f6w.dat" '$1 == "fig6" && $11 == "nonlinear" && $8 == 2.5e6' 17 '$19 * 1e6' 'modl() ", h_0 = " $6 * 1e9 " nm"'
RWF='NR == FNR { if ($10 == "rigid") wr[$1, $6, $8, $11, $15] = $19; next }
function rw() { return (($1, $6, $8, $11, $15) in wr) ? wr[$1, $6, $8, $11, $15] : "" }
'
for h in 1.8e-07 3.6e-07; do
  awk -F, "$V$L$RWF"'
    $1 == "fig6" && $10 != "rigid" && $8 == 2.5e6 && $6 == '"$h"' { key = $2 "," $3
      if (key != last) { if (last != "") printf "\n\n"; printf "\"%s%s\"\n", modl(), ($11 == "linear") ? ", linearised" : ""; last = key; po = -1 }
      r = rw(); g = vrow(); if (r == "" || $19 == "" || VG == 2) { print $17, "NaN NaN"; po = -1; next }
      y = $19 / r; o = (g < 2); if (po != -1 && o != po) print px, py, py
      print $17, (o ? y : "NaN"), (o ? "NaN" : y); po = o; px = $17; py = y }' "$A" "$A" > "$D/f6r_$h.dat"
done
# the guides: slopes 1/4 and 1/6 over 1 to 100 um^4 at half the rigid width (h0 = 180 nm)
read -r GT GW < <(awk -F, '$1 == "fig6" && $10 == "rigid" && $6 == 1.8e-07 && $11 == "nonlinear" && $8 == 2.5e6 { t = $17; w = $19 * 1e6 } END { print t, w }' "$A")
gnuplot <<EOG
$HEAD
set terminal pngcairo size 1500,520 font ",11"
set output "$DOC/fig6_width.png"
set multiplot layout 1,3 title "Fig. 6 family (a reconstruction: the paper gives no values), s_0 = 2 µm, η = 2.5·10^6 Pa s; thin dotted: outside the model's validity (τ < 1 or w < h_0)"
set logscale xy; set key bottom right font ",9"; set xrange [1e-3:100]
set xlabel UM4; set ylabel "width w (µm)"; set title "(a) width, nonlinear model (solid: h_0 = 180 nm, dashed: 360 nm)"
g(x, s) = (x >= 1 && x <= 100) ? 0.5 * $GW * (x / $GT) ** s : 1/0
set samples 400
plot $(auto "$D/f6w.dat"), \
     g(x, 0.25) with lines dt 1 lw 3 lc rgb "#777777" title "slope 1/4 (guide)", g(x, 1.0 / 6) with lines dt 4 lw 3 lc rgb "#777777" title "slope 1/6 (guide)"
unset logscale y; set yrange [0.9:*]
set ylabel "w / w_{rigid}"; set key top right
set title "(b) over the rigid width, h_0 = 180 nm (dashed: linearised)"
plot $(auto "$D/f6r_1.8e-07.dat"), 1 lc rgb "black" lw 1 notitle
set title "(c) the same, h_0 = 360 nm"
plot $(auto "$D/f6r_3.6e-07.dat"), 1 lc rgb "black" lw 1 notitle
unset multiplot
EOG

# ------------------------------------------------------------------ Stokes
# stokes_dat SEL_AWK: per case of the rows SEL selects: T, Stokes change of w (%), wall-shear
# change of w (%), w lub, w Stokes (um), Stokes change of the elastic part w/w_rigid (%), and
# whether the Stokes widths (the case's and its rigid one's) are resolved (4 cells or more) and
# tau >= 1. The page's (stokes.dat) and its companions' for sec. 7's uncertainty (gen.sh's
# convs_*: on 8192 cells, stokes_c8192.dat; on +-80 um with 8192 cells, stokes_q2.dat)
stokes_dat() { awk -F, "$V"'NR == 1 { next } '"$1"' { m = ($13 == "stokes") ? "S" : ($14 == "linear") ? "W" : "L"
    w[$6, $7, m, $15] = $19; T[$6, $7, $15] = $17; dx = $33; g = vrow(); ok[$6, $7, m, $15] = (VG < 2); tq[$6, $7, $15] = (VT < 2)
    if (!(($6, $7) in s)) { s[$6, $7] = 1; o[++n] = $6 SUBSEP $7 } }
  END { for (i = 1; i <= n; i++) { split(o[i], q, SUBSEP); if (i > 1) printf "\n\n"
      printf "\"%s, h0 %g nm\"\n", (q[2] == "") ? "rigid" : sprintf("μ = %g kPa", q[2] / 1e3), q[1] * 1e9
      for (k = 1; k <= 200; k++) if ((o[i], "L", k) in w) {
        r = q[1] SUBSEP ""
        res = ok[o[i], "S", k] && ok[r, "S", k] && ok[o[i], "L", k] && ok[r, "L", k]
        el = (res && (r, "S", k) in w) ? sprintf("%.6g", 100 * ((w[o[i], "S", k] / w[r, "S", k]) / (w[o[i], "L", k] / w[r, "L", k]) - 1)) : "NaN"
        printf "%s %s %s %s %s %s %d %d\n", T[o[i], k], (ok[o[i], "S", k] && ok[o[i], "L", k]) ? sprintf("%.6g", 100 * (w[o[i], "S", k] / w[o[i], "L", k] - 1)) : "NaN",
          ((o[i], "W", k) in w) ? sprintf("%.6g", 100 * (w[o[i], "W", k] / w[o[i], "L", k] - 1)) : "NaN", w[o[i], "L", k] * 1e6,
          ok[o[i], "S", k] ? w[o[i], "S", k] * 1e6 : "NaN", el, res, tq[o[i], k] } } }' \
  "$A"; }
stokes_dat '$1 == "stokes"' > "$D/stokes.dat"
stokes_dat '$1 == "convs" && $2 ~ /_c8192/' > "$D/stokes_c8192.dat"
stokes_dat '$1 == "convs" && $2 ~ /_q2/' > "$D/stokes_q2.dat"
# the same split per h0 for the plot
for h in 180 360; do
  awk -v h="$h" 'BEGIN { RS = ""; FS = "\n" } $1 ~ ("h0 " h " nm") { sub("h0 " h " nm", "", $1); sub(/, "/, "\"", $1); sub(/, "$/, "\"", $1)
      if (n++) printf "\n\n"; print $1; for (i = 2; i <= NF; i++) { split($i, v, " ")
        print v[1], v[2], v[3], v[4], v[5], (v[8] ? v[6] : "NaN"), (v[8] ? "NaN" : v[6]), (v[8] ? v[3] : "NaN"), (v[8] ? "NaN" : v[3]) } }' \
    "$D/stokes.dat" > "$D/stokes_$h.dat"
done
ST='i == 0 ? "#1f5fbf" : i == 1 ? "#2a9d3a" : i == 2 ? "#c8302c" : "#000000"'
gnuplot <<EOG
$HEAD
set terminal pngcairo size 1500,1050 font ",11"
set output "$DOC/stokes.png"
set multiplot layout 2,2 title "The supplement's comparison (softlevel linear, s_0 = 2 µm, η = 2.5·10^6 Pa s): a width under 4 cells (19.5 nm) is not drawn"
c(i) = $ST
set logscale xy; set key top left font ",9"; set xlabel UM4; set xrange [1e-3:100]
set ylabel "width w (µm)"
do for [h in "180 360"] {
  set title sprintf("(%s) h_0 = %s nm: lubrication (solid), Stokes (dashed)", h eq "180" ? "a" : "b", h)
  plot for [i=0:3] "$D/stokes_".h.".dat" index i using 1:4 with lines lw 2 lc rgb c(i) title columnheader(1), \
       for [i=0:3] "$D/stokes_".h.".dat" index i using 1:5 with lines lw 2 dt 2 lc rgb c(i) notitle
}
unset logscale y; set yrange [-20:40]; set key top right
set ylabel "change of w / w_{rigid} from the lubrication model (%)"
do for [h in "180 360"] {
  set title sprintf("(%s) h_0 = %s nm: Stokes (lines), lubrication + wall shear (points); thin, open: τ < 1", h eq "180" ? "c" : "d", h)
  plot for [i=0:2] "$D/stokes_".h.".dat" index i using 1:6 with lines lw 2 lc rgb c(i) title columnheader(1), \
       for [i=0:2] "$D/stokes_".h.".dat" index i using 1:7 with lines lw 1 dt 3 lc rgb c(i) notitle, \
       for [i=0:2] "$D/stokes_".h.".dat" index i using 1:8 with points pt 7 ps 1 lc rgb c(i) notitle, \
       for [i=0:2] "$D/stokes_".h.".dat" index i using 1:9 with points pt 6 ps 1 lc rgb c(i) notitle, 0 lc rgb "black" lw 1 notitle
}
unset multiplot
EOG

# ------------------------------------------------------------------ Fig. 4
# (h_d - h_d,rigid) against tau, signed and in %: the experiments (x_d rescaled, over h0), the
# definitions on one set, the Fig. 6 family (|..|)
hd() {   # FILE SEL YEXPR
  awk -F, "$L"'NR > 1 && ('"$2"') && $32 != "" { key = $2 "," $3; if (key != last) { if (last != "") printf "\n\n"; print "\"" modl() ", h_1 = h_2 = " $5 * 1e9 " nm\""; last = key }
    print $18, ('"$3"') }' "$A" > "$1"
}
hd "$D/hd_exp.dat" '$1 == "exp" && $10 != "rigid" && $11 == "nonlinear" && $14 == "off"' '100 * ($31 - $32) / $6'
hd "$D/hd_f6.dat" '$1 == "fig6" && $10 != "rigid" && $11 == "nonlinear" && $8 == 2.5e6' '100 * (($31 - $32) < 0 ? $32 - $31 : $31 - $32) / $6'
awk -F, 'NR > 1 && $2 == "exp_h200" && $10 != "rigid" && $7 * 3 < 1e5 && $32 != "" { a = a $18 " " 100 * ($31 - $32) / $6 "\n"; b = b $18 " " 100 * ($31 - $32) / $4 "\n"
    c = c $18 " " 100 * ($34 - $35) / $6 "\n"; d = d $18 " " 100 * ($34 - $35) / $4 "\n" }
  END { printf "\"x_d rescaled, over h_0\"\n%s\n\n\"x_d rescaled, over h_1\"\n%s\n\n\"x_d fixed in x, over h_0\"\n%s\n\n\"x_d fixed in x, over h_1\"\n%s", a, b, c, d }' "$A" > "$D/hd_def.dat"
gnuplot <<EOG
$HEAD
set terminal pngcairo size 1500,1050 font ",11"
set output "$DOC/fig4_hd.png"
set multiplot layout 2,2 title "Fig. 4's quantity (h_d - h_{d,rigid}): h at the dip position x_d minus the rigid film's h there (nonlinear model, no wall shear); grey: τ < 1"
set logscale x; set key top right font ",9"; set xlabel "τ = E t / η"
set object 1 rect from graph 0, graph 0 to first 1, graph 1 behind fc rgb "#e8e8e8" fs solid noborder
set xrange [1e-3:3e7]
set ylabel "(h_d - h_{d,rigid}) / h_0 (%)"; set yrange [-2.2:1.5]; set key bottom right
set title "(a) the experiments' sets, signed (x_d rescaled, over h_0); dotted: ±1 %"
plot $(auto "$D/hd_exp.dat" | sed 's/with lines lw 2/with linespoints pt 7 ps 0.7 lw 2/g'), \
     1 dt 3 lw 2 lc rgb "black" notitle, -1 dt 3 lw 2 lc rgb "black" notitle, 0 lc rgb "black" lw 1 notitle
set title "(b) the same, |h_d - h_{d,rigid}| / h_0 (the paper's levels: 20 % and 1 %)"
set logscale y; set yrange [1e-4:50]; set format y "10^{%L}"; set key bottom left
set label 1 "20 % (the paper, small τ)" at first 2e-3, first 26 font ",9"
set label 2 "1 % (the AFM's resolution)" at first 2e-3, first 1.3 font ",9"
plot $(auto "$D/hd_exp.dat" | sed 's/using 1:2 with lines lw 2/using 1:(abs(\$2)) with linespoints pt 7 ps 0.7 lw 2/g'), \
     20 dt 3 lw 2 lc rgb "black" notitle, 1 dt 3 lw 2 lc rgb "black" notitle
unset label 1; unset label 2
set title "(d) the Fig. 6 family (s_0 = 2 µm), |h_d - h_{d,rigid}| / h_0"
unset logscale y; set format y "%g"; set yrange [-2.2:1.5]; set key bottom right
set title "(c) the four definitions, E = 50 kPa, h_1 = h_2 = 200 nm (signed); dotted: ±1 %"
plot for [i=0:3] "$D/hd_def.dat" index i using 1:2 with linespoints pt 7 ps 0.7 lw 2 lc i+1 dt i+1 title columnheader(1), \
     1 dt 3 lw 2 lc rgb "black" notitle, -1 dt 3 lw 2 lc rgb "black" notitle, 0 lc rgb "black" lw 1 notitle
set logscale y; set yrange [1e-4:50]; set format y "10^{%L}"
set key bottom left
set title "(d) the Fig. 6 family (s_0 = 2 µm, τ = 3μt/η), |h_d - h_{d,rigid}| / h_0, dotted: 20 % and 1 %"
plot $(auto "$D/hd_f6.dat" | sed 's/with lines lw 2/with linespoints pt 7 ps 0.7 lw 2/g'), \
     20 dt 3 lw 2 lc rgb "black" notitle, 1 dt 3 lw 2 lc rgb "black" notitle
unset multiplot
EOG

# ------------------------------------------------------------------ the experiments' master curve
curves "$D/mw.dat" '$1 == "exp" && $11 == "nonlinear" && $14 == "off"' 17 '$19 * 1e6' 'modl() ", h_1 = h_2 = " $5 * 1e9 " nm"'
curves "$D/me.dat" '$1 == "exp" && $11 == "nonlinear" && $14 == "off" && $10 != "rigid"' 17 '$20' 'modl() ", h_1 = h_2 = " $5 * 1e9 " nm"'
read -r MT MW < <(awk -F, '$2 == "exp_h200_rig" && $17 >= 5 && !d { print $17, $19 * 1e6; d = 1 }' "$A")
gnuplot <<EOG
$HEAD
set output "$DOC/master.png"
set multiplot layout 1,2 title "The experiments' six sets (a reconstruction, docs/paper.md sec. 10): s_0 = 1.5 µm PDMS, γ = 30 mN/m, nonlinear model; solid: h_1 = h_2 = 200 nm, dashed: 395 nm"
set logscale xy; set key top left font ",9"; set xlabel UM4; set ylabel "width w (µm)"
set title "(a) width; the experiments' 1/6 regime: 5 to 5000 µm^4 (grey)"
set object 1 rect from first 5, graph 0 to first 5000, graph 1 behind fc rgb "#ececec" fs solid noborder
g(x, s) = (x >= 5 && x <= 5000) ? 0.5 * $MW * (x / $MT) ** s : 1/0
set samples 400
plot $(auto "$D/mw.dat"), g(x, 1.0 / 6) with lines dt 4 lw 3 lc rgb "#777777" title "slope 1/6 (the experiments; guide)", \
     g(x, 0.25) with lines dt 1 lw 3 lc rgb "#777777" title "slope 1/4 (guide)"
unset logscale y
set ylabel "local exponent d ln w / d ln t"; set yrange [0:0.3]
set title "(b) local exponent; band: 1/6 ± 0.02; dashed: 1/4"
set object 2 rect from graph 0, first 1.0/6 - 0.02 to graph 1, first 1.0/6 + 0.02 behind fc rgb "#f4e4c0" fs solid noborder
set key bottom right
plot 0.25 dt 2 lc rgb "#999999" lw 1 notitle, 1.0 / 6 dt 4 lc rgb "#999999" lw 1 notitle, $(auto "$D/me.dat")
unset multiplot
EOG

# ------------------------------------------------------------------ the nonlinear study
# effects of both nonlinearities (NN) against h2/h0 at t = 100 s (k = 9) and 1e4 s (k = 17);
# the rigid film has the mobility only; the drag alone is under 1e-3 % (docs/paper.md sec. 6)
N=$WORK/nl.csv
awk -F, 'NR == 1 { next } ($3 == 9 || $3 == 17) && ($7 == "NN" || ($2 == "rigid" && $7 == "NL")) { key = $2 SUBSEP $3; if (!(key in s)) { s[key] = 1; o[++n] = key }
    d[key] = d[key] sprintf("%s %s %s %s\n", $1, 100 * $8, 100 * $13, $11 - $12) }
  END { for (i = 1; i <= n; i++) { split(o[i], q, SUBSEP); if (i > 1) printf "\n\n"
      printf "\"%s, t = %s\"\n%s", (q[1] == "rigid") ? "rigid" : sprintf("μ = %g kPa", q[1] / 1e3), (q[2] == 9) ? "100 s" : "10^4 s", d[o[i]] } }' "$N" > "$D/nl.dat"
curves "$D/nl_ex.dat" '$1 == "nl" && $5 == 1.2e-07 && ($11 == $12 || $10 == "rigid") && $10 != "rigid"' 17 '$20' \
  'modl() (($11 == "linear") ? ", linearised" : ", nonlinear")'
curves "$D/nl_exr.dat" '$1 == "nl" && $5 == 1.2e-07 && $10 == "rigid"' 17 '$20' \
  '"rigid" (($11 == "linear") ? ", linearised" : ", nonlinear")'
NLC='(i == 0 || i == 1) ? "#1f5fbf" : (i == 2 || i == 3) ? "#2a9d3a" : (i == 4 || i == 5) ? "#c8302c" : "#000000"'
gnuplot <<EOG
$HEAD
set terminal pngcairo size 1500,1050 font ",11"
set output "$DOC/nonlinear.png"
set multiplot layout 2,2 title "The nonlinear study: Fig. 5's deck with h_0 = 180 nm, s_0 = 2 µm; both nonlinearities against the linearised model (solid: t = 100 s, dashed: 10^4 s)"
c(i) = $NLC
unset format x; set format x "%g"
set logscale x; set key top left font ",9"; set xlabel "h_2 / h_0"; set xrange [0.08:2]
set ylabel "w / w_{linearised} - 1 (%)"; set title "(a) width"
plot for [i=0:7:2] "$D/nl.dat" index i using 1:2 with linespoints pt 7 ps 0.8 lw 2 dt 1 lc rgb c(i) title columnheader(1), \
     for [i=1:7:2] "$D/nl.dat" index i using 1:2 with linespoints pt 6 ps 0.8 lw 2 dt 2 lc rgb c(i) title columnheader(1)
set ylabel "max|δ| / linearised - 1 (%)"; set title "(b) largest solid displacement (soft layers)"
plot for [i=0:5:2] "$D/nl.dat" index i using 1:3 with linespoints pt 7 ps 0.8 lw 2 dt 1 lc rgb c(i) title columnheader(1), \
     for [i=1:5:2] "$D/nl.dat" index i using 1:3 with linespoints pt 6 ps 0.8 lw 2 dt 2 lc rgb c(i) title columnheader(1)
set ylabel "change of (bump - dip) / h_2"; set title "(c) asymmetry of the liquid thickness"
plot for [i=0:7:2] "$D/nl.dat" index i using 1:4 with linespoints pt 7 ps 0.8 lw 2 dt 1 lc rgb c(i) title columnheader(1), \
     for [i=1:7:2] "$D/nl.dat" index i using 1:4 with linespoints pt 6 ps 0.8 lw 2 dt 2 lc rgb c(i) title columnheader(1)
set format x "10^{%L}"; set xlabel UM4; set autoscale x
set ylabel "local exponent"; set yrange [0:0.3]
set title "(d) h_1 = h_2: local exponent (solid: nonlinear, dashed: linearised; band 1/6 ± 0.02)"
set object 2 rect from graph 0, first 1.0/6 - 0.02 to graph 1, first 1.0/6 + 0.02 behind fc rgb "#f4e4c0" fs solid noborder
set key bottom right
plot $(auto "$D/nl_ex.dat"), $(auto "$D/nl_exr.dat")
unset multiplot
EOG

# ------------------------------------------------------------------ the step's width (sec. 2)
SW='$1 == "step" || $2 == "conv_f5c2048" || $2 == "conv_f5c2048_rig"'
stepc() {   # FILE YEXPR [RIGID-RATIO]
  awk -F, "$V$RWS"'NR == FNR { next } NR > FNR && ('"$SW"') && $10 != "rigid" { key = $2 "," $3
      if (key != last) { if (last != "") printf "\n\n"; printf "\"%s\"\n", ($36 == 0) ? "sharp step" : sprintf("tanh step, width %g nm", $36 * 1e9); last = key; po = -1 }
      y = ('"$2"'); g = vrow(); if (y == "" || VG == 2) { print $17, "NaN NaN"; po = -1; next }
      o = (g < 2); if (po != -1 && o != po) print px, py, py
      print $17, (o ? y : "NaN"), (o ? "NaN" : y); po = o; px = $17; py = y }' "$A" "$A" > "$1"
}
RWS='NR == FNR { if ($10 == "rigid") wr[$36, $15, $2 ~ /conv/] = $19 }
function rw() { return (($36, $15, $2 ~ /conv/) in wr) ? wr[$36, $15, $2 ~ /conv/] : "" }
'
stepc "$D/st_d.dat" '$29 * 1e9'
stepc "$D/st_r.dat" '(rw() == "" || rw() < 4 * $33) ? "" : $19 / rw()'
stepc "$D/st_e.dat" '$20'
# the widths in order, sharp first
for f in st_d st_r st_e; do
  awk 'BEGIN { RS = ""; FS = "\n" } { w = ($1 ~ /sharp/) ? 0 : $1; gsub(/[^0-9]/, "", w); b[w + 0] = $0; o[++n] = w + 0 }
    END { for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (o[j] < o[i]) { z = o[i]; o[i] = o[j]; o[j] = z }
      for (i = 1; i <= n; i++) printf "%s%s\n", (i > 1) ? "\n\n" : "", b[o[i]] }' "$D/$f.dat" > "$D/$f.s" && mv "$D/$f.s" "$D/$f.dat"
done
nst=$(count "$D/st_d.dat")
gnuplot <<EOG
$HEAD
set terminal pngcairo size 1500,520 font ",11"
set output "$DOC/step.png"
set multiplot layout 1,3 title "Fig. 5's case from a tanh step h_1 + (h_2/2)(1 + tanh(x/width)) (nonlinear model, outputs 16 a decade); thin dotted: τ < 1"
array C[5] = ["#000000", "#3b528b", "#21918c", "#5ec962", "#c8a000"]
set logscale x; set key top right font ",9"; set xlabel UM4
set ylabel "max|δ| (nm)"; set title "(a) largest solid displacement; dotted: 25 nm (the paper)"
plot for [i=0:$nst-1] "$D/st_d.dat" index i using 1:2 with lines lw 2 lc rgb C[i+1] title columnheader(1), \
     for [i=0:$nst-1] "$D/st_d.dat" index i using 1:3 with lines lw 1 dt 3 lc rgb C[i+1] notitle, 25 dt 3 lw 2 lc rgb "#777777" notitle
set ylabel "w / w_{rigid} (rigid film from the same step)"; set title "(b) width over the rigid width (where both are 4 cells or more)"
set key top right
plot for [i=0:$nst-1] "$D/st_r.dat" index i using 1:2 with lines lw 2 lc rgb C[i+1] title columnheader(1), \
     for [i=0:$nst-1] "$D/st_r.dat" index i using 1:3 with lines lw 1 dt 3 lc rgb C[i+1] notitle, 1 lc rgb "black" lw 1 notitle
set ylabel "local exponent d ln w / d ln t"; set title "(c) local exponent; band: 1/6 ± 0.02"; set yrange [0:0.3]
set object 2 rect from graph 0, first 1.0/6 - 0.02 to graph 1, first 1.0/6 + 0.02 behind fc rgb "#f4e4c0" fs solid noborder
set key bottom right
plot 0.25 dt 2 lc rgb "#999999" lw 1 notitle, for [i=0:$nst-1] "$D/st_e.dat" index i using 1:2 with lines lw 2 lc rgb C[i+1] title columnheader(1), \
     for [i=0:$nst-1] "$D/st_e.dat" index i using 1:3 with lines lw 1 dt 3 lc rgb C[i+1] notitle
unset multiplot
EOG

# ------------------------------------------------------------------ the validity map (sec. 1)
# one row per case, a mark per output: filled green (holds), open orange (marginal), red cross
# (fails); the failing condition as the mark's shape: triangle tau, circle lubrication, square grid
awk -F, "$V$L"'NR == 1 { next }
  function fam() { return ($1 == "fig5" && $11 == "nonlinear") ? 1 : ($1 == "fig6" && $8 == 2.5e6 && $11 == "nonlinear") ? 2 : ($1 == "exp" && $11 == "nonlinear" && $14 == "off") ? 3 : ($1 == "stokes" && $13 == "stokes") ? 4 : 0 }
  { f = fam(); if (!f) next; key = f SUBSEP $2 SUBSEP $3
    if (!(key in row)) { row[key] = ++nr[f]; lab[f, nr[f]] = modl() (f == 1 ? "" : f == 3 ? sprintf(", %g nm", $5 * 1e9) : sprintf(", h_0 = %g nm", $6 * 1e9)) }
    g = vrow(); pt = (g == 0) ? 0 : (VG == g) ? 3 : (VL == g) ? 2 : 1
    printf "%d %s %d %d %d\n", f, $17, row[key], g, pt > "'"$D"'/valid.dat" }
  END { for (k in lab) { split(k, p, SUBSEP); printf "%d %d \"%s\"\n", p[1], p[2], lab[k] > "'"$D"'/valid_lab.dat" } }' "$A"
nrs() { awk '{ n[$1] = ($2 > n[$1]) ? $2 : n[$1] } END { printf "%d, %d, %d, %d", n[1], n[2], n[3], n[4] }' "$D/valid_lab.dat"; }
vt() { awk -v f="$1" '$1 == f { printf "%s\"%s\" %d", (n++ ? ", " : ""), substr($0, index($0, "\"") + 1, length($0) - index($0, "\"") - 1), $2 }' "$D/valid_lab.dat"; }
gnuplot <<EOG
$HEAD
set terminal pngcairo size 1500,1000 font ",11"
set output "$DOC/validity.png"
set multiplot layout 2,2 title "Validity map: each output of each run; green: all three conditions hold; orange, open: marginal; red, filled: fails.\nShape: the condition graded worst: ▲ quasi-static layer (τ = E t/η: ≥ 10 holds, 1-10 marginal), ● lubrication (w/h_0: ≥ 3, 1-3), ■ grid (w/dx: ≥ 8, 4-8)"
set logscale x; set xlabel UM4; set key off; set grid
set style fill solid
array NR[4] = [$(nrs)]
ptype(p, g) = (p == 0) ? 13 : (p == 1) ? (g == 1 ? 8 : 9) : (p == 2) ? (g == 1 ? 6 : 7) : (g == 1 ? 4 : 5)
colr(g) = (g == 0) ? 0x2a9d3a : (g == 1) ? 0xe08a00 : 0xc8302c
do for [f=1:4] {
  set title (f == 1 ? "(a) Fig. 5 (h_0 = 180 nm, s_0 = 2 µm)" : f == 2 ? "(b) Fig. 6 family, η = 2.5·10^6 Pa s" : f == 3 ? "(c) the experiments' sets (s_0 = 1.5 µm)" : "(d) the Stokes model's widths (softlevel linear; no lubrication condition)")
  if (f == 1) { set ytics ($(vt 1)) } 
  if (f == 2) { set ytics ($(vt 2)) }
  if (f == 3) { set ytics ($(vt 3)) }
  if (f == 4) { set ytics ($(vt 4)) }
  set yrange [NR[f] + 0.5:0.5]
  plot "$D/valid.dat" using 2:(\$1 == f ? \$3 : 1/0):(ptype(\$5, \$4)):(colr(\$4)) with points pt variable ps 1.6 lc rgb variable notitle
}
unset multiplot
EOG
echo "plots: $(ls "$DOC"/*.png | tr '\n' ' ')" >&2
