/*
 * initial.c - the state at t = 0 for every [initial] shape (sl_initial.h).
 *
 * Cells.  Cell i spans [x_i, x_{i+1}], x_i = xmin + i dx (x_N = xmax); the
 * state is the cell average of the excess thickness Delta = H - h0, so the
 * liquid volume sum (h0 + Delta_i) dx is the exact integral of the chosen
 * thickness over the domain (conservative starts).
 *
 * Step.  Delta = (h2/2) sign(x - s): -h2/2 or +h2/2, and the cell holding s
 * gets (h2/2)((x_{i+1} - s) - (s - x_i))/dx.
 *
 * Smooth step.  Delta = (h2/2) tanh(u), u = (x - s)/w, whose integral is
 * (h2/2) w log cosh u.  The cell average is
 *     (h2/2) (w/dx) [Lc(u_{i+1}) - Lc(u_i)],   Lc(u) = log cosh u,
 * with Lc(u) = |u| + log1p(exp(-2|u|)) - log 2, which neither overflows (cosh
 * does beyond |u| ~ 710) nor loses the small terms; the log 2 cancels in the
 * difference and is left out.  Where both ends are on the same side far from
 * s (|u| > 20), |u_{i+1}| - |u_i| = dx/w and the average is +-h2/2 (1 - O(e^-40)).
 *
 * Profile.  A CSV file in the grammar of sl_csv.h (a header naming each
 * column "name [unit]"); the columns x and one of h (the liquid-air surface
 * height above the undeformed solid, as profiles.csv's h_m) or thickness
 * are read, in any UDUNITS-2 length unit, the others ignored.  x strictly
 * increases, and the samples cover [xmin, xmax].  Between samples the profile is linear; the
 * cell averages are exact integrals of that interpolant, segment piece by
 * segment piece (so the pieces of all cells add up to the integral over the
 * domain: mass exact to round-off).  A surface height h becomes the
 * thickness through the solid's instantaneous response to the Laplace
 * pressure (docs/model.md §9, sl_elastic.h): per cosine mode m,
 * (h - h0)^ = Delta^/(1 + a_m), so Delta = (I + A)(h - h0), one transform
 * pair of src/model/elastic.c (A = 0 on a rigid substrate); a_0 = 0 keeps the mean,
 * which is then reset to its exact value (sl_film_set_mean).  The thickness
 * h0 + Delta must be > 0 in every cell (and a thickness column >= 0 at every
 * sample).  Errors are SL_ERR_DECK "FILE:LINE: ...".
 *
 * Scene (sl_frame): the deck's h1, h2 and x_step for step-like starts; for a
 * profile the t = 0 surface's end cells, its mid-level crossing nearest the
 * domain's centre and its height range.  Units: SI.
 */
#include "sl_initial.h"

#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sl_csv.h"
#include "sl_deck.h"
#include "sl_elastic.h"
#include "sl_error.h"
#include "sl_film.h"
#include "sl_restart.h"

/* ------------------------------------------------------------- analytic */

static double face(const sl_grid *g, long i)
{
  return i == g->n ? g->xmax : g->xmin + (double)i * g->dx;
}

static void step(const sl_params *p, const sl_grid *g, double *Delta)
{
  double half = 0.5 * p->h2, dx = g->dx, s = p->x_step;
  for (long i = 0; i < g->n; i++) {
    double xl = g->xmin + (double)i * dx, xr = xl + dx;
    if (xr <= s)
      Delta[i] = -half;
    else if (xl >= s)
      Delta[i] = half;
    else /* the step falls inside this cell: exact average */
      Delta[i] = half * (xr + xl - 2.0 * s) / dx;
  }
}

/* The step for the fourth-order scheme: the cell averages of its cosine
 * series cut at the grid's N modes.  Exact cell averages of a discontinuity
 * put aliases of the modes 2N - m, 2N + m, ... (amplitude ~ h2/(2N - m))
 * into every grid mode m; the scheme carries them as mode m, an O(dx^2)
 * error of the long waves that never decays faster than they do, so the
 * run would converge at second order whatever its stencils.  Without the
 * aliases the error is the scheme's own.  With Delta = -h2/2 + h2 H(x - s)
 * on [xmin, xmax] (L = xmax - xmin, lambda_m = pi m/L), the series
 * Delta = c_0 + 2 sum_m c_m cos(lambda_m (x - xmin)) has
 *   c_0 = -h2/2 + h2 (xmax - s)/L,  c_m = -(h2/L) sin(lambda_m (s - xmin))/lambda_m,
 * and a cell average multiplies mode m by sinc(theta/2), theta = pi m/N.
 * The mean (c_0) is the step's exactly, so is the mass.  The cut series
 * rings (Gibbs: the series overshoots by 9 % of h2, its cell averages by
 * 1.6 % on the default deck); the thickness must stay positive in every
 * cell (checked). */
