/*
 * elastic_shear.c - the nonlinear wall shear of the elastic layer
 * (sl_elastic.h, docs/model.md §13): the implicit pressure by a fixed point,
 * the mass operator by GMRES (SUNDIALS' SPGMR), both warm-started from the
 * last state in the right-hand side, the fields and the u_s rate.
 * The transforms and the symbols are elastic.c's (elastic_internal.h).
 */
#include <math.h>
#include <string.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include "elastic_internal.h"
#include "sl_error.h"
#include "sl_nvector.h"
#include "sl_stencil.h"

/* The face gradient G v and the face value of cell data v at face j
 * (1..N-1), for the scheme's order (sl_stencil.h): the film's own. */
static inline double face_grad(const sl_elastic *e, const double *v, long j)
{
  return e->order == 4 ? sl_stencil_face_grad4(v, j, e->n, e->dx) : (v[j] - v[j - 1]) / e->dx;
}
static inline double face_value(const sl_elastic *e, const double *v, long j)
{
  return e->order == 4 ? sl_stencil_face_value4(v, j, e->n) : 0.5 * (v[j - 1] + v[j]);
}

/* v_f[1..N-1] <- face_value of v at every inner face (the ends mirrored,
 * the interior without branches); v_f[0], v_f[N] untouched. */
static void face_values(const sl_elastic *e, const double *restrict v, double *restrict vf)
{
  long n = e->n;
  if (e->order != 4 || n < 4) {
    for (long j = 1; j < n; j++) vf[j] = face_value(e, v, j);
    return;
  }
  vf[1] = sl_stencil_face_value4(v, 1, n);
  for (long j = 2; j < n - 1; j++) vf[j] = sl_stencil_face_value4_in(v, j);
  vf[n - 1] = sl_stencil_face_value4(v, n - 1, n);
}

/* ------------------------------------------------ nonlinear wall shear
 * docs/model.md §13.  With the linear-shear symbols above (a_m, to_p from
 * k_eff; fus, m0 from i k_s,eff) the part of the traction beyond
 * -h0 G p, tau1 = -(dH G p + src) at the faces, enters through the
 * cosine coefficients c_m of its face-to-cell difference D tau1 (c_m =
 * sigma_m times its sine coefficient; c_0 = 0 because tau1 vanishes at
 * both end faces), screened like the linear part by phi_m =
 * x(sigma_m h0)/(sigma_m h0) (sl_green_shear_amplitude):
 *   P       = to_p C(x) - rr c
 *   delta^  = -(k_eff P + i k_s~ c/sigma)/mu
 *   sigma U = (sigma i k_s,eff P + T~ c)/mu     (U: sine coefficients of u_s)
 * At order 4 sigma is lambda here (e->sigf: c holds cell averages of tau1',
 * c/lambda is tau1's sine coefficient as cell averages), and G p and the
 * face values are the 4-point ones (face_grad, face_value above).
 */

/* c (normalised, c[0] = 0): the cosine coefficients of D tau1,
 * tau1_j = -(dH_j (G p)_j + src_j), for the (screened) cell field p; src
 * may be NULL.  One transform. */
static void shear_div(sl_elastic *e, const double *restrict p, const double *restrict dH,
                      const double *restrict src, double *restrict c)
{
  long n = e->n;
  double idx = 1.0 / e->dx, inv2n = 1.0 / (2.0 * (double)n);
  double *restrict r = e->w2, *restrict t = e->w0; /* t: tau1 at faces 0..N */
  t[0] = t[n] = 0.0;
  if (e->order == 4 && n >= 4) { /* the mirrored ends apart, the interior without branches */
    double i12 = 1.0 / (12.0 * e->dx);
    t[1] = -dH[1] * sl_stencil_face_grad4(p, 1, n, e->dx);
    if (src) { /* the source in the same pass (each t_j's operations as without it, then - src_j) */
      t[1] -= src[1];
      for (long j = 2; j < n - 1; j++)
        t[j] = -dH[j] * (sl_stencil_face_diff4_in(p, j) * i12) - src[j];
    } else
      for (long j = 2; j < n - 1; j++) t[j] = -dH[j] * (sl_stencil_face_diff4_in(p, j) * i12);
    t[n - 1] = -dH[n - 1] * sl_stencil_face_grad4(p, n - 1, n, e->dx);
    if (src) t[n - 1] -= src[n - 1];
  } else {
    for (long j = 1; j < n; j++) t[j] = -dH[j] * face_grad(e, p, j);
    if (src)
      for (long j = 1; j < n; j++) t[j] -= src[j];
  }
  for (long i = 0; i < n; i++) r[i] = (t[i + 1] - t[i]) * idx;
  sl_elastic_forward(e, r);
  const double *restrict w1 = e->w1;
  c[0] = 0.0;
  for (long m = 1; m < n; m++) c[m] = w1[m] * inv2n;
}

