/*
 * compare.c - differences between the profiles of two output directories.
 *
 * For every output time t shared by A and B (|tA - tB| <= 1e-12 max(|tA|,|tB|))
 * and cells i = 1..N of the common grid:
 *   max_i |hA - hB|,  rms = sqrt((1/N) sum_i (hA - hB)^2),  and the same for delta,
 * reported in m and in units of a length scale L: the normalising scale the
 * runs report (summary.json scale_m: h2 for a step-like start, a profile's
 * height range otherwise), which A and B must share, or the length given as
 * --scale.  The unit is called "h2" when that scale is the runs' h2.
 * The grids must agree: same N and |xA - xB| <= 1e-9 dx at every cell.
 * Two output formats: a table for a person (with a verdict line) and CSV for
 * scripts (header t_s,max_dh_h2,rms_dh_h2,max_ddelta_h2,rms_ddelta_h2 - "_scale"
 * for "_h2" with --scale - one row per shared time, nothing else: the verdict
 * is the return value).
 *
 * The comparison is refused (a negative status, never a verdict) unless it
 * means something:
 *   - each directory is a whole result (sl_result_open: summary.json,
 *     profiles.csv and series.csv complete and consistent; status "ok", or
 *     with allow_incomplete "failed" or "interrupted"), the one rule set
 *     plot, field and collect apply too;
 *   - the grids agree, scale_m agrees (or a scale is given), and at least one
 *     shared time is t > 0: t = 0 is the initial condition, identical by
 *     construction for two runs of one deck, so it proves nothing.
 */
#include "sl_compare.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_output.h"
#include "sl_result.h"
#include "sl_stencil.h"
#include "sl_text.h"

typedef sl_result profiles;

static int same_time(double a, double b) { return fabs(a - b) <= 1e-12 * fmax(fabs(a), fabs(b)); }

static void domain(const profiles *p, double *lo, double *hi)
{
  long n = p->ncells;
  double dx = n > 1 ? (p->x[n - 1] - p->x[0]) / (n - 1) : 0.0;
  *lo = p->x[0] - 0.5 * dx;
  *hi = p->x[n - 1] + 0.5 * dx;
}

/* [grid] order of a result (summary.json grid.order; 2 when absent, as
 * results before the fourth-order scheme). */
static int grid_order(const profiles *p)
{
  const cJSON *o = cJSON_GetObjectItemCaseSensitive(
      cJSON_GetObjectItemCaseSensitive(p->summary, "grid"), "order");
  return cJSON_IsNumber(o) && o->valuedouble == 4.0 ? 4 : 2;
}

/* h and delta of every block of p as cell averages: an order-4 result wrote
 * point values at the centres (sl_film_fields), turned back by the exact
 * inverse (sl_stencil_to_averages); order 2 wrote its averages. */
static int to_averages(profiles *p)
{
  int order = grid_order(p);
  if (order != 4) return SL_OK;
  long n = p->ncells;
  for (long k = 0; k < p->ntimes; k++)
    if (sl_stencil_to_averages(order, p->h + k * n, p->h + k * n, n) < 0 ||
        sl_stencil_to_averages(order, p->d + k * n, p->d + k * n, n) < 0)
      SL_ERROR(SL_ERR_NOMEM, "out of memory for the %ld-cell averages", n);
  return SL_OK;
}

/* The one rule for "the error of a run against a finer run of itself"
 * (compare, and bench's sl_err through sl_compare_finer): B, on a grid r >= 1
 * times finer than A's on the same domain (B's cells a multiple of A's, the
 * same ends to 1e-9 of A's spacing), is restricted to A's grid by averaging
 * the r fine cells of each coarse cell, both taken as cell averages first
 * (to_averages).  The state is the cell average of the thickness (finite
 * volumes, for both orders), so the mean of the r fine averages is the
 * average over the coarse cell itself: the restriction adds no error of its
 * own, at any order.  Interpolating point values to the coarse centres
 * instead (compare's rule before issue 17) compares a coarse order-2 run's
 * averages with point values: a difference dx^2 h''/24, of the order of the
 * error measured.  With r = 1 (and !force) nothing is done: two runs on one
 * grid are compared as written. */
