/*
 * test_linear_viscous.c - the layer's finite response time (docs/model.md
 * §14, src/linear/linear_viscous.c).
 *
 * Independent reference, written here: the per-mode quasi-static Stokes
 * problem in the liquid and the Navier problem in the layer, each the
 * biharmonic equation y'''' = 2 y'' - y in zeta = lambda z, solved by
 * multiple shooting (exact transfer matrices exp(A dzeta) by their Taylor
 * series over pieces of at most 1/2 in zeta, continuity between pieces and
 * the boundary conditions in one long-double elimination: conditioned like the problem, not
 * like e^X), from which the liquid's and the layer's responses, hence every
 * coefficient of the ODE system, follow.  In time: the exponential of the
 * 3x3 system matrix by scaling and squaring in long double.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_linear.h"
#include "sl_scene.h"
#include "support.h"

#define PI 3.14159265358979323846

/* ------------------------------------------------ multiple shooting in z */

/* exp(A d) for the companion matrix of W'''' = 2 W'' - W (state W, W', W'', W'''),
 * in long double: at small lambda h0 the traction is a small difference of
 * the solution's derivatives (it loses ~1/X^2 of the precision). */
typedef long double ld;
static void transfer(ld d, ld E[4][4])
{
  const ld A[4][4] = {{0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}, {-1, 0, 2, 0}};
  ld T[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}, N[4][4];
  memcpy(E, T, sizeof T);
  for (int k = 1; k < 40; k++) {
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 4; j++) {
        ld s = 0.0L;
        for (int r = 0; r < 4; r++) s += T[i][r] * A[r][j];
        N[i][j] = s * d / k;
      }
    memcpy(T, N, sizeof T);
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 4; j++) E[i][j] += T[i][j];
  }
}

/* Gaussian elimination with partial pivoting, in place (a: n x n, row major). */
static void solve_ld(int n, ld *a, ld *x)
{
  for (int c = 0; c < n; c++) {
    int piv = c;
    for (int r = c + 1; r < n; r++)
      if (fabsl(a[r * n + c]) > fabsl(a[piv * n + c])) piv = r;
    if (piv != c) {
      for (int j = 0; j < n; j++) {
        ld t = a[c * n + j];
        a[c * n + j] = a[piv * n + j];
        a[piv * n + j] = t;
      }
      ld t = x[c];
      x[c] = x[piv];
      x[piv] = t;
    }
    for (int r = c + 1; r < n; r++) {
      ld f = a[r * n + c] / a[c * n + c];
      if (f == 0.0L) continue;
      for (int j = c; j < n; j++) a[r * n + j] -= f * a[c * n + j];
      x[r] -= f * x[c];
    }
  }
  for (int c = n - 1; c >= 0; c--) {
    ld s = x[c];
    for (int j = c + 1; j < n; j++) s -= a[c * n + j] * x[j];
    x[c] = s / a[c * n + c];
  }
}

/* Solve the biharmonic ODE on [0, len] (in zeta) with two conditions
 * bc0[r] . y(0) = g0[r] and two bcl[r] . y(len) = gl[r]; y(0) and y(len) out. */
static void shoot(double len, double bc0[2][4], const double g0[2], double bcl[2][4],
                  const double gl[2], double y0[4], double yl[4])
{
  int K = (int)ceil(len / 0.5);
  if (K < 1) K = 1;
  ld E[4][4];
  transfer((ld)len / K, E);
  int n = 4 * (K + 1);
  ld *A = calloc((size_t)n * (size_t)n, sizeof *A), *x = calloc((size_t)n, sizeof *x);
  cr_assert(A && x);
  int row = 0;
  for (int r = 0; r < 2; r++, row++) {
    for (int j = 0; j < 4; j++) A[row * n + j] = bc0[r][j];
    x[row] = g0[r];
  }
  for (int k = 0; k < K; k++)
    for (int i = 0; i < 4; i++, row++) {
      A[row * n + 4 * (k + 1) + i] = 1.0L;
      for (int j = 0; j < 4; j++) A[row * n + 4 * k + j] = -E[i][j];
    }
  for (int r = 0; r < 2; r++, row++) {
    for (int j = 0; j < 4; j++) A[row * n + 4 * K + j] = bcl[r][j];
    x[row] = gl[r];
  }
  solve_ld(n, A, x);
  for (int j = 0; j < 4; j++) {
    y0[j] = (double)x[j];
    yl[j] = (double)x[4 * K + j];
  }
  free(A);
  free(x);
}

