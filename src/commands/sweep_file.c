/*
 * sweep_file.c - the sweep file (its grammar is in sl_sweep.h): read with
 * inih through a line reader of its own (line numbers, '#' comments, ';'
 * refused) into a sweep (sweep_internal.h), every value checked like a deck
 * line (sl_deck_value), and the runs it makes: how many, and which value of
 * each parameter a run takes (product or zip).
 *
 * log(A, B, N): x_i = A (B/A)^(i/(N-1)), i = 0..N-1 (pow keeps decades exact:
 * log(1 kPa, 100 kPa, 3) has 10000 Pa in the middle, where exp/log would give
 * 10000.000000000009), with x_0 = A and x_{N-1} = B set exactly;
 * lin(A, B, N): x_i = A + (B - A) i/(N-1), ends exact too.  Values are
 * handed to the deck as "<shortest text> <SI unit>" (sl_format_shortest),
 * which reads back to the same double.
 */
#define _GNU_SOURCE
#include "sweep_internal.h"

#include <ctype.h>
#include <errno.h>
#include <libgen.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <ini.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_format.h"
#include "sl_text.h"

void sweep_free(sweep *s)
{
  for (int i = 0; i < s->npar; i++) {
    for (int j = 0; j < s->par[i].n; j++) {
      free(s->par[i].text[j]);
      free(s->par[i].si[j]);
    }
    free(s->par[i].text);
    free(s->par[i].si);
  }
  s->npar = 0;
}

__attribute__((format(printf, 2, 3))) static void sfail(sweep *s, const char *fmt, ...)
{
  if (s->err) return; /* the first problem in file order */
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(s->msg, sizeof s->msg, fmt, ap);
  va_end(ap);
  s->err = 1;
}

/* ---------------------------------------------------------- the sweep file */

typedef struct {
  sweep *s;
  FILE *f;
} reader_ctx;

/* fgets that counts lines and strips '#' comments (no value contains '#').
 * A ';' is refused: inih would read the rest of the line as a comment, and
 * "10 kPa ; 20 kPa" lose its second value without a word.  A line starting
 * with ';' is inih's comment line, as in a deck. */
static char *line_reader(char *str, int num, void *stream)
{
  reader_ctx *r = stream;
  int cut;
  if (!sl_text_ini_line(str, num, r->f, &cut)) return NULL;
  r->s->line++;
  if (cut)
    sfail(r->s, "%s:%d: expected a line of at most %d characters", r->s->file, r->s->line, num - 2);
  const char *lead = str + strspn(str, " \t"), *semi = strchr(str, ';');
  if (semi && *lead != ';')
    sfail(r->s,
          "%s:%d: expected values separated by ',' and comments starting with '#', got "
          "a ';' (inih would drop the rest of the line)",
          r->s->file, r->s->line);
  return str;
}

static char *dup_s(sweep *s, const char *t)
{
  char *d = strdup(t);
  if (!d) s->nomem = 1;
  return d;
}

/* "mu" + "Pa" -> "mu_Pa"; "Pa s" -> "Pa_s", "N/m" -> "N_per_m" (summary.json's names). */
static void column_name(const char *key, const char *unit, char *buf, size_t n)
{
  snprintf(buf, n, "%s", key);
  if (!unit || !unit[0]) return;
  strncat(buf, "_", n - strlen(buf) - 1);
  for (const char *u = unit; *u; u++) {
    if (*u == ' ')
      strncat(buf, "_", n - strlen(buf) - 1);
    else if (*u == '/')
      strncat(buf, "_per_", n - strlen(buf) - 1);
    else {
      char c[2] = {*u, 0};
      strncat(buf, c, n - strlen(buf) - 1);
    }
  }
}

static int add_value(sweep *s, param *p, const char *text, const char *si)
{
  if (p->n == MAX_VALUES) {
    sfail(s, "%s:%d: %s.%s: expected at most %d values, got more", s->file, p->line, p->section,
          p->key, MAX_VALUES);
    return -1;
  }
  char **t2 = realloc(p->text, (size_t)(p->n + 1) * sizeof *t2);
  if (t2) p->text = t2;
  char **s2 = realloc(p->si, (size_t)(p->n + 1) * sizeof *s2);
  if (s2) p->si = s2;
  if (!t2 || !s2) return s->nomem = 1, -1;
  p->text[p->n] = dup_s(s, text);
  p->si[p->n] = dup_s(s, si);
  p->n++;
  return s->nomem ? -1 : 0;
}

