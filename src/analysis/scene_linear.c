/*
 * scene_linear.c - the rows of `check`'s report that the paper's linear
 * solutions size (scene.c's banner: "Linear terms"), and the assumption
 * warnings read from the deck's own linear solution.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scene_internal.h"
#include "sl_error.h"
#include "sl_linear.h"
#include "sl_mem.h"
#include "sl_text.h"

#define MAX_POINTS 1024

/* ------------------------------------------------------------ linear */

typedef struct {
  long n;     /* evaluation points */
  double *x;  /* m, absolute (cell centres) */
  double *xs; /* m, x - x_step (the infinite-line solution's frame) */
} points;

/* The h of the infinite-line (modal = 0) or finite-domain (modal = 1)
 * linear solution of q at every output time: h[k n .. (k + 1) n). */
static int linear_h(const sl_params *q, const points *pt, int modal, double *h, double *delta)
{
  int rc = SL_OK;
  sl_linear *L = NULL;
  sl_linear_modal *M = NULL;
  if (modal) {
    const double xs[4] = {q->xmin, q->x_step, q->x_step, q->xmax};
    const double ds[4] = {-0.5 * q->h2, -0.5 * q->h2, 0.5 * q->h2, 0.5 * q->h2};
    rc = sl_linear_modal_create(&M, q, 4, xs, ds);
  } else {
    rc = sl_linear_create(&L, q);
  }
  for (size_t k = 0; rc == SL_OK && k < q->n_outputs; k++) {
    double *hk = h + k * (size_t)pt->n, *dk = delta ? delta + k * (size_t)pt->n : NULL;
    rc = modal ? sl_linear_modal_eval(M, q->t_out[k], pt->n, pt->x, hk, dk, NULL, NULL)
               : sl_linear_eval(L, q->t_out[k], pt->n, pt->xs, hk, dk, NULL, NULL);
  }
  sl_linear_destroy(&L);
  sl_linear_modal_destroy(&M);
  return rc;
}

/* A row's solution failed with rc < 0: out of memory and an interrupt end
 * the report (rc); any other failure marks e (and e2 unless NULL) not
 * estimated, with its message, and the report goes on (SL_OK). */
static int row_failed(sl_effect *e, sl_effect *e2, int rc)
{
  if (rc == SL_ERR_NOMEM || rc == SL_ERR_INTERRUPTED) return rc;
  char why[sizeof e->how - 16];
  snprintf(why, sizeof why, "%s", sl_error_message());
  scene_not_estimated(e, why);
  if (e2) scene_not_estimated(e2, why);
  return SL_OK;
}

/* Effect = max|h(a) - h(b)| of two linear solutions; hb may be given
 * (already computed, then b is not used). */
static int linear_effect(sl_effect *e, const sl_params *p, const points *pt, const sl_params *a,
                         int modal_a, const sl_params *b, const double *hb_given, double *ha,
                         double *hb, const char *how)
{
  int rc = linear_h(a, pt, modal_a, ha, NULL);
  if (rc == SL_OK && !hb_given) rc = linear_h(b, pt, 0, hb, NULL);
  if (rc < 0) return row_failed(e, NULL, rc);
  e->max_h2 = scene_max_diff(p, pt->n, ha, hb_given ? hb_given : hb, &e->t_s);
  snprintf(e->how, sizeof e->how, "%s", how);
  return SL_OK;
}

/* Linear effects near the step.  A linear solution's quadrature has nodes
 * in proportion to max|x - x_step| (sl_linear.c: its panels resolve cos(l x)
 * there), and the differences of two solutions live near the step (on
 * Fig. 5, 2 um from it the Stokes ones are below 0.2 of their maximum at
 * t <= 1e3 s, and fall on beyond), so each output time's solutions are
 * evaluated on |x - x_step| <= X only, X = WIN_SPAN max(w(t), h0, l_e),
 * doubled until each difference over the window's outer quarter is at most
 * WIN_EDGE of its maximum (or the window holds every point).  Outside it the
 * effects are taken as 0: hs, hv are copies of hl, hs there.
 * Effects es = |h(sq) - hl| and, unless vq is NULL (then ev may be NULL),
 * ev = |h(vq) - h(sq)|; hl: a solution at every point (the Stokes rows: the
 * lubrication one, sq the instantaneous Stokes, vq the viscous layer's). */
