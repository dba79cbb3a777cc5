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
 * Solution, robust to the layer's two rates coinciding (a deep liquid on a
 * thick layer: M -> T I) and to stiffness (long waves: fast/slow ~ 1e20).
 * The pivot is the root whose P = s M + I is best conditioned: the mode that
 * moves H (the others are near roots of det P, the layer's own), polished by
 * Newton on the cubic.  Its right and left eigenvectors are v = (1, P^-1 b),
 * u = (1, -P^-T e); the rest of the state lies in the plane u . y = 0, where
 * H = (P^-T e) . Z and dZ/dt = F Z with a 2x2 F, whose exponential is
 * Putzer's formula with the two eigenvalues of F each free of cancellation
 * (the larger in magnitude from mu - nu, the other as det F over it) and the
 * divided difference by expm1, exact when they coincide.
 * det M = (2 eta l/mu)^2 det G det C, each determinant a difference of two
 * positive products that at most quarters (det C ~ X^4/3 against c1 c3 ~ 4X^4/3).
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
  double gk = sl_green_k_nu(l, p->s0, p->poisson), gi = sl_green_iks_nu(l, p->s0, p->poisson),
         gt = sl_green_t_nu(l, p->s0, p->poisson);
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
  /* the pivot: the root whose P = s M + I is best conditioned (the mode that
   * moves H; the others are the layer's, near roots of det P), polished */
  double tr = m[0][0] + m[1][1], det = s->det;
  double a2 =
      tr - (e[0] * (m[1][1] * b[0] - m[0][1] * b[1]) + e[1] * (m[0][0] * b[1] - m[1][0] * b[0])) +
      s->w * det;
  double a1 = 1.0 - e[0] * b[0] - e[1] * b[1] + s->w * tr, a0 = s->w;
  int jp = 0;
  double best = -1.0;
  for (int j = 0; j < 3; j++) {
    double sj = -rate[j];
    double r0 = 1.0 + fabs(sj) * (fabs(m[0][0]) + fabs(m[0][1]));
    double r1 = 1.0 + fabs(sj) * (fabs(m[1][0]) + fabs(m[1][1]));
    double q = fabs(1.0 + sj * (tr + sj * det)) / (r0 * r1);
    if (q > best) {
      best = q;
      jp = j;
    }
  }
  double r = rate[jp];
  for (int it = 0; it < 8; it++) {
    double q = a0 - r * (a1 - r * (a2 - r * det));
    double dq = -a1 + r * (2.0 * a2 - 3.0 * r * det);
    if (q == 0.0 || dq == 0.0) break;
    double step = -q / dq;
    r += step;
    if (!(fabs(step) > 1e-16 * r)) break;
  }
  double s0 = -r;
  double p00 = 1.0 + s0 * m[0][0], p01 = s0 * m[0][1], p10 = s0 * m[1][0], p11 = 1.0 + s0 * m[1][1];
  double dp = p00 * p11 - p01 * p10;
  double v[3] = {1.0, (p11 * b[0] - p01 * b[1]) / dp, (p00 * b[1] - p10 * b[0]) / dp};
  double lz[2] = {(p11 * e[0] - p10 * e[1]) / dp, (p00 * e[1] - p01 * e[0]) / dp}; /* P^-T e */
  double u[3] = {1.0, -lz[0], -lz[1]};
  double c =
      (u[0] * y0[0] + u[1] * y0[1] + u[2] * y0[2]) / (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
  /* the rest lies in the plane u . y = 0, i.e. H = lz . Z, where
   * dZ/dt = F Z, F = M^-1 (b lz^T - I), det F = (1 - lz . b)/det M: its
   * exponential by Putzer's formula, exp(F t) = e^(g1 t) I + phi (F - g1 I),
   * phi = (e^(g1 t) - e^(g2 t))/(g1 - g2), with the eigenvalues g2 <= g1 <= 0
   * of F each without cancellation (g2 = mu - nu, g1 = det F/g2) */
  double zf[2] = {y0[1] - c * v[1], y0[2] - c * v[2]};
  double q00 = b[0] * lz[0] - 1.0, q01 = b[0] * lz[1], q10 = b[1] * lz[0], q11 = b[1] * lz[1] - 1.0;
  double f00 = (m[1][1] * q00 - m[0][1] * q10) / det, f01 = (m[1][1] * q01 - m[0][1] * q11) / det;
  double f10 = (m[0][0] * q10 - m[1][0] * q00) / det, f11 = (m[0][0] * q11 - m[1][0] * q01) / det;
  double mu = 0.5 * (f00 + f11), nu2 = 0.25 * (f00 - f11) * (f00 - f11) + f01 * f10;
  double g2 = mu - sqrt(nu2 > 0.0 ? nu2 : 0.0); /* real roots: a negative nu2 is rounding */
  double g1 = (1.0 - lz[0] * b[0] - lz[1] * b[1]) / det / g2;
  double e1 = exp(g1 * t), x = (g1 - g2) * t;
  double phi = x > 1e-8 ? -e1 * expm1(-x) / (g1 - g2) : e1 * t;
  double z0 = e1 * zf[0] + phi * ((f00 - g1) * zf[0] + f01 * zf[1]);
  double z1 = e1 * zf[1] + phi * (f10 * zf[0] + (f11 - g1) * zf[1]);
  double es = exp(s0 * t) * c;
  y[0] = es * v[0] + lz[0] * z0 + lz[1] * z1;
  y[1] = es * v[1] + z0;
  y[2] = es * v[2] + z1;
}
