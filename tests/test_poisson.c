/*
 * [substrate] poisson end to end (docs/model.md §4, "A compressible layer"):
 * the deck key (range, units, the lines named, mu from E, the drag rule),
 * its echo in deck.ini and summary.json, `field`'s refusal, and the
 * linearised order-4 run against the exact finite-domain linear solution
 * (sl_linear_modal) on a compressible layer: fourth order.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_elastic.h"
#include "sl_grid.h"
#include "sl_stencil.h"
#include "sl_error.h"
#include "sl_field.h"
#include "sl_green.h"
#include "sl_linear.h"
#include "sl_restart.h"
#include "sl_scene.h"
#include "support.h"

/* The Fig. 5 film on +-20 um; sub: the [substrate] lines; model: [model]'s. */
static void deck_text(char *buf, size_t n, const char *sub, const char *model, long cells)
{
  snprintf(buf, n,
           "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
           "[substrate]\n%s\n[model]\n%s\n[grid]\nxmin = -20 um\nxmax = 20 um\ncells = %ld\n"
           "[time]\noutputs = 100 s, 1000 s\n[solver]\nrtol = 1e-10\n",
           sub, model, cells);
}

Test(poisson, deck_key_range_units_and_lines)
{
  char d[2048];
  sl_params p = {0};
  deck_text(d, sizeof d, "mu = 25 kPa\ns0 = 2 um", "", 256);
  cr_assert_eq(load_text(d, &p), SL_OK, "%s", sl_error_message());
  cr_expect_eq(p.poisson, 0.5, "the default is the incompressible layer");
  /* E: mu = E/(2 (1 + nu)); E/3 to the bit at the default */
  deck_text(d, sizeof d, "E = 75.3 kPa\ns0 = 2 um", "", 256);
  cr_assert_eq(load_text(d, &p), SL_OK);
  cr_expect_eq(p.mu, 75.3e3 / 3.0);
  deck_text(d, sizeof d, "E = 75.3 kPa\ns0 = 2 um\npoisson = 0.385", "drag = off", 256);
  cr_assert_eq(load_text(d, &p), SL_OK, "%s", sl_error_message());
  cr_expect_eq(p.poisson, 0.385);
  cr_expect(fabs(p.mu - 75.3e3 / 2.77) <= 1e-12 * p.mu, "mu = %.17g", p.mu);
  /* the ends are allowed */
  deck_text(d, sizeof d, "mu = 25 kPa\ns0 = 2 um\npoisson = 0", "drag = off", 256);
  cr_expect_eq(load_text(d, &p), SL_OK, "%s", sl_error_message());
  /* bad values name line 9 (the poisson line) */
  const char *bad[] = {"-0.01", "0.5000001", "0.3 Pa", "0.3 m", "lots", "nan"};
  const char *want[] = {
      "[0, 0.5]", "[0, 0.5]", "without a unit", "without a unit", "dimensionless number",
      "poisson"};
  for (int i = 0; i < 6; i++) {
    char sub[128];
    snprintf(sub, sizeof sub, "mu = 25 kPa\ns0 = 2 um\npoisson = %s", bad[i]);
    deck_text(d, sizeof d, sub, "drag = off", 256);
    cr_expect_neq(load_text(d, &p), SL_OK, "poisson = %s accepted", bad[i]);
    const char *m = sl_error_message();
    cr_expect(strstr(m, ":9: [substrate] poisson") && strstr(m, want[i]), "%s: %s", bad[i], m);
  }
  /* with a rigid substrate the key is refused, like every [substrate] key */
  snprintf(d, sizeof d,
           "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
           "[substrate]\ntype = rigid\npoisson = 0.3\n[time]\noutputs = 1 s\n");
  cr_expect_neq(load_text(d, &p), SL_OK);
  cr_expect(strstr(sl_error_message(), "poisson"), "%s", sl_error_message());
}

/* The lubrication drag is ill-posed on a compressible layer: drag = off is
 * required (naming the poisson line), liquid = stokes needs nothing. */
