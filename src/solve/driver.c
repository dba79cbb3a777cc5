/*
 * driver.c - the time loop: CVODE BDF with Newton-Krylov (SPGMR, left
 * preconditioning with sl_precond) on the semi-discrete film equation, one
 * CVode(..., tout, CV_NORMAL) call per output time, each snapshot handed to
 * the observables and the writers (driver_output.c); the loop of the linear
 * solution is driver_linear.c, the shared state driver_internal.h.
 * A run starts from the deck's step at t = 0 or from a given state at t0
 * (a restart: the t0 state is the first block; --resume: the result so far
 * is kept by sl_writer_resume and continued after t0); CVODE starts afresh
 * there either way, so a continuation agrees with the uninterrupted run to
 * the tolerances, not bit for bit.
 *
 * Series rows without profiles ([time] series_first/last/count): CVode(...,
 * ts, CV_NORMAL) to each series time ts between the output times too; with
 * CV_NORMAL CVODE steps past ts and interpolates, so its steps (and the
 * profiles) are the same with or without them.  Each row's rate of the
 * surface comes from the interpolant's derivative, CVodeGetDky(k = 1) =
 * dDelta/dt, through the same linear map as h - h0 = F Delta
 * (sl_elastic_fields; h = h0 + Delta when rigid); with the nonlinear wall
 * shear that map is not linear and w_exponent is left empty.  The linear
 * solution's rate is a centred difference of the solution itself,
 * (h(t (1 + e)) - h(t (1 - e))) / (2 e t), e = 1e-3 (truncation ~e^2, 1e-6
 * relative), at the four cells of the width's crossings only.
 *
 * h_d_fixed: h at x_c + (x_d - x_c) (t / t_ref)^(1/6), the paper's fixed
 * position in x / t^(1/6).  The paper takes x_d where the global minimum of
 * the profile lies at the latest time of the levelling; a column written as
 * the run goes cannot wait for its end, so x_d is the surface dip of the
 * linear solution (same deck) at t_ref = the last output time, computed
 * before the run: the same position for a run and its `linear` companion.
 * A start other than the step (no linear reference by quadrature), or a
 * domain too long for the quadrature at t_ref: empty.
 *
 * Failure handling: a CVODE error stops the loop; the snapshots already
 * written stay (sl_writer_finish renames them into place) and summary.json
 * records the time, the flag and sentences saying what CVODE reported and
 * what to change (explain(): rupture only when the thinnest film of the
 * last accepted state is near zero).  A snapshot that cannot be written
 * (disk full) ends the run the same way, as "failed" with the reason.
 * SIGINT/SIGTERM/SIGHUP set a flag that the right-hand side reads: it
 * returns an unrecoverable error, CVODE stops at once and the run is marked
 * "interrupted".  SIGPIPE and SIGXFSZ are ignored: the write fails instead
 * (a table on a closed pipe stops being printed; main reports it).
 */
#include "driver_internal.h"
#include "progress.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sys/resource.h>
#include <time.h>

#include "sl_error.h"
#include "sl_film.h"
#include "sl_grid.h"
#include "sl_initial.h"
#include "sl_linear.h"
#include "sl_nvector.h"
#include "sl_observables.h"
#include "sl_precond.h"
#include "sl_restart.h"
#include "sl_stencil.h"
#include "sl_mem.h"

volatile sig_atomic_t driver_interrupted = 0;

static void on_signal(int sig)
{
  (void)sig;
  driver_interrupted = 1;
}

void sl_driver_install_signals(void)
{
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGHUP, &sa, NULL);
  signal(SIGPIPE, SIG_IGN);
  signal(SIGXFSZ, SIG_IGN);
}