/* The liquid layer 0 < zeta < X under v_z = W cos, v_x = V sin, V = -W_zeta
 * (zeta-derivatives), pressure eta lambda (W''' - W') cos: wall velocities
 * (dd, du) at the bottom, no shear (W'' + W = 0) and normal stress
 * eta lambda (W''' - 3 W') = P at the top.  Out, per unit eta lambda = 1:
 * dH/dt = W(X) and the bottom traction (N, S) = (-(W''' - 3 W'), -(W'' + W))(0). */
static void liquid(double X, double P, double dd, double du, double *hdot, double *N, double *S)
{
  double bc0[2][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}}, g0[2] = {dd, -du};
  double bcl[2][4] = {{1, 0, 1, 0}, {0, -3, 0, 1}}, gl[2] = {0.0, P};
  double y0[4], yl[4];
  shoot(X, bc0, g0, bcl, gl, y0, yl);
  *hdot = yl[0];
  *N = -(y0[3] - 3.0 * y0[1]);
  *S = -(y0[2] + y0[0]);
}

/* The layer -q < zeta < 0, displacement u_z = W cos, u_x = -W_zeta sin,
 * bonded (W = W' = 0 at -q), surface displacement (D, U): per unit mu lambda
 * the surface traction (N, S) as above. Shot from zeta' = zeta + q. */
static void layer(double q, double D, double U, double *N, double *S)
{
  double bc0[2][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}}, g0[2] = {0.0, 0.0};
  double bcl[2][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}}, gl[2] = {D, -U};
  double y0[4], yl[4];
  shoot(q, bc0, g0, bcl, gl, y0, yl);
  *N = -(yl[3] - 3.0 * yl[1]);
  *S = -(yl[2] + yl[0]);
}

/* The whole system at (p, lambda) from the shooting solutions. */
static void reference_system(const sl_params *p, double lambda, sl_linear_viscous_sys *s)
{
  double X = lambda * sl_params_h0(p), q = lambda * p->s0;
  double el = p->eta * lambda;
  double hp, np, sp, hd, nd, sd, hu, nu, su;
  liquid(X, 1.0, 0.0, 0.0, &hp, &np, &sp); /* P = eta lambda */
  liquid(X, 0.0, 1.0, 0.0, &hd, &nd, &sd);
  liquid(X, 0.0, 0.0, 1.0, &hu, &nu, &su);
  /* dH/dt = (hp/el) P + hd dD/dt + hu dU/dt; (N, S) = (np, sp) P + el [[nd, nu], [sd, su]] dZ/dt */
  double k[2][2];
  layer(q, 1.0, 0.0, &k[0][0], &k[1][0]);
  layer(q, 0.0, 1.0, &k[0][1], &k[1][1]);
  /* mu Z = G (N, S), G = (1/lambda) k^-1 */
  double dk = k[0][0] * k[1][1] - k[0][1] * k[1][0];
  double G[2][2] = {{k[1][1] / (dk * lambda), -k[0][1] / (dk * lambda)},
                    {-k[1][0] / (dk * lambda), k[0][0] / (dk * lambda)}};
  double g = p->gamma * lambda * lambda;
  s->w = -hp / el * g;
  s->e[0] = hd;
  s->e[1] = hu;
  for (int i = 0; i < 2; i++) s->b[i] = g / p->mu * (G[i][0] * np + G[i][1] * sp);
  /* mu Z = G (N, S) = G ((np, sp) P + el C dZ/dt): M dZ/dt = b H - Z with M = -(el/mu) G C */
  double C[2][2] = {{nd, nu}, {sd, su}};
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) s->m[i][j] = -el / p->mu * (G[i][0] * C[0][j] + G[i][1] * C[1][j]);
  /* det M from det G and det C: the entries of M cancel in their determinant */
  s->det = el * el / (p->mu * p->mu) / (dk * lambda * lambda) * (nd * su - nu * sd);
}

/* A case with lambda h0 = X and lambda s0 = q at lambda = 1/um. */
static sl_params xq_case(double X, double q)
{
  sl_params p = fig5_case(SL_LIQUID_STOKES, SL_SUBSTRATE_ELASTIC, 20e-6);
  double lambda = 1e6, h0 = X / lambda;
  p.h1 = 0.8 * h0;
  p.h2 = 0.4 * h0;
  p.s0 = q / lambda;
  return p;
}

static double rel(double a, double b, double scale) { return fabs(a - b) / scale; }

