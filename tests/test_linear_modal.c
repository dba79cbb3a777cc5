/*
 * test_linear_modal.c - the modal (cosine-basis, finite-domain) linear
 * solution (src/linear/linear_modal.c).
 *
 * Independent checks: the infinite-line quadrature of linear.c for the step
 * (on a domain wide enough that its ends do not matter the two are different
 * methods for the same function; on the deck's +-20 um they differ by the
 * quadrature's domain-end floor, which the modal solution does not have),
 * exact volume from the samples, the limit t -> 0, a single mode against
 * Omega and the filter, and the semigroup property E(t1) E(t2 - t1) = E(t2).
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sl_error.h"
#include "sl_green.h"
#include "sl_linear.h"
#include "support.h"

#define PI 3.14159265358979323846

/* The Fig. 5 case (inputs/paper_fig5.deck) on [-X, X]. */
static sl_params fig5(sl_liquid liquid, sl_substrate sub, double X)
{
  return fig5_case(liquid, sub, X);
}

/* The deck's step, Delta0 = (h2/2) sign(x), as four samples. */
static sl_linear_modal *make_step(const sl_params *p)
{
  double x[4] = {p->xmin, 0.0, 0.0, p->xmax};
  double d[4] = {-0.5 * p->h2, -0.5 * p->h2, 0.5 * p->h2, 0.5 * p->h2};
  sl_linear_modal *M = NULL;
  int rc = sl_linear_modal_create(&M, p, 4, x, d);
  cr_assert(rc == SL_OK, "sl_linear_modal_create: %s", sl_error_message());
  return M;
}

static sl_linear *make_quad(const sl_params *p)
{
  sl_linear *L = NULL;
  int rc = sl_linear_create(&L, p);
  cr_assert(rc == SL_OK, "sl_linear_create: %s", sl_error_message());
  return L;
}

typedef struct {
  double *h, *d, *u, *p;
} fields;

/* h, delta, u_s and p of n points, zero, in one block. */
static fields alloc_fields(long n)
{
  double *v = calloc(4 * (size_t)n, sizeof(double));
  cr_assert(v);
  return (fields){v, v + n, v + 2 * n, v + 3 * n};
}

static void free_fields(fields *f) { free(f->h); }

/* Cell centres of n cells on [xmin, xmax] (the driver's points). */
static double *centres(const sl_params *p, long n)
{
  double *x = malloc(n * sizeof *x), dx = (p->xmax - p->xmin) / n;
  cr_assert(x);
  for (long i = 0; i < n; i++) x[i] = p->xmin + (i + 0.5) * dx;
  return x;
}

static void eval_modal(sl_linear_modal *M, double t, long n, const double *x, fields *f)
{
  int rc = sl_linear_modal_eval(M, t, n, x, f->h, f->d, f->u, f->p);
  cr_assert(rc == SL_OK, "sl_linear_modal_eval(t = %g s): %s", t, sl_error_message());
}

static void eval_quad(sl_linear *L, double t, long n, const double *x, fields *f)
{
  int rc = sl_linear_eval(L, t, n, x, f->h, f->d, f->u, f->p);
  cr_assert(rc == SL_OK, "sl_linear_eval(t = %g s): %s", t, sl_error_message());
}

static double maxabs(long n, const double *a)
{
  double m = 0.0;
  for (long i = 0; i < n; i++) m = fmax(m, fabs(a[i]));
  return m;
}

/* Modal against quadrature for the step at times t[]: the max differences of
 * h and delta (in h2) and of u_s and p (relative to their max) must stay
 * below tol_h and tol_up. */
static void step_agrees(sl_liquid liq, sl_substrate sub, double X, long n, const double *t, int nt,
                        double tol_h, double tol_up)
{
  sl_params p = fig5(liq, sub, X);
  sl_linear_modal *M = make_step(&p);
  sl_linear *L = make_quad(&p);
  double *x = centres(&p, n);
  fields a = alloc_fields(n), b = alloc_fields(n);
  for (int k = 0; k < nt; k++) {
    eval_modal(M, t[k], n, x, &a);
    eval_quad(L, t[k], n, x, &b);
    double eh = 0.0, ed = 0.0, eu = 0.0, ep = 0.0;
    for (long i = 0; i < n; i++) {
      eh = fmax(eh, fabs(a.h[i] - b.h[i]));
      ed = fmax(ed, fabs(a.d[i] - b.d[i]));
      eu = fmax(eu, fabs(a.u[i] - b.u[i]));
      ep = fmax(ep, fabs(a.p[i] - b.p[i]));
    }
    double um = maxabs(n, b.u), pm = maxabs(n, b.p);
    cr_expect(eh < tol_h * p.h2, "t = %g s: max |h_modal - h_quad| = %.3g h2", t[k], eh / p.h2);
    cr_expect(ed < tol_h * p.h2, "t = %g s: max |delta| diff = %.3g h2", t[k], ed / p.h2);
    cr_expect(eu <= tol_up * um, "t = %g s: max |u_s| diff = %.3g of max", t[k],
              um > 0 ? eu / um : eu);
    cr_expect(ep <= tol_up * pm, "t = %g s: max |p| diff = %.3g of max", t[k], ep / pm);
  }
  free_fields(&a);
  free_fields(&b);
  free(x);
  sl_linear_destroy(&L);
  sl_linear_modal_destroy(&M);
}

