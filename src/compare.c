/*
 * compare.c - differences between the profiles of two output directories.
 *
 * For every output time t shared by A and B (|tA - tB| <= 1e-12 max(|tA|,|tB|))
 * and cells i = 1..N of the common grid:
 *   max_i |hA - hB|,  rms = sqrt((1/N) sum_i (hA - hB)^2),  and the same for delta,
 * reported in m and in units of h2 (the step height of A's deck.ini).
 * The grids must agree: same N and |xA - xB| <= 1e-9 dx at every cell.
 * Two output formats: a table for a person (with a verdict line) and CSV for
 * scripts (header t_s,max_dh_h2,rms_dh_h2,max_ddelta_h2,rms_ddelta_h2, one row
 * per shared time, nothing else: the verdict is the return value).
 * Files: profiles.csv (t_s,x_m,h_m,delta_m,us_m,p_Pa; one row per cell per
 * time, a time's rows contiguous, times increasing) and deck.ini.
 */
#include "sl_compare.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sl_error.h"

#define PROFILE_HEADER "t_s,x_m,h_m,delta_m,us_m,p_Pa"

typedef struct {
  long nrows, cap;
  double *t, *x, *h, *d; /* one per row */
  long ncells, ntimes;   /* rows = ncells * ntimes */
} profiles;

static void profiles_free(profiles *p)
{
  free(p->t);
  free(p->x);
  free(p->h);
  free(p->d);
  memset(p, 0, sizeof *p);
}

static int join(char *buf, size_t n, const char *dir, const char *file)
{
  int k = snprintf(buf, n, "%s/%s", dir, file);
  if (k < 0 || (size_t)k >= n) SL_ERROR(SL_ERR_IO, "path too long: %s/%s", dir, file);
  return SL_OK;
}

static char *trim(char *s)
{
  while (isspace((unsigned char)*s)) s++;
  char *e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
  return s;
}

/* h2 (m) from the [film] section of dir/deck.ini: "h2 = <number> [m]". */
static int read_h2(const char *dir, double *h2)
{
  char path[4096];
  SL_TRY(join(path, sizeof path, dir, "deck.ini"));
  FILE *f = fopen(path, "r");
  if (!f) SL_ERROR(SL_ERR_IO, "cannot open %s: %s", path, strerror(errno));
  char *line = NULL;
  size_t cap = 0;
  long ln = 0;
  int in_film = 0, found = 0, rc = SL_OK;
  while (getline(&line, &cap, f) != -1) {
    ln++;
    char *s = line, *c = strpbrk(s, "#;");
    if (c) *c = '\0';
    s = trim(s);
    if (*s == '[') {
      char *e = strchr(s, ']');
      if (!e) {
        rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                          "%s:%ld: unterminated section header", path, ln);
        goto done;
      }
      *e = '\0';
      in_film = strcmp(trim(s + 1), "film") == 0;
      continue;
    }
    char *eq = strchr(s, '=');
    if (!in_film || !eq) continue;
    *eq = '\0';
    if (strcmp(trim(s), "h2") != 0) continue;
    char *v = trim(eq + 1), *end;
    errno = 0;
    double val = strtod(v, &end);
    char *unit = trim(end);
    if (end == v || errno == ERANGE || !isfinite(val) || !(val > 0.0)) {
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s:%ld: h2 must be a positive number of metres, got \"%s\"", path,
                        ln, v);
      goto done;
    }
    if (*unit && strcmp(unit, "m") != 0) {
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s:%ld: h2 unit \"%s\" is not m (the effective deck is in SI)",
                        path, ln, unit);
      goto done;
    }
    *h2 = val;
    found = 1;
  }
  if (!found)
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "%s: no h2 in section [film]",
                      path);
done:
  free(line);
  fclose(f);
  return rc;
}

static int push(profiles *p, const double *v)
{
  if (p->nrows == p->cap) {
    long cap = p->cap ? 2 * p->cap : 4096;
    double **arr[4] = {&p->t, &p->x, &p->h, &p->d};
    for (int i = 0; i < 4; i++) {
      double *q = realloc(*arr[i], (size_t)cap * sizeof *q);
      if (!q) SL_ERROR(SL_ERR_NOMEM, "out of memory reading profiles (%ld rows)", cap);
      *arr[i] = q;
    }
    p->cap = cap;
  }
  p->t[p->nrows] = v[0];
  p->x[p->nrows] = v[1];
  p->h[p->nrows] = v[2];
  p->d[p->nrows] = v[3];
  p->nrows++;
  return SL_OK;
}