Test(linear_viscous, coefficients_against_shooting)
{
  const double v[] = {1e-3, 1e-2, 0.1, 0.7, 2.3, 8.0, 30.0};
  const int nv = sizeof v / sizeof v[0];
  double worst = 0.0;
  for (int i = 0; i < nv; i++)
    for (int j = 0; j < nv; j++) {
      sl_params p = xq_case(v[i], v[j]);
      sl_linear_viscous_sys a, r;
      sl_linear_viscous_system(&p, 1e6, 1.0, &a);
      reference_system(&p, 1e6, &r);
      double err[8];
      err[0] = rel(a.w, r.w, fabs(r.w));
      double es = fmax(fabs(r.e[0]), fabs(r.e[1]));
      err[1] = rel(a.e[0], r.e[0], es);
      err[2] = rel(a.e[1], r.e[1], es);
      double bs = fmax(fabs(r.b[0]), fabs(r.b[1]));
      err[3] = rel(a.b[0], r.b[0], bs);
      err[4] = rel(a.b[1], r.b[1], bs);
      double ms = 0.0;
      for (int k = 0; k < 4; k++) ms = fmax(ms, fabs(r.m[k / 2][k % 2]));
      err[5] = 0.0;
      for (int k = 0; k < 4; k++)
        err[5] = fmax(err[5], rel(a.m[k / 2][k % 2], r.m[k / 2][k % 2], ms));
      err[6] = rel(a.det, r.det, fabs(r.det));
      err[7] = rel(a.e[0], r.e[0], fabs(r.e[0])); /* r2 alone, relative */
      for (int k = 0; k < 8; k++) {
        cr_expect(err[k] <= 1e-10, "X = %g, q = %g: coefficient %d off by %.3g relative", v[i],
                  v[j], k, err[k]);
        worst = fmax(worst, err[k]);
      }
    }
  cr_log_info("linear_viscous: worst relative coefficient error %.3g", worst);
}

/* ------------------------------------------------------- per mode in time */

/* exp(A t) y0 for the 3x3 system built from s (M dZ/dt = b H - Z,
 * dH/dt = -w H + e . dZ/dt) by scaling and squaring in quadruple precision:
 * at long waves the fast rates exceed the slow one by up to ~1e20, and
 * scaling and squaring resolves the slow mode only to eps times that ratio. */
__extension__ typedef __float128 qd;
static qd qabs(qd x) { return x < 0 ? -x : x; }
static void expm_apply(const sl_linear_viscous_sys *s, double t, const double y0[3], double y[3])
{
  qd m[2][2] = {{s->m[0][0], s->m[0][1]}, {s->m[1][0], s->m[1][1]}};
  qd dm = m[0][0] * m[1][1] - m[0][1] * m[1][0];
  qd mi[2][2] = {{m[1][1] / dm, -m[0][1] / dm}, {-m[1][0] / dm, m[0][0] / dm}};
  qd A[3][3];
  for (int i = 0; i < 2; i++) {
    A[1 + i][0] = mi[i][0] * s->b[0] + mi[i][1] * s->b[1];
    A[1 + i][1] = -mi[i][0];
    A[1 + i][2] = -mi[i][1];
  }
  A[0][0] = -s->w + s->e[0] * A[1][0] + s->e[1] * A[2][0];
  A[0][1] = s->e[0] * A[1][1] + s->e[1] * A[2][1];
  A[0][2] = s->e[0] * A[1][2] + s->e[1] * A[2][2];
  qd norm = 0;
  for (int j = 0; j < 3; j++) {
    qd c = 0;
    for (int i = 0; i < 3; i++) c += qabs(A[i][j]) * t;
    if (c > norm) norm = c;
  }
  int sq = 0;
  qd scale = t;
  while (norm > 0.125) {
    norm /= 2;
    scale /= 2;
    sq++;
  }
  qd E[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, T[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
     N[3][3];
  for (int k = 1; k < 40; k++) {
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        qd a = 0;
        for (int r = 0; r < 3; r++) a += T[i][r] * A[r][j];
        N[i][j] = a * scale / k;
      }
    memcpy(T, N, sizeof T);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) E[i][j] += T[i][j];
  }
  for (int q = 0; q < sq; q++) {
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        qd a = 0;
        for (int r = 0; r < 3; r++) a += E[i][r] * E[r][j];
        N[i][j] = a;
      }
    memcpy(E, N, sizeof E);
  }
  for (int i = 0; i < 3; i++) y[i] = (double)(E[i][0] * y0[0] + E[i][1] * y0[1] + E[i][2] * y0[2]);
}

/* The state from the closed forms (the code under test). */
static void code_mode(const sl_params *p, double l, double eps, sl_layer_start layer, double t,
                      double y[3])
{
  sl_linear_viscous_sys s;
  double rate[3], y0[3];
  sl_linear_viscous_system(p, l, eps, &s);
  sl_linear_viscous_rates(&s, rate);
  sl_linear_viscous_start(&s, layer, y0);
  sl_linear_viscous_evolve(&s, rate, t, y0, y);
}

