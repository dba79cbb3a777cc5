/*
 * fit_input.c - the fit file and the data of `softlevel fit` (sl_fit.h,
 * docs/fit.md): sl_fit_load and sl_fit_destroy.
 *
 * The fit file is INI read by inih line by line (comments stripped, lines
 * counted, as the sweep file), one section [fit]; each free key's bounds and
 * start are read as its deck line would be (sl_deck_value: number, unit of
 * the key's dimension, range), and the base deck is loaded once at the start
 * values.  The data are CSV: '#' and blank lines skipped, a header naming
 * the columns "name [unit]" (t, x, h; others ignored), the units converted
 * by the deck's own rules (sl_deck_unit_factor), every field a finite number
 * (strtod with an end check).  Long format: the rows of one time together,
 * the times increasing; or one file per time ("scan.csv @ 600 s").  Every
 * error is SL_ERR_DECK "FILE:LINE: what was expected, got what".
 */
#include <errno.h>
#include <libgen.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <ini.h>

#include "fit_internal.h"
#include "sl_deck.h"
#include "sl_initial.h"
#include "sl_error.h"
#include "sl_text.h"
#include "sl_mem.h"

#define MAX_DATA (256L << 20) /* bytes of one data file */
#define MAX_COLS 64
#define MAX_POINTS 2000000L

/* ------------------------------------------------------------ small helpers */

static char *trim(char *s)
{
  while (*s == ' ' || *s == '\t') s++;
  size_t n = strlen(s);
  while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n'))
    s[--n] = '\0';
  return s;
}

/* Split s at commas in place into at most max fields (trimmed); the count,
 * max + 1 when there are more. */
static int split(char *s, char **f, int max)
{
  int n = 0;
  for (char *p = s;;) {
    char *c = strchr(p, ',');
    if (c) *c = '\0';
    if (n == max) return max + 1;
    f[n++] = trim(p);
    if (!c) return n;
    p = c + 1;
  }
}

/* path resolved against the directory of ref (an absolute path stays). */
static int resolve(char *out, size_t cap, const char *ref, const char *path)
{
  if (path[0] == '/') {
    if (snprintf(out, cap, "%s", path) >= (int)cap) return -1;
    return 0;
  }
  char tmp[PATH_CAP];
  snprintf(tmp, sizeof tmp, "%s", ref);
  const char *d = dirname(tmp);
  int n = strcmp(d, ".") ? snprintf(out, cap, "%s/%s", d, path) : snprintf(out, cap, "%s", path);
  return n >= (int)cap ? -1 : 0;
}

/* Rate parameters: with one scan, two of them cannot be told apart. */
static int is_rate(const free_key *k)
{
  return (!strcmp(k->section, "film") && (!strcmp(k->key, "eta") || !strcmp(k->key, "gamma"))) ||
         (!strcmp(k->section, "substrate") && (!strcmp(k->key, "mu") || !strcmp(k->key, "E")));
}

/* ------------------------------------------------------------ the fit file */

typedef struct {
  sl_fit *F;
  FILE *f;
  int line;
  int err;
  char msg[2048];
  /* raw texts kept until the end (the free list decides what they mean) */
  char data[8192];
  char start[2048];
  struct {
    char name[96], text[512];
    int line;
  } bounds[SL_FIT_MAX_FREE * 2];
  int nbounds;
} reader;

static void rfail(reader *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void rfail(reader *r, const char *fmt, ...)
{
  if (r->err) return;
  r->err = 1;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->msg, sizeof r->msg, fmt, ap);
  va_end(ap);
}

