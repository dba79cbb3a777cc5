/*
 * plot.c - `softlevel plot`: the pictures of one or several results (see
 * sl_plot.h for the panels and the formulas).
 *
 * gnuplot reads profiles.csv itself: its time blocks are apart by two empty
 * lines (SL_PROFILES_BLOCK_SEP), so `index k` is output time k.  What needs
 * arithmetic (T = gamma h0^3 t/eta, the local exponent) is computed here and
 * handed over in a small data file, one gnuplot index per result.
 *
 * Units in the pictures: x in µm, h and delta in nm, w in µm, T in µm^4, t
 * in s (UTF-8 text, set encoding utf8).  Above the panels, a line per result
 * names its deck and key parameters (title_line), in the result's colour.  Files: the gnuplot module (sl_gnuplot.h) holds the script, the
 * data and the PNG under fixed names in a private directory next to the
 * PNG, each profiles.csv linked there, so no directory or file name given
 * on the command line ever reaches gnuplot's grammar; the directory names
 * appear only as legend titles and the deck names only in the title lines,
 * each quoted by sl_gnuplot_quote.
 */
#include "sl_plot.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_gnuplot.h"
#include "sl_result.h"
#include "sl_text.h"

#define PATH_CAP 4096

/* What the pictures need from one result. */
typedef struct {
  const char *dir;
  double h0, h1, h2, gamma, eta, x_step; /* SI */
  double mu, s0;                         /* SI; NaN on a rigid substrate */
  char status[32];
  char deck[256];   /* summary.json's deck: its file name, for the title */
  char command[16]; /* run or linear */
  char version[32]; /* of the softlevel that wrote it */
  long ntimes;      /* series rows (a dense series has more than profiles.csv blocks) */
  double *t, *w, *xd, *hd, *xb, *hb, *n; /* ntimes each; NaN where undefined */
  /* profiles.csv's blocks: summary.json's t_start_s and output_times_s after
   * it, as far as series.csv has their rows (a block and its row are
   * written together) */
  long nblocks;
  double *tb; /* nblocks (read: up to ntb) */
  long ntb;
  int has_exponent_column;
  char input[16]; /* profiles.csv's name in the script (sl_gnuplot_input) */
} result;

static void result_free(result *r)
{
  double **a[] = {&r->t, &r->w, &r->xd, &r->hd, &r->xb, &r->hb, &r->n, &r->tb};
  for (size_t i = 0; i < sizeof a / sizeof a[0]; i++) {
    free(*a[i]);
    *a[i] = NULL;
  }
}

static int join(char *out, size_t cap, const char *dir, const char *name)
{
  int k = snprintf(out, cap, "%s/%s", dir, name);
  if (k < 0 || (size_t)k >= cap) SL_ERROR(SL_ERR_USAGE, "path too long: %s/%s", dir, name);
  return SL_OK;
}

/* [initial] x_step of dir's deck.ini, read by the deck module (for a result
 * whose summary.json predates centre_m), or NAN when it has none that the
 * deck module reads. */
static double deck_x_step(const char *dir)
{
  char path[PATH_CAP];
  if (join(path, sizeof path, dir, "deck.ini") < 0) return NAN;
  sl_params *q = malloc(sizeof *q);
  double x = q && sl_deck_load(path, q) == SL_OK ? q->x_step : NAN;
  free(q);
  return x;
}

/* The parameters, status, x_step and the blocks of profiles.csv, from the
 * result as sl_result_open read and checked it. */