/* ------------------------------------------------- modal vs quadrature */

/* On +-200 um the ends are 100 elastic ranges away: the two methods agree to
 * round-off (measured 2.5e-14 h2 for h, 3e-13 of max |p|). */
Test(linear_modal, step_matches_quadrature_wide_domain)
{
  const double t[] = {1.0, 10.0, 100.0};
  step_agrees(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC, 200e-6, 256, t, 3, 1e-12, 5e-12);
}

/* Stokes levels short waves slowly (W ~ gamma l/(2 eta)): 1.3e5 modes at
 * 10 s on +-200 um, and p's terms gamma l^2 a_m E_m then carry more round-off
 * (measured 3.8e-11 of max |p|; h still 1e-14 h2). */
Test(linear_modal, stokes_matches_quadrature_wide_domain)
{
  const double t[] = {10.0, 100.0};
  step_agrees(SL_LIQUID_STOKES, SL_SUBSTRATE_ELASTIC, 200e-6, 128, t, 2, 1e-12, 2e-10);
}

/* Rigid: the levelling width at 100 s is ~0.4 um, so even +-20 um is wide. */
Test(linear_modal, rigid_matches_quadrature)
{
  const double t[] = {1.0, 10.0, 100.0};
  step_agrees(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_RIGID, 20e-6, 512, t, 3, 1e-12, 5e-12);
  step_agrees(SL_LIQUID_STOKES, SL_SUBSTRATE_RIGID, 20e-6, 256, t + 1, 2, 1e-12, 5e-12);
}

/* On the deck's +-20 um the infinite-line solution feels nothing of the ends;
 * the solid's response to the step reaches them (elastic range l_e = 1.3 um,
 * decay e^(-0.7 x/l_e)), so the two differ by the quadrature's domain-end
 * floor, measured 1.7e-5 h2 at x = -20 um at every t in 1..100 s, 3.8e-7 h2
 * for |x| < 10 um (and at t = 0: the solid responds at once).  The modal
 * solution is the one with no-flux ends: zero slope of h at both ends, which
 * the quadrature lacks, and exact volume (zero for the step). */
Test(linear_modal, step_domain_end_floor_20um)
{
  sl_params p = fig5(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC, 20e-6);
  sl_linear_modal *M = make_step(&p);
  sl_linear *L = make_quad(&p);
  const long n = 2048;
  double *x = centres(&p, n);
  double ends[2] = {p.xmin, p.xmax};
  fields a = alloc_fields(n), b = alloc_fields(n), e = alloc_fields(2), q = alloc_fields(2);
  const double t[] = {1.0, 10.0, 100.0};
  for (int k = 0; k < 3; k++) {
    eval_modal(M, t[k], n, x, &a);
    eval_quad(L, t[k], n, x, &b);
    double emax = 0.0, ecen = 0.0, vol = 0.0, dx = (p.xmax - p.xmin) / n;
    for (long i = 0; i < n; i++) {
      double d = fabs(a.h[i] - b.h[i]);
      emax = fmax(emax, d);
      if (fabs(x[i]) < 10e-6) ecen = fmax(ecen, d);
      vol += (a.h[i] - a.d[i] - sl_params_h0(&p)) * dx;
    }
    cr_expect(emax > 5e-6 * p.h2 && emax < 3e-5 * p.h2,
              "t = %g s: the floor max |h_modal - h_quad| = %.3g h2, expected ~1.7e-5", t[k],
              emax / p.h2);
    cr_expect(ecen < 1e-6 * p.h2, "t = %g s: |x| < 10 um: %.3g h2", t[k], ecen / p.h2);
    /* the step's excess volume is 0; the midpoint rule integrates every mode
     * below 2 n exactly */
    cr_expect(fabs(vol) < 1e-13 * p.h2 * (p.xmax - p.xmin), "t = %g s: modal volume %.3g m2", t[k],
              vol);
    /* no-flux ends: dh/dx = 0 (a one-sided difference over 0.2 nm) */
    for (int s = 0; s < 2; s++) {
      double xx[2] = {ends[s] + (s ? -2e-10 : 0.0), ends[s] + (s ? 0.0 : 2e-10)};
      eval_modal(M, t[k], 2, xx, &e);
      eval_quad(L, t[k], 2, xx, &q);
      double sm = (e.h[1] - e.h[0]) / 2e-10, sq = (q.h[1] - q.h[0]) / 2e-10;
      cr_expect(fabs(sm) < 1e-3 * fabs(sq) && fabs(sq) > 0.0,
                "t = %g s, end %d: slope modal %.3g, quadrature %.3g", t[k], s, sm, sq);
    }
  }
  free_fields(&a);
  free_fields(&b);
  free_fields(&e);
  free_fields(&q);
  free(x);
  sl_linear_destroy(&L);
  sl_linear_modal_destroy(&M);
}

