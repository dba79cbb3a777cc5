/*
 * fit_input.c - the fit file of `softlevel fit` (sl_fit.h, docs/fit.md):
 * sl_fit_load and sl_fit_destroy; the scans' data are fit_data.c's.
 *
 * The fit file is INI read by inih line by line (comments stripped, lines
 * counted, as the sweep file), one section [fit]; each free key's bounds and
 * start are read as its deck line would be (sl_deck_value: number, unit of
 * the key's dimension, range), and the base deck is loaded once at the start
 * values.  Every error is SL_ERR_DECK "FILE:LINE: what was expected, got
 * what".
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

/* ------------------------------------------------------------ small helpers */

char *fit_trim(char *s)
{
  while (*s == ' ' || *s == '\t') s++;
  size_t n = strlen(s);
  while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n'))
    s[--n] = '\0';
  return s;
}

/* Split s at commas in place into at most max fields (trimmed); the count,
 * max + 1 when there are more. */
int fit_split(char *s, char **f, int max)
{
  int n = 0;
  for (char *p = s;;) {
    char *c = strchr(p, ',');
    if (c) *c = '\0';
    if (n == max) return max + 1;
    f[n++] = fit_trim(p);
    if (!c) return n;
    p = c + 1;
  }
}

/* path resolved against the directory of ref (an absolute path stays). */
int fit_resolve(char *out, size_t cap, const char *ref, const char *path)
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