/* out <- the screened cell field C^-1 diag(phi) P of normalised pressure
 * coefficients P (w0 is the scratch). */
static void screened(sl_elastic *e, const double *restrict P, double *out)
{
  double *restrict w0 = e->w0;
  const double *restrict phi = e->phi;
  for (long m = 0; m < e->n; m++) w0[m] = phi[m] * P[m];
  sl_elastic_dct3(e, w0, out);
}

/* ------------------------------------------------ the warm starts' history
 * The state's solves in the right-hand side start from the last converged
 * correction to their linear-shear guess.  CVODE's first right-hand side of
 * a step is at the predicted state, a step's length after the last one, and
 * the correction moves over a step by about a fifth of itself (measured on
 * the default deck: warm-start residual 1.5e-2 against 7e-2 cold, relative
 * to the guess).  With the states' times known (sl_elastic_shear_set_time)
 * the correction is extrapolated in t instead, through the last SHEAR_HIST
 * times (Lagrange); calls at the last time (CVODE's Newton iterates, the
 * set-ups at the same state) start from and replace the newest entry.  The
 * start only sets where the iteration begins: the result is converged to
 * the same tolerance. */

void sl_elastic_shear_set_time(sl_elastic *e, double t) { e->t_now = t; }

/* g[0..len) += the history's extrapolation to t (the newest entry when t
 * is not known, is the newest entry's time or the history has one entry). */
static void shear_hist_guess(const struct shear_hist *h, double t, double *g)
{
  int k = h->cnt;
  if (k == 0) return;
  if (isnan(t) || t == h->t[0]) k = 1;
  for (int a = 0; a < k; a++) /* distinct times only (a retried step can revisit one) */
    for (int b = 0; b < a; b++)
      if (h->t[a] == h->t[b]) k = a;
  double w[SHEAR_HIST];
  for (int a = 0; a < k; a++) {
    w[a] = 1.0;
    for (int b = 0; b < k; b++)
      if (b != a) w[a] *= (t - h->t[b]) / (h->t[a] - h->t[b]);
  }
  for (long m = 0; m < h->len; m++) {
    double s = 0.0;
    for (int a = 0; a < k; a++) s += w[a] * h->c[a][m];
    g[m] += s;
  }
}

/* Records the converged correction c at time t (NAN: unknown, replaces the
 * newest entry as a call at its time does). */
static void shear_hist_push(struct shear_hist *h, double t, const double *c)
{
  if (h->cnt > 0 && isnan(h->t[0]) && !isnan(t)) h->cnt = 0; /* no time to extrapolate from */
  if (h->cnt == 0 || (!isnan(t) && t != h->t[0])) { /* a new time: the oldest entry's buffer */
    double *last = h->c[SHEAR_HIST - 1];
    for (int a = SHEAR_HIST - 1; a > 0; a--) {
      h->c[a] = h->c[a - 1];
      h->t[a] = h->t[a - 1];
    }
    h->c[0] = last;
    h->t[0] = t;
    if (h->cnt < SHEAR_HIST) h->cnt++;
  }
  if (isnan(t)) h->cnt = 1; /* times unknown from here: no extrapolation through older ones */
  h->t[0] = t;
  memcpy(h->c[0], c, (size_t)h->len * sizeof(double));
}

/* The fixed point of sl_elastic_shear_pressure, P <- to_p C(x) - rr C(D tau1(P)),
 * leaving P in e->pc and its traction divergence in e->cc (scratch e->p0,
 * e->xq).  Returns the iterations (>= 1) or -1 if not converged (e->pc then
 * holds the last iterate).  Shared by the state's pressure and the rate's. */
static int shear_fixed_point(sl_elastic *e, const double *x, const double *dH, const double *src,
                             double tol, int maxit, const double *warm)
{
  long n = e->n;
  double *P = e->pc, *c = e->cc, *P0 = e->p0, *ps = e->xq;
  sl_elastic_forward(e, x);
  for (long m = 0; m < n; m++) {
    P0[m] = e->w1[m] * e->to_p[m];
    P[m] = warm ? P0[m] + warm[m] : P0[m];
  }
  int it, converged = 0;
  for (it = 1; it <= maxit && !converged; it++) {
    screened(e, P, ps);
    shear_div(e, ps, dH, src, c);
    double num = 0.0, den = 0.0;
    for (long m = 0; m < n; m++) {
      double y = P0[m] - e->rr[m] * c[m], d = y - P[m];
      num += d * d;
      den += y * y;
      P[m] = y;
    }
    converged = num <= tol * tol * den;
  }
  return converged ? it - 1 : -1;
}