/* ------------------------------------------------------------ t = 0 */

/* The step at t = 0 against the quadrature's exact t = 0 (closed-form tails)
 * on +-200 um: Delta is the step exactly; h from 2^17 modes, whose error
 * grows towards the jump (measured 2.7e-7 h2 at 1 um, 3.7e-6 h2 at 0.1 um,
 * 3.7e-5 h2 at 10 nm); p (Gaussian summation) 1.4e-4 relative at 1 um, 8.5e-3
 * at 0.1 um; u_s to round-off. */
Test(linear_modal, step_at_t0)
{
  sl_params p = fig5(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC, 200e-6);
  sl_linear_modal *M = make_step(&p);
  sl_linear *L = make_quad(&p);
  const double x[] = {-1e-5, -1e-6, -1e-7, 0.0, 1e-7, 3e-7, 1e-6, 3e-6, 1e-5, 1e-4};
  const long n = sizeof x / sizeof x[0];
  fields a = alloc_fields(n), b = alloc_fields(n);
  eval_modal(M, 0.0, n, x, &a);
  eval_quad(L, 0.0, n, x, &b);
  double h0 = sl_params_h0(&p), um = maxabs(n, b.u);
  for (long i = 0; i < n; i++) {
    double step = x[i] > 0 ? 0.5 * p.h2 : (x[i] < 0 ? -0.5 * p.h2 : 0.0);
    double ax = fabs(x[i]);
    cr_expect(fabs(a.h[i] - a.d[i] - h0 - step) < 1e-15 * p.h2, "x = %g m: Delta is not the step",
              x[i]);
    double tol_h = ax >= 1e-6 ? 5e-7 : 6e-6;
    cr_expect(fabs(a.h[i] - b.h[i]) < tol_h * p.h2, "x = %g m: |dh| = %.3g h2", x[i],
              fabs(a.h[i] - b.h[i]) / p.h2);
    cr_expect(fabs(a.u[i] - b.u[i]) < 1e-12 * um, "x = %g m: u_s", x[i]);
    if (ax > 0.0) {
      /* + 1e-9 Pa: at 100 um both are round-off (~1e-12 Pa) */
      double tol_p = ax >= 1e-6 ? 3e-4 : 2e-2;
      cr_expect(fabs(a.p[i] - b.p[i]) < tol_p * fabs(b.p[i]) + 1e-9,
                "x = %g m: p %.6g, quadrature %.6g", x[i], a.p[i], b.p[i]);
    }
  }
  free_fields(&a);
  free_fields(&b);
  sl_linear_destroy(&L);
  sl_linear_modal_destroy(&M);
}

/* A piecewise-linear profile with a jump and kinks, partly outside the domain
 * (clipped): Delta at t = 0 is the profile itself, and Delta(t) returns to it
 * as t -> 0 (the kinks smooth over a length that shrinks with t). */
static const double pl_x[] = {-25e-6, -7.3e-6, -2.1e-6, 1.7e-6, 1.7e-6, 6.2e-6, 21e-6};
static const double pl_d[] = {-41e-9, -38e-9, -12e-9, 9e-9, 47e-9, 52e-9, 55e-9};
#define PL_N 7

