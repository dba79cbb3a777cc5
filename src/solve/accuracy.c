/*
 * accuracy.c - runs that meet a requested accuracy and the a-posteriori
 * error estimate (sl_accuracy.h; docs/accuracy.md).
 *
 * Errors are max over x of |h - h_exact| at each output time, in units of
 * h2.  h is compared as cell averages, whose restriction R to a grid of half
 * the cells is exact (the average of each pair of cells): the profiles of
 * order 2 are cell averages, those of order 4 point values at the centres,
 * turned back into averages by sl_stencil_to_averages (the exact inverse of
 * what the writer did; an error in averages and in point values differ by
 * dx^2/24 times its second difference, a relative O(dx^2)).
 *
 * The estimate of a run h_N of N cells at rtol: three runs at rtol/TIGHT on
 * N/8, N/4 and N/2 cells (their time error a tenth of the run's or less).
 * At each output time, on those grids the grid error is e_M = K M^-q, so
 *   D_lo = R h_{N/4} - h_{N/8},  D_hi = R h_{N/2} - h_{N/4}  (fields),
 *   q = log2(max|D_lo| / max|D_hi|)                 the observed order,
 * held in [Q_MIN, order + 2], and
 * "asymptotic" in the summary when q was inside it and the N/8 grid resolves
 * the first output's levelling width w1 (resolving_dx; otherwise the
 * estimate is a guess), and
 *   e_{N/2} = -D_hi/(2^q - 1),   u = h_{N/2} + P D_hi/(2^q - 1)
 * the extrapolated solution on the N/2 grid (P: linear interpolation of
 * D_hi's cell values to the cells of N/2, second order, D_hi being smooth).
 * The run's grid share is e_N = 2^-q e_{N/2} (grid_h2 = max|e_N|/h2).  Its
 * time share is what R h_N - u has beyond it that u's own uncertainty does
 * not explain:
 *   time_h2 = max(0, max|R h_N - u - R e_N| - max|e_{N/2}|)/h2,
 *   error_h2 = grid_h2 + time_h2.
 * Measured on the run, not assumed: CVODE's error at an output time varies
 * by more than 3x from one grid to another (hard/very_stiff, rtol 1e-4:
 * 6.7e-5 h2 at 2048 cells, 1.8e-4 at 8192), so only the run itself shows
 * its own; but where the observed order changes between the grids (the
 * default deck at t = 1 s from dx = w1: 2.5, 3.7, 2.3 from 826 to 6608
 * cells) u is off by up to its correction, and that part of the remainder
 * is not the run's (estimate_at).
 *
 * Planning [solver] accuracy = X:
 *   budget. CPU cost ~ N^1.1 (N log N over 2048 to 262144 cells) and ~
 *           rtol^-B (B = 0.1: rtol 1e-3 -> 1e-6 doubles the cost at 2048
 *           cells, 1e-4 -> 1e-6 is 1.65x at 8192, the measurements),
 *           with N ~ Xg^-1/q.  Minimising Xg^-(1.1/q) Xt^-B with Xg + Xt = X
 *           gives Xt/Xg = B q/1.1: about 0.2 of the budget for time at
 *           q = 2.25.
 *   pilots. N0, 2 N0, 4 N0 cells at rtol0/TIGHT and (unless "same grid"
 *           below) N0 at rtol0 = Xt/0.5
 *           (0.5: the upper end of CVODE's error per rtol on the default
 *           deck).  N0 is the larger of the cells that resolve the first
 *           output's levelling width (resolving_dx: dx = w1) and an eighth
 *           of the cells the law of rtol = auto (sl_grid_error) predicts
 *           for Xg.
 *   same grid. The three pilots at rtol0/TIGHT run first.  When their
 *           Richardson grid error of 4 N0 is within Xg at every output time
 *           (N_k <= 4 N0 below), the run is on 4 N0 cells at rtol0: the
 *           pilots are its estimate's runs on cells/4, cells/2 and cells,
 *           the grid share is that Richardson error of 4 N0 (e_{N/2} above
 *           with N/2 the run's own grid) and the time share the run against
 *           the 4 N0 pilot, on the same grid (its time error a tenth of the
 *           run's or less).  No fourth pilot, no floor of 8 resolving grids:
 *           the estimate's coarsest grid is N0, which resolves w1.
 *   choice. At each output time the pilots' order q_k and the grid error
 *           e_k of 4 N0 (Richardson, as above) give N_k = 4 N0 (e_k/Xg)^(1/q_k);
 *           N = max N_k, and at least 8 times the cells with resolving_dx, so
 *           that the estimate's coarsest grid N/8 resolves the first output
 *           (an X that fewer cells would meet gets a more accurate run).  The pilots' time error per rtol c (N0 at rtol0
 *           against rtol0/TIGHT) gives rtol = Xt/c (held in [rtol0/30,
 *           3 rtol0]).  When 8 N0 meets X and costs no more than N and its
 *           estimate runs (N <= 8 N0 <= 2.1 N) and rtol >= rtol0, the run is 8 N0
 *           at rtol0 and the pilots are its estimate runs; otherwise N is
 *           rounded up to 16 times a number with no prime factor above 7
 *           (smooth(): FFTW is 2x slower on 6608 = 16 x 7 x 59 cells than
 *           on 6720) and the estimate runs are made; N0 is even and smooth
 *           too, so every grid of a plan is.
 *   parity. The grids nest, but where the step falls in a cell of the
 *           coarsest changes its projection error: on the default deck (the
 *           step at the domain's middle) N = 5780 made N/4 = 1445 odd, the
 *           step mid-cell there and on a face of the finer grids, and the
 *           observed order at t = 1 s came out 1.44 instead of about 2.2.  So
 *           every grid has an even number of cells (N0 even, N a multiple of
 *           16): the middle is a face of each.
 */
