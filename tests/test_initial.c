/*
 * test_initial.c - the starting states of [initial] (src/solve/initial.c) and what
 * runs from them.
 *
 * Independent checks: the step's and the smooth step's cell averages against
 * Gauss-Legendre quadrature of sign and tanh written here; a CSV profile's
 * cell averages against the exact integral of its linear pieces; the surface
 * height column against the film's own forward map (Delta -> h); every bad
 * file provoked on purpose (exit-2 class SL_ERR_DECK naming file:line); a
 * smoothed-step run against a method-of-lines solution of the rigid-substrate
 * lubrication equation written here (finite differences, CVODE with a band
 * solver); a CSV sampling the smooth step finely against the smooth_step run;
 * the modal linear solution (`softlevel linear` of a profile) against the
 * infinite-line quadrature for the step.  Runs go in-process (sl_deck_load ->
 * sl_outdir_open -> sl_driver_run/linear) into mkdtemp directories.  Run from
 * the repository root.
 */
#include <criterion/criterion.h>
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>
#include <unistd.h>

#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_film.h"
#include "sl_grid.h"
#include "sl_initial.h"
#include "sl_output.h"
#include "sl_scene.h"
#include "support.h"

/* ------------------------------------------------------------- helpers */

static sl_params base(void)
{
  return film_case(117e-9, 93e-9, 0.0291, 2.21e6, 17.3e3, 1.93e-6, -4.7e-6, 3.9e-6, 96, 0, 0);
}

/* 8-point Gauss-Legendre on [a, b], in pieces: the mean of f. */
static double gl_mean(double (*f)(double, const sl_params *), const sl_params *p, double a,
                      double b, int pieces)
{
  static const double xg[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                               0.9602898564975363};
  static const double wg[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                               0.1012285362903763};
  double s = 0.0, h = (b - a) / pieces;
  for (int k = 0; k < pieces; k++) {
    double c = a + (k + 0.5) * h, r = 0.5 * h;
    for (int j = 0; j < 4; j++) s += wg[j] * r * (f(c - r * xg[j], p) + f(c + r * xg[j], p));
  }
  return s / (b - a);
}

static double tanh_delta(double x, const sl_params *p)
{
  return 0.5 * p->h2 * tanh((x - p->x_step) / p->width);
}

static const char *tmp_file(const char *text)
{
  static char path[64];
  snprintf(path, sizeof path, "/tmp/sl_test_initial_XXXXXX");
  int fd = mkstemp(path);
  cr_assert(fd >= 0);
  size_t n = strlen(text);
  cr_assert_eq(write(fd, text, n), (ssize_t)n);
  close(fd);
  return path;
}

/* One run's h (ntimes x cells) and volumes, read back from its files. */
typedef struct {
  long n, nt;
  double t[64], vol[64], *h;
  double scale;
} result;

static void read_result(const char *dir, long n, result *r)
{
  memset(r, 0, sizeof *r);
  r->n = n;
  static char line[4096];
  FILE *f = open_csv(dir, "series.csv");
  while (fgets(line, sizeof line, f)) {
    cr_assert(r->nt < 64);
    r->t[r->nt] = strtod(line, NULL);
    char *c = line; /* volume_m2 is the 8th column */
    for (int k = 0; k < 7 && c; k++) c = strchr(c, ',') ? strchr(c, ',') + 1 : NULL;
    cr_assert(c, "series.csv: '%s'", line);
    r->vol[r->nt++] = strtod(c, NULL);
  }
  fclose(f);
  r->h = malloc((size_t)(n * r->nt) * sizeof *r->h);
  cr_assert(r->h);
  f = open_csv(dir, "profiles.csv");
  long i = 0;
  double v[6];
  while (fgets(line, sizeof line, f)) {
    if (!strcmp(line, "\n")) continue; /* the block separator */
    cr_assert(i < n * r->nt);
    cr_assert_eq(sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]),
                 6);
    r->h[i++] = v[2];
  }
  fclose(f);
  cr_assert_eq(i, n * r->nt);
  char *path = join(dir, "summary.json"), *js = slurp(path);
  cr_assert(js, "cannot read %s", path);
  const char *s = strstr(js, "\"scale_m\":");
  r->scale = s ? strtod(s + 10, NULL) : NAN;
  free(js);
  free(path);
}

/* Load the deck text (written to dir/NAME.deck, next to the files it
 * names), run it (linear: the linear solution) into dir/NAME and read the
 * result; the run's parameters into *pout when not NULL. */
static void run_named(const char *dir, const char *name, const char *text, int linear, result *r,
                      sl_params *pout)
{
  char path[4200], out[4200];
  snprintf(path, sizeof path, "%s/%s.deck", dir, name);
  snprintf(out, sizeof out, "%s/%s", dir, name);
  write_text(path, text);
  sl_params p;
  cr_assert_eq(sl_deck_load(path, &p), SL_OK, "%s", sl_error_message());
  run_params(&p, out, linear, NULL);
  read_result(out, p.cells, r);
  if (pout) *pout = p;
}

/* run_named into dir/case, removed after. */
static void run_deck(const char *dir, const char *text, int linear, result *r, sl_params *pout)
{
  run_named(dir, "case", text, linear, r, pout);
  char path[4200];
  snprintf(path, sizeof path, "%s/case", dir);
  rm_tree(path);
  snprintf(path, sizeof path, "%s/case.deck", dir);
  unlink(path);
}

/* run_deck of deck (into *a) and of common with [initial] shape = profile
 * from the CSV csv in dir (into *b), linear: the linear solution; both must
 * have nt times. */
static void run_against_profile(const char *dir, const char *deck, const char *common,
                                const char *csv, int linear, long nt, result *a, result *b)
{
  char text[4096];
  snprintf(text, sizeof text, "%s[initial]\nshape = profile\nfile = %s\n", common, csv);
  run_deck(dir, deck, linear, a, NULL);
  run_deck(dir, text, linear, b, NULL);
  cr_assert_eq(a->nt, nt);
  cr_assert_eq(b->nt, nt);
}

static double max_diff(const result *a, const result *b, long k)
{
  double m = 0.0;
  for (long i = 0; i < a->n; i++) m = fmax(m, fabs(a->h[k * a->n + i] - b->h[k * b->n + i]));
  return m;
}

/* ------------------------------------------------------------- shapes */

static double sign_delta(double x, const sl_params *p)
{
  return x < p->x_step ? -0.5 * p->h2 : x > p->x_step ? 0.5 * p->h2 : 0.0;
}

/* Step: exact cell averages wherever the step falls (inside a cell, on a
 * face), the far cells exactly +-h2/2, and the volume exact. */
