/*
 * result.c - a result directory read back and checked as a whole (the rules
 * are in sl_result.h; the files are those sl_output.h writes): summary.json
 * (the one C file that parses it), series.csv and the check of the whole;
 * profiles.csv is result_profiles.c's.
 *
 * Moved here from compare.c, which enforced them first, so that compare,
 * plot, field, restart and collect refuse the same faults with the same
 * messages:
 *   - summary.json: status, scale_m, parameters.h2_m, grid.cells,
 *     output_times_s (those after t_start_s kept), parameters.series_count;
 *     its other fields by name (sl_result_parameter, _number, _string);
 *   - series.csv: read whole, column by column (sl_result_series), every row
 *     as many fields as the header, each a number or empty (an undefined
 *     observable, NaN), t_s finite;
 *   - result_check_whole: profiles.csv is what summary.json and series.csv
 *     say was written: a file cut at a block boundary is found by the block
 *     times of summary.json, one cut inside a block by the block structure.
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
#include "result_internal.h"
#include "sl_mem.h"

#define SERIES_HEADER_START "t_s,"

static int same_time(double a, double b) { return fabs(a - b) <= 1e-12 * fmax(fabs(a), fabs(b)); }

int result_join(char *buf, size_t n, const char *dir, const char *file)
{
  int k = snprintf(buf, n, "%s/%s", dir, file);
  if (k < 0 || (size_t)k >= n) SL_ERROR(NOT_RESULT, "path too long: %s/%s", dir, file);
  return SL_OK;
}

char *result_trim(char *s)
{
  while (isspace((unsigned char)*s)) s++;
  char *e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
  return s;
}

/* "cannot open PATH: why" for a file of dir that is missing. */
int result_cannot_open(const char *dir, const char *path, int err)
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
  SL_TRY(result_join(path, sizeof path, s->dir, "summary.json"));
  char *text = sl_text_read_file(path, SIZE_MAX, NULL);
  if (!text) return result_cannot_open(s->dir, path, errno);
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
  else if (sc && (!cJSON_IsNumber(sc) || !isfinite(sc->valuedouble) || !(sc->valuedouble > 0.0)))
    what = "\"scale_m\" is not a positive number of metres";
  else if (!cJSON_IsNumber(cells) || !(cells->valuedouble >= 1.0) || cells->valuedouble > 1e15 ||
           cells->valuedouble != floor(cells->valuedouble))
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

/* strtod with the end pointer; an underflow (a subnormal or zero written as
 * such) is a number, an overflow is not. */
int result_number(const char *s, char **end, double *v)
{
  errno = 0;
  *v = strtod(s, end);
  if (*end == s) return -1;
  if (errno == ERANGE && fabs(*v) > DBL_MIN) return -1;
  return 0;
}

/* The number of fields of a CSV line (without its end of line). */
static int result_count_fields(const char *s)
{
  int n = 1;
  for (; *s && *s != '\n' && *s != '\r'; s++) n += *s == ',';
  return n;
}

/* The ncol fields of line into v (an empty field, an undefined observable,
 * is NaN); 0, or the 1-based number of the first that is neither a number
 * nor empty. */