static int take_summary(const sl_result *res, result *r)
{
  const char *dir = r->dir;
  snprintf(r->status, sizeof r->status, "%s", res->status);
  r->h1 = sl_result_parameter(res, "h1_m");
  r->h2 = sl_result_parameter(res, "h2_m");
  r->h0 = sl_result_parameter(res, "h0_m");
  if (!isfinite(r->h0)) r->h0 = r->h1 + 0.5 * r->h2;
  r->gamma = sl_result_parameter(res, "gamma_N_per_m");
  r->eta = sl_result_parameter(res, "eta_Pa_s");
  /* the centre of the run's own frame (a profile's crossing, or x_step);
   * older results have none: the deck's x_step */
  r->x_step = sl_result_number(res, "centre_m");
  r->mu = sl_result_parameter(res, "mu_Pa");
  r->s0 = sl_result_parameter(res, "s0_m");
  const char *deck = sl_result_string(res, "deck"), *cmd = sl_result_string(res, "command"),
             *ver = sl_result_string(res, "version");
  const char *base = deck ? strrchr(deck, '/') : NULL;
  snprintf(r->deck, sizeof r->deck, "%s", base ? base + 1 : deck ? deck : "?");
  snprintf(r->command, sizeof r->command, "%s", cmd ? cmd : "?");
  snprintf(r->version, sizeof r->version, "%s", ver ? ver : "?");
  /* the blocks written: their times */
  r->tb = malloc((size_t)res->ntimes * sizeof *r->tb);
  if (!r->tb) SL_ERROR(SL_ERR_NOMEM, "out of memory reading %s", dir);
  for (long b = 0; b < res->ntimes; b++) r->tb[b] = res->t[b * res->ncells];
  r->ntb = r->nblocks = res->ntimes;
  if (!isfinite(r->x_step)) r->x_step = deck_x_step(dir);
  if (!isfinite(r->x_step)) r->x_step = 0.0;
  const char *bad = !(r->h1 > 0)      ? "h1_m"
                    : !(r->h2 > 0)    ? "h2_m"
                    : !(r->h0 > 0)    ? "h0_m"
                    : !(r->gamma > 0) ? "gamma_N_per_m"
                    : !(r->eta > 0)   ? "eta_Pa_s"
                                      : NULL;
  if (bad)
    SL_ERROR(SL_ERR_USAGE, "%s/summary.json: parameters.%s is not a positive number", dir, bad);
  return SL_OK;
}

/* The columns of series.csv the pictures use, by name (a later version may
 * add columns anywhere), from the result as sl_result_open read it; empty
 * fields are NaN. */
static int take_series(const sl_result *res, result *r)
{
  static const char *const want[] = {"t_s",      "w_m",      "x_dip_m",   "h_dip_m",
                                     "x_bump_m", "h_bump_m", "w_exponent"};
  enum { NW = sizeof want / sizeof want[0] };
  double **dst[NW] = {&r->t, &r->w, &r->xd, &r->hd, &r->xb, &r->hb, &r->n};
  for (int k = 0; k < NW - 1; k++)
    if (!sl_result_series(res, want[k]))
      SL_ERROR(SL_ERR_USAGE, "%s/series.csv:1: no column %s: not a softlevel series", r->dir,
               want[k]);
  if (res->series_rows == 0) SL_ERROR(SL_ERR_USAGE, "%s/series.csv: no rows", r->dir);
  r->ntimes = res->series_rows;
  r->has_exponent_column = sl_result_series(res, want[NW - 1]) != NULL;
  for (int k = 0; k < NW; k++) {
    const double *c = sl_result_series(res, want[k]);
    if (!(*dst[k] = malloc((size_t)r->ntimes * sizeof **dst[k])))
      SL_ERROR(SL_ERR_NOMEM, "out of memory reading %s/series.csv", r->dir);
    for (long i = 0; i < r->ntimes; i++) (*dst[k])[i] = c ? c[i] : NAN;
  }
  if (!r->has_exponent_column) {
    /* d ln w / d ln t over the output times t > 0 where w is defined:
     * centred where both neighbours are, one-sided at the ends */
    for (long i = 0; i < r->ntimes; i++) {
      r->n[i] = NAN;
      if (!(r->t[i] > 0) || !(r->w[i] > 0)) continue;
      long a = i, b = i;
      if (i > 0 && r->t[i - 1] > 0 && r->w[i - 1] > 0) a = i - 1;
      if (i + 1 < r->ntimes && r->w[i + 1] > 0) b = i + 1;
      if (a != b) r->n[i] = log(r->w[b] / r->w[a]) / log(r->t[b] / r->t[a]);
    }
  }
  return SL_OK;
}

static void gp_label(FILE *f, const char *name) { sl_gnuplot_quote(f, name); }

/* Colours: one per output time (one result, dark to light along a
 * rainbow), or one per result (several: as far apart as possible). */
static const char *const colour[] = {"#1b2a8c", "#1f78b4", "#33a02c", "#b2a300",
                                     "#ff7f00", "#e31a1c", "#6a3d9a", "#8c564b",
                                     "#e377c2", "#17becf", "#7f7f7f", "#000000"};