Test(initial, step_exact_cell_means)
{
  double steps[] = {0.0, 1.2345e-6, -4.7e-6 + 7 * 8.6e-6 / 96};
  for (int c = 0; c < 3; c++) {
    sl_params p = base();
    p.order = 2; /* order 4 starts from the cut cosine series (the next test) */
    p.x_step = steps[c];
    sl_grid *g;
    cr_assert_eq(sl_grid_create(&g, p.cells, p.xmin, p.xmax), SL_OK);
    double D[96], t0 = -1;
    sl_frame sc;
    cr_assert_eq(sl_initial_state(&p, g, D, &t0, &sc), SL_OK, "%s", sl_error_message());
    cr_expect_eq(t0, 0.0);
    cr_expect(sc.step_like && sc.x_c == p.x_step && sc.h_left == p.h1 && sc.dh == p.h2 &&
              sc.scale == p.h2);
    double s = 0;
    for (long i = 0; i < p.cells; i++) {
      double xl = p.xmin + i * g->dx;
      double ref = gl_mean(sign_delta, &p, xl, xl + g->dx, 1);
      if (xl < p.x_step && p.x_step < xl + g->dx) /* the cell with the jump: split there */
        ref = ((p.x_step - xl) * -0.5 * p.h2 + (xl + g->dx - p.x_step) * 0.5 * p.h2) / g->dx;
      cr_expect(fabs(D[i] - ref) <= 1e-15 * p.h2, "cell %ld: %.17g vs %.17g", i, D[i], ref);
      s += D[i] * g->dx;
    }
    double exact = 0.5 * p.h2 * ((p.xmax - p.x_step) - (p.x_step - p.xmin));
    cr_expect(fabs(s - exact) < 1e-13 * p.h2 * (p.xmax - p.xmin), "volume %g vs %g", s, exact);
    cr_expect_eq(D[0], -0.5 * p.h2);
    cr_expect_eq(D[p.cells - 1], 0.5 * p.h2);
    sl_grid_destroy(&g);
  }
}

/* Order 4: the step is the cell averages of its cosine series cut at N
 * modes.  Its volume is the step's exactly; it differs from the exact cell
 * means only by the cut's ringing, which decays away from the step (the
 * first mode left out, m = N, has wavelength 2 dx: it alternates cell to
 * cell with amplitude ~ h2 dx/(pi d) at a distance d), so it is not the
 * exact means even at the ends. */
Test(initial, step_order_4_alias_free)
{
  sl_params p = base();
  p.order = 4;
  p.x_step = 0.0;
  sl_grid *g;
  cr_assert_eq(sl_grid_create(&g, p.cells, p.xmin, p.xmax), SL_OK);
  double D[96], t0 = -1, s = 0;
  cr_assert_eq(sl_initial_state(&p, g, D, &t0, NULL), SL_OK, "%s", sl_error_message());
  double worst_far = 0;
  for (long i = 0; i < p.cells; i++) {
    s += D[i] * g->dx;
    double d = fabs(g->x[i] - p.x_step);
    double exact = g->x[i] < p.x_step ? -0.5 * p.h2 : 0.5 * p.h2;
    if (d > 20 * g->dx) worst_far = fmax(worst_far, fabs(D[i] - exact) * d / (g->dx * p.h2));
  }
  double exact = 0.5 * p.h2 * ((p.xmax - p.x_step) - (p.x_step - p.xmin));
  cr_expect(fabs(s - exact) < 1e-13 * p.h2 * (p.xmax - p.xmin), "volume %g vs %g", s, exact);
  cr_expect(worst_far < 0.5, "ringing times distance/dx: %g h2 (expected ~1/pi)", worst_far);
  cr_expect(fabs(D[0] + 0.5 * p.h2) > 1e-6 * p.h2, "order 4 is not the cell means");
  sl_grid_destroy(&g);
}

/* Smooth step: the log-cosh averages against 8-point Gauss-Legendre of tanh
 * (64 pieces per cell) for widths from 1/40 of a cell (a near-sharp step) to
 * 5 cells; no overflow far from the step (|u| ~ 3e5); the volume is the exact
 * integral (h2/2) w [log cosh] at the ends. */
Test(initial, smooth_step_exact_cell_means)
{
  double widths[] = {2.24e-9, 52.5e-9, 0.45e-6};
  for (int c = 0; c < 3; c++) {
    sl_params p = base();
    p.initial = SL_INITIAL_SMOOTH_STEP;
    p.width = widths[c];
    p.x_step = 0.4321e-6;
    sl_grid *g;
    cr_assert_eq(sl_grid_create(&g, p.cells, p.xmin, p.xmax), SL_OK);
    double D[96], t0;
    cr_assert_eq(sl_initial_state(&p, g, D, &t0, NULL), SL_OK, "%s", sl_error_message());
    double worst = 0, s = 0;
    for (long i = 0; i < p.cells; i++) {
      double xl = p.xmin + i * g->dx, xr = i + 1 == p.cells ? p.xmax : xl + g->dx;
      double ref = gl_mean(tanh_delta, &p, xl, xr, 64);
      worst = fmax(worst, fabs(D[i] - ref));
      s += D[i] * (xr - xl);
    }
    cr_expect(worst < 2e-14 * p.h2, "width %g: worst %.3g h2", p.width, worst / p.h2);
    double ua = (p.xmin - p.x_step) / p.width, ub = (p.xmax - p.x_step) / p.width;
    double lc_a = fabs(ua) + log1p(exp(-2 * fabs(ua))), lc_b = fabs(ub) + log1p(exp(-2 * fabs(ub)));
    double exact = 0.5 * p.h2 * p.width * (lc_b - lc_a);
    cr_expect(fabs(s - exact) < 1e-13 * p.h2 * (p.xmax - p.xmin), "volume %g vs %g", s, exact);
    sl_grid_destroy(&g);
  }
}

/* ------------------------------------------------------------- profiles */

/* A thickness profile with comments, a byte order mark, an ignored column and
 * mixed units: cell averages are the exact integrals of the linear pieces,
 * here against a piecewise quadratic integral computed independently (each
 * piece's trapezoid clipped by hand); the volume is exact. */
