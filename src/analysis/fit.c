/*
 * fit.c - deck parameters from measured profiles (sl_fit.h, docs/fit.md).
 *
 * The problem.  Data h_i at (x_i, t_k(i)), scan k = 0..K-1.  Parameters q:
 * z_j = ln v_j of each free deck key v_j (bounded, lo_j <= v_j <= hi_j), an
 * optional time offset T common to all scans, an x offset X_k and an h offset
 * H_k per scan.  The model of point i is
 *     m_i(q) = h(x_i + X_k, t_k + T; v) + H_k,
 * h the surface height of one forward run of the base deck with the free keys
 * set to v (sl_deck_load_set, exactly as `run --set` would) and its outputs at
 * t_k + T (point values at the cell centres, sl_film_fields), evaluated
 * between the centres by the cubic through the four nearest centres (mirror
 * ends: h is even about the no-flux ends).  At a midpoint the weights are
 * (-1, 9, 9, -1)/16, compare.c's rule for a finer run: fourth order, so the
 * interpolation error is O(dx^4 h'''') and far below the grid error of a run
 * that resolves the profile.
 *
 * Least squares.  min sum_i (m_i(q) - h_i)^2 by gsl_multifit_nlinear
 * (trust region, Levenberg-Marquardt with geodesic acceleration, More
 * scaling), in the unconstrained variables u:
 *     z_j = a_j + (b_j - a_j)(1 + sin u_j)/2,  a_j = ln lo_j, b_j = ln hi_j
 * (the bounds as MINUIT does them), T = u TS, X_k = u XS, H_k = u HS with
 * fixed scales (TS 1 % of the first scan time, XS 100 nm, HS 1 nm).  The
 * residuals handed to GSL are (m_i - h_i)/sigma, sigma the given noise or
 * 1 nm.
 *
 * Jacobian.  dm/dz_j and dm/dT by forward differences of forward runs (step
 * FD_STEP in ln v; FD_STEP x t_0 in T; stepping back from an upper bound):
 * a forward run depends smoothly on its parameters at fixed tolerances (on
 * the Fig. 5 deck the columns of steps 1e-4 and 1e-3 differ by their
 * truncation error, 3e-4, not by noise), so the error left is the
 * truncation, ~FD_STEP/2: 3e-6 of the central differences in
 * tests/test_fit.c.  A larger step would spoil GSL's geodesic acceleration,
 * whose difference fvv subtracts J v: near the minimum its error over the
 * acceleration's own size grows like FD_STEP/(h_fvv |v|), and steps get
 * refused (1e-4: 7 iterations and 41 runs on a case that 1e-5 does in 2 and
 * 11).  The offsets'
 * columns are analytic: dm/dX_k = h'(x_i + X_k) (the derivative of the same
 * cubic), dm/dH_k = 1.  With jobs > 1 the difference runs are forked, each
 * child writing its column into shared memory.  Cost per iteration: one run
 * per free key (and T) for the Jacobian, one for the trial point, one for
 * GSL's difference fvv (the geodesic acceleration).
 *
 * Errors.  At the best q, Cov(q) = s^2 (J^T J)^-1, J = dm/dq, s^2 = RSS/dof
 * (dof = points - parameters): the residual variance, whatever the noise
 * given (which only sets the chi-square, RSS/noise^2).  (J^T J)^-1 through
 * the SVD of J with unit columns; the standard error of v_j is v_j se(z_j).
 *
 * Verdict.  "not converged": no convergence in maxiter iterations or a run
 * failed (exit 3).  "not identifiable": J^T J singular (a zero column, or a
 * reciprocal condition number of the unit-column J below RCOND_MIN), a
 * correlation above 0.99 in magnitude, or a free key whose se(z) exceeds half
 * of ln(hi/lo) (the data cannot place it inside its bounds).  "at a bound": a
 * free key within 1e-3 (relative in z) of a bound.  Else "converged".
 * Units: SI throughout.
 */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS (shared memory of the forked Jacobian runs) */
#include "sl_fit.h"

#include <cJSON.h>
#include <errno.h>
#include <libgen.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <ini.h>

#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_output.h"
#include "sl_params.h"
#include "sl_stencil.h"
#include "sl_text.h"

#define PATH_CAP 4096
#define MAX_DATA (256L << 20) /* bytes of one data file */
#define MAX_COLS 64
#define MAX_POINTS 2000000L
#define FD_STEP 1e-5    /* forward-difference step in ln v (and x t_0 in T) */
#define RCOND_MIN 1e-10 /* of the unit-column Jacobian: below, J^T J is singular */
#define CORR_MAX 0.99
#define XS 1e-7 /* m per unit of u: x offsets */
#define HS 1e-9 /* m per unit of u: h offsets */
#define SIG_DEFAULT 1e-9

typedef struct {
  char section[32], key[64], unit[32]; /* unit: the key's SI unit ("" dimensionless) */
  double lo, hi, start;                /* SI */
  int line, bounds_line, has_start;
} free_key;

typedef struct {
  double t;    /* s, the data's time */
  long first, n; /* its points: first .. first + n - 1 */
  int file;    /* index into files */
} scan;

struct sl_fit {
  char path[PATH_CAP], base[PATH_CAP];
  int base_line, data_line, free_line, nuis_line, start_line, noise_line, maxiter_line;
  int maxiter; /* [fit] maxiter (0: the default) */
  char files[SL_FIT_MAX_SCANS][PATH_CAP];
  int nfiles;
  int nfree;
  free_key fk[SL_FIT_MAX_FREE];
  int xoff, hoff, toff;
  double noise; /* m; NaN: estimated */
  int nscan;
  scan sc[SL_FIT_MAX_SCANS];
  long npt;
  double *x, *h; /* m */
  long *line;    /* file line of each point */
  int *sk;       /* its scan */
  /* the parameter layout */
  int np, i_t, i_x, i_h; /* np parameters; first index of T, X_k, H_k (-1: none) */
  /* deck state */
  sl_params *p;    /* work deck (the last evaluation's) */
  long cells;
  double xmin, xmax, dx;
  double *hout;    /* nscan x cells */
  /* the cache of the last evaluation */
  double *cq, *cm, *cs; /* q, model, slope dm/dx */
  int cvalid;
  double *jq;      /* n x np: dm/dq at jq_q */
  double *jq_q;
  int jvalid;
  double *tmp;
  long runs;
  int jobs;
  int rc;          /* the error of a failed evaluation inside GSL's callbacks */
  int quiet;
  double run_cpu_s;   /* the mean CPU time of one forward run (the serial ones) */
  double run_cpu_sum;
  long run_cpu_n;
};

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

static double cpu_self_children(void)
{
  struct rusage a, b;
  getrusage(RUSAGE_SELF, &a);
  getrusage(RUSAGE_CHILDREN, &b);
  return (double)(a.ru_utime.tv_sec + a.ru_stime.tv_sec + b.ru_utime.tv_sec + b.ru_stime.tv_sec) +
         1e-6 * (double)(a.ru_utime.tv_usec + a.ru_stime.tv_usec + b.ru_utime.tv_usec +
                         b.ru_stime.tv_usec);
}

static double wall_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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
  if (!fgets(str, num, r->f)) return NULL;
  r->line++;
  size_t n = strlen(str);
  if (n + 1 == (size_t)num && str[n - 1] != '\n') {
    rfail(r, "%s:%d: expected a line of at most %d characters", r->F->path, r->line, num - 2);
    int c;
    while ((c = fgetc(r->f)) != EOF && c != '\n') {}
  }
  char *hash = strchr(str, '#');
  if (hash) {
    hash[0] = '\n';
    hash[1] = '\0';
  }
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
          rfail(r, "%s:%d: noise: expected a length > 0 (e.g. 0.5 nm), got '%s'", F->path,
                r->line, v);
        else
          rfail(r, "%s", sl_error_message()[0] ? sl_error_message() : "bad noise");
      }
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
        if (!strcmp(f[i], "x_offset")) F->xoff = 1;
        else if (!strcmp(f[i], "h_offset")) F->hoff = 1;
        else if (!strcmp(f[i], "t_offset")) F->toff = 1;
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
    rfail(r, "%s:%d: expected base, data, free, nuisance, start, noise, maxiter or the bounds of a free "
          "key (section.key = LO .. HI), got '%s'", F->path, r->line, name);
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
    SL_ERROR(SL_ERR_DECK, "%s:%d: free key %s.%s: expected a numeric deck key, got a choice "
             "key (its words cannot be fitted)", F->path, line, k->section, k->key);
  if (integer)
    SL_ERROR(SL_ERR_DECK, "%s:%d: free key %s.%s: expected a continuous numeric key, got an "
             "integer key", F->path, line, k->section, k->key);
  return SL_OK;
}

