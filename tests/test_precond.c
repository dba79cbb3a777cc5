/* The preconditioner is exact where its approximations vanish: linear model,
 * full band.  And it conserves mass with a truncated band. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sl_film.h"
#include "sl_precond.h"
#include "support.h"

#define N 40

/* order 2 unless a test sets 4 */
static sl_params base(void)
{
  sl_params p =
      film_case(117e-9, 133e-9, 0.0307, 2.7e6, 3.3e3, 2.21e-6, -3.3e-6, 4.1e-6, N, 2, 1e-13);
  p.mobility = SL_MOBILITY_LINEAR;
  p.drag = SL_DRAG_LINEAR;
  return p;
}

static double maxabs(const double *v)
{
  double m = 0;
  for (int i = 0; i < N; i++) m = fmax(m, fabs(v[i]));
  return m;
}

/* Returns max |(I - g J) z - r| / max |r| with z = P^-1 r.  With step = 0
 * (linear model, Delta = 0) J z = rhs(z); with step = 1 the state is a
 * smoothed step and J z comes from sl_film_jtimes; step = 2: Delta = 0 and
 * J z from sl_film_jtimes (a model whose rhs is not linear in Delta). */
static double residual_at(sl_params p, int band, double g, double *sum_r, double *sum_z, int step)
{
  sl_grid *G;
  sl_film *F;
  sl_precond *P;
  F = make_film(&p, &G);
  cr_assert_eq(sl_precond_create(&P, F, band, NULL), 0);
  double y[N] = {0}, r[N], z[N], fz[N];
  if (step == 1)
    for (int i = 0; i < N; i++) y[i] = 0.5 * p.h2 * tanh(G->x[i] / 0.3e-6);
  int jcur = -1;
  cr_assert_eq(sl_precond_setup(P, y, g, 0, &jcur), 0);
  cr_assert_eq(jcur, 1);
  for (int i = 0; i < N; i++) r[i] = 1e-9 * sin(1.7 * i + 0.4) * (1 + 0.1 * i);
  cr_assert_eq(sl_precond_solve(P, r, z), 0);
  if (step) {
    double f0[N];
    cr_assert_eq(sl_film_rhs(F, y, f0), 0);
    sl_film_jtsetup(F, y, f0);
    cr_assert_eq(sl_film_jtimes(F, z, fz), 0);
  } else {
    cr_assert_eq(sl_film_rhs(F, z, fz), 0); /* linear model: rhs(z) = J z */
  }
  double res[N];
  *sum_r = *sum_z = 0;
  for (int i = 0; i < N; i++) {
    res[i] = z[i] - g * fz[i] - r[i];
    *sum_r += r[i];
    *sum_z += z[i];
  }
  sl_precond_destroy(&P);
  destroy_film(&F, &G);
  return maxabs(res) / maxabs(r);
}

static double residual(sl_params p, int band, double g, double *sum_r, double *sum_z)
{
  return residual_at(p, band, g, sum_r, sum_z, 0);
}

/* prec_band = auto (docs/model.md §10): 4, but on a layer thinner than the
 * film the power of two nearest 2 s0/dx if it is in [4, 32] (4 beyond); a
 * number given in the deck is used as it is. */
Test(precond, auto_band_covers_a_thin_layer_only)
{
  /* inputs/hard/thin_layer.deck: 20 nm under a film of h0 = 180 nm, 40 um */
  sl_params p = film_case(120e-9, 120e-9, 0.03, 2.5e6, 25e3, 20e-9, -20e-6, 20e-6, 2048, 4, 0);
  p.prec_band = SL_INT_AUTO;
  const long cells[] = {2048, 4096, 8192, 16384, 32768, 65536, 262144};
  const int want[] = {4, 4, 8, 16, 32, 4, 4}; /* 2 s0/dx = 2.05, 4.1 ... 32.8, 65.5, 262 */
  for (int i = 0; i < 7; i++) {
    p.cells = cells[i];
    cr_expect_eq(sl_precond_band(&p), want[i], "%ld cells: %d", cells[i], sl_precond_band(&p));
  }
  /* the default physics (s0 = 2 um > h0): 4 on every grid */
  sl_params q = film_case(120e-9, 120e-9, 0.03, 2.5e6, 25e3, 2e-6, -20e-6, 20e-6, 2048, 4, 0);
  q.prec_band = SL_INT_AUTO;
  for (int i = 0; i < 7; i++) {
    q.cells = cells[i];
    cr_expect_eq(sl_precond_band(&q), 4, "%ld cells", cells[i]);
  }
  /* s0 just below and above h0 */
  p.cells = 8192;                 /* dx = 4.88 nm */
  p.s0 = 0.99 * sl_params_h0(&p); /* 2 s0/dx = 73: beyond 32 */
  cr_expect_eq(sl_precond_band(&p), 4);
  p.s0 = 34e-9; /* 2 s0/dx = 13.9: 16 (nearer than 8 in ratio, 11.3 the boundary) */
  cr_expect_eq(sl_precond_band(&p), 16);
  p.s0 = 27e-9; /* 2 s0/dx = 11.06: 8 */
  cr_expect_eq(sl_precond_band(&p), 8);
  p.s0 = 1.01 * sl_params_h0(&p);
  cr_expect_eq(sl_precond_band(&p), 4);
  p.substrate = SL_SUBSTRATE_RIGID;
  p.s0 = 20e-9;
  cr_expect_eq(sl_precond_band(&p), 4);
  p.prec_band = 13;
  cr_expect_eq(sl_precond_band(&p), 13);
  p.prec_band = 0;
  cr_expect_eq(sl_precond_band(&p), 0);
}

