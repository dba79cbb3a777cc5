/*
 * fit.c - deck parameters from measured profiles (sl_fit.h, docs/fit.md): the
 * least squares (GSL), the errors and sl_fit_solve; the forward model and its
 * Jacobian are fit_model.c's, the fit file fit_input.c's, the data fit_data.c's.
 *
 * The problem.  Data h_i at (x_i, t_k(i)), scan k = 0..K-1.  Parameters q:
 * z_j = ln v_j of each free deck key v_j (bounded, lo_j <= v_j <= hi_j), an
 * optional time offset T common to all scans, an x offset X_k and an h offset
 * H_k per scan.  The model of point i is
 *     m_i(q) = h(x_i + X_k, t_k + T; v) + H_k,
 * h the surface height of one forward run of the base deck with the free keys
 * set to v (sl_deck_load_set, exactly as `run --set` would) and its outputs at
 * t_k + T (point values at the cell centres, sl_film_fields), evaluated
 * between the centres by the cubic through the four nearest centres (mirror
 * ends: h is even about the no-flux ends).  At a midpoint the weights are
 * (-1, 9, 9, -1)/16, compare.c's rule for a finer run: fourth order, so the
 * interpolation error is O(dx^4 h'''') and far below the grid error of a run
 * that resolves the profile.
 *
 * Least squares.  min sum_i (m_i(q) - h_i)^2 by gsl_multifit_nlinear
 * (trust region, Levenberg-Marquardt with geodesic acceleration,
 * Levenberg's damping D = I), in the unconstrained variables u:
 *     z_j = a_j + (b_j - a_j)(1 + sin u_j)/2,  a_j = ln lo_j, b_j = ln hi_j
 * (the bounds as MINUIT does them), T = u TS, X_k = u XS, H_k = u HS with
 * fixed scales (TS 1 % of the first scan time, XS 100 nm, HS 1 nm).  The
 * residuals handed to GSL are (m_i - h_i)/sigma, sigma the given noise or
 * 1 nm.
 *
 * Jacobian.  dm/dz_j and dm/dT by forward differences of forward runs (step
 * FD_STEP in ln v; FD_STEP x t_0 in T; stepping back from an upper bound):
 * a forward run depends smoothly on its parameters at fixed tolerances (on
 * the Fig. 5 deck the columns of steps 1e-4 and 1e-3 differ by their
 * truncation error, 3e-4, not by noise), so the error left is the
 * truncation, ~FD_STEP/2: 3e-6 of the central differences in
 * tests/test_fit.c.  A larger step would spoil GSL's geodesic acceleration,
 * whose difference fvv subtracts J v: near the minimum its error over the
 * acceleration's own size grows like FD_STEP/(h_fvv |v|), and steps get
 * refused (1e-4: 7 iterations and 41 runs on a case that 1e-5 does in 2 and
 * 11).  The offsets'
 * columns are analytic: dm/dX_k = h'(x_i + X_k) (the derivative of the same
 * cubic), dm/dH_k = 1.  With jobs > 1 the difference runs are forked, each
 * child writing its column into shared memory.  Cost per iteration: one run
 * per free key (and T) for the Jacobian, one for the trial point, one for
 * GSL's difference fvv (the geodesic acceleration).
 *
 * Errors.  At the best q, Cov(q) = s^2 (J^T J)^-1, J = dm/dq, s^2 = RSS/dof
 * (dof = points - parameters): the residual variance, whatever the noise
 * given (which only sets the chi-square, RSS/noise^2).  (J^T J)^-1 through
 * the SVD of J with unit columns; the standard error of v_j is v_j se(z_j).
 *
 * Verdict.  "not converged": no convergence in maxiter iterations or a run
 * failed (exit 3).  "not identifiable": J^T J singular (a zero column, or a
 * reciprocal condition number of the unit-column J below RCOND_MIN), a
 * correlation above 0.99 in magnitude, or a free key whose se(z) exceeds half
 * of ln(hi/lo) (the data cannot place it inside its bounds).  "at a bound": a
 * free key within 1e-3 (relative in z) of a bound.  Else "converged".  Beside
 * it (fit_output.c): with the noise given, whether chi-square is within
 * dof + 5 sqrt(2 dof), i.e. whether the model explains the data at all.
 * Units: SI throughout.
 */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS (shared memory of the forked Jacobian runs) */
