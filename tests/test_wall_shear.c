/*
 * test_wall_shear.c - [model] wall_shear (docs/model.md §11, §13).
 *
 * Independent checks: the linear-shear symbols against the kernel formulas
 * built here from sl_green_*; the nonlinear fields against the 2x2 surface
 * response by naive sums (to the traction -(h0 + Delta) G p_s of the
 * screened pressure), the pressure against -gamma D2 h, the mass solve
 * against a central difference of u_s; the Jacobian-vector product against
 * central differences of the right-hand side; mass; the linear solutions'
 * kernel pair; the Stokes-elastic solution in the long-wave limit; the
 * modal solution against the quadrature with the wall shear.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sl_compare.h"
#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_elastic.h"
#include "sl_error.h"
#include "sl_field.h"
#include "../src/model/film_internal.h" /* F->f, F->E: the film's last divergence and its layer */
#include "sl_film.h"
#include "sl_green.h"
#include "sl_linear.h"
#include "sl_output.h"
#include "sl_stencil.h"
#include "support.h"

#define N 64

/* A soft, thin layer under a thick film: every shear term is large. */
static sl_params base(sl_wall_shear ws)
{
  sl_params p =
      film_case(310e-9, 270e-9, 0.0291, 2.21e6, 9.3e3, 1.13e-6, -4.7e-6, 3.9e-6, N, 2, 1e-13);
  p.wall_shear = ws;
  return p;
}

static double maxabs(const double *v, long n)
{
  double m = 0;
  for (long i = 0; i < n; i++) m = fmax(m, fabs(v[i]));
  return m;
}

static double maxdiff(const double *a, const double *b, long n)
{
  double m = 0;
  for (long i = 0; i < n; i++) m = fmax(m, fabs(a[i] - b[i]));
  return m;
}

/* A smooth, zero-mean perturbation-like profile. */
static void profile(const sl_grid *g, double amp, double *v)
{
  for (long i = 0; i < g->n; i++) {
    double x = g->xmin + (i + 0.5) * g->dx;
    v[i] = amp * (tanh((x - 0.3e-6) / 0.45e-6) + 0.3 * sin(2.1e6 * x));
  }
}

/* ---------------------------------------------------------------- linear */

/* The screened amplitude X/(1 + X^4): X to O(X^5), decaying like X^-3. */
Test(wall_shear, shear_amplitude)
{
  const double xs[] = {1e-3, 0.1, 0.5, 1.0, 3.0, 300.0};
  for (int i = 0; i < 6; i++) {
    double X = xs[i], a = sl_green_shear_amplitude(X);
    cr_expect(fabs(a - X / (1 + pow(X, 4))) <= 1e-15 * a, "X %g", X);
    cr_expect_eq(sl_green_shear_amplitude(-X), -a);
  }
  cr_expect(fabs(sl_green_shear_amplitude(0.06) / 0.06 - 1) < 1.3e-5, "long waves: X");
  cr_expect_eq(sl_green_shear_amplitude(0.0), 0.0);
}

Test(wall_shear, linear_symbols_are_the_shear_pair)
{
  sl_params p = base(SL_WALL_SHEAR_LINEAR);
  sl_grid *g;
  sl_elastic *E;
  cr_assert_eq(sl_grid_create(&g, N, p.xmin, p.xmax), 0);
  cr_assert_eq(sl_elastic_create(&E, &p, g, NULL), 0);
  const double *a = sl_elastic_symbol_a(E);
  double h0 = sl_params_h0(&p);
  for (int m = 1; m < N; m++) {
    double lam = M_PI * m / (p.xmax - p.xmin), s = 2.0 / g->dx * sin(M_PI * m / (2.0 * N));
    double k = sl_green_k(lam, p.s0), ik = sl_green_iks(lam, p.s0), t = sl_green_t(lam, p.s0);
    double x = sl_green_shear_amplitude(s * h0); /* screened sigma h0, docs/model.md §13 */
    double ke = k + x * ik, ike = ik + x * t;
    double ae = p.gamma * s * s * ke / p.mu;
    double m0e = 1 + h0 * s * (ike / p.mu) * p.gamma * s * s / (1 + ae);
    cr_expect(fabs(a[m] - ae) <= 1e-13 * ae, "m %d: a %.15g vs %.15g", m, a[m], ae);
    double m0 = sl_elastic_m0(E, m);
    cr_expect(fabs(m0 - m0e) <= 1e-13 * m0e, "m %d: m0 %.15g vs %.15g", m, m0, m0e);
    /* and it is not the shear-free pair (i k_s~ decays like exp(-2 q): a
     * differs at long waves, m0 at every scale through T~) */
    if (m < 8) cr_expect(a[m] > p.gamma * s * s * k / p.mu * (1 + 1e-2), "m %d: a has no shear", m);
    double m0f = 1 + h0 * s * (ik / p.mu) * p.gamma * s * s / (1 + p.gamma * s * s * k / p.mu);
    cr_expect(m0 - 1 > (m0f - 1) * (1 + 1e-2), "m %d: m0 has no shear", m);
  }
  sl_elastic_destroy(&E);
  sl_grid_destroy(&g);
}

/* The linear solutions use k_eff = k + x ik, ik_eff = ik + x T, x the
 * screened l h0, in the filter, Omega and u_s; off gives the paper's pair. */
Test(wall_shear, linear_solution_kernels)
{
  sl_params p = base(SL_WALL_SHEAR_LINEAR), q = base(SL_WALL_SHEAR_OFF);
  double h0 = sl_params_h0(&p);
  const double ls[] = {1e4, 3e5, 2e6, 1.7e7, 4e8};
  for (int i = 0; i < 5; i++) {
    double l = ls[i], k = sl_green_k(l, p.s0), ik = sl_green_iks(l, p.s0), t = sl_green_t(l, p.s0);
    double x = sl_green_shear_amplitude(l * h0);
    double ke = k + x * ik, ike = ik + x * t;
    /* in linear.c's order of operations: Omega off is compared exactly */
    double w0 = p.gamma * pow(l, 4) * h0 * h0 * h0 / (3 * p.eta);
    double om = w0 / (1 + p.gamma * l * l / p.mu * (ke + l * h0 * ike));
    double f = 1 / (1 + p.gamma * l * l * ke / p.mu);
    cr_expect(fabs(sl_linear_omega(&p, l) - om) <= 1e-14 * om, "l %g: Omega", l);
    cr_expect(fabs(sl_linear_filter(&p, l) - f) <= 1e-14 * f, "l %g: filter", l);
    cr_expect(fabs(sl_linear_iks(&p, l) - ike) <= 1e-14 * ike, "l %g: iks", l);
    cr_expect_eq(sl_linear_iks(&p, -l), -sl_linear_iks(&p, l), "iks odd");
    cr_expect_eq(sl_linear_iks(&q, l), ik, "off: the paper's i k_s~");
    double om0 = w0 / (1 + p.gamma * l * l / p.mu * (k + l * h0 * ik));
    cr_expect_eq(sl_linear_omega(&q, l), om0, "off: the paper's Omega");
  }
  /* nonlinear's linear solution is the linear shear's */
  sl_params r = base(SL_WALL_SHEAR_NONLINEAR);
  cr_expect_eq(sl_linear_omega(&r, 2e6), sl_linear_omega(&p, 2e6));
}

