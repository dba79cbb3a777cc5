/* The stencils of each order (sl_stencil.h): symbols, order of accuracy,
 * the point-value conversion, and a fourth-order film converging at fourth
 * order against the exact modal evolution of the linearised equation. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>

#include "sl_film.h"
#include "sl_stencil.h"
#include "support.h"

/* The stencil applied to a cosine mode of cell data gives the symbol. */
Test(stencil, laplacian_stencil_has_its_symbol)
{
  const long n = 24;
  const double dx = 0.37;
  double v[24], out[24];
  for (int order = 2; order <= 4; order += 2)
    for (long m = 0; m < n; m++) {
      for (long i = 0; i < n; i++) v[i] = cos(M_PI * (double)m * ((double)i + 0.5) / (double)n);
      sl_stencil_laplacian(order, v, out, n, dx);
      double s = sl_stencil_laplacian_symbol(order, m, n, dx);
      for (long i = 0; i < n; i++)
        cr_assert(fabs(out[i] + s * v[i]) < 1e-12 * (1.0 + s),
                  "order %d mode %ld cell %ld: %g vs %g", order, m, i, out[i], -s * v[i]);
    }
}

/* Exact cell averages of f = sin(k x) + 0.3 cos(2.1 x) on a grid:
 * face value, face gradient, the Laplacian (as the cell average of f'')
 * and the point values converge at the stated order. */
static double F(double x) { return sin(1.3 * x) + 0.3 * cos(2.1 * x); }
static double Fint(double x) { return -cos(1.3 * x) / 1.3 + 0.3 * sin(2.1 * x) / 2.1; }
static double Fd(double x) { return 1.3 * cos(1.3 * x) - 0.63 * sin(2.1 * x); }

static void errors(long n, double e[4])
{
  double a = 0.2, dx = 2.0 / (double)n;
  double *v = malloc((size_t)n * sizeof *v), *lap = malloc((size_t)n * sizeof *lap),
         *pt = malloc((size_t)n * sizeof *pt);
  for (long i = 0; i < n; i++) v[i] = (Fint(a + (i + 1) * dx) - Fint(a + i * dx)) / dx;
  e[0] = e[1] = e[2] = e[3] = 0.0;
  for (long j = 3; j < n - 3; j++) {
    e[0] = fmax(e[0], fabs(sl_stencil_face_value4(v, j, n) - F(a + j * dx)));
    e[1] = fmax(e[1], fabs(sl_stencil_face_grad4(v, j, n, dx) - Fd(a + j * dx)));
  }
  sl_stencil_laplacian(4, v, lap, n, dx);
  sl_stencil_to_points(4, v, pt, n);
  for (long i = 3; i < n - 3; i++) {
    double avg2 = (Fd(a + (i + 1) * dx) - Fd(a + i * dx)) / dx; /* average of f'' */
    e[2] = fmax(e[2], fabs(lap[i] - avg2));
    e[3] = fmax(e[3], fabs(pt[i] - F(a + (i + 0.5) * dx)));
  }
  free(v);
  free(lap);
  free(pt);
}

Test(stencil, fourth_order_in_the_interior)
{
  double e1[4], e2[4];
  errors(64, e1);
  errors(128, e2);
  const char *what[] = {"face value", "face gradient", "Laplacian", "point value"};
  for (int k = 0; k < 4; k++) {
    double order = log2(e1[k] / e2[k]);
    cr_assert(order > 3.8 && order < 4.3, "%s: observed order %.2f (%g -> %g)", what[k], order,
              e1[k], e2[k]);
  }
}

/* To points and back keeps the sum exactly (mass) and is the identity. */
Test(stencil, point_conversion_keeps_the_sum)
{
  const long n = 50;
  double v[50], pt[50], back[50];
  for (long i = 0; i < n; i++) v[i] = exp(-0.01 * (double)((i - 20) * (i - 20))) + 0.1 * i;
  sl_stencil_to_points(4, v, pt, n);
  cr_assert_eq(sl_stencil_to_averages(4, pt, back, n), 0);
  double s0 = 0, s1 = 0, s2 = 0, d = 0;
  for (long i = 0; i < n; i++) {
    s0 += v[i];
    s1 += pt[i];
    s2 += back[i];
    d = fmax(d, fabs(back[i] - v[i]));
  }
  cr_assert(fabs(s1 - s0) < 1e-12 * fabs(s0) && fabs(s2 - s0) < 1e-12 * fabs(s0),
            "sums %.17g %.17g %.17g", s0, s1, s2);
  cr_assert(d < 1e-14, "round trip %g", d); /* the exact inverse */
  sl_stencil_to_points(2, v, pt, n);
  for (long i = 0; i < n; i++) cr_assert_eq(pt[i], v[i]);
}

/* The fourth-order film's right-hand side of the rigid linear model, on a
 * cosine mode, is -mob gamma symbol^2 times the mode (the scheme is
 * cosine-diagonal, mirror ends), and its mass change is zero for nonlinear
 * mobility and drag on an elastic layer. */
static sl_params base(void)
{
  return case_params((param_case){.h1 = 100e-9,
                                  .h2 = 120e-9,
                                  .gamma = 0.03,
                                  .eta = 2.5e6,
                                  .mobility = SL_MOBILITY_LINEAR,
                                  .drag = SL_DRAG_OFF,
                                  .xmin = -2e-6,
                                  .xmax = 3e-6,
                                  .cells = 64,
                                  .order = 4,
                                  .inner_tol = 1e-13});
}

Test(stencil, film_order_4_rigid_linear_is_cosine_diagonal)
{
  sl_params p = base();
  sl_grid *G;
  sl_film *Fm = make_film(&p, &G);
  double v[64], f[64];
  double mob = pow(sl_params_h0(&p), 3) / (3.0 * p.eta);
  for (long m = 1; m < 64; m += 7) {
    for (long i = 0; i < 64; i++) v[i] = 1e-9 * cos(M_PI * (double)m * (i + 0.5) / 64.0);
    cr_assert_eq(sl_film_rhs(Fm, v, f), 0);
    double s = sl_stencil_laplacian_symbol(4, m, 64, G->dx);
    for (long i = 0; i < 64; i++)
      cr_assert(fabs(f[i] + mob * p.gamma * s * s * v[i]) < 1e-9 * mob * p.gamma * s * s * 1e-9,
                "mode %ld cell %ld", m, i);
  }
  destroy_film(&Fm, &G);
}

Test(stencil, film_order_4_conserves_mass)
{
  sl_params p = base();
  p.substrate = SL_SUBSTRATE_ELASTIC;
  p.mu = 25e3;
  p.s0 = 2e-6;
  p.mobility = SL_MOBILITY_NONLINEAR;
  p.drag = SL_DRAG_NONLINEAR;
  sl_grid *G;
  sl_film *Fm = make_film(&p, &G);
  double v[64], f[64], s = 0, fs = 0;
  for (long i = 0; i < 64; i++) v[i] = 0.5 * p.h2 * tanh(G->x[i] / 0.2e-6);
  cr_assert_eq(sl_film_rhs(Fm, v, f), 0);
  for (long i = 0; i < 64; i++) {
    fs += f[i];
    s = fmax(s, fabs(f[i]));
  }
  cr_assert(fabs(fs) < 1e-13 * s * 64, "sum of dDelta/dt %g (max %g)", fs, s);
  destroy_film(&Fm, &G);
}