Test(initial, profile_thickness_cell_averages_and_mass)
{
  sl_params p = base();
  p.initial = SL_INITIAL_PROFILE;
  p.cells = 37;
  /* samples: x in um, thickness in nm, irregular spacing, beyond the domain */
  static char csv[1 << 16];
  int len = snprintf(csv, sizeof csv,
                     "\xEF\xBB\xBF# a synthetic scan\nquality [1], x [um] , "
                     "thickness [nm]\n");
  double xs[200], vs[200];
  int ns = 0;
  for (double x = -5.0; x < 4.3; x += 0.0731 + 0.05 * sin(3.0 * ns)) {
    xs[ns] = x;
    vs[ns] = 150.0 + 40.0 * tanh(x / 0.7) + 3.0 * sin(11.0 * x);
    len += snprintf(csv + len, sizeof csv - len, "%d,%.17g,%.17g\n", ns % 3, x, vs[ns]);
    ns++;
  }
  len += snprintf(csv + len, sizeof csv - len, "\n# end\n");
  p.initial_file = tmp_file(csv);
  sl_grid *g;
  cr_assert_eq(sl_grid_create(&g, p.cells, p.xmin, p.xmax), SL_OK);
  double D[37], t0;
  sl_frame sc;
  cr_assert_eq(sl_initial_state(&p, g, D, &t0, &sc), SL_OK, "%s", sl_error_message());
  /* the exact integral of the interpolant over [a, b], by sampling the
   * interpolant at the piece ends and Simpson (exact for linear pieces) */
  double total = 0, worst = 0, h0 = sl_params_h0(&p);
  for (long i = 0; i < p.cells; i++) {
    double a = p.xmin + i * g->dx, b = i + 1 == p.cells ? p.xmax : a + g->dx, in = 0;
    for (int k = 0; k + 1 < ns; k++) {
      double lo = fmax(a, xs[k] * 1e-6), hi = fmin(b, xs[k + 1] * 1e-6);
      if (!(hi > lo)) continue;
      double sl = (vs[k + 1] - vs[k]) / ((xs[k + 1] - xs[k]) * 1e-6);
      double fa = vs[k] + sl * (lo - xs[k] * 1e-6), fb = vs[k] + sl * (hi - xs[k] * 1e-6);
      double fm = vs[k] + sl * (0.5 * (lo + hi) - xs[k] * 1e-6);
      in += (hi - lo) * (fa + 4 * fm + fb) / 6.0 * 1e-9;
    }
    worst = fmax(worst, fabs(D[i] + h0 - in / (b - a)));
    total += in;
  }
  cr_expect(worst < 1e-12 * p.h2, "worst cell %.3g h2", worst / p.h2);
  double vol = 0;
  for (long i = 0; i < p.cells; i++) vol += (h0 + D[i]) * g->dx;
  cr_expect(fabs(vol - total) < 1e-14 * total, "volume %.17g vs %.17g", vol, total);
  cr_expect(!sc.step_like && sc.scale > 60e-9 && sc.scale < 100e-9, "scale %g", sc.scale);
  unlink(p.initial_file);
  sl_grid_destroy(&g);
}

/* An h column: the thickness derived with (1 + a) maps back, through the
 * film's own Delta -> h, onto the cell averages of h (to round-off), and the
 * mean of Delta is the mean of h - h0 exactly; on a rigid substrate h is
 * the thickness. */
Test(initial, profile_surface_height_inverts_the_filter)
{
  for (int rigid = 0; rigid < 2; rigid++) {
    sl_params p = base();
    p.order = 2; /* at order 4 the film's fields are centre values, not cell averages */
    p.initial = SL_INITIAL_PROFILE;
    if (rigid) p.substrate = SL_SUBSTRATE_RIGID, p.mu = p.s0 = 0;
    static char csv[1 << 16], csvt[1 << 16];
    int len = snprintf(csv, sizeof csv, "x [nm],h [angstrom]\n");
    int lent = snprintf(csvt, sizeof csvt, "x [nm],thickness [angstrom]\n");
    for (int k = 0; k <= 400; k++) {
      double x = -4700.0 + k * 8600.0 / 400, h = 1635.0 + 465.0 * tanh((x - 300) / 400.0);
      len += snprintf(csv + len, sizeof csv - len, "%.17g,%.17g\n", x, h);
      lent += snprintf(csvt + lent, sizeof csvt - lent, "%.17g,%.17g\n", x, h);
    }
    sl_grid *g;
    cr_assert_eq(sl_grid_create(&g, p.cells, p.xmin, p.xmax), SL_OK);
    double D[96], Dt[96], t0, h[96];
    p.initial_file = tmp_file(csvt);
    cr_assert_eq(sl_initial_state(&p, g, Dt, &t0, NULL), SL_OK, "%s", sl_error_message());
    unlink(p.initial_file);
    p.initial_file = tmp_file(csv);
    cr_assert_eq(sl_initial_state(&p, g, D, &t0, NULL), SL_OK, "%s", sl_error_message());
    unlink(p.initial_file);
    /* Dt holds the cell averages of the same numbers read as a thickness */
    sl_film *F;
    cr_assert_eq(sl_film_create(&F, &p, g), SL_OK);
    sl_film_fields(F, D, h, NULL, NULL, NULL, NULL);
    double worst = 0, sd = 0, st = 0, change = 0;
    for (long i = 0; i < p.cells; i++) {
      worst = fmax(worst, fabs(h[i] - (sl_params_h0(&p) + Dt[i])));
      change = fmax(change, fabs(D[i] - Dt[i]));
      sd += D[i];
      st += Dt[i];
    }
    cr_expect(worst < 1e-12 * p.h2, "rigid %d: h back to %.3g h2", rigid, worst / p.h2);
    cr_expect(fabs(sd - st) < 1e-13 * p.h2 * p.cells, "rigid %d: mean", rigid);
    if (rigid)
      cr_expect(change < 1e-15 * p.h2, "rigid: h is the thickness");
    else
      cr_expect(change > 1e-3 * p.h2, "elastic: the solid's response is undone (%.3g h2)",
                change / p.h2);
    destroy_film(&F, &g);
  }
}

/* Every bad file: SL_ERR_DECK, "FILE:LINE: " (or "FILE: " for whole-file
 * problems) and what was expected. */
static void expect_bad(const char *csv, int line, const char *needle, sl_substrate sub)
{
  sl_params p = base();
  p.initial = SL_INITIAL_PROFILE;
  if (sub == SL_SUBSTRATE_RIGID) p.substrate = sub, p.mu = p.s0 = 0;
  const char *path = csv ? tmp_file(csv) : "/tmp/sl_test_initial_no_such_file.csv";
  p.initial_file = path;
  int rc = sl_initial_check(&p);
  const char *msg = sl_error_message();
  cr_expect_eq(rc, SL_ERR_DECK, "rc %d: %s", rc, msg);
  char head[128];
  if (line > 0)
    snprintf(head, sizeof head, "%s:%d: ", path, line);
  else
    snprintf(head, sizeof head, "%s: ", path);
  cr_expect(!strncmp(msg, head, strlen(head)), "'%s' does not start with '%s'", msg, head);
  cr_expect(strstr(msg, needle), "'%s' lacks '%s'", msg, needle);
  if (csv) unlink(path);
}