/* g[0..N] <- the face gradient of the screened pressure of coefficients P
 * (g[0] = g[N] = 0; scratch e->xq). */
static void screened_gradient(sl_elastic *e, const double *P, double *g)
{
  long n = e->n;
  double *ps = e->xq;
  screened(e, P, ps);
  g[0] = g[n] = 0.0;
  for (long j = 1; j < n; j++) g[j] = face_grad(e, ps, j);
}

int sl_elastic_shear_pressure(sl_elastic *e, const double *x, const double *dH, const double *src,
                              double *p, double *gps, double tol, int maxit)
{
  int it = shear_fixed_point(e, x, dH, src, tol, maxit, NULL);
  sl_elastic_dct3(e, e->pc, p);
  if (gps) screened_gradient(e, e->pc, gps);
  return it;
}

int sl_elastic_shear_pressure_warm(sl_elastic *e, const double *Delta, const double *dH, double *p,
                                   double *gps, double tol, int maxit)
{
  int from_warm = e->ph.cnt > 0;
  if (from_warm) {
    memset(e->pwarm, 0, (size_t)e->n * sizeof(double));
    shear_hist_guess(&e->ph, e->t_now, e->pwarm);
  }
  int it = shear_fixed_point(e, Delta, dH, NULL, tol, maxit, from_warm ? e->pwarm : NULL);
  if (it >= 0) {
    for (long m = 0; m < e->n; m++) e->pwarm[m] = e->pc[m] - e->p0[m];
    shear_hist_push(&e->ph, e->t_now, e->pwarm);
  } else
    e->ph.cnt = 0;
  sl_elastic_dct3(e, e->pc, p);
  if (gps) screened_gradient(e, e->pc, gps);
  return it;
}

void sl_elastic_shear_fields(sl_elastic *e, const double *Delta, double *hmh0, double *delta,
                             double *us, double *us_f)
{
  long n = e->n;
  const double *P = e->pc, *c = e->cc;
  double imu = 1.0 / e->mu;
  if (delta || hmh0) {
    e->w1[0] = 0.0;
    for (long m = 1; m < n; m++)
      e->w1[m] = -(e->kf[m] * P[m] + e->iks0[m] * imu * c[m] / e->sigf[m]);
    double *d = delta ? delta : hmh0;
    sl_elastic_backward(e, d);
    if (hmh0)
      for (long i = 0; i < n; i++) hmh0[i] = Delta[i] + d[i];
  }
  if (us) {
    for (long m = 1; m < n; m++)
      e->w1[m - 1] = e->ikf[m] * P[m] + e->tt[m] * imu * c[m] / e->sigf[m];
    e->w1[n - 1] = 0.0;
    sl_elastic_dst3(e, e->w1, us);
  }
  if (us_f) {
    e->w1[0] = 0.0;
    for (long m = 1; m < n; m++) e->w1[m] = e->sigf[m] * e->ikf[m] * P[m] + e->tt[m] * imu * c[m];
    sl_elastic_faces_from_w1(e, us_f);
  }
}

/* The mass operator with the nonlinear wall shear, as a joint linear system
 * for the rate y (cosine coefficients Y) and the pressure rate
 * Pdot = to_pn q (to_pn = gamma sigma^2/(1 + a), so q is in m/s too):
 *   A1 = q - Y + (i k_s~/(mu sigma)) cd                        = 0
 *   A2 = Y + (m0 - 1) q + h0 (T~/mu) cd + C D(dHd u_s rate)    = C f
 * cd = C D tau1rate, tau1rate = -(y_f gp + dH G pdot), and the face u_s
 * rate from sigma U = (m0 - 1) q/h0 + T~ cd/mu (docs/model.md §13).  Its
 * cd = 0, dHd = 0 part P1 = q - Y, P2 = Y + (m0 - 1) q is diagonal per mode
 * and is the preconditioner. */
typedef struct shear_mass {
  sl_elastic *e;
  const double *dHd, *dH, *gp;
  const double *xsrc; /* an extra face term in tau1rate = -(... + xsrc), or NULL */
  int zero;           /* the operand is 0: only xsrc acts (no transforms of it) */
} shear_mass;

