/*
 * scene.c - what a scene needs (sl_scene.h): each effect's size from the
 * cheapest solution that shows it.
 *
 * Linear terms (elasticity, wall shear, Stokes, the domain's ends) change the
 * linear solution as much as the nonlinear one to leading order in h2/h0, so
 * the paper's Fourier solutions (sl_linear.h) give them: the infinite-line
 * quadrature at the deck's cell centres (at most MAX_POINTS of them, evenly
 * strided) for the deck's model with and without the term, and the
 * finite-domain cosine series of the same step for the ends; those compared
 * with the deck's own are evaluated near the step only (near_step).
 *
 * Nonlinear terms (drag, its nonlinear factor, the nonlinear mobility) have
 * no linear counterpart (the drag's is h0 du_s/dt, which the linear solution
 * holds: it is the drag = linear vs off difference that must be run), so
 * they come from pairs of short runs of the full model on a coarse grid
 * of PAIR_CELLS (sl_driver_run in-process, no files), the term switched.  The
 * difference of two runs of one grid carries that grid's error only at second
 * order in the term, so a coarse grid suffices (on the scenes of
 * tests/verify/scene.sh the drag and mobility estimates of 256-cell pairs are
 * those of 512-cell ones to 5 %; Fig. 5's curvature one is 0.86 of the full
 * runs' on 256 cells, 0.99 on 512, 0.65 on 128).
 *
 * Grid.  Runs of the deck's model on G1 = G3/4, G2 = G3/2 and G3 = the
 * deck's cells (at most GRID_MAX: the early outputs of a sharp step are far
 * from the asymptotic range on coarser grids, where the observed order and
 * so the estimate would be off by more than 2); a coarse cell is two fine ones, so the fine run restricted to
 * the coarse grid (pair averages of h) is compared cell by cell:
 * d12 = max|R h_G2 - h_G1|, d23 = max|R h_G3 - h_G2| at each output time.
 * With the observed order q = log2(d12/d23) (clamped to [1, 4]: the sharp
 * step makes the early times first order), the error of G3 is
 * d23/(2^q - 1) and that of the deck's N cells (G3/N)^q times it.
 *
 * The cut.  A sharp step's h varies only near the step (beyond a few
 * elastic ranges and levelling widths it is the flat film's), so the grid's
 * runs and the run pairs need only the cells there: from a sharp step they
 * run on the deck's domain cut to |x - x_step| <= X (whole cells of G1 and of
 * the pairs' grid, so that every cell is one of the uncut grid's), for the
 * smallest X = L/2, L/4, ... (L the longer side) whose cut ends move h by at
 * most the tolerance: the finite-domain linear solution of the cut against
 * the infinite line's, the domain row's measure (scene_linear.c).  The cut
 * changes each run by that much, but their differences, which the rows are,
 * only at second order: on Fig. 5 and inputs/hard every row is that of the
 * whole domain to 0.4 % (test_scene's cut test compares the grid and
 * mobility rows with whole-domain runs).
 *
 * Costs: the CPU time of each coarse run is measured (the thread's clock,
 * which other processes on a shared machine do not inflate as they do the
 * wall clock); a switch saves 1 - t(without)/t(with).
 */
#include "sl_scene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cJSON.h>

#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_linear.h"
#include "sl_text.h"
#include "sl_mem.h"
#include "scene_internal.h"

#define COARSE_RTOL 2e-2  /* in check tolerances: the coarse runs' rtol at most */
#define PAIR_CELLS 256    /* the grid of the nonlinear terms' run pairs */
#define GRID_MAX 2048     /* the finest of the grid's three runs */
#define COARSE_INNER 1e-3 /* in coarse rtols: the coarse runs' inner_tol */

static const char *const names[SL_EFFECT_COUNT] = {
    "elasticity", "drag",   "drag_nonlinear", "mobility_nonlinear", "wall_shear",   "stokes",
    "curvature",  "domain", "grid",           "compressibility",    "response_time"};

static double clock_s(clockid_t clk);
static double now_s(void) { return clock_s(CLOCK_MONOTONIC); }

