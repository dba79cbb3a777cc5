/*
 * deck.c - the input deck: INI text (inih) -> validated sl_params in SI units.
 *
 * One static table (keys[] below) drives parsing, validation, --help and the
 * echo of the effective deck.  Loading goes in four steps:
 *
 *   1. read the whole file and check that it is text: no NUL byte, valid
 *      UTF-8, no line longer than SL_DECK_MAX_LINE (inih would silently split
 *      it), not empty.  '#' starts a comment anywhere on a line (Debian's inih
 *      only strips inline ';' comments, so we strip '#' ourselves: no value
 *      ever contains '#').
 *   2. feed the cleaned lines to inih (ini_parse_stream with our own reader,
 *      which also counts lines: inih is built without INI_HANDLER_LINENO),
 *      collecting (section, key, value, line) in file order.  An indented line
 *      without '=' continues the value of the key above it (inih's multi-line
 *      values), so long output lists can be split over several lines.
 *   3. convert each entry: numbers with strtod and an end-pointer check,
 *      units with UDUNITS-2 (dimension checked, converted to SI), ranges.
 *   4. checks that involve several keys (mu/E, rigid, domain, time forms,
 *      [initial]: the keys of each shape, x_step inside the domain) and
 *      required sections and keys.  Keys are named by section and key
 *      (K(section, key)): a key never stands for a same-named one elsewhere.
 *   5. physical scales: combinations of valid values that overflow the
 *      solvers' doubles or leave the model (physical_checks).
 *
 * Errors are collected with their line, and the one with the smallest line
 * is reported (whole-file problems, which have no line, come last), so the
 * user sees the first problem in file order.  Nothing is printed: the message
 * goes to sl_error_message().
 */
#include "sl_deck.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <ini.h>
#include <udunits2.h>

#include "sl_error.h"
#include "sl_text.h"

/* inih needs room for '\r', '\n' and '\0' in its INI_MAX_LINE buffer. */
#define MAX_LINE (INI_MAX_LINE - 3)
#define MAX_FILE (1L << 20)
#define NO_LINE INT_MAX /* a whole-file problem */

/* ---------------------------------------------------------------- the table */

typedef enum {
  K_LENGTH,    /* m */
  K_TENSION,   /* N/m */
  K_VISCOSITY, /* Pa s */
  K_PRESSURE,  /* Pa */
  K_TIME,      /* s */
  K_TIMES,     /* comma-separated list of times */
  K_REAL,      /* dimensionless real */
  K_INT,       /* integer, no unit */
  K_CHOICE,    /* one word of a list */
  K_PATH       /* a file or directory, relative to the deck's directory or absolute */
} kind;

typedef enum {
  REQ_NO,      /* has a default */
  REQ_YES,     /* must be given */
  REQ_ELASTIC, /* must be given when type = elastic (mu/E: one of the two) */
  REQ_TIME,    /* outputs, or first + last + count */
  REQ_SHAPE    /* [initial]: required by one shape, not allowed with the others */
} req;

typedef enum { ST_NONE, ST_DOUBLE, ST_INT, ST_LONG, ST_PATH } store;

typedef struct {
  const char *section, *key;
  kind kind;
  const char *unit;     /* SI unit written by sl_deck_write, "" if none */
  req req;
  double def;           /* SI default (or choice index) when req == REQ_NO */
  const char *def_text; /* default as a person writes it */
  double lo, hi;        /* allowed range (NAN lo: none) */
  int lo_open, hi_open; /* 1: bound excluded */
  const char *choices;  /* K_CHOICE: "a|b|c", first is index 0 */
  store store;
  size_t off;           /* offsetof(sl_params, field) when store != ST_NONE */
  const char *help;
} key_def;

#define OFF(f) offsetof(sl_params, f)
#define INF INFINITY

static const key_def keys[] = {
  {"film", "h1", K_LENGTH, "m", REQ_YES, 0, "required", 0, INF, 1, 1, NULL,
   ST_DOUBLE, OFF(h1), "liquid thickness on the thin side (x < 0)"},
  {"film", "h2", K_LENGTH, "m", REQ_YES, 0, "required", 0, INF, 1, 1, NULL,
   ST_DOUBLE, OFF(h2), "step height; the thick side is h1 + h2"},
  {"film", "gamma", K_TENSION, "N/m", REQ_YES, 0, "required", 0, INF, 1, 1,
   NULL, ST_DOUBLE, OFF(gamma), "liquid-air surface tension"},
  {"film", "eta", K_VISCOSITY, "Pa s", REQ_YES, 0, "required", 0, INF, 1, 1,
   NULL, ST_DOUBLE, OFF(eta), "liquid viscosity"},

  {"substrate", "type", K_CHOICE, "", REQ_NO, 0, "elastic", NAN, NAN, 0, 0,
   "elastic|rigid", ST_NONE, 0, "elastic layer bonded to a rigid base, or rigid"},
  {"substrate", "mu", K_PRESSURE, "Pa", REQ_ELASTIC, 0,
   "required if elastic (or E)", 0, INF, 1, 1, NULL, ST_DOUBLE, OFF(mu),
   "shear modulus of the layer; give mu or E, never both"},
  {"substrate", "E", K_PRESSURE, "Pa", REQ_ELASTIC, 0,
   "required if elastic (or mu)", 0, INF, 1, 1, NULL, ST_NONE, 0,
   "Young's modulus of the incompressible layer, mu = E/3"},
  {"substrate", "s0", K_LENGTH, "m", REQ_ELASTIC, 0, "required if elastic", 0,
   INF, 1, 1, NULL, ST_DOUBLE, OFF(s0), "elastic layer thickness"},

  {"model", "mobility", K_CHOICE, "", REQ_NO, 0, "nonlinear", NAN, NAN, 0, 0,
   "nonlinear|linear", ST_NONE, 0, "nonlinear: (h0+Delta)^3 | linear: h0^3"},
  {"model", "drag", K_CHOICE, "", REQ_NO, 0, "nonlinear", NAN, NAN, 0, 0,
   "nonlinear|linear|off", ST_NONE, 0,
   "substrate drag: (h0+Delta) du_s/dt | h0 du_s/dt | off"},
  {"model", "liquid", K_CHOICE, "", REQ_NO, 0, "lubrication", NAN, NAN, 0, 0,
   "lubrication|stokes", ST_NONE, 0, "liquid model"},
  {"model", "wall_shear", K_CHOICE, "", REQ_NO, 0, "off", NAN, NAN, 0, 0,
   "off|linear|nonlinear", ST_NONE, 0,
   "liquid's shear on the solid: none | -h0 dp/dx | -(h0+Delta) dp/dx"},

  {"initial", "shape", K_CHOICE, "", REQ_NO, 0, "step", NAN, NAN, 0, 0,
   "step|smooth_step|profile|restart", ST_NONE, 0,
   "the liquid at t = 0: sharp step | tanh step | CSV profile (file) | a result (from)"},
  {"initial", "x_step", K_LENGTH, "m", REQ_NO, 0, "0 um", NAN, NAN, 0, 0, NULL,
   ST_DOUBLE, OFF(x_step),
   "step position, xmin < x_step < xmax (step, smooth_step; restart: observables)"},
  {"initial", "width", K_LENGTH, "m", REQ_SHAPE, 0, "required if smooth_step", 0, INF, 1, 1,
   NULL, ST_DOUBLE, OFF(width),
   "smooth_step: thickness h1 + (h2/2)(1 + tanh((x - x_step)/width))"},
  {"initial", "file", K_PATH, "", REQ_SHAPE, 0, "required if profile", NAN, NAN, 0, 0, NULL,
   ST_PATH, OFF(initial_file),
   "profile: CSV 'x [unit],h [unit]' or 'x [unit],thickness [unit]' (README)"},
  {"initial", "from", K_PATH, "", REQ_SHAPE, 0, "required if restart", NAN, NAN, 0, 0, NULL,
   ST_PATH, OFF(from_dir), "restart: a result directory of `softlevel run`"},
  {"initial", "from_time", K_TIME, "s", REQ_SHAPE, 0, "restart: its last complete time", 0,
   INF, 0, 1, NULL, ST_DOUBLE, OFF(from_time),
   "restart: one of the result's output times to continue from"},

  {"grid", "xmin", K_LENGTH, "m", REQ_NO, -20e-6, "-20 um", NAN, NAN, 0, 0,
   NULL, ST_DOUBLE, OFF(xmin),
   "left end of the domain, < xmax (and < x_step)"},
  {"grid", "xmax", K_LENGTH, "m", REQ_NO, 20e-6, "20 um", NAN, NAN, 0, 0, NULL,
   ST_DOUBLE, OFF(xmax), "right end of the domain (> x_step)"},
  {"grid", "cells", K_INT, "", REQ_NO, 2048, "2048", 16, 1048576, 0, 0, NULL,
   ST_LONG, OFF(cells), "number of finite-volume cells"},

  {"time", "outputs", K_TIMES, "s", REQ_TIME, 0, "required (or first/last/count)",
   0, INF, 1, 1, NULL, ST_NONE, 0,
   "output times, comma-separated, each with its unit, > 0, increasing"},
  {"time", "first", K_TIME, "s", REQ_TIME, 0, "instead of outputs", 0, INF, 1, 1, NULL,
   ST_NONE, 0, "first output time of a log-spaced series"},
  {"time", "last", K_TIME, "s", REQ_TIME, 0, "instead of outputs", 0, INF, 1, 1, NULL,
   ST_NONE, 0, "last output time of a log-spaced series (> first)"},
  {"time", "count", K_INT, "", REQ_TIME, 0, "instead of outputs", 2, SL_MAX_OUTPUTS, 0,
   0, NULL, ST_NONE, 0, "number of log-spaced outputs, both ends included"},
  {"time", "series_first", K_TIME, "s", REQ_NO, NAN, "none", 0, INF, 1, 1, NULL, ST_DOUBLE,
   OFF(series_first), "first of the log-spaced series.csv-only times (with series_last/count)"},
  {"time", "series_last", K_TIME, "s", REQ_NO, NAN, "none", 0, INF, 1, 1, NULL, ST_DOUBLE,
   OFF(series_last), "last series.csv-only time (> series_first, <= the last output)"},
  {"time", "series_count", K_INT, "", REQ_NO, 0, "0 (none)", 2, 1000000, 0, 0, NULL, ST_LONG,
   OFF(series_count), "log-spaced times, both ends included, of series.csv rows without profiles"},

  {"solver", "rtol", K_REAL, "", REQ_NO, 1e-6, "1e-6", 1e-12, 1e-1, 0, 0, NULL,
   ST_DOUBLE, OFF(rtol), "CVODE relative tolerance"},
  {"solver", "atol", K_LENGTH, "m", REQ_NO, 1e-15, "1e-6 nm", 0, INF, 1, 1,
   NULL, ST_DOUBLE, OFF(atol), "CVODE absolute tolerance on Delta"},
  {"solver", "maxl", K_INT, "", REQ_NO, 10, "10", 1, 100, 0, 0, NULL, ST_INT,
   OFF(maxl), "Krylov subspace size"},
  {"solver", "epslin", K_REAL, "", REQ_NO, 0.01, "0.01", 0, 1, 1, 0, NULL,
   ST_DOUBLE, OFF(epslin), "Krylov tolerance factor (CVodeSetEpsLin)"},
  {"solver", "prec_band", K_INT, "", REQ_NO, 4, "4", 0, 64, 0, 0, NULL, ST_INT,
   OFF(prec_band), "half bandwidth of the elastic part of the preconditioner"},
  {"solver", "max_steps", K_INT, "", REQ_NO, 100000, "100000", 1, INF, 0, 1,
   NULL, ST_LONG, OFF(max_steps), "CVODE steps allowed between two outputs"},
  {"solver", "inner_tol", K_REAL, "", REQ_NO, 1e-12, "1e-12", 1e-15, 1e-3, 0, 0,
   NULL, ST_DOUBLE, OFF(inner_tol),
   "relative tolerance of the drag inner solve"},
  {"solver", "jtimes", K_CHOICE, "", REQ_NO, 0, "approx", NAN, NAN, 0, 0, "approx|dq",
   ST_NONE, 0,
   "Krylov J v: approx = M0^-1 J_f v (4 transforms) | dq = difference quotient"},
};

