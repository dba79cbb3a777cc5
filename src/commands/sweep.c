/*
 * sweep.c - parameter studies (the file format and directory are described in
 * sl_sweep.h).  softlevel does not schedule anything itself: it makes decks,
 * writes one shell command per run, and hands the list to GNU parallel (its
 * --joblog and --resume-failed are the resume rule: a run is done when its
 * last joblog line has exit value 0) or to a Slurm job array (a task is done
 * when runs/ID/summary.json says "ok", which is what exit value 0 means).
 * `collect` joins manifest.csv, summary.json and series.csv into sweep.csv.
 *
 * log(A, B, N): x_i = A (B/A)^(i/(N-1)), i = 0..N-1 (pow keeps decades exact:
 * log(1 kPa, 100 kPa, 3) has 10000 Pa in the middle, where exp/log would give
 * 10000.000000000009), with x_0 = A and x_{N-1} = B set exactly;
 * lin(A, B, N): x_i = A + (B - A) i/(N-1), ends exact too.  Values are
 * handed to the deck as "%.17g <SI unit>", which reads back to the same
 * double.
 */
#define _GNU_SOURCE /* open_memstream is POSIX 2008; realpath */
#include "sl_sweep.h"

#include <ctype.h>
#include <errno.h>
#include <libgen.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <dirent.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cJSON.h>
#include <ini.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_initial.h"
#include "sl_result.h"
#include "sl_text.h"
#include "sl_output.h"
#include "sl_params.h"

#define MAX_PARAMS 32
#define MAX_VALUES 10000
#define MAX_RUNS 100000L
#define PATH_CAP 4096
#define JOBS_PER_CPU 4 /* --jobs is capped at this many runs per CPU */
#define STR_(x) #x
#define STR(x) STR_(x)

typedef struct {
  char section[64], key[64];
  char col[128]; /* manifest column: key_unit ("mu_Pa", "eta_Pa_s", "cells") */
  int line;
  int n;
  char **text; /* the value as handed to --set */
  char **si;   /* the value in SI for the manifest ("%.17g", or the word) */
} param;

typedef struct {
  const char *file;
  int line; /* the reader's line */
  char base[PATH_CAP];
  int base_line, mode_line, command_line, name_line; /* where each was set, 0: not */
  int zip, linear;
  char name[256];
  param par[MAX_PARAMS];
  int npar;
  int nomem;
  int err;
  char msg[2048];
} sweep;

static void sweep_free(sweep *s)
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
  if (!fgets(str, num, r->f)) return NULL;
  r->s->line++;
  size_t n = strlen(str);
  if (n + 1 == (size_t)num && str[n - 1] != '\n') {
    sfail(r->s, "%s:%d: expected a line of at most %d characters", r->s->file, r->s->line,
          num - 2);
    int c;
    while ((c = fgetc(r->f)) != EOF && c != '\n') {}
  }
  char *hash = strchr(str, '#');
  if (hash) {
    hash[0] = '\n';
    hash[1] = '\0';
  }
  const char *lead = str + strspn(str, " \t"), *semi = strchr(str, ';');
  if (semi && *lead != ';')
    sfail(r->s, "%s:%d: expected values separated by ',' and comments starting with '#', got "
          "a ';' (inih would drop the rest of the line)", r->s->file, r->s->line);
  return str;
}

static char *dup_s(sweep *s, const char *t)
{
  char *d = strdup(t);
  if (!d) s->nomem = 1;
  return d;
}

/* t[0..n) trimmed into buf (len bytes); 0 or -1 when it does not fit. */
static int trim_into(const char *t, size_t n, char *buf, size_t len)
{
  while (n && isspace((unsigned char)*t)) t++, n--;
  while (n && isspace((unsigned char)t[n - 1])) n--;
  if (n >= len) return -1;
  memcpy(buf, t, n);
  buf[n] = '\0';
  return 0;
}

/* "mu" + "Pa" -> "mu_Pa"; "Pa s" -> "Pa_s", "N/m" -> "N_per_m" (summary.json's names). */
static void column_name(const char *key, const char *unit, char *buf, size_t n)
{
  snprintf(buf, n, "%s", key);
  if (!unit || !unit[0]) return;
  strncat(buf, "_", n - strlen(buf) - 1);
  for (const char *u = unit; *u; u++) {
    if (*u == ' ') strncat(buf, "_", n - strlen(buf) - 1);
    else if (*u == '/') strncat(buf, "_per_", n - strlen(buf) - 1);
    else {
      char c[2] = {*u, 0};
      strncat(buf, c, n - strlen(buf) - 1);
    }
  }
}

