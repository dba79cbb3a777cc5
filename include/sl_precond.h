/*
 * sl_precond.h - the preconditioner for CVODE's Newton-Krylov iteration.
 *
 * CVODE needs approximate solves with I - g J, J = d(M^-1 f)/dDelta.  With
 * J_f = -gamma D mob G D2 (I + A)^-1 + J_mob (A: the elastic filter, diagonal
 * in cosine space; J_mob: the mobility's own derivative, tridiagonal) and
 * M ~ M0 (diagonal in cosine space, commuting with A),
 *   (I - g J)^-1 ~ (I + A) K^-1 M0,   K = M0 (I + A) + g gamma Q - g J_mob,
 * Q = D mob G D2 pentadiagonal.  K is approximated in two parts:
 *   K~ = I + B~ + g J_loc,   J_loc = gamma Q - J_mob   (sparse, KLU)
 * where B~ is the real-space matrix of M0 (I + A) - I with its kernel cut to
 * the half bandwidth `band`.  B~ stays exactly diagonal in cosine space,
 * with a known symbol b~_m, so the truncation error is undone in cosine
 * space for a frozen mobility mob_ref (the mean face mobility):
 *   K^-1 ~ K~^-1 + diag_cos( 1/(1 + b_m + g s_m) - 1/(1 + b~_m + g s_m) ),
 *   s_m = gamma mob_ref sigma_m^4,  b_m = m0_m (1 + a_m) - 1.
 * For the linearised equation (constant mobility) the whole preconditioner
 * is then exact for any band; the band only serves the variable mobility.
 * At m = 0 the correction restores 1^T P^-1 = 1^T, so mass is conserved.
 * The correction rides on the transforms the frame needs anyway
 * (sl_elastic_prec_apply).  K~ is factored by KLU (klu_l_*): analysed once,
 * refactored at every setup with the fixed band pattern.  On a rigid
 * substrate A = 0, M0 = I, no correction, and the solve is one KLU solve.
 */
#ifndef SL_PRECOND_H
#define SL_PRECOND_H

#include "sl_film.h"

typedef struct sl_precond sl_precond;

/* band: half bandwidth of B~ (0 leaves the elastic part out of K~). */
int sl_precond_create(sl_precond **P, sl_film *F, int band);
void sl_precond_destroy(sl_precond **P);

/* Build and factor K~ at state Delta for CVODE's gamma g.  jok != 0 reuses
 * the saved local Jacobian (only g changed); *jcur tells whether it was
 * recomputed.  Returns 0, 1 (recoverable: singular factorisation) or < 0. */
int sl_precond_setup(sl_precond *P, const double *Delta, double g, int jok, int *jcur);

/* z = (I + A) K~^-1 M0 r.  r and z may alias.  Returns 0 or 1. */
int sl_precond_solve(sl_precond *P, const double *r, double *z);

/* Statistics: factorisations (full / refactor) and the last rcond estimate. */
long sl_precond_factorizations(const sl_precond *P);

#endif
