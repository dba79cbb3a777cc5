/*
 * test_scene.c - `check`'s scene report (sl_scene.h): the estimates against
 * full runs of the deck's grid (the nonlinear mobility and the elasticity of
 * the default deck, within a factor of 2; tests/verify/scene.sh does every
 * effect on four scenes), the droppable verdicts against [check] tolerance,
 * the rigid substrate's zeros, the assumption warnings, and the JSON of
 * `softlevel check --json` (every key, valid even for a path that is not
 * UTF-8).
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cJSON.h>

#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_linear.h"
#include "sl_scene.h"
#include "support.h"

#define DECK "inputs/paper_fig5.deck"

static sl_params load(const char *const *sets, int n)
{
  sl_params p = {0};
  int rc = sl_deck_load_set(DECK, sets, n, &p, NULL, 0);
  cr_assert_eq(rc, SL_OK, "%s", sl_error_message());
  return p;
}

static double max_h2(const sl_params *p, const double *a, const double *b)
{
  double m = 0;
  for (size_t i = 0; i < p->n_outputs * (size_t)p->cells; i++)
    m = fmax(m, fabs(a[i] - b[i]) / p->h2);
  return m;
}

Test(scene, estimates_within_a_factor_2_of_full_runs, .timeout = 120)
{
  sl_params p = load(NULL, 0);
  static sl_scene_report r;
  cr_assert_eq(sl_scene_assess(&p, &r), SL_OK, "%s", sl_error_message());
  double *h = run_h(&p);
  sl_params q = p;
  q.mobility = SL_MOBILITY_LINEAR;
  double *hm = run_h(&q);
  q = p;
  q.substrate = SL_SUBSTRATE_RIGID;
  double *hr = run_h(&q);
  double mob = max_h2(&p, h, hm), ela = max_h2(&p, h, hr);
  double em = r.e[SL_EFFECT_MOBILITY_NONLINEAR].max_h2, ee = r.e[SL_EFFECT_ELASTICITY].max_h2;
  fprintf(stderr,
          "scene: mobility_nonlinear %.3g h2 estimated, %.3g measured; elasticity "
          "%.3g, %.3g\n",
          em, mob, ee, ela);
  cr_expect(em > 0.5 * mob && em < 2 * mob, "mobility: %g estimated, %g measured", em, mob);
  cr_expect(ee > 0.5 * ela && ee < 2 * ela, "elasticity: %g estimated, %g measured", ee, ela);
  free(h);
  free(hm);
  free(hr);
}

/* [model] curvature (docs/model.md §15): check's estimate against full runs
 * of the deck's grid, curvature = full vs small_slope, on four scenes: Fig. 5,
 * its rigid film, a thick film on a stiffer layer, and the full curvature in
 * the deck (the estimate is then the same pair the other way round). */
Test(scene, curvature_within_a_factor_2_of_full_runs, .timeout = 240)
{
  const char *const scenes[4][6] = {
      {"grid.cells=512"},
      {"grid.cells=512", "substrate.type=rigid"},
      {"grid.cells=512", "film.h1=200 nm", "film.h2=395 nm", "substrate.mu=200 kPa",
       "time.outputs=0.1 s, 1 s, 10 s, 100 s"},
      {"grid.cells=512", "model.curvature=full"},
  };
  const int nsets[4] = {1, 2, 5, 2};
  for (int k = 0; k < 4; k++) {
    sl_params p = load(scenes[k], nsets[k]);
    static sl_scene_report r;
    cr_assert_eq(sl_scene_assess(&p, &r), SL_OK, "%s", sl_error_message());
    sl_params a = p, b = p;
    a.curvature = SL_CURVATURE_FULL;
    b.curvature = SL_CURVATURE_SMALL_SLOPE;
    double *ha = run_h(&a), *hb = run_h(&b);
    double meas = max_h2(&p, ha, hb), est = r.e[SL_EFFECT_CURVATURE].max_h2;
    fprintf(stderr, "scene %d: curvature %.3g h2 estimated, %.3g measured; stokes %.3g\n", k, est,
            meas, r.e[SL_EFFECT_STOKES].max_h2);
    cr_expect(meas > 1e-5, "scene %d: a curvature effect to measure (%g h2)", k, meas);
    cr_expect(est > 0.5 * meas && est < 2 * meas, "scene %d: %g estimated, %g measured", k, est,
              meas);
    cr_expect_eq(r.e[SL_EFFECT_CURVATURE].in_deck, k == 3);
    free(ha);
    free(hb);
  }
}