#define NKEYS (sizeof keys / sizeof keys[0])

static void choice_word(const char *choices, int i, char *buf, size_t n);

static const struct {
  const char *name;
  int required;
} sections[] = {{"film", 1}, {"substrate", 1}, {"model", 0}, {"initial", 0},
                {"grid", 0}, {"time", 1},      {"solver", 0}};

#define NSECTIONS (sizeof sections / sizeof sections[0])

static int key_index(const char *section, const char *key)
{
  for (size_t i = 0; i < NKEYS; i++)
    if (!strcmp(keys[i].section, section) && !strcmp(keys[i].key, key))
      return (int)i;
  return -1;
}

static int section_index(const char *section)
{
  for (size_t i = 0; i < NSECTIONS; i++)
    if (!strcmp(sections[i].name, section)) return (int)i;
  return -1;
}

static const char *kind_noun(kind k)
{
  switch (k) {
  case K_LENGTH: return "a length";
  case K_TENSION: return "a surface tension";
  case K_VISCOSITY: return "a viscosity";
  case K_PRESSURE: return "a modulus (pressure)";
  case K_TIME: return "a time";
  case K_TIMES: return "a time";
  case K_REAL: return "a dimensionless number";
  case K_INT: return "an integer";
  case K_CHOICE: return "one of";
  case K_PATH: return "a path";
  }
  return "a value";
}

static const char *kind_example(kind k)
{
  switch (k) {
  case K_LENGTH: return "120 nm";
  case K_TENSION: return "30 mN/m";
  case K_VISCOSITY: return "2.5e6 Pa s";
  case K_PRESSURE: return "25 kPa";
  case K_TIME: return "10 s";
  case K_TIMES: return "1 s, 10 min, 1 h";
  default: return "";
  }
}

/* "> 0", "in [1e-12, 0.1]", ">= 1", "" (no range). */
static void range_text(const key_def *d, char *buf, size_t n)
{
  int has_lo = !isnan(d->lo) && !isinf(d->lo);
  int has_hi = !isnan(d->hi) && !isinf(d->hi);
  if (has_lo && has_hi)
    snprintf(buf, n, "in %c%.12g, %.12g%c", d->lo_open ? '(' : '[', d->lo, d->hi,
             d->hi_open ? ')' : ']');
  else if (has_lo)
    snprintf(buf, n, "%s %.12g", d->lo_open ? ">" : ">=", d->lo);
  else if (has_hi)
    snprintf(buf, n, "%s %.12g", d->hi_open ? "<" : "<=", d->hi);
  else
    buf[0] = '\0';
}

static int in_range(const key_def *d, double v)
{
  if (!isnan(d->lo) && (d->lo_open ? !(v > d->lo) : !(v >= d->lo))) return 0;
  if (!isnan(d->hi) && (d->hi_open ? !(v < d->hi) : !(v <= d->hi))) return 0;
  return 1;
}

/* ------------------------------------------------------------ load context */

typedef struct {
  char *section, *key, *value;
  int line;
} entry;

typedef struct {
  char *name;
  int line;
} header;

typedef struct {
  const char *path;
  /* the cleaned text, one line after another, and the reader's position */
  char **lines;
  int nlines, next;
  char *cont; /* cont[i]: line i+1 continues the value above */
  entry *ent;
  int nent, cap;
  header *hdr;
  int nhdr;
  int nomem;
  /* the first error in file order */
  int err_line;
  char msg[2048];
  /* per key: where it was seen (0: not given) and its converted value */
  int seen[NKEYS];
  const char *given[NKEYS]; /* the value text, for messages */
  char *pathv[NKEYS];       /* K_PATH: the path resolved against the deck's directory */
  double val[NKEYS];
  long ival[NKEYS];
  int choice[NKEYS];
  double times[SL_MAX_OUTPUTS];
  size_t ntimes;
  ut_system *units;
  /* --set overrides (add_sets): sets[i] is entered at the pseudo line
   * nlines + 1 + i, past the file's last line, so it is checked after the
   * file's entries and fail() names it instead of a file line */
  const char *const *sets;
  int nsets;
} ctx;

/* Remember an error at line (NO_LINE for the whole file) unless one at an
 * earlier line is already known.  The message gets "FILE:LINE: " in front. */
__attribute__((format(printf, 3, 4))) static void fail(ctx *c, int line,
                                                       const char *fmt, ...)
{
  if (line >= c->err_line && c->err_line != 0) return;
  char body[1536];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(body, sizeof body, fmt, ap);
  va_end(ap);
  if (line == NO_LINE)
    snprintf(c->msg, sizeof c->msg, "%s: %s", c->path, body);
  else if (c->nsets && line > c->nlines)
    snprintf(c->msg, sizeof c->msg, "--set %s: %s", c->sets[line - c->nlines - 1], body);
  else
    snprintf(c->msg, sizeof c->msg, "%s:%d: %s", c->path, line, body);
  c->err_line = line;
}

static char *dup_str(ctx *c, const char *s)
{
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (!d) c->nomem = 1;
  else memcpy(d, s, n);
  return d;
}

static void ctx_free(ctx *c)
{
  for (int i = 0; i < c->nlines; i++) free(c->lines[i]);
  free(c->lines);
  free(c->cont);
  for (int i = 0; i < c->nent; i++) {
    free(c->ent[i].section);
    free(c->ent[i].key);
    free(c->ent[i].value);
  }
  free(c->ent);
  for (int i = 0; i < c->nhdr; i++) free(c->hdr[i].name);
  free(c->hdr);
  for (size_t k = 0; k < NKEYS; k++) free(c->pathv[k]);
  /* c->units is the process-wide system (units_system()): not freed here */
}

/* ------------------------------------------------ step 1: text and lines */

/* The section and key a raw line is about, for messages ("[time] outputs: "),
 * or "" when the line has no '=' before any comment (an over-long comment
 * line has no key: "# a = b" or "; a = b" must not name one). */
static void line_topic(const char *raw, size_t len, const char *section,
                       char *buf, size_t n)
{
  const char *hash = memchr(raw, '#', len);
  if (hash) len = (size_t)(hash - raw);
  const char *eq = memchr(raw, '=', len);
  buf[0] = '\0';
  if (!eq) return;
  const char *a = raw, *b = eq;
  while (a < b && isspace((unsigned char)*a)) a++;
  if (a < b && *a == ';') return;
  while (b > a && isspace((unsigned char)b[-1])) b--;
  int klen = (int)(b - a) > 64 ? 64 : (int)(b - a);
  snprintf(buf, n, "[%s] %.*s: ", section, klen, a);
}

static int read_file(ctx *c, char **text, size_t *len)
{
  FILE *f = fopen(c->path, "rb");
  if (!f) {
    fail(c, NO_LINE, "cannot open the deck: %s", strerror(errno));
    return -1;
  }
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  if (!buf) {
    fclose(f);
    c->nomem = 1;
    return -1;
  }
  for (;;) {
    if (n == cap) {
      if ((long)cap > MAX_FILE) break;
      char *b2 = realloc(buf, cap * 2);
      if (!b2) {
        free(buf);
        fclose(f);
        c->nomem = 1;
        return -1;
      }
      buf = b2;
      cap *= 2;
    }
    size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (got == 0) break;
  }
  int bad = ferror(f);
  fclose(f);
  if (bad) {
    free(buf);
    fail(c, NO_LINE, "cannot read the deck");
    return -1;
  }
  if ((long)n > MAX_FILE) {
    free(buf);
    fail(c, NO_LINE, "expected a deck of at most %ld bytes, got a larger file",
         MAX_FILE);
    return -1;
  }
  *text = buf;
  *len = n;
  return 0;
}

/* Split the text into cleaned lines: comments after '#' removed, trailing
 * blanks removed, indented key lines and section lines un-indented (so that
 * inih's multi-line rule applies only to real continuation lines). */
static int check_text(ctx *c, const char *text, size_t len)
{
  int lineno = 1, col = 1;
  for (size_t i = 0; i < len;) {
    if (text[i] == '\0') {
      fail(c, lineno,
           "expected a text deck, got a binary file (NUL byte in column %d)",
           col);
      return -1;
    }
    int l = sl_text_utf8_len((const unsigned char *)text + i, len - i);
    if (!l) {
      fail(c, lineno,
           "expected a UTF-8 text deck, got a binary file (invalid byte 0x%02X "
           "in column %d)",
           (unsigned)(unsigned char)text[i], col);
      return -1;
    }
    if (text[i] == '\n') lineno++, col = 0;
    i += (size_t)l;
    col++;
  }
  return 0;
}

