/*
 * deck_keys.c - the deck's key table, the one owner of every deck key:
 * its section, name, kind (unit dimension), SI unit, whether it is required,
 * default, allowed range, choices, where it is stored in sl_params and its
 * line of help.  The parser (deck.c), the checks (deck_check.c), --help and
 * the echo of the effective deck (deck_report.c) all read it from here.
 * A new key is one row here (plus, for a key that others depend on, its
 * rule in deck_check.c).
 */
#include "sl_deck.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "deck_internal.h"

#define OFF(f) offsetof(sl_params, f)
#define INF INFINITY

const key_def deck_keys[] = {
    {"film", "h1", K_LENGTH, "m", REQ_YES, 0, "required", 0, INF, 1, 1, NULL, ST_DOUBLE, OFF(h1),
     "liquid thickness on the thin side (x < 0)"},
    {"film", "h2", K_LENGTH, "m", REQ_YES, 0, "required", 0, INF, 1, 1, NULL, ST_DOUBLE, OFF(h2),
     "step height; the thick side is h1 + h2"},
    {"film", "gamma", K_TENSION, "N/m", REQ_YES, 0, "required", 0, INF, 1, 1, NULL, ST_DOUBLE,
     OFF(gamma), "liquid-air surface tension"},
    {"film", "eta", K_VISCOSITY, "Pa s", REQ_YES, 0, "required", 0, INF, 1, 1, NULL, ST_DOUBLE,
     OFF(eta), "liquid viscosity"},

    {"substrate", "type", K_CHOICE, "", REQ_NO, 0, "elastic", NAN, NAN, 0, 0, "elastic|rigid",
     ST_NONE, 0, "elastic layer bonded to a rigid base, or rigid"},
    {"substrate", "mu", K_PRESSURE, "Pa", REQ_ELASTIC, 0, "required if elastic (or E)", 0, INF, 1,
     1, NULL, ST_DOUBLE, OFF(mu), "shear modulus of the layer; give mu or E, never both"},
    {"substrate", "E", K_PRESSURE, "Pa", REQ_ELASTIC, 0, "required if elastic (or mu)", 0, INF, 1,
     1, NULL, ST_NONE, 0, "Young's modulus of the layer, mu = E/(2 (1 + poisson))"},
    {"substrate", "s0", K_LENGTH, "m", REQ_ELASTIC, 0, "required if elastic", 0, INF, 1, 1, NULL,
     ST_DOUBLE, OFF(s0), "elastic layer thickness"},
    {"substrate", "poisson", K_REAL, "", REQ_NO, 0.5, "0.5", 0, 0.5, 0, 0, NULL, ST_DOUBLE,
     OFF(poisson),
     "Poisson's ratio of the layer, 0 to 0.5 (0.5: incompressible; < 0.5: drag = off)"},
    /* the layer's response time (docs/model.md §14) */
    {"substrate", "response", K_CHOICE, "", REQ_NO, 0, "instantaneous", NAN, NAN, 0, 0,
     "instantaneous|viscous", ST_NONE, 0,
     "the layer follows the pressure at once (the paper) | viscous: T = eta/mu kept (stokes)"},

    {"model", "mobility", K_CHOICE, "", REQ_NO, 0, "nonlinear", NAN, NAN, 0, 0, "nonlinear|linear",
     ST_NONE, 0, "nonlinear: (h0+Delta)^3 | linear: h0^3"},
    {"model", "drag", K_CHOICE, "", REQ_NO, 0, "nonlinear", NAN, NAN, 0, 0, "nonlinear|linear|off",
     ST_NONE, 0, "substrate drag: (h0+Delta) du_s/dt | h0 du_s/dt | off"},
    {"model", "liquid", K_CHOICE, "", REQ_NO, 0, "lubrication", NAN, NAN, 0, 0,
     "lubrication|stokes", ST_NONE, 0, "liquid model"},
    {"model", "wall_shear", K_CHOICE, "", REQ_NO, 0, "off", NAN, NAN, 0, 0, "off|linear|nonlinear",
     ST_NONE, 0, "liquid's shear on the solid: none | -h0 dp/dx | -(h0+Delta) dp/dx"},
    {"model", "shear_screening", K_CHOICE, "", REQ_NO, 0, "quartic", NAN, NAN, 0, 0,
     "quartic|quadratic|stokes", ST_NONE, 0,
     "wall shear's screening, X = sigma h0: X/(1+X^4) | X/(1+X^2) | X cosh X/(cosh^2 X + X^2)"},
    {"model", "curvature", K_CHOICE, "", REQ_NO, 0, "small_slope", NAN, NAN, 0, 0,
     "small_slope|full", ST_NONE, 0,
     "capillary pressure: -gamma h'' | -gamma (h'/sqrt(1 + h'^2))' (docs/model.md §15)"},

    {"initial", "shape", K_CHOICE, "", REQ_NO, 0, "step", NAN, NAN, 0, 0,
     "step|smooth_step|profile|restart", ST_NONE, 0,
     "the liquid at t = 0: sharp step | tanh step | CSV profile (file) | a result (from)"},
    {"initial", "x_step", K_LENGTH, "m", REQ_NO, 0, "0 um", NAN, NAN, 0, 0, NULL, ST_DOUBLE,
     OFF(x_step), "step position, xmin < x_step < xmax (step, smooth_step; restart: observables)"},
    {"initial", "width", K_LENGTH, "m", REQ_SHAPE, 0, "required if smooth_step", 0, INF, 1, 1, NULL,
     ST_DOUBLE, OFF(width), "smooth_step: thickness h1 + (h2/2)(1 + tanh((x - x_step)/width))"},
    {"initial", "file", K_PATH, "", REQ_SHAPE, 0, "required if profile", NAN, NAN, 0, 0, NULL,
     ST_PATH, OFF(initial_file),
     "profile: CSV 'x [unit],h [unit]' or 'x [unit],thickness [unit]' (docs/input.md)"},
    {"initial", "from", K_PATH, "", REQ_SHAPE, 0, "required if restart", NAN, NAN, 0, 0, NULL,
     ST_PATH, OFF(from_dir), "restart: a result directory of `softlevel run`"},
    {"initial", "from_time", K_TIME, "s", REQ_SHAPE, 0, "restart: its last complete time", 0, INF,
     0, 1, NULL, ST_DOUBLE, OFF(from_time),
     "restart: one of the result's output times to continue from"},
    /* the layer's response time (docs/model.md §14) */
    {"initial", "layer", K_CHOICE, "", REQ_NO, 0, "relaxed (undeformed with viscous)", NAN, NAN, 0,
     0, "relaxed|undeformed", ST_NONE, 0,
     "the layer at t = 0: in equilibrium with the pressure | undeformed (response = viscous)"},

    {"grid", "xmin", K_LENGTH, "m", REQ_NO, -20e-6, "-20 um", NAN, NAN, 0, 0, NULL, ST_DOUBLE,
     OFF(xmin), "left end of the domain, < xmax (and < x_step)"},
    {"grid", "xmax", K_LENGTH, "m", REQ_NO, 20e-6, "20 um", NAN, NAN, 0, 0, NULL, ST_DOUBLE,
     OFF(xmax), "right end of the domain (> x_step)"},
    {"grid", "cells", K_INT, "", REQ_NO, 2048, "2048", 16, 1048576, 0, 0, NULL, ST_LONG, OFF(cells),
     "number of finite-volume cells"},
    {"grid", "order", K_INT, "", REQ_NO, 4, "4", 2, 4, 0, 0, NULL, ST_INT, OFF(order),
     "order of the finite-volume scheme: 2 or 4 (sl_stencil.h)"},
    {"grid", "initial_layer", K_INT, "", REQ_NO, 1, "1 (none)", 1, 16, 0, 0, NULL, ST_INT,
     OFF(layer_refine),
     "order 4 from a step: run the first instants on a grid this many times finer (docs/input.md)"},

    {"time", "outputs", K_TIMES, "s", REQ_TIME, 0, "required (or first/last/count)", 0, INF, 1, 1,
     NULL, ST_NONE, 0, "output times, comma-separated, each with its unit, > 0, increasing"},
    {"time", "first", K_TIME, "s", REQ_TIME, 0, "instead of outputs", 0, INF, 1, 1, NULL, ST_NONE,
     0, "first output time of a log-spaced series"},
    {"time", "last", K_TIME, "s", REQ_TIME, 0, "instead of outputs", 0, INF, 1, 1, NULL, ST_NONE, 0,
     "last output time of a log-spaced series (> first)"},
    {"time", "count", K_INT, "", REQ_TIME, 0, "instead of outputs", 2, SL_MAX_OUTPUTS, 0, 0, NULL,
     ST_NONE, 0, "number of log-spaced outputs, both ends included"},
    {"time", "series_first", K_TIME, "s", REQ_NO, NAN, "none", 0, INF, 1, 1, NULL, ST_DOUBLE,
     OFF(series_first), "first of the log-spaced series.csv-only times (with series_last/count)"},
    {"time", "series_last", K_TIME, "s", REQ_NO, NAN, "none", 0, INF, 1, 1, NULL, ST_DOUBLE,
     OFF(series_last), "last series.csv-only time (> series_first, <= the last output)"},
    {"time", "series_count", K_INT, "", REQ_NO, 0, "0 (none)", 2, 1000000, 0, 0, NULL, ST_LONG,
     OFF(series_count),
     "log-spaced times, both ends included, of series.csv rows without profiles"},

    {"solver", "rtol", K_REAL_AUTO, "", REQ_NO, NAN, "auto", 1e-12, 1e-1, 0, 0, NULL, ST_DOUBLE,
     OFF(rtol), "CVODE relative tolerance; auto: balanced to the grid's error (docs/accuracy.md)"},
    {"solver", "accuracy", K_REAL, "", REQ_NO, NAN, "none", 1e-9, 0.1, 0, 0, NULL, ST_DOUBLE,
     OFF(accuracy),
     "error to meet, in h2: picks cells and rtol by pilot runs (not with [grid] cells, rtol)"},
    {"solver", "atol", K_LENGTH, "m", REQ_NO, 1e-15, "1e-6 nm", 0, INF, 1, 1, NULL, ST_DOUBLE,
     OFF(atol), "CVODE absolute tolerance on Delta"},
    {"solver", "maxl", K_INT, "", REQ_NO, 10, "10", 1, 100, 0, 0, NULL, ST_INT, OFF(maxl),
     "Krylov subspace size"},
    {"solver", "epslin", K_REAL, "", REQ_NO, 0.01, "0.01", 0, 1, 1, 0, NULL, ST_DOUBLE, OFF(epslin),
     "Krylov tolerance factor (CVodeSetEpsLin)"},
    {"solver", "prec_band", K_INT_AUTO, "", REQ_NO, SL_INT_AUTO, "auto", 0, 64, 0, 0, NULL, ST_INT,
     OFF(prec_band),
     "elastic half bandwidth of the preconditioner, or auto: from s0/dx (docs/model.md §10)"},
    {"solver", "max_steps", K_INT, "", REQ_NO, 100000, "100000", 1, INF, 0, 1, NULL, ST_LONG,
     OFF(max_steps), "CVODE steps allowed between two outputs"},
    {"solver", "inner_tol", K_REAL, "", REQ_NO, 1e-12, "1e-12", 1e-15, 1e-3, 0, 0, NULL, ST_DOUBLE,
     OFF(inner_tol), "relative tolerance of the drag inner solve"},
    {"solver", "jtimes", K_CHOICE, "", REQ_NO, 0, "approx", NAN, NAN, 0, 0, "approx|dq", ST_NONE, 0,
     "Krylov J v: approx = M0^-1 J_f v (4 transforms) | dq = difference quotient"},

    {"check", "tolerance", K_REAL, "", REQ_NO, 1e-3, "1e-3", 0, 1, 1, 0, NULL, ST_DOUBLE,
     OFF(check_tol), "`check`: an effect below this many h2 can be dropped (sl_scene.h)"},
};