Test(poisson, drag_rule)
{
  char d[2048];
  sl_params p = {0};
  const char *drags[] = {"", "drag = linear", "drag = nonlinear"};
  for (int i = 0; i < 3; i++) {
    deck_text(d, sizeof d, "mu = 25 kPa\ns0 = 2 um\npoisson = 0.3", drags[i], 256);
    cr_expect_neq(load_text(d, &p), SL_OK, "'%s' accepted", drags[i]);
    cr_expect(strstr(sl_error_message(), "poisson = 0.3: expected [model] drag = off"), "%s",
              sl_error_message());
  }
  deck_text(d, sizeof d, "mu = 25 kPa\ns0 = 2 um\npoisson = 0.3", "liquid = stokes", 256);
  cr_expect_eq(load_text(d, &p), SL_OK, "%s", sl_error_message());
  /* the linear solutions refuse it too when given parameters directly */
  sl_linear *L = NULL;
  p.liquid = SL_LIQUID_LUBRICATION;
  cr_expect_eq(sl_linear_create(&L, &p), SL_ERR_INVALID);
  cr_expect(strstr(sl_error_message(), "ill-posed"), "%s", sl_error_message());
  p.drag = SL_DRAG_OFF;
  cr_expect_eq(sl_linear_create(&L, &p), SL_OK, "%s", sl_error_message());
  sl_linear_destroy(&L);
  deck_text(d, sizeof d, "mu = 25 kPa\ns0 = 2 um\npoisson = 0.5", "", 256);
  cr_expect_eq(load_text(d, &p), SL_OK, "%s", sl_error_message());
}

static char *slurp_in(const char *dir, const char *name)
{
  char *path = join(dir, name), *s = slurp(path);
  cr_assert(s, "cannot read %s", path);
  free(path);
  return s;
}

/* deck.ini and summary.json carry poisson; deck.ini loads back to the same
 * parameters; a restart needs the same poisson; `field` writes its field. */
Test(poisson, echoed_restart_and_field)
{
  char d[2048];
  sl_params p = {0}, q = {0};
  deck_text(d, sizeof d, "E = 61 kPa\ns0 = 2 um\npoisson = 0.31", "drag = off", 64);
  cr_assert_eq(load_text(d, &p), SL_OK, "%s", sl_error_message());
  p.n_outputs = 1;
  char *dir = make_tmpdir(), *res = join(dir, "res");
  run_params(&p, res, 0, NULL);
  char *ini = slurp_in(res, "deck.ini"), *sum = slurp_in(res, "summary.json");
  cr_expect(strstr(ini, "\npoisson   = 0.31\n"), "deck.ini:\n%s", ini);
  cr_expect(strstr(sum, "\"poisson\":\t0.31") || strstr(sum, "\"poisson\": 0.31"), "%s", sum);
  char *ipath = join(res, "deck.ini");
  cr_assert_eq(sl_deck_load(ipath, &q), SL_OK, "%s", sl_error_message());
  cr_expect_eq(q.poisson, p.poisson);
  cr_expect_eq(q.mu, p.mu);
  /* a restart needs the same layer */
  double D[64], t0;
  cr_expect_eq(sl_restart_state(res, NAN, &p, D, &t0), SL_OK, "%s", sl_error_message());
  sl_params r = p;
  r.poisson = 0.5;
  cr_expect_eq(sl_restart_state(res, NAN, &r, D, &t0), SL_ERR_DECK);
  cr_expect(strstr(sl_error_message(), "[substrate] poisson differs"), "%s", sl_error_message());
  /* field: the compressible interior, its surface the run's delta and u_s */
  cr_expect_eq(sh(dir, "%s field %s", bin_path(), res), 0);
  char *fc = slurp_in(res, "field.csv");
  free(fc);
  free(ipath);
  free(ini);
  free(sum);
  free(res);
  rm_tmpdir(dir);
}

/* h and delta of the linearised order-4 run (mobility linear, drag off,
 * poisson 0.3, E given) on cells cells at 100 s and 1000 s, against the exact
 * cosine-mode solution of the same linear equation on the same domain from
 * the same sharp step: max error in units of h2. */
