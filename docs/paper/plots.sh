#!/usr/bin/env bash
# plots.sh - the figures of docs/paper.md from the runs of gen.sh (make paper).
#
#   bash docs/paper/plots.sh SOFTLEVEL WORK
#
# WORK/all.csv (rows.awk) and WORK/prof/ (the Fig. 5 runs at the paper's output times) in,
# docs/paper/*.png out: the profile panels by `softlevel plot`, the rest by gnuplot from data
# files made here (one gnuplot index per curve, its title the first line).
set -euo pipefail
SL=$1 WORK=$2 DOC=docs/paper
D=$WORK/plot
mkdir -p "$D"
A=$WORK/all.csv
awk -F, -f "$DOC/nl.awk" "$A" > "$WORK/nl.csv"

"$SL" plot "$WORK/prof/fig5" "$WORK/prof/fig5_linearised" "$WORK/prof/fig5_rigid" -o "$DOC/fig5_profiles.png"
"$SL" plot "$WORK/exp_h395/runs/0001" "$WORK/exp_h395_rig/runs/0001" -o "$DOC/exp395_profiles.png"

# curves FILE SEL_AWK XCOL YEXPR TITLE_EXPR: one block per run of the rows SEL selects
curves() {
  awk -F, "NR > 1 && ($2) { key = \$2 \",\" \$3; if (key != last) { if (last != \"\") printf \"\\n\\n\"; print \"\\\"\" ($5) \"\\\"\"; last = key }
    if (($4) != \"\" ) print \$$3, ($4) }" "$A" > "$1"
}
E='($10 == "rigid" ? "rigid" : ($1 == "exp") ? sprintf("E = %.3g kPa", 3 * $7 / 1e3) : sprintf("mu = %g kPa", $7 / 1e3))'
# Fig. 6 family: w (um) against T; and w/w_rigid (same film, mobility and times)
curves "$D/f6w.dat" '$1 == "fig6" && $2 !~ /lin/ && $8 == 2.5e6' 17 '$19 * 1e6' \
  "$E \", h0 = \" \$6 * 1e9 \" nm\""
awk -F, 'NR == 1 { next } $1 == "fig6" && $10 == "rigid" { wr[$6, $8, $11, $15] = $19 }
  $1 == "fig6" && $10 != "rigid" && $8 == 2.5e6 { key = $2 "," $3; if (key != last) { if (last != "") printf "\n\n"
      printf "\"mu = %g kPa, h0 %g nm%s\"\n", $7 / 1e3, $6 * 1e9, ($11 == "linear") ? ", linearised" : ""; last = key }
    if ((($6, $8, $11, $15) in wr) && $19 != "") print $17, $19 / wr[$6, $8, $11, $15] }' "$A" "$A" > "$D/f6r.dat"
# the guides: slope 1/4 through the Fig. 5 rigid run's last point, slope 1/6 through the same point
read -r GT GW < <(awk -F, '$2 == "fig5_rig" { t = $17; w = $19 * 1e6 } END { print t, w }' "$A")
n6=$(grep -c '^"' "$D/f6w.dat")
n6r=$(grep -c '^"' "$D/f6r.dat")
gnuplot <<EOG
set terminal pngcairo size 1400,560 font ",10"
set output "$DOC/fig6_width.png"
set multiplot layout 1,2
set logscale xy; set grid; set key top left font ",8"
set xlabel "gamma h0^3 t / eta (um^4)"; set ylabel "width w (um)"
set title "Fig. 6 family (eta = 2.5e6 Pa s): softlevel run (nonlinear) and rigid"
set format x "10^{%L}"
plot for [i=0:$n6-1] "$D/f6w.dat" index i using 1:2 with lines lw 1.5 title columnheader(1), \
     $GW * (x / $GT) ** 0.25 with lines dt 2 lc rgb "black" lw 2 title "slope 1/4", \
     $GW * (x / $GT) ** (1.0 / 6) with lines dt 3 lc rgb "gray40" lw 2 title "slope 1/6"
unset logscale y; set logscale x
set ylabel "w / w_{rigid}"; set title "width over the rigid width (same film, mobility, times)"
set key top right font ",7"
plot for [i=0:$n6r-1] "$D/f6r.dat" index i using 1:2 with lines lw 1.5 title columnheader(1), 1 lc rgb "black" notitle
unset multiplot
EOG

# Stokes comparison, per case: T, Stokes change of w (%), wall-shear change of w (%), w lub, w Stokes
# (um), Stokes change of the elastic part w/w_rigid (%) (the wall shear leaves a rigid film alone)
awk -F, 'NR == 1 { next } $1 == "stokes" { m = ($13 == "stokes") ? "S" : ($14 == "linear") ? "W" : "L"
    w[$6, $7, m, $15] = $19; T[$6, $7, $15] = $17; if (!(($6, $7) in s)) { s[$6, $7] = 1; o[++n] = $6 SUBSEP $7 } }
  END { for (i = 1; i <= n; i++) { split(o[i], q, SUBSEP); if (i > 1) printf "\n\n"
      printf "\"%s, h0 %g nm\"\n", (q[2] == "") ? "rigid" : sprintf("%g kPa", q[2] / 1e3), q[1] * 1e9
      for (k = 1; k <= 200; k++) if ((o[i], "L", k) in w) {
        r = q[1] SUBSEP ""
        el = ((r, "S", k) in w) ? 100 * ((w[o[i], "S", k] / w[r, "S", k]) / (w[o[i], "L", k] / w[r, "L", k]) - 1) : "NaN"
        printf "%s %.6g %s %s %s %s\n", T[o[i], k], 100 * (w[o[i], "S", k] / w[o[i], "L", k] - 1),
          ((o[i], "W", k) in w) ? sprintf("%.6g", 100 * (w[o[i], "W", k] / w[o[i], "L", k] - 1)) : "NaN", w[o[i], "L", k] * 1e6, w[o[i], "S", k] * 1e6, el } } }' \
  "$A" > "$D/stokes.dat"