#include "sl_fit.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit_nlinear.h>

#include "fit_internal.h"
#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_grid_error.h"
#include "sl_output.h"
#include "sl_stencil.h"
#include "sl_text.h"
#include "sl_mem.h"

static double cpu_self_children(void)
{
  struct rusage a, b;
  getrusage(RUSAGE_SELF, &a);
  getrusage(RUSAGE_CHILDREN, &b);
  return (double)(a.ru_utime.tv_sec + a.ru_stime.tv_sec + b.ru_utime.tv_sec + b.ru_stime.tv_sec) +
         1e-6 * (double)(a.ru_utime.tv_usec + a.ru_stime.tv_usec + b.ru_utime.tv_usec +
                         b.ru_stime.tv_usec);
}

static double wall_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ------------------------------------------------------------ u <-> q */

static double ua(const sl_fit *F, int j) { return log(F->fk[j].lo); }
static double ub(const sl_fit *F, int j) { return log(F->fk[j].hi); }

/* The fixed scale of an offset parameter j (m or s per unit of u). */
static double off_scale(const sl_fit *F, int j)
{
  if (j == F->i_t) return 0.01 * F->sc[0].t;
  if (F->i_x >= 0 && j >= F->i_x && j < F->i_x + F->nscan) return XS;
  return HS;
}

static void u_to_q(const sl_fit *F, const double *u, double *q, double *dqdu)
{
  for (int j = 0; j < F->np; j++) {
    if (j < F->nfree) {
      double a = ua(F, j), b = ub(F, j);
      q[j] = fmin(fmax(a + (b - a) * (1 + sin(u[j])) / 2, a), b);
      if (dqdu) dqdu[j] = (b - a) / 2 * cos(u[j]);
    } else {
      q[j] = u[j] * off_scale(F, j);
      if (dqdu) dqdu[j] = off_scale(F, j);
    }
  }
}

static void q_to_u(const sl_fit *F, const double *q, double *u)
{
  for (int j = 0; j < F->np; j++) {
    if (j < F->nfree) {
      double a = ua(F, j), b = ub(F, j), c = 2 * (q[j] - a) / (b - a) - 1;
      u[j] = asin(fmin(fmax(c, -1.0), 1.0));
    } else {
      u[j] = q[j] / off_scale(F, j);
    }
  }
}

long sl_fit_points(const sl_fit *F) { return F->npt; }

void sl_fit_set_jobs(sl_fit *F, int jobs) { F->jobs = jobs < 1 ? 1 : jobs > 256 ? 256 : jobs; }
int sl_fit_params(const sl_fit *F) { return F->np; }

int sl_fit_scans(const sl_fit *F, double *t)
{
  for (int k = 0; t && k < F->nscan; k++) t[k] = F->sc[k].t;
  return F->nscan;
}

void sl_fit_start(const sl_fit *F, double *q)
{
  for (int j = 0; j < F->np; j++) q[j] = j < F->nfree ? log(F->fk[j].start) : 0.0;
}

int sl_fit_model(sl_fit *F, const double *q, double *h)
{
  SL_TRY(fit_eval_cached(F, q));
  memcpy(h, F->cm, (size_t)F->npt * sizeof *h);
  return SL_OK;
}

int sl_fit_jacobian(sl_fit *F, const double *q, int central, double dq, double *J)
{
  return fit_jacobian_q(F, q, central, central ? dq : FD_STEP, J);
}

