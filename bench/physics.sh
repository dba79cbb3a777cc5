# bench/physics.sh - sourced by bench/bench.sh (its helpers: point, pt_prep, points_prepared,
# reset_p, mach, the P_* globals, REFS, CREF_RTOL, QUICK, WP_REPS, WORK, CSV, LOG): the
# physics issue 18 set aside, measured in the same way as the work-precision decks.
#
# Cases (decks generated from inputs/paper_fig5.deck by phys_sedargs):
#   nu03     a compressible layer: [substrate] poisson = 0.3, [model] drag = off (deck_check:
#            the lubrication drag needs an incompressible layer)
#   nu03lin  the same with mobility = linear: its order-4 runs at PHYS_REF_CELLS/8 and /4
#            against nu03linm on the same grid
#   nu03linm nu03lin's `softlevel linear` from the same step given as a profile: the exact
#            finite-domain cosine series (the compressible kernels in closed form, no domain-end
#            difference as the step's quadrature has; the jump on a cell face, so the sampled
#            state is the step's)
#   curvs    [model] curvature = full from [initial] shape = smooth_step, width = PHYS_WIDTH
#            (from the sharp step the full curvature's first instants depend on the grid:
#            docs/model.md §15, and `run` warns)
#   curvrs   the same on a rigid substrate
#   viscq    [model] liquid = stokes, [substrate] response = viscous (undeformed start),
#            `softlevel linear` from the sharp step (the step's quadrature), on +-100 um with
#            the outputs from 100 s (PHYS_VISC_OUTPUTS)
#   viscm    the same from the same step given as a profile: the exact finite-domain cosine
#            series; viscq and viscm are each other's independent check, point by point on
#            the same grid (on +-100 um their difference is the domain's ends, below 1e-13 h2)
#   viscs    the cosine series on +-20 um from the smooth step, the deck's six outputs: its
#            error is the initial profile's sampling on the grid, against itself on
#            PHYS_VISC_REF_CELLS cells
# Sweeps: physref (the converged reference of each run case, REFS at PHYS_REF_CELLS and
# CREF_RTOL, and its checks at 1/2 and 1/4 of the cells and order 2), phys (o2 and o4 at
# PHYS_CELLS x PHYS_RTOLS; the linear cases at their cells), physdef (the generated deck as
# it is: 2048 cells, rtol auto, order 4), physchk (nu03lin and its linear solution).
# The linear rows have rtol "-" (none).
# shellcheck shell=bash disable=SC2034,SC2154 # sets and reads bench.sh's globals (P_*, sedargs, tag)

PHYS_WIDTH="0.5 um"
PHYS_VISC_OUTPUTS="100 s, 1000 s, 1e4 s, 1e5 s"
if [ -n "$QUICK" ]; then
  PHYS_CELLS="256 1024" PHYS_RTOLS="1e-4 1e-7"
  PHYS_REF_CELLS=8192
  PHYS_VISC_CELLS="256 1024" PHYS_VISCS_CELLS="256 512" PHYS_VISC_REF_CELLS=2048
else
  PHYS_CELLS="256 512 1024 2048 4096 8192" PHYS_RTOLS="1e-3 1e-5 1e-7"
  PHYS_REF_CELLS=32768
  PHYS_VISC_CELLS="256 1024 4096" PHYS_VISCS_CELLS="256 512 1024 2048" PHYS_VISC_REF_CELLS=8192
fi
PHYS_RUN_CASES="nu03 curvs curvrs"

# phys_sedargs CASE: sets base_deck's sedargs for the case (on inputs/paper_fig5.deck)
phys_sedargs() {
  local smooth="/^\\[grid\\]/i [initial]\\nshape = smooth_step\\nwidth = $PHYS_WIDTH"
  local rigid=(-e 's/^type[ =].*/type  = rigid/' -e '/^mu[ =]/d' -e '/^E[ =]/d' -e '/^s0[ =]/d')
  local stokes=(-e '/^drag[ =]/a liquid = stokes' -e '/^s0[ =]/a response = viscous')
  local wide=(-e 's/^xmin[ =].*/xmin  = -100 um/' -e 's/^xmax[ =].*/xmax  = 100 um/')
  case $1 in
  nu03) sedargs=(-e '/^s0[ =]/a poisson = 0.3' -e 's/^drag[ =].*/drag     = off/') ;;
  nu03lin) sedargs=(-e '/^s0[ =]/a poisson = 0.3' -e 's/^drag[ =].*/drag     = off/'
    -e 's/^mobility[ =].*/mobility = linear/') ;;
  nu03linm) sedargs=(-e '/^s0[ =]/a poisson = 0.3' -e 's/^drag[ =].*/drag     = off/'
    -e 's/^mobility[ =].*/mobility = linear/'
    -e "/^\\[grid\\]/i [initial]\\nshape = profile\\nfile = $WORK/decks/step_20um.csv") ;;
  curvs) sedargs=(-e '/^drag[ =]/a curvature = full' -e "$smooth") ;;
  curvrs) sedargs=("${rigid[@]}" -e '/^drag[ =]/a curvature = full' -e "$smooth") ;;
  viscq) sedargs=("${stokes[@]}" "${wide[@]}") ;;
  viscm) sedargs=("${stokes[@]}" "${wide[@]}"
    -e "/^\\[grid\\]/i [initial]\\nshape = profile\\nfile = $WORK/decks/step_100um.csv") ;;
  viscs) sedargs=("${stokes[@]}" -e "$smooth") ;;
  esac
}

