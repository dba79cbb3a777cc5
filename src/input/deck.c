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
 * The module's files, one job each (src/input/deck_internal.h is what they share):
 *   deck_keys.c    the table: sections, keys, kinds, choices, defaults,
 *                  ranges, help; the lookups K(section, key) and
 *                  sl_deck_choice_name, sl_deck_defaults
 *   deck_text.c    step 1: the file's bytes and lines
 *   deck_ini.c     step 2: the inih glue and the --set overrides
 *   deck_units.c   UDUNITS-2: the cached unit system, converters, the
 *                  pure-scale check, one "number unit" value
 *                  (sl_deck_unit_factor, sl_deck_parse_quantity)
 *   deck_check.c   steps 4 and 5, and applying the values to sl_params
 *   deck_report.c  the effective deck.ini, --help, `check`, warnings
 *   deck_store.c   the storage a loaded sl_params points into (its output
 *                  times and paths), kept for the process (sl_deck_release)
 *   deck_ctx.c     the load context the steps share: the first error
 *                  (deck_fail), value echoes, copies, freeing; below every
 *                  step, it calls none of them
 *   deck.c         (this file) step 3 and the entry points sl_deck_load,
 *                  sl_deck_load_set, sl_deck_value: the top of the module,
 *                  it calls the steps and no step calls back into it
 */
#include "sl_deck.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <ini.h>
#include <udunits2.h>

#include "deck_internal.h"
#include "sl_error.h"
#include "sl_text.h"

/* ----------------------------------------------- step 3: value conversion */

/* Read "<number> <unit>" of d's kind into SI (deck_quantity).  Returns 0 or
 * fails with a message about item (the text shown as "got '...'"). */
static int parse_quantity(ctx *c, const key_def *d, const char *item, int line, double *out)
{
  char subject[160], msg[1536];
  snprintf(subject, sizeof subject, "[%s] %s", d->section, d->key);
  int rc = deck_quantity(c->units, subject, deck_kind_noun(d->kind), deck_kind_example(d->kind),
                         d->unit, item, out, msg, sizeof msg);
  if (rc == -2)
    c->nomem = 1;
  else if (rc)
    deck_fail(c, line, "%s", msg);
  return rc ? -1 : 0;
}

static int check_range(ctx *c, const key_def *d, double v, const char *item, int line)
{
  if (deck_in_range(d, v)) return 0;
  char r[64];
  deck_range_text(d, r, sizeof r);
  deck_fail(c, line, "[%s] %s: expected %s %s, got '%s'", d->section, d->key,
            deck_kind_noun(d->kind), r, item);
  return -1;
}

static int hex_digit(int ch)
{
  if (ch >= '0' && ch <= '9') return ch - '0';
  if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
  if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
  return -1;
}

/* The path a K_PATH value v stands for (sl_deck.h: plain, or quoted pieces
 * with \xHH, \\ and \" escapes) into out (DECK_PATH_CAP bytes).  Returns 0,
 * or -1 with the error recorded. */
static int unquote_path(ctx *c, const key_def *d, const char *v, int line, char *out)
{
  char shown[DECK_SHOWN + 48];
  size_t n = 0;
  if (v[0] != '"') {
    if (strlen(v) >= DECK_PATH_CAP) goto too_long;
    memcpy(out, v, strlen(v) + 1);
    return 0;
  }
  const char *why = NULL;
  for (const char *p = v;;) {
    p = deck_skip_blank(p);
    if (!*p) break;
    if (*p != '"') {
      why = "text after a closing quote (a quoted path is one or more \"...\" pieces)";
      break;
    }
    for (p++; *p != '"'; p++) {
      int b = (unsigned char)*p;
      if (!b) {
        why = "no closing quote";
        break;
      }
      if (b == '\\') {
        int h1, h2;
        if (p[1] == '\\' || p[1] == '"')
          b = (unsigned char)*++p;
        else if (p[1] == 'x' && (h1 = hex_digit(p[2])) >= 0 && (h2 = hex_digit(p[3])) >= 0)
          b = 16 * h1 + h2, p += 3;
        else {
          why = "an escape other than \\xHH, \\\\ or \\\"";
          break;
        }
        if (!b) {
          why = "the byte \\x00";
          break;
        }
      }
      if (n + 1 >= DECK_PATH_CAP) goto too_long;
      out[n++] = (char)b;
    }
    if (why) break;
    p++;
  }
  if (why) {
    deck_fail(c, line,
              "[%s] %s: expected %s, plain or in double quotes with \\xHH escapes "
              "(e.g. \"proj\\x231/scan.csv\"), got '%s' (%s)",
              d->section, d->key, deck_kind_noun(d->kind), deck_shown(v, shown, sizeof shown), why);
    return -1;
  }
  out[n] = '\0';
  return 0;
too_long:
  deck_fail(c, line, "[%s] %s: expected a path of at most %zu bytes, got '%s'", d->section, d->key,
            DECK_PATH_CAP - 1, deck_shown(v, shown, sizeof shown));
  return -1;
}