static int add_value(sweep *s, param *p, const char *text, const char *si)
{
  if (p->n == MAX_VALUES) {
    sfail(s, "%s:%d: %s.%s: expected at most %d values, got more", s->file, p->line,
          p->section, p->key, MAX_VALUES);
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
      trim_into(open + 1, (size_t)(c1 - open - 1), a, sizeof a) ||
      trim_into(c1 + 1, (size_t)(c2 - c1 - 1), b, sizeof b) ||
      trim_into(c2 + 1, (size_t)(close - c2 - 1), nt, sizeof nt)) {
    sfail(s, "%s:%d: %s.%s: expected %s(FIRST, LAST, COUNT) (e.g. %s(1 kPa, 100 kPa, 5)), "
          "got '%s'", s->file, p->line, p->section, p->key, geometric ? "log" : "lin",
          geometric ? "log" : "lin", value);
    return -1;
  }
  double va, vb;
  const char *unit;
  int integer;
  if (check_value(s, p, a, &va, &unit, &integer) || check_value(s, p, b, &vb, &unit, &integer))
    return -1;
  if (!unit) {
    sfail(s, "%s:%d: %s.%s: expected a list of words for a choice key, got the range '%s'",
          s->file, p->line, p->section, p->key, value);
    return -1;
  }
  if (isnan(va) || isnan(vb)) {
    sfail(s, "%s:%d: %s.%s: expected %s(FIRST, LAST, COUNT) of two numbers, got 'auto' in "
          "'%s' (list it with the numbers instead, e.g. 1e-6, 1e-7, auto)", s->file, p->line,
          p->section, p->key, geometric ? "log" : "lin", value);
    return -1;
  }
  char *end;
  errno = 0;
  long n = strtol(nt, &end, 10);
  if (end == nt || *end || errno || n < 2 || n > MAX_VALUES) {
    sfail(s, "%s:%d: %s.%s: expected a COUNT of values in [2, %d], got '%s'", s->file,
          p->line, p->section, p->key, MAX_VALUES, nt);
    return -1;
  }
  if (geometric && !(va > 0 && vb > 0)) {
    sfail(s, "%s:%d: %s.%s: expected log(FIRST, LAST, COUNT) with FIRST, LAST > 0, got '%s'",
          s->file, p->line, p->section, p->key, value);
    return -1;
  }
  if (!(va != vb)) {
    sfail(s, "%s:%d: %s.%s: expected FIRST != LAST, got '%s'", s->file, p->line, p->section,
          p->key, value);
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
      sfail(s, "%s:%d: %s.%s: expected %ld distinct values, got %.17g twice (an integer key: "
            "fewer values)", s->file, p->line, p->section, p->key, n, x);
      return -1;
    }
    prev = x;
    char t[96], si[64];
    snprintf(si, sizeof si, "%.17g", x);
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
    if (trim_into(q, n, item, sizeof item) || !item[0]) {
      sfail(s, "%s:%d: %s.%s: expected a comma-separated list of values (e.g. 1 kPa, 10 kPa), "
            "got %s in '%s'", s->file, p->line, p->section, p->key,
            item[0] ? "a value too long" : "an empty item", value);
      return -1;
    }
    double v;
    const char *unit;
    int integer;
    if (check_value(s, p, item, &v, &unit, &integer)) return -1;
    char si[256];
    if (unit && isnan(v)) snprintf(si, sizeof si, "auto"); /* rtol = auto: chosen per run */
    else if (unit) snprintf(si, sizeof si, "%.17g", v);
    else snprintf(si, sizeof si, "%s", item);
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
    sfail(s, "%s:%d: expected keys in the section [sweep], got [%s] %s", s->file, s->line,
          section, name);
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
      if (mode) s->zip = !strcmp(value, b);
      else s->linear = !strcmp(value, b);
    } else if (!strcmp(name, "name")) {
      size_t n = strlen(value);
      if (!n || n >= sizeof s->name || strchr(value, '/') || value[0] == '.') {
        sfail(s, "%s:%d: name: expected a file name without '/' (the sweep directory is "
              "output/NAME), got '%s'", s->file, s->line, value);
        return 1;
      }
      snprintf(s->name, sizeof s->name, "%s", value);
    } else {
      sfail(s, "%s:%d: expected base, mode, command, name or a deck key section.key "
            "(e.g. substrate.mu), got '%s'", s->file, s->line, name);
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
  if (trim_into(name, (size_t)(dot - name), p->section, sizeof p->section) ||
      trim_into(dot + 1, strlen(dot + 1), p->key, sizeof p->key)) {
    sfail(s, "%s:%d: expected a deck key section.key, got '%s'", s->file, s->line, name);
    return 1;
  }
  p->line = s->line;
  s->npar++;
  if (!strncmp(value, "log(", 4)) parse_range(s, p, value, 1);
  else if (!strncmp(value, "lin(", 4)) parse_range(s, p, value, 0);
  else parse_list(s, p, value);
  return 1;
}

/* Parse file into *s.  SL_OK or SL_ERR_DECK/NOMEM with the message set. */
static int read_sweep(const char *file, sweep *s)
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
    sfail(s, "%s: expected at least one swept deck key (e.g. substrate.mu = 1 kPa, 10 kPa), "
          "got none", file);
  if (!s->err && s->zip) {
    int n = 0;
    for (int i = 0; i < s->npar; i++)
      if (s->par[i].n > 1) {
        if (n && s->par[i].n != n)
          sfail(s, "%s:%d: %s.%s: mode = zip: expected %d values like the keys above, got %d",
                file, s->par[i].line, s->par[i].section, s->par[i].key, n, s->par[i].n);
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

static long run_count(const sweep *s)
{
  long n = 1;
  for (int i = 0; i < s->npar; i++) {
    if (s->zip) n = s->par[i].n > n ? s->par[i].n : n;
    else if ((n *= s->par[i].n) > MAX_RUNS) return MAX_RUNS + 1;
  }
  return n;
}

/* The value index of parameter i in run r (0-based): product with the first
 * parameter varying slowest, or zip. */
static int value_index(const sweep *s, int i, long r)
{
  if (s->zip) return s->par[i].n == 1 ? 0 : (int)r;
  long stride = 1;
  for (int j = s->npar - 1; j > i; j--) stride *= s->par[j].n;
  return (int)((r / stride) % s->par[i].n);
}

/* ---------------------------------------------------------- files */

/* The first control character (C0 or DEL) in t, or NULL: a newline would
 * end a line of jobs.txt or of sweep.sbatch, and no #SBATCH directive can
 * carry one. */
static const char *control_char(const char *t)
{
  for (; *t; t++)
    if ((unsigned char)*t < 0x20 || *t == 0x7f) return t;
  return NULL;
}

/* 'text' for a shell, with ' as '\''. */
static void shell_quote(FILE *f, const char *t)
{
  fputc('\'', f);
  for (; *t; t++)
    if (*t == '\'') fputs("'\\''", f);
    else fputc(*t, f);
  fputc('\'', f);
}

/* ---------------------------------------------------------- the plan */

typedef struct {
  long n;
  int width;
  char *manifest; /* manifest.csv */
  size_t manifest_len;
  char **deck;    /* decks/ID.ini text */
  size_t *deck_len;
  char *jobs;     /* jobs.txt */
  size_t jobs_len;
} plan;

static void plan_free(plan *pl)
{
  for (long i = 0; pl->deck && i < pl->n; i++) free(pl->deck[i]);
  free(pl->deck);
  free(pl->deck_len);
  free(pl->manifest);
  free(pl->jobs);
  memset(pl, 0, sizeof *pl);
}

static void run_id(const plan *pl, long r, char *buf, size_t n)
{
  snprintf(buf, n, "%0*ld", pl->width, r + 1);
}

/* Every deck of the sweep (checked), the manifest and the job list. */
static int make_plan(const sweep *s, const char *bin, plan *pl)
{
  memset(pl, 0, sizeof *pl);
  if (control_char(bin)) /* jobs.txt has one command a line */
    SL_ERROR(SL_ERR_USAGE, "the softlevel binary's path holds a control character, which "
             "jobs.txt cannot carry; install softlevel elsewhere");
  long n = run_count(s);
  if (n > MAX_RUNS)
    SL_ERROR(SL_ERR_DECK, "%s: expected at most %ld runs, got more (mode = product)", s->file,
             MAX_RUNS);
  /* the base deck by its canonical path: the decks it makes (their paths,
   * their provenance) are the same however the sweep file was reached */
  char base[PATH_CAP * 2], canon[PATH_CAP];
  if (s->base[0] == '/') snprintf(base, sizeof base, "%s", s->base);
  else {
    char tmp[PATH_CAP];
    snprintf(tmp, sizeof tmp, "%s", s->file);
    snprintf(base, sizeof base, "%s/%s", dirname(tmp), s->base);
  }
  if (realpath(base, canon)) snprintf(base, sizeof base, "%s", canon); /* else: its error below */
  pl->n = n;
  pl->width = 4;
  for (long m = n; m >= 10000; m /= 10) pl->width++;
  pl->deck = calloc((size_t)n, sizeof *pl->deck);
  pl->deck_len = calloc((size_t)n, sizeof *pl->deck_len);
  FILE *man = open_memstream(&pl->manifest, &pl->manifest_len);
  FILE *jobs = open_memstream(&pl->jobs, &pl->jobs_len);
  sl_params p;
  int rc = SL_OK;
  char last_note[2048] = "";
  if (!pl->deck || !pl->deck_len || !man || !jobs) {
    rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
    goto done;
  }
  fprintf(man, "run");
  for (int i = 0; i < s->npar; i++) fprintf(man, ",%s", s->par[i].col);
  fprintf(man, ",deck,output\n");
  for (long r = 0; r < n && rc == SL_OK; r++) {
    const char *sets[MAX_PARAMS];
    char setbuf[MAX_PARAMS][400];
    char id[32], prov[PATH_CAP];
    run_id(pl, r, id, sizeof id);
    size_t pos = (size_t)snprintf(prov, sizeof prov, "%s", base);
    for (int i = 0; i < s->npar; i++) {
      const param *q = &s->par[i];
      snprintf(setbuf[i], sizeof setbuf[i], "%s.%s=%s", q->section, q->key,
               q->text[value_index(s, i, r)]);
      sets[i] = setbuf[i];
      if (pos < sizeof prov)
        pos += (size_t)snprintf(prov + pos, sizeof prov - pos, " --set %s", setbuf[i]);
    }
    char note[2048];
    if (sl_deck_load_set(base, sets, s->npar, &p, note, sizeof note) < 0) {
      char m[2048];
      snprintf(m, sizeof m, "%s", sl_error_message());
      rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__, "%s: run %s: %s", s->file,
                        id, m);
      break;
    }
    if (note[0] && strcmp(note, last_note)) {
      fprintf(stderr, "softlevel sweep: run %s: %s", id, note);
      snprintf(last_note, sizeof last_note, "%s", note);
    }
    /* the initial state of every run, before any runs: a restart source of
     * another grid or physics, a profile the run's layer cannot start on */
    if (sl_initial_check(&p) < 0) {
      char m[2048];
      snprintf(m, sizeof m, "%s", sl_error_message());
      size_t bl = strlen(base);
      rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__, "%s: run %s (%s): %s",
                        s->file, id, strlen(prov) > bl ? prov + bl + 1 : "", m);
      break;
    }
    if (!s->linear && p.liquid == SL_LIQUID_STOKES) {
      rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                        "%s: run %s: [model] liquid = stokes needs command = linear", s->file,
                        id);
      break;
    }
    /* the deck records where it came from: base and the run's --set */
    p.deck_path = prov;
    FILE *d = open_memstream(&pl->deck[r], &pl->deck_len[r]);
    if (!d) {
      rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
      break;
    }
    rc = sl_deck_write(d, &p);
    if (fclose(d) && rc == SL_OK)
      rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
    fprintf(man, "%s", id);
    for (int i = 0; i < s->npar; i++) fprintf(man, ",%s", s->par[i].si[value_index(s, i, r)]);
    fprintf(man, ",decks/%s.ini,runs/%s\n", id, id);
    shell_quote(jobs, bin);
    fprintf(jobs, " %s decks/%s.ini -o runs/%s --force -q >logs/%s.log 2>&1\n",
            s->linear ? "linear" : "run", id, id, id);
  }
