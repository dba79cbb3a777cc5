/*
 * output.c - the output directory and its four files (see sl_output.h).
 *
 * Every file goes through the same life cycle: created as DIR/NAME.tmp,
 * written, then fflush + fsync + fclose + rename(NAME.tmp, NAME) and an fsync
 * of the directory, so a final name only ever holds a complete file and an
 * older file of that name stays intact until the rename replaces it.
 * profiles.csv and series.csv stay open under their .tmp names between
 * snapshots and are flushed (not fsync'ed: that would cost a disk round trip
 * per output time) after each one.
 *
 * Numbers are printed exactly as printf("%.17g") prints them, but by a faster
 * formatter (sl_output_format_g17): one profile row costs 6 conversions and a
 * 16384-cell snapshot about 10^5, which through snprintf takes ~18 ms.  The
 * fast path scales |v| by an exact power of ten in x87 long double (64-bit
 * significand), which leaves an absolute error below 2^-6 on the 17-digit
 * integer; when the fractional part lies within 1/32 of one half (or the
 * value is zero, subnormal, huge, tiny, NaN or Inf, or long double turns
 * out not to have 64 bits at run time, as under valgrind) it hands over to
 * snprintf, so every digit it prints is the correctly rounded one.
 */
#include "sl_output.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <cJSON.h>

#include "sl_deck.h"
#include "sl_error.h"

#define PATH_CAP 4200
/* The longest %.17g text: "-1.2345678901234567e-308". */
#define NUM_CAP 32

static const char PROFILES_HEADER[] = "t_s,x_m,h_m,delta_m,us_m,p_Pa\n";
static const char SERIES_HEADER[] =
    "t_s,w_m,x_dip_m,h_dip_m,x_bump_m,h_bump_m,delta_max_m,volume_m2\n";

/* ---------------------------------------------------------------- %.17g */

/* 10^0 .. 10^27 are exact in a 64-bit significand (5^27 < 2^64). */
static const long double pow10_ld[28] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,
    1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L,
    1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};

/* a * 10^k with at most two roundings; |k| <= 54. */
static long double scale10(double a, int k)
{
  long double s = (long double)a;
  int m = k < 0 ? -k : k;
  if (k >= 0) {
    if (m > 27) {
      s *= pow10_ld[27];
      m -= 27;
    }
    s *= pow10_ld[m];
  } else {
    if (m > 27) {
      s /= pow10_ld[27];
      m -= 27;
    }
    s /= pow10_ld[m];
  }
  return s;
}

/* Does long double arithmetic really carry a 64-bit significand right now?
 * Checked at run time, on every call: valgrind emulates x87 with 53 bits, and
 * the x87 precision-control word can be lowered by other code. */
static int ld_is_64bit(void)
{
  if (LDBL_MANT_DIG < 64) return 0;
  volatile long double big = 9223372036854775808.0L; /* 2^63 */
  volatile long double sum = big + 1.0L;
  return sum - big == 1.0L;
}