const size_t deck_nkeys = sizeof deck_keys / sizeof deck_keys[0];
_Static_assert(sizeof deck_keys / sizeof deck_keys[0] <= DECK_MAX_KEYS,
               "raise DECK_MAX_KEYS in deck_internal.h");

const deck_section deck_sections[] = {{"film", 1}, {"substrate", 1}, {"model", 0},  {"initial", 0},
                                      {"grid", 0}, {"time", 1},      {"solver", 0}, {"check", 0}};

const size_t deck_nsections = sizeof deck_sections / sizeof deck_sections[0];
_Static_assert(sizeof deck_sections / sizeof deck_sections[0] <= DECK_MAX_SECTIONS,
               "raise DECK_MAX_SECTIONS in deck_internal.h");

int deck_key_index(const char *section, const char *key)
{
  for (size_t i = 0; i < deck_nkeys; i++)
    if (!strcmp(deck_keys[i].section, section) && !strcmp(deck_keys[i].key, key)) return (int)i;
  return -1;
}

int deck_section_index(const char *section)
{
  for (size_t i = 0; i < deck_nsections; i++)
    if (!strcmp(deck_sections[i].name, section)) return (int)i;
  return -1;
}

void deck_sections_text(char *buf, size_t n)
{
  if (!n) return;
  buf[0] = '\0';
  for (size_t j = 0; j < deck_nsections; j++) {
    size_t used = strlen(buf);
    snprintf(buf + used, n - used, "%s[%s]", j ? ", " : "", deck_sections[j].name);
  }
}