#define WIN_SPAN 2.0
#define WIN_EDGE 0.1
static int near_step(const sl_params *p, const points *pt, const sl_params *sq, const sl_params *vq,
                     const double *hl, double *hs, double *hv, sl_effect *es, sl_effect *ev)
{
  sl_linear *S = NULL, *V = NULL;
  sl_effect unused;
  if (!ev) ev = &unused;
  int rc = sl_linear_create(&S, sq);
  if (rc == SL_OK && vq) rc = sl_linear_create(&V, vq);
  double xr = 0.0, span0 = fmax(sl_params_h0(p), sl_params_elastic_range(p));
  for (long i = 0; i < pt->n; i++) xr = fmax(xr, fabs(pt->xs[i]));
  es->max_h2 = ev->max_h2 = 0.0;
  es->t_s = ev->t_s = p->t_out[0];
  for (size_t k = 0; rc == SL_OK && k < p->n_outputs; k++) {
    size_t o = k * (size_t)pt->n;
    double t = p->t_out[k], X = WIN_SPAN * fmax(sl_params_levelling_width(p, t), span0);
    double ms = 0.0, mv = 0.0;
    for (;;) {
      if (X >= xr) X = INFINITY;
      long i0 = 0, i1 = pt->n;
      while (i0 < i1 && pt->xs[i0] < -X) i0++;
      while (i1 > i0 && pt->xs[i1 - 1] > X) i1--;
      if ((rc = sl_linear_eval(S, t, i1 - i0, pt->xs + i0, hs + o + i0, NULL, NULL, NULL)) < 0)
        break;
      if (V && (rc = sl_linear_eval(V, t, i1 - i0, pt->xs + i0, hv + o + i0, NULL, NULL, NULL)) < 0)
        break;
      double es_in = 0.0, es_out = 0.0, ev_in = 0.0, ev_out = 0.0;
      for (long i = i0; i < i1; i++) {
        double ds = fabs(hs[o + i] - hl[o + i]) / p->h2;
        double dv = V ? fabs(hv[o + i] - hs[o + i]) / p->h2 : 0.0;
        if (!isfinite(ds)) ds = INFINITY;
        if (!isfinite(dv)) dv = INFINITY;
        es_in = fmax(es_in, ds);
        ev_in = fmax(ev_in, dv);
        if (fabs(pt->xs[i]) >= 0.75 * X) {
          es_out = fmax(es_out, ds);
          ev_out = fmax(ev_out, dv);
        }
      }
      ms = es_in;
      mv = ev_in;
      if (isinf(X) || (es_out <= WIN_EDGE * es_in && ev_out <= WIN_EDGE * ev_in)) {
        for (long i = 0; i < pt->n; i++)
          if (i < i0 || i >= i1) {
            hs[o + i] = hl[o + i];
            if (V) hv[o + i] = hs[o + i];
          }
        break;
      }
      X *= 2.0;
    }
    if (ms > es->max_h2) {
      es->max_h2 = ms;
      es->t_s = t;
    }
    if (mv > ev->max_h2) {
      ev->max_h2 = mv;
      ev->t_s = t;
    }
  }
  sl_linear_destroy(&S);
  sl_linear_destroy(&V);
  if (isinf(es->max_h2)) es->max_h2 = NAN;
  if (isinf(ev->max_h2)) ev->max_h2 = NAN;
  return rc;
}

/* Effect = max|h(q) - hl| with q's solution near the step only (near_step). */
static int near_step_effect(const sl_params *p, const points *pt, const sl_params *q,
                            const double *hl, double *h, sl_effect *e, const char *how)
{
  int rc = near_step(p, pt, q, NULL, hl, h, NULL, e, NULL);
  if (rc < 0) return row_failed(e, NULL, rc);
  snprintf(e->how, sizeof e->how, "%s", how);
  return SL_OK;
}

/* The grid runs' cut (scene.c's banner: "Grid"): the deck's domain cut to
 * |x - x_step| <= X in whole cells of the coarsest grid run, for X = L/2,
 * L/4, ... (L the longer side of the step) while the cut's ends move h, the
 * finite-domain linear solution of the cut against the infinite line's hd at
 * the points pt inside it, by at most the tolerance (the domain row's
 * measure of the deck's own ends); the last such cut, or none. */