#include "sl_accuracy.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cJSON.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_grid_error.h"
#include "sl_stencil.h"

#define Q_MIN 1.0 /* observed orders held in [Q_MIN, order + 2] */
#define REUSE_COST                                                                                 \
  2.1 /* a run of N plus its estimate runs (N/8..N/2 at rtol/TIGHT), in runs of N */
#define COST_CELLS 1.1    /* CPU ~ N^COST_CELLS */
#define COST_RTOL 0.1     /* CPU ~ rtol^-COST_RTOL */
#define TIME_PER_RTOL 0.5 /* the pilots' first guess of CVODE's error per rtol */
#define TIGHT 10.0        /* the time error's reference run is at rtol/TIGHT */
#define MAX_CELLS 1048576 /* [grid] cells' upper end (deck_keys.c) */

typedef struct {
  long n;
  double rtol;
  double *h; /* n_outputs x n, m (NaN: not computed) */
  double cpu_s;
} grid_run;

struct sl_accuracy {
  sl_params q; /* the final run's parameters */
  int planned;
  double X, Xg, Xt; /* h2: requested, grid and time budgets */
  grid_run pil[4];  /* N0, 2N0, 4N0 at rtol0/TIGHT, N0 at rtol0 */
  double rtol0;
  long pilot_cells[3];
  double pilot_q, pilot_t, pilot_e; /* order, time, error of 4N0 where N was set */
  double c_time;                    /* measured time error per rtol */
  double *t_rtol;  /* per output: the pilots' time error per rtol, h2 (NULL: no pilots) */
  grid_run est[3]; /* N/8, N/4, N/2 (same_grid: N/4, N/2, N) at rtol/TIGHT */
  int est_from_pilots;
  int same_grid;   /* the run is on the finest pilot's grid (est[2]: its cells, rtol/TIGHT) */
  int resolved;    /* the estimate's coarsest grid resolves w1 (resolves()) */
  double *h_final; /* n_outputs x N */
  double max_est;  /* h2 */
  double cpu_s;    /* the pilots and the estimate runs */
  char line[768];
  char *json;
};

static double cpu_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void run_free(grid_run *g)
{
  free(g->h);
  g->h = NULL;
}