const char *deck_kind_noun(kind k)
{
  switch (k) {
  case K_LENGTH:
    return "a length";
  case K_TENSION:
    return "a surface tension";
  case K_VISCOSITY:
    return "a viscosity";
  case K_PRESSURE:
    return "a modulus (pressure)";
  case K_TIME:
    return "a time";
  case K_TIMES:
    return "a time";
  case K_REAL:
    return "a dimensionless number";
  case K_REAL_AUTO:
    return "a dimensionless number or 'auto'";
  case K_INT:
    return "an integer";
  case K_INT_AUTO:
    return "an integer or 'auto'";
  case K_CHOICE:
    return "one of";
  case K_PATH:
    return "a path";
  }
  return "a value";
}

const char *deck_kind_example(kind k)
{
  switch (k) {
  case K_LENGTH:
    return "120 nm";
  case K_TENSION:
    return "30 mN/m";
  case K_VISCOSITY:
    return "2.5e6 Pa s";
  case K_PRESSURE:
    return "25 kPa";
  case K_TIME:
    return "10 s";
  case K_TIMES:
    return "1 s, 10 min, 1 h";
  default:
    return "";
  }
}

/* "> 0", "in [1e-12, 0.1]", ">= 1", "" (no range). */
void deck_range_text(const key_def *d, char *buf, size_t n)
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

