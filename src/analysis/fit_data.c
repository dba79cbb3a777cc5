/*
 * fit_data.c - the data of `softlevel fit` (sl_fit.h, docs/fit.md): the
 * scans' CSV files read into the fit's points (fit_input.c reads the fit
 * file and calls fit_read_all_data).  '#' and blank lines skipped, a header
 * naming the columns "name [unit]" (t, x, h; others ignored), the units
 * converted by the deck's own rules (sl_deck_unit_factor), every field a
 * finite number.  Long format: the rows of one time together, the times
 * increasing; or one file per time ("scan.csv @ 600 s").  Every error is
 * SL_ERR_DECK "FILE:LINE: what was expected, got what".
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fit_internal.h"
#include "sl_deck.h"
#include "sl_error.h"
#include "sl_text.h"

#define MAX_DATA (256L << 20) /* bytes of one data file */
#define MAX_COLS 64
#define MAX_POINTS 2000000L

/* ------------------------------------------------------------ the data */

static int push_point(sl_fit *F, double x, double h, long line, int k)
{
  if (F->npt == MAX_POINTS)
    SL_ERROR(SL_ERR_DECK, "%s: expected at most %ld data points, got more", F->path, MAX_POINTS);
  if (F->npt == F->cap) {
    long c = F->cap ? 2 * F->cap : 1024;
    double *x2 = realloc(F->x, (size_t)c * sizeof *x2);
    if (x2) F->x = x2;
    double *h2 = realloc(F->h, (size_t)c * sizeof *h2);
    if (h2) F->h = h2;
    long *l2 = realloc(F->line, (size_t)c * sizeof *l2);
    if (l2) F->line = l2;
    int *s2 = realloc(F->sk, (size_t)c * sizeof *s2);
    if (s2) F->sk = s2;
    if (!x2 || !h2 || !l2 || !s2) SL_ERROR(SL_ERR_NOMEM, "out of memory for the data");
    F->cap = c;
  }
  F->x[F->npt] = x;
  F->h[F->npt] = h;
  F->line[F->npt] = line;
  F->sk[F->npt] = k;
  F->npt++;
  return SL_OK;
}

static int number(const char *file, long line, const char *col, const char *field, double mul,
                  double div, double *out)
{
  char *end;
  errno = 0;
  double v = strtod(field, &end);
  if (end == field || *end)
    SL_ERROR(SL_ERR_DECK, "%s:%ld: column '%s': expected a number, got '%s'", file, line, col,
             field);
  double si = v * mul / div;
  if (!isfinite(v) || !isfinite(si))
    SL_ERROR(SL_ERR_DECK, "%s:%ld: column '%s': expected a finite number, got '%s'", file, line,
             col, field);
  *out = si;
  return SL_OK;
}

static int column_unit(const char *file, long line, const char *col, const char *unit,
                       const char *si, double *mul, double *div)
{
  if (!unit || !unit[0])
    SL_ERROR(SL_ERR_DECK,
             "%s:%ld: column '%s': expected its unit in brackets, e.g. '%s [%s]', "
             "got none",
             file, line, col, col,
             !strcmp(si, "s") ? "s"
             : col[0] == 'x'  ? "um"
                              : "nm");
  char why[300];
  int rc = sl_deck_unit_factor(unit, si, mul, div, why, sizeof why);
  if (rc == SL_ERR_INVALID)
    SL_ERROR(SL_ERR_DECK, "%s:%ld: column '%s [%s]': expected a %s unit, got %s", file, line, col,
             unit, !strcmp(si, "s") ? "time" : "length", why);
  return rc;
}

/* One data file: long format (t, x, h) when t_fixed is NaN, else x, h at
 * t_fixed.  Appends its scans and points. */