/* One value text of p: checked like a deck line; its SI text into si. */
static int check_value(sweep *s, param *p, const char *text, double *v, const char **unit,
                       int *integer)
{
  char where[PATH_CAP + 32];
  snprintf(where, sizeof where, "%s:%d", s->file, p->line);
  if (sl_deck_value(where, p->section, p->key, text, v, unit, integer) < 0) {
    sfail(s, "%s", sl_error_message());
    return -1;
  }
  return 0;
}

/* value = "log(A, B, N)" or "lin(A, B, N)". */
static int parse_range(sweep *s, param *p, const char *value, int geometric)
{
  const char *open = strchr(value, '('), *close = strrchr(value, ')');
  char a[256], b[256], nt[64];
  const char *c1 = open ? strchr(open, ',') : NULL, *c2 = c1 ? strchr(c1 + 1, ',') : NULL;
  if (!close || close[1] || !c2 || c2 > close || strchr(c2 + 1, ',') ||
      sl_text_trim_into(open + 1, (size_t)(c1 - open - 1), a, sizeof a) ||
      sl_text_trim_into(c1 + 1, (size_t)(c2 - c1 - 1), b, sizeof b) ||
      sl_text_trim_into(c2 + 1, (size_t)(close - c2 - 1), nt, sizeof nt)) {
    sfail(s,
          "%s:%d: %s.%s: expected %s(FIRST, LAST, COUNT) (e.g. %s(1 kPa, 100 kPa, 5)), "
          "got '%s'",
          s->file, p->line, p->section, p->key, geometric ? "log" : "lin",
          geometric ? "log" : "lin", value);
    return -1;
  }
  double va, vb;
  const char *unit;
  int integer;
  if (check_value(s, p, a, &va, &unit, &integer) || check_value(s, p, b, &vb, &unit, &integer))
    return -1;
  if (!unit) {
    sfail(s, "%s:%d: %s.%s: expected a list of words for a choice key, got the range '%s'", s->file,
          p->line, p->section, p->key, value);
    return -1;
  }
  if (isnan(va) || isnan(vb)) {
    sfail(s,
          "%s:%d: %s.%s: expected %s(FIRST, LAST, COUNT) of two numbers, got 'auto' in "
          "'%s' (list it with the numbers instead, e.g. 1e-6, 1e-7, auto)",
          s->file, p->line, p->section, p->key, geometric ? "log" : "lin", value);
    return -1;
  }
  char *end;
  errno = 0;
  long n = strtol(nt, &end, 10);
  if (end == nt || *end || errno || n < 2 || n > MAX_VALUES) {
    sfail(s, "%s:%d: %s.%s: expected a COUNT of values in [2, %d], got '%s'", s->file, p->line,
          p->section, p->key, MAX_VALUES, nt);
    return -1;
  }
  if (geometric && !(va > 0 && vb > 0)) {
    sfail(s, "%s:%d: %s.%s: expected log(FIRST, LAST, COUNT) with FIRST, LAST > 0, got '%s'",
          s->file, p->line, p->section, p->key, value);
    return -1;
  }
  if (!(va != vb)) {
    sfail(s, "%s:%d: %s.%s: expected FIRST != LAST, got '%s'", s->file, p->line, p->section, p->key,
          value);
    return -1;
  }
  column_name(p->key, unit, p->col, sizeof p->col);
  double prev = NAN;
  for (long i = 0; i < n; i++) {
    double f = (double)i / (double)(n - 1);
    double x = geometric ? va * pow(vb / va, f) : va + (vb - va) * f;
    if (i == 0) x = va;
    if (i == n - 1) x = vb;
    if (integer) x = nearbyint(x);
    if (x == prev) {
      sfail(s,
            "%s:%d: %s.%s: expected %ld distinct values, got %.17g twice (an integer key: "
            "fewer values)",
            s->file, p->line, p->section, p->key, n, x);
      return -1;
    }
    prev = x;
    char t[96], si[64];
    sl_format_shortest(si, x);
    snprintf(t, sizeof t, "%s%s%s", si, unit[0] ? " " : "", unit);
    double chk;
    if (check_value(s, p, t, &chk, &unit, &integer) || add_value(s, p, t, si)) return -1;
  }
  return 0;
}