/* %.17g; the fast path only when ld64 (ld_is_64bit() checked by the caller). */
static int format_g17(char *buf, double v, int ld64)
{
  if (!ld64 || !isfinite(v) || v == 0.0 || fabs(v) < DBL_MIN)
    return snprintf(buf, NUM_CAP, "%.17g", v);

  const uint64_t E16 = 10000000000000000ULL, E17 = 100000000000000000ULL;
  double a = fabs(v);
  int e2;
  (void)frexp(a, &e2);
  /* X is the decimal exponent of a rounded to 17 digits: the one for which
   * round(a 10^(16-X)) lies in [10^16, 10^17).  Start from the estimate
   * floor(log10(2^(e2-1))) and correct by one if needed. */
  int X = (int)floor((e2 - 1) * 0.30102999566398120);
  uint64_t D = 0;
  int found = 0;
  for (int iter = 0; iter < 4 && !found; iter++) {
    int k = 16 - X;
    if (k > 54 || k < -54) break;
    long double s = scale10(a, k);
    long double fl = floorl(s), fr = s - fl;
    /* Too close to a rounding tie to be sure of the last digit: the error
     * bound is 10^17 2^-64 < 0.0055 after one rounding, < 0.011 after two,
     * and the margin is about three times that. */
    if (fabsl(fr - 0.5L) < (k > 27 || k < -27 ? 0.03125L : 0.015625L)) break;
    D = (uint64_t)fl + (fr > 0.5L);
    if (D < E16)
      X--;
    else if (D >= E17)
      X++;
    else
      found = 1;
  }
  if (!found) return snprintf(buf, NUM_CAP, "%.17g", v);

  /* Digits two at a time, in 32-bit arithmetic: D = hi 10^8 + lo. */
  static const char pairs[201] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  char d[17];
  uint32_t hi = (uint32_t)(D / 100000000u), lo = (uint32_t)(D % 100000000u);
  for (int i = 15; i >= 9; i -= 2) {
    memcpy(d + i, pairs + 2 * (lo % 100), 2);
    lo /= 100;
  }
  for (int i = 7; i >= 1; i -= 2) {
    memcpy(d + i, pairs + 2 * (hi % 100), 2);
    hi /= 100;
  }
  d[0] = (char)('0' + hi);
  int nd = 17; /* %g drops trailing zeros */
  while (nd > 1 && d[nd - 1] == '0') nd--;

  char *q = buf;
  if (signbit(v)) *q++ = '-';
  if (X >= -4 && X < 17) {
    if (X >= 0) {
      memcpy(q, d, (size_t)X + 1);
      q += X + 1;
      if (nd > X + 1) {
        *q++ = '.';
        memcpy(q, d + X + 1, (size_t)(nd - X - 1));
        q += nd - X - 1;
      }
    } else {
      *q++ = '0';
      *q++ = '.';
      for (int i = 0; i < -X - 1; i++) *q++ = '0';
      memcpy(q, d, (size_t)nd);
      q += nd;
    }
  } else {
    *q++ = d[0];
    if (nd > 1) {
      *q++ = '.';
      memcpy(q, d + 1, (size_t)nd - 1);
      q += nd - 1;
    }
    *q++ = 'e';
    *q++ = X < 0 ? '-' : '+';
    int ax = X < 0 ? -X : X;
    if (ax >= 100) *q++ = (char)('0' + ax / 100);
    *q++ = (char)('0' + (ax / 10) % 10);
    *q++ = (char)('0' + ax % 10);
  }
  *q = '\0';
  return (int)(q - buf);
}

int sl_output_format_g17(char *buf, double v) { return format_g17(buf, v, ld_is_64bit()); }

int sl_output_g17_fast(void) { return ld_is_64bit(); }

/* ---------------------------------------------------------- directories */

int sl_output_prepare_dir(const char *dir, int force)
{
  if (!dir || !*dir) SL_ERROR(SL_ERR_USAGE, "-o: expected an output directory, got an empty name");
  struct stat st;
  if (stat(dir, &st) == 0) {
    if (!S_ISDIR(st.st_mode))
      SL_ERROR(SL_ERR_USAGE, "output path '%s' exists and is not a directory", dir);
    DIR *dp = opendir(dir);
    if (!dp)
      SL_ERROR(SL_ERR_IO, "cannot open output directory '%s': %s", dir,
               strerror(errno));
    int empty = 1;
    struct dirent *e;
    errno = 0;
    while ((e = readdir(dp)) != NULL) {
      if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
        empty = 0;
        break;
      }
    }
    int rerr = errno;
    closedir(dp);
    if (empty && rerr != 0)
      SL_ERROR(SL_ERR_IO, "cannot read output directory '%s': %s", dir,
               strerror(rerr));
    if (!empty && !force)
      SL_ERROR(SL_ERR_EXISTS,
               "output directory '%s' exists and is not empty; use --force to "
               "write into it (files of the same name are replaced)",
               dir);
    return SL_OK;
  }
  if (errno != ENOENT)
    SL_ERROR(SL_ERR_IO, "cannot examine output directory '%s': %s", dir,
             strerror(errno));

  /* mkdir -p: create each missing component in turn. */
  char path[PATH_CAP];
  size_t len = strlen(dir);
  if (len >= sizeof path)
    SL_ERROR(SL_ERR_INVALID, "output directory name too long (%zu characters)", len);
  memcpy(path, dir, len + 1);
  for (size_t i = 1; i <= len; i++) {
    if (path[i] != '/' && path[i] != '\0') continue;
    char saved = path[i];
    path[i] = '\0';
    if (mkdir(path, 0777) != 0) {
      int err = errno;
      if (err != EEXIST || stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
        SL_ERROR(SL_ERR_IO, "cannot create directory '%s': %s", path,
                 err == EEXIST ? "exists and is not a directory" : strerror(err));
    }
    path[i] = saved;
  }
  return SL_OK;
}