/* The bounds and start of each free key (the texts the reader kept). */
static int free_keys(sl_fit *F, reader *r)
{
  for (int i = 0; i < F->nfree; i++) {
    free_key *k = &F->fk[i];
    if (strcmp(sl_deck_choice_name(k->section, k->key, 0), "?"))
      SL_ERROR(SL_ERR_DECK, "%s:%d: free key %s.%s: expected a numeric deck key, got a choice "
               "key (its words cannot be fitted)", F->path, k->line, k->section, k->key);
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
      SL_ERROR(SL_ERR_DECK, "%s:%d: free key %s: expected its bounds on a line of their own, "
               "e.g. '%s = 1e6 Pa s .. 1e8 Pa s', got none", F->path, k->line, name, name);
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
      SL_ERROR(SL_ERR_DECK, "%s:%d: %s: expected a lower bound > 0 (the key is fitted in log "
               "space), got %g %s", F->path, k->bounds_line, name, k->lo, k->unit);
    if (!(k->hi > k->lo))
      SL_ERROR(SL_ERR_DECK, "%s:%d: %s: expected bounds LO .. HI with LO < HI, got %g %s .. "
               "%g %s", F->path, k->bounds_line, name, k->lo, k->unit, k->hi, k->unit);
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
      SL_ERROR(SL_ERR_DECK, "%s:%d: start: expected %d values in the order of free (line %d), "
               "got %d", F->path, F->start_line, F->nfree, F->free_line, n);
    for (int i = 0; i < n; i++) {
      free_key *k = &F->fk[i];
      const char *u;
      SL_TRY(key_value(F, k, F->start_line, "start", f[i], &k->start, &u));
      if (!(k->start >= k->lo && k->start <= k->hi))
        SL_ERROR(SL_ERR_DECK, "%s:%d: start: expected %s.%s inside its bounds [%g, %g] %s "
                 "(line %d), got %g %s", F->path, F->start_line, k->section, k->key, k->lo,
                 k->hi, k->unit, k->bounds_line, k->start, k->unit);
      k->has_start = 1;
    }
  }
  return SL_OK;
}

/* ------------------------------------------------------------ the data */

static int push_point(sl_fit *F, double x, double h, long line, int k)
{
  static long cap;
  if (F->npt == 0) cap = 0;
  if (F->npt == MAX_POINTS)
    SL_ERROR(SL_ERR_DECK, "%s: expected at most %ld data points, got more", F->path, MAX_POINTS);
  if (F->npt == cap) {
    long c = cap ? 2 * cap : 1024;
    double *x2 = realloc(F->x, (size_t)c * sizeof *x2);
    if (x2) F->x = x2;
    double *h2 = realloc(F->h, (size_t)c * sizeof *h2);
    if (h2) F->h = h2;
    long *l2 = realloc(F->line, (size_t)c * sizeof *l2);
    if (l2) F->line = l2;
    int *s2 = realloc(F->sk, (size_t)c * sizeof *s2);
    if (s2) F->sk = s2;
    if (!x2 || !h2 || !l2 || !s2) SL_ERROR(SL_ERR_NOMEM, "out of memory for the data");
    cap = c;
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
    SL_ERROR(SL_ERR_DECK, "%s:%ld: column '%s': expected its unit in brackets, e.g. '%s [%s]', "
             "got none", file, line, col, col, !strcmp(si, "s") ? "s" : col[0] == 'x' ? "um" : "nm");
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
    rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                      "%s: expected a CSV text file, got a binary file (NUL byte)", path);
    goto done;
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
        rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                          "%s:%ld: expected a header of at most %d columns, got more", path,
                          line, MAX_COLS);
        goto done;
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
        int *slot = !strcmp(name, "t") ? &it : !strcmp(name, "x") ? &ix : !strcmp(name, "h") ? &ih
                                                                                             : NULL;
        if (slot && *slot >= 0) {
          rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                            "%s:%ld: expected one column '%s', got two", path, line, name);
          goto done;
        }
        if (slot) *slot = c;
      }
      if ((long_format && it < 0) || ix < 0 || ih < 0) {
        rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                          "%s:%ld: expected a header naming the columns %s'x [unit]' and "
                          "'h [unit]' (e.g. %s), got '%s'",
                          path, line, long_format ? "'t [unit]', " : "",
                          long_format ? "'t [s],x [um],h [nm]'" : "'x [um],h [nm]'", l);
        goto done;
      }
      if ((long_format && (rc = column_unit(path, line, "t", units[it], "s", &tm, &td)) < 0) ||
          (rc = column_unit(path, line, "x", units[ix], "m", &xm, &xd)) < 0 ||
          (rc = column_unit(path, line, "h", units[ih], "m", &hm, &hd)) < 0)
        goto done;
      continue;
    }
    if (nf != ncol) {
      rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                        "%s:%ld: expected %d comma-separated fields as in the header (line %ld), "
                        "got %d", path, line, ncol, header, nf > MAX_COLS ? MAX_COLS + 1 : nf);
      goto done;
    }
    double t = t_fixed, x, h;
    if ((long_format && (rc = number(path, line, "t", fields[it], tm, td, &t)) < 0) ||
        (rc = number(path, line, "x", fields[ix], xm, xd, &x)) < 0 ||
        (rc = number(path, line, "h", fields[ih], hm, hd, &h)) < 0)
      goto done;
    if (!(x >= F->xmin && x <= F->xmax)) {
      rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                        "%s:%ld: expected x inside the base deck's domain [xmin, xmax] = [%.9g, "
                        "%.9g] m, got %.9g m", path, line, F->xmin, F->xmax, x);
      goto done;
    }
    scan *cur = F->nscan ? &F->sc[F->nscan - 1] : NULL;
    if (!cur || cur->file != file || t != cur->t) {
      if (cur && !(t > cur->t)) {
        rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                          "%s:%ld: expected the scans' times increasing (the rows of one time "
                          "together), got t = %.9g s after %.9g s (line %ld)",
                          path, line, t, cur->t, last_line);
        goto done;
      }
      if (!(t > 0)) {
        rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                          "%s:%ld: expected a scan time > 0, got t = %.9g s", path, line, t);
        goto done;
      }
      if (F->nscan == SL_FIT_MAX_SCANS) {
        rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                          "%s:%ld: expected at most %d scans (times), got more", path, line,
                          SL_FIT_MAX_SCANS);
        goto done;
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
    rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                      "%s: expected CSV data with a header such as '%s', got an empty file", path,
                      long_format ? "t [s],x [um],h [nm]" : "x [um],h [nm]");
  else if (!F->nscan || F->sc[F->nscan - 1].file != file)
    rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                      "%s:%ld: expected data rows after the header, got none", path, header);
done:
  free(text);
  return rc;
}