done:
  if (man && fclose(man) && rc == SL_OK)
    rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
  if (jobs && fclose(jobs) && rc == SL_OK)
    rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
  if (rc < 0) plan_free(pl);
  return rc;
}

/* ---------------------------------------------------------- the job log */

/* done[r] = 1 when the last joblog line of run r+1 has exit value 0 and no
 * signal (GNU parallel's --resume-failed rule).  A missing log: none done. */
static int read_joblog(const char *path, long n, char *done)
{
  memset(done, 0, (size_t)n);
  FILE *f = fopen(path, "r");
  if (!f) {
    if (errno == ENOENT) return SL_OK;
    SL_ERROR(SL_ERR_IO, "cannot read %s: %s", path, strerror(errno));
  }
  char line[8192];
  int first = 1;
  while (fgets(line, sizeof line, f)) {
    if (first) { /* the header: Seq Host Starttime JobRuntime Send Receive Exitval Signal Command */
      first = 0;
      continue;
    }
    char *field[9] = {0}, *save = NULL, *t = strtok_r(line, "\t", &save);
    for (int i = 0; t && i < 9; i++, t = strtok_r(NULL, "\t", &save)) field[i] = t;
    if (!field[7]) continue;
    long seq = strtol(field[0], NULL, 10);
    if (seq < 1 || seq > n) continue;
    done[seq - 1] = strtol(field[6], NULL, 10) == 0 && strtol(field[7], NULL, 10) == 0;
  }
  fclose(f);
  return SL_OK;
}

/* done[r] = 1 when runs/ID/summary.json has "status": "ok" (the Slurm rule). */
static void read_summaries(const char *dir, const plan *pl, char *done)
{
  for (long r = 0; r < pl->n; r++) {
    char id[32], path[PATH_CAP + 64];
    run_id(pl, r, id, sizeof id);
    snprintf(path, sizeof path, "%s/runs/%s/summary.json", dir, id);
    char *js = sl_text_read_file(path, SIZE_MAX, NULL);
    cJSON *root = js ? cJSON_Parse(js) : NULL;
    const cJSON *st = root ? cJSON_GetObjectItemCaseSensitive(root, "status") : NULL;
    done[r] = cJSON_IsString(st) && !strcmp(st->valuestring, "ok");
    cJSON_Delete(root);
    free(js);
  }
}

/* ---------------------------------------------------------- running */

/* The signal that asked the sweep to stop (SIGINT, SIGTERM, SIGHUP), and
 * GNU parallel's pid while it runs: the handler passes one SIGINT on. */
static volatile sig_atomic_t stop_signal = 0;
static volatile pid_t parallel_pid = 0;

static void on_stop(int sig)
{
  if (!stop_signal && parallel_pid > 0) kill(parallel_pid, SIGINT);
  stop_signal = sig;
}