/* Make what was renamed into dir durable. */
static int sync_dir(const char *dir)
{
  int fd = open(dir, O_RDONLY);
  if (fd < 0)
    SL_ERROR(SL_ERR_IO, "cannot open directory '%s': %s", dir, strerror(errno));
  if (fsync(fd) != 0 && errno != EINVAL) {
    int err = errno;
    close(fd);
    SL_ERROR(SL_ERR_IO, "cannot fsync directory '%s': %s", dir, strerror(err));
  }
  if (close(fd) != 0)
    SL_ERROR(SL_ERR_IO, "cannot close directory '%s': %s", dir, strerror(errno));
  return SL_OK;
}

/* ------------------------------------------------------ one output file */

typedef struct outfile {
  char tmp[PATH_CAP]; /* DIR/NAME.tmp */
  char fin[PATH_CAP]; /* DIR/NAME */
  FILE *f;            /* open while being written */
  int created;        /* tmp exists on disk and is ours */
  int renamed;        /* tmp has become fin */
  int bad;            /* a write failed: never rename it into place */
} outfile;

static int outfile_open(outfile *o, const char *dir, const char *name)
{
  memset(o, 0, sizeof *o);
  int a = snprintf(o->fin, sizeof o->fin, "%s/%s", dir, name);
  int b = snprintf(o->tmp, sizeof o->tmp, "%s/%s.tmp", dir, name);
  if (a < 0 || b < 0 || (size_t)b >= sizeof o->tmp)
    SL_ERROR(SL_ERR_INVALID, "output path '%s/%s.tmp' too long", dir, name);
  o->f = fopen(o->tmp, "w");
  if (!o->f)
    SL_ERROR(SL_ERR_IO, "cannot create '%s': %s", o->tmp, strerror(errno));
  o->created = 1;
  return SL_OK;
}

static int outfile_write(outfile *o, const char *text, size_t len)
{
  if (fwrite(text, 1, len, o->f) != len) {
    o->bad = 1;
    SL_ERROR(SL_ERR_IO, "cannot write '%s': %s", o->tmp, strerror(errno));
  }
  return SL_OK;
}

static int outfile_flush(outfile *o)
{
  if (fflush(o->f) != 0) {
    o->bad = 1;
    SL_ERROR(SL_ERR_IO, "cannot write '%s': %s", o->tmp, strerror(errno));
  }
  return SL_OK;
}

/* fflush + fsync + fclose + rename into place. */
static int outfile_commit(outfile *o)
{
  if (o->bad)
    SL_ERROR(SL_ERR_IO, "'%s' is incomplete after a write error; not renamed to '%s'",
             o->tmp, o->fin);
  SL_TRY(outfile_flush(o));
  if (fsync(fileno(o->f)) != 0) {
    o->bad = 1;
    SL_ERROR(SL_ERR_IO, "cannot fsync '%s': %s", o->tmp, strerror(errno));
  }
  FILE *f = o->f;
  o->f = NULL;
  if (fclose(f) != 0) {
    o->bad = 1;
    SL_ERROR(SL_ERR_IO, "cannot close '%s': %s", o->tmp, strerror(errno));
  }
  if (rename(o->tmp, o->fin) != 0)
    SL_ERROR(SL_ERR_IO, "cannot rename '%s' to '%s': %s", o->tmp, o->fin,
             strerror(errno));
  o->renamed = 1;
  return SL_OK;
}

/* Close if open and remove the tmp file unless it became the final one. */
static void outfile_discard(outfile *o)
{
  if (o->f) {
    fclose(o->f);
    o->f = NULL;
  }
  if (o->created && !o->renamed) unlink(o->tmp);
  o->created = 0;
}

/* ---------------------------------------------------------------- writer */

struct sl_writer {
  char dir[PATH_CAP];
  outfile prof, series;
  char *buf; /* one formatted snapshot */
  size_t cap;
  int finished;
};

static int write_deck(const char *dir, const sl_params *p)
{
  outfile o;
  int rc = outfile_open(&o, dir, "deck.ini");
  if (rc == SL_OK) rc = sl_deck_write(o.f, p);
  if (rc == SL_OK && ferror(o.f)) {
    o.bad = 1;
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                      "cannot write '%s': %s", o.tmp, strerror(errno));
  }
  if (rc == SL_OK) rc = outfile_commit(&o);
  outfile_discard(&o);
  return rc;
}