/* ------------------------------------------------------------ GSL */

/* The full u of GSL's reduced vector (one free key held in a profile). */
static void full_u(const problem *P, const gsl_vector *x, double *u)
{
  int np = P->F->np;
  for (int j = 0, k = 0; j < np; j++) {
    if (j == P->fixed) {
      double a = ua(P->F, j), b = ub(P->F, j), c = 2 * (P->fixed_q - a) / (b - a) - 1;
      u[j] = asin(fmin(fmax(c, -1.0), 1.0));
    } else {
      u[j] = gsl_vector_get(x, (size_t)k++);
    }
  }
}

static int gsl_f(const gsl_vector *x, void *ud, gsl_vector *f)
{
  problem *P = ud;
  sl_fit *F = P->F;
  full_u(P, x, P->ufull);
  u_to_q(F, P->ufull, P->q, NULL);
  int rc = fit_eval_cached(F, P->q);
  if (rc < 0) {
    F->rc = rc;
    return GSL_EBADFUNC;
  }
  for (long i = 0; i < F->npt; i++) gsl_vector_set(f, (size_t)i, (F->cm[i] - F->h[i]) / P->sig);
  return GSL_SUCCESS;
}

static int gsl_df(const gsl_vector *x, void *ud, gsl_matrix *J)
{
  problem *P = ud;
  sl_fit *F = P->F;
  full_u(P, x, P->ufull);
  u_to_q(F, P->ufull, P->q, P->dqdu);
  int rc = fit_jacobian_q(F, P->q, 0, FD_STEP, F->jq);
  if (rc < 0) {
    F->rc = rc;
    return GSL_EBADFUNC;
  }
  memcpy(F->jq_q, P->q, (size_t)F->np * sizeof *P->q);
  F->jvalid = 1;
  for (long i = 0; i < F->npt; i++)
    for (int j = 0, k = 0; j < F->np; j++)
      if (j != P->fixed)
        gsl_matrix_set(J, (size_t)i, (size_t)k++, F->jq[i * F->np + j] * P->dqdu[j] / P->sig);
  return GSL_SUCCESS;
}

double fit_rss(const sl_fit *F)
{
  double s = 0;
  for (long i = 0; i < F->npt; i++) s += (F->cm[i] - F->h[i]) * (F->cm[i] - F->h[i]);
  return s;
}

static void progress(const problem *P, long iter)
{
  const sl_fit *F = P->F;
  if (P->o->quiet || P->fixed >= 0) return;
  double rss = fit_rss(F);
  fprintf(stderr, "fit: iteration %2ld  rms %.4g nm", iter, 1e9 * sqrt(rss / (double)F->npt));
  if (!isnan(F->noise)) fprintf(stderr, "  chi2 %.6g", rss / (F->noise * F->noise));
  for (int j = 0; j < F->nfree; j++)
    fprintf(stderr, "  %s.%s %.6g %s", F->fk[j].section, F->fk[j].key, exp(F->cq[j]),
            F->fk[j].unit);
  if (F->i_t >= 0) fprintf(stderr, "  t_offset %.4g s", F->cq[F->i_t]);
  fprintf(stderr, "  (%ld runs)\n", F->runs);
}

/* The decrease of the residuals' sum of squares a full Gauss-Newton step
 * from w's point would bring, f^T J (J^T J)^-1 J^T f (the square of f's
 * projection on J's columns, by Householder QR); NaN when out of memory. */
