/*
 * linear_viscous.c - the layer's finite response time in the linear
 * Stokes-elastic solution, mode by mode (docs/model.md §14).
 *
 * For one wavenumber l > 0, with h - h0 = H cos(l x), delta = D cos(l x),
 * u_s = U sin(l x), Z = (D, U), the quasi-static Stokes layer under a free
 * surface and the bonded incompressible layer give
 *
 *   M dZ/dt = b H - Z,     dH/dt = -w H + e . dZ/dt,
 *   w = (gamma l/(2 eta)) A/B,   e = (r2, -r1),   b = (gamma l^2/mu) (-k2~, i ks2~),
 *   M = (2 eta l/mu) G C,  G = [[k~, -i ks~], [-i ks~, T~]],  C = [[c1, c2], [c2, c3]],
 *
 * (A/B = c1, r1, r2, c2, c3 from sl_linear_stokes_kernels, k~, i ks~, T~ from
 * green.c, all overflow-safe).  M = 0 is the paper's instantaneous layer.
 *
 * Rates.  With s = -rate, det(s I + M^-1) det M is the cubic
 *   a3 s^3 + a2 s^2 + a1 s + a0,  a3 = det M,  a2 = tr M - e . adj(M) b + w det M,
 *   a1 = 1 - e . b + w tr M,  a0 = w,
 * whose three roots are real and negative (a gradient flow).  No coefficient
 * is large where M is small (long waves), so the slow root keeps its relative
 * accuracy however stiff the mode: it is found by Newton from rate = 0, which
 * on a polynomial with real roots converges monotonically to the root nearest
 * 0; the fast two from the deflated quadratic (the smaller as the product over
 * the larger, no cancellation).
 *
 * Solution.  With adj_j = adj(s_j M + I) and d_j = det(s_j M + I), the right
 * eigenvector of root j is v_j = (d_j, adj_j b) and the left one
 * u_j = (d_j, -adj_j^T e) (scaled so that neither divides by d_j, which is
 * near 0 for the fast roots); y(t) = sum_j exp(s_j t) (u_j . y0)/(u_j . v_j) v_j.
 * det M = (2 eta l/mu)^2 det G det C, each determinant a difference of two
 * positive products that at most halves (det C ~ X^4/3 against c1 c3 ~ 4X^4/3).
 * Units: SI (1/s, s, m).
 */
#include "sl_linear.h"

#include <math.h>

#include "linear_internal.h"
#include "sl_green.h"

#define NEWTON_MAX 200

void sl_linear_viscous_system(const sl_params *p, double lambda, double eps,
                              sl_linear_viscous_sys *s)
{
  double l = fabs(lambda), h0 = sl_params_h0(p);
  stokes_k k = sl_linear_stokes_kernels(p, h0, l);
  double g = p->gamma * l * l / p->mu;
  s->w = p->gamma * l / (2.0 * p->eta) * k.aob;
  s->e[0] = k.r2;
  s->e[1] = -k.r1;
  s->b[0] = -g * k.k2;
  s->b[1] = g * k.iks2;
  double gk = sl_green_k(l, p->s0), gi = sl_green_iks(l, p->s0), gt = sl_green_t(l, p->s0);
  double c1 = k.aob, c2 = k.c2, c3 = k.c3, f = eps * 2.0 * p->eta * l / p->mu;
  s->m[0][0] = f * (gk * c1 - gi * c2);
  s->m[0][1] = f * (gk * c2 - gi * c3);
  s->m[1][0] = f * (gt * c2 - gi * c1);
  s->m[1][1] = f * (gt * c3 - gi * c2);
  s->det = f * f * (gk * gt - gi * gi) * (c1 * c3 - c2 * c2);
}

void sl_linear_viscous_rates(const sl_linear_viscous_sys *s, double rate[3])
{
  const double(*m)[2] = s->m;
  double tr = m[0][0] + m[1][1], det = s->det;
  const double *e = s->e, *b = s->b;
  double eb = e[0] * b[0] + e[1] * b[1];
  double eadjb =
      e[0] * (m[1][1] * b[0] - m[0][1] * b[1]) + e[1] * (m[0][0] * b[1] - m[1][0] * b[0]);
  double a3 = det, a2 = tr - eadjb + s->w * det, a1 = 1.0 - eb + s->w * tr, a0 = s->w;
  /* q(r) = a0 - a1 r + a2 r^2 - a3 r^3, r = -s */
  double r = 0.0;
  for (int it = 0; it < NEWTON_MAX; it++) {
    double q = a0 - r * (a1 - r * (a2 - r * a3));
    double dq = -a1 + r * (2.0 * a2 - 3.0 * r * a3);
    if (q == 0.0 || dq == 0.0) break;
    double step = -q / dq;
    r += step;
    if (!(fabs(step) > 1e-16 * r)) break;
  }
  rate[0] = r;
  rate[1] = rate[2] = INFINITY;
  if (!(a3 > 0.0) || !(r > 0.0)) return;
  double beta = a2 / a3 - r, gam = a0 / (a3 * r);
  double disc = beta * beta - 4.0 * gam;
  double big = 0.5 * (beta + sqrt(disc > 0.0 ? disc : 0.0));
  rate[2] = big;
  rate[1] = gam / big;
}

void sl_linear_viscous_start(const sl_linear_viscous_sys *s, sl_layer_start layer, double y0[3])
{
  if (layer == SL_LAYER_UNDEFORMED) {
    y0[0] = 1.0;
    y0[1] = y0[2] = 0.0;
    return;
  }
  double h = 1.0 / (1.0 - s->b[0]); /* H - D = 1 with D = b[0] H */
  y0[0] = h;
  y0[1] = s->b[0] * h;
  y0[2] = s->b[1] * h;
}

void sl_linear_viscous_evolve(const sl_linear_viscous_sys *s, const double rate[3], double t,
                              const double y0[3], double y[3])
{
  const double *e = s->e, *b = s->b;
  const double(*m)[2] = s->m;
  if (t == 0.0) {
    for (int i = 0; i < 3; i++) y[i] = y0[i];
    return;
  }
  if (!(rate[1] < INFINITY)) {
    /* m = 0: Z = b H from t = 0+, reached with H moved by e . (Z(0+) - Z(0)) */
    double hp = (y0[0] - e[0] * y0[1] - e[1] * y0[2]) / (1.0 - e[0] * b[0] - e[1] * b[1]);
    double h = hp * exp(-rate[0] * t);
    y[0] = h;
    y[1] = b[0] * h;
    y[2] = b[1] * h;
    return;
  }
  double tr = m[0][0] + m[1][1], det = s->det;
  y[0] = y[1] = y[2] = 0.0;
  for (int j = 0; j < 3; j++) {
    double sj = -rate[j], ex = exp(sj * t);
    if (ex == 0.0) continue;
    double a00 = 1.0 + sj * m[1][1], a01 = -sj * m[0][1];
    double a10 = -sj * m[1][0], a11 = 1.0 + sj * m[0][0];
    double d = 1.0 + sj * (tr + sj * det);
    double v[3] = {d, a00 * b[0] + a01 * b[1], a10 * b[0] + a11 * b[1]};
    double u[3] = {d, -(a00 * e[0] + a10 * e[1]), -(a01 * e[0] + a11 * e[1])};
    double uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    double c = ex * (u[0] * y0[0] + u[1] * y0[1] + u[2] * y0[2]) / uv;
    for (int i = 0; i < 3; i++) y[i] += c * v[i];
  }
}