int sl_writer_open(sl_writer **w, const char *dir, const sl_params *p)
{
  if (!w || !dir || !p) SL_ERROR(SL_ERR_INVALID, "sl_writer_open: NULL argument");
  *w = NULL;
  size_t len = strlen(dir);
  if (len + 32 >= PATH_CAP)
    SL_ERROR(SL_ERR_INVALID, "output directory name too long (%zu characters)", len);
  sl_writer *q = calloc(1, sizeof *q);
  if (!q) SL_ERROR(SL_ERR_NOMEM, "out of memory for the output writer");
  memcpy(q->dir, dir, len + 1);

  int rc = write_deck(dir, p);
  if (rc == SL_OK) rc = outfile_open(&q->prof, dir, "profiles.csv");
  if (rc == SL_OK) rc = outfile_write(&q->prof, PROFILES_HEADER, sizeof PROFILES_HEADER - 1);
  if (rc == SL_OK) rc = outfile_flush(&q->prof);
  if (rc == SL_OK) rc = outfile_open(&q->series, dir, "series.csv");
  if (rc == SL_OK) rc = outfile_write(&q->series, SERIES_HEADER, sizeof SERIES_HEADER - 1);
  if (rc == SL_OK) rc = outfile_flush(&q->series);
  if (rc == SL_OK) rc = sync_dir(dir);
  if (rc != SL_OK) {
    sl_writer_destroy(&q);
    return rc;
  }
  *w = q;
  return SL_OK;
}

/* Append text for each of the k numbers, comma separated, then '\n'. */
static char *put_row(char *q, const double *v, int k, int ld64)
{
  for (int j = 0; j < k; j++) {
    q += format_g17(q, v[j], ld64);
    *q++ = j + 1 < k ? ',' : '\n';
  }
  return q;
}

/* A series.csv row: an undefined observable (NaN, e.g. w when h has no
 * crossing of h1 + 0.4 h2 or h1 + 0.6 h2) is an empty field, which CSV
 * readers take as missing, never the text "nan". */
static char *put_series_row(char *q, const double *v, int k, int ld64)
{
  for (int j = 0; j < k; j++) {
    if (isfinite(v[j])) q += format_g17(q, v[j], ld64);
    *q++ = j + 1 < k ? ',' : '\n';
  }
  return q;
}

int sl_writer_snapshot(sl_writer *w, const sl_snapshot *s, const sl_obs *o)
{
  if (!w || !s || !o || s->n < 1 || !s->x || !s->h || !s->delta || !s->us || !s->p)
    SL_ERROR(SL_ERR_INVALID, "sl_writer_snapshot: NULL argument or no cells");
  if (w->finished || !w->prof.f || !w->series.f)
    SL_ERROR(SL_ERR_INVALID, "sl_writer_snapshot: the writer is already finished");

  /* Each row holds at most 6 numbers of NUM_CAP - 1 characters + separators. */
  size_t need = (size_t)s->n * (6 * NUM_CAP) + 1;
  if (need > w->cap) {
    char *nb = realloc(w->buf, need);
    if (!nb) SL_ERROR(SL_ERR_NOMEM, "out of memory for a %ld-cell snapshot", s->n);
    w->buf = nb;
    w->cap = need;
  }
  const int ld64 = ld_is_64bit(); /* once per snapshot, not per number */
  char tb[NUM_CAP];
  size_t tl = (size_t)format_g17(tb, s->t, ld64);
  char *q = w->buf;
  for (long i = 0; i < s->n; i++) {
    memcpy(q, tb, tl);
    q += tl;
    *q++ = ',';
    double v[5] = {s->x[i], s->h[i], s->delta[i], s->us[i], s->p[i]};
    q = put_row(q, v, 5, ld64);
  }
  SL_TRY(outfile_write(&w->prof, w->buf, (size_t)(q - w->buf)));
  SL_TRY(outfile_flush(&w->prof));

  double r[8] = {o->t, o->w, o->x_dip, o->h_dip, o->x_bump, o->h_bump,
                 o->delta_max, o->volume};
  char line[8 * NUM_CAP + 1];
  char *e = put_series_row(line, r, 8, ld64);
  SL_TRY(outfile_write(&w->series, line, (size_t)(e - line)));
  SL_TRY(outfile_flush(&w->series));
  return SL_OK;
}

/* ----------------------------------------------------------- summary.json */