static int restrict_finer(profiles *a, profiles *b, int force)
{
  double alo, ahi, blo, bhi;
  domain(a, &alo, &ahi);
  domain(b, &blo, &bhi);
  long n = a->ncells, nf = b->ncells;
  if (nf < n || nf % n || (nf == n && !force)) return SL_OK; /* same_grid says why */
  double dx = (ahi - alo) / (double)n;
  if (!(fabs(alo - blo) <= 1e-9 * dx && fabs(ahi - bhi) <= 1e-9 * dx))
    SL_ERROR(SL_ERR_INVALID,
             "the grids differ: A has %ld cells on [%g, %g] m, B has %ld cells on [%g, %g] m "
             "(a finer B must span the same domain)",
             n, alo, ahi, nf, blo, bhi);
  SL_TRY(to_averages(a));
  SL_TRY(to_averages(b));
  long r = nf / n, nt = b->ntimes;
  for (long k = 0; k < nt; k++) {
    const double *fh = b->h + k * nf, *fd = b->d + k * nf, *fx = b->x + k * nf;
    for (long i = 0; i < n; i++) {
      double hs = 0.0, ds = 0.0, xs = 0.0;
      for (long j = 0; j < r; j++) {
        hs += fh[i * r + j];
        ds += fd[i * r + j];
        xs += fx[i * r + j];
      }
      xs /= (double)r;
      if (fabs(xs - a->x[i]) > 1e-6 * dx)
        SL_ERROR(SL_ERR_INVALID,
                 "the grids do not nest: the mean of B's cells %ld..%ld is at %g m, A's cell "
                 "%ld at %g m",
                 i * r, i * r + r - 1, xs, i, a->x[i]);
      /* in place: row k * n + i is never read again (k * n + i <= k * nf + i * r) */
      long row = k * n + i;
      b->t[row] = b->t[k * nf];
      b->x[row] = a->x[i];
      b->h[row] = hs / (double)r;
      b->d[row] = ds / (double)r;
    }
  }
  b->ncells = n;
  b->nrows = n * nt;
  return SL_OK;
}

static int same_grid(const profiles *a, const profiles *b)
{
  double alo, ahi, blo, bhi;
  domain(a, &alo, &ahi);
  domain(b, &blo, &bhi);
  if (a->ncells != b->ncells)
    SL_ERROR(SL_ERR_INVALID,
             "the grids differ: A has %ld cells on [%g, %g] m, B has %ld cells on [%g, %g] m",
             a->ncells, alo, ahi, b->ncells, blo, bhi);
  long n = a->ncells, worst = 0;
  double dx = n > 1 ? (ahi - alo) / n : 0.0, dmax = 0.0;
  for (long i = 0; i < n; i++) {
    double e = fabs(a->x[i] - b->x[i]);
    if (e > dmax) {
      dmax = e;
      worst = i;
    }
  }
  if (dmax > 1e-9 * dx || (n == 1 && dmax > 0.0))
    SL_ERROR(SL_ERR_INVALID,
             "the grids differ: A and B have %ld cells but x_m differ by up to %g m "
             "(%.3g of the spacing, at cell %ld); A is on [%g, %g] m, B on [%g, %g] m",
             n, dmax, dx > 0.0 ? dmax / dx : INFINITY, worst, alo, ahi, blo, bhi);
  return SL_OK;
}

/* A length with its unit, by the deck's rules (sl_deck_parse_quantity: any
 * UDUNITS-2 length that is a pure multiple of m), and > 0. */
