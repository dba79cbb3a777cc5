/*
 * fit_data.c - the data of `softlevel fit` (sl_fit.h, docs/fit.md): the
 * scans' CSV files read into the fit's points (fit_input.c reads the fit
 * file and calls fit_read_all_data).  The grammar is sl_csv.h's (a header
 * naming the columns "name [unit]"); the columns t, x, h are read, others
 * ignored.  Long format: the rows of one time together, the times
 * increasing; or one file per time ("scan.csv @ 600 s").  Every error is
 * SL_ERR_DECK "FILE:LINE: what was expected, got what".
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fit_internal.h"
#include "sl_csv.h"
#include "sl_deck.h"
#include "sl_error.h"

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

/* One data file: long format (t, x, h) when t_fixed is NaN, else x, h at
 * t_fixed.  Appends its scans and points. */
static int read_data(sl_fit *F, int file, double t_fixed)
{
  const char *path = F->files[file];
  int long_format = isnan(t_fixed);
  sl_csv c;
  SL_TRY(sl_csv_open(&c, path, "data file", long_format ? "t [s],x [um],h [nm]" : "x [um],h [nm]"));
  int rc = SL_OK, it = sl_csv_column(&c, "t"), ix = sl_csv_column(&c, "x"),
      ih = sl_csv_column(&c, "h");
  long last_line = 0;
  double tm = 1, td = 1, xm = 1, xd = 1, hm = 1, hd = 1;
  if ((long_format && it < 0) || ix < 0 || ih < 0) {
    SL_FAIL(rc, done, SL_ERR_DECK,
            "%s:%ld: expected a header naming the columns %s'x [unit]' and "
            "'h [unit]' (e.g. %s)",
            path, c.header_line, long_format ? "'t [unit]', " : "",
            long_format ? "'t [s],x [um],h [nm]'" : "'x [um],h [nm]'");
  }
  if ((long_format && (rc = sl_csv_unit(&c, it, "s", "s", &tm, &td)) < 0) ||
      (rc = sl_csv_unit(&c, ix, "m", "um", &xm, &xd)) < 0 ||
      (rc = sl_csv_unit(&c, ih, "m", "nm", &hm, &hd)) < 0)
    goto done;
  int more;
  while ((more = sl_csv_row(&c)) > 0) {
    long line = c.line;
    double t = t_fixed, x, h;
    if ((long_format && (rc = sl_csv_number(&c, it, tm, td, &t)) < 0) ||
        (rc = sl_csv_number(&c, ix, xm, xd, &x)) < 0 ||
        (rc = sl_csv_number(&c, ih, hm, hd, &h)) < 0)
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
  if (more < 0)
    rc = more;
  else if (!F->nscan || F->sc[F->nscan - 1].file != file)
    rc = SL_SET(SL_ERR_DECK, "%s:%ld: expected data rows after the header, got none", path,
                c.header_line);
done:
  sl_csv_close(&c);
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