static double modal_error(long cells)
{
  char d[2048];
  sl_params p = {0};
  deck_text(d, sizeof d, "E = 65 kPa\ns0 = 2 um\npoisson = 0.3", "mobility = linear\ndrag = off",
            cells);
  cr_assert_eq(load_text(d, &p), SL_OK, "%s", sl_error_message());
  char *dir = make_tmpdir(), *res = join(dir, "res");
  run_params(&p, res, 0, NULL);
  sl_linear_modal *M = NULL;
  double xs[4] = {p.xmin, 0.0, 0.0, p.xmax}, d0[4] = {-p.h2 / 2, -p.h2 / 2, p.h2 / 2, p.h2 / 2};
  cr_assert_eq(sl_linear_modal_create(&M, &p, 4, xs, d0), SL_OK, "%s", sl_error_message());
  char *path = join(res, "profiles.csv");
  FILE *f = fopen(path, "r");
  cr_assert(f);
  char line[512];
  cr_assert(fgets(line, sizeof line, f));
  double e = 0.0;
  long rows = 0;
  while (fgets(line, sizeof line, f)) {
    double v[4];
    if (sscanf(line, "%lf,%lf,%lf,%lf", v, v + 1, v + 2, v + 3) != 4 || v[0] == 0.0) continue;
    double h, dl;
    cr_assert_eq(sl_linear_modal_eval(M, v[0], 1, &v[1], &h, &dl, NULL, NULL), SL_OK);
    e = fmax(e, fmax(fabs(v[2] - h), fabs(v[3] - dl)) / p.h2);
    rows++;
  }
  fclose(f);
  cr_assert_eq(rows, 2 * cells);
  sl_linear_modal_destroy(&M);
  free(path);
  free(res);
  rm_tmpdir(dir);
  return e;
}

Test(poisson, linearised_run_against_linear_fourth_order)
{
  double e0 = modal_error(256), e1 = modal_error(512), e2 = modal_error(1024);
  double order = log2(e1 / e2);
  cr_log_info("(256 cells: %.3e h2)", e0);
  cr_log_info("poisson = 0.3, order 4, run vs sl_linear_modal: %.3e, %.3e h2 on 512, 1024 cells: "
              "order %.2f",
              e1, e2, order);
  cr_expect(order >= 3.6 && order <= 4.6, "order %.2f (%.3e, %.3e)", order, e1, e2);
}

/* `linear`'s two solutions of the compressible layer's linear equation
 * (quadrature on the infinite line, cosine modes on +-200 um, 100 elastic
 * ranges: the ends do not matter) agree for t > 0.  At t = 0 the quadrature
 * carries the closed-form tails of k~ -> (1 - nu)/l and of
 * l i ks~ -> -(1 - 2 nu)/2 (docs/model.md §4, §5); it is checked against
 * the modes at t = 1 ms (the modes' own t = 0 u_s, from 2^17 modes of a
 * non-decaying integrand, is 3.5e-3 of max off), the change over 1 ms being
 * ~1e-7 of max. */
Test(poisson, linear_quadrature_against_modes)
{
  sl_params p = fig5_case(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC, 200e-6);
  p.poisson = 0.3;
  p.drag = SL_DRAG_OFF;
  sl_linear *L = NULL;
  sl_linear_modal *M = NULL;
  double xs[4] = {p.xmin, 0.0, 0.0, p.xmax}, d0[4] = {-p.h2 / 2, -p.h2 / 2, p.h2 / 2, p.h2 / 2};
  cr_assert_eq(sl_linear_create(&L, &p), SL_OK);
  cr_assert_eq(sl_linear_modal_create(&M, &p, 4, xs, d0), SL_OK);
  const double x[] = {-1e-5, -3e-6, -1e-6, 1e-6, 2.2e-6, 5e-6, 1.3e-5, 4e-5};
  const long n = sizeof x / sizeof x[0];
  const double ts[] = {0.0, 1e-3, 1.0, 10.0, 100.0};
  for (int k = 0; k < 5; k++) {
    double h[8], d[8], u[8], pr[8], hm[8], dm[8], um[8], pm[8];
    double tm = ts[k] > 0 ? ts[k] : 1e-3;
    cr_assert_eq(sl_linear_eval(L, ts[k], n, x, h, d, u, pr), SL_OK, "%s", sl_error_message());
    cr_assert_eq(sl_linear_modal_eval(M, tm, n, x, hm, dm, um, pm), SL_OK);
    double eh = 0, eu = 0, umax = 0;
    for (long i = 0; i < n; i++) {
      eh = fmax(eh, fmax(fabs(h[i] - hm[i]), fabs(d[i] - dm[i])) / p.h2);
      eu = fmax(eu, fabs(u[i] - um[i]));
      umax = fmax(umax, fabs(um[i]));
    }
    cr_log_info("t = %g s: |h, delta| %.2e h2, |u_s| %.2e of max", ts[k], eh, eu / umax);
    cr_expect(eh < (ts[k] > 0 ? 1e-11 : 1e-6), "t = %g s: h, delta differ by %.3g h2", ts[k], eh);
    cr_expect(eu < (ts[k] > 0 ? 1e-10 : 1e-6) * umax, "t = %g s: u_s differs by %.3g of max", ts[k],
              eu / umax);
  }
  sl_linear_destroy(&L);
  sl_linear_modal_destroy(&M);
}

