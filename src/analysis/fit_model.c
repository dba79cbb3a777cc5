/*
 * fit_model.c - the forward model of `softlevel fit` (fit_internal.h): the
 * base deck at a parameter vector q (its --set lines and the scans' times as
 * outputs), one in-process run of it with the model's values at the data
 * points (the run's own 4-point cubic between cell centres, compare's rule),
 * the cache of the last evaluation, and the forward- or central-difference
 * Jacobian, its columns forked in parallel (--jobs) into shared memory.
 * fit.c drives GSL with them.
 */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS (shared memory of the forked Jacobian runs) */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fit_internal.h"
#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_grid_error.h"
#include "sl_mem.h"
#include "sl_stencil.h"

/* ------------------------------------------------------------ the model */

/* The sets of q's free values ("section.key=V UNIT"). */
int fit_make_sets(const sl_fit *F, const double *q, char (*buf)[128], const char **sets)
{
  int n = 0;
  for (int j = 0; j < F->nfree; j++) {
    snprintf(buf[j], 128, "%s.%s=%.17g%s%s", F->fk[j].section, F->fk[j].key, exp(q[j]),
             F->fk[j].unit[0] ? " " : "", F->fk[j].unit);
    sets[n++] = buf[j];
  }
  if (F->first_scan && F->initial_tmp[0]) {
    sets[n++] = "initial.shape=profile";
    sets[n++] = F->initial_set;
  }
  return n;
}

/* Load the base deck at q's free values into *p with the scans' times
 * (+ T; less the first scan's with initial = first_scan) as its outputs. */
int fit_deck_at(const sl_fit *F, const double *q, sl_params *p)
{
  char buf[SL_FIT_MAX_FREE][128];
  const char *sets[SL_FIT_MAX_FREE + 2];
  int ns = fit_make_sets(F, q, buf, sets);
  SL_TRY(sl_deck_load_set(F->base, sets, ns, p, NULL, 0));
  double T = F->i_t >= 0 ? q[F->i_t] : 0.0;
  for (int k = 0; k < F->nscan; k++) {
    F->t_out[k] = F->sc[k].t - F->t_shift + T; /* first_scan: its time is the model's 0 */
    if (!(F->t_out[k] > (k ? F->t_out[k - 1] : 0.0)))
      SL_ERROR(SL_ERR_SOLVER, "the time offset %g s puts the scan at %g s before t = 0", T,
               F->sc[k].t);
  }
  p->t_out = F->t_out;
  p->n_outputs = (size_t)F->nscan;
  if (p->rtol_auto) p->rtol = sl_grid_error_auto_rtol(p); /* it depends on the first output */
  return SL_OK;
}

/* The cubic through the four centres around x (mirror ends): value and slope. */
static void interp(const sl_fit *F, const double *hk, double x, double *v, double *s)
{
  long n = F->cells;
  double r = (x - F->xmin) / F->dx - 0.5;
  long j = (long)floor(r);
  if (j < -1) j = -1;
  if (j > n - 1) j = n - 1;
  double t = r - (double)j;
  double f0 = hk[sl_stencil_mirror(j - 1, n)], f1 = hk[sl_stencil_mirror(j, n)],
         f2 = hk[sl_stencil_mirror(j + 1, n)], f3 = hk[sl_stencil_mirror(j + 2, n)];
  /* Lagrange on the nodes -1, 0, 1, 2 */
  double w0 = -t * (t - 1) * (t - 2) / 6, w1 = (t + 1) * (t - 1) * (t - 2) / 2,
         w2 = -(t + 1) * t * (t - 2) / 2, w3 = (t + 1) * t * (t - 1) / 6;
  *v = w0 * f0 + w1 * f1 + w2 * f2 + w3 * f3;
  if (s) {
    double d0 = -(3 * t * t - 6 * t + 2) / 6, d1 = (3 * t * t - 4 * t - 1) / 2,
           d2 = -(3 * t * t - 2 * t - 2) / 2, d3 = (3 * t * t - 1) / 6;
    *s = (d0 * f0 + d1 * f1 + d2 * f2 + d3 * f3) / F->dx;
  }
}

/* One forward run at q: the model m (and its slope, may be NULL) at every
 * point. */