Test(precond, exact_on_rigid_linear)
{
  sl_params p = base();
  p.substrate = SL_SUBSTRATE_RIGID;
  double sr, sz;
  cr_assert(residual(p, 0, 37.0, &sr, &sz) < 1e-10);
}

/* The residual is round-off for each band and g from 1e-3 to 1e5, and with
 * the drag off. */
static void exact_for_bands(sl_params p, const int *bands, int nb)
{
  double sr, sz;
  for (int b = 0; b < nb; b++)
    for (double g = 1e-3; g < 1e5; g *= 31) {
      double e = residual(p, bands[b], g, &sr, &sz);
      cr_assert(e < 1e-9, "order %d, band %d, g = %g: residual %g", sl_params_order(&p), bands[b],
                g, e);
    }
  p.drag = SL_DRAG_OFF;
  cr_assert(residual(p, 5, 411.0, &sr, &sz) < 1e-9);
}

/* With constant mobility the cosine-space correction makes it exact for any
 * band, with and without the drag's M0. */
Test(precond, exact_on_elastic_linear_for_any_band)
{
  sl_params p = base();
  exact_for_bands(p, (const int[]){0, 3, 8, N - 1}, 4);
}

/* With [model] wall_shear the symbols are the linear-shear ones: still exact
 * for the linearised equation (docs/model.md §13), for the linear shear and
 * for the linearisation of the nonlinear one about Delta = 0 (J v to 1e-6). */
Test(precond, exact_with_wall_shear)
{
  sl_params p = base();
  double sr, sz;
  p.wall_shear = SL_WALL_SHEAR_LINEAR;
  for (double g = 1e-3; g < 1e5; g *= 31) {
    double e = residual(p, 3, g, &sr, &sz);
    cr_expect(e < 1e-9, "linear shear, g = %g: residual %g", g, e);
  }
  p.wall_shear = SL_WALL_SHEAR_NONLINEAR;
  for (double g = 1e-3; g < 1e5; g *= 31) {
    double e = residual_at(p, 3, g, &sr, &sz, 2);
    cr_expect(e < 1e-5, "nonlinear shear, g = %g: residual %g", g, e);
  }
}

/* Nonlinear mobility: approximate, but mass-conserving, and a band helps. */
Test(precond, nonlinear_mobility_conserves_mass_and_band_helps)
{
  sl_params p = base();
  p.mobility = SL_MOBILITY_NONLINEAR;
  double e[2], sr, sz;
  const int bands[] = {0, 8};
  for (int b = 0; b < 2; b++) {
    e[b] = residual_at(p, bands[b], 500.0, &sr, &sz, 1);
    cr_assert(fabs(sr - sz) < 1e-13 * fabs(sr) + 1e-22, "sum r %g, sum z %g", sr, sz);
  }
  cr_assert(e[1] < e[0], "band 8 (%g) must beat band 0 (%g)", e[1], e[0]);
  cr_assert(e[1] > 1e-6, "variable mobility cannot be exact (%g)", e[1]);
}

/* Fourth order ([grid] order = 4): the wider local band (half width 4) and
 * the fourth-order symbols keep the preconditioner exact for the linearised
 * equation at any band, rigid and elastic, with and without the drag. */
Test(precond, exact_at_order_4_for_any_band)
{
  sl_params p = base();
  p.order = 4;
  exact_for_bands(p, (const int[]){0, 2, 4, 9, N - 1}, 5);
  double sr, sz;
  p.substrate = SL_SUBSTRATE_RIGID;
  p.drag = SL_DRAG_OFF;
  cr_assert(residual(p, 0, 37.0, &sr, &sz) < 1e-10);
}

/* Order 4 with the nonlinear mobility: the probed local Jacobian is the
 * film's own linearisation, so on a rigid substrate (no elastic cut) the
 * preconditioner inverts I - g J to round-off at a smooth nonuniform state,
 * and it keeps the mean. */