ns=$(grep -c '^"' "$D/stokes.dat")
gnuplot <<EOG
set terminal pngcairo size 1400,560 font ",10"
set output "$DOC/stokes.png"
set multiplot layout 1,2
set logscale xy; set grid; set key top left font ",8"; set format x "10^{%L}"
set xlabel "gamma h0^3 t / eta (um^4)"; set ylabel "width w (um)"
set title "softlevel linear: lubrication (solid) and Stokes (dashed)"
plot for [i=0:$ns-1] "$D/stokes.dat" index i using 1:4 with lines lw 1.5 lc i+1 title columnheader(1), \
     for [i=0:$ns-1] "$D/stokes.dat" index i using 1:5 with lines lw 1.5 dt 2 lc i+1 notitle
unset logscale y
set ylabel "change of w / w_{rigid} from lubrication (%)"
set title "Stokes (lines), lubrication + linear wall shear (points)"
plot for [i=0:$ns-1] "$D/stokes.dat" index i using 1:6 with lines lw 1.5 lc i+1 title columnheader(1), \
     for [i=0:$ns-1] "$D/stokes.dat" index i using 1:3 with points pt 7 ps 0.6 lc i+1 notitle
unset multiplot
EOG

# Fig. 4: (h_d - h_d,rigid)/h0 against tau; experiments and the Fig. 6 family (nonlinear runs)
for s in exp fig6; do
  curves "$D/hd_$s.dat" "\$1 == \"$s\" && \$10 != \"rigid\" && \$11 == \"nonlinear\" && \$32 != \"\"" 18 \
    '($31 - $32) / $6' "$E \", h1 = h2 = \" \$5 * 1e9 \" nm\" (\$14 == \"linear\" ? \", wall shear\" : \"\") (\$1 == \"fig6\" ? sprintf(\", eta %g\", \$8) : \"\")"
done
nh=$(grep -c '^"' "$D/hd_exp.dat"); nf=$(grep -c '^"' "$D/hd_fig6.dat")
gnuplot <<EOG
set terminal pngcairo size 1400,560 font ",10"
set output "$DOC/fig4_hd.png"
set multiplot layout 1,2
set logscale x; set grid; set key top right font ",8"; set format x "10^{%L}"
set xlabel "tau = E t / eta"; set ylabel "(h_d - h_{d,rigid}) / h0"
set title "experiments' sets (s0 = 1.5 um), h at the paper's fixed dip position"
plot for [i=0:$nh-1] "$D/hd_exp.dat" index i using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 title columnheader(1), 0 lc rgb "black" notitle
set title "Fig. 6 family (s0 = 2 um)"
plot for [i=0:$nf-1] "$D/hd_fig6.dat" index i using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 title columnheader(1), 0 lc rgb "black" notitle
unset multiplot
EOG

# The experiments: w against T with the 1/6 and 1/4 guides, and the local exponent
curves "$D/mw.dat" '$1 == "exp" && $11 == "nonlinear" && $14 == "off"' 17 '$19 * 1e6' "$E \", h1 = h2 = \" \$5 * 1e9 \" nm\""
curves "$D/me.dat" '$1 == "exp"' 17 '$20' \
  "$E \", \" \$5 * 1e9 \" nm\" (\$11 == \"linear\" ? \", linearised\" : \"\") (\$14 == \"linear\" ? \", wall shear\" : \"\")"