/* Six comma-separated numbers, nothing else. */
static int parse_row(char *s, double *v)
{
  for (int k = 0; k < 6; k++) {
    char *end;
    errno = 0;
    v[k] = strtod(s, &end);
    if (end == s || errno == ERANGE) return -1 - k;
    while (*end == ' ' || *end == '\t') end++;
    if (k < 5) {
      if (*end != ',') return -1 - k;
      s = end + 1;
    } else if (*end && *end != '\n' && *end != '\r') {
      return -6;
    }
  }
  return 0;
}

static int read_profiles(const char *dir, profiles *p)
{
  char path[4096];
  memset(p, 0, sizeof *p);
  SL_TRY(join(path, sizeof path, dir, "profiles.csv"));
  FILE *f = fopen(path, "r");
  if (!f) SL_ERROR(SL_ERR_IO, "cannot open %s: %s", path, strerror(errno));
  char *line = NULL;
  size_t cap = 0;
  long ln = 0;
  int rc = SL_OK;
  if (getline(&line, &cap, f) == -1 || (ln = 1, strcmp(trim(line), PROFILE_HEADER) != 0)) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                      "%s:1: header is not \"%s\"", path, PROFILE_HEADER);
    goto done;
  }
  while (getline(&line, &cap, f) != -1) {
    ln++;
    if (*trim(line) == '\0') continue;
    double v[6];
    int k = parse_row(line, v);
    if (k) {
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s:%ld: field %d is not a number followed by %s", path, ln, -k,
                        -k < 6 ? "a comma" : "the end of the line");
      goto done;
    }
    if ((rc = push(p, v)) < 0) goto done;
  }
  if (p->nrows == 0) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "%s: no data rows", path);
    goto done;
  }
  /* the rows of one time are contiguous: the first block fixes the grid */
  long n = 1;
  while (n < p->nrows && p->t[n] == p->t[0]) n++;
  if (p->nrows % n != 0) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                      "%s: %ld rows are not a whole number of %ld-cell profiles", path,
                      p->nrows, n);
    goto done;
  }
  p->ncells = n;
  p->ntimes = p->nrows / n;
  double dx = n > 1 ? (p->x[n - 1] - p->x[0]) / (n - 1) : 0.0;
  for (long b = 0; b < p->ntimes; b++) {
    for (long i = 0; i < n; i++) {
      long r = b * n + i;
      if (p->t[r] != p->t[b * n] || fabs(p->x[r] - p->x[i]) > 1e-9 * fabs(dx)) {
        rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                          "%s:%ld: row %ld breaks the %ld-cell profile of t = %g s", path,
                          r + 2, r + 1, n, p->t[b * n]);
        goto done;
      }
    }
    if (b > 0 && !(p->t[b * n] > p->t[(b - 1) * n])) {
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s:%ld: output times are not increasing (%g s after %g s)", path,
                        b * n + 2, p->t[b * n], p->t[(b - 1) * n]);
      goto done;
    }
  }
  for (long i = 1; i < n; i++)
    if (!(p->x[i] > p->x[i - 1])) {
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s:%ld: x_m is not increasing within a profile", path, i + 2);
      goto done;
    }
done:
  free(line);
  fclose(f);
  if (rc < 0) profiles_free(p);
  return rc;
}