/* The outputs of g (point values with order 4) as cell averages, in place. */
static int to_averages(const sl_params *p, grid_run *g)
{
  for (size_t k = 0; k < p->n_outputs; k++)
    if (sl_stencil_to_averages(p->order, g->h + k * (size_t)g->n, g->h + k * (size_t)g->n, g->n) <
        0)
      SL_ERROR(SL_ERR_NOMEM, "out of memory");
  return SL_OK;
}

/* p's physics on n cells at rtol, in-process; h at every output time, as
 * cell averages. */
static int run_grid(const sl_params *p, long n, double rtol, grid_run *g)
{
  sl_params q = *p; /* shares p's times and paths (sl_params.h) */
  q.cells = n;
  q.rtol = rtol;
  q.rtol_auto = 0;
  g->n = n;
  g->rtol = rtol;
  size_t m = p->n_outputs * (size_t)n;
  g->h = malloc(m * sizeof *g->h);
  if (!g->h) SL_ERROR(SL_ERR_NOMEM, "out of memory for a %ld-cell pilot run", n);
  for (size_t i = 0; i < m; i++) g->h[i] = NAN;
  sl_driver_opts o;
  memset(&o, 0, sizeof o);
  o.h_out = g->h;
  double c0 = cpu_now();
  int rc = sl_driver_run(&q, &o, NULL);
  g->cpu_s = cpu_now() - c0;
  if (rc == SL_ERR_SOLVER)
    return SL_SET(rc, "a pilot or error-estimate run (%ld cells, rtol %.3g) failed: %s", n, rtol,
                  sl_error_message());
  if (rc == SL_OK) rc = to_averages(p, g);
  return rc;
}

/* max over the coarse cells of |R fine - coarse| at output k (fine has 2
 * coarse->n cells), m; NaN when either is missing. */
static double restricted_diff(const grid_run *fine, const grid_run *coarse, size_t k)
{
  const double *hf = fine->h + k * (size_t)fine->n, *hc = coarse->h + k * (size_t)coarse->n;
  double m = 0.0;
  for (long i = 0; i < coarse->n; i++) {
    double d = fabs(0.5 * (hf[2 * i] + hf[2 * i + 1]) - hc[i]);
    if (isnan(d)) return NAN;
    m = fmax(m, d);
  }
  return m;
}

/* same-grid difference, m */
static double same_diff(const grid_run *a, const grid_run *b, size_t k)
{
  const double *ha = a->h + k * (size_t)a->n, *hb = b->h + k * (size_t)b->n;
  double m = 0.0;
  for (long i = 0; i < a->n; i++) {
    double d = fabs(ha[i] - hb[i]);
    if (isnan(d)) return NAN;
    m = fmax(m, d);
  }
  return m;
}

/* Richardson from the three grids at output k: the finest one's grid error
 * (m) and the observed order (raw, before holding it in [Q_MIN, qmax]). */
static double richardson(const grid_run *g1, const grid_run *g2, const grid_run *g3, size_t k,
                         double qmax, double *q_raw, double *q_used)
{
  double d_lo = restricted_diff(g2, g1, k), d_hi = restricted_diff(g3, g2, k);
  double q = d_lo > 0 && d_hi > 0 ? log2(d_lo / d_hi) : NAN;
  *q_raw = q;
  double qu = isnan(q) ? qmax : fmin(qmax, fmax(Q_MIN, q));
  *q_used = qu;
  return d_hi / (pow(2.0, qu) - 1.0);
}

/* The cell size, in levelling widths w1 of the first output, from which on
 * the estimate's coarsest grid (and the pilots) count as resolved: dx = w1
 * (256 cells on the default deck, dx = 3.2 w1, show order 1.3; the estimate
 * from 826 cells, dx = w1, is within 2.6x of the true error).  Order 4 used
 * dx = w1/2 here while its estimate took the run against the extrapolated
 * solution (from dx = w1 that was 8-9x the true error at t1, the observed
 * order changing between the grids); the estimate now adds the grid share
 * and the pilots' measured time error instead (estimate_at), within 2x from
 * dx = w1 on the default deck, and w1/2 made every plan's run 8 x 2 L/w1
 * cells (13216 on the default deck, the 9x). */
static double resolving_dx(const sl_params *p) { return sl_params_levelling_width(p, p->t_out[0]); }

