/*
 * deck_report.c - the deck for people and for the output directory: the
 * effective deck (deck.ini, which loads again to the same sl_params), the key
 * table for --help, the effective parameters with derived scales for
 * `check`, and warnings about valid but questionable decks.
 */
#include "sl_deck.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "deck_internal.h"
#include "sl_error.h"
#include "sl_format.h"
#include "sl_precond.h"
#include "sl_text.h"

/* ------------------------------------------------------ echo and help */

/* A value as deck text: the shortest that reads back (sl_format.h). */
static void fmt_num(char *buf, size_t n, double v)
{
  char t[SL_FORMAT_SHORT_CAP];
  sl_format_shortest(t, v);
  snprintf(buf, n, "%s", t);
}

static int choice_of(const sl_params *p, const key_def *d)
{
  if (d == &deck_keys[K("substrate", "type")]) return (int)p->substrate;
  if (d == &deck_keys[K("model", "mobility")]) return (int)p->mobility;
  if (d == &deck_keys[K("model", "drag")]) return (int)p->drag;
  if (d == &deck_keys[K("solver", "jtimes")]) return p->jtimes_dq;
  if (d == &deck_keys[K("initial", "shape")]) return (int)p->initial;
  if (d == &deck_keys[K("model", "wall_shear")]) return (int)p->wall_shear;
  /* the layer's response time */
  if (d == &deck_keys[K("substrate", "response")]) return (int)p->response;
  if (d == &deck_keys[K("initial", "layer")]) return (int)p->layer;
  if (d == &deck_keys[K("model", "shear_screening")]) return (int)p->shear_screening;
  if (d == &deck_keys[K("model", "curvature")]) return (int)p->curvature;
  return (int)p->liquid;
}

/* Is key part of the effective deck?  E is echoed as mu, first/last/count as
 * the explicit list, and a rigid substrate has no elastic keys. */
static int echoed(const sl_params *p, const key_def *d)
{
  if (!strcmp(d->key, "E") || !strcmp(d->key, "first") || !strcmp(d->key, "last") ||
      !strcmp(d->key, "count"))
    return 0;
  if (!strncmp(d->key, "series_", 7) && p->series_count == 0) return 0;
  if (!strcmp(d->key, "shear_screening") && p->wall_shear == SL_WALL_SHEAR_OFF) return 0;
  if (p->substrate == SL_SUBSTRATE_RIGID && !strcmp(d->section, "substrate") &&
      strcmp(d->key, "type"))
    return 0;
  if (!strcmp(d->section, "initial")) { /* the shape and the keys of that shape */
    if (!strcmp(d->key, "from_time") && isnan(p->from_time)) return 0;
    for (size_t i = 0; i < deck_nshape_keys; i++)
      if (!strcmp(d->key, deck_shape_keys[i].key))
        return (deck_shape_keys[i].shapes >> p->initial) & 1u;
  }
  return 1;
}

/* May path be written as it is after "key = "?  Not with a character the
 * deck's grammar reads otherwise ('#', ';' and a leading '"' start a comment
 * or a quoted path, blanks at the ends are trimmed), a character deck.ini
 * must not hold (a control, bytes that are not UTF-8: sl_text_plain_len),
 * or when the line would pass the deck's line limit. */
static int plain_path(const char *path, size_t prefix)
{
  size_t n = strlen(path);
  if (!n || path[0] == '"' || isspace((unsigned char)path[0]) ||
      isspace((unsigned char)path[n - 1]) || prefix + n > DECK_MAX_LINE)
    return 0;
  for (size_t i = 0; i < n;) {
    int l = sl_text_plain_len(path + i, n - i);
    if (!l || path[i] == '#' || path[i] == ';') return 0;
    i += (size_t)l;
  }
  return 1;
}

/* path as the value of a path key (sl_deck.h): as it is when plain_path,
 * else in double quotes, every byte that is not a plain character and each
 * of # ; " \ = : [ ] written \xHH (the last four would make a continuation
 * line a key or section line), in pieces of at most 120 bytes cut between
 * characters, one per line, the later ones indented (continuation lines). */