/* The elasticity, wall_shear, stokes and response_time rows (linear
 * solutions evaluated on a window around the step, widened until the
 * differences at its edges are small) are the maxima of the differences over
 * the whole domain, on Fig. 5 at 1e5 s (the stokes maximum 4.6 um from the
 * step, past the first window of 2.7 um: fails without the widening), Fig. 5
 * with the wall shear in the deck, a thick film on a thin stiff layer and a
 * rigid film. */
Test(scene, linear_rows_are_the_whole_domain_maxima, .timeout = 120)
{
  const char *const scenes[4][5] = {
      {"grid.cells=1024", "time.outputs=1e5 s"},
      {"grid.cells=1024", "model.wall_shear=linear", "time.outputs=1 s, 1e3 s"},
      {"grid.cells=1024", "film.h1=395 nm", "film.h2=395 nm", "substrate.s0=1.5 um",
       "substrate.E=600 kPa"},
      {"grid.cells=1024", "substrate.type=rigid"},
  };
  const int nsets[4] = {2, 3, 5, 2};
  for (int k = 0; k < 4; k++) {
    sl_params p = load(scenes[k], nsets[k]);
    static sl_scene_report r;
    cr_assert_eq(sl_scene_assess(&p, &r), SL_OK, "%s", sl_error_message());
    sl_params s = p, l = p, v = p;
    s.liquid = SL_LIQUID_STOKES;
    v.liquid = SL_LIQUID_STOKES;
    v.response = SL_RESPONSE_VISCOUS;
    v.layer = SL_LAYER_UNDEFORMED;
    double st = linear_max_diff_h2(&p, &s, &l), est = r.e[SL_EFFECT_STOKES].max_h2;
    cr_log_info("scene %d: stokes %.12g reported, %.12g whole domain", k, est, st);
    cr_expect(fabs(est - st) <= 1e-9 * st, "scene %d: stokes %.15g reported, %.15g", k, est, st);
    if (p.substrate == SL_SUBSTRATE_RIGID) {
      cr_expect_eq(r.e[SL_EFFECT_RESPONSE_TIME].max_h2, 0.0);
      continue;
    }
    sl_params rg = p, on = p, off = p;
    rg.substrate = SL_SUBSTRATE_RIGID;
    rg.wall_shear = off.wall_shear = SL_WALL_SHEAR_OFF;
    on.wall_shear = SL_WALL_SHEAR_LINEAR;
    const int row[2] = {SL_EFFECT_ELASTICITY, SL_EFFECT_WALL_SHEAR};
    const double want[2] = {linear_max_diff_h2(&p, &p, &rg), linear_max_diff_h2(&p, &on, &off)};
    for (int j = 0; j < 2; j++) {
      double got = r.e[row[j]].max_h2;
      cr_log_info("scene %d: %s %.12g reported, %.12g whole domain", k, r.e[row[j]].name, got,
                  want[j]);
      cr_expect(fabs(got - want[j]) <= 1e-9 * want[j], "scene %d: %s %.15g reported, %.15g", k,
                r.e[row[j]].name, got, want[j]);
    }
    double rt = linear_max_diff_h2(&p, &v, &s), ert = r.e[SL_EFFECT_RESPONSE_TIME].max_h2;
    cr_log_info("scene %d: response_time %.12g reported, %.12g whole domain", k, ert, rt);
    cr_expect(fabs(ert - rt) <= 1e-9 * rt, "scene %d: response_time %.15g reported, %.15g", k, ert,
              rt);
  }
}