static double pl_at(double x)
{
  for (int k = 0; k + 1 < PL_N; k++)
    if (x >= pl_x[k] && x < pl_x[k + 1])
      return pl_d[k] + (pl_d[k + 1] - pl_d[k]) * (x - pl_x[k]) / (pl_x[k + 1] - pl_x[k]);
  return pl_d[PL_N - 1];
}

/* The profile on segment k at x. */
static double pl_seg(int k, double x)
{
  return pl_d[k] + (pl_d[k + 1] - pl_d[k]) * (x - pl_x[k]) / (pl_x[k + 1] - pl_x[k]);
}

/* The exact integral of the profile over [a, b] (trapezoids, clipped). */
static double pl_volume(double a, double b)
{
  double v = 0.0;
  for (int k = 0; k + 1 < PL_N; k++) {
    double u = fmax(pl_x[k], a), w = fmin(pl_x[k + 1], b);
    if (w > u) v += 0.5 * (pl_seg(k, u) + pl_seg(k, w)) * (w - u);
  }
  return v;
}

Test(linear_modal, piecewise_linear_returns_to_delta0)
{
  sl_params p = fig5(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC, 20e-6);
  sl_linear_modal *M = NULL;
  cr_assert(sl_linear_modal_create(&M, &p, PL_N, pl_x, pl_d) == SL_OK, "%s", sl_error_message());
  const long n = 203;
  double *x = centres(&p, n);
  fields a = alloc_fields(n);
  eval_modal(M, 0.0, n, x, &a);
  double h0 = sl_params_h0(&p), prev = INFINITY;
  for (long i = 0; i < n; i++)
    cr_expect(fabs(a.h[i] - a.d[i] - h0 - pl_at(x[i])) < 1e-15 * p.h2, "t = 0, x = %g m", x[i]);
  const double t[] = {1e-1, 1e-3, 1e-5};
  for (int k = 0; k < 3; k++) {
    eval_modal(M, t[k], n, x, &a);
    double e = 0.0;
    for (long i = 0; i < n; i++) e = fmax(e, fabs(a.h[i] - a.d[i] - h0 - pl_at(x[i])));
    cr_expect(e < 0.5 * prev, "t = %g s: max |Delta - Delta0| = %.3g h2 did not halve", t[k],
              e / p.h2);
    prev = e;
  }
  cr_expect(prev < 1e-4 * p.h2, "t = 1e-5 s: max |Delta - Delta0| = %.3g h2", prev / p.h2);
  free_fields(&a);
  free(x);
  sl_linear_modal_destroy(&M);
}

/* ------------------------------------------------------------- volume */

/* The volume of Delta is that of the samples, exactly, at every t: the
 * midpoint rule on n cells integrates every cosine mode m < 2n exactly, and
 * the modes above are negligible at the times t[] (Stokes levels short waves
 * slowly, W ~ l: from 100 s on with n = 2048). */
static void volume_exact(const sl_params *p, long ns, const double *xs, const double *ds,
                         double vol0, const double t[2])
{
  sl_linear_modal *M = NULL;
  cr_assert(sl_linear_modal_create(&M, p, ns, xs, ds) == SL_OK, "%s", sl_error_message());
  const long n = 2048;
  double *x = centres(p, n), a0;
  double L = p->xmax - p->xmin, dx = L / n, h0 = sl_params_h0(p);
  fields a = alloc_fields(n);
  cr_assert(sl_linear_modal_modes(M, 0.0, 1, &a0) == SL_OK);
  cr_expect(fabs(a0 * L - vol0) < 1e-14 * p->h2 * L, "mean mode %.17g m, samples %.17g m", a0 * L,
            vol0);
  for (int k = 0; k < 2; k++) {
    eval_modal(M, t[k], n, x, &a);
    double v = 0.0;
    for (long i = 0; i < n; i++) v += (a.h[i] - a.d[i] - h0) * dx;
    cr_expect(fabs(v - vol0) < 1e-13 * p->h2 * L, "t = %g s: volume %.17g, expected %.17g m2", t[k],
              v, vol0);
  }
  free_fields(&a);
  free(x);
  sl_linear_modal_destroy(&M);
}