static int read_all_data(sl_fit *F, reader *r)
{
  char *items[SL_FIT_MAX_SCANS + 1];
  int n = split(r->data, items, SL_FIT_MAX_SCANS);
  if (n > SL_FIT_MAX_SCANS)
    SL_ERROR(SL_ERR_DECK, "%s:%d: data: expected at most %d files, got more", F->path,
             F->data_line, SL_FIT_MAX_SCANS);
  int at = 0;
  for (int i = 0; i < n; i++) at += strchr(items[i], '@') != NULL;
  if (at && at != n)
    SL_ERROR(SL_ERR_DECK, "%s:%d: data: expected either one long-format file (t, x, h) or every "
             "file with its time ('scan.csv @ 600 s'), got a mix", F->path, F->data_line);
  if (!at && n != 1)
    SL_ERROR(SL_ERR_DECK, "%s:%d: data: expected one long-format file, or each file with its "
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
        SL_ERROR(SL_ERR_DECK, "%s:%d: data: expected the files' times increasing and > 0, got "
                 "%g s after %g s", F->path, F->data_line, t, tprev);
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

/* ------------------------------------------------------------ the model */

/* The sets of q's free values ("section.key=V UNIT"). */
static void make_sets(const sl_fit *F, const double *q, char (*buf)[128], const char **sets)
{
  for (int j = 0; j < F->nfree; j++) {
    snprintf(buf[j], 128, "%s.%s=%.17g%s%s", F->fk[j].section, F->fk[j].key, exp(q[j]),
             F->fk[j].unit[0] ? " " : "", F->fk[j].unit);
    sets[j] = buf[j];
  }
}

/* Load the base deck at q's free values into *p with the scans' times
 * (+ T) as its outputs. */
static int deck_at(const sl_fit *F, const double *q, sl_params *p)
{
  char buf[SL_FIT_MAX_FREE][128];
  const char *sets[SL_FIT_MAX_FREE];
  make_sets(F, q, buf, sets);
  SL_TRY(sl_deck_load_set(F->base, sets, F->nfree, p, NULL, 0));
  double T = F->i_t >= 0 ? q[F->i_t] : 0.0;
  for (int k = 0; k < F->nscan; k++) {
    p->t_out[k] = F->sc[k].t + T;
    if (!(p->t_out[k] > (k ? p->t_out[k - 1] : 0.0)))
      SL_ERROR(SL_ERR_SOLVER, "the time offset %g s puts the scan at %g s before t = 0", T,
               F->sc[k].t);
  }
  p->n_outputs = (size_t)F->nscan;
  if (p->rtol_auto) p->rtol = sl_deck_auto_rtol(p); /* it depends on the first output */
  return SL_OK;
}

/* The cubic through the four centres around x (mirror ends): value and slope. */
static void interp(const sl_fit *F, const double *hk, double x, double *v, double *s)
{
  long n = F->cells;
  double r = (x - F->xmin) / F->dx - 0.5;
  long j = (long)floor(r);
  if (j < -1) j = -1;
  if (j > n - 1) j = n - 1;
  double t = r - (double)j;
  double f0 = hk[sl_stencil_mirror(j - 1, n)], f1 = hk[sl_stencil_mirror(j, n)],
         f2 = hk[sl_stencil_mirror(j + 1, n)], f3 = hk[sl_stencil_mirror(j + 2, n)];
  /* Lagrange on the nodes -1, 0, 1, 2 */
  double w0 = -t * (t - 1) * (t - 2) / 6, w1 = (t + 1) * (t - 1) * (t - 2) / 2,
         w2 = -(t + 1) * t * (t - 2) / 2, w3 = (t + 1) * t * (t - 1) / 6;
  *v = w0 * f0 + w1 * f1 + w2 * f2 + w3 * f3;
  if (s) {
    double d0 = -(3 * t * t - 6 * t + 2) / 6, d1 = (3 * t * t - 4 * t - 1) / 2,
           d2 = -(3 * t * t - 2 * t - 2) / 2, d3 = (3 * t * t - 1) / 6;
    *s = (d0 * f0 + d1 * f1 + d2 * f2 + d3 * f3) / F->dx;
  }
}

/* One forward run at q: the model m (and its slope, may be NULL) at every
 * point. */
static double cpu_process(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int eval_into(sl_fit *F, const double *q, double *m, double *slope)
{
  double c0 = cpu_process();
  SL_TRY(deck_at(F, q, F->p));
  if (F->p->cells != F->cells || F->p->xmin != F->xmin || F->p->xmax != F->xmax)
    SL_ERROR(SL_ERR_DECK, "%s: a free key changed the grid (cells or domain): not fittable",
             F->path);
  sl_driver_opts o;
  memset(&o, 0, sizeof o);
  o.h_out = F->hout;
  F->runs++;
  int rc = sl_driver_run(F->p, &o, NULL);
  if (rc < 0) return rc;
  F->run_cpu_sum += cpu_process() - c0;
  F->run_cpu_n++;
  for (long i = 0; i < F->npt; i++) {
    int k = F->sk[i];
    double X = F->i_x >= 0 ? q[F->i_x + k] : 0.0, H = F->i_h >= 0 ? q[F->i_h + k] : 0.0;
    interp(F, F->hout + (size_t)k * (size_t)F->cells, F->x[i] + X, &m[i], slope ? &slope[i] : NULL);
    m[i] += H;
  }
  return SL_OK;
}

static int eval_cached(sl_fit *F, const double *q)
{
  if (F->cvalid && !memcmp(q, F->cq, (size_t)F->np * sizeof *q)) return SL_OK;
  F->cvalid = 0;
  SL_TRY(eval_into(F, q, F->cm, F->cs));
  memcpy(F->cq, q, (size_t)F->np * sizeof *q);
  F->cvalid = 1;
  return SL_OK;
}

/* The columns by differences of forward runs (the free keys and T) at q,
 * forked jobs at a time when jobs > 1.  col[c] (npt values each) gets
 * (m(q + s_c e_c) - base)/s_c, or with central the central difference. */
static int fd_columns(sl_fit *F, const double *q, const double *base, int central, double step,
                      double *J)
{
  int nc = F->nfree + (F->i_t >= 0), np = F->np;
  long n = F->npt;
  int idx[SL_FIT_MAX_FREE + 1];
  double st[SL_FIT_MAX_FREE + 1];
  for (int c = 0; c < nc; c++) {
    idx[c] = c < F->nfree ? c : F->i_t;
    double s = c < F->nfree ? step : step * F->sc[0].t;
    /* step back from an upper bound (forward only) */
    if (!central && c < F->nfree && q[c] + s > log(F->fk[c].hi)) s = -s;
    st[c] = s;
  }
  int nev = central ? 2 * nc : nc;
  size_t bytes = (size_t)nev * (size_t)n * sizeof(double);
  double *out;
  int shared = F->jobs > 1 && nev > 1;
  if (shared) {
    out = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (out == MAP_FAILED) SL_ERROR(SL_ERR_NOMEM, "cannot map %zu bytes for the Jacobian", bytes);
  } else if (!(out = malloc(bytes))) {
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the Jacobian");
  }
  double *qq = malloc((size_t)np * sizeof *qq);
  int rc = qq ? SL_OK : sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
  fflush(NULL);
  for (int e0 = 0; rc == SL_OK && e0 < nev; e0 += shared ? F->jobs : 1) {
    int e1 = shared ? (e0 + F->jobs < nev ? e0 + F->jobs : nev) : e0 + 1;
    pid_t pids[256];
    int npid = 0;
    for (int e = e0; e < e1 && rc == SL_OK; e++) {
      int c = central ? e / 2 : e;
      double s = central && e % 2 ? -st[c] : st[c];
      memcpy(qq, q, (size_t)np * sizeof *qq);
      qq[idx[c]] += s;
      if (!shared) {
        rc = eval_into(F, qq, out + (size_t)e * (size_t)n, NULL);
        continue;
      }
      pid_t pid = fork();
      if (pid < 0) {
        rc = sl_error_set(SL_ERR_LIB, __FILE__, __LINE__, __func__, "fork: %s", strerror(errno));
        break;
      }
      if (pid == 0) _exit(eval_into(F, qq, out + (size_t)e * (size_t)n, NULL) < 0 ? 1 : 0);
      pids[npid++] = pid;
      F->runs++; /* the child's run */
    }
    for (int k = 0; k < npid; k++) {
      int status;
      while (waitpid(pids[k], &status, 0) < 0 && errno == EINTR) {}
      if (rc == SL_OK && !(WIFEXITED(status) && WEXITSTATUS(status) == 0))
        rc = sl_error_set(SL_ERR_SOLVER, __FILE__, __LINE__, __func__,
                          "a forward run of the Jacobian failed (forked; run with --jobs 1 for "
                          "its message)");
    }
  }
  for (int c = 0; rc == SL_OK && c < nc; c++)
    for (long i = 0; i < n; i++) {
      double d = central ? (out[(size_t)(2 * c) * n + i] - out[(size_t)(2 * c + 1) * n + i]) /
                               (2 * st[c])
                         : (out[(size_t)c * n + i] - base[i]) / st[c];
      J[i * np + idx[c]] = d;
    }
  if (shared) munmap(out, bytes);
  else free(out);
  free(qq);
  return rc;
}

/* dm/dq at q into J (npt x np): the forward-difference columns and the
 * analytic offsets' columns. */
static int jacobian_q(sl_fit *F, const double *q, int central, double step, double *J)
{
  SL_TRY(eval_cached(F, q));
  long n = F->npt;
  int np = F->np;
  memset(J, 0, (size_t)n * (size_t)np * sizeof *J);
  double *base = malloc((size_t)n * sizeof *base), *slope = malloc((size_t)n * sizeof *slope);
  if (!base || !slope) {
    free(base);
    free(slope);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the Jacobian");
  }
  memcpy(base, F->cm, (size_t)n * sizeof *base); /* the difference runs replace F->p only */
  memcpy(slope, F->cs, (size_t)n * sizeof *slope);
  int rc = fd_columns(F, q, base, central, step, J);
  for (long i = 0; rc == SL_OK && i < n; i++) {
    int k = F->sk[i];
    if (F->i_x >= 0) J[i * np + F->i_x + k] = slope[i];
    if (F->i_h >= 0) J[i * np + F->i_h + k] = 1.0;
  }
  free(base);
  free(slope);
  return rc;
}

/* ------------------------------------------------------------ u <-> q */

static double ua(const sl_fit *F, int j) { return log(F->fk[j].lo); }
static double ub(const sl_fit *F, int j) { return log(F->fk[j].hi); }

/* The fixed scale of an offset parameter j (m or s per unit of u). */
static double off_scale(const sl_fit *F, int j)
{
  if (j == F->i_t) return 0.01 * F->sc[0].t;
  if (F->i_x >= 0 && j >= F->i_x && j < F->i_x + F->nscan) return XS;
  return HS;
}

static void u_to_q(const sl_fit *F, const double *u, double *q, double *dqdu)
{
  for (int j = 0; j < F->np; j++) {
    if (j < F->nfree) {
      double a = ua(F, j), b = ub(F, j);
      q[j] = fmin(fmax(a + (b - a) * (1 + sin(u[j])) / 2, a), b);
      if (dqdu) dqdu[j] = (b - a) / 2 * cos(u[j]);
    } else {
      q[j] = u[j] * off_scale(F, j);
      if (dqdu) dqdu[j] = off_scale(F, j);
    }
  }
}

static void q_to_u(const sl_fit *F, const double *q, double *u)
{
  for (int j = 0; j < F->np; j++) {
    if (j < F->nfree) {
      double a = ua(F, j), b = ub(F, j), c = 2 * (q[j] - a) / (b - a) - 1;
      u[j] = asin(fmin(fmax(c, -1.0), 1.0));
    } else {
      u[j] = q[j] / off_scale(F, j);
    }
  }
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
    rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__, "fit file path too long");
    goto fail;
  }
  r->F = F;
  r->f = fopen(path, "r");
  if (!r->f) {
    rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                      "%s: cannot open the fit file: %s", path, strerror(errno));
    goto fail;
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
    rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__, "%s", r->msg);
    goto fail;
  }
  if ((rc = free_keys(F, r)) < 0) goto fail;
  /* the base deck at the start values: its grid bounds the data */
  double q0[SL_FIT_MAX_FREE];
  for (int j = 0; j < F->nfree; j++) q0[j] = log(F->fk[j].start);
  {
    char buf[SL_FIT_MAX_FREE][128];
    const char *sets[SL_FIT_MAX_FREE];
    make_sets(F, q0, buf, sets);
    if ((rc = sl_deck_load_set(F->base, sets, F->nfree, F->p, NULL, 0)) < 0) {
      char m[2048];
      snprintf(m, sizeof m, "%s", sl_error_message());
      rc = sl_error_set(rc, __FILE__, __LINE__, __func__,
                        "%s:%d: the base deck (line %d) at the start values of free: %s", path,
                        F->free_line, F->base_line, m);
      goto fail;
    }
  }
  F->cells = F->p->cells;
  F->xmin = F->p->xmin;
  F->xmax = F->p->xmax;
  F->dx = (F->xmax - F->xmin) / (double)F->cells;
  if ((rc = read_all_data(F, r)) < 0) goto fail;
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
      rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                        "%s:%ld: the scan at t = %g s has %ld points: expected more than its %d "
                        "parameters (free keys and per-scan offsets)",
                        F->files[s->file], F->line[s->first], s->t, s->n, F->nfree + per_scan);
    if (rc < 0) goto fail;
  }
  int nrate = F->toff;
  for (int j = 0; j < F->nfree; j++) nrate += is_rate(&F->fk[j]);
  if (F->nscan == 1 && nrate >= 2) {
    rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                      "%s:%d: free: one scan only (%s, t = %g s) cannot tell two rate parameters "
                      "(film.eta, film.gamma, substrate.mu or E, t_offset) apart: give scans at "
                      "two times at least, or fix one of them",
                      path, F->free_line, F->files[0], F->sc[0].t);
    goto fail;
  }
  if (F->npt <= F->np) {
    rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                      "%s: %ld data points for %d parameters: expected more points", path,
                      F->npt, F->np);
    goto fail;
  }
  size_t nq = (size_t)F->np, n = (size_t)F->npt;
  F->hout = malloc((size_t)F->nscan * (size_t)F->cells * sizeof *F->hout);
  F->cq = malloc(nq * sizeof *F->cq);
  F->cm = malloc(n * sizeof *F->cm);
  F->cs = malloc(n * sizeof *F->cs);
  F->jq = malloc(n * nq * sizeof *F->jq);
  F->jq_q = malloc(nq * sizeof *F->jq_q);
  F->tmp = malloc(n * sizeof *F->tmp);
  if (!F->hout || !F->cq || !F->cm || !F->cs || !F->jq || !F->jq_q || !F->tmp) {
    rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
    goto fail;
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
  free(F->x);
  free(F->h);
  free(F->line);
  free(F->sk);
  free(F->p);
  free(F->hout);
  free(F->cq);
  free(F->cm);
  free(F->cs);
  free(F->jq);
  free(F->jq_q);
  free(F->tmp);
  free(F);
  *Fp = NULL;
}