static double clock_s(clockid_t clk)
{
  struct timespec ts;
  clock_gettime(clk, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One warning sentence; fmt takes exactly three doubles. */
void scene_warn(sl_scene_report *r, const char *fmt, double a, double b, double c)
{
  if (r->nwarn >= SL_SCENE_MAX_WARN) return;
  snprintf(r->warn[r->nwarn++], sizeof r->warn[0], fmt, a, b, c);
}

/* max over times and points of |a - b| / h2, and its time. */
double scene_max_diff(const sl_params *p, long n, const double *a, const double *b, double *t)
{
  double m = 0.0;
  *t = p->t_out[0];
  for (size_t k = 0; k < p->n_outputs; k++)
    for (long i = 0; i < n; i++) {
      double d = fabs(a[k * (size_t)n + i] - b[k * (size_t)n + i]) / p->h2;
      if (d > m || !isfinite(d)) {
        m = d;
        *t = p->t_out[k];
      }
    }
  return m;
}

void scene_not_estimated(sl_effect *e, const char *why)
{
  e->max_h2 = NAN;
  e->t_s = NAN;
  snprintf(e->how, sizeof e->how, "not estimated: %.140s", why);
}

/* ------------------------------------------------------------ coarse runs */

typedef struct {
  long n;
  double *h;     /* n_outputs x n */
  double *delta; /* n_outputs x n */
  double cpu_s;  /* CPU time of the run (this thread: not slowed by other processes) */
  int ok;
  char why[160];
} coarse;

static int coarse_run(const sl_params *p, long cells, sl_mobility mob, sl_drag drag,
                      sl_substrate sub, coarse *c)
{
  sl_params q = *p;
  q.cells = cells;
  q.mobility = mob;
  q.drag = drag;
  if (q.poisson < 0.5) q.drag = SL_DRAG_OFF; /* (liquid = stokes decks) the only well-posed one */
  if (sub == SL_SUBSTRATE_RIGID) {
    q.substrate = SL_SUBSTRATE_RIGID;
    q.wall_shear = SL_WALL_SHEAR_OFF;
  }
  /* CVODE's error at the outputs is at most ~2 rtol (sl_grid_error.h), so
   * each run's time error is a few % of the tolerance the effects are held to */
  q.rtol = fmin(p->rtol, COARSE_RTOL * p->check_tol);
  /* the inner solves (the drag's rate, the full curvature's surface, the
   * nonlinear wall shear) to COARSE_INNER times that rtol: the error they
   * leave in the right-hand side is then far below CVODE's own (the deck's
   * inner_tol, 1e-12 by default, serves runs of any rtol) */
  q.inner_tol = fmax(p->inner_tol, COARSE_INNER * q.rtol);
  memset(c, 0, sizeof *c);
  c->n = cells;
  size_t nt = p->n_outputs * (size_t)cells;
  c->h = calloc(nt, sizeof *c->h);
  c->delta = calloc(nt, sizeof *c->delta);
  if (!c->h || !c->delta) SL_ERROR(SL_ERR_NOMEM, "out of memory for a %ld-cell coarse run", cells);
  sl_driver_opts o = {0};
  o.h_out = c->h;
  o.delta_out = c->delta;
  double w0 = clock_s(CLOCK_THREAD_CPUTIME_ID);
  int rc = sl_driver_run(&q, &o, NULL);
  c->cpu_s = clock_s(CLOCK_THREAD_CPUTIME_ID) - w0;
  if (rc == SL_ERR_NOMEM || rc == SL_ERR_INTERRUPTED) return rc;
  c->ok = rc == SL_OK;
  if (!c->ok) snprintf(c->why, sizeof c->why, "the coarse run failed: %s", sl_error_message());
  return SL_OK;
}

static void coarse_free(coarse *c)
{
  free(c->h);
  free(c->delta);
  c->h = c->delta = NULL;
}

/* where: the grid of the pair, as a phrase */
static void coarse_effect(sl_effect *e, const sl_params *p, const coarse *with,
                          const coarse *without, const char *how, const char *where)
{
  if (!with->ok || !without->ok) {
    scene_not_estimated(e, with->ok ? without->why : with->why);
    return;
  }
  e->max_h2 = scene_max_diff(p, with->n, with->h, without->h, &e->t_s);
  snprintf(e->how, sizeof e->how, "%s (%s)", how, where);
  e->saves = with->cpu_s > 0 ? 1.0 - without->cpu_s / with->cpu_s : NAN;
  snprintf(e->saves_how, sizeof e->saves_how, "CPU of the runs: %.3g s with, %.3g s without",
           with->cpu_s, without->cpu_s);
}

/* max over cells of |R fine - coarse| at output k (fine has 2 n cells). */
static double restricted_diff(const coarse *fine, const coarse *c, size_t k)
{
  const double *hf = fine->h + k * (size_t)fine->n, *hc = c->h + k * (size_t)c->n;
  double m = 0.0;
  for (long i = 0; i < c->n; i++) m = fmax(m, fabs(0.5 * (hf[2 * i] + hf[2 * i + 1]) - hc[i]));
  return m;
}

static void grid_effect(sl_effect *e, const sl_params *p, long n3, const coarse *g1,
                        const coarse *g2, const coarse *g3)
{
  if (!g1->ok || !g2->ok || !g3->ok) {
    scene_not_estimated(e, !g1->ok ? g1->why : !g2->ok ? g2->why : g3->why);
    return;
  }
  e->max_h2 = 0.0;
  e->t_s = p->t_out[0];
  for (size_t k = 0; k < p->n_outputs; k++) {
    double d12 = restricted_diff(g2, g1, k), d23 = restricted_diff(g3, g2, k);
    double q = d23 > 0 && d12 > 0 ? log2(d12 / d23) : 2.0;
    q = fmin(4.0, fmax(1.0, q));
    double err = d23 / (pow(2.0, q) - 1.0) * pow((double)n3 / (double)p->cells, q) / p->h2;
    if (err > e->max_h2 || !isfinite(err)) {
      e->max_h2 = err;
      e->t_s = p->t_out[k];
    }
  }
  snprintf(e->how, sizeof e->how,
           "Richardson from %ld, %ld, %ld cells (observed order, clamped to [1, 4])", n3 / 4,
           n3 / 2, n3);
}

/* The cells of the grid's finest run over the deck's domain. */
static long grid_finest(const sl_params *p)
{
  long g3 = p->cells < GRID_MAX ? p->cells : GRID_MAX;
  return g3 - g3 % 4;
}

static int assess_runs(const sl_params *p, const scene_cut *cut, sl_scene_report *r)
{
  sl_effect *e = r->e;
  int elastic = p->substrate == SL_SUBSTRATE_ELASTIC;
  long g3 = grid_finest(p);
  long g2 = g3 / 2, g1 = g3 / 4, gp = g2 < PAIR_CELLS ? g2 : PAIR_CELLS;
  enum { BASE, G1, G2, G3, DRAG_NL, DRAG_LIN, DRAG_OFF, MOB_FLIP, RIGID, CURV_FLIP, NRUNS };
  coarse c[NRUNS];
  memset(c, 0, sizeof c);
  int rc = SL_OK;
  if (g1 < 16) {
    for (int k = SL_EFFECT_DRAG; k <= SL_EFFECT_MOBILITY_NONLINEAR; k++)
      scene_not_estimated(&e[k], "the deck's grid is too coarse for coarse runs (< 64 cells)");
    scene_not_estimated(&e[SL_EFFECT_CURVATURE],
                        "the deck's grid is too coarse for coarse runs (< 64 cells)");
    scene_not_estimated(&e[SL_EFFECT_GRID], "the deck's grid has < 64 cells");
    return SL_OK;
  }
  r->coarse_cells[0] = g1;
  r->coarse_cells[1] = g2;
  r->coarse_cells[2] = g3;
  r->pair_cells = gp;
  sl_mobility mob_flip =
      p->mobility == SL_MOBILITY_NONLINEAR ? SL_MOBILITY_LINEAR : SL_MOBILITY_NONLINEAR;
  const sl_substrate S = p->substrate;
  /* the grid's runs on the cut (the whole domain when there is none), and
   * the pairs on it too, in whole cells of their grid */
  const long kept = g1 - cut->lo - cut->hi; /* cells of the coarsest run */
  const long gn[3] = {kept, 2 * kept, 4 * kept};
  const double L = p->xmax - p->xmin;
  sl_params pc = *p, pp = *p;
  pc.xmin = p->xmin + (double)cut->lo * L / (double)g1;
  pc.xmax = p->xmax - (double)cut->hi * L / (double)g1;
  const long plo = (long)floor((pc.xmin - p->xmin) / (L / (double)gp) + 1e-9);
  const long phi = (long)floor((p->xmax - pc.xmax) / (L / (double)gp) + 1e-9);
  const long gpk = gp - plo - phi;
  pp.xmin = p->xmin + (double)plo * L / (double)gp;
  pp.xmax = p->xmax - (double)phi * L / (double)gp;
  char where[64];
  if (gpk < gp)
    snprintf(where, sizeof where, "%ld cells, on |x - x_step| <= %.3g m", gp,
             fmax(p->x_step - pp.xmin, pp.xmax - p->x_step));
  else
    snprintf(where, sizeof where, "%ld cells", gp);
#define RUN(i, cells, mob, drag, sub)                                                              \
  do {                                                                                             \
    if ((rc = coarse_run(&pp, cells, mob, drag, sub, &c[i])) < 0) goto done;                       \
  } while (0)
  RUN(BASE, gpk, p->mobility, p->drag, S);
  /* the base run where it is one of the grid's */
  const coarse *gr[3];
  for (int k = 0; k < 3; k++) {
    if (gn[k] == gpk && pp.xmin == pc.xmin && pp.xmax == pc.xmax) {
      gr[k] = &c[BASE];
    } else {
      if ((rc = coarse_run(&pc, gn[k], p->mobility, p->drag, S, &c[G1 + k])) < 0) goto done;
      gr[k] = &c[G1 + k];
    }
  }
  RUN(MOB_FLIP, gpk, mob_flip, p->drag, S);
  /* [model] curvature: the other one, without the drag on a layer (the pair
   * against the drag = off run): the full curvature's inner solves are then
   * for the surface alone, and the drag changes the curvature's effect at
   * second order only (on the scenes of test_scene's curvature test the
   * estimates are those of pairs with the deck's drag to 0.5 %) */
  const sl_drag curv_drag = elastic ? SL_DRAG_OFF : p->drag;
  if (p->wall_shear != SL_WALL_SHEAR_NONLINEAR) {
    sl_params q = pp;
    q.curvature = p->curvature == SL_CURVATURE_FULL ? SL_CURVATURE_SMALL_SLOPE : SL_CURVATURE_FULL;
    if ((rc = coarse_run(&q, gpk, p->mobility, curv_drag, S, &c[CURV_FLIP])) < 0) goto done;
  }
  if (elastic) {
    RUN(RIGID, gpk, p->mobility, p->drag, SL_SUBSTRATE_RIGID);
    for (int k = DRAG_NL; k <= DRAG_OFF && p->poisson == 0.5; k++) {
      sl_drag dr = k == DRAG_NL ? SL_DRAG_NONLINEAR : k == DRAG_LIN ? SL_DRAG_LINEAR : SL_DRAG_OFF;
      if (dr == p->drag) continue; /* the base run */
      RUN(k, gpk, p->mobility, dr, S);
    }
  }
#undef RUN
  const coarse *drag_run[3] = {p->drag == SL_DRAG_NONLINEAR ? &c[BASE] : &c[DRAG_NL],
                               p->drag == SL_DRAG_LINEAR ? &c[BASE] : &c[DRAG_LIN],
                               p->drag == SL_DRAG_OFF ? &c[BASE] : &c[DRAG_OFF]};
  if (elastic) {
    if (p->poisson == 0.5) {
      coarse_effect(&e[SL_EFFECT_DRAG], p, drag_run[1], drag_run[2],
                    "coarse runs: drag = linear vs off", where);
      coarse_effect(&e[SL_EFFECT_DRAG_NONLINEAR], p, drag_run[0], drag_run[1],
                    "coarse runs: drag = nonlinear vs linear", where);
    } else {
      /* no drag run: the lubrication drag is ill-posed on a compressible
       * layer (docs/model.md §4), the deck has drag = off */
      scene_not_estimated(&e[SL_EFFECT_DRAG],
                          "the drag is ill-posed on a compressible layer (poisson < 0.5)");
      scene_not_estimated(&e[SL_EFFECT_DRAG_NONLINEAR],
                          "the drag is ill-posed on a compressible layer");
    }
    if (c[BASE].ok && c[RIGID].ok && c[BASE].cpu_s > 0) {
      e[SL_EFFECT_ELASTICITY].saves = 1.0 - c[RIGID].cpu_s / c[BASE].cpu_s;
      snprintf(e[SL_EFFECT_ELASTICITY].saves_how, sizeof e->saves_how,
               "CPU of the runs: %.3g s elastic, %.3g s rigid", c[BASE].cpu_s, c[RIGID].cpu_s);
    }
  } else {
    for (int k = SL_EFFECT_DRAG; k <= SL_EFFECT_DRAG_NONLINEAR; k++) {
      e[k].max_h2 = 0.0;
      snprintf(e[k].how, sizeof e->how, "rigid substrate: u_s = 0");
    }
  }
  const coarse *mob_nl = p->mobility == SL_MOBILITY_NONLINEAR ? &c[BASE] : &c[MOB_FLIP];
  const coarse *mob_lin = p->mobility == SL_MOBILITY_NONLINEAR ? &c[MOB_FLIP] : &c[BASE];
  coarse_effect(&e[SL_EFFECT_MOBILITY_NONLINEAR], p, mob_nl, mob_lin,
                "coarse runs: mobility = nonlinear vs linear", where);
  if (p->wall_shear == SL_WALL_SHEAR_NONLINEAR) {
    scene_not_estimated(&e[SL_EFFECT_CURVATURE],
                        "the full curvature does not combine with wall_shear = nonlinear");
  } else { /* [model] curvature = full vs small_slope, next to the linear Stokes one */
    int full = p->curvature == SL_CURVATURE_FULL;
    /* the deck's model with curv_drag: the base run, or its drag = off run */
    const coarse *cb = elastic && p->poisson == 0.5 ? drag_run[2] : &c[BASE];
    coarse_effect(&e[SL_EFFECT_CURVATURE], p, full ? cb : &c[CURV_FLIP], full ? &c[CURV_FLIP] : cb,
                  elastic ? "coarse runs: curvature = full vs small_slope, drag = off"
                          : "coarse runs: curvature = full vs small_slope",
                  where);
  }
  grid_effect(&e[SL_EFFECT_GRID], p, g3, gr[0], gr[1], gr[2]);
  if (kept < g1 && isfinite(e[SL_EFFECT_GRID].max_h2)) {
    size_t at = strlen(e[SL_EFFECT_GRID].how);
    snprintf(e[SL_EFFECT_GRID].how + at, sizeof e->how - at,
             " on |x - x_step| <= %.3g m (the cut moves h by %.2g h2)",
             fmax(p->x_step - pc.xmin, pc.xmax - p->x_step), cut->moved_h2);
  }
  if (gr[1]->ok && gr[2]->ok && gr[2]->cpu_s > 0) {
    e[SL_EFFECT_GRID].saves = 1.0 - gr[1]->cpu_s / gr[2]->cpu_s;
    snprintf(e[SL_EFFECT_GRID].saves_how, sizeof e->saves_how,
             "half the cells: CPU %.3g s (%ld cells), %.3g s (%ld)", gr[2]->cpu_s, gr[2]->n,
             gr[1]->cpu_s, gr[1]->n);
  }
  /* the layer's deformation in the full model (the linear check misses the
   * nonlinear growth of delta under a thin film) */
  if (elastic && gr[2]->ok) {
    double dmax = 0.0;
    for (size_t i = 0; i < p->n_outputs * (size_t)gr[2]->n; i++)
      dmax = fmax(dmax, fabs(gr[2]->delta[i]));
    int already = 0;
    for (int k = 0; k < r->nwarn; k++) already |= strstr(r->warn[k], "max|delta|") != NULL;
    if (!already && dmax > DELTA_LIMIT * p->h1)
      scene_warn(
          r,
          "the layer's deformation is comparable to the film: max|delta| = %.3g m (nonlinear "
          "run) is %.2g h1 (> %.1f h1); the model's small-deformation assumptions are "
          "stretched",
          dmax, dmax / p->h1, DELTA_LIMIT);
  }
done:
  for (int k = 0; k < NRUNS; k++) coarse_free(&c[k]);
  return rc;
}

/* ------------------------------------------------------------ report */

int sl_scene_effect_shown(const sl_params *p, int k)
{
  if (k == SL_EFFECT_COMPRESSIBILITY)
    return p->substrate == SL_SUBSTRATE_ELASTIC && p->poisson < 0.5;
  return 1;
}

/* Which of the paper's set-aside assumptions fails first: those the deck
 * does not relax (not in the deck) whose effect exceeds the tolerance, the
 * largest first, in one sentence (after each one's own warning). */
static void rank_assumptions(sl_scene_report *r)
{
  const int cand[] = {SL_EFFECT_STOKES, SL_EFFECT_RESPONSE_TIME, SL_EFFECT_CURVATURE,
                      SL_EFFECT_WALL_SHEAR, SL_EFFECT_COMPRESSIBILITY};
  int k[5], n = 0;
  for (int i = 0; i < 5; i++) {
    const sl_effect *e = &r->e[cand[i]];
    if (!e->in_deck && isfinite(e->max_h2) && e->max_h2 > r->tol_h2) k[n++] = cand[i];
  }
  if (n == 0 || r->nwarn >= SL_SCENE_MAX_WARN) return;
  for (int i = 1; i < n; i++) /* by size, largest first (n <= 5) */
    for (int j = i; j > 0 && r->e[k[j]].max_h2 > r->e[k[j - 1]].max_h2; j--) {
      int t = k[j];
      k[j] = k[j - 1];
      k[j - 1] = t;
    }
  char *w = r->warn[r->nwarn++];
  size_t cap = sizeof r->warn[0];
  int at =
      snprintf(w, cap, "the paper's assumption that fails first here: %s (%.3g h2 at t = %.3g s)",
               r->e[k[0]].name, r->e[k[0]].max_h2, r->e[k[0]].t_s);
  for (int i = 1; i < n && at > 0 && (size_t)at < cap; i++)
    at += snprintf(w + at, cap - (size_t)at, "%s%s (%.3g h2)", i == 1 ? "; then " : ", ",
                   r->e[k[i]].name, r->e[k[i]].max_h2);
  if (at > 0 && (size_t)at < cap)
    snprintf(w + at, cap - (size_t)at, "; each above the tolerance %.3g h2 (docs/checks.md)",
             r->tol_h2);
}

int sl_scene_assess(const sl_params *p, sl_scene_report *r)
{
  double w0 = now_s(), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
  memset(r, 0, sizeof *r);
  r->tol_h2 = p->check_tol;
  for (int k = 0; k < SL_EFFECT_COUNT; k++) {
    r->e[k].name = names[k];
    r->e[k].max_h2 = r->e[k].t_s = r->e[k].saves = NAN;
  }
  int elastic = p->substrate == SL_SUBSTRATE_ELASTIC;
  r->e[SL_EFFECT_ELASTICITY].in_deck = elastic;
  r->e[SL_EFFECT_DRAG].in_deck = elastic && p->drag != SL_DRAG_OFF;
  r->e[SL_EFFECT_DRAG_NONLINEAR].in_deck = elastic && p->drag == SL_DRAG_NONLINEAR;
  r->e[SL_EFFECT_MOBILITY_NONLINEAR].in_deck = p->mobility == SL_MOBILITY_NONLINEAR;
  r->e[SL_EFFECT_WALL_SHEAR].in_deck = elastic && p->wall_shear != SL_WALL_SHEAR_OFF;
  r->e[SL_EFFECT_STOKES].in_deck = p->liquid == SL_LIQUID_STOKES;
  r->e[SL_EFFECT_CURVATURE].in_deck = p->curvature == SL_CURVATURE_FULL;
  r->e[SL_EFFECT_DOMAIN].in_deck = r->e[SL_EFFECT_GRID].in_deck = 1;
  r->e[SL_EFFECT_COMPRESSIBILITY].in_deck = sl_scene_effect_shown(p, SL_EFFECT_COMPRESSIBILITY);
  snprintf(r->e[SL_EFFECT_COMPRESSIBILITY].saves_how, sizeof r->e->saves_how,
           "none: the compressible kernels cost what the incompressible ones do");
  r->e[SL_EFFECT_RESPONSE_TIME].in_deck = elastic && p->response == SL_RESPONSE_VISCOUS;
  snprintf(r->e[SL_EFFECT_RESPONSE_TIME].saves_how, sizeof r->e->saves_how,
           "none measured: response = viscous is `softlevel linear` with liquid = stokes only");
  snprintf(r->e[SL_EFFECT_WALL_SHEAR].saves_how, sizeof r->e->saves_how,
           "none: wall_shear = linear costs what off does (same kernels)");
  snprintf(r->e[SL_EFFECT_STOKES].saves_how, sizeof r->e->saves_how,
           "none measured: `run` is lubrication only (stokes: `softlevel linear`)");
  snprintf(r->e[SL_EFFECT_DOMAIN].saves_how, sizeof r->e->saves_how,
           "not a switch: a shorter domain at the same dx saves in proportion");
  scene_cut cut = {grid_finest(p) / 4, 0, 0, NAN};
  int rc = scene_assess_linear(p, r, &cut);
  if (rc == SL_OK) rc = assess_runs(p, &cut, r);
  if (rc < 0) return rc;
  for (int k = 0; k < SL_EFFECT_COUNT; k++)
    r->e[k].droppable = isfinite(r->e[k].max_h2) && r->e[k].max_h2 <= r->tol_h2;
  /* what the deck leaves out but the scene needs */
  const sl_effect *ws = &r->e[SL_EFFECT_WALL_SHEAR], *st = &r->e[SL_EFFECT_STOKES],
                  *dom = &r->e[SL_EFFECT_DOMAIN], *gr = &r->e[SL_EFFECT_GRID];
  if (!ws->in_deck && ws->max_h2 > r->tol_h2)
    scene_warn(r,
               "the scene needs the wall shear: it moves h by %.3g h2 (> tolerance %.3g h2, at "
               "t = %.3g s); set [model] wall_shear = linear",
               ws->max_h2, r->tol_h2, ws->t_s);
  if (!st->in_deck && st->max_h2 > r->tol_h2)
    scene_warn(r,
               "lubrication is not enough at tolerance %.3g h2: the Stokes solution differs by "
               "%.3g h2 (at t = %.3g s)",
               r->tol_h2, st->max_h2, st->t_s);
  const sl_effect *rt = &r->e[SL_EFFECT_RESPONSE_TIME];
  if (!rt->in_deck && rt->max_h2 > r->tol_h2)
    scene_warn(
        r,
        "the layer's response time (eta/mu) is not negligible at tolerance %.3g h2: from an "
        "undeformed layer h differs by %.3g h2 (at t = %.3g s; `softlevel linear` with [model] "
        "liquid = stokes, [substrate] response = viscous)",
        r->tol_h2, rt->max_h2, rt->t_s);
  const sl_effect *cv = &r->e[SL_EFFECT_CURVATURE];
  if (!cv->in_deck && cv->max_h2 > r->tol_h2 && r->nwarn < SL_SCENE_MAX_WARN)
    snprintf(r->warn[r->nwarn++], sizeof r->warn[0],
             "small slopes are not enough at tolerance %.3g h2: the full curvature moves h by "
             "%.3g h2 (at t = %.3g s), against %.3g h2 for the Stokes correction, lubrication's "
             "own error of the same order (docs/model.md §15); set [model] curvature = full",
             r->tol_h2, cv->max_h2, cv->t_s, st->max_h2);
  if (dom->max_h2 > r->tol_h2)
    scene_warn(r,
               "the domain's ends move h by %.3g h2 (> tolerance %.3g h2, at t = %.3g s): widen "
               "[grid] xmin, xmax",
               dom->max_h2, r->tol_h2, dom->t_s);
  if (gr->max_h2 > r->tol_h2)
    scene_warn(r,
               "the grid error is about %.3g h2 (> tolerance %.3g h2, at t = %.3g s): raise "
               "[grid] cells",
               gr->max_h2, r->tol_h2, gr->t_s);
  rank_assumptions(r);
  r->wall_s = now_s() - w0;
  r->cpu_s = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
  return SL_OK;
}

static void fmt_num(char *buf, size_t n, const char *f, double v)
{
  if (isfinite(v))
    snprintf(buf, n, f, v);
  else
    snprintf(buf, n, "-");
}

void sl_scene_print(FILE *f, const sl_params *p, const sl_scene_report *r)
{
  fprintf(f,
          "scene: the size of each effect over the output times t > 0 (tolerance %.3g h2 "
          "= %.3g nm; %.2f s wall, %.2f s CPU)\n",
          r->tol_h2, r->tol_h2 * p->h2 * 1e9, r->wall_s, r->cpu_s);
  fprintf(f, "  %-19s %-7s %11s %11s %10s %-9s %7s  %s\n", "effect", "in deck", "max|dh| [h2]",
          "[nm]", "at t [s]", "drop?", "saves", "estimated from");
  for (int k = 0; k < SL_EFFECT_COUNT; k++) {
    if (!sl_scene_effect_shown(p, k)) continue;
    const sl_effect *e = &r->e[k];
    char a[32], b[32], c[32], s[32];
    fmt_num(a, sizeof a, "%.3g", e->max_h2);
    fmt_num(b, sizeof b, "%.3g", e->max_h2 * p->h2 * 1e9);
    fmt_num(c, sizeof c, "%.3g", e->t_s);
    fmt_num(s, sizeof s, "%.0f %%", 100.0 * e->saves);
    const char *drop = !isfinite(e->max_h2) ? "?"
                       : k == SL_EFFECT_DOMAIN || k == SL_EFFECT_GRID
                           ? (e->droppable ? "ok" : "too big")
                       : e->droppable ? (e->in_deck ? "drop" : "off ok")
                                      : (e->in_deck ? "keep" : "NEEDED");
    fprintf(f, "  %-19s %-7s %11s %11s %10s %-9s %7s  %s\n", e->name, e->in_deck ? "yes" : "no", a,
            b, c, drop, s, e->how);
  }
  for (int k = 0; k < r->nwarn; k++) fprintf(f, "warning: %s\n", r->warn[k]);
}

static cJSON *num_or_null(double v)
{
  return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

int sl_scene_print_json(FILE *f, const sl_params *p, const sl_scene_report *r)
{
  cJSON *root = cJSON_CreateObject(), *eff = NULL, *w = NULL, *cc = NULL;
  char deck[SL_TEXT_CAP(SL_PATH_CAP)];
  sl_text_utf8(deck, sizeof deck, p->deck_path);
  int ok = root && cJSON_AddStringToObject(root, "deck", deck) &&
           cJSON_AddNumberToObject(root, "tolerance_h2", r->tol_h2) &&
           cJSON_AddNumberToObject(root, "h2_m", p->h2) &&
           cJSON_AddNumberToObject(root, "wall_s", r->wall_s) &&
           cJSON_AddNumberToObject(root, "cpu_s", r->cpu_s) &&
           (cc = cJSON_AddArrayToObject(root, "grid_cells")) &&
           cJSON_AddNumberToObject(root, "pair_cells", (double)r->pair_cells) &&
           (eff = cJSON_AddObjectToObject(root, "effects")) &&
           (w = cJSON_AddArrayToObject(root, "warnings"));
  for (int k = 0; ok && k < 3; k++)
    ok = r->coarse_cells[k]
             ? cJSON_AddItemToArray(cc, cJSON_CreateNumber((double)r->coarse_cells[k]))
             : 1;
  for (int k = 0; ok && k < SL_EFFECT_COUNT; k++) {
    if (!sl_scene_effect_shown(p, k)) continue;
    const sl_effect *e = &r->e[k];
    cJSON *o = cJSON_AddObjectToObject(eff, e->name);
    ok = o && cJSON_AddItemToObject(o, "max_h2", num_or_null(e->max_h2)) &&
         cJSON_AddItemToObject(o, "nm", num_or_null(e->max_h2 * p->h2 * 1e9)) &&
         cJSON_AddItemToObject(o, "t_s", num_or_null(e->t_s)) &&
         cJSON_AddBoolToObject(o, "in_deck", e->in_deck) &&
         cJSON_AddBoolToObject(o, "droppable", e->droppable) &&
         cJSON_AddItemToObject(o, "saves", num_or_null(e->saves)) &&
         cJSON_AddStringToObject(o, "saves_how", e->saves_how) &&
         cJSON_AddStringToObject(o, "how", e->how);
  }
  for (int k = 0; ok && k < r->nwarn; k++) {
    char buf[SL_TEXT_CAP(sizeof r->warn[0])];
    sl_text_utf8(buf, sizeof buf, r->warn[k]);
    ok = cJSON_AddItemToArray(w, cJSON_CreateString(buf));
  }
  char *text = ok ? cJSON_Print(root) : NULL;
  cJSON_Delete(root);
  if (!text) SL_ERROR(SL_ERR_NOMEM, "out of memory for the scene's JSON");
  fprintf(f, "%s\n", text);
  free(text);
  if (ferror(f) || fflush(f)) SL_ERROR(SL_ERR_IO, "cannot write the scene's JSON");
  return SL_OK;
}