run_physics() {
  local t0=$EPOCHREALTIME c n rt sch nref id_m dq dm
  echo "bench: the set-aside physics (compressible layer, full curvature, the layer's response time)" |
    tee -a "$LOG"
  mach phys_cells "$PHYS_CELLS"
  mach phys_rtols "$PHYS_RTOLS"
  mach phys_ref_cells "$PHYS_REF_CELLS"
  mach phys_width "$PHYS_WIDTH"
  mach phys_visc_cells "$PHYS_VISC_CELLS"
  mach phys_viscs_cells "$PHYS_VISCS_CELLS"
  mach phys_visc_ref_cells "$PHYS_VISC_REF_CELLS"
  mach phys_visc_outputs "$PHYS_VISC_OUTPUTS"
  # the sharp step of viscq as a profile (thickness, a jump at x = 0 over 2e-20 m)
  printf 'x [m],thickness [nm]\n-1e-4,120\n-1e-20,120\n1e-20,240\n1e-4,240\n' >"$WORK/decks/step_100um.csv"
  printf 'x [m],thickness [nm]\n-2e-5,120\n-1e-20,120\n1e-20,240\n2e-5,240\n' >"$WORK/decks/step_20um.csv"
  declare -gA PHREF
  nref=$PHYS_REF_CELLS
  for c in $PHYS_RUN_CASES; do
    ref_points "$c" physref "$nref"
    PHREF[$c]=$REFDIR
    # the deck as generated (order 4, 2048 cells, rtol auto)
    reset_p
    base_deck "$c" >"$WORK/decks/${c}_gen.deck"
    P_DECK=$WORK/decks/${c}_gen.deck P_EREF=${PHREF[$c]}
    point "$c" def physdef run 0 0 "$WP_REPS"
    P_DECK=""
    for sch in o2 o4; do
      for n in $PHYS_CELLS; do
        for rt in $PHYS_RTOLS; do point "$c" "$sch" phys run "$n" "$rt" "$WP_REPS"; done
      done
    done
  done
  # the compressible kernels against the exact linear solution (linearised deck, same grid)
  for n in $((nref / 8)) $((nref / 4)); do
    reset_p
    P_NOWARM=1
    point nu03linm def physchk linear "$n" - 1
    P_EREF=$PDIR
    point nu03lin "$REFS" physchk run "$n" "$CREF_RTOL" 1
  done
  # the response time: the step's quadrature and the cosine series on the same grid, each
  # the other's reference, timed in turn
  for n in $PHYS_VISC_CELLS; do
    reset_p
    P_OUTS=$PHYS_VISC_OUTPUTS
    dq=$WORK/runs/viscq_def_linear_n${n}_rtol-_few dm=$WORK/runs/viscm_def_linear_n${n}_rtol-_few
    P_EREF=$dm
    pt_prep 0 viscq def phys linear "$n" - "$WP_REPS"
    P_EREF=$dq
    pt_prep 1 viscm def phys linear "$n" - "$WP_REPS"
    points_prepared 2
  done
  # the cosine series from the smooth step against itself on a finer grid
  reset_p
  P_NOWARM=1
  point viscs def physref linear "$PHYS_VISC_REF_CELLS" - 1
  id_m=$PDIR
  P_NOWARM="" P_EREF=$id_m
  point viscs def physref linear $((PHYS_VISC_REF_CELLS / 2)) - 1
  for n in $PHYS_VISCS_CELLS; do point viscs def phys linear "$n" - "$WP_REPS"; done
  reset_p
  mach phys_elapsed_s "$(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.0f", b - a }')"
}