/* Fig. 5's parameters (T = eta/mu = 100 s). */
static sl_params fig5v(void)
{
  sl_params p = fig5_case(SL_LIQUID_STOKES, SL_SUBSTRATE_ELASTIC, 20e-6);
  p.response = SL_RESPONSE_VISCOUS;
  return p;
}

Test(linear_viscous, mode_against_matrix_exponential)
{
  sl_params p = fig5v();
  const double ls[] = {3e4, 2e5, 1e6, 3.1e6, 7e6, 2e7, 8e7};
  const double ts[] = {0.01, 1.0, 10.0, 100.0, 1e3, 1e4};
  double worst = 0.0;
  for (size_t i = 0; i < sizeof ls / sizeof ls[0]; i++) {
    sl_linear_viscous_sys r, s;
    reference_system(&p, ls[i], &r);
    sl_linear_viscous_system(&p, ls[i], 1.0, &s);
    for (int layer = 0; layer < 2; layer++) {
      double y0[3];
      sl_linear_viscous_start(&r, (sl_layer_start)layer, y0);
      for (size_t k = 0; k < sizeof ts / sizeof ts[0]; k++) {
        double yr[3], yc[3];
        expm_apply(&r, ts[k], y0, yr);
        code_mode(&p, ls[i], 1.0, (sl_layer_start)layer, ts[k], yc);
        for (int c = 0; c < 3; c++) {
          double err = fabs(yc[c] - yr[c]); /* per unit Delta0~ */
          worst = fmax(worst, err);
          cr_expect(err < 1e-9,
                    "lambda = %g /m, layer %d, t = %g s: y[%d] = %.15g, reference %.15g", ls[i],
                    layer, ts[k], c, yc[c], yr[c]);
        }
      }
    }
  }
  cr_log_info("linear_viscous: worst per-mode error %.3g (per unit Delta0)", worst);
}

Test(linear_viscous, limits_of_the_response_time)
{
  sl_params p = fig5v();
  const double ls[] = {1e6, 3.1e6, 2e7};
  for (size_t i = 0; i < sizeof ls / sizeof ls[0]; i++) {
    double l = ls[i], t = 30.0;
    double f = sl_linear_filter(&p, l), om = sl_linear_omega2(&p, l);
    /* eps = 0 is the paper's instantaneous layer */
    double y0[3], yr[3];
    code_mode(&p, l, 0.0, SL_LAYER_RELAXED, t, y0);
    cr_expect(fabs(y0[0] - f * exp(-om * t)) < 1e-13,
              "lambda = %g: eps = 0 gives H = %.15g, not "
              "F exp(-Omega2 t) = %.15g",
              l, y0[0], f * exp(-om * t));
    /* relaxed start: the error is linear in eps */
    double d[3];
    for (int k = 0; k < 3; k++) {
      double eps = 0.01 * pow(10.0, -k), y[3];
      code_mode(&p, l, eps, SL_LAYER_RELAXED, t, y);
      d[k] = (y[0] - y0[0]) / eps;
    }
    cr_expect(fabs(d[2]) * 1e-4 > 1e-10, "lambda = %g: no first-order effect (%g)", l, d[2]);
    cr_expect(fabs(d[1] - d[2]) < 0.02 * fabs(d[2]) && fabs(d[0] - d[1]) < 0.2 * fabs(d[1]),
              "lambda = %g: (H(eps) - H(0))/eps = %g, %g, %g at eps = 0.01, 1e-3, 1e-4: not linear",
              l, d[0], d[1], d[2]);
    /* undeformed start: as eps -> 0 the layer's jump carries H to
     * 1/(1 - e . b), not to the filter F */
    sl_linear_viscous_sys s;
    sl_linear_viscous_system(&p, l, 1.0, &s);
    double hp = 1.0 / (1.0 - s.e[0] * s.b[0] - s.e[1] * s.b[1]);
    code_mode(&p, l, 1e-6, SL_LAYER_UNDEFORMED, t, yr);
    cr_expect(fabs(yr[0] - hp * exp(-om * t)) < 1e-4 * fabs(hp * exp(-om * t)),
              "lambda = %g: undeformed, eps -> 0: H = %.10g, expected %.10g", l, yr[0],
              hp * exp(-om * t));
    cr_expect(fabs(hp - f) > 1e-4 * f, "lambda = %g: the jump %g equals the filter %g", l, hp, f);
  }
  /* rigid limit: a stiff layer leaves the rigid Stokes mode */
  sl_params q = p;
  q.mu = 25e3 * 1e9;
  for (size_t i = 0; i < sizeof ls / sizeof ls[0]; i++)
    for (int layer = 0; layer < 2; layer++) {
      double y[3], t = 30.0;
      sl_params r = q;
      r.substrate = SL_SUBSTRATE_RIGID;
      double w = sl_linear_omega2(&r, ls[i]);
      code_mode(&q, ls[i], 1.0, (sl_layer_start)layer, t, y);
      cr_expect(fabs(y[0] - exp(-w * t)) < 1e-8 && fabs(y[1]) < 1e-8,
                "lambda = %g, layer %d, mu = 2.5e13 Pa: H = %.12g, D = %g, rigid %.12g", ls[i],
                layer, y[0], y[1], exp(-w * t));
    }
}

