/*
 * result.c - a result directory read back and checked as a whole (the rules
 * are in sl_result.h; the files are those sl_output.h writes).
 *
 * Moved here from compare.c, which enforced them first, so that compare,
 * plot, field and collect refuse the same faults with the same messages:
 *   - summary.json: status, scale_m, parameters.h2_m, grid.cells,
 *     output_times_s (those after t_start_s kept), parameters.series_count;
 *   - profiles.csv: read whole (t, x, h, delta and, if asked, p per row), the
 *     block separator counted at every change of t_s, the first block fixing
 *     the grid;
 *   - series.csv: read whole, column by column (sl_result_series), every row
 *     as many fields as the header, each a number or empty (an undefined
 *     observable, NaN), t_s finite;
 *   - check_whole: profiles.csv is what summary.json and series.csv say was
 *     written: a file cut at a block boundary is found by the block times
 *     of summary.json, one cut inside a block by the block structure.
 * Every refusal is SL_ERR_USAGE (the directory named on the command line is
 * not a whole result): exit 2 for each command.  A file that exists but
 * cannot be read is SL_ERR_IO.
 */
#include "sl_result.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "sl_error.h"
#include "sl_output.h"
#include "sl_text.h"

#define PROFILE_HEADER "t_s,x_m,h_m,delta_m,us_m,p_Pa"
#define SERIES_HEADER_START "t_s,"
#define NOT_RESULT SL_ERR_USAGE

static int same_time(double a, double b)
{
  return fabs(a - b) <= 1e-12 * fmax(fabs(a), fabs(b));
}

static int join(char *buf, size_t n, const char *dir, const char *file)
{
  int k = snprintf(buf, n, "%s/%s", dir, file);
  if (k < 0 || (size_t)k >= n) SL_ERROR(NOT_RESULT, "path too long: %s/%s", dir, file);
  return SL_OK;
}

static char *trim(char *s)
{
  while (isspace((unsigned char)*s)) s++;
  char *e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
  return s;
}

/* "cannot open PATH: why" for a file of dir that is missing. */
static int cannot_open(const char *dir, const char *path, int err)
{
  if (err == ENOMEM) SL_ERROR(SL_ERR_NOMEM, "out of memory reading %s", path);
  if (err == EIO) SL_ERROR(SL_ERR_IO, "cannot read %s", path);
  SL_ERROR(NOT_RESULT, "'%s' is not a result directory: cannot open %s: %s", dir, path,
           strerror(err));
}

/* summary.json as written by sl_writer_finish.  Anything missing or of the
 * wrong type is a refusal naming the file and the field. */
static int read_summary(sl_result *s)
{
  char path[4096];
  SL_TRY(join(path, sizeof path, s->dir, "summary.json"));
  char *text = sl_text_read_file(path, SIZE_MAX, NULL);
  if (!text) return cannot_open(s->dir, path, errno);
  cJSON *root = cJSON_Parse(text);
  free(text);
  if (!root)
    SL_ERROR(NOT_RESULT, "%s: not valid JSON (truncated, or not written by softlevel)", path);
  s->summary = root;
  const char *what = NULL;
  const cJSON *par = cJSON_GetObjectItemCaseSensitive(root, "parameters");
  const cJSON *st = cJSON_GetObjectItemCaseSensitive(root, "status");
  const cJSON *h2 = cJSON_GetObjectItemCaseSensitive(par, "h2_m");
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
  if (what) SL_ERROR(NOT_RESULT, "%s: %s", path, what);
  snprintf(s->status, sizeof s->status, "%s", st->valuestring);
  s->scale = sc ? sc->valuedouble : NAN;
  s->h2 = cJSON_IsNumber(h2) ? h2->valuedouble : NAN;
  s->cells = (long)cells->valuedouble;
  s->t_start = t0 ? t0->valuedouble : 0.0;
  /* absent before issue 11: no dense series */
  const cJSON *sc_n = cJSON_GetObjectItemCaseSensitive(par, "series_count");
  s->series_count = cJSON_IsNumber(sc_n) && sc_n->valuedouble > 0 ? (long)sc_n->valuedouble : 0;
  int n = cJSON_GetArraySize(times);
  s->t_out = malloc((size_t)(n ? n : 1) * sizeof *s->t_out);
  if (!s->t_out) SL_ERROR(SL_ERR_NOMEM, "out of memory reading %s", path);
  long k = 0, i = 0;
  double prev = 0.0;
  const cJSON *item;
  cJSON_ArrayForEach(item, times)
  {
    double t = cJSON_IsNumber(item) ? item->valuedouble : NAN;
    if (!isfinite(t) || !(t > prev))
      SL_ERROR(NOT_RESULT,
               "%s: \"output_times_s\"[%ld] is not a number above the one before "
               "(and above 0 s)",
               path, i);
    prev = t;
    i++;
    /* a restart writes its start, then the output times after it */
    if (t > s->t_start) s->t_out[k++] = t;
  }
  s->n_out = k;
  return SL_OK;
}