#define OK_ROWS "-5,100\n0,120\n4,140\n"

Test(initial, bad_profiles)
{
  static const struct {
    const char *csv; /* NULL: a file that does not exist */
    int line;        /* the line the message names; 0: none */
    const char *needle;
    sl_substrate sub;
  } cases[] = {
      {"x [um],thickness [nm]\n-5,100\n0,120\n-1,130\n4,140\n", 4, "expected x strictly increasing",
       SL_SUBSTRATE_ELASTIC},
      {"x [um],thickness [nm]\n-5,100\n0,120\n0,130\n4,140\n", 4, "strictly increasing",
       SL_SUBSTRATE_ELASTIC},
      {"x,thickness [nm]\n" OK_ROWS, 1, "column 'x': expected its unit in brackets",
       SL_SUBSTRATE_ELASTIC},
      {"x [um],h\n" OK_ROWS, 1, "column 'h': expected its unit", SL_SUBSTRATE_ELASTIC},
      {"x [um],h []\n" OK_ROWS, 1, "column 'h': expected its unit", SL_SUBSTRATE_ELASTIC},
      {"x [s],h [nm]\n" OK_ROWS, 1, "column 'x [s]': expected a length unit", SL_SUBSTRATE_ELASTIC},
      {"x [um],h [Pa]\n" OK_ROWS, 1, "not convertible to m", SL_SUBSTRATE_ELASTIC},
      {"x [um],h [furlongz]\n" OK_ROWS, 1, "unknown unit 'furlongz'", SL_SUBSTRATE_ELASTIC},
      {"x [um],h [nm]\n-4,100\n0,120\n4,140\n", 2, "covering the domain", SL_SUBSTRATE_ELASTIC},
      {"x [um],h [nm]\n-5,100\n0,120\n3.8,140\n", 4, "covering the domain", SL_SUBSTRATE_ELASTIC},
      {"x [um],h [nm]\n-5,100\n0,nan\n4,140\n", 3, "column 'h': expected a finite number",
       SL_SUBSTRATE_ELASTIC},
      {"x [um],h [nm]\n-5,100\ninf,120\n4,140\n", 3, "column 'x': expected a finite",
       SL_SUBSTRATE_ELASTIC},
      {"x [um],h [nm]\n-5,100\n0,1e309\n4,140\n", 3, "finite number, got '1e309'",
       SL_SUBSTRATE_ELASTIC},
      {"x [um],h [nm]\n-5,100\n0,12o\n4,140\n", 3, "expected a number, got '12o'",
       SL_SUBSTRATE_ELASTIC},
      {"x [um],thickness [nm]\n-5,100\n0,-0.5\n4,140\n", 3, "expected a thickness >= 0, got '-0.5'",
       SL_SUBSTRATE_ELASTIC},
      /* a thickness of zero over a whole cell, and a surface below the solid */
      {"x [um],thickness [nm]\n-5,0\n4,0\n", 2, "thicker than zero", SL_SUBSTRATE_RIGID},
      {"x [um],h [nm]\n-5,100\n-1,-400\n4,140\n", 2, "thicker than zero", SL_SUBSTRATE_RIGID},
      {"thickness [nm],y [nm]\n" OK_ROWS, 1, "got no column 'x'", SL_SUBSTRATE_ELASTIC},
      {"x [um],y [nm]\n" OK_ROWS, 1, "'h [unit]' (surface height) or 'thickness",
       SL_SUBSTRATE_ELASTIC},
      {"x [um],h [nm],x [nm]\n-5,1,2\n", 1, "one column 'x', got two (columns 1 and 3)",
       SL_SUBSTRATE_ELASTIC},
      {"x [um],h [nm],thickness [nm]\n-5,1,2\n", 1,
       "one column 'h' or 'thickness', got 'h' (column 2) and 'thickness' (column 3)",
       SL_SUBSTRATE_ELASTIC},
      {"", 0, "got an empty file", SL_SUBSTRATE_ELASTIC},
      {"# only a comment\n\n", 0, "got an empty file", SL_SUBSTRATE_ELASTIC},
      {"x [um],h [nm]\n-5,100\n", 2, "at least 2 data rows", SL_SUBSTRATE_ELASTIC},
      {"x [um],h [nm]\n-5,100\n0,120,7\n4,140\n", 3, "expected 2 comma-separated fields",
       SL_SUBSTRATE_ELASTIC},
      {"x [um],h [nm]\n-5,100\n4,100\n", 0, "flat one", SL_SUBSTRATE_RIGID},
      {NULL, 0, "cannot open the profile", SL_SUBSTRATE_ELASTIC},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
    expect_bad(cases[k].csv, cases[k].line, cases[k].needle, cases[k].sub);
}

/* Issue 21: files that passed the checks, or failed them with an unclear
 * message. */
Test(initial, bad_profiles_issue_21)
{
  /* zeros over several cells: the mean reset's round-off made them a tiny
   * positive thickness, which passed the check and failed in the solver */
  expect_bad("x [um],thickness [nm]\n-5,150\n-2,150\n-1.9,0\n1,0\n1.1,150\n4,150\n", 4,
             "expected a film thicker than zero", SL_SUBSTRATE_RIGID);
  expect_bad("x [um],thickness [nm]\n-5,150\n-2,150\n-1.9,0\n1,0\n1.1,150\n4,150\n", 4,
             "expected a film thicker than zero", SL_SUBSTRATE_ELASTIC);
  /* CR-only line endings, more than 64 fields, tab-separated columns */
  expect_bad("x [um],h [nm]\r-5,100\r0,120\r4,140\r", 1,
             "a carriage return (CR) inside the "
             "line: a file with CR-only line endings?",
             SL_SUBSTRATE_ELASTIC);
  char wide[400] = "x [um],h [nm]\n-5,100\n0,120";
  for (int i = 0; i < 70; i++) strcat(wide, ",1");
  strcat(wide, "\n4,140\n");
  expect_bad(wide, 3,
             "expected 2 comma-separated fields as in the header (line 1), got more "
             "than 64",
             SL_SUBSTRATE_ELASTIC);
  expect_bad("x [um]\th [nm]\n-5\t100\n0\t120\n4\t140\n", 1,
             "expected comma-separated columns, got a tab inside column 1 of the header",
             SL_SUBSTRATE_ELASTIC);
  expect_bad("x [um],h [nm]\n-5,100\n0\t1,120\n4,140\n", 3,
             "(a tab: the columns are separated by commas)", SL_SUBSTRATE_ELASTIC);
  /* only plain length units */
  expect_bad("x [um],h [10 nm]\n" OK_ROWS, 1, "column 'h [10 nm]': expected a length unit",
             SL_SUBSTRATE_ELASTIC);
  expect_bad("x [um],h [nm/rad]\n" OK_ROWS, 1, "not one plain unit name", SL_SUBSTRATE_ELASTIC);
  expect_bad("x [um],h [nm sr]\n" OK_ROWS, 1, "not one plain unit name", SL_SUBSTRATE_ELASTIC);
  expect_bad("x [10 um],h [nm]\n" OK_ROWS, 1, "column 'x [10 um]'", SL_SUBSTRATE_ELASTIC);
  /* the deck's number grammar: no hexadecimal, no underflow */
  expect_bad("x [um],h [nm]\n-5,100\n0,0x78\n4,140\n", 3,
             "column 'h': expected a decimal number, got '0x78' (hexadecimal)",
             SL_SUBSTRATE_ELASTIC);
  expect_bad("x [um],h [nm]\n-5,100\n0x0p0,120\n4,140\n", 3, "(hexadecimal)", SL_SUBSTRATE_ELASTIC);
  expect_bad("x [um],thickness [nm]\n-5,100\n0,1e-400\n4,140\n", 3, "underflows",
             SL_SUBSTRATE_ELASTIC);
}

/* The same file with the units these refusals leave, read as before. */
Test(initial, plain_units_and_decimal_numbers_still_read)
{
  sl_params p = base();
  p.initial = SL_INITIAL_PROFILE;
  const char *path = tmp_file("x [\xc2\xb5m],h [angstrom]\n-5,1000\n0,1.2e3\n4,14E2\n");
  p.initial_file = path;
  cr_expect_eq(sl_initial_check(&p), SL_OK, "%s", sl_error_message());
  unlink(path);
}

/* A bad profile through the command line: exit 2 naming file:line, and the
 * output directory is not created (refused before it is touched). */
Test(initial, bad_profile_exit_2_before_the_output)
{
  char *dir = make_tmpdir();
  char path[4200], buf[4096] = "";
  snprintf(path, sizeof path, "%s/scan.csv", dir);
  FILE *f = fopen(path, "w");
  fputs("x [um],h [nm]\n-21,120\n3,240\n2,240\n21,240\n", f);
  fclose(f);
  snprintf(path, sizeof path, "%s/a.deck", dir);
  f = fopen(path, "w");
  fputs("[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
        "[substrate]\nmu = 25 kPa\ns0 = 2 um\n[initial]\nshape = profile\nfile = scan.csv\n"
        "[time]\noutputs = 1 s\n",
        f);
  fclose(f);
  const char *bin = bin_path();
  for (int c = 0; c < 2; c++) {
    char full[9200];
    if (c)
      snprintf(full, sizeof full, "%s check %s 2>&1; echo \"exit $?\"", bin, path);
    else
      snprintf(full, sizeof full, "%s run %s -q -o %s/out 2>&1; echo \"exit $?\"", bin, path, dir);
    FILE *pp = popen(full, "r");
    cr_assert(pp);
    size_t got = fread(buf, 1, sizeof buf - 1, pp);
    buf[got] = '\0';
    pclose(pp);
    char want[4300];
    snprintf(want, sizeof want, "%s/scan.csv:4: expected x strictly increasing", dir);
    cr_expect(strstr(buf, want), "%s lacks '%s'", buf, want);
    cr_expect(strstr(buf, "exit 2"), "%s", buf);
  }
  snprintf(path, sizeof path, "%s/out", dir);
  cr_expect(access(path, F_OK) != 0, "the output directory was created");
  snprintf(path, sizeof path, "%s/scan.csv", dir);
  unlink(path);
  snprintf(path, sizeof path, "%s/a.deck", dir);
  unlink(path);
  rm_tmpdir(dir);
}

/* ------------------------------------------------------------- runs */

#define FILM_DECK "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
#define ELASTIC_DECK "[substrate]\nmu = 25 kPa\ns0 = 2 um\n"

/* A profile CSV that samples the smooth step finely (thickness in nm at 16
 * samples per cell, x in um, an ignored column) reproduces the smooth_step
 * run to 1e-4 h2 at every output time, and its run conserves the volume,
 * which is the exact integral of the samples' linear pieces. */
Test(initial, profile_reproduces_smooth_step_and_conserves_mass)
{
  char *dir = make_tmpdir();
  FILE *f = open_in(dir, "scan.csv", "w");
  fprintf(f, "# samples of 120 nm + 60 nm (1 + tanh((x + 0.8 um)/120 nm))\n"
             "x [um],thickness [nm],noise [nm]\n");
  long ns = 512 * 16;
  double integral = 0, prev_x = 0, prev_v = 0;
  for (long k = 0; k <= ns; k++) {
    double x = -10.0 + 20.0 * (double)k / (double)ns;
    double v = 120.0 + 60.0 * (1.0 + tanh((x + 0.8) / 0.12));
    fprintf(f, "%.17g,%.17g,%d\n", x, v, (int)(k % 7));
    /* %.17g: the reader sees these very doubles */
    if (k) integral += 0.5 * (v + prev_v) * (x - prev_x) * 1e-15;
    prev_x = x;
    prev_v = v;
  }
  fclose(f);
  const char *common = FILM_DECK ELASTIC_DECK "[grid]\nxmin = -10 um\nxmax = 10 um\ncells = 512\n"
                                              "[time]\noutputs = 1 s, 10 s, 100 s, 1000 s\n";
  char deck[2048];
  result a, b;
  snprintf(deck, sizeof deck,
           "%s[initial]\nshape = smooth_step\nwidth = 120 nm\n"
           "x_step = -0.8 um\n",
           common);
  run_against_profile(dir, deck, common, "scan.csv", 0, 5, &a, &b);
  for (long k = 0; k < a.nt; k++) {
    double d = max_diff(&a, &b, k) / 120e-9;
    cr_expect(d < 1e-4, "t = %g s: profile vs smooth_step %.3g h2", a.t[k], d);
    fprintf(stderr, "initial: profile vs smooth_step at t = %g s: %.3g h2\n", a.t[k], d);
  }
  /* the scales: h2 for the smooth step, the height range (~h2) for the profile */
  cr_expect_eq(a.scale, 120e-9);
  cr_expect(fabs(b.scale - 120e-9) < 2e-9, "profile scale %g", b.scale);
  for (long k = 0; k < b.nt; k++)
    cr_expect(fabs(b.vol[k] - integral) <= 1e-12 * integral, "t = %g s: volume %.17g vs %.17g",
              b.t[k], b.vol[k], integral);
  free(a.h);
  free(b.h);
  rm_tmpdir(dir);
}

/* The independent method-of-lines solution: the rigid-substrate lubrication
 * equation dH/dt = -d/dx q, q = -(H^3/(3 eta)) dp/dx, p = -gamma d2H/dx2, on
 * n cells with mirror ends and no flux through them, the face mobility the
 * mean of the two cells' H^3/(3 eta); written from the equation, not from
 * film.c, and integrated by CVODE BDF with a band direct solver (half
 * bandwidths 2, difference-quotient Jacobian) at rtol 1e-10. */
typedef struct {
  long n;
  double dx, gamma, eta;
  double *p;
} mol;

static int mol_rhs(sunrealtype t, N_Vector y, N_Vector yd, void *ud)
{
  (void)t;
  mol *m = ud;
  const double *H = N_VGetArrayPointer(y);
  double *dH = N_VGetArrayPointer(yd), c = m->gamma / (m->dx * m->dx);
  long n = m->n;
  for (long i = 0; i < n; i++) {
    double l = H[i > 0 ? i - 1 : 0], r = H[i < n - 1 ? i + 1 : n - 1];
    m->p[i] = -c * (l - 2.0 * H[i] + r);
  }
  for (long i = 0; i < n; i++) dH[i] = 0.0;
  for (long j = 1; j < n; j++) {
    double a = H[j - 1], b = H[j];
    double q = -(a * a * a + b * b * b) / (6.0 * m->eta) * (m->p[j] - m->p[j - 1]) / m->dx;
    dH[j - 1] -= q / m->dx;
    dH[j] += q / m->dx;
  }
  return 0;
}

/* H at the times t[0..nt-1] (H0 at t = 0 is t[0] = 0), into out (nt x n). */
static void mol_solve(mol *m, const double *H0, const double *t, long nt, double *out)
{
  SUNContext ctx;
  cr_assert_eq(SUNContext_Create(NULL, &ctx), 0);
  N_Vector y = N_VNew_Serial(m->n, ctx);
  memcpy(N_VGetArrayPointer(y), H0, (size_t)m->n * sizeof(double));
  memcpy(out, H0, (size_t)m->n * sizeof(double));
  void *cv = CVodeCreate(CV_BDF, ctx);
  cr_assert_eq(CVodeInit(cv, mol_rhs, 0.0, y), 0);
  cr_assert_eq(CVodeSStolerances(cv, 1e-10, 1e-20), 0);
  cr_assert_eq(CVodeSetUserData(cv, m), 0);
  cr_assert_eq(CVodeSetMaxNumSteps(cv, 200000), 0);
  SUNMatrix A = SUNBandMatrix(m->n, 2, 2, ctx);
  SUNLinearSolver LS = SUNLinSol_Band(y, A, ctx);
  cr_assert_eq(CVodeSetLinearSolver(cv, LS, A), 0);
  for (long k = 1; k < nt; k++) {
    double tr;
    cr_assert_eq(CVode(cv, t[k], y, &tr, CV_NORMAL), 0);
    memcpy(out + k * m->n, N_VGetArrayPointer(y), (size_t)m->n * sizeof(double));
  }
  CVodeFree(&cv);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
}

/* The smooth step and the sharp step (the level the step reaches today),
 * each run by softlevel (rigid, nonlinear mobility, 256 cells on +-6 um,
 * rtol 1e-10, order 2: the method's own scheme) and by the method of lines above, from cell averages computed
 * here (Gauss-Legendre of tanh; the step's exact means).  Measured: the
 * smooth step agrees to 2.5e-8 h2 over 1, 10, 100 s, the sharp step to
 * 3.3e-8 h2 (both the integrators' tolerance level); the test asks 1e-6 h2 of
 * both and the smooth step no worse than 3x the step. */
Test(initial, smooth_step_matches_independent_method_of_lines)
{
  char *dir = make_tmpdir();
  const char *common = FILM_DECK "[substrate]\ntype = rigid\n"
                                 "[grid]\nxmin = -6 um\nxmax = 6 um\ncells = 256\norder = 2\n"
                                 "[time]\noutputs = 1 s, 10 s, 100 s\n[solver]\nrtol = 1e-10\n";
  const char *shapes[2] = {"[initial]\nshape = smooth_step\nwidth = 150 nm\nx_step = 0.37 um\n",
                           "[initial]\nshape = step\nx_step = 0.37 um\n"};
  double worst[2] = {0, 0};
  for (int c = 0; c < 2; c++) {
    char deck[2048];
    snprintf(deck, sizeof deck, "%s%s", common, shapes[c]);
    result r;
    sl_params p;
    run_deck(dir, deck, 0, &r, &p);
    long n = p.cells;
    double dx = (p.xmax - p.xmin) / (double)n;
    double *H0 = malloc((size_t)n * sizeof *H0), *out = malloc((size_t)(4 * n) * sizeof *out);
    double *pp = malloc((size_t)n * sizeof *pp);
    cr_assert(H0 && out && pp);
    for (long i = 0; i < n; i++) {
      double a = p.xmin + i * dx, b = a + dx;
      if (c == 0) {
        H0[i] = sl_params_h0(&p) + gl_mean(tanh_delta, &p, a, b, 64);
      } else {
        double lo = fmin(fmax(p.x_step, a), b); /* the part left of the step */
        H0[i] = sl_params_h0(&p) + 0.5 * p.h2 * ((b - lo) - (lo - a)) / dx;
      }
    }
    mol m = {n, dx, p.gamma, p.eta, pp};
    double t[4] = {0, 1, 10, 100};
    mol_solve(&m, H0, t, 4, out);
    cr_assert_eq(r.nt, 4);
    for (long k = 0; k < 4; k++) {
      double d = 0;
      for (long i = 0; i < n; i++) d = fmax(d, fabs(r.h[k * n + i] - out[k * n + i]));
      worst[c] = fmax(worst[c], d / p.h2);
      fprintf(stderr, "initial: %s vs method of lines at t = %g s: %.3g h2\n",
              c ? "step" : "smooth_step", t[k], d / p.h2);
    }
    free(H0);
    free(out);
    free(pp);
    free(r.h);
  }
  cr_expect(worst[0] < 1e-6, "smooth step: %.3g h2", worst[0]);
  cr_expect(worst[1] < 1e-6, "step: %.3g h2", worst[1]);
  cr_expect(worst[0] <= 3.0 * worst[1], "smooth %.3g h2 vs step %.3g h2", worst[0], worst[1]);
  rm_tmpdir(dir);
}

/* The cosine-space linear solution against the infinite-line quadrature, both
 * through `softlevel linear`: the step's deck (quadrature) against a profile
 * that is the same step to 1e-18 m (modal: its cell averages are the step's
 * to ~1e-11 h2, and with the step on a face of the symmetric even grid the
 * staircase is the sharp step itself).  On +-200 um the domain ends are far
 * (measured 1.3e-13 h2 at 1, 10, 100 s); on +-20 um the quadrature's
 * domain-end floor shows (measured 1.7e-5 h2), which the modal solution
 * does not have. */
Test(initial, linear_modal_matches_quadrature_for_the_step)
{
  char *dir = make_tmpdir();
  const double half[2] = {200, 20};
  double worst[2] = {0, 0};
  for (int c = 0; c < 2; c++) {
    char common[1024];
    FILE *f = open_in(dir, "sharp.csv", "w");
    fprintf(f, "x [um],thickness [nm]\n-%g,120\n-1e-12,120\n1e-12,240\n%g,240\n", half[c], half[c]);
    fclose(f);
    snprintf(common, sizeof common,
             FILM_DECK ELASTIC_DECK "[grid]\nxmin = -%g um\nxmax = %g um\ncells = 512\n"
                                    "[time]\noutputs = 1 s, 10 s, 100 s\n",
             half[c], half[c]);
    result a, b;
    run_against_profile(dir, common, common, "sharp.csv", 1, 4, &a, &b);
    for (long k = 1; k < a.nt; k++) {
      double d = max_diff(&a, &b, k) / 120e-9;
      worst[c] = fmax(worst[c], d);
      fprintf(stderr, "initial: linear modal vs quadrature, +-%g um, t = %g s: %.3g h2\n", half[c],
              a.t[k], d);
    }
    free(a.h);
    free(b.h);
  }
  cr_expect(worst[0] < 1e-11, "+-200 um: %.3g h2", worst[0]);
  cr_expect(worst[1] > 1e-7 && worst[1] < 1e-4, "+-20 um: the floor is %.3g h2", worst[1]);
  rm_tmpdir(dir);
}

/* The README's AFM example loads, its scan reads, and its scale is the scan's
 * height range (h2 and the noise). */
Test(initial, afm_example_deck)
{
  sl_params p = {0};
  cr_assert_eq(sl_deck_load("inputs/afm_example.deck", &p), SL_OK, "%s", sl_error_message());
  cr_expect_eq(p.initial, SL_INITIAL_PROFILE);
  cr_assert_eq(sl_initial_check(&p), SL_OK, "%s", sl_error_message());
  sl_grid *g;
  cr_assert_eq(sl_grid_create(&g, p.cells, p.xmin, p.xmax), SL_OK);
  double *D = malloc((size_t)p.cells * sizeof *D), t0;
  sl_frame sc;
  cr_assert_eq(sl_initial_state(&p, g, D, &t0, &sc), SL_OK, "%s", sl_error_message());
  cr_expect(fabs(sc.scale - p.h2) < 0.01 * p.h2, "scale %g", sc.scale);
  cr_expect(fabs(sc.x_c - 0.5e-6) < 0.02e-6, "centre %g", sc.x_c);
  free(D);
  sl_grid_destroy(&g);
}

/* shape = restart: a run continued from its own output at 100 s reproduces
 * the uninterrupted run at the later times to 1e-5 h2 (rtol 1e-6, given:
 * rtol = auto is 1e-3 on 512 cells; measured 8.4e-8 and 9.7e-8 h2 at 1000 s
 * and 1e4 s); its
 * first block, the state read back at 100 s, agrees to the read-back's
 * rounding (4.4e-16 h2 measured; 1e-14 asked); the restarted result starts
 * at 100 s and measures in h2. */
Test(initial, restart_from_100_s_reproduces_the_run)
{
  char *dir = make_tmpdir();
  char deck[2048];
  const char *common = FILM_DECK ELASTIC_DECK
      "[grid]\ncells = 512\n"
      "[time]\noutputs = 1 s, 10 s, 100 s, 1000 s, 1e4 s\n[solver]\nrtol = 1e-6\n";
  /* the uninterrupted run, kept in dir/full */
  result a, b;
  run_named(dir, "full", common, 0, &a, NULL);
  snprintf(deck, sizeof deck, "%s[initial]\nshape = restart\nfrom = full\nfrom_time = 100 s\n",
           common);
  run_deck(dir, deck, 0, &b, NULL);
  cr_assert_eq(a.nt, 6);
  cr_assert_eq(b.nt, 3, "t = 100 s, 1000 s, 1e4 s: %ld times", b.nt);
  cr_expect_eq(b.t[0], 100.0);
  cr_expect_eq(b.scale, 120e-9);
  for (long k = 0; k < 3; k++) {
    cr_expect_eq(b.t[k], a.t[k + 3]);
    double m = 0;
    for (long i = 0; i < a.n; i++) m = fmax(m, fabs(a.h[(k + 3) * a.n + i] - b.h[k * b.n + i]));
    fprintf(stderr, "initial: restart from 100 s vs the full run at t = %g s: %.3g h2\n", b.t[k],
            m / 120e-9);
    cr_expect(m < (k ? 1e-5 : 1e-14) * 120e-9, "t = %g s: %.3g h2", b.t[k], m / 120e-9);
  }
  free(a.h);
  free(b.h);
  rm_tmpdir(dir);
}

/* ------------------------------------------------------------- parsed once */

/* `check` (sl_initial_check, then the scene's runs) and `run` (the check
 * before the output directory, then the driver's start) parse a profile
 * once; a changed file is parsed again. */
Test(initial, profile_parsed_once_per_process, .timeout = 120)
{
  char *dir = make_tmpdir();
  char path[256];
  snprintf(path, sizeof path, "%s/scan.csv", dir);
  FILE *f = fopen(path, "w");
  cr_assert(f);
  fputs("x [um],h [nm]\n", f);
  for (int i = 0; i <= 400; i++) {
    double x = -4.8 + 8.8 * i / 400.0;
    fprintf(f, "%.6f,%.6f\n", x, 163.5 + 46.5 * tanh((x + 0.3) / 0.4));
  }
  fclose(f);
  sl_params p = base();
  p.initial = SL_INITIAL_PROFILE;
  p.substrate = SL_SUBSTRATE_RIGID, p.mu = p.s0 = 0;
  p.initial_file = path;
  p.n_outputs = 2;
  const double ts[] = {1.5, 17.0};
  p.t_out = ts;
  p.cells = 128;
  p.rtol = 1e-6;
  sl_initial_finalize();
  long n0 = sl_initial_profile_parses();
  /* check */
  cr_assert_eq(sl_initial_check(&p), SL_OK, "%s", sl_error_message());
  static sl_scene_report sr;
  cr_assert_eq(sl_scene_assess(&p, &sr), SL_OK, "%s", sl_error_message());
  cr_expect_eq(sl_initial_profile_parses() - n0, 1, "check parsed the profile %ld times",
               sl_initial_profile_parses() - n0);
  /* run: the check, then the driver */
  sl_initial_finalize();
  n0 = sl_initial_profile_parses();
  cr_assert_eq(sl_initial_check(&p), SL_OK, "%s", sl_error_message());
  sl_driver_opts o = {0};
  cr_assert_eq(sl_driver_run(&p, &o, NULL), SL_OK, "%s", sl_error_message());
  cr_expect_eq(sl_initial_profile_parses() - n0, 1, "run parsed the profile %ld times",
               sl_initial_profile_parses() - n0);
  /* a changed file (another size) is read again, and its error reported */
  f = fopen(path, "w");
  fputs("x [um],h [nm]\n-5,100\n0,120\n-1,130\n4,140\n", f);
  fclose(f);
  cr_expect_eq(sl_initial_check(&p), SL_ERR_DECK);
  cr_expect(strstr(sl_error_message(), "scan.csv:4: expected x strictly increasing"), "%s",
            sl_error_message());
  cr_expect_eq(sl_initial_profile_parses() - n0, 2);
  sl_initial_finalize();
  unlink(path);
  rm_tmpdir(dir);
}

/* A scan noisy at the scale of the grid (issue 22 §3): sl_initial_noise counts
 * its local extrema on the grid, sl_initial_warn names the file, and `run`
 * and `check` print that warning; the same step without noise has at most
 * the step's own few and no warning; the AFM example (2 nm of noise on 20 nm
 * samples) is noisy on its 2048 cells, and its result's centre_m is its own
 * step position (0.5 um), which plot's close-up takes. */
Test(initial, noisy_profile_is_warned_smooth_one_is_not, .timeout = 60)
{
  char *dir = make_tmpdir();
  for (int noisy = 0; noisy < 2; noisy++) {
    FILE *f = open_in(dir, noisy ? "noisy.csv" : "smooth.csv", "w");
    fprintf(f, "x [um],h [nm]\n");
    unsigned s = 12345;
    for (long k = 0; k <= 2000; k++) {
      double x = -10.0 + 0.01 * (double)k, e = 0.0;
      if (noisy) { /* a fixed pseudo-random sequence, +-2 nm */
        s = s * 1103515245u + 12345u;
        e = 4.0 * ((double)((s >> 16) & 0x7fff) / 32767.0 - 0.5);
      }
      fprintf(f, "%.17g,%.17g\n", x, 180.0 + 60.0 * tanh((x - 0.3) / 0.2) + e);
    }
    fclose(f);
  }
  long ext[2];
  for (int noisy = 0; noisy < 2; noisy++) {
    char deck[1024], path[4096];
    snprintf(deck, sizeof deck,
             FILM_DECK ELASTIC_DECK "[initial]\nshape = profile\nfile = %s.csv\n"
                                    "[grid]\nxmin = -10 um\nxmax = 10 um\ncells = 512\n"
                                    "[time]\noutputs = 1 s\n",
             noisy ? "noisy" : "smooth");
    snprintf(path, sizeof path, "%s/%s.deck", dir, noisy ? "noisy" : "smooth");
    write_text(path, deck);
    sl_params p = {0};
    cr_assert_eq(sl_deck_load(path, &p), SL_OK, "%s", sl_error_message());
    double jump;
    cr_assert_eq(sl_initial_noise(&p, &ext[noisy], &jump), SL_OK, "%s", sl_error_message());
    char *w = NULL;
    size_t wn = 0;
    FILE *m = open_memstream(&w, &wn);
    int lines = sl_initial_warn(m, &p);
    fclose(m);
    cr_expect_eq(lines, noisy, "%s: %d warning lines: %s", path, lines, w);
    if (noisy) cr_expect(strstr(w, "noisy.csv") && strstr(w, "local extrema"), "%s", w);
    free(w);
    /* run and check print it */
    cr_assert_eq(sh(dir, "%s run %s -o %s/r%d -q --force 2> %s/run%d.err", bin_path(), path, dir,
                    noisy, dir, noisy),
                 0);
    cr_expect_eq(sh(dir, "grep -q 'local extrema' %s/run%d.err", dir, noisy), noisy ? 0 : 1,
                 "run's warning (noisy %d)", noisy);
    cr_expect_eq(sh(dir, "%s check %s --no-effects | grep -q 'local extrema'", bin_path(), path),
                 noisy ? 0 : 1, "check's warning (noisy %d)", noisy);
  }
  cr_expect(ext[0] <= 4, "the smooth step has %ld extrema on the grid (its dip and bump)", ext[0]);
  cr_expect(ext[1] > SL_INITIAL_NOISY_EXTREMA, "the noisy one %ld", ext[1]);
  /* the AFM example, and its result's own centre */
  sl_params a = {0};
  cr_assert_eq(sl_deck_load("inputs/afm_example.deck", &a), SL_OK, "%s", sl_error_message());
  long e;
  double j;
  cr_assert_eq(sl_initial_noise(&a, &e, &j), SL_OK, "%s", sl_error_message());
  cr_expect(e > SL_INITIAL_NOISY_EXTREMA, "the AFM example: %ld extrema", e);
  cr_assert_eq(sh(dir,
                  "%s run inputs/afm_example.deck --set grid.cells=256 --set time.outputs=1s "
                  "-o %s/afm -q --force 2>/dev/null",
                  bin_path(), dir),
               0);
  char sp[4096];
  snprintf(sp, sizeof sp, "%s/afm/summary.json", dir);
  const char *js = slurp(sp), *c = js ? strstr(js, "\"centre_m\":") : NULL;
  cr_assert(c, "no centre_m in %s", sp);
  double xc = strtod(c + strlen("\"centre_m\":"), NULL);
  cr_expect(fabs(xc - 0.5e-6) < 0.02e-6, "centre_m %g", xc);
  rm_tmpdir(dir);
}
