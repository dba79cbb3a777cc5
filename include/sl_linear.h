/*
 * sl_linear.h - the paper's linear Fourier solutions for the step (model.md sec. 4, 5).
 *
 * Lubrication-elastic (Omega, k~, k_s~), Stokes-elastic (Omega_2, k2~, ks2~)
 * and rigid (mu -> infinity, where h = h1 + h2 F(U) exactly), chosen by
 * p->substrate and p->liquid.  The real-space integrals over lambda are done
 * panel by panel with Gauss-Legendre quadrature, truncated where Omega t > ~60,
 * accurate to 1e-9 of h2 for every x and t > 0.
 */
#ifndef SL_LINEAR_H
#define SL_LINEAR_H

#include "sl_params.h"

typedef struct sl_linear sl_linear;

/* Prepare the solution for the parameters p (copied). */
int sl_linear_create(sl_linear **L, const sl_params *p);
void sl_linear_destroy(sl_linear **L);

/* Evaluate at time t (s, t >= 0; t = 0 gives the initial state at 0+ for the
 * substrate fields) at the n points x (m).  Outputs (each n values, any may be
 * NULL): h (absolute surface height, m), delta (m), us (m), p (Pa).  */
int sl_linear_eval(sl_linear *L, double t, long n, const double *x, double *h,
                   double *delta, double *us, double *p_Pa);

/* Growth rates, exposed for tests: Omega (lubrication-elastic, paper) and
 * Omega_2 (Stokes-elastic), 1/s, for wavenumber lambda (1/m). */
double sl_linear_omega(const sl_params *p, double lambda);
double sl_linear_omega2(const sl_params *p, double lambda);

/* The Stokes-elastic kernels of the paper, k2~ and i ks2~ (m; even and odd in
 * lambda, 0 on a rigid substrate), and the surface filter
 * 1/(1 + gamma lambda^2 k~/mu) of the model chosen by p->liquid (k2~ for
 * Stokes; 1 on a rigid substrate).  Finite for every finite lambda. */
double sl_linear_k2(const sl_params *p, double lambda);
double sl_linear_iks2(const sl_params *p, double lambda);
double sl_linear_filter(const sl_params *p, double lambda);

#endif