static int step_modes(const sl_params *p, const sl_grid *g, double *Delta)
{
  long n = g->n;
  double *c = fftw_malloc((size_t)n * sizeof *c);
  fftw_plan plan = c ? fftw_plan_r2r_1d((int)n, c, Delta, FFTW_REDFT01, FFTW_ESTIMATE) : NULL;
  if (!plan) {
    fftw_free(c);
    SL_ERROR(SL_ERR_LIB, "could not plan the %ld-point cosine series of the step", n);
  }
  double h = p->h2, L = g->xmax - g->xmin, s = p->x_step - g->xmin;
  c[0] = -0.5 * h + h * (g->xmax - p->x_step) / L;
  for (long m = 1; m < n; m++) {
    double lam = M_PI * (double)m / L, half = 0.5 * M_PI * (double)m / (double)n;
    c[m] = -(h / L) * sin(lam * s) / lam * (sin(half) / half);
  }
  fftw_execute(plan); /* REDFT01: Delta_i = c_0 + 2 sum_m c_m cos(pi m (i + 1/2)/N) */
  fftw_destroy_plan(plan);
  fftw_free(c);
  for (long i = 0; i < n; i++)
    if (!(p->h1 + 0.5 * p->h2 + Delta[i] > 0.0))
      SL_ERROR(SL_ERR_DECK,
               "%s: the fourth-order start of the step (its cosine series cut at "
               "%ld modes) rings below zero thickness in cell %ld next to the step: h1 = %g m is "
               "too thin beside h2 = %g m for it; use [grid] order = 2",
               p->deck_path, n, i, p->h1, p->h2);
  return SL_OK;
}

/* log cosh u + log 2, overflow-safe (see the banner). */
static double lcosh(double u)
{
  double a = fabs(u);
  return a + log1p(exp(-2.0 * a));
}

static void smooth_step(const sl_params *p, const sl_grid *g, double *Delta)
{
  double half = 0.5 * p->h2, w = p->width, s = p->x_step;
  double ul = (face(g, 0) - s) / w;
  for (long i = 0; i < g->n; i++) {
    double ur = (face(g, i + 1) - s) / w, dxw = (face(g, i + 1) - face(g, i)) / w;
    /* same side: d = |ur| - |ul| + [log1p terms], the log1p terms being
     * below 1e-17 when both |u| > 20 */
    Delta[i] = half * (lcosh(ur) - lcosh(ul)) / dxw;
    ul = ur;
  }
}

/* ------------------------------------------------------------- profile */

typedef struct {
  const char *path; /* for messages */
  long n, cap;
  double *x, *v; /* m: positions and values (h or thickness) */
  long *line;    /* the file line of each sample */
  int is_h;      /* 1: v is the surface height h; 0: the thickness */
} profile;

static void profile_free(profile *pr)
{
  free(pr->x);
  free(pr->v);
  free(pr->line);
  memset(pr, 0, sizeof *pr);
}

static int push(profile *pr, double x, double v, long line)
{
  if (pr->n == pr->cap) {
    long cap = pr->cap ? 2 * pr->cap : 1024;
    double *x2 = realloc(pr->x, (size_t)cap * sizeof *x2);
    if (x2) pr->x = x2;
    double *v2 = realloc(pr->v, (size_t)cap * sizeof *v2);
    if (v2) pr->v = v2;
    long *l2 = realloc(pr->line, (size_t)cap * sizeof *l2);
    if (l2) pr->line = l2;
    if (!x2 || !v2 || !l2) SL_ERROR(SL_ERR_NOMEM, "%s: out of memory", pr->path);
    pr->cap = cap;
  }
  pr->x[pr->n] = x;
  pr->v[pr->n] = v;
  pr->line[pr->n] = line;
  pr->n++;
  return SL_OK;
}

