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

static int later(int a, int b) { return a > b ? a : b; }

/* [initial]: keys for the shape, and a step inside the domain [xmin, xmax]
 * (given as texts txmin, txmax for messages; gl: their line). */
static void initial_checks(ctx *c, double xmin, double xmax, const char *txmin,
                           const char *txmax, int gl)
{
  int ks = K("initial", "shape");
  int shape = c->seen[ks] ? c->choice[ks] : SL_INITIAL_STEP;
  char sname[32];
  deck_choice_word(deck_keys[ks].choices, shape, sname, sizeof sname);
  for (size_t i = 0; i < deck_nshape_keys; i++) {
    int k = K("initial", deck_shape_keys[i].key);
    int ok = (deck_shape_keys[i].shapes >> shape) & 1u;
    if (c->seen[k] && !ok) {
      char with[96] = "";
      for (int s = 0; s <= SL_INITIAL_RESTART; s++)
        if ((deck_shape_keys[i].shapes >> s) & 1u) {
          char w[32];
          deck_choice_word(deck_keys[ks].choices, s, w, sizeof w);
          strncat(with, with[0] ? " or " : "", sizeof with - strlen(with) - 1);
          strncat(with, w, sizeof with - strlen(with) - 1);
        }
      deck_fail(c, c->seen[k], "[initial] %s: expected only with shape = %s, got it with shape = "
           "%s%s", deck_keys[k].key, with, sname, c->seen[ks] ? "" : " (the default)");
    } else if (!c->seen[k] && ok && deck_shape_keys[i].required) {
      deck_fail(c, c->seen[ks] ? c->seen[ks] : DECK_NO_LINE,
           "[initial] %s: expected %s with shape = %s, got none", deck_keys[k].key,
           deck_kind_noun(deck_keys[k].kind), sname);
    }
  }
  int kx = K("initial", "x_step");
  if (shape == SL_INITIAL_STEP || shape == SL_INITIAL_SMOOTH_STEP) {
    double xs = c->seen[kx] ? c->val[kx] : deck_keys[kx].def;
    if (!(xmin < xs && xs < xmax)) {
      int l = later(gl == DECK_NO_LINE ? 0 : gl, c->seen[kx]);
      deck_fail(c, l ? l : DECK_NO_LINE,
           "[initial] x_step: expected a step inside the domain (xmin < x_step < xmax), "
           "got x_step = '%s', xmin = '%s', xmax = '%s'",
           c->seen[kx] ? c->given[kx] : deck_keys[kx].def_text, txmin, txmax);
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

static void deck_cross_checks(ctx *c)
{
  int ktype = K("substrate", "type"), kmu = K("substrate", "mu"), kE = K("substrate", "E"), ks0 = K("substrate", "s0");
  int rigid = c->seen[ktype] && c->choice[ktype] == SL_SUBSTRATE_RIGID;
  int has_sub = 0, has_sec[DECK_MAX_SECTIONS] = {0};
  for (int i = 0; i < c->nhdr; i++) {
    int s = deck_section_index(c->hdr[i].name);
    if (s >= 0) has_sec[s] = 1;
  }
  has_sub = has_sec[deck_section_index("substrate")];

  for (size_t s = 0; s < deck_nsections; s++)
    if (deck_sections[s].required && !has_sec[s])
      deck_fail(c, DECK_NO_LINE, "[%s]: expected a [%s] section, got none",
           deck_sections[s].name, deck_sections[s].name);

  /* [film]: required keys */
  for (size_t k = 0; k < deck_nkeys; k++)
    if (deck_keys[k].req == REQ_YES && !c->seen[k] &&
        has_sec[deck_section_index(deck_keys[k].section)])
      deck_fail(c, DECK_NO_LINE, "[%s] %s: expected a value (%s), got none",
           deck_keys[k].section, deck_keys[k].key, deck_kind_noun(deck_keys[k].kind));

  /* [substrate] */
  char w1[256], w2[256];
  if (rigid) {
    for (size_t k = 0; k < deck_nkeys; k++)
      if (!strcmp(deck_keys[k].section, "substrate") && (int)k != ktype && c->seen[k])
        deck_fail(c, c->seen[k],
             "[substrate] %s: not allowed with type = rigid (%s), got "
             "'%s = %s'",
             deck_keys[k].key, where(c, c->seen[ktype], w1, sizeof w1), deck_keys[k].key, c->given[k]);
  } else if (has_sub) {
    if (c->seen[kmu] && c->seen[kE])
      deck_fail(c, later(c->seen[kmu], c->seen[kE]),
           "[substrate] mu and E: expected one of the two (mu = E/3), got both "
           "(%s and %s)",
           where(c, c->seen[kmu], w1, sizeof w1), where(c, c->seen[kE], w2, sizeof w2));
    if (!c->seen[kmu] && !c->seen[kE])
      deck_fail(c, DECK_NO_LINE,
           "[substrate] mu or E: expected the shear modulus mu or Young's "
           "modulus E for an elastic substrate, got neither");
    if (!c->seen[ks0])
      deck_fail(c, DECK_NO_LINE,
           "[substrate] s0: expected the elastic layer thickness for an "
           "elastic substrate, got none");
  }

  /* [grid] */
  int kxmin = K("grid", "xmin"), kxmax = K("grid", "xmax");
  double xmin = c->seen[kxmin] ? c->val[kxmin] : deck_keys[kxmin].def;
  double xmax = c->seen[kxmax] ? c->val[kxmax] : deck_keys[kxmax].def;
  const char *txmin = c->seen[kxmin] ? c->given[kxmin] : deck_keys[kxmin].def_text;
  const char *txmax = c->seen[kxmax] ? c->given[kxmax] : deck_keys[kxmax].def_text;
  int gl = later(c->seen[kxmin], c->seen[kxmax]);
  if (!gl) gl = DECK_NO_LINE;
  if (!(xmin < xmax))
    deck_fail(c, gl, "[grid] xmin, xmax: expected xmin < xmax, got xmin = '%s', "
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
    deck_fail(c, later(c->seen[kout], l),
         "[time] outputs and first/last/count: expected one of the two forms, "
         "got both (%s and %s)",
         where(c, c->seen[kout], w1, sizeof w1), where(c, l, w2, sizeof w2));
  } else if (any_log) {
    int ks[3] = {kfirst, klast, kcount};
    for (int i = 0; i < 3; i++)
      if (!c->seen[ks[i]])
        deck_fail(c, DECK_NO_LINE,
             "[time] %s: expected first, last and count together, got no %s",
             deck_keys[ks[i]].key, deck_keys[ks[i]].key);
    if (c->seen[kfirst] && c->seen[klast] && c->seen[kcount]) {
      double a = c->val[kfirst], b = c->val[klast];
      long n = c->ival[kcount];
      if (!(a < b)) {
        deck_fail(c, later(c->seen[kfirst], c->seen[klast]),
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
            deck_fail(c, c->seen[kcount],
                 "[time] count: expected distinct log-spaced times, got %ld "
                 "times between %.17g s and %.17g s that coincide",
                 n, a, b);
            break;
          }
      }
    }
  } else if (!c->seen[kout] && has_sec[deck_section_index("time")]) {
    deck_fail(c, DECK_NO_LINE,
         "[time] outputs: expected 'outputs = <times>' or first, last and "
         "count, got none");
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
static void deck_physical_checks(ctx *c, const sl_params *p)
{
  int l_film = later(later(c->seen[K("film", "h1")], c->seen[K("film", "h2")]),
                     later(c->seen[K("film", "gamma")], c->seen[K("film", "eta")]));
  double h0 = sl_params_h0(p), cube = h0 * h0 * h0, rate = p->gamma * cube / p->eta;
  if (!(isfinite(rate) && rate >= DBL_MIN && isfinite(cube) && cube >= DBL_MIN)) {
    deck_fail(c, l_film ? l_film : DECK_NO_LINE,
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
    deck_fail(c, l ? l : DECK_NO_LINE,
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
      deck_fail(c, later(ks, c->seen[K("film", "gamma")]) ? later(ks, c->seen[K("film", "gamma")]) : DECK_NO_LINE,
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
      deck_fail(c, lt ? lt : DECK_NO_LINE,
           "[time] %s: expected output times up to %.0g relaxation times of the domain's "
           "longest mode, tau_L ~ 3 eta (L/pi)^4/(gamma h0^3) = %.3g s (after 40 tau_L = "
           "%.3g s the film is flat to double precision), got %.6g s = %.3g tau_L",
           c->seen[K("time", "outputs")] ? "outputs" : "last", MAX_RELAXATIONS, tau, 40.0 * tau, t,
           t / tau);
  }
}

static void deck_apply(const ctx *c, sl_params *p)
{
  for (size_t k = 0; k < deck_nkeys; k++) {
    if (!c->seen[k] || deck_keys[k].store == ST_NONE) continue;
    char *f = (char *)p + deck_keys[k].off;
    switch (deck_keys[k].store) {
    case ST_DOUBLE: *(double *)(void *)f = c->val[k]; break;
    case ST_INT: *(int *)(void *)f = (int)c->ival[k]; break;
    case ST_LONG: *(long *)(void *)f = c->ival[k]; break;
    case ST_PATH: snprintf(f, DECK_PATH_CAP, "%s", c->pathv[k]); break;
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