/* `check`'s compressibility effect (sl_scene.h): reported only for
 * poisson < 0.5, and within a factor of 2 of full runs of the deck's model
 * (the nonlinear mobility included) with poisson against 0.5 at the same mu,
 * on two scenes. */
Test(poisson, check_compressibility_within_a_factor_2, .timeout = 240)
{
  const char *subs[] = {"E = 65 kPa\ns0 = 2 um\npoisson = 0.3",
                        "mu = 40 kPa\ns0 = 1.2 um\npoisson = 0.45"};
  static sl_scene_report r;
  for (int c = 0; c < 2; c++) {
    char d[2048];
    sl_params p = {0};
    deck_text(d, sizeof d, subs[c], "drag = off", 256);
    cr_assert_eq(load_text(d, &p), SL_OK, "%s", sl_error_message());
    p.rtol = 1e-8;
    cr_assert(sl_scene_effect_shown(&p, SL_EFFECT_COMPRESSIBILITY));
    cr_assert_eq(sl_scene_assess(&p, &r), SL_OK, "%s", sl_error_message());
    double est = r.e[SL_EFFECT_COMPRESSIBILITY].max_h2;
    sl_params q = p;
    q.poisson = 0.5;
    double *a = run_h(&p), *b = run_h(&q), m = 0;
    for (size_t i = 0; i < p.n_outputs * (size_t)p.cells; i++) m = fmax(m, fabs(a[i] - b[i]));
    m /= p.h2;
    cr_log_info("compressibility, scene %d: %.3g h2 estimated, %.3g measured", c, est, m);
    cr_expect(est > 0.5 * m && est < 2 * m, "scene %d: %g estimated, %g measured", c, est, m);
    cr_expect(r.e[SL_EFFECT_COMPRESSIBILITY].in_deck);
    free(a);
    free(b);
  }
  /* not reported for the incompressible layer */
  char d[2048];
  sl_params p = {0};
  deck_text(d, sizeof d, "mu = 25 kPa\ns0 = 2 um", "", 64);
  cr_assert_eq(load_text(d, &p), SL_OK);
  cr_expect(!sl_scene_effect_shown(&p, SL_EFFECT_COMPRESSIBILITY));
}

/* Stokes-elastic on a compressible layer (docs/model.md §4): the layer enters
 * through its 2x2 compliance, k2~ = r1 i ks~ + r2 k~, i ks2~ = r1 T~ + r2 i ks~
 * with the compressible kernels (checked here against sl_green_*_nu, with r1,
 * r2 written out), and the rate stays positive for every wavenumber (the
 * compliance is positive definite), any drag. */
Test(poisson, stokes_elastic_compressible)
{
  sl_params p = fig5_case(SL_LIQUID_STOKES, SL_SUBSTRATE_ELASTIC, 20e-6);
  double h0 = sl_params_h0(&p);
  const double nus[] = {0.0, 0.3, 0.45};
  for (int n = 0; n < 3; n++) {
    p.poisson = nus[n];
    for (double X = 1e-3; X < 30; X *= 1.7) {
      double l = X / h0, ch = cosh(X), sh = sinh(X), bh = ch * ch + X * X;
      double r1 = X * ch / bh, r2 = (ch + X * sh) / bh;
      double k = sl_green_k_nu(l, p.s0, p.poisson), ik = sl_green_iks_nu(l, p.s0, p.poisson);
      double t = sl_green_t_nu(l, p.s0, p.poisson);
      double k2 = r1 * ik + r2 * k, ik2 = r1 * t + r2 * ik;
      cr_expect(fabs(sl_linear_k2(&p, l) - k2) <= 1e-12 * fabs(k2), "nu %g X %g", nus[n], X);
      cr_expect(fabs(sl_linear_iks2(&p, l) - ik2) <= 1e-12 * sqrt(k * t), "nu %g X %g", nus[n], X);
      cr_expect(sl_linear_omega2(&p, l) > 0, "nu %g X %g", nus[n], X);
    }
  }
}