static int read_data(sl_fit *F, int file, double t_fixed)
{
  const char *path = F->files[file];
  size_t len = 0;
  char *text = sl_text_read_file(path, (size_t)MAX_DATA - 1, &len);
  if (!text) {
    if (errno == ENOMEM) SL_ERROR(SL_ERR_NOMEM, "%s: out of memory reading the data", path);
    SL_ERROR(SL_ERR_DECK, "%s: cannot read the data: %s", path,
             errno == EFBIG ? "larger than 256 MiB" : strerror(errno));
  }
  int rc = SL_OK;
  if (memchr(text, '\0', len)) {
    SL_FAIL(rc, done, SL_ERR_DECK, "%s: expected a CSV text file, got a binary file (NUL byte)",
            path);
  }
  char *fields[MAX_COLS + 1];
  long line = 0, header = 0, last_line = 0;
  int ncol = 0, it = -1, ix = -1, ih = -1, long_format = isnan(t_fixed);
  double tm = 1, td = 1, xm = 1, xd = 1, hm = 1, hd = 1;
  for (char *save = text; save;) {
    char *l = save, *nl = strchr(l, '\n');
    save = nl ? nl + 1 : NULL;
    if (nl) *nl = '\0';
    line++;
    if (line == 1 && !strncmp(l, "\xEF\xBB\xBF", 3)) l += 3;
    l = fit_trim(l);
    if (!l[0] || l[0] == '#') continue;
    int nf = fit_split(l, fields, MAX_COLS);
    if (!header) {
      header = line;
      if (nf > MAX_COLS) {
        SL_FAIL(rc, done, SL_ERR_DECK, "%s:%ld: expected a header of at most %d columns, got more",
                path, line, MAX_COLS);
      }
      ncol = nf;
      char *units[MAX_COLS];
      for (int c = 0; c < nf; c++) {
        char *open = strchr(fields[c], '['), *name;
        units[c] = NULL;
        if (open) {
          char *close = strrchr(open, ']');
          *open = '\0';
          if (close) {
            *close = '\0';
            units[c] = fit_trim(open + 1);
          }
        }
        name = fit_trim(fields[c]);
        int *slot = !strcmp(name, "t")   ? &it
                    : !strcmp(name, "x") ? &ix
                    : !strcmp(name, "h") ? &ih
                                         : NULL;
        if (slot && *slot >= 0) {
          SL_FAIL(rc, done, SL_ERR_DECK, "%s:%ld: expected one column '%s', got two", path, line,
                  name);
        }
        if (slot) *slot = c;
      }
      if ((long_format && it < 0) || ix < 0 || ih < 0) {
        SL_FAIL(rc, done, SL_ERR_DECK,
                "%s:%ld: expected a header naming the columns %s'x [unit]' and "
                "'h [unit]' (e.g. %s), got '%s'",
                path, line, long_format ? "'t [unit]', " : "",
                long_format ? "'t [s],x [um],h [nm]'" : "'x [um],h [nm]'", l);
      }
      if ((long_format && (rc = column_unit(path, line, "t", units[it], "s", &tm, &td)) < 0) ||
          (rc = column_unit(path, line, "x", units[ix], "m", &xm, &xd)) < 0 ||
          (rc = column_unit(path, line, "h", units[ih], "m", &hm, &hd)) < 0)
        goto done;
      continue;
    }
    if (nf != ncol) {
      SL_FAIL(rc, done, SL_ERR_DECK,
              "%s:%ld: expected %d comma-separated fields as in the header (line %ld), "
              "got %d",
              path, line, ncol, header, nf > MAX_COLS ? MAX_COLS + 1 : nf);
    }
    double t = t_fixed, x, h;
    if ((long_format && (rc = number(path, line, "t", fields[it], tm, td, &t)) < 0) ||
        (rc = number(path, line, "x", fields[ix], xm, xd, &x)) < 0 ||
        (rc = number(path, line, "h", fields[ih], hm, hd, &h)) < 0)
      goto done;
    if (!(x >= F->xmin && x <= F->xmax)) {
      SL_FAIL(rc, done, SL_ERR_DECK,
              "%s:%ld: expected x inside the base deck's domain [xmin, xmax] = [%.9g, "
              "%.9g] m, got %.9g m",
              path, line, F->xmin, F->xmax, x);
    }
    scan *cur = F->nscan ? &F->sc[F->nscan - 1] : NULL;
    if (!cur || cur->file != file || t != cur->t) {
      if (cur && !(t > cur->t)) {
        SL_FAIL(rc, done, SL_ERR_DECK,
                "%s:%ld: expected the scans' times increasing (the rows of one time "
                "together), got t = %.9g s after %.9g s (line %ld)",
                path, line, t, cur->t, last_line);
      }
      if (!(t > 0)) {
        SL_FAIL(rc, done, SL_ERR_DECK, "%s:%ld: expected a scan time > 0, got t = %.9g s", path,
                line, t);
      }
      if (F->nscan == SL_FIT_MAX_SCANS) {
        SL_FAIL(rc, done, SL_ERR_DECK, "%s:%ld: expected at most %d scans (times), got more", path,
                line, SL_FIT_MAX_SCANS);
      }
      cur = &F->sc[F->nscan++];
      cur->t = t;
      cur->first = F->npt;
      cur->n = 0;
      cur->file = file;
    }
    if ((rc = push_point(F, x, h, line, F->nscan - 1)) < 0) goto done;
    cur->n++;
    last_line = line;
  }
  if (!header)
    rc = SL_SET(SL_ERR_DECK, "%s: expected CSV data with a header such as '%s', got an empty file",
                path, long_format ? "t [s],x [um],h [nm]" : "x [um],h [nm]");
  else if (!F->nscan || F->sc[F->nscan - 1].file != file)
    rc = SL_SET(SL_ERR_DECK, "%s:%ld: expected data rows after the header, got none", path, header);
done:
  free(text);
  return rc;
}