/* Run GNU parallel on DIR/jobs.txt and wait for it.  It holds DIR's lock
 * (lock, inherited) and runs in a process group of its own, so a signal
 * meant for the sweep reaches the sweep alone: SIGINT, SIGTERM or SIGHUP
 * (also a Ctrl-C at the terminal) is passed to parallel as one SIGINT,
 * which makes it stop starting jobs and end the running ones (their process
 * groups get SIGTERM and, 2 s later (--termseq), SIGKILL; a run stopped by
 * SIGTERM writes "interrupted" and exits 130, which takes it well below 2 s).  SIGINT, not SIGTERM: parallel
 * 20221122 ignores SIGTERM until it has started its first jobs.  If the
 * sweep dies without a word (SIGKILL), the kernel sends parallel that SIGINT
 * (PR_SET_PDEATHSIG).  Either way the joblog keeps only whole lines of
 * finished jobs, which is what --resume-failed reads. */
static int run_parallel(const char *dir, const char *file, int jobs, int lock, FILE *out)
{
  char jarg[32], sp[SL_TEXT_CAP(PATH_CAP)], sf[SL_TEXT_CAP(PATH_CAP)];
  snprintf(jarg, sizeof jarg, "%d", jobs);
  fflush(out);
  fflush(stderr);
  struct sigaction sa = {.sa_handler = on_stop}, old[3];
  const int sigs[3] = {SIGINT, SIGTERM, SIGHUP};
  sigset_t block, saved;
  sigemptyset(&sa.sa_mask);
  sigemptyset(&block);
  for (int i = 0; i < 3; i++) sigaddset(&block, sigs[i]), sigaddset(&sa.sa_mask, sigs[i]);
  stop_signal = 0;
  parallel_pid = 0;
  for (int i = 0; i < 3; i++) sigaction(sigs[i], &sa, &old[i]);
  /* blocked until parallel_pid is set: a signal in between is passed on too */
  sigprocmask(SIG_BLOCK, &block, &saved);
  pid_t me = getpid(), pid = fork();
  if (pid == 0) {
    struct sigaction dfl = {.sa_handler = SIG_DFL};
    sigemptyset(&dfl.sa_mask);
    for (int i = 0; i < 3; i++) sigaction(sigs[i], &dfl, NULL);
    sigprocmask(SIG_SETMASK, &saved, NULL);
    setpgid(0, 0);
    if (prctl(PR_SET_PDEATHSIG, SIGINT) != 0 || getppid() != me) _exit(126);
    int null = open("/dev/null", O_RDONLY);
    if (null < 0 || dup2(null, STDIN_FILENO) < 0 || chdir(dir) != 0) _exit(126);
    if (fcntl(lock, F_SETFD, 0) != 0) _exit(126); /* parallel and its jobs hold it */
    execlp("parallel", "parallel", "--will-cite", "--jobs", jarg, "--joblog", "joblog",
           "--resume-failed", "--termseq", "TERM,2000,KILL,25", "--arg-file", "jobs.txt",
           (char *)NULL);
    _exit(127);
  }
  int fork_err = errno;
  if (pid > 0) {
    parallel_pid = pid;
    if (stop_signal) kill(pid, SIGINT);
  }
  sigprocmask(SIG_SETMASK, &saved, NULL);
  int status = 0;
  pid_t waited = -1;
  while (pid > 0 && (waited = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {}
  int wait_err = errno;
  parallel_pid = 0;
  for (int i = 0; i < 3; i++) sigaction(sigs[i], &old[i], NULL);
  if (pid < 0 || waited < 0)
    SL_ERROR(SL_ERR_IO, "cannot %s GNU parallel: %s", pid < 0 ? "start" : "wait for",
             strerror(pid < 0 ? fork_err : wait_err));
  sl_text_printable(sp, sizeof sp, dir);
  sl_text_printable(sf, sizeof sf, file);
  if (stop_signal)
    SL_ERROR(SL_ERR_INTERRUPTED, "the sweep %s was stopped by %s (GNU parallel and its runs "
             "too); softlevel sweep %s --resume continues it", sp,
             stop_signal == SIGINT ? "SIGINT" : stop_signal == SIGHUP ? "SIGHUP" : "SIGTERM", sf);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    SL_ERROR(SL_ERR_LIB, "GNU parallel not found: install Debian's 'parallel' (make deps)");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 126)
    SL_ERROR(SL_ERR_IO, "cannot start GNU parallel in %s", sp);
  if (WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) >= 255))
    SL_ERROR(SL_ERR_INTERRUPTED, "the sweep %s was interrupted; softlevel sweep %s "
             "--resume continues it", sp, sf);
  return SL_OK; /* parallel's exit value counts failed jobs: the joblog says which */
}

/* Refuse text (what names it: "the sweep directory") with a control
 * character for the job script, and a directory (dir) with a '%' or a '\\':
 * Slurm makes the task's log name (--output) from the working directory
 * and reads '%' there as a pattern and '\\' as "no patterns" (and drops
 * it), so the log would go elsewhere or nowhere.  SL_ERR_USAGE. */
static int sbatch_safe(const char *what, const char *text, int dir)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  const char *c = control_char(text);
  if (c)
    SL_ERROR(SL_ERR_USAGE, "--slurm: %s '%s' holds the control character \\x%02X, which a "
             "job script cannot carry; rename it", what, sl_text_printable(sp, sizeof sp, text),
             (unsigned)(unsigned char)*c);
  if (dir && (c = strpbrk(text, "%\\")))
    SL_ERROR(SL_ERR_USAGE, "--slurm: %s '%s' holds a '%c', which Slurm reads as a pattern in "
             "the tasks' log names (logs/slurm-%%A_%%a.out below it); rename it", what,
             sl_text_printable(sp, sizeof sp, text), *c);
  return SL_OK;
}

/* t as one #SBATCH directive value: in double quotes (sbatch splits on
 * whitespace outside quotes), with \, ", ' and # escaped by a backslash, as
 * sbatch's directive parser reads them (older Slurm versions end the value
 * at a '#' even inside quotes, but not at an escaped one).  t holds no
 * control character (sbatch_safe): no directive can carry a newline. */
static void sbatch_quote(FILE *f, const char *t)
{
  fputc('"', f);
  for (; *t; t++) {
    if (strchr("\\\"'#", *t)) fputc('\\', f);
    fputc(*t, f);
  }
  fputc('"', f);
}