int sl_compare_parse_length(const char *text, double *m)
{
  if (!text || !m) SL_ERROR(SL_ERR_INVALID, "sl_compare_parse_length: NULL argument");
  double v = 0.0;
  int rc = sl_deck_parse_quantity("--scale", text, "m", &v);
  if (rc == SL_ERR_DECK) { /* a usage error here; the message names --scale and quotes text */
    char msg[2048];
    snprintf(msg, sizeof msg, "%s", sl_error_message());
    SL_ERROR(SL_ERR_USAGE, "%s", msg);
  }
  if (rc != SL_OK) return rc;
  if (!(v > 0.0))
    SL_ERROR(SL_ERR_USAGE, "--scale: expected a positive length (e.g. 120 nm), got '%s'", text);
  *m = v;
  return SL_OK;
}

int sl_compare_dirs(const char *dir_a, const char *dir_b, const sl_compare_opts *o, FILE *out)
{
  if (!o) SL_ERROR(SL_ERR_INVALID, "sl_compare_dirs: NULL options");
  sl_compare_format fmt = o->format;
  double tol = o->tol;
  if (fmt != SL_COMPARE_TABLE && fmt != SL_COMPARE_CSV)
    SL_ERROR(SL_ERR_INVALID, "sl_compare_dirs: unknown format %d", (int)fmt);
  if (!dir_a || !dir_b) SL_ERROR(SL_ERR_INVALID, "sl_compare_dirs: NULL directory");
  if (!(tol >= 0.0))
    SL_ERROR(SL_ERR_INVALID, "sl_compare_dirs: tolerance must be >= 0 (got %g)", tol);
  if (!(o->scale_m >= 0.0) || !isfinite(o->scale_m))
    SL_ERROR(SL_ERR_INVALID, "sl_compare_dirs: scale must be 0 or a length > 0 (got %g m)",
             o->scale_m);
  int flags = o->allow_incomplete ? SL_RESULT_ALLOW_INCOMPLETE : 0;
  sl_result *ra = NULL, *rb = NULL;
  SL_TRY(sl_result_open(&ra, dir_a, flags));
  int rc = sl_result_open(&rb, dir_b, flags);
  if (rc < 0) {
    sl_result_close(&ra);
    return rc;
  }
  long fine_cells = rb->ncells;
  if ((rc = restrict_finer(ra, rb, 0)) < 0 || (rc = same_grid(ra, rb)) < 0) goto done;
  /* read-only views from here on (the summaries' fields and the profiles) */
  const sl_result a = *ra, b = *rb, sa = *ra, sb = *rb;
  /* the unit of the differences: the runs' scale only when it is one number
   * for both; named h2 when it is their h2 (a step-like start) */
  double L = o->scale_m;
  const char *lab = "scale";
  if (L == 0.0) {
    const char *absent = isnan(sa.scale) ? dir_a : isnan(sb.scale) ? dir_b : NULL;
    if (absent) {
      rc = SL_SET(SL_ERR_INVALID,
                  "%s/summary.json has no \"scale_m\" (the normalising scale of the "
                  "run, written since the [initial] section: an older result?); give "
                  "the length the differences are measured in, e.g. --scale 120nm",
                  absent);
      goto done;
    }
    if (!(fabs(sa.scale - sb.scale) <= 1e-12 * fmax(sa.scale, sb.scale))) {
      rc = SL_SET(SL_ERR_INVALID,
                  "the normalising scales differ: %s/summary.json has scale_m = %g m, "
                  "%s/summary.json scale_m = %g m (h2 = %g m and %g m), so \"units of "
                  "the scale\" means nothing; give the length the differences are "
                  "measured in, e.g. --scale %gnm",
                  dir_a, sa.scale, dir_b, sb.scale, sa.h2, sb.h2, sa.scale * 1e9);
      goto done;
    }
    L = sa.scale;
    if (L == sa.h2) lab = "h2";
  }
  /* the shared times first: a refusal prints nothing */
  long n = a.ncells, shared = 0, shared_pos = 0;
  long *pair = malloc((size_t)(2 * a.ntimes) * sizeof *pair); /* (index in A, index in B) */
  if (!pair) {
    SL_FAIL(rc, done, SL_ERR_NOMEM, "out of memory");
  }
  for (long ta = 0, tb = 0; ta < a.ntimes; ta++) {
    double t = a.t[ta * n];
    while (tb < b.ntimes && b.t[tb * n] < t && !same_time(b.t[tb * n], t)) tb++;
    if (tb == b.ntimes) break;
    if (!same_time(b.t[tb * n], t)) continue;
    pair[2 * shared] = ta;
    pair[2 * shared + 1] = tb++;
    shared++;
    shared_pos += t > 0.0;
  }
  if (shared_pos == 0) {
    free(pair);
    SL_FAIL(rc, done, SL_ERR_INVALID,
            "%s and %s have no output time t > 0 in common (%ld and %ld output times, "
            "%ld shared%s): nothing to compare",
            dir_a, dir_b, a.ntimes, b.ntimes, shared,
            shared ? ", t = 0 only, the initial condition" : "");
  }
  double worst = 0.0;
  int over = 0;
  if (out && fmt == SL_COMPARE_CSV) {
    fprintf(out, "t_s,max_dh_%s,rms_dh_%s,max_ddelta_%s,rms_ddelta_%s\n", lab, lab, lab, lab);
  } else if (out) {
    /* the directory names as a terminal may show them (control bytes escaped) */
    char *ea = malloc(SL_TEXT_CAP(strlen(dir_a))), *eb = malloc(SL_TEXT_CAP(strlen(dir_b)));
    if (!ea || !eb) {
      free(ea);
      free(eb);
      SL_FAIL(rc, done, SL_ERR_NOMEM, "out of memory");
    }
    sl_text_printable(ea, SL_TEXT_CAP(strlen(dir_a)), dir_a);
    sl_text_printable(eb, SL_TEXT_CAP(strlen(dir_b)), dir_b);
    if (o->scale_m > 0.0)
      fprintf(out,
              "# A = %s, B = %s, scale = %g m (--scale; scale_m = %g m in A, %g m in B), "
              "%ld cells, tolerance %g scale\n",
              ea, eb, L, sa.scale, sb.scale, n, tol);
    else
      fprintf(out, "# A = %s, B = %s, %s = %g m (scale_m), %ld cells, tolerance %g %s\n", ea, eb,
              lab, L, n, tol, lab);
    if (fine_cells != n)
      fprintf(out,
              "# B's %ld cells brought to A's %ld cells (cell averages, each the mean of "
              "%ld fine ones)\n",
              fine_cells, n, fine_cells / n);
    free(ea);
    free(eb);
    char c[4][24];
    snprintf(c[0], sizeof c[0], "max|dh|/%s", lab);
    snprintf(c[1], sizeof c[1], "rms_dh/%s", lab);
    snprintf(c[2], sizeof c[2], "max|dd|/%s", lab);
    snprintf(c[3], sizeof c[3], "rms_dd/%s", lab);
    fprintf(out, "# %-12s %13s %13s %13s %13s %13s %13s %13s %13s\n", "t_s", c[0], c[1],
            "max|dh|_m", "rms_dh_m", c[2], c[3], "max|dd|_m", "rms_dd_m");
  }
  for (long k = 0; k < shared; k++) {
    long ta = pair[2 * k], tb = pair[2 * k + 1];
    double t = a.t[ta * n];
    const double *ha = a.h + ta * n, *hb = b.h + tb * n;
    const double *da = a.d + ta * n, *db = b.d + tb * n;
    /* every value is finite (read_profiles), so these are too */
    double mh = 0.0, sh = 0.0, md = 0.0, sd = 0.0;
    for (long i = 0; i < n; i++) {
      double eh = ha[i] - hb[i], ed = da[i] - db[i];
      mh = fmax(mh, fabs(eh));
      md = fmax(md, fabs(ed));
      sh += eh * eh;
      sd += ed * ed;
    }
    sh = sqrt(sh / n);
    sd = sqrt(sd / n);
    /* t = 0 is shown but not judged: the initial state is the scheme's
     * projection of the start (at [grid] order = 4 the step's cut cosine
     * series, which rings, against the exact step of `linear` or the cell
     * averages of order 2), not a result */
    if (t != 0.0) {
      if (!(mh <= tol * L) || !(md <= tol * L)) over = 1;
      worst = fmax(worst, fmax(mh, md) / L);
    }
    if (out && fmt == SL_COMPARE_CSV)
      fprintf(out, "%.17g,%.9e,%.9e,%.9e,%.9e\n", t, mh / L, sh / L, md / L, sd / L);
    else if (out)
      fprintf(out, "  %-12.6g %13.4e %13.4e %13.4e %13.4e %13.4e %13.4e %13.4e %13.4e\n", t, mh / L,
              sh / L, mh, sh, md / L, sd / L, md, sd);
  }
  free(pair);
  if (out && fmt == SL_COMPARE_TABLE)
    fprintf(out,
            "# %ld shared output times t > 0%s; largest difference %.4e %s: %s (tolerance %g "
            "%s)\n",
            shared_pos, shared > shared_pos ? " (and t = 0)" : "", worst, lab,
            over ? "OVER" : "within", tol, lab);
  if (out && (fflush(out) != 0 || ferror(out))) {
    SL_FAIL(rc, done, SL_ERR_IO, "cannot write the comparison: %s", strerror(errno));
  }
  rc = over ? 1 : 0;
done:
  sl_result_close(&ra);
  sl_result_close(&rb);
  return rc;
}