#define CUT_MIN 16 /* cells of the coarsest grid run a cut keeps at least */
static int grid_cut(const sl_params *p, const sl_params *d, const points *pt, const double *hd,
                    double *hc, scene_cut *cut)
{
  cut->lo = cut->hi = 0;
  cut->moved_h2 = NAN;
  if (cut->quanta < 2 * CUT_MIN) return SL_OK;
  double q = (p->xmax - p->xmin) / (double)cut->quanta; /* a coarsest cell */
  double X = 0.5 * fmax(p->x_step - p->xmin, p->xmax - p->x_step);
  for (; X > 0.0; X *= 0.5) {
    long lo = (long)floor((p->x_step - X - p->xmin) / q),
         hi = (long)floor((p->xmax - p->x_step - X) / q);
    if (lo < 0) lo = 0;
    if (hi < 0) hi = 0;
    if (cut->quanta - lo - hi < CUT_MIN) break;
    sl_params c = *d;
    c.xmin = p->xmin + (double)lo * q;
    c.xmax = p->xmax - (double)hi * q;
    long i0 = 0, i1 = pt->n;
    while (i0 < i1 && pt->x[i0] < c.xmin) i0++;
    while (i1 > i0 && pt->x[i1 - 1] > c.xmax) i1--;
    points in = {i1 - i0, pt->x + i0, pt->xs + i0};
    int rc = linear_h(&c, &in, 1, hc, NULL);
    if (rc == SL_ERR_NOMEM || rc == SL_ERR_INTERRUPTED) return rc;
    if (rc < 0) break; /* not measured: no (further) cut */
    double m = 0.0;
    for (size_t k = 0; k < p->n_outputs; k++)
      for (long i = 0; i < in.n; i++) {
        double dh = fabs(hc[k * (size_t)in.n + i] - hd[k * (size_t)pt->n + i0 + i]) / p->h2;
        m = isfinite(dh) ? fmax(m, dh) : INFINITY;
      }
    if (!(m <= p->check_tol)) break;
    cut->lo = lo;
    cut->hi = hi;
    cut->moved_h2 = m;
  }
  return SL_OK;
}