static int write_sbatch(const char *dir, const sweep *s, const plan *pl, const char *done,
                        int jobs, const char *bin)
{
  char absdir[PATH_CAP];
  if (!realpath(dir, absdir)) SL_ERROR(SL_ERR_IO, "%s: %s", dir, strerror(errno));
  SL_TRY(sbatch_safe("the sweep directory", absdir, 1));
  SL_TRY(sbatch_safe("the sweep name (the job name)", s->name, 0));
  char *text = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&text, &len);
  if (!f) SL_ERROR(SL_ERR_NOMEM, "out of memory");
  /* the comments hold no control character, so nothing ends them early */
  fprintf(f, "#!/bin/bash\n"
             "# Slurm job array of the sweep %s, written by softlevel sweep --slurm:\n"
             "# one task per run not done yet, at most %d at once.  Submit with\n"
             "#   sbatch ",
          s->name, jobs);
  shell_quote(f, absdir);
  fprintf(f, "/sweep.sbatch\n"
             "# (sbatch options on the command line, e.g. --partition or --time,\n"
             "# override the ones below).  A task whose runs/ID/summary.json says\n"
             "# \"ok\" is done and exits at once; softlevel sweep FILE --slurm --resume\n"
             "# writes the array again with only the runs that are not done.\n");
  fprintf(f, "#SBATCH --job-name=");
  sbatch_quote(f, s->name);
  fprintf(f, "\n#SBATCH --chdir=");
  sbatch_quote(f, absdir);
  fprintf(f, "\n#SBATCH --output=logs/slurm-%%A_%%a.out\n#SBATCH --ntasks=1\n"
             "#SBATCH --cpus-per-task=1\n#SBATCH --array=");
  int first = 1;
  for (long r = 0; r < pl->n; r++) {
    if (done[r]) continue;
    long e = r;
    while (e + 1 < pl->n && !done[e + 1]) e++;
    if (e > r) fprintf(f, "%s%ld-%ld", first ? "" : ",", r + 1, e + 1);
    else fprintf(f, "%s%ld", first ? "" : ",", r + 1);
    first = 0;
    r = e;
  }
  fprintf(f, "%%%d\n", jobs);
  fprintf(f, "set -u\ncase ${SLURM_ARRAY_TASK_ID:-} in\n"
             "  '' | *[!0-9]*) echo \"expected SLURM_ARRAY_TASK_ID, a task number\" >&2; exit 2 ;;\n"
             "esac\nid=$(printf '%%0%dd' \"$SLURM_ARRAY_TASK_ID\")\n", pl->width);
  fprintf(f, "if grep -q '\"status\":[[:space:]]*\"ok\"' \"runs/$id/summary.json\" "
             "2>/dev/null; then\n  echo \"run $id: done\"\n  exit 0\nfi\nexec ");
  shell_quote(f, bin);
  fprintf(f, " %s \"decks/$id.ini\" -o \"runs/$id\" --force -q >\"logs/$id.log\" 2>&1\n",
          s->linear ? "linear" : "run");
  int bad = ferror(f);
  if (fclose(f) || bad) {
    free(text);
    SL_ERROR(SL_ERR_NOMEM, "out of memory");
  }
  char path[PATH_CAP + 32];
  snprintf(path, sizeof path, "%s/sweep.sbatch", dir);
  int rc = sl_output_put_file(path, text, len);
  free(text);
  if (rc == SL_OK) chmod(path, 0755);
  return rc;
}

/* ---------------------------------------------------------- sl_sweep_run */

static const char *next_line(const char *t, const char *end)
{
  const char *nl = memchr(t, '\n', (size_t)(end - t));
  return nl ? nl + 1 : end;
}

/* Do the deck texts a and b (sl_deck_write's) say the same, their comment
 * lines aside?  Those name where the base deck was found, not what it says;
 * every value is on a line of its own, written exactly (the same doubles
 * give the same text). */
static int same_deck(const char *a, size_t na, const char *b, size_t nb)
{
  const char *ea = a + na, *eb = b + nb;
  for (;;) {
    while (a < ea && *a == '#') a = next_line(a, ea);
    while (b < eb && *b == '#') b = next_line(b, eb);
    if (a == ea || b == eb) return a == ea && b == eb;
    const char *la = next_line(a, ea), *lb = next_line(b, eb);
    if (la - a != lb - b || memcmp(a, b, (size_t)(la - a))) return 0;
    a = la;
    b = lb;
  }
}

/* Does dir hold the files of plan pl (a sweep made from the same sweep
 * file: the same manifest and commands byte for byte, decks that say the
 * same)?  SL_OK or SL_ERR_EXISTS. */
static int same_sweep(const char *dir, const plan *pl)
{
  char path[PATH_CAP + 64];
  const char *names[2] = {"manifest.csv", "jobs.txt"};
  const char *texts[2] = {pl->manifest, pl->jobs};
  size_t lens[2] = {pl->manifest_len, pl->jobs_len};
  for (long r = -2; r < pl->n; r++) {
    char id[32];
    const char *want;
    size_t wlen;
    if (r < 0) {
      snprintf(path, sizeof path, "%s/%s", dir, names[r + 2]);
      want = texts[r + 2], wlen = lens[r + 2];
    } else {
      run_id(pl, r, id, sizeof id);
      snprintf(path, sizeof path, "%s/decks/%s.ini", dir, id);
      want = pl->deck[r], wlen = pl->deck_len[r];
    }
    size_t len = 0;
    char *have = sl_text_read_file(path, SIZE_MAX, &len);
    int same = have && (r < 0 ? len == wlen && !memcmp(have, want, len)
                              : same_deck(have, len, want, wlen));
    free(have);
    if (!same)
      SL_ERROR(SL_ERR_EXISTS, "%s: not the sweep this sweep file makes (%s differs: the sweep "
               "file, the base deck or the softlevel binary changed); start a new one with "
               "-o DIR", dir, path + strlen(dir) + 1);
  }
  return SL_OK;
}

/* DIR/sweep.lock, flock'ed (exclusive) while a sweep works on DIR: two
 * sweeps never work on one directory at once.  It is taken before DIR is
 * looked at, so that of two sweeps started together the second always fails
 * here (exit 1), whatever the first has written by then.
 *
 * Why flock and not output.c's fcntl lock on DIR/.lock: the lock must live
 * as long as GNU parallel and its jobs, also when the sweep itself is killed
 * (kill -9), or a --resume would start a second parallel beside the orphaned
 * one.  A flock belongs to the open file description, which parallel and
 * every job inherit (run_parallel passes the descriptor on), so it is held
 * until the last of them ends; a fcntl (POSIX record) lock belongs to the
 * process and is not inherited across fork.  Linux's open-file-description
 * fcntl locks (F_OFD_SETLK) would be inherited too, but F_OFD_GETLK reports
 * no pid, and output.c names the pid holding a result directory.
 *
 * create: make the file if missing (*made = 1 then); else a missing file is
 * no lock (*fd = -1: nobody works on DIR, and a dry run writes nothing).
 * SL_OK, or SL_ERR_IO when another sweep holds it. */
