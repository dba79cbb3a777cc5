/*
 * sl_elastic.h - the elastic layer on the finite-volume grid, through cosine
 * and sine transforms (docs/model.md §4 and §9).
 *
 * Cell data are expanded in the cosine basis of the even extension (DCT-II,
 * FFTW REDFT10; inverse REDFT01, the pair scaled by 2N), which makes the
 * no-flux problem periodic with period 2 (xmax - xmin).  Mode m has
 * lambda_m = pi m/(xmax - xmin) and the discrete Laplacian symbol
 * -sigma_m^2 = -(4/dx^2) sin^2(pi m/(2N)).  Per mode, with a kernel pair
 * (k~, i k_s~) evaluated at lambda_m:
 *   a_m   = gamma sigma_m^2 k~/mu           (h - h0)^ = Delta^/(1 + a_m)
 *   p^    = gamma sigma_m^2 (h - h0)^       (p = -gamma D2 h exactly)
 *   delta^= -(k~/mu) p^ = (h - h0)^ - Delta^
 *   u_s   = sum_m (i k_s~/mu) p^_m sin(lambda_m (x - xmin))   (sine series, 0 at the ends)
 *   M0    = I + h0 D S, symbol 1 + h0 sigma_m (i k_s~/mu) gamma sigma_m^2/(1 + a_m)
 * where S maps Delta to u_s at the faces and D is the face-to-cell difference.
 * All plans and work arrays are made once (FFTW_ESTIMATE); no function below
 * allocates.  Units: SI.
 */
#ifndef SL_ELASTIC_H
#define SL_ELASTIC_H

#include "sl_grid.h"
#include "sl_params.h"

/* A kernel pair: vertical (k~) and horizontal (i k_s~) response to a pressure
 * mode, both in m, functions of lambda (1/m), s0 (m) and Poisson's ratio nu
 * (p->poisson).  Swappable, e.g. for another layer.  With p->wall_shear != off the operator adds the linear
 * wall shear to it (sl_green_shear_pair with the screened amplitude
 * x = x(sigma_m h0) and T~, docs/model.md §13). */
typedef struct sl_kernel {
  double (*k)(double lambda, double s0, double nu);
  double (*iks)(double lambda, double s0, double nu);
} sl_kernel;

/* The bonded layer's pair: sl_green_k_nu, sl_green_iks_nu (the paper's
 * sl_green_k, sl_green_iks at nu = 1/2); the wall shear's T~ is
 * sl_green_t_nu at the same nu. */
extern const sl_kernel sl_kernel_paper;

typedef struct sl_elastic sl_elastic;

/* Build symbols and FFTW plans for grid g and parameters p (elastic
 * substrate).  kernel NULL means sl_kernel_paper.  Fails with SL_ERR_LIB if an
 * FFTW plan cannot be made, SL_ERR_NOMEM. */
int sl_elastic_create(sl_elastic **E, const sl_params *p, const sl_grid *g,
                      const sl_kernel *kernel);
void sl_elastic_destroy(sl_elastic **E);

/* Pressure p (Pa) at cell centres from Delta (m): 2 transforms. */
void sl_elastic_pressure(sl_elastic *E, const double *Delta, double *p);

/* All fields at cell centres for output: h - h0, delta, u_s (m) and p (Pa);
 * any output may be NULL. */
void sl_elastic_fields(sl_elastic *E, const double *Delta, double *hmh0, double *delta, double *us,
                       double *p);

/* u_s at the N+1 faces (m), the end faces being 0. */
void sl_elastic_us_faces(sl_elastic *E, const double *Delta, double *us_f);

/* Solve M ydot = f for the drag mass operator M = I + D diag(h0 + dH) S.
 * dH: N+1 face values of the thickness excess over h0 (dH[0], dH[N] unused),
 * or NULL for the linear drag (M = M0, solved exactly in one pass).  The
 * nonlinear case iterates y <- M0^{-1}(f - D diag(dH) S y) in cosine space
 * until the relative L2 change is below tol, at most maxit times.  f and ydot
 * may alias.  Returns the number of iterations (>= 1), or -1 if it did not
 * converge. */
int sl_elastic_mass_solve(sl_elastic *E, const double *f, const double *dH, double *ydot,
                          double tol, int maxit);