static void domain(const profiles *p, double *lo, double *hi)
{
  long n = p->ncells;
  double dx = n > 1 ? (p->x[n - 1] - p->x[0]) / (n - 1) : 0.0;
  *lo = p->x[0] - 0.5 * dx;
  *hi = p->x[n - 1] + 0.5 * dx;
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

int sl_compare_dirs(const char *dir_a, const char *dir_b, double tol_h2, FILE *out)
{
  return sl_compare_dirs_fmt(dir_a, dir_b, tol_h2, SL_COMPARE_TABLE, out);
}

int sl_compare_dirs_fmt(const char *dir_a, const char *dir_b, double tol_h2,
                        sl_compare_format fmt, FILE *out)
{
  if (fmt != SL_COMPARE_TABLE && fmt != SL_COMPARE_CSV)
    SL_ERROR(SL_ERR_INVALID, "sl_compare_dirs_fmt: unknown format %d", (int)fmt);
  if (!dir_a || !dir_b) SL_ERROR(SL_ERR_INVALID, "sl_compare_dirs: NULL directory");
  if (!(tol_h2 >= 0.0))
    SL_ERROR(SL_ERR_INVALID, "sl_compare_dirs: tolerance must be >= 0 (got %g)", tol_h2);
  double h2;
  SL_TRY(read_h2(dir_a, &h2));
  profiles a, b;
  SL_TRY(read_profiles(dir_a, &a));
  int rc = read_profiles(dir_b, &b);
  if (rc < 0) {
    profiles_free(&a);
    return rc;
  }
  if ((rc = same_grid(&a, &b)) < 0) goto done;
  long n = a.ncells, shared = 0;
  double worst = 0.0;
  int over = 0;
  if (out && fmt == SL_COMPARE_CSV) {
    fprintf(out, "t_s,max_dh_h2,rms_dh_h2,max_ddelta_h2,rms_ddelta_h2\n");
  } else if (out) {
    fprintf(out, "# A = %s, B = %s, h2 = %g m, %ld cells, tolerance %g h2\n", dir_a, dir_b, h2,
            n, tol_h2);
    fprintf(out, "# %-12s %12s %12s %12s %12s %12s %12s %12s %12s\n", "t_s", "max|dh|/h2",
            "rms_dh/h2", "max|dh|_m", "rms_dh_m", "max|dd|/h2", "rms_dd/h2", "max|dd|_m",
            "rms_dd_m");
  }
  for (long ta = 0, tb = 0; ta < a.ntimes; ta++) {
    double t = a.t[ta * n];
    while (tb < b.ntimes && b.t[tb * n] < t &&
           !(fabs(b.t[tb * n] - t) <= 1e-12 * fmax(fabs(t), fabs(b.t[tb * n]))))
      tb++;
    if (tb == b.ntimes) break;
    double tB = b.t[tb * n];
    if (!(fabs(tB - t) <= 1e-12 * fmax(fabs(t), fabs(tB)))) continue;
    const double *ha = a.h + ta * n, *hb = b.h + tb * n;
    const double *da = a.d + ta * n, *db = b.d + tb * n;
    double mh = 0.0, sh = 0.0, md = 0.0, sd = 0.0;
    for (long i = 0; i < n; i++) {
      double eh = ha[i] - hb[i], ed = da[i] - db[i];
      /* NaN must not compare as small */
      mh = (fabs(eh) > mh || isnan(eh)) ? fabs(eh) : mh;
      md = (fabs(ed) > md || isnan(ed)) ? fabs(ed) : md;
      sh += eh * eh;
      sd += ed * ed;
    }
    sh = sqrt(sh / n);
    sd = sqrt(sd / n);
    shared++;
    if (!(mh <= tol_h2 * h2) || !(md <= tol_h2 * h2)) over = 1;
    worst = (isnan(mh) || isnan(md)) ? NAN : fmax(worst, fmax(mh, md) / h2);
    if (out && fmt == SL_COMPARE_CSV)
      fprintf(out, "%.17g,%.9e,%.9e,%.9e,%.9e\n", t, mh / h2, sh / h2, md / h2, sd / h2);
    else if (out)
      fprintf(out, "  %-12.6g %12.4e %12.4e %12.4e %12.4e %12.4e %12.4e %12.4e %12.4e\n", t,
              mh / h2, sh / h2, mh, sh, md / h2, sd / h2, md, sd);
    tb++;
  }
  if (shared == 0) {
    rc = sl_error_set(SL_ERR_INVALID, __FILE__, __LINE__, __func__,
                      "%s and %s have no output time in common", dir_a, dir_b);
    goto done;
  }
  if (out && fmt == SL_COMPARE_TABLE)
    fprintf(out, "# %ld shared times; largest difference %.4e h2: %s (tolerance %g h2)\n",
            shared, worst, over ? "OVER" : "within", tol_h2);
  rc = over ? 1 : 0;
done:
  profiles_free(&a);
  profiles_free(&b);
  return rc;
}
