#!/usr/bin/env bash
# bench/mkdoc.sh RESULTS.csv PROFILE.csv MACHINE.txt [SPECTRAL.csv] > docs/performance.md
#
# Every number in the page comes from these three files (written by bench/bench.sh and
# bench/profile.sh in the same run); nothing is typed in by hand.
set -euo pipefail
export LC_ALL=C
RES=$1 PROF=$2 MACH=$3 SPEC=${4:-}

m() { awk -F= -v k="$1" '$1 == k { sub(/^[^=]*=/, ""); print; exit }' "$MACH"; }

VARS=(-v quick="$(m quick)" -v reps="$(m reps)" -v refn="$(m ref_cells)" -v refrt="$(m ref_rtol)"
  -v date_start="$(m date_start)" -v date_end="$(m date_end)" -v nproc="$(m nproc)"
  -v cpu="$(m cpu_model)" -v mem="$(m mem_total)" -v kern="$(m kernel)"
  -v load_start="$(m load_start)" -v load_end="$(m load_end)" -v load_max="$(m load_max)"
  -v w_n="$(m w_outputs)" -v w_1="$(m w_err_1s)" -v w_max="$(m w_err_max)" -v w_exp="$(m w_exponent_err_max)" -v w_test="$(m w_test)"
  -v others_load="$(m others_load)" -v others_cpu="$(m others_cpu_s)" -v bench_cpu="$(m bench_cpu_s)" -v commit="$(m git_commit)"
  -v dirty="$(m git_dirty)" -v branch="$(m git_branch)" -v ver="$(m softlevel_version)"
  -v cc="$(m cc)" -v opt="$(awk '/^OPT[ \t]*[?]?=/ {print $NF; exit}' "$(dirname "$0")/../Makefile")"
  -v elapsed="$(m bench_elapsed_s)" -v PROF="$PROF"
  -v wp_reps="$(m wp_reps)" -v big_reps="$(m big_reps)" -v big_cells="$(m big_cells)"
  -v wp_decks="$(m wp_decks)" -v wp_cells="$(m wp_cells)" -v wp_rtols="$(m wp_rtols)"
  -v wp_cells_hard="$(m wp_cells_hard)" -v wp_rtols_hard="$(m wp_rtols_hard)"
  -v cost_outputs="$(m cost_outputs)" -v tiny_cells="$(m tiny_cells)" -v cref_rtol="$(m cref_rtol)"
  -v ck_run="$(m check_run_cpu)" -v ck_par="$(m check_params_cpu)" -v ck_all="$(m check_effects_cpu)"
  -v shear_ref_cells="$(m shear_ref_cells)" -v order4="$(m order4)" -v refs="$(m ref_scheme)" -v v010="$(m v010)"
  -v MEMPARTS="$(dirname "$0")/memory_parts.md" -v SHORTROWS="$(dirname "$0")/short_rows.md")

# One reference's check line (both reference lists below): d2, d4 its differences from the
# same scheme on 1/2 and 1/4 of its cells, do2 from the other scheme so at its count.
REFLINE='
function ref_line(d, d2, d4, do2, so,   line, p) {
  line = "- **" d "**: "
  if (d2 != "" && d4 != "" && d2 > 0 && d4 / d2 > 1) {
    p = log(d4 / d2 - 1) / log(2)
    line = line sprintf("diff(N/2) = %.2e, diff(N/4) = %.2e h2: observed order p = %.2f, estimated error of the reference %.1e h2", d2, d4, p, (p > 0) ? d2 / (2 ^ p - 1) : d2)
    if (p <= 0) line = line " (p <= 0: not in the asymptotic regime, taken as diff(N/2))"
  } else line = line "observed order not computable (diff(N/2) = " fmt(d2, "%.2e") ", diff(N/4) = " fmt(d4, "%.2e") " h2: the coarser grid does not differ more, so these are not grid errors in the asymptotic regime)"
  if (do2 != "") line = line sprintf("; %s at the finest count differs by %.2e h2", sname(so), do2)
  return line "."
}
# The check line of the reference of case d in sweep sw ("" when it has none), from the rows
# idx[1..n]: its differences from the same scheme on 1/2 and 1/4 of its cells, and from the
# other scheme (one whose name matches sre) at its count.
function ref_check(d, sw, sre, idx, n,   r, k, k1, n1, d2, d4, do2, so) {
  k1 = ""; d2 = ""; d4 = ""; do2 = ""
  for (r = 1; r <= n; r++) { k = idx[r]; if (g(k, "case") == d && g(k, "sweep") == sw && g(k, "scheme") == refs && g(k, "err_reference") == "") k1 = k }
  if (k1 == "") return ""
  n1 = g(k1, "cells")
  for (r = 1; r <= n; r++) {
    k = idx[r]; if (g(k, "case") != d || g(k, "sweep") != sw || g(k, "scheme") !~ sre || g(k, "err_max_h2") == "") continue
    if (g(k, "scheme") == refs && g(k, "cells") == n1 / 2) d2 = g(k, "err_max_h2")
    if (g(k, "scheme") == refs && g(k, "cells") == n1 / 4) d4 = g(k, "err_max_h2")
    if (g(k, "scheme") != refs) { do2 = g(k, "err_max_h2"); so = g(k, "scheme") }
  }
  return ref_line(d, d2, d4, do2, so)
}'