long sl_fit_points(const sl_fit *F) { return F->npt; }

void sl_fit_set_jobs(sl_fit *F, int jobs) { F->jobs = jobs < 1 ? 1 : jobs > 256 ? 256 : jobs; }
int sl_fit_params(const sl_fit *F) { return F->np; }

int sl_fit_scans(const sl_fit *F, double *t)
{
  for (int k = 0; t && k < F->nscan; k++) t[k] = F->sc[k].t;
  return F->nscan;
}

void sl_fit_start(const sl_fit *F, double *q)
{
  for (int j = 0; j < F->np; j++) q[j] = j < F->nfree ? log(F->fk[j].start) : 0.0;
}

int sl_fit_model(sl_fit *F, const double *q, double *h)
{
  SL_TRY(eval_cached(F, q));
  memcpy(h, F->cm, (size_t)F->npt * sizeof *h);
  return SL_OK;
}

int sl_fit_jacobian(sl_fit *F, const double *q, int central, double dq, double *J)
{
  return jacobian_q(F, q, central, central ? dq : FD_STEP, J);
}

/* ------------------------------------------------------------ GSL */

typedef struct {
  sl_fit *F;
  double sig;            /* m: the residuals' unit */
  const sl_fit_opts *o;
  int fixed;             /* profile: the index of a free key held at fixed_q (-1: none) */
  double fixed_q;
  double *q, *dqdu, *ufull; /* np each */
} problem;