/* ----------------------------------------------------- the whole solution */

/* The cosine series of a few modes on +-20 um (Fig. 5, viscous, each start)
 * against the same modes evolved here: the shooting coefficients and the
 * quadruple-precision exponential.  h, delta, u_s at seven points and seven
 * times, in h2 (docs/model.md §14; the done-when of issue 18: <= 1e-8 h2). */
Test(linear_viscous, modal_against_independent_modes)
{
  sl_params p = fig5v();
  p.xmin = -13.7e-6; /* not symmetric: the phase origin is xmin */
  enum { NM = 300 };
  static double a[NM];
  const int ms[] = {1, 3, 10, 37, 120, 299};
  const double amp[] = {13e-9, -7.1e-9, 21e-9, 9.3e-9, -17e-9, 4.4e-9};
  for (int k = 0; k < 6; k++) a[ms[k]] = amp[k];
  a[0] = 3.1e-9;
  const double x[] = {-13.7e-6, -2.1e-6, -0.3e-6, 0.0, 0.45e-6, 5.5e-6, 20e-6};
  const double ts[] = {0.5, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5};
  const double L = p.xmax - p.xmin, h0 = sl_params_h0(&p);
  double worst = 0.0;
  for (int layer = 0; layer < 2; layer++) {
    p.layer = (sl_layer_start)layer;
    sl_linear_modal *M = NULL;
    cr_assert(sl_linear_modal_create_modes(&M, &p, NM, a) == SL_OK, "%s", sl_error_message());
    /* the reference modes: (H, D, U) per mode at every time */
    static double ref[6][7][3];
    for (int k = 0; k < 6; k++) {
      double l = PI * ms[k] / L, y0[3];
      sl_linear_viscous_sys r;
      reference_system(&p, l, &r);
      sl_linear_viscous_start(&r, (sl_layer_start)layer, y0);
      for (int j = 0; j < 7; j++) expm_apply(&r, ts[j], y0, ref[k][j]);
    }
    for (int j = 0; j < 7; j++) {
      double h[7], d[7], u[7];
      cr_assert(sl_linear_modal_eval(M, ts[j], 7, x, h, d, u, NULL) == SL_OK, "%s",
                sl_error_message());
      for (int i = 0; i < 7; i++) {
        double hr = h0 + a[0], dr = 0.0, ur = 0.0, th = (x[i] - p.xmin) / L * PI;
        for (int k = 0; k < 6; k++) {
          double c = cos(ms[k] * th), s = sin(ms[k] * th);
          hr += amp[k] * ref[k][j][0] * c;
          dr += amp[k] * ref[k][j][1] * c;
          ur += amp[k] * ref[k][j][2] * s;
        }
        double e = fmax(fabs(h[i] - hr), fmax(fabs(d[i] - dr), fabs(u[i] - ur))) / p.h2;
        worst = fmax(worst, e);
        cr_expect(e <= 1e-8,
                  "layer %d, t = %g s, x = %g m: h %.15g vs %.15g, delta %.6g vs %.6g, "
                  "u_s %.6g vs %.6g",
                  layer, ts[j], x[i], h[i], hr, d[i], dr, u[i], ur);
      }
    }
    sl_linear_modal_destroy(&M);
  }
  cr_log_info("linear_viscous: modal against independent modes, worst %.3g h2", worst);
}

/* The step's quadrature on the infinite line against the cosine series of
 * the same step on +-200 um: two methods for the same function, both
 * starts, t = 0 included (undeformed: the sharp step, delta = 0).  (On
 * +-100 um the ends still shift u_s by 4.6e-10 h2 at 10 s, undeformed; on
 * +-200 um by 5e-14.) */