# ---------------------------------------------------------------------- part 1: issue 13
awk -F, "${VARS[@]}" "$REFLINE"'
function u(c, sch, sw, cmd, n, rt, col,   k) { k = c SUBSEP sch SUBSEP sw SUBSEP cmd SUBSEP n SUBSEP rt; return (k in row) ? val[k, col] : "" }
function g(k, col) { return val[k, col] }
function yn(ok) { return ok ? "**met**" : "**not met**" }
function fmt(x, f) { return (x == "") ? "n/a" : sprintf(f, x) }
function nlogn(n) { return n * log(n) }
function sname(s) { return (s == "o2") ? "order 2" : (s == "o4") ? ((order4 == "dry") ? "order 4 (DRY: order 2)" : "order 4") : (s == "v010") ? "softlevel 0.1.0" : (s == "def") ? "this softlevel, deck as is" : s }
function ok(k) { return g(k, "status") == "ok" }
function pstep(k, col) { return (g(k, "steps") > 0 && g(k, col) != "") ? g(k, col) / g(k, "steps") : "" }
NR == 1 { for (i = 1; i <= NF; i++) { C[$i] = i; H[i] = $i } next }
{
  k = $C["case"] SUBSEP $C["scheme"] SUBSEP $C["sweep"] SUBSEP $C["command"] SUBSEP $C["cells"] SUBSEP $C["rtol"]
  row[k] = 1; R[++nrow] = k
  for (i = 1; i <= NF; i++) val[k, H[i]] = $i
  if ($C["sweep"] == "default") dflt[$C["case"], $C["scheme"]] = k
  if ($C["sweep"] == "shear") shr[$C["case"]] = k
  if ($C["sweep"] == "acc") accr[$C["case"]] = k
  if ($C["sweep"] == "tiny") tiny[$C["scheme"]] = k
  if ($C["sweep"] == "cost") { costk[$C["scheme"], $C["cells"]] = k; costn[$C["cells"] + 0] = 1 }
}
END {
  nd = split(wp_decks, D, " ")
  nn = 0; for (n in costn) cl[++nn] = n + 0
  for (i = 2; i <= nn; i++) { x = cl[i]; j = i - 1; while (j > 0 && cl[j] > x) { cl[j + 1] = cl[j]; j-- } cl[j + 1] = x }
  nmax = cl[nn]; base = 2048
  ns = split("o2 o4", S, " ")

  print "# Performance of softlevel"
  print ""
  print "*Generated by `make bench` (bench/bench.sh, bench/profile.sh, bench/mkdoc.sh) from"
  print "bench/results.csv, bench/profile.csv and bench/machine.txt of one run; do not edit by hand.*"
  print ""
  if (quick == "1") {
    print "> **BENCH_QUICK smoke run:** few points, " reps " timed runs per point and coarse references."
    print "> The numbers below only show that the tooling works; they are not the benchmark."
    print "> Run `make bench` on a quiet machine for the real figures."
    print ""
  }
  if (order4 == "dry") {
    print "> **DRY RUN of the order-4 series:** this softlevel has no `[grid] order` key, so every"
    print "> \"order 4\" point below was run with the second-order scheme (BENCH_DRY_ORDER4=1) to test"
    print "> the tooling. None of its figures says anything about a fourth-order scheme."
    print ""
  } else if (order4 == "no") {
    print "> **No fourth-order scheme:** this softlevel has no `[grid] order` key; the order-4 series is"
    print "> skipped and the converged references are second-order runs."
    print ""
  }
  if (v010 == "" || v010 ~ /skipped|failed/) {
    print "> **softlevel 0.1.0 not measured:** " (v010 == "" ? "unknown reason" : v010) "; its series and"
    print "> the comparisons with it are n/a."
    print ""
  }
  # quiet: other processes kept at most 0.1 core busy on average (bench.sh: the
  # busy CPU of the machine less that of the bench); a machine.txt without it is
  # judged on the load average, which counts the running point of the bench
  if (others_load != "" && others_load + 0 > 0.1) {
    print "> **The machine was not quiet**: other processes took " others_cpu " s of CPU while the bench ran,"
    print "> " others_load " of its " nproc " cores on average: wall times are inflated and noisy by"
    print "> an unknown amount; ratios measured in this one run are more reliable than absolute times."
    print ""
  } else if (others_load == "" && (load_start + 0 > 0.5 || load_end + 0 > 0.5 || load_max + 0 > 0.5)) {
    print "> **The machine was not quiet** (1-min load average " load_start " at the start, " load_end " at the end,"
    print "> at most " load_max " when a point started, on " nproc " cores): wall times are inflated and noisy by"
    print "> an unknown amount; ratios measured in this one run are more reliable than absolute times."
    print "> (The load average counts the bench\047s own runs: about 1 while a point runs, and it lags by"
    print "> about a minute, so a load up to about 1.5 when a point starts need not be another process.)"
    print ""
  }
  print "## Machine and build"
  print ""
  print "| | |"
  print "|---|---|"
  print "| date (start / end) | " date_start " / " date_end " |"
  print "| CPU | " cpu ", `nproc` = " nproc " |"
  print "| memory | " mem " |"
  print "| kernel | " kern " |"
  print "| load average 1/5/15 min, start | " load_start " |"
  print "| load average 1/5/15 min, end | " load_end " |"
  print "| largest 1-min load average when a point started | " load_max " (it counts the bench\047s own running point) |"
  if (others_load != "")
    print "| CPU of other processes while the bench ran | " others_cpu " s, " others_load " cores on average (the machine\047s busy time less the bench\047s own " bench_cpu " s; quiet: at most 0.1) |"
  print "| git | " branch " @ " commit (dirty == "yes" ? " (with uncommitted changes to tracked files)" : "") " |"
  print "| softlevel | " ver ", " cc ", Makefile optimisation " opt " |"
  print "| fourth-order scheme (`[grid] order = 4`) | " (order4 == "yes" ? "available" : order4 == "dry" ? "not available: DRY run with order 2" : "not available: skipped") " |"
  print "| softlevel 0.1.0 | " (v010 == "" ? "n/a" : v010) " |"
  print "| benchmark | timed runs per point after one untimed warm-up: " reps " (earlier sweeps, tiny runs), " wp_reps " (work-precision, default runs, cost sweep); from " big_cells " cells " big_reps " timed runs and no warm-up; whole `make bench` took " elapsed " s |"
  print ""

  # ------------------------------------------------------------------ targets
  print "## Targets of issue 13"
  print ""
  print "Wall times are medians over the timed runs, end to end (process start to exit, all"
  print "output written), measured outside the process, all in this one bench run. Errors are the"
  print "max over x and the output times t > 0 of |h - h_ref| in units of h2, h_ref the converged"
  print "reference of the deck (next section) averaged onto the coarse grid (bench/sl_err.c). Errors are"
  print "of cell averages, the state of every scheme: an order-4 run writes point values at the"
  print "centres, which sl_err turns back into the averages they were written from (the exact inverse"
  print "of include/model/sl_stencil.h, as a restart does); comparing point values with averages would add"
  print "dx^2 h\047\047/24, a second-order difference, to a fourth-order error."
  print ""
  print "| target | measured | required | |"
  print "|---|---|---|---|"
  kd = dflt["fig5", "def"]; kv = dflt["fig5", "v010"]
  e = (kd != "") ? g(kd, "err_max_h2") : ""; w = (kd != "") ? g(kd, "wall_median_s") : ""; w0 = (kv != "") ? g(kv, "wall_median_s") : ""
  m_ = "error " fmt(e, "%.2e h2") " (order " g(kd, "grid_order") ", " g(kd, "cells") " cells, rtol " g(kd, "rtol") "), wall " fmt(w, "%.3f s") "; 0.1.0 on its own default deck (inputs/paper_fig5.deck of d168b41: " g(kv, "cells") " cells, rtol " g(kv, "rtol") ") " fmt(w0, "%.3f s") (w0 > 0 && w != "" ? sprintf(" (ratio %.2f)", w / w0) : "")
  print "| default deck (inputs/paper_fig5.deck as it is): error, and wall against 0.1.0\047s default run (timed runs in turn) | " m_ " | <= 2e-5 h2, wall <= 0.1.0\047s | " ((e == "" || w0 == "") ? "n/a" : yn(e <= 2e-5 && w <= w0 && ok(kd))) " |"
  for (i = 1; i <= ns; i++) {
    s = S[i]; bk = ""
    if (s == "o4" && order4 == "no") continue
    for (r = 1; r <= nrow; r++) { k = R[r]; if (g(k, "case") == "fig5" && g(k, "scheme") == s && g(k, "sweep") == "wp" && ok(k) && g(k, "err_max_h2") != "" && g(k, "err_max_h2") <= 2e-5 && (bk == "" || g(k, "wall_median_s") < g(bk, "wall_median_s"))) bk = k }
    m_ = (bk == "") ? "no measured point reaches 2e-5 h2" : sprintf("%.3f s at %d cells, rtol %s (error %.2e h2)", g(bk, "wall_median_s"), g(bk, "cells"), g(bk, "rtol"), g(bk, "err_max_h2"))
    print "| (for comparison) cheapest " sname(s) " point on fig5 with error <= 2e-5 h2 | " m_ " | wall <= 0.1.0\047s " fmt(w0, "%.3f s") " | " ((bk == "" || w0 == "") ? "n/a" : yn(g(bk, "wall_median_s") <= w0)) " |"
  }
  bk = ""; best = ""
  for (r = 1; r <= nrow; r++) {
    k = R[r]; s = g(k, "scheme"); sw = g(k, "sweep")
    if (g(k, "case") != "fig5" || !(s == "o2" || s == "o4" || s == "def") || !(sw == "wp" || sw == "default") || !ok(k) || g(k, "err_max_h2") == "") continue
    if (best == "" || g(k, "err_max_h2") < g(best, "err_max_h2")) best = k
    if (g(k, "err_max_h2") <= 1e-6 && (bk == "" || g(k, "wall_median_s") < g(bk, "wall_median_s"))) bk = k
  }
  if (bk != "") m_ = sprintf("%.3f s: %s, %d cells, rtol %s (error %.2e h2)", g(bk, "wall_median_s"), sname(g(bk, "scheme")), g(bk, "cells"), g(bk, "rtol"), g(bk, "err_max_h2"))
  else m_ = "no measured point reaches 1e-6 h2" (best == "" ? "" : sprintf(" (smallest error %.2e h2: %s, %d cells, rtol %s, %.3f s)", g(best, "err_max_h2"), sname(g(best, "scheme")), g(best, "cells"), g(best, "rtol"), g(best, "wall_median_s")))
  print "| 1e-6 h2 on the default physics (fig5): the cheapest measured point reaching it | " m_ " | <= 1 s | " ((bk == "") ? yn(0) : yn(g(bk, "wall_median_s") <= 1)) " |"
  # cost per step over N log N
  allok = 1; m_ = ""
  for (i = 1; i <= ns; i++) {
    s = S[i]; a = costk[s, base]; b = costk[s, nmax]; t = tiny[s]
    if (a == "" || b == "") { if (s == "o4" && order4 == "no") continue; allok = 0; m_ = m_ sname(s) " n/a; "; continue }
    q = (pstep(b, "wall_median_s") / pstep(a, "wall_median_s")) / (nlogn(nmax) / nlogn(base))
    qn = (t != "") ? ((g(b, "wall_median_s") - g(t, "wall_median_s")) / g(b, "steps")) / ((g(a, "wall_median_s") - g(t, "wall_median_s")) / g(a, "steps")) / (nlogn(nmax) / nlogn(base)) : ""
    qc = (g(a, "cpu_median_s") > 0) ? ((g(b, "cpu_median_s") / g(b, "steps")) / (g(a, "cpu_median_s") / g(a, "steps"))) / (nlogn(nmax) / nlogn(base)) : ""
    if (q > 1.3) allok = 0
    m_ = m_ sprintf("%s %.2f (less the tiny run: %s; CPU time instead of wall: %s); ", sname(s), q, fmt(qn, "%.2f"), fmt(qc, "%.2f"))
  }
  sub(/; $/, "", m_)
  print "| cost per step (median wall / steps; judged on it, the CPU-time ratio shown as it suffers less from a loaded machine) from " base " to " nmax " cells over the N log N growth (" sprintf("%.2f", nlogn(nmax) / nlogn(base)) "x), fig5 with outputs " cost_outputs " | " m_ " | <= 1.3 for each | " ((nmax != 262144) ? "n/a (largest grid " nmax ")" : yn(allok)) " |"
  allok = 1; m_ = ""
  for (i = 1; i <= ns; i++) {
    s = S[i]; b = costk[s, nmax]; t = tiny[s]
    if (b == "") { if (s == "o4" && order4 == "no") continue; allok = 0; m_ = m_ sname(s) " n/a; "; continue }
    pk = g(b, "peak_rss_kB") * 1.024 / nmax; dk = (t != "") ? (g(b, "peak_rss_kB") - g(t, "peak_rss_kB")) * 1.024 / nmax : ""
    if (pk > 0.6) allok = 0
    m_ = m_ sprintf("%s %.3f kB (%.1f MB in all; less the %s-cell run: %s kB); ", sname(s), pk, g(b, "peak_rss_kB") * 1.024e-3, tiny_cells, fmt(dk, "%.3f"))
  }
  sub(/; $/, "", m_)
  print "| peak RSS (getrusage) at " nmax " cells per cell, 1 kB = 1000 B | " m_ " | <= 0.6 kB per cell | " ((nmax != 262144) ? "n/a (largest grid " nmax ")" : yn(allok)) " |"
  # the wall shear at order 4: sweep shear (bench.sh), the three decks timed in turn
  allok = 1; m_ = ""; k0 = shr["fig5off"]; w0 = (k0 != "") ? g(k0, "wall_median_s") : ""
  split("wsl wsn", WS, " ")
  for (j = 1; j <= 2; j++) {
    k = shr[WS[j]]
    if (k == "" || w0 == "") { allok = 0; m_ = m_ WS[j] " n/a; "; continue }
    e = g(k, "err_max_h2"); w = g(k, "wall_median_s")
    if (e == "" || e > 2e-5 || w > 1.3 * w0 || !ok(k) || g(k, "grid_order") != 4) allok = 0
    m_ = m_ sprintf("%s: error %s (order %s, %s cells, rtol %s), wall %.3f s = %.2fx off (CPU %.2fx); ", (WS[j] == "wsl") ? "linear" : "nonlinear", fmt(e, "%.2e h2"), g(k, "grid_order"), g(k, "cells"), g(k, "rtol"), w, w / w0, (g(k0, "cpu_median_s") > 0) ? g(k, "cpu_median_s") / g(k0, "cpu_median_s") : 0)
  }
  sub(/; $/, "", m_)
  m_ = m_ ((k0 != "") ? sprintf("; off %.3f s", w0) : "")
  print "| wall shear (inputs/paper_fig5.deck with `[model] wall_shear = linear`, `nonlinear`): error against the same physics on " shear_ref_cells " cells at rtol " cref_rtol ", wall against `off` (the three timed in turn) | " m_ " | <= 2e-5 h2 at order 4, wall <= 1.3x off | " yn(allok) " |"
  # accuracy = X (sweep acc) against the cheapest wp point of fig5 meeting X
  for (x = 6; x >= 4; x--) {
    k = accr["acc" x]; X = 10 ^ -x
    if (k == "") { print "| `[solver] accuracy = 1e-" x "` on the default physics, pilots included | n/a | <= 1.5x the cheapest run meeting it, error in [X/30, X] | n/a |"; continue }
    bk = ""
    for (r = 1; r <= nrow; r++) { q = R[r]; s = g(q, "scheme"); if (g(q, "case") == "fig5" && (s == "o4" || s == "o2") && g(q, "sweep") == "wp" && ok(q) && g(q, "err_max_h2") != "" && g(q, "err_max_h2") <= X && (bk == "" || g(q, "cpu_median_s") < g(bk, "cpu_median_s"))) bk = q }
    e = g(k, "err_max_h2"); c = g(k, "cpu_median_s")
    m_ = sprintf("%s cells, rtol %s: error %s, CPU %.3f s", g(k, "cells"), g(k, "rtol"), (e == "") ? "n/a (no reference whose grid the run\047s divides)" : sprintf("%.2e h2 (X/%.1f)", e, (e > 0) ? X / e : 0), c)
    m_ = m_ ((bk == "") ? "; no wp point meets X" : sprintf("; cheapest wp point meeting X: %s, %d cells, rtol %s, CPU %.3f s: **%.1fx**", sname(g(bk, "scheme")), g(bk, "cells"), g(bk, "rtol"), g(bk, "cpu_median_s"), c / g(bk, "cpu_median_s")))
    print "| `[solver] accuracy = 1e-" x "` on the default physics (the deck less its cells and rtol), pilots included; CPU against the cheapest wp point (power-of-2 grids: docs/accuracy.md scans the 7-smooth grids) | " m_ " | <= 1.5x the cheapest run meeting it, error in [X/30, X] | " ((bk == "" || e == "") ? "n/a" : yn(c <= 1.5 * g(bk, "cpu_median_s") && e <= X && e >= X / 30 && ok(k))) " |"
  }
  # check (machine.txt: "median min max" CPU over the timed runs)
  split(ck_run, CR, " "); split(ck_par, CP, " "); split(ck_all, CA, " ")
  if (CR[1] > 0) {
    m_ = sprintf("one run %.3f s; `check --no-effects` %.3f s (%.0f ms); `check` %.3f s = **%.1fx** one run", CR[1], CP[1], 1000 * CP[1], CA[1], CA[1] / CR[1])
    print "| `softlevel check` on the default deck, CPU (user + sys, medians of " reps " timed in turn) | " m_ " | parameters alone <= 50 ms; effects <= 2x one run | " yn(CP[1] <= 0.05 && CA[1] <= 2 * CR[1]) " |"
  } else print "| `softlevel check` on the default deck | n/a | parameters alone <= 50 ms; effects <= 2x one run | n/a |"
  wgoal = "w <= 1e-4 relative at t = 1 s, w_exponent <= 3e-4 at every output"
  if (w_n + 0 > 0) {
    m_ = sprintf("w at 1 s off by %.2e relative (at most %.2e over the %d outputs); w_exponent off by at most %.2e; the test %s", w_1, w_max, w_n, w_exp, w_test)
    print "| `w` and `w_exponent` in series.csv from the order-4 reconstruction, 2048 cells, the linearised deck (`mobility = drag = linear`), against the exact linear solution (tests/test_series.c computes it) | " m_ " | " wgoal " | " yn(w_1 + 0 <= 1e-4 && w_exp + 0 <= 3e-4 && w_test == "passed") " |"
  } else print "| `w` and `w_exponent` against the exact linear solution | n/a | " wgoal " | n/a |"
  allok = 1; m_ = ""
  for (i = 1; i <= ns; i++) {
    s = S[i]; wk = ""; kf = 0; cnt = 0
    for (r = 1; r <= nrow; r++) {
      k = R[r]
      if (g(k, "scheme") != s || g(k, "command") != "run" || g(k, "sweep") ~ /^phys/ || g(k, "cells") + 0 > 262144 || g(k, "krylov_per_newton") == "") continue
      cnt++; kf += g(k, "krylov_conv_fails")
      if (wk == "" || g(k, "krylov_per_newton") + 0 > g(wk, "krylov_per_newton") + 0) wk = k
    }
    if (wk == "") { if (s == "o4" && order4 == "no") continue; allok = 0; m_ = m_ sname(s) " n/a; "; continue }
    if (g(wk, "krylov_per_newton") > 3 || kf > 0) allok = 0
    m_ = m_ sprintf("%s: worst %.2f (%s, %d cells, rtol %s) of %d runs, Krylov conv. failures %d; ", sname(s), g(wk, "krylov_per_newton"), g(wk, "case"), g(wk, "cells"), g(wk, "rtol"), cnt, kf)
  }
  sub(/; $/, "", m_)
  print "| Krylov/Newton at every cell count up to " nmax " (every run of the scheme: all decks, sweeps wp, ref, cost, tiny) | " m_ " | <= 3 | " ((nmax != 262144) ? "n/a (largest grid " nmax ")" : yn(allok)) " |"
  print ""

  print "### Krylov/Newton: the state of the preconditioner\047s Jacobian (issue 20, measured by hand)"
  print ""
  print "CVODE offers its old Jacobian for up to 50 steps. Since 20 Dec 2026 a set-up offered it probes"
  print "the local Jacobian again at the current state when the film thickness has moved by more than"
  print "1.5x in some cell (docs/model.md §10). `bin/softlevel run DECK` (with `--set grid.cells=32768"
  print "--set solver.rtol=1e-10` for the reference), before = commit 7624aca; CPU = median user + system"
  print "time of 5 runs (thin_residual), 3 (the others at 2048 cells) or 1 (32768 cells), on a loaded"
  print "machine."
  print ""
  print "| deck | cells | K/N before -> after | Newton/step | steps | CPU [s] | profiles after |"
  print "|---|---|---|---|---|---|---|"
  print "| paper_fig5 | 2048 | 1.89 -> 1.89 | 1.15 | 199 | 0.123 | byte-identical |"
  print "| hard/thin_residual | 2048 | 4.18 (43 Krylov failures) -> 2.11 (0) | 1.18 -> 1.14 | 341 -> 327 | 0.311 -> 0.197 | within 4.4e-6 h2 |"
  print "| hard/thin_layer | 2048 | 2.06 -> 2.06 | 1.15 | 194 | 0.165 | byte-identical |"
  print "| hard/very_soft | 2048 | 1.89 -> 1.89 | 1.19 | 142 | 0.207 | byte-identical |"
  print "| hard/thin_layer, reference | 32768 | 3.31 -> 3.31 | 1.05 | 1261 | 28.5 | byte-identical |"
  print ""
  print "Every other deck of inputs/hard is byte-identical too. The one run above 3 that is left,"
  print "thin_layer\047s reference, never moves by more than 1.28x between set-ups. Probing at the current"
  print "state at every set-up brings it to 2.40 (720 steps, 12.4 s of CPU), and the default deck to 1.47"
  print "(0.11 s). It is not the default: it changes the default deck\047s profiles (h by 1.1e-6 h2, below"
  print "the 1.4e-5 h2 estimate, but delta by 2.6e-5 h2 at t = 1 s), and it puts `[solver] accuracy`\047s"
  print "estimate on tests/test_accuracy.c\047s order-4 deck at 3.28x the true error (the test allows 3)."
  print "With the old Jacobian kept, `prec_band` = 12, 16 and 24 give 2.91, 2.52 and 2.36 at 23, 21 and"
  print "28 s of CPU. The banded `J_mob A~` term in the factored matrix was measured and dropped"
  print "(docs/model.md §10). The table is of the preconditioner change alone; with the memory changes"
  print "of 0.3.1 merged (round-off-level), 0.3.1\047s bench measured thin_layer\047s reference at 732 steps"
  print "and 2.60 in 11.3 s CPU; with 0.3.2\047s (round-off-level again: the twiddles by angle addition,"
  print "J v\047s face mobility formed anew) its bench measured 956 steps at 3.00 (order 4) and 1197 at 3.30"
  print "(order 2). The same algorithm takes other paths of the step control, so the margin under 3 was"
  print "not to be counted on there. Since 0.3.3 `[solver] prec_band = auto` widens the band on a layer"
  print "thinner than the film to the power of two nearest 2 s0/dx (32 there; docs/model.md §10), which"
  print "brings that run to about 2 at both orders (the table above, bench/short_rows.md)."
  print ""
  print "Probing at every set-up, measured against a run of the default deck at rtol 1e-10 on its own"
  print "2048 cells (the time error alone): delta at t = 1 s 1.5e-5 -> 4.2e-5 h2, h 6.7e-7 -> 1.8e-6 h2"
  print "(192 steps instead of 199): the fresher Jacobian lets the step control take larger steps at"
  print "the same rtol, so the default deck would be less accurate in time, not only different."
  print ""
  # the rows not met, and why: measured by hand (bench/short_rows.md), copied as it is
  while ((getline line < SHORTROWS) > 0) print line
  close(SHORTROWS)
  print ""
  # ------------------------------------------------------------------ references
  print "## Converged references and their check"
  print ""
  print "Each work-precision deck has one reference: the " sname(refs) " scheme at its finest count and"
  print "rtol " cref_rtol ". Its check: the same scheme at 1/2 and 1/4 of the count, and the other order at the finest"
  print "count; `diff` = max over x and output times of the difference to the reference (the"
  print "reference averaged onto the coarser grid), in h2. If the scheme converges at order p, the two"
  print "coarser differences are e(2^p - 1) and e(4^p - 1), e the error of the reference itself, so"
  print "p = log2(diff(N/4)/diff(N/2) - 1) and e = diff(N/2)/(2^p - 1): an estimate that assumes the"
  print "asymptotic regime; it is no proof."
  print ""
  print "| deck | run | cells | rtol | wall [s] | steps | diff to the reference [h2] | at t [s] |"
  print "|---|---|---|---|---|---|---|---|"
  for (i = 1; i <= nd; i++) {
    d = D[i]; nref = 0; delete rr
    for (r = 1; r <= nrow; r++) { k = R[r]; if (g(k, "case") == d && g(k, "sweep") == "ref" && g(k, "scheme") ~ /^o[24]$/) rr[++nref] = k }
    for (j = 1; j <= nref; j++) {
      k = rr[j]
      lab = (g(k, "err_reference") == "") ? "**reference**, " sname(g(k, "scheme")) : sname(g(k, "scheme"))
      print "| " d " | " lab " | " g(k, "cells") " | " g(k, "rtol") " | " fmt(g(k, "wall_median_s"), "%.2f") " | " g(k, "steps") " | " fmt(g(k, "err_max_h2"), "%.2e") " | " g(k, "err_t_at_max_s") " |"
    }
  }
  print ""
  for (i = 1; i <= nd; i++) {
    line = ref_check(D[i], "ref", "^o[24]$", R, nrow)
    if (line != "") print line
  }
  print ""

  # ------------------------------------------------------------------ work-precision
  print "## Work-precision: order 2, order 4, 0.1.0 - bench/work_precision.png"
  print ""
  print "![work-precision](../bench/work_precision.png)"
  print ""
  print "Every (cells, rtol) of cells {" wp_cells "} x rtol {" wp_rtols "} (fig5) and cells {" wp_cells_hard "} x"
  print "rtol {" wp_rtols_hard "} (the hard decks inputs/hard/*.deck named) for each series;"
  print "below, the front of each series (the points that no cheaper point of the same series beats)"
  print "and each deck\047s default run. All points are in bench/results.csv (sweep `wp`)."
  print ""
  print "| deck | series | cells | rtol | wall [s] | error [h2] | at t [s] | steps | Krylov/Newton |"
  print "|---|---|---|---|---|---|---|---|---|"
  for (i = 1; i <= nd; i++) {
    d = D[i]
    split("def v010", DS, " ")
    for (j = 1; j <= 2; j++) {
      k = dflt[d, DS[j]]; if (k == "") continue
      print "| " d " | default run, " sname(DS[j]) (DS[j] == "def" ? " (order " g(k, "grid_order") ")" : "") " | " g(k, "cells") " | " g(k, "rtol") " | " fmt(g(k, "wall_median_s"), "%.3f") " | " fmt(g(k, "err_max_h2"), "%.2e") " | " g(k, "err_t_at_max_s") " | " g(k, "steps") " | " fmt(g(k, "krylov_per_newton"), "%.2f") " |"
    }
    split("o2 o4 v010", WS, " ")
    for (j = 1; j <= 3; j++) {
      s = WS[j]; np = 0; delete pk_
      for (r = 1; r <= nrow; r++) { k = R[r]; if (g(k, "case") == d && g(k, "scheme") == s && g(k, "sweep") == "wp" && ok(k) && g(k, "err_max_h2") != "") pk_[++np] = k }
      for (a = 2; a <= np; a++) { x = pk_[a]; b = a - 1; while (b > 0 && g(pk_[b], "wall_median_s") + 0 > g(x, "wall_median_s") + 0) { pk_[b + 1] = pk_[b]; b-- } pk_[b + 1] = x }
      be = ""
      for (a = 1; a <= np; a++) {
        k = pk_[a]
        if (be != "" && g(k, "err_max_h2") + 0 >= be + 0) continue
        be = g(k, "err_max_h2")
        print "| " d " | " sname(s) " | " g(k, "cells") " | " g(k, "rtol") " | " fmt(g(k, "wall_median_s"), "%.3f") " | " fmt(g(k, "err_max_h2"), "%.2e") " | " g(k, "err_t_at_max_s") " | " g(k, "steps") " | " fmt(g(k, "krylov_per_newton"), "%.2f") " |"
      }
      for (r = 1; r <= nrow; r++) { k = R[r]; if (g(k, "case") == d && g(k, "scheme") == s && g(k, "sweep") == "wp" && !ok(k)) print "| " d " | " sname(s) " | " g(k, "cells") " | " g(k, "rtol") " | failed: " g(k, "status") " | | | | |" }
    }
  }
  print ""

  # ------------------------------------------------------------------ cost against N
  print "## Cost, memory and Krylov/Newton against N - bench/cost_vs_cells.png"
  print ""
  print "![cost vs cells](../bench/cost_vs_cells.png)"
  print ""
  print "fig5 with outputs " cost_outputs " only (so that output writing does not dominate at large N), rtol 1e-6."
  print "`/NlogN` = (ms per step / ms per step at " base ") / (N log N / " base " log " base "); `net` the same with the"
  print "median wall of the " tiny_cells "-cell run (start-up, FFTW planning, output of a few numbers) taken off"
  print "first; `CPU` the same with the median user + system time of the process (less sensitive to other"
  print "work on the machine). Peak RSS from getrusage in summary.json (largest of the timed runs); `net` per cell = (peak RSS"
  print "- peak RSS of the " tiny_cells "-cell run) / N. 1 kB = 1000 B."
  print ""
  print "| scheme | cells | timed runs | wall [s] | steps | ms/step | /NlogN | net /NlogN | CPU /NlogN | Krylov/Newton | peak RSS [MB] | kB/cell | net kB/cell |"
  print "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  for (i = 1; i <= ns; i++) {
    s = S[i]; t = tiny[s]; a = costk[s, base]
    if (t != "") print "| " sname(s) " | " g(t, "cells") " (tiny) | " g(t, "reps") " | " fmt(g(t, "wall_median_s"), "%.3f") " | " g(t, "steps") " | " fmt(g(t, "time_per_step_ms"), "%.3f") " | | | | " fmt(g(t, "krylov_per_newton"), "%.2f") " | " fmt(g(t, "peak_rss_kB") * 1.024e-3, "%.1f") " | | |"
    for (j = 1; j <= nn; j++) {
      n = cl[j]; k = costk[s, n]; if (k == "") continue
      q = (a != "") ? (pstep(k, "wall_median_s") / pstep(a, "wall_median_s")) / (nlogn(n) / nlogn(base)) : ""
      qn = (a != "" && t != "") ? ((g(k, "wall_median_s") - g(t, "wall_median_s")) / g(k, "steps")) / ((g(a, "wall_median_s") - g(t, "wall_median_s")) / g(a, "steps")) / (nlogn(n) / nlogn(base)) : ""
      dk = (t != "") ? (g(k, "peak_rss_kB") - g(t, "peak_rss_kB")) * 1.024 / n : ""
      qc = (a != "" && g(a, "cpu_median_s") > 0) ? ((g(k, "cpu_median_s") / g(k, "steps")) / (g(a, "cpu_median_s") / g(a, "steps"))) / (nlogn(n) / nlogn(base)) : ""
      print "| " sname(s) " | " n " | " g(k, "reps") " | " fmt(g(k, "wall_median_s"), "%.3f") " | " g(k, "steps") " | " fmt(g(k, "time_per_step_ms"), "%.3f") " | " fmt(q, "%.2f") " | " fmt(qn, "%.2f") " | " fmt(qc, "%.2f") " | " fmt(g(k, "krylov_per_newton"), "%.2f") " | " fmt(g(k, "peak_rss_kB") * 1.024e-3, "%.1f") " | " fmt(g(k, "peak_rss_kB") * 1.024 / n, "%.3f") " | " fmt(dk, "%.3f") " |" (ok(k) ? "" : " failed: " g(k, "status"))
    }
  }
  print ""
  # the peak memory by part: measured by hand (bench/memory_parts.md says how), copied as it is
  while ((getline line < MEMPARTS) > 0) print line
  close(MEMPARTS)
  print ""

  # ------------------------------------------------------------------ per-step overheads
  print "## Per-step overheads (summary.json solver statistics)"
  print ""
  print "Per BDF step: right-hand sides (`rhs_evals`; plus `rhs_evals_jtimes` if J v is by differences),"
  print "J v products, preconditioner solves and set-ups; the drag\047s inner (fixed-point) iterations per"
  print "right-hand side (`inner_iters / rhs_evals`, as issue 13 counts them) and per drag solve (the J v"
  print "products solve it too: `inner_iters / (rhs_evals + jtimes_evals)`, as bench/overheads.sh); Krylov per Newton iteration. Default deck as it is,"
  print "then the cost sweep above."
  print ""
  print "| scheme | run | cells | steps | RHS/step | J v/step | prec. solves/step | prec. set-ups | inner it./RHS | inner it./(RHS + J v) | Krylov/Newton | ms/step |"
  print "|---|---|---|---|---|---|---|---|---|---|---|---|"
  split("def v010", DS, " ")
  for (j = 1; j <= 2; j++) { k = dflt["fig5", DS[j]]; if (k != "") ovh(k, sname(DS[j]), "default deck") }
  for (i = 1; i <= ns; i++) for (j = 1; j <= nn; j++) { k = costk[S[i], cl[j]]; if (k != "") ovh(k, sname(S[i]), "cost sweep") }
  print ""
}
function ovh(k, lab, run,   rj) {
  rj = g(k, "rhs_evals_jtimes")
  print "| " lab " | " run " | " g(k, "cells") " | " g(k, "steps") " | " fmt(pstep(k, "rhs_evals"), "%.2f") (rj > 0 ? sprintf(" + %.2f", pstep(k, "rhs_evals_jtimes")) : "") " | " fmt(pstep(k, "jtimes_evals"), "%.2f") " | " fmt(pstep(k, "prec_solves"), "%.2f") " | " g(k, "prec_setups") " | " fmt((g(k, "rhs_evals") > 0) ? g(k, "inner_iters") / g(k, "rhs_evals") : "", "%.2f") " | " fmt((g(k, "rhs_evals") + g(k, "jtimes_evals") > 0) ? g(k, "inner_iters") / (g(k, "rhs_evals") + g(k, "jtimes_evals")) : "", "%.2f") " | " fmt(g(k, "krylov_per_newton"), "%.2f") " | " fmt(g(k, "time_per_step_ms"), "%.3f") " |"
}' "$RES"

