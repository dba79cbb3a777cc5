/*
 * elastic_curv.c - the full curvature on the elastic layer (sl_elastic.h,
 * docs/model.md §15): the surface w = h - h0 of a thickness excess Delta
 * solves
 *
 *   R(w) = w + K F(w) - Delta = 0,     F(w) = -gamma D phi(G w)  (sl_curvature.h)
 *
 * with K the normal compliance (symbol kmu = k_eff/mu), by Newton's method
 * (halving a step that does not lower the residual's norm);
 * each step's linear system T dw = -R, T = I + K F'(w), by restarted GMRES
 * (SUNDIALS' SPGMR through sl_elastic_gmres_cycles) left-preconditioned by
 * the small-slope T, (I + A)^-1, which is diagonal in cosine space.  The drag's
 * rate system B z = f, B = I + (K + D diag(h0 + dH) S) F'(w), is solved the
 * same way, preconditioned by its small-slope, linear-drag symbol
 * m0 (1 + a).  The transforms and symbols are elastic.c's.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include "elastic_internal.h"
#include "sl_curvature.h"
#include "sl_error.h"
#include "sl_nvector.h"

#define CURV_KRYLOV 30
/* at most this many halvings of Newton steps per surface solve */
#define CURV_HALVINGS 40

/* The operator of the current GMRES solve: T (mass = 0) or B (mass = 1)
 * at the surface of the face slopes slope; dH: B's thickness excess at the
 * faces, or NULL (linear drag). */
typedef struct curv_op {
  int mass;
  const double *slope, *dH;
} curv_op;

static double norm2(const double *a, long n)
{
  double s = 0.0;
  for (long i = 0; i < n; i++) s += a[i] * a[i];
  return sqrt(s);
}

/* out <- K q + (with_s ? D diag(h0 + dH) S q : 0) for a cell pressure field
 * q (dH NULL: h0 alone); out may equal q.  cQ keeps the normalised cosine
 * coefficients of q.  2 transforms, 3 with dH. */
static void k_ds_apply(sl_elastic *e, const double *q, int with_s, const double *dH, double *out)
{
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n), *Q = e->cQ;
  sl_elastic_forward(e, q);
  for (long m = 0; m < n; m++) {
    Q[m] = e->w1[m] * inv2n;
    e->w1[m] = (e->kmu[m] + (with_s ? e->h0 * e->sigf[m] * e->ikmu[m] : 0.0)) * Q[m];
  }
  sl_elastic_backward(e, out);
  if (with_s && dH) { /* D(dH u), u the face values of S q */
    double *u = e->cu, idx = 1.0 / e->dx;
    e->w1[0] = 0.0;
    for (long m = 1; m < n; m++) e->w1[m] = e->sigf[m] * e->ikmu[m] * Q[m];
    sl_elastic_faces_from_w1(e, u);
    for (long i = 0; i < n; i++) out[i] += (dH[i + 1] * u[i + 1] - dH[i] * u[i]) * idx;
  }
}

/* out <- A z for the current operator (T or B); out differs from z. */
static void curv_apply(sl_elastic *e, const curv_op *op, const double *z, double *out)
{
  long n = e->n;
  sl_curvature_dpressure(e->order, op->slope, z, n, e->dx, e->gamma, out);
  k_ds_apply(e, out, op->mass, op->dH, out);
  for (long i = 0; i < n; i++) out[i] += z[i];
}

/* z <- P^-1 r: the small-slope operator's inverse, 1/(1 + a) (T) or
 * 1/(m0 (1 + a)) (B) per mode; in place allowed. */
static void curv_prec(sl_elastic *e, int mass, const double *r, double *z)
{
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n);
  sl_elastic_forward(e, r);
  for (long m = 0; m < n; m++)
    e->w1[m] *= inv2n / ((mass ? elastic_m0(e, m) : 1.0) * (1.0 + e->a[m]));
  sl_elastic_backward(e, z);
}

static int curv_atimes(void *data, N_Vector v, N_Vector z)
{
  sl_elastic *e = data;
  curv_apply(e, e->cop, N_VGetArrayPointer(v), N_VGetArrayPointer(z));
  return 0;
}

