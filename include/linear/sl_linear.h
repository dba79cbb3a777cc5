/*
 * sl_linear.h - the paper's linear Fourier solutions for the step (docs/model.md §5, §6).
 *
 * Lubrication-elastic (Omega, k~, k_s~; with [model] wall_shear the
 * wall-shear pair k_eff, i k_s,eff), Stokes-elastic (Omega_2, k2~, ks2~)
 * and rigid (mu -> infinity, where h = h1 + h2 F(U) exactly), chosen by
 * p->substrate and p->liquid; with liquid = stokes, p->response = viscous
 * keeps the layer's response time (docs/model.md §14) from p->layer.  The real-space integrals over lambda are done
 * panel by panel with Gauss-Legendre quadrature, truncated where Omega t > ~60
 * (closed-form tails where the integrand does not decay: deep-liquid Stokes,
 * t = 0), accurate to better than 1e-12 of h2 for every x and t >= 0 (measured).
 */
#ifndef SL_LINEAR_H
#define SL_LINEAR_H

#include "sl_params.h"

typedef struct sl_linear sl_linear;

/* Prepare the solution for the parameters p (copied; uses h1, h2, gamma,
 * eta, substrate, mu, s0, liquid).  Fails with SL_ERR_INVALID (message names
 * the values) unless h0 > 0, gamma > 0, eta > 0 and, on an elastic
 * substrate, mu > 0 and s0 > 0.  Free with sl_linear_destroy (NULL-safe,
 * sets *L to NULL). */
int sl_linear_create(sl_linear **L, const sl_params *p);
void sl_linear_destroy(sl_linear **L);

/* Evaluate at time t (s, t >= 0; t = 0 gives the initial state at 0+ for the
 * substrate fields) at the n points x (m).  Outputs (each n values, any may be
 * NULL): h (absolute surface height, m), delta (m), us (m), p (Pa).
 * Delta = h - h0 - delta is the exact step at t = 0; there h is smooth on an
 * elastic substrate, and p (singular like 1/x at x = 0 then) is returned as 0
 * at x = 0 and, on a rigid substrate, everywhere.  The quadrature nodes are
 * chosen per call from t and max|x| (shared by all points); evenly spaced
 * points take a faster path.  2048 points at six times of the Fig. 5 case:
 * ~25 ms (lubrication), ~70 ms (Stokes).  Fails with SL_ERR_INVALID for a
 * negative or non-finite t or x, or when more than 4e6 nodes would be needed
 * (t below ~1e-9 s on a 40 um domain; the message says what to change),
 * SL_ERR_NOMEM on allocation failure. */
int sl_linear_eval(sl_linear *L, double t, long n, const double *x, double *h, double *delta,
                   double *us, double *p_Pa);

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
/* The model's u_s kernel (m, odd): i ks~ of the lubrication model (with
 * p->wall_shear != off: i k_s,eff, docs/model.md §11), i ks2~ for Stokes,
 * 0 on a rigid substrate.  sl_linear_omega and sl_linear_filter use the
 * matching pair. */
double sl_linear_iks(const sl_params *p, double lambda);

/* ------------------------------------------------ finite domain, any start
 * The linearised equation (same models as above) solved exactly on the
 * domain [p->xmin, p->xmax] with no-flux ends, mode by mode in the cosine
 * basis cos(pi m (x - xmin)/(xmax - xmin)) (src/linear/linear_modal.c): no
 * domain-end error, the mean (volume) conserved exactly. */
typedef struct sl_linear_modal sl_linear_modal;

/* Prepare the solution for the parameters p (copied; as sl_linear_create,
 * plus xmin < xmax) and the initial excess liquid thickness Delta0 (m,
 * relative to h0 = sl_params_h0(p)), piecewise linear through the n >= 2
 * samples (x[k], delta0[k]) (copied).  x is nondecreasing; two equal x make a
 * jump (a sharp step: x = {xmin, 0, 0, xmax}, delta0 = {-h2/2, -h2/2, h2/2,
 * h2/2} is the deck's step), three are refused; x[0] <= xmin and
 * x[n-1] >= xmax (the part outside the domain is ignored).  The cosine
 * coefficients are exact integrals over the segments.  Fails with
 * SL_ERR_INVALID (message names the sample) or SL_ERR_NOMEM; *M is NULL then.
 * Free with sl_linear_modal_destroy (NULL-safe, sets *M to NULL). */