# plot_physics: DEST/work_precision_physics.png (DEST: bench/, or WORK with BENCH_ONLY):
# error against CPU time, one panel per physics, all points small, each series' front
# (no cheaper point is more accurate) as a line, the generated deck's own run large.
plot_physics() {
  local dest=$OUT gp=$WORK/plot/physics.gp c sch f fr plot sep
  [ -n "$ONLY" ] && dest=$WORK
  local hcol
  hcol=$(head -1 "$CSV" | tr ',' '\n')
  local CC CE CN CR
  CC=$(echo "$hcol" | grep -nx cpu_median_s | cut -d: -f1)
  CE=$(echo "$hcol" | grep -nx err_max_h2 | cut -d: -f1)
  CN=$(echo "$hcol" | grep -nx cells | cut -d: -f1)
  CR=$(echo "$hcol" | grep -nx rtol | cut -d: -f1)
  # case scheme sweep -> CPU error cells rtol (sorted by CPU) and its front
  for c in $PHYS_RUN_CASES viscq viscm viscs; do
    for sch in o2 o4 def; do
      awk -F, -v d="$c" -v s="$sch" -v C="$CC" -v E="$CE" -v N="$CN" -v R="$CR" \
        '$1 == d && $2 == s && $3 == "phys" && $E != "" && $9 == "ok" { print $C, $E, $N, $R }' "$CSV" |
        sort -g >"$WORK/plot/ph_${c}_$sch.dat"
      awk 'BEGIN { best = 1e300 } $2 < best { best = $2; print }' "$WORK/plot/ph_${c}_$sch.dat" \
        >"$WORK/plot/phf_${c}_$sch.dat"
    done
    awk -F, -v d="$c" -v C="$CC" -v E="$CE" -v N="$CN" -v R="$CR" \
      '$1 == d && $3 == "physdef" && $E != "" { print $C, $E, $N, $R }' "$CSV" >"$WORK/plot/phd_$c.dat"
  done
  # one panel: TITLE, then per series NAME LABEL STYLE MODE (front: every point small and the
  # front as a line; all: every point on the line, for the exact linear solutions)
  panel() {
    local title=$1 pt
    shift
    plot="plot" sep=" "
    while [ $# -ge 4 ]; do
      f=$WORK/plot/ph_$1.dat fr=$WORK/plot/phf_$1.dat
      if [ -s "$f" ] && [ "$4" = front ]; then
        plot+="$sep'$f' using 1:2 with points pt 6 ps 0.6 $3 notitle, '$fr' using 1:2 with linespoints lw 2 pt 7 ps 0.8 $3 title '$2'"
        sep=", "
      elif [ -s "$f" ]; then
        plot+="$sep'$f' using 1:2 with linespoints lw 2 ps 1.2 $3 title '$2'"
        sep=", "
      fi
      shift 4
    done
    for c in $PHYS_RUN_CASES; do
      f=$WORK/plot/phd_$c.dat
      case $c in curvrs) pt=11 ;; *) pt=9 ;; esac
      case "$title" in *"$c"*) [ -s "$f" ] && plot+="$sep'$f' using 1:2 with points pt $pt ps 2.2 lc 4 title 'deck as generated ($c): 2048 cells, rtol auto' noenhanced" && sep=", " ;; esac
    done
    [ "$plot" = plot ] && plot="plot 1 with lines notitle"
    echo "set title \"$title\" noenhanced"
    echo "$plot"
  }
  {
    cat <<EOF
set terminal pngcairo size 1680,640 enhanced font 'Sans,10'
set output '$dest/work_precision_physics.png'
$(wp_axes 'median CPU time (user + system), end to end [s]')
set multiplot layout 1,3 title "Work-precision of the physics the paper set aside (issue 18)${tag}; docs/performance.md says what each series is\\nrun: cells {${PHYS_CELLS// /, }} x rtol {${PHYS_RTOLS// /, }}, small points every (cells, rtol), lines the front of each series; reference: ${REFS/o/order-} scheme, ${PHYS_REF_CELLS} cells, rtol $CREF_RTOL\\nlinear: exact per mode (no rtol), every point on its line"
EOF
    panel "nu03: compressible layer (poisson = 0.3, drag = off)" nu03_o2 "order 2" "lc 1" front nu03_o4 "order 4" "lc 2" front
    panel "curvs, curvrs: curvature = full (smooth step, width $PHYS_WIDTH)" \
      curvs_o2 "soft, order 2" "lc 1" front curvs_o4 "soft, order 4" "lc 2" front \
      curvrs_o2 "rigid, order 2" "lc 1 dt 2" front curvrs_o4 "rigid, order 4" "lc 2 dt 2" front
    echo "set xlabel 'median CPU time (user + system) of softlevel linear, end to end [s]'"
    echo "set key right center font ',9' spacing 1.1"
    panel "response = viscous (softlevel linear, Stokes)" \
      viscq_def "step, +-100 um, from 100 s: quadrature (vs cosine series)" "lc 3 pt 5" all \
      viscm_def "the same: cosine series (vs quadrature)" "lc 7 dt 4 pt 4" all \
      viscs_def "smooth step, +-20 um: cosine series (vs ${PHYS_VISC_REF_CELLS} cells)" "lc 6 pt 7" all
    echo "unset multiplot"
  } >"$gp"
  gnuplot "$gp"
}