/* Soft-minus-rigid profiles, Stokes against lubrication (h0/s0 = 0.2, the
 * experiments' 200 nm film): without the shear the two differ by O(h0/s0)
 * at every time; with it by O((lambda h0)^2), falling as the film levels
 * (lambda^2 ~ t^(-1/2): a factor 10 from 1e2 to 1e4 um^4 of gamma h0^3 t/eta
 * for second order, 3.2 for first).  Measured: off 0.250, 0.275; linear
 * 4.9e-2, 7.6e-3 (relative to max |dh_Stokes|). */
static void soft_minus_rigid_gap(double h0_over_s0, double tau_um4, double *off, double *ws)
{
  const long n = 401;
  double x[401], a[401], b[401], c[401], d[401], e[401];
  for (long i = 0; i < n; i++) x[i] = -20e-6 + i * 40e-6 / (n - 1);
  sl_params p = base(SL_WALL_SHEAR_OFF);
  p.s0 = 1.5e-6;
  p.mu = 200e3;
  p.gamma = 0.03;
  p.eta = 2.5e6;
  double h0 = h0_over_s0 * p.s0;
  p.h1 = p.h2 = h0 / 1.5;
  double t = tau_um4 * 1e-24 / sl_params_capillary_rate(&p);
  sl_params r = p;
  r.substrate = SL_SUBSTRATE_RIGID;
  r.mu = r.s0 = 0;
  double *out[5] = {a, b, c, d, e};
  for (int k = 0; k < 5; k++) {
    sl_params q = k == 2 || k == 4 ? r : p;
    if (k == 1) q.wall_shear = SL_WALL_SHEAR_LINEAR;
    if (k >= 3) q.liquid = SL_LIQUID_STOKES;
    sl_linear *L;
    cr_assert_eq(sl_linear_create(&L, &q), SL_OK, "%s", sl_error_message());
    cr_assert_eq(sl_linear_eval(L, t, n, x, out[k], NULL, NULL, NULL), SL_OK, "%s",
                 sl_error_message());
    sl_linear_destroy(&L);
  }
  double m = 0, eo = 0, ew = 0;
  for (long i = 0; i < n; i++) {
    double ds = d[i] - e[i];
    m = fmax(m, fabs(ds));
    eo = fmax(eo, fabs(ds - (a[i] - c[i])));
    ew = fmax(ew, fabs(ds - (b[i] - c[i])));
  }
  *off = eo / m;
  *ws = ew / m;
}

Test(wall_shear, linear_agrees_with_stokes_at_long_waves)
{
  double off1, ws1, off2, ws2;
  soft_minus_rigid_gap(0.2, 1e2, &off1, &ws1);
  soft_minus_rigid_gap(0.2, 1e4, &off2, &ws2);
  cr_expect(off1 > 0.1 && off2 > 0.1 && off1 / off2 < 2,
            "off: the gap is O(h0/s0) and stays (%.3g, %.3g)", off1, off2);
  cr_expect(ws2 < off2 / 10, "with the shear the gap is far smaller (%.3g vs %.3g)", ws2, off2);
  cr_expect(ws1 / ws2 > 5, "second order in lambda h0: %.3g -> %.3g", ws1, ws2);
}

/* The modal (finite-domain) solution uses the same kernels: on +-200 um it
 * agrees with the quadrature to round-off with the wall shear too. */
Test(wall_shear, modal_matches_quadrature)
{
  sl_params p = base(SL_WALL_SHEAR_LINEAR);
  p.xmin = -200e-6;
  p.xmax = 200e-6;
  const long n = 200;
  double x[200], h1[200], h2[200], u1[200], u2[200];
  for (long i = 0; i < n; i++) x[i] = -6e-6 + i * 12e-6 / n;
  double xs[4] = {p.xmin, 0, 0, p.xmax}, ds[4] = {-p.h2 / 2, -p.h2 / 2, p.h2 / 2, p.h2 / 2};
  sl_linear_modal *M;
  sl_linear *L;
  cr_assert_eq(sl_linear_modal_create(&M, &p, 4, xs, ds), SL_OK, "%s", sl_error_message());
  cr_assert_eq(sl_linear_create(&L, &p), SL_OK);
  p.wall_shear = SL_WALL_SHEAR_OFF;
  sl_linear *L0;
  cr_assert_eq(sl_linear_create(&L0, &p), SL_OK);
  double h3[200];
  cr_assert_eq(sl_linear_modal_eval(M, 10.0, n, x, h1, NULL, u1, NULL), SL_OK, "%s",
               sl_error_message());
  cr_assert_eq(sl_linear_eval(L, 10.0, n, x, h2, NULL, u2, NULL), SL_OK);
  cr_assert_eq(sl_linear_eval(L0, 10.0, n, x, h3, NULL, NULL, NULL), SL_OK);
  cr_expect(maxdiff(h1, h2, n) < 1e-12 * p.h2, "h: %.3g h2", maxdiff(h1, h2, n) / p.h2);
  cr_expect(maxdiff(u1, u2, n) < 1e-11 * maxabs(u2, n), "u_s");
  cr_expect(maxdiff(h2, h3, n) > 1e-4 * p.h2, "the shear changes h (%.3g h2)",
            maxdiff(h2, h3, n) / p.h2);
  sl_linear_destroy(&L);
  sl_linear_destroy(&L0);
  sl_linear_modal_destroy(&M);
}

/* ------------------------------------------------------------- nonlinear */

/* The mass solve solves M y = f with M y = y + D(H_f u_s'(Delta) y): the
 * u_s rate here is a central difference of the solver's own u_s at the faces
 * (the implicit pressure and fields at Delta +- eps y), H_f = h0 + dH
 * (nonlinear drag) or h0 (linear). */