Test(linear_viscous, step_quadrature_against_modal)
{
  sl_params p = fig5v();
  p.xmin = -200e-6;
  p.xmax = 200e-6;
  enum { N = 97 };
  double x[N];
  for (int i = 0; i < N; i++) x[i] = -3e-6 + 6e-6 * i / (N - 1.0) + 1.3e-9;
  const double ts[] = {0.0, 10.0, 100.0, 1e3, 1e5};
  double worst = 0.0;
  for (int layer = 0; layer < 2; layer++) {
    p.layer = (sl_layer_start)layer;
    sl_linear *L = NULL;
    sl_linear_modal *M = NULL;
    double xs[4] = {p.xmin, 0.0, 0.0, p.xmax};
    double ds[4] = {-0.5 * p.h2, -0.5 * p.h2, 0.5 * p.h2, 0.5 * p.h2};
    cr_assert(sl_linear_create(&L, &p) == SL_OK, "%s", sl_error_message());
    cr_assert(sl_linear_modal_create(&M, &p, 4, xs, ds) == SL_OK, "%s", sl_error_message());
    for (size_t j = 0; j < sizeof ts / sizeof ts[0]; j++) {
      double hq[N], dq[N], uq[N], hm[N], dm[N], um[N];
      cr_assert(sl_linear_eval(L, ts[j], N, x, hq, dq, uq, NULL) == SL_OK, "%s",
                sl_error_message());
      cr_assert(sl_linear_modal_eval(M, ts[j], N, x, hm, dm, um, NULL) == SL_OK, "%s",
                sl_error_message());
      /* at t = 0 the series of a jump converges like 1/modes (test_linear_modal) */
      double tol = ts[j] == 0.0 ? 1e-6 : 1e-10;
      for (int i = 0; i < N; i++) {
        double e = fmax(fabs(hq[i] - hm[i]), fmax(fabs(dq[i] - dm[i]), fabs(uq[i] - um[i])));
        if (ts[j] > 0.0) worst = fmax(worst, e / p.h2);
        cr_expect(e <= tol * p.h2,
                  "layer %d, t = %g s, x = %g m: h %.12g vs %.12g, delta %.6g vs "
                  "%.6g, u_s %.6g vs %.6g",
                  layer, ts[j], x[i], hq[i], hm[i], dq[i], dm[i], uq[i], um[i]);
        if (ts[j] == 0.0 && layer == SL_LAYER_UNDEFORMED)
          cr_expect(dq[i] == 0.0 && hq[i] == sl_params_h0(&p) + 0.5 * p.h2 * (x[i] > 0 ? 1 : -1),
                    "undeformed t = 0: the sharp step (x = %g: h %.17g, delta %g)", x[i], hq[i],
                    dq[i]);
      }
    }
    sl_linear_destroy(&L);
    sl_linear_modal_destroy(&M);
  }
  cr_log_info("linear_viscous: step quadrature against modal, worst %.3g h2 (t > 0)", worst);
}

/* ------------------------------------------------------ deck and report */

#define VDECK_HEAD                                                                                 \
  "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"                          \
  "[substrate]\nmu = 25 kPa\ns0 = 2 um\n"
/* VDECK_HEAD is lines 1-8 */

static int load_deck(const char *text, sl_params *p, char **dir, char **path)
{
  *dir = make_tmpdir();
  *path = join(*dir, "v.deck");
  write_text(*path, text);
  memset(p, 0, sizeof *p);
  return sl_deck_load(*path, p);
}