static int push(sl_result *p, long *cap, const double *v)
{
  if (p->nrows == *cap) {
    long c2 = *cap ? 2 * *cap : 4096;
    double **arr[5] = {&p->t, &p->x, &p->h, &p->d, &p->p};
    for (int i = 0; i < 5; i++) {
      if (i == 4 && !p->p) break;
      double *q = realloc(*arr[i], (size_t)c2 * sizeof *q);
      if (!q) SL_ERROR(SL_ERR_NOMEM, "out of memory reading profiles (%ld rows)", c2);
      *arr[i] = q;
    }
    *cap = c2;
  }
  p->t[p->nrows] = v[0];
  p->x[p->nrows] = v[1];
  p->h[p->nrows] = v[2];
  p->d[p->nrows] = v[3];
  if (p->p) p->p[p->nrows] = v[5];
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

static const char *const profile_column[] = {"t_s", "x_m", "h_m", "delta_m", "us_m", "p_Pa"};

static int read_profiles(sl_result *p, int flags)
{
  char path[4096];
  SL_TRY(join(path, sizeof path, p->dir, "profiles.csv"));
  FILE *f = fopen(path, "r");
  if (!f) return cannot_open(p->dir, path, errno);
  if (flags & SL_RESULT_PRESSURE) {
    p->p = malloc(sizeof *p->p); /* grown with the others by push */
    if (!p->p) {
      fclose(f);
      SL_ERROR(SL_ERR_NOMEM, "out of memory reading %s", path);
    }
  }
  char *line = NULL;
  size_t cap = 0;
  long ln = 0, rcap = 0;
  ssize_t got;
  int rc = SL_OK;
  if (getline(&line, &cap, f) == -1 || (ln = 1, strcmp(trim(line), PROFILE_HEADER) != 0)) {
    rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                      "%s:1: header is not \"%s\"", path, PROFILE_HEADER);
    goto done;
  }
  /* The block separator (SL_PROFILES_BLOCK_SEP): `blank` empty lines just
   * read; the first change of t_s fixes p->sep (2, or 0 for a file of 0.1.0),
   * and every later one must have the same, so the block count stays exact. */
  const long want_sep = (long)strlen(SL_PROFILES_BLOCK_SEP);
  const int nfinite = flags & SL_RESULT_PRESSURE ? 6 : 4;
  long blank = 0;
  p->sep = -1;
  while ((got = getline(&line, &cap, f)) != -1) {
    ln++;
    /* a last line without its newline is a file cut short, maybe inside a number */
    if (line[got - 1] != '\n') {
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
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
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                        "%s:%ld: field %d is not a number followed by %s", path, ln, -k,
                        -k < 6 ? "a comma" : "the end of the line");
      goto done;
    }
    for (int c = 0; c < nfinite; c++)
      if (!isfinite(v[c]) && (c < 4 || c == 5)) {
        rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                          "%s:%ld: %s is %g, not a finite number: nothing can be compared "
                          "with it",
                          path, ln, profile_column[c], v[c]);
        goto done;
      }
    int new_block = p->nrows > 0 && v[0] != p->t[p->nrows - 1];
    if (blank && (p->nrows == 0 || !new_block || blank != want_sep)) {
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                        "%s:%ld: %ld empty line%s before this row; the file has exactly %ld "
                        "between two output times and nowhere else",
                        path, ln, blank, blank == 1 ? "" : "s", want_sep);
      goto done;
    }
    if (new_block) {
      if (p->sep < 0) p->sep = blank;
      if (blank != p->sep) {
        rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                          "%s:%ld: %ld empty lines before this output time but %ld before "
                          "the first one: the file has %ld at every change of time (or none, "
                          "as softlevel 0.1.0 wrote it)",
                          path, ln, blank, p->sep, want_sep);
        goto done;
      }
    }
    blank = 0;
    if ((rc = push(p, &rcap, v)) < 0) goto done;
  }
  if (ferror(f)) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "cannot read %s", path);
    goto done;
  }
  if (blank && p->nrows > 0) {
    rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                      "%s:%ld: the file ends with an empty line: it was cut after a block "
                      "separator (truncated)",
                      path, ln);
    goto done;
  }
  if (p->sep < 0) p->sep = want_sep; /* one block: no separator to see */
  if (p->nrows == 0) {
    rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__, "%s: no data rows", path);
    goto done;
  }
  /* the rows of one time are contiguous: the first block fixes the grid */
  long n = 1;
  while (n < p->nrows && p->t[n] == p->t[0]) n++;
  if (p->nrows % n != 0) {
    rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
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
        rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                          "%s:%ld: row %ld breaks the %ld-cell profile of t = %g s", path,
                          r + 2 + b * p->sep, r + 1, n, p->t[b * n]);
        goto done;
      }
    }
    if (b > 0 && !(p->t[b * n] > p->t[(b - 1) * n])) {
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                        "%s:%ld: output times are not increasing (%g s after %g s)", path,
                        b * n + 2 + b * p->sep, p->t[b * n], p->t[(b - 1) * n]);
      goto done;
    }
  }
  for (long i = 1; i < n; i++)
    if (!(p->x[i] > p->x[i - 1])) {
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                        "%s:%ld: x_m is not increasing within a profile", path, i + 2);
      goto done;
    }