/* Does a grid of n cells resolve the first output's levelling width? */
static int resolves(const sl_params *p, long n)
{
  return (p->xmax - p->xmin) / (double)n <= resolving_dx(p) * (1.0 + 1e-12);
}

static double qmax_of(const sl_params *p) { return (double)sl_params_order(p) + 2.0; }

/* The smallest m >= n whose only prime factors are 2, 3, 5 and 7: FFTW's
 * transforms of the elastic layer are fast on those lengths and several
 * times slower on a large prime factor (the default deck at 6608 = 16 x 7
 * x 59 cells: 1.23 s CPU at rtol 2e-6, at 6720 = 2^6 x 3 x 5 x 7: 0.61 s;
 * docs/accuracy.md).  Every grid of a plan is this times a power of 2. */
static long smooth(long n)
{
  static const long f[] = {2, 3, 5, 7};
  for (long m = n > 1 ? n : 1;; m++) {
    long k = m;
    for (int i = 0; i < 4; i++)
      while (k % f[i] == 0) k /= f[i];
    if (k == 1) return m;
  }
}

int sl_accuracy_plan(sl_accuracy **out, const sl_params *p, sl_params *q)
{
  *out = NULL;
  if (!(p->accuracy > 0)) SL_ERROR(SL_ERR_INVALID, "sl_accuracy_plan: no [solver] accuracy");
  sl_accuracy *a = calloc(1, sizeof *a);
  if (!a) SL_ERROR(SL_ERR_NOMEM, "out of memory");
  int rc = SL_OK;
  double c0 = cpu_now();
  const double h2 = p->h2, X = p->accuracy, qmax = qmax_of(p);
  double q_law;
  sl_params t = *p;
  t.cells = 2048;
  double e_law = sl_grid_error(&t, &q_law); /* at 2048 cells */
  a->X = X;
  a->Xt = X * (COST_RTOL * q_law / COST_CELLS) / (1.0 + COST_RTOL * q_law / COST_CELLS);
  a->Xg = X - a->Xt;
  a->rtol0 = fmax(1e-12, fmin(0.1, a->Xt / TIME_PER_RTOL));
  double L = p->xmax - p->xmin;

  double n_law = 2048.0 * pow(e_law / a->Xg, 1.0 / q_law);
  double floor_cells = ceil(L / resolving_dx(p)); /* dx = w1 */
  double n0 = fmax(32.0, fmax(floor_cells, ceil(n_law / 8.0)));
  if (8.0 * n0 > MAX_CELLS) n0 = MAX_CELLS / 8;
  long N0 = 2 * smooth((long)ceil(n0 / 2.0)); /* even ("parity" above), FFT-friendly */
  long nn[4] = {N0, 2 * N0, 4 * N0, N0};
  memcpy(a->pilot_cells, nn, sizeof a->pilot_cells);
  for (int i = 0; i < 3 && rc == SL_OK; i++) rc = run_grid(p, nn[i], a->rtol0 / TIGHT, &a->pil[i]);
  if (rc < 0) goto fail;

  /* the cells */
  double N = 0.0, tmax = 0.0;
  for (size_t k = 0; k < p->n_outputs; k++) {
    double qr, qu;
    double e = richardson(&a->pil[0], &a->pil[1], &a->pil[2], k, qmax, &qr, &qu) / h2;
    double nk = 4.0 * (double)N0 * pow(e / a->Xg, 1.0 / qu);
    if (nk > N || k == 0) {
      if (nk > N) N = nk;
      a->pilot_q = qu;
      a->pilot_t = p->t_out[k];
      a->pilot_e = e;
    }
  }
  if (N <= 4.0 * (double)N0) { /* "same grid" above */
    a->same_grid = 1;
    a->c_time = NAN;
    double rtol = a->rtol0;
    a->q = *p;
    a->q.cells = 4 * N0;
    a->q.rtol = rtol;
    a->q.rtol_auto = 0;
    a->q.planned = 1;
    a->planned = 1;
    for (int i = 0; i < 3; i++) {
      a->est[i] = a->pil[i];
      memset(&a->pil[i], 0, sizeof a->pil[i]);
    }
    a->est_from_pilots = 1;
    a->resolved = resolves(p, a->est[0].n);
    a->cpu_s = cpu_now() - c0;
    snprintf(a->line, sizeof a->line,
             "accuracy %.3g h2: %ld cells and rtol %.3g (pilots on %ld, %ld, %ld cells: "
             "observed order %.2f and grid error %.3g h2 on %ld cells at t = %.6g s, within the "
             "grid budget: the run is on the finest pilot's grid, its time error measured "
             "against that pilot; budget %.3g h2 grid + %.3g h2 time; pilots %.2f s CPU)",
             X, a->q.cells, rtol, nn[0], nn[1], nn[2], a->pilot_q, a->pilot_e, nn[2], a->pilot_t,
             a->Xg, a->Xt, a->cpu_s);
    *q = a->q;
    *out = a;
    return SL_OK;
  }

  /* the time error per rtol */
  rc = run_grid(p, nn[3], a->rtol0, &a->pil[3]);
  if (rc < 0) goto fail;
  a->t_rtol = calloc(p->n_outputs, sizeof *a->t_rtol);
  if (!a->t_rtol) SL_FAIL(rc, fail, SL_ERR_NOMEM, "out of memory");
  for (size_t k = 0; k < p->n_outputs; k++) {
    double tk = same_diff(&a->pil[0], &a->pil[3], k) / h2; /* rtol0 against rtol0/TIGHT */
    tmax = fmax(tmax, tk);
    a->t_rtol[k] = tk * TIGHT / (TIGHT - 1.0) / a->rtol0;
  }
  a->c_time = fmax(tmax / a->rtol0, 1e-3);
  double rtol = fmin(3.0 * a->rtol0, fmax(a->rtol0 / 30.0, a->Xt / a->c_time));
  rtol = fmax(1e-12, fmin(0.1, rtol));
  if (N > (double)MAX_CELLS) {
    SL_FAIL(rc, fail, SL_ERR_DECK,
            "%s: [solver] accuracy = %.3g h2 needs about %.0f cells (pilots on %ld, "
            "%ld, %ld cells: observed order %.2f at t = %.6g s), more than the "
            "[grid] cells limit of %d: ask for a larger accuracy",
            p->deck_path, X, N, nn[0], nn[1], nn[2], a->pilot_q, a->pilot_t, MAX_CELLS);
  }
  N = fmax(N, 8.0 * fmax(16.0, floor_cells)); /* the estimate's N/8 resolves w1 */
  int reuse = N <= 8.0 * (double)N0 && 8.0 * (double)N0 <= REUSE_COST * N && rtol >= a->rtol0;
  long Nf = reuse ? 8 * N0 : 16 * smooth((long)ceil(N / 16.0));
  if (reuse) rtol = a->rtol0;
  a->q = *p;
  a->q.cells = Nf;
  a->q.rtol = rtol;
  a->q.rtol_auto = 0;
  a->q.planned = 1;
  a->planned = 1;

  /* the estimate's runs */
  if (reuse) {
    for (int i = 0; i < 3; i++) {
      a->est[i] = a->pil[i];
      memset(&a->pil[i], 0, sizeof a->pil[i]);
    }
    a->est_from_pilots = 1;
  } else {
    for (int i = 0; i < 3 && rc == SL_OK; i++)
      rc = run_grid(&a->q, Nf >> (3 - i), rtol / TIGHT, &a->est[i]);
    if (rc < 0) goto fail;
  }
  for (int i = 0; i < 4; i++) run_free(&a->pil[i]);
  a->resolved = resolves(p, a->est[0].n);
  a->cpu_s = cpu_now() - c0;
  snprintf(a->line, sizeof a->line,
           "accuracy %.3g h2: %ld cells and rtol %.3g (pilots on %ld, %ld, %ld cells: "
           "observed order %.2f and grid error %.3g h2 on %ld cells at t = %.6g s; time error "
           "%.2f rtol; budget %.3g h2 grid + %.3g h2 time; pilots and estimate runs %.2f s CPU)",
           X, Nf, rtol, nn[0], nn[1], nn[2], a->pilot_q, a->pilot_e, nn[2], a->pilot_t, a->c_time,
           a->Xg, a->Xt, a->cpu_s);
  *q = a->q;
  *out = a;
  return SL_OK;
fail:
  sl_accuracy_destroy(&a);
  return rc;
}