read -r MT MW < <(awk -F, '$2 == "exp_h200_rig" && $17 >= 5 && !d { print $17, $19 * 1e6; d = 1 }' "$A")
nm=$(grep -c '^"' "$D/mw.dat"); ne=$(grep -c '^"' "$D/me.dat")
gnuplot <<EOG
set terminal pngcairo size 1400,560 font ",10"
set output "$DOC/master.png"
set multiplot layout 1,2
set logscale xy; set grid; set key top left font ",8"; set format x "10^{%L}"
set xlabel "gamma h0^3 t / eta (um^4)"; set ylabel "width w (um)"
set title "experiments' sets, softlevel run (nonlinear)"
plot for [i=0:$nm-1] "$D/mw.dat" index i using 1:2 with lines lw 1.5 title columnheader(1), \
     $MW * (x / $MT) ** (1.0 / 6) with lines dt 2 lc rgb "black" lw 2 title "slope 1/6 (the experiments)", \
     $MW * (x / $MT) ** 0.25 with lines dt 3 lc rgb "gray40" lw 2 title "slope 1/4"
unset logscale y
set ylabel "local exponent d ln w / d ln t"; set yrange [0:0.3]
set title "local exponent (dashed: 1/6 and 1/4)"; set key bottom right font ",7"
plot for [i=0:$ne-1] "$D/me.dat" index i using 1:2 with lines lw 1.2 title columnheader(1), \
     1.0 / 6 dt 2 lc rgb "black" lw 2 notitle, 0.25 dt 3 lc rgb "black" lw 2 notitle
unset multiplot
EOG

# The nonlinear study: effects against h2/h0 at t = 100 s (k = 9) and 1e4 s (k = 17), and the
# local exponents at h2/h0 = 2/3
N=$WORK/nl.csv
for k in 9 17; do
  awk -F, -v k="$k" 'NR == 1 { next } $3 == k { key = $2 SUBSEP $7; if (!(key in s)) { s[key] = 1; o[++n] = key }
      d[key] = d[key] sprintf("%s %s %s %s %s %s\n", $1, $8, $9, $10, $13, $11 - $12) }
    END { for (i = 1; i <= n; i++) { split(o[i], q, SUBSEP); if (i > 1) printf "\n\n"
        printf "\"%s, %s\"\n%s", (q[1] == "rigid") ? "rigid" : sprintf("%g kPa", q[1] / 1e3),
          (q[2] == "NL") ? "mobility" : (q[2] == "LN") ? "drag" : "both", d[o[i]] } }' "$N" > "$D/nl_k$k.dat"
done
curves "$D/nl_ex.dat" '$1 == "nl" && $5 == 1.2e-07' 17 '$20' \
  "$E \", mobility \" \$11 \", drag \" (\$10 == \"rigid\" ? \"-\" : \$12)"
nk=$(grep -c '^"' "$D/nl_k9.dat"); nx=$(grep -c '^"' "$D/nl_ex.dat")
gnuplot <<EOG
set terminal pngcairo size 1400,1100 font ",10"
set output "$DOC/nonlinear.png"
set multiplot layout 2,2
set grid; set key top left font ",7"; set logscale x
set xlabel "h2 / h0"
set ylabel "w / w_{linearised} - 1"; set title "width: nonlinear mobility, drag, both (t = 100 s: lines; 1e4 s: points)"
plot for [i=0:$nk-1] "$D/nl_k9.dat" index i using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 lc i+1 title columnheader(1), \
     for [i=0:$nk-1] "$D/nl_k17.dat" index i using 1:2 with points pt 6 ps 1 lc i+1 notitle
set ylabel "change of (bump - dip) / h2"; set title "asymmetry of the liquid thickness (t = 100 s: lines; 1e4 s: points)"
plot for [i=0:$nk-1] "$D/nl_k9.dat" index i using 1:6 with linespoints pt 7 ps 0.6 lw 1.5 lc i+1 title columnheader(1), \
     for [i=0:$nk-1] "$D/nl_k17.dat" index i using 1:6 with points pt 6 ps 1 lc i+1 notitle
set ylabel "max|delta| / linearised - 1"; set title "largest solid displacement (t = 100 s: lines; 1e4 s: points)"
plot for [i=0:$nk-1] "$D/nl_k9.dat" index i using 1:5 with linespoints pt 7 ps 0.6 lw 1.5 lc i+1 title columnheader(1), \
     for [i=0:$nk-1] "$D/nl_k17.dat" index i using 1:5 with points pt 6 ps 1 lc i+1 notitle
set xlabel "gamma h0^3 t / eta (um^4)"; set format x "10^{%L}"
set ylabel "local exponent"; set yrange [0:0.3]; set title "h1 = h2 (h2/h0 = 2/3): local exponent (dashed: 1/6, 1/4)"
set key bottom right
plot for [i=0:$nx-1] "$D/nl_ex.dat" index i using 1:2 with lines lw 1.2 title columnheader(1), \
     1.0 / 6 dt 2 lc rgb "black" lw 2 notitle, 0.25 dt 3 lc rgb "black" lw 2 notitle
unset multiplot
EOG
echo "plots: $(ls "$DOC"/*.png | tr '\n' ' ')" >&2