/* The columns of the profile in c's header (x, and h or thickness) and
 * their unit factors, then its rows into pr (x increasing, values in m):
 * nothing of the deck is used, so the result holds for every deck naming
 * the file. */
static int parse_profile(profile *pr, sl_csv *c)
{
  int ix = sl_csv_column(c, "x"), ih = sl_csv_column(c, "h"), it = sl_csv_column(c, "thickness");
  if (ih >= 0 && it >= 0)
    SL_ERROR(SL_ERR_DECK,
             "%s:%ld: expected one column 'h' or 'thickness', got '%s' "
             "(column %d) and '%s' (column %d)",
             pr->path, c->header_line, c->name[ih < it ? ih : it], (ih < it ? ih : it) + 1,
             c->name[ih < it ? it : ih], (ih < it ? it : ih) + 1);
  if (ix < 0)
    SL_ERROR(SL_ERR_DECK,
             "%s:%ld: expected a header naming the columns 'x [unit]' and "
             "'h [unit]' (or 'thickness [unit]'), got no column 'x'",
             pr->path, c->header_line);
  int iv = ih >= 0 ? ih : it;
  if (iv < 0)
    SL_ERROR(SL_ERR_DECK,
             "%s:%ld: expected a column 'h [unit]' (surface height) or "
             "'thickness [unit]', got neither",
             pr->path, c->header_line);
  pr->is_h = ih >= 0;
  double xmul = 1, xdiv = 1, vmul = 1, vdiv = 1;
  SL_TRY(sl_csv_unit(c, ix, "m", "um", &xmul, &xdiv));
  SL_TRY(sl_csv_unit(c, iv, "m", "nm", &vmul, &vdiv));
  int more;
  while ((more = sl_csv_row(c)) > 0) {
    double x, v;
    SL_TRY(sl_csv_number(c, ix, xmul, xdiv, &x));
    SL_TRY(sl_csv_number(c, iv, vmul, vdiv, &v));
    if (pr->n > 0 && !(x > pr->x[pr->n - 1]))
      SL_ERROR(SL_ERR_DECK,
               "%s:%ld: expected x strictly increasing, got x = %.9g m after "
               "%.9g m (line %ld)",
               pr->path, c->line, x, pr->x[pr->n - 1], pr->line[pr->n - 1]);
    if (!pr->is_h && v < 0.0)
      SL_ERROR(SL_ERR_DECK, "%s:%ld: column 'thickness': expected a thickness >= 0, got '%s'",
               pr->path, c->line, c->field[iv]);
    SL_TRY(push(pr, x, v, c->line));
  }
  if (more < 0) return more;
  if (pr->n < 2)
    SL_ERROR(SL_ERR_DECK, "%s:%ld: expected at least 2 data rows after the header, got %ld",
             pr->path, pr->n ? pr->line[0] : c->header_line, pr->n);
  return SL_OK;
}

/* Do the samples of pr cover p's domain? */
static int covers(const profile *pr, const sl_params *p)
{
  if (pr->x[0] > p->xmin || pr->x[pr->n - 1] < p->xmax)
    SL_ERROR(SL_ERR_DECK,
             "%s:%ld: expected samples covering the domain [xmin, xmax] = "
             "[%.9g, %.9g] m, got x from %.9g m (line %ld) to %.9g m (line %ld)",
             pr->path, pr->x[0] > p->xmin ? pr->line[0] : pr->line[pr->n - 1], p->xmin, p->xmax,
             pr->x[0], pr->line[0], pr->x[pr->n - 1], pr->line[pr->n - 1]);
  return SL_OK;
}

/* The integral of the linear interpolant of segment k over [a, b] inside it. */
static double piece(const profile *pr, long k, double a, double b)
{
  double x0 = pr->x[k], x1 = pr->x[k + 1], s = (pr->v[k + 1] - pr->v[k]) / (x1 - x0);
  double va = pr->v[k] + s * (a - x0), vb = pr->v[k] + s * (b - x0);
  return 0.5 * (va + vb) * (b - a);
}

/* Cell averages of the interpolant into avg; the integral over the domain
 * into *total (the sum of the same pieces, Neumaier-compensated). */
