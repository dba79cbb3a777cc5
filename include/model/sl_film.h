/*
 * sl_film.h - the film model: fluxes and the right-hand side of the
 * semi-discrete nonlinear lubrication-elastic equation (docs/model.md §3, §9).
 *
 *   M(Delta) dDelta/dt = f(Delta),  f = D [ mob G p ],  M = I + D diag(H_f) S
 *
 * with H = h0 + Delta the liquid thickness, mob the face mobility, G the
 * cell-to-face gradient, D the face-to-cell divergence (no flux through the
 * end faces), p the pressure (sl_elastic_pressure, or -gamma D2 Delta on a
 * rigid substrate) and S the map Delta -> u_s at the faces.
 */
#ifndef SL_FILM_H
#define SL_FILM_H

#include "sl_elastic.h"
#include "sl_grid.h"
#include "sl_params.h"

/* Opaque: its fields, shared with the preconditioner (same folder), are in
 * src/model/film_internal.h. */
typedef struct sl_film sl_film;

/* The film's counters since create: fixed-point iterations of the drag solve,
 * drag solves that did not converge, right-hand sides refused as recoverable
 * (a thickness <= 0, a non-finite value). */
typedef struct {
  long inner_iters, inner_fails, recoverable;
} sl_film_counters;
sl_film_counters sl_film_get_counters(const sl_film *F);

/* The elastic layer the film owns (NULL on a rigid substrate), and the wall
 * shear model in force (SL_WALL_SHEAR_OFF on a rigid substrate). */
sl_elastic *sl_film_elastic(const sl_film *F);
sl_wall_shear sl_film_wall_shear(const sl_film *F);

/* The face mobility of thicknesses Hl, Hr (m): mean of the cubes over 3 eta,
 * positive whenever both are; and its partial derivatives. */
static inline double sl_film_mob(double Hl, double Hr, double eta)
{
  return (Hl * Hl * Hl + Hr * Hr * Hr) / (6.0 * eta);
}

int sl_film_create(sl_film **F, const sl_params *p, const sl_grid *g);
void sl_film_destroy(sl_film **F);

/* v <- v + (target - mean(v)): the operators of this model conserve the mean
 * exactly in exact arithmetic (fluxes telescope, M0 and the preconditioner
 * keep the m = 0 mode); in floating point their results carry a mean of
 * round-off size, which the Newton systems of very long steps (condition
 * ~1e15) would amplify into a mass drift.  Resetting the mean to its exact
 * value removes that; it changes each value by round-off only. */
void sl_film_set_mean(double *v, long n, double target);
static inline double sl_film_mean(const double *v, long n)
{
  double s = 0.0;
  for (long i = 0; i < n; i++) s += v[i];
  return s / (double)n;
}

/* dDelta = M^-1 f(Delta).  Returns 0; 1 (recoverable: a thickness <= 0, a
 * non-finite value, or a drag solve that did not converge) so that CVODE
 * cuts its step. */
int sl_film_rhs(sl_film *F, const double *Delta, double *dDelta);

/* The time (s) of the states of the following sl_film_rhs and sl_film_faces
 * calls, or NAN if not known (the default).  Only the nonlinear wall
 * shear's warm starts use it (sl_elastic_shear_set_time); every result
 * stays converged to its tolerance. */
void sl_film_set_time(sl_film *F, double t);

/* Pressure at cell centres (Pa). */
void sl_film_pressure(sl_film *F, const double *Delta, double *p);

/* p = -gamma D2 v, the 3-point Laplacian with mirror ends (the rigid
 * pressure, and the local part of the elastic one). */
void sl_film_pressure_stencil(const sl_film *F, const double *v, double *p);

/* out = D [ mob G pv + (dmob/dH_l v_l + dmob/dH_r v_r) Gp - (v_f usdot) ],
 * the linearised flux divergence for a perturbation v with pressure pv,
 * from the face coefficients of the last sl_film_faces(); usdot NULL leaves
 * the drag term out.  Shared by J v and the preconditioner's local Jacobian. */
void sl_film_flux_divergence(const sl_film *F, const double *v, const double *pv,
                             const double *usdot, double *out);

/* The face coefficients at state Delta: the pressure gradient at the faces
 * (one pressure evaluation); the mobility and its derivatives are formed from
 * Delta itself where they are used, so Delta is borrowed: it must stay as it
 * is until the last sl_film_flux_divergence or sl_film_jtimes at this state. */
void sl_film_faces(sl_film *F, const double *Delta);

/* Set up the approximate Jacobian-vector product at (Delta, dDelta = rhs):
 * sl_film_faces plus, for the nonlinear drag, u_s rates at the faces (and,
 * with the nonlinear wall shear and a drag, the pressure-rate gradient and
 * dDelta/dt at the faces). */
void sl_film_jtsetup(sl_film *F, const double *Delta, const double *dDelta);
/* (Delta borrowed as by sl_film_faces: unchanged until the last J v at it.) */

/* Jv = M^-1 [ J_f v - D (v_f dot(u_s)_f) ], the Jacobian of M^-1 f at the
 * jtsetup state: the local part exactly, the mass operator M solved to a
 * relative change of 1e-2 (its fixed point contracts by |dH|/h0 (m0-1)/m0,
 * 0.6 % on the paper's layer, ~30 % on a 20 nm layer, so the product is
 * accurate to 1e-4 and 1e-2 * 0.3 respectively; one pass on a stiff layer,
 * a few on a thin one).  With linear drag M = M0 is exact in one pass.
 * Much cheaper than a difference quotient through the tight RHS solve.
 * With the nonlinear wall shear (docs/model.md §13) it is the exact
 * directional derivative instead: the linearised implicit pressure and the
 * GMRES mass solve, both to 1e-6 (looser makes J v nonlinear in v).
 * With the full curvature (docs/model.md §15) likewise exact: the tangent
 * of the implicit surface and the drag's rate system, both by GMRES to
 * 1e-10.
 * Returns 0, or 1 if an inner solve did not converge.  Needs
 * sl_film_jtsetup first. */
int sl_film_jtimes(sl_film *F, const double *v, double *Jv);

/* Output fields at cell centres: absolute surface height h, delta, u_s (m),
 * pressure p (Pa), and the thickness h0 + Delta (m).  Any may be NULL. */
void sl_film_fields(sl_film *F, const double *Delta, double *h, double *delta, double *us,
                    double *p, double *thick);

#endif