static int lock_dir(const char *dir, int create, int *fd, int *made)
{
  char path[PATH_CAP + 32], sp[SL_TEXT_CAP(PATH_CAP)];
  snprintf(path, sizeof path, "%s/sweep.lock", dir);
  *made = 0;
  *fd = create ? open(path, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644) : -1;
  if (*fd >= 0) *made = 1;
  else if (!create || errno == EEXIST) *fd = open(path, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (*fd < 0) {
    if (!create && errno == ENOENT) return SL_OK;
    SL_ERROR(SL_ERR_IO, "cannot open %s: %s", sl_text_printable(sp, sizeof sp, path),
             errno == ELOOP ? "it is a symbolic link" : strerror(errno));
  }
  if (flock(*fd, LOCK_EX | LOCK_NB) != 0) {
    int e = errno;
    close(*fd);
    *fd = -1;
    if (e == EWOULDBLOCK)
      SL_ERROR(SL_ERR_IO, "%s is in use by another softlevel sweep (%s is locked by it, its GNU "
               "parallel or its runs); wait for it to end", sl_text_printable(sp, sizeof sp, dir),
               "sweep.lock");
    SL_ERROR(SL_ERR_IO, "cannot lock %s: %s", sl_text_printable(sp, sizeof sp, path),
             strerror(e));
  }
  return SL_OK;
}

/* What DIR holds, for a sweep: nothing (or no DIR), a sweep (manifest.csv:
 * written last, so it marks a whole sweep directory), or something else.
 * The lock files (sweep.lock, and an output directory's .lock) count as
 * nothing. */
enum { DIR_EMPTY, DIR_SWEEP, DIR_OTHER };

static int dir_state(const char *dir, int *state)
{
  char sp[SL_TEXT_CAP(PATH_CAP)], path[PATH_CAP + 32];
  struct stat st;
  *state = DIR_EMPTY;
  if (stat(dir, &st) != 0) {
    if (errno == ENOENT) return SL_OK;
    SL_ERROR(SL_ERR_IO, "cannot examine %s: %s", sl_text_printable(sp, sizeof sp, dir),
             strerror(errno));
  }
  if (!S_ISDIR(st.st_mode))
    SL_ERROR(SL_ERR_EXISTS, "%s exists and is not a directory; choose another -o DIR",
             sl_text_printable(sp, sizeof sp, dir));
  snprintf(path, sizeof path, "%s/manifest.csv", dir);
  if (access(path, F_OK) == 0) return *state = DIR_SWEEP, SL_OK;
  DIR *d = opendir(dir);
  if (!d)
    SL_ERROR(SL_ERR_IO, "cannot read %s: %s", sl_text_printable(sp, sizeof sp, dir),
             strerror(errno));
  struct dirent *e;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") && strcmp(e->d_name, "sweep.lock") &&
        strcmp(e->d_name, ".lock")) {
      *state = DIR_OTHER;
      break;
    }
  closedir(d);
  return SL_OK;
}

/* Create dir (and its parents) or accept it empty: SL_OK, SL_ERR_EXISTS when
 * it holds something, or the error of sl_outdir_open. */
static int make_empty_dir(const char *dir)
{
  sl_outdir *od = NULL;
  int rc = sl_outdir_open(&od, dir, 0);
  sl_outdir_close(&od);
  return rc;
}

/* The checks a sweep makes of DIR before it writes anything, the same for a
 * dry run (which creates nothing and takes the lock only if sweep.lock
 * exists): DIR is locked first (*lock, -1 when none), then it must be empty
 * (*state DIR_EMPTY) or, with resume, hold a sweep (DIR_SWEEP).  A real
 * sweep creates DIR if missing.  SL_OK, SL_ERR_IO (locked), SL_ERR_EXISTS. */
static int claim_dir(const char *dir, int resume, int dry_run, int *lock, int *state)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  struct stat st;
  int made = 0, rc;
  *lock = -1;
  if (!dry_run && stat(dir, &st) != 0 && errno == ENOENT) SL_TRY(make_empty_dir(dir));
  SL_TRY(dir_state(dir, state));
  /* a directory that is neither ours nor being made by a sweep (a sweep
   * makes sweep.lock before anything else): refused without a lock file */
  char path[PATH_CAP + 32];
  snprintf(path, sizeof path, "%s/sweep.lock", dir);
  if (*state == DIR_OTHER && access(path, F_OK) != 0) goto other;
  if (*state != DIR_EMPTY || access(path, F_OK) == 0 || !dry_run)
    SL_TRY(lock_dir(dir, !dry_run, lock, &made));
  if ((rc = dir_state(dir, state)) < 0) goto fail;
  if (*state == DIR_OTHER) goto other;
  if (*state == DIR_SWEEP && !resume) {
    rc = sl_error_set(SL_ERR_EXISTS, __FILE__, __LINE__, __func__,
                      "%s holds a sweep already: --resume continues it (runs missing or "
                      "failed), or choose another -o DIR", sl_text_printable(sp, sizeof sp, dir));
    goto fail;
  }
  return SL_OK;
other: /* no --force here: a sweep never writes into other files */
  rc = sl_error_set(SL_ERR_EXISTS, __FILE__, __LINE__, __func__,
                    "%s exists, is not empty and holds no sweep (no manifest.csv); choose "
                    "another -o DIR", sl_text_printable(sp, sizeof sp, dir));
fail:
  if (made) unlink(path); /* leave DIR as it was found */
  if (*lock >= 0) close(*lock);
  *lock = -1;
  return rc;
}

/* Fill the empty, locked sweep directory dir. */
static int write_sweep_dir(const char *dir, const sweep *s, const plan *pl)
{
  char path[PATH_CAP + 64];
  const char *sub[3] = {"decks", "runs", "logs"};
  for (int i = 0; i < 3; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, sub[i]);
    SL_TRY(make_empty_dir(path));
  }
  size_t len = 0;
  char *src = sl_text_read_file(s->file, SIZE_MAX, &len);
  if (!src) SL_ERROR(SL_ERR_IO, "cannot read %s: %s", s->file, strerror(errno));
  snprintf(path, sizeof path, "%s/sweep.ini", dir);
  int rc = sl_output_put_file(path, src, len);
  free(src);
  SL_TRY(rc);
  for (long r = 0; r < pl->n; r++) {
    char id[32];
    run_id(pl, r, id, sizeof id);
    snprintf(path, sizeof path, "%s/decks/%s.ini", dir, id);
    SL_TRY(sl_output_put_file(path, pl->deck[r], pl->deck_len[r]));
  }
  snprintf(path, sizeof path, "%s/jobs.txt", dir);
  SL_TRY(sl_output_put_file(path, pl->jobs, pl->jobs_len));
  /* the manifest last: its presence marks a complete sweep directory */
  snprintf(path, sizeof path, "%s/manifest.csv", dir);
  return sl_output_put_file(path, pl->manifest, pl->manifest_len);
}