static void cell_averages(const profile *pr, const sl_grid *g, double *avg, double *total)
{
  long k = 0;
  double sum = 0.0, comp = 0.0;
  for (long i = 0; i < g->n; i++) {
    double a = face(g, i), b = face(g, i + 1), in = 0.0;
    while (k + 1 < pr->n - 1 && pr->x[k + 1] <= a) k++;
    for (long j = k; j + 1 < pr->n && pr->x[j] < b; j++) {
      double lo = fmax(a, pr->x[j]), hi = fmin(b, pr->x[j + 1]);
      if (hi > lo) in += piece(pr, j, lo, hi);
    }
    avg[i] = in / (b - a);
    double t = sum + in;
    comp += fabs(sum) >= fabs(in) ? (sum - t) + in : (in - t) + sum;
    sum = t;
  }
  *total = sum + comp;
}

/* The sample nearest x: its line, for messages. */
static long line_near(const profile *pr, double x)
{
  long best = 0;
  for (long k = 1; k < pr->n; k++)
    if (fabs(pr->x[k] - x) < fabs(pr->x[best] - x)) best = k;
  return pr->line[best];
}

/* The last profile parsed, kept for the process: `check` starts the deck's
 * model from it several times (sl_scene's runs) and `run` once in the check
 * before the output directory and once in the driver, and a profile of
 * millions of rows takes seconds to parse.  It is used again only for the
 * same path whose file has the same device, inode, size, modification and
 * change times as when it was read (a stat before and after the read,
 * which must agree, or nothing is kept). */
static struct {
  char path[SL_PATH_CAP];
  struct stat st;
  profile pr;
  int valid;
} cache;
static long parses; /* profiles parsed (cache misses): sl_initial_profile_parses */

static int same_file(const struct stat *a, const struct stat *b)
{
  return a->st_dev == b->st_dev && a->st_ino == b->st_ino && a->st_size == b->st_size &&
         a->st_mtim.tv_sec == b->st_mtim.tv_sec && a->st_mtim.tv_nsec == b->st_mtim.tv_nsec &&
         a->st_ctim.tv_sec == b->st_ctim.tv_sec && a->st_ctim.tv_nsec == b->st_ctim.tv_nsec;
}

void sl_initial_finalize(void)
{
  profile_free(&cache.pr);
  cache.valid = 0;
  cache.path[0] = '\0';
}

long sl_initial_profile_parses(void) { return parses; }

/* The parsed profile of the CSV at path into *out (the cache's; valid until
 * the next call or sl_initial_finalize). */
static int load_profile(const char *path, const profile **out)
{
  struct stat before, after;
  int known = stat(path, &before) == 0;
  if (known && cache.valid && !strcmp(cache.path, path) && same_file(&before, &cache.st)) {
    cache.pr.path = cache.path;
    *out = &cache.pr;
    return SL_OK;
  }
  sl_csv c;
  SL_TRY(sl_csv_open(&c, path, "profile", "x [um],h [nm]"));
  known = known && stat(path, &after) == 0 && same_file(&before, &after);
  profile pr = {0};
  pr.path = path;
  parses++;
  int rc = parse_profile(&pr, &c);
  sl_csv_close(&c);
  if (rc < 0) {
    profile_free(&pr);
    return rc;
  }
  sl_initial_finalize();
  if (strlen(path) >= sizeof cache.path) known = 0;
  snprintf(cache.path, sizeof cache.path, "%s", path);
  cache.st = before;
  cache.pr = pr;
  cache.pr.path = cache.path;
  cache.valid = known; /* a file that changed while it was read is parsed again */
  *out = &cache.pr;
  return SL_OK;
}

/* The smallest thickness the start may have in a cell, relative to h0: the
 * cell averages of a thickness column are exact, but the mean reset
 * (sl_film_set_mean) and the solid's response of a height column add
 * round-off of about 1e-16 h0 per step, which could turn a zero thickness
 * into a tiny positive one that the solver then fails on. */
#define THICKNESS_FLOOR 1e-12

/* The full curvature (docs/model.md §15): the thickness excess of a surface
 * w (in place, Delta <- w + K F(w)), and the surface of a thickness excess
 * (the Newton solve of sl_elastic_curv_surface, to 1e-12). */