# ---------------------------------------------------------------------- part 2: earlier sweeps
awk -F, "${VARS[@]}" '
function u(c, sch, sw, cmd, n, rt, col,   k) { k = c SUBSEP sch SUBSEP sw SUBSEP cmd SUBSEP n SUBSEP rt; return (k in row) ? val[k, col] : "" }
function v(c, sw, cmd, n, rt, col) { return u(c, "def", sw, cmd, n, rt, col) }
function yn(ok) { return ok ? "**met**" : "**not met**" }
function fmt(x, f) { return (x == "") ? "n/a" : sprintf(f, x) }
function nlogn(n) { return n * log(n) }
NR == 1 { for (i = 1; i <= NF; i++) { C[$i] = i; H[i] = $i } ncol = NF; next }
{
  k = $C["case"] SUBSEP $C["scheme"] SUBSEP $C["sweep"] SUBSEP $C["command"] SUBSEP $C["cells"] SUBSEP $C["rtol"]
  row[k] = 1
  for (i = 1; i <= NF; i++) val[k, H[i]] = $i
  order[++nrow] = k
  R[nrow] = k
  if ($C["command"] == "run" && $C["scheme"] == "def" && $C["sweep"] != "default") {
    kn[$C["case"]] += $C["krylov_iters"]; nn[$C["case"]] += $C["newton_iters"]
    kf[$C["case"]] += $C["krylov_conv_fails"]; nf_[$C["case"]] += $C["newton_conv_fails"]
    if ($C["krylov_per_newton"] + 0 > kmax[$C["case"]] + 0) { kmax[$C["case"]] = $C["krylov_per_newton"]; kmaxat[$C["case"]] = $C["cells"] " cells, rtol " $C["rtol"] }
    if ($C["sweep"] == "cells") { cells[$C["cells"]] = 1 }
    if ($C["sweep"] == "rtol") { rtols[$C["rtol"]] = 1; rtolcells = $C["cells"] }
    if ($C["status"] != "ok") bad[$C["case"]] = bad[$C["case"]] " " $C["cells"] "/" $C["rtol"] ":" $C["status"]
  }
}
END {
  ncase = split("fig5 linearised rigid verysoft dragoff", cs, " ")
  nc = 0; for (n in cells) cl[++nc] = n + 0
  for (i = 2; i <= nc; i++) { x = cl[i]; j = i - 1; while (j > 0 && cl[j] > x) { cl[j + 1] = cl[j]; j-- } cl[j + 1] = x }
  nmax = cl[nc]; nmin = cl[1]; base = 2048; rt6 = "1e-6"
  nr = 0; for (r in rtols) rl[++nr] = r
  for (i = 2; i <= nr; i++) { x = rl[i]; j = i - 1; while (j > 0 && rl[j] + 0 < x + 0) { rl[j + 1] = rl[j]; j-- } rl[j + 1] = x }

  while ((getline line < PROF) > 0) {
    if (line ~ /^profile,/) continue
    split(line, q, ","); gsub(/"/, "", q[2])
    pc[q[1], q[2]] = q[4]; ps[q[1], q[2]] = q[5]; pcnt[q[1], q[2]] = q[3]
    if (q[4] != "" && q[2] !~ /^TOTAL/ && !((q[2]) in pseen)) { pseen[q[2]] = 1; pcat[++npcat] = q[2] }
  }

  # ------------------------------------------------------------------ targets
  print "## Earlier targets (this softlevel\047s default scheme, five variants of the paper\047s deck)"
  print ""
  print "Wall times are medians over the timed runs, end to end (process start, deck and udunits"
  print "loading, FFTW planning, integration, writing all output files incl. fsync), measured"
  print "outside the process. \"Cheaper\" compares these medians."
  print ""
  print "| target | measured | required | |"
  print "|---|---|---|---|"
  w = v("fig5", "cells", "run", base, rt6, "wall_median_s")
  print "| default deck (fig5), " base " cells, rtol 1e-6, wall end to end | " fmt(w, "%.3f s") " (min " fmt(v("fig5", "cells", "run", base, rt6, "wall_min_s"), "%.3f") ", max " fmt(v("fig5", "cells", "run", base, rt6, "wall_max_s"), "%.3f") ") | <= 0.2 s | " (w == "" ? "n/a" : yn(w <= 0.2)) " |"
  w = v("fig5", "cells", "run", nmax, rt6, "wall_median_s")
  print "| fig5, " nmax " cells, rtol 1e-6, wall end to end | " fmt(w, "%.3f s") " | <= 2 s | " ((w == "" || nmax != 16384) ? "n/a" : yn(w <= 2)) " |"
  allok = 1; worst = ""; wv = 0; s = ""
  for (i = 1; i <= ncase; i++) {
    a = v(cs[i], "cells", "run", base, rt6, "time_per_step_ms"); b = v(cs[i], "cells", "run", nmax, rt6, "time_per_step_ms")
    if (a == "" || b == "") { allok = 0; continue }
    g[cs[i]] = (b / a) / (nlogn(nmax) / nlogn(base))
    if (g[cs[i]] > 1) allok = 0
    if (g[cs[i]] > wv) { wv = g[cs[i]]; worst = cs[i] }
    s = s sprintf("%s %.2f, ", cs[i], g[cs[i]])
  }
  sub(/, $/, "", s)
  print "| cost per step from " base " to " nmax " cells, divided by the N log N growth (" sprintf("%.2f", nlogn(nmax) / nlogn(base)) "x) | " s " | <= 1 for every case | " yn(allok) " |"
  for (i = 1; i <= ncase; i++) {
    c = cs[i]; r = (nn[c] > 0) ? kn[c] / nn[c] : ""
    print "| Krylov per Newton iteration, " c ", all run points of the case (total/total) | " fmt(r, "%.2f") " (worst point " fmt(kmax[c], "%.2f") " at " kmaxat[c] "); Krylov conv. failures " kf[c] + 0 " | <= 3, no failures | " yn(r != "" && r <= 3 && kf[c] == 0) " |"
  }
  ns = split(base " " nmax, gn, " ")
  for (j = 1; j <= ns; j++) {
    e = v("fig5", "cells", "run", gn[j], rt6, "wall_median_s"); r_ = v("rigid", "cells", "run", gn[j], rt6, "wall_median_s")
    ce = v("fig5", "cells", "run", gn[j], rt6, "cpu_median_s"); cr = v("rigid", "cells", "run", gn[j], rt6, "cpu_median_s")
    x = (e != "" && r_ > 0) ? e / r_ : ""; xc = (ce != "" && cr > 0) ? ce / cr : ""
    print "| elastic (fig5) / rigid wall, " gn[j] " cells | " fmt(x, "%.2f") " (" fmt(e, "%.3f") " s / " fmt(r_, "%.3f") " s; CPU-time ratio " fmt(xc, "%.2f") ") | >= 3 | " (x == "" ? "n/a" : yn(x >= 3)) " |"
  }
  for (j = 1; j <= ns; j++) {
    e = v("fig5", "cells", "run", gn[j], rt6, "wall_median_s"); r_ = v("dragoff", "cells", "run", gn[j], rt6, "wall_median_s")
    ce = v("fig5", "cells", "run", gn[j], rt6, "cpu_median_s"); cr = v("dragoff", "cells", "run", gn[j], rt6, "cpu_median_s")
    x = (e != "" && r_ > 0) ? e / r_ : ""; xc = (ce != "" && cr > 0) ? ce / cr : ""
    print "| drag nonlinear (fig5) / drag off wall, " gn[j] " cells | " fmt(x, "%.2f") " (" fmt(e, "%.3f") " s / " fmt(r_, "%.3f") " s; CPU-time ratio " fmt(xc, "%.2f") ") | > 1 | " (x == "" ? "n/a" : yn(x > 1)) " |"
  }
  mx = 0; mc = ""
  for (i = 1; i <= ncase; i++) { r_ = v(cs[i], "cells", "run", nmax, rt6, "peak_rss_kB"); if (r_ + 0 > mx) { mx = r_ + 0; mc = cs[i] } }
  print "| peak RSS at " nmax " cells, largest over the cases | " sprintf("%.1f MB (%s)", mx * 1.024e-3, mc) " | < 50 MB | " ((mx == 0 || nmax != 16384) ? "n/a" : yn(mx * 1024 < 50e6)) " |"
  # output writing share at nmax
  P = "fig5_" nmax; cat = "output writing (writer; formatting; stdio; kernel write)"
  share = pc[P, cat]; tot = ps[P, "TOTAL (softlevel process; on-CPU)"]
  fs = ps[P, "syscall fsync (wall; strace -w)"] + ps[P, "syscall fdatasync (wall; strace -w)"]
  w = v("fig5", "cells", "run", nmax, rt6, "wall_median_s"); cpuw = v("fig5", "cells", "run", nmax, rt6, "cpu_median_s")
  est = (share != "" && w > 0) ? (share / 100 * cpuw + fs) / w : ""
  lw = v("fig5", "io", "linear", nmax, rt6, "wall_median_s"); bound = (lw != "" && w > 0) ? lw / w : ""
  print "| output writing (6 output times + t = 0, " nmax " cells), share of the fig5 run | " fmt(est * 100, "%.1f %%") " estimate; upper bound " fmt(bound * 100, "%.1f %%") " | < 10 % | " (est == "" ? "n/a" : yn(est < 0.10)) " |"
  print ""
  # Why the elastic/rigid ratio falls short, with the step counts of this run.
  se = v("fig5", "cells", "run", base, rt6, "steps"); sr = v("rigid", "cells", "run", base, rt6, "steps")
  tpe = v("fig5", "cells", "run", base, rt6, "time_per_step_ms"); tpr = v("rigid", "cells", "run", base, rt6, "time_per_step_ms")
  print "**Elastic / rigid >= 3: what was tried and what limits it.** A rigid deck makes no"
  print "transforms and no drag solve, and its preconditioner is the exact local Jacobian. But it"
  print "takes more steps (" se " elastic, " sr " rigid at " base " cells: the elastic filter softens the"
  print "grid-scale stiffness), and the rest of a step (CVODE, GMRES, the KLU solve, the stencil) is"
  print "the same machinery in both, so the cost per step differs only by " fmt(tpe / tpr, "%.1f") "x (" fmt(tpe, "%.3f") " ms"
  print "against " fmt(tpr, "%.3f") " ms, end to end). Start-up (the UDUNITS-2 database, about 15 ms) and"
  print "output writing are common to both. The elastic path was made about three times faster"
  print "(optimised vector kernels, real-FFT transforms, the cosine-corrected preconditioner), which"
  print "is what narrowed the ratio. Tried for the rigid case: the matrix-based Newton solver of CVODE with"
  print "SUNLinSol_KLU and the exact Jacobian (no Krylov at all) took about 1.7 times more steps and was"
  print "no faster; more frequent preconditioner set-ups (CVodeSetLSetupFrequency 1 to 10) were no faster."
  print ""
  print "How the output share is measured: (a) **estimate** = (on-CPU share of samples whose call"
  print "chain passes through `sl_writer_*`/`sl_output_*` in the perf profile of the " nmax "-cell run, " fmt(share, "%.2f") " %,"
  print "times the median CPU time of the run, " fmt(cpuw, "%.3f") " s, plus the wall time spent inside `fsync`, " fmt(fs, "%.4f") " s,"
  print "measured with `strace -w -c`) / the median wall time, " fmt(w, "%.3f") " s; (b) **upper bound** = median wall"
  print "time of `softlevel linear` on the same deck (" fmt(lw, "%.3f") " s), which writes the same files at the same"
  print "times but replaces the integration by the cheap linear Fourier solution, over the wall time of `run`."
  print "The bound includes process start and the Fourier evaluation, so it overstates the share."
  for (i = 1; i <= ncase; i++) if (cs[i] in bad) print "\n**Failed points** " cs[i] ":" bad[cs[i]]
  print ""

  # ------------------------------------------------------------------ profile
  print "## Where the time goes (perf)"
  print ""
  print "`perf record -e cpu-clock --call-graph dwarf` over the default deck (several runs in one"
  print "recording) and over the same deck at " nmax " cells; each sample counted once, by the first"
  print "matching rule (bench/profile.sh): call chain through the output writer; start-up/exit;"
  print "else by the leaf function: FFTW library, the DCT pre/post-processing around it"
  print "(elastic.c), KLU, SUNDIALS under SPGMR, other SUNDIALS (CVODE), softlevel by source file,"
  print "libc/libm, kernel. Percent of the on-CPU samples of the softlevel process."
  print ""
  print "| category | default deck (2048 cells) | " nmax " cells |"
  print "|---|---|---|"
  for (i = 1; i <= npcat; i++) print "| " pcat[i] " | " fmt(pc["fig5_2048", pcat[i]], "%.1f %%") " | " fmt(pc[P, pcat[i]], "%.1f %%") " |"
  print "| *on-CPU time sampled* | " fmt(ps["fig5_2048", "TOTAL (softlevel process; on-CPU)"], "%.2f s") " | " fmt(tot, "%.2f s") " |"
  print ""
  print "FFT work in total (FFTW + DCT wrappers): " fmt(pc["fig5_2048", "FFTW transforms (libfftw3)"] + pc["fig5_2048", "DCT pre/post-processing around FFTW (elastic.c)"], "%.1f %%") " at 2048 cells, " fmt(pc[P, "FFTW transforms (libfftw3)"] + pc[P, "DCT pre/post-processing around FFTW (elastic.c)"], "%.1f %%") " at " nmax "."
  print "SUNDIALS in total (CVODE + SPGMR, mostly N_Vector dot products and weighted norms): " fmt(pc["fig5_2048", "SUNDIALS SPGMR (Gram-Schmidt; vector kernels)"] + pc["fig5_2048", "SUNDIALS CVODE (BDF; Newton; norms; vector kernels)"], "%.1f %%") " and " fmt(pc[P, "SUNDIALS SPGMR (Gram-Schmidt; vector kernels)"] + pc[P, "SUNDIALS CVODE (BDF; Newton; norms; vector kernels)"], "%.1f %%") "."
  print ""

  # ------------------------------------------------------------------ sweeps
  print "## rtol sweep (" rtolcells " cells, default scheme) - bench/rtol_sweep.png"
  print ""
  print "![rtol sweep](../bench/rtol_sweep.png)"
  print ""
  print "`err` = max over x and the output times (t > 0) of |h - h_ref| in units of h2: for the"
  print "linearised case against `softlevel linear` on the same grid; for fig5 against its converged"
  print "reference (above); for the others against a run at rtol " refrt " on " refn " cells (default scheme),"
  print "restricted to the coarse grid by averaging the fine cells"
  print "of each coarse cell (bench/sl_err.c), so it contains the spatial error of the " rtolcells "-cell grid."
  print "`err_t` = the same against a run at rtol " refrt " on the same grid: the time-integration error alone."
  print ""
  print "| case | rtol | wall [s] | steps | Newton | Krylov | Krylov/Newton | err [h2] | err_t [h2] |"
  print "|---|---|---|---|---|---|---|---|---|"
  for (i = 1; i <= ncase; i++) for (j = 1; j <= nr; j++) {
    c = cs[i]; r = rl[j]
    print "| " c " | " r " | " fmt(v(c, "rtol", "run", rtolcells, r, "wall_median_s"), "%.3f") " | " v(c, "rtol", "run", rtolcells, r, "steps") " | " v(c, "rtol", "run", rtolcells, r, "newton_iters") " | " v(c, "rtol", "run", rtolcells, r, "krylov_iters") " | " fmt(v(c, "rtol", "run", rtolcells, r, "krylov_per_newton"), "%.2f") " | " fmt(v(c, "rtol", "run", rtolcells, r, "err_max_h2"), "%.2e") " | " fmt(v(c, "rtol", "run", rtolcells, r, "err_samegrid_max_h2"), "%.2e") " |"
  }
  print ""
  print "## Cells sweep (rtol 1e-6, default scheme, the deck\047s six output times)"
  print ""
  print "`err` as above; at " refn " cells the nonlinear cases other than fig5 are compared with the reference on the"
  print "same grid (time error only); for a coarse grid the difference to the fine reference"
  print "estimates its spatial error."
  print ""
  print "| case | cells | wall [s] | time/step [ms] | steps | Krylov/Newton | peak RSS [MB] | err [h2] |"
  print "|---|---|---|---|---|---|---|---|"
  for (i = 1; i <= ncase; i++) for (j = 1; j <= nc; j++) {
    c = cs[i]; n = cl[j]
    print "| " c " | " n " | " fmt(v(c, "cells", "run", n, rt6, "wall_median_s"), "%.3f") " | " fmt(v(c, "cells", "run", n, rt6, "time_per_step_ms"), "%.3f") " | " v(c, "cells", "run", n, rt6, "steps") " | " fmt(v(c, "cells", "run", n, rt6, "krylov_per_newton"), "%.2f") " | " fmt(v(c, "cells", "run", n, rt6, "peak_rss_kB") * 1.024e-3, "%.1f") " | " fmt(v(c, "cells", "run", n, rt6, "err_max_h2"), "%.2e") " |"
  }
  print ""
  print "## How it was measured"
  print ""
  print "- Cases: decks generated from inputs/paper_fig5.deck (into the scratch directory):"
  print "  **fig5** (elastic, nonlinear mobility and drag), **linearised** (mobility = linear,"
  print "  drag = linear), **rigid** (type = rigid, no other substrate keys), **verysoft** (mu = 1 kPa),"
  print "  **dragoff** (drag = off)."
  print "- Each point: one untimed warm-up run (its outputs give the solver counters and the error),"
  print "  then " reps " timed runs of `softlevel run DECK -o DIR --force -q`. Wall = bash `$EPOCHREALTIME`"
  print "  around the child process (end to end); CPU = user + system of the child (bash `time`);"
  print "  peak RSS = largest `peak_rss_kB` (getrusage) of summary.json over the timed runs."
  print "  bench/results.csv also has the in-process `wall_s`/`cpu_s` medians and every counter."
  print "- Time per step = median end-to-end wall / steps, so it includes start-up and output."
  print "- Errors: bench/sl_err.c (built as build/sl_err by the Makefile), see above."
  print "- Work-precision, default runs, references and the cost sweep (issue 13): decks generated"
  print "  from inputs/paper_fig5.deck (fig5) and inputs/hard/<deck>.deck by replacing `[grid] cells`,"
  print "  `[solver] rtol`, `[time] outputs` and writing `[grid] order = 2 | 4` (bench/bench.sh, edit_deck);"
  print "  the default runs use the deck file as it is. softlevel 0.1.0 is commit d168b41 of this"
  print "  repository, extracted with `git archive` into build/v0.1.0-src and built there with its own"
  print "  Makefile (same compiler and flags); it runs the same generated decks (without the order line)."
  print "  From " big_cells " cells there is no warm-up run and " big_reps " timed run(s) per point."
  print "- Output files of the runs are written under build/bench on the same file system as the"
  print "  project output directory."
}' "$RES"

# ---------------------------------------------------------------------- the pseudo-spectral peer
# bench/spectral.csv (bench/spectral.sh) next to softlevel's order-4 points of the same decks
# and references: for each peer point the cheapest softlevel point at least as accurate.
[ -n "$SPEC" ] && [ -s "$SPEC" ] && awk -F, '
FNR == 1 { file++; for (i = 1; i <= NF; i++) c[file, $i] = i; next }
file == 1 { if ($c[1, "scheme"] == "o4" && $c[1, "sweep"] == "wp" && $c[1, "status"] == "ok" && $c[1, "err_max_h2"] != "") {
    n++; sc[n] = $c[1, "case"]; se[n] = $c[1, "err_max_h2"]; sw[n] = $c[1, "wall_median_s"]; su[n] = $c[1, "cpu_median_s"]
    sn[n] = $c[1, "cells"]; sr[n] = $c[1, "rtol"] }
  next }
{ m++; pc[m] = $c[2, "case"]; pn[m] = $c[2, "modes"]; pr[m] = $c[2, "rtol"]; pj[m] = $c[2, "jac"]; ps[m] = $c[2, "status"]
  pw[m] = $c[2, "wall_s"]; pu[m] = $c[2, "cpu_s"]; pe[m] = $c[2, "err_max_h2"]; pt[m] = $c[2, "err_t_at_max_s"]
  pst[m] = $c[2, "steps"]; pje[m] = $c[2, "jac_evals"]; pl[m] = $c[2, "load_1min"] }
END {
  print ""
  print "## A peer: the same equations by a pseudo-spectral method of lines - bench/spectral.csv"
  print ""
  print "bench/spectral.c: the cosine coefficients of Delta on the domain (zero flux at the ends),"
  print "the filter, pressure and u_s mode by mode from the layer\047s Green\047s functions (the"
  print "library\047s), the products H^3 dp/dx and H du_s/dt at 3/2 as many midpoints as modes (FFTW"
  print "DCT/DST, the 2/3 rule), the drag\047s implicit rate by a fixed point; CVODE BDF with a dense"
  print "difference-quotient Jacobian in modal space. Same decks, same converged references and the"
  print "same error (max over x at every output time, point values at the reference\047s centres);"
  print "wall and CPU of its set-up and solve (without reading the reference), the machine\047s load"
  print "when it ran (CPU is the fairer column when the load was high). Right: the cheapest"
  print "order-4 softlevel point (bench/results.csv, sweep `wp`, end-to-end wall and CPU) with an"
  print "error at most the peer\047s. The rows `linearised` check the peer itself: inputs/fig5_linearised.deck"
  print "against the exact linear solution (`softlevel linear`, 8192 points; no softlevel column)."
  print ""
  print "| deck | modes | rtol | Jacobian | wall [s] | CPU [s] | steps | Jacobians | error [h2] | at t [s] | load | softlevel: cells, rtol | wall [s] | CPU [s] | error [h2] |"
  print "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  for (k = 1; k <= m; k++) {
    if (ps[k] != "ok") { print "| " pc[k] " | " pn[k] " | " pr[k] " | " pj[k] " | failed | | | | | | " pl[k] " | | | | |"; continue }
    b = 0
    if (pc[k] != "linearised") for (i = 1; i <= n; i++) if (sc[i] == pc[k] && se[i] + 0 <= pe[k] + 0 && (b == 0 || sw[i] + 0 < sw[b] + 0)) b = i
    sl = b ? sn[b] ", " sr[b] " | " sprintf("%.3f", sw[b]) " | " sprintf("%.3f", su[b]) " | " sprintf("%.2e", se[b]) : (pc[k] == "linearised" ? "(exact linear solution) | | | " : "none as accurate | | | ")
    print "| " pc[k] " | " pn[k] " | " pr[k] " | " pj[k] " | " sprintf("%.3f", pw[k]) " | " sprintf("%.3f", pu[k]) " | " pst[k] " | " pje[k] " | " sprintf("%.2e", pe[k]) " | " pt[k] " | " pl[k] " | " sl " |"
  }
}' "$RES" "$SPEC"
# ---------------------------------------------------------------------- the set-aside physics
# Sweeps phys, physref, physdef, physchk of bench/results.csv (bench/physics.sh): error
# against CPU time for the physics of issue 18, bench/work_precision_physics.png.
grep -q ',physref,' "$RES" && awk -F, -v refs="$(m ref_scheme)" -v cref_rtol="$(m cref_rtol)" \
  -v pcells="$(m phys_cells)" -v prtols="$(m phys_rtols)" -v pref="$(m phys_ref_cells)" \
  -v pwidth="$(m phys_width)" -v vcells="$(m phys_visc_cells)" -v vscells="$(m phys_viscs_cells)" \
  -v vref="$(m phys_visc_ref_cells)" -v vouts="$(m phys_visc_outputs)" -v pel="$(m phys_elapsed_s)" \
  -v elapsed="$(m bench_elapsed_s)" "$REFLINE"'