static int split_lines(ctx *c, const char *text, size_t len)
{
  size_t pos = 0;
  /* A UTF-8 byte order mark is allowed, as inih allows it. */
  if (len >= 3 && !memcmp(text, "\xEF\xBB\xBF", 3)) pos = 3;
  int cap = 64, lineno = 0, content = 0;
  char section[64] = "";
  c->lines = malloc((size_t)cap * sizeof *c->lines);
  c->cont = malloc((size_t)cap);
  if (!c->lines || !c->cont) return c->nomem = 1, -1;
  while (pos < len) {
    const char *raw = text + pos;
    const char *nl = memchr(raw, '\n', len - pos);
    size_t rlen = nl ? (size_t)(nl - raw) : len - pos;
    pos += rlen + (nl ? 1 : 0);
    lineno++;
    size_t clen = rlen;
    if (clen && raw[clen - 1] == '\r') clen--;
    char *line = malloc(MAX_LINE + 2);
    if (!line) return c->nomem = 1, -1;
    if (c->nlines == cap) {
      cap *= 2;
      char **l2 = realloc(c->lines, (size_t)cap * sizeof *l2);
      if (l2) c->lines = l2;
      char *c2 = realloc(c->cont, (size_t)cap);
      if (c2) c->cont = c2;
      if (!l2 || !c2) {
        free(line);
        return c->nomem = 1, -1;
      }
    }
    c->lines[c->nlines] = line;
    c->cont[c->nlines] = 0;
    c->nlines++;
    line[0] = '\0';
    if (clen > MAX_LINE) {
      char topic[96];
      line_topic(raw, clen, section, topic, sizeof topic);
      fail(c, lineno,
           "%sexpected a line of at most %d bytes, got %zu bytes "
           "(split a long value over indented continuation lines)",
           topic, MAX_LINE, clen);
      continue; /* parse the rest; the first error in file order wins */
    }
    memcpy(line, raw, clen);
    line[clen] = '\0';
    char *hash = strchr(line, '#');
    if (hash) *hash = '\0';
    size_t e = strlen(line);
    while (e && isspace((unsigned char)line[e - 1])) line[--e] = '\0';
    size_t s = 0;
    while (isspace((unsigned char)line[s])) s++;
    if (!line[s]) continue;
    if (line[s] == ';') continue; /* inih's own comment character */
    content = 1;
    if (line[s] == '[' || strchr(line + s, '=') || strchr(line + s, ':')) {
      memmove(line, line + s, e - s + 1);
      if (line[0] == '[') {
        const char *close = strchr(line, ']');
        size_t nlen = close ? (size_t)(close - line - 1) : strlen(line) - 1;
        if (nlen >= sizeof section) nlen = sizeof section - 1;
        memcpy(section, line + 1, nlen);
        section[nlen] = '\0';
        header *h2 = realloc(c->hdr, (size_t)(c->nhdr + 1) * sizeof *h2);
        if (!h2) return c->nomem = 1, -1;
        c->hdr = h2;
        c->hdr[c->nhdr].name = dup_str(c, section);
        c->hdr[c->nhdr].line = lineno;
        c->nhdr++;
        if (c->nomem) return -1;
        if (!close)
          fail(c, lineno, "expected a section header '[name]', got '%s'", line);
      }
    } else if (s > 0) {
      c->cont[c->nlines - 1] = 1;
    }
  }
  if (!content) {
    fail(c, NO_LINE,
         "expected a deck with [film], [substrate] and [time] sections, got "
         "an empty file (only blanks and comments)");
    return -1;
  }
  return 0;
}

/* --------------------------------------------------- step 2: inih pass */

static char *reader(char *str, int num, void *stream)
{
  ctx *c = stream;
  if (c->next >= c->nlines) return NULL;
  const char *l = c->lines[c->next++];
  /* lines are at most MAX_LINE characters, which inih's buffer holds */
  snprintf(str, (size_t)num, "%s\n", l);
  return str;
}

/* Append (section, key, value, line) to the entries; 1, or 0 out of memory. */
static int add_entry(ctx *c, const char *section, const char *name,
                     const char *value, int line)
{
  if (c->nent == c->cap) {
    int cap = c->cap ? 2 * c->cap : 32;
    entry *e2 = realloc(c->ent, (size_t)cap * sizeof *e2);
    if (!e2) return c->nomem = 1, 0;
    c->ent = e2;
    c->cap = cap;
  }
  entry *e = &c->ent[c->nent];
  e->section = dup_str(c, section);
  e->key = dup_str(c, name);
  e->value = dup_str(c, value);
  e->line = line;
  c->nent++;
  return c->nomem ? 0 : 1;
}

static int handler(void *user, const char *section, const char *name,
                   const char *value)
{
  ctx *c = user;
  int line = c->next; /* the line inih is working on */
  if (c->cont[line - 1] && c->nent > 0) {
    entry *e = &c->ent[c->nent - 1];
    size_t a = strlen(e->value), b = strlen(value);
    char *v = realloc(e->value, a + b + 2);
    if (!v) return c->nomem = 1, 0;
    v[a] = ' ';
    memcpy(v + a + 1, value, b + 1);
    e->value = v;
    return 1;
  }
  return add_entry(c, section, name, value, line);
}

/* ------------------------------------- step 2b: command-line overrides */

/* Do keys a and b of one section state the same fact?  mu and E are one
 * modulus; outputs and first/last/count are one list of times. */
static int same_fact(const char *a, const char *b)
{
  if (!strcmp(a, b)) return 1;
  int am = !strcmp(a, "mu") || !strcmp(a, "E"), bm = !strcmp(b, "mu") || !strcmp(b, "E");
  if (am && bm) return 1;
  int at = !strcmp(a, "outputs"), bt = !strcmp(b, "outputs");
  int al = !strcmp(a, "first") || !strcmp(a, "last") || !strcmp(a, "count");
  int bl = !strcmp(b, "first") || !strcmp(b, "last") || !strcmp(b, "count");
  return (at && bl) || (al && bt);
}

/* s[0..n) without surrounding blanks into buf; 0, or -1 if it does not fit. */
static int trimmed(const char *s, size_t n, char *buf, size_t len)
{
  while (n && isspace((unsigned char)*s)) s++, n--;
  while (n && isspace((unsigned char)s[n - 1])) n--;
  if (n >= len) return -1;
  memcpy(buf, s, n);
  buf[n] = '\0';
  return 0;
}

/* Enter each "section.key=value" of c->sets as the deck line "key = value" of
 * [section] would be entered (then converted and checked like it), at the
 * pseudo line nlines + 1 + i.  A set replaces the deck's line of its key and
 * of keys stating the same fact (same_fact); substrate.type=rigid also drops
 * the deck's other [substrate] keys, which a rigid substrate does not allow.
 * A set that drops keys other than its own appends one "note: ..." line to
 * note (if not NULL). */
static void add_sets(ctx *c, char *note, size_t note_len)
{
  for (int i = 0; i < c->nsets; i++) {
    int line = c->nlines + 1 + i;
    const char *s = c->sets[i];
    const char *eq = strchr(s, '=');
    const char *dot = eq ? memchr(s, '.', (size_t)(eq - s)) : NULL;
    char sec[64], key[64], val[MAX_LINE + 1];
    if (!dot || trimmed(s, (size_t)(dot - s), sec, sizeof sec) ||
        trimmed(dot + 1, (size_t)(eq - dot - 1), key, sizeof key) || !sec[0] || !key[0]) {
      fail(c, line, "expected section.key=value (e.g. substrate.mu=10 kPa), got '%s'", s);
      return;
    }
    if (trimmed(eq + 1, strlen(eq + 1), val, sizeof val)) {
      fail(c, line, "[%s] %s: expected a value of at most %d bytes, got %zu", sec, key,
           MAX_LINE, strlen(eq + 1));
      return;
    }
    if (section_index(sec) < 0) {
      char known[128] = "";
      for (size_t j = 0; j < NSECTIONS; j++)
        snprintf(known + strlen(known), sizeof known - strlen(known), "%s[%s]",
                 j ? ", " : "", sections[j].name);
      fail(c, line, "[%s]: expected one of the sections %s, got unknown section '[%s]'",
           sec, known, sec);
      return;
    }
    for (int j = 0; j < c->nent; j++)
      if (c->ent[j].line > c->nlines && !strcmp(c->ent[j].section, sec) &&
          !strcmp(c->ent[j].key, key)) {
        fail(c, line, "[%s] %s: expected each key once, got it again (--set %s)", sec, key,
             c->sets[c->ent[j].line - c->nlines - 1]);
        return;
      }
    int rigid = !strcmp(sec, "substrate") && !strcmp(key, "type") && !strcmp(val, "rigid");
    char dropped[256] = "";
    for (int j = 0; j < c->nent;) {
      entry *e = &c->ent[j];
      if (e->line > c->nlines || strcmp(e->section, sec) ||
          !(same_fact(key, e->key) || (rigid && strcmp(e->key, "type")))) {
        j++;
        continue;
      }
      if (strcmp(e->key, key))
        snprintf(dropped + strlen(dropped), sizeof dropped - strlen(dropped), "%s%s (line %d)",
                 dropped[0] ? ", " : "", e->key, e->line);
      free(e->section);
      free(e->key);
      free(e->value);
      memmove(e, e + 1, (size_t)(c->nent - j - 1) * sizeof *e);
      c->nent--;
    }
    if (dropped[0] && note)
      snprintf(note + strlen(note), note_len - strlen(note),
               "note: --set %s: dropped the deck's [%s] %s\n", s, sec, dropped);
    if (!add_entry(c, sec, key, val, line)) return;
  }
}

/* ----------------------------------------------- step 3: value conversion */

static const char *skip_blank(const char *s)
{
  while (isspace((unsigned char)*s)) s++;
  return s;
}

/* Values in the SI unit.  UDUNITS multiplies by the factor, and 1e-9 is not a
 * double, so 120 nm would become 1.2000000000000002e-07 m; dividing by the
 * integer 1e9 instead rounds once and gives the double nearest to 1.2e-7
 * (unit_factor below returns that integer as div). */

/* Why the conversion of a unit to SI is not a pure scale x -> a x (a > 0),
 * into why (empty when it is one).  ut_are_convertible also accepts, for a
 * length, units with an origin ('nm @ 5', 'nm since 2000', 'nm from 100':
 * x -> a x + b) and logarithmic units ('log(re 1 nm)': x -> r 10^x); a deck
 * value must not depend on such a choice of zero or be an exponent.  The
 * test is on the converter itself (cv(0) = 0, cv(2) = 2 cv(1) to rounding,
 * cv(1) > 0), so nothing that is not a scale passes, however UDUNITS-2
 * builds it; the visitor only names the kind of unit for the message. */
typedef struct {
  char *why;
  size_t n;
} scale_why;

static ut_status why_basic(const ut_unit *u, void *a)
{
  (void)u;
  (void)a;
  return UT_SUCCESS;
}

static ut_status why_product(const ut_unit *u, int count, const ut_unit *const *b,
                             const int *pw, void *a)
{
  (void)u, (void)count, (void)b, (void)pw, (void)a;
  return UT_SUCCESS;
}

static ut_status why_galilean(const ut_unit *u, double scale, const ut_unit *under,
                              double offset, void *a)
{
  (void)u, (void)under;
  scale_why *w = a;
  if (offset != 0.0)
    snprintf(w->why, w->n, "an offset unit: its zero is shifted by %.6g of the underlying "
             "unit", offset);
  else if (!(scale > 0.0))
    snprintf(w->why, w->n, "a unit with a negative scale (%.6g)", scale);
  return UT_SUCCESS;
}

static ut_status why_timestamp(const ut_unit *u, const ut_unit *tu, double origin, void *a)
{
  (void)u, (void)tu, (void)origin;
  scale_why *w = a;
  snprintf(w->why, w->n, "a timestamp unit: a date, not a duration");
  return UT_SUCCESS;
}

static ut_status why_log(const ut_unit *u, double base, const ut_unit *ref, void *a)
{
  (void)u, (void)ref;
  scale_why *w = a;
  snprintf(w->why, w->n, "a logarithmic unit (base %.6g): the number would be an exponent",
           base);
  return UT_SUCCESS;
}