Test(wall_shear, mass_solve_is_the_drag_of_the_u_s_rate)
{
  for (int k = 0; k < 2; k++) {
    sl_params p = base(SL_WALL_SHEAR_NONLINEAR);
    p.drag = k ? SL_DRAG_LINEAR : SL_DRAG_NONLINEAR;
    sl_grid *g;
    sl_film *F = make_film(&p, &g);
    double D[N], y[N], f[N], Dp[N], up[N + 1], um[N + 1], dH[N + 1], pp[N], r[N];
    double h0 = sl_params_h0(&p), eps = 1e-3;
    profile(g, 0.4 * p.h2, D);
    cr_assert_eq(sl_film_rhs(F, D, y), 0);
    memcpy(f, F->f, sizeof f); /* the flux divergence of this state */
    for (int j = 1; j < N; j++) dH[j] = 0.5 * (D[j - 1] + D[j]);
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      for (int i = 0; i < N; i++) Dp[i] = D[i] + sgn * eps * y[i];
      double dHp[N + 1];
      for (int j = 1; j < N; j++) dHp[j] = 0.5 * (Dp[j - 1] + Dp[j]);
      cr_assert(sl_elastic_shear_pressure(F->E, Dp, dHp, NULL, pp, NULL, 1e-15, 200) > 0);
      sl_elastic_shear_fields(F->E, Dp, NULL, NULL, NULL, sgn > 0 ? up : um);
    }
    double qprev = 0, rn = 0, fn = 0;
    for (int j = 1; j <= N; j++) {
      double Hf = j < N ? h0 + (k ? 0 : dH[j]) : 0,
             q = j < N ? Hf * (up[j] - um[j]) / (2 * eps) : 0;
      r[j - 1] = y[j - 1] + (q - qprev) / g->dx - f[j - 1];
      qprev = q;
    }
    for (int i = 0; i < N; i++) {
      rn += r[i] * r[i];
      fn += f[i] * f[i];
    }
    cr_expect(sqrt(rn / fn) < 1e-6, "drag %d: |M y - f|/|f| = %.3g", k, sqrt(rn / fn));
    destroy_film(&F, &g);
  }
}

/* dH = 0 everywhere: the nonlinear operator is the linear-shear one. */
Test(wall_shear, zero_excess_is_linear_shear)
{
  sl_params p = base(SL_WALL_SHEAR_NONLINEAR), q = base(SL_WALL_SHEAR_LINEAR);
  sl_grid *g;
  sl_elastic *E, *Q;
  cr_assert_eq(sl_grid_create(&g, N, p.xmin, p.xmax), 0);
  cr_assert_eq(sl_elastic_create(&E, &p, g, NULL), 0);
  cr_assert_eq(sl_elastic_create(&Q, &q, g, NULL), 0);
  double D[N], dH[N + 1] = {0}, pa[N], pb[N];
  profile(g, 0.4 * p.h2, D);
  cr_assert_eq(sl_elastic_shear_pressure(E, D, dH, NULL, pa, NULL, 1e-15, 200), 1);
  sl_elastic_pressure(Q, D, pb);
  cr_expect(maxdiff(pa, pb, N) <= 1e-14 * maxabs(pb, N));
  sl_elastic_destroy(&E);
  sl_elastic_destroy(&Q);
  sl_grid_destroy(&g);
}

/* The implicit pressure satisfies its defining equations: p = -gamma D2 h
 * with h = h0 + Delta + delta, and the solid's response to (p, tau) with
 * tau = -(h0 + dH) G p, checked through the linear-shear operator of the
 * nonuniform part: delta^ = -(k_eff P + ik c/sigma)/mu is what the fields
 * return, and D2 of h gives back p. */
Test(wall_shear, implicit_pressure_is_minus_gamma_curvature)
{
  sl_params p = base(SL_WALL_SHEAR_NONLINEAR);
  sl_grid *g;
  sl_film *F = make_film(&p, &g);
  double D[N], h[N], pr[N], q[N];
  profile(g, 0.4 * p.h2, D);
  sl_film_fields(F, D, h, NULL, NULL, pr, NULL);
  sl_film_pressure_stencil(F, h, q);
  cr_expect(maxdiff(pr, q, N) < 1e-10 * maxabs(pr, N), "p vs -gamma D2 h: %.3g",
            maxdiff(pr, q, N) / maxabs(pr, N));
  destroy_film(&F, &g);
}

/* |J v - central difference of the RHS| relative, on p's film (128 cells)
 * at a 0.4 h2 profile, v a Gaussian bump of zero mean. */
static double jtimes_error(sl_params p)
{
  p.cells = 128;
  sl_grid *g;
  sl_film *F = make_film(&p, &g);
  long n = p.cells;
  double *D = malloc(n * 8), *v = malloc(n * 8);
  profile(g, 0.4 * p.h2, D);
  for (long i = 0; i < n; i++) {
    double x = g->xmin + (i + 0.5) * g->dx;
    v[i] = 1e-9 * exp(-pow((x + 0.2e-6) / 0.5e-6, 2));
  }
  sl_film_set_mean(v, n, 0.0);
  double e = jtimes_vs_central_difference(F, D, v, n, 1e-3);
  free(D), free(v);
  destroy_film(&F, &g);
  return e;
}

/* J v against a central difference of the right-hand side, for every drag
 * with the nonlinear shear (and the linear shear): exact up to the inner
 * solves (1e-6) and the difference's own error. */
Test(wall_shear, jtimes_matches_central_difference)
{
  const sl_drag drags[] = {SL_DRAG_NONLINEAR, SL_DRAG_LINEAR, SL_DRAG_OFF};
  for (int w = 1; w <= 2; w++)
    for (int k = 0; k < 3; k++) {
      sl_params p = base((sl_wall_shear)w);
      p.drag = drags[k];
      double e = jtimes_error(p);
      /* the linear shear with nonlinear drag keeps the drag's approximate
       * product (mass solve to 1e-2, docs/model.md §9) */
      double tol = w == 1 && k == 0 ? 2e-2 : 1e-5;
      cr_expect(e < tol, "shear %d drag %d: |Jv - dq| = %.3g relative", w, k, e);
    }
}

/* The right-hand side's warm starts (docs/model.md §13, *Cost*): the
 * pressure and the mass solve started from the last state's corrections give
 * the cold solves' answers within the tolerance, in fewer iterations at a
 * nearby state, and the u_s rate taken from the mass solve's pressure rate
 * is the one the rate's own fixed point finds. */