int sl_accuracy_can_estimate(const sl_params *p)
{
  /* its runs start from the deck's start on coarser grids, and a restart's
   * start is a result on the deck's own grid */
  if (p->initial == SL_INITIAL_RESTART)
    SL_ERROR(SL_ERR_USAGE,
             "%s: --estimate runs the deck on cells/8, cells/4 and cells/2 from "
             "its start, and [initial] shape = restart starts from a result on its own grid "
             "(%ld cells): not with --estimate (estimate the run the restart continues)",
             p->deck_path, p->cells);
  if (p->cells % 16 || p->cells < 128)
    SL_ERROR(SL_ERR_USAGE,
             "%s: --estimate needs [grid] cells divisible by 16 (runs on cells/8, "
             "cells/4 and cells/2, an even number of cells each) and at least 128, got %ld",
             p->deck_path, p->cells);
  return SL_OK;
}

int sl_accuracy_prepare(sl_accuracy **out, const sl_params *p)
{
  *out = NULL;
  SL_TRY(sl_accuracy_can_estimate(p));
  sl_accuracy *a = calloc(1, sizeof *a);
  if (!a) SL_ERROR(SL_ERR_NOMEM, "out of memory");
  a->q = *p;
  double c0 = cpu_now();
  int rc = SL_OK;
  for (int i = 0; i < 3 && rc == SL_OK; i++)
    rc = run_grid(p, p->cells >> (3 - i), p->rtol / TIGHT, &a->est[i]);
  if (rc < 0) {
    sl_accuracy_destroy(&a);
    return rc;
  }
  a->resolved = resolves(p, a->est[0].n);
  a->cpu_s = cpu_now() - c0;
  snprintf(a->line, sizeof a->line,
           "error estimate: runs on %ld, %ld and %ld cells at rtol %.3g (%.2f s CPU)", p->cells / 8,
           p->cells / 4, p->cells / 2, p->rtol / TIGHT, a->cpu_s);
  *out = a;
  return SL_OK;
}