/* What makes given not a plain scaled unit (offset, timestamp, logarithm,
 * negative scale), or "" for a plain one. */
static void unit_kind_why(const ut_unit *given, char *why, size_t n)
{
  why[0] = '\0';
  scale_why w = {why, n};
  ut_visitor v = {why_basic, why_product, why_galilean, why_timestamp, why_log};
  ut_accept_visitor(given, &v, &w);
}

static void not_a_scale(const ut_unit *given, cv_converter *cv, char *why, size_t n)
{
  why[0] = '\0';
  double c0 = cv_convert_double(cv, 0.0), c1 = cv_convert_double(cv, 1.0),
         c2 = cv_convert_double(cv, 2.0);
  if (c0 == 0.0 && c1 > 0.0 && isfinite(c1) && isfinite(c2) &&
      fabs(c2 - 2.0 * c1) <= 8.0 * DBL_EPSILON * c2)
    return;
  unit_kind_why(given, why, n);
  if (!why[0])
    snprintf(why, n, "its conversion is not a multiple: 0 -> %.6g, 1 -> %.6g, 2 -> %.6g",
             c0, c1, c2);
}

typedef enum { U_OK, U_UNKNOWN, U_DIMENSION, U_NOT_SCALE, U_NOMEM } unit_status;

/* The scale of the unit text u (trimmed) to the SI unit si: a value x in u is
 * x * mul / div in si, with div an integer when 1/scale is one (convert()),
 * else mul the scale and div 1.  U_DIMENSION and U_NOT_SCALE say why in why
 * (U_DIMENSION: "" unless u is an offset, timestamp or logarithmic unit). */
static unit_status unit_factor(ut_system *sys, const char *u, const char *si_text, double *mul,
                               double *div, char *why, size_t n)
{
  why[0] = '\0';
  ut_unit *given = ut_parse(sys, u, UT_UTF8);
  if (!given) return U_UNKNOWN;
  ut_unit *si = ut_parse(sys, si_text, UT_ASCII);
  if (!si) {
    ut_free(given);
    return U_NOMEM;
  }
  unit_status st = U_OK;
  if (!ut_are_convertible(given, si)) {
    unit_kind_why(given, why, n); /* 's @ 3' is a date: say so */
    st = U_DIMENSION;
  } else {
    cv_converter *cv = ut_get_converter(given, si);
    if (!cv) {
      st = U_NOMEM;
    } else {
      not_a_scale(given, cv, why, n);
      if (why[0]) {
        st = U_NOT_SCALE;
      } else {
        /* the same arithmetic as convert(): x * f for an integer f, x / r
         * when 1/f is the integer r */
        double f = cv_convert_double(cv, 1.0), inv = 1.0 / f, r = nearbyint(inv);
        *mul = f;
        *div = 1.0;
        if (!(f >= 1 && f < 9007199254740992.0 && f == nearbyint(f)) && f < 1 &&
            r < 9007199254740992.0 && fabs(inv - r) <= 1e-12 * r) {
          *mul = 1.0;
          *div = r;
        }
      }
      cv_free(cv);
    }
  }
  ut_free(si);
  ut_free(given);
  return st;
}

/* Read "<number> <unit>" of the given kind into SI.  Returns 0 or fails with
 * a message about item (the text shown as "got '...'"). */
static int parse_quantity(ctx *c, const key_def *d, const char *item, int line,
                          double *out)
{
  const char *s = skip_blank(item);
  char *end;
  errno = 0;
  double x = strtod(s, &end);
  const char *noun = kind_noun(d->kind);
  int dimensional = d->unit[0] != '\0';
  /* strtod also reads C99 hex floats ("0x10" = 16): a deck is decimal. */
  const char *digits = s + (*s == '+' || *s == '-');
  if (end != s && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
    fail(c, line, "[%s] %s: expected a decimal number, got '%s' (hexadecimal)",
         d->section, d->key, item);
    return -1;
  }
  if (end == s) {
    if (dimensional)
      fail(c, line, "[%s] %s: expected %s: a number and a unit (e.g. '%s'), got '%s'",
           d->section, d->key, noun, kind_example(d->kind), item);
    else
      fail(c, line, "[%s] %s: expected %s, got '%s'", d->section, d->key, noun,
           item);
    return -1;
  }
  if (errno == ERANGE && isfinite(x) && fabs(x) < 1.0) {
    fail(c, line, "[%s] %s: expected a number of at least %.3g in magnitude, "
         "got '%s' (it underflows double precision)", d->section, d->key, DBL_MIN,
         item);
    return -1;
  }
  if (!isfinite(x) || errno == ERANGE) {
    fail(c, line, "[%s] %s: expected a finite number, got '%s'", d->section,
         d->key, item);
    return -1;
  }
  const char *u = skip_blank(end);
  if (!dimensional) {
    if (*u) {
      fail(c, line, "[%s] %s: expected %s without a unit, got '%s'", d->section,
           d->key, noun, item);
      return -1;
    }
    *out = x;
    return 0;
  }
  if (!*u) {
    fail(c, line,
         "[%s] %s: expected %s with a unit (e.g. '%s'), got '%s' (no unit)",
         d->section, d->key, noun, kind_example(d->kind), item);
    return -1;
  }
  char ubuf[4 * MAX_LINE];
  if (strlen(u) >= sizeof ubuf) {
    fail(c, line, "[%s] %s: expected a unit of a few characters, got %zu",
         d->section, d->key, strlen(u));
    return -1;
  }
  snprintf(ubuf, sizeof ubuf, "%s", u);
  ut_trim(ubuf, UT_UTF8);
  double mul = 1.0, div = 1.0;
  char why[160];
  switch (unit_factor(c->units, ubuf, d->unit, &mul, &div, why, sizeof why)) {
  case U_NOMEM:
    c->nomem = 1; /* the SI units of the table always parse */
    return -1;
  case U_UNKNOWN:
    fail(c, line, "[%s] %s: expected %s with a unit (e.g. '%s'), got '%s' "
         "(unknown unit '%s')",
         d->section, d->key, noun, kind_example(d->kind), item, ubuf);
    return -1;
  case U_DIMENSION: {
    char note[sizeof ubuf + 200] = "";
    if (why[0]) snprintf(note, sizeof note, " ('%s' is %s)", ubuf, why);
    fail(c, line, "[%s] %s: expected %s (a unit convertible to %s), got '%s'%s",
         d->section, d->key, noun, d->unit, item, note);
    return -1;
  }
  case U_NOT_SCALE:
    fail(c, line, "[%s] %s: expected %s in a unit that is a multiple of %s (e.g. '%s'), "
         "got '%s' ('%s' is %s)",
         d->section, d->key, noun, d->unit, kind_example(d->kind), item, ubuf, why);
    return -1;
  case U_OK: break;
  }
  *out = x * mul / div;
  if (!isfinite(*out)) {
    fail(c, line, "[%s] %s: expected a finite value, got '%s'", d->section, d->key, item);
    return -1;
  }
  if (*out != 0.0 && fabs(*out) < DBL_MIN) {
    /* '1e-300 fm' is 1e-315 m, subnormal: > 0 but zero for the solver */
    fail(c, line, "[%s] %s: expected a value of at least %.3g %s in magnitude, "
         "got '%s' (%.3g %s, below double precision's normal range)",
         d->section, d->key, DBL_MIN, d->unit, item, *out, d->unit);
    return -1;
  }
  return 0;
}

static int check_range(ctx *c, const key_def *d, double v, const char *item,
                       int line)
{
  if (in_range(d, v)) return 0;
  char r[64];
  range_text(d, r, sizeof r);
  fail(c, line, "[%s] %s: expected %s %s, got '%s'", d->section, d->key,
       kind_noun(d->kind), r, item);
  return -1;
}

/* A path value, resolved: absolute as given, else relative to the deck's
 * directory, made absolute with the working directory so that the effective
 * deck (written into the output directory) names the same file when it is
 * loaded again from there.  Nothing is opened here: the module that reads
 * the path reports what it finds (sl_initial). */
#define PATH_CAP sizeof(((sl_params *)0)->initial_file)
static int resolve_path(ctx *c, const key_def *d, const char *v, int line, char **out)
{
  if (!v[0]) {
    fail(c, line, "[%s] %s: expected %s (e.g. 'scan.csv'), got an empty value", d->section,
         d->key, kind_noun(d->kind));
    return -1;
  }
  char cwd[PATH_CAP] = "";
  size_t dl = 0; /* the deck's directory: c->path up to its last '/' */
  const char *slash = strrchr(c->path, '/');
  if (slash) dl = (size_t)(slash - c->path);
  if (v[0] != '/' && c->path[0] != '/' && !getcwd(cwd, sizeof cwd)) {
    fail(c, line, "[%s] %s: expected a path the working directory can resolve, got '%s' "
         "(getcwd: %s)", d->section, d->key, v, strerror(errno));
    return -1;
  }
  char *r = malloc(PATH_CAP);
  if (!r) return c->nomem = 1, -1;
  int n;
  if (v[0] == '/') n = snprintf(r, PATH_CAP, "%s", v);
  else if (c->path[0] == '/') n = snprintf(r, PATH_CAP, "%.*s/%s", (int)dl, c->path, v);
  else if (slash) n = snprintf(r, PATH_CAP, "%s/%.*s/%s", cwd, (int)dl, c->path, v);
  else n = snprintf(r, PATH_CAP, "%s/%s", cwd, v);
  if (n < 0 || (size_t)n >= PATH_CAP) {
    free(r);
    fail(c, line, "[%s] %s: expected a path of at most %zu bytes once resolved against the "
         "deck's directory, got '%s'", d->section, d->key, PATH_CAP - 1, v);
    return -1;
  }
  *out = r;
  return 0;
}