static double cpu_process(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int eval_into(sl_fit *F, const double *q, double *m, double *slope)
{
  double c0 = cpu_process();
  SL_TRY(fit_deck_at(F, q, F->p));
  if (F->p->cells != F->cells || F->p->xmin != F->xmin || F->p->xmax != F->xmax)
    SL_ERROR(SL_ERR_DECK, "%s: a free key changed the grid (cells or domain): not fittable",
             F->path);
  sl_driver_opts o;
  memset(&o, 0, sizeof o);
  o.h_out = F->hout;
  F->runs++;
  int rc = sl_driver_run(F->p, &o, NULL);
  if (rc < 0) return rc;
  F->run_cpu_sum += cpu_process() - c0;
  F->run_cpu_n++;
  for (long i = 0; i < F->npt; i++) {
    int k = F->sk[i];
    double X = F->i_x >= 0 ? q[F->i_x + k] : 0.0, H = F->i_h >= 0 ? q[F->i_h + k] : 0.0;
    interp(F, F->hout + (size_t)k * (size_t)F->cells, F->x[i] + X, &m[i], slope ? &slope[i] : NULL);
    m[i] += H;
  }
  return SL_OK;
}

int fit_eval_cached(sl_fit *F, const double *q)
{
  if (F->cvalid && !memcmp(q, F->cq, (size_t)F->np * sizeof *q)) return SL_OK;
  F->cvalid = 0;
  SL_TRY(eval_into(F, q, F->cm, F->cs));
  memcpy(F->cq, q, (size_t)F->np * sizeof *q);
  F->cvalid = 1;
  return SL_OK;
}

/* The columns by differences of forward runs (the free keys and T) at q,
 * forked jobs at a time when jobs > 1.  col[c] (npt values each) gets
 * (m(q + s_c e_c) - base)/s_c, or with central the central difference. */
static int fd_columns(sl_fit *F, const double *q, const double *base, int central, double step,
                      double *J)
{
  int nc = F->nfree + (F->i_t >= 0), np = F->np;
  long n = F->npt;
  int idx[SL_FIT_MAX_FREE + 1];
  double st[SL_FIT_MAX_FREE + 1];
  for (int c = 0; c < nc; c++) {
    idx[c] = c < F->nfree ? c : F->i_t;
    double s = c < F->nfree ? step : step * F->sc[0].t;
    /* step back from an upper bound (forward only) */
    if (!central && c < F->nfree && q[c] + s > log(F->fk[c].hi)) s = -s;
    st[c] = s;
  }
  int nev = central ? 2 * nc : nc;
  size_t bytes = (size_t)nev * (size_t)n * sizeof(double);
  double *out;
  int shared = F->jobs > 1 && nev > 1;
  if (shared) {
    out = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (out == MAP_FAILED) SL_ERROR(SL_ERR_NOMEM, "cannot map %zu bytes for the Jacobian", bytes);
  } else if (!(out = malloc(bytes))) {
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the Jacobian");
  }
  double *qq = malloc((size_t)np * sizeof *qq);
  int rc = qq ? SL_OK : SL_SET(SL_ERR_NOMEM, "out of memory");
  fflush(NULL);
  for (int e0 = 0; rc == SL_OK && e0 < nev; e0 += shared ? F->jobs : 1) {
    int e1 = shared ? (e0 + F->jobs < nev ? e0 + F->jobs : nev) : e0 + 1;
    pid_t pids[256];
    int npid = 0;
    for (int e = e0; e < e1 && rc == SL_OK; e++) {
      int c = central ? e / 2 : e;
      double s = central && e % 2 ? -st[c] : st[c];
      memcpy(qq, q, (size_t)np * sizeof *qq);
      qq[idx[c]] += s;
      if (!shared) {
        rc = eval_into(F, qq, out + (size_t)e * (size_t)n, NULL);
        continue;
      }
      pid_t pid = fork();
      if (pid < 0) {
        rc = SL_SET(SL_ERR_LIB, "fork: %s", strerror(errno));
        break;
      }
      if (pid == 0) _exit(eval_into(F, qq, out + (size_t)e * (size_t)n, NULL) < 0 ? 1 : 0);
      pids[npid++] = pid;
      F->runs++; /* the child's run */
    }
    for (int k = 0; k < npid; k++) {
      int status;
      while (waitpid(pids[k], &status, 0) < 0 && errno == EINTR) {
      }
      if (rc == SL_OK && !(WIFEXITED(status) && WEXITSTATUS(status) == 0))
        rc = SL_SET(SL_ERR_SOLVER,
                    "a forward run of the Jacobian failed (forked; run with --jobs 1 for "
                    "its message)");
    }
  }
  for (int c = 0; rc == SL_OK && c < nc; c++)
    for (long i = 0; i < n; i++) {
      double d =
          central ? (out[(size_t)(2 * c) * n + i] - out[(size_t)(2 * c + 1) * n + i]) / (2 * st[c])
                  : (out[(size_t)c * n + i] - base[i]) / st[c];
      J[i * np + idx[c]] = d;
    }
  if (shared)
    munmap(out, bytes);
  else
    free(out);
  free(qq);
  return rc;
}

/* dm/dq at q into J (npt x np): the forward-difference columns and the
 * analytic offsets' columns. */
int fit_jacobian_q(sl_fit *F, const double *q, int central, double step, double *J)
{
  SL_TRY(fit_eval_cached(F, q));
  long n = F->npt;
  int np = F->np;
  memset(J, 0, (size_t)n * (size_t)np * sizeof *J);
  double *base = malloc((size_t)n * sizeof *base), *slope = malloc((size_t)n * sizeof *slope);
  if (!base || !slope) {
    free(base);
    free(slope);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the Jacobian");
  }
  memcpy(base, F->cm, (size_t)n * sizeof *base); /* the difference runs replace F->p only */
  memcpy(slope, F->cs, (size_t)n * sizeof *slope);
  int rc = fd_columns(F, q, base, central, step, J);
  for (long i = 0; rc == SL_OK && i < n; i++) {
    int k = F->sk[i];
    if (F->i_x >= 0) J[i * np + F->i_x + k] = slope[i];
    if (F->i_h >= 0) J[i * np + F->i_h + k] = 1.0;
  }
  free(base);
  free(slope);
  return rc;
}