const char *sl_accuracy_line(const sl_accuracy *a) { return a ? a->line : ""; }

double sl_accuracy_max_estimate(const sl_accuracy *a) { return a ? a->max_est : NAN; }

/* As summary.json writes numbers (%.17g; null for NaN). */
static cJSON *num(double v)
{
  if (!isfinite(v)) return cJSON_CreateNull();
  char t[40];
  sl_format_g17(t, v);
  return cJSON_CreateRaw(t);
}

static int put(cJSON *o, const char *k, double v)
{
  cJSON *x = num(v);
  if (!x || !cJSON_AddItemToObject(o, k, x)) {
    cJSON_Delete(x);
    return -1;
  }
  return 0;
}

static int put_cells(cJSON *o, const char *k, const long *n, int m)
{
  cJSON *arr = cJSON_AddArrayToObject(o, k);
  if (!arr) return -1;
  for (int i = 0; i < m; i++) {
    cJSON *x = num((double)n[i]);
    if (!x || !cJSON_AddItemToArray(arr, x)) {
      cJSON_Delete(x);
      return -1;
    }
  }
  return 0;
}

typedef struct {
  double total, grid, time; /* m */
  double q_raw;
  int asymptotic;
} est_at;

/* D = R fine - coarse at output k (coarse->n values). */
static void diff_field(const grid_run *fine, const grid_run *coarse, size_t k, double *D)
{
  const double *hf = fine->h + k * (size_t)fine->n, *hc = coarse->h + k * (size_t)coarse->n;
  for (long i = 0; i < coarse->n; i++) D[i] = 0.5 * (hf[2 * i] + hf[2 * i + 1]) - hc[i];
}

/* The estimate at output k (the top of the file) of the run fin, from a's
 * runs on N/8, N/4, N/2 (or N/4, N/2 and N: "same grid" above). */
