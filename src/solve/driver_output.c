/*
 * driver_output.c - the driver's records of a run (driver_internal.h): the
 * observables of a state, the table row and the writers' snapshot of each
 * output time, the series times, the dip reference x_d of h_d_fixed, and the
 * run's start and end (wall and CPU time, peak memory).  driver.c explains
 * the time loop that calls them.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "driver_internal.h"
#include "sl_elastic.h"
#include "sl_error.h"
#include "sl_linear.h"
#include "sl_stencil.h"

static long peak_rss_kb(void)
{
  struct rusage ru;
  return getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : -1;
}

void driver_table_header(const sl_driver_opts *o)
{
  if (o->table)
    /* what each column is, with its unit: the width w, the solid's largest
     * displacement, the lowest surface on the thin side and the highest on
     * the thick side (series.csv's w_m, delta_max_m, h_dip_m, h_bump_m) */
    printf("%12s %12s %15s %15s %16s\n", "t [s]", "width w [um]", "max|delta| [nm]",
           "dip: min h [nm]", "bump: max h [nm]");
}

static void table_row(const sl_driver_opts *o, const sl_obs *ob)
{
  /* after a failed write (closed pipe, full disk) the table is lost but the
   * run goes on: its results are on disk; main reports the error at the end */
  if (!o->table || ferror(stdout)) return;
  if (o->progress) { /* clear the progress line so the row starts clean */
    fputs("\r\033[K", stderr);
    fflush(stderr);
  }
  /* an undefined observable (NaN: w of a profile without the crossings) is
   * "-", as it is an empty field in series.csv */
  const double v[5] = {ob->t, ob->w * 1e6, ob->delta_max * 1e9, ob->h_dip * 1e9, ob->h_bump * 1e9};
  const int width[5] = {12, 12, 15, 15, 16}, prec[5] = {4, 5, 5, 6, 6};
  for (int k = 0; k < 5; k++) {
    if (isfinite(v[k]))
      printf("%s%*.*g", k ? " " : "", width[k], prec[k], v[k]);
    else
      printf("%s%*s", k ? " " : "", width[k], "-");
  }
  printf("\n");
  fflush(stdout);
}

/* Observables of the fields in r->h, delta, thick at t, with the deck's
 * T_m4, tau and h_d_fixed (the rate: the caller, sl_observables_rate). */
int driver_observe(run *r, double t, sl_obs *ob)
{
  const sl_params *p = r->p;
  long n = r->g->n;
  const double *x = driver_centres(r);
  SL_TRY(sl_observables(p->order, n, x, r->g->dx, r->h, r->delta, r->thick, &r->scene, t, ob));
  ob->T_m4 = sl_params_levelling_T(p, t);
  ob->tau = p->substrate == SL_SUBSTRATE_RIGID ? NAN : 3.0 * p->mu * t / p->eta;
  if (t > 0.0 && isfinite(r->xd_ref)) {
    double xc = r->scene.x_c;
    ob->h_d_fixed = sl_observables_at(p->order, n, x, r->h,
                                      xc + (r->xd_ref - xc) * pow(t / r->t_ref, 1.0 / 6.0));
  }
  return SL_OK;
}

/* ob to the writers: a snapshot with the fields and a table row (profile),
 * or a series.csv row only. */
int driver_emit(run *r, const sl_obs *ob, int profile)
{
  /* no writer: a run without output directory (the scene report's runs) */
  if (!profile) return r->W ? sl_writer_series(r->W, ob) : SL_OK;
  sl_snapshot s = {ob->t, r->g->n, driver_centres(r), r->h, r->delta, r->us, r->pr};
  if (r->W) SL_TRY(sl_writer_snapshot(r->W, &s, ob));
  table_row(r->o, ob);
  return SL_OK;
}

/* dh/dt into r->hdot from dDelta/dt: the map of h - h0 = F Delta applied
 * to the rate; NULL when that map is not linear (nonlinear wall shear).
 * driver_surface_map (driver_internal.h) is the same map, for any change
 * of Delta (the driver's local error estimate). */
static const double *surface_rate(run *r, const double *dDelta)
{
  long n = r->g->n;
  if (sl_film_wall_shear(r->F) == SL_WALL_SHEAR_NONLINEAR) return NULL;
  sl_elastic *E = sl_film_elastic(r->F);
  if (E && r->p->curvature == SL_CURVATURE_FULL) return NULL; /* w(Delta) is not linear */
  if (E)
    sl_elastic_fields(E, dDelta, r->hdot, NULL, NULL, NULL);
  else
    memcpy(r->hdot, dDelta, (size_t)n * sizeof *r->hdot);
  sl_stencil_to_points(r->p->order, r->hdot, r->hdot, n); /* as h itself (sl_film_fields) */
  return r->hdot;
}