/* fgets that counts lines and strips '#' comments (as the sweep file). */
static char *line_reader(char *str, int num, void *stream)
{
  reader *r = stream;
  int cut;
  if (!sl_text_ini_line(str, num, r->f, &cut)) return NULL;
  r->line++;
  if (cut)
    rfail(r, "%s:%d: expected a line of at most %d characters", r->F->path, r->line, num - 2);
  return str;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
  reader *r = user;
  sl_fit *F = r->F;
  if (r->err) return 1;
  if (strcmp(section, "fit")) {
    rfail(r, "%s:%d: expected keys in the section [fit], got [%s] %s", F->path, r->line, section,
          name);
    return 1;
  }
  int *seen = !strcmp(name, "base")       ? &F->base_line
              : !strcmp(name, "data")     ? &F->data_line
              : !strcmp(name, "free")     ? &F->free_line
              : !strcmp(name, "nuisance") ? &F->nuis_line
              : !strcmp(name, "start")    ? &F->start_line
              : !strcmp(name, "noise")    ? &F->noise_line
              : !strcmp(name, "maxiter")  ? &F->maxiter_line
              : !strcmp(name, "initial")  ? &F->initial_line
                                          : NULL;
  if (seen) {
    if (*seen) {
      rfail(r, "%s:%d: %s: expected each key once, got it again (first on line %d)", F->path,
            r->line, name, *seen);
      return 1;
    }
    *seen = r->line;
    char buf[8192];
    if (strlen(value) >= sizeof buf) {
      rfail(r, "%s:%d: %s: value too long", F->path, r->line, name);
      return 1;
    }
    snprintf(buf, sizeof buf, "%s", value);
    char *v = trim(buf);
    if (!v[0]) {
      rfail(r, "%s:%d: %s: expected a value, got none", F->path, r->line, name);
      return 1;
    }
    if (!strcmp(name, "base")) {
      if (resolve(F->base, sizeof F->base, F->path, v) < 0)
        rfail(r, "%s:%d: base: path too long", F->path, r->line);
    } else if (!strcmp(name, "data")) {
      snprintf(r->data, sizeof r->data, "%s", v);
    } else if (!strcmp(name, "start")) {
      snprintf(r->start, sizeof r->start, "%s", v);
    } else if (!strcmp(name, "noise")) {
      char where[PATH_CAP + 64];
      snprintf(where, sizeof where, "%s:%d: noise", F->path, r->line);
      if (sl_deck_parse_quantity(where, v, "m", &F->noise) < 0 || !(F->noise > 0)) {
        if (!(F->noise > 0) && !sl_error_message()[0])
          rfail(r, "%s:%d: noise: expected a length > 0 (e.g. 0.5 nm), got '%s'", F->path, r->line,
                v);
        else
          rfail(r, "%s", sl_error_message()[0] ? sl_error_message() : "bad noise");
      }
    } else if (!strcmp(name, "initial")) {
      if (strcmp(v, "deck") && strcmp(v, "first_scan"))
        rfail(r, "%s:%d: initial: expected deck (the deck's own start) or first_scan, got '%s'",
              F->path, r->line, v);
      F->first_scan = !strcmp(v, "first_scan");
    } else if (!strcmp(name, "maxiter")) {
      char *end;
      errno = 0;
      long m = strtol(v, &end, 10);
      if (end == v || *end || errno || m < 1 || m > 10000)
        rfail(r, "%s:%d: maxiter: expected a whole number of iterations in [1, 10000], got '%s'",
              F->path, r->line, v);
      F->maxiter = (int)m;
    } else if (!strcmp(name, "nuisance")) {
      char *f[8];
      int n = split(v, f, 7);
      for (int i = 0; i < n && i < 7; i++) {
        if (!strcmp(f[i], "x_offset"))
          F->xoff = 1;
        else if (!strcmp(f[i], "h_offset"))
          F->hoff = 1;
        else if (!strcmp(f[i], "t_offset"))
          F->toff = 1;
        else {
          rfail(r, "%s:%d: nuisance: expected x_offset, h_offset or t_offset, got '%s'", F->path,
                r->line, f[i]);
          return 1;
        }
      }
    } else { /* free */
      char *f[SL_FIT_MAX_FREE + 1];
      int n = split(v, f, SL_FIT_MAX_FREE);
      if (n > SL_FIT_MAX_FREE) {
        rfail(r, "%s:%d: free: expected at most %d keys, got more", F->path, r->line,
              SL_FIT_MAX_FREE);
        return 1;
      }
      for (int i = 0; i < n; i++) {
        free_key *k = &F->fk[i];
        const char *dot = strchr(f[i], '.');
        if (!dot || dot == f[i] || !dot[1] || (size_t)(dot - f[i]) >= sizeof k->section ||
            strlen(dot + 1) >= sizeof k->key) {
          rfail(r, "%s:%d: free: expected deck keys as section.key (e.g. film.eta), got '%s'",
                F->path, r->line, f[i]);
          return 1;
        }
        memcpy(k->section, f[i], (size_t)(dot - f[i]));
        k->section[dot - f[i]] = '\0';
        snprintf(k->key, sizeof k->key, "%s", dot + 1);
        k->line = r->line;
        for (int j = 0; j < i; j++)
          if (!strcmp(F->fk[j].section, k->section) && !strcmp(F->fk[j].key, k->key)) {
            rfail(r, "%s:%d: free: expected each key once, got %s twice", F->path, r->line, f[i]);
            return 1;
          }
      }
      F->nfree = n;
    }
    return 1;
  }
  if (!strchr(name, '.')) {
    rfail(r,
          "%s:%d: expected base, data, free, nuisance, start, noise, maxiter, initial or the "
          "bounds of a free "
          "key (section.key = LO .. HI), got '%s'",
          F->path, r->line, name);
    return 1;
  }
  if (r->nbounds == (int)(sizeof r->bounds / sizeof r->bounds[0])) {
    rfail(r, "%s:%d: expected at most %d bounds lines, got more", F->path, r->line,
          SL_FIT_MAX_FREE);
    return 1;
  }
  for (int i = 0; i < r->nbounds; i++)
    if (!strcmp(r->bounds[i].name, name)) {
      rfail(r, "%s:%d: %s: expected its bounds once, got them again (first on line %d)", F->path,
            r->line, name, r->bounds[i].line);
      return 1;
    }
  snprintf(r->bounds[r->nbounds].name, sizeof r->bounds[0].name, "%s", name);
  snprintf(r->bounds[r->nbounds].text, sizeof r->bounds[0].text, "%s", value);
  r->bounds[r->nbounds].line = r->line;
  r->nbounds++;
  return 1;
}

