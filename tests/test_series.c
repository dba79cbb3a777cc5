/*
 * test_series.c - series.csv's observables of issue 11 on whole runs:
 *   - w_exponent (from dDelta/dt) against a centred difference of ln w in
 *     ln t over 200 log-spaced [time] series rows, which also shows that a
 *     dense series changes neither the profiles nor their number;
 *   - T_m4 and tau against the deck's values by their formulas, tau empty
 *     on a rigid substrate;
 *   - the liquid thickness's dip next to the step on the paper's Fig. 5
 *     (inputs/paper_fig5.deck) at 1, 10 and 100 s, `linear` against the
 *     linear solution on a fine grid of its own, `run` against its
 *     profiles.csv; the surface's dip at 1 s is the elastic undulation far
 *     from the step (the finding);
 *   - h_d_fixed at the reference time is h at the linear solution's dip;
 *   - the rigid start has no refined overshoot;
 *   - compare and plot take the profile times from summary.json;
 *   - linear's summary.json says mobility and drag "linear";
 *   - w and w_exponent at order 4 against the exact crossings of the linear
 *     solution (issue 20: w within 1e-4 relative at 1 s, the exponent within
 *     3e-4 at every output, on 2048 cells).
 */
#include <cJSON.h>
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sl_compare.h"
#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_linear.h"
#include "sl_output.h"
#include "sl_plot.h"
#include "support.h"

#define MAXROWS 512
#define MAXCOLS 24

typedef struct {
  int nrows, ncols;
  char name[MAXCOLS][32];
  double v[MAXROWS][MAXCOLS]; /* NaN: an empty field */
} table;

static void read_table(const char *path, table *tb)
{
  memset(tb, 0, sizeof *tb);
  FILE *f = fopen(path, "r");
  cr_assert(f, "cannot open %s", path);
  static char line[8192];
  cr_assert(fgets(line, sizeof line, f));
  line[strcspn(line, "\n")] = '\0';
  for (char *c = line, *e; c; c = e ? e + 1 : NULL) {
    e = strchr(c, ',');
    if (e) *e = '\0';
    cr_assert_lt(tb->ncols, MAXCOLS);
    snprintf(tb->name[tb->ncols++], 32, "%.31s", c);
  }
  while (fgets(line, sizeof line, f)) {
    cr_assert_lt(tb->nrows, MAXROWS);
    int k = 0;
    for (char *c = line; c && k < tb->ncols; k++) {
      char *end;
      double x = strtod(c, &end);
      tb->v[tb->nrows][k] = end == c ? NAN : x;
      c = strchr(c, ',');
      if (c) c++;
    }
    cr_assert_eq(k, tb->ncols, "%s: a short row", path);
    tb->nrows++;
  }
  fclose(f);
}

/* dir/series.csv, read into an allocated table (the caller frees it). */
static table *series_of(const char *dir)
{
  table *tb = malloc(sizeof *tb);
  cr_assert(tb);
  char *path = join(dir, "series.csv");
  read_table(path, tb);
  free(path);
  return tb;
}

static int col(const table *tb, const char *name)
{
  for (int k = 0; k < tb->ncols; k++)
    if (!strcmp(tb->name[k], name)) return k;
  cr_assert_fail("no column %s", name);
  return -1;
}

static const char FIG5[] = "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
                           "[substrate]\n%s\n[grid]\ncells = %ld\n[time]\n%s\n";

static const char FIG5_ORDER2[] =
    "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
    "[substrate]\n%s\n[grid]\ncells = %ld\norder = 2\n[time]\n%s\n";

/* A run (or the linear solution) of text into a new directory dir. */
static void run_into(const char *text, int linear, char *dir, sl_params *p)
{
  cr_assert_eq(load_text(text, p), SL_OK, "%s", sl_error_message());
  strcpy(dir, "/tmp/sl_test_series_run_XXXXXX");
  cr_assert(mkdtemp(dir));
  run_params(p, dir, linear, NULL);
}

