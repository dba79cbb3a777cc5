/*
 * elastic_internal.h - the fields of sl_elastic (sl_elastic.h) and the
 * transforms its two source files share: elastic.c (the symbols, the
 * pressure, the drag, the preconditioner) and elastic_shear.c (the nonlinear
 * wall shear).  Nothing outside src/model/elastic*.c includes it.
 */
#ifndef SL_ELASTIC_INTERNAL_H
#define SL_ELASTIC_INTERNAL_H

#include <fftw3.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include "sl_elastic.h"

/* The nonlinear wall shear's warm starts: the history's depth (entries at
 * distinct times; the extrapolation is a polynomial of degree
 * SHEAR_HIST - 1 in t, elastic_shear.c). */
#define SHEAR_HIST 3

struct sl_elastic {
  long n;
  double dx, h0, mu;
  int shear;    /* p->wall_shear (the symbols below use the linear-shear pair unless off) */
  int screen;   /* p->shear_screening: the form of x(sigma h0) */
  double *a;    /* a_m */
  double *to_p; /* Delta coefficient (raw REDFT10) -> p coefficient, with 1/(2N) */
  double *fus;  /* sigf_m times u_s's sine coefficient per normalised Delta coefficient (the
                  * header's i k_s~/mu ... factor, formed per mode by the fields, not kept):
                  * Delta -> the cosine coefficient of D u_s at the faces */
  int order;    /* [grid] order (sl_stencil.h) */
  double *sigf; /* sigma_m (order 2) or lambda_m (order 4): D of the face u_s (see create);
                  * NULL at order 4 without the nonlinear wall shear or the full curvature */
  double L, gam, s0, nu; /* xmax - xmin, gamma, the layer's thickness and Poisson ratio */
  sl_kernel kernel;      /* create's pair: the fields form u_s's symbol from it */
  double *warm;          /* n: the drag correction fh - yh of the last warm mass solve */
  int warm_ok;           /* warm holds one */
  double *w0, *w1,
      *w2;    /* work, n + 1 each (w1, w2: also the mass and preconditioner solves' coefficients) */
  double *fv; /* Makhoul: reordered real data */
  double *tw; /* Makhoul's twiddles 2 cos and 2 sin of k theta, theta = pi/(2N), k = 0..N/2,
                     * from 6 twb values: 2 cos, 2 sin of a twb theta, then cos, sin of b theta
                     * (k = a twb + b, b < twb; angle addition: sl_elastic_twiddle), then
                     * one block's 2 cos, 2 sin (the transforms' scratch) */
  long twb;
  fftw_complex *fV; /* n/2 + 1; overlays fv (n + 2 reals) from FFT_INPLACE_MIN points */
  fftw_plan r2c, c2r;
  /* Nonlinear wall shear only (NULL otherwise), n + 1 each: the shear-free
   * i k_s~ and T~ at lambda_m, rr_m = gamma sigma_m i k_s~/(mu (1 + a_m)),
   * the last solve's pressure coefficients P and traction divergence c, and
   * scratch; kf = k_eff/mu and ikf = i k_s,eff/mu. */
  double *iks0, *tt, *rr, *pc, *cc, *p0, *xr, *xq, *kf, *ikf;
  double *phi; /* the screening x(sigma h0)/(sigma h0) of the traction (sl_green_shear_amplitude) */
  /* The mass solve's GMRES: SUNDIALS' SPGMR on serial vectors over kb (the
   * right-hand side) and kz (the solution), 2N each; sm is the operator of
   * the current solve, which SPGMR's callbacks read. */
  double *kb, *kz;
  /* Warm starts of the state's solves in the right-hand side
   * (sl_elastic_shear_pressure_warm, sl_elastic_shear_mass_solve_warm):
   * pwarm (n) the start's correction to P = to_p C(Delta), then the
   * converged one; kwarm (2N) the linear-shear guess of (Y, q), then the
   * converged correction to it (both copied into the history below); kq
   * (n) that solve's q, from which sl_elastic_shear_us_rate_from_mass forms
   * the u_s rate. */
  double *pwarm, *kwarm, *kq;
  double *ikc; /* n: i k_s~/(mu sigf), the mass operator's c -> q coupling (0 at m = 0) */
  /* The warm starts' history (sl_elastic_shear_set_time): the last
   * converged corrections of the pressure (ph) and of the mass solve (kh)
   * at up to SHEAR_HIST distinct times, newest first; a call at a new time
   * starts from their extrapolation to it (shear_hist_guess). */
  struct shear_hist {
    int len, cnt; /* values per entry; entries held */
    double t[SHEAR_HIST], *c[SHEAR_HIST];
  } ph, kh;
  double t_now; /* the time of the next warm solves' state; NAN: not known */
  SUNContext sunctx;
  SUNLinearSolver ls;
  N_Vector vb, vz;
  const struct shear_mass *sm;
  /* [model] curvature = full only (NULL otherwise; elastic_curv.c,
   * docs/model.md §15): the compliances kmu = k_eff/mu and ikmu =
   * i k_s,eff/mu per mode (n + 1 each), work arrays, SPGMR of size N over
   * cb (right-hand side) and cz (solution), and the operator of the current
   * solve, which SPGMR's callbacks read. */
  double gamma;
  double *kmu, *ikmu, *cq, *cQ, *cr, *cu, *cdw, *cb, *cz, *cwl;
  double *cwarm; /* n: w - (I + A)^-1 Delta of the last converged warm solve */
  int cwarm_ok;  /* cwarm holds one */
  SUNLinearSolver cls;
  N_Vector cvb, cvz;
  const struct curv_op *cop;
};