static void shear_mass_apply(const shear_mass *S, const double *z, double *out)
{
  sl_elastic *e = S->e;
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n), idx = 1.0 / e->dx, imu = 1.0 / e->mu;
  const double *restrict Y = z, *restrict q = z + n;
  double *restrict y = e->xr, *restrict pd = e->xq, *restrict src = e->p0, *restrict cd = e->cc,
                   *restrict Pd = e->pc;
  double *u = e->w0, *w1 = e->w1; /* also the callees' scratch (not restrict) */
  if (S->zero) {
    memset(y, 0, (size_t)n * sizeof(double));
    memset(pd, 0, (size_t)n * sizeof(double));
  } else {
    const double *restrict to_p = e->to_p;
    for (long m = 0; m < n; m++) Pd[m] = 2.0 * (double)n * to_p[m] * q[m];
    sl_elastic_dct3(e, Y, y);
    screened(e, Pd, pd);
  }
  face_values(e, y, src);
  const double *restrict gp = S->gp, *restrict xsrc = S->xsrc;
  if (xsrc)
    for (long j = 1; j < n; j++) src[j] = src[j] * gp[j] + xsrc[j];
  else
    for (long j = 1; j < n; j++) src[j] *= gp[j];
  shear_div(e, pd, S->dH, src, cd);
  if (S->dHd) {
    const double *restrict tt = e->tt, *restrict dHd = S->dHd;
    double h0 = e->h0;
    w1[0] = 0.0;
    for (long m = 1; m < n; m++) w1[m] = (elastic_m0(e, m) - 1.0) * q[m] / h0 + tt[m] * imu * cd[m];
    sl_elastic_faces_from_w1(e, u);
    double *restrict r = e->w2;
    for (long i = 0; i < n; i++) r[i] = (dHd[i + 1] * u[i + 1] - dHd[i] * u[i]) * idx;
    sl_elastic_forward(e, r);
  } else
    for (long m = 0; m < n; m++) w1[m] = 0.0;
  double *restrict o1 = out, *restrict o2 = out + n;
  o1[0] = Y[0] + w1[0] * inv2n; /* the mean: m0 = 1, no pressure */
  o2[0] = q[0];
  const double *restrict tt = e->tt, *restrict ikc = e->ikc;
  double h0mu = e->h0 * imu;
  for (long m = 1; m < n; m++)
    o1[m] = Y[m] + (elastic_m0(e, m) - 1.0) * q[m] + h0mu * tt[m] * cd[m] + w1[m] * inv2n;
  for (long m = 1; m < n; m++) o2[m] = q[m] - Y[m] + ikc[m] * cd[m];
}

/* z <- P^-1 r (the cd = 0, dHd = 0 part; in place allowed). */
static void shear_mass_prec(const sl_elastic *e, const double *r, double *z)
{
  long n = e->n;
  for (long m = 0; m < n; m++) { /* r and z may be one array: each m reads before it writes */
    double r1 = r[n + m], r2 = r[m];
    double m0 = elastic_m0(e, m);
    double Y = (r2 - (m0 - 1.0) * r1) / m0;
    z[m] = Y;
    z[n + m] = r1 + Y;
  }
}

static double dot(const double *a, const double *b, long n)
{
  double s = 0.0;
  for (long i = 0; i < n; i++) s += a[i] * b[i];
  return s;
}

/* SPGMR's callbacks: A z and P^-1 r on the operator of the current solve. */
static int shear_atimes(void *data, N_Vector v, N_Vector z)
{
  const sl_elastic *e = data;
  shear_mass_apply(e->sm, N_VGetArrayPointer(v), N_VGetArrayPointer(z));
  return 0;
}

static int shear_psolve(void *data, N_Vector r, N_Vector z, realtype tol, int lr)
{
  (void)tol;
  (void)lr;
  shear_mass_prec(data, N_VGetArrayPointer(r), N_VGetArrayPointer(z));
  return 0;
}

/* The inner SPGMR's dot product, summed in four interleaved partial sums:
 * a single running sum is bound by the latency of one addition per element,
 * and the Gram-Schmidt of these solves was the largest item of a profile of
 * the nonlinear wall shear.  Only these vectors (and SPGMR's clones of vz)
 * use it; CVODE's vectors keep sl_nvector's order of summation. */
