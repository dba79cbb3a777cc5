/*
 * deck.c - the input deck: INI text (inih) -> validated sl_params in SI units.
 *
 * One static table of keys drives parsing, validation, --help and the echo of
 * the effective deck.  Loading goes in five steps:
 *
 *   1. read the whole file and check that it is text: no NUL byte, valid
 *      UTF-8, no line longer than DECK_MAX_LINE (inih would silently split
 *      it), not empty.  '#' starts a comment anywhere on a line (Debian's inih
 *      only strips inline ';' comments, so we strip '#' ourselves: no value
 *      ever contains '#').
 *   2. feed the cleaned lines to inih (ini_parse_stream with our own reader,
 *      which also counts lines: inih is built without INI_HANDLER_LINENO),
 *      collecting (section, key, value, line) in file order.  An indented line
 *      without '=' continues the value of the key above it (inih's multi-line
 *      values), so long output lists can be split over several lines.  The
 *      command line's --set overrides are entered after the file's lines.
 *   3. convert each entry: numbers with strtod and an end-pointer check,
 *      units with UDUNITS-2 (dimension checked, converted to SI), ranges.
 *   4. checks that involve several keys (mu/E, rigid, domain, time forms,
 *      [initial]: the keys of each shape, x_step inside the domain) and
 *      required sections and keys.  Keys are named by section and key
 *      (K(section, key)): a key never stands for a same-named one elsewhere.
 *   5. physical scales: combinations of valid values that overflow the
 *      solvers' doubles or leave the model (deck_physical_checks).
 *
 * Errors are collected with their line, and the one with the smallest line
 * is reported (whole-file problems, which have no line, come last), so the
 * user sees the first problem in file order.  Nothing is printed: the message
 * goes to sl_error_message().
 *
 * The module's files, one job each (src/deck_internal.h is what they share):
 *   deck_keys.c    the table: sections, keys, kinds, choices, defaults,
 *                  ranges, help; the lookups K(section, key) and
 *                  sl_deck_choice_name, sl_deck_defaults
 *   deck_text.c    step 1: the file's bytes and lines
 *   deck_ini.c     step 2: the inih glue and the --set overrides
 *   deck_units.c   UDUNITS-2: the cached unit system, converters, the
 *                  pure-scale check, one "number unit" value
 *                  (sl_deck_unit_factor, sl_deck_parse_quantity)
 *   deck_check.c   steps 4 and 5, and applying the values to sl_params
 *   deck.c         (this file) the load context and errors, step 3, and the
 *                  entry points sl_deck_load, sl_deck_load_set, sl_deck_value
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

#include "deck_internal.h"
#include "sl_error.h"
#include "sl_text.h"

/* Remember an error at line (DECK_NO_LINE for the whole file) unless one at an
 * earlier line is already known.  The message gets "FILE:LINE: " in front. */
void deck_fail(ctx *c, int line, const char *fmt, ...)
{
  if (line >= c->err_line && c->err_line != 0) return;
  char body[1536];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(body, sizeof body, fmt, ap);
  va_end(ap);
  if (line == DECK_NO_LINE)
    snprintf(c->msg, sizeof c->msg, "%s: %s", c->path, body);
  else if (c->nsets && line > c->nlines)
    snprintf(c->msg, sizeof c->msg, "--set %s: %s", c->sets[line - c->nlines - 1], body);
  else
    snprintf(c->msg, sizeof c->msg, "%s:%d: %s", c->path, line, body);
  c->err_line = line;
}

char *deck_dup_str(ctx *c, const char *s)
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
  for (size_t k = 0; k < deck_nkeys; k++) free(c->pathv[k]);
  /* c->units is the process-wide system (deck_units_system()): not freed here */
}

/* ----------------------------------------------- step 3: value conversion */

/* Read "<number> <unit>" of d's kind into SI (deck_quantity).  Returns 0 or
 * fails with a message about item (the text shown as "got '...'"). */
static int parse_quantity(ctx *c, const key_def *d, const char *item, int line,
                          double *out)
{
  char subject[160], msg[1536];
  snprintf(subject, sizeof subject, "[%s] %s", d->section, d->key);
  int rc = deck_quantity(c->units, subject, deck_kind_noun(d->kind), deck_kind_example(d->kind),
                         d->unit, item, out, msg, sizeof msg);
  if (rc == -2) c->nomem = 1;
  else if (rc) deck_fail(c, line, "%s", msg);
  return rc ? -1 : 0;
}