/* The M0 symbol m0_m = 1 + h0 fus_m, formed per mode (8 B/cell less than a
 * stored array; fus_0 = 0, so m0_0 = 1).  m0_of takes h0 and fus as the
 * hot loops hold them (locals, restrict); elastic_m0 reads them from e. */
static inline double m0_of(double h0, const double *fus, long m) { return 1.0 + h0 * fus[m]; }
static inline double elastic_m0(const sl_elastic *e, long m) { return m0_of(e->h0, e->fus, m); }

/* The nonlinear wall shear's GMRES: Krylov dimension, and the relative
 * residual below which stagnation is accepted (elastic_shear.c). */
#define SHEAR_KRYLOV 30
#define SHEAR_FLOOR 1e-6

/* out = REDFT01(in) (elastic.c has the conventions); in may equal out. */
void sl_elastic_dct3(sl_elastic *e, const double *in, double *out);
/* out = RODFT01(in) through the DCT-III (elastic.c); in is reversed in place. */
void sl_elastic_dst3(sl_elastic *e, double *in, double *out);
/* w1 <- the cosine coefficients of cell data x; y <- the cell data of w1. */
void sl_elastic_forward(sl_elastic *e, const double *x);
void sl_elastic_backward(sl_elastic *e, double *y);
/* Face values u (faces 0..n, u_0 = u_n = 0) of the face sine series whose
 * face differences have the cosine coefficients w1. */
void sl_elastic_faces_from_w1(sl_elastic *e, double *u);
/* SPGMR and its vectors for the nonlinear wall shear (elastic_shear.c):
 * SL_OK or SL_ERR_LIB; sl_elastic_destroy frees what it made. */
int sl_elastic_shear_krylov_create(sl_elastic *e);
/* Restarted GMRES by cycles of the solver ls (one restart cycle per
 * SUNLinSolSolve; ls left preconditioned, its operator set) for A z = b on
 * vz (initial guess in z, nz values) and vb, bnorm = |P^-1 b|, with the
 * stagnation rule of elastic_shear.c.  Returns the iterations or -1. */
int sl_elastic_gmres_cycles(SUNLinearSolver ls, N_Vector vz, N_Vector vb, double *z, size_t nz,
                            double bnorm, double tol, int maxit);
/* The full curvature's symbols, arrays and SPGMR (elastic_curv.c): SL_OK,
 * SL_ERR_NOMEM or SL_ERR_LIB; sl_elastic_destroy frees what it made. */
int sl_elastic_curv_create(sl_elastic *e, double gamma);
void sl_elastic_curv_free(sl_elastic *e);

#endif
