/*
 * driver_linear.c - sl_driver_linear (sl_driver.h): the paper's linear
 * solution written at the deck's outputs through the same records as a run
 * (driver_output.c): by quadrature from the step, or by the exact
 * finite-domain cosine series from any other start.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "driver_internal.h"
#include "sl_error.h"
#include "sl_initial.h"
#include "sl_linear.h"

/* The linear solution's initial state for a start other than the step: the
 * cell averages of sl_initial_state as a staircase (piecewise constant, a
 * jump at every inner face: 2n samples), the very state `run` integrates,
 * for the exact finite-domain cosine-series solution (sl_linear_modal). */
static int linear_modal_start(run *r, sl_linear_modal **M, double *t0)
{
  const sl_params *p = r->p;
  long n = r->g->n;
  double *Delta = malloc((size_t)n * sizeof *Delta), *xs = malloc((size_t)(2 * n) * sizeof *xs),
         *ds = malloc((size_t)(2 * n) * sizeof *ds);
  int rc = SL_OK;
  if (!Delta || !xs || !ds) {
    SL_FAIL(rc, done, SL_ERR_NOMEM, "out of memory for the %ld-cell initial state", n);
  }
  if (r->o->Delta0) { /* a restart the caller read (sl_driver_opts) */
    if ((rc = sl_initial_frame(p, r->g, &r->scene)) < 0) goto done;
    memcpy(Delta, r->o->Delta0, (size_t)n * sizeof *Delta);
    *t0 = r->o->t0_s;
  } else if ((rc = sl_initial_state(p, r->g, Delta, t0, &r->scene)) < 0) {
    goto done;
  }
  for (long i = 0; i < n; i++) {
    xs[2 * i] = i ? xs[2 * i - 1] : p->xmin;
    xs[2 * i + 1] = i + 1 == n ? p->xmax : p->xmin + (double)(i + 1) * r->g->dx;
    ds[2 * i] = ds[2 * i + 1] = Delta[i];
  }
  rc = sl_linear_modal_create(M, p, 2 * n, xs, ds);
done:
  free(Delta);
  free(xs);
  free(ds);
  return rc;
}

/* Centred difference in t of the linear solution (L: infinite line at the
 * points xq; M: modes on the grid) at the cells of the width's crossings,
 * then ob->w_exponent (see the top of the file). */
#define LINEAR_RATE_EPS 1e-3
static int linear_rate(run *r, sl_linear *L, sl_linear_modal *M, double t, double t0,
                       const double *xq, sl_obs *ob)
{
  if (!(t > 0.0) || ob->seg6 < 0 || ob->seg4 < 0 || !isfinite(ob->w)) return SL_OK;
  long cell[8];
  int m = 0;
  for (int j = 0; j < ob->npts; j++) cell[m++] = ob->cells6[j];
  for (int j = 0; j < ob->npts; j++) cell[m++] = ob->cells4[j];
  double xs[8], hp[8], hm[8], e = LINEAR_RATE_EPS;
  for (int j = 0; j < m; j++) xs[j] = L ? xq[cell[j]] : r->g->x[cell[j]];
  double tp = t * (1.0 + e), tm = t * (1.0 - e);
  if (L) {
    SL_TRY(sl_linear_eval(L, tp, m, xs, hp, NULL, NULL, NULL));
    SL_TRY(sl_linear_eval(L, tm, m, xs, hm, NULL, NULL, NULL));
  } else {
    if (!(tm > t0)) return SL_OK; /* the modal solution starts at t0 */
    SL_TRY(sl_linear_modal_eval(M, tp - t0, m, xs, hp, NULL, NULL, NULL));
    SL_TRY(sl_linear_modal_eval(M, tm - t0, m, xs, hm, NULL, NULL, NULL));
  }
  for (int j = 0; j < m; j++) r->hdot[cell[j]] = (hp[j] - hm[j]) / (tp - tm);
  sl_observables_rate(r->g->x, r->h, r->hdot, ob);
  return SL_OK;
}