int fit_read_all_data(sl_fit *F, reader *r)
{
  char *items[SL_FIT_MAX_SCANS + 1];
  int n = fit_split(r->data, items, SL_FIT_MAX_SCANS);
  if (n > SL_FIT_MAX_SCANS)
    SL_ERROR(SL_ERR_DECK, "%s:%d: data: expected at most %d files, got more", F->path, F->data_line,
             SL_FIT_MAX_SCANS);
  int at = 0;
  for (int i = 0; i < n; i++) at += strchr(items[i], '@') != NULL;
  if (at && at != n)
    SL_ERROR(SL_ERR_DECK,
             "%s:%d: data: expected either one long-format file (t, x, h) or every "
             "file with its time ('scan.csv @ 600 s'), got a mix",
             F->path, F->data_line);
  if (!at && n != 1)
    SL_ERROR(SL_ERR_DECK,
             "%s:%d: data: expected one long-format file, or each file with its "
             "time ('scan_600.csv @ 600 s, scan_3600.csv @ 3600 s'), got %d files without times",
             F->path, F->data_line, n);
  double tprev = 0;
  for (int i = 0; i < n; i++) {
    double t = NAN;
    char *a = strchr(items[i], '@');
    if (a) {
      *a = '\0';
      char where[PATH_CAP + 64];
      snprintf(where, sizeof where, "%s:%d: data: the time of '%s'", F->path, F->data_line,
               fit_trim(items[i]));
      SL_TRY(sl_deck_parse_quantity(where, fit_trim(a + 1), "s", &t));
      if (!(t > tprev))
        SL_ERROR(SL_ERR_DECK,
                 "%s:%d: data: expected the files' times increasing and > 0, got "
                 "%g s after %g s",
                 F->path, F->data_line, t, tprev);
      tprev = t;
    }
    char *file = fit_trim(items[i]);
    if (!file[0])
      SL_ERROR(SL_ERR_DECK, "%s:%d: data: expected a file name, got an empty one", F->path,
               F->data_line);
    if (fit_resolve(F->files[i], sizeof F->files[i], F->path, file) < 0)
      SL_ERROR(SL_ERR_DECK, "%s:%d: data: path too long", F->path, F->data_line);
    F->nfiles = i + 1;
    SL_TRY(read_data(F, i, t));
  }
  return SL_OK;
}