double driver_now_s(clockid_t clk)
{
  struct timespec ts;
  clock_gettime(clk, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void progress(run *r, double t, int final)
{
  if (!r->o->progress) return;
  if (final) { /* the caller prints the summary: just erase the line */
    fputs("\r\033[K", stderr);
    fflush(stderr);
    return;
  }
  /* progress in log t (progress.h) from lo (progress_start) to the last
   * output time; the time left from the wall time spent since lo */
  double w = driver_now_s(CLOCK_MONOTONIC);
  const double *to = r->p->t_out;
  const size_t nout = r->p->n_outputs;
  if (w - r->t_last_progress < 0.2) return;
  r->t_last_progress = w;
  long steps = 0;
  if (r->cv) CVodeGetNumSteps(r->cv, &steps);
  double lo = r->prog_wall_lo > 0.0 ? r->prog_lo : 0.0;
  double hi = to[nout - 1];
  char left[32];
  sl_progress_duration(left, sizeof left,
                       r->prog_wall_lo > 0.0 ? sl_progress_left(t, lo, hi, w - r->prog_wall_lo)
                                             : NAN);
  fprintf(stderr, "\r\033[K  t = %-11.4g s  steps %-7ld %5.1f %% of log t  left %-9s wall %.2f s",
          t, steps, 100.0 * sl_progress_fraction(t, lo, hi), left, w - r->wall0);
  fflush(stderr);
}

/* The lower end of the progress in log t: the time of the first
 * right-hand side after CVODE's first accepted step (not the evaluations of
 * its initial step estimate, at times far below), or the first output time
 * if that is earlier.  A levelling run spends about as much wall time per
 * decade before the first output as after it (the default deck on 8192
 * cells: 0.27 s from 1e-3 s to 1 s, 0.60 s from 1 s to 1e5 s), so starting
 * at the first output would show 0 % for a large part of the run. */
static void progress_start(run *r, double t)
{
  long steps = 0;
  if (!r->cv || CVodeGetNumSteps(r->cv, &steps) != CV_SUCCESS || steps < 1) return;
  r->prog_lo = fmin(t, r->p->t_out[0]);
  r->prog_wall_lo = driver_now_s(CLOCK_MONOTONIC);
}

static int rhs(realtype t, N_Vector y, N_Vector ydot, void *ud)
{
  run *r = ud;
  if (driver_interrupted) return -1;
  if (r->o->progress && r->prog_wall_lo == 0.0) progress_start(r, t);
  if ((++r->rhs_calls & 63) == 0) progress(r, t, 0);
  sl_film_set_time(r->F, t);
  return sl_film_rhs(r->F, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

static int psetup(realtype t, N_Vector y, N_Vector fy, booleantype jok, booleantype *jcur,
                  realtype gamma, void *ud)
{
  (void)fy;
  run *r = ud;
  int cur = 0;
  sl_film_set_time(r->F, t);
  int rc = sl_precond_setup(r->P, N_VGetArrayPointer(y), gamma, jok, &cur);
  *jcur = cur ? SUNTRUE : SUNFALSE;
  return rc;
}

static int psolve(realtype t, N_Vector y, N_Vector fy, N_Vector rv, N_Vector zv, realtype gamma,
                  realtype delta, int lr, void *ud)
{
  (void)t;
  (void)y;
  (void)fy;
  (void)gamma;
  (void)delta;
  (void)lr;
  run *r = ud;
  return sl_precond_solve(r->P, N_VGetArrayPointer(rv), N_VGetArrayPointer(zv));
}

static int jtsetup(realtype t, N_Vector y, N_Vector fy, void *ud)
{
  run *r = ud;
  sl_film_set_time(r->F, t);
  sl_film_jtsetup(r->F, N_VGetArrayPointer(y), N_VGetArrayPointer(fy));
  return 0;
}

static int jtimes(N_Vector v, N_Vector Jv, realtype t, N_Vector y, N_Vector fy, void *ud,
                  N_Vector tmp)
{
  (void)t;
  (void)y;
  (void)fy;
  (void)tmp;
  run *r = ud;
  return sl_film_jtimes(r->F, N_VGetArrayPointer(v), N_VGetArrayPointer(Jv));
}

static void cv_err(int code, const char *module, const char *function, char *msg, void *ud)
{
  (void)code;
  run *r = ud;
  snprintf(r->cv_msg, sizeof r->cv_msg, "%s (%s): %s", function, module, msg);
}

/* The film counts as rupturing when its thinnest point at the last accepted
 * step is below this fraction of h1 (the thin side's thickness). */
#define RUPTURE_FRACTION 0.05

/* Sentences a person can act on, for a CVODE failure with this flag: what
 * CVODE reported, in words, then what to change.  Rupture is named only when
 * the thinnest film of the last accepted state Delta (what CVODE returns on
 * failure) approached zero; otherwise the refused trial states come from the
 * step-size control, and the tolerances are what to change. */
static void explain(const run *r, int flag, const double *Delta, char *buf, size_t n)
{
  const sl_params *p = r->p;
  double h0 = sl_params_h0(p), thin = INFINITY;
  for (long i = 0; i < r->g->n; i++) thin = fmin(thin, h0 + Delta[i]);
  /* A film that ruptures thins to zero; an accepted state far below zero (or
   * not finite) is the error control letting garbage through, not physics. */
  int garbage = !(thin >= -RUPTURE_FRACTION * p->h1);
  int rupture = !garbage && thin < RUPTURE_FRACTION * p->h1;
  char state[400];
  if (garbage)
    snprintf(state, sizeof state,
             "this is not a rupture: CVODE accepted a step to a state whose thinnest film is "
             "%.3g m (%.2g h1), far below zero, so the tolerances do not control the "
             "solution; %s",
             thin, thin / p->h1,
             p->atol > 1e-3 * p->h2 ? "[solver] atol is larger than 1e-3 h2: lower it (default "
                                      "1e-6 nm)"
                                    : "tighten rtol and atol");
  else if (rupture)
    snprintf(state, sizeof state,
             "the film is rupturing: its thinnest point is %.3g m (%.2g h1) at the last "
             "accepted step; a thinner h1, a larger h2 or a softer substrate is beyond this "
             "model, which has no disjoining pressure",
             thin, thin / p->h1);
  else if (p->atol > 1e-3 * p->h2)
    snprintf(state, sizeof state,
             "this is not a rupture (the thinnest film is %.3g m, %.2g h1, at the last accepted "
             "step): [solver] atol = %.3g m is %.3g h2 and lets CVODE try steps that take "
             "the thickness below zero; lower atol below 1e-3 h2 (default 1e-6 nm)",
             thin, thin / p->h1, p->atol, p->atol / p->h2);
  else
    snprintf(state, sizeof state,
             "this is not a rupture (the thinnest film is %.3g m, %.2g h1, at the last accepted "
             "step): the trial steps are too large for the solution; tighten rtol or atol, or "
             "raise cells if the deck warns of under-resolution",
             thin, thin / p->h1);
  sl_film_counters fc = r->F ? sl_film_get_counters(r->F) : (sl_film_counters){0, 0, 0};
  long refused = fc.recoverable, inner = fc.inner_fails;
  switch (flag) {
  case CV_TOO_MUCH_WORK:
    snprintf(buf, n,
             "CVODE took max_steps = %ld steps without reaching the next output time; raise "
             "[solver] max_steps or loosen rtol",
             p->max_steps);
    return;
  case CV_TOO_MUCH_ACC:
    snprintf(buf, n,
             "the requested accuracy is below what double precision can give; raise "
             "rtol or atol");
    return;
  case CV_ERR_FAILURE:
    snprintf(buf, n, "the local error test failed repeatedly at the smallest step size; %s", state);
    return;
  case CV_CONV_FAILURE:
  case CV_LSETUP_FAIL:
  case CV_LSOLVE_FAIL:
    snprintf(buf, n,
             "the Newton-Krylov iteration failed to converge repeatedly at the smallest step "
             "size (the preconditioner may be too weak: try [solver] prec_band or maxl); %s",
             state);
    return;
  case CV_FIRST_RHSFUNC_ERR:
    snprintf(buf, n,
             "the right-hand side could not be evaluated at the initial state (a thickness "
             "<= 0 or a value out of double range): check the deck's thicknesses and units");
    return;
  case CV_RHSFUNC_FAIL:
  case CV_REPTD_RHSFUNC_ERR:
  case CV_UNREC_RHSFUNC_ERR:
    snprintf(buf, n,
             "the right-hand side refused CVODE's trial states repeatedly (%ld refusals so "
             "far: a liquid thickness <= 0 or a non-finite value in a trial state, %ld drag "
             "solves that did not converge); %s",
             refused, inner, state);
    return;
  default:
    snprintf(buf, n, "CVODE failed");
    return;
  }
}

static void stats(run *r, sl_solver_stats *s)
{
  memset(s, 0, sizeof *s);
  if (!r->cv) return;
  CVodeGetNumSteps(r->cv, &s->steps);
  CVodeGetNumRhsEvals(r->cv, &s->rhs_evals);
  CVodeGetNumNonlinSolvIters(r->cv, &s->newton_iters);
  CVodeGetNumLinIters(r->cv, &s->krylov_iters);
  CVodeGetNumPrecEvals(r->cv, &s->prec_setups);
  CVodeGetNumPrecSolves(r->cv, &s->prec_solves);
  CVodeGetNumErrTestFails(r->cv, &s->err_test_fails);
  CVodeGetNumNonlinSolvConvFails(r->cv, &s->newton_conv_fails);
  CVodeGetNumLinConvFails(r->cv, &s->krylov_conv_fails);
  CVodeGetNumJtimesEvals(r->cv, &s->jtimes_evals);
  CVodeGetNumLinRhsEvals(r->cv, &s->rhs_evals_jtimes);
  s->jac_evals = r->P ? sl_precond_factorizations(r->P) : 0;
  sl_film_counters fc = r->F ? sl_film_get_counters(r->F) : (sl_film_counters){0, 0, 0};
  s->inner_iters = fc.inner_iters;
  s->rhs_recoverable = fc.recoverable;
  CVodeGetLastOrder(r->cv, &s->last_order);
  CVodeGetLastStep(r->cv, &s->last_step_s);
  CVodeGetActualInitStep(r->cv, &s->first_step_s);
}

/* The slice of r->work that holds ydot's, ele's and ewt's data (k = 0, 1, 2). */
static double *vector_slice(run *r, int k) { return r->work + (6 + k) * (size_t)r->g->n; }

int driver_alloc_fields(run *r, long n, size_t work)
{
  size_t len = 10 * (size_t)n; /* six fields, ydot, ele, ewt (vector_slice), the centres */
  if (work > len) len = work;
  if (!(r->work = malloc(len * sizeof(double))))
    SL_ERROR(SL_ERR_NOMEM, "out of memory for %ld-cell output fields", n);
  double **f[] = {&r->h, &r->delta, &r->us, &r->pr, &r->thick, &r->hdot};
  for (size_t k = 0; k < sizeof f / sizeof f[0]; k++) *f[k] = r->work + k * (size_t)n;
  return SL_OK;
}

const double *driver_centres(run *r)
{
  if (r->g->x) return r->g->x;
  double *x = r->work + 9 * (size_t)r->g->n;
  sl_grid_centres(r->g, x);
  return x;
}

/* An N_Vector like r->y (its operations) on slice k of r->work. */
static N_Vector work_vector(run *r, int k)
{
  N_Vector v = N_VCloneEmpty(r->y);
  if (v) N_VSetArrayPointer(vector_slice(r, k), v);
  return v;
}

void driver_free_run(run *r)
{
  if (r->cv) CVodeFree(&r->cv);
  if (r->LS) SUNLinSolFree(r->LS);
  if (r->y) N_VDestroy(r->y);
  if (r->ydot) N_VDestroy(r->ydot);
  if (r->ele) N_VDestroy(r->ele);
  if (r->ewt) N_VDestroy(r->ewt);
  SL_FREE_ALL(r->loc_m, r->loc_wrms, r->loc_steps);
  if (r->ctx) SUNContext_Free(&r->ctx);
  sl_writer_destroy(&r->W);
  sl_precond_destroy(&r->P);
  sl_film_destroy(&r->F);
  sl_grid_destroy(&r->g);
  free(r->work); /* the fields' and ydot's, ele's, ewt's data */
}

/* A failure after the writers opened (a snapshot that could not be written,
 * a library set-up, the linear evaluation): the output times so far are
 * kept and summary.json says "failed" with the recorded error as reason. */
int driver_finish_failed(run *r, sl_run_info *info, double cpu0, int rc, sl_run_info *info_out)
{
  static char why[2048];
  snprintf(why, sizeof why, "%s", sl_error_message());
  info->status = "failed";
  info->message = why;
  if (r->cv) {
    info->has_stats = 1;
    stats(r, &info->stats);
  }
  rc = driver_finish(r, info, cpu0, rc, info_out);
  return rc;
}

/* CVODE's own estimate of its time error at output k, just returned from
 * CVode: the local error estimate of its last step (CVodeGetEstLocalErrors,
 * in Delta) mapped to h as the rate is (surface_rate's map, linear; not
 * with the nonlinear wall shear), max over x; its WRMS norm with CVODE's
 * weights (CVodeGetErrWeights: 1 is the tolerance); the steps since the
 * previous output.  A local error, not the global one: summary.json says
 * so ("time_error"), and docs/accuracy.md compares it with the measured
 * time error.  Uses r->hdot as scratch (after the snapshot). */
static void time_error_at(run *r, size_t k)
{
  long n = r->g->n, steps = 0;
  if (!r->ele || CVodeGetEstLocalErrors(r->cv, r->ele) != CV_SUCCESS ||
      CVodeGetErrWeights(r->cv, r->ewt) != CV_SUCCESS)
    return;
  CVodeGetNumSteps(r->cv, &steps);
  const double *e = N_VGetArrayPointer(r->ele), *w = N_VGetArrayPointer(r->ewt);
  double s2 = 0.0;
  for (long i = 0; i < n; i++) s2 += (e[i] * w[i]) * (e[i] * w[i]);
  r->loc_wrms[k] = sqrt(s2 / (double)n);
  r->loc_steps[k] = (double)(steps - r->steps_prev);
  r->steps_prev = steps;
  const double *dh = driver_surface_map(r, e);
  if (!dh) return;
  double m = 0.0;
  for (long i = 0; i < n; i++) m = fmax(m, fabs(dh[i]));
  r->loc_m[k] = m;
}

/* The vectors and per-output arrays of time_error_at, info pointed at them. */
static int time_error_alloc(run *r, sl_run_info *info)
{
  size_t m = r->p->n_outputs;
  r->ele = work_vector(r, 1);
  r->ewt = work_vector(r, 2);
  r->loc_m = malloc(m * sizeof *r->loc_m);
  r->loc_wrms = malloc(m * sizeof *r->loc_wrms);
  r->loc_steps = malloc(m * sizeof *r->loc_steps);
  if (!r->ele || !r->ewt || !r->loc_m || !r->loc_wrms || !r->loc_steps)
    SL_ERROR(SL_ERR_NOMEM, "out of memory");
  for (size_t k = 0; k < m; k++) r->loc_m[k] = r->loc_wrms[k] = r->loc_steps[k] = NAN;
  info->n_time_error = m;
  info->local_error_m = r->loc_m;
  info->local_error_wrms = r->loc_wrms;
  info->steps_between = r->loc_steps;
  return SL_OK;
}

/* CVODE (BDF, SPGMR with our preconditioner and J v) on r->y from t0. */
static int solver_create(run *r, double t0)
{
  const sl_params *p = r->p;
  int rc = SL_OK;
  r->cv = CVodeCreate(CV_BDF, r->ctx);
  if (!r->cv) SL_ERROR(SL_ERR_LIB, "CVodeCreate failed");
  SL_LIBCALL(rc, cleanup, CVodeSetErrHandlerFn(r->cv, cv_err, r),
             "CVODE set-up: CVodeSetErrHandlerFn");
  SL_LIBCALL(rc, cleanup, CVodeInit(r->cv, rhs, t0, r->y), "CVODE set-up: CVodeInit");
  SL_LIBCALL(rc, cleanup, CVodeSStolerances(r->cv, p->rtol, p->atol),
             "CVODE set-up: CVodeSStolerances");
  SL_LIBCALL(rc, cleanup, CVodeSetUserData(r->cv, r), "CVODE set-up: CVodeSetUserData");
  SL_LIBCALL(rc, cleanup, CVodeSetMaxNumSteps(r->cv, p->max_steps),
             "CVODE set-up: CVodeSetMaxNumSteps");
  r->LS = SUNLinSol_SPGMR(r->y, SUN_PREC_LEFT, p->maxl, r->ctx);
  if (!r->LS) SL_ERROR(SL_ERR_LIB, "SUNLinSol_SPGMR failed");
  SL_LIBCALL(rc, cleanup, CVodeSetLinearSolver(r->cv, r->LS, NULL),
             "CVODE set-up: CVodeSetLinearSolver");
  SL_LIBCALL(rc, cleanup, CVodeSetPreconditioner(r->cv, psetup, psolve),
             "CVODE set-up: CVodeSetPreconditioner");
  SL_LIBCALL(rc, cleanup, CVodeSetEpsLin(r->cv, p->epslin), "CVODE set-up: CVodeSetEpsLin");
  if (!p->jtimes_dq)
    SL_LIBCALL(rc, cleanup, CVodeSetJacTimes(r->cv, jtsetup, jtimes),
               "CVODE set-up: CVodeSetJacTimes");
cleanup:
  return rc;
}

/* The initial layer of the fourth-order scheme from the sharp step.
 *
 * Why: the step's width grows from zero, so for a while it is narrower
 * than a cell.  Whatever a grid does to the liquid in that time it does at
 * its own scale, and what it moves wrongly across the step (a dipole of
 * size ~ h2 dx^2) stays in the long waves, which decay only as the profile
 * itself does: at order 4 the run then converges at order 2 at every later
 * time (the default deck, h: 6.2e-7, 1.6e-7, 4.1e-8 h2 at 1000 s on 2048,
 * 4096, 8192 cells).  What: the first instants are run on a grid
 * R = [grid] initial_layer times finer (the same scheme, the step's
 * alias-free start on that grid), then the fine cell averages are averaged
 * over each coarse cell (the grids nest: this is the exact coarse cell
 * average of the fine state, so mass is exact) and the run continues on
 * its own grid.  The dipole is then the fine grid's, R^2 smaller.  When:
 * at t_end = half the first output (or series) time, so that no output
 * falls into the layer.  (A t_end from the resolution, when the linearised
 * rate of a wavelength of a few coarse cells reaches 1/t, would be cheaper
 * on fine grids; not built.)
 *
 * Only at order 4, from the step, at t = 0, with R >= 2.  info gets the
 * layer's statistics; *t0 becomes t_end and Delta the coarse state there. */
static int initial_layer(run *r, double *Delta, double *t0, sl_run_info *info)
{
  const sl_params *p = r->p;
  int refine = p->layer_refine;
  if (p->order != 4 || p->initial != SL_INITIAL_STEP || refine < 2) return SL_OK;
  long n = p->cells, nf = n * refine;
  double t_end = 0.5 * p->t_out[0];
  if (!isnan(p->series_first)) t_end = fmin(t_end, 0.5 * p->series_first);

  sl_params pf = *p;
  pf.cells = nf;
  sl_driver_opts of = *r->o; /* its progress line shows the fine grid's t and steps */
  double w0 = driver_now_s(CLOCK_MONOTONIC);
  run F = {0};
  F.p = &pf;
  F.o = &of;
  F.ctx = r->ctx;
  F.wall0 = r->wall0;
  double t = 0.0;
  int rc;
  if ((rc = sl_grid_create(&F.g, nf, p->xmin, p->xmax)) < 0) goto done;
  if ((rc = sl_film_create(&F.F, &pf, F.g)) < 0) goto done;
  if ((rc = sl_precond_create(&F.P, F.F, sl_precond_band(&pf), NULL)) < 0) goto done;
  F.y = N_VNew_Serial(nf, r->ctx);
  if (!F.y) {
    SL_FAIL(rc, done, SL_ERR_NOMEM, "N_VNew_Serial failed");
  }
  double *Df = N_VGetArrayPointer(F.y), tdummy;
  if ((rc = sl_initial_state(&pf, F.g, Df, &tdummy, NULL)) < 0) goto done;
  if ((rc = solver_create(&F, 0.0)) < 0) goto done;
  int flag = CVode(F.cv, t_end, F.y, &t, CV_NORMAL);
  if (flag < 0) {
    char *name = CVodeGetReturnFlagName(flag);
    rc = SL_SET(driver_interrupted ? SL_ERR_INTERRUPTED : SL_ERR_SOLVER,
                "the solver failed in the initial layer (%ld cells, to t = %g s) "
                "at t = %g s (%s): %s",
                nf, t_end, t, name ? name : "?", F.cv_msg);
    free(name);
    goto done;
  }
  for (long i = 0; i < n; i++) {
    double s = 0.0;
    for (long k = 0; k < refine; k++) s += Df[i * refine + k];
    Delta[i] = s / (double)refine;
  }
  stats(&F, &info->layer);
  info->layer_cells = nf;
  info->layer_t_s = t_end;
  info->layer_wall_s = driver_now_s(CLOCK_MONOTONIC) - w0;
  *t0 = t_end;
done:
  if (F.cv) CVodeFree(&F.cv);
  if (F.LS) SUNLinSolFree(F.LS);
  if (F.y) N_VDestroy(F.y);
  sl_precond_destroy(&F.P);
  sl_film_destroy(&F.F);
  sl_grid_destroy(&F.g);
  return rc;
}

int sl_driver_run(const sl_params *p, const sl_driver_opts *o, sl_run_info *info_out)
{
  run R, *r = &R;
  sl_run_info info;
  double cpu0 = driver_begin(r, p, o, &info, "run");
  int rc = SL_OK;

  long n = p->cells;
  SL_CHECK(rc, cleanup, sl_grid_create(&r->g, n, p->xmin, p->xmax));
  SL_CHECK(rc, cleanup, sl_film_create(&r->F, p, r->g));
  int band = sl_precond_band(p);
  SL_CHECK(rc, cleanup, driver_alloc_fields(r, n, sl_precond_work_size(r->F, band)));
  SL_CHECK(rc, cleanup, sl_precond_create(&r->P, r->F, band, r->work));
  double t0 = o->Delta0 ? o->t0_s : 0.0;
  if (o->outdir &&
      (rc = o->resume ? sl_writer_resume(&r->W, o->outdir, p, "run", t0, o->resume_deck)
                      : sl_writer_open(&r->W, o->outdir, p, "run")) < 0)
    goto cleanup;

  if (SUNContext_Create(NULL, &r->ctx) < 0) {
    SL_FAIL(rc, cleanup, SL_ERR_LIB, "SUNContext_Create failed");
  }
  r->y = N_VNew_Serial(n, r->ctx);
  if (!r->y) {
    SL_FAIL(rc, cleanup, SL_ERR_NOMEM, "N_VNew_Serial failed");
  }
  sl_nvector_optimize(r->y); /* before CVODE clones it */
  r->ydot = work_vector(r, 0);
  if (!r->ydot) {
    SL_FAIL(rc, cleanup, SL_ERR_NOMEM, "N_VCloneEmpty failed");
  }
  double *Delta = N_VGetArrayPointer(r->y), t_init = 0.0;
  /* The deck's starting state, and the scene the observables measure from;
   * with o->Delta0 (a restart read by the caller, --resume) only the scene,
   * which for a restart reads nothing: its source is not read again (it
   * may be gone, or be the output directory the writer just cleared). */
  rc = o->Delta0 ? sl_initial_frame(p, r->g, &r->scene)
                 : sl_initial_state(p, r->g, Delta, &t_init, &r->scene);
  if (rc < 0) goto cleanup;
  info.scale_m = r->scene.scale;
  info.centre_m = r->scene.x_c;
  if (o->Delta0)
    memcpy(Delta, o->Delta0, (size_t)n * sizeof *Delta);
  else
    t0 = t_init;

  SL_CHECK(rc, cleanup, driver_dip_reference(r));

  driver_table_header(o);
  if (!o->resume) {
    /* the rate at the start: the right-hand side itself (t0 > 0: a restart) */
    double *dD = N_VGetArrayPointer(r->ydot);
    sl_film_set_time(r->F, t0);
    int frc = t0 > 0.0 ? sl_film_rhs(r->F, Delta, dD) : 1;
    SL_CHECK(rc, cleanup, driver_snapshot(r, t0, Delta, frc == 0 ? dD : NULL, 1));
  }

  /* the centres only at the output times from here on, in the work block
   * (driver_centres): n doubles fewer while CVODE runs */
  sl_grid_drop_centres(r->g);
  if (!o->Delta0 && t0 == 0.0 && (rc = initial_layer(r, Delta, &t0, &info)) < 0) goto cleanup;
  SL_CHECK(rc, cleanup, solver_create(r, t0));
  SL_CHECK(rc, cleanup, time_error_alloc(r, &info));

  double t = t0;
  info.t_reached_s = t0;
  long ks = 0;     /* the next series.csv-only time */
  int profile = 1; /* this step's target is output time k (else a series time) */
  for (size_t k = 0; k < p->n_outputs; k += (size_t)profile) {
    profile = 1;
    if (p->t_out[k] <= t0) continue; /* before the start */
    double ts = driver_next_series_time(p, &ks, fmax(t, t0), p->t_out[k]);
    profile = isnan(ts);
    double tout = profile ? p->t_out[k] : ts;
    int flag = CVode(r->cv, tout, r->y, &t, CV_NORMAL);
    if (flag < 0) {
      info.t_reached_s = t;
      if (driver_interrupted) {
        info.status = "interrupted";
        info.message = "interrupted by a signal; the output times completed before it are "
                       "on disk (softlevel run DECK -o DIR --resume continues the run)";
        rc = SL_ERR_INTERRUPTED;
        SL_SET(rc, "interrupted at t = %g s (--resume continues from the last output time)", t);
      } else {
        char *name = CVodeGetReturnFlagName(flag);
        static char sentence[2560];
        /* time and flag first, then the advice as its own sentence, so that
         * "... or loosen rtol" is not read as "rtol at t = ..." */
        char why[768];
        explain(r, flag, Delta, why, sizeof why);
        snprintf(sentence, sizeof sentence,
                 "the solver failed at t = %.6g s on the way to the output time %.6g s "
                 "(%s): %s. CVODE said: %s%s",
                 t, tout, name ? name : "?", why, r->cv_msg,
                 o->outdir ? " (softlevel run DECK -o DIR --resume continues from the last "
                             "output time, and may take a changed " SL_RESUME_MAY_CHANGE_TEXT ")"
                           : "");
        info.status = "failed";
        info.message = sentence;
        info.cvode_flag = flag;
        static char flagname[64];
        snprintf(flagname, sizeof flagname, "%s", name ? name : "?");
        info.cvode_flag_name = flagname;
        free(name);
        rc = SL_SET(SL_ERR_SOLVER, "%s", sentence);
      }
      break;
    }
    info.t_reached_s = t;
    progress(r, t, 0);
    /* the rate at the time CVODE returned (within its last step) */
    int drc = CVodeGetDky(r->cv, t, 1, r->ydot);
    /* CVODE returns tout up to round-off (1e8 s came back as 100000000.00000018):
     * report the requested time. */
    if ((rc = driver_snapshot(r, tout, Delta,
                              drc == CV_SUCCESS ? N_VGetArrayPointer(r->ydot) : NULL, profile)) < 0)
      goto cleanup;
    if (!profile) ks++; /* and the output time k is still ahead */
    if (profile) time_error_at(r, k);
    if (profile && o->h_out) memcpy(o->h_out + k * (size_t)n, r->h, (size_t)n * sizeof *r->h);
    if (profile && o->delta_out)
      memcpy(o->delta_out + k * (size_t)n, r->delta, (size_t)n * sizeof *r->delta);
  }
  progress(r, t, 1);
  if (rc == SL_OK && o->finish_hook && (rc = o->finish_hook(o->hook_ud, p, &info)) < 0)
    goto cleanup;

  info.has_stats = 1;
  stats(r, &info.stats);
  rc = driver_finish(r, &info, cpu0, rc, info_out);

cleanup:
  if (r->W && !r->finished) rc = driver_finish_failed(r, &info, cpu0, rc, info_out);
  driver_free_run(r);
  return rc;
}