static double gn_decrease(gsl_multifit_nlinear_workspace *w)
{
  const gsl_matrix *J = gsl_multifit_nlinear_jac(w);
  const gsl_vector *f = gsl_multifit_nlinear_residual(w);
  size_t n = J->size1, p = J->size2;
  gsl_matrix *A = gsl_matrix_alloc(n, p);
  gsl_vector *tau = gsl_vector_alloc(p), *g = gsl_vector_alloc(n);
  double s = NAN;
  if (A && tau && g) {
    gsl_matrix_memcpy(A, J);
    gsl_vector_memcpy(g, f);
    if (gsl_linalg_QR_decomp(A, tau) == GSL_SUCCESS && gsl_linalg_QR_QTvec(A, tau, g) == 0) {
      s = 0;
      for (size_t k = 0; k < p; k++) s += gsl_vector_get(g, k) * gsl_vector_get(g, k);
    }
  }
  if (A) gsl_matrix_free(A);
  if (tau) gsl_vector_free(tau);
  if (g) gsl_vector_free(g);
  return s;
}

/* Minimise from q (np values, updated to the last iterate).  *iters the
 * iterations; *conv 1 when converged; *why a phrase. */
int fit_minimise(problem *P, double *q, int maxiter, long *iters, int *conv, const char **why)
{
  sl_fit *F = P->F;
  size_t p = (size_t)F->np - (P->fixed >= 0), n = (size_t)F->npt;
  gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
  par.trs = gsl_multifit_nlinear_trs_lmaccel;
  /* Levenberg's damping (D = I): u is O(1) per free key by construction.
   * More's (D from J's column norms) lets the step run away along a key
   * the data hardly see (fit::stiff_layer_nonlinear_eta_still_fitted: 50
   * iterations and eta 3x off with it). */
  par.scale = gsl_multifit_nlinear_scale_levenberg;
  gsl_multifit_nlinear_fdf fdf;
  memset(&fdf, 0, sizeof fdf);
  fdf.f = gsl_f;
  fdf.df = gsl_df;
  fdf.fvv = NULL; /* GSL's difference of f along the step: one run */
  fdf.n = n;
  fdf.p = p;
  fdf.params = P;
  gsl_multifit_nlinear_workspace *w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, p);
  gsl_vector *x = gsl_vector_alloc(p);
  if (!w || !x) {
    if (w) gsl_multifit_nlinear_free(w);
    if (x) gsl_vector_free(x);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the least-squares solver");
  }
  double *u = P->ufull;
  q_to_u(F, q, u);
  for (int j = 0, k = 0; j < F->np; j++)
    if (j != P->fixed) gsl_vector_set(x, (size_t)k++, u[j]);
  F->rc = SL_OK;
  *conv = 0;
  *iters = 0;
  *why = "the iteration limit was reached";
  int st = gsl_multifit_nlinear_init(x, &fdf, w), rc = SL_OK;
  double prev = INFINITY;
  if (st == GSL_SUCCESS) progress(P, 0);
  while (st == GSL_SUCCESS && *iters < maxiter) {
    st = gsl_multifit_nlinear_iterate(w);
    if (st == GSL_ENOPROG) {
      /* no step lowered chi-square: at the minimum to the precision of the runs */
      *conv = *iters > 0;
      *why = *iters > 0 ? "no step lowered chi-square further (the minimum, to the precision "
                          "of the forward runs)"
                        : "no step from the start lowered chi-square";
      st = GSL_SUCCESS;
      break;
    }
    if (st != GSL_SUCCESS) break;
    ++*iters;
    /* the cache holds the accepted point only if GSL evaluated it last */
    full_u(P, gsl_multifit_nlinear_position(w), u);
    u_to_q(F, u, P->q, NULL);
    if ((rc = fit_eval_cached(F, P->q)) < 0) break;
    progress(P, *iters);
    int info = 0;
    int t = gsl_multifit_nlinear_test(1e-6, 1e-8, 0.0, &info, w);
    double rss = fit_rss(F), s2 = rss / (double)(F->npt - F->np);
    /* converged when a full Gauss-Newton step would lower chi-square by
     * less than 0.01 (in units of the residual variance): the parameters
     * are then within 0.1 standard errors of the minimum */
    double gn = gn_decrease(w) * P->sig * P->sig / s2;
    /* or a step that lowered it by less than 1e-3 */
    int flat = prev - rss >= 0 && prev - rss <= 1e-3 * s2;
    prev = rss;
    if (t == GSL_SUCCESS) {
      *conv = 1;
      *why = info == 1 ? "small step" : "small gradient";
      break;
    }
    if (gn < 0.01) {
      *conv = 1;
      *why = "a Gauss-Newton step would lower chi-square by less than 0.01";
      break;
    }
    if (flat) {
      *conv = 1;
      *why = "chi-square changed by less than 1e-3 (in units of the residual variance)";
      break;
    }
  }
  if (rc == SL_OK && st != GSL_SUCCESS) {
    if (F->rc < 0)
      rc = F->rc;
    else
      rc = SL_SET(SL_ERR_SOLVER, "the least-squares solver stopped: %s", gsl_strerror(st));
  }
  full_u(P, gsl_multifit_nlinear_position(w), u);
  u_to_q(F, u, q, NULL);
  if (rc == SL_OK) rc = fit_eval_cached(F, q);
  gsl_multifit_nlinear_free(w);
  gsl_vector_free(x);
  return rc;
}

