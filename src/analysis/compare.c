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
 *   - each directory holds summary.json (status, scale_m, grid.cells,
 *     output_times_s), profiles.csv (t_s,x_m,h_m,delta_m,us_m,p_Pa; one row
 *     per cell per time, a time's rows contiguous, times increasing, two
 *     empty lines at every change of time and nowhere else - or none at all,
 *     as softlevel 0.1.0 wrote it) and
 *     series.csv (t_s first, one row per output time, and more between them
 *     with [time] series_count), all parseable, every line complete;
 *   - status "ok" (unless allow_incomplete), and then profiles.csv holds
 *     t_start_s (0, or where a restart began; 0 when absent) and every time of
 *     output_times_s after it; otherwise a leading part of that list;
 *     series.csv has a row at each of those times (the block times come
 *     from summary.json, not from series.csv): a file cut at a block boundary is found
 *     this way, one cut inside a block by the block structure and grid.cells;
 *   - t_s, x_m, h_m and delta_m are finite numbers;
 *   - the grids agree, scale_m agrees (or a scale is given), and at least one
 *     shared time is t > 0: t = 0 is the initial condition, identical by
 *     construction for two runs of one deck, so it proves nothing.
 */
#include "sl_compare.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_output.h"
#include "sl_text.h"

#define PROFILE_HEADER "t_s,x_m,h_m,delta_m,us_m,p_Pa"
#define SERIES_HEADER_START "t_s,"

/* What compare needs from one summary.json. */
typedef struct {
  char status[32]; /* "ok", "failed", "interrupted", ... (cut to fit) */
  double scale;    /* m, scale_m; NaN when absent (results of older versions) */
  double h2;       /* m, parameters.h2_m; NaN when absent */
  long cells;
  long series_count; /* parameters.series_count: rows between the blocks (0: none) */
  long n_out;
  double *t_out; /* s, n_out output times after t_start */
  double t_start; /* s, the first block's time: 0, or where a restart began */
} summary;

typedef struct {
  long nrows, cap;
  double *t, *x, *h, *d; /* one per row */
  long ncells, ntimes;   /* rows = ncells * ntimes */
  long sep;              /* empty lines between two blocks: 2, or 0 (softlevel 0.1.0) */
} profiles;

static void profiles_free(profiles *p)
{
  free(p->t);
  free(p->x);
  free(p->h);
  free(p->d);
  memset(p, 0, sizeof *p);
}

