/*
 * film_internal.h - the fields of sl_film (sl_film.h), for film.c and the
 * preconditioner (precond.c) in this folder, and for the tests that inspect
 * a film's scratch; nothing else includes it.
 */
#ifndef SL_FILM_INTERNAL_H
#define SL_FILM_INTERNAL_H

#include "sl_film.h"

struct sl_film {
  const sl_params *p; /* borrowed */
  const sl_grid *g;   /* borrowed */
  sl_elastic *E;      /* owned; NULL on a rigid substrate */
  long n;
  double h0, dx;
  double mob0; /* h0^3/(3 eta), m^3/(Pa s) */
  int nonlinear_mob;
  double ieta, i2eta, i3eta; /* 1/eta, 1/(2 eta), 1/(3 eta): J v's face coefficients */
  int order;                 /* 2 or 4 ([grid] order, sl_stencil.h) */
  sl_drag drag;              /* SL_DRAG_OFF on a rigid substrate */
  sl_wall_shear shear;       /* SL_WALL_SHEAR_OFF on a rigid substrate */
  double *pc;                /* n: pressure, Pa (last RHS or sl_film_faces); scratch after them
                        * (jtimes, the preconditioner's probe) */
  double *f;                 /* n: f(Delta) of the last RHS (wall shear, full curvature only) */
  double *dH;                /* n+1: face thickness excess over h0 (nonlinear drag) of the RHS
                        * state; scratch after it (the preconditioner's probe) */
  /* Face coefficients at the state of the last sl_film_faces() call: the
   * state itself, borrowed (fs: it must stay as it was until the last
   * sl_film_flux_divergence or J v that uses it; CVODE keeps its y so
   * through a linear solve, the preconditioner its y0 through a setup), from
   * which the face mobility and its derivatives are formed per face when
   * they are used (sl_film_face_mob: one array fewer each than keeping them),
   * the pressure gradient at the faces (n+1, faces 1..n-1 used) and (nonlinear
   * drag) the rate of u_s implied by the last jtsetup's dDelta/dt. */
  const double *fs;
  double *gp, *usdot;
  double *dHj;        /* n+1: face thickness excess at the jtsetup state (nonlinear wall shear
                       * or full curvature only; otherwise J v forms it in dH from fs) */
  double *gpr;        /* n+1: screened pressure gradient of the last RHS state (nonlinear shear) */
  double *gpdj, *yfj; /* n+1: pressure-rate gradient and dDelta/dt at the faces, jtsetup
                       * state (nonlinear shear with drag) */
  double *xs;         /* n+1: scratch for jtimes */
  double *gps, *gpv;  /* n+1: screened pressure gradient of the faces state, and of
                       * jtimes' linearised pressure (nonlinear shear) */
  double *pv;         /* n: scratch for jtimes; the same array as pc (no caller reads
                       * pc after the RHS or faces call that wrote it, other than
                       * that call itself) */
  long inner_iters;   /* accumulated fixed-point iterations of the drag solve */
  long inner_fails;   /* drag solves that did not converge */
  long recoverable;   /* RHS calls refused (thickness <= 0, NaN) */
  /* Nonlinear shear with a drag (NULL otherwise): the state and the result
   * of the last successful RHS, n each (shear_ok: they are set), so that
   * jtsetup at that state takes the u_s rate from its mass solve. */
  double *shD, *shY;
  int shear_ok;
  /* [model] curvature = full (docs/model.md §15; NULL otherwise): face
   * slopes G w of the last pressure (cs) and of the jtsetup state (csj),
   * n + 1 each; the surface w, the jtsetup state's surface rate z and
   * scratch, n each. */
  int curv;
  double *cs, *csj, *cw, *czj, *cg, *cwv;
};

/* The face mobility mob (m^3/(Pa s)) at face j (1..N-1) of the state of the last
 * sl_film_faces and its derivatives: order 4, *dml = dmob/dH_f and *guard as
 * face_thickness4 in film.c sets it (*dmr 0); order 2, *dml and *dmr with
 * respect to the left and right cell's thickness (*guard 0).  Formed by
 * multiplications with 1/(3 eta), 1/eta, 1/(2 eta): within 1 ulp of the
 * right-hand side's H_f^3/(3 eta). */
double sl_film_face_mob(const sl_film *F, long j, double *dml, double *dmr, signed char *guard);

#endif