static int result_series_fields(char *line, int ncol, double *v)
{
  char *s = line;
  for (int k = 0; k < ncol; k++) {
    char *end = s;
    v[k] = NAN;
    if (*s != ',' && *s != '\n' && *s != '\r' && *s && result_number(s, &end, &v[k]) < 0)
      return k + 1;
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
  SL_TRY(result_join(path, sizeof path, r->dir, "series.csv"));
  FILE *f = fopen(path, "r");
  if (!f) return result_cannot_open(r->dir, path, errno);
  char *line = NULL;
  size_t cap = 0;
  long ln = 0, rcap = 0;
  ssize_t got;
  int rc = SL_OK, ncol = 0;
  double *v = NULL;
  if (getline(&line, &cap, f) == -1 ||
      (ln = 1, strncmp(line, SERIES_HEADER_START, strlen(SERIES_HEADER_START)) != 0)) {
    SL_FAIL(rc, done, NOT_RESULT, "%s:1: header does not start with \"%s\"", path,
            SERIES_HEADER_START);
  }
  ncol = result_count_fields(line);
  r->series_names = calloc((size_t)ncol, sizeof *r->series_names);
  r->series = calloc((size_t)ncol, sizeof *r->series);
  v = malloc((size_t)ncol * sizeof *v);
  if (!r->series_names || !r->series || !v) {
    SL_FAIL(rc, done, SL_ERR_NOMEM, "out of memory reading %s", path);
  }
  r->series_cols = ncol;
  char *save = NULL, *name = strtok_r(line, ",\r\n", &save);
  for (int k = 0; k < ncol && name; k++, name = strtok_r(NULL, ",\r\n", &save))
    if (!(r->series_names[k] = strdup(name))) {
      SL_FAIL(rc, done, SL_ERR_NOMEM, "out of memory");
    }
  while ((got = getline(&line, &cap, f)) != -1) {
    ln++;
    char *end;
    double t;
    if (line[got - 1] != '\n' || result_number(line, &end, &t) < 0 || *end != ',' || !isfinite(t)) {
      SL_FAIL(rc, done, NOT_RESULT, "%s:%ld: %s", path, ln,
              line[got - 1] != '\n' ? "the last line is cut short (truncated)"
                                    : "t_s is not a finite number followed by a comma");
    }
    int nf = result_count_fields(line), bad = nf == ncol ? result_series_fields(line, ncol, v) : 0;
    if (nf != ncol) {
      SL_FAIL(rc, done, NOT_RESULT,
              "%s:%ld: %d fields, but the header has %d: the row is incomplete "
              "(truncated, or from another version)",
              path, ln, nf, ncol);
    }
    if (bad) {
      SL_FAIL(rc, done, NOT_RESULT, "%s:%ld: field %d is neither a number nor empty", path, ln,
              bad);
    }
    if (r->series_rows == rcap) {
      rcap = rcap ? 2 * rcap : 64;
      for (int k = 0; k < ncol; k++) {
        double *q = realloc(r->series[k], (size_t)rcap * sizeof *q);
        if (!q) {
          SL_FAIL(rc, done, SL_ERR_NOMEM, "out of memory reading %s", path);
        }
        r->series[k] = q;
      }
    }
    for (int k = 0; k < ncol; k++) r->series[k][r->series_rows] = v[k];
    r->series_rows++;
  }
  if (ferror(f)) rc = SL_SET(SL_ERR_IO, "cannot read %s", path);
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
int result_check_whole(sl_result *r)
{
  const sl_result *s = r, *p = r;
  const char *dir = r->dir;
  if (p->ncells != s->cells)
    SL_ERROR(NOT_RESULT,
             "%s/profiles.csv has %ld cells per output time but %s/summary.json says %ld "
             "(truncated, or from another run)",
             dir, p->ncells, dir, s->cells);
  if (p->ntimes > s->n_out + 1)
    SL_ERROR(NOT_RESULT,
             "%s/profiles.csv holds %ld output times, but %s/summary.json lists only %ld "
             "(t = 0 and %ld outputs): the files are from different runs",
             dir, p->ntimes, dir, s->n_out + 1, s->n_out);
  for (long b = 0; b < p->ntimes; b++) {
    double t = r->block_t[b], want = b == 0 ? s->t_start : s->t_out[b - 1];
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
      rc = SL_SET(NOT_RESULT,
                  "%s/profiles.csv holds %ld complete output times but %s/series.csv has "
                  "%ld rows: one of them is truncated",
                  dir, p->ntimes, dir, nt);
    for (long b = 0; rc == SL_OK && b < nt; b++)
      if (!same_time(ts[b], r->block_t[b]))
        rc = SL_SET(NOT_RESULT,
                    "%s/series.csv:%ld: t = %.17g s, but output time %ld of "
                    "%s/profiles.csv is %.17g s (from another run?)",
                    dir, b + 2, ts[b], b, dir, r->block_t[b]);
    return rc;
  }
  /* series.csv has a row at every block's time, in order, and may have more
   * between them ([time] series_count: rows without profiles); its times
   * increase; a run cut short may end with rows after the last block */
  long j = 0;
  for (long i = 1; rc == SL_OK && i < nt; i++)
    if (!(ts[i] > ts[i - 1]))
      rc =
          SL_SET(NOT_RESULT, "%s/series.csv:%ld: t = %.17g s does not increase (from another run?)",
                 dir, i + 2, ts[i]);
  for (long b = 0; rc == SL_OK && b < p->ntimes; b++) {
    double tb = r->block_t[b];
    while (j < nt && ts[j] < tb && !same_time(ts[j], tb)) j++;
    if (j == nt)
      rc = SL_SET(NOT_RESULT,
                  "%s/profiles.csv holds %ld complete output times but %s/series.csv "
                  "(%ld rows) has no row at output time %ld, t = %.17g s: one of them is "
                  "truncated",
                  dir, p->ntimes, dir, nt, b, tb);
    else if (!same_time(ts[j], tb))
      rc = SL_SET(NOT_RESULT,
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
        rc = SL_SET(NOT_RESULT,
                    "%s/profiles.csv holds %ld complete output times but %s/series.csv "
                    "has a row at output time %ld, t = %.17g s: one of them is truncated",
                    dir, p->ntimes, dir, b, ts[i]);
        break;
      }
  if (rc == SL_OK && !strcmp(s->status, "ok") && j != nt)
    rc = SL_SET(NOT_RESULT,
                "%s/series.csv has %ld rows after the last output time %.17g s of a "
                "finished run: from another run",
                dir, nt - j, r->block_t[p->ntimes - 1]);
  return rc;
}

void sl_result_close(sl_result **r)
{
  if (!r || !*r) return;
  sl_result *q = *r;
  result_stream_free(&q->stream);
  free(q->block_t);
  free(q->dir);
  cJSON_Delete(q->summary);
  SL_FREE_ALL(q->t_out, q->t, q->x, q->h, q->d, q->p);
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
  r->flags = flags;
  int rc = read_summary(r);
  if (rc == SL_OK && !(flags & SL_RESULT_SUMMARY) && strcmp(r->status, "ok") != 0) {
    /* "running": a run still writing or killed, its files incomplete by the
     * output contract (sl_output.h) */
    if (!strcmp(r->status, "running"))
      rc = SL_SET(NOT_RESULT,
                  "%s/summary.json: status \"running\": the run is still going, or was "
                  "killed before it could say so; its files are incomplete",
                  dir);
    else if (!(flags & SL_RESULT_ALLOW_INCOMPLETE))
      rc = SL_SET(NOT_RESULT,
                  "%s/summary.json: status \"%s\", not \"ok\": the run did not finish "
                  "(--allow-incomplete compares the output times it completed)",
                  dir, r->status);
  }
  if (rc == SL_OK && (flags & SL_RESULT_STREAM))
    rc = result_stream_open(r);
  else if (rc == SL_OK && !(flags & SL_RESULT_SUMMARY))
    rc = result_read_profiles(r);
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

double sl_result_number(const sl_result *r, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(r->summary, key);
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