static long file_size(const char *dir, const char *name)
{
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  struct stat st;
  return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static void remove_dir(const char *dir) { rm_tree(dir); }

/* profiles.csv blocks: the number of distinct t_s. */
static long profile_blocks(const char *dir)
{
  char path[512];
  snprintf(path, sizeof path, "%s/profiles.csv", dir);
  FILE *f = fopen(path, "r");
  cr_assert(f);
  static char line[512];
  long blocks = 0;
  double last = NAN;
  cr_assert(fgets(line, sizeof line, f));
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '\n') continue;
    double t = strtod(line, NULL);
    if (!(t == last)) blocks++;
    last = t;
  }
  fclose(f);
  return blocks;
}

Test(series, exponent_matches_difference_of_dense_rows, .timeout = 120)
{
  char text[1024], dense[64], sparse[64];
  sl_params p, q;
  snprintf(text, sizeof text, FIG5, "mu = 25 kPa\ns0 = 2 um", 2048L,
           "outputs = 1 s, 100 s, 1e5 s\nseries_first = 1 s\nseries_last = 1e5 s\n"
           "series_count = 200");
  run_into(text, 0, dense, &p);
  cr_expect_eq(p.series_count, 200);
  table *tb = series_of(dense);
  /* t = 0, the 200 series times (1 s and 1e5 s being output times too) and
   * the output time 100 s, which is not one of them */
  cr_expect_eq(tb->nrows, 202, "rows %d", tb->nrows);
  cr_expect_eq(profile_blocks(dense), 4);
  int ct = col(tb, "t_s"), cw = col(tb, "w_m"), cn = col(tb, "w_exponent");
  double worst = 0.0, sum = 0.0;
  int m = 0;
  for (int i = 2; i + 1 < tb->nrows; i++) {
    double fd = log(tb->v[i + 1][cw] / tb->v[i - 1][cw]) / log(tb->v[i + 1][ct] / tb->v[i - 1][ct]);
    double d = fabs(fd - tb->v[i][cn]);
    worst = fmax(worst, d);
    sum += d;
    m++;
  }
  fprintf(stderr, "series: w_exponent vs centred difference of 200 rows: max %.3g, mean %.3g\n",
          worst, sum / m);
  /* the difference quotient spans 2 rows (0.116 in ln t); the discrete w has a
   * kink each time a crossing passes a cell centre, which the quotient smears
   * (up to 2e-3 with the line of order 2, 2e-4 with the cubic of order 4) */
  cr_expect_lt(worst, 1e-3);
  cr_expect_lt(sum / m, 1e-4);
  cr_expect(isnan(tb->v[0][cn]), "an exponent at t = 0");
  /* the linear solution's exponent (a centred difference of the solution at
   * the crossings' cells): its w is odd about the step, both crossings pass
   * a cell centre at once and the kinks of the discrete w are twice as large */
  char lin[64];
  sl_params pl;
  run_into(text, 1, lin, &pl);
  table *tlin = series_of(lin);
  cr_expect_eq(tlin->nrows, 202);
  double lworst = 0.0, lsum = 0.0;
  for (int i = 2; i + 1 < tlin->nrows; i++) {
    double fd =
        log(tlin->v[i + 1][cw] / tlin->v[i - 1][cw]) / log(tlin->v[i + 1][ct] / tlin->v[i - 1][ct]);
    double d = fabs(fd - tlin->v[i][cn]);
    lworst = fmax(lworst, d);
    lsum += d;
  }
  fprintf(stderr, "series: linear w_exponent vs centred difference: max %.3g, mean %.3g\n", lworst,
          lsum / m);
  cr_expect_lt(lworst, 1e-3);
  cr_expect_lt(lsum / m, 1e-4);
  free(tlin);
  remove_dir(lin);

  long ssz = file_size(dense, "series.csv"), psz = file_size(dense, "profiles.csv");
  fprintf(stderr, "series: 202 series rows %ld bytes, 4 profile blocks %ld bytes\n", ssz, psz);
  cr_expect_lt(ssz, 100000);

  /* the same run without the series: the same profiles, bit for bit, and its
   * three rows equal to the dense run's at those times */
  snprintf(text, sizeof text, FIG5, "mu = 25 kPa\ns0 = 2 um", 2048L, "outputs = 1 s, 100 s, 1e5 s");
  run_into(text, 0, sparse, &q);
  sl_compare_opts co = {.tol = 0.0};
  FILE *out = tmpfile();
  cr_expect_eq(sl_compare_dirs(dense, sparse, &co, out), 0, "%s", sl_error_message());
  fclose(out);
  table *ts = series_of(sparse);
  cr_assert_eq(ts->nrows, 4);
  for (int r = 0; r < 4; r++) {
    int i = r == 0 ? 0 : r == 1 ? 1 : r == 2 ? -1 : tb->nrows - 1;
    if (i < 0) /* 100 s: a series time too, not exactly (log spacing) */
      for (int j = 0; j < tb->nrows; j++)
        if (tb->v[j][ct] == 100.0) i = j;
    if (i < 0) continue;
    for (int k = 0; k < ts->ncols; k++)
      cr_expect(tb->v[i][k] == ts->v[r][k] || (isnan(tb->v[i][k]) && isnan(ts->v[r][k])),
                "row t = %g column %s: %.17g vs %.17g", ts->v[r][ct], ts->name[k], tb->v[i][k],
                ts->v[r][k]);
  }
  /* plot: the profile blocks from summary.json (4), not the series' rows */
  char png[600];
  snprintf(png, sizeof png, "%s/plot.png", dense);
  cr_expect_eq(sl_plot_write((const char *const[]){dense, sparse}, 2, png, NULL), SL_OK, "%s",
               sl_error_message());
  cr_expect_gt(file_size(dense, "plot.png"), 1000);

  /* compare refuses a series that lost a block's row: cut the last row */
  char path[512];
  snprintf(path, sizeof path, "%s/series.csv", dense);
  long keep = ssz - 1;
  FILE *f = fopen(path, "r+");
  cr_assert(f);
  while (keep > 0) {
    fseek(f, keep - 1, SEEK_SET);
    if (fgetc(f) == '\n') break;
    keep--;
  }
  fclose(f);
  cr_assert_eq(truncate(path, keep), 0);
  out = tmpfile();
  cr_expect_eq(sl_compare_dirs(dense, sparse, &co, out), SL_ERR_USAGE);
  cr_expect(strstr(sl_error_message(), "no row at output time"), "%s", sl_error_message());
  fclose(out);
  free(tb);
  free(ts);
  remove_dir(dense);
  remove_dir(sparse);
}