int sl_compare_finer(const char *dir_a, const char *dir_ref, double scale_m, int with_t0,
                     sl_compare_error *e)
{
  if (!dir_a || !dir_ref || !e || !(scale_m > 0.0))
    SL_ERROR(SL_ERR_INVALID, "sl_compare_finer: bad argument");
  memset(e, 0, sizeof *e);
  sl_result *ra = NULL, *rb = NULL;
  SL_TRY(sl_result_open(&ra, dir_a, 0));
  int rc = sl_result_open(&rb, dir_ref, 0);
  long n = ra->ncells, nf = rb ? rb->ncells : 0;
  if (rc == SL_OK && (nf < n || nf % n))
    rc = SL_SET(SL_ERR_INVALID, "the reference's %ld cells are not a multiple of A's %ld", nf, n);
  if (rc == SL_OK) rc = restrict_finer(ra, rb, 1);
  double emax = -1.0, ssq = 0.0;
  long cnt = 0;
  for (long k = 0; rc == SL_OK && k < ra->ntimes; k++) {
    double t = ra->block_t[k];
    if (t == 0.0 && !with_t0) continue;
    long kb = 0;
    while (kb < rb->ntimes && !same_time(rb->block_t[kb], t)) kb++;
    if (kb == rb->ntimes) {
      rc = SL_SET(SL_ERR_INVALID, "%s lacks the output time t = %.17g s of %s", dir_ref, t, dir_a);
      break;
    }
    for (long i = 0; i < n; i++) {
      double d = fabs(ra->h[k * n + i] - rb->h[kb * n + i]) / scale_m;
      if (isnan(d)) {
        rc = SL_SET(SL_ERR_INVALID, "NaN in the data");
        break;
      }
      if (d > emax) {
        emax = d;
        e->t_at_max_s = t;
        e->x_at_max_m = ra->x[i];
      }
      ssq += d * d;
      cnt++;
    }
    e->ntimes++;
  }
  if (rc == SL_OK && e->ntimes == 0) rc = SL_SET(SL_ERR_INVALID, "no output times to compare");
  if (rc == SL_OK) {
    e->max = emax;
    e->rms = sqrt(ssq / (double)cnt);
    e->ratio = nf / n;
  }
  sl_result_close(&ra);
  sl_result_close(&rb);
  return rc;
}