/* A path value, resolved: absolute as given, else relative to the deck's
 * directory, made absolute with the working directory so that the effective
 * deck (written into the output directory) names the same file when it is
 * loaded again from there.  Nothing is opened here: the module that reads
 * the path reports what it finds (sl_initial). */
static int resolve_path(ctx *c, const key_def *d, const char *given, int line, char **out)
{
  char v[DECK_PATH_CAP], shown[DECK_SHOWN + 48];
  if (unquote_path(c, d, given, line, v)) return -1;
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
    deck_fail(c, line,
              "[%s] %s: expected a path the working directory can resolve, got '%s' "
              "(getcwd: %s)",
              d->section, d->key, deck_shown(given, shown, sizeof shown), strerror(errno));
    return -1;
  }
  char *r = malloc(DECK_PATH_CAP);
  if (!r) return c->nomem = 1, -1;
  int n;
  if (v[0] == '/')
    n = snprintf(r, DECK_PATH_CAP, "%s", v);
  else if (c->path[0] == '/')
    n = snprintf(r, DECK_PATH_CAP, "%.*s/%s", (int)dl, c->path, v);
  else if (slash)
    n = snprintf(r, DECK_PATH_CAP, "%s/%.*s/%s", cwd, (int)dl, c->path, v);
  else
    n = snprintf(r, DECK_PATH_CAP, "%s/%s", cwd, v);
  if (n < 0 || (size_t)n >= DECK_PATH_CAP) {
    free(r);
    deck_fail(c, line,
              "[%s] %s: expected a path of at most %zu bytes once resolved against the "
              "deck's directory, got '%s'",
              d->section, d->key, DECK_PATH_CAP - 1, deck_shown(given, shown, sizeof shown));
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
    deck_fail(c, e->line, "[%s] %s: expected one of %s, got '%s'", d->section, d->key, d->choices,
              v);
    return;
  }
  case K_INT:
  case K_INT_AUTO: {
    const char *s = deck_skip_blank(v);
    if (d->kind == K_INT_AUTO && !strcmp(s, "auto")) {
      c->ival[k] = SL_INT_AUTO;
      c->seen[k] = e->line;
      return;
    }
    char *end;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (end == s || *deck_skip_blank(end) || errno == ERANGE) {
      deck_fail(c, e->line, "[%s] %s: expected %s, got '%s'", d->section, d->key,
                deck_kind_noun(d->kind), v);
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
        deck_fail(c, e->line,
                  "[%s] %s: expected times of a few characters, got "
                  "an item of %zu characters",
                  d->section, d->key, n);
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
        deck_fail(c, e->line, "[%s] %s: expected at most %d output times, got more", d->section,
                  d->key, SL_MAX_OUTPUTS);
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
    if (d->kind == K_REAL_AUTO && !strcmp(deck_skip_blank(v), "auto")) {
      /* inih strips the value's trailing blanks, deck_skip_blank the leading */
      c->val[k] = NAN;
      c->seen[k] = e->line;
      return;
    }
    if (parse_quantity(c, d, v, e->line, &x)) return;
    if (check_range(c, d, x, v, e->line)) return;
    c->val[k] = x;
    c->seen[k] = e->line;
    return;
  }
  }
}

/* --------------------------------------------------------------- public */

int sl_deck_load(const char *path, sl_params *p)
{
  return sl_deck_load_set(path, NULL, 0, p, NULL, 0);
}

