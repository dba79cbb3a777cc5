/* The film's right-hand side: discrete eigenmodes, mass and
 * positivity. */
#include <criterion/criterion.h>
#include <math.h>

#include "sl_film.h"
#include "sl_green.h"
#include "support.h"

#define N 64

/* order 2: the rates below are of the second-order symbols */
static sl_params base(void)
{
  return film_case(143e-9, 111e-9, 0.0291, 2.21e6, 17.3e3, 1.93e-6, -4.7e-6, 3.9e-6, N, 2, 1e-13);
}

static void mode(const sl_grid *g, int m, double amp, double *v)
{
  for (long i = 0; i < g->n; i++) v[i] = amp * cos(M_PI * m * (i + 0.5) / g->n);
}

/* With linear mobility and drag, a discrete cosine mode decays at exactly
 * Omega_m = gamma mob0 sigma^4 / ((1 + a) m0). */
static void check_mode_rate(sl_params p)
{
  sl_grid *g;
  sl_film *F = make_film(&p, &g);
  double v[N], d[N];
  const int ms[] = {1, 5, 17, N - 1};
  for (int k = 0; k < 4; k++) {
    int m = ms[k];
    mode(g, m, 3e-9, v);
    cr_assert_eq(sl_film_rhs(F, v, d), 0);
    double s = 2.0 / g->dx * sin(M_PI * m / (2.0 * N)), s2 = s * s;
    double h0 = sl_params_h0(&p), mob = h0 * h0 * h0 / (3 * p.eta), a = 0, m0 = 1;
    if (p.substrate == SL_SUBSTRATE_ELASTIC) {
      double lam = M_PI * m / (p.xmax - p.xmin);
      a = p.gamma * s2 * sl_green_k(lam, p.s0) / p.mu;
      if (p.drag != SL_DRAG_OFF)
        m0 = 1 + h0 * s * (sl_green_iks(lam, p.s0) / p.mu) * p.gamma * s2 / (1 + a);
    }
    double om = p.gamma * mob * s2 * s2 / ((1 + a) * m0);
    /* round-off of two nested second differences: eps gamma mob amp / dx^4 */
    double dx4 = g->dx * g->dx * g->dx * g->dx;
    double tol = 1e-10 * om * 3e-9 + 1e-14 * p.gamma * mob * 3e-9 / dx4;
    for (int i = 0; i < N; i++)
      cr_assert(fabs(d[i] + om * v[i]) < tol, "mode %d cell %d: %g vs %g", m, i, d[i], -om * v[i]);
  }
  destroy_film(&F, &g);
}

/* check_mode_rate of base() with linear mobility on substrate sub with drag. */
static void linear_modes(sl_substrate sub, sl_drag drag)
{
  sl_params p = base();
  p.substrate = sub;
  p.mobility = SL_MOBILITY_LINEAR;
  p.drag = drag;
  check_mode_rate(p);
}

Test(film, linear_modes_rigid) { linear_modes(SL_SUBSTRATE_RIGID, SL_DRAG_NONLINEAR); }

Test(film, linear_modes_elastic_no_drag) { linear_modes(SL_SUBSTRATE_ELASTIC, SL_DRAG_OFF); }

Test(film, linear_modes_elastic_linear_drag) { linear_modes(SL_SUBSTRATE_ELASTIC, SL_DRAG_LINEAR); }

/* sum dDelta/dt dx = 0 to round-off, for every model variant. */
Test(film, rhs_conserves_mass)
{
  for (int var = 0; var < 4; var++) {
    sl_params p = base();
    if (var == 1) p.drag = SL_DRAG_LINEAR;
    if (var == 2) p.drag = SL_DRAG_OFF;
    if (var == 3) p.substrate = SL_SUBSTRATE_RIGID;
    sl_grid *g;
    sl_film *F = make_film(&p, &g);
    double v[N], d[N], s = 0, sa = 0;
    for (int i = 0; i < N; i++) v[i] = 0.45 * p.h2 * tanh((g->x[i] - 0.3e-6) / 0.4e-6);
    cr_assert_eq(sl_film_rhs(F, v, d), 0);
    for (int i = 0; i < N; i++) {
      s += d[i];
      sa += fabs(d[i]);
    }
    cr_assert(sa > 0);
    cr_assert(fabs(s) < 1e-13 * sa, "variant %d: sum %g of %g", var, s, sa);
    destroy_film(&F, &g);
  }
}

Test(film, zero_or_negative_thickness_is_recoverable)
{
  sl_params p = base();
  sl_grid *g;
  sl_film *F = make_film(&p, &g);
  double v[N], d[N];
  for (int i = 0; i < N; i++) v[i] = 0;
  v[N / 3] = -sl_params_h0(&p); /* exactly zero thickness */
  cr_assert_eq(sl_film_rhs(F, v, d), 1);
  v[N / 3] = NAN;
  cr_assert_eq(sl_film_rhs(F, v, d), 1);
  cr_assert_eq(sl_film_get_counters(F).recoverable, 2);
  destroy_film(&F, &g);
}