/* The full u of GSL's reduced vector (one free key held in a profile). */
static void full_u(const problem *P, const gsl_vector *x, double *u)
{
  int np = P->F->np;
  for (int j = 0, k = 0; j < np; j++) {
    if (j == P->fixed) {
      double a = ua(P->F, j), b = ub(P->F, j), c = 2 * (P->fixed_q - a) / (b - a) - 1;
      u[j] = asin(fmin(fmax(c, -1.0), 1.0));
    } else {
      u[j] = gsl_vector_get(x, (size_t)k++);
    }
  }
}

static int gsl_f(const gsl_vector *x, void *ud, gsl_vector *f)
{
  problem *P = ud;
  sl_fit *F = P->F;
  full_u(P, x, P->ufull);
  u_to_q(F, P->ufull, P->q, NULL);
  int rc = eval_cached(F, P->q);
  if (rc < 0) {
    F->rc = rc;
    return GSL_EBADFUNC;
  }
  for (long i = 0; i < F->npt; i++) gsl_vector_set(f, (size_t)i, (F->cm[i] - F->h[i]) / P->sig);
  return GSL_SUCCESS;
}

static int gsl_df(const gsl_vector *x, void *ud, gsl_matrix *J)
{
  problem *P = ud;
  sl_fit *F = P->F;
  full_u(P, x, P->ufull);
  u_to_q(F, P->ufull, P->q, P->dqdu);
  int rc = jacobian_q(F, P->q, 0, FD_STEP, F->jq);
  if (rc < 0) {
    F->rc = rc;
    return GSL_EBADFUNC;
  }
  memcpy(F->jq_q, P->q, (size_t)F->np * sizeof *P->q);
  F->jvalid = 1;
  for (long i = 0; i < F->npt; i++)
    for (int j = 0, k = 0; j < F->np; j++)
      if (j != P->fixed)
        gsl_matrix_set(J, (size_t)i, (size_t)k++, F->jq[i * F->np + j] * P->dqdu[j] / P->sig);
  return GSL_SUCCESS;
}

static double rss_of(const sl_fit *F)
{
  double s = 0;
  for (long i = 0; i < F->npt; i++) s += (F->cm[i] - F->h[i]) * (F->cm[i] - F->h[i]);
  return s;
}

static void progress(const problem *P, long iter)
{
  const sl_fit *F = P->F;
  if (P->o->quiet || P->fixed >= 0) return;
  double rss = rss_of(F);
  fprintf(stderr, "fit: iteration %2ld  rms %.4g nm", iter, 1e9 * sqrt(rss / (double)F->npt));
  if (!isnan(F->noise)) fprintf(stderr, "  chi2 %.6g", rss / (F->noise * F->noise));
  for (int j = 0; j < F->nfree; j++)
    fprintf(stderr, "  %s.%s %.6g %s", F->fk[j].section, F->fk[j].key, exp(F->cq[j]),
            F->fk[j].unit);
  if (F->i_t >= 0) fprintf(stderr, "  t_offset %.4g s", F->cq[F->i_t]);
  fprintf(stderr, "  (%ld runs)\n", F->runs);
}

/* The decrease of the residuals' sum of squares a full Gauss-Newton step
 * from w's point would bring, f^T J (J^T J)^-1 J^T f (the square of f's
 * projection on J's columns, by Householder QR); NaN when out of memory. */
static double gn_decrease(gsl_multifit_nlinear_workspace *w)
{
  const gsl_matrix *J = gsl_multifit_nlinear_jac(w);
  const gsl_vector *f = gsl_multifit_nlinear_residual(w);
  size_t n = J->size1, p = J->size2;
  gsl_matrix *A = gsl_matrix_alloc(n, p);
  gsl_vector *tau = gsl_vector_alloc(p), *g = gsl_vector_alloc(n);
  double s = NAN;
  if (A && tau && g) {
    gsl_matrix_memcpy(A, J);
    gsl_vector_memcpy(g, f);
    if (gsl_linalg_QR_decomp(A, tau) == GSL_SUCCESS && gsl_linalg_QR_QTvec(A, tau, g) == 0) {
      s = 0;
      for (size_t k = 0; k < p; k++) s += gsl_vector_get(g, k) * gsl_vector_get(g, k);
    }
  }
  if (A) gsl_matrix_free(A);
  if (tau) gsl_vector_free(tau);
  if (g) gsl_vector_free(g);
  return s;
}

/* Minimise from q (np values, updated to the last iterate).  *iters the
 * iterations; *conv 1 when converged; *why a phrase. */
static int minimise(problem *P, double *q, int maxiter, long *iters, int *conv, const char **why)
{
  sl_fit *F = P->F;
  size_t p = (size_t)F->np - (P->fixed >= 0), n = (size_t)F->npt;
  gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
  par.trs = gsl_multifit_nlinear_trs_lmaccel;
  par.scale = gsl_multifit_nlinear_scale_more;
  gsl_multifit_nlinear_fdf fdf;
  memset(&fdf, 0, sizeof fdf);
  fdf.f = gsl_f;
  fdf.df = gsl_df;
  fdf.fvv = NULL; /* GSL's difference of f along the step: one run */
  fdf.n = n;
  fdf.p = p;
  fdf.params = P;
  gsl_multifit_nlinear_workspace *w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust,
                                                                 &par, n, p);
  gsl_vector *x = gsl_vector_alloc(p);
  if (!w || !x) {
    if (w) gsl_multifit_nlinear_free(w);
    if (x) gsl_vector_free(x);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the least-squares solver");
  }
  double *u = P->ufull;
  q_to_u(F, q, u);
  for (int j = 0, k = 0; j < F->np; j++)
    if (j != P->fixed) gsl_vector_set(x, (size_t)k++, u[j]);
  F->rc = SL_OK;
  *conv = 0;
  *iters = 0;
  *why = "the iteration limit was reached";
  int st = gsl_multifit_nlinear_init(x, &fdf, w), rc = SL_OK;
  double prev = INFINITY;
  if (st == GSL_SUCCESS) progress(P, 0);
  while (st == GSL_SUCCESS && *iters < maxiter) {
    st = gsl_multifit_nlinear_iterate(w);
    if (st == GSL_ENOPROG) {
      /* no step lowered chi-square: at the minimum to the precision of the runs */
      *conv = *iters > 0;
      *why = *iters > 0 ? "no step lowered chi-square further (the minimum, to the precision "
                          "of the forward runs)"
                        : "no step from the start lowered chi-square";
      st = GSL_SUCCESS;
      break;
    }
    if (st != GSL_SUCCESS) break;
    ++*iters;
    /* the cache holds the accepted point only if GSL evaluated it last */
    full_u(P, gsl_multifit_nlinear_position(w), u);
    u_to_q(F, u, P->q, NULL);
    if ((rc = eval_cached(F, P->q)) < 0) break;
    progress(P, *iters);
    int info = 0;
    int t = gsl_multifit_nlinear_test(1e-6, 1e-8, 0.0, &info, w);
    double rss = rss_of(F), s2 = rss / (double)(F->npt - F->np);
    /* converged when a full Gauss-Newton step would lower chi-square by
     * less than 0.01 (in units of the residual variance): the parameters
     * are then within 0.1 standard errors of the minimum */
    double gn = gn_decrease(w) * P->sig * P->sig / s2;
    /* or a step that lowered it by less than 1e-3 */
    int flat = prev - rss >= 0 && prev - rss <= 1e-3 * s2;
    prev = rss;
    if (t == GSL_SUCCESS) {
      *conv = 1;
      *why = info == 1 ? "small step" : "small gradient";
      break;
    }
    if (gn < 0.01) {
      *conv = 1;
      *why = "a Gauss-Newton step would lower chi-square by less than 0.01";
      break;
    }
    if (flat) {
      *conv = 1;
      *why = "chi-square changed by less than 1e-3 (in units of the residual variance)";
      break;
    }
  }
  if (rc == SL_OK && st != GSL_SUCCESS) {
    if (F->rc < 0) rc = F->rc;
    else rc = sl_error_set(SL_ERR_SOLVER, __FILE__, __LINE__, __func__,
                           "the least-squares solver stopped: %s", gsl_strerror(st));
  }
  full_u(P, gsl_multifit_nlinear_position(w), u);
  u_to_q(F, u, q, NULL);
  if (rc == SL_OK) rc = eval_cached(F, q);
  gsl_multifit_nlinear_free(w);
  gsl_vector_free(x);
  return rc;
}