int sl_sweep_run(const sl_sweep_opts *o, FILE *out)
{
  if (!o || !o->file || !o->bin || o->bin[0] != '/' || o->jobs < 1)
    SL_ERROR(SL_ERR_INVALID, "sl_sweep_run: bad options");
  static sweep s;
  SL_TRY(read_sweep(o->file, &s));
  plan pl;
  int rc = make_plan(&s, o->bin, &pl);
  if (rc < 0) {
    sweep_free(&s);
    return rc;
  }
  char dbuf[PATH_CAP];
  const char *dir = o->dir;
  if (!dir) {
    snprintf(dbuf, sizeof dbuf, "output/%s", s.name);
    dir = dbuf;
  }
  char path[PATH_CAP + 64], sd[SL_TEXT_CAP(PATH_CAP)];
  sl_text_printable(sd, sizeof sd, dir);
  int lock = -1, state = DIR_EMPTY;
  char *done = calloc((size_t)pl.n, 1);
  if (!done) {
    rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
    goto cleanup;
  }
  if (o->slurm) { /* before DIR is made: what the job script will name */
    char cwd[PATH_CAP] = "";
    if ((rc = sbatch_safe("the sweep name (the job name)", s.name, 0)) < 0 ||
        (rc = sbatch_safe("the sweep directory", dir, 1)) < 0 ||
        (dir[0] != '/' && getcwd(cwd, sizeof cwd) &&
         (rc = sbatch_safe("the working directory", cwd, 1)) < 0))
      goto cleanup;
  }
  /* the same checks for a dry run: locked, empty, or a sweep to resume */
  if ((rc = claim_dir(dir, o->resume, o->dry_run, &lock, &state)) < 0) goto cleanup;
  if (state == DIR_SWEEP) {
    if ((rc = same_sweep(dir, &pl)) < 0) goto cleanup;
    snprintf(path, sizeof path, "%s/joblog", dir);
    if (o->slurm) read_summaries(dir, &pl, done);
    else if ((rc = read_joblog(path, pl.n, done)) < 0) goto cleanup;
  } else if (!o->dry_run) {
    if ((rc = write_sweep_dir(dir, &s, &pl)) < 0) goto cleanup;
  }
  long todo = 0;
  for (long r = 0; r < pl.n; r++) todo += !done[r];
  fprintf(out, "sweep %s: %ld runs (%s), %ld done, %ld to run%s\n", sd, pl.n,
          s.zip ? "zip" : "product", pl.n - todo, todo,
          o->dry_run ? " (dry run: nothing written)" : "");
  /* locally at most one process per run to do, and a few per CPU: more
   * only compete for the CPUs and for file handles (a Slurm array's %cap
   * is the cluster's business) */
  long cpus = sysconf(_SC_NPROCESSORS_ONLN), cap = todo;
  if (cpus > 0 && cap > JOBS_PER_CPU * cpus) cap = JOBS_PER_CPU * cpus;
  int jobs = o->jobs;
  if (!o->slurm && todo > 0 && jobs > cap) {
    jobs = (int)cap;
    if (o->jobs > cpus) /* not the default, the CPUs */
      fprintf(out, "sweep %s: --jobs %d: %d at once (%s)\n", sd, o->jobs, jobs,
              cap == todo ? "the runs to do" : "at most " STR(JOBS_PER_CPU) " per CPU");
  }
  if (o->dry_run) {
    /* the manifest's rows of the runs to do, then their commands */
    const char *line = pl.manifest;
    for (long r = -1; r < pl.n && line; r++) {
      const char *nl = strchr(line, '\n');
      if (r < 0 || !done[r]) fprintf(out, "  %.*s\n", (int)(nl - line), line);
      line = nl ? nl + 1 : NULL;
    }
    fprintf(out, "commands (run in %s):\n", sd);
    line = pl.jobs;
    for (long r = 0; r < pl.n && line; r++) {
      const char *nl = strchr(line, '\n');
      if (!done[r]) fprintf(out, "  %.*s\n", (int)(nl - line), line);
      line = nl ? nl + 1 : NULL;
    }
    goto cleanup;
  }
  if (o->slurm) {
    if (todo == 0) {
      fprintf(out, "sweep %s: every run is done; no job array written\n", sd);
      goto cleanup;
    }
    if ((rc = write_sbatch(dir, &s, &pl, done, jobs, o->bin)) < 0) goto cleanup;
    fprintf(out, "wrote %s/sweep.sbatch (%ld tasks, at most %d at once); submit it with\n"
                 "  sbatch %s/sweep.sbatch\nthen softlevel collect %s\n",
            sd, todo, jobs, sd, sd);
    goto cleanup;
  }
  if (todo == 0) {
    fprintf(out, "sweep %s: every run is done; nothing to run\n", sd);
    goto cleanup;
  }
  rc = run_parallel(dir, o->file, jobs, lock, out);
  snprintf(path, sizeof path, "%s/joblog", dir);
  if (rc == SL_OK && access(path, F_OK) != 0) {
    rc = sl_error_set(SL_ERR_LIB, __FILE__, __LINE__, __func__,
                      "%s: parallel wrote no joblog: is `parallel` GNU parallel (Debian's "
                      "package 'parallel'; moreutils has another program of that name)?", sd);
    goto cleanup;
  }
  int rj = read_joblog(path, pl.n, done);
  if (rc == SL_OK) rc = rj;
  if (rc < 0) goto cleanup;
  long bad = 0;
  char sf[SL_TEXT_CAP(PATH_CAP)];
  for (long r = 0; r < pl.n; r++) bad += !done[r];
  fprintf(out, "sweep %s: %ld of %ld runs done\n", sd, pl.n - bad, pl.n);
  if (bad)
    rc = sl_error_set(SL_ERR_SOLVER, __FILE__, __LINE__, __func__,
                      "%s: %ld of %ld runs did not finish (their logs are in %s/logs/, exit "
                      "values in %s/joblog); softlevel sweep %s --resume reruns them",
                      sd, bad, pl.n, sd, sd, sl_text_printable(sf, sizeof sf, o->file));
cleanup:
  if (lock >= 0) close(lock);
  free(done);
  plan_free(&pl);
  sweep_free(&s);
  return rc;
}

/* ---------------------------------------------------------- collect */

/* The first line of path without its newline, malloc'd; NULL if none. */
static char *first_line(const char *path)
{
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  char *line = NULL;
  size_t cap = 0;
  ssize_t n = getline(&line, &cap, f);
  fclose(f);
  if (n <= 0) {
    free(line);
    return NULL;
  }
  line[strcspn(line, "\r\n")] = '\0';
  return line;
}