function g(k, col) { return val[k, col] }
function fmt(x, f) { return (x == "") ? "n/a" : sprintf(f, x) }
function ok(k) { return g(k, "status") == "ok" }
function sname(s) { return (s == "o2") ? "order 2" : (s == "o4") ? "order 4" : (s == "def") ? "deck as generated" : s }
NR == 1 { for (i = 1; i <= NF; i++) H[i] = $i; next }
$3 ~ /^phys/ { k = ++nrow; for (i = 1; i <= NF; i++) val[k, H[i]] = $i }
END {
  ncs = split("nu03 curvs curvrs", CS, " ")
  desc["nu03"] = "compressible layer: `[substrate] poisson = 0.3`, `[model] drag = off` (the lubrication drag needs an incompressible layer: deck_check)"
  desc["curvs"] = "full curvature: `[model] curvature = full`, soft layer, from `[initial] shape = smooth_step`, `width = " pwidth "`"
  desc["curvrs"] = "full curvature on a rigid substrate, the same start"
  print ""
  print "## The physics the paper set aside, at order 4 - bench/work_precision_physics.png"
  print ""
  print "![work-precision of the set-aside physics](../bench/work_precision_physics.png)"
  print ""
  print "The relaxed assumptions of issue 18 measured as the work-precision decks are (bench/physics.sh):"
  print "decks generated from inputs/paper_fig5.deck; for `softlevel run` every (cells, rtol) of cells {" pcells "}"
  print "x rtol {" prtols "} at order 2 and 4, the error against a converged reference of the same physics"
  print "by the same code (" sname(refs) ", " pref " cells, rtol " cref_rtol "), cell averages compared as above. Work is"
  print "the **median CPU time** (user + system of the process, end to end), which a loaded machine"
  print "inflates less than the wall time (both are in bench/results.csv). This section took " fmt(pel, "%d s") " of the"
  print "bench" (elapsed != "" ? " (" elapsed " s in all)" : "") "."
  print ""
  for (i = 1; i <= ncs; i++) print "- **" CS[i] "**: " desc[CS[i]] "."
  print "- **viscq**, **viscm**: `[model] liquid = stokes`, `[substrate] response = viscous` (undeformed start),"
  print "  `softlevel linear` from the sharp step on +-100 um, outputs " vouts ": by the step\047s quadrature"
  print "  (infinite line; viscq) and by the exact finite-domain cosine series from the same step given as"
  print "  a profile (viscm), each the other\047s reference point by point on the same grid."
  print "- **viscs**: the same physics by the cosine series from the smooth step (width " pwidth "), +-20 um,"
  print "  the deck\047s six outputs, against itself on " vref " cells: its error is the sampling of the initial"
  print "  profile on the grid (the series is exact for the sampled state)."
  print ""
  print "The full curvature is measured from a smooth step: from the sharp step its first instants depend"
  print "on the grid (docs/model.md §15; `run` warns), so no grid converges there. `response = viscous`"
  print "exists in `softlevel linear` only (Stokes), which solves each mode exactly: it has no tolerance and"
  print "no time step, and its cost is the number of points times the quadrature nodes or modes."
  print ""
  # references
  print "### Converged references and their checks"
  print ""
  print "| case | run | cells | rtol | CPU [s] | steps | diff to the reference [h2] | at t [s] |"
  print "|---|---|---|---|---|---|---|---|"
  for (k = 1; k <= nrow; k++) if (g(k, "sweep") == "physref") {
    lab = (g(k, "err_reference") == "") ? "**reference**, " : ""
    lab = lab (g(k, "command") == "linear" ? "linear, cosine series" : sname(g(k, "scheme")))
    print "| " g(k, "case") " | " lab " | " g(k, "cells") " | " g(k, "rtol") " | " fmt(g(k, "cpu_median_s"), "%.2f") " | " g(k, "steps") " | " fmt(g(k, "err_max_h2"), "%.2e") " | " g(k, "err_t_at_max_s") " |"
  }
  print ""
  for (k = 1; k <= nrow; k++) ID[k] = k
  for (i = 1; i <= ncs; i++) {
    line = ref_check(CS[i], "physref", "", ID, nrow)
    if (line != "") print line
  }
  print ""
  print "Independent checks (sweep `physchk`): **nu03lin**, the compressible deck with `mobility = linear`,"
  print "its " sname(refs) " run (rtol " cref_rtol ") against `softlevel linear` on the same grid from the same step given as a"
  print "profile (nu03linm), which is then the exact finite-domain cosine series with the compressible"
  print "layer\047s kernels in closed form; viscq against viscm below. The full curvature has no independent"
  print "solution here (its tests check J v, mass and order 4 on smooth steps, tests/test_curvature.c)."
  print ""
  print "| case | run | cells | rtol | CPU [s] | against | diff [h2] | at t [s] |"
  print "|---|---|---|---|---|---|---|---|"
  for (k = 1; k <= nrow; k++) if (g(k, "sweep") == "physchk" && g(k, "command") == "run")
    print "| " g(k, "case") " | " sname(g(k, "scheme")) " | " g(k, "cells") " | " g(k, "rtol") " | " fmt(g(k, "cpu_median_s"), "%.2f") " | linear, cosine series, same grid | " fmt(g(k, "err_max_h2"), "%.2e") " | " g(k, "err_t_at_max_s") " |"
  print ""
  # fronts
  print "### Work-precision fronts (softlevel run)"
  print ""
  print "Per case and order the front (points that no cheaper point of the series beats, by CPU time),"
  print "and the deck as generated (order 4, 2048 cells, `rtol = auto`). All points: sweep `phys`."
  print ""
  print "| case | series | cells | rtol | CPU [s] | wall [s] | error [h2] | at t [s] | steps | Krylov/Newton |"
  print "|---|---|---|---|---|---|---|---|---|---|"
  for (i = 1; i <= ncs; i++) {
    d = CS[i]
    for (k = 1; k <= nrow; k++) if (g(k, "case") == d && g(k, "sweep") == "physdef")
      print "| " d " | deck as generated (order " g(k, "grid_order") ") | " g(k, "cells") " | " g(k, "rtol") " | " fmt(g(k, "cpu_median_s"), "%.3f") " | " fmt(g(k, "wall_median_s"), "%.3f") " | " fmt(g(k, "err_max_h2"), "%.2e") " | " g(k, "err_t_at_max_s") " | " g(k, "steps") " | " fmt(g(k, "krylov_per_newton"), "%.2f") " |"
    split("o2 o4", WS, " ")
    for (j = 1; j <= 2; j++) {
      s = WS[j]; np = 0; delete pk_
      for (k = 1; k <= nrow; k++) if (g(k, "case") == d && g(k, "scheme") == s && g(k, "sweep") == "phys" && ok(k) && g(k, "err_max_h2") != "") pk_[++np] = k
      for (a = 2; a <= np; a++) { x = pk_[a]; b = a - 1; while (b > 0 && g(pk_[b], "cpu_median_s") + 0 > g(x, "cpu_median_s") + 0) { pk_[b + 1] = pk_[b]; b-- } pk_[b + 1] = x }
      be = ""
      for (a = 1; a <= np; a++) {
        k = pk_[a]
        if (be != "" && g(k, "err_max_h2") + 0 >= be + 0) continue
        be = g(k, "err_max_h2")
        print "| " d " | " sname(s) " | " g(k, "cells") " | " g(k, "rtol") " | " fmt(g(k, "cpu_median_s"), "%.3f") " | " fmt(g(k, "wall_median_s"), "%.3f") " | " fmt(g(k, "err_max_h2"), "%.2e") " | " g(k, "err_t_at_max_s") " | " g(k, "steps") " | " fmt(g(k, "krylov_per_newton"), "%.2f") " |"
      }
      for (k = 1; k <= nrow; k++) if (g(k, "case") == d && g(k, "scheme") == s && g(k, "sweep") == "phys" && !ok(k))
        print "| " d " | " sname(s) " | " g(k, "cells") " | " g(k, "rtol") " | failed: " g(k, "status") " | | | | | |"
    }
  }
  print ""
  print "Cheapest point reaching an error, order 2 against order 4 (CPU time):"
  print ""
  print "| case | error <= [h2] | order 2: CPU [s] (cells, rtol) | order 4: CPU [s] (cells, rtol) | order 2 / order 4 |"
  print "|---|---|---|---|---|"
  nt = split("1e-3 1e-4 1e-5 1e-6", TH, " ")
  for (i = 1; i <= ncs; i++) for (t = 1; t <= nt; t++) {
    d = CS[i]; delete bk
    for (j = 1; j <= 2; j++) {
      s = WS[j]; bk[s] = ""
      for (k = 1; k <= nrow; k++) if (g(k, "case") == d && g(k, "scheme") == s && g(k, "sweep") == "phys" && ok(k) && g(k, "err_max_h2") != "" && g(k, "err_max_h2") + 0 <= TH[t] + 0 && (bk[s] == "" || g(k, "cpu_median_s") + 0 < g(bk[s], "cpu_median_s") + 0)) bk[s] = k
    }
    c2 = (bk["o2"] == "") ? "none measured" : sprintf("%.3f (%d, %s)", g(bk["o2"], "cpu_median_s"), g(bk["o2"], "cells"), g(bk["o2"], "rtol"))
    c4 = (bk["o4"] == "") ? "none measured" : sprintf("%.3f (%d, %s)", g(bk["o4"], "cpu_median_s"), g(bk["o4"], "cells"), g(bk["o4"], "rtol"))
    q = (bk["o2"] != "" && bk["o4"] != "" && g(bk["o4"], "cpu_median_s") > 0) ? sprintf("%.1f", g(bk["o2"], "cpu_median_s") / g(bk["o4"], "cpu_median_s")) : "n/a"
    print "| " d " | " TH[t] " | " c2 " | " c4 " | " q " |"
  }
  print ""
  # the response time in linear
  print "### The layer\047s response time (`softlevel linear`, Stokes)"
  print ""
  print "| case | method | cells | outputs | CPU [s] | wall [s] | against | error [h2] | at t [s] |"
  print "|---|---|---|---|---|---|---|---|---|"
  for (k = 1; k <= nrow; k++) {
    c = g(k, "case"); if (c !~ /^visc/ || g(k, "sweep") != "phys") continue
    me = (c == "viscq") ? "step, quadrature, +-100 um" : (c == "viscm") ? "step, cosine series, +-100 um" : "smooth step, cosine series, +-20 um"
    ag = (c == "viscq") ? "viscm, same grid" : (c == "viscm") ? "viscq, same grid" : "viscs on " vref " cells"
    ou = (g(k, "outputs") == "few") ? vouts : "the deck\047s six"
    print "| " c " | " me " | " g(k, "cells") " | " ou " | " fmt(g(k, "cpu_median_s"), "%.3f") " | " fmt(g(k, "wall_median_s"), "%.3f") " | " ag " | " fmt(g(k, "err_max_h2"), "%.2e") " | " g(k, "err_t_at_max_s") " |"
  }
  print ""
  print "The quadrature and the cosine series are two exact evaluations of the same solution: their"
  print "difference is round-off and the domain\047s ends (the series is the finite domain\047s, the quadrature"
  print "the infinite line\047s; on +-20 um the ends differ visibly, so these rows use +-100 um, and start"
  print "at 100 s, where the Stokes step\047s edge, of width gamma t/(2 eta) (6 nm at 1 s on Fig. 5), is"
  print "resolved by every grid). From a sampled profile (viscs) the error is that of the sampling,"
  print "of the cell size\047s order seen in the table: the series is exact for the staircase of cell averages it is given."
}' "$RES"
exit 0