static int check_range(ctx *c, const key_def *d, double v, const char *item,
                       int line)
{
  if (deck_in_range(d, v)) return 0;
  char r[64];
  deck_range_text(d, r, sizeof r);
  deck_fail(c, line, "[%s] %s: expected %s %s, got '%s'", d->section, d->key,
       deck_kind_noun(d->kind), r, item);
  return -1;
}

/* A path value, resolved: absolute as given, else relative to the deck's
 * directory, made absolute with the working directory so that the effective
 * deck (written into the output directory) names the same file when it is
 * loaded again from there.  Nothing is opened here: the module that reads
 * the path reports what it finds (sl_initial). */
static int resolve_path(ctx *c, const key_def *d, const char *v, int line, char **out)
{
  if (!v[0]) {
    deck_fail(c, line, "[%s] %s: expected %s (e.g. 'scan.csv'), got an empty value", d->section,
         d->key, deck_kind_noun(d->kind));
    return -1;
  }
  char cwd[DECK_PATH_CAP] = "";
  size_t dl = 0; /* the deck's directory: c->path up to its last '/' */
  const char *slash = strrchr(c->path, '/');
  if (slash) dl = (size_t)(slash - c->path);
  if (v[0] != '/' && c->path[0] != '/' && !getcwd(cwd, sizeof cwd)) {
    deck_fail(c, line, "[%s] %s: expected a path the working directory can resolve, got '%s' "
         "(getcwd: %s)", d->section, d->key, v, strerror(errno));
    return -1;
  }
  char *r = malloc(DECK_PATH_CAP);
  if (!r) return c->nomem = 1, -1;
  int n;
  if (v[0] == '/') n = snprintf(r, DECK_PATH_CAP, "%s", v);
  else if (c->path[0] == '/') n = snprintf(r, DECK_PATH_CAP, "%.*s/%s", (int)dl, c->path, v);
  else if (slash) n = snprintf(r, DECK_PATH_CAP, "%s/%.*s/%s", cwd, (int)dl, c->path, v);
  else n = snprintf(r, DECK_PATH_CAP, "%s/%s", cwd, v);
  if (n < 0 || (size_t)n >= DECK_PATH_CAP) {
    free(r);
    deck_fail(c, line, "[%s] %s: expected a path of at most %zu bytes once resolved against the "
         "deck's directory, got '%s'", d->section, d->key, DECK_PATH_CAP - 1, v);
    return -1;
  }
  *out = r;
  return 0;
}

