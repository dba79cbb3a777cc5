/*
 * linear_kernels.c - the linear solution's per-wavenumber kernels
 * (docs/model.md §5, §6, §11): the lubrication and Stokes-elastic rates W,
 * W2, the surface filter F = 1/(1 + a), i ks~ and the Stokes layer's
 * hyperbolic ratios (their forms are derived in linear.c's banner).
 */
#include <math.h>

#include "linear_internal.h"
#include "sl_green.h"
#include "sl_linear.h"

/* (sinh 2X - 2X)/2 = ch sh - X without cancellation for small X. */
static double a_num_small(double X)
{
  double y = 2.0 * X, y2 = y * y, term = y * y2 / 6.0, sum = term;
  for (int n = 2; n < 30; n++) {
    term *= y2 / ((2.0 * n) * (2.0 * n + 1.0));
    sum += term;
    if (term < 1e-18 * sum) break;
  }
  return 0.5 * sum;
}

stokes_k sl_linear_stokes_kernels(const sl_params *p, double h0, double lambda)
{
  stokes_k s = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  double l = fabs(lambda), X = l * h0;
  double r1, r2;
  if (X < 1.0) {
    double ch = cosh(X), sh = sinh(X), bh = ch * ch + X * X;
    r1 = X * ch / bh;
    r2 = (ch + X * sh) / bh;
    s.aob = (X < 0.5 ? a_num_small(X) : sh * ch - X) / bh;
    s.c2 = X * X / bh;
    s.c3 = (sh * ch + X) / bh;
  } else {
    double e = exp(-2.0 * X), ex = exp(-X);
    double den = 0.25 * (1.0 + e) * (1.0 + e) + X * X * e;
    r1 = ex * X * 0.5 * (1.0 + e) / den;
    r2 = ex * 0.5 * ((1.0 + e) + X * (1.0 - e)) / den;
    s.aob = (0.25 * (1.0 - e * e) - X * e) / den;
    s.c2 = X * X * e / den;
    s.c3 = (0.25 * (1.0 - e * e) + X * e) / den;
  }
  s.r1 = r1;
  s.r2 = r2;
  if (p->substrate == SL_SUBSTRATE_ELASTIC && l > 0.0) {
    double k = sl_green_k_nu(l, p->s0, p->poisson), iks = sl_green_iks_nu(l, p->s0, p->poisson);
    double tt = sl_green_t_nu(l, p->s0, p->poisson);
    s.k2 = r1 * iks + r2 * k;
    s.iks2 = r1 * tt + r2 * iks;
    s.cob = r2 * s.k2 + r1 * s.iks2;
  }
  if (lambda < 0.0) s.iks2 = -s.iks2;
  return s;
}

/* The lubrication model's kernel pair at l >= 0: the paper's k~, i ks~, or
 * with the wall shear (linear or nonlinear: its linearisation is the linear
 * one) k_eff, i k_s,eff of docs/model.md §11 with the screened amplitude
 * x(l h0) of §13. */
void sl_linear_lub_pair(const sl_params *p, double l, double *k, double *iks)
{
  *k = sl_green_k_nu(l, p->s0, p->poisson);
  *iks = sl_green_iks_nu(l, p->s0, p->poisson);
  if (p->wall_shear != SL_WALL_SHEAR_OFF)
    sl_green_shear_pair(sl_green_shear_screened(l * sl_params_h0(p), (int)p->shear_screening), *k,
                        *iks, sl_green_t_nu(l, p->s0, p->poisson), k, iks);
}

double sl_linear_omega(const sl_params *p, double lambda)
{
  double l = fabs(lambda), h0 = sl_params_h0(p);
  double l2 = l * l;
  double w = p->gamma * l2 * l2 * h0 * h0 * h0 / (3.0 * p->eta);
  if (p->substrate == SL_SUBSTRATE_RIGID || l == 0.0) return w;
  double k, iks;
  sl_linear_lub_pair(p, l, &k, &iks);
  if (p->drag == SL_DRAG_OFF) return w / (1.0 + (p->gamma * l2 / p->mu) * k);
  return w / (1.0 + (p->gamma * l2 / p->mu) * (k + l * h0 * iks));
}

double sl_linear_omega2(const sl_params *p, double lambda)
{
  double l = fabs(lambda), h0 = sl_params_h0(p);
  stokes_k s = sl_linear_stokes_kernels(p, h0, l);
  double w = p->gamma * l / (2.0 * p->eta) * s.aob;
  if (p->substrate == SL_SUBSTRATE_RIGID) return w;
  return w / (1.0 + p->gamma * l * l * s.cob / p->mu);
}

double sl_linear_k2(const sl_params *p, double lambda)
{
  return sl_linear_stokes_kernels(p, sl_params_h0(p), lambda).k2;
}

double sl_linear_iks2(const sl_params *p, double lambda)
{
  return sl_linear_stokes_kernels(p, sl_params_h0(p), lambda).iks2;
}

double sl_linear_filter(const sl_params *p, double lambda)
{
  if (p->substrate == SL_SUBSTRATE_RIGID) return 1.0;
  double l = fabs(lambda), k, iks;
  if (p->liquid == SL_LIQUID_STOKES)
    k = sl_linear_k2(p, l);
  else
    sl_linear_lub_pair(p, l, &k, &iks);
  return 1.0 / (1.0 + p->gamma * l * l * k / p->mu);
}

double sl_linear_iks(const sl_params *p, double lambda)
{
  if (p->substrate == SL_SUBSTRATE_RIGID) return 0.0;
  if (p->liquid == SL_LIQUID_STOKES) return sl_linear_iks2(p, lambda);
  double k, iks;
  sl_linear_lub_pair(p, fabs(lambda), &k, &iks);
  return lambda < 0.0 ? -iks : iks;
}