/* One value of free key k read as its deck line would be: SI into *v. */
static int key_value(const sl_fit *F, const free_key *k, int line, const char *what,
                     const char *text, double *v, const char **unit)
{
  char where[PATH_CAP + 128];
  snprintf(where, sizeof where, "%s:%d: %s.%s %s", F->path, line, k->section, k->key, what);
  int integer = 0;
  SL_TRY(sl_deck_value(where, k->section, k->key, text, v, unit, &integer));
  if (!*unit)
    SL_ERROR(SL_ERR_DECK,
             "%s:%d: free key %s.%s: expected a numeric deck key, got a choice "
             "key (its words cannot be fitted)",
             F->path, line, k->section, k->key);
  if (integer)
    SL_ERROR(SL_ERR_DECK,
             "%s:%d: free key %s.%s: expected a continuous numeric key, got an "
             "integer key",
             F->path, line, k->section, k->key);
  return SL_OK;
}

/* The bounds and start of each free key (the texts the reader kept). */
static int free_keys(sl_fit *F, reader *r)
{
  for (int i = 0; i < F->nfree; i++) {
    free_key *k = &F->fk[i];
    if (strcmp(sl_deck_choice_name(k->section, k->key, 0), "?"))
      SL_ERROR(SL_ERR_DECK,
               "%s:%d: free key %s.%s: expected a numeric deck key, got a choice "
               "key (its words cannot be fitted)",
               F->path, k->line, k->section, k->key);
    char name[128];
    snprintf(name, sizeof name, "%s.%s", k->section, k->key);
    int b = -1;
    for (int j = 0; j < r->nbounds; j++)
      if (!strcmp(r->bounds[j].name, name)) b = j;
    if (b < 0) {
      /* not a deck key at all, or one without its bounds line */
      double v;
      const char *u;
      int integer;
      char where[PATH_CAP + 64];
      snprintf(where, sizeof where, "%s:%d: free", F->path, k->line);
      if (sl_deck_value(where, k->section, k->key, "1", &v, &u, &integer) < 0 &&
          strstr(sl_error_message(), "unknown key"))
        return SL_ERR_DECK;
      SL_ERROR(SL_ERR_DECK,
               "%s:%d: free key %s: expected its bounds on a line of their own, "
               "e.g. '%s = 1e6 Pa s .. 1e8 Pa s', got none",
               F->path, k->line, name, name);
    }
    k->bounds_line = r->bounds[b].line;
    char text[512];
    snprintf(text, sizeof text, "%s", r->bounds[b].text);
    char *dots = strstr(text, "..");
    if (!dots)
      SL_ERROR(SL_ERR_DECK, "%s:%d: %s: expected bounds 'LO UNIT .. HI UNIT', got '%s'", F->path,
               k->bounds_line, name, r->bounds[b].text);
    *dots = '\0';
    const char *u1, *u2;
    SL_TRY(key_value(F, k, k->bounds_line, "lower bound", trim(text), &k->lo, &u1));
    SL_TRY(key_value(F, k, k->bounds_line, "upper bound", trim(dots + 2), &k->hi, &u2));
    snprintf(k->unit, sizeof k->unit, "%s", u1);
    if (!(k->lo > 0))
      SL_ERROR(SL_ERR_DECK,
               "%s:%d: %s: expected a lower bound > 0 (the key is fitted in log "
               "space), got %g %s",
               F->path, k->bounds_line, name, k->lo, k->unit);
    if (!(k->hi > k->lo))
      SL_ERROR(SL_ERR_DECK,
               "%s:%d: %s: expected bounds LO .. HI with LO < HI, got %g %s .. "
               "%g %s",
               F->path, k->bounds_line, name, k->lo, k->unit, k->hi, k->unit);
    k->start = sqrt(k->lo) * sqrt(k->hi);
  }
  for (int j = 0; j < r->nbounds; j++) {
    int used = 0;
    for (int i = 0; i < F->nfree; i++) {
      char name[128];
      snprintf(name, sizeof name, "%s.%s", F->fk[i].section, F->fk[i].key);
      used |= !strcmp(name, r->bounds[j].name);
    }
    if (!used)
      SL_ERROR(SL_ERR_DECK, "%s:%d: %s: bounds of a key that is not in free (line %d)", F->path,
               r->bounds[j].line, r->bounds[j].name, F->free_line);
  }
  if (r->start[0]) {
    char *f[SL_FIT_MAX_FREE + 1];
    int n = split(r->start, f, SL_FIT_MAX_FREE);
    if (n != F->nfree)
      SL_ERROR(SL_ERR_DECK,
               "%s:%d: start: expected %d values in the order of free (line %d), "
               "got %d",
               F->path, F->start_line, F->nfree, F->free_line, n);
    for (int i = 0; i < n; i++) {
      free_key *k = &F->fk[i];
      const char *u;
      SL_TRY(key_value(F, k, F->start_line, "start", f[i], &k->start, &u));
      if (!(k->start >= k->lo && k->start <= k->hi))
        SL_ERROR(SL_ERR_DECK,
                 "%s:%d: start: expected %s.%s inside its bounds [%g, %g] %s "
                 "(line %d), got %g %s",
                 F->path, F->start_line, k->section, k->key, k->lo, k->hi, k->unit, k->bounds_line,
                 k->start, k->unit);
      k->has_start = 1;
    }
  }
  return SL_OK;
}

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
    l = trim(l);
    if (!l[0] || l[0] == '#') continue;
    int nf = split(l, fields, MAX_COLS);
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
            units[c] = trim(open + 1);
          }
        }
        name = trim(fields[c]);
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