/* As sl_elastic_mass_solve, but the iteration starts from the drag
 * correction (M0^-1 D diag(dH) S y in cosine space) of the previous
 * converged call of this function instead of from zero: the right-hand
 * side's solves follow each other closely in state and rate.  Same
 * stopping test, so the same accuracy; the result depends on the previous
 * call only within the tolerance. */
int sl_elastic_mass_solve_warm(sl_elastic *E, const double *f, const double *dH, double *ydot,
                               double tol, int maxit);

/* In-place multiplication by M0 and by (I + A) (A: the filter part, a_m). */
void sl_elastic_apply_m0(sl_elastic *E, double *v);
void sl_elastic_apply_one_plus_a(sl_elastic *E, double *v);
/* In-place multiplication by M0 (I + A) in one transform pair. */
void sl_elastic_apply_m0_one_plus_a(sl_elastic *E, double *v);

/* The spectral frame of the preconditioner (sl_precond.h):
 *   y = C^-1 diag(m0) C r        (y = r when with_m0 is 0)
 *   w = y;  solve(ctx, w)        (in place: w <- K~^-1 y)
 *   z = C^-1 diag(1 + a) (C w + diag(c) C y)
 * with C the normalised cosine transform and c (N values) the correction.
 * r and z may alias.  4 transforms (3 without M0).  Returns what solve
 * returned (0 = ok). */
int sl_elastic_prec_apply(sl_elastic *E, const double *r, double *z, int with_m0, const double *c,
                          int (*solve)(void *ctx, double *y), void *ctx);

/* beta[k], k = 0..N: the real-space kernel of the cosine-diagonal operator
 * with symbol b_m = m0_m (1 + a_m) - 1 (m0 = 1 when with_m0 is 0), so that
 * the operator's matrix is B_ij = beta[|i-j|] + beta[i+j+1] (index folded
 * into 0..N by the 2N-periodicity and evenness).  beta must hold N+1 values. */
int sl_elastic_band_kernel(const sl_elastic *E, int with_m0, double *beta);

/* The transforms themselves, for modules that work mode by mode on cell data
 * (the field inside the layer, sl_field.h); lambda_m = pi m/(xmax - xmin).
 *   sl_elastic_cos_coefficients: X (N values) with
 *       x_i = X_0 + 2 sum_{m=1}^{N-1} X_m cos(lambda_m (x_i - xmin));
 *   sl_elastic_cos_series: x from X (its exact inverse, up to round-off);
 *   sl_elastic_sin_series: x_i = 2 sum_{m=1}^{N-1} S_m sin(lambda_m (x_i - xmin))
 *       (S[0] is ignored; the series u_s is made of).
 * x and X may alias.  No allocation. */
void sl_elastic_cos_coefficients(sl_elastic *E, const double *x, double *X);
void sl_elastic_cos_series(sl_elastic *E, const double *X, double *x);
void sl_elastic_sin_series(sl_elastic *E, const double *S, double *x);

/* Makhoul's twiddles c = 2 cos(k theta), s = 2 sin(k theta), theta = pi/(2N),
 * for 0 <= k <= N/2, as the transforms form them (by angle addition from two
 * tables of about sqrt(N/2) entries; the transforms' loops form the same
 * products inline). */
void sl_elastic_twiddle(const sl_elastic *E, long k, double *c, double *s);

/* ---- the nonlinear wall shear tau = -(h0 + dH) G p (docs/model.md §13).
 * Only for an operator made with p->wall_shear = SL_WALL_SHEAR_NONLINEAR;
 * every symbol above is then the linear-shear one (k_eff, i k_s,eff).
 *
 * Solve the implicit pressure p (cell centres, Pa) of the thickness excess
 * x (m): p = gamma D2-filter of x with the traction beyond -h0 G p_s,
 * tau1 = -(dH G p_s + src), loading the surface; p_s is p screened by
 * phi = x(sigma h0)/(sigma h0) (the liquid passes no shear at scales below
 * h0; unscreened, tau1 at the t = 0 step is not integrable).  Fixed point
 *   P <- to_p C(x) - rr C(D tau1(P))
 * (contraction ~ max|dH|/h0 (a_eff - a)/(1 + a_eff) < max|dH|/h0), until
 * the relative L2 change of P is below tol, at most maxit times.  dH: N+1
 * face values (dH[0], dH[N] unused); src: N+1 face values (Pa) or NULL.
 * With x = Delta and src = NULL this is the state's pressure; with x = v,
 * src = v_f (G p)_state and dH the state's, its linearisation.  Keeps the
 * solution for sl_elastic_shear_fields; gps (N+1 face values, or NULL)
 * receives G p_s.  Returns the iterations (>= 1) or -1 if not converged
 * (p then holds the last iterate). */