done:
  free(line);
  fclose(f);
  return rc;
}

/* The number of fields of a CSV line (without its end of line). */
static int count_fields(const char *s)
{
  int n = 1;
  for (; *s && *s != '\n' && *s != '\r'; s++) n += *s == ',';
  return n;
}

/* The ncol fields of line into v (an empty field, an undefined observable,
 * is NaN); 0, or the 1-based number of the first that is neither a number
 * nor empty. */
static int series_fields(char *line, int ncol, double *v)
{
  char *s = line;
  for (int k = 0; k < ncol; k++) {
    char *end = s;
    v[k] = NAN;
    if (*s != ',' && *s != '\n' && *s != '\r' && *s && number(s, &end, &v[k]) < 0) return k + 1;
    if (k + 1 < ncol ? *end != ',' : (*end && *end != '\n' && *end != '\r')) return k + 1;
    s = end + 1;
  }
  return 0;
}

/* series.csv into r->series (column by column, r->series_rows rows), every
 * row checked whole. */
static int read_series(sl_result *r)
{
  char path[4096];
  SL_TRY(join(path, sizeof path, r->dir, "series.csv"));
  FILE *f = fopen(path, "r");
  if (!f) return cannot_open(r->dir, path, errno);
  char *line = NULL;
  size_t cap = 0;
  long ln = 0, rcap = 0;
  ssize_t got;
  int rc = SL_OK, ncol = 0;
  double *v = NULL;
  if (getline(&line, &cap, f) == -1 ||
      (ln = 1, strncmp(line, SERIES_HEADER_START, strlen(SERIES_HEADER_START)) != 0)) {
    rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                      "%s:1: header does not start with \"%s\"", path, SERIES_HEADER_START);
    goto done;
  }
  ncol = count_fields(line);
  r->series_names = calloc((size_t)ncol, sizeof *r->series_names);
  r->series = calloc((size_t)ncol, sizeof *r->series);
  v = malloc((size_t)ncol * sizeof *v);
  if (!r->series_names || !r->series || !v) {
    rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory reading %s",
                      path);
    goto done;
  }
  r->series_cols = ncol;
  char *save = NULL, *name = strtok_r(line, ",\r\n", &save);
  for (int k = 0; k < ncol && name; k++, name = strtok_r(NULL, ",\r\n", &save))
    if (!(r->series_names[k] = strdup(name))) {
      rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
      goto done;
    }
  while ((got = getline(&line, &cap, f)) != -1) {
    ln++;
    char *end;
    double t;
    if (line[got - 1] != '\n' || number(line, &end, &t) < 0 || *end != ',' || !isfinite(t)) {
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                        "%s:%ld: %s", path, ln,
                        line[got - 1] != '\n' ? "the last line is cut short (truncated)"
                                              : "t_s is not a finite number followed by a comma");
      goto done;
    }
    int nf = count_fields(line), bad = nf == ncol ? series_fields(line, ncol, v) : 0;
    if (nf != ncol) {
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                        "%s:%ld: %d fields, but the header has %d: the row is incomplete "
                        "(truncated, or from another version)",
                        path, ln, nf, ncol);
      goto done;
    }
    if (bad) {
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                        "%s:%ld: field %d is neither a number nor empty", path, ln, bad);
      goto done;
    }
    if (r->series_rows == rcap) {
      rcap = rcap ? 2 * rcap : 64;
      for (int k = 0; k < ncol; k++) {
        double *q = realloc(r->series[k], (size_t)rcap * sizeof *q);
        if (!q) {
          rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__,
                            "out of memory reading %s", path);
          goto done;
        }
        r->series[k] = q;
      }
    }
    for (int k = 0; k < ncol; k++) r->series[k][r->series_rows] = v[k];
    r->series_rows++;
  }
  if (ferror(f))
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "cannot read %s", path);
done:
  free(v);
  free(line);
  fclose(f);
  return rc;
}