Test(scene, droppable_follows_the_tolerance, .timeout = 60)
{
  const char *loose[] = {"check.tolerance=0.1"}, *tight[] = {"check.tolerance=1e-6"};
  static sl_scene_report a, b;
  sl_params p = load(loose, 1);
  cr_assert_float_eq(p.check_tol, 0.1, 1e-15);
  cr_assert_eq(sl_scene_assess(&p, &a), SL_OK, "%s", sl_error_message());
  p = load(tight, 1);
  cr_assert_eq(sl_scene_assess(&p, &b), SL_OK, "%s", sl_error_message());
  for (int k = 0; k < SL_EFFECT_COUNT; k++) {
    if (!sl_scene_effect_shown(&p, k)) continue;
    const sl_effect *e = &a.e[k];
    cr_expect(isfinite(e->max_h2) && e->max_h2 >= 0, "%s: %g", e->name, e->max_h2);
    cr_expect_eq(e->droppable, e->max_h2 <= 0.1, "%s", e->name);
    cr_expect_eq(b.e[k].droppable, b.e[k].max_h2 <= 1e-6, "%s", e->name);
  }
  /* the mobility (~3e-2 h2) can go at 0.1 h2, not at 1e-6; the elasticity (~0.35) never */
  cr_expect(a.e[SL_EFFECT_MOBILITY_NONLINEAR].droppable);
  cr_expect(!b.e[SL_EFFECT_MOBILITY_NONLINEAR].droppable);
  cr_expect(!a.e[SL_EFFECT_ELASTICITY].droppable);
  /* the default is 1e-3 h2; 0 and a unit are refused */
  cr_expect_float_eq(load(NULL, 0).check_tol, 1e-3, 1e-18);
  const char *zero[] = {"check.tolerance=0"}, *unit[] = {"check.tolerance=1 nm"};
  sl_params q = {0};
  cr_expect_eq(sl_deck_load_set(DECK, zero, 1, &q, NULL, 0), SL_ERR_DECK);
  cr_expect(strstr(sl_error_message(), "[check] tolerance"), "%s", sl_error_message());
  cr_expect_eq(sl_deck_load_set(DECK, unit, 1, &q, NULL, 0), SL_ERR_DECK);
}

static int has_warning(const sl_scene_report *r, const char *what)
{
  for (int k = 0; k < r->nwarn; k++)
    if (strstr(r->warn[k], what)) return 1;
  return 0;
}

Test(scene, rigid_has_no_layer_terms_and_late_outputs_no_lubrication_warning, .timeout = 60)
{
  const char *sets[] = {"substrate.type=rigid", "time.outputs=1e5 s, 1e6 s"};
  sl_params p = load(sets, 2);
  static sl_scene_report r;
  cr_assert_eq(sl_scene_assess(&p, &r), SL_OK, "%s", sl_error_message());
  cr_expect_eq(r.e[SL_EFFECT_ELASTICITY].max_h2, 0.0);
  cr_expect_eq(r.e[SL_EFFECT_DRAG].max_h2, 0.0);
  cr_expect_eq(r.e[SL_EFFECT_WALL_SHEAR].max_h2, 0.0);
  cr_expect(!r.e[SL_EFFECT_ELASTICITY].in_deck);
  cr_expect(r.e[SL_EFFECT_MOBILITY_NONLINEAR].max_h2 > 1e-2);
  /* h0/w(1e5 s) = 0.21 */
  cr_expect(!has_warning(&r, "lubrication is not enough at the first output"));
  cr_expect(!has_warning(&r, "max|delta|"));
}

Test(scene, warns_where_the_model_assumptions_fail, .timeout = 60)
{
  /* the default deck: h0/w(1 s) = 3.7; a 200 nm film on a very soft layer:
   * max|delta| well above 0.3 h1 */
  static sl_scene_report r;
  sl_params p = load(NULL, 0);
  cr_assert_eq(sl_scene_assess(&p, &r), SL_OK, "%s", sl_error_message());
  cr_expect(has_warning(&r, "lubrication is not enough at the first output"));
  const char *soft[] = {"film.h1=200 nm", "film.h2=200 nm", "substrate.mu=3 kPa"};
  p = load(soft, 3);
  cr_assert_eq(sl_scene_assess(&p, &r), SL_OK, "%s", sl_error_message());
  cr_expect(has_warning(&r, "max|delta|"));
  /* a stiff layer at late times: none of the three */
  const char *stiff[] = {"substrate.mu=1 MPa", "time.outputs=1e5 s"};
  p = load(stiff, 2);
  cr_assert_eq(sl_scene_assess(&p, &r), SL_OK, "%s", sl_error_message());
  cr_expect(!has_warning(&r, "max|delta|"));
  cr_expect(!has_warning(&r, "slopes are not small"));
  cr_expect(!has_warning(&r, "lubrication is not enough at the first output"));
}