static void convert_entry(ctx *c, int k, const entry *e)
{
  const key_def *d = &keys[k];
  const char *v = e->value;
  switch (d->kind) {
  case K_PATH: {
    char *r = NULL;
    if (resolve_path(c, d, v, e->line, &r)) return;
    c->pathv[k] = r;
    c->seen[k] = e->line;
    return;
  }
  case K_CHOICE: {
    const char *p = d->choices;
    for (int i = 0;; i++) {
      const char *bar = strchr(p, '|');
      size_t n = bar ? (size_t)(bar - p) : strlen(p);
      if (strlen(v) == n && !strncmp(v, p, n)) {
        c->choice[k] = i;
        c->seen[k] = e->line;
        return;
      }
      if (!bar) break;
      p = bar + 1;
    }
    fail(c, e->line, "[%s] %s: expected one of %s, got '%s'", d->section,
         d->key, d->choices, v);
    return;
  }
  case K_INT: {
    const char *s = skip_blank(v);
    char *end;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (end == s || *skip_blank(end) || errno == ERANGE) {
      fail(c, e->line, "[%s] %s: expected an integer, got '%s'", d->section,
           d->key, v);
      return;
    }
    if (check_range(c, d, (double)x, v, e->line)) return;
    c->ival[k] = x;
    c->seen[k] = e->line;
    return;
  }
  case K_TIMES: {
    c->ntimes = 0;
    const char *p = v;
    for (;;) {
      const char *comma = strchr(p, ',');
      size_t n = comma ? (size_t)(comma - p) : strlen(p);
      char item[4 * MAX_LINE];
      if (n >= sizeof item) {
        fail(c, e->line, "[%s] %s: expected times of a few characters, got "
             "an item of %zu characters", d->section, d->key, n);
        return;
      }
      snprintf(item, sizeof item, "%.*s", (int)n, p);
      ut_trim(item, UT_UTF8);
      if (!item[0]) {
        fail(c, e->line,
             "[%s] %s: expected a comma-separated list of times, each with "
             "its unit (e.g. '%s'), got an empty item in '%s'",
             d->section, d->key, kind_example(d->kind), v);
        return;
      }
      double t;
      if (parse_quantity(c, d, item, e->line, &t)) return;
      if (check_range(c, d, t, item, e->line)) return;
      if (c->ntimes == SL_MAX_OUTPUTS) {
        fail(c, e->line, "[%s] %s: expected at most %d output times, got more",
             d->section, d->key, SL_MAX_OUTPUTS);
        return;
      }
      if (c->ntimes > 0 && !(t > c->times[c->ntimes - 1])) {
        fail(c, e->line,
             "[%s] %s: expected strictly increasing times, got '%s' after "
             "%.12g s",
             d->section, d->key, item, c->times[c->ntimes - 1]);
        return;
      }
      c->times[c->ntimes++] = t;
      if (!comma) break;
      p = comma + 1;
    }
    c->seen[k] = e->line;
    return;
  }
  default: {
    double x;
    if (parse_quantity(c, d, v, e->line, &x)) return;
    if (check_range(c, d, x, v, e->line)) return;
    c->val[k] = x;
    c->seen[k] = e->line;
    return;
  }
  }
}

/* ----------------------------------------- step 4: checks over several keys */

/* The table index of [section] key: the section is part of the name, so a key
 * of one section never stands for a same-named key of another ([initial] shape,
 * [substrate] type).  Every name used below is in the table; a misspelt one is a
 * programming error caught by the tests (index -1 would be out of bounds). */
#define K(section, name) key_index(section, name)

static int later(int a, int b) { return a > b ? a : b; }

/* Which [initial] keys go with which shape: each key of a shape-bound key is
 * refused with the other shapes; required ones are an error when missing. */
static const struct {
  const char *key;
  unsigned shapes; /* bit s: allowed with shape s (sl_initial_shape) */
  int required;    /* 1: required with those shapes */
} shape_keys[] = {
    {"x_step", 1u << SL_INITIAL_STEP | 1u << SL_INITIAL_SMOOTH_STEP | 1u << SL_INITIAL_RESTART, 0},
    {"width", 1u << SL_INITIAL_SMOOTH_STEP, 1},
    {"file", 1u << SL_INITIAL_PROFILE, 1},
    {"from", 1u << SL_INITIAL_RESTART, 1},
    {"from_time", 1u << SL_INITIAL_RESTART, 0},
};

/* [initial]: keys for the shape, and a step inside the domain [xmin, xmax]
 * (given as texts txmin, txmax for messages; gl: their line). */
static void initial_checks(ctx *c, double xmin, double xmax, const char *txmin,
                           const char *txmax, int gl)
{
  int ks = K("initial", "shape");
  int shape = c->seen[ks] ? c->choice[ks] : SL_INITIAL_STEP;
  char sname[32];
  choice_word(keys[ks].choices, shape, sname, sizeof sname);
  for (size_t i = 0; i < sizeof shape_keys / sizeof shape_keys[0]; i++) {
    int k = K("initial", shape_keys[i].key);
    int ok = (shape_keys[i].shapes >> shape) & 1u;
    if (c->seen[k] && !ok) {
      char with[96] = "";
      for (int s = 0; s <= SL_INITIAL_RESTART; s++)
        if ((shape_keys[i].shapes >> s) & 1u) {
          char w[32];
          choice_word(keys[ks].choices, s, w, sizeof w);
          strncat(with, with[0] ? " or " : "", sizeof with - strlen(with) - 1);
          strncat(with, w, sizeof with - strlen(with) - 1);
        }
      fail(c, c->seen[k], "[initial] %s: expected only with shape = %s, got it with shape = "
           "%s%s", keys[k].key, with, sname, c->seen[ks] ? "" : " (the default)");
    } else if (!c->seen[k] && ok && shape_keys[i].required) {
      fail(c, c->seen[ks] ? c->seen[ks] : NO_LINE,
           "[initial] %s: expected %s with shape = %s, got none", keys[k].key,
           kind_noun(keys[k].kind), sname);
    }
  }
  int kx = K("initial", "x_step");
  if (shape == SL_INITIAL_STEP || shape == SL_INITIAL_SMOOTH_STEP) {
    double xs = c->seen[kx] ? c->val[kx] : keys[kx].def;
    if (!(xmin < xs && xs < xmax)) {
      int l = later(gl == NO_LINE ? 0 : gl, c->seen[kx]);
      fail(c, l ? l : NO_LINE,
           "[initial] x_step: expected a step inside the domain (xmin < x_step < xmax), "
           "got x_step = '%s', xmin = '%s', xmax = '%s'",
           c->seen[kx] ? c->given[kx] : keys[kx].def_text, txmin, txmax);
    }
  }
}

/* "line N" for a deck line, "--set S.K=V" for an override's pseudo line. */
static const char *where(const ctx *c, int line, char *buf, size_t n)
{
  if (c->nsets && line > c->nlines) snprintf(buf, n, "--set %s", c->sets[line - c->nlines - 1]);
  else snprintf(buf, n, "line %d", line);
  return buf;
}

static void cross_checks(ctx *c)
{
  int ktype = K("substrate", "type"), kmu = K("substrate", "mu"), kE = K("substrate", "E"), ks0 = K("substrate", "s0");
  int rigid = c->seen[ktype] && c->choice[ktype] == SL_SUBSTRATE_RIGID;
  int has_sub = 0, has_sec[NSECTIONS] = {0};
  for (int i = 0; i < c->nhdr; i++) {
    int s = section_index(c->hdr[i].name);
    if (s >= 0) has_sec[s] = 1;
  }
  has_sub = has_sec[section_index("substrate")];

  for (size_t s = 0; s < NSECTIONS; s++)
    if (sections[s].required && !has_sec[s])
      fail(c, NO_LINE, "[%s]: expected a [%s] section, got none",
           sections[s].name, sections[s].name);

  /* [film]: required keys */
  for (size_t k = 0; k < NKEYS; k++)
    if (keys[k].req == REQ_YES && !c->seen[k] &&
        has_sec[section_index(keys[k].section)])
      fail(c, NO_LINE, "[%s] %s: expected a value (%s), got none",
           keys[k].section, keys[k].key, kind_noun(keys[k].kind));

  /* [substrate] */
  char w1[256], w2[256];
  if (rigid) {
    for (size_t k = 0; k < NKEYS; k++)
      if (!strcmp(keys[k].section, "substrate") && (int)k != ktype && c->seen[k])
        fail(c, c->seen[k],
             "[substrate] %s: not allowed with type = rigid (%s), got "
             "'%s = %s'",
             keys[k].key, where(c, c->seen[ktype], w1, sizeof w1), keys[k].key, c->given[k]);
  } else if (has_sub) {
    if (c->seen[kmu] && c->seen[kE])
      fail(c, later(c->seen[kmu], c->seen[kE]),
           "[substrate] mu and E: expected one of the two (mu = E/3), got both "
           "(%s and %s)",
           where(c, c->seen[kmu], w1, sizeof w1), where(c, c->seen[kE], w2, sizeof w2));
    if (!c->seen[kmu] && !c->seen[kE])
      fail(c, NO_LINE,
           "[substrate] mu or E: expected the shear modulus mu or Young's "
           "modulus E for an elastic substrate, got neither");
    if (!c->seen[ks0])
      fail(c, NO_LINE,
           "[substrate] s0: expected the elastic layer thickness for an "
           "elastic substrate, got none");
  }

  /* [grid] */
  int kxmin = K("grid", "xmin"), kxmax = K("grid", "xmax");
  double xmin = c->seen[kxmin] ? c->val[kxmin] : keys[kxmin].def;
  double xmax = c->seen[kxmax] ? c->val[kxmax] : keys[kxmax].def;
  const char *txmin = c->seen[kxmin] ? c->given[kxmin] : keys[kxmin].def_text;
  const char *txmax = c->seen[kxmax] ? c->given[kxmax] : keys[kxmax].def_text;
  int gl = later(c->seen[kxmin], c->seen[kxmax]);
  if (!gl) gl = NO_LINE;
  if (!(xmin < xmax))
    fail(c, gl, "[grid] xmin, xmax: expected xmin < xmax, got xmin = '%s', "
         "xmax = '%s'", txmin, txmax);
  else
    initial_checks(c, xmin, xmax, txmin, txmax, gl);

  /* [time] */
  int kout = K("time", "outputs"), kfirst = K("time", "first"), klast = K("time", "last"),
      kcount = K("time", "count");
  int any_log = c->seen[kfirst] || c->seen[klast] || c->seen[kcount];
  if (c->seen[kout] && any_log) {
    int l = c->seen[kfirst] ? c->seen[kfirst]
                            : c->seen[klast] ? c->seen[klast] : c->seen[kcount];
    fail(c, later(c->seen[kout], l),
         "[time] outputs and first/last/count: expected one of the two forms, "
         "got both (%s and %s)",
         where(c, c->seen[kout], w1, sizeof w1), where(c, l, w2, sizeof w2));
  } else if (any_log) {
    int ks[3] = {kfirst, klast, kcount};
    for (int i = 0; i < 3; i++)
      if (!c->seen[ks[i]])
        fail(c, NO_LINE,
             "[time] %s: expected first, last and count together, got no %s",
             keys[ks[i]].key, keys[ks[i]].key);
    if (c->seen[kfirst] && c->seen[klast] && c->seen[kcount]) {
      double a = c->val[kfirst], b = c->val[klast];
      long n = c->ival[kcount];
      if (!(a < b)) {
        fail(c, later(c->seen[kfirst], c->seen[klast]),
             "[time] first, last: expected first < last, got first = '%s', "
             "last = '%s'", c->given[kfirst], c->given[klast]);
      } else {
        double la = log(a), lb = log(b);
        c->ntimes = (size_t)n;
        for (long i = 0; i < n; i++)
          c->times[i] = exp(la + (lb - la) * (double)i / (double)(n - 1));
        c->times[0] = a;
        c->times[n - 1] = b;
        for (long i = 1; i < n; i++)
          if (!(c->times[i] > c->times[i - 1])) {
            fail(c, c->seen[kcount],
                 "[time] count: expected distinct log-spaced times, got %ld "
                 "times between %.17g s and %.17g s that coincide",
                 n, a, b);
            break;
          }
      }
    }
  } else if (!c->seen[kout] && has_sec[section_index("time")]) {
    fail(c, NO_LINE,
         "[time] outputs: expected 'outputs = <times>' or first, last and "
         "count, got none");
  }

  /* the dense series: all three keys or none, first < last <= last output */
  int sk[3] = {K("time", "series_first"), K("time", "series_last"), K("time", "series_count")};
  if (c->seen[sk[0]] || c->seen[sk[1]] || c->seen[sk[2]]) {
    for (int i = 0; i < 3; i++)
      if (!c->seen[sk[i]])
        fail(c, NO_LINE,
             "[time] %s: expected series_first, series_last and series_count together, "
             "got no %s",
             keys[sk[i]].key, keys[sk[i]].key);
    if (c->seen[sk[0]] && c->seen[sk[1]] && c->seen[sk[2]]) {
      double a = c->val[sk[0]], b = c->val[sk[1]];
      double tl = c->ntimes ? c->times[c->ntimes - 1] : NAN;
      if (!(a < b))
        fail(c, later(c->seen[sk[0]], c->seen[sk[1]]),
             "[time] series_first, series_last: expected series_first < series_last, got "
             "series_first = '%s', series_last = '%s'",
             c->given[sk[0]], c->given[sk[1]]);
      else if (c->ntimes && !(b <= tl))
        fail(c, c->seen[sk[1]],
             "[time] series_last: expected a time <= the last output time %.17g s, got '%s'",
             tl, c->given[sk[1]]);
    }
  }
}