/* profiles.csv is the whole of what summary.json and series.csv say was
 * written: t_start then output_times_s in order (all of them when the status
 * is ok), each of those times in series.csv (which may hold more: a dense
 * series), and grid.cells cells per time. */
static int check_whole(sl_result *r)
{
  const sl_result *s = r, *p = r;
  const char *dir = r->dir;
  if (p->ncells != s->cells)
    SL_ERROR(NOT_RESULT,
             "%s/profiles.csv has %ld cells per output time but %s/summary.json says %ld "
             "(truncated, or from another run)",
             dir, p->ncells, dir, s->cells);
  long n = p->ncells;
  if (p->ntimes > s->n_out + 1)
    SL_ERROR(NOT_RESULT,
             "%s/profiles.csv holds %ld output times, but %s/summary.json lists only %ld "
             "(t = 0 and %ld outputs): the files are from different runs",
             dir, p->ntimes, dir, s->n_out + 1, s->n_out);
  for (long b = 0; b < p->ntimes; b++) {
    double t = p->t[b * n], want = b == 0 ? s->t_start : s->t_out[b - 1];
    if (!same_time(t, want))
      SL_ERROR(NOT_RESULT,
               "%s/profiles.csv: output time %ld is t = %.17g s, but %s/summary.json lists "
               "%.17g s there: the files are from different runs",
               dir, b, t, dir, want);
  }
  if (!strcmp(s->status, "ok") && p->ntimes != s->n_out + 1)
    SL_ERROR(NOT_RESULT,
             "%s/profiles.csv holds %ld complete output times, but %s/summary.json says the run "
             "finished (status ok) with %ld (t = 0 and %ld outputs): the file is truncated",
             dir, p->ntimes, dir, s->n_out + 1, s->n_out);
  SL_TRY(read_series(r));
  const double *ts = r->series_rows ? r->series[0] : NULL;
  long nt = r->series_rows;
  int rc = SL_OK;
  if (s->series_count == 0) { /* one row per block, the blocks' times */
    if (nt != p->ntimes)
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                        "%s/profiles.csv holds %ld complete output times but %s/series.csv has "
                        "%ld rows: one of them is truncated",
                        dir, p->ntimes, dir, nt);
    for (long b = 0; rc == SL_OK && b < nt; b++)
      if (!same_time(ts[b], p->t[b * n]))
        rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                          "%s/series.csv:%ld: t = %.17g s, but output time %ld of "
                          "%s/profiles.csv is %.17g s (from another run?)",
                          dir, b + 2, ts[b], b, dir, p->t[b * n]);
    return rc;
  }
  /* series.csv has a row at every block's time, in order, and may have more
   * between them ([time] series_count: rows without profiles); its times
   * increase; a run cut short may end with rows after the last block */
  long j = 0;
  for (long i = 1; rc == SL_OK && i < nt; i++)
    if (!(ts[i] > ts[i - 1]))
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                        "%s/series.csv:%ld: t = %.17g s does not increase (from another run?)",
                        dir, i + 2, ts[i]);
  for (long b = 0; rc == SL_OK && b < p->ntimes; b++) {
    double tb = p->t[b * n];
    while (j < nt && ts[j] < tb && !same_time(ts[j], tb)) j++;
    if (j == nt)
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                        "%s/profiles.csv holds %ld complete output times but %s/series.csv "
                        "(%ld rows) has no row at output time %ld, t = %.17g s: one of them is "
                        "truncated",
                        dir, p->ntimes, dir, nt, b, tb);
    else if (!same_time(ts[j], tb))
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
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
        rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                          "%s/profiles.csv holds %ld complete output times but %s/series.csv "
                          "has a row at output time %ld, t = %.17g s: one of them is truncated",
                          dir, p->ntimes, dir, b, ts[i]);
        break;
      }
  if (rc == SL_OK && !strcmp(s->status, "ok") && j != nt)
    rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                      "%s/series.csv has %ld rows after the last output time %.17g s of a "
                      "finished run: from another run",
                      dir, nt - j, p->t[(p->ntimes - 1) * n]);
  return rc;
}