int sl_linear_modal_create(sl_linear_modal **M, const sl_params *p, long n, const double *x,
                           const double *delta0);

/* The same from the n cosine coefficients a[m] (m), Delta0 = a[0] +
 * sum_{m>=1} a[m] cos(pi m (x - xmin)/(xmax - xmin)) (e.g. from
 * sl_linear_modal_modes, to continue from a later time); exact at every t. */
int sl_linear_modal_create_modes(sl_linear_modal **M, const sl_params *p, long n, const double *a);
void sl_linear_modal_destroy(sl_linear_modal **M);

/* Evaluate at time t (s, t >= 0) at the n points x (m, inside [xmin, xmax]),
 * with the outputs and conventions of sl_linear_eval (h, delta, us, p_Pa; any
 * may be NULL).  t > 0: the modes with Omega t < 60 (truncation below e^-60
 * of the coefficients).  t = 0 for a sample-given Delta0: Delta = Delta0
 * exactly, the surface and solid fields from 2^17 modes (h to the accuracy
 * measured in tests/test_linear_modal.c; p converged only where Delta0 is
 * smooth, 0 on a rigid substrate).  Cost ~ n x modes (Fig. 5 case on
 * +-20 um: 1.5e3 modes at t = 1 s, lubrication; 1.3e5, Stokes).  Fails with
 * SL_ERR_INVALID for a negative or non-finite t, a point outside the domain,
 * or more than 2^20 modes (t too small), SL_ERR_NOMEM. */
int sl_linear_modal_eval(sl_linear_modal *M, double t, long n, const double *x, double *h,
                         double *delta, double *us, double *p_Pa);

/* The cosine coefficients of Delta at time t (m): a[m] for 0 <= m < n
 * (n <= 2^20), exact (no truncation). */
int sl_linear_modal_modes(sl_linear_modal *M, double t, long n, double *a);

/* ------------------------------------------------- the layer's response time
 * [substrate] response = viscous (docs/model.md §14): per wavenumber the
 * Stokes-elastic system with the layer's viscous loading kept,
 *   M dZ/dt = b H - Z,   dH/dt = -w H + e . dZ/dt,   Z = (D, U),
 * for the real amplitudes h - h0 = H cos(l x), delta = D cos(l x),
 * u_s = U sin(l x) (src/linear/linear_viscous.c). */
typedef struct {
  double w;       /* 1/s: the rigid Stokes rate (gamma l/(2 eta)) A/B */
  double e[2];    /* (r2, -r1): the surface's motion per unit wall velocity */
  double b[2];    /* (gamma l^2/mu) (-k2~, i ks2~): the relaxed Z per unit H */
  double m[2][2]; /* s: (2 eta l/mu) G C, the layer's response times */
  double det;     /* s^2: det m, from det G det C */
} sl_linear_viscous_sys;

/* The system at wavenumber lambda (1/m, > 0) for p (liquid = stokes, elastic
 * substrate; p->response is not read), with the factor eps on m (1: the
 * model; eps -> 0: the instantaneous limit, for tests). */
void sl_linear_viscous_system(const sl_params *p, double lambda, double eps,
                              sl_linear_viscous_sys *s);

/* The three decay rates of the system (1/s, rate[0] the slow one, which tends
 * to Omega_2 as m -> 0, then rate[1] <= rate[2]; INFINITY when m = 0). */
void sl_linear_viscous_rates(const sl_linear_viscous_sys *s, double rate[3]);

/* The state y = (H, D, U) at time t (s, >= 0) from y0 at t = 0, exactly (the
 * eigen-decomposition; m = 0: the instantaneous limit, where Z jumps to b H at
 * t = 0+ and H with it by e . (Z(0+) - Z(0))).  t = 0 returns y0.  rate from
 * sl_linear_viscous_rates. */
void sl_linear_viscous_evolve(const sl_linear_viscous_sys *s, const double rate[3], double t,
                              const double y0[3], double y[3]);

/* The initial state of one mode of the excess thickness Delta0~ = 1 for the
 * start layer: relaxed, Z = b H with H - D = 1; undeformed, (1, 0, 0). */
void sl_linear_viscous_start(const sl_linear_viscous_sys *s, sl_layer_start layer, double y0[3]);

#endif