static int read_all_data(sl_fit *F, reader *r)
{
  char *items[SL_FIT_MAX_SCANS + 1];
  int n = split(r->data, items, SL_FIT_MAX_SCANS);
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
               trim(items[i]));
      SL_TRY(sl_deck_parse_quantity(where, trim(a + 1), "s", &t));
      if (!(t > tprev))
        SL_ERROR(SL_ERR_DECK,
                 "%s:%d: data: expected the files' times increasing and > 0, got "
                 "%g s after %g s",
                 F->path, F->data_line, t, tprev);
      tprev = t;
    }
    char *file = trim(items[i]);
    if (!file[0])
      SL_ERROR(SL_ERR_DECK, "%s:%d: data: expected a file name, got an empty one", F->path,
               F->data_line);
    if (resolve(F->files[i], sizeof F->files[i], F->path, file) < 0)
      SL_ERROR(SL_ERR_DECK, "%s:%d: data: path too long", F->path, F->data_line);
    F->nfiles = i + 1;
    SL_TRY(read_data(F, i, t));
  }
  return SL_OK;
}

/* ------------------------------------------------------------ initial = first_scan */

/* The first scan as the run's start: its points (x strictly increasing)
 * written as a profile CSV (sl_initial.h: x, h in m), its ends extended
 * flat to the domain's; the scan leaves the data, and its time becomes the
 * model's t = 0.  The deck is checked with it (sl_initial_check). */