int sl_deck_load_set(const char *path, const char *const *sets, int nsets, sl_params *p, char *note,
                     size_t note_len)
{
  if (note && note_len) note[0] = '\0';
  if (!path || !p) SL_ERROR(SL_ERR_INVALID, "sl_deck_load: NULL argument");
  if (strlen(path) >= SL_PATH_CAP)
    SL_ERROR(SL_ERR_DECK, "%.64s...: expected a deck path of at most %zu bytes", path,
             SL_PATH_CAP - 1);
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
  q->deck_path = path;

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
      deck_fail(c, e->line,
                "%s: expected a [section] header before the first key, "
                "got '%s = %s'",
                e->key, e->key, e->value);
      continue;
    }
    if (deck_section_index(e->section) < 0) continue; /* reported at its header */
    const char *ctl = sl_text_find_control(e->value);
    if (ctl) {
      /* a newline of a --set would become deck lines of deck.ini */
      char shown[DECK_SHOWN + 48];
      deck_fail(c, e->line,
                "[%s] %s: expected a value without control characters, got '%s' "
                "(byte 0x%02X at byte %zu)",
                e->section, e->key, deck_shown(e->value, shown, sizeof shown),
                (unsigned)(unsigned char)*ctl, (size_t)(ctl - e->value) + 1);
      continue;
    }
    int k = deck_key_index(e->section, e->key);
    if (k < 0) {
      char known[256] = "";
      for (size_t j = 0; j < deck_nkeys; j++)
        if (!strcmp(deck_keys[j].section, e->section)) {
          strncat(known, known[0] ? ", " : "", sizeof known - strlen(known) - 1);
          strncat(known, deck_keys[j].key, sizeof known - strlen(known) - 1);
        }
      deck_fail(c, e->line,
                "[%s] %s: expected a key of [%s] (%s), got unknown key "
                "'%s'",
                e->section, e->key, e->section, known, e->key);
      continue;
    }
    if (c->seen[k]) {
      deck_fail(c, e->line,
                "[%s] %s: expected each key once, got it again "
                "(first on line %d)",
                e->section, e->key, c->seen[k]);
      continue;
    }
    c->given[k] = e->value;
    convert_entry(c, k, e);
    if (c->nomem) goto cleanup;
    if (!c->seen[k]) c->seen[k] = -1; /* given but bad: no duplicate noise */
  }
  for (int i = 0; i < c->nhdr; i++)
    if (deck_section_index(c->hdr[i].name) < 0) {
      char known[128];
      deck_sections_text(known, sizeof known);
      deck_fail(c, c->hdr[i].line,
                "[%s]: expected one of the sections %s, got unknown section '[%s]'", c->hdr[i].name,
                known, c->hdr[i].name);
    }
  if (c->err_line) goto cleanup;
  for (size_t k = 0; k < deck_nkeys; k++)
    if (c->seen[k] < 0) c->seen[k] = 0;

  deck_cross_checks(c);
  if (c->nomem || c->err_line) goto cleanup;
  deck_apply(c, q);
  deck_physical_checks(c, q);
  if (c->err_line) goto cleanup;
  /* the times and paths still point into c and the caller's path */
  if (deck_store_params(q)) {
    c->nomem = 1;
    goto cleanup;
  }
  memcpy(p, q, sizeof *p);

cleanup:;
  int nomem = c->nomem, err = c->err_line != 0;
  char msg[sizeof c->msg];
  memcpy(msg, c->msg, sizeof msg);
  free(text);
  free(q);
  deck_ctx_free(c);
  free(c);
  if (old_handler) ut_set_error_message_handler(old_handler);
  if (lib_status)
    SL_ERROR(SL_ERR_LIB,
             "%s: cannot load the UDUNITS-2 unit database "
             "(ut_read_xml status %d)",
             path, lib_status);
  if (nomem) SL_ERROR(SL_ERR_NOMEM, "%s: out of memory reading the deck", path);
  if (err) SL_ERROR(SL_ERR_DECK, "%s", msg);
  return SL_OK;
}

int sl_deck_value(const char *where, const char *section, const char *key, const char *text,
                  double *si, const char **unit, int *integer)
{
  if (!where || !section || !key || !text || !si || !unit || !integer)
    SL_ERROR(SL_ERR_INVALID, "sl_deck_value: NULL argument");
  int k = deck_section_index(section) < 0 ? -1 : deck_key_index(section, key);
  if (k < 0)
    SL_ERROR(SL_ERR_DECK,
             "%s: expected a deck key as section.key (softlevel --help "
             "lists them), got unknown key '%s.%s'",
             where, section, key);
  if (deck_keys[k].kind == K_TIMES)
    SL_ERROR(SL_ERR_DECK,
             "%s: [%s] %s: expected a key with one value, got the list "
             "of output times (sweep time.last or time.count instead)",
             where, section, key);
  if (deck_keys[k].kind == K_PATH) /* a path has no SI value; --set takes it */
    SL_ERROR(SL_ERR_DECK,
             "%s: [%s] %s: expected a key with a number or a word, got a path "
             "(give it in the base deck or with --set)",
             where, section, key);
  ctx *c = calloc(1, sizeof *c);
  if (!c) SL_ERROR(SL_ERR_NOMEM, "%s: out of memory", where);
  c->path = where;
  ut_error_message_handler old = ut_set_error_message_handler(ut_ignore);
  c->units = deck_units_system();
  int rc = SL_OK;
  if (!c->units) {
    rc = SL_SET(SL_ERR_LIB, "%s: cannot load the UDUNITS-2 unit database", where);
  } else {
    entry e = {(char *)section, (char *)key, (char *)text, DECK_NO_LINE};
    convert_entry(c, k, &e);
    if (c->nomem)
      rc = SL_SET(SL_ERR_NOMEM, "%s: out of memory", where);
    else if (c->err_line)
      rc = SL_SET(SL_ERR_DECK, "%s", c->msg);
  }
  ut_set_error_message_handler(old);
  if (rc == SL_OK) {
    kind kd = deck_keys[k].kind;
    *integer = kd == K_INT || kd == K_INT_AUTO;
    *unit = kd == K_CHOICE ? NULL : deck_keys[k].unit;
    /* "auto" of either kind is NaN, as the sweep file expects */
    *si = kd == K_CHOICE                                  ? NAN
          : kd == K_INT_AUTO && c->ival[k] == SL_INT_AUTO ? NAN
          : *integer                                      ? (double)c->ival[k]
                                                          : c->val[k];
  }
  free(c);
  return rc;
}