Test(series, T_and_tau_from_the_deck)
{
  const char *subs[2] = {"E = 75 kPa\ns0 = 2 um", "type = rigid"};
  for (int s = 0; s < 2; s++) {
    char text[1024], dir[64];
    sl_params p;
    /* order 2: the t = 0 row of the sharp step's cell means (order 4 starts
     * from its cut cosine series, whose ringing has extrema of its own) */
    snprintf(text, sizeof text, FIG5_ORDER2, subs[s], 256L, "outputs = 12.5 s, 2.385e3 s, 7.3e4 s");
    run_into(text, 0, dir, &p);
    table *tb = series_of(dir);
    int ct = col(tb, "t_s"), cT = col(tb, "T_m4"), cu = col(tb, "tau"), cn = col(tb, "w_exponent");
    cr_assert_eq(tb->nrows, 4);
    for (int i = 0; i < tb->nrows; i++) {
      /* the deck's numbers: 180 nm = h1 + h2/2, E = 75 kPa = 3 mu */
      double t = tb->v[i][ct], h0 = 180e-9;
      double T = 30e-3 * h0 * h0 * h0 * t / 2.5e6, tau = 75e3 * t / 2.5e6;
      cr_expect(fabs(tb->v[i][cT] - T) <= 1e-15 * T, "T_m4 %.17g vs %.17g", tb->v[i][cT], T);
      if (s == 0)
        cr_expect(fabs(tb->v[i][cu] - tau) <= 1e-15 * tau, "tau %.17g vs %.17g", tb->v[i][cu], tau);
      else
        cr_expect(isnan(tb->v[i][cu]), "tau on a rigid substrate: %g", tb->v[i][cu]);
      cr_expect(i == 0 ? isnan(tb->v[i][cn]) : tb->v[i][cn] > 0.05 && tb->v[i][cn] < 0.3,
                "t = %g: exponent %g", t, tb->v[i][cn]);
    }
    if (s == 1) { /* the sharp step at t = 0: no refined overshoot */
      /* (a parabola through the jump put it h2/8 = 15 nm above) */
      cr_expect(fabs(tb->v[0][col(tb, "h_bump_m")] - 240e-9) < 1e-15 * 240e-9, "h_bump(0) %.17g",
                tb->v[0][col(tb, "h_bump_m")]);
      cr_expect(fabs(tb->v[0][col(tb, "h_dip_m")] - 120e-9) < 1e-15 * 120e-9, "h_dip(0) %.17g",
                tb->v[0][col(tb, "h_dip_m")]);
      cr_expect(isnan(tb->v[0][col(tb, "thickness_dip_m")]));
    }
    free(tb);
    remove_dir(dir);
  }
}