static int first_scan_start(sl_fit *F)
{
  if (F->nscan < 2)
    SL_ERROR(SL_ERR_DECK,
             "%s:%d: initial = first_scan: expected at least two scans (the "
             "first is the start), got %d",
             F->path, F->initial_line, F->nscan);
  const scan *s0 = &F->sc[0];
  for (long i = s0->first + 1; i < s0->first + s0->n; i++)
    if (!(F->x[i] > F->x[i - 1]))
      SL_ERROR(SL_ERR_DECK,
               "%s:%ld: initial = first_scan (%s line %d): expected x strictly "
               "increasing in the first scan, got %.9g m after %.9g m",
               F->files[s0->file], F->line[i], F->path, F->initial_line, F->x[i], F->x[i - 1]);
  const char *dir = getenv("TMPDIR");
  snprintf(F->initial_tmp, sizeof F->initial_tmp, "%s/softlevel_fit_start_XXXXXX",
           dir && dir[0] == '/' && strlen(dir) < 3000 ? dir : "/tmp");
  int fd = mkstemp(F->initial_tmp);
  if (fd < 0) {
    F->initial_tmp[0] = '\0';
    SL_ERROR(SL_ERR_IO, "cannot make a temporary file for the first scan: %s", strerror(errno));
  }
  FILE *f = fdopen(fd, "w");
  if (!f) {
    close(fd);
    SL_ERROR(SL_ERR_IO, "cannot write the first scan's profile: %s", strerror(errno));
  }
  fprintf(f, "# the first scan of a softlevel fit, its start\nx [m],h [m]\n");
  long a = s0->first, b = s0->first + s0->n - 1;
  if (F->x[a] > F->xmin) fprintf(f, "%.17g,%.17g\n", F->xmin, F->h[a]);
  for (long i = a; i <= b; i++) fprintf(f, "%.17g,%.17g\n", F->x[i], F->h[i]);
  if (F->x[b] < F->xmax) fprintf(f, "%.17g,%.17g\n", F->xmax, F->h[b]);
  if (fclose(f) != 0)
    SL_ERROR(SL_ERR_IO, "cannot write the first scan's profile: %s", strerror(errno));
  snprintf(F->initial_set, sizeof F->initial_set, "initial.file=%s", F->initial_tmp);
  /* the scan leaves the data */
  long n0 = s0->n;
  int file0 = s0->file;
  F->t_shift = s0->t;
  memmove(F->x, F->x + n0, (size_t)(F->npt - n0) * sizeof *F->x);
  memmove(F->h, F->h + n0, (size_t)(F->npt - n0) * sizeof *F->h);
  memmove(F->line, F->line + n0, (size_t)(F->npt - n0) * sizeof *F->line);
  memmove(F->sk, F->sk + n0, (size_t)(F->npt - n0) * sizeof *F->sk);
  F->npt -= n0;
  for (long i = 0; i < F->npt; i++) F->sk[i]--;
  memmove(F->sc, F->sc + 1, (size_t)(F->nscan - 1) * sizeof *F->sc);
  F->nscan--;
  for (int k = 0; k < F->nscan; k++) F->sc[k].first -= n0;
  /* the deck with it, as a run would check it */
  double q0[SL_FIT_MAX_FREE];
  for (int j = 0; j < F->nfree; j++) q0[j] = log(F->fk[j].start);
  char buf[SL_FIT_MAX_FREE][128];
  const char *sets[SL_FIT_MAX_FREE + 2];
  int ns = fit_make_sets(F, q0, buf, sets);
  int rc = sl_deck_load_set(F->base, sets, ns, F->p, NULL, 0);
  if (rc == SL_OK) rc = sl_initial_check(F->p);
  if (rc < 0) {
    char m[2048];
    snprintf(m, sizeof m, "%s", sl_error_message());
    return SL_SET(rc == SL_ERR_NOMEM ? rc : SL_ERR_DECK,
                  "%s:%d: initial = first_scan: the base deck cannot start from the first "
                  "scan (%s): %s",
                  F->path, F->initial_line, F->files[file0], m);
  }
  return SL_OK;
}

