#!/usr/bin/env bash
# assumptions.sh - sec. 12 of docs/paper.md (issue 18 sec. 5): each assumption of the paper relaxed
# on its own, its size against time on Fig. 5 and the experiments' six sets, and Fig. 4's quantity
# from the Stokes-elastic solution with and without the layer's response time.
#
#   bash docs/paper/assumptions.sh run SOFTLEVEL WORK    the runs, their rows and the figures
#   bash docs/paper/assumptions.sh write WORK            the section (markdown, on stdout)
#
# gen.sh calls `run` after its own runs and figures (it reads the family's sweep files,
# WORK/sweeps/fig5.sweep, exp_h200.sweep and exp_h395.sweep, so the cases are the page's), and
# write.sh calls `write`. With PAPER_REUSE set and WORK/assume/pairs.csv present, `run` only redraws.
# Per case (the deck of the sweep, each combination of its one multi-valued key, the rest as
# --set), output times the family's, 8 a decade; the pairs (relaxed against the paper's model):
#   response time    softlevel linear, liquid = stokes: response = viscous (undeformed start)
#                    against instantaneous
#   compressibility  softlevel linear, lubrication, drag = off on both: poisson = 0.45 against 0.5
#                    at the same mu (E/3 for the experiments)
#   full curvature   softlevel run: curvature = full against small_slope
#   Stokes           softlevel linear: liquid = stokes against lubrication (both instantaneous)
#   wall shear       softlevel run: wall_shear = linear against off
# the two run pairs on the family's grid and again on twice its cells (their grid check); and, for the
# experiments, softlevel linear with liquid = stokes, instantaneous, viscous and rigid, from F4_EARLY
# times earlier (gamma h0^3 t/eta = 1e-6 um^4) to the family's last output, 6 a decade (Fig. 4's
# quantity; the softest set again on 4 times the cells). rows.awk turns each run into rows
# (WORK/assume/rows/), pair.awk each pair into WORK/assume/pairs.csv; the profiles are then removed.
set -euo pipefail
MODE=$1
DOC=docs/paper
if [ "$MODE" = run ]; then SL=$2 WORK=$3; else WORK=$2; fi
W=$WORK/assume
R=$W/rows
ASSUME=(response compress curvature stokes wall)
F4_EARLY=1e4   # Fig. 4's runs start this many times before the family's first output (small tau)
# the legend's words for each assumption (the figure and the tables)
label() {
  case $1 in
    response) echo "response time (viscous layer)" ;;
    compress) echo "compressible (ν = 0.45)" ;;
    curvature) echo "full curvature" ;;
    stokes) echo "Stokes liquid" ;;
    wall) echo "wall shear (linear)" ;;
  esac
}