/* ------------------------------------------------------------ errors */

/* Cov = s2 (J^T J)^-1 by the SVD of J with unit columns. */
static int covariance(const sl_fit *F, const double *J, double s2, errors *E)
{
  int np = F->np;
  long n = F->npt;
  gsl_matrix *A = gsl_matrix_alloc((size_t)n, (size_t)np),
             *V = gsl_matrix_alloc((size_t)np, (size_t)np);
  gsl_vector *S = gsl_vector_alloc((size_t)np), *wk = gsl_vector_alloc((size_t)np);
  double *c = malloc((size_t)np * sizeof *c);
  if (!A || !V || !S || !wk || !c) {
    if (A) gsl_matrix_free(A);
    if (V) gsl_matrix_free(V);
    if (S) gsl_vector_free(S);
    if (wk) gsl_vector_free(wk);
    free(c);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the covariance");
  }
  E->zero_col = -1;
  for (int j = 0; j < np; j++) {
    double s = 0;
    for (long i = 0; i < n; i++) s += J[i * np + j] * J[i * np + j];
    c[j] = sqrt(s);
    if (!(c[j] > 0)) E->zero_col = j;
    for (long i = 0; i < n; i++)
      gsl_matrix_set(A, (size_t)i, (size_t)j, c[j] > 0 ? J[i * np + j] / c[j] : 0.0);
  }
  gsl_linalg_SV_decomp(A, V, S, wk);
  double smax = gsl_vector_get(S, 0), smin = gsl_vector_get(S, (size_t)np - 1);
  E->rcond = smax > 0 ? smin / smax : 0.0;
  E->singular = E->zero_col >= 0 || !(E->rcond >= RCOND_MIN);
  for (int a = 0; a < np; a++)
    for (int b = 0; b < np; b++) {
      double s = 0;
      for (int k = 0; k < np; k++) {
        double sk = gsl_vector_get(S, (size_t)k);
        if (sk > RCOND_MIN * smax)
          s += gsl_matrix_get(V, (size_t)a, (size_t)k) * gsl_matrix_get(V, (size_t)b, (size_t)k) /
               (sk * sk);
      }
      E->cov[a * np + b] = c[a] > 0 && c[b] > 0 ? s2 * s / (c[a] * c[b]) : NAN;
    }
  for (int a = 0; a < np; a++)
    for (int b = 0; b < np; b++)
      E->corr[a * np + b] = E->cov[a * np + b] / sqrt(E->cov[a * np + a] * E->cov[b * np + b]);
  gsl_matrix_free(A);
  gsl_matrix_free(V);
  gsl_vector_free(S);
  gsl_vector_free(wk);
  free(c);
  return SL_OK;
}

/* initial = first_scan: its profile CSV into dir/first_scan.csv, which the
 * runs (best/'s deck.ini among them) then name by its absolute path. */