/* The run's operator takes the compressible kernel: its filter symbol is
 * a_m = gamma s2_m k~(lambda_m; nu)/mu, and the m = 0 mode is left alone. */
Test(poisson, operator_symbols_are_the_compressible_kernel)
{
  sl_params p = fig5_case(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC, 20e-6);
  p.cells = 64;
  p.poisson = 0.27;
  p.drag = SL_DRAG_OFF;
  sl_grid *g = NULL;
  sl_elastic *E = NULL;
  cr_assert_eq(sl_grid_create(&g, p.cells, p.xmin, p.xmax), 0);
  cr_assert_eq(sl_elastic_create(&E, &p, g, NULL), 0);
  const double *a = sl_elastic_symbol_a(E);
  cr_expect_eq(a[0], 0.0);
  for (long m = 1; m < p.cells; m++) {
    double lam = M_PI * (double)m / (p.xmax - p.xmin);
    double s2 = sl_stencil_laplacian_symbol(sl_params_order(&p), m, p.cells, g->dx);
    double want = p.gamma * s2 * sl_green_k_nu(lam, p.s0, p.poisson) / p.mu;
    cr_expect(fabs(a[m] - want) <= 1e-14 * want, "m = %ld: %g vs %g", m, a[m], want);
    cr_expect(fabs(a[m] / (p.gamma * s2 * sl_green_k(lam, p.s0) / p.mu) - 1) > 1e-3,
              "m = %ld: not the incompressible symbol", m);
  }
  sl_elastic_destroy(&E);
  sl_grid_destroy(&g);
}

/* The field operator's surface is the solver's delta and u_s on a
 * compressible layer (the interior itself: test_green_layer.c), and the
 * wafer does not move. */
Test(poisson, field_surface_is_the_operator_surface)
{
  sl_params p = fig5_case(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC, 20e-6);
  enum { NC = 128 };
  p.cells = NC;
  p.poisson = 0.36;
  p.drag = SL_DRAG_OFF;
  sl_grid *g = NULL;
  sl_elastic *E = NULL;
  sl_field *F = NULL;
  cr_assert_eq(sl_grid_create(&g, p.cells, p.xmin, p.xmax), 0);
  cr_assert_eq(sl_elastic_create(&E, &p, g, NULL), 0);
  cr_assert_eq(sl_field_create(&F, &p, g), 0, "%s", sl_error_message());
  double D[NC], hm[NC], de[NC], us[NC], pr[NC], ux[NC], uz[NC];
  for (int i = 0; i < NC; i++) D[i] = 0.5 * p.h2 * tanh(g->x[i] / 0.7e-6);
  sl_elastic_fields(E, D, hm, de, us, pr);
  sl_field_set_load(F, pr, NULL);
  sl_field_at_depth(F, 0.0, ux, uz);
  double md = 0, eu = 0, ez = 0;
  for (int i = 0; i < NC; i++) {
    md = fmax(md, fabs(de[i]));
    ez = fmax(ez, fabs(uz[i] - de[i]));
    eu = fmax(eu, fabs(ux[i] - us[i]));
  }
  cr_expect(ez <= 1e-13 * md && eu <= 1e-13 * md, "surface: %.3g, %.3g of max|delta|", ez / md,
            eu / md);
  sl_field_at_depth(F, p.s0, ux, uz);
  for (int i = 0; i < NC; i++) cr_expect(ux[i] == 0 && uz[i] == 0);
  sl_field_destroy(&F);
  sl_elastic_destroy(&E);
  sl_grid_destroy(&g);
}