/* The thickness dip next to the step on Fig. 5 at 1, 10, 100 s. */
Test(series, thickness_dip_next_to_the_step_fig5, .timeout = 120)
{
  char dl[64], dr[64];
  sl_params p;
  cr_assert_eq(sl_deck_load("inputs/paper_fig5.deck", &p), SL_OK, "%s", sl_error_message());
  const double ts[] = {1.0, 10.0, 100.0};
  p.n_outputs = 3;
  p.t_out = ts;
  char dl8[64];
  for (int lin = 2; lin >= 0; lin--) {
    char *dir = lin == 2 ? dl8 : lin ? dl : dr;
    sl_params q = p;
    if (lin == 2) q.cells = 8192;
    strcpy(dir, "/tmp/sl_test_series_fig5_XXXXXX");
    cr_assert(mkdtemp(dir));
    run_params(&q, dir, lin, NULL);
  }
  table *tl = series_of(dl), *tr = series_of(dr), *t8 = series_of(dl8);
  int cx = col(tl, "x_thin_dip_m"), cd = col(tl, "thickness_dip_m"), cxs = col(tl, "x_dip_m"),
      chs = col(tl, "h_dip_m"), cxb = col(tl, "x_thick_bump_m");
  /* the linear solution on a fine grid of its own: 1 nm from -1 um to 0 */
  sl_linear *L = NULL;
  cr_assert_eq(sl_linear_create(&L, &p), SL_OK);
  enum { NF = 1001 };
  double xf[NF], hf[NF], df[NF];
  for (int i = 0; i < NF; i++) xf[i] = -1e-6 + 1e-9 * i;
  for (int k = 1; k <= 3; k++) {
    double t = p.t_out[k - 1];
    cr_assert_eq(sl_linear_eval(L, t, NF, xf, hf, df, NULL, NULL), SL_OK);
    int im = -1;
    for (int i = 1; i + 1 < NF; i++) {
      double H = hf[i] - df[i];
      if (H < hf[i - 1] - df[i - 1] && H < hf[i + 1] - df[i + 1]) im = i; /* nearest 0: last */
    }
    cr_assert_geq(im, 0, "no thickness dip in the linear solution at %g s", t);
    double Hm = hf[im] - df[im];
    fprintf(stderr,
            "series: Fig. 5 t = %g s: thickness dip linear %.4f %% of h2 at %.4f um (fine grid "
            "%.4f %% at %.4f um), run %.4f %% at %.4f um; surface dip %.4f %% at %.3f um\n",
            t, 100 * (120e-9 - tl->v[k][cd]) / 120e-9, tl->v[k][cx] * 1e6,
            100 * (120e-9 - Hm) / 120e-9, xf[im] * 1e6, 100 * (120e-9 - tr->v[k][cd]) / 120e-9,
            tr->v[k][cx] * 1e6, 100 * (120e-9 - tr->v[k][chs]) / 120e-9, tr->v[k][cxs] * 1e6);
    /* the dip is ~100 nm wide at 1 s: on the deck's 2048 cells of 19.5 nm
     * the quartic through five centres (order 4) puts it within 1e-4 h2
     * (the parabola through three of order 2 was 6e-4 off) and 3 nm, on
     * 8192 cells (4.9 nm) within 1e-4 h2 and 1 nm (the fine grid's own
     * spacing) */
    fprintf(stderr, "series:   linear on 8192 cells %.4f %% at %.4f um\n",
            100 * (120e-9 - t8->v[k][cd]) / 120e-9, t8->v[k][cx] * 1e6);
    cr_expect(fabs(tl->v[k][cd] - Hm) < 1e-4 * 120e-9, "t = %g s: dip %.9g vs %.9g", t,
              tl->v[k][cd], Hm);
    cr_expect(fabs(tl->v[k][cx] - xf[im]) < 3e-9, "t = %g s: x %.9g vs %.9g", t, tl->v[k][cx],
              xf[im]);
    cr_expect(fabs(t8->v[k][cd] - Hm) < 1e-4 * 120e-9, "8192 cells, t = %g s: dip %.9g vs %.9g", t,
              t8->v[k][cd], Hm);
    cr_expect(fabs(t8->v[k][cx] - xf[im]) < 1e-9, "8192 cells, t = %g s: x %.9g vs %.9g", t,
              t8->v[k][cx], xf[im]);
    /* the run: a dip next to the step, deeper than 1 % of h2, on the thin side */
    cr_expect(tr->v[k][cx] < 0 && tr->v[k][cx] > -1e-6, "run: x_thin_dip %g", tr->v[k][cx]);
    cr_expect(tr->v[k][cd] < 120e-9 * (1 - 0.01), "run: thickness dip %g", tr->v[k][cd]);
    cr_expect(tr->v[k][cxb] > 0 && tr->v[k][cxb] < 1e-6, "run: x_thick_bump %g", tr->v[k][cxb]);
  }
  /* at 1 s the surface's minimum is the elastic undulation, microns away */
  cr_expect_lt(tr->v[1][cxs], -3e-6, "surface dip at %g", tr->v[1][cxs]);
  cr_expect_lt(tl->v[1][cxs], -3e-6, "surface dip at %g", tl->v[1][cxs]);

  /* the run's thickness dip against its own profile: the lowest cell of
   * h - delta within 1 um left of the step, and the parabola's vertex below
   * it by at most a quarter of the larger rise to a neighbour, (a-b)^2 /
   * (8 (a+b)) <= max(a, b)/4 */
  char path[512];
  snprintf(path, sizeof path, "%s/profiles.csv", dr);
  FILE *f = fopen(path, "r");
  cr_assert(f);
  static char line[512];
  enum { NC = 64 };
  double cells[4][NC];
  int nc[4] = {0, 0, 0, 0};
  cr_assert(fgets(line, sizeof line, f));
  while (fgets(line, sizeof line, f)) {
    double v[6];
    if (sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf", v, v + 1, v + 2, v + 3, v + 4, v + 5) != 6)
      continue;
    int k = v[0] == 1.0 ? 1 : v[0] == 10.0 ? 2 : v[0] == 100.0 ? 3 : 0;
    if (k && v[1] < 0 && v[1] > -1e-6 && nc[k] < NC) cells[k][nc[k]++] = v[2] - v[3];
  }
  fclose(f);
  for (int k = 1; k <= 3; k++) {
    int im = 1;
    for (int i = 1; i + 1 < nc[k]; i++)
      if (cells[k][i] < cells[k][im]) im = i;
    double f0 = cells[k][im], rise = fmax(cells[k][im - 1] - f0, cells[k][im + 1] - f0);
    cr_expect(tr->v[k][cd] <= f0 && tr->v[k][cd] >= f0 - rise / 4,
              "t = %g: dip %.9g, lowest cell %.9g, rise %.3g", p.t_out[k - 1], tr->v[k][cd], f0,
              rise);
  }

  /* h_d_fixed at the reference time (the last output) is h at the linear
   * solution's dip: the linear result's own h_dip there */
  int cf = col(tl, "h_d_fixed_m");
  cr_expect(fabs(tl->v[3][cf] - tl->v[3][chs]) < 1e-6 * 120e-9, "h_d_fixed %.12g, h_dip %.12g",
            tl->v[3][cf], tl->v[3][chs]);
  cr_expect(isnan(tl->v[0][cf]) && isnan(tr->v[0][cf]));
  cr_expect(isfinite(tr->v[1][cf]) && isfinite(tr->v[2][cf]));

  /* linear's summary says what it solves */
  snprintf(path, sizeof path, "%s/summary.json", dl);
  f = fopen(path, "r");
  cr_assert(f);
  static char js[16384];
  size_t n = fread(js, 1, sizeof js - 1, f);
  js[n] = '\0';
  fclose(f);
  cJSON *root = cJSON_Parse(js);
  cJSON *par = cJSON_GetObjectItem(root, "parameters");
  cr_expect_str_eq(cJSON_GetObjectItem(par, "mobility")->valuestring, "linear");
  cr_expect_str_eq(cJSON_GetObjectItem(par, "drag")->valuestring, "linear");
  cJSON_Delete(root);
  sl_linear_destroy(&L);
  free(tl);
  free(tr);
  free(t8);
  remove_dir(dl);
  remove_dir(dr);
  remove_dir(dl8);
}

Test(series, deck_keys)
{
  char text[1024];
  sl_params p;
  const char *bad[] = {
      "outputs = 1 s, 10 s\nseries_first = 1 s\nseries_count = 5",
      "outputs = 1 s, 10 s\nseries_first = 2 s\nseries_last = 1 s\nseries_count = 5",
      "outputs = 1 s, 10 s\nseries_first = 1 s\nseries_last = 20 s\nseries_count = 5",
      "outputs = 1 s, 10 s\nseries_first = 1 s\nseries_last = 10 s\nseries_count = 1"};
  const char *why[] = {"series_last", "series_first < series_last", "last output time",
                       "series_count"};
  for (int k = 0; k < 4; k++) {
    snprintf(text, sizeof text, FIG5, "mu = 25 kPa\ns0 = 2 um", 256L, bad[k]);
    cr_expect_lt(load_text(text, &p), 0, "accepted: %s", bad[k]);
    cr_expect(strstr(sl_error_message(), why[k]), "'%s': %s", bad[k], sl_error_message());
  }
  snprintf(text, sizeof text, FIG5, "mu = 25 kPa\ns0 = 2 um", 256L,
           "outputs = 1 s, 10 s\nseries_first = 100 ms\nseries_last = 10 s\nseries_count = 7");
  cr_assert_eq(load_text(text, &p), SL_OK, "%s", sl_error_message());
  cr_expect_eq(p.series_first, 0.1);
  cr_expect_eq(sl_params_series_time(&p, 6), 10.0);
  cr_expect(fabs(sl_params_series_time(&p, 3) - 1.0) < 1e-15);
  /* the effective deck keeps them (and loads again to the same values) */
  int rc;
  char *buf = printed(sl_deck_write, &p, &rc);
  cr_assert_eq(rc, SL_OK);
  cr_expect(strstr(buf, "series_count = 7"), "%s", buf);
  sl_params q;
  cr_assert_eq(load_text(buf, &q), SL_OK, "%s", sl_error_message());
  cr_expect(q.series_first == p.series_first && q.series_last == p.series_last &&
            q.series_count == 7);
  free(buf);
  /* none: not echoed */
  snprintf(text, sizeof text, FIG5, "mu = 25 kPa\ns0 = 2 um", 256L, "outputs = 1 s");
  cr_assert_eq(load_text(text, &p), SL_OK);
  cr_expect_eq(p.series_count, 0);
  buf = printed(sl_deck_write, &p, &rc);
  cr_assert_eq(rc, SL_OK);
  cr_expect(!strstr(buf, "series_count") && !strstr(buf, "series_first"), "%s", buf);
  free(buf);
}

/* With the nonlinear wall shear h is not a linear map of Delta: the rate
 * through that map would be wrong, so w_exponent is empty; the linear wall
 * shear keeps it. */
Test(series, exponent_with_the_wall_shear, .timeout = 60)
{
  for (int k = 0; k < 2; k++) {
    char text[1024], dir[64], sub[128];
    sl_params p;
    snprintf(sub, sizeof sub, "mu = 25 kPa\ns0 = 2 um\n[model]\nwall_shear = %s",
             k ? "nonlinear" : "linear");
    snprintf(text, sizeof text, FIG5, sub, 256L, "outputs = 12.5 s, 2.385e3 s");
    run_into(text, 0, dir, &p);
    table *tb = series_of(dir);
    int cn = col(tb, "w_exponent");
    for (int i = 1; i < tb->nrows; i++)
      cr_expect(k ? isnan(tb->v[i][cn]) : tb->v[i][cn] > 0.05 && tb->v[i][cn] < 0.3,
                "wall_shear %s, row %d: exponent %g", k ? "nonlinear" : "linear", i, tb->v[i][cn]);
    free(tb);
    remove_dir(dir);
  }
}

/* --resume of a dense-series run interrupted after its second block with
 * series rows beyond it: the rows after the kept time are dropped and made
 * again, so the result has the uninterrupted run's rows, time for time. */
Test(series, resume_with_a_dense_series, .timeout = 120)
{
  char text[1024], dir[64], deck[] = "/tmp/sl_test_series_deck_XXXXXX";
  sl_params p;
  snprintf(text, sizeof text, FIG5, "mu = 25 kPa\ns0 = 2 um", 256L,
           "outputs = 1 s, 100 s, 1e4 s\nseries_first = 0.5 s\nseries_last = 1e4 s\n"
           "series_count = 40\n[solver]\nrtol = 1e-6"); /* not auto: the continuation agrees
                                                      to the tolerances */
  run_into(text, 0, dir, &p);
  table *whole = series_of(dir);
  char path[512], cmd[1024];
  /* cut profiles.csv after its second block (t = 1 s), series.csv after 30 s */
  snprintf(path, sizeof path, "%s/profiles.csv", dir);
  FILE *f = fopen(path, "r");
  cr_assert(f);
  static char line[512];
  long keep = 0, rows = 0;
  while (fgets(line, sizeof line, f) && rows < 1 + 2 * p.cells) {
    if (line[0] == '\n') continue; /* a block separator */
    rows++;
    keep = ftell(f);
  }
  fclose(f);
  cr_assert_eq(truncate(path, keep), 0);
  snprintf(path, sizeof path, "%s/series.csv", dir);
  f = fopen(path, "r");
  cr_assert(f);
  keep = 0;
  cr_assert(fgets(line, sizeof line, f));
  keep = ftell(f);
  while (fgets(line, sizeof line, f) && strtod(line, NULL) <= 30.0) keep = ftell(f);
  fclose(f);
  cr_assert_eq(truncate(path, keep), 0);
  snprintf(path, sizeof path, "%s/summary.json", dir);
  f = fopen(path, "r");
  static char js[65536];
  size_t n = fread(js, 1, sizeof js - 1, f);
  js[n] = '\0';
  fclose(f);
  cJSON *root = cJSON_Parse(js);
  cr_assert(root);
  cJSON_ReplaceItemInObject(root, "status", cJSON_CreateString("interrupted"));
  char *out = cJSON_Print(root);
  f = fopen(path, "w");
  fputs(out, f);
  fclose(f);
  cJSON_free(out);
  cJSON_Delete(root);
  /* the same deck, as a file, resumed */
  int fd = mkstemp(deck);
  cr_assert(fd >= 0);
  f = fdopen(fd, "w");
  fputs(text, f);
  fclose(f);
  snprintf(cmd, sizeof cmd, "%s run %s -o %s --resume > /dev/null", bin_path(), deck, dir);
  cr_expect_eq(system(cmd), 0, "%s", cmd);
  unlink(deck);
  table *res = series_of(dir);
  cr_expect_eq(res->nrows, whole->nrows);
  int ct = col(res, "t_s"), cw = col(res, "w_m");
  for (int i = 0; i < res->nrows && i < whole->nrows; i++) {
    cr_expect_eq(res->v[i][ct], whole->v[i][ct], "row %d", i);
    /* CVODE starts afresh at 1 s: the tolerances, not the bits */
    cr_expect(fabs(res->v[i][cw] - whole->v[i][cw]) < 1e-4 * whole->v[i][cw], "row %d: w %g %g", i,
              res->v[i][cw], whole->v[i][cw]);
  }
  cr_expect_eq(profile_blocks(dir), 4);
  free(whole);
  free(res);
  remove_dir(dir);
}

/* ------------------------------------------- the width at fourth order (issue 20)
 * The exact w of the linearised Fig. 5 deck (h1 = h2 = 120 nm, 25 kPa, 2 um,
 * mobility and drag linear, the default domain and grid: 2048 cells, order
 * 4): the 0.4 and 0.6 crossings of the exact surface, found here by
 * bisection on the solution itself (the infinite line for `linear`, whose
 * profile is that solution at the centres; the cosine modes of the domain
 * for `run`, which solves on it), and the exact local exponent by a centred
 * difference of ln w in ln t (step 1e-3: error ~1e-7). */
typedef struct {
  sl_linear *L;
  sl_linear_modal *M;
} exact_sol;

static double exact_h(exact_sol *e, double t, double x)
{
  double h;
  if (e->L)
    cr_assert_eq(sl_linear_eval(e->L, t, 1, &x, &h, NULL, NULL, NULL), SL_OK);
  else
    cr_assert_eq(sl_linear_modal_eval(e->M, t, 1, &x, &h, NULL, NULL, NULL), SL_OK);
  return h;
}

/* The crossing of h = level nearest x = 0 (the step), h rising through it:
 * walk out from 0 in steps of 1 nm for a bracket, then bisect to 1e-18 m. */
static double exact_crossing(exact_sol *e, double t, double level)
{
  double a = 0.0, fa = exact_h(e, t, a) - level, dir = fa > 0.0 ? -1.0 : 1.0, b = a, fb = fa;
  for (int k = 0; k < 100000 && (fb > 0.0) == (fa > 0.0); k++) {
    a = b;
    fa = fb;
    b += dir * 1e-9;
    fb = exact_h(e, t, b) - level;
  }
  cr_assert((fb > 0.0) != (fa > 0.0), "no crossing of %g at t = %g", level, t);
  while (fabs(b - a) > 1e-18) {
    double m = 0.5 * (a + b), fm = exact_h(e, t, m) - level;
    if ((fm > 0.0) == (fa > 0.0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

static double exact_w(exact_sol *e, const sl_params *p, double t)
{
  return exact_crossing(e, t, p->h1 + 0.6 * p->h2) - exact_crossing(e, t, p->h1 + 0.4 * p->h2);
}

Test(series, width_at_fourth_order_against_the_linear_solution, .timeout = 120)
{
  char text[1024], dir[2][64];
  sl_params p;
  snprintf(text, sizeof text, FIG5,
           "mu = 25 kPa\ns0 = 2 um\n[model]\nmobility = linear\ndrag = linear", 2048L,
           "outputs = 1 s, 10 s, 100 s, 1000 s, 1e4 s, 1e5 s");
  exact_sol ex[2] = {{NULL, NULL}, {NULL, NULL}}; /* 0: the domain's modes, 1: the line */
  run_into(text, 0, dir[0], &p);
  run_into(text, 1, dir[1], &p);
  cr_assert_eq(p.order, 4);
  const double xs[4] = {p.xmin, 0.0, 0.0, p.xmax};
  const double ds[4] = {-0.5 * p.h2, -0.5 * p.h2, 0.5 * p.h2, 0.5 * p.h2};
  cr_assert_eq(sl_linear_modal_create(&ex[0].M, &p, 4, xs, ds), SL_OK, "%s", sl_error_message());
  cr_assert_eq(sl_linear_create(&ex[1].L, &p), SL_OK, "%s", sl_error_message());
  const char *name[2] = {"run", "linear"};
  for (int r = 0; r < 2; r++) {
    table *tb = series_of(dir[r]);
    int ct = col(tb, "t_s"), cw = col(tb, "w_m"), cn = col(tb, "w_exponent");
    cr_assert_eq(tb->nrows, 7);
    double werr_max = 0.0, nerr_max = 0.0;
    for (int i = 1; i < tb->nrows; i++) {
      double t = tb->v[i][ct], e = 1e-3, w = exact_w(&ex[r], &p, t);
      double expo = log(exact_w(&ex[r], &p, t * (1 + e)) / exact_w(&ex[r], &p, t * (1 - e))) /
                    log((1 + e) / (1 - e));
      double werr = fabs(tb->v[i][cw] - w) / w, nerr = fabs(tb->v[i][cn] - expo);
      fprintf(stderr,
              "series: %s t = %g s: w %.9g um (exact %.9g), rel. error %.2e; exponent %.6f "
              "(exact %.6f), error %.2e\n",
              name[r], t, tb->v[i][cw] * 1e6, w * 1e6, werr, tb->v[i][cn], expo, nerr);
      if (t == 1.0) cr_expect_lt(werr, 1e-4, "%s: w at 1 s off by %.3g relative", name[r], werr);
      cr_expect_lt(nerr, 3e-4, "%s: w_exponent at %g s off by %.3g", name[r], t, nerr);
      werr_max = fmax(werr_max, werr);
      nerr_max = fmax(nerr_max, nerr);
    }
    fprintf(stderr, "series: %s: largest w error %.2e relative, w_exponent %.2e\n", name[r],
            werr_max, nerr_max);
    free(tb);
    remove_dir(dir[r]);
  }
  sl_linear_modal_destroy(&ex[0].M);
  sl_linear_destroy(&ex[1].L);
}