int sl_driver_linear(const sl_params *p, const sl_driver_opts *o, sl_run_info *info_out)
{
  run R, *r = &R;
  sl_run_info info;
  double cpu0 = driver_begin(r, p, o, &info, "linear");
  sl_linear *L = NULL;
  sl_linear_modal *M = NULL;
  double *xq = NULL, t0 = 0.0;
  int rc = SL_OK;
  long n = p->cells;
  if ((rc = sl_grid_create(&r->g, n, p->xmin, p->xmax)) < 0) goto cleanup;
  if ((rc = driver_alloc_fields(r, n, 0)) < 0) goto cleanup;
  if (p->initial == SL_INITIAL_STEP) {
    /* the step: the infinite-line solution by quadrature, the reference of
     * the paper's figures, in the step's frame x - x_step (the cell
     * averages are not used: only the scene) */
    if ((rc = sl_initial_state(p, r->g, r->thick, &t0, &r->scene)) < 0) goto cleanup;
    if ((rc = sl_linear_create(&L, p)) < 0) goto cleanup;
    if (!(xq = malloc((size_t)n * sizeof *xq))) {
      SL_FAIL(rc, cleanup, SL_ERR_NOMEM, "out of memory");
    }
    for (long i = 0; i < n; i++) xq[i] = r->g->x[i] - p->x_step;
  } else if ((rc = linear_modal_start(r, &M, &t0)) < 0) {
    goto cleanup;
  }
  info.scale_m = r->scene.scale;
  info.centre_m = r->scene.x_c;
  if ((rc = driver_dip_reference(r)) < 0) goto cleanup;
  if ((rc = sl_writer_open(&r->W, o->outdir, p, "linear")) < 0) goto cleanup;
  driver_table_header(o);
  long ks = 0;     /* the next series.csv-only time */
  int profile = 1; /* this time is output time k (else a series time) */
  for (size_t k = 0; k <= p->n_outputs; k += (size_t)profile) {
    profile = 1;
    double t = k ? p->t_out[k - 1] : t0;
    if (k && !(t > t0)) continue; /* a restart continues after its start */
    if (k) {
      double ts = driver_next_series_time(p, &ks, info.t_reached_s > t0 ? info.t_reached_s : t0, t);
      if (!isnan(ts)) {
        profile = 0;
        t = ts;
      }
    }
    if (driver_interrupted) {
      info.status = "interrupted";
      rc = SL_SET(SL_ERR_INTERRUPTED, "interrupted");
      break;
    }
    rc = L ? sl_linear_eval(L, t, n, xq, r->h, r->delta, r->us, r->pr)
           : sl_linear_modal_eval(M, t - t0, n, r->g->x, r->h, r->delta, r->us, r->pr);
    if (rc < 0) {
      /* A deck that passed the checks (first output 1e-12 s): the solution
       * at this time cannot be evaluated.  Like a CVODE failure, the times
       * done stay on disk with a "failed" summary and exit 3; out of memory
       * stays a library failure (exit 1), with the same record. */
      static char sentence[1024];
      snprintf(sentence, sizeof sentence,
               "the linear solution failed at the output time %.6g s (the output times "
               "before it, %zu with t = 0, are on disk): %s",
               t, k, sl_error_message());
      info.status = "failed";
      info.message = sentence;
      if (rc != SL_ERR_NOMEM) rc = SL_ERR_SOLVER;
      SL_SET(rc, "%s", sentence);
      break;
    }
    for (long i = 0; i < n; i++) r->thick[i] = r->h[i] - r->delta[i];
    sl_obs ob;
    if ((rc = driver_observe(r, t, &ob)) < 0) goto cleanup;
    if ((rc = linear_rate(r, L, M, t, t0, xq, &ob)) < 0) goto cleanup;
    if ((rc = driver_emit(r, &ob, profile)) < 0) goto cleanup;
    if (!profile) ks++;
    info.t_reached_s = t;
  }
  rc = driver_finish(r, &info, cpu0, rc, info_out);
cleanup:
  if (r->W && !r->finished) rc = driver_finish_failed(r, &info, cpu0, rc, info_out);
  sl_linear_destroy(&L);
  sl_linear_modal_destroy(&M);
  free(xq);
  driver_free_run(r);
  return rc;
}