/* ------------------------------------------------------------ load */

int sl_fit_load(sl_fit **Fp, const char *path)
{
  if (!Fp || !path) SL_ERROR(SL_ERR_INVALID, "sl_fit_load: NULL argument");
  *Fp = NULL;
  sl_fit *F = calloc(1, sizeof *F);
  reader *r = calloc(1, sizeof *r);
  int rc = SL_OK;
  if (!F || !r || !(F->p = calloc(1, sizeof *F->p))) {
    free(r);
    if (F) free(F->p);
    free(F);
    SL_ERROR(SL_ERR_NOMEM, "out of memory");
  }
  F->noise = NAN;
  F->jobs = 1;
  if (snprintf(F->path, sizeof F->path, "%s", path) >= (int)sizeof F->path) {
    SL_FAIL(rc, fail, SL_ERR_DECK, "fit file path too long");
  }
  r->F = F;
  r->f = fopen(path, "r");
  if (!r->f) {
    SL_FAIL(rc, fail, SL_ERR_DECK, "%s: cannot open the fit file: %s", path, strerror(errno));
  }
  sl_error_clear();
  int syntax = ini_parse_stream(line_reader, r, handler, r);
  fclose(r->f);
  if (!r->err && syntax > 0)
    rfail(r, "%s:%d: expected 'key = value', '[fit]' or a comment", path, syntax);
  if (!r->err && !F->base_line) rfail(r, "%s: base: expected the base deck, got none", path);
  if (!r->err && !F->data_line) rfail(r, "%s: data: expected the data file(s), got none", path);
  if (!r->err && !F->free_line)
    rfail(r, "%s: free: expected the deck keys to fit (e.g. free = film.eta), got none", path);
  if (r->err) {
    SL_FAIL(rc, fail, SL_ERR_DECK, "%s", r->msg);
  }
  if ((rc = free_keys(F, r)) < 0) goto fail;
  /* the base deck at the start values: its grid bounds the data */
  double q0[SL_FIT_MAX_FREE];
  for (int j = 0; j < F->nfree; j++) q0[j] = log(F->fk[j].start);
  {
    char buf[SL_FIT_MAX_FREE][128];
    const char *sets[SL_FIT_MAX_FREE + 2];
    int ns = fit_make_sets(F, q0, buf, sets); /* the free keys only: no profile yet */
    if ((rc = sl_deck_load_set(F->base, sets, ns, F->p, NULL, 0)) < 0) {
      char m[2048];
      snprintf(m, sizeof m, "%s", sl_error_message());
      SL_FAIL(rc, fail, rc, "%s:%d: the base deck (line %d) at the start values of free: %s", path,
              F->free_line, F->base_line, m);
    }
  }
  F->cells = F->p->cells;
  F->xmin = F->p->xmin;
  F->xmax = F->p->xmax;
  F->dx = (F->xmax - F->xmin) / (double)F->cells;
  if ((rc = read_all_data(F, r)) < 0) goto fail;
  if (F->first_scan && (rc = first_scan_start(F)) < 0) goto fail;
  /* layout */
  F->np = F->nfree;
  F->i_t = F->i_x = F->i_h = -1;
  if (F->toff) F->i_t = F->np++;
  if (F->xoff) F->i_x = F->np, F->np += F->nscan;
  if (F->hoff) F->i_h = F->np, F->np += F->nscan;
  int per_scan = F->xoff + F->hoff;
  for (int k = 0; k < F->nscan; k++) {
    const scan *s = &F->sc[k];
    if (s->n <= F->nfree + per_scan)
      rc = SL_SET(SL_ERR_DECK,
                  "%s:%ld: the scan at t = %g s has %ld points: expected more than its %d "
                  "parameters (free keys and per-scan offsets)",
                  F->files[s->file], F->line[s->first], s->t, s->n, F->nfree + per_scan);
    if (rc < 0) goto fail;
  }
  int nrate = F->toff;
  for (int j = 0; j < F->nfree; j++) nrate += is_rate(&F->fk[j]);
  if (F->nscan == 1 && nrate >= 2) {
    SL_FAIL(rc, fail, SL_ERR_DECK,
            "%s:%d: free: one scan only (%s, t = %g s) cannot tell two rate parameters "
            "(film.eta, film.gamma, substrate.mu or E, t_offset) apart: give scans at "
            "two times at least, or fix one of them",
            path, F->free_line, F->files[0], F->sc[0].t);
  }
  if (F->npt <= F->np) {
    SL_FAIL(rc, fail, SL_ERR_DECK, "%s: %ld data points for %d parameters: expected more points",
            path, F->npt, F->np);
  }
  size_t nq = (size_t)F->np, n = (size_t)F->npt;
  F->hout = malloc((size_t)F->nscan * (size_t)F->cells * sizeof *F->hout);
  F->t_out = malloc((size_t)F->nscan * sizeof *F->t_out);
  F->cq = malloc(nq * sizeof *F->cq);
  F->cm = malloc(n * sizeof *F->cm);
  F->cs = malloc(n * sizeof *F->cs);
  F->jq = malloc(n * nq * sizeof *F->jq);
  F->jq_q = malloc(nq * sizeof *F->jq_q);
  F->tmp = malloc(n * sizeof *F->tmp);
  if (!F->hout || !F->t_out || !F->cq || !F->cm || !F->cs || !F->jq || !F->jq_q || !F->tmp) {
    SL_FAIL(rc, fail, SL_ERR_NOMEM, "out of memory");
  }
  free(r);
  *Fp = F;
  return SL_OK;
fail:
  free(r);
  sl_fit_destroy(&F);
  return rc;
}

void sl_fit_destroy(sl_fit **Fp)
{
  if (!Fp || !*Fp) return;
  sl_fit *F = *Fp;
  if (F->initial_tmp[0]) unlink(F->initial_tmp);
  SL_FREE_ALL(F->x, F->h, F->line, F->sk, F->p, F->hout, F->t_out, F->cq, F->cm, F->cs, F->jq,
              F->jq_q, F->tmp, F);
  *Fp = NULL;
}