static void convert_entry(ctx *c, int k, const entry *e)
{
  const key_def *d = &deck_keys[k];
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
    deck_fail(c, e->line, "[%s] %s: expected one of %s, got '%s'", d->section,
         d->key, d->choices, v);
    return;
  }
  case K_INT: {
    const char *s = deck_skip_blank(v);
    char *end;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (end == s || *deck_skip_blank(end) || errno == ERANGE) {
      deck_fail(c, e->line, "[%s] %s: expected an integer, got '%s'", d->section,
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
      char item[4 * DECK_MAX_LINE];
      if (n >= sizeof item) {
        deck_fail(c, e->line, "[%s] %s: expected times of a few characters, got "
             "an item of %zu characters", d->section, d->key, n);
        return;
      }
      snprintf(item, sizeof item, "%.*s", (int)n, p);
      ut_trim(item, UT_UTF8);
      if (!item[0]) {
        deck_fail(c, e->line,
             "[%s] %s: expected a comma-separated list of times, each with "
             "its unit (e.g. '%s'), got an empty item in '%s'",
             d->section, d->key, deck_kind_example(d->kind), v);
        return;
      }
      double t;
      if (parse_quantity(c, d, item, e->line, &t)) return;
      if (check_range(c, d, t, item, e->line)) return;
      if (c->ntimes == SL_MAX_OUTPUTS) {
        deck_fail(c, e->line, "[%s] %s: expected at most %d output times, got more",
             d->section, d->key, SL_MAX_OUTPUTS);
        return;
      }
      if (c->ntimes > 0 && !(t > c->times[c->ntimes - 1])) {
        deck_fail(c, e->line,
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

/* The levelling width at time t (m), w = 0.53 (gamma h0^3 t/eta)^(1/4): the
 * self-similar width of a levelling step on a rigid substrate (docs/model.md §6).
 * On an elastic one the substrate slows the short waves, so the excess
 * thickness Delta is no wider than this at early times. */
static double levelling_width(const sl_params *p, double t)
{
  double h0 = sl_params_h0(p);
  return 0.53 * pow(p->gamma * h0 * h0 * h0 * t / p->eta, 0.25);
}

/* --------------------------------------------------------------- public */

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

  if (deck_read_file(c, &text, &len)) goto cleanup;
  if (deck_check_text(c, text, len) || deck_split_lines(c, text, len)) goto cleanup;

  old_handler = ut_set_error_message_handler(ut_ignore);
  c->units = deck_units_system();
  if (!c->units) {
    lib_status = (int)ut_get_status();
    goto cleanup;
  }

  deck_ini_parse(c);
  if (c->nomem) goto cleanup;
  deck_add_sets(c, note, note_len);
  if (c->nomem) goto cleanup;

  /* step 3, in file order */
  for (int i = 0; i < c->nent; i++) {
    /* Entries come in file order, so after an error none can displace it;
     * stopping also spares UDUNITS-2 2.2's parser, which leaks a token when
     * a parse follows a failed one. */
    if (c->err_line) break;
    const entry *e = &c->ent[i];
    if (!e->section[0]) {
      deck_fail(c, e->line, "%s: expected a [section] header before the first key, "
           "got '%s = %s'", e->key, e->key, e->value);
      continue;
    }
    if (deck_section_index(e->section) < 0) continue; /* reported at its header */
    int k = deck_key_index(e->section, e->key);
    if (k < 0) {
      char known[256] = "";
      for (size_t j = 0; j < deck_nkeys; j++)
        if (!strcmp(deck_keys[j].section, e->section)) {
          strncat(known, known[0] ? ", " : "", sizeof known - strlen(known) - 1);
          strncat(known, deck_keys[j].key, sizeof known - strlen(known) - 1);
        }
      deck_fail(c, e->line, "[%s] %s: expected a key of [%s] (%s), got unknown key "
           "'%s'", e->section, e->key, e->section, known, e->key);
      continue;
    }
    if (c->seen[k]) {
      deck_fail(c, e->line, "[%s] %s: expected each key once, got it again "
           "(first on line %d)", e->section, e->key, c->seen[k]);
      continue;
    }
    c->given[k] = e->value;
    convert_entry(c, k, e);
    if (c->nomem) goto cleanup;
    if (!c->seen[k]) c->seen[k] = -1; /* given but bad: no duplicate noise */
  }
  for (int i = 0; i < c->nhdr; i++)
    if (deck_section_index(c->hdr[i].name) < 0)
      deck_fail(c, c->hdr[i].line,
           "[%s]: expected one of the sections [film], [substrate], [model], "
           "[initial], [grid], [time], [solver], got unknown section '[%s]'",
           c->hdr[i].name, c->hdr[i].name);
  if (c->err_line) goto cleanup;
  for (size_t k = 0; k < deck_nkeys; k++)
    if (c->seen[k] < 0) c->seen[k] = 0;

  deck_cross_checks(c);
  if (c->nomem || c->err_line) goto cleanup;
  deck_apply(c, q);
  deck_physical_checks(c, q);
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
  int k = deck_section_index(section) < 0 ? -1 : deck_key_index(section, key);
  if (k < 0)
    SL_ERROR(SL_ERR_DECK, "%s: expected a deck key as section.key (softlevel --help "
             "lists them), got unknown key '%s.%s'", where, section, key);
  if (deck_keys[k].kind == K_TIMES)
    SL_ERROR(SL_ERR_DECK, "%s: [%s] %s: expected a key with one value, got the list "
             "of output times (sweep time.last or time.count instead)", where, section, key);
  if (deck_keys[k].kind == K_PATH) /* a path has no SI value; --set takes it */
    SL_ERROR(SL_ERR_DECK, "%s: [%s] %s: expected a key with a number or a word, got a path "
             "(give it in the base deck or with --set)", where, section, key);
  ctx *c = calloc(1, sizeof *c);
  if (!c) SL_ERROR(SL_ERR_NOMEM, "%s: out of memory", where);
  c->path = where;
  ut_error_message_handler old = ut_set_error_message_handler(ut_ignore);
  c->units = deck_units_system();
  int rc = SL_OK;
  if (!c->units) {
    rc = sl_error_set(SL_ERR_LIB, __FILE__, __LINE__, __func__,
                      "%s: cannot load the UDUNITS-2 unit database", where);
  } else {
    entry e = {(char *)section, (char *)key, (char *)text, DECK_NO_LINE};
    convert_entry(c, k, &e);
    if (c->nomem) rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__,
                                    "%s: out of memory", where);
    else if (c->err_line) rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                                            "%s", c->msg);
  }
  ut_set_error_message_handler(old);
  if (rc == SL_OK) {
    *integer = deck_keys[k].kind == K_INT;
    *unit = deck_keys[k].kind == K_CHOICE ? NULL : deck_keys[k].unit;
    *si = deck_keys[k].kind == K_CHOICE ? NAN
          : deck_keys[k].kind == K_INT  ? (double)c->ival[k]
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

static int choice_of(const sl_params *p, const key_def *d)
{
  if (d == &deck_keys[K("substrate", "type")]) return (int)p->substrate;
  if (d == &deck_keys[K("model", "mobility")]) return (int)p->mobility;
  if (d == &deck_keys[K("model", "drag")]) return (int)p->drag;
  if (d == &deck_keys[K("solver", "jtimes")]) return p->jtimes_dq;
  if (d == &deck_keys[K("initial", "shape")]) return (int)p->initial;
  if (d == &deck_keys[K("model", "wall_shear")]) return (int)p->wall_shear;
  return (int)p->liquid;
}

/* Is key part of the effective deck?  E is echoed as mu, first/last/count as
 * the explicit list, and a rigid substrate has no elastic keys. */
static int echoed(const sl_params *p, const key_def *d)
{
  if (!strcmp(d->key, "E") || !strcmp(d->key, "first") ||
      !strcmp(d->key, "last") || !strcmp(d->key, "count"))
    return 0;
  if (p->substrate == SL_SUBSTRATE_RIGID && !strcmp(d->section, "substrate") &&
      strcmp(d->key, "type"))
    return 0;
  if (!strcmp(d->section, "initial")) { /* the shape and the keys of that shape */
    if (!strcmp(d->key, "from_time") && isnan(p->from_time)) return 0;
    for (size_t i = 0; i < deck_nshape_keys; i++)
      if (!strcmp(d->key, deck_shape_keys[i].key)) return (deck_shape_keys[i].shapes >> p->initial) & 1u;
  }
  return 1;
}

/* "key = value unit" lines of every echoed key of one section. */
static void write_section(FILE *f, const sl_params *p, const char *section,
                          const char *indent)
{
  char num[40];
  for (size_t k = 0; k < deck_nkeys; k++) {
    const key_def *d = &deck_keys[k];
    if (strcmp(d->section, section) || !echoed(p, d)) continue;
    fprintf(f, "%s%-9s = ", indent, d->key);
    const char *fld = (const char *)p + d->off;
    if (d->kind == K_CHOICE) {
      deck_choice_word(d->choices, choice_of(p, d), num, sizeof num);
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
  for (size_t s = 0; s < deck_nsections; s++) {
    fprintf(f, "[%s]\n", deck_sections[s].name);
    write_section(f, p, deck_sections[s].name, "");
  }
  if (ferror(f) || fflush(f))
    SL_ERROR(SL_ERR_IO, "cannot write the effective deck of %s", p->deck_path);
  return SL_OK;
}

void sl_deck_print_help(FILE *f)
{
  fprintf(f,
          "Deck keys (INI; '#' starts a comment; a value with a dimension "
          "needs a unit,\n"
          "e.g. '120 nm', '30 mN/m', '2.5e6 Pa s', '10 min'; lines of at most "
          "%d characters,\n"
          "an indented line continues the value above):\n",
          DECK_MAX_LINE);
  for (size_t s = 0; s < deck_nsections; s++) {
    fprintf(f, "\n[%s]%s\n", deck_sections[s].name,
            deck_sections[s].required ? "  (required)" : "  (optional)");
    for (size_t k = 0; k < deck_nkeys; k++) {
      const key_def *d = &deck_keys[k];
      if (strcmp(d->section, deck_sections[s].name)) continue;
      char r[64], what[64];
      deck_range_text(d, r, sizeof r);
      if (d->kind == K_CHOICE) snprintf(r, sizeof r, "%s", d->choices);
      if (d->unit[0])
        snprintf(what, sizeof what, "%s [%s]", deck_kind_word(d->kind), d->unit);
      else
        snprintf(what, sizeof what, "%s", deck_kind_word(d->kind));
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
  for (size_t s = 0; s < deck_nsections; s++) {
    fprintf(f, "[%s]\n", deck_sections[s].name);
    write_section(f, p, deck_sections[s].name, "  ");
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