static int keep_first_scan(sl_fit *F, const char *dir)
{
  size_t len = 0;
  char *text = sl_text_read_file(F->initial_tmp, 1L << 30, &len);
  if (!text) SL_ERROR(SL_ERR_IO, "cannot read the first scan's profile back: %s", strerror(errno));
  char path[PATH_CAP + 32], abs[PATH_MAX];
  snprintf(path, sizeof path, "%s/first_scan.csv", dir);
  int rc = sl_output_put_file(path, text, len);
  free(text);
  if (rc < 0) return rc;
  if (!realpath(path, abs) || strlen(abs) >= PATH_CAP)
    SL_ERROR(SL_ERR_IO, "cannot resolve %s/first_scan.csv: %s", dir, strerror(errno));
  snprintf(F->initial_set, sizeof F->initial_set, "initial.file=%s", abs);
  return SL_OK;
}

int sl_fit_solve(sl_fit *F, const char *dir, int force, const sl_fit_opts *o, sl_fit_summary *s)
{
  if (!F || !dir || !o) SL_ERROR(SL_ERR_INVALID, "sl_fit_solve: NULL argument");
  gsl_set_error_handler_off();
  F->jobs = o->jobs > 0 ? (o->jobs > 256 ? 256 : o->jobs) : 1;
  F->quiet = o->quiet;
  sl_outdir *od = NULL;
  SL_TRY(sl_outdir_open(&od, dir, force));
  /* --force: a previous fit's files go first, so none of them outlives it */
  static const char *const mine[] = {"fit.json", "fit.csv", "fit.png", "profile.csv",
                                     "first_scan.csv"};
  for (size_t i = 0; i < sizeof mine / sizeof mine[0]; i++) {
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, mine[i]);
    if (unlink(path) != 0 && errno != ENOENT) {
      sl_outdir_close(&od);
      SL_ERROR(SL_ERR_IO, "cannot remove the previous %s in %s: %s", mine[i], dir, strerror(errno));
    }
  }
  int np = F->np, rc = SL_OK;
  if (F->first_scan && (rc = keep_first_scan(F, dir)) < 0) {
    sl_outdir_close(&od);
    return rc;
  }
  outcome R;
  memset(&R, 0, sizeof R);
  double *q = malloc((size_t)np * sizeof *q), *qs = malloc((size_t)np * sizeof *qs),
         *dq = malloc((size_t)np * sizeof *dq), *uf = malloc((size_t)np * sizeof *uf);
  R.E.cov = malloc((size_t)np * (size_t)np * sizeof(double));
  R.E.corr = malloc((size_t)np * (size_t)np * sizeof(double));
  if (!q || !qs || !dq || !uf || !R.E.cov || !R.E.corr) {
    SL_FAIL(rc, done, SL_ERR_NOMEM, "out of memory");
  }
  for (int i = 0; i < np * np; i++) R.E.cov[i] = R.E.corr[i] = NAN;
  double c0 = cpu_self_children(), w0 = wall_now();
  F->runs = 0;
  sl_fit_start(F, q);
  F->cvalid = F->jvalid = 0;
  F->run_cpu_sum = 0;
  F->run_cpu_n = 0;
  problem P = {F, isnan(F->noise) ? SIG_DEFAULT : F->noise, o, -1, 0.0, qs, dq, uf};
  int conv = 0;
  rc = fit_minimise(&P, q,
                    o->maxiter > 0   ? o->maxiter
                    : F->maxiter > 0 ? F->maxiter
                                     : 50,
                    &R.iterations, &conv, &R.stop);
  if (rc == SL_ERR_INTERRUPTED || rc == SL_ERR_NOMEM) goto done;
  R.converged = rc == SL_OK && conv;
  char runerr[1024] = "";
  if (rc < 0) {
    snprintf(runerr, sizeof runerr, "a forward run failed: %s", sl_error_message());
    R.stop = runerr;
    rc = SL_OK;
    memcpy(q, F->cq, (size_t)np * sizeof *q); /* the last iterate that ran */
  }
  if (rc == SL_OK && !(F->jvalid && !memcmp(F->jq_q, q, (size_t)np * sizeof *q))) {
    if (fit_jacobian_q(F, q, 0, FD_STEP, F->jq) == SL_OK) {
      memcpy(F->jq_q, q, (size_t)np * sizeof *q);
      F->jvalid = 1;
    }
  }
  if ((rc = fit_eval_cached(F, q)) < 0 && R.converged) goto done;
  rc = SL_OK;
  R.rss = fit_rss(F);
  R.dof = F->npt - np;
  R.s2 = R.rss / (double)R.dof;
  R.noise = isnan(F->noise) ? sqrt(R.s2) : F->noise;
  R.chi2 = R.rss / (R.noise * R.noise);
  if (F->jvalid && (rc = covariance(F, F->jq, R.s2, &R.E)) < 0) goto done;
  fit_judge(F, q, &R);
  R.fit_runs = F->runs;
  R.fit_cpu_s = cpu_self_children() - c0;
  if (R.converged && o->profile && (rc = fit_write_profile(F, dir, q, &R, o)) < 0) goto done;
  if (R.converged && (rc = fit_write_best(F, dir, q)) < 0) goto done;
  if ((rc = fit_eval_cached(F, q)) < 0 && R.converged) goto done;
  rc = SL_OK;
  R.cpu_s = cpu_self_children() - c0;
  F->run_cpu_s = F->run_cpu_n ? F->run_cpu_sum / (double)F->run_cpu_n : NAN;
  R.wall_s = wall_now() - w0;
  if ((rc = fit_write_csv(F, dir)) < 0 || (rc = fit_write_json(F, dir, q, &R)) < 0) goto done;
  if (!o->quiet) {
    fprintf(stderr, "fit: %s: %s\n", R.verdict, R.reason);
    for (int j = 0; j < F->nfree; j++)
      fprintf(stderr, "fit: %s.%s = %.6g +- %.3g %s\n", F->fk[j].section, F->fk[j].key, exp(q[j]),
              exp(q[j]) * sqrt(R.E.cov[j * np + j]), F->fk[j].unit);
    fprintf(stderr,
            "fit: chi2 %.6g for %ld degrees of freedom (noise %.3g nm, %s); %ld "
            "iterations, %ld runs, %.3g s CPU = %.3g runs' CPU\n",
            R.chi2, R.dof, 1e9 * R.noise, isnan(F->noise) ? "estimated" : "given", R.iterations,
            R.fit_runs, R.fit_cpu_s, R.fit_cpu_s / F->run_cpu_s);
  }
  if (s) {
    memset(s, 0, sizeof *s);
    s->verdict = R.verdict;
    s->explains_data = R.explains;
    s->nfree = F->nfree;
    for (int j = 0; j < F->nfree; j++) {
      s->value[j] = exp(q[j]);
      s->log_stderr[j] = sqrt(R.E.cov[j * np + j]);
      s->stderr_[j] = s->value[j] * s->log_stderr[j];
    }
    s->chi2 = R.chi2;
    s->rms_m = sqrt(R.rss / (double)F->npt);
    s->dof = R.dof;
    s->iterations = R.iterations;
    s->runs = R.fit_runs;
    s->cpu_s = R.fit_cpu_s;
    s->run_cpu_s = F->run_cpu_s;
  }
  if (!R.converged)
    rc = SL_SET(SL_ERR_SOLVER, "the fit did not converge (%s); %s/fit.json holds the last iterate",
                R.stop, dir);
done:
  sl_outdir_close(&od);
  SL_FREE_ALL(q, qs, dq, uf, R.E.cov, R.E.corr);
  return rc;
}
