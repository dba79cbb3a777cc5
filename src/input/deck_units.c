/*
 * deck_units.c - units of deck values (UDUNITS-2): the unit system, read once
 * per process; the factor of a unit to SI, which must be a pure scale
 * x -> a x (no offset, timestamp or logarithmic unit); and one value
 * "<number> <unit>" read into SI by the deck's rules (deck_quantity, and the
 * public sl_deck_parse_quantity for tools such as `compare --scale`).
 */
#include "sl_deck.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <udunits2.h>

#include "deck_internal.h"
#include "sl_error.h"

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

static ut_status why_product(const ut_unit *u, int count, const ut_unit *const *b, const int *pw,
                             void *a)
{
  (void)u, (void)count, (void)b, (void)pw, (void)a;
  return UT_SUCCESS;
}

static ut_status why_galilean(const ut_unit *u, double scale, const ut_unit *under, double offset,
                              void *a)
{
  (void)u, (void)under;
  scale_why *w = a;
  if (offset != 0.0)
    snprintf(w->why, w->n,
             "an offset unit: its zero is shifted by %.6g of the underlying "
             "unit",
             offset);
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
  snprintf(w->why, w->n, "a logarithmic unit (base %.6g): the number would be an exponent", base);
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
    snprintf(why, n, "its conversion is not a multiple: 0 -> %.6g, 1 -> %.6g, 2 -> %.6g", c0, c1,
             c2);
}

typedef enum { U_OK, U_UNKNOWN, U_DIMENSION, U_NOT_SCALE, U_NOMEM } unit_status;
typedef enum { NUM_OK, NUM_NONE, NUM_HEX, NUM_UNDERFLOW, NUM_NOT_FINITE } deck_num;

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

/* The deck's number grammar (sl_deck_number): strtod, but decimal only
 * (strtod also reads C99 hex floats, "0x10" = 16), finite, and not an
 * underflow. */
static deck_num read_number(const char *text, double *x, const char **end)
{
  const char *s = deck_skip_blank(text);
  char *e;
  errno = 0;
  double v = strtod(s, &e);
  *end = e;
  if (e == s) return NUM_NONE;
  const char *digits = s + (*s == '+' || *s == '-');
  if (digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) return NUM_HEX;
  if (errno == ERANGE && isfinite(v) && fabs(v) < 1.0) return NUM_UNDERFLOW;
  if (!isfinite(v) || errno == ERANGE) return NUM_NOT_FINITE;
  *x = v;
  return NUM_OK;
}

int sl_deck_number(const char *text, double *x, const char **end, const char **why)
{
  double v = 0.0;
  const char *e = text;
  deck_num st = text ? read_number(text, &v, &e) : NUM_NONE;
  static const char *const whys[] = {"", "not a number", "hexadecimal",
                                     "it underflows double precision", "not finite"};
  if (end) *end = e;
  if (why) *why = whys[st];
  if (st != NUM_OK) return -1;
  *x = v;
  return 0;
}

/* deck_quantity (deck_internal.h): one value "<number> <unit>" into SI. */
int deck_quantity(ut_system *sys, const char *subject, const char *noun, const char *example,
                  const char *si, const char *item, double *out, char *msg, size_t nmsg)
{
  char shown[DECK_SHOWN + 48], ushown[DECK_SHOWN + 48];
  const char *got = deck_shown(item, shown, sizeof shown); /* the echo */
  const char *end;
  double x = 0.0;
  int dimensional = si[0] != '\0';
  switch (read_number(item, &x, &end)) {
  case NUM_HEX:
    snprintf(msg, nmsg, "%s: expected a decimal number, got '%s' (hexadecimal)", subject, got);
    return -1;
  case NUM_NONE:
    if (dimensional)
      snprintf(msg, nmsg, "%s: expected %s: a number and a unit (e.g. '%s'), got '%s'", subject,
               noun, example, got);
    else
      snprintf(msg, nmsg, "%s: expected %s, got '%s'", subject, noun, got);
    return -1;
  case NUM_UNDERFLOW:
    snprintf(msg, nmsg,
             "%s: expected a number of at least %.3g in magnitude, "
             "got '%s' (it underflows double precision)",
             subject, DBL_MIN, got);
    return -1;
  case NUM_NOT_FINITE:
    snprintf(msg, nmsg, "%s: expected a finite number, got '%s'", subject, got);
    return -1;
  case NUM_OK:
    break;
  }
  const char *u = deck_skip_blank(end);
  if (!dimensional) {
    if (*u) {
      snprintf(msg, nmsg, "%s: expected %s without a unit, got '%s'", subject, noun, got);
      return -1;
    }
    *out = x;
    return 0;
  }
  if (!*u) {
    snprintf(msg, nmsg, "%s: expected %s with a unit (e.g. '%s'), got '%s' (no unit)", subject,
             noun, example, got);
    return -1;
  }
  char ubuf[4 * DECK_MAX_LINE];
  if (strlen(u) >= sizeof ubuf) {
    snprintf(msg, nmsg, "%s: expected a unit of a few characters, got %zu", subject, strlen(u));
    return -1;
  }
  snprintf(ubuf, sizeof ubuf, "%s", u);
  ut_trim(ubuf, UT_UTF8);
  double mul = 1.0, div = 1.0;
  char why[160];
  switch (unit_factor(sys, ubuf, si, &mul, &div, why, sizeof why)) {
  case U_NOMEM:
    return -2; /* si always parses */
  case U_UNKNOWN:
    snprintf(msg, nmsg,
             "%s: expected %s with a unit (e.g. '%s'), got '%s' "
             "(unknown unit '%s')",
             subject, noun, example, got, deck_shown(ubuf, ushown, sizeof ushown));
    return -1;
  case U_DIMENSION: {
    char note[sizeof ubuf + 200] = "";
    if (why[0])
      snprintf(note, sizeof note, " ('%s' is %s)", deck_shown(ubuf, ushown, sizeof ushown), why);
    snprintf(msg, nmsg, "%s: expected %s (a unit convertible to %s), got '%s'%s", subject, noun, si,
             got, note);
    return -1;
  }
  case U_NOT_SCALE:
    snprintf(msg, nmsg,
             "%s: expected %s in a unit that is a multiple of %s (e.g. '%s'), "
             "got '%s' ('%s' is %s)",
             subject, noun, si, example, got, deck_shown(ubuf, ushown, sizeof ushown), why);
    return -1;
  case U_OK:
    break;
  }
  *out = x * mul / div;
  if (!isfinite(*out)) {
    snprintf(msg, nmsg, "%s: expected a finite value, got '%s'", subject, got);
    return -1;
  }
  if (*out != 0.0 && fabs(*out) < DBL_MIN) {
    /* '1e-300 fm' is 1e-315 m, subnormal: > 0 but zero for the solver */
    snprintf(msg, nmsg,
             "%s: expected a value of at least %.3g %s in magnitude, "
             "got '%s' (%.3g %s, below double precision's normal range)",
             subject, DBL_MIN, si, got, *out, si);
    return -1;
  }
  return 0;
}