const double *driver_surface_map(run *r, const double *dDelta) { return surface_rate(r, dDelta); }

/* The film's derived fields at state Delta (time t, rate dDelta or NULL),
 * then emit at the reported time t_rep. */
int driver_snapshot(run *r, double t_rep, const double *Delta, const double *dDelta, int profile)
{
  sl_film_fields(r->F, Delta, r->h, r->delta, r->us, r->pr, r->thick);
  sl_obs ob;
  SL_TRY(driver_observe(r, t_rep, &ob));
  sl_observables_rate(driver_centres(r), r->h, dDelta ? surface_rate(r, dDelta) : NULL, &ob);
  return driver_emit(r, &ob, profile);
}

/* The reference dip position of h_d_fixed (see the top of the file):
 * r->xd_ref (NaN when there is none), r->t_ref. */
int driver_dip_reference(run *r)
{
  const sl_params *p = r->p;
  long n = r->g->n;
  r->xd_ref = NAN;
  r->t_ref = p->n_outputs ? p->t_out[p->n_outputs - 1] : NAN;
  if (p->initial != SL_INITIAL_STEP || !(r->t_ref > 0.0)) return SL_OK;
  sl_linear *L = NULL;
  double *xq = malloc((size_t)n * sizeof *xq), *hl = malloc((size_t)n * sizeof *hl);
  int rc = SL_OK;
  if (!xq || !hl) {
    SL_FAIL(rc, done, SL_ERR_NOMEM, "out of memory");
  }
  for (long i = 0; i < n; i++) xq[i] = r->g->x[i] - p->x_step;
  if ((rc = sl_linear_create(&L, p)) < 0) goto done;
  if ((rc = sl_linear_eval(L, r->t_ref, n, xq, hl, NULL, NULL, NULL)) < 0) {
    /* a domain too long for the quadrature: no reference, h_d_fixed empty */
    if (rc != SL_ERR_NOMEM) rc = SL_OK;
    goto done;
  }
  sl_obs ob;
  if ((rc = sl_observables(p->order, n, r->g->x, r->g->dx, hl, hl, hl, &r->scene, r->t_ref, &ob)) <
      0)
    goto done;
  r->xd_ref = ob.x_dip;
done:
  sl_linear_destroy(&L);
  free(xq);
  free(hl);
  return rc;
}

/* The series.csv-only times strictly between lo and hi (hi excluded, and
 * any within 1e-12 of it, which the output at hi stands for): the first
 * index from *ks on; returns the time or NaN when there is none. */
double driver_next_series_time(const sl_params *p, long *ks, double lo, double hi)
{
  for (; *ks < p->series_count; ++*ks) {
    double ts = sl_params_series_time(p, *ks);
    if (!(ts > lo)) continue;
    if (ts < hi * (1.0 - 1e-12)) return ts;
    if (ts <= hi * (1.0 + 1e-12)) ++*ks; /* the output time itself */
    return NAN;
  }
  return NAN;
}

/* Start a run record; returns the CPU clock at the start. */
double driver_begin(run *r, const sl_params *p, const sl_driver_opts *o, sl_run_info *info,
                    const char *command)
{
  memset(r, 0, sizeof *r);
  r->p = p;
  r->o = o;
  r->wall0 = driver_now_s(CLOCK_MONOTONIC);
  memset(info, 0, sizeof *info);
  info->command = command;
  info->status = "ok";
  return driver_now_s(CLOCK_PROCESS_CPUTIME_ID);
}

/* Times and memory into info, then the writers' last step (on success,
 * failure or interruption alike).  Returns rc, or the writers' error. */
int driver_finish(run *r, sl_run_info *info, double cpu0, int rc, sl_run_info *info_out)
{
  r->finished = 1;
  info->wall_s = driver_now_s(CLOCK_MONOTONIC) - r->wall0;
  info->cpu_s = driver_now_s(CLOCK_PROCESS_CPUTIME_ID) - cpu0;
  info->peak_rss_kb = peak_rss_kb();
  int frc = r->W ? sl_writer_finish(r->W, r->p, info) : SL_OK;
  if (frc < 0 && rc == SL_OK) rc = frc;
  if (info_out) *info_out = *info;
  return rc;
}
