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
#include "sl_text.h"

typedef sl_result profiles;

static int same_time(double a, double b)
{
  return fabs(a - b) <= 1e-12 * fmax(fabs(a), fabs(b));
}

static void domain(const profiles *p, double *lo, double *hi)
{
  long n = p->ncells;
  double dx = n > 1 ? (p->x[n - 1] - p->x[0]) / (n - 1) : 0.0;
  *lo = p->x[0] - 0.5 * dx;
  *hi = p->x[n - 1] + 0.5 * dx;
}

/* B on a grid r >= 2 times finer than A's on the same domain (B's cells a
 * multiple of A's, the same ends to 1e-9 of A's spacing): B's values are
 * replaced by their values at A's centres.  A centre is a fine face when r
 * is even, interpolated from the four fine centres around it by
 * (-f[-2] + 9 f[-1] + 9 f[1] - f[2])/16 (fourth order for point values,
 * mirror ends), and a fine centre when r is odd.  So a run compares with
 * a finer run of itself: the difference is the coarse run's error, up to
 * the fine one's and O(dx^4) of the fine grid. */
static int restrict_finer(const profiles *a, profiles *b)
{
  double alo, ahi, blo, bhi;
  domain(a, &alo, &ahi);
  domain(b, &blo, &bhi);
  long n = a->ncells, nf = b->ncells;
  if (nf <= n || nf % n) return SL_OK; /* not finer: same_grid says why */
  double dx = (ahi - alo) / (double)n;
  if (!(fabs(alo - blo) <= 1e-9 * dx && fabs(ahi - bhi) <= 1e-9 * dx))
    SL_ERROR(SL_ERR_INVALID,
             "the grids differ: A has %ld cells on [%g, %g] m, B has %ld cells on [%g, %g] m "
             "(a finer B must span the same domain)", n, alo, ahi, nf, blo, bhi);
  long r = nf / n, nt = b->ntimes;
  double *t = malloc((size_t)(n * nt) * sizeof *t), *x = malloc((size_t)(n * nt) * sizeof *x),
         *h = malloc((size_t)(n * nt) * sizeof *h), *d = malloc((size_t)(n * nt) * sizeof *d);
  if (!t || !x || !h || !d) {
    free(t);
    free(x);
    free(h);
    free(d);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the %ld-cell restriction", n);
  }
  for (long k = 0; k < nt; k++) {
    const double *fh = b->h + k * nf, *fd = b->d + k * nf;
    for (long i = 0; i < n; i++) {
      long row = k * n + i;
      t[row] = b->t[k * nf];
      x[row] = a->x[i];
      if (r % 2) {
        h[row] = fh[i * r + r / 2];
        d[row] = fd[i * r + r / 2];
        continue;
      }
      long j = i * r + r / 2; /* fine cells j-1, j meet at the coarse centre */
      long m2 = j - 2 < 0 ? -1 - (j - 2) : j - 2, p1 = j + 1 >= nf ? 2 * nf - 1 - (j + 1) : j + 1;
      h[row] = (-fh[m2] + 9.0 * (fh[j - 1] + fh[j]) - fh[p1]) / 16.0;
      d[row] = (-fd[m2] + 9.0 * (fd[j - 1] + fd[j]) - fd[p1]) / 16.0;
    }
  }
  free(b->t);
  free(b->x);
  free(b->h);
  free(b->d);
  b->t = t;
  b->x = x;
  b->h = h;
  b->d = d;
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

int sl_compare_dirs(const char *dir_a, const char *dir_b, const sl_compare_opts *o,
                    FILE *out)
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
  if ((rc = restrict_finer(ra, rb)) < 0 || (rc = same_grid(ra, rb)) < 0) goto done;
  /* read-only views from here on (the summaries' fields and the profiles) */
  const sl_result a = *ra, b = *rb, sa = *ra, sb = *rb;
  /* the unit of the differences: the runs' scale only when it is one number
   * for both; named h2 when it is their h2 (a step-like start) */
  double L = o->scale_m;
  const char *lab = "scale";
  if (L == 0.0) {
    const char *absent = isnan(sa.scale) ? dir_a : isnan(sb.scale) ? dir_b : NULL;
    if (absent) {
      rc = sl_error_set(SL_ERR_INVALID, __FILE__, __LINE__, __func__,
                        "%s/summary.json has no \"scale_m\" (the normalising scale of the "
                        "run, written since the [initial] section: an older result?); give "
                        "the length the differences are measured in, e.g. --scale 120nm",
                        absent);
      goto done;
    }
    if (!(fabs(sa.scale - sb.scale) <= 1e-12 * fmax(sa.scale, sb.scale))) {
      rc = sl_error_set(SL_ERR_INVALID, __FILE__, __LINE__, __func__,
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
    rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
    goto done;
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
    rc = sl_error_set(SL_ERR_INVALID, __FILE__, __LINE__, __func__,
                      "%s and %s have no output time t > 0 in common (%ld and %ld output times, "
                      "%ld shared%s): nothing to compare",
                      dir_a, dir_b, a.ntimes, b.ntimes, shared,
                      shared ? ", t = 0 only, the initial condition" : "");
    goto done;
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
      rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
      goto done;
    }
    sl_text_printable(ea, SL_TEXT_CAP(strlen(dir_a)), dir_a);
    sl_text_printable(eb, SL_TEXT_CAP(strlen(dir_b)), dir_b);
    if (o->scale_m > 0.0)
      fprintf(out, "# A = %s, B = %s, scale = %g m (--scale; scale_m = %g m in A, %g m in B), "
                   "%ld cells, tolerance %g scale\n",
              ea, eb, L, sa.scale, sb.scale, n, tol);
    else
      fprintf(out, "# A = %s, B = %s, %s = %g m (scale_m), %ld cells, tolerance %g %s\n", ea, eb,
              lab, L, n, tol, lab);
    if (fine_cells != n)
      fprintf(out, "# B's %ld cells brought to A's %ld centres (4-point interpolation)\n",
              fine_cells, n);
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
      fprintf(out, "  %-12.6g %13.4e %13.4e %13.4e %13.4e %13.4e %13.4e %13.4e %13.4e\n", t,
              mh / L, sh / L, mh, sh, md / L, sd / L, md, sd);
  }
  free(pair);
  if (out && fmt == SL_COMPARE_TABLE)
    fprintf(out,
            "# %ld shared output times t > 0%s; largest difference %.4e %s: %s (tolerance %g "
            "%s)\n",
            shared_pos, shared > shared_pos ? " (and t = 0)" : "", worst, lab,
            over ? "OVER" : "within", tol, lab);
  if (out && (fflush(out) != 0 || ferror(out))) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                      "cannot write the comparison: %s", strerror(errno));
    goto done;
  }
  rc = over ? 1 : 0;
done:
  sl_result_close(&ra);
  sl_result_close(&rb);
  return rc;
}