static int parse_list(sweep *s, param *p, const char *value)
{
  const char *q = value;
  for (;;) {
    const char *comma = strchr(q, ',');
    size_t n = comma ? (size_t)(comma - q) : strlen(q);
    char item[256];
    if (sl_text_trim_into(q, n, item, sizeof item) || !item[0]) {
      sfail(s,
            "%s:%d: %s.%s: expected a comma-separated list of values (e.g. 1 kPa, 10 kPa), "
            "got %s in '%s'",
            s->file, p->line, p->section, p->key, item[0] ? "a value too long" : "an empty item",
            value);
      return -1;
    }
    double v;
    const char *unit;
    int integer;
    if (check_value(s, p, item, &v, &unit, &integer)) return -1;
    char si[256];
    if (unit && isnan(v))
      snprintf(si, sizeof si, "auto"); /* rtol = auto: chosen per run */
    else if (unit)
      sl_format_shortest(si, v);
    else
      snprintf(si, sizeof si, "%s", item);
    if (p->n == 0) column_name(p->key, unit, p->col, sizeof p->col);
    if (add_value(s, p, item, si)) return -1;
    if (!comma) return 0;
    q = comma + 1;
  }
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
  sweep *s = user;
  if (s->err || s->nomem) return 1;
  if (strcmp(section, "sweep")) {
    sfail(s, "%s:%d: expected keys in the section [sweep], got [%s] %s", s->file, s->line, section,
          name);
    return 1;
  }
  const char *dot = strchr(name, '.');
  if (!dot) {
    int *seen = !strcmp(name, "base")      ? &s->base_line
                : !strcmp(name, "mode")    ? &s->mode_line
                : !strcmp(name, "command") ? &s->command_line
                : !strcmp(name, "name")    ? &s->name_line
                                           : NULL;
    if (seen && *seen) {
      sfail(s, "%s:%d: %s: expected each key once, got it again (first on line %d)", s->file,
            s->line, name, *seen);
      return 1;
    }
    if (seen) *seen = s->line;
    if (!strcmp(name, "base")) {
      if (!value[0] || strlen(value) >= sizeof s->base) {
        sfail(s, "%s:%d: base: expected the path of the base deck, got '%s'", s->file, s->line,
              value);
        return 1;
      }
      snprintf(s->base, sizeof s->base, "%s", value);
    } else if (!strcmp(name, "mode") || !strcmp(name, "command")) {
      int mode = !strcmp(name, "mode");
      const char *a = mode ? "product" : "run", *b = mode ? "zip" : "linear";
      if (strcmp(value, a) && strcmp(value, b)) {
        sfail(s, "%s:%d: %s: expected %s or %s, got '%s'", s->file, s->line, name, a, b, value);
        return 1;
      }
      if (mode)
        s->zip = !strcmp(value, b);
      else
        s->linear = !strcmp(value, b);
    } else if (!strcmp(name, "name")) {
      size_t n = strlen(value);
      if (!n || n >= sizeof s->name || strchr(value, '/') || value[0] == '.') {
        sfail(s,
              "%s:%d: name: expected a file name without '/' (the sweep directory is "
              "output/NAME), got '%s'",
              s->file, s->line, value);
        return 1;
      }
      snprintf(s->name, sizeof s->name, "%s", value);
    } else {
      sfail(s,
            "%s:%d: expected base, mode, command, name or a deck key section.key "
            "(e.g. substrate.mu), got '%s'",
            s->file, s->line, name);
    }
    return 1;
  }
  for (int i = 0; i < s->npar; i++)
    if ((size_t)(dot - name) == strlen(s->par[i].section) &&
        !strncmp(name, s->par[i].section, (size_t)(dot - name)) &&
        !strcmp(dot + 1, s->par[i].key)) {
      sfail(s, "%s:%d: %s: expected each key once, got it again (first on line %d)", s->file,
            s->line, name, s->par[i].line);
      return 1;
    }
  if (s->npar == MAX_PARAMS) {
    sfail(s, "%s:%d: expected at most %d swept keys, got more", s->file, s->line, MAX_PARAMS);
    return 1;
  }
  param *p = &s->par[s->npar];
  memset(p, 0, sizeof *p);
  if (sl_text_trim_into(name, (size_t)(dot - name), p->section, sizeof p->section) ||
      sl_text_trim_into(dot + 1, strlen(dot + 1), p->key, sizeof p->key)) {
    sfail(s, "%s:%d: expected a deck key section.key, got '%s'", s->file, s->line, name);
    return 1;
  }
  p->line = s->line;
  s->npar++;
  if (!strncmp(value, "log(", 4))
    parse_range(s, p, value, 1);
  else if (!strncmp(value, "lin(", 4))
    parse_range(s, p, value, 0);
  else
    parse_list(s, p, value);
  return 1;
}