/* ------------------------------------------------------------ errors */

typedef struct {
  double *cov, *corr; /* np x np */
  double rcond;
  int singular, zero_col;
} errors;

/* Cov = s2 (J^T J)^-1 by the SVD of J with unit columns. */
static int covariance(const sl_fit *F, const double *J, double s2, errors *E)
{
  int np = F->np;
  long n = F->npt;
  gsl_matrix *A = gsl_matrix_alloc((size_t)n, (size_t)np), *V = gsl_matrix_alloc((size_t)np,
                                                                                   (size_t)np);
  gsl_vector *S = gsl_vector_alloc((size_t)np), *wk = gsl_vector_alloc((size_t)np);
  double *c = malloc((size_t)np * sizeof *c);
  if (!A || !V || !S || !wk || !c) {
    if (A) gsl_matrix_free(A);
    if (V) gsl_matrix_free(V);
    if (S) gsl_vector_free(S);
    if (wk) gsl_vector_free(wk);
    free(c);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the covariance");
  }
  E->zero_col = -1;
  for (int j = 0; j < np; j++) {
    double s = 0;
    for (long i = 0; i < n; i++) s += J[i * np + j] * J[i * np + j];
    c[j] = sqrt(s);
    if (!(c[j] > 0)) E->zero_col = j;
    for (long i = 0; i < n; i++)
      gsl_matrix_set(A, (size_t)i, (size_t)j, c[j] > 0 ? J[i * np + j] / c[j] : 0.0);
  }
  gsl_linalg_SV_decomp(A, V, S, wk);
  double smax = gsl_vector_get(S, 0), smin = gsl_vector_get(S, (size_t)np - 1);
  E->rcond = smax > 0 ? smin / smax : 0.0;
  E->singular = E->zero_col >= 0 || !(E->rcond >= RCOND_MIN);
  for (int a = 0; a < np; a++)
    for (int b = 0; b < np; b++) {
      double s = 0;
      for (int k = 0; k < np; k++) {
        double sk = gsl_vector_get(S, (size_t)k);
        if (sk > RCOND_MIN * smax)
          s += gsl_matrix_get(V, (size_t)a, (size_t)k) * gsl_matrix_get(V, (size_t)b, (size_t)k) /
               (sk * sk);
      }
      E->cov[a * np + b] = c[a] > 0 && c[b] > 0 ? s2 * s / (c[a] * c[b]) : NAN;
    }
  for (int a = 0; a < np; a++)
    for (int b = 0; b < np; b++)
      E->corr[a * np + b] = E->cov[a * np + b] / sqrt(E->cov[a * np + a] * E->cov[b * np + b]);
  gsl_matrix_free(A);
  gsl_matrix_free(V);
  gsl_vector_free(S);
  gsl_vector_free(wk);
  free(c);
  return SL_OK;
}

/* The name of parameter j ("film.eta", "x_offset[2]", ...). */
static void param_name(const sl_fit *F, int j, char *buf, size_t cap)
{
  if (j < F->nfree) snprintf(buf, cap, "%s.%s", F->fk[j].section, F->fk[j].key);
  else if (j == F->i_t) snprintf(buf, cap, "t_offset");
  else if (F->i_x >= 0 && j >= F->i_x && j < F->i_x + F->nscan)
    snprintf(buf, cap, "x_offset[%d]", j - F->i_x);
  else snprintf(buf, cap, "h_offset[%d]", j - F->i_h);
}

/* ------------------------------------------------------------ outputs */

static cJSON *jnum(double v) { return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull(); }

static cJSON *jstr(const char *s)
{
  char buf[SL_TEXT_CAP(PATH_CAP)];
  sl_text_utf8(buf, sizeof buf, s);
  return cJSON_CreateString(buf);
}

typedef struct {
  const char *verdict, *reason, *stop;
  int converged;
  long iterations;
  double rss, s2, chi2, noise, cpu_s, wall_s;
  long dof;
  errors E;
  char reason_buf[1024];
} outcome;

static int write_json(const sl_fit *F, const char *dir, const double *q, const outcome *R)
{
  int np = F->np;
  cJSON *root = cJSON_CreateObject(), *a;
  if (!root) SL_ERROR(SL_ERR_NOMEM, "out of memory for fit.json");
  cJSON_AddItemToObject(root, "verdict", cJSON_CreateString(R->verdict));
  cJSON_AddItemToObject(root, "reason", cJSON_CreateString(R->reason));
  cJSON_AddItemToObject(root, "converged", cJSON_CreateBool(R->converged));
  cJSON_AddItemToObject(root, "stopped", cJSON_CreateString(R->stop));
  cJSON_AddItemToObject(root, "fit_file", jstr(F->path));
  cJSON_AddItemToObject(root, "base_deck", jstr(F->base));
  cJSON_AddItemToObject(root, "data", a = cJSON_CreateArray());
  for (int i = 0; i < F->nfiles; i++) cJSON_AddItemToArray(a, jstr(F->files[i]));
  cJSON_AddItemToObject(root, "parameters", a = cJSON_CreateArray());
  for (int j = 0; j < F->nfree; j++) {
    const free_key *k = &F->fk[j];
    cJSON *o = cJSON_CreateObject();
    char name[128];
    param_name(F, j, name, sizeof name);
    double v = exp(q[j]), se = sqrt(R->E.cov[j * np + j]);
    cJSON_AddItemToObject(o, "name", cJSON_CreateString(name));
    cJSON_AddItemToObject(o, "unit", cJSON_CreateString(k->unit));
    cJSON_AddItemToObject(o, "value", jnum(v));
    cJSON_AddItemToObject(o, "stderr", jnum(v * se));
    cJSON_AddItemToObject(o, "log_stderr", jnum(se));
    cJSON_AddItemToObject(o, "interval_1sigma", a = cJSON_CreateArray());
    cJSON_AddItemToArray(a, jnum(exp(q[j] - se)));
    cJSON_AddItemToArray(a, jnum(exp(q[j] + se)));
    cJSON_AddItemToObject(o, "lower", jnum(k->lo));
    cJSON_AddItemToObject(o, "upper", jnum(k->hi));
    cJSON_AddItemToObject(o, "start", jnum(k->start));
    double a0 = log(k->lo), b0 = log(k->hi);
    cJSON_AddItemToObject(o, "at_bound",
                          cJSON_CreateBool(fmin(q[j] - a0, b0 - q[j]) <= 1e-3 * (b0 - a0)));
    cJSON_AddItemToArray(cJSON_GetObjectItem(root, "parameters"), o);
  }
  cJSON_AddItemToObject(root, "nuisance", a = cJSON_CreateArray());
  for (int j = F->nfree; j < np; j++) {
    cJSON *o = cJSON_CreateObject();
    char name[64];
    param_name(F, j, name, sizeof name);
    cJSON_AddItemToObject(o, "name", cJSON_CreateString(name));
    cJSON_AddItemToObject(o, "unit", cJSON_CreateString(j == F->i_t ? "s" : "m"));
    cJSON_AddItemToObject(o, "value", jnum(q[j]));
    cJSON_AddItemToObject(o, "stderr", jnum(sqrt(R->E.cov[j * np + j])));
    cJSON_AddItemToArray(a, o);
  }
  cJSON *c = cJSON_CreateObject(), *names = cJSON_CreateArray(), *m = cJSON_CreateArray();
  for (int j = 0; j < np; j++) {
    char name[128];
    param_name(F, j, name, sizeof name);
    cJSON_AddItemToArray(names, cJSON_CreateString(name));
    cJSON *row = cJSON_CreateArray();
    for (int k = 0; k < np; k++) cJSON_AddItemToArray(row, jnum(R->E.corr[j * np + k]));
    cJSON_AddItemToArray(m, row);
  }
  cJSON_AddItemToObject(c, "names", names);
  cJSON_AddItemToObject(c, "matrix", m);
  cJSON_AddItemToObject(root, "correlation", c);
  cJSON_AddItemToObject(root, "jtj_rcond", jnum(R->E.rcond * R->E.rcond));
  cJSON_AddItemToObject(root, "chi2", jnum(R->chi2));
  cJSON_AddItemToObject(root, "dof", cJSON_CreateNumber((double)R->dof));
  cJSON_AddItemToObject(root, "reduced_chi2", jnum(R->chi2 / (double)R->dof));
  cJSON_AddItemToObject(root, "noise_m", jnum(R->noise));
  cJSON_AddItemToObject(root, "noise", cJSON_CreateString(isnan(F->noise) ? "estimated" : "given"));
  cJSON_AddItemToObject(root, "residual_variance_m2", jnum(R->s2));
  cJSON_AddItemToObject(root, "rss_m2", jnum(R->rss));
  cJSON_AddItemToObject(root, "points", cJSON_CreateNumber((double)F->npt));
  cJSON_AddItemToObject(root, "scans", a = cJSON_CreateArray());
  for (int k = 0; k < F->nscan; k++) {
    const scan *s = &F->sc[k];
    double ss = 0;
    for (long i = s->first; i < s->first + s->n; i++) ss += pow(F->cm[i] - F->h[i], 2);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddItemToObject(o, "t_s", jnum(s->t));
    cJSON_AddItemToObject(o, "points", cJSON_CreateNumber((double)s->n));
    cJSON_AddItemToObject(o, "rms_residual_m", jnum(sqrt(ss / (double)s->n)));
    cJSON_AddItemToArray(a, o);
  }
  cJSON_AddItemToObject(root, "iterations", cJSON_CreateNumber((double)R->iterations));
  cJSON_AddItemToObject(root, "runs", cJSON_CreateNumber((double)F->runs));
  cJSON_AddItemToObject(root, "cpu_s", jnum(R->cpu_s));
  cJSON_AddItemToObject(root, "wall_s", jnum(R->wall_s));
  cJSON_AddItemToObject(root, "run_cpu_s", jnum(F->run_cpu_s));
  cJSON_AddItemToObject(root, "run_equivalents",
                        jnum(F->run_cpu_s > 0 ? R->cpu_s / F->run_cpu_s : NAN));
  cJSON_AddItemToObject(root, "jacobian",
                        cJSON_CreateString("forward differences of forward runs (step 1e-5 in "
                                           "ln value); offsets analytic"));
  cJSON_AddItemToObject(root, "version", cJSON_CreateString(SL_VERSION));
  char *text = cJSON_Print(root);
  cJSON_Delete(root);
  if (!text) SL_ERROR(SL_ERR_NOMEM, "out of memory printing fit.json");
  char path[PATH_CAP + 16];
  snprintf(path, sizeof path, "%s/fit.json", dir);
  size_t len = strlen(text);
  text[len] = '\0';
  char *t2 = realloc(text, len + 2);
  if (!t2) {
    cJSON_free(text);
    SL_ERROR(SL_ERR_NOMEM, "out of memory printing fit.json");
  }
  t2[len] = '\n';
  t2[len + 1] = '\0';
  int rc = sl_output_put_file(path, t2, len + 1);
  free(t2);
  return rc;
}

