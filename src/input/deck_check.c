/*
 * deck_check.c - steps 4 and 5 of loading a deck, once every entry is
 * converted: the rules over several keys (required sections and keys, mu or
 * E, a rigid substrate's keys, the domain, the two forms of output times,
 * the keys of each [initial] shape), the values applied to sl_params, and the
 * physical scales (combinations of valid values that overflow the solvers'
 * doubles or leave the model).  rtol = auto is applied here with the rule
 * of sl_grid_error.h, which owns it.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "deck_internal.h"
#include "sl_deck.h"
#include "sl_grid_error.h"

/* ----------------------------------------- step 4: checks over several keys */

static int later(int a, int b) { return a > b ? a : b; }

/* The run's [grid] order: the deck's, or the default, 4 (the checks of step
 * 4 and deck_apply). */
static long effective_order(const ctx *c)
{
  int kord = K("grid", "order");
  return c->seen[kord] ? c->ival[kord] : (long)deck_keys[kord].def;
}

/* [initial]: keys for the shape, and a step inside the domain [xmin, xmax]
 * (given as texts txmin, txmax for messages; gl: their line). */
static void initial_checks(ctx *c, double xmin, double xmax, const char *txmin, const char *txmax,
                           int gl)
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
      deck_fail(c, c->seen[k],
                "[initial] %s: expected only with shape = %s, got it with shape = "
                "%s%s",
                deck_keys[k].key, with, sname, c->seen[ks] ? "" : " (the default)");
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
  char shown[DECK_SHOWN + 48];
  if (c->nsets && line > c->nlines)
    snprintf(buf, n, "--set %s", deck_shown(c->sets[line - c->nlines - 1], shown, sizeof shown));
  else
    snprintf(buf, n, "line %d", line);
  return buf;
}

/* The line to blame for a missing key that the key given at line asks for:
 * that line when it is a --set's (the set made the deck incomplete, so the
 * message names it), else the whole file (DECK_NO_LINE). */
static int set_or_file(const ctx *c, int line)
{
  return c->nsets && line > c->nlines ? line : DECK_NO_LINE;
}