#define NCOLOUR ((long)(sizeof colour / sizeof colour[0]))
static const char *const dir_colour[] = {"#1f4e9c", "#d62728", "#2ca02c", "#ff7f00", "#9467bd",
                                         "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
#define NDIRCOLOUR ((int)(sizeof dir_colour / sizeof dir_colour[0]))

/* One plot clause per result and time: profiles.csv column col (3 h, 4
 * delta) in nm against x in µm.  One result: a colour and a dash type per
 * time (the early profiles lie almost on each other; the dashes tell them
 * apart where the colours merge); several: a colour per result, solid. */
static void plot_profiles(FILE *gp, const result *r, int nr, int col, int with_key)
{
  fputs("plot ", gp);
  int first = 1;
  for (int d = 0; d < nr; d++) {
    for (long k = 0; k < r[d].nblocks; k++) {
      if (!first) fputs(", \\\n     ", gp);
      first = 0;
      sl_text_gnuplot_quoted(gp, r[d].input);
      fprintf(gp, " skip 1 index %ld using ($2*1e6):($%d*1e9) with lines lw %s lc rgb '%s' dt %ld",
              k, col, nr == 1 ? "1.8" : "1.2",
              nr == 1 ? colour[k % NCOLOUR] : dir_colour[d % NDIRCOLOUR], nr == 1 ? k % 5 + 1 : 1);
      if (!with_key)
        fputs(" notitle", gp);
      else if (nr == 1)
        fprintf(gp, " title 't = %g s'", r[d].tb[k]);
      else if (k == 0) {
        fputs(" title ", gp);
        gp_label(gp, r[d].dir);
      } else {
        fputs(" notitle", gp);
      }
    }
  }
  fputc('\n', gp);
}

/* What a title line says of result r: its deck's file name, the command
 * and version that wrote it, its status when not ok, and the key
 * parameters (the film, the layer or "rigid"). */
static void title_line(char *buf, size_t cap, const result *r)
{
  char layer[96];
  if (isfinite(r->mu) && isfinite(r->s0) && r->mu > 0)
    snprintf(layer, sizeof layer, "µ = %g kPa, s0 = %g µm", r->mu * 1e-3, r->s0 * 1e6);
  else
    snprintf(layer, sizeof layer, "rigid substrate");
  snprintf(buf, cap,
           "%s (softlevel %s %s%s%s): h1 = %g nm, h2 = %g nm, γ = %g mN/m, η = %g Pa s, %s",
           r->deck, r->command, r->version, strcmp(r->status, "ok") ? ", status " : "",
           strcmp(r->status, "ok") ? r->status : "", r->h1 * 1e9, r->h2 * 1e9, r->gamma * 1e3,
           r->eta, layer);
}

/* At most this many title lines; more results: a last line says how many. */
#define MAX_TITLE_LINES 4

/* The script into gp (after sl_gnuplot_open's terminal and output): data
 * is the name of the file of the width and exponent. */
static void write_script(FILE *gp, const result *r, int nr, const char *data)
{
  /* the title lines above the panels (screen labels, drawn with panel 1
   * and unset after it), in each result's colour when there are several */
  int lines = nr <= MAX_TITLE_LINES ? nr : MAX_TITLE_LINES + 1;
  double top = 1.0 - 0.017 * lines - 0.045; /* room for the lines and panel 1's title */
  fprintf(gp,
          "set encoding utf8\nset datafile separator comma\nset grid lc rgb '#dddddd'\n"
          "set key noenhanced\nset multiplot layout 3,2 margins 0.07,0.98,0.075,%.4f "
          "spacing 0.09,0.085\n",
          top);
  for (int k = 0; k < lines; k++) {
    char line[512];
    if (k < MAX_TITLE_LINES)
      title_line(line, sizeof line, &r[k]);
    else
      snprintf(line, sizeof line, "... and %d more results (their directories in the legends)",
               nr - MAX_TITLE_LINES);
    fprintf(gp, "set label %d ", k + 1);
    gp_label(gp, line);
    fprintf(gp, " at screen 0.5,%.4f center noenhanced tc rgb '%s'\n", 1.0 - 0.017 * (k + 1),
            nr == 1 || k >= MAX_TITLE_LINES ? "#000000" : dir_colour[k % NDIRCOLOUR]);
  }

  /* ranges of the close-ups, over every result and output time t > 0 */
  double xs = r[0].x_step, dmin = INFINITY, dfar = -INFINITY, bmax = -INFINITY, bfar = INFINITY,
         xdl = INFINITY, xbr = -INFINITY;
  for (int d = 0; d < nr; d++) {
    dfar = fmax(dfar, r[d].h1 * 1e9);
    bfar = fmin(bfar, (r[d].h1 + r[d].h2) * 1e9);
    for (long k = 0; k < r[d].ntimes; k++) {
      if (!(r[d].t[k] > 0)) continue;
      if (isfinite(r[d].hd[k])) dmin = fmin(dmin, r[d].hd[k] * 1e9);
      if (isfinite(r[d].hb[k])) bmax = fmax(bmax, r[d].hb[k] * 1e9);
      if (isfinite(r[d].xd[k])) xdl = fmin(xdl, r[d].xd[k] * 1e6);
      if (isfinite(r[d].xb[k])) xbr = fmax(xbr, r[d].xb[k] * 1e6);
    }
  }
  double xsu = xs * 1e6;

  /* 1, 2: the profiles */
  fprintf(gp,
          "set title 'surface height h at the output times%s'\n"
          "set xlabel 'x (µm)'\nset ylabel 'h (nm)'\nset key left top\n",
          nr > 1 ? " (a colour per result)" : "");
  plot_profiles(gp, r, nr, 3, 1);
  fputs("unset label\nset title 'vertical displacement of the solid surface δ'\n"
        "set ylabel 'δ (nm)'\n",
        gp);
  plot_profiles(gp, r, nr, 4, 0);

  /* 3, 4: close-ups; the window from the dips and bumps of series.csv */
  if (isfinite(dmin) && isfinite(xdl) && xdl < xsu) {
    double depth = fmax(dfar - dmin, 1e-3);
    fprintf(gp, "set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\n", xsu - 1.4 * (xsu - xdl), xsu,
            dmin - 0.6 * depth, dfar + 1.2 * depth);
  }
  fprintf(gp,
          "set title 'close-up: the dip on the thin side (step at x = %g µm)'\n"
          "set ylabel 'h (nm)'\nset key left bottom\n",
          xsu);
  plot_profiles(gp, r, nr, 3, 0);
  fputs("set autoscale x\nset autoscale y\n", gp);
  if (isfinite(bmax) && isfinite(xbr) && xbr > xsu) {
    double height = fmax(bmax - bfar, 1e-3);
    fprintf(gp, "set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\n", xsu, xsu + 1.4 * (xbr - xsu),
            bfar - 1.2 * height, bmax + 0.6 * height);
  }
  fputs("set title 'close-up: the bump on the thick side'\n", gp);
  plot_profiles(gp, r, nr, 3, 0);
  fputs("set autoscale x\nset autoscale y\n", gp);

  /* 5: w against T, with the slopes 1/4 and 1/6 through the first result's
   * last point (times 0.7, below the data) */
  double Ta = NAN, wa = NAN;
  for (long k = r[0].ntimes - 1; k >= 0 && !isfinite(Ta); k--)
    if (r[0].t[k] > 0 && r[0].w[k] > 0) {
      Ta = r[0].gamma * pow(r[0].h0, 3) * r[0].t[k] / r[0].eta * 1e24;
      wa = 0.7 * r[0].w[k] * 1e6;
    }
  fputs("set logscale xy\nset format x '10^{%T}'\nset format y '%g'\n"
        "set title 'levelling width w = x(h1 + 0.6 h2) - x(h1 + 0.4 h2)'\n"
        "set xlabel 'T = γ h_0^3 t / η (µm^4)'\nset ylabel 'w (µm)'\n"
        "set key below horizontal\n"
        "plot ",
        gp);
  for (int d = 0; d < nr; d++) {
    if (d) fputs(", \\\n     ", gp);
    sl_text_gnuplot_quoted(gp, data); /* a fixed name (sl_gnuplot_data) */
    fprintf(gp, " index %d using 1:2 with linespoints pt 7 ps 1.1 lw 1.6 lc rgb '%s' title ", d,
            nr == 1 ? colour[0] : dir_colour[d % NDIRCOLOUR]);
    gp_label(gp, nr > 1 ? r[d].dir : "w");
  }
  if (isfinite(Ta))
    fprintf(gp,
            ", \\\n     %.9g*(x/%.9g)**0.25 with lines dt 2 lw 1.4 lc rgb '#444444' "
            "title 'slope 1/4', \\\n     %.9g*(x/%.9g)**(1./6) with lines dt 4 lw 1.4 "
            "lc rgb '#999999' title 'slope 1/6'",
            wa, Ta, wa, Ta);
  fputc('\n', gp);

  /* 6: the local exponent */
  fprintf(gp,
          "unset logscale y\nset format y '%%g'\nset logscale x\nset yrange [0:0.3<*]\n"
          "set title 'local exponent d ln w / d ln t (%s)' noenhanced\n"
          "set xlabel 't (s)'\nset ylabel 'd ln w / d ln t'\nset key below horizontal\nplot ",
          r[0].has_exponent_column ? "series.csv w_exponent"
                                   : "centred finite difference of the output times");
  for (int d = 0; d < nr; d++) {
    if (d) fputs(", \\\n     ", gp);
    sl_text_gnuplot_quoted(gp, data); /* a fixed name (sl_gnuplot_data) */
    fprintf(gp, " index %d using 3:4 with linespoints pt 7 ps 1.1 lw 1.6 lc rgb '%s' title ", d,
            nr == 1 ? colour[0] : dir_colour[d % NDIRCOLOUR]);
    gp_label(gp, nr > 1 ? r[d].dir : "d ln w / d ln t");
  }
  fputs(", \\\n     0.25 with lines dt 2 lw 1.4 lc rgb '#444444' title '1/4', \\\n"
        "     1./6 with lines dt 4 lw 1.4 lc rgb '#999999' title '1/6'\n"
        "unset multiplot\n",
        gp);
}

/* The data of panels 5 and 6: T (um^4), w (um), t (s), exponent; one index
 * per result; rows only where t > 0 and w is defined (the exponent may be
 * NaN, which gnuplot skips). */
static void write_data(FILE *f, const result *r, int nr)
{
  for (int d = 0; d < nr; d++) {
    if (d) fputs("\n\n", f);
    int rows = 0;
    for (long k = 0; k < r[d].ntimes; k++) {
      if (!(r[d].t[k] > 0) || !(r[d].w[k] > 0)) continue;
      double T = r[d].gamma * pow(r[d].h0, 3) * r[d].t[k] / r[d].eta * 1e24;
      fprintf(f, "%.9g,%.9g,%.9g,%.9g\n", T, r[d].w[k] * 1e6, r[d].t[k],
              isfinite(r[d].n[k]) ? r[d].n[k] : NAN);
      rows++;
    }
    /* an index without a point would stop gnuplot ("no valid points"):
     * a row it cannot draw on log axes keeps the index */
    if (!rows) fputs("nan,nan,nan,nan\n", f);
  }
}

int sl_plot_write(const char *const *dirs, int ndirs, const char *png, FILE *log)
{
  if (!dirs || ndirs < 1) SL_ERROR(SL_ERR_INVALID, "sl_plot_write: no directory");
  char def[PATH_CAP];
  if (!png) {
    SL_TRY(join(def, sizeof def, dirs[0], "plot.png"));
    png = def;
  }
  /* the target first: nothing is read or drawn for a name that cannot be it */
  SL_TRY(sl_gnuplot_check_target(png, "-o"));
  size_t pl = strlen(png);
  if (pl < 4 || strcmp(png + pl - 4, ".png") != 0) {
    char sp[SL_TEXT_CAP(PATH_CAP)];
    SL_ERROR(SL_ERR_USAGE, "-o '%s': the picture's name must end in .png",
             sl_text_printable(sp, sizeof sp, png));
  }

  result *r = calloc((size_t)ndirs, sizeof *r);
  if (!r) SL_ERROR(SL_ERR_NOMEM, "out of memory");
  int rc = SL_OK;
  for (int d = 0; d < ndirs && rc == SL_OK; d++) {
    r[d].dir = dirs[d];
    /* the whole result, by the rules compare applies (a status other than
     * ok is drawn with the output times it completed) */
    sl_result *res = NULL;
    if ((rc = sl_result_open(&res, dirs[d], SL_RESULT_ALLOW_INCOMPLETE)) < 0) break;
    rc = take_summary(res, &r[d]);
    if (rc == SL_OK) rc = take_series(res, &r[d]);
    sl_result_close(&res);
  }

  sl_gnuplot *g = NULL;
  FILE *fd = NULL;
  char data[16];
  if (rc == SL_OK) rc = sl_gnuplot_open(&g, png, 1500, 1500);
  for (int d = 0; d < ndirs && rc == SL_OK; d++) {
    char path[PATH_CAP];
    rc = join(path, sizeof path, dirs[d], "profiles.csv");
    if (rc == SL_OK) rc = sl_gnuplot_input(g, path, r[d].input);
  }
  if (rc == SL_OK) rc = sl_gnuplot_data(g, &fd, data);
  if (rc == SL_OK) {
    write_data(fd, r, ndirs);
    write_script(sl_gnuplot_script(g), r, ndirs, data);
    rc = sl_gnuplot_draw(g);
  }
  sl_gnuplot_destroy(&g);
  if (rc == SL_OK && log) {
    char shown[SL_TEXT_CAP(PATH_CAP)];
    fprintf(log, "wrote %s\n", sl_text_printable(shown, sizeof shown, png));
  }
  for (int d = 0; d < ndirs; d++) result_free(&r[d]);
  free(r);
  return rc;
}