/* A number as JSON text.  JSON has no NaN or Inf: those become null.  The
 * text is our own %.17g, put in as a raw item, because cJSON's printer only
 * falls back from %1.15g to %1.17g when a tolerant comparison fails, which
 * does not round-trip every double. */
static cJSON *json_num(double v)
{
  if (!isfinite(v)) return cJSON_CreateNull();
  char text[NUM_CAP];
  sl_output_format_g17(text, v);
  return cJSON_CreateRaw(text);
}

static int add_num(cJSON *obj, const char *name, double v)
{
  cJSON *item = json_num(v);
  if (!item || !cJSON_AddItemToObject(obj, name, item)) {
    cJSON_Delete(item);
    return -1;
  }
  return 0;
}

static int add_str(cJSON *obj, const char *name, const char *s)
{
  cJSON *item = s ? cJSON_CreateString(s) : cJSON_CreateNull();
  if (!item || !cJSON_AddItemToObject(obj, name, item)) {
    cJSON_Delete(item);
    return -1;
  }
  return 0;
}

static const char *substrate_name(sl_substrate s)
{
  return s == SL_SUBSTRATE_RIGID ? "rigid" : "elastic";
}
static const char *mobility_name(sl_mobility m)
{
  return m == SL_MOBILITY_LINEAR ? "linear" : "nonlinear";
}
static const char *drag_name(sl_drag d)
{
  return d == SL_DRAG_LINEAR ? "linear" : d == SL_DRAG_OFF ? "off" : "nonlinear";
}
static const char *liquid_name(sl_liquid l)
{
  return l == SL_LIQUID_STOKES ? "stokes" : "lubrication";
}

/* Build the summary; NULL when cJSON runs out of memory. */
static cJSON *summary_build(const sl_params *p, const sl_run_info *info)
{
  cJSON *root = cJSON_CreateObject();
  if (!root) return NULL;
  int bad = 0;
  const char *status = info->status ? info->status : "failed";
  bad |= add_str(root, "status", status);
  bad |= add_str(root, "message", info->message);
  bad |= add_str(root, "command", info->command);
  bad |= add_str(root, "version", SL_VERSION);
  bad |= add_str(root, "deck", p->deck_path);
  bad |= add_num(root, "t_reached_s", info->t_reached_s);
  if (strcmp(status, "ok") != 0 || info->cvode_flag != 0) {
    bad |= add_num(root, "cvode_flag", info->cvode_flag);
    bad |= add_str(root, "cvode_flag_name", info->cvode_flag_name);
  }
  bad |= add_num(root, "wall_s", info->wall_s);
  bad |= add_num(root, "cpu_s", info->cpu_s);
  bad |= add_num(root, "peak_rss_kB", (double)info->peak_rss_kb);

  cJSON *par = cJSON_AddObjectToObject(root, "parameters");
  if (!par) bad = 1;
  else {
    bad |= add_num(par, "h1_m", p->h1);
    bad |= add_num(par, "h2_m", p->h2);
    bad |= add_num(par, "h0_m", sl_params_h0(p));
    bad |= add_num(par, "gamma_N_per_m", p->gamma);
    bad |= add_num(par, "eta_Pa_s", p->eta);
    bad |= add_str(par, "substrate", substrate_name(p->substrate));
    bad |= add_num(par, "mu_Pa", p->mu);
    bad |= add_num(par, "s0_m", p->s0);
    bad |= add_str(par, "mobility", mobility_name(p->mobility));
    bad |= add_str(par, "drag", drag_name(p->drag));
    bad |= add_str(par, "liquid", liquid_name(p->liquid));
    bad |= add_str(par, "wall_shear", p->wall_shear == SL_WALL_SHEAR_NONLINEAR ? "nonlinear"
                                      : p->wall_shear == SL_WALL_SHEAR_LINEAR  ? "linear"
                                                                               : "off");
    bad |= add_num(par, "rtol", p->rtol);
    bad |= add_num(par, "atol_m", p->atol);
    bad |= add_num(par, "maxl", p->maxl);
    bad |= add_num(par, "epslin", p->epslin);
    bad |= add_num(par, "prec_band", p->prec_band);
    bad |= add_num(par, "max_steps", (double)p->max_steps);
    bad |= add_num(par, "inner_tol", p->inner_tol);
  }

  cJSON *grid = cJSON_AddObjectToObject(root, "grid");
  if (!grid) bad = 1;
  else {
    bad |= add_num(grid, "cells", (double)p->cells);
    bad |= add_num(grid, "xmin_m", p->xmin);
    bad |= add_num(grid, "xmax_m", p->xmax);
    bad |= add_num(grid, "dx_m", p->cells > 0 ? (p->xmax - p->xmin) / (double)p->cells : NAN);
  }

  cJSON *times = cJSON_AddArrayToObject(root, "output_times_s");
  if (!times) bad = 1;
  size_t nt = p->n_outputs < SL_MAX_OUTPUTS ? p->n_outputs : SL_MAX_OUTPUTS;
  for (size_t i = 0; times && i < nt; i++) {
    cJSON *item = json_num(p->t_out[i]);
    if (!item || !cJSON_AddItemToArray(times, item)) {
      cJSON_Delete(item);
      bad = 1;
    }
  }

  if (info->has_stats) {
    const sl_solver_stats *s = &info->stats;
    cJSON *sol = cJSON_AddObjectToObject(root, "solver");
    if (!sol) bad = 1;
    else {
      bad |= add_num(sol, "steps", (double)s->steps);
      bad |= add_num(sol, "rhs_evals", (double)s->rhs_evals);
      bad |= add_num(sol, "newton_iters", (double)s->newton_iters);
      bad |= add_num(sol, "krylov_iters", (double)s->krylov_iters);
      bad |= add_num(sol, "prec_setups", (double)s->prec_setups);
      bad |= add_num(sol, "prec_solves", (double)s->prec_solves);
      bad |= add_num(sol, "err_test_fails", (double)s->err_test_fails);
      bad |= add_num(sol, "newton_conv_fails", (double)s->newton_conv_fails);
      bad |= add_num(sol, "krylov_conv_fails", (double)s->krylov_conv_fails);
      bad |= add_num(sol, "jtimes_evals", (double)s->jtimes_evals);
      bad |= add_num(sol, "rhs_evals_jtimes", (double)s->rhs_evals_jtimes);
      bad |= add_num(sol, "jac_evals", (double)s->jac_evals);
      bad |= add_num(sol, "inner_iters", (double)s->inner_iters);
      bad |= add_num(sol, "rhs_recoverable", (double)s->rhs_recoverable);
      bad |= add_num(sol, "last_order", s->last_order);
      bad |= add_num(sol, "first_step_s", s->first_step_s);
      bad |= add_num(sol, "last_step_s", s->last_step_s);
      bad |= add_num(sol, "krylov_per_newton",
                     s->newton_iters > 0 ? (double)s->krylov_iters / (double)s->newton_iters
                                         : NAN);
    }
  }
  if (bad) {
    cJSON_Delete(root);
    return NULL;
  }
  return root;
}