static realtype dot4(N_Vector x, N_Vector y)
{
  const realtype *a = N_VGetArrayPointer(x), *b = N_VGetArrayPointer(y);
  sunindextype n = N_VGetLength(x), i = 0;
  realtype s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  for (; i + 3 < n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  for (; i < n; i++) s0 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}

static int dot4_multi(int nv, N_Vector x, N_Vector *Y, realtype *d)
{
  for (int k = 0; k < nv; k++) d[k] = dot4(x, Y[k]);
  return 0;
}

/* SPGMR(SHEAR_KRYLOV), left preconditioned, modified Gram-Schmidt, one
 * restart cycle per SUNLinSolSolve call (shear_gmres runs the cycles, so
 * that it can stop at stagnation), on vectors over kb and kz. */
int sl_elastic_shear_krylov_create(sl_elastic *e)
{
  sunindextype n2 = 2 * (sunindextype)e->n;
  if (SUNContext_Create(NULL, &e->sunctx) < 0) return SL_ERR_LIB;
  e->vb = N_VMake_Serial(n2, e->kb, e->sunctx);
  e->vz = N_VMake_Serial(n2, e->kz, e->sunctx);
  if (!e->vb || !e->vz) return SL_ERR_LIB;
  sl_nvector_optimize(e->vb);
  sl_nvector_optimize(e->vz);
  for (N_Vector *v = (N_Vector[]){e->vb, e->vz, NULL}; *v; v++) {
    (*v)->ops->nvdotprod = (*v)->ops->nvdotprodlocal = dot4;
    (*v)->ops->nvdotprodmulti = dot4_multi;
  }
  e->ls = SUNLinSol_SPGMR(e->vz, SUN_PREC_LEFT, SHEAR_KRYLOV, e->sunctx);
  if (!e->ls || SUNLinSol_SPGMRSetGSType(e->ls, SUN_MODIFIED_GS) != 0 ||
      SUNLinSol_SPGMRSetMaxRestarts(e->ls, 0) != 0 ||
      SUNLinSolSetATimes(e->ls, e, shear_atimes) != 0 ||
      SUNLinSolSetPreconditioner(e->ls, e, NULL, shear_psolve) != 0 ||
      SUNLinSolInitialize(e->ls) != 0)
    return SL_ERR_LIB;
  return SL_OK;
}

/* Restarted GMRES(SHEAR_KRYLOV) for A kz = kb with the operator S. */
static int shear_gmres(sl_elastic *e, const shear_mass *S, double bnorm, double tol, int maxit)
{
  e->sm = S;
  return sl_elastic_gmres_cycles(e->ls, e->vz, e->vb, e->kz, 2 * (size_t)e->n, bnorm, tol, maxit);
}

/* Restarted GMRES for A z = b (SUNDIALS' SPGMR, left preconditioned by P),
 * z holding the initial guess, bnorm = |P^-1 b|; stops when
 * |P^-1 (b - A z)| <= tol bnorm.  SPGMR's own restarts would run to the last
 * one when the residual stagnates, so each cycle is one call and the
 * stagnation rule is applied between them.  Returns the iterations, or -1. */

int sl_elastic_gmres_cycles(SUNLinearSolver ls, N_Vector vz, N_Vector vb, double *z, size_t nz,
                            double bnorm, double tol, int maxit)
{
  if (bnorm == 0.0) {
    memset(z, 0, nz * sizeof(double));
    return 0;
  }
  int it = 0;
  double prev = INFINITY;
  while (it < maxit) {
    int flag = SUNLinSolSolve(ls, NULL, vz, vb, tol * bnorm);
    it += SUNLinSolNumIters(ls);
    if (flag == SUNLS_SUCCESS) return it;
    if (flag != SUNLS_RES_REDUCED && flag != SUNLS_CONV_FAIL) return -1;
    /* Stagnant at round-off: on the unresolved step of t = 0 the term
     * y_f G p carries the grid-scale pressure jump, whose round-off puts a
     * floor under the relative residual that grows with the grid (measured
     * on Fig. 5: 2e-12, 1.4e-11, 4e-9, 3e-8 at 2048, 4096, 16384, 65536
     * cells; below 1e-12 once the profile is resolved, e.g. a tanh of width
     * 100 nm on 16384 cells).  A cycle that does not halve the residual
     * below SHEAR_FLOOR is accepted. */
    double res = SUNLinSolResNorm(ls);
    if (res <= SHEAR_FLOOR * bnorm && res > 0.5 * prev) return it;
    prev = res;
  }
  return prev <= fmax(tol, SHEAR_FLOOR) * bnorm ? it : -1;
}

static int shear_mass_solve(sl_elastic *e, const double *f, const double *dHd, const double *dH,
                            const double *gp, const double *xsrc, double *ydot, double tol,
                            int maxit, int warm)
{
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n);
  double *b = e->kb, *z = e->kz;
  if (xsrc) { /* b = -A(0) with the extra term alone (z is scratch here) */
    memset(z, 0, 2 * (size_t)n * sizeof(double));
    shear_mass S0 = {e, dHd, dH, gp, xsrc, 1};
    shear_mass_apply(&S0, z, b);
    for (long m = 0; m < 2 * n; m++) b[m] = -b[m];
  } else
    memset(b, 0, 2 * (size_t)n * sizeof(double));
  sl_elastic_forward(e, f);
  for (long m = 0; m < n; m++) b[m] += e->w1[m] * inv2n;
  shear_mass_prec(e, b, z); /* the linear-shear solution as the first guess */
  double bnorm = sqrt(dot(z, z, 2 * n));
  if (warm) { /* plus the history's correction to it; kwarm keeps the guess */
    memcpy(e->kwarm, z, 2 * (size_t)n * sizeof(double));
    shear_hist_guess(&e->kh, e->t_now, z);
  }
  shear_mass S = {e, dHd, dH, gp, NULL, 0};
  int it = shear_gmres(e, &S, bnorm, tol, maxit);
  if (warm) {
    if (it >= 0) {
      for (long m = 0; m < 2 * n; m++) e->kwarm[m] = z[m] - e->kwarm[m];
      shear_hist_push(&e->kh, e->t_now, e->kwarm);
      memcpy(e->kq, z + n, (size_t)n * sizeof(double));
    } else
      e->kh.cnt = 0;
  }
  if (it < 0) return -1;
  memcpy(e->w1, z, (size_t)n * sizeof(double));
  sl_elastic_backward(e, ydot);
  return it > 0 ? it : 1;
}