Test(linear_modal, volume_exact_tanh_and_piecewise_linear)
{
  sl_params p = fig5(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC, 20e-6);
  const long ns = 3001;
  double *xs = malloc(ns * sizeof *xs), *ds = malloc(ns * sizeof *ds), v = 0.0;
  cr_assert(xs && ds);
  for (long k = 0; k < ns; k++) {
    xs[k] = p.xmin + (p.xmax - p.xmin) * k / (ns - 1.0);
    ds[k] = 0.5 * p.h2 * tanh((xs[k] - 1.3e-6) / 0.5e-6) + 7e-9;
    if (k) v += 0.5 * (ds[k] + ds[k - 1]) * (xs[k] - xs[k - 1]);
  }
  const double tl[2] = {1.0, 1e4}, ts[2] = {100.0, 1e4};
  volume_exact(&p, ns, xs, ds, v, tl);
  volume_exact(&p, PL_N, pl_x, pl_d, pl_volume(p.xmin, p.xmax), tl);
  p = fig5(SL_LIQUID_STOKES, SL_SUBSTRATE_ELASTIC, 20e-6);
  volume_exact(&p, PL_N, pl_x, pl_d, pl_volume(p.xmin, p.xmax), ts);
  free(xs);
  free(ds);
}

/* ------------------------------------------------------- mode by mode */

/* One mode a cos(l_3 (x - xmin)) plus a mean: every field against Omega, the
 * filter and i ks~ at l_3 = 3 pi/L, formulas written out here (docs/model.md
 * §4: a pressure cos(l x) moves the surface by +(i ks~/mu) sin(l x)). */
static void single_mode(sl_liquid liq, sl_substrate sub)
{
  sl_params p = fig5(liq, sub, 20e-6);
  p.xmin = -13.7e-6; /* not symmetric: the phase origin is xmin */
  const double a[4] = {4.1e-9, 0.0, 0.0, 23.7e-9}, L = p.xmax - p.xmin, l = 3.0 * PI / L;
  sl_linear_modal *M = NULL;
  cr_assert(sl_linear_modal_create_modes(&M, &p, 4, a) == SL_OK, "%s", sl_error_message());
  const double x[] = {p.xmin, -5.3e-6, 0.0, 2.9e-6, 11.1e-6, p.xmax};
  const long n = 6;
  fields f = alloc_fields(n);
  double w = liq == SL_LIQUID_STOKES ? sl_linear_omega2(&p, l) : sl_linear_omega(&p, l);
  double F = sl_linear_filter(&p, l), ik = 0.0;
  if (sub == SL_SUBSTRATE_ELASTIC)
    ik = liq == SL_LIQUID_STOKES ? sl_linear_iks2(&p, l) : sl_green_iks(l, p.s0);
  const double t[] = {0.0, 37.0, 2.9e4};
  for (int k = 0; k < 3; k++) {
    eval_modal(M, t[k], n, x, &f);
    double A = a[3] * exp(-w * t[k]), h0 = sl_params_h0(&p);
    for (long i = 0; i < n; i++) {
      double c = cos(l * (x[i] - p.xmin)), s = sin(l * (x[i] - p.xmin));
      double ph = p.gamma * l * l * A * F * c;
      cr_expect(fabs(f.h[i] - (h0 + a[0] + A * F * c)) < 1e-15 * h0, "t %g x %g: h", t[k], x[i]);
      cr_expect(fabs(f.d[i] - A * (F - 1.0) * c) < 1e-13 * a[3], "t %g x %g: delta", t[k], x[i]);
      cr_expect(fabs(f.p[i] - ph) < 1e-13 * p.gamma * l * l * a[3], "t %g x %g: p %g vs %g", t[k],
                x[i], f.p[i], ph);
      double ku = sub == SL_SUBSTRATE_ELASTIC ? ik / p.mu * p.gamma * l * l : 0.0;
      double us = ku * A * F * s;
      cr_expect(fabs(f.u[i] - us) <= 1e-13 * fabs(ku * a[3]),
                "model %d/%d, t %g x %g: u_s %.3e vs %.3e", liq, sub, t[k], x[i], f.u[i], us);
    }
  }
  cr_expect(sub == SL_SUBSTRATE_RIGID ? F == 1.0 : F < 0.999, "the filter (F = %g)", F);
  free_fields(&f);
  sl_linear_modal_destroy(&M);
}

Test(linear_modal, single_mode_every_model)
{
  single_mode(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC);
  single_mode(SL_LIQUID_STOKES, SL_SUBSTRATE_ELASTIC);
  single_mode(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_RIGID);
  single_mode(SL_LIQUID_STOKES, SL_SUBSTRATE_RIGID);
}

/* Evolving to t1, restarting from the coefficients there and evolving by
 * t2 - t1 gives the solution at t2 (and the mean is unchanged). */