Test(wall_shear, warm_solves_agree_with_cold)
{
  sl_params p = base(SL_WALL_SHEAR_NONLINEAR);
  sl_grid *g;
  sl_elastic *E;
  cr_assert_eq(sl_grid_create(&g, N, p.xmin, p.xmax), 0);
  cr_assert_eq(sl_elastic_create(&E, &p, g, NULL), 0);
  double D[N], dH[N + 1] = {0}, f[N], pc[N], pw[N], gps[N + 1], gpw[N + 1], y[N], yw[N];
  double uc[N + 1], uw[N + 1], gdc[N + 1], gdw[N + 1];
  profile(g, 0.4 * p.h2, D);
  for (long i = 0; i < N; i++) f[i] = 1e-12 * cos(2.7 * M_PI * (i + 0.5) / N);
  sl_film_set_mean(f, N, 0.0);
  for (int step = 0; step < 2; step++) {
    if (step) /* a nearby state and rate, as CVODE's successive calls */
      for (long i = 0; i < N; i++) {
        D[i] *= 1.0 + 1e-6 * sin(0.37 * i);
        f[i] *= 1.0 + 1e-6 * cos(0.41 * i);
      }
    for (long j = 1; j < N; j++) dH[j] = 0.5 * (D[j - 1] + D[j]);
    int cp = sl_elastic_shear_pressure(E, D, dH, NULL, pc, gps, 1e-13, 200);
    int wp = sl_elastic_shear_pressure_warm(E, D, dH, pw, gpw, 1e-13, 200);
    cr_assert(cp > 1 && wp >= 1, "pressure: cold %d, warm %d iterations", cp, wp);
    if (step == 0) cr_expect_eq(wp, cp, "no history: the cold start");
    if (step == 1) cr_expect(wp < cp, "pressure: warm %d, cold %d iterations", wp, cp);
    cr_expect(maxdiff(pw, pc, N) < 1e-12 * maxabs(pc, N), "pressure %d: %.3g", step,
              maxdiff(pw, pc, N) / maxabs(pc, N));
    int cm = sl_elastic_shear_mass_solve(E, f, dH, dH, gps, NULL, y, 1e-13, 200);
    int wm = sl_elastic_shear_mass_solve_warm(E, f, dH, dH, gps, yw, 1e-13, 200);
    cr_assert(cm > 1 && wm >= 1, "mass: cold %d, warm %d iterations", cm, wm);
    if (step == 0) cr_expect_eq(wm, cm, "no history: the cold start");
    if (step == 1) cr_expect(wm < cm, "mass: warm %d, cold %d iterations", wm, cm);
    cr_expect(maxdiff(yw, y, N) < 1e-11 * maxabs(y, N), "mass %d: %.3g", step,
              maxdiff(yw, y, N) / maxabs(y, N));
    sl_elastic_shear_us_rate_from_mass(E, yw, dH, gps, uw, gdw);
    cr_assert(sl_elastic_shear_us_rate(E, yw, dH, gps, uc, gdc, 1e-14, 200) > 0);
    cr_expect(maxdiff(uw, uc, N + 1) < 1e-11 * maxabs(uc, N + 1), "u_s rate %d: %.3g", step,
              maxdiff(uw, uc, N + 1) / maxabs(uc, N + 1));
    cr_expect(maxdiff(gdw, gdc, N + 1) < 1e-11 * maxabs(gdc, N + 1), "pressure rate %d: %.3g", step,
              maxdiff(gdw, gdc, N + 1) / maxabs(gdc, N + 1));
  }
  sl_elastic_destroy(&E);
  sl_grid_destroy(&g);
}

/* The warm starts' extrapolation in time (sl_elastic_shear_set_time,
 * docs/model.md §13, *Cost*).  At a fixed face excess dH the pressure is
 * linear in Delta and, at a fixed state, the mass solve linear in f; with
 * Delta and f quadratic in t the corrections are quadratic in t, so their
 * extrapolation from t = 1, 2, 3 to t = 4 is exact up to the earlier solves'
 * tolerance: the solve at t = 4 needs at most 2 iterations, and more without
 * the times (the last correction's start).  Both agree with the cold solves.
 * A first call of unknown time leaves nothing to extrapolate through. */
Test(wall_shear, warm_starts_extrapolate_in_time)
{
  sl_params p = base(SL_WALL_SHEAR_NONLINEAR);
  sl_grid *g;
  cr_assert_eq(sl_grid_create(&g, N, p.xmin, p.xmax), 0);
  double D0[N], D[N], dH[N + 1] = {0}, gps[N + 1], gpw[N + 1], f[N], pc[N], pw[N], y[N], yw[N];
  profile(g, 0.4 * p.h2, D0);
  for (long j = 1; j < N; j++) dH[j] = 0.5 * (D0[j - 1] + D0[j]);
  int wp[2], wm[2];
  for (int timed = 0; timed < 2; timed++) {
    sl_elastic *E;
    cr_assert_eq(sl_elastic_create(&E, &p, g, NULL), 0);
    cr_assert(sl_elastic_shear_pressure(E, D0, dH, NULL, pc, gps, 1e-13, 200) > 1);
    for (int t = 0; t <= 4; t++) { /* t = 0: a call of unknown time first */
      for (long i = 0; i < N; i++) {
        double x = (i + 0.5) / N;
        D[i] = D0[i] * (1.0 + 0.05 * t * x + 0.01 * t * t * x * x);
        f[i] = 1e-12 * (cos(2.7 * M_PI * x) + 0.3 * t * cos(5.1 * M_PI * x) +
                        0.05 * t * t * cos(9.3 * M_PI * x));
      }
      sl_film_set_mean(f, N, 0.0);
      if (timed && t > 0) sl_elastic_shear_set_time(E, (double)t);
      int ip = sl_elastic_shear_pressure_warm(E, D, dH, pw, gpw, 1e-13, 200);
      int im = sl_elastic_shear_mass_solve_warm(E, f, dH, dH, gps, yw, 1e-13, 200);
      cr_assert(ip >= 1 && im >= 1, "t = %d: pressure %d, mass %d iterations", t, ip, im);
      if (t < 4) continue;
      wp[timed] = ip;
      wm[timed] = im;
      cr_assert(sl_elastic_shear_pressure(E, D, dH, NULL, pc, NULL, 1e-13, 200) > 1);
      cr_expect(maxdiff(pw, pc, N) < 1e-12 * maxabs(pc, N), "pressure: %.3g",
                maxdiff(pw, pc, N) / maxabs(pc, N));
      cr_assert(sl_elastic_shear_mass_solve(E, f, dH, dH, gps, NULL, y, 1e-13, 200) > 1);
      cr_expect(maxdiff(yw, y, N) < 1e-11 * maxabs(y, N), "mass: %.3g",
                maxdiff(yw, y, N) / maxabs(y, N));
    }
    sl_elastic_destroy(&E);
  }
  cr_expect(wp[1] <= 2 && wp[1] < wp[0], "pressure at t = 4: %d timed, %d untimed", wp[1], wp[0]);
  cr_expect(wm[1] <= 2 && wm[1] < wm[0], "mass at t = 4: %d timed, %d untimed", wm[1], wm[0]);
  sl_grid_destroy(&g);
}