static int write_csv(const sl_fit *F, const char *dir)
{
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f) SL_ERROR(SL_ERR_NOMEM, "out of memory for fit.csv");
  fprintf(f, "scan,t_s,x_m,h_data_m,h_model_m,residual_m\n");
  for (long i = 0; i < F->npt; i++)
    fprintf(f, "%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", F->sk[i], F->sc[F->sk[i]].t, F->x[i],
            F->h[i], F->cm[i], F->cm[i] - F->h[i]);
  if (fclose(f) != 0) {
    free(buf);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for fit.csv");
  }
  char path[PATH_CAP + 16];
  snprintf(path, sizeof path, "%s/fit.csv", dir);
  int rc = sl_output_put_file(path, buf, len);
  free(buf);
  return rc;
}

/* DIR/best: the best parameters' run written by the normal writer. */
static int write_best(sl_fit *F, const char *dir, const double *q)
{
  char path[PATH_CAP + 16];
  snprintf(path, sizeof path, "%s/best", dir);
  SL_TRY(deck_at(F, q, F->p));
  sl_outdir *od = NULL;
  SL_TRY(sl_outdir_open(&od, path, 1));
  sl_driver_opts o;
  memset(&o, 0, sizeof o);
  o.outdir = od;
  F->runs++;
  int rc = sl_driver_run(F->p, &o, NULL);
  sl_outdir_close(&od);
  return rc;
}

/* The chi-square profile along each free key: the others re-fitted at 9
 * values over +-4 standard errors (inside the bounds); profile.csv. */
static int write_profile(sl_fit *F, const char *dir, const double *qbest, const outcome *R,
                         const sl_fit_opts *o)
{
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f) SL_ERROR(SL_ERR_NOMEM, "out of memory for profile.csv");
  fprintf(f, "key,value,ln_value,rss_m2,delta_chi2\n");
  int np = F->np, rc = SL_OK;
  double *q = malloc((size_t)np * sizeof *q), *qs = malloc((size_t)np * sizeof *qs),
         *dq = malloc((size_t)np * sizeof *dq), *uf = malloc((size_t)np * sizeof *uf);
  if (!q || !qs || !dq || !uf) rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__,
                                                  "out of memory");
  for (int j = 0; rc == SL_OK && j < F->nfree; j++) {
    double se = sqrt(R->E.cov[j * np + j]), a = log(F->fk[j].lo), b = log(F->fk[j].hi);
    if (!isfinite(se) || se <= 0) se = (b - a) / 8;
    char name[128];
    param_name(F, j, name, sizeof name);
    for (int s = -4; rc == SL_OK && s <= 4; s++) {
      double z = fmin(fmax(qbest[j] + s * se, a), b);
      memcpy(q, qbest, (size_t)np * sizeof *q);
      q[j] = z;
      if (np > 1) {
        problem P = {F, isnan(F->noise) ? SIG_DEFAULT : F->noise, o, j, z, qs, dq, uf};
        long it;
        int conv;
        const char *why;
        rc = minimise(&P, q, o->maxiter > 0 ? o->maxiter : F->maxiter > 0 ? F->maxiter : 50, &it, &conv, &why);
      } else {
        rc = eval_cached(F, q);
      }
      if (rc < 0) break;
      double rss = rss_of(F);
      fprintf(f, "%s,%.17g,%.17g,%.17g,%.17g\n", name, exp(z), z, rss, (rss - R->rss) / R->s2);
      if (!o->quiet) fprintf(stderr, "fit: profile %s = %.6g: delta chi2 %.4g\n", name, exp(z),
                             (rss - R->rss) / R->s2);
    }
  }
  free(q);
  free(qs);
  free(dq);
  free(uf);
  if (fclose(f) != 0 && rc == SL_OK)
    rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
  if (rc == SL_OK) {
    char path[PATH_CAP + 16];
    snprintf(path, sizeof path, "%s/profile.csv", dir);
    rc = sl_output_put_file(path, buf, len);
  }
  free(buf);
  return rc;
}