static int same_time(double a, double b)
{
  return fabs(a - b) <= 1e-12 * fmax(fabs(a), fabs(b));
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

/* The whole of path, NUL-terminated, into *text (the caller frees). */
static int slurp(const char *path, char **text)
{
  *text = sl_text_read_file(path, SIZE_MAX, NULL);
  if (*text) return SL_OK;
  if (errno == ENOMEM) SL_ERROR(SL_ERR_NOMEM, "out of memory reading %s", path);
  if (errno == EIO) SL_ERROR(SL_ERR_IO, "cannot read %s", path);
  SL_ERROR(SL_ERR_IO, "cannot open %s: %s", path, strerror(errno));
}

static void summary_free(summary *s)
{
  free(s->t_out);
  memset(s, 0, sizeof *s);
}

/* The one place that reads summary.json (as written by sl_writer_finish):
 * status, scale_m (m, > 0, or absent), parameters.h2_m (optional, for the
 * unit's name), grid.cells (>= 1), output_times_s (increasing, > 0; kept:
 * those after t_start_s) and t_start_s (>= 0).  Anything missing or of the
 * wrong type is SL_ERR_IO
 * naming the file and the field. */
static int read_summary(const char *dir, summary *s)
{
  char path[4096];
  memset(s, 0, sizeof *s);
  SL_TRY(join(path, sizeof path, dir, "summary.json"));
  char *text = NULL;
  SL_TRY(slurp(path, &text));
  cJSON *root = cJSON_Parse(text);
  free(text);
  if (!root)
    SL_ERROR(SL_ERR_IO, "%s: not valid JSON (truncated, or not written by softlevel)", path);
  int rc = SL_OK;
  const char *what = NULL;
  const cJSON *st = cJSON_GetObjectItemCaseSensitive(root, "status");
  const cJSON *h2 = cJSON_GetObjectItemCaseSensitive(
      cJSON_GetObjectItemCaseSensitive(root, "parameters"), "h2_m");
  const cJSON *sc = cJSON_GetObjectItemCaseSensitive(root, "scale_m");
  const cJSON *cells =
      cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(root, "grid"), "cells");
  const cJSON *times = cJSON_GetObjectItemCaseSensitive(root, "output_times_s");
  /* absent before 0.1.0's restarts: 0 */
  const cJSON *t0 = cJSON_GetObjectItemCaseSensitive(root, "t_start_s");
  if (!cJSON_IsString(st) || !st->valuestring)
    what = "\"status\" is missing or not a string";
  else if (sc && (!cJSON_IsNumber(sc) || !isfinite(sc->valuedouble) ||
                  !(sc->valuedouble > 0.0)))
    what = "\"scale_m\" is not a positive number of metres";
  else if (!cJSON_IsNumber(cells) || !(cells->valuedouble >= 1.0) ||
           cells->valuedouble > 1e15 || cells->valuedouble != floor(cells->valuedouble))
    what = "\"grid\": \"cells\" is missing or not a positive whole number";
  else if (!cJSON_IsArray(times))
    what = "\"output_times_s\" is missing or not an array";
  else if (t0 && !(cJSON_IsNumber(t0) && isfinite(t0->valuedouble) && t0->valuedouble >= 0.0))
    what = "\"t_start_s\" is not a time >= 0 s";
  if (what) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "%s: %s", path, what);
    goto done;
  }
  snprintf(s->status, sizeof s->status, "%s", st->valuestring);
  s->scale = sc ? sc->valuedouble : NAN;
  s->h2 = cJSON_IsNumber(h2) ? h2->valuedouble : NAN;
  s->cells = (long)cells->valuedouble;
  s->t_start = t0 ? t0->valuedouble : 0.0;
  /* absent before issue 11: no dense series */
  const cJSON *sc_n = cJSON_GetObjectItemCaseSensitive(
      cJSON_GetObjectItemCaseSensitive(root, "parameters"), "series_count");
  s->series_count = cJSON_IsNumber(sc_n) && sc_n->valuedouble > 0 ? (long)sc_n->valuedouble : 0;
  s->n_out = cJSON_GetArraySize(times);
  s->t_out = malloc((size_t)(s->n_out ? s->n_out : 1) * sizeof *s->t_out);
  if (!s->t_out) {
    rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory reading %s",
                      path);
    goto done;
  }
  long k = 0, i = 0;
  double prev = 0.0;
  const cJSON *item;
  cJSON_ArrayForEach(item, times)
  {
    double t = cJSON_IsNumber(item) ? item->valuedouble : NAN;
    if (!isfinite(t) || !(t > prev)) {
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s: \"output_times_s\"[%ld] is not a number above the one before "
                        "(and above 0 s)",
                        path, i);
      goto done;
    }
    prev = t;
    i++;
    /* a restart writes its start, then the output times after it */
    if (t > s->t_start) s->t_out[k++] = t;
  }
  s->n_out = k;
done:
  cJSON_Delete(root);
  if (rc < 0) summary_free(s);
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

/* strtod with the end pointer; an underflow (a subnormal or zero written as
 * such) is a number, an overflow is not. */
static int number(const char *s, char **end, double *v)
{
  errno = 0;
  *v = strtod(s, end);
  if (*end == s) return -1;
  if (errno == ERANGE && fabs(*v) > DBL_MIN) return -1;
  return 0;
}