Test(precond, order_4_nonlinear_mobility_rigid_is_exact_and_keeps_mass)
{
  sl_params p = base();
  p.order = 4;
  p.substrate = SL_SUBSTRATE_RIGID;
  p.mobility = SL_MOBILITY_NONLINEAR;
  p.drag = SL_DRAG_OFF;
  double sr, sz;
  double e = residual_at(p, 0, 53.0, &sr, &sz, 1);
  cr_assert(e < 1e-9, "residual %g", e);
  cr_assert(fabs(sr - sz) < 1e-12 * fabs(sr) + 1e-24, "mean kept: %g vs %g", sr, sz);
}

/* A compressible layer ([substrate] poisson, docs/model.md §4; drag = off, as
 * the deck requires): the symbols are the compressible ones, and the
 * preconditioner stays exact for the linear equation, orders 2 and 4. */
Test(precond, exact_on_a_compressible_layer)
{
  sl_params p = base();
  p.poisson = 0.3;
  p.drag = SL_DRAG_OFF;
  double sr, sz;
  for (int o = 2; o <= 4; o += 2) {
    p.order = o;
    const int bands[] = {0, 5, N - 1};
    for (int b = 0; b < 3; b++)
      for (double g = 1e-3; g < 1e5; g *= 31) {
        double e = residual(p, bands[b], g, &sr, &sz);
        cr_assert(e < 1e-9, "order %d, band %d, g = %g: residual %g", o, bands[b], g, e);
      }
  }
}

/* The scratch a caller lends (sl_precond_create's work, which the driver
 * also keeps its output fields in) may be overwritten between setups: with
 * it filled with NaN after every setup, the solves are bit for bit those of
 * a preconditioner with its own scratch, through a fresh setup, one that
 * reuses the Jacobian (jok) and one at a new state; and the film's RHS,
 * whose scratch the probe uses, is that of a film never set up.  So with
 * the layer's scratch (sl_elastic_scratch), where the probe puts its
 * result. */
Test(precond, borrowed_work_may_be_overwritten_between_setups)
{
  sl_params p = base();
  p.order = 4;
  p.mobility = SL_MOBILITY_NONLINEAR;
  p.drag = SL_DRAG_NONLINEAR;
  sl_grid *G1, *G2, *G3;
  sl_film *F1 = make_film(&p, &G1), *F2 = make_film(&p, &G2), *F3 = make_film(&p, &G3);
  sl_precond *P1, *P2;
  size_t nw = sl_precond_work_size(F2, 4);
  double *work = malloc(nw * sizeof *work);
  cr_assert(work);
  cr_assert_eq(sl_precond_create(&P1, F1, 4, NULL), 0);
  cr_assert_eq(sl_precond_create(&P2, F2, 4, work), 0);
  double y[N], r[N], z1[N], z2[N], f2[N], f3[N];
  const double g[3] = {37.0, 11.3, 52.9};
  const int jok[3] = {0, 1, 0};
  for (int s = 0; s < 3; s++) {
    for (int i = 0; i < N; i++)
      y[i] = (0.5 - 0.1 * s) * p.h2 * tanh((G1->x[i] - 0.2e-6 * s) / 0.3e-6);
    int c1, c2;
    cr_assert_eq(sl_precond_setup(P1, y, g[s], jok[s], &c1), 0);
    cr_assert_eq(sl_precond_setup(P2, y, g[s], jok[s], &c2), 0);
    cr_assert_eq(c1, c2);
    for (size_t k = 0; k < nw; k++) work[k] = NAN;
    for (int k = 0; k < 2; k++) { /* the probe's result, K~'s column pointers */
      double *es = sl_elastic_scratch(sl_film_elastic(F2), k);
      for (int i = 0; i <= N; i++) es[i] = NAN;
    }
    for (int i = 0; i < N; i++) r[i] = 1e-9 * sin(1.7 * i + 0.4 + s) * (1 + 0.1 * i);
    cr_assert_eq(sl_precond_solve(P1, r, z1), 0);
    cr_assert_eq(sl_precond_solve(P2, r, z2), 0);
    for (int i = 0; i < N; i++) {
      cr_assert(isfinite(z2[i]), "setup %d, cell %d", s, i);
      cr_assert(memcmp(&z1[i], &z2[i], sizeof z1[i]) == 0, "setup %d, cell %d: %.17g vs %.17g", s,
                i, z1[i], z2[i]);
    }
    cr_assert_eq(sl_film_rhs(F2, y, f2), 0);
    cr_assert_eq(sl_film_rhs(F3, y, f3), 0);
    cr_assert(memcmp(f2, f3, sizeof f2) == 0, "setup %d: the RHS after a setup", s);
  }
  sl_precond_destroy(&P1);
  sl_precond_destroy(&P2);
  free(work);
  destroy_film(&F1, &G1);
  destroy_film(&F2, &G2);
  destroy_film(&F3, &G3);
}