Test(wall_shear, rhs_conserves_mass_and_differs_from_off)
{
  double ref[N];
  for (int w = 0; w <= 2; w++)
    for (int k = 0; k < 3; k++) {
      sl_params p = base((sl_wall_shear)w);
      p.drag = (sl_drag)k;
      sl_grid *g;
      sl_film *F = make_film(&p, &g);
      double D[N], d[N], s = 0, sa = 0;
      profile(g, 0.4 * p.h2, D);
      cr_assert_eq(sl_film_rhs(F, D, d), 0);
      for (int i = 0; i < N; i++) {
        s += d[i];
        sa += fabs(d[i]);
      }
      cr_expect(fabs(s) < 1e-13 * sa, "shear %d drag %d: sum %g of %g", w, k, s, sa);
      if (w == 0 && k == 0) memcpy(ref, d, sizeof ref);
      if (w > 0 && k == 0)
        cr_expect(maxdiff(ref, d, N) > 1e-3 * maxabs(ref, N), "shear %d changes the RHS", w);
      destroy_film(&F, &g);
    }
}

/* The 2x2 surface response (docs/model.md §11) by naive O(N^2) sums, sharing
 * no code with the solver: from the solver's pressure p, screened to p_s,
 * the traction tau_j = -(h0 + dH_j)(p_s,j - p_s,j-1)/dx at the faces, its sine
 * coefficients S_m, and the shear-free k~, i k_s~, T~ at lambda_m:
 *   delta^ = -(k~ P + i k_s~ S)/mu,   U = (i k_s~ P + T~ S)/mu. */
Test(wall_shear, nonlinear_fields_are_the_2x2_response)
{
  sl_params p = base(SL_WALL_SHEAR_NONLINEAR);
  sl_grid *g;
  sl_film *F = make_film(&p, &g);
  double D[N], h[N], de[N], us[N], pr[N], tau[N + 1], nd[N], nu[N];
  double h0 = sl_params_h0(&p), L = p.xmax - p.xmin;
  profile(g, 0.4 * p.h2, D);
  sl_film_fields(F, D, h, de, us, pr, NULL);
  /* the pressure screened at scales below h0, p_s = sum phi_m P_m cos, whose
   * gradient the liquid's shear follows (docs/model.md §13) */
  double ps[N], Pm[N];
  for (int m = 0; m < N; m++) {
    Pm[m] = 0;
    for (int i = 0; i < N; i++) Pm[m] += pr[i] * cos(M_PI * m * (i + 0.5) / N) / N;
  }
  for (int i = 0; i < N; i++) {
    ps[i] = Pm[0];
    for (int m = 1; m < N; m++) {
      double sg = 2.0 / g->dx * sin(M_PI * m / (2.0 * N));
      ps[i] +=
          2 * sl_green_shear_amplitude(sg * h0) / (sg * h0) * Pm[m] * cos(M_PI * m * (i + 0.5) / N);
    }
  }
  tau[0] = tau[N] = 0;
  for (int j = 1; j < N; j++)
    tau[j] = -(h0 + 0.5 * (D[j - 1] + D[j])) * (ps[j] - ps[j - 1]) / g->dx;
  for (int i = 0; i < N; i++) nd[i] = nu[i] = 0;
  for (int m = 1; m < N; m++) {
    double P = Pm[m], S = 0, lam = M_PI * m / L;
    for (int j = 1; j < N; j++) S += tau[j] * sin(M_PI * m * j / (double)N) / N;
    double k = sl_green_k(lam, p.s0), ik = sl_green_iks(lam, p.s0), t = sl_green_t(lam, p.s0);
    double dm = -(k * P + ik * S) / p.mu, um = (ik * P + t * S) / p.mu;
    for (int i = 0; i < N; i++) {
      nd[i] += 2 * dm * cos(M_PI * m * (i + 0.5) / N);
      nu[i] += 2 * um * sin(M_PI * m * (i + 0.5) / N);
    }
  }
  cr_expect(maxdiff(de, nd, N) < 1e-10 * maxabs(nd, N), "delta: %.3g of max",
            maxdiff(de, nd, N) / maxabs(nd, N));
  cr_expect(maxdiff(us, nu, N) < 1e-10 * maxabs(nu, N), "u_s: %.3g of max",
            maxdiff(us, nu, N) / maxabs(nu, N));
  /* and the shear is not negligible here: the shear-free response differs */
  double nd0[N] = {0};
  for (int m = 1; m < N; m++) {
    double P = 0, lam = M_PI * m / L;
    for (int i = 0; i < N; i++) P += pr[i] * cos(M_PI * m * (i + 0.5) / N) / N;
    for (int i = 0; i < N; i++)
      nd0[i] += 2 * (-sl_green_k(lam, p.s0) * P / p.mu) * cos(M_PI * m * (i + 0.5) / N);
  }
  cr_expect(maxdiff(nd0, nd, N) > 1e-2 * maxabs(nd, N), "the shear matters in this test");
  destroy_film(&F, &g);
}

/* ------------------------------------------------------ deck and a run */

static const char *deck_text(char *buf, size_t n, const char *model, long cells)
{
  snprintf(buf, n,
           "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
           "[substrate]\nmu = 25 kPa\ns0 = 2 um\n[model]\n%s\n[grid]\ncells = %ld\n"
           "[time]\noutputs = 1 s, 100 s, 1e4 s\n",
           model, cells);
  return buf;
}