static int full_curvature_thickness(sl_elastic *E, double *w, long n)
{
  double *t = malloc((size_t)n * sizeof *t);
  if (!t) SL_ERROR(SL_ERR_NOMEM, "out of memory for the start's surface (%ld cells)", n);
  memcpy(t, w, (size_t)n * sizeof *t);
  sl_elastic_curv_thickness(E, t, w);
  free(t);
  return SL_OK;
}

static int full_curvature_surface(sl_elastic *E, const sl_params *p, const double *Delta,
                                  double *hsurf, long n)
{
  double *s = malloc(((size_t)n + 1) * sizeof *s), *pr = malloc((size_t)n * sizeof *pr);
  int rc = SL_OK;
  if (!s || !pr)
    rc = SL_SET(SL_ERR_NOMEM, "out of memory for the start's surface (%ld cells)", n);
  else if (sl_elastic_curv_surface(E, Delta, hsurf, s, pr, p->inner_tol, 50, 0) < 0)
    rc = SL_SET(SL_ERR_SOLVER,
                "the full curvature's surface of the starting profile did not converge "
                "(docs/model.md §15)");
  free(s);
  free(pr);
  return rc;
}

static int from_profile(const sl_params *p, const sl_grid *g, double *Delta, double *hsurf)
{
  const profile *prp = NULL;
  sl_elastic *E = NULL;
  int rc = load_profile(p->initial_file, &prp);
  if (rc < 0) return rc;
  const profile pr = *prp;
  if ((rc = covers(&pr, p)) < 0) return rc;
  double h0 = sl_params_h0(p), total;
  long n = g->n;
  cell_averages(&pr, g, Delta, &total);
  if (!pr.is_h)
    for (long i = 0; i < n; i++)
      if (!(Delta[i] > THICKNESS_FLOOR * h0))
        return SL_SET(SL_ERR_DECK,
                      "%s:%ld: expected a film thicker than zero everywhere, got a "
                      "thickness of %.6g m in the cell at x = %.6g m",
                      pr.path, line_near(&pr, g->x[i]), Delta[i], g->x[i]);
  double mean = total / (p->xmax - p->xmin) - h0;
  for (long i = 0; i < n; i++) Delta[i] -= h0;
  if (p->substrate == SL_SUBSTRATE_ELASTIC && (rc = sl_elastic_create(&E, p, g, NULL)) < 0)
    goto done;
  int curv = E && p->curvature == SL_CURVATURE_FULL; /* docs/model.md §15 */
  if (pr.is_h) {
    if (hsurf) memcpy(hsurf, Delta, (size_t)n * sizeof *hsurf); /* h - h0 */
    if (curv)
      SL_CHECK(rc, done, full_curvature_thickness(E, Delta, n));
    else if (E)
      sl_elastic_apply_one_plus_a(E, Delta);
  } else if (hsurf) {
    if (curv)
      SL_CHECK(rc, done, full_curvature_surface(E, p, Delta, hsurf, n));
    else if (E)
      sl_elastic_fields(E, Delta, hsurf, NULL, NULL, NULL);
    else
      memcpy(hsurf, Delta, (size_t)n * sizeof *hsurf);
  }
  sl_film_set_mean(Delta, n, mean);
  for (long i = 0; i < n; i++)
    if (!(h0 + Delta[i] > THICKNESS_FLOOR * h0)) {
      SL_FAIL(rc, done, SL_ERR_DECK,
              "%s:%ld: expected a film thicker than zero everywhere, got a thickness "
              "of %.6g m in the cell at x = %.6g m%s",
              pr.path, line_near(&pr, g->x[i]), h0 + Delta[i], g->x[i],
              pr.is_h ? " (derived from the surface height h: on a soft substrate "
                        "the liquid under a short bump of h is much thicker or "
                        "thinner than the bump)"
                      : "");
    }
  if (hsurf)
    for (long i = 0; i < n; i++) hsurf[i] += h0;
done:
  sl_elastic_destroy(&E);
  return rc;
}

/* ------------------------------------------------------------- scene */