void fit_rfail(reader *r, const char *fmt, ...)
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
    fit_rfail(r, "%s:%d: expected a line of at most %d characters", r->F->path, r->line, num - 2);
  return str;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
  reader *r = user;
  sl_fit *F = r->F;
  if (r->err) return 1;
  if (strcmp(section, "fit")) {
    fit_rfail(r, "%s:%d: expected keys in the section [fit], got [%s] %s", F->path, r->line,
              section, name);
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
      fit_rfail(r, "%s:%d: %s: expected each key once, got it again (first on line %d)", F->path,
                r->line, name, *seen);
      return 1;
    }
    *seen = r->line;
    char buf[8192];
    if (strlen(value) >= sizeof buf) {
      fit_rfail(r, "%s:%d: %s: value too long", F->path, r->line, name);
      return 1;
    }
    snprintf(buf, sizeof buf, "%s", value);
    char *v = fit_trim(buf);
    if (!v[0]) {
      fit_rfail(r, "%s:%d: %s: expected a value, got none", F->path, r->line, name);
      return 1;
    }
    if (!strcmp(name, "base")) {
      if (fit_resolve(F->base, sizeof F->base, F->path, v) < 0)
        fit_rfail(r, "%s:%d: base: path too long", F->path, r->line);
    } else if (!strcmp(name, "data")) {
      snprintf(r->data, sizeof r->data, "%s", v);
    } else if (!strcmp(name, "start")) {
      snprintf(r->start, sizeof r->start, "%s", v);
    } else if (!strcmp(name, "noise")) {
      char where[PATH_CAP + 64];
      snprintf(where, sizeof where, "%s:%d: noise", F->path, r->line);
      if (sl_deck_parse_quantity(where, v, "m", &F->noise) < 0 || !(F->noise > 0)) {
        if (!(F->noise > 0) && !sl_error_message()[0])
          fit_rfail(r, "%s:%d: noise: expected a length > 0 (e.g. 0.5 nm), got '%s'", F->path,
                    r->line, v);
        else
          fit_rfail(r, "%s", sl_error_message()[0] ? sl_error_message() : "bad noise");
      }
    } else if (!strcmp(name, "initial")) {
      if (strcmp(v, "deck") && strcmp(v, "first_scan"))
        fit_rfail(r, "%s:%d: initial: expected deck (the deck's own start) or first_scan, got '%s'",
                  F->path, r->line, v);
      F->first_scan = !strcmp(v, "first_scan");
    } else if (!strcmp(name, "maxiter")) {
      char *end;
      errno = 0;
      long m = strtol(v, &end, 10);
      if (end == v || *end || errno || m < 1 || m > 10000)
        fit_rfail(r,
                  "%s:%d: maxiter: expected a whole number of iterations in [1, 10000], got '%s'",
                  F->path, r->line, v);
      F->maxiter = (int)m;
    } else if (!strcmp(name, "nuisance")) {
      char *f[8];
      int n = fit_split(v, f, 7);
      for (int i = 0; i < n && i < 7; i++) {
        if (!strcmp(f[i], "x_offset"))
          F->xoff = 1;
        else if (!strcmp(f[i], "h_offset"))
          F->hoff = 1;
        else if (!strcmp(f[i], "t_offset"))
          F->toff = 1;
        else {
          fit_rfail(r, "%s:%d: nuisance: expected x_offset, h_offset or t_offset, got '%s'",
                    F->path, r->line, f[i]);
          return 1;
        }
      }
    } else { /* free */
      char *f[SL_FIT_MAX_FREE + 1];
      int n = fit_split(v, f, SL_FIT_MAX_FREE);
      if (n > SL_FIT_MAX_FREE) {
        fit_rfail(r, "%s:%d: free: expected at most %d keys, got more", F->path, r->line,
                  SL_FIT_MAX_FREE);
        return 1;
      }
      for (int i = 0; i < n; i++) {
        free_key *k = &F->fk[i];
        const char *dot = strchr(f[i], '.');
        if (!dot || dot == f[i] || !dot[1] || (size_t)(dot - f[i]) >= sizeof k->section ||
            strlen(dot + 1) >= sizeof k->key) {
          fit_rfail(r, "%s:%d: free: expected deck keys as section.key (e.g. film.eta), got '%s'",
                    F->path, r->line, f[i]);
          return 1;
        }
        memcpy(k->section, f[i], (size_t)(dot - f[i]));
        k->section[dot - f[i]] = '\0';
        snprintf(k->key, sizeof k->key, "%s", dot + 1);
        k->line = r->line;
        for (int j = 0; j < i; j++)
          if (!strcmp(F->fk[j].section, k->section) && !strcmp(F->fk[j].key, k->key)) {
            fit_rfail(r, "%s:%d: free: expected each key once, got %s twice", F->path, r->line,
                      f[i]);
            return 1;
          }
      }
      F->nfree = n;
    }
    return 1;
  }
  if (!strchr(name, '.')) {
    fit_rfail(r,
              "%s:%d: expected base, data, free, nuisance, start, noise, maxiter, initial or the "
              "bounds of a free "
              "key (section.key = LO .. HI), got '%s'",
              F->path, r->line, name);
    return 1;
  }
  if (r->nbounds == (int)(sizeof r->bounds / sizeof r->bounds[0])) {
    fit_rfail(r, "%s:%d: expected at most %d bounds lines, got more", F->path, r->line,
              SL_FIT_MAX_FREE);
    return 1;
  }
  for (int i = 0; i < r->nbounds; i++)
    if (!strcmp(r->bounds[i].name, name)) {
      fit_rfail(r, "%s:%d: %s: expected its bounds once, got them again (first on line %d)",
                F->path, r->line, name, r->bounds[i].line);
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
    SL_TRY(key_value(F, k, k->bounds_line, "lower bound", fit_trim(text), &k->lo, &u1));
    SL_TRY(key_value(F, k, k->bounds_line, "upper bound", fit_trim(dots + 2), &k->hi, &u2));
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
    int n = fit_split(r->start, f, SL_FIT_MAX_FREE);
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
    fit_rfail(r, "%s:%d: expected 'key = value', '[fit]' or a comment", path, syntax);
  if (!r->err && !F->base_line) fit_rfail(r, "%s: base: expected the base deck, got none", path);
  if (!r->err && !F->data_line) fit_rfail(r, "%s: data: expected the data file(s), got none", path);
  if (!r->err && !F->free_line)
    fit_rfail(r, "%s: free: expected the deck keys to fit (e.g. free = film.eta), got none", path);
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
  if ((rc = fit_read_all_data(F, r)) < 0) goto fail;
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