Test(wall_shear, deck_key)
{
  char buf[1024];
  sl_params p;
  cr_assert_eq(load_text(deck_text(buf, sizeof buf, "mobility = linear", 256), &p), SL_OK);
  cr_expect_eq(p.wall_shear, SL_WALL_SHEAR_OFF, "the default is the paper's model");
  const char *w[] = {"off", "linear", "nonlinear"};
  for (int k = 0; k < 3; k++) {
    char line[64];
    snprintf(line, sizeof line, "wall_shear = %s", w[k]);
    cr_assert_eq(load_text(deck_text(buf, sizeof buf, line, 256), &p), SL_OK, "%s",
                 sl_error_message());
    cr_expect_eq(p.wall_shear, (sl_wall_shear)k, "%s", w[k]);
  }
  cr_expect_lt(load_text(deck_text(buf, sizeof buf, "wall_shear = on", 256), &p), 0);
  const char *msg = sl_error_message();
  cr_expect(strstr(msg, "wall_shear") && strstr(msg, "off|linear|nonlinear") && strstr(msg, ":10:"),
            "message names the key, the choices and the line: %s", msg);
}

/* A whole run with the nonlinear shear: status ok, volume exact (the
 * series' volume at every output equals the first to 1e-12). */
Test(wall_shear, nonlinear_run_conserves_volume, .timeout = 120)
{
  char buf[1024], dir[] = "/tmp/sl_test_ws_run_XXXXXX";
  sl_params p;
  cr_assert_eq(load_text(deck_text(buf, sizeof buf, "wall_shear = nonlinear", 1024), &p), SL_OK);
  cr_assert(mkdtemp(dir));
  sl_run_info info;
  run_params(&p, dir, 0, &info);
  cr_expect_str_eq(info.status, "ok");
  char path[256], line[512];
  snprintf(path, sizeof path, "%s/series.csv", dir);
  FILE *f = fopen(path, "r");
  cr_assert(f);
  cr_assert(fgets(line, sizeof line, f));
  double v0 = NAN, worst = 0;
  int rows = 0;
  while (fgets(line, sizeof line, f)) {
    const char *c = line; /* volume_m2 is the 8th column */
    for (int k = 0; k < 7 && c; k++) c = strchr(c, ',') ? strchr(c, ',') + 1 : NULL;
    cr_assert(c, "series.csv: '%s'", line);
    double v = strtod(c, NULL);
    if (rows++ == 0) v0 = v;
    worst = fmax(worst, fabs(v - v0) / v0);
  }
  fclose(f);
  cr_expect_eq(rows, 4);
  cr_expect(worst <= 1e-12, "volume changes by %.3g relative", worst);
  const char *names[] = {"series.csv", "profiles.csv", "summary.json", "deck.ini"};
  for (int k = 0; k < 4; k++) {
    snprintf(path, sizeof path, "%s/%s", dir, names[k]);
    unlink(path);
  }
  rmdir(dir);
}

/* h (m) at the output times t > 0 of a run of the Fig. 5 film with
 * wall_shear = nonlinear and the drag, on `cells` cells (+-20 um, outputs
 * 1, 10, 100 s), [grid] order = 2 (its cell averages are what refine_gap
 * averages; order 4 has order_4_converges_at_fourth_order); h[k * cells + i]. */
static double *run_cells_h(long cells, int *ntimes)
{
  char buf[1024], dir[] = "/tmp/sl_test_ws_ref_XXXXXX", path[256];
  snprintf(buf, sizeof buf,
           "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
           "[substrate]\nmu = 25 kPa\ns0 = 2 um\n[model]\nwall_shear = nonlinear\n"
           "[grid]\ncells = %ld\norder = 2\n[time]\noutputs = 1 s, 10 s, 100 s\n",
           cells);
  sl_params p;
  cr_assert_eq(load_text(buf, &p), SL_OK);
  cr_assert(mkdtemp(dir));
  sl_run_info info;
  run_params(&p, dir, 0, &info);
  snprintf(path, sizeof path, "%s/profiles.csv", dir);
  FILE *f = fopen(path, "r");
  cr_assert(f);
  static char line[512];
  cr_assert(fgets(line, sizeof line, f));
  double *h = malloc(3 * cells * sizeof(double));
  long k = 0;
  while (fgets(line, sizeof line, f)) {
    if (!strcmp(line, "\n")) continue; /* the block separator */
    double t, x, hh;
    cr_assert_eq(sscanf(line, "%lf,%lf,%lf", &t, &x, &hh), 3);
    if (t > 0) h[k++] = hh;
  }
  fclose(f);
  cr_assert_eq(k, 3 * cells);
  *ntimes = 3;
  const char *names[] = {"series.csv", "profiles.csv", "summary.json", "deck.ini"};
  for (int j = 0; j < 4; j++) {
    snprintf(path, sizeof path, "%s/%s", dir, names[j]);
    unlink(path);
  }
  rmdir(dir);
  return h;
}

/* max over t > 0 and coarse cells of |h_coarse - mean of the two fine cells|, in m */
static double refine_gap(const double *hc, const double *hf, long nc, int nt)
{
  double e = 0;
  for (int k = 0; k < nt; k++)
    for (long i = 0; i < nc; i++)
      e = fmax(e,
               fabs(hc[k * nc + i] - 0.5 * (hf[k * 2 * nc + 2 * i] + hf[k * 2 * nc + 2 * i + 1])));
  return e;
}

/* Grid convergence of the nonlinear shear with the drag (docs/model.md §13):
 * with the traction of the unscreened pressure the grid-to-grid difference
 * stayed at 7e-3 h2 on every grid (a log dx term from tau1 ~ 1/x^2 at the
 * step); screened, it falls at second order (measured ratio ~4.5). */
Test(wall_shear, nonlinear_converges_under_refinement, .timeout = 240)
{
  int nt;
  double *a = run_cells_h(512, &nt), *b = run_cells_h(1024, &nt), *c = run_cells_h(2048, &nt);
  double e1 = refine_gap(a, b, 512, nt), e2 = refine_gap(b, c, 1024, nt);
  cr_expect(e2 < e1 / 3, "grid-to-grid differences %.3g, %.3g h2: not converging", e1 / 120e-9,
            e2 / 120e-9);
  free(a);
  free(b);
  free(c);
}

/* ------------------------------------------------ the fourth-order scheme */

/* A run at [grid] order = 4 of the soft, thin layer of base() (h0/s0 = 0.39,
 * mu = 9.3 kPa: the shear changes h by 4e-2 h2 here) with the wall shear
 * ws, nonlinear mobility and drag, from a smooth step that every grid
 * resolves (from the sharp step the unresolved first instants leave a
 * second-order error in the long waves, docs/model.md §9), +-8 um, outputs
 * 10 s and 100 s, rtol 1e-10; into a new directory (returned). */