static void profile_scene(const sl_grid *g, const double *h, sl_frame *s)
{
  long n = g->n;
  double lo = h[0], hi = h[0];
  for (long i = 1; i < n; i++) lo = fmin(lo, h[i]), hi = fmax(hi, h[i]);
  s->step_like = 0;
  s->h_left = h[0];
  s->dh = h[n - 1] - h[0];
  s->scale = hi - lo;
  double mid = 0.5 * (g->xmin + g->xmax), level = h[0] + 0.5 * s->dh;
  s->x_c = mid;
  double best = INFINITY;
  for (long i = 0; i + 1 < n; i++) {
    double a = h[i] - level, b = h[i + 1] - level;
    if (a == 0.0 || (a < 0.0) != (b < 0.0)) {
      double xc = a == 0.0 ? g->x[i] : g->x[i] + (g->x[i + 1] - g->x[i]) * a / (a - b);
      if (fabs(xc - mid) < best) best = fabs(xc - mid), s->x_c = xc;
    }
  }
}

/* ------------------------------------------------------------- public */

/* The frame of a step-like start: the deck's far fields, centre and h2. */
static sl_frame step_frame(const sl_params *p)
{
  return (sl_frame){1, p->x_step, p->h1, p->h2, p->h2};
}

int sl_initial_state(const sl_params *p, const sl_grid *g, double *Delta, double *t0_s,
                     sl_frame *scene)
{
  if (!p || !g || !Delta || !t0_s) SL_ERROR(SL_ERR_INVALID, "sl_initial_state: NULL argument");
  if (g->n != p->cells || g->xmin != p->xmin || g->xmax != p->xmax)
    SL_ERROR(SL_ERR_INVALID, "sl_initial_state: the grid is not the deck's");
  *t0_s = 0.0;
  sl_frame s = step_frame(p);
  switch (p->initial) {
  case SL_INITIAL_STEP:
    if (p->order == 4)
      SL_TRY(step_modes(p, g, Delta));
    else
      step(p, g, Delta);
    break;
  case SL_INITIAL_SMOOTH_STEP:
    smooth_step(p, g, Delta);
    break;
  case SL_INITIAL_PROFILE: {
    double *h = malloc((size_t)g->n * sizeof *h);
    if (!h) SL_ERROR(SL_ERR_NOMEM, "out of memory for the initial profile");
    int rc = from_profile(p, g, Delta, h);
    if (rc == SL_OK) profile_scene(g, h, &s);
    free(h);
    if (rc < 0) return rc;
    /* flat to round-off: the cell averages of a constant differ in their last bits */
    if (!(s.scale > 1e-12 * (fabs(s.h_left) + fabs(s.h_left + s.dh))))
      SL_ERROR(SL_ERR_DECK,
               "%s: expected a profile whose surface height varies over the "
               "domain, got a flat one (height range 0 m): nothing would level",
               p->initial_file);
    break;
  }
  case SL_INITIAL_RESTART:
    SL_TRY(sl_restart_state(p->from_dir, p->from_time, p, Delta, t0_s));
    break;
  default:
    SL_ERROR(SL_ERR_INVALID, "sl_initial_state: unknown shape %d", (int)p->initial);
  }
  if (scene) *scene = s;
  return SL_OK;
}

int sl_initial_frame(const sl_params *p, const sl_grid *g, sl_frame *scene)
{
  if (!p || !g || !scene) SL_ERROR(SL_ERR_INVALID, "sl_initial_frame: NULL argument");
  if (p->initial != SL_INITIAL_PROFILE) {
    *scene = step_frame(p);
    return SL_OK;
  }
  double *Delta = malloc((size_t)g->n * sizeof *Delta), t0;
  int rc =
      Delta ? sl_initial_state(p, g, Delta, &t0, scene) : SL_SET(SL_ERR_NOMEM, "out of memory");
  free(Delta);
  return rc;
}

int sl_initial_check(const sl_params *p)
{
  if (!p) SL_ERROR(SL_ERR_INVALID, "sl_initial_check: NULL argument");
  if (p->initial == SL_INITIAL_STEP || p->initial == SL_INITIAL_SMOOTH_STEP) return SL_OK;
  sl_grid *g = NULL;
  SL_TRY(sl_grid_create(&g, p->cells, p->xmin, p->xmax));
  double *Delta = malloc((size_t)p->cells * sizeof *Delta), t0;
  int rc = Delta ? sl_initial_state(p, g, Delta, &t0, NULL) : SL_SET(SL_ERR_NOMEM, "out of memory");
  free(Delta);
  sl_grid_destroy(&g);
  return rc;
}