int sl_elastic_shear_pressure(sl_elastic *E, const double *x, const double *dH, const double *src,
                              double *p, double *gps, double tol, int maxit);

/* sl_elastic_shear_pressure for the state (x = Delta, src = NULL), started
 * from the last converged calls' correction P - to_p C(Delta) (or its
 * extrapolation in time, sl_elastic_shear_set_time) instead of from
 * P = to_p C(Delta): the right-hand side's states are close, so the
 * correction changes little between calls.  The result differs from a cold
 * solve's within tol.  Same returns. */
int sl_elastic_shear_pressure_warm(sl_elastic *E, const double *Delta, const double *dH, double *p,
                                   double *gps, double tol, int maxit);

/* The time (s) of the state of the following warm solves
 * (sl_elastic_shear_pressure_warm, sl_elastic_shear_mass_solve_warm), or
 * NAN (the default) if not known.  Known, a solve at a new time starts from
 * the extrapolation in t of the corrections of the last three times
 * (elastic_shear.c); not known, from the last converged call's. */
void sl_elastic_shear_set_time(sl_elastic *E, double t);

/* The fields of the last sl_elastic_shear_pressure (with x = Delta):
 * h - h0, delta, u_s at cell centres and u_s at the N+1 faces (m); any may
 * be NULL.  Overwrites nothing the solve keeps. */
void sl_elastic_shear_fields(sl_elastic *E, const double *Delta, double *hmh0, double *delta,
                             double *us, double *us_f);

/* Solve M ydot = f for the drag mass operator with the nonlinear wall
 * shear: M y = y + D(H_f u_s'(y)), where the rate of u_s follows from the
 * rate of the implicit pressure (tau1 rate -(y_f gp + dH G pdot_s)).
 * dHd: the drag's face excess (NULL: linear drag, H_f = h0); dH, gp: the
 * state's face excess and screened pressure gradient G p_s (N+1 each).  A joint fixed point in
 * (y, pdot), preconditioned by M0 (the linear-shear mass operator), until
 * the preconditioned residual is below tol (restarted GMRES: the fixed
 * point diverges on sharp profiles).  xsrc (N+1 face values, or NULL): an
 * extra known term of the tau1 rate, -(y_f gp + dH G pdot + xsrc), as the
 * linearisation of J v needs.  Returns iterations or -1.
 * Clobbers the kept solution of sl_elastic_shear_pressure. */
int sl_elastic_shear_mass_solve(sl_elastic *E, const double *f, const double *dHd, const double *dH,
                                const double *gp, const double *xsrc, double *ydot, double tol,
                                int maxit);

/* sl_elastic_shear_mass_solve with xsrc = NULL, started from the linear-shear
 * guess plus the last converged warm call's correction to it (as
 * sl_elastic_mass_solve_warm; or its extrapolation in time,
 * sl_elastic_shear_set_time); keeps the solution's pressure rate for
 * sl_elastic_shear_us_rate_from_mass.  Same returns. */
int sl_elastic_shear_mass_solve_warm(sl_elastic *E, const double *f, const double *dHd,
                                     const double *dH, const double *gp, double *ydot, double tol,
                                     int maxit);

/* The face u_s rate (N+1 values, m/s) implied by the rate ydot of Delta at
 * the state (dH, gp as above): the pressure rate solves the linearised
 * implicit pressure (sl_elastic_shear_pressure with x = ydot, src =
 * ydot_f gp), by the same fixed point to tol; gpd (N+1): the gradient of
 * the screened pressure rate at the faces.  Returns iterations or -1. */
int sl_elastic_shear_us_rate(sl_elastic *E, const double *ydot, const double *dH, const double *gp,
                             double *us_f, double *gpd, double tol, int maxit);