/* Six comma-separated numbers, nothing else.  Returns 0 or -(field number). */
static int parse_row(char *s, double *v)
{
  for (int k = 0; k < 6; k++) {
    char *end;
    if (number(s, &end, &v[k]) < 0) return -1 - k;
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

static const char *const profile_column[] = {"t_s", "x_m", "h_m", "delta_m"};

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
  ssize_t got;
  int rc = SL_OK;
  if (getline(&line, &cap, f) == -1 || (ln = 1, strcmp(trim(line), PROFILE_HEADER) != 0)) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                      "%s:1: header is not \"%s\"", path, PROFILE_HEADER);
    goto done;
  }
  /* The block separator (SL_PROFILES_BLOCK_SEP): `blank` empty lines just
   * read; the first change of t_s fixes p->sep (2, or 0 for a file of 0.1.0),
   * and every later one must have the same, so the block count stays exact. */
  const long want_sep = (long)strlen(SL_PROFILES_BLOCK_SEP);
  long blank = 0;
  p->sep = -1;
  while ((got = getline(&line, &cap, f)) != -1) {
    ln++;
    /* a last line without its newline is a file cut short, maybe inside a number */
    if (line[got - 1] != '\n') {
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s:%ld: the last line is cut short (no end of line): the file is "
                        "truncated",
                        path, ln);
      goto done;
    }
    if (*trim(line) == '\0') {
      blank++;
      continue;
    }
    double v[6];
    int k = parse_row(line, v);
    if (k) {
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s:%ld: field %d is not a number followed by %s", path, ln, -k,
                        -k < 6 ? "a comma" : "the end of the line");
      goto done;
    }
    for (int c = 0; c < 4; c++)
      if (!isfinite(v[c])) {
        rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                          "%s:%ld: %s is %g, not a finite number: nothing can be compared "
                          "with it",
                          path, ln, profile_column[c], v[c]);
        goto done;
      }
    int new_block = p->nrows > 0 && v[0] != p->t[p->nrows - 1];
    if (blank && (p->nrows == 0 || !new_block || blank != want_sep)) {
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s:%ld: %ld empty line%s before this row; the file has exactly %ld "
                        "between two output times and nowhere else",
                        path, ln, blank, blank == 1 ? "" : "s", want_sep);
      goto done;
    }
    if (new_block) {
      if (p->sep < 0) p->sep = blank;
      if (blank != p->sep) {
        rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                          "%s:%ld: %ld empty lines before this output time but %ld before "
                          "the first one: the file has %ld at every change of time (or none, "
                          "as softlevel 0.1.0 wrote it)",
                          path, ln, blank, p->sep, want_sep);
        goto done;
      }
    }
    blank = 0;
    if ((rc = push(p, v)) < 0) goto done;
  }
  if (ferror(f)) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "cannot read %s", path);
    goto done;
  }
  if (blank && p->nrows > 0) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                      "%s:%ld: the file ends with an empty line: it was cut after a block "
                      "separator (truncated)",
                      path, ln);
    goto done;
  }
  if (p->sep < 0) p->sep = want_sep; /* one block: no separator to see */
  if (p->nrows == 0) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "%s: no data rows", path);
    goto done;
  }
  /* the rows of one time are contiguous: the first block fixes the grid */
  long n = 1;
  while (n < p->nrows && p->t[n] == p->t[0]) n++;
  if (p->nrows % n != 0) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                      "%s: %ld rows are not a whole number of %ld-cell profiles (truncated?)",
                      path, p->nrows, n);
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
                          r + 2 + b * p->sep, r + 1, n, p->t[b * n]);
        goto done;
      }
    }
    if (b > 0 && !(p->t[b * n] > p->t[(b - 1) * n])) {
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s:%ld: output times are not increasing (%g s after %g s)", path,
                        b * n + 2 + b * p->sep, p->t[b * n], p->t[(b - 1) * n]);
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