static char *order4_run(const char *ws, long cells)
{
  char buf[1024];
  snprintf(buf, sizeof buf,
           "[film]\nh1 = 310 nm\nh2 = 270 nm\ngamma = 29.1 mN/m\neta = 2.21e6 Pa s\n"
           "[substrate]\nmu = 9.3 kPa\ns0 = 1.13 um\n[model]\nwall_shear = %s\n"
           "[initial]\nshape = smooth_step\nwidth = 1 um\n"
           "[grid]\nxmin = -8 um\nxmax = 8 um\ncells = %ld\norder = 4\n"
           "[time]\noutputs = 10 s, 100 s\n[solver]\nrtol = 1e-10\n",
           ws, cells);
  sl_params p;
  cr_assert_eq(load_text(buf, &p), SL_OK, "%s", sl_error_message());
  char *dir = make_tmpdir();
  run_params(&p, dir, 0, NULL);
  return dir;
}

/* The wall shear at order 4 converges at fourth order: the differences
 * of 128 against 256 and of 256 against 512 cells (sl_compare_finer: cell
 * averages, the finer run's averaged onto the coarser cells) fall by 2^4
 * (measured 9.5e-7 and 6.2e-8 h2 linear, 9.3e-7 and 6.0e-8 nonlinear:
 * order 3.95; with wall_shear = off 3.97).  The shear's terms evaluated
 * at second order fail it: the traction's sine coefficient c/sigma instead
 * of c/lambda gave orders 2.8, 2.1 on the nonlinear shear, the rate's face
 * value (y_{j-1} + y_j)/2 instead of the 4-point one 3.6, 2.8. */
Test(wall_shear, order_4_converges_at_fourth_order, .timeout = 120)
{
  const char *ws[] = {"linear", "nonlinear"};
  for (int k = 0; k < 2; k++) {
    char *d[3];
    for (int i = 0; i < 3; i++) d[i] = order4_run(ws[k], 128L << i);
    sl_compare_error e1, e2;
    cr_assert_eq(sl_compare_finer(d[0], d[1], 270e-9, 0, &e1), SL_OK, "%s", sl_error_message());
    cr_assert_eq(sl_compare_finer(d[1], d[2], 270e-9, 0, &e2), SL_OK, "%s", sl_error_message());
    double q = log2(e1.max / e2.max);
    cr_log_info("wall_shear = %s, order 4: differences %.3e, %.3e h2, observed order %.2f", ws[k],
                e1.max, e2.max, q);
    cr_expect(q >= 3.6 && q <= 4.4, "wall_shear = %s: observed order %.2f (%.3e, %.3e h2)", ws[k],
              q, e1.max, e2.max);
    cr_expect(e2.max < 1e-5, "wall_shear = %s: difference %.3e h2 at 256 cells", ws[k], e2.max);
    for (int i = 0; i < 3; i++) rm_tmpdir(d[i]);
  }
}

/* At order 4 the nonlinear operator keeps its identities: the implicit
 * pressure is -gamma times the scheme's 5-point Laplacian of h, and dH = 0
 * gives the linear shear. */
Test(wall_shear, order_4_pressure_is_minus_gamma_curvature)
{
  sl_params p = base(SL_WALL_SHEAR_NONLINEAR);
  p.order = 4;
  sl_grid *g;
  sl_film *F = make_film(&p, &g);
  double D[N], h[N], pr[N], q[N], pa[N];
  profile(g, 0.4 * p.h2, D);
  sl_film_fields(F, D, h, NULL, NULL, pr, NULL); /* point values */
  sl_stencil_to_averages(4, h, h, N);
  sl_stencil_to_averages(4, pr, pr, N);
  sl_film_pressure_stencil(F, h, q);
  cr_expect(maxdiff(pr, q, N) < 1e-10 * maxabs(pr, N), "p vs -gamma D2 h: %.3g",
            maxdiff(pr, q, N) / maxabs(pr, N));
  sl_params l = base(SL_WALL_SHEAR_LINEAR);
  l.order = 4;
  sl_elastic *Q;
  cr_assert_eq(sl_elastic_create(&Q, &l, g, NULL), 0);
  double dH[N + 1] = {0};
  cr_assert_eq(sl_elastic_shear_pressure(F->E, D, dH, NULL, pa, NULL, 1e-15, 200), 1);
  sl_elastic_pressure(Q, D, q);
  cr_expect(maxdiff(pa, q, N) <= 1e-14 * maxabs(q, N));
  sl_elastic_destroy(&Q);
  destroy_film(&F, &g);
}

/* J v at order 4 against a central difference of the right-hand side, as
 * jtimes_matches_central_difference does at order 2 (nonlinear shear). */
Test(wall_shear, order_4_jtimes_matches_central_difference)
{
  const sl_drag drags[] = {SL_DRAG_NONLINEAR, SL_DRAG_LINEAR, SL_DRAG_OFF};
  for (int k = 0; k < 3; k++) {
    sl_params p = base(SL_WALL_SHEAR_NONLINEAR);
    p.drag = drags[k];
    p.order = 4;
    double e = jtimes_error(p);
    cr_expect(e < 1e-5, "drag %d: |Jv - dq| = %.3g relative", k, e);
  }
}

/* ---------------------------------------------------------------- the screening's form */

/* [model] shear_screening's three forms against their formulas (docs/model.md §13): odd,
 * x = X at long waves, screened at short ones. */
Test(wall_shear, screening_forms)
{
  const double xs[] = {1e-3, 0.1, 0.5, 1.0, 3.0, 30.0};
  for (int i = 0; i < 6; i++) {
    double X = xs[i];
    double q4 = X / (1 + X * X * X * X), q2 = X / (1 + X * X);
    double r1 = X * cosh(X) / (cosh(X) * cosh(X) + X * X);
    double a4 = sl_green_shear_screened(X, SL_SHEAR_SCREEN_QUARTIC);
    double a2 = sl_green_shear_screened(X, SL_SHEAR_SCREEN_QUADRATIC);
    double as = sl_green_shear_screened(X, SL_SHEAR_SCREEN_STOKES);
    cr_expect(fabs(a4 - q4) <= 1e-15 * q4, "quartic at X %g: %.17g, expected %.17g", X, a4, q4);
    cr_expect(fabs(a2 - q2) <= 1e-15 * q2, "quadratic at X %g: %.17g, expected %.17g", X, a2, q2);
    cr_expect(fabs(as - r1) <= 1e-14 * r1, "stokes at X %g: %.17g, expected %.17g", X, as, r1);
    cr_expect_eq(a4, sl_green_shear_amplitude(X), "quartic is the default amplitude");
    cr_expect_eq(sl_green_shear_screened(-X, SL_SHEAR_SCREEN_QUADRATIC), -a2);
    cr_expect_eq(sl_green_shear_screened(-X, SL_SHEAR_SCREEN_STOKES), -as);
  }
  /* long waves: X to O(X^3) for quadratic and Stokes (r1 = X - 3 X^3/2 + ...) */
  double X = 1e-3;
  cr_expect(fabs(sl_green_shear_screened(X, SL_SHEAR_SCREEN_QUADRATIC) / X - 1 + X * X) < 1e-11);
  cr_expect(fabs(sl_green_shear_screened(X, SL_SHEAR_SCREEN_STOKES) / X - 1 + 1.5 * X * X) < 1e-11);
  /* beyond cosh's range the Stokes factor is 0, not NaN */
  cr_expect_eq(sl_green_shear_screened(800.0, SL_SHEAR_SCREEN_STOKES), 0.0);
}