/* The linear effects and the assumption checks that read linear solutions. */
int scene_assess_linear(const sl_params *p, sl_scene_report *r, scene_cut *cut)
{
  sl_effect *e = r->e;
  cut->lo = cut->hi = 0;
  cut->moved_h2 = NAN;
  if (p->initial != SL_INITIAL_STEP) {
    const char *why = "the linear estimates need [initial] shape = step";
    int lin[] = {SL_EFFECT_ELASTICITY, SL_EFFECT_WALL_SHEAR, SL_EFFECT_STOKES, SL_EFFECT_DOMAIN,
                 SL_EFFECT_RESPONSE_TIME};
    for (size_t k = 0; k < sizeof lin / sizeof lin[0]; k++) scene_not_estimated(&e[lin[k]], why);
    return SL_OK;
  }
  /* every stride-th cell centre, at most MAX_POINTS of them (on the four
   * scenes of tests/verify/scene.sh, 2048 cells, every linear estimate from
   * every second cell is that from every cell to 3 digits; from every fourth
   * the Stokes one is 9 % low) */
  double dx = (p->xmax - p->xmin) / (double)p->cells;
  long stride = (p->cells + MAX_POINTS - 1) / MAX_POINTS;
  points pt = {(p->cells + stride - 1) / stride, NULL, NULL};
  size_t nt = p->n_outputs * (size_t)pt.n;
  double *hd = malloc(nt * sizeof *hd), *ha = malloc(nt * sizeof *ha),
         *hb = malloc(nt * sizeof *hb), *dd = malloc(nt * sizeof *dd),
         *hv = malloc(nt * sizeof *hv);
  pt.x = malloc((size_t)pt.n * sizeof *pt.x);
  pt.xs = malloc((size_t)pt.n * sizeof *pt.xs);
  int rc = SL_OK;
  if (!hd || !ha || !hb || !dd || !hv || !pt.x || !pt.xs) {
    SL_FAIL(rc, done, SL_ERR_NOMEM, "out of memory for the scene's linear solutions");
  }
  for (long i = 0; i < pt.n; i++) {
    pt.x[i] = p->xmin + ((double)(i * stride) + 0.5) * dx;
    pt.xs[i] = pt.x[i] - p->x_step;
  }
  /* the deck's model, linear (the lubrication liquid unless the deck says stokes) */
  sl_params d = *p;
  if (d.wall_shear == SL_WALL_SHEAR_NONLINEAR) d.wall_shear = SL_WALL_SHEAR_LINEAR;
  if (d.poisson < 0.5) d.drag = SL_DRAG_OFF; /* its lubrication solutions: docs/model.md §4 */
  if ((rc = linear_h(&d, &pt, 0, hd, dd)) < 0) {
    if (rc == SL_ERR_NOMEM) goto done;
    char why[160];
    snprintf(why, sizeof why, "%s", sl_error_message());
    int lin[] = {SL_EFFECT_ELASTICITY, SL_EFFECT_WALL_SHEAR, SL_EFFECT_STOKES, SL_EFFECT_DOMAIN,
                 SL_EFFECT_RESPONSE_TIME};
    for (size_t k = 0; k < sizeof lin / sizeof lin[0]; k++) scene_not_estimated(&e[lin[k]], why);
    rc = SL_OK;
    goto done;
  }
  int elastic = p->substrate == SL_SUBSTRATE_ELASTIC;

  if (elastic) {
    sl_params q = d;
    q.substrate = SL_SUBSTRATE_RIGID;
    q.wall_shear = SL_WALL_SHEAR_OFF;
    if ((rc = near_step_effect(p, &pt, &q, hd, ha, &e[SL_EFFECT_ELASTICITY],
                               "linear: elastic vs rigid")) < 0)
      goto done;
    sl_params a = d, b = d;
    a.liquid = b.liquid = SL_LIQUID_LUBRICATION;
    a.wall_shear = SL_WALL_SHEAR_LINEAR;
    b.wall_shear = SL_WALL_SHEAR_OFF;
    /* without the wall shear, b is the deck's own linear model when the deck
     * has none (a lubrication liquid): its h is hd, not solved again */
    const double *hb_given =
        d.liquid == SL_LIQUID_LUBRICATION && d.wall_shear == SL_WALL_SHEAR_OFF ? hd : NULL;
    /* with the wall shear, a is the deck's own model when the deck has it */
    const int a_is_deck = d.liquid == SL_LIQUID_LUBRICATION && d.wall_shear == SL_WALL_SHEAR_LINEAR;
    if (hb_given || a_is_deck)
      rc = near_step_effect(p, &pt, hb_given ? &a : &b, hd, ha, &e[SL_EFFECT_WALL_SHEAR],
                            "linear: wall_shear = linear vs off");
    else
      rc = linear_effect(&e[SL_EFFECT_WALL_SHEAR], p, &pt, &a, 0, &b, NULL, ha, hb,
                         "linear: wall_shear = linear vs off");
    if (rc < 0) goto done;
  } else {
    e[SL_EFFECT_ELASTICITY].max_h2 = e[SL_EFFECT_WALL_SHEAR].max_h2 = 0.0;
    snprintf(e[SL_EFFECT_ELASTICITY].how, sizeof e->how, "rigid substrate: no layer");
    snprintf(e[SL_EFFECT_WALL_SHEAR].how, sizeof e->how, "rigid substrate: no layer");
  }
  if ((rc = linear_effect(&e[SL_EFFECT_DOMAIN], p, &pt, &d, 1, NULL, hd, ha, NULL,
                          "linear: finite domain (modal) vs infinite line")) < 0)
    goto done;
  if ((rc = grid_cut(p, &d, &pt, hd, ha, cut)) < 0) goto done;
  if (sl_scene_effect_shown(p, SL_EFFECT_COMPRESSIBILITY)) {
    /* against an incompressible layer of the same mu (the deck's drag = off
     * included: docs/model.md §4) */
    sl_params q = d;
    q.poisson = 0.5;
    if ((rc = linear_effect(&e[SL_EFFECT_COMPRESSIBILITY], p, &pt, &q, 0, NULL, hd, ha, NULL,
                            "linear: poisson vs 0.5, same mu")) < 0)
      goto done;
  }
  /* stokes: the Stokes solution of the instantaneous layer against
   * lubrication; response_time (docs/model.md §14): the Stokes solution with
   * the viscous loading of the layer, from the deck's start (undeformed, the
   * natural one, when the deck has none), against the instantaneous one */
  {
    sl_params sq = d, lq = d, vq = d;
    sq.liquid = SL_LIQUID_STOKES;
    sq.response = SL_RESPONSE_INSTANTANEOUS;
    sq.layer = SL_LAYER_RELAXED;
    lq.liquid = SL_LIQUID_LUBRICATION;
    lq.response = SL_RESPONSE_INSTANTANEOUS;
    lq.layer = SL_LAYER_RELAXED;
    vq.liquid = SL_LIQUID_STOKES;
    vq.response = SL_RESPONSE_VISCOUS;
    vq.layer = p->response == SL_RESPONSE_VISCOUS ? p->layer : SL_LAYER_UNDEFORMED;
    const double *hl = hd;
    if (d.liquid != SL_LIQUID_LUBRICATION) { /* a Stokes deck: its lubrication solution */
      rc = linear_h(&lq, &pt, 0, hb, NULL);
      hl = hb;
    }
    sl_effect *es = &e[SL_EFFECT_STOKES], *ev = &e[SL_EFFECT_RESPONSE_TIME];
    if (rc == SL_OK) rc = near_step(p, &pt, &sq, elastic ? &vq : NULL, hl, ha, hv, es, ev);
    if (rc < 0) {
      if ((rc = row_failed(es, ev, rc)) < 0) goto done;
    } else {
      snprintf(es->how, sizeof e->how, "linear: liquid = stokes vs lubrication");
      snprintf(ev->how, sizeof e->how, "%s",
               vq.layer == SL_LAYER_UNDEFORMED
                   ? "linear Stokes: response = viscous (undeformed) vs instantaneous"
                   : "linear Stokes: response = viscous (relaxed) vs instantaneous");
    }
    if (!elastic) {
      ev->max_h2 = 0.0;
      ev->t_s = NAN;
      snprintf(ev->how, sizeof e->how, "rigid substrate: no layer");
    }
  }

  /* assumptions: lubrication at the first output's scale, the layer's
   * deformation against the film, the slopes at the first output */
  double h0 = sl_params_h0(p), w1 = sl_params_levelling_width(p, p->t_out[0]);
  if (h0 / w1 > LUB_LIMIT)
    scene_warn(r,
               "lubrication is not enough at the first output: h0/w(t1) = %.3g > %.1f (w(t1) = "
               "0.53 (gamma h0^3 t1/eta)^(1/4) = %.3g m); the film's thickness is not small "
               "against its levelling width (compare `softlevel linear` with [model] liquid = "
               "stokes, or start later)",
               h0 / w1, LUB_LIMIT, w1);
  double dmax = 0.0;
  for (size_t i = 0; i < nt; i++) dmax = fmax(dmax, fabs(dd[i]));
  if (elastic && dmax > DELTA_LIMIT * p->h1)
    scene_warn(r,
               "the layer's deformation is comparable to the film: max|delta| = %.3g m (linear) "
               "is %.2g h1 (> %.1f h1); the model's small-deformation assumptions are stretched",
               dmax, dmax / p->h1, DELTA_LIMIT);
  {
    /* slopes: the linear solution at the first output on a fine local
     * grid of +-10 w(t1) around the step (the steepest part) */
    enum { NS = 2001 };
    static double xs[NS], hs[NS];
    double half = 10.0 * w1, ds = 2.0 * half / (NS - 1), smax = 0.0;
    for (int i = 0; i < NS; i++) xs[i] = -half + ds * i;
    sl_linear *L = NULL;
    if (sl_linear_create(&L, &d) == SL_OK &&
        sl_linear_eval(L, p->t_out[0], NS, xs, hs, NULL, NULL, NULL) == SL_OK) {
      for (int i = 1; i < NS; i++) smax = fmax(smax, fabs(hs[i] - hs[i - 1]) / ds);
      if (smax > SLOPE_LIMIT)
        scene_warn(r,
                   "slopes are not small at the first output: max|dh/dx| = %.3g (linear, t1 = "
                   "%.3g s) > %.1f; lubrication assumes small slopes",
                   smax, p->t_out[0], SLOPE_LIMIT);
    }
    sl_linear_destroy(&L);
  }
done:
  SL_FREE_ALL(hd, ha, hb, dd, hv, pt.x, pt.xs);
  return rc;
}