void sl_result_close(sl_result **r)
{
  if (!r || !*r) return;
  sl_result *q = *r;
  free(q->dir);
  cJSON_Delete(q->summary);
  free(q->t_out);
  free(q->t);
  free(q->x);
  free(q->h);
  free(q->d);
  free(q->p);
  for (int k = 0; k < q->series_cols; k++) {
    free(q->series_names ? q->series_names[k] : NULL);
    free(q->series ? q->series[k] : NULL);
  }
  free(q->series_names);
  free(q->series);
  free(q);
  *r = NULL;
}

int sl_result_open(sl_result **out, const char *dir, int flags)
{
  if (!out || !dir) SL_ERROR(SL_ERR_INVALID, "sl_result_open: NULL argument");
  *out = NULL;
  sl_result *r = calloc(1, sizeof *r);
  if (!r || !(r->dir = strdup(dir))) {
    free(r);
    SL_ERROR(SL_ERR_NOMEM, "out of memory");
  }
  int rc = read_summary(r);
  if (rc == SL_OK && strcmp(r->status, "ok") != 0) {
    /* "running": a run still writing or killed, its files incomplete by the
     * output contract (sl_output.h) */
    if (!strcmp(r->status, "running"))
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                        "%s/summary.json: status \"running\": the run is still going, or was "
                        "killed before it could say so; its files are incomplete",
                        dir);
    else if (!(flags & SL_RESULT_ALLOW_INCOMPLETE))
      rc = sl_error_set(NOT_RESULT, __FILE__, __LINE__, __func__,
                        "%s/summary.json: status \"%s\", not \"ok\": the run did not finish "
                        "(--allow-incomplete compares the output times it completed)",
                        dir, r->status);
  }
  if (rc == SL_OK) rc = read_profiles(r, flags);
  if (rc == SL_OK) rc = check_whole(r);
  if (rc < 0) {
    sl_result_close(&r);
    return rc;
  }
  *out = r;
  return SL_OK;
}

int sl_result_check(const char *dir, int flags)
{
  sl_result *r = NULL;
  int rc = sl_result_open(&r, dir, flags);
  sl_result_close(&r);
  return rc;
}

double sl_result_parameter(const sl_result *r, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(
      cJSON_GetObjectItemCaseSensitive(r->summary, "parameters"), key);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

const char *sl_result_string(const sl_result *r, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(r->summary, key);
  return cJSON_IsString(v) ? v->valuestring : NULL;
}

const double *sl_result_series(const sl_result *r, const char *column)
{
  for (int k = r->series_cols - 1; k >= 0; k--) /* the last of a name, as plot always took */
    if (r->series_names[k] && !strcmp(r->series_names[k], column)) return r->series[k];
  return NULL;
}