/* ------------------------------------------------ step 5: physical scales */

/* The levelling width at time t (m), w = 0.53 (gamma h0^3 t/eta)^(1/4): the
 * self-similar width of a levelling step on a rigid substrate (docs/model.md §6).
 * On an elastic one the substrate slows the short waves, so the excess
 * thickness Delta is no wider than this at early times. */
static double levelling_width(const sl_params *p, double t)
{
  double h0 = sl_params_h0(p);
  return 0.53 * pow(p->gamma * h0 * h0 * h0 * t / p->eta, 0.25);
}

/* The relaxation time of the longest mode of the domain (s), l = pi/L with
 * L = xmax - xmin: tau_L = 1/W(l), W = gamma h0^3 l^4/(3 eta) slowed by the
 * substrate by at most 1 + (l l_e)^4 + gamma l/(2 mu) (the thin-layer and
 * half-space limits of gamma l^2 k~/mu, added), and never below the
 * deep-liquid Stokes time 2 eta/(gamma l).  After 40 tau_L the step has
 * decayed to e^-40 = 4e-18 of h2: the film is flat to double precision. */
static double relaxation_time(const sl_params *p)
{
  double h0 = sl_params_h0(p), l = 3.14159265358979323846 / (p->xmax - p->xmin);
  double le = sl_params_elastic_range(p), l4 = l * l * l * l;
  double slow = 1.0;
  if (p->substrate == SL_SUBSTRATE_ELASTIC)
    slow += l4 * le * le * le * le + p->gamma * l / (2.0 * p->mu);
  double lub = 3.0 * p->eta * slow / (p->gamma * h0 * h0 * h0 * l4);
  return fmax(lub, 2.0 * p->eta / (p->gamma * l));
}

/* Output times beyond this many tau_L are refused: the film stopped changing
 * long before, and CVODE would spend max_steps steps on nothing. */
#define MAX_RELAXATIONS 1e6

/* Values each in range whose combination leaves the model or double
 * precision: a deck `check` passes must not end in a library failure. */
static void physical_checks(ctx *c, const sl_params *p)
{
  int l_film = later(later(c->seen[K("film", "h1")], c->seen[K("film", "h2")]),
                     later(c->seen[K("film", "gamma")], c->seen[K("film", "eta")]));
  double h0 = sl_params_h0(p), cube = h0 * h0 * h0, rate = p->gamma * cube / p->eta;
  if (!(isfinite(rate) && rate >= DBL_MIN && isfinite(cube) && cube >= DBL_MIN)) {
    fail(c, l_film ? l_film : NO_LINE,
         "[film] h1, h2, gamma, eta: expected a film whose h0^3 and capillary rate "
         "gamma h0^3/eta (h0 = h1 + h2/2) are finite doubles of normal size, got "
         "h0 = %.3g m, h0^3 = %.3g m^3, gamma h0^3/eta = %.3g m^4/s",
         h0, cube, rate);
    return;
  }
  double L = p->xmax - p->xmin;
  int l_grid = later(c->seen[K("grid", "xmin")], c->seen[K("grid", "xmax")]);
  if (p->liquid == SL_LIQUID_LUBRICATION && !(p->h1 + p->h2 < L)) {
    int l = later(later(c->seen[K("film", "h1")], c->seen[K("film", "h2")]), l_grid);
    fail(c, l ? l : NO_LINE,
         "[film] h1, h2: expected a film thinner than the domain is long (the lubrication "
         "equation assumes a film much thinner than its lateral scales), got the thick "
         "side h1 + h2 = %.3g m on xmax - xmin = %.3g m (for a thick liquid: [model] "
         "liquid = stokes with `softlevel linear`)",
         p->h1 + p->h2, L);
    return;
  }
  if (p->substrate == SL_SUBSTRATE_ELASTIC) {
    double le = sl_params_elastic_range(p), b = p->gamma / (2.0 * p->mu);
    int ks = later(later(c->seen[K("substrate", "mu")], c->seen[K("substrate", "E")]), c->seen[K("substrate", "s0")]);
    if (!(isfinite(le) && le >= DBL_MIN && isfinite(b) && b >= DBL_MIN)) {
      fail(c, later(ks, c->seen[K("film", "gamma")]) ? later(ks, c->seen[K("film", "gamma")]) : NO_LINE,
           "[substrate] mu, s0: expected an elastic range l_e = (gamma s0^3/(3 mu))^(1/4) "
           "and a length gamma/(2 mu) that are finite doubles of normal size, got "
           "l_e = %.3g m, gamma/(2 mu) = %.3g m",
           le, b);
      return;
    }
  }
  if (p->n_outputs > 0) {
    double tau = relaxation_time(p), t = p->t_out[p->n_outputs - 1];
    int lt = c->seen[K("time", "outputs")] ? c->seen[K("time", "outputs")] : c->seen[K("time", "last")];
    if (!(t <= MAX_RELAXATIONS * tau))
      fail(c, lt ? lt : NO_LINE,
           "[time] %s: expected output times up to %.0g relaxation times of the domain's "
           "longest mode, tau_L ~ 3 eta (L/pi)^4/(gamma h0^3) = %.3g s (after 40 tau_L = "
           "%.3g s the film is flat to double precision), got %.6g s = %.3g tau_L",
           c->seen[K("time", "outputs")] ? "outputs" : "last", MAX_RELAXATIONS, tau, 40.0 * tau, t,
           t / tau);
  }
}

static void apply(const ctx *c, sl_params *p)
{
  for (size_t k = 0; k < NKEYS; k++) {
    if (!c->seen[k] || keys[k].store == ST_NONE) continue;
    char *f = (char *)p + keys[k].off;
    switch (keys[k].store) {
    case ST_DOUBLE: *(double *)(void *)f = c->val[k]; break;
    case ST_INT: *(int *)(void *)f = (int)c->ival[k]; break;
    case ST_LONG: *(long *)(void *)f = c->ival[k]; break;
    case ST_PATH: snprintf(f, PATH_CAP, "%s", c->pathv[k]); break;
    case ST_NONE: break;
    }
  }
  int k;
  if (c->seen[k = K("initial", "shape")]) p->initial = (sl_initial_shape)c->choice[k];
  if (c->seen[k = K("substrate", "type")]) p->substrate = (sl_substrate)c->choice[k];
  if (c->seen[k = K("model", "mobility")]) p->mobility = (sl_mobility)c->choice[k];
  if (c->seen[k = K("model", "drag")]) p->drag = (sl_drag)c->choice[k];
  if (c->seen[k = K("model", "liquid")]) p->liquid = (sl_liquid)c->choice[k];
  if (c->seen[k = K("model", "wall_shear")]) p->wall_shear = (sl_wall_shear)c->choice[k];
  if (c->seen[k = K("solver", "jtimes")]) p->jtimes_dq = c->choice[k];
  if (c->seen[k = K("substrate", "E")]) p->mu = c->val[k] / 3.0;
  if (p->substrate == SL_SUBSTRATE_RIGID) p->mu = p->s0 = 0.0;
  p->n_outputs = c->ntimes;
  memcpy(p->t_out, c->times, c->ntimes * sizeof c->times[0]);
}

/* --------------------------------------------------------------- public */

void sl_deck_defaults(sl_params *p)
{
  memset(p, 0, sizeof *p);
  for (size_t k = 0; k < NKEYS; k++) {
    char *f = (char *)p + keys[k].off;
    double v = keys[k].req == REQ_NO ? keys[k].def : NAN;
    switch (keys[k].store) {
    case ST_DOUBLE: *(double *)(void *)f = v; break;
    case ST_INT: *(int *)(void *)f = keys[k].req == REQ_NO ? (int)v : 0; break;
    case ST_LONG: *(long *)(void *)f = keys[k].req == REQ_NO ? (long)v : 0; break;
    case ST_PATH: f[0] = '\0'; break;
    case ST_NONE: break;
    }
  }
  p->substrate = SL_SUBSTRATE_ELASTIC;
  p->mobility = SL_MOBILITY_NONLINEAR;
  p->drag = SL_DRAG_NONLINEAR;
  p->liquid = SL_LIQUID_LUBRICATION;
  p->initial = SL_INITIAL_STEP;
  p->n_outputs = 0;
}

/* The UDUNITS-2 database, read once per process: ut_read_xml parses several
 * XML files (16 ms here, 75 ms under ASan), which dominated a `check` and
 * throttled fuzzing to ~10 decks/s.  Freed by sl_deck_finalize(). */
static ut_system *cached_units;

static ut_system *units_system(void)
{
  if (!cached_units) cached_units = ut_read_xml(NULL);
  return cached_units;
}