static void write_path(FILE *f, const char *path, const char *indent, size_t prefix)
{
  if (plain_path(path, prefix)) {
    fprintf(f, "%s\n", path);
    return;
  }
  size_t n = strlen(path), used = 0;
  fputc('"', f);
  for (size_t i = 0; i < n;) {
    char piece[8];
    int l = sl_text_plain_len(path + i, n - i);
    if (l == 1 && strchr("#;\"\\=:[]", path[i])) l = 0;
    if (l > 0) {
      memcpy(piece, path + i, (size_t)l);
      piece[l] = '\0';
    } else {
      snprintf(piece, sizeof piece, "\\x%02X", (unsigned)(unsigned char)path[i]);
      l = 1;
    }
    if (used + strlen(piece) > 120) {
      fprintf(f, "\"\n%s%*s\"", indent, (int)prefix, "");
      used = 0;
    }
    fputs(piece, f);
    used += strlen(piece);
    i += (size_t)l;
  }
  fputs("\"\n", f);
}

/* "key = value unit" lines of every echoed key of one section. */
static void write_section(FILE *f, const sl_params *p, const char *section, const char *indent)
{
  char num[40];
  for (size_t k = 0; k < deck_nkeys; k++) {
    const key_def *d = &deck_keys[k];
    if (strcmp(d->section, section) || !echoed(p, d)) continue;
    int acc = !isnan(p->accuracy);
    if (d == &deck_keys[K("solver", "accuracy")]) {
      if (!acc) continue;
      fmt_num(num, sizeof num, p->accuracy);
      /* planned: the cells and rtol it chose are the keys; a deck with both
       * would be refused, and reloading runs them without pilots */
      fprintf(f, "%s%s%-9s = %s%s\n", indent, p->planned ? "# " : "", d->key, num,
              p->planned ? "  (h2; chose cells and rtol: summary.json accuracy)" : "");
      continue;
    }
    if (d == &deck_keys[K("grid", "cells")] && acc && !p->planned) {
      fprintf(f, "%s# cells     chosen by [solver] accuracy when the run starts (pilot runs)\n",
              indent);
      continue;
    }
    if (d == &deck_keys[K("solver", "rtol")] && p->rtol_auto && acc && !p->planned) {
      fprintf(f, "%s%-9s = auto  # chosen by [solver] accuracy when the run starts\n", indent,
              d->key);
      continue;
    }
    if (d == &deck_keys[K("solver", "rtol")] && p->rtol_auto) {
      snprintf(num, sizeof num, "%.3g", p->rtol);
      fprintf(f,
              "%s%-9s = auto  # %s for %ld cells: 3 x the expected grid error "
              "(docs/accuracy.md)\n",
              indent, d->key, num, p->cells);
      continue;
    }
    if (d == &deck_keys[K("solver", "prec_band")] && p->prec_band == SL_INT_AUTO) {
      /* the cells are known here but for [solver] accuracy (chosen at the start) */
      if (acc && !p->planned)
        fprintf(f, "%s%-9s = auto  # for the cells [solver] accuracy chooses\n", indent, d->key);
      else
        fprintf(f, "%s%-9s = auto  # %d for %ld cells (docs/model.md §10)\n", indent, d->key,
                sl_precond_band(p), p->cells);
      continue;
    }
    fprintf(f, "%s%-9s = ", indent, d->key);
    const char *fld = (const char *)p + d->off;
    if (d->kind == K_CHOICE) {
      deck_choice_word(d->choices, choice_of(p, d), num, sizeof num);
      fprintf(f, "%s\n", num);
    } else if (d->kind == K_TIMES) {
      for (size_t i = 0; i < p->n_outputs; i++) {
        fmt_num(num, sizeof num, p->t_out[i]);
        /* four per line keeps every line far below inih's limit */
        if (i + 1 == p->n_outputs)
          fprintf(f, "%s s\n", num);
        else if (i % 4 == 3)
          fprintf(f, "%s s,\n%s            ", num, indent);
        else
          fprintf(f, "%s s, ", num);
      }
      if (p->n_outputs == 0) fprintf(f, "\n");
    } else if (d->store == ST_PATH) {
      write_path(f, *(const char *const *)(const void *)fld, indent, 12); /* "key       = " */
    } else if (d->store == ST_INT) {
      fprintf(f, "%d\n", *(const int *)(const void *)fld);
    } else if (d->store == ST_LONG) {
      fprintf(f, "%ld", *(const long *)(const void *)fld);
      if (d == &deck_keys[K("grid", "cells")] && p->planned) {
        fmt_num(num, sizeof num, p->accuracy);
        fprintf(f, "  # chosen for [solver] accuracy = %s h2", num);
      }
      fprintf(f, "\n");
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
  char shown[SL_TEXT_CAP(SL_PATH_CAP)];
  sl_text_printable(shown, sizeof shown, p->deck_path);
  size_t n = strlen(shown);
  for (size_t i = 0; i < n || i == 0;) {
    size_t j = i + 120 < n ? i + 120 : n;
    while (j > i && j < n && ((unsigned char)shown[j] & 0xC0) == 0x80) j--;
    fprintf(f, "#   %.*s\n", (int)(j - i), shown + i);
    if (j == i) break;
    i = j;
  }
  fprintf(f,
          "# written by softlevel %s: every value in SI units, output times "
          "listed.\n",
          SL_VERSION);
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
      snprintf(def, sizeof def, "%s%s", d->req == REQ_NO ? "default " : "", d->def_text);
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
  char shown[SL_TEXT_CAP(SL_PATH_CAP)];
  fprintf(f, "deck %s: effective parameters (SI units)\n",
          sl_text_printable(shown, sizeof shown, p->deck_path));
  for (size_t s = 0; s < deck_nsections; s++) {
    fprintf(f, "[%s]\n", deck_sections[s].name);
    write_section(f, p, deck_sections[s].name, "  ");
  }
  double h0 = sl_params_h0(p);
  double cap = sl_params_capillary_rate(p);
  double half = half_length(p);
  fprintf(f, "derived\n");
  fprintf(f, "  h0 = h1 + h2/2                  = %.6g m\n", h0);
  fprintf(f, "  gamma h0^3/eta                  = %.6g m^4/s = %.6g um^4/s\n", cap, cap * 1e24);
  fprintf(f, "  dx = (xmax - xmin)/cells        = %.6g m\n",
          (p->xmax - p->xmin) / (double)p->cells);
  fprintf(f, "  %s = %.6g m\n",
          p->initial == SL_INITIAL_PROFILE ? "half-length (xmax - xmin)/2    "
                                           : "min(x_step - xmin, xmax - x_step)",
          half);
  if (p->substrate == SL_SUBSTRATE_ELASTIC) {
    double le = sl_params_elastic_range(p);
    fprintf(f, "  l_e = (gamma s0^3/(3 mu))^(1/4) = %.6g m\n", le);
    fprintf(f, "  gamma/(2 mu)                    = %.6g m\n", p->gamma / (2.0 * p->mu));
    fprintf(f, "  half-length / l_e               = %.6g\n", half / le);
  } else {
    fprintf(f, "  rigid substrate: no elastic range\n");
  }
}

int sl_deck_warn(FILE *f, const sl_params *p)
{
  int n = 0;
  char shown[SL_TEXT_CAP(SL_PATH_CAP)];
  sl_text_printable(shown, sizeof shown, p->deck_path);
  double half = half_length(p);
  const char *half_name =
      p->initial == SL_INITIAL_PROFILE ? "(xmax - xmin)/2" : "min(x_step - xmin, xmax - x_step)";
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
    double w = sl_params_levelling_width(p, t);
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
    double t = p->t_out[0], w = sl_params_levelling_width(p, t);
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
  /* [model] curvature = full from a sharp step on a layer (docs/model.md
   * §15): the corner loads of a cliff cancel as it sharpens, so in the
   * continuum the layer does not take the jump and the t = 0+ surface is a
   * cliff; on a grid the layer takes a share that depends on dx (max slope
   * 2.1, 5.3, 16 at 2048, 4096, 8192 cells on inputs/hard/thin_residual). */
  if (p->curvature == SL_CURVATURE_FULL && p->initial == SL_INITIAL_STEP &&
      p->substrate == SL_SUBSTRATE_ELASTIC) {
    fprintf(f,
            "warning: %s: [model] curvature = full from a sharp step: the layer cannot take "
            "the step's jump with the full curvature, so the first instants depend on the grid "
            "(docs/model.md §15); for converged early outputs start from [initial] shape = "
            "smooth_step\n",
            shown);
    n++;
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