/* The UDUNITS-2 database, read once per process: ut_read_xml parses several
 * XML files (16 ms here, 75 ms under ASan), which dominated a `check` and
 * throttled fuzzing to ~10 decks/s.  Freed by sl_deck_finalize(). */
static ut_system *cached_units;

ut_system *deck_units_system(void)
{
  if (!cached_units) cached_units = ut_read_xml(NULL);
  return cached_units;
}

/* Is u one plain unit name: ASCII letters and the micro and angstrom signs
 * (a prefix and a name, "nm", "µm", "angstrom"), nothing else?  A number
 * ("10 nm"), a blank ("nm sr"), an operator ("nm/rad", "nm.rad", "nm^1") or
 * a dimensionless factor would make a column's unit something else than
 * the length it names. */
static int plain_unit_name(const char *u)
{
  static const char *const signs[] = {"\xC2\xB5", "\xCE\xBC", "\xC3\x85", "\xE2\x84\xAB"};
  if (!*u) return 0;
  while (*u) {
    unsigned char b = (unsigned char)*u;
    if ((b >= 'a' && b <= 'z') || (b >= 'A' && b <= 'Z') || b == '_') {
      u++;
      continue;
    }
    size_t k = 0;
    for (size_t i = 0; i < sizeof signs / sizeof signs[0] && !k; i++)
      if (!strncmp(u, signs[i], strlen(signs[i]))) k = strlen(signs[i]);
    if (!k) return 0;
    u += k;
  }
  return 1;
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
  ut_system *sys = deck_units_system();
  int rc = SL_OK;
  if (!sys) {
    int st = (int)ut_get_status();
    ut_set_error_message_handler(old);
    SL_ERROR(SL_ERR_LIB, "cannot load the UDUNITS-2 unit database (ut_read_xml status %d)", st);
  }
  char w[160];
  switch (unit_factor(sys, ubuf, si, mul, div, w, sizeof w)) {
  case U_OK:
    why[0] = '\0';
    if (!plain_unit_name(ubuf)) { /* after UDUNITS' own reasons (offset, dimension) */
      rc = SL_ERR_INVALID;
      snprintf(why, nwhy,
               "'%s', which is not one plain unit name such as nm, um or angstrom "
               "(a number, blank or operator in it)",
               ubuf);
    }
    break;
  case U_NOMEM:
    rc = SL_ERR_NOMEM;
    snprintf(why, nwhy, "out of memory");
    break;
  case U_UNKNOWN:
    rc = SL_ERR_INVALID;
    snprintf(why, nwhy, "unknown unit '%s'", ubuf);
    break;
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

int sl_deck_parse_quantity(const char *where, const char *text, const char *si_unit, double *si)
{
  if (!where || !text || !si_unit || !si)
    SL_ERROR(SL_ERR_INVALID, "sl_deck_parse_quantity: NULL argument");
  const key_def *d = deck_key_of_unit(si_unit);
  if (!d)
    SL_ERROR(SL_ERR_INVALID,
             "sl_deck_parse_quantity: '%s' is not the SI unit of a deck "
             "quantity",
             si_unit);
  ut_error_message_handler old = ut_set_error_message_handler(ut_ignore);
  ut_system *sys = deck_units_system();
  if (!sys) {
    int st = (int)ut_get_status();
    ut_set_error_message_handler(old);
    SL_ERROR(SL_ERR_LIB, "%s: cannot load the UDUNITS-2 unit database (ut_read_xml status %d)",
             where, st);
  }
  char msg[1536];
  double v = 0.0;
  int rc = deck_quantity(sys, where, deck_kind_noun(d->kind), deck_kind_example(d->kind), si_unit,
                         text, &v, msg, sizeof msg);
  ut_set_error_message_handler(old);
  if (rc == -2) SL_ERROR(SL_ERR_NOMEM, "%s: out of memory", where);
  if (rc) SL_ERROR(SL_ERR_DECK, "%s", msg);
  *si = v;
  return SL_OK;
}
