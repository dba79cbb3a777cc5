/*
 * sl_precond.h - the preconditioner for CVODE's Newton-Krylov iteration.
 *
 * CVODE needs approximate solves with I - g J, J = d(M^-1 f)/dDelta.  With
 * J_f = -gamma D mob G D2 (I + A)^-1 + J_mob (A: the elastic filter, diagonal
 * in cosine space; J_mob: the mobility's own derivative, tridiagonal) and
 * M ~ M0 (diagonal in cosine space, commuting with A),
 *   (I - g J)^-1 ~ (I + A) K^-1 M0,   K = M0 (I + A) + g gamma Q - g J_mob,
 * Q = D mob G D2 pentadiagonal (order 4: the 4-point G of the 5-point
 * Laplacian, half bandwidth 4, sl_stencil.h; sigma_m^4 below is then the
 * square of its Laplacian symbol).  With s_m = gamma mob_ref sigma_m^4 (a frozen
 * mobility mob_ref, the mean face mobility), b_m = m0_m (1 + a_m) - 1 and
 * k_m = 1 + b_m + g s_m the cosine symbol of K for that mobility,
 *   K^-1 ~ K~^-1 + diag_cos(1/k_m - 1/k~_m)
 * with the sparse
 *   K~ = I + B~ + g J_loc,   J_loc = gamma Q - J_mob      (KLU)
 * and k~_m = 1 + b~_m + g s_m its symbol for the frozen mobility.  B~ is the
 * real-space matrix of M0 (I + A) - I with its kernel cut to the half
 * bandwidth `band`; it stays exactly diagonal in cosine space, with the
 * known symbol b~_m.  K~ carries the variable mobility and its derivative
 * (the stiff, local part); the cosine-space term undoes the cut for the
 * frozen mobility.  So:
 * - for the linearised equation (constant mobility) P is exact, any band;
 * - at m = 0 the correction restores 1^T P^-1 = 1^T: mass is conserved;
 * - P costs one KLU solve and 4 transforms (3 without drag).
 * M0 is kept outside K~ (applied in cosine space) rather than folded into
 * the correction: on thin layers M0 reaches 1 + 3 h0/(2 s0) at fine scales,
 * and a frozen-mobility treatment of it lost the variable mobility there
 * (20 nm layer, 4096 cells: 9.7 Krylov per Newton, 2.5e5 failures).
 * The cut drops the kernel's negative tail (~ -1/k^2), so b~ >= b at long
 * waves and the correction is positive there; where the cut symbol dips
 * below 0 (thin layers) B~ is shifted by a multiple of I to keep b~ >= 0,
 * which keeps K~ away from singular and stays exactly cosine-diagonal.  K~ is factored by KLU
 * (klu_*, 4-byte indices): analysed once in natural order (a band needs no other),
 * refactored at every setup, assembled each time into scratch that is only read during
 * the factorisation (sl_precond_create's work).  On a rigid substrate A = 0, M0 = I, no
 * correction, and the solve is one KLU solve.  With [model] wall_shear the
 * elastic symbols (a, m0) are the linear-shear ones, so P stays exact for the
 * linearised equation (docs/model.md §13).
 */
#ifndef SL_PRECOND_H
#define SL_PRECOND_H

#include "sl_film.h"

typedef struct sl_precond sl_precond;

/* The band a run of p uses: [solver] prec_band, or for prec_band = auto
 * (SL_INT_AUTO) the rule of docs/model.md §10: 4, but on a layer thinner
 * than the film (s0 < h0) the power of two nearest 2 s0/dx (the cells of
 * the kernel's structure, |x| <= 2 s0, which a band of 4 cuts through), if
 * that is at least 4 and at most SL_PRECOND_AUTO_MAX.  Wider, the band's
 * KLU solves cost more than the Krylov iterations they save (measured: 64
 * on 65536 cells took 3.3x the CPU of 4), so it stays 4.  On the thicker
 * layers of the shipped decks the band of 4 does as well as a wider one. */
#define SL_PRECOND_AUTO_MAX 32
/* (inline: the deck's echo uses it without the preconditioner's objects) */
static inline int sl_precond_band(const sl_params *p)
{
  if (p->prec_band != SL_INT_AUTO) return p->prec_band;
  double s0 = p->s0, dx = (p->xmax - p->xmin) / (double)p->cells;
  if (p->substrate == SL_SUBSTRATE_RIGID || !(s0 > 0) || !(s0 < sl_params_h0(p)) || !(dx > 0))
    return 4;
  /* the kernel's structure spans |x| <= 2 s0: w cells; the power of two
   * nearest w (in ratio), or 4 where that would be wider than the cap */
  double w = 2.0 * s0 / dx;
  int band = 4;
  while (band < w / M_SQRT2 && band <= SL_PRECOND_AUTO_MAX) band *= 2;
  return band <= SL_PRECOND_AUTO_MAX ? band : 4;
}

/* Doubles of scratch the preconditioner of film F with this band uses
 * inside sl_precond_create and sl_precond_setup only (K~'s values and
 * pattern for KLU, the probe vectors of J_loc). */
size_t sl_precond_work_size(const sl_film *F, int band);

/* band: half bandwidth of B~ (0: only its diagonal).  work: NULL (the
 * preconditioner allocates its own), or at least sl_precond_work_size(F,
 * band) doubles, borrowed: create and every setup overwrite it and need
 * nothing of it afterwards, so its owner may use it in between (the driver
 * keeps its output fields there). */
int sl_precond_create(sl_precond **P, sl_film *F, int band, double *work);
void sl_precond_destroy(sl_precond **P);

/* A setup offered the old Jacobian (jok) probes it at the current state
 * instead when the film thickness has changed by more than this factor in
 * some cell since the old one's state (docs/model.md §10). */
#define SL_PRECOND_REFRESH 1.5

/* Build and factor K~ at state Delta for CVODE's gamma g.  jok != 0 reuses
 * the saved local Jacobian (only g changed) unless the state has moved by
 * more than SL_PRECOND_REFRESH; *jcur tells whether it was recomputed.
 * Returns 0, 1 (recoverable: singular factorisation) or < 0. */
int sl_precond_setup(sl_precond *P, const double *Delta, double g, int jok, int *jcur);

/* z = (I + A) [K~^-1 + diag_cos(1/k - 1/k~)] M0 r, its mean reset to that
 * of r (exact in exact arithmetic).  r and z may alias.  Returns 0 or 1. */
int sl_precond_solve(sl_precond *P, const double *r, double *z);

/* Statistics: factorisations (full / refactor) and the last rcond estimate. */
long sl_precond_factorizations(const sl_precond *P);

#endif