Test(linear_viscous, deck_keys_and_errors)
{
  char *dir, *path;
  sl_params p;
  /* viscous with the default liquid: an error on the response line, saying why */
  int rc = load_deck(VDECK_HEAD "response = viscous\n[time]\noutputs = 1 s\n", &p, &dir, &path);
  cr_expect_eq(rc, SL_ERR_DECK);
  const char *m = sl_error_message();
  char head[4200];
  snprintf(head, sizeof head, "%s:9: ", path);
  cr_expect(strncmp(m, head, strlen(head)) == 0, "'%s' does not name line 9", m);
  cr_expect(strstr(m, "[substrate] response = viscous") && strstr(m, "liquid = stokes") &&
                strstr(m, "beyond the lubrication model's own order") &&
                strstr(m, "lubrication (the default)"),
            "%s", m);
  rm_tmpdir(dir);
  free(path);
  /* ... and with liquid = lubrication given */
  rc = load_deck(VDECK_HEAD "response = viscous\n[model]\nliquid = lubrication\n[time]\n"
                            "outputs = 1 s\n",
                 &p, &dir, &path);
  cr_expect_eq(rc, SL_ERR_DECK);
  cr_expect(strstr(sl_error_message(), ":9: ") &&
                strstr(sl_error_message(), "got liquid = lubrication:"),
            "%s", sl_error_message());
  rm_tmpdir(dir);
  free(path);
  /* an undeformed layer needs the viscous response */
  rc = load_deck(VDECK_HEAD "[initial]\nlayer = undeformed\n[time]\noutputs = 1 s\n", &p, &dir,
                 &path);
  cr_expect_eq(rc, SL_ERR_DECK);
  cr_expect(strstr(sl_error_message(), ":10: ") &&
                strstr(sl_error_message(), "[initial] layer = undeformed") &&
                strstr(sl_error_message(), "response = viscous"),
            "%s", sl_error_message());
  rm_tmpdir(dir);
  free(path);
  /* a rigid substrate has no layer to respond */
  rc = load_deck("[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
                 "[substrate]\ntype = rigid\nresponse = viscous\n[model]\nliquid = stokes\n"
                 "[time]\noutputs = 1 s\n",
                 &p, &dir, &path);
  cr_expect_eq(rc, SL_ERR_DECK);
  cr_expect(strstr(sl_error_message(), ":8: ") && strstr(sl_error_message(), "response") &&
                strstr(sl_error_message(), "rigid"),
            "%s", sl_error_message());
  rm_tmpdir(dir);
  free(path);
  /* defaults: instantaneous and relaxed; viscous starts undeformed unless told */
  rc = load_deck(VDECK_HEAD "[time]\noutputs = 1 s\n", &p, &dir, &path);
  cr_assert_eq(rc, SL_OK, "%s", sl_error_message());
  cr_expect(p.response == SL_RESPONSE_INSTANTANEOUS && p.layer == SL_LAYER_RELAXED);
  rm_tmpdir(dir);
  free(path);
  rc = load_deck(VDECK_HEAD "response = viscous\n[model]\nliquid = stokes\n[time]\noutputs = 1 s\n",
                 &p, &dir, &path);
  cr_assert_eq(rc, SL_OK, "%s", sl_error_message());
  cr_expect(p.response == SL_RESPONSE_VISCOUS && p.layer == SL_LAYER_UNDEFORMED);
  rm_tmpdir(dir);
  free(path);
  rc = load_deck(VDECK_HEAD "response = viscous\n[model]\nliquid = stokes\n[initial]\n"
                            "layer = relaxed\n[time]\noutputs = 1 s\n",
                 &p, &dir, &path);
  cr_assert_eq(rc, SL_OK, "%s", sl_error_message());
  cr_expect(p.response == SL_RESPONSE_VISCOUS && p.layer == SL_LAYER_RELAXED);
  rm_tmpdir(dir);
  free(path);
}

/* `softlevel linear` end to end, viscous, from a smooth step: deck.ini and
 * summary.json carry both keys, deck.ini loads back to the same model, the
 * volume of the liquid is exact, and delta starts at 0 (undeformed). */