static int curv_psolve(void *data, N_Vector r, N_Vector z, realtype tol, int lr)
{
  (void)tol;
  (void)lr;
  sl_elastic *e = data;
  curv_prec(e, e->cop->mass, N_VGetArrayPointer(r), N_VGetArrayPointer(z));
  return 0;
}

int sl_elastic_curv_create(sl_elastic *e, double gamma)
{
  long n = e->n;
  e->gamma = gamma;
  double **arrs[] = {&e->kmu, &e->ikmu, &e->cq, &e->cQ,  &e->cr,   &e->cu,
                     &e->cdw, &e->cb,   &e->cz, &e->cwl, &e->cwarm};
  for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++)
    if (!(*arrs[k] = calloc((size_t)n + 1, sizeof(double)))) return SL_ERR_NOMEM;
  if (!e->sunctx && SUNContext_Create(NULL, &e->sunctx) < 0) return SL_ERR_LIB;
  e->cvb = N_VMake_Serial((sunindextype)n, e->cb, e->sunctx);
  e->cvz = N_VMake_Serial((sunindextype)n, e->cz, e->sunctx);
  if (!e->cvb || !e->cvz) return SL_ERR_LIB;
  sl_nvector_optimize(e->cvb);
  sl_nvector_optimize(e->cvz);
  e->cls = SUNLinSol_SPGMR(e->cvz, SUN_PREC_LEFT, CURV_KRYLOV, e->sunctx);
  if (!e->cls || SUNLinSol_SPGMRSetGSType(e->cls, SUN_MODIFIED_GS) != 0 ||
      SUNLinSol_SPGMRSetMaxRestarts(e->cls, 0) != 0 ||
      SUNLinSolSetATimes(e->cls, e, curv_atimes) != 0 ||
      SUNLinSolSetPreconditioner(e->cls, e, NULL, curv_psolve) != 0 ||
      SUNLinSolInitialize(e->cls) != 0)
    return SL_ERR_LIB;
  return SL_OK;
}

void sl_elastic_curv_free(sl_elastic *e)
{
  if (e->cls) SUNLinSolFree(e->cls);
  if (e->cvb) N_VDestroy(e->cvb);
  if (e->cvz) N_VDestroy(e->cvz);
  double *arrs[] = {e->kmu, e->ikmu, e->cq, e->cQ,  e->cr,   e->cu,
                    e->cdw, e->cb,   e->cz, e->cwl, e->cwarm};
  for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) free(arrs[k]);
}

/* x <- A^-1 b for the operator op by GMRES from the first guess P^-1 b, to
 * the relative preconditioned residual tol; b and x may alias.  Returns the
 * iterations (>= 1) or -1. */
static int curv_solve(sl_elastic *e, const curv_op *op, const double *b, double *x, double tol,
                      int maxit)
{
  long n = e->n;
  e->cop = op;
  memcpy(e->cb, b, (size_t)n * sizeof(double));
  curv_prec(e, op->mass, e->cb, e->cz);
  int it = sl_elastic_gmres_cycles(e->cls, e->cvz, e->cvb, e->cz, (size_t)n, norm2(e->cz, n), tol,
                                   maxit);
  if (it < 0) return -1;
  memcpy(x, e->cz, (size_t)n * sizeof(double));
  return it > 0 ? it : 1;
}