void deck_cross_checks(ctx *c)
{
  int ktype = K("substrate", "type"), kmu = K("substrate", "mu"), kE = K("substrate", "E"),
      ks0 = K("substrate", "s0");
  int rigid = c->seen[ktype] && c->choice[ktype] == SL_SUBSTRATE_RIGID;
  int has_sub = 0, has_sec[DECK_MAX_SECTIONS] = {0};
  for (int i = 0; i < c->nhdr; i++) {
    int s = deck_section_index(c->hdr[i].name);
    if (s >= 0) has_sec[s] = 1;
  }
  has_sub = has_sec[deck_section_index("substrate")];

  for (size_t s = 0; s < deck_nsections; s++)
    if (deck_sections[s].required && !has_sec[s])
      deck_fail(c, DECK_NO_LINE, "[%s]: expected a [%s] section, got none", deck_sections[s].name,
                deck_sections[s].name);

  /* [film]: required keys */
  for (size_t k = 0; k < deck_nkeys; k++)
    if (deck_keys[k].req == REQ_YES && !c->seen[k] &&
        has_sec[deck_section_index(deck_keys[k].section)])
      deck_fail(c, DECK_NO_LINE, "[%s] %s: expected a value (%s), got none", deck_keys[k].section,
                deck_keys[k].key, deck_kind_noun(deck_keys[k].kind));

  /* [substrate] */
  char w1[256], w2[256];
  if (rigid) {
    for (size_t k = 0; k < deck_nkeys; k++)
      if (!strcmp(deck_keys[k].section, "substrate") && (int)k != ktype && c->seen[k])
        deck_fail(c, c->seen[k],
                  "[substrate] %s: not allowed with type = rigid (%s), got "
                  "'%s = %s'",
                  deck_keys[k].key, where(c, c->seen[ktype], w1, sizeof w1), deck_keys[k].key,
                  c->given[k]);
  } else if (has_sub) {
    if (c->seen[kmu] && c->seen[kE])
      deck_fail(
          c, later(c->seen[kmu], c->seen[kE]),
          "[substrate] mu and E: expected one of the two (mu = E/(2 (1 + poisson))), got both "
          "(%s and %s)",
          where(c, c->seen[kmu], w1, sizeof w1), where(c, c->seen[kE], w2, sizeof w2));
    if (!c->seen[kmu] && !c->seen[kE])
      deck_fail(c, set_or_file(c, c->seen[ktype]),
                "[substrate] mu or E: expected the shear modulus mu or Young's "
                "modulus E for an elastic substrate, got neither");
    if (!c->seen[ks0])
      deck_fail(c, set_or_file(c, c->seen[ktype]),
                "[substrate] s0: expected the elastic layer thickness for an "
                "elastic substrate, got none");
  }

  /* [substrate] poisson < 0.5: the lubrication drag is ill-posed on a
   * compressible layer (docs/model.md §4, "A compressible layer") */
  int kpo = K("substrate", "poisson"), kdr = K("model", "drag"), kliq = K("model", "liquid");
  if (!rigid && c->seen[kpo] && c->val[kpo] < 0.5 &&
      !(c->seen[kliq] && c->choice[kliq] == SL_LIQUID_STOKES) &&
      !(c->seen[kdr] && c->choice[kdr] == SL_DRAG_OFF))
    deck_fail(c, later(c->seen[kpo], c->seen[kdr]),
              "[substrate] poisson = %s: expected [model] drag = off with a compressible layer "
              "and the lubrication liquid, got drag = %s%s (the surface of a compressible layer "
              "moves toward a load, i k_s~ < 0, and the drag h0 du_s/dt then makes the modes "
              "with lambda h0 beyond about 2 (1 - nu)/(1 - 2 nu) grow, where lubrication does "
              "not hold: docs/model.md §4); or [model] liquid = stokes with `softlevel linear`",
              c->given[kpo], c->seen[kdr] ? c->given[kdr] : "nonlinear",
              c->seen[kdr] ? "" : " (the default)");

  /* [grid] */
  int kxmin = K("grid", "xmin"), kxmax = K("grid", "xmax");
  double xmin = c->seen[kxmin] ? c->val[kxmin] : deck_keys[kxmin].def;
  double xmax = c->seen[kxmax] ? c->val[kxmax] : deck_keys[kxmax].def;
  const char *txmin = c->seen[kxmin] ? c->given[kxmin] : deck_keys[kxmin].def_text;
  const char *txmax = c->seen[kxmax] ? c->given[kxmax] : deck_keys[kxmax].def_text;
  int gl = later(c->seen[kxmin], c->seen[kxmax]);
  if (!gl) gl = DECK_NO_LINE;
  if (!(xmin < xmax))
    deck_fail(c, gl,
              "[grid] xmin, xmax: expected xmin < xmax, got xmin = '%s', "
              "xmax = '%s'",
              txmin, txmax);
  else
    initial_checks(c, xmin, xmax, txmin, txmax, gl);
  /* [grid] order and the fourth-order scheme's limits */
  int kord = K("grid", "order");
  int kly = K("grid", "initial_layer"), ksh = K("initial", "shape");
  long ord = effective_order(c);
  const char *dflt = c->seen[kord] ? "" : " (the default)";
  if (ord != 2 && ord != 4)
    deck_fail(c, c->seen[kord], "[grid] order: expected 2 or 4, got '%s'", c->given[kord]);
  { /* [model] curvature = full: not with the nonlinear wall shear (docs/model.md §15) */
    int kcv = K("model", "curvature"), kws = K("model", "wall_shear");
    if (c->seen[kcv] && c->choice[kcv] == SL_CURVATURE_FULL && c->seen[kws] &&
        c->choice[kws] == SL_WALL_SHEAR_NONLINEAR)
      deck_fail(c, later(c->seen[kws], c->seen[kcv]),
                "[model] curvature = full: expected wall_shear = off or linear with the full "
                "curvature (the nonlinear wall shear's implicit pressure has the linear "
                "curvature only), got wall_shear = nonlinear");
  }
  if (c->seen[kly] && c->ival[kly] > 1 &&
      (ord != 4 || (c->seen[ksh] && c->choice[ksh] != SL_INITIAL_STEP)))
    deck_fail(c, c->seen[kly],
              "[grid] initial_layer = %s: expected only with order = 4 and shape = step (it is the "
              "fourth-order start of the sharp step), got order = %ld%s, shape = %s",
              c->given[kly], ord, dflt, c->seen[ksh] ? c->given[ksh] : "step");

  /* the layer's response time (docs/model.md §14) */
  int kresp = K("substrate", "response"), klay = K("initial", "layer");
  int viscous = c->seen[kresp] && c->choice[kresp] == SL_RESPONSE_VISCOUS;
  if (viscous && !(c->seen[kliq] && c->choice[kliq] == SL_LIQUID_STOKES))
    deck_fail(c, c->seen[kresp],
              "[substrate] response = viscous: expected [model] liquid = stokes (with "
              "`softlevel linear`), got liquid = %s%s: the layer's viscous loading, of relative "
              "order (lambda h0)^5, is beyond the lubrication model's own order",
              c->seen[kliq] ? c->given[kliq] : "lubrication",
              c->seen[kliq] ? "" : " (the default)");
  if (c->seen[klay] && c->choice[klay] == SL_LAYER_UNDEFORMED && !viscous)
    deck_fail(c, c->seen[klay],
              "[initial] layer = undeformed: expected [substrate] response = viscous (an "
              "instantaneous layer is in equilibrium with the pressure from t = 0+), got "
              "response = %s",
              c->seen[kresp] ? c->given[kresp] : "instantaneous (the default)");

  /* [time] */
  int kout = K("time", "outputs"), kfirst = K("time", "first"), klast = K("time", "last"),
      kcount = K("time", "count");
  int any_log = c->seen[kfirst] || c->seen[klast] || c->seen[kcount];
  if (c->seen[kout] && any_log) {
    int l = c->seen[kfirst] ? c->seen[kfirst] : c->seen[klast] ? c->seen[klast] : c->seen[kcount];
    deck_fail(c, later(c->seen[kout], l),
              "[time] outputs and first/last/count: expected one of the two forms, "
              "got both (%s and %s)",
              where(c, c->seen[kout], w1, sizeof w1), where(c, l, w2, sizeof w2));
  } else if (any_log) {
    int ks[3] = {kfirst, klast, kcount};
    int cause = set_or_file(c, later(later(c->seen[kfirst], c->seen[klast]), c->seen[kcount]));
    for (int i = 0; i < 3; i++)
      if (!c->seen[ks[i]])
        deck_fail(c, cause, "[time] %s: expected first, last and count together, got no %s",
                  deck_keys[ks[i]].key, deck_keys[ks[i]].key);
    if (c->seen[kfirst] && c->seen[klast] && c->seen[kcount]) {
      double a = c->val[kfirst], b = c->val[klast];
      long n = c->ival[kcount];
      if (!(a < b)) {
        deck_fail(c, later(c->seen[kfirst], c->seen[klast]),
                  "[time] first, last: expected first < last, got first = '%s', "
                  "last = '%s'",
                  c->given[kfirst], c->given[klast]);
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

  /* [solver] accuracy chooses the cells and rtol itself (sl_accuracy.h): a
   * deck that also gives them states the resolution twice, and a restart
   * continues a result on its own grid */
  int kacc = K("solver", "accuracy");
  if (c->seen[kacc]) {
    int kc = K("grid", "cells"), kr = K("solver", "rtol"), ksh = K("initial", "shape");
    if (c->seen[kc])
      deck_fail(c, later(c->seen[kacc], c->seen[kc]),
                "[solver] accuracy and [grid] cells: expected one of the two (accuracy "
                "chooses the cells), got both (%s and %s)",
                where(c, c->seen[kacc], w1, sizeof w1), where(c, c->seen[kc], w2, sizeof w2));
    if (c->seen[kr] && !isnan(c->val[kr]))
      deck_fail(c, later(c->seen[kacc], c->seen[kr]),
                "[solver] accuracy and rtol: expected rtol = auto or no rtol with accuracy "
                "(accuracy chooses rtol), got rtol = '%s' (%s)",
                c->given[kr], where(c, c->seen[kr], w1, sizeof w1));
    if (c->seen[ksh] && c->choice[ksh] == SL_INITIAL_RESTART)
      deck_fail(c, later(c->seen[kacc], c->seen[ksh]),
                "[solver] accuracy: expected a start the pilot grids can make (step, "
                "smooth_step, profile), got shape = restart, which continues a result on its "
                "own grid (give [grid] cells and rtol instead)");
  }

  /* the dense series: all three keys or none, first < last <= last output */
  int sk[3] = {K("time", "series_first"), K("time", "series_last"), K("time", "series_count")};
  if (c->seen[sk[0]] || c->seen[sk[1]] || c->seen[sk[2]]) {
    int cause = set_or_file(c, later(later(c->seen[sk[0]], c->seen[sk[1]]), c->seen[sk[2]]));
    for (int i = 0; i < 3; i++)
      if (!c->seen[sk[i]])
        deck_fail(c, cause,
                  "[time] %s: expected series_first, series_last and series_count together, "
                  "got no %s",
                  deck_keys[sk[i]].key, deck_keys[sk[i]].key);
    if (c->seen[sk[0]] && c->seen[sk[1]] && c->seen[sk[2]]) {
      double a = c->val[sk[0]], b = c->val[sk[1]];
      double tl = c->ntimes ? c->times[c->ntimes - 1] : NAN;
      if (!(a < b))
        deck_fail(c, later(c->seen[sk[0]], c->seen[sk[1]]),
                  "[time] series_first, series_last: expected series_first < series_last, got "
                  "series_first = '%s', series_last = '%s'",
                  c->given[sk[0]], c->given[sk[1]]);
      else if (c->ntimes && !(b <= tl))
        deck_fail(c, c->seen[sk[1]],
                  "[time] series_last: expected a time <= the last output time %.17g s, got "
                  "'%s'",
                  tl, c->given[sk[1]]);
    }
  }
}

/* ------------------------------------------------ step 5: physical scales */

/* The relaxation time of the longest mode of the domain (s), l = pi/L with
 * L = xmax - xmin: tau_L = 1/W(l), W = gamma h0^3 l^4/(3 eta) slowed by the
 * substrate by at most 1 + (l l_e)^4 + gamma l/(2 mu) (the thin-layer and
 * half-space limits of gamma l^2 k~/mu, added), and never below the
 * deep-liquid Stokes time 2 eta/(gamma l).  After 40 tau_L the step has
 * decayed to e^-40 = 4e-18 of h2: the film is flat to double precision. */
static double relaxation_time(const sl_params *p)
{
  double l = 3.14159265358979323846 / (p->xmax - p->xmin);
  double le = sl_params_elastic_range(p), l4 = l * l * l * l;
  double slow = 1.0;
  if (p->substrate == SL_SUBSTRATE_ELASTIC)
    slow += l4 * le * le * le * le + p->gamma * l / (2.0 * p->mu);
  double lub = 3.0 * slow / (sl_params_capillary_rate(p) * l4);
  return fmax(lub, 2.0 * p->eta / (p->gamma * l));
}

/* Output times beyond this many tau_L are refused: the film stopped changing
 * long before, and CVODE would spend max_steps steps on nothing. */
#define MAX_RELAXATIONS 1e6

/* Values each in range whose combination leaves the model or double
 * precision: a deck `check` passes must not end in a library failure. */
void deck_physical_checks(ctx *c, const sl_params *p)
{
  int l_film = later(later(c->seen[K("film", "h1")], c->seen[K("film", "h2")]),
                     later(c->seen[K("film", "gamma")], c->seen[K("film", "eta")]));
  double h0 = sl_params_h0(p), cube = h0 * h0 * h0, rate = sl_params_capillary_rate(p);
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
    int ks = later(later(c->seen[K("substrate", "mu")], c->seen[K("substrate", "E")]),
                   c->seen[K("substrate", "s0")]);
    if (!(isfinite(le) && le >= DBL_MIN && isfinite(b) && b >= DBL_MIN)) {
      deck_fail(c,
                later(ks, c->seen[K("film", "gamma")]) ? later(ks, c->seen[K("film", "gamma")])
                                                       : DECK_NO_LINE,
                "[substrate] mu, s0: expected an elastic range l_e = (gamma s0^3/(3 mu))^(1/4) "
                "and a length gamma/(2 mu) that are finite doubles of normal size, got "
                "l_e = %.3g m, gamma/(2 mu) = %.3g m",
                le, b);
      return;
    }
  }
  if (p->n_outputs > 0) {
    double tau = relaxation_time(p), t = p->t_out[p->n_outputs - 1];
    int lt =
        c->seen[K("time", "outputs")] ? c->seen[K("time", "outputs")] : c->seen[K("time", "last")];
    if (!(t <= MAX_RELAXATIONS * tau))
      deck_fail(c, lt ? lt : DECK_NO_LINE,
                "[time] %s: expected output times up to %.0g relaxation times of the domain's "
                "longest mode, tau_L ~ 3 eta (L/pi)^4/(gamma h0^3) = %.3g s (after 40 tau_L = "
                "%.3g s the film is flat to double precision), got %.6g s = %.3g tau_L",
                c->seen[K("time", "outputs")] ? "outputs" : "last", MAX_RELAXATIONS, tau,
                40.0 * tau, t, t / tau);
  }
}

void deck_apply(const ctx *c, sl_params *p)
{
  for (size_t k = 0; k < deck_nkeys; k++)
    if (c->seen[k]) deck_store(p, k, c->val[k], c->ival[k], c->pathv[k]);
  int k;
  if (c->seen[k = K("initial", "shape")]) p->initial = (sl_initial_shape)c->choice[k];
  if (c->seen[k = K("substrate", "type")]) p->substrate = (sl_substrate)c->choice[k];
  if (c->seen[k = K("model", "mobility")]) p->mobility = (sl_mobility)c->choice[k];
  if (c->seen[k = K("model", "drag")]) p->drag = (sl_drag)c->choice[k];
  if (c->seen[k = K("model", "liquid")]) p->liquid = (sl_liquid)c->choice[k];
  if (c->seen[k = K("model", "wall_shear")]) p->wall_shear = (sl_wall_shear)c->choice[k];
  /* the layer's response time: undeformed by default with viscous */
  if (c->seen[k = K("substrate", "response")]) p->response = (sl_response)c->choice[k];
  p->layer = p->response == SL_RESPONSE_VISCOUS ? SL_LAYER_UNDEFORMED : SL_LAYER_RELAXED;
  if (c->seen[k = K("initial", "layer")]) p->layer = (sl_layer_start)c->choice[k];
  if (c->seen[k = K("model", "shear_screening")])
    p->shear_screening = (sl_shear_screening)c->choice[k];
  if (c->seen[k = K("model", "curvature")]) p->curvature = (sl_curvature)c->choice[k];
  p->order = (int)effective_order(c);
  if (c->seen[k = K("solver", "jtimes")]) p->jtimes_dq = c->choice[k];
  if (c->seen[k = K("substrate", "E")]) p->mu = sl_params_shear_modulus(c->val[k], p->poisson);
  if (p->substrate == SL_SUBSTRATE_RIGID) p->mu = p->s0 = 0.0;
  p->n_outputs = c->ntimes;
  p->t_out = c->times;
  /* rtol = auto, given or by default: from the grid, now that it is known */
  p->rtol_auto = isnan(p->rtol);
  if (p->rtol_auto) p->rtol = sl_grid_error_auto_rtol(p);
}