/* sl_elastic_shear_us_rate's outputs from the pressure rate of the last
 * converged sl_elastic_shear_mass_solve_warm, whose solution ydot (and
 * state dH, gp) must be the ones passed: that solve found the pressure rate
 * jointly with ydot, to its tolerance, so no fixed point is run. */
void sl_elastic_shear_us_rate_from_mass(sl_elastic *E, const double *ydot, const double *dH,
                                        const double *gp, double *us_f, double *gpd);

/* Two arrays (k = 0, 1) of N + 1 doubles each of the operator's scratch
 * that no function here keeps anything in from one call to the next: a
 * caller may use them between calls (the preconditioner, during a setup,
 * for its probe's result and K~'s column pointers). */
double *sl_elastic_scratch(sl_elastic *E, int k);

/* Symbols: a_m (m = 0..N-1), for tests and the preconditioner; m0_m, formed
 * per mode (not stored: 1 + h0 times the face series' factor). */
const double *sl_elastic_symbol_a(const sl_elastic *E);
double sl_elastic_m0(const sl_elastic *E, long m);
/* At order 2 sigma_m (1/m, m = 0..N-1), the discrete wavenumber of the
 * header: the field inside the layer (sl_field.h) forms the wall shear's
 * tangential load with it, as this operator does (docs/model.md §13).  At
 * order 4 the same array holds lambda_m, the factor the operator uses there
 * (one array for both: the face factor of the face u_s), kept only with the
 * nonlinear wall shear or the full curvature: NULL otherwise. */
const double *sl_elastic_symbol_sigma(const sl_elastic *E);

/* ---- the full curvature (docs/model.md §15, [model] curvature = full).
 * Only for an operator made with p->curvature = SL_CURVATURE_FULL; F, F'
 * and F'' are sl_curvature.h's, K the normal compliance (k_eff/mu), S the
 * map from a pressure to u_s at the faces, T = I + K F'(w).
 *
 * The surface w = h - h0 (cell averages, m) of the thickness excess Delta:
 * w + K F(w) = Delta by Newton's method from the small-slope surface (a
 * step that does not lower the residual's norm is halved), each step by
 * GMRES (SPGMR) preconditioned by (I + A)^-1, until the relative L2 step is
 * below tol (at most maxit steps and halvings).  Also gives the face slopes
 * G w (N+1 values) and p = F(w) (Pa) at the solution.  warm = 1: start
 * instead from the small-slope surface plus the nonlinear correction
 * w - (I + A)^-1 Delta of the previous converged warm call (the right-hand
 * side's states follow each other closely); same stopping test, so the
 * result depends on the previous call only within tol.  Returns the GMRES
 * iterations (>= 1) or -1 if not converged. */
int sl_elastic_curv_surface(sl_elastic *E, const double *Delta, double *w, double *slope, double *p,
                            double tol, int maxit, int warm);

/* x <- T^-1 v at the surface of the face slopes slope (GMRES to the
 * relative preconditioned residual tol); v and x may alias.  Returns the
 * iterations (>= 1) or -1. */
int sl_elastic_curv_tangent(sl_elastic *E, const double *slope, const double *v, double *x,
                            double tol, int maxit);

/* The rate with the drag: z <- B^-1 (f - (K + D diag(h0 + dH) S) g),
 * B = I + (K + D diag(h0 + dH) S) F'(w), and y <- z + K (F'(w) z + g); g
 * (N values) may be NULL (0), dH (N+1 face values) NULL for the linear drag,
 * z NULL when not wanted.  f and y may alias.  Returns the GMRES iterations
 * (>= 1) or -1. */
int sl_elastic_curv_rate(sl_elastic *E, const double *slope, const double *dH, const double *f,
                         const double *g, double *y, double *z, double tol, int maxit);

/* u_s of the cell pressure field p: at the cell centres (us) and the N+1
 * faces (us_f), either NULL. */
void sl_elastic_curv_us(sl_elastic *E, const double *p, double *us, double *us_f);

/* Delta <- w + K F(w), the thickness excess of the surface w (explicit). */
void sl_elastic_curv_thickness(sl_elastic *E, const double *w, double *Delta);

#endif
