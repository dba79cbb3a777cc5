/*
 * summary.c - summary.json from the parameters and a run's account
 * (sl_summary.h).  Every number is our own shortest round-trip text
 * (sl_format_shortest) put in as raw JSON text, so that a reader's strtod
 * gets back the very double: cJSON's
 * printer falls back from %1.15g to %1.17g only when a tolerant comparison
 * fails, which does not round-trip every double.
 */
#include "sl_summary.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cJSON.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_format.h"
#include "sl_grid_error.h"
#include "sl_precond.h"
#include "sl_text.h"

/* A number as JSON text.  JSON has no NaN or Inf: those become null.  The
 * text is our own (sl_format_shortest), put in as a raw item, because cJSON's printer only
 * falls back from %1.15g to %1.17g when a tolerant comparison fails, which
 * does not round-trip every double. */
static cJSON *json_num(double v)
{
  if (!isfinite(v)) return cJSON_CreateNull();
  char text[SL_FORMAT_SHORT_CAP];
  sl_format_shortest(text, v);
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

/* Every number below item as our own raw text (json_num): cJSON's
 * parser reads them exactly, its printer would not write them back so.
 * Returns -1 when out of memory. */
static int numbers_raw(cJSON *item)
{
  for (cJSON *c = item->child; c; c = c->next) {
    if (cJSON_IsNumber(c)) {
      cJSON *r = json_num(c->valuedouble);
      /* the member's name moves to the replacement (ViaPointer keeps none) */
      if (r && c->string && !(r->string = strdup(c->string))) {
        cJSON_Delete(r);
        return -1;
      }
      if (!r || !cJSON_ReplaceItemViaPointer(item, c, r)) {
        cJSON_Delete(r);
        return -1;
      }
      c = r;
    } else if (numbers_raw(c) < 0) {
      return -1;
    }
  }
  return 0;
}

/* "time_error": what set rtol (the deck's number, rtol = auto's law, or
 * [solver] accuracy) and CVODE's own estimate of its time error at each
 * output time (sl_run_info: the local error of its last step there, mapped
 * to h).  docs/accuracy.md: "rtol = auto and the run's own time error". */
static int add_time_error(cJSON *root, const sl_params *p, const sl_run_info *info)
{
  cJSON *te = cJSON_AddObjectToObject(root, "time_error");
  if (!te) return 1;
  int bad = 0;
  const char *rule = p->planned ? "accuracy" : p->rtol_auto ? "auto" : "deck";
  bad |= add_str(te, "rtol_rule", rule);
  bad |= add_num(te, "rtol", p->rtol);
  double eg = sl_grid_error(p, NULL);
  if (p->rtol_auto && !p->planned) {
    bad |= add_str(te, "law",
                   "rtol = 3 x the grid error law E = C (dx/w1)^q (src/model/grid_error.c, "
                   "constants fitted on the bench decks), held in [1e-10, 1e-3]");
    bad |= add_num(te, "law_grid_error_h2", eg);
  }
  bad |= add_str(te, "method",
                 "CVODE's estimated local error of its last step before each output time "
                 "(CVodeGetEstLocalErrors), mapped to h, max over x; wrms: its weighted RMS "
                 "norm with CVODE's weights (CVodeGetErrWeights; at most about 1 for an "
                 "accepted step); steps: since the previous output. A one-step error, not the "
                 "accumulated one; local_x_steps_h2, the steps' errors summed as if each were "
                 "the last's and none decayed, is a rough upper bound of it (docs/accuracy.md)");
  cJSON *arr = cJSON_AddArrayToObject(te, "outputs");
  if (!arr) return 1;
  double mx = NAN;
  for (size_t k = 0; k < info->n_time_error && k < p->n_outputs; k++) {
    double e = info->local_error_m[k] / p->h2;
    if (isfinite(e) && !(e <= mx)) mx = e;
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddItemToArray(arr, o)) {
      cJSON_Delete(o);
      return 1;
    }
    bad |= add_num(o, "t_s", p->t_out[k]);
    bad |= add_num(o, "local_error_h2", e);
    bad |= add_num(o, "wrms", info->local_error_wrms[k]);
    bad |= add_num(o, "steps", info->steps_between[k]);
    bad |= add_num(o, "local_x_steps_h2", e * info->steps_between[k]);
  }
  bad |= add_num(te, "max_local_error_h2", mx);
  return bad;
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
  /* valid UTF-8 whatever the path's bytes: those that are not UTF-8 become
   * U+FFFD, and then deck_hex holds the exact bytes */
  static char deck_utf8[SL_TEXT_CAP(SL_PATH_CAP)];
  if (sl_text_utf8(deck_utf8, sizeof deck_utf8, p->deck_path)) {
    bad |= add_str(root, "deck", p->deck_path);
  } else {
    static char hex[2 * SL_PATH_CAP + 1];
    size_t n = strlen(p->deck_path);
    for (size_t i = 0; i < n; i++)
      snprintf(hex + 2 * i, 3, "%02x", (unsigned)(unsigned char)p->deck_path[i]);
    hex[2 * n] = '\0';
    bad |= add_str(root, "deck", deck_utf8);
    bad |= add_str(root, "deck_hex", hex);
  }
  if (!strcmp(status, "running")) bad |= add_num(root, "pid", (double)getpid());
  bad |= add_num(root, "t_reached_s", info->t_reached_s);
  bad |= add_num(root, "t_start_s", info->t_start_s);
  if ((strcmp(status, "ok") != 0 && strcmp(status, "running") != 0) || info->cvode_flag != 0) {
    bad |= add_num(root, "cvode_flag", info->cvode_flag);
    bad |= add_str(root, "cvode_flag_name", info->cvode_flag_name);
  }
  bad |= add_num(root, "wall_s", info->wall_s);
  bad |= add_num(root, "cpu_s", info->cpu_s);
  bad |= add_num(root, "peak_rss_kB", (double)info->peak_rss_kb);

  cJSON *par = cJSON_AddObjectToObject(root, "parameters");
  if (!par)
    bad = 1;
  else {
    bad |= add_num(par, "h1_m", p->h1);
    bad |= add_num(par, "h2_m", p->h2);
    bad |= add_num(par, "h0_m", sl_params_h0(p));
    bad |= add_num(par, "gamma_N_per_m", p->gamma);
    bad |= add_num(par, "eta_Pa_s", p->eta);
    bad |= add_str(par, "substrate", sl_deck_choice_name("substrate", "type", (int)p->substrate));
    bad |= add_num(par, "mu_Pa", p->mu);
    bad |= add_num(par, "s0_m", p->s0);
    bad |= add_num(par, "poisson", p->poisson);
    /* `linear` solves the linearised equation whatever the deck says: the
     * mobility h0^3/(3 eta) and the drag h0 du_s/dt, or none with drag = off
     * (docs/model.md §5) */
    int lin = info->command && !strcmp(info->command, "linear");
    bad |= add_str(par, "mobility",
                   lin ? "linear" : sl_deck_choice_name("model", "mobility", (int)p->mobility));
    bad |= add_str(par, "drag",
                   lin && p->drag != SL_DRAG_OFF
                       ? "linear"
                       : sl_deck_choice_name("model", "drag", (int)p->drag)); /* off: honoured */
    bad |= add_str(par, "liquid", sl_deck_choice_name("model", "liquid", (int)p->liquid));
    bad |=
        add_str(par, "wall_shear", sl_deck_choice_name("model", "wall_shear", (int)p->wall_shear));
    /* the layer's response time */
    bad |= add_str(par, "response", sl_deck_choice_name("substrate", "response", (int)p->response));
    bad |= add_str(par, "layer", sl_deck_choice_name("initial", "layer", (int)p->layer));
    bad |= add_str(par, "shear_screening",
                   sl_deck_choice_name("model", "shear_screening", (int)p->shear_screening));
    bad |=
        add_str(par, "curvature",
                lin ? "small_slope" : sl_deck_choice_name("model", "curvature", (int)p->curvature));
    bad |= add_num(par, "rtol", p->rtol);
    bad |= add_num(par, "atol_m", p->atol);
    bad |= add_num(par, "maxl", p->maxl);
    bad |= add_num(par, "epslin", p->epslin);
    /* the band the run used; prec_band_rule: the deck's number or auto's rule */
    bad |= add_num(par, "prec_band", sl_precond_band(p));
    bad |= add_str(par, "prec_band_rule", p->prec_band == SL_INT_AUTO ? "auto" : "deck");
    bad |= add_num(par, "max_steps", (double)p->max_steps);
    bad |= add_num(par, "inner_tol", p->inner_tol);
    /* [time] series: series.csv rows between the profiles (compare, plot) */
    bad |= add_num(par, "series_count", (double)p->series_count);
    bad |= add_num(par, "series_first_s", p->series_count > 0 ? p->series_first : NAN);
    bad |= add_num(par, "series_last_s", p->series_count > 0 ? p->series_last : NAN);
  }

  /* the scale of the start (h2, or a profile's height range): what compare
   * measures differences in; absent while it is not known */
  if (info->scale_m > 0.0) bad |= add_num(root, "scale_m", info->scale_m);
  /* and the centre the observables (and plot's close-up) measure from */
  if (info->scale_m > 0.0) bad |= add_num(root, "centre_m", info->centre_m);

  cJSON *grid = cJSON_AddObjectToObject(root, "grid");
  if (!grid)
    bad = 1;
  else {
    bad |= add_num(grid, "cells", (double)p->cells);
    bad |= add_num(grid, "order", (double)(p->order == 4 ? 4 : 2));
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
    if (!sol)
      bad = 1;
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
                     s->newton_iters > 0 ? (double)s->krylov_iters / (double)s->newton_iters : NAN);
    }
  }
  if (info->layer_cells > 0) { /* the initial layer of the fourth-order scheme (driver.c) */
    const sl_solver_stats *s = &info->layer;
    cJSON *ly = cJSON_AddObjectToObject(root, "initial_layer");
    if (!ly)
      bad = 1;
    else {
      bad |= add_num(ly, "cells", (double)info->layer_cells);
      bad |= add_num(ly, "t_end_s", info->layer_t_s);
      bad |= add_num(ly, "steps", (double)s->steps);
      bad |= add_num(ly, "rhs_evals", (double)s->rhs_evals);
      bad |= add_num(ly, "newton_iters", (double)s->newton_iters);
      bad |= add_num(ly, "krylov_iters", (double)s->krylov_iters);
      bad |= add_num(ly, "prec_setups", (double)s->prec_setups);
      bad |= add_num(ly, "err_test_fails", (double)s->err_test_fails);
      bad |= add_num(ly, "newton_conv_fails", (double)s->newton_conv_fails);
      bad |= add_num(ly, "wall_s", info->layer_wall_s);
    }
  }
  if (info->n_time_error && info->local_error_m) bad |= add_time_error(root, p, info);
  if (info->extra_json) {
    /* members made by another module (sl_accuracy), moved over whole */
    cJSON *x = cJSON_Parse(info->extra_json);
    if (!x || numbers_raw(x) < 0) bad = 1;
    while (x && x->child) {
      cJSON *m = cJSON_DetachItemViaPointer(x, x->child);
      if (!cJSON_AddItemToObject(root, m->string, m)) {
        cJSON_Delete(m);
        bad = 1;
        break;
      }
    }
    cJSON_Delete(x);
  }
  if (bad) {
    cJSON_Delete(root);
    return NULL;
  }
  return root;
}

/* summary.json text for info (malloc'ed, cJSON_free), or NULL with the
 * error recorded. */
char *sl_summary_text(const sl_params *p, const sl_run_info *info)
{
  cJSON *root = summary_build(p, info);
  if (!root) {
    SL_SET(SL_ERR_LIB, "cJSON could not build summary.json (out of memory)");
    return NULL;
  }
  char *text = cJSON_Print(root);
  cJSON_Delete(root);
  if (!text) SL_SET(SL_ERR_LIB, "cJSON could not print summary.json (out of memory)");
  return text;
}