Test(linear_viscous, linear_command_smooth_step, .timeout = 120)
{
  char *dir = make_tmpdir(), *deck = join(dir, "v.deck"), *out = join(dir, "out");
  write_text(deck, VDECK_HEAD "response = viscous\n[model]\nliquid = stokes\n"
                              "[initial]\nshape = smooth_step\nwidth = 0.3 um\n"
                              "[grid]\ncells = 256\n[time]\noutputs = 10 s, 1000 s\n");
  cr_assert_eq(sh(dir, "'%s' linear '%s' -o '%s' -q", bin_path(), deck, out), 0, "%s",
               slurp(join(dir, "out.txt")));
  char *ini = join(out, "deck.ini"), *sum = join(out, "summary.json"),
       *prof = join(out, "profiles.csv");
  char *t_ini = slurp(ini), *t_sum = slurp(sum), *t_prof = slurp(prof);
  cr_assert(t_ini && t_sum && t_prof);
  cr_expect(strstr(t_ini, "response  = viscous") || strstr(t_ini, "response = viscous"), "%s",
            t_ini);
  cr_expect(strstr(t_ini, "undeformed"), "%s", t_ini);
  cJSON *js = cJSON_Parse(t_sum), *par = cJSON_GetObjectItemCaseSensitive(js, "parameters");
  const char *resp = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(par, "response"));
  const char *lay = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(par, "layer"));
  cr_expect(resp && !strcmp(resp, "viscous"), "summary.json response: %s", resp ? resp : "none");
  cr_expect(lay && !strcmp(lay, "undeformed"), "summary.json layer: %s", lay ? lay : "none");
  cJSON_Delete(js);
  sl_params a, b;
  memset(&a, 0, sizeof a);
  memset(&b, 0, sizeof b);
  cr_assert_eq(sl_deck_load(deck, &a), SL_OK, "%s", sl_error_message());
  cr_assert_eq(sl_deck_load(ini, &b), SL_OK, "%s", sl_error_message());
  cr_expect(b.response == a.response && b.layer == a.layer);
  /* the volume: sum over cells of h - delta - h0 at each time, and delta(0) = 0 */
  double vol[3] = {0, 0, 0}, dmax0 = 0.0;
  int nt[3] = {0, 0, 0};
  const double ts[3] = {0.0, 10.0, 1000.0};
  char *line = strtok(t_prof, "\n");
  while (line) {
    double t, x, h, d;
    if (sscanf(line, "%lf,%lf,%lf,%lf", &t, &x, &h, &d) == 4)
      for (int k = 0; k < 3; k++)
        if (t == ts[k]) {
          vol[k] += h - d - sl_params_h0(&a);
          nt[k]++;
          if (k == 0) dmax0 = fmax(dmax0, fabs(d));
        }
    line = strtok(NULL, "\n");
  }
  cr_expect(nt[0] == 256 && nt[1] == 256 && nt[2] == 256, "rows %d %d %d", nt[0], nt[1], nt[2]);
  cr_expect(dmax0 == 0.0, "undeformed start: max|delta(0)| = %g m", dmax0);
  for (int k = 1; k < 3; k++)
    cr_expect(fabs(vol[k] - vol[0]) < 1e-12 * 256 * a.h2, "t = %g s: volume moved by %g cells x h2",
              ts[k], (vol[k] - vol[0]) / a.h2);
  free(t_ini);
  free(t_sum);
  free(t_prof);
  free(ini);
  free(sum);
  free(prof);
  free(deck);
  free(out);
  rm_tmpdir(dir);
}

/* `check`'s response_time: the viscous against the instantaneous Stokes
 * solution at the deck's cells (computed here with sl_linear), on two decks
 * (Fig. 5 from the default undeformed start; a stiffer, thicker film on a
 * thinner layer whose deck asks for viscous from a relaxed start). */
static double direct_effect(const sl_params *p, sl_layer_start layer)
{
  sl_params a = *p, b = *p;
  a.liquid = b.liquid = SL_LIQUID_STOKES;
  a.response = SL_RESPONSE_VISCOUS;
  a.layer = layer;
  b.response = SL_RESPONSE_INSTANTANEOUS;
  b.layer = SL_LAYER_RELAXED;
  return linear_max_diff_h2(p, &a, &b);
}

Test(linear_viscous, check_reports_the_response_time, .timeout = 240)
{
  const char *decks[2] = {
      VDECK_HEAD "[grid]\ncells = 256\n[time]\noutputs = 1 s, 100 s, 1e4 s\n",
      "[film]\nh1 = 395 nm\nh2 = 395 nm\ngamma = 30 mN/m\neta = 1.3e5 Pa s\n"
      "[substrate]\nE = 600 kPa\ns0 = 1.5 um\nresponse = viscous\n[model]\nliquid = stokes\n"
      "[initial]\nlayer = relaxed\n[grid]\nxmin = -30 um\nxmax = 30 um\ncells = 256\n"
      "[time]\noutputs = 0.3 s, 30 s\n"};
  for (int d = 0; d < 2; d++) {
    char *dir, *path;
    sl_params p;
    cr_assert_eq(load_deck(decks[d], &p, &dir, &path), SL_OK, "%s", sl_error_message());
    static sl_scene_report r;
    cr_assert_eq(sl_scene_assess(&p, &r), SL_OK, "%s", sl_error_message());
    const sl_effect *e = &r.e[SL_EFFECT_RESPONSE_TIME];
    double want = direct_effect(&p, d == 0 ? SL_LAYER_UNDEFORMED : SL_LAYER_RELAXED);
    cr_log_info("response_time deck %d: %.4g h2 reported, %.4g direct (%s)", d, e->max_h2, want,
                e->how);
    cr_expect(!strcmp(e->name, "response_time"));
    cr_expect(e->max_h2 > 0.5 * want && e->max_h2 < 2.0 * want, "deck %d: %g reported, %g direct",
              d, e->max_h2, want);
    cr_expect(fabs(e->max_h2 - want) <= 1e-9 * want, "deck %d: %.15g reported, %.15g direct", d,
              e->max_h2, want);
    cr_expect_eq(e->in_deck, d == 1);
    cr_expect(strstr(e->how, d == 0 ? "(undeformed)" : "(relaxed)"), "%s", e->how);
    rm_tmpdir(dir);
    free(path);
  }
}