int sl_elastic_shear_mass_solve(sl_elastic *e, const double *f, const double *dHd, const double *dH,
                                const double *gp, const double *xsrc, double *ydot, double tol,
                                int maxit)
{
  return shear_mass_solve(e, f, dHd, dH, gp, xsrc, ydot, tol, maxit, 0);
}

int sl_elastic_shear_mass_solve_warm(sl_elastic *e, const double *f, const double *dHd,
                                     const double *dH, const double *gp, double *ydot, double tol,
                                     int maxit)
{
  return shear_mass_solve(e, f, dHd, dH, gp, NULL, ydot, tol, maxit, 1);
}

int sl_elastic_shear_us_rate(sl_elastic *e, const double *ydot, const double *dH, const double *gp,
                             double *us_f, double *gpd, double tol, int maxit)
{
  long n = e->n;
  double imu = 1.0 / e->mu;
  double *Pd = e->pc, *cd = e->cc, *src = e->xr;
  for (long j = 1; j < n; j++) src[j] = face_value(e, ydot, j) * gp[j];
  /* Pd = to_p C(ydot) - rr cd: the pressure's fixed point */
  int it = shear_fixed_point(e, ydot, dH, src, tol, maxit, NULL);
  screened_gradient(e, Pd, gpd);
  e->w1[0] = 0.0;
  for (long m = 1; m < n; m++) e->w1[m] = e->sigf[m] * e->ikf[m] * Pd[m] + e->tt[m] * imu * cd[m];
  sl_elastic_faces_from_w1(e, us_f);
  return it;
}

void sl_elastic_shear_us_rate_from_mass(sl_elastic *e, const double *ydot, const double *dH,
                                        const double *gp, double *us_f, double *gpd)
{
  long n = e->n;
  double imu = 1.0 / e->mu, *Pd = e->pc, *cd = e->cc, *src = e->xr, *pd = e->xq;
  for (long m = 0; m < n; m++) Pd[m] = 2.0 * (double)n * e->to_p[m] * e->kq[m];
  for (long j = 1; j < n; j++) src[j] = face_value(e, ydot, j) * gp[j];
  screened(e, Pd, pd);
  shear_div(e, pd, dH, src, cd);
  screened_gradient(e, Pd, gpd);
  e->w1[0] = 0.0;
  for (long m = 1; m < n; m++) e->w1[m] = e->sigf[m] * e->ikf[m] * Pd[m] + e->tt[m] * imu * cd[m];
  sl_elastic_faces_from_w1(e, us_f);
}