int deck_in_range(const key_def *d, double v)
{
  if (!isnan(d->lo) && (d->lo_open ? !(v > d->lo) : !(v >= d->lo))) return 0;
  if (!isnan(d->hi) && (d->hi_open ? !(v < d->hi) : !(v <= d->hi))) return 0;
  return 1;
}

const key_def *deck_key_of_unit(const char *si)
{
  for (size_t i = 0; i < deck_nkeys; i++) {
    kind k = deck_keys[i].kind;
    if (k != K_TIMES && k != K_INT && k != K_INT_AUTO && k != K_CHOICE && k != K_PATH &&
        !strcmp(deck_keys[i].unit, si))
      return &deck_keys[i];
  }
  return NULL;
}

/* Which [initial] keys go with which shape: each key of a shape-bound key is
 * refused with the other shapes; required ones are an error when missing. */
const deck_shape_key deck_shape_keys[] = {
    {"x_step", 1u << SL_INITIAL_STEP | 1u << SL_INITIAL_SMOOTH_STEP | 1u << SL_INITIAL_RESTART, 0},
    {"width", 1u << SL_INITIAL_SMOOTH_STEP, 1},
    {"file", 1u << SL_INITIAL_PROFILE, 1},
    {"from", 1u << SL_INITIAL_RESTART, 1},
    {"from_time", 1u << SL_INITIAL_RESTART, 0},
};
const size_t deck_nshape_keys = sizeof deck_shape_keys / sizeof deck_shape_keys[0];

void deck_store(sl_params *p, size_t k, double d, long i, const char *path)
{
  char *f = (char *)p + deck_keys[k].off;
  switch (deck_keys[k].store) {
  case ST_DOUBLE:
    *(double *)(void *)f = d;
    break;
  case ST_INT:
    *(int *)(void *)f = (int)i;
    break;
  case ST_LONG:
    *(long *)(void *)f = i;
    break;
  case ST_PATH:
    *(const char **)(void *)f = path;
    break;
  case ST_NONE:
    break;
  }
}

void sl_deck_defaults(sl_params *p)
{
  memset(p, 0, sizeof *p);
  for (size_t k = 0; k < deck_nkeys; k++) {
    int given = deck_keys[k].req == REQ_NO;
    double v = given ? deck_keys[k].def : NAN;
    /* the integer only for the integer kinds: a double key's default may be NaN */
    int integer = deck_keys[k].store == ST_INT || deck_keys[k].store == ST_LONG;
    deck_store(p, k, v, given && integer ? (long)v : 0, "");
  }
  p->substrate = SL_SUBSTRATE_ELASTIC;
  p->mobility = SL_MOBILITY_NONLINEAR;
  p->drag = SL_DRAG_NONLINEAR;
  p->liquid = SL_LIQUID_LUBRICATION;
  p->initial = SL_INITIAL_STEP;
  p->n_outputs = 0;
  p->t_out = NULL;
  p->deck_path = "";
  p->rtol_auto = 1; /* the table's default "auto", resolved by deck_apply */
}

/* The word number i of "a|b|c", into buf. */
void deck_choice_word(const char *choices, int i, char *buf, size_t n)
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
  static char words[DECK_MAX_KEYS][8][24];
  int k = section && key ? deck_key_index(section, key) : -1;
  if (k < 0 || deck_keys[k].kind != K_CHOICE || index < 0 || index >= 8) return "?";
  if (!words[k][index][0])
    deck_choice_word(deck_keys[k].choices, index, words[k][index], sizeof words[k][index]);
  return words[k][index];
}

const char *deck_kind_word(kind k)
{
  switch (k) {
  case K_LENGTH:
    return "length";
  case K_TENSION:
    return "tension";
  case K_VISCOSITY:
    return "viscosity";
  case K_PRESSURE:
    return "pressure";
  case K_TIME:
    return "time";
  case K_TIMES:
    return "times";
  case K_REAL:
    return "real";
  case K_REAL_AUTO:
    return "real|auto";
  case K_INT:
    return "integer";
  case K_INT_AUTO:
    return "integer|auto";
  case K_CHOICE:
    return "choice";
  case K_PATH:
    return "path";
  }
  return "?";
}