/* Parse file into *s.  SL_OK or SL_ERR_DECK/NOMEM with the message set. */
int sweep_read(const char *file, sweep *s)
{
  memset(s, 0, sizeof *s);
  s->file = file;
  struct stat st;
  if (stat(file, &st) == 0 && S_ISDIR(st.st_mode))
    SL_ERROR(SL_ERR_DECK, "%s: expected a sweep file, got a directory", file);
  FILE *f = fopen(file, "r");
  if (!f) SL_ERROR(SL_ERR_DECK, "%s: cannot open the sweep file: %s", file, strerror(errno));
  reader_ctx r = {s, f};
  int syntax = ini_parse_stream(line_reader, &r, handler, s);
  fclose(f);
  if (s->nomem) SL_ERROR(SL_ERR_NOMEM, "%s: out of memory", file);
  if (syntax > 0 && !s->err)
    sfail(s, "%s:%d: expected 'key = value', '[sweep]' or a comment", file, syntax);
  if (!s->err && !s->base_line) sfail(s, "%s: base: expected the base deck, got none", file);
  if (!s->err && !s->npar)
    sfail(s,
          "%s: expected at least one swept deck key (e.g. substrate.mu = 1 kPa, 10 kPa), "
          "got none",
          file);
  if (!s->err && s->zip) {
    int n = 0;
    for (int i = 0; i < s->npar; i++)
      if (s->par[i].n > 1) {
        if (n && s->par[i].n != n)
          sfail(s, "%s:%d: %s.%s: mode = zip: expected %d values like the keys above, got %d", file,
                s->par[i].line, s->par[i].section, s->par[i].key, n, s->par[i].n);
        n = s->par[i].n;
      }
  }
  if (!s->err && !s->name[0]) {
    char tmp[PATH_CAP];
    snprintf(tmp, sizeof tmp, "%s", file);
    char *b = basename(tmp), *dot = strrchr(b, '.');
    if (dot && dot != b) *dot = '\0';
    snprintf(s->name, sizeof s->name, "%s", b);
  }
  if (s->err) {
    sweep_free(s);
    SL_ERROR(SL_ERR_DECK, "%s", s->msg);
  }
  return SL_OK;
}

long sweep_run_count(const sweep *s)
{
  long n = 1;
  for (int i = 0; i < s->npar; i++) {
    if (s->zip)
      n = s->par[i].n > n ? s->par[i].n : n;
    else if ((n *= s->par[i].n) > MAX_RUNS)
      return MAX_RUNS + 1;
  }
  return n;
}

/* The value index of parameter i in run r (0-based): product with the first
 * parameter varying slowest, or zip. */
int sweep_value_index(const sweep *s, int i, long r)
{
  if (s->zip) return s->par[i].n == 1 ? 0 : (int)r;
  long stride = 1;
  for (int j = s->npar - 1; j > i; j--) stride *= s->par[j].n;
  return (int)((r / stride) % s->par[i].n);
}