/* The verdict of a finished minimisation (see the banner). */
static void judge(const sl_fit *F, const double *q, outcome *R)
{
  int np = F->np;
  char *b = R->reason_buf;
  size_t cap = sizeof R->reason_buf;
  if (!R->converged) {
    R->verdict = "not converged";
    snprintf(b, cap, "the fit did not converge: %s; fit.json holds the last iterate", R->stop);
    R->reason = b;
    return;
  }
  char na[128], nb[128];
  if (R->E.singular) {
    R->verdict = "not identifiable";
    if (R->E.zero_col >= 0) {
      param_name(F, R->E.zero_col, na, sizeof na);
      snprintf(b, cap, "J^T J is singular: the data do not depend on %s at all", na);
    } else {
      snprintf(b, cap, "J^T J is singular (reciprocal condition number %.3g of the scaled "
               "Jacobian's normal matrix): some combination of the parameters leaves the model "
               "unchanged", R->E.rcond * R->E.rcond);
    }
    R->reason = b;
    return;
  }
  for (int i = 0; i < np; i++)
    for (int j = i + 1; j < np; j++)
      if (fabs(R->E.corr[i * np + j]) > CORR_MAX) {
        param_name(F, i, na, sizeof na);
        param_name(F, j, nb, sizeof nb);
        R->verdict = "not identifiable";
        snprintf(b, cap, "%s and %s are correlated by %.4f (above %.2f): the data fix a "
                 "combination of them, not each", na, nb, R->E.corr[i * np + j], CORR_MAX);
        R->reason = b;
        return;
      }
  for (int j = 0; j < F->nfree; j++) {
    double se = sqrt(R->E.cov[j * np + j]), w = log(F->fk[j].hi / F->fk[j].lo);
    if (!(se <= w / 2)) {
      param_name(F, j, na, sizeof na);
      R->verdict = "not identifiable";
      snprintf(b, cap, "%s is not determined by the data: its standard error in ln %s, %.3g, "
               "exceeds half the width of its bounds (%.3g); the model hardly depends on it",
               na, na, se, w / 2);
      R->reason = b;
      return;
    }
  }
  for (int j = 0; j < F->nfree; j++) {
    double a = log(F->fk[j].lo), bb = log(F->fk[j].hi);
    if (fmin(q[j] - a, bb - q[j]) <= 1e-3 * (bb - a)) {
      param_name(F, j, na, sizeof na);
      R->verdict = "at a bound";
      snprintf(b, cap, "%s ended at its %s bound %g %s: the best value may lie beyond it (the "
               "standard errors assume an interior minimum)", na,
               q[j] - a < bb - q[j] ? "lower" : "upper", exp(q[j]), F->fk[j].unit);
      R->reason = b;
      return;
    }
  }
  R->verdict = "converged";
  R->reason = "converged; every free parameter determined by the data";
}

int sl_fit_solve(sl_fit *F, const char *dir, int force, const sl_fit_opts *o,
                 sl_fit_summary *s)
{
  if (!F || !dir || !o) SL_ERROR(SL_ERR_INVALID, "sl_fit_solve: NULL argument");
  gsl_set_error_handler_off();
  F->jobs = o->jobs > 0 ? (o->jobs > 256 ? 256 : o->jobs) : 1;
  F->quiet = o->quiet;
  sl_outdir *od = NULL;
  SL_TRY(sl_outdir_open(&od, dir, force));
  int np = F->np, rc = SL_OK;
  outcome R;
  memset(&R, 0, sizeof R);
  double *q = malloc((size_t)np * sizeof *q), *qs = malloc((size_t)np * sizeof *qs),
         *dq = malloc((size_t)np * sizeof *dq), *uf = malloc((size_t)np * sizeof *uf);
  R.E.cov = malloc((size_t)np * (size_t)np * sizeof(double));
  R.E.corr = malloc((size_t)np * (size_t)np * sizeof(double));
  if (!q || !qs || !dq || !uf || !R.E.cov || !R.E.corr) {
    rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
    goto done;
  }
  for (int i = 0; i < np * np; i++) R.E.cov[i] = R.E.corr[i] = NAN;
  double c0 = cpu_self_children(), w0 = wall_now();
  F->runs = 0;
  sl_fit_start(F, q);
  F->cvalid = F->jvalid = 0;
  F->run_cpu_sum = 0;
  F->run_cpu_n = 0;
  problem P = {F, isnan(F->noise) ? SIG_DEFAULT : F->noise, o, -1, 0.0, qs, dq, uf};
  int conv = 0;
  rc = minimise(&P, q, o->maxiter > 0 ? o->maxiter : F->maxiter > 0 ? F->maxiter : 50, &R.iterations, &conv, &R.stop);
  if (rc == SL_ERR_INTERRUPTED || rc == SL_ERR_NOMEM) goto done;
  R.converged = rc == SL_OK && conv;
  char runerr[1024] = "";
  if (rc < 0) {
    snprintf(runerr, sizeof runerr, "a forward run failed: %s", sl_error_message());
    R.stop = runerr;
    rc = SL_OK;
    memcpy(q, F->cq, (size_t)np * sizeof *q); /* the last iterate that ran */
  }
  if (rc == SL_OK && !(F->jvalid && !memcmp(F->jq_q, q, (size_t)np * sizeof *q))) {
    if (jacobian_q(F, q, 0, FD_STEP, F->jq) == SL_OK) {
      memcpy(F->jq_q, q, (size_t)np * sizeof *q);
      F->jvalid = 1;
    }
  }
  if ((rc = eval_cached(F, q)) < 0 && R.converged) goto done;
  rc = SL_OK;
  R.rss = rss_of(F);
  R.dof = F->npt - np;
  R.s2 = R.rss / (double)R.dof;
  R.noise = isnan(F->noise) ? sqrt(R.s2) : F->noise;
  R.chi2 = R.rss / (R.noise * R.noise);
  if (F->jvalid && (rc = covariance(F, F->jq, R.s2, &R.E)) < 0) goto done;
  judge(F, q, &R);
  if (R.converged && o->profile && (rc = write_profile(F, dir, q, &R, o)) < 0) goto done;
  if (R.converged && (rc = write_best(F, dir, q)) < 0) goto done;
  if ((rc = eval_cached(F, q)) < 0 && R.converged) goto done;
  rc = SL_OK;
  R.cpu_s = cpu_self_children() - c0;
  F->run_cpu_s = F->run_cpu_n ? F->run_cpu_sum / (double)F->run_cpu_n : NAN;
  R.wall_s = wall_now() - w0;
  if ((rc = write_csv(F, dir)) < 0 || (rc = write_json(F, dir, q, &R)) < 0) goto done;
  if (!o->quiet) {
    fprintf(stderr, "fit: %s: %s\n", R.verdict, R.reason);
    for (int j = 0; j < F->nfree; j++)
      fprintf(stderr, "fit: %s.%s = %.6g +- %.3g %s\n", F->fk[j].section, F->fk[j].key,
              exp(q[j]), exp(q[j]) * sqrt(R.E.cov[j * np + j]), F->fk[j].unit);
    fprintf(stderr, "fit: chi2 %.6g for %ld degrees of freedom (noise %.3g nm, %s); %ld "
            "iterations, %ld runs, %.3g s CPU = %.3g runs' CPU\n", R.chi2, R.dof, 1e9 * R.noise,
            isnan(F->noise) ? "estimated" : "given", R.iterations, F->runs, R.cpu_s,
            R.cpu_s / F->run_cpu_s);
  }
  if (s) {
    memset(s, 0, sizeof *s);
    s->verdict = R.verdict;
    s->nfree = F->nfree;
    for (int j = 0; j < F->nfree; j++) {
      s->value[j] = exp(q[j]);
      s->log_stderr[j] = sqrt(R.E.cov[j * np + j]);
      s->stderr_[j] = s->value[j] * s->log_stderr[j];
    }
    s->chi2 = R.chi2;
    s->rms_m = sqrt(R.rss / (double)F->npt);
    s->dof = R.dof;
    s->iterations = R.iterations;
    s->runs = F->runs;
    s->cpu_s = R.cpu_s;
    s->run_cpu_s = F->run_cpu_s;
  }
  if (!R.converged)
    rc = sl_error_set(SL_ERR_SOLVER, __FILE__, __LINE__, __func__,
                      "the fit did not converge (%s); %s/fit.json holds the last iterate", R.stop,
                      dir);
done:
  sl_outdir_close(&od);
  free(q);
  free(qs);
  free(dq);
  free(uf);
  free(R.E.cov);
  free(R.E.corr);
  return rc;
}