int sl_deck_unit_factor(const char *unit, const char *si, double *mul, double *div, char *why,
                        size_t nwhy)
{
  if (!unit || !si || !mul || !div || !why || nwhy == 0)
    SL_ERROR(SL_ERR_INVALID, "sl_deck_unit_factor: NULL argument");
  char ubuf[256];
  if (strlen(unit) >= sizeof ubuf) {
    snprintf(why, nwhy, "a unit of %zu bytes (at most %zu)", strlen(unit), sizeof ubuf - 1);
    return SL_ERR_INVALID;
  }
  snprintf(ubuf, sizeof ubuf, "%s", unit);
  ut_trim(ubuf, UT_UTF8);
  ut_error_message_handler old = ut_set_error_message_handler(ut_ignore);
  ut_system *sys = units_system();
  int rc = SL_OK;
  if (!sys) {
    int st = (int)ut_get_status();
    ut_set_error_message_handler(old);
    SL_ERROR(SL_ERR_LIB, "cannot load the UDUNITS-2 unit database (ut_read_xml status %d)", st);
  }
  char w[160];
  switch (unit_factor(sys, ubuf, si, mul, div, w, sizeof w)) {
  case U_OK: why[0] = '\0'; break;
  case U_NOMEM: rc = SL_ERR_NOMEM; snprintf(why, nwhy, "out of memory"); break;
  case U_UNKNOWN: rc = SL_ERR_INVALID; snprintf(why, nwhy, "unknown unit '%s'", ubuf); break;
  case U_DIMENSION:
    rc = SL_ERR_INVALID;
    snprintf(why, nwhy, "'%s' is not convertible to %s%s%s", ubuf, si, w[0] ? ": " : "", w);
    break;
  case U_NOT_SCALE:
    rc = SL_ERR_INVALID;
    snprintf(why, nwhy, "'%s' is not a multiple of %s: %s", ubuf, si, w);
    break;
  }
  ut_set_error_message_handler(old);
  return rc;
}

void sl_deck_finalize(void)
{
  if (cached_units) ut_free_system(cached_units);
  cached_units = NULL;
}

int sl_deck_load(const char *path, sl_params *p)
{
  return sl_deck_load_set(path, NULL, 0, p, NULL, 0);
}

int sl_deck_load_set(const char *path, const char *const *sets, int nsets,
                     sl_params *p, char *note, size_t note_len)
{
  if (note && note_len) note[0] = '\0';
  if (!path || !p) SL_ERROR(SL_ERR_INVALID, "sl_deck_load: NULL argument");
  if (strlen(path) >= sizeof p->deck_path)
    SL_ERROR(SL_ERR_DECK, "%.64s...: expected a deck path of at most %zu bytes",
             path, sizeof p->deck_path - 1);
  ctx *c = calloc(1, sizeof *c);
  if (!c) SL_ERROR(SL_ERR_NOMEM, "%s: out of memory reading the deck", path);
  c->path = path;
  c->sets = sets;
  c->nsets = nsets > 0 && sets ? nsets : 0;
  sl_params *q = malloc(sizeof *q);
  char *text = NULL;
  size_t len = 0;
  ut_error_message_handler old_handler = NULL;
  int lib_status = 0;
  if (!q) {
    c->nomem = 1;
    goto cleanup;
  }
  sl_deck_defaults(q);
  snprintf(q->deck_path, sizeof q->deck_path, "%s", path);

  if (read_file(c, &text, &len)) goto cleanup;
  if (check_text(c, text, len) || split_lines(c, text, len)) goto cleanup;

  old_handler = ut_set_error_message_handler(ut_ignore);
  c->units = units_system();
  if (!c->units) {
    lib_status = (int)ut_get_status();
    goto cleanup;
  }

  int syntax = ini_parse_stream(reader, c, handler, c);
  if (c->nomem) goto cleanup;
  if (syntax > 0)
    fail(c, syntax, "expected 'key = value', '[section]' or a comment, got '%s'",
         c->lines[syntax - 1]);
  add_sets(c, note, note_len);
  if (c->nomem) goto cleanup;

  /* step 3, in file order */
  for (int i = 0; i < c->nent; i++) {
    /* Entries come in file order, so after an error none can displace it;
     * stopping also spares UDUNITS-2 2.2's parser, which leaks a token when
     * a parse follows a failed one. */
    if (c->err_line) break;
    const entry *e = &c->ent[i];
    if (!e->section[0]) {
      fail(c, e->line, "%s: expected a [section] header before the first key, "
           "got '%s = %s'", e->key, e->key, e->value);
      continue;
    }
    if (section_index(e->section) < 0) continue; /* reported at its header */
    int k = key_index(e->section, e->key);
    if (k < 0) {
      char known[256] = "";
      for (size_t j = 0; j < NKEYS; j++)
        if (!strcmp(keys[j].section, e->section)) {
          strncat(known, known[0] ? ", " : "", sizeof known - strlen(known) - 1);
          strncat(known, keys[j].key, sizeof known - strlen(known) - 1);
        }
      fail(c, e->line, "[%s] %s: expected a key of [%s] (%s), got unknown key "
           "'%s'", e->section, e->key, e->section, known, e->key);
      continue;
    }
    if (c->seen[k]) {
      fail(c, e->line, "[%s] %s: expected each key once, got it again "
           "(first on line %d)", e->section, e->key, c->seen[k]);
      continue;
    }
    c->given[k] = e->value;
    convert_entry(c, k, e);
    if (c->nomem) goto cleanup;
    if (!c->seen[k]) c->seen[k] = -1; /* given but bad: no duplicate noise */
  }
  for (int i = 0; i < c->nhdr; i++)
    if (section_index(c->hdr[i].name) < 0)
      fail(c, c->hdr[i].line,
           "[%s]: expected one of the sections [film], [substrate], [model], "
           "[initial], [grid], [time], [solver], got unknown section '[%s]'",
           c->hdr[i].name, c->hdr[i].name);
  if (c->err_line) goto cleanup;
  for (size_t k = 0; k < NKEYS; k++)
    if (c->seen[k] < 0) c->seen[k] = 0;

  cross_checks(c);
  if (c->nomem || c->err_line) goto cleanup;
  apply(c, q);
  physical_checks(c, q);
  if (c->err_line) goto cleanup;
  memcpy(p, q, sizeof *p);

cleanup:;
  int nomem = c->nomem, err = c->err_line != 0;
  char msg[sizeof c->msg];
  memcpy(msg, c->msg, sizeof msg);
  free(text);
  free(q);
  ctx_free(c);
  free(c);
  if (old_handler) ut_set_error_message_handler(old_handler);
  if (lib_status)
    SL_ERROR(SL_ERR_LIB, "%s: cannot load the UDUNITS-2 unit database "
             "(ut_read_xml status %d)", path, lib_status);
  if (nomem) SL_ERROR(SL_ERR_NOMEM, "%s: out of memory reading the deck", path);
  if (err) SL_ERROR(SL_ERR_DECK, "%s", msg);
  return SL_OK;
}

int sl_deck_value(const char *where, const char *section, const char *key,
                  const char *text, double *si, const char **unit, int *integer)
{
  if (!where || !section || !key || !text || !si || !unit || !integer)
    SL_ERROR(SL_ERR_INVALID, "sl_deck_value: NULL argument");
  int k = section_index(section) < 0 ? -1 : key_index(section, key);
  if (k < 0)
    SL_ERROR(SL_ERR_DECK, "%s: expected a deck key as section.key (softlevel --help "
             "lists them), got unknown key '%s.%s'", where, section, key);
  if (keys[k].kind == K_TIMES)
    SL_ERROR(SL_ERR_DECK, "%s: [%s] %s: expected a key with one value, got the list "
             "of output times (sweep time.last or time.count instead)", where, section, key);
  if (keys[k].kind == K_PATH) /* a path has no SI value; --set takes it */
    SL_ERROR(SL_ERR_DECK, "%s: [%s] %s: expected a key with a number or a word, got a path "
             "(give it in the base deck or with --set)", where, section, key);
  ctx *c = calloc(1, sizeof *c);
  if (!c) SL_ERROR(SL_ERR_NOMEM, "%s: out of memory", where);
  c->path = where;
  ut_error_message_handler old = ut_set_error_message_handler(ut_ignore);
  c->units = units_system();
  int rc = SL_OK;
  if (!c->units) {
    rc = sl_error_set(SL_ERR_LIB, __FILE__, __LINE__, __func__,
                      "%s: cannot load the UDUNITS-2 unit database", where);
  } else {
    entry e = {(char *)section, (char *)key, (char *)text, NO_LINE};
    convert_entry(c, k, &e);
    if (c->nomem) rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__,
                                    "%s: out of memory", where);
    else if (c->err_line) rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                                            "%s", c->msg);
  }
  ut_set_error_message_handler(old);
  if (rc == SL_OK) {
    *integer = keys[k].kind == K_INT;
    *unit = keys[k].kind == K_CHOICE ? NULL : keys[k].unit;
    *si = keys[k].kind == K_CHOICE ? NAN
          : keys[k].kind == K_INT  ? (double)c->ival[k]
                                   : c->val[k];
  }
  free(c);
  return rc;
}

/* ------------------------------------------------------ echo and help */

/* The shortest "%.Ng" that reads back as exactly v (at most 17 digits). */
static void fmt_num(char *buf, size_t n, double v)
{
  if (v == nearbyint(v) && fabs(v) < 1e15) {
    snprintf(buf, n, "%.0f", v); /* 2500000, not 2.5e+06 */
    return;
  }
  for (int prec = 1; prec <= 17; prec++) {
    snprintf(buf, n, "%.*g", prec, v);
    if (strtod(buf, NULL) == v) return;
  }
}

/* The word number i of "a|b|c", into buf. */
static void choice_word(const char *choices, int i, char *buf, size_t n)
{
  const char *p = choices;
  for (int j = 0; j < i && p; j++) {
    p = strchr(p, '|');
    if (p) p++;
  }
  if (!p || i < 0) {
    snprintf(buf, n, "?");
    return;
  }
  const char *bar = strchr(p, '|');
  snprintf(buf, n, "%.*s", (int)(bar ? (size_t)(bar - p) : strlen(p)), p);
}

const char *sl_deck_choice_name(const char *section, const char *key, int index)
{
  /* the words of every choice key, cut out of the table once */
  static char words[NKEYS][8][24];
  int k = section && key ? key_index(section, key) : -1;
  if (k < 0 || keys[k].kind != K_CHOICE || index < 0 || index >= 8) return "?";
  if (!words[k][index][0]) choice_word(keys[k].choices, index, words[k][index], sizeof words[k][index]);
  return words[k][index];
}

static int choice_of(const sl_params *p, const key_def *d)
{
  if (d == &keys[K("substrate", "type")]) return (int)p->substrate;
  if (d == &keys[K("model", "mobility")]) return (int)p->mobility;
  if (d == &keys[K("model", "drag")]) return (int)p->drag;
  if (d == &keys[K("solver", "jtimes")]) return p->jtimes_dq;
  if (d == &keys[K("initial", "shape")]) return (int)p->initial;
  if (d == &keys[K("model", "wall_shear")]) return (int)p->wall_shear;
  return (int)p->liquid;
}

/* Is key part of the effective deck?  E is echoed as mu, first/last/count as
 * the explicit list, and a rigid substrate has no elastic keys. */
static int echoed(const sl_params *p, const key_def *d)
{
  if (!strcmp(d->key, "E") || !strcmp(d->key, "first") ||
      !strcmp(d->key, "last") || !strcmp(d->key, "count"))
    return 0;
  if (!strncmp(d->key, "series_", 7) && p->series_count == 0) return 0;
  if (p->substrate == SL_SUBSTRATE_RIGID && !strcmp(d->section, "substrate") &&
      strcmp(d->key, "type"))
    return 0;
  if (!strcmp(d->section, "initial")) { /* the shape and the keys of that shape */
    if (!strcmp(d->key, "from_time") && isnan(p->from_time)) return 0;
    for (size_t i = 0; i < sizeof shape_keys / sizeof shape_keys[0]; i++)
      if (!strcmp(d->key, shape_keys[i].key)) return (shape_keys[i].shapes >> p->initial) & 1u;
  }
  return 1;
}

