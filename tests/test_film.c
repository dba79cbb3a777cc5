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

/* ---------------------------------------------------------------- J v's face coefficients */

#include "../src/model/film_internal.h" /* sl_film_face_mob, F->fs */
#include "sl_stencil.h"

/* A profile with a sharp step and (dip) a pair of cells so thin that the 4-point thickness of the face between
 * them falls below half the thinner one (the guard of face_thickness4). */
static void jv_state(const sl_grid *g, double h0, int dip, double *D)
{
  for (long i = 0; i < g->n; i++) D[i] = 0.3 * h0 * tanh((g->x[i] + 0.4e-6) / 0.35e-6);
  if (dip) /* two cells of H = 0.02 h0 between ~h0 neighbours: H_f < 0 at their face */
    D[g->n / 2 + 5] = D[g->n / 2 + 6] = -0.98 * h0;
}

/* sl_film_face_mob at the state of sl_film_faces against the formulas
 * (docs/model.md §9), written here: order 4, H_f = h0 + the 4-point face
 * value (-1, 7, 7, -1)/12 of the cell averages Delta, held at half the thinner neighbour, mob
 * = H_f^3/(3 eta), dml = H_f^2/eta; order 2, mob = (Hl^3 + Hr^3)/(6 eta),
 * dml = Hl^2/(2 eta), dmr = Hr^2/(2 eta); linear mobility h0^3/(3 eta). */
Test(film, face_mobility_from_the_borrowed_state)
{
  for (int order = 2; order <= 4; order += 2)
    for (int lin = 0; lin <= 1; lin++) {
      sl_params p = base();
      p.order = order;
      if (lin) p.mobility = SL_MOBILITY_LINEAR;
      sl_grid *g;
      sl_film *F = make_film(&p, &g);
      double D[N], h0 = sl_params_h0(&p), eta = p.eta;
      jv_state(g, h0, order == 4, D);
      sl_film_faces(F, D);
      cr_assert_eq(F->fs, D);
      int guarded = 0;
      for (long j = 1; j < N; j++) {
        double dml, dmr, mob, em, el, er = 0.0;
        signed char gd;
        mob = sl_film_face_mob(F, j, &dml, &dmr, &gd);
        double Hl = h0 + D[j - 1], Hr = h0 + D[j];
        if (lin) {
          em = h0 * h0 * h0 / (3 * eta), el = 0.0;
        } else if (order == 4) {
          /* the even mirror at the ends: cell -1 is cell 0, cell N is cell N-1 */
          long a = j - 2 < 0 ? -1 - (j - 2) : j - 2,
               b = j + 1 > N - 1 ? 2 * N - 1 - (j + 1) : j + 1;
          double Hf = h0 + (-D[a] + 7 * (D[j - 1] + D[j]) - D[b]) / 12;
          double lo = 0.5 * fmin(Hl, Hr);
          if (Hf < lo) Hf = lo, guarded++;
          em = Hf * Hf * Hf / (3 * eta), el = Hf * Hf / eta;
        } else {
          em = (Hl * Hl * Hl + Hr * Hr * Hr) / (6 * eta), el = Hl * Hl / (2 * eta);
          er = Hr * Hr / (2 * eta);
        }
        cr_expect(fabs(mob - em) <= 1e-14 * em, "order %d lin %d face %ld: mob %g vs %g", order,
                  lin, j, mob, em);
        cr_expect(fabs(dml - el) <= 1e-14 * fabs(el), "order %d face %ld: dml", order, j);
        cr_expect(fabs(dmr - er) <= 1e-14 * fabs(er), "order %d face %ld: dmr", order, j);
        cr_expect(!gd == !(order == 4 && !lin &&
                           em == (0.5 * fmin(Hl, Hr)) * (0.5 * fmin(Hl, Hr)) *
                                     (0.5 * fmin(Hl, Hr)) / (3 * eta)),
                  "order %d face %ld: guard %d", order, j, gd);
      }
      if (order == 4 && !lin) cr_expect(guarded >= 1, "the dip's faces are guarded");
      destroy_film(&F, &g);
    }
}

/* J v without the wall shear (the default deck's physics) against a central
 * difference of the right-hand side, orders 2 and 4, every drag, both
 * mobilities: exact but for the nonlinear drag's mass solve (to 1e-2, as
 * sl_film.h says) and the difference's own error. */
Test(film, jtimes_matches_central_difference)
{
  const sl_drag drags[] = {SL_DRAG_NONLINEAR, SL_DRAG_LINEAR, SL_DRAG_OFF};
  for (int order = 2; order <= 4; order += 2)
    for (int lin = 0; lin <= 1; lin++)
      for (int k = 0; k < 3; k++) {
        sl_params p = base();
        p.order = order;
        p.drag = drags[k];
        if (lin) p.mobility = SL_MOBILITY_LINEAR;
        sl_grid *g;
        sl_film *F = make_film(&p, &g);
        double D[N], v[N];
        jv_state(g, sl_params_h0(&p), 0, D);
        for (long i = 0; i < N; i++) v[i] = 1e-9 * exp(-pow((g->x[i] - 0.3e-6) / 0.6e-6, 2));
        sl_film_set_mean(v, N, 0.0);
        double e = jtimes_vs_central_difference(F, D, v, N, 1e-3);
        double tol = k == 0 ? 2e-2 : 1e-6;
        cr_expect(e < tol, "order %d lin %d drag %d: |Jv - dq| = %.3g relative", order, lin, k, e);
        destroy_film(&F, &g);
      }
}

/* The run drops the grid's centres while CVODE runs and forms them again at
 * the outputs (driver_centres): sl_grid_centres gives the values g->x held,
 * xmin + (i + 1/2) dx, to the bit. */
Test(film, grid_centres_after_drop)
{
  sl_grid *g;
  cr_assert_eq(sl_grid_create(&g, 37, -3.3e-6, 4.1e-6), 0);
  double kept[37], x[37];
  for (int i = 0; i < 37; i++) kept[i] = g->x[i];
  sl_grid_drop_centres(g);
  cr_assert_null(g->x);
  sl_grid_centres(g, x);
  for (int i = 0; i < 37; i++) {
    cr_expect(x[i] == kept[i], "cell %d", i);
    cr_expect(fabs(x[i] - (-3.3e-6 + (i + 0.5) * (7.4e-6 / 37))) < 1e-20, "cell %d", i);
  }
  sl_grid_destroy(&g);
}