/* The t_s column of dir/series.csv into *t (the caller frees), *n rows. */
static int read_series_times(const char *dir, double **t, long *n)
{
  char path[4096];
  *t = NULL;
  *n = 0;
  SL_TRY(join(path, sizeof path, dir, "series.csv"));
  FILE *f = fopen(path, "r");
  if (!f) SL_ERROR(SL_ERR_IO, "cannot open %s: %s", path, strerror(errno));
  char *line = NULL;
  size_t cap = 0;
  long ln = 0, tcap = 0;
  ssize_t got;
  int rc = SL_OK;
  if (getline(&line, &cap, f) == -1 ||
      (ln = 1, strncmp(line, SERIES_HEADER_START, strlen(SERIES_HEADER_START)) != 0)) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                      "%s:1: header does not start with \"%s\"", path, SERIES_HEADER_START);
    goto done;
  }
  while ((got = getline(&line, &cap, f)) != -1) {
    ln++;
    char *end;
    double v;
    if (line[got - 1] != '\n' || number(line, &end, &v) < 0 || *end != ',' || !isfinite(v)) {
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s:%ld: %s", path, ln,
                        line[got - 1] != '\n' ? "the last line is cut short (truncated)"
                                              : "t_s is not a finite number followed by a comma");
      goto done;
    }
    if (*n == tcap) {
      tcap = tcap ? 2 * tcap : 64;
      double *q = realloc(*t, (size_t)tcap * sizeof *q);
      if (!q) {
        rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__,
                          "out of memory reading %s", path);
        goto done;
      }
      *t = q;
    }
    (*t)[(*n)++] = v;
  }
  if (ferror(f))
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "cannot read %s", path);
done:
  free(line);
  fclose(f);
  if (rc < 0) {
    free(*t);
    *t = NULL;
    *n = 0;
  }
  return rc;
}

/* profiles.csv is the whole of what summary.json and series.csv say was
 * written: t = 0 then output_times_s in order (all of them when the status is
 * ok), each of those times in series.csv (which may hold more: a dense
 * series), and grid.cells cells per time. */