/* "key = value unit" lines of every echoed key of one section. */
static void write_section(FILE *f, const sl_params *p, const char *section,
                          const char *indent)
{
  char num[40];
  for (size_t k = 0; k < NKEYS; k++) {
    const key_def *d = &keys[k];
    if (strcmp(d->section, section) || !echoed(p, d)) continue;
    fprintf(f, "%s%-9s = ", indent, d->key);
    const char *fld = (const char *)p + d->off;
    if (d->kind == K_CHOICE) {
      choice_word(d->choices, choice_of(p, d), num, sizeof num);
      fprintf(f, "%s\n", num);
    } else if (d->kind == K_TIMES) {
      for (size_t i = 0; i < p->n_outputs; i++) {
        fmt_num(num, sizeof num, p->t_out[i]);
        /* four per line keeps every line far below inih's limit */
        if (i + 1 == p->n_outputs) fprintf(f, "%s s\n", num);
        else if (i % 4 == 3) fprintf(f, "%s s,\n%s            ", num, indent);
        else fprintf(f, "%s s, ", num);
      }
      if (p->n_outputs == 0) fprintf(f, "\n");
    } else if (d->store == ST_PATH) {
      fprintf(f, "%s\n", fld);
    } else if (d->store == ST_INT) {
      fprintf(f, "%d\n", *(const int *)(const void *)fld);
    } else if (d->store == ST_LONG) {
      fprintf(f, "%ld\n", *(const long *)(const void *)fld);
    } else {
      fmt_num(num, sizeof num, *(const double *)(const void *)fld);
      fprintf(f, "%s%s%s\n", num, d->unit[0] ? " " : "", d->unit);
    }
  }
}

int sl_deck_write(FILE *f, const sl_params *p)
{
  if (!f || !p) SL_ERROR(SL_ERR_INVALID, "sl_deck_write: NULL argument");
  fprintf(f, "# The effective deck of\n");
  /* the path in its printable form (sl_text.h: valid UTF-8, no control
   * character, which would end the comment), in pieces of at most 120 bytes
   * cut between characters, so that no line passes the deck's line limit
   * and the file loads again whatever bytes the path has */
  static char shown[SL_TEXT_CAP(sizeof p->deck_path)];
  sl_text_printable(shown, sizeof shown, p->deck_path);
  size_t n = strlen(shown);
  for (size_t i = 0; i < n || i == 0;) {
    size_t j = i + 120 < n ? i + 120 : n;
    while (j > i && j < n && ((unsigned char)shown[j] & 0xC0) == 0x80) j--;
    fprintf(f, "#   %.*s\n", (int)(j - i), shown + i);
    if (j == i) break;
    i = j;
  }
  fprintf(f, "# written by softlevel %s: every value in SI units, output times "
          "listed.\n", SL_VERSION);
  for (size_t s = 0; s < NSECTIONS; s++) {
    fprintf(f, "[%s]\n", sections[s].name);
    write_section(f, p, sections[s].name, "");
  }
  if (ferror(f) || fflush(f))
    SL_ERROR(SL_ERR_IO, "cannot write the effective deck of %s", p->deck_path);
  return SL_OK;
}

static const char *kind_word(kind k)
{
  switch (k) {
  case K_LENGTH: return "length";
  case K_TENSION: return "tension";
  case K_VISCOSITY: return "viscosity";
  case K_PRESSURE: return "pressure";
  case K_TIME: return "time";
  case K_TIMES: return "times";
  case K_REAL: return "real";
  case K_INT: return "integer";
  case K_CHOICE: return "choice";
  case K_PATH: return "path";
  }
  return "?";
}

void sl_deck_print_help(FILE *f)
{
  fprintf(f,
          "Deck keys (INI; '#' starts a comment; a value with a dimension "
          "needs a unit,\n"
          "e.g. '120 nm', '30 mN/m', '2.5e6 Pa s', '10 min'; lines of at most "
          "%d characters,\n"
          "an indented line continues the value above):\n",
          MAX_LINE);
  for (size_t s = 0; s < NSECTIONS; s++) {
    fprintf(f, "\n[%s]%s\n", sections[s].name,
            sections[s].required ? "  (required)" : "  (optional)");
    for (size_t k = 0; k < NKEYS; k++) {
      const key_def *d = &keys[k];
      if (strcmp(d->section, sections[s].name)) continue;
      char r[64], what[64];
      range_text(d, r, sizeof r);
      if (d->kind == K_CHOICE) snprintf(r, sizeof r, "%s", d->choices);
      if (d->unit[0])
        snprintf(what, sizeof what, "%s [%s]", kind_word(d->kind), d->unit);
      else
        snprintf(what, sizeof what, "%s", kind_word(d->kind));
      char def[64];
      snprintf(def, sizeof def, "%s%s", d->req == REQ_NO ? "default " : "",
               d->def_text);
      fprintf(f, "  %-10s %-18s %-36s %s\n", d->key, what, def, r);
      fprintf(f, "  %-10s %s\n", "", d->help);
    }
  }
}


/* The distance from the step to the nearer end of the domain (x_step: step,
 * smooth_step, restart), or half the domain for a profile, whose features may
 * lie anywhere: the length the end-effect warnings measure. */
static double half_length(const sl_params *p)
{
  if (p->initial == SL_INITIAL_PROFILE) return 0.5 * (p->xmax - p->xmin);
  return fmin(p->x_step - p->xmin, p->xmax - p->x_step);
}

void sl_deck_print_check(FILE *f, const sl_params *p)
{
  static char shown[SL_TEXT_CAP(sizeof p->deck_path)];
  fprintf(f, "deck %s: effective parameters (SI units)\n",
          sl_text_printable(shown, sizeof shown, p->deck_path));
  for (size_t s = 0; s < NSECTIONS; s++) {
    fprintf(f, "[%s]\n", sections[s].name);
    write_section(f, p, sections[s].name, "  ");
  }
  double h0 = sl_params_h0(p);
  double cap = p->gamma * h0 * h0 * h0 / p->eta;
  double half = half_length(p);
  fprintf(f, "derived\n");
  fprintf(f, "  h0 = h1 + h2/2                  = %.6g m\n", h0);
  fprintf(f, "  gamma h0^3/eta                  = %.6g m^4/s = %.6g um^4/s\n",
          cap, cap * 1e24);
  fprintf(f, "  dx = (xmax - xmin)/cells        = %.6g m\n",
          (p->xmax - p->xmin) / (double)p->cells);
  fprintf(f, "  %s = %.6g m\n",
          p->initial == SL_INITIAL_PROFILE ? "half-length (xmax - xmin)/2    "
                                           : "min(x_step - xmin, xmax - x_step)", half);
  if (p->substrate == SL_SUBSTRATE_ELASTIC) {
    double le = sl_params_elastic_range(p);
    fprintf(f, "  l_e = (gamma s0^3/(3 mu))^(1/4) = %.6g m\n", le);
    fprintf(f, "  gamma/(2 mu)                    = %.6g m\n",
            p->gamma / (2.0 * p->mu));
    fprintf(f, "  half-length / l_e               = %.6g\n", half / le);
  } else {
    fprintf(f, "  rigid substrate: no elastic range\n");
  }
}

int sl_deck_warn(FILE *f, const sl_params *p)
{
  int n = 0;
  static char shown[SL_TEXT_CAP(sizeof p->deck_path)];
  sl_text_printable(shown, sizeof shown, p->deck_path);
  double half = half_length(p);
  const char *half_name = p->initial == SL_INITIAL_PROFILE ? "(xmax - xmin)/2"
                                                          : "min(x_step - xmin, xmax - x_step)";
  if (p->substrate == SL_SUBSTRATE_ELASTIC) {
    double le = sl_params_elastic_range(p);
    /* docs/model.md §4: at t = 0+ a half-domain of 7.5 l_e leaves 8e-4 h2 of
     * error at the ends, 15 l_e 2e-5 h2. */
    if (half < 10.0 * le) {
      fprintf(f,
              "warning: %s: the domain half-length %s = %.3g m "
              "is %.4g elastic ranges l_e = %.3g m, fewer than 10: end effects "
              "of order 1e-4 h2 or more pollute the solution\n",
              shown, half_name, half, half / le, le);
      n++;
    }
  }
  if (p->n_outputs > 0) {
    double t = p->t_out[p->n_outputs - 1];
    double w = levelling_width(p, t);
    if (half < 5.0 * w) {
      fprintf(f,
              "warning: %s: the domain half-length %s = %.3g m "
              "is %.4g levelling widths w = 0.53 (gamma h0^3 t/eta)^(1/4) = "
              "%.3g m at the last output t = %.3g s, fewer than 5\n",
              shown, half_name, half, half / w, w, t);
      n++;
    }
  }
  /* Resolution: a second-order scheme needs a few cells across the
   * narrowest feature; with fewer than 2 the profile is a staircase and w,
   * dip and bump are grid artefacts (16 cells on +-1 km report w = 25 m). */
  double dx = (p->xmax - p->xmin) / (double)p->cells;
  if (p->substrate == SL_SUBSTRATE_ELASTIC) {
    double le = sl_params_elastic_range(p);
    if (dx > 0.5 * le) {
      fprintf(f,
              "warning: %s: the cell size dx = (xmax - xmin)/cells = %.3g m is %.3g elastic "
              "ranges l_e = %.3g m, fewer than 2 cells per l_e: the substrate's response is "
              "not resolved (raise cells)\n",
              shown, dx, dx / le, le);
      n++;
    }
  }
  if (p->n_outputs > 0) {
    double t = p->t_out[0], w = levelling_width(p, t);
    if (dx > 0.5 * w) {
      fprintf(f,
              "warning: %s: the cell size dx = (xmax - xmin)/cells = %.3g m is %.3g levelling "
              "widths w = 0.53 (gamma h0^3 t/eta)^(1/4) = %.3g m at the first output t = "
              "%.3g s, fewer than 2 cells per width: the early outputs are not resolved "
              "(raise cells or start the outputs later)\n",
              shown, dx, dx / w, w, t);
      n++;
    }
  }
  /* Delta varies by h2; an absolute tolerance near it lets CVODE take steps
   * that make the film negative (the run then fails, not by rupture). */
  if (p->atol > 1e-3 * p->h2) {
    fprintf(f,
            "warning: %s: [solver] atol = %.3g m is %.3g h2: the absolute tolerance on Delta, "
            "which varies by h2, hardly limits the steps; use atol below 1e-3 h2 (default "
            "1e-6 nm)\n",
            shown, p->atol, p->atol / p->h2);
    n++;
  }
  return n;
}