static void estimate_at(const sl_accuracy *a, const grid_run *fin, size_t k, double qmax, est_at *r)
{
  const grid_run *g1 = &a->est[0], *g2 = &a->est[1], *g3 = &a->est[2];
  const int same = fin->n == g3->n; /* the run on g3's grid ("same grid" above) */
  r->total = r->grid = r->time = r->q_raw = NAN;
  r->asymptotic = 0;
  double *D = malloc((size_t)g2->n * sizeof *D);
  if (!D) return;
  double qu;
  richardson(g1, g2, g3, k, qmax, &r->q_raw, &qu);
  r->asymptotic = isfinite(r->q_raw) && r->q_raw == qu && a->resolved;
  diff_field(g3, g2, k, D); /* D_hi on the N/4 grid */
  const double *h3 = g3->h + k * (size_t)g3->n, *hN = fin->h + k * (size_t)fin->n;
  double f = 1.0 / (pow(2.0, qu) - 1.0), s = pow(2.0, -qu);
  double tot = 0.0, grid = 0.0, tim = 0.0, half = 0.0;
  long nc = g2->n;
  for (long j = 0; j < g3->n; j++) {
    /* P D_hi: linear between the coarse centres; fine cell j lies a quarter
     * coarse cell left (j even) or right (odd) of its parent's centre, and
     * takes the slope towards the neighbour on its side (at an end, the
     * other one, extrapolated) */
    long i = j / 2;
    long nb = j % 2 ? (i + 1 < nc ? i + 1 : i - 1) : (i > 0 ? i - 1 : i + 1);
    double w = (nb > i) == (j % 2 == 1) ? 0.25 : -0.25;
    double Dp = D[i] + w * (D[nb] - D[i]);
    double u = h3[j] + f * Dp;
    double E = (same ? hN[j] : 0.5 * (hN[2 * j] + hN[2 * j + 1])) - u;
    double eN = same ? -f * Dp : -s * f * Dp;
    tot = fmax(tot, fabs(E));
    grid = fmax(grid, fabs(eN));
    tim = fmax(tim, fabs(E - eN));
    half = fmax(half, fabs(f * Dp));
  }
  free(D);
  if (isnan(tot) || isnan(grid)) return;
  /* The time share.  The remainder R h_N - u - R e_N is the run's time
   * error plus u's own error, which can be as large as u's correction
   * |e_{N/2}| where the observed order changes between the grids (the
   * default deck on 6720 cells at t = 1 s: a remainder of 3.6e-6 h2 against
   * a true total of 6.8e-7).  So the part beyond |e_{N/2}| is the run's;
   * below it, a plan takes the time error its pilots measured on one grid
   * (N0 at rtol0 against rtol0/TIGHT, per output, scaled to the run's
   * rtol), at most the remainder; --estimate has no such pair and takes the
   * part beyond alone (docs/accuracy.md has the measurements). */
  double beyond = fmax(0.0, tim - half);
  if (same) {
    /* tim is the run against g3 on the same grid: time error alone (g3's a
     * tenth of it or less) */
  } else if (a->t_rtol)
    tim = fmax(beyond, fmin(tim, a->t_rtol[k] * fin->rtol * a->q.h2));
  else
    tim = beyond;
  tot = grid + tim;
  r->total = tot;
  r->grid = grid;
  r->time = tim;
}