static int check_whole(const char *dir, const summary *s, const profiles *p)
{
  if (p->ncells != s->cells)
    SL_ERROR(SL_ERR_IO,
             "%s/profiles.csv has %ld cells per output time but %s/summary.json says %ld "
             "(truncated, or from another run)",
             dir, p->ncells, dir, s->cells);
  long n = p->ncells;
  if (p->ntimes > s->n_out + 1)
    SL_ERROR(SL_ERR_IO,
             "%s/profiles.csv holds %ld output times, but %s/summary.json lists only %ld "
             "(t = 0 and %ld outputs): the files are from different runs",
             dir, p->ntimes, dir, s->n_out + 1, s->n_out);
  for (long b = 0; b < p->ntimes; b++) {
    double t = p->t[b * n], want = b == 0 ? s->t_start : s->t_out[b - 1];
    if (!same_time(t, want))
      SL_ERROR(SL_ERR_IO,
               "%s/profiles.csv: output time %ld is t = %.17g s, but %s/summary.json lists "
               "%.17g s there: the files are from different runs",
               dir, b, t, dir, want);
  }
  if (!strcmp(s->status, "ok") && p->ntimes != s->n_out + 1)
    SL_ERROR(SL_ERR_IO,
             "%s/profiles.csv holds %ld complete output times, but %s/summary.json says the run "
             "finished (status ok) with %ld (t = 0 and %ld outputs): the file is truncated",
             dir, p->ntimes, dir, s->n_out + 1, s->n_out);
  double *ts = NULL;
  long nt = 0;
  SL_TRY(read_series_times(dir, &ts, &nt));
  int rc = SL_OK;
  if (s->series_count == 0) { /* one row per block, the blocks' times */
    if (nt != p->ntimes)
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s/profiles.csv holds %ld complete output times but %s/series.csv has "
                        "%ld rows: one of them is truncated",
                        dir, p->ntimes, dir, nt);
    for (long b = 0; rc == SL_OK && b < nt; b++)
      if (!same_time(ts[b], p->t[b * n]))
        rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                          "%s/series.csv:%ld: t = %.17g s, but output time %ld of "
                          "%s/profiles.csv is %.17g s (from another run?)",
                          dir, b + 2, ts[b], b, dir, p->t[b * n]);
    free(ts);
    return rc;
  }
  /* series.csv has a row at every block's time, in order, and may have more
   * between them ([time] series_count: rows without profiles); its times
   * increase; a run cut short may end with rows after the last block */
  long j = 0;
  for (long i = 1; rc == SL_OK && i < nt; i++)
    if (!(ts[i] > ts[i - 1]))
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s/series.csv:%ld: t = %.17g s does not increase (from another run?)",
                        dir, i + 2, ts[i]);
  for (long b = 0; rc == SL_OK && b < p->ntimes; b++) {
    double tb = p->t[b * n];
    while (j < nt && ts[j] < tb && !same_time(ts[j], tb)) j++;
    if (j == nt)
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s/profiles.csv holds %ld complete output times but %s/series.csv "
                        "(%ld rows) has no row at output time %ld, t = %.17g s: one of them is "
                        "truncated",
                        dir, p->ntimes, dir, nt, b, tb);
    else if (!same_time(ts[j], tb))
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "%s/series.csv:%ld: t = %.17g s, but output time %ld of "
                        "%s/profiles.csv is %.17g s (from another run?)",
                        dir, j + 2, ts[j], b, dir, tb);
    else
      j++;
  }
  /* a row after the last block at one of the output times: its block was lost */
  for (long i = j; rc == SL_OK && i < nt; i++)
    for (long b = p->ntimes; b <= s->n_out; b++)
      if (same_time(ts[i], s->t_out[b - 1])) {
        rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                          "%s/profiles.csv holds %ld complete output times but %s/series.csv "
                          "has a row at output time %ld, t = %.17g s: one of them is truncated",
                          dir, p->ntimes, dir, b, ts[i]);
        break;
      }
  if (rc == SL_OK && !strcmp(s->status, "ok") && j != nt)
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                      "%s/series.csv has %ld rows after the last output time %.17g s of a "
                      "finished run: from another run",
                      dir, nt - j, p->t[(p->ntimes - 1) * n]);
  free(ts);
  return rc;
}

/* One result directory, read and checked as a whole (see the top of the file). */
static int read_result(const char *dir, int allow_incomplete, summary *s, profiles *p)
{
  SL_TRY(read_summary(dir, s));
  int rc = SL_OK;
  if (strcmp(s->status, "ok") != 0 && !allow_incomplete) {
    rc = sl_error_set(SL_ERR_INVALID, __FILE__, __LINE__, __func__,
                      "%s/summary.json: status \"%s\", not \"ok\": the run did not finish "
                      "(--allow-incomplete compares the output times it completed)",
                      dir, s->status);
    goto fail;
  }
  if ((rc = read_profiles(dir, p)) < 0) goto fail;
  if ((rc = check_whole(dir, s, p)) < 0) {
    profiles_free(p);
    goto fail;
  }
  return SL_OK;
fail:
  summary_free(s);
  return rc;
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
  b->nrows = b->cap = n * nt;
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
  summary sa, sb;
  profiles a, b;
  SL_TRY(read_result(dir_a, o->allow_incomplete, &sa, &a));
  int rc = read_result(dir_b, o->allow_incomplete, &sb, &b);
  if (rc < 0) {
    summary_free(&sa);
    profiles_free(&a);
    return rc;
  }
  long fine_cells = b.ncells;
  if ((rc = restrict_finer(&a, &b)) < 0 || (rc = same_grid(&a, &b)) < 0) goto done;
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
  summary_free(&sa);
  summary_free(&sb);
  profiles_free(&a);
  profiles_free(&b);
  return rc;
}