# ------------------------------------------------------------------------------------- runs
runs() {
  rm -rf "$W"
  mkdir -p "$W/runs" "$R"
  local s deck line key val axis vals sets c mu first last n j
  : > "$W/cases.tsv"
  # cases: fig5 (one), exp_h200 and exp_h395 (one a modulus)
  for s in fig5 exp_h200 exp_h395; do
    deck=$(sed -n 's/^base *= *//p' "$WORK/sweeps/$s.sweep")
    sets=() axis="" vals=""
    while IFS= read -r line; do
      key=$(sed 's/ *=.*//' <<< "$line") val=$(sed 's/^[^=]*= *//' <<< "$line")
      case $key in base | name | "" | "["* | "#"*) continue ;; esac
      if [[ $val == *,* ]]; then
        [ -z "$axis" ] || { echo "assumptions.sh: $s.sweep: more than one multi-valued key" >&2; exit 1; }
        axis=$key vals=$val
      else sets+=("--set" "$key=$val"); fi
    done < "$WORK/sweeps/$s.sweep"
    if [ -z "$axis" ]; then printf '%s\t%s\t%s\n' "$s" "$deck" "$(printf '%s\x1f' "${sets[@]}")" >> "$W/cases.tsv"
    else
      j=0
      IFS=, read -ra V <<< "$vals"
      for val in "${V[@]}"; do
        j=$((j + 1))
        printf '%s\t%s\t%s\n' "${s}_$j" "$deck" "$(printf '%s\x1f' "${sets[@]}" --set "$axis=${val# }")" >> "$W/cases.tsv"
      done
    fi
  done
  # the job list: NAME<TAB>command line (a shell word list, quoted)
  : > "$W/jobs"
  : > "$W/meta.tsv"
  while IFS=$'\t' read -r c deck setstr; do
    IFS=$'\x1f' read -ra S <<< "$setstr"
    # the case's SI values from `softlevel check`: mu, h1, h2, s0, first and last output
    "$SL" check "$deck" "${S[@]}" --no-effects > "$W/$c.check" 2> /dev/null
    read -r mu h1 h2 s0 first last < <(awk '
      /^\[/ { sec = $1 } $1 == "mu" { mu = $3 } $1 == "h1" { h1 = $3 } $1 == "h2" { h2 = $3 } $1 == "s0" { s0 = $3 }
      $1 == "outputs" { on = 1; sub(/^ *outputs *= */, ""); } on && (/^\[/ || /^  [a-z_]+ *=/ && !/outputs/) { on = 0 }
      on { gsub(/ s/, ""); gsub(/ /, ""); o = o $0 }
      END { n = split(o, t, ","); if (t[n] == "") n--; print mu, h1, h2, s0, t[1], t[n] }' "$W/$c.check")
    n=$(awk -v a="$first" -v b="$last" 'BEGIN { printf "%d", 1 + 8 * log(b / a) / log(10) + 0.5 }')
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$c" "$mu" "$h1" "$h2" "$s0" "${c%%_*}" "$deck" >> "$W/meta.tsv"
    # the case's keys without its times (set here) and, for a rigid run, without its layer's keys
    keep() { local j; K=(); for ((j = 0; j < ${#S[@]}; j += 2)); do [[ ${S[j + 1]} =~ $1 ]] || K+=("${S[j]}" "${S[j + 1]}"); done; }
    keep '^time[.]'; SK=("${K[@]}")
    keep '^(time|substrate)[.]'; SR=("${K[@]}")
    TF=(--set "time.first=$first s" --set "time.last=$last s" --set "time.count=$n")
    job() { local name=$1 cmd=$2; shift 2; printf '%s\t%s' "$c.$name" "$cmd"; printf ' %q' "${base[@]}" "$@"; printf ' -o %q --force -q\n' "$W/runs/$c.$name"; }
    {
      base=("$deck" "${SK[@]}" "${TF[@]}")
      job ls_v linear --set model.liquid=stokes --set substrate.response=viscous
      job ls_i linear --set model.liquid=stokes
      job ll_i linear
      job ll_d5 linear --set model.drag=off
      job r_b run
      job r_c run --set model.curvature=full
      job r_w run --set model.wall_shear=linear
      cells2=$(awk '$1 == "cells" { print 2 * $3 }' "$W/$c.check")   # the run pairs' grid check
      job c2x_b run --set "grid.cells=$cells2"
      job c2x_c run --set "grid.cells=$cells2" --set model.curvature=full
      job c2x_w run --set "grid.cells=$cells2" --set model.wall_shear=linear
      base=("$deck" "${SR[@]}" "${TF[@]}")   # mu in place of the case's E (the deck's is dropped)
      job ll_d45 linear --set model.drag=off --set "substrate.mu=$mu Pa" --set substrate.poisson=0.45
      if [ "${c%%_*}" = exp ]; then
        # Fig. 4: from F4_EARLY times earlier, 6 a decade
        T4=(--set "time.first=$(awk -v a="$first" -v e="$F4_EARLY" 'BEGIN { printf "%.9g", a / e }') s" --set "time.last=$last s"
          --set "time.count=$(awk -v a="$first" -v b="$last" -v e="$F4_EARLY" 'BEGIN { printf "%d", 1 + 6 * log(e * b / a) / log(10) + 0.5 }')")
        cells=$(awk '$1 == "cells" { print 4 * $3 }' "$W/$c.check")
        base=("$deck" "${SK[@]}" "${T4[@]}" --set model.liquid=stokes)
        job f4_i linear
        job f4_v linear --set substrate.response=viscous
        [ "$c" != exp_h200_3 ] || {   # the softest set on 4 times the cells: Fig. 4's grid check
          job f4x_i linear --set "grid.cells=$cells"
          job f4x_v linear --set "grid.cells=$cells" --set substrate.response=viscous; }
        base=("$deck" "${SR[@]}" "${T4[@]}" --set model.liquid=stokes --set substrate.type=rigid)
        job f4_r linear
        [ "$c" != exp_h200_3 ] || job f4x_r linear --set "grid.cells=$cells"
      fi
    } >> "$W/jobs"
  done < "$W/cases.tsv"
  T0=$(date +%s.%N)
  cut -f2- "$W/jobs" | sed "s|^|\"$SL\" |; s|\$| 2>> \"$W/runs.log\"|" | parallel --jobs 2 --halt now,fail=1 ||
    { echo "assumptions.sh: a run failed, see $W/runs.log" >&2; exit 1; }
  # rows: every run (Fig. 4's with their rigid companion), then the profiles are not needed
  for d in "$W"/runs/*/; do
    n=$(basename "$d")
    rig=-
    case $n in *.f4_i | *.f4_v) rig=$W/runs/${n%.*}.f4_r ;; *.f4x_i | *.f4x_v) rig=$W/runs/${n%.*}.f4x_r ;; esac
    printf '%s\t%s\t%s\n' "$d" "$rig" "$n"
  done | parallel --jobs 2 --colsep '\t' --halt now,fail=1 \
    "awk -v dir={1} -v rig={2} -v set=assume -v variant={3} -v run={3} -f $DOC/rows.awk {1}/deck.ini > $R/{3}.csv"
  rm -f "$W"/runs/*/profiles.csv
  # pairs
  {
    while IFS=$'\t' read -r c _; do
      for p in "response ls_v ls_i" "compress ll_d45 ll_d5" "curvature r_c r_b" "stokes ls_i ll_i" "wall r_w r_b" \
        "curvature_2x c2x_c c2x_b" "wall_2x c2x_w c2x_b"; do
        read -r what a b <<< "$p"
        awk -F, -v name="$c" -v what="$what" -f "$DOC/valid.awk" -f "$DOC/pair.awk" "$R/$c.$a.csv" "$R/$c.$b.csv"
      done
    done < "$W/cases.tsv"
  } > "$W/pairs.csv"
  awk -v a="$T0" -v b="$(date +%s.%N)" -v n="$(wc -l < "$W/jobs")" 'BEGIN { printf "%d %.0f\n", n, b - a }' > "$W/runs_s"
}

# the case's title from meta.tsv: Fig. 5 with mu, the experiments with E = 3 mu
TITLE='function kpa(p) { return (p >= 1e6) ? sprintf("%.3g MPa", p / 1e6) : sprintf("%.3g kPa", p / 1e3) }
function title(c) { return (fam[c] == "fig5") ? sprintf("Fig. 5: μ = %s, %g nm", kpa(mu[c]), h1[c] * 1e9) : sprintf("E = %s, %g nm", kpa(3 * mu[c]), h1[c] * 1e9) }
FILENAME ~ /meta.tsv$/ { split($0, m, "\t"); c = m[1]; mu[c] = m[2]; h1[c] = m[3]; h2[c] = m[4]; s0[c] = m[5]; fam[c] = m[6]; order[++nc] = c; next }
'

# ------------------------------------------------------------------------------------ figures
plots() {
  local P=$W/plot c q i a f
  mkdir -p "$P"
  # one file per case and quantity (dw: column 6, ddip: 7), a gnuplot index per assumption, in %
  while IFS=$'\t' read -r c _; do
    for q in 6 7; do
      for a in "${ASSUME[@]}"; do
        printf '"%s"\n' "$(label "$a")"
        awk -F, -v c="$c" -v a="$a" -v q="$q" '$1 == c && $2 == a { y = $q; y = (y == "" || y == 0) ? "NaN" : sprintf("%.6g", 100 * (y < 0 ? -y : y)); print $4, y }' "$W/pairs.csv"
        printf '\n\n'
      done > "$P/$c.$q.dat"
    done
  done < "$W/cases.tsv"
  # panel titles
  awk -F'\t' "$TITLE"'END { for (i = 1; i <= nc; i++) print order[i] "\t" title(order[i]) }' "$W/meta.tsv" > "$P/titles.tsv"
  local ST=('lc rgb "#e08a00" dt 1' 'lc rgb "#7a3fb0" dt 2' 'lc rgb "#2a9d3a" dt 4' 'lc rgb "#1f5fbf" dt 1' 'lc rgb "#c8302c" dt 5')
  panel() {   # panel CASE Q YLABEL
    local t i cl=""
    t=$(awk -F'\t' -v c="$1" '$1 == c { print $2 }' "$P/titles.tsv")
    for i in 0 1 2 3 4; do cl="$cl${cl:+, }\"$P/$1.$2.dat\" index $i using 1:2 with lines lw 2 ${ST[$i]} notitle"; done
    local xr="[0.005:2e4]"
    [ "$1" != fig5 ] || xr="[3e-5:20]"
    printf 'set title "%s"; set ylabel "%s"; plot %s %s\n' "$t" "$3" "$xr" "$cl"
  }
  local YW="|w/w_{paper} − 1| (%)" YD="|dip − dip_{paper}| / h_2 (%)"
  {
    cat <<EOF
set terminal pngcairo size 1800,1560 font ",11"
set output "$DOC/assumptions.png"
set multiplot layout 4,4 title "Each assumption relaxed alone: its effect on the width w and on the thickness dip (sharp step; the experiments' sets are reconstructions)"
set grid; set logscale xy; set format x "10^{%L}"; set format y "10^{%L}"; set mxtics 10
set xlabel "γ h_0^3 t / η (µm^4)"; set yrange [1e-6:300]
EOF
    panel fig5 6 "$YW"
    for i in 1 2 3; do panel "exp_h200_$i" 6 "$YW"; done
    panel fig5 7 "$YD"
    for i in 1 2 3; do panel "exp_h200_$i" 7 "$YD"; done
    # the legend's slot
    printf 'unset title; unset xlabel; unset ylabel; unset border; unset tics; unset grid; unset logscale; set key center center vertical reverse Left spacing 1.8 box width 2\n'
    printf 'plot [0:1] [1:2]'
    for i in 0 1 2 3 4; do printf '%s NaN with lines lw 2 %s title "%s"' "$([ $i = 0 ] || echo ,)" "${ST[$i]}" "$(label "${ASSUME[$i]}")"; done
    printf '\nset border; set tics; set grid; set logscale xy; set xlabel "γ h_0^3 t / η (µm^4)"; unset key\n'
    for i in 1 2 3; do panel "exp_h395_$i" 6 "$YW"; done
    printf 'unset border; unset tics; unset grid; unset logscale; unset xlabel; unset ylabel; unset title\n'
    printf 'set label 1 "rows 1-2: Fig. 5 and the 200 nm films;\\nrows 3-4: the 395 nm films.\\nA gap: a width under 4 cells\\nor no thickness dip." at graph 0.05, graph 0.6\n'
    printf 'plot [0:1] [1:2] NaN notitle\nunset label 1; set border; set tics; set grid; set logscale xy; set xlabel "γ h_0^3 t / η (µm^4)"\n'
    for i in 1 2 3; do panel "exp_h395_$i" 7 "$YD"; done
    echo "unset multiplot"
  } > "$P/assumptions.gp"
  gnuplot "$P/assumptions.gp"

  # Fig. 4 from the Stokes-elastic solution: |h_d - h_d,rig|/h0 (%) against tau, rescaled x_d
  for f in i v; do
    while IFS=$'\t' read -r c _; do
      [ "${c%%_*}" = exp ] || continue
      printf '"%s"\n' "$(awk -F'\t' -v c="$c" '$1 == c { print $2 }' "$P/titles.tsv")"
      awk -F, '$31 != "" && $32 != "" { y = ($31 - $32) / $6; y = (y < 0) ? -y : y; print $18, (y == 0) ? "NaN" : 100 * y }' "$R/$c.f4_$f.csv"
      printf '\n\n'
    done < "$W/cases.tsv" > "$P/fig4_$f.dat"
  done
  fcl() {   # the six curves of Fig. 4's FILE: colour the modulus, dash the film
    local cl="" i t c d
    for i in 0 1 2 3 4 5; do
      t=$(grep '^"' "$1" | sed -n "$((i + 1))p")
      case $t in *"1.7 MPa"*) c='#c8302c' ;; *"600 kPa"*) c='#2a9d3a' ;; *) c='#1f5fbf' ;; esac
      case $t in *"395 nm"*) d=2 ;; *) d=1 ;; esac
      cl="$cl, \"$1\" index $i using 1:2 with lines lw 2 lc rgb \"$c\" dt $d title columnheader(1)"
    done
    printf '%s' "$cl"
  }
  cat > "$P/fig4_stokes.gp" <<EOF
set terminal pngcairo size 1500,600 font ",11"
set output "$DOC/fig4_stokes.png"
set multiplot layout 1,2 title "Fig. 4's quantity from the Stokes–elastic solution (softlevel linear; rescaled x_d; the six reconstructed sets)"
set grid; set logscale xy; set format x "10^{%L}"; set format y "10^{%L}"; set mxtics 10
set xlabel "τ = E t / η"; set ylabel "|h_d − h_{d,rig}| / h_0 (%)"
set key top right spacing 1.1; set yrange [1e-4:3e3]
set title "(a) instantaneous layer (the paper's Stokes–elastic model)"
set object 1 rectangle from graph 0, graph 0 to first 1, graph 1 fillcolor rgb "#ececec" fillstyle solid noborder behind
set label 1 "τ < 1: the instantaneous\nlayer does not hold" at first 2e-6, first 4e-4
plot [1e-6:1e8] (x < 1e3 ? 20 : NaN) with lines lw 1.5 lc rgb "#888888" dt 2 title "20 % (measured at small τ)", (x < 1e3 ? 1 : NaN) with lines lw 1.5 lc rgb "#888888" dt 4 title "1 % (the AFM's resolution)"$(fcl "$P/fig4_i.dat")
set title "(b) viscous layer, T = η/μ kept (undeformed start)"
unset key; unset object 1; unset label 1
plot [1e-6:1e8] (x < 1e3 ? 20 : NaN) with lines lw 1.5 lc rgb "#888888" dt 2 notitle, (x < 1e3 ? 1 : NaN) with lines lw 1.5 lc rgb "#888888" dt 4 notitle$(fcl "$P/fig4_v.dat")
unset multiplot
EOF
  gnuplot "$P/fig4_stokes.gp"
}

if [ "$MODE" = run ]; then
  if [ -z "${PAPER_REUSE:-}" ] || [ ! -s "$W/pairs.csv" ]; then runs; fi
  plots
  exit 0
fi

# ------------------------------------------------------------------------------------ the text
P=$W/pairs.csv M=$W/meta.tsv
read -r NJOBS RUNS_S < "$W/runs_s"
LBL=$(for a in "${ASSUME[@]}"; do printf '%s\t%s\n' "$a" "$(label "$a")"; done)
# per case and assumption: the largest |dw| and |ddip| over the resolved outputs (and T there),
# and both at the last output
TABLE=$(printf '%s\n' "$LBL" | awk -F'\t' "$TITLE"'
  FILENAME == "-" { L[$1] = $2; next }
  { split($0, f, ","); c = f[1]; a = f[2]; if (a ~ /_2x/) next; k = c SUBSEP a
    if (f[6] != "") { x = f[6] < 0 ? -f[6] : f[6]; if (x > mw[k]) { mw[k] = x; tw[k] = f[4] } }
    if (f[7] != "") { x = f[7] < 0 ? -f[7] : f[7]; if (x > md[k]) { md[k] = x; td[k] = f[4] } }
    lw[k] = f[6]; ld[k] = f[7]; lt[k] = f[4] }
  function g(x) { return (x == "") ? "-" : sprintf("%+.2g", 100 * x) }
  END { split("response compress curvature stokes wall", A, " ")
    for (i = 1; i <= nc; i++) for (j = 1; j <= 5; j++) { c = order[i]; k = c SUBSEP A[j]
      printf "| %s | %s | %.2g at %.2g | %.2g at %.2g | %s | %s |\n", (j == 1) ? title(c) : "", L[A[j]], 100 * mw[k], tw[k], 100 * md[k], td[k], g(lw[k]), g(ld[k]) } }' "$M" - "$P")
# per case: the largest assumption on w over all outputs, the largest but the Stokes correction,
# and the largest at T >= 1 um^4
RANK=$(printf '%s\n' "$LBL" | awk -F'\t' "$TITLE"'
  FILENAME == "-" { L[$1] = $2; next }
  { split($0, f, ","); if (f[2] ~ /_2x/ || f[6] == "") next; c = f[1]; x = f[6] < 0 ? -f[6] : f[6]
    if (x > m[c]) { m[c] = x; ma[c] = f[2] }; if (f[4] >= 1 && x > m1[c]) { m1[c] = x; m1a[c] = f[2] }
    if (f[2] != "stokes" && x > n[c]) { n[c] = x; na[c] = f[2] } }
  END { for (i = 1; i <= nc; i++) { c = order[i]
      printf "- %s: %s (%.2g %%); then %s (%.2g %%); from 1 um^4 on, %s (%.2g %%)\n", title(c), L[ma[c]], 100 * m[c], L[na[c]], 100 * n[c], L[m1a[c]], 100 * m1[c] } }' "$M" - "$P")
# how often the Stokes correction is the largest (all outputs; from 1 um^4 on), and where the
# response time comes next
read -r NST NST1 < <(printf '%s\n' "$RANK" | awk -v s="$(label stokes)" '{ i = index($0, ": " s " ("); if (i > 0 && i < index($0, "then")) a++; if (index($0, "on, " s " (")) b++ } END { printf "%d %d\n", a, b }')
RESP2=$(printf '%s\n' "$RANK" | awk -v r="$(label response)" 'index($0, "then " r " (") { t = $0; sub(/^- /, "", t); sub(/:.*/, "", t); o = o (o == "" ? "" : "; ") t } END { print (o == "" ? "none" : o) }')
# the compressibility's effect on the 200 and the 395 nm films of the same modulus (same T outputs)
SAMEH=$(awk -F, '$2 == "compress" && $1 ~ /^exp_h/ { split($1, p, "_"); k = p[3] SUBSEP $3; if (p[2] == "h200") a[k] = $6; else b[k] = $6 }
  END { for (k in a) if ((k in b) && a[k] != "" && b[k] != "") { x = a[k] - b[k]; x = x < 0 ? -x : x; if (x > m) m = x; n++ }
    printf "%.2g %% of w over %d outputs", 100 * m, n }' "$P")
# the run pairs' grid check: the family's grid against twice its cells, at the outputs resolved on both
GRID=$(awk -F, '{ k = $1 SUBSEP $2 SUBSEP $3 }
  $2 == "curvature" || $2 == "wall" { w[k] = $6; d[k] = $7 }
  $2 ~ /_2x$/ { a = $2; sub(/_2x/, "", a); j = $1 SUBSEP a SUBSEP $3
    if ($6 != "" && w[j] != "") { x = $6 - w[j]; x = x < 0 ? -x : x; if (x > ew[a]) ew[a] = x }
    if ($7 != "" && d[j] != "") { x = $7 - d[j]; x = x < 0 ? -x : x; if (x > ed[a]) ed[a] = x } }
  END { printf "%.2g %% of w and %.2g %% of h2 (full curvature), %.2g %% of w and %.2g %% of h2 (wall shear)", 100 * ew["curvature"], 100 * ed["curvature"], 100 * ew["wall"], 100 * ed["wall"] }' "$P")
# from which gamma h0^3 t/eta the family's grid resolves the width of the run pairs: Fig. 5, the experiments
read -r G5 GX < <(awk -F, '($2 == "curvature" || $2 == "wall") && $6 != "" { f = ($1 == "fig5") ? 1 : 2; if (!(f in m) || $4 < m[f]) m[f] = $4 } END { printf "%.2g %.2g\n", m[1], m[2] }' "$P")
# Fig. 4 from the Stokes-elastic solution: per set and model, the largest |h_d - h_d,rig|/h0
# (rescaled x_d; and fixed in x), its tau, the signed range, the tau of the outputs
F4=$(awk -F'\t' "$TITLE"'END { for (i = 1; i <= nc; i++) if (fam[order[i]] == "exp") print order[i] "\t" title(order[i]) }' "$M" |
  while IFS=$'\t' read -r c t; do
    for f in i v; do
      awk -F, -v t="$t" -v f="$f" 'function a(x) { return x < 0 ? -x : x }
        $31 != "" && $32 != "" { y = ($31 - $32) / $6; if (n++ == 0) t0 = $18; if (a(y) > m) { m = a(y); tm = $18 }
          if (n == 1 || y < lo) lo = y; if (n == 1 || y > hi) hi = y; t1 = $18
          if ($34 != "" && $35 != "") { z = a(($34 - $35) / $6); if (z > mx) mx = z } }
        END { printf "%s\t%s\t%.3g\t%.2g%s\t%+.3g\t%+.3g\t%.3g\t%.2g\t%.2g\n", t, f, 100 * m, tm, (tm == t0) ? ", first" : "", 100 * lo, 100 * hi, 100 * mx, t0, t1 }' "$R/$c.f4_$f.csv"
    done
  done)
F4TAB=$(printf '%s\n' "$F4" | awk -F'\t' '{ k = $1; if ($2 == "i") { I[k] = $0; o[++n] = k } else V[k] = $0 }
  END { for (j = 1; j <= n; j++) { k = o[j]; split(I[k], a, "\t"); split(V[k], b, "\t")
      printf "| %s | %s to %s | %s (τ = %s) | %s (τ = %s) | %s to %s | %s to %s | %s / %s |\n", k, a[8], a[9], a[3], a[4], b[3], b[4], a[5], a[6], b[5], b[6], a[7], b[7] } }')
IFS=$'\t' read -r F4I F4IW F4V F4VW < <(printf '%s\n' "$F4" | awk -F'\t' '{ if ($2 == "i" && $3 + 0 > i) { i = $3 + 0; iw = $1 ", τ = " $4 }; if ($2 == "v" && $3 + 0 > v) { v = $3 + 0; vw = $1 ", τ = " $4 } }
  END { printf "%.3g\t%s\t%.3g\t%s\n", i, iw, v, vw }')
# the instantaneous layer where it holds (tau >= 1, valid.awk's quasi-static layer not failing)
IFS=$'\t' read -r F4I1 F4I1W < <(for f in "$R"/*.f4_i.csv; do cat "$f"; done | awk -F, "$TITLE$(cat "$DOC/valid.awk")"'
  $31 != "" && $32 != "" && vgrade($18 + 0, 1, 10) < 2 { y = ($31 - $32) / $6; y = y < 0 ? -y : y
    if (y > ym) { ym = y; yw = sprintf("E = %s, %g nm, τ = %.2g", kpa(3 * $7), $4 * 1e9, $18) } }
  END { printf "%.3g\t%s\n", 100 * ym, yw }' "$M" -)
# how many sets have their largest value at the first output (still rising as tau falls)
read -r NFI NFV < <(printf '%s\n' "$F4" | awk -F'\t' '$4 ~ /first/ { n[$2]++ } END { printf "%d %d\n", n["i"], n["v"] }')
ANSWER=$(awk -v i="$F4I1" -v v="$F4V" 'BEGIN { m = (i > v) ? i : v
  if (m >= 20) print "**Yes**: the largest value where the model holds reaches 20 %"
  else printf "**No**: where each model holds, neither reaches 20 %%; the larger is %.2g times the measured 20 %%", m / 20 }')
read -r T4A T4B < <(cat "$R"/*.f4_i.csv | awk -F, 'NR == 1 || $17 < a { a = $17 } NR == 1 || $17 > b { b = $17 } END { printf "%.3g %.3g\n", a, b }')
# the grid check of Fig. 4 (the softest 200 nm set on 4 times the cells)
F4GRID=$(for f in i v; do paste -d, "$R/exp_h200_3.f4_$f.csv" "$R/exp_h200_3.f4x_$f.csv" | awk -F, -v f="$f" '
  { n = NF / 2; if ($31 == "" || $32 == "" || $(n + 31) == "" || $(n + 32) == "" || $16 != $(n + 16)) next
    x = ($31 - $32) / $6 - ($(n + 31) - $(n + 32)) / $(n + 6); x = x < 0 ? -x : x; if (x > m) m = x }
  END { printf "%s%.2g %% of h0 (%s)", (f == "v") ? ", " : "", 100 * m, (f == "i") ? "instantaneous" : "viscous" }'; done)
# sec. 8's value from the lubrication runs (all.csv), for comparison
LUB=$(awk -F, '$1 == "exp" && $10 != "rigid" && $11 == "nonlinear" && $14 == "off" && $32 != "" { x = ($31 - $32) / $6; x = x < 0 ? -x : x; if (x > m) m = x } END { printf "%.3g", 100 * m }' "$WORK/all.csv" 2> /dev/null || echo "-")

cat <<EOF

## 12. The paper's other assumptions, each relaxed alone

![each assumption's effect on w and on the dip](paper/assumptions.png)

\`docs/paper/assumptions.sh\` (called by \`make paper\`): for Fig. 5 and the experiments' six sets
(the sweeps of sec. 5 and sec. 8, outputs 8 a decade over the same gamma h0^3 t/eta), each
assumption of the paper relaxed on its own, against the paper's model in the same solver:

- **response time**: \`softlevel linear\`, \`liquid = stokes\`, \`[substrate] response = viscous\`
  (T = eta/mu kept, docs/model.md §14; the layer undeformed at t = 0) against \`instantaneous\`;
- **compressibility**: \`softlevel linear\` (lubrication, \`drag = off\` on both, which
  \`poisson < 0.5\` requires), \`poisson = 0.45\` against 0.5 at the same mu (E/3 for the experiments);
- **full curvature**: \`softlevel run\`, \`curvature = full\` against \`small_slope\`;
- **the Stokes correction**: \`softlevel linear\`, \`liquid = stokes\` against \`lubrication\`;
- **the wall shear**: \`softlevel run\`, \`wall_shear = linear\` against \`off\`.

Effect on the width: w/w_paper - 1; on the dip: (dip - dip_paper)/h2, dip = h1 - the liquid
thickness's minimum next to the step (as in secs. 5 and 8). \`docs/paper/pair.awk\` computes both
output by output and leaves a gap where either run's width is under 4 cells (the Stokes widths at the
earliest outputs are a few nm: the deep-liquid step relaxes more slowly than lubrication's) or a run
has no thickness dip. The figure plots the magnitudes; the table gives the largest (over the resolved
outputs; at gamma h0^3 t/eta in um^4) and the signed value at the last output (positive: the relaxed
model's width or dip is larger). $NJOBS runs (with Fig. 4's below), and their rows, in $RUNS_S s on
both cores.

**Accuracy.** The linear pairs are the linear Fourier solutions (exact at each point of the deck's
grid; only the width's interpolation between cells depends on it, and the gap rule keeps that to 4
cells and more). The two \`run\` pairs are on the decks' grids (2048 cells on Fig. 5, 4096 on the
experiments) and again on twice the cells: the effects differ between the two grids by at most
$GRID, over the outputs (the decks' grids resolve the width from $G5 um^4 on Fig. 5 and from
$GX um^4 on the experiments, their first outputs). The full curvature from a sharp step depends on
the grid in the first instants (docs/model.md §15): its earliest outputs are the least certain.

| case | assumption | largest \|dw\| (%) at T | largest \|d dip\|/h2 (%) at T | dw (%), last output | d dip/h2 (%), last output |
|---|---|---:|---:|---:|---:|
$TABLE

Largest effect on the width, per case (over all resolved outputs; then the largest but the Stokes
correction; then the largest from gamma h0^3 t/eta = 1 um^4 on):

$RANK

The Stokes correction is the largest on $NST of the $(wc -l < "$M") cases over all outputs, and on
$NST1 from 1 um^4 on: it is lubrication's own error while w is of order h0 (on a rigid film too, sec. 7). Of the
others, the response time comes next on $RESP2. The compressibility's effect is the layer's alone:
with \`drag = off\` the linear lubrication solution depends on h0 only through gamma h0^3 t/eta,
and the 200 and 395 nm films of one modulus differ by $SAMEH.

### Fig. 4 from the Stokes–elastic solution, with and without the response time

![Fig. 4's quantity from the Stokes-elastic solution](paper/fig4_stokes.png)

Fig. 4's quantity (h_d - h_d,rigid)/h0 (definitions: sec. 8; here at the rescaled x_d, with the
fixed-x reading in the last column) from \`softlevel linear\` with \`liquid = stokes\` on the six sets,
the layer instantaneous (the paper's Stokes–elastic model, which assumes tau >> 1) and viscous (from
an undeformed layer), each against the rigid Stokes solution, from gamma h0^3 t/eta = $T4A um^4
($F4_EARLY times earlier than sec. 8, to reach small tau) to $T4B um^4, 6 outputs a decade ("first": the
largest value is at the first output). Grid check: the
softest 200 nm set on 4 times the cells changes the quantity by at most $F4GRID.

| set | tau of the outputs | largest \|..\|/h0 (%), instantaneous | viscous | signed range (%), instantaneous | viscous | largest, fixed x_d (%): instantaneous / viscous |
|---|---|---:|---:|---|---|---|
$F4TAB

Does either approach the measured > 20 % at small tau? $ANSWER. The viscous layer holds at any
tau: at most **$F4V %** of h0 ($F4VW)$(if [ "$NFV" = 0 ]; then echo ", and on every set it falls again at smaller tau, where the layer has not yet left its undeformed start"; else echo "; on $NFV of the six sets the largest value is at the first output, so smaller tau could give more"; fi). The
instantaneous layer holds for tau ≥ 1 (sec. 2): there at most **$F4I1 %** ($F4I1W). Below tau = 1
it gives up to $F4I % ($F4IW)$(if [ "$NFI" -gt 0 ]; then echo ", and on $NFI of the six sets it is still rising at the first output: a layer taking up at once the pressure of the sharp step while the rescaled x_d moves in to the step, which is what the response time removes"; fi). The lubrication runs of sec. 8 give at most
$LUB %.

**How the two figures were checked** (issue 23, sec. 8): both PNGs were opened at full size in an
image viewer after the run and read against the list of sec. 13: the legends name the assumption or
the set (E, film), no path or run id; the five assumptions have five colours and five dash styles,
the six Fig. 4 sets one colour a modulus (as in sec. 8) and a dash a film; one case a panel (5
curves; Fig. 4: 6 curves and 2 guides); moduli printed as 1.7 MPa, 600 kPa, 50 kPa, times as
gamma h0^3 t/eta in µm^4 (tau on Fig. 4, as the paper's); the 20 % and 1 % guides are grey, drawn
under the curves and stopping at tau = 1e3, and Fig. 4's legend sits top right, above every curve
(where every value is under 1 %); tau < 1, where the instantaneous layer does not hold, is shaded in
its panel; unresolved outputs are gaps.
EOF