/* The driver's finish hook: the estimate of the final run into info. */
static int finish_hook(void *ud, const sl_params *p, sl_run_info *info)
{
  sl_accuracy *a = ud;
  const double h2 = p->h2, qmax = qmax_of(p);
  grid_run fin = {p->cells, p->rtol, a->h_final, 0.0};
  SL_TRY(to_averages(p, &fin));
  cJSON *root = cJSON_CreateObject();
  int bad = !root;
  if (a->planned && root) {
    cJSON *ac = cJSON_AddObjectToObject(root, "accuracy");
    bad |= !ac;
    if (ac) {
      bad |= put(ac, "requested_h2", a->X);
      bad |= put(ac, "cells", (double)p->cells);
      bad |= put(ac, "rtol", p->rtol);
      bad |= put(ac, "grid_budget_h2", a->Xg);
      bad |= put(ac, "time_budget_h2", a->Xt);
      bad |= put_cells(ac, "pilot_cells", a->pilot_cells, 3);
      bad |= put(ac, "pilot_order", a->pilot_q);
      bad |= put(ac, "pilot_error_h2", a->pilot_e);
      bad |= put(ac, "pilot_t_s", a->pilot_t);
      bad |= put(ac, "time_error_per_rtol", a->c_time);
      bad |= put(ac, "cpu_s", a->cpu_s);
      bad |= !cJSON_AddStringToObject(ac, "why", a->line);
    }
  }
  cJSON *es = root ? cJSON_AddObjectToObject(root, "error_estimate") : NULL;
  bad |= !es;
  double emax = NAN;
  est_at o_est;
  if (es) {
    long nc[4] = {a->est[0].n, a->est[1].n, a->est[2].n, p->cells};
    bad |= put_cells(es, "cells", nc, 4);
    bad |= put(es, "rtol", p->rtol);
    bad |= put(es, "estimate_rtol", a->est[2].rtol);
    bad |= !cJSON_AddStringToObject(
        es, "method",
        a->same_grid
            ? "the Richardson extrapolation of runs on cells/4, cells/2 and cells at "
              "estimate_rtol (observed order held in [1, order + 2]) for the grid error, the run "
              "against the one on its own cells at estimate_rtol for the time error"
            : "the run against the Richardson extrapolation of runs on cells/8, cells/4 and "
              "cells/2 at estimate_rtol (observed order held in [1, order + 2]): grid and time "
              "error with their signs");
    cJSON *arr = cJSON_AddArrayToObject(es, "outputs");
    bad |= !arr;
    for (size_t k = 0; arr && k < p->n_outputs; k++) {
      estimate_at(a, &fin, k, qmax, &o_est);
      double e = o_est.total / h2;
      if (isfinite(e) && !(e <= emax)) emax = e;
      cJSON *o = cJSON_CreateObject();
      if (!o || !cJSON_AddItemToArray(arr, o)) {
        cJSON_Delete(o);
        bad = 1;
        break;
      }
      bad |= put(o, "t_s", p->t_out[k]);
      bad |= put(o, "error_h2", e);
      bad |= put(o, "error_m", e * h2);
      bad |= put(o, "grid_h2", o_est.grid / h2);
      bad |= put(o, "time_h2", o_est.time / h2);
      bad |= put(o, "order", o_est.q_raw);
      bad |= !cJSON_AddBoolToObject(o, "asymptotic", o_est.asymptotic);
    }
    bad |= put(es, "max_error_h2", emax);
    bad |= put(es, "max_error_m", emax * h2);
  }
  a->max_est = emax;
  if (!bad) {
    free(a->json);
    a->json = cJSON_PrintUnformatted(root);
    bad = !a->json;
  }
  cJSON_Delete(root);
  if (bad) SL_ERROR(SL_ERR_NOMEM, "out of memory for the error estimate");
  info->extra_json = a->json;
  return SL_OK;
}

void sl_accuracy_driver_opts(sl_accuracy *a, sl_driver_opts *o)
{
  size_t m = a->q.n_outputs * (size_t)a->q.cells;
  free(a->h_final);
  a->h_final = malloc(m * sizeof *a->h_final);
  if (a->h_final)
    for (size_t i = 0; i < m; i++) a->h_final[i] = NAN;
  o->h_out = a->h_final; /* out of memory: no estimate (the hook is not set) */
  o->finish_hook = a->h_final ? finish_hook : NULL;
  o->hook_ud = a;
}

void sl_accuracy_destroy(sl_accuracy **a)
{
  if (!a || !*a) return;
  for (int i = 0; i < 4; i++) run_free(&(*a)->pil[i]);
  for (int i = 0; i < 3; i++) run_free(&(*a)->est[i]);
  free((*a)->h_final);
  free((*a)->t_rtol);
  free((*a)->json);
  free(*a);
  *a = NULL;
}