int sl_elastic_curv_surface(sl_elastic *e, const double *Delta, double *w, double *slope, double *p,
                            double tol, int maxit, int warm)
{
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n), *r = e->cr, *dw = e->cdw, *wl = e->cwl;
  sl_elastic_forward(e, Delta); /* the small-slope surface (I + A)^-1 Delta */
  for (long m = 0; m < n; m++) e->w1[m] *= inv2n / (1.0 + e->a[m]);
  sl_elastic_backward(e, wl);
  int from_warm = warm && e->cwarm_ok;
  for (long i = 0; i < n; i++) w[i] = wl[i] + (from_warm ? e->cwarm[i] : 0.0);
  if (warm) e->cwarm_ok = 0;
  curv_op op = {0, slope, NULL};
  int total = 0, halvings = 0;
  double step = 1.0;       /* the last Newton step's relative size */
  double rlast = INFINITY; /* the residual norm where that step started */
  double lam = 1.0;        /* the share of that step taken */
  for (int k = 0; k < maxit; k++) {
    sl_curvature_slopes(e->order, w, n, e->dx, slope);
    sl_curvature_pressure(slope, n, e->dx, e->gamma, p);
    k_ds_apply(e, p, 0, NULL, r);
    for (long i = 0; i < n; i++) r[i] = Delta[i] - w[i] - r[i];
    double wn = norm2(w, n), rn = norm2(r, n);
    if (rn == 0.0 || (k > 0 && step <= tol)) {
      if (warm) { /* the nonlinear correction, the next warm start's */
        for (long i = 0; i < n; i++) e->cwarm[i] = w[i] - wl[i];
        e->cwarm_ok = 1;
      }
      return total > 0 ? total : 1;
    }
    /* A step that made the residual larger went too far: on a grid-scale
     * cliff phi'(s) ~ s^-3 is tiny and the linearisation holds only for a
     * fraction of the step (docs/model.md §15, the sharp step).  Take half of
     * it, from the same start, until the residual decreases; steps that
     * decrease it, the rule everywhere else, are taken whole. */
    if (!(rn < rlast) && halvings < CURV_HALVINGS) {
      lam *= 0.5;
      for (long i = 0; i < n; i++) w[i] -= lam * dw[i];
      step *= 0.5;
      halvings++;
      continue;
    }
    /* the inexact Newton step: GMRES to a tolerance that shrinks with the steps */
    int it = curv_solve(e, &op, r, dw, fmax(0.1 * tol, fmin(1e-2, step * step)), 200);
    if (it < 0) return -1;
    total += it;
    for (long i = 0; i < n; i++) w[i] += dw[i];
    rlast = rn;
    lam = 1.0;
    step = wn > 0.0 ? norm2(dw, n) / wn : 0.0;
    if (!isfinite(step)) return -1;
  }
  return -1;
}

int sl_elastic_curv_tangent(sl_elastic *e, const double *slope, const double *v, double *x,
                            double tol, int maxit)
{
  curv_op op = {0, slope, NULL};
  return curv_solve(e, &op, v, x, tol, maxit);
}

int sl_elastic_curv_rate(sl_elastic *e, const double *slope, const double *dH, const double *f,
                         const double *g, double *y, double *z, double tol, int maxit)
{
  long n = e->n;
  double *b = e->cr, *q = e->cdw;
  memcpy(b, f, (size_t)n * sizeof(double));
  if (g) { /* b = f - (K + D H_f S) g */
    k_ds_apply(e, g, 1, dH, q);
    for (long i = 0; i < n; i++) b[i] -= q[i];
  }
  curv_op op = {1, slope, dH};
  double *zz = z ? z : e->cq;
  int it = curv_solve(e, &op, b, zz, tol, maxit);
  if (it < 0) return -1;
  /* y = z + K (F'(w) z + g) */
  sl_curvature_dpressure(e->order, slope, zz, n, e->dx, e->gamma, q);
  if (g)
    for (long i = 0; i < n; i++) q[i] += g[i];
  k_ds_apply(e, q, 0, NULL, q);
  for (long i = 0; i < n; i++) y[i] = zz[i] + q[i];
  return it;
}

void sl_elastic_curv_us(sl_elastic *e, const double *p, double *us, double *us_f)
{
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n), *Q = e->cQ;
  sl_elastic_forward(e, p);
  for (long m = 0; m < n; m++) Q[m] = e->w1[m] * inv2n;
  if (us) {
    for (long m = 1; m < n; m++) e->w1[m - 1] = e->ikmu[m] * Q[m];
    e->w1[n - 1] = 0.0; /* no m = N mode in a DCT-II of size N */
    sl_elastic_dst3(e, e->w1, us);
  }
  if (us_f) {
    e->w1[0] = 0.0;
    for (long m = 1; m < n; m++) e->w1[m] = e->sigf[m] * e->ikmu[m] * Q[m];
    sl_elastic_faces_from_w1(e, us_f);
  }
}

void sl_elastic_curv_thickness(sl_elastic *e, const double *w, double *Delta)
{
  long n = e->n;
  double *s = e->cu, *p = e->cq;
  sl_curvature_slopes(e->order, w, n, e->dx, s);
  sl_curvature_pressure(s, n, e->dx, e->gamma, p);
  k_ds_apply(e, p, 0, NULL, p);
  for (long i = 0; i < n; i++) Delta[i] = w[i] + p[i];
}