/* The ranking sentence: the set-aside assumptions above the tolerance and not
 * in the deck, largest first, each with its own effect's number; none when
 * the deck relaxes them all or none exceeds the tolerance. */
Test(scene, names_the_assumption_that_fails_first, .timeout = 120)
{
  static sl_scene_report r;
  sl_params p = load(NULL, 0);
  cr_assert_eq(sl_scene_assess(&p, &r), SL_OK, "%s", sl_error_message());
  const char *w = NULL;
  for (int i = 0; i < r.nwarn; i++)
    if (strstr(r.warn[i], "fails first")) w = r.warn[i];
  cr_assert(w, "no ranking sentence");
  const int cand[] = {SL_EFFECT_STOKES, SL_EFFECT_RESPONSE_TIME, SL_EFFECT_CURVATURE,
                      SL_EFFECT_WALL_SHEAR, SL_EFFECT_COMPRESSIBILITY};
  const char *prev = NULL;
  double prev_v = INFINITY;
  int named = 0;
  /* every candidate above the tolerance is named, in decreasing size */
  for (;;) {
    int best = -1;
    for (int i = 0; i < 5; i++) {
      const sl_effect *e = &r.e[cand[i]];
      if (e->in_deck || !(e->max_h2 > r.tol_h2) || e->max_h2 >= prev_v) continue;
      if (best < 0 || e->max_h2 > r.e[best].max_h2) best = cand[i];
    }
    if (best < 0) break;
    const char *at = strstr(w, r.e[best].name);
    cr_expect(at, "%s (%.3g h2) is not named: %s", r.e[best].name, r.e[best].max_h2, w);
    if (at && prev) cr_expect(at > prev, "%s before a larger one: %s", r.e[best].name, w);
    prev = at;
    prev_v = r.e[best].max_h2;
    named++;
  }
  cr_expect(named >= 2, "the default deck has %d assumptions above tolerance", named);
  cr_expect(strstr(w, r.e[SL_EFFECT_RESPONSE_TIME].name) != NULL);
  /* a loose tolerance: nothing to rank */
  const char *loose[] = {"check.tolerance=0.9"};
  p = load(loose, 1);
  cr_assert_eq(sl_scene_assess(&p, &r), SL_OK, "%s", sl_error_message());
  for (int i = 0; i < r.nwarn; i++) cr_expect(!strstr(r.warn[i], "fails first"), "%s", r.warn[i]);
}

/* `softlevel check DECK --json` on a copy of the deck whose name is not
 * UTF-8: one valid JSON object with every effect and key. */
Test(scene, check_json_is_valid_and_complete, .timeout = 60)
{
  const char *bin = bin_path();
  char *dir = make_tmpdir();
  char deck[512], cmd[2048], out[600];
  snprintf(deck, sizeof deck, "%s/odd \xff\"name.deck", dir);
  snprintf(out, sizeof out, "%s/out.json", dir);
  snprintf(cmd, sizeof cmd, "cp " DECK " '%s' && '%s' check '%s' --json > '%s'", deck, bin, deck,
           out);
  cr_assert_eq(system(cmd), 0, "%s", cmd);
  char *text = slurp(out);
  cr_assert(text, "no %s", out);
  cJSON *root = cJSON_Parse(text);
  cr_assert(root, "not JSON: %s", text);
  const cJSON *eff = cJSON_GetObjectItemCaseSensitive(root, "effects");
  const char *keys[] = {"elasticity", "drag",   "drag_nonlinear", "mobility_nonlinear",
                        "wall_shear", "stokes", "domain",         "grid",
                        "curvature"};
  for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
    const cJSON *e = cJSON_GetObjectItemCaseSensitive(eff, keys[k]);
    cr_assert(e, "no effect %s", keys[k]);
    cr_expect(cJSON_IsNumber(cJSON_GetObjectItemCaseSensitive(e, "max_h2")), "%s", keys[k]);
    cr_expect(cJSON_IsNumber(cJSON_GetObjectItemCaseSensitive(e, "nm")), "%s", keys[k]);
    cr_expect(cJSON_IsBool(cJSON_GetObjectItemCaseSensitive(e, "droppable")), "%s", keys[k]);
    cr_expect(cJSON_GetObjectItemCaseSensitive(e, "saves"), "%s", keys[k]);
    double h2 = cJSON_GetObjectItemCaseSensitive(e, "max_h2")->valuedouble;
    double nm = cJSON_GetObjectItemCaseSensitive(e, "nm")->valuedouble;
    cr_expect(fabs(nm - 120.0 * h2) <= 1e-9 * fabs(nm), "%s: %g nm for %g h2", keys[k], nm, h2);
  }
  cr_expect(cJSON_IsArray(cJSON_GetObjectItemCaseSensitive(root, "warnings")));
  const cJSON *d = cJSON_GetObjectItemCaseSensitive(root, "deck");
  cr_expect(cJSON_IsString(d) && strstr(d->valuestring, "\xef\xbf\xbd\"name.deck"), "deck: %s",
            cJSON_IsString(d) ? d->valuestring : "?");
  cJSON_Delete(root);
  free(text);
  rm_tmpdir(dir);
}