typedef struct {
  char *params; /* "run,<values>" */
  char *out;    /* the run's output directory, relative to the sweep directory */
} manifest_row;

int sl_sweep_collect(const char *dir, FILE *out)
{
  char path[PATH_CAP + 64];
  snprintf(path, sizeof path, "%s/manifest.csv", dir);
  char *man = sl_text_read_file(path, SIZE_MAX, NULL);
  if (!man) /* exit 2, as collect --help says */
    SL_ERROR(SL_ERR_USAGE, "%s: not a sweep directory (cannot read %s: %s)", dir, path,
             strerror(errno));
  char *text = NULL, *series_header = NULL;
  size_t len = 0;
  manifest_row *rows = NULL;
  long nrun = 0, nbad = 0;
  int rc = SL_OK;
  FILE *f = open_memstream(&text, &len);
  if (!f) {
    free(man);
    SL_ERROR(SL_ERR_NOMEM, "out of memory");
  }

  /* the manifest: run,<swept columns>,deck,output */
  char *save = NULL, *line = strtok_r(man, "\n", &save);
  char *hdr_end = line ? strstr(line, ",deck,output") : NULL;
  if (!line || strncmp(line, "run,", 4) || !hdr_end || hdr_end[12]) {
    rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                      "%s: expected a header 'run,...,deck,output', got '%.80s'", path,
                      line ? line : "");
    goto done;
  }
  *hdr_end = '\0';
  const char *params_header = line;
  while ((line = strtok_r(NULL, "\n", &save))) {
    char *o = strrchr(line, ','), *d = o ? (*o = '\0', strrchr(line, ',')) : NULL;
    if (!d) {
      rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                        "%s: expected rows 'run,...,deck,output', got '%.80s'", path, line);
      goto done;
    }
    *d = '\0';
    manifest_row *r2 = realloc(rows, (size_t)(nrun + 1) * sizeof *r2);
    if (!r2) {
      rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
      goto done;
    }
    rows = r2;
    rows[nrun].params = line;
    rows[nrun].out = o + 1;
    nrun++;
  }

  /* the series columns: the runs' series.csv header, which must be one */
  for (long r = 0; r < nrun; r++) {
    snprintf(path, sizeof path, "%s/%s/series.csv", dir, rows[r].out);
    char *h = first_line(path);
    if (!h) continue;
    if (!series_header) {
      series_header = h;
    } else {
      int same = !strcmp(h, series_header);
      if (!same)
        rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                          "%s: expected the columns '%s' of the other runs, got '%s'", path,
                          series_header, h);
      free(h);
      if (!same) goto done;
    }
  }
  int ncol = 0;
  if (series_header) {
    ncol = 1;
    for (const char *c = series_header; *c; c++) ncol += *c == ',';
  }
  fprintf(f, "%s,status,wall_s%s%s\n", params_header, ncol ? "," : "",
          ncol ? series_header : "");

  for (long r = 0; r < nrun; r++) {
    const char *params = rows[r].params;
    char id[64];
    snprintf(id, sizeof id, "%.*s", (int)strcspn(params, ","), params);
    /* status and wall time from summary.json */
    char status[32] = "missing", wall[64] = "";
    snprintf(path, sizeof path, "%s/%s/summary.json", dir, rows[r].out);
    char *js = sl_text_read_file(path, SIZE_MAX, NULL);
    cJSON *root = js ? cJSON_Parse(js) : NULL;
    const cJSON *st = root ? cJSON_GetObjectItemCaseSensitive(root, "status") : NULL;
    const cJSON *w = root ? cJSON_GetObjectItemCaseSensitive(root, "wall_s") : NULL;
    if (cJSON_IsString(st)) snprintf(status, sizeof status, "%s", st->valuestring);
    if (cJSON_IsNumber(w)) snprintf(wall, sizeof wall, "%.17g", w->valuedouble);
    int no_summary = !js;
    cJSON_Delete(root);
    free(js);
    /* a result is whole by the rules compare applies (sl_result: a cut
     * series.csv row is refused, not collected); "running" (still going,
     * or killed) is listed without rows: its files are incomplete; no
     * summary.json at all is "missing" */
    char rundir[PATH_CAP + 64];
    snprintf(rundir, sizeof rundir, "%s/%s", dir, rows[r].out);
    int listed_only = no_summary || !strcmp(status, "running");
    if (!listed_only && (rc = sl_result_check(rundir, SL_RESULT_ALLOW_INCOMPLETE)) < 0) goto done;
    /* a row per output time of series.csv (after its header) */
    snprintf(path, sizeof path, "%s/%s/series.csv", dir, rows[r].out);
    char *series = listed_only ? NULL : sl_text_read_file(path, SIZE_MAX, NULL);
    char *ssave = NULL, *sl = series ? strtok_r(series, "\n", &ssave) : NULL;
    long nrows = 0;
    while (sl && (sl = strtok_r(NULL, "\n", &ssave))) {
      fprintf(f, "%s,%s,%s,%s\n", params, status, wall, sl);
      nrows++;
    }
    free(series);
    if (!nrows) { /* no output time: listed all the same, series columns empty */
      fprintf(f, "%s,%s,%s", params, status, wall);
      for (int i = 0; i < ncol; i++) fputc(',', f);
      fputc('\n', f);
    }
    if (strcmp(status, "ok")) {
      nbad++;
      char si[SL_TEXT_CAP(64)], ss[SL_TEXT_CAP(32)], sd[SL_TEXT_CAP(PATH_CAP)];
      fprintf(out, "run %s: %s (%ld output times; log %s/logs/%s.log)\n",
              sl_text_printable(si, sizeof si, id), sl_text_printable(ss, sizeof ss, status),
              nrows, sl_text_printable(sd, sizeof sd, dir), si);
    }
  }
done:;
  int bad = ferror(f);
  if ((fclose(f) || bad) && rc == SL_OK)
    rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
  if (rc == SL_OK) {
    snprintf(path, sizeof path, "%s/sweep.csv", dir);
    rc = sl_output_put_file(path, text, len);
  }
  if (rc == SL_OK) {
    char sd[SL_TEXT_CAP(PATH_CAP)];
    fprintf(out, "wrote %s/sweep.csv: %ld runs, %ld ok, %ld not ok\n",
            sl_text_printable(sd, sizeof sd, dir), nrun, nrun - nbad, nbad);
    if (nbad)
      rc = sl_error_set(SL_ERR_SOLVER, __FILE__, __LINE__, __func__,
                        "%s: %ld of %ld runs are not ok (listed above)", dir, nbad, nrun);
  }
  free(rows);
  free(text);
  free(series_header);
  free(man);
  return rc;
}