/* The key reaches both solvers: deck.ini echoes it (with the wall shear only), summary.json
 * has it, and a form other than the default changes `softlevel linear`'s and `softlevel run`'s
 * widths, while naming the default changes nothing. */
Test(wall_shear, screening_key_reaches_the_solvers)
{
  char *tmp = make_tmpdir(), p[4096];
  const char *deck = "[film]\nh1 = 395 nm\nh2 = 395 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
                     "[substrate]\ntype = elastic\nE = 50 kPa\ns0 = 1.5 um\n"
                     "[model]\nwall_shear = linear\n[grid]\nxmin = -20 um\nxmax = 20 um\n"
                     "cells = 256\norder = 2\n[time]\noutputs = 20 s, 200 s\n";
  snprintf(p, sizeof p, "%s/d.deck", tmp);
  write_text(p, deck);
  const char *form[] = {"", "quartic", "quadratic", "stokes"};
  for (int c = 0; c < 2; c++)
    for (int i = 0; i < 4; i++) {
      char set[64] = "";
      if (i) snprintf(set, sizeof set, "--set model.shear_screening=%s", form[i]);
      cr_assert_eq(sh(tmp, "'%s' %s %s/d.deck %s -o %s/%s%d --force -q", bin_path(),
                      c ? "run" : "linear", tmp, set, tmp, c ? "r" : "l", i),
                   0, "%s %s failed (%s/out.txt)", c ? "run" : "linear", form[i], tmp);
    }
  for (int c = 0; c < 2; c++) {
    const char *k = c ? "r" : "l";
    char a[4096], b[4096];
    for (int i = 1; i < 4; i++) {
      snprintf(a, sizeof a, "%s/%s%d/deck.ini", tmp, k, i);
      char want[64];
      snprintf(want, sizeof want, "shear_screening = %s", form[i]);
      cr_expect(strstr(slurp(a), want), "%s: no '%s'", a, want);
      snprintf(a, sizeof a, "%s/%s%d/summary.json", tmp, k, i);
      snprintf(want, sizeof want, "\"%s\"", form[i]);
      const char *js = slurp(a), *at = strstr(js, "\"shear_screening\"");
      cr_expect(at && strstr(at, want), "%s: shear_screening is not %s", a, want);
    }
    snprintf(a, sizeof a, "%s/%s0/series.csv", tmp, k);
    snprintf(b, sizeof b, "%s/%s1/series.csv", tmp, k);
    char *s0 = strdup(slurp(a)), *s1 = strdup(slurp(b));
    cr_expect_str_eq(s0, s1, "%s: naming the default changed the series", k);
    for (int i = 2; i < 4; i++) {
      snprintf(b, sizeof b, "%s/%s%d/series.csv", tmp, k, i);
      cr_expect(strcmp(s0, slurp(b)), "%s: shear_screening = %s left the series unchanged", k,
                form[i]);
    }
    free(s0);
    free(s1);
  }
  /* without the wall shear, deck.ini has no screening line */
  cr_assert_eq(sh(tmp, "'%s' linear %s/d.deck --set model.wall_shear=off -o %s/off --force -q",
                  bin_path(), tmp, tmp),
               0);
  snprintf(p, sizeof p, "%s/off/deck.ini", tmp);
  cr_expect(!strstr(slurp(p), "shear_screening"), "%s echoes the screening without the shear", p);
  rm_tmpdir(tmp);
}

/* `softlevel field` loads the layer with the deck's screening form: its
 * surface is the run's delta and u_s for each form (it was the quartic form
 * whatever the deck said), and the forms differ there. */
Test(wall_shear, field_surface_follows_the_screening_form)
{
  enum { NC = 128 };
  double us0[NC];
  for (int f = 0; f < 3; f++) {
    sl_params p = base(SL_WALL_SHEAR_LINEAR);
    p.cells = NC;
    p.shear_screening = (sl_shear_screening)f;
    sl_grid *g = NULL;
    sl_elastic *E = NULL;
    sl_field *F = NULL;
    cr_assert_eq(sl_grid_create(&g, p.cells, p.xmin, p.xmax), 0);
    cr_assert_eq(sl_elastic_create(&E, &p, g, NULL), 0, "%s", sl_error_message());
    cr_assert_eq(sl_field_create(&F, &p, g), 0, "%s", sl_error_message());
    double D[NC], hm[NC], de[NC], us[NC], pr[NC], ux[NC], uz[NC];
    for (int i = 0; i < NC; i++) D[i] = 0.5 * p.h2 * tanh(g->x[i] / 0.7e-6);
    sl_elastic_fields(E, D, hm, de, us, pr);
    cr_assert_eq(sl_field_set_state(F, D, pr), 0, "%s", sl_error_message());
    sl_field_at_depth(F, 0.0, ux, uz);
    double md = 0, eu = 0, ez = 0, dus = 0;
    for (int i = 0; i < NC; i++) {
      md = fmax(md, fabs(de[i]));
      ez = fmax(ez, fabs(uz[i] - de[i]));
      eu = fmax(eu, fabs(ux[i] - us[i]));
      if (f == 0) us0[i] = us[i];
      dus = fmax(dus, fabs(us[i] - us0[i]));
    }
    cr_expect(ez <= 1e-12 * md && eu <= 1e-12 * md, "form %d: surface %.3g, %.3g of max|delta|", f,
              ez / md, eu / md);
    if (f) cr_expect(dus > 1e-6 * md, "form %d: u_s as the quartic's (%.3g)", f, dus / md);
    sl_field_destroy(&F);
    sl_elastic_destroy(&E);
    sl_grid_destroy(&g);
  }
}