static int write_summary(const char *dir, const sl_params *p, const sl_run_info *info)
{
  cJSON *root = summary_build(p, info);
  if (!root) SL_ERROR(SL_ERR_LIB, "cJSON could not build summary.json (out of memory)");
  char *text = cJSON_Print(root);
  cJSON_Delete(root);
  if (!text) SL_ERROR(SL_ERR_LIB, "cJSON could not print summary.json (out of memory)");
  outfile o;
  int rc = outfile_open(&o, dir, "summary.json");
  if (rc == SL_OK) rc = outfile_write(&o, text, strlen(text));
  if (rc == SL_OK) rc = outfile_write(&o, "\n", 1);
  if (rc == SL_OK) rc = outfile_commit(&o);
  outfile_discard(&o);
  cJSON_free(text);
  return rc;
}

int sl_writer_finish(sl_writer *w, const sl_params *p, const sl_run_info *info)
{
  if (!w || !p || !info) SL_ERROR(SL_ERR_INVALID, "sl_writer_finish: NULL argument");
  if (w->finished) SL_ERROR(SL_ERR_INVALID, "sl_writer_finish called twice");
  w->finished = 1; /* no more snapshots, whatever happens below */
  SL_TRY(outfile_commit(&w->prof));
  SL_TRY(outfile_commit(&w->series));
  SL_TRY(write_summary(w->dir, p, info));
  return sync_dir(w->dir);
}

void sl_writer_destroy(sl_writer **w)
{
  if (!w || !*w) return;
  sl_writer *q = *w;
  outfile_discard(&q->prof);
  outfile_discard(&q->series);
  free(q->buf);
  free(q);
  *w = NULL;
}