Test(linear_modal, restart_from_modes_is_the_same_evolution)
{
  sl_liquid liq[2] = {SL_LIQUID_LUBRICATION, SL_LIQUID_STOKES};
  for (int q = 0; q < 2; q++) {
    sl_params p = fig5(liq[q], SL_SUBSTRATE_ELASTIC, 20e-6);
    sl_linear_modal *M = make_step(&p), *R = NULL;
    const double t1 = q ? 100.0 : 10.0, t2 = 2.9e3;
    const long K = 1L << 14, n = 257;
    double *a = malloc(K * sizeof *a), *x = centres(&p, n);
    cr_assert(a && sl_linear_modal_modes(M, t1, K, a) == SL_OK, "%s", sl_error_message());
    cr_expect(fabs(a[0]) < 1e-30, "the step's mean mode is %g m", a[0]);
    cr_assert(sl_linear_modal_create_modes(&R, &p, K, a) == SL_OK, "%s", sl_error_message());
    fields f = alloc_fields(n), g = alloc_fields(n);
    eval_modal(M, t2, n, x, &f);
    eval_modal(R, t2 - t1, n, x, &g);
    for (long i = 0; i < n; i++) {
      cr_expect(fabs(f.h[i] - g.h[i]) < 1e-14 * p.h2, "x = %g m: h", x[i]);
      cr_expect(fabs(f.d[i] - g.d[i]) < 1e-14 * p.h2, "x = %g m: delta", x[i]);
    }
    free_fields(&f);
    free_fields(&g);
    free(a);
    free(x);
    sl_linear_modal_destroy(&R);
    sl_linear_modal_destroy(&M);
  }
}

/* ------------------------------------------------------------- errors */

static void expect_fail(int rc, const char *what)
{
  cr_expect(rc == SL_ERR_INVALID, "expected SL_ERR_INVALID, got %d", rc);
  cr_expect(strstr(sl_error_message(), what) != NULL, "message '%s' lacks '%s'", sl_error_message(),
            what);
}

Test(linear_modal, errors_are_reported)
{
  sl_params p = fig5(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC, 20e-6);
  sl_linear_modal *M = NULL;
  double x[4] = {-20e-6, 0.0, 0.0, 20e-6}, d[4] = {-6e-8, -6e-8, 6e-8, 6e-8};
  expect_fail(sl_linear_modal_create(&M, &p, 1, x, d), "at least 2 samples");
  cr_expect(M == NULL);
  double xb[4] = {-20e-6, 1e-6, 0.0, 20e-6};
  expect_fail(sl_linear_modal_create(&M, &p, 4, xb, d), "x decreases at sample 2");
  double x3[4] = {-20e-6, 0.0, 0.0, 0.0};
  expect_fail(sl_linear_modal_create(&M, &p, 4, x3, d), "three samples");
  double xs[4] = {-19e-6, 0.0, 0.0, 20e-6};
  expect_fail(sl_linear_modal_create(&M, &p, 4, xs, d), "not the domain");
  double dn[4] = {-6e-8, NAN, 6e-8, 6e-8};
  expect_fail(sl_linear_modal_create(&M, &p, 4, x, dn), "sample 1 is not finite");
  double an[2] = {0.0, INFINITY};
  expect_fail(sl_linear_modal_create_modes(&M, &p, 2, an), "coefficient 1 is not finite");
  sl_params q = p;
  q.xmax = q.xmin;
  expect_fail(sl_linear_modal_create(&M, &q, 4, x, d), "xmin < xmax");
  q = p;
  q.eta = 0.0;
  expect_fail(sl_linear_modal_create(&M, &q, 4, x, d), "eta > 0");
  cr_expect(M == NULL);

  cr_assert(sl_linear_modal_create(&M, &p, 4, x, d) == SL_OK);
  double h, pt = 20.5e-6;
  expect_fail(sl_linear_modal_eval(M, -1.0, 1, x, &h, NULL, NULL, NULL), "time must be");
  expect_fail(sl_linear_modal_eval(M, NAN, 1, x, &h, NULL, NULL, NULL), "time must be");
  expect_fail(sl_linear_modal_eval(M, 1.0, 1, &pt, &h, NULL, NULL, NULL), "outside the domain");
  expect_fail(sl_linear_modal_eval(M, 1e-9, 1, x, &h, NULL, NULL, NULL), "modes needed");
  cr_expect(sl_linear_modal_eval(M, 1.0, 1, x, &h, NULL, NULL, NULL) == SL_OK);
  sl_linear_modal_destroy(&M);
  cr_expect(M == NULL);
  sl_linear_modal_destroy(&M); /* NULL-safe */
}