/* The grid runs and the run pairs on the cut of the domain around the step
 * (scene.c's banner, "Grid"): the grid row and the mobility row of Fig. 5 on
 * 1024 cells (cut: their `how` says so) against the same estimates from
 * runs of the whole domain, made here: Richardson from 256, 512 and 1024
 * cells, the restricted differences and the clamped observed order written
 * out again, and the 256-cell mobility pair.  rtol 1e-5 in the deck, which
 * the coarse runs keep (below their 2e-2 tolerance cap).  Measured: grid
 * 0.4 %, mobility 0.02 % from the whole domain's; a cut allowed to move h
 * by 40 times the tolerance (to 5 um) gives a mobility row 1.5 times too
 * large. */
Test(scene, grid_and_pairs_on_the_cut_match_the_whole_domain, .timeout = 120)
{
  const char *sets[] = {"grid.cells=1024", "solver.rtol=1e-5"};
  sl_params p = load(sets, 2);
  static sl_scene_report r;
  cr_assert_eq(sl_scene_assess(&p, &r), SL_OK, "%s", sl_error_message());
  const sl_effect *g = &r.e[SL_EFFECT_GRID], *m = &r.e[SL_EFFECT_MOBILITY_NONLINEAR];
  cr_assert(strstr(g->how, "on |x - x_step| <="), "no cut: %s", g->how);
  cr_assert(strstr(m->how, "on |x - x_step| <="), "no cut: %s", m->how);
  double *h[3];
  const long n[3] = {256, 512, 1024};
  for (int k = 0; k < 3; k++) {
    sl_params q = p;
    q.cells = n[k];
    h[k] = run_h(&q);
  }
  double want = 0.0;
  for (size_t k = 0; k < p.n_outputs; k++) {
    double d[2] = {0.0, 0.0}; /* |R h(2n) - h(n)|, n = 256 and 512 */
    for (int j = 0; j < 2; j++)
      for (long i = 0; i < n[j]; i++) {
        const double *f = h[j + 1] + k * (size_t)n[j + 1], *c = h[j] + k * (size_t)n[j];
        d[j] = fmax(d[j], fabs(0.5 * (f[2 * i] + f[2 * i + 1]) - c[i]));
      }
    double q = fmin(4.0, fmax(1.0, log2(d[0] / d[1])));
    want = fmax(want, d[1] / (pow(2.0, q) - 1.0) / p.h2);
  }
  sl_params a = p, b = p;
  a.cells = b.cells = 256;
  b.mobility = SL_MOBILITY_LINEAR;
  double *ha = run_h(&a), *hb = run_h(&b);
  double mob = max_h2(&a, ha, hb);
  cr_log_info("cut: grid %.6g h2, whole domain %.6g; mobility %.6g, %.6g", g->max_h2, want,
              m->max_h2, mob);
  cr_expect(fabs(g->max_h2 - want) <= 0.01 * want, "grid: %.6g on the cut, %.6g whole", g->max_h2,
            want);
  cr_expect(fabs(m->max_h2 - mob) <= 0.01 * mob, "mobility: %.6g on the cut, %.6g whole", m->max_h2,
            mob);
  for (int k = 0; k < 3; k++) free(h[k]);
  free(ha);
  free(hb);
}
