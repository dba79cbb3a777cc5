/*
 * test_verify.c - end-to-end verification of `run` against the linear
 * solutions, in process and fast (the full study is `make verify`,
 * tests/verify/verify.sh).
 *
 *   - elastic, linearised model (mobility = drag = linear): the error against
 *     sl_linear at the cell centres on 512 and 1024 cells gives an observed
 *     order in [1.7, 2.3] (measured 2.0);
 *   - rigid, linear mobility: h = h1 + h2 F(U) to 1e-4 h2, with F computed
 *     here by Gauss-Legendre quadrature (not by sl_linear);
 *   - nonlinear elastic run: volume_m2 of series.csv constant to 1e-12.
 * (compare --csv is tested in test_compare.c.)
 *
 * Each run writes a deck into a mkdtemp directory, loads it with sl_deck_load
 * and runs sl_driver_run into a subdirectory; everything is removed after.
 */
#include <criterion/criterion.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_linear.h"
#include "sl_output.h"
#include "support.h"

#define PI 3.14159265358979323846

typedef struct {
  char dir[64];   /* mkdtemp */
  char deck[128]; /* dir/case.deck */
  char out[128];  /* dir/out */
} workdir;

static void work_make(workdir *w)
{
  char *d = make_tmpdir();
  cr_assert(strlen(d) < sizeof w->dir);
  strcpy(w->dir, d);
  free(d);
  snprintf(w->deck, sizeof w->deck, "%s/case.deck", w->dir);
  snprintf(w->out, sizeof w->out, "%s/out", w->dir);
}

static void work_remove(workdir *w) { rm_tree(w->dir); }

/* The Fig. 5 film; substrate is "elastic" or "rigid"; model = linear or nonlinear. */
static void write_deck(const workdir *w, const char *substrate, const char *model, double half_um,
                       long cells, const char *outputs, const char *rtol)
{
  FILE *f = fopen(w->deck, "w");
  cr_assert(f, "cannot write %s", w->deck);
  fprintf(f, "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n");
  fprintf(f, "[substrate]\ntype = %s\n", substrate);
  if (!strcmp(substrate, "elastic")) fprintf(f, "mu = 25 kPa\ns0 = 2 um\n");
  fprintf(f, "[model]\nmobility = %s\ndrag = %s\n", model, model);
  fprintf(f, "[grid]\nxmin = -%.17g um\nxmax = %.17g um\ncells = %ld\norder = 2\n", half_um,
          half_um, cells); /* the second-order scheme's checks (order 4: below) */
  fprintf(f, "[time]\noutputs = %s\n[solver]\nrtol = %s\natol = 1e-6 nm\n", outputs, rtol);
  cr_assert(fclose(f) == 0);
}

/* Load w->deck into *p and run it into w->out. */
static void run_deck(const workdir *w, sl_params *p)
{
  int rc = sl_deck_load(w->deck, p);
  cr_assert(rc == SL_OK, "sl_deck_load: %s", sl_error_message());
  run_params(p, w->out, 0, NULL);
}

/* The profile at time t (to 1e-12 relative) from dir/profiles.csv into x, h,
 * d (n values each, allocated by the caller); returns the rows found. */
static long read_profile(const char *dir, double t, long n, double *x, double *h, double *d)
{
  char path[192];
  snprintf(path, sizeof path, "%s/profiles.csv", dir);
  FILE *f = fopen(path, "r");
  cr_assert(f, "cannot open %s", path);
  char line[512];
  cr_assert(fgets(line, sizeof line, f));
  cr_assert(strncmp(line, "t_s,x_m,h_m,delta_m,us_m,p_Pa", 29) == 0, "header: %s", line);
  long k = 0;
  while (fgets(line, sizeof line, f)) {
    if (!strcmp(line, "\n")) continue; /* the block separator (checked in test_cli) */
    double v[6];
    cr_assert(sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf", v, v + 1, v + 2, v + 3, v + 4, v + 5) == 6,
              "bad row: %s", line);
    if (fabs(v[0] - t) > 1e-12 * t) continue;
    cr_assert(k < n, "more than %ld rows at t = %g s", n, t);
    x[k] = v[1];
    h[k] = v[2];
    d[k] = v[3];
    k++;
  }
  fclose(f);
  return k;
}

/* max over x and the times of max(|h - h_lin|, |delta - delta_lin|)/h2 of the
 * linearised elastic run on cells cells (+-20 um), against sl_linear. */
static double elastic_error(long cells, const double *ts, int nt)
{
  workdir w;
  work_make(&w);
  write_deck(&w, "elastic", "linear", 20.0, cells, "100 s, 1000 s", "1e-10");
  sl_params p = {0};
  run_deck(&w, &p);
  sl_linear *L = NULL;
  cr_assert(sl_linear_create(&L, &p) == SL_OK, "%s", sl_error_message());
  double *x = malloc(6 * (size_t)cells * sizeof *x);
  cr_assert(x);
  double *h = x + cells, *d = h + cells, *hl = d + cells, *dl = hl + cells;
  double e = 0.0;
  for (int k = 0; k < nt; k++) {
    cr_assert(read_profile(w.out, ts[k], cells, x, h, d) == cells, "t = %g s", ts[k]);
    cr_assert(sl_linear_eval(L, ts[k], cells, x, hl, dl, NULL, NULL) == SL_OK, "%s",
              sl_error_message());
    for (long i = 0; i < cells; i++) {
      double eh = fabs(h[i] - hl[i]) / p.h2, ed = fabs(d[i] - dl[i]) / p.h2;
      cr_assert(isfinite(eh) && isfinite(ed));
      e = fmax(e, fmax(eh, ed));
    }
  }
  free(x);
  sl_linear_destroy(&L);
  work_remove(&w);
  return e;
}

Test(verify, elastic_linearised_second_order)
{
  /* 100 s and 1000 s on +-20 um: both grids in the asymptotic range, and the
   * domain-end floor (~1.5e-5 h2) far below the errors (~6e-4, ~2.5e-3). */
  const double ts[] = {100.0, 1000.0};
  double e1 = elastic_error(512, ts, 2), e2 = elastic_error(1024, ts, 2);
  double order = log2(e1 / e2);
  cr_log_info("elastic: %.4e h2 (512), %.4e h2 (1024), order %.3f", e1, e2, order);
  cr_expect(e2 < 1e-3, "error on 1024 cells %.4e h2", e2);
  cr_assert(order >= 1.7 && order <= 2.3, "observed order %.3f (errors %.4e, %.4e h2)", order, e1,
            e2);
}

/* F(U) = 1/2 + (1/pi) int_0^inf sin(qU) exp(-q^4)/q dq (docs/model.md §6):
 * 20-point Gauss-Legendre on 300 panels of [0, 6] (exp(-6^4) is nothing; a
 * panel is 0.02 wide, 1/10 of the shortest period 2 pi/U for |U| <= 31). */
static double F_rigid(double U)
{
  static double xg[20], wg[20];
  static int ready = 0;
  if (!ready) {
    /* nodes of P_20 by Newton from the Chebyshev guesses */
    for (int i = 0; i < 20; i++) {
      double z = cos(PI * (i + 0.75) / 20.5), dp = 0.0;
      for (int it = 0; it < 100; it++) {
        double p0 = 1.0, p1 = 0.0;
        for (int j = 1; j <= 20; j++) {
          double p2 = p1;
          p1 = p0;
          p0 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p2) / j;
        }
        dp = 20.0 * (z * p0 - p1) / (z * z - 1.0);
        double dz = p0 / dp;
        z -= dz;
        if (fabs(dz) < 1e-16) break;
      }
      xg[i] = z;
      wg[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    ready = 1;
  }
  const int panels = 300;
  const double qmax = 6.0, hq = qmax / panels;
  double s = 0.0;
  for (int k = 0; k < panels; k++) {
    double c = (k + 0.5) * hq;
    for (int i = 0; i < 20; i++) {
      double q = c + 0.5 * hq * xg[i];
      s += 0.5 * hq * wg[i] * sin(q * U) * exp(-q * q * q * q) / q;
    }
  }
  return 0.5 + s / PI;
}

Test(verify, rigid_similarity_function)
{
  /* docs/model.md §6, to its 6 digits */
  cr_assert(fabs(F_rigid(0.5) - 0.642246) < 1e-6, "F(0.5) = %.8f", F_rigid(0.5));
  cr_assert(fabs(F_rigid(1.0) - 0.772851) < 1e-6, "F(1) = %.8f", F_rigid(1.0));
  cr_assert(fabs(F_rigid(2.0) - 0.964511) < 1e-6, "F(2) = %.8f", F_rigid(2.0));
  cr_assert(fabs(F_rigid(3.0) - 1.045427) < 1e-6, "F(3) = %.8f", F_rigid(3.0));
  cr_assert(fabs(F_rigid(3.453464) - 1.052209) < 1e-6, "bump F = %.8f", F_rigid(3.453464));
  cr_assert(fabs(F_rigid(-2.385) + F_rigid(2.385) - 1.0) < 1e-14, "point symmetry");
}

Test(verify, rigid_run_against_similarity_solution)
{
  /* t = 1e3 and 1e4 s: L = (gamma h0^3 t/(3 eta))^(1/4) = 0.39 and 0.69 um;
   * +-12 um puts the ends at U >= 17, where |F - 1| < 1e-6; 1536 cells
   * (dx = 15.6 nm) give ~2.5e-5 h2 of discretisation error (second order). */
  workdir w;
  work_make(&w);
  const long n = 1536;
  write_deck(&w, "rigid", "linear", 12.0, n, "1000 s, 1e4 s", "1e-10");
  sl_params p = {0};
  run_deck(&w, &p);
  const double ts[] = {1000.0, 1e4};
  double *x = malloc(3 * n * sizeof *x), emax = 0.0;
  cr_assert(x);
  double *h = x + n, *d = h + n;
  for (int k = 0; k < 2; k++) {
    cr_assert(read_profile(w.out, ts[k], n, x, h, d) == n);
    double L = pow(sl_params_levelling_T(&p, ts[k]) / 3.0, 0.25);
    for (long i = 0; i < n; i++) {
      double e = fabs(h[i] - (p.h1 + p.h2 * F_rigid(x[i] / L))) / p.h2;
      cr_assert(isfinite(e));
      emax = fmax(emax, e);
      cr_assert(d[i] == 0.0, "rigid: delta = %g at x = %g", d[i], x[i]);
    }
  }
  cr_log_info("rigid: max |h - h1 - h2 F(U)| = %.4e h2", emax);
  cr_assert(emax <= 1e-4, "max |h - h1 - h2 F(U)| = %.4e h2", emax);
  /* and not trivially: the profile has moved far from the step */
  cr_expect(emax > 1e-7, "suspiciously exact: %.4e h2", emax);
  free(x);
  work_remove(&w);
}

Test(verify, nonlinear_mass_conservation)
{
  workdir w;
  work_make(&w);
  write_deck(&w, "elastic", "nonlinear", 20.0, 512, "1 s, 10 s, 100 s, 1000 s, 1e4 s, 1e5 s",
             "1e-6");
  sl_params p = {0};
  run_deck(&w, &p);
  char path[192];
  snprintf(path, sizeof path, "%s/series.csv", w.out);
  FILE *f = fopen(path, "r");
  cr_assert(f, "cannot open %s", path);
  char line[1024];
  cr_assert(fgets(line, sizeof line, f));
  cr_assert(strstr(line, ",volume_m2") != NULL, "header: %s", line);
  /* exact initial volume: h0 (xmax - xmin) */
  double v0 = sl_params_h0(&p) * (p.xmax - p.xmin), vmax = 0.0;
  int rows = 0;
  while (fgets(line, sizeof line, f)) {
    double c[8];
    cr_assert(sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", c, c + 1, c + 2, c + 3, c + 4, c + 5,
                     c + 6, c + 7) == 8,
              "bad row: %s", line);
    vmax = fmax(vmax, fabs(c[7] - v0) / v0);
    rows++;
  }
  fclose(f);
  cr_log_info("mass: largest relative volume change %.3e", vmax);
  cr_assert(rows == 7, "%d rows (t = 0 and six outputs expected)", rows);
  cr_assert(vmax <= 1e-12, "volume drifts by %.3e relative", vmax);
  work_remove(&w);
}

/* [grid] order = 4, linearised elastic model on +-20 um: self-convergence of
 * h and delta at 100 s and 1000 s from the sharp step (its alias-free start)
 * on 512, 1024 and 2048 cells.  The finer profile is brought to the coarser
 * centres by the 4-point interpolation of point values (a coarse centre is
 * a fine face); the ratio of successive differences gives the order
 * (measured 3.9: differences 5.9e-5 and 3.9e-6 h2).  The exact linear
 * solution is not the reference here: on +-20 um its domain-end floor,
 * ~1.7e-5 h2, is above the fourth-order error of 2048 cells. */
static double *order4_run(long cells, long *rows)
{
  workdir w;
  work_make(&w);
  FILE *f = fopen(w.deck, "w");
  cr_assert(f);
  fprintf(f,
          "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
          "[substrate]\nmu = 25 kPa\ns0 = 2 um\n[model]\nmobility = linear\ndrag = linear\n"
          "[grid]\nxmin = -20 um\nxmax = 20 um\ncells = %ld\norder = 4\n"
          "[time]\noutputs = 100 s, 1000 s\n[solver]\nrtol = 1e-10\n",
          cells);
  cr_assert(fclose(f) == 0);
  sl_params p = {0};
  run_deck(&w, &p);
  double *v = malloc(2 * 2 * (size_t)cells * sizeof *v), *x = malloc((size_t)cells * sizeof *x);
  cr_assert(v && x);
  const double ts[] = {100.0, 1000.0};
  for (int k = 0; k < 2; k++) /* h then delta, per time */
    cr_assert(read_profile(w.out, ts[k], cells, x, v + (2 * k) * cells, v + (2 * k + 1) * cells) ==
              cells);
  free(x);
  work_remove(&w);
  *rows = cells;
  return v;
}

/* max |coarse - fine at the coarse centres| / h2 over the 4 fields. */
static double order4_difference(const double *c, long nc, const double *f, long nf)
{
  double e = 0.0;
  for (int q = 0; q < 4; q++)
    for (long i = 0; i < nc; i++) {
      const double *g = f + q * nf;
      long j = 2 * i + 1; /* fine cells j-1, j meet at the coarse centre */
#define AT(k) g[(k) < 0 ? -1 - (k) : (k) >= nf ? 2 * nf - 1 - (k) : (k)]
      double v = (-AT(j - 2) + 9.0 * (AT(j - 1) + AT(j)) - AT(j + 1)) / 16.0;
#undef AT
      e = fmax(e, fabs(c[q * nc + i] - v) / 120e-9);
    }
  return e;
}

Test(verify, order_4_linearised_fourth_order)
{
  long n1, n2, n3;
  double *a = order4_run(512, &n1), *b = order4_run(1024, &n2), *c = order4_run(2048, &n3);
  double d1 = order4_difference(a, n1, b, n2), d2 = order4_difference(b, n2, c, n3);
  double order = log2(d1 / d2);
  cr_log_info("order 4: differences %.4e, %.4e h2, order %.3f", d1, d2, order);
  cr_assert(order >= 3.6 && order <= 4.4, "observed order %.3f (differences %.4e, %.4e h2)", order,
            d1, d2);
  free(a);
  free(b);
  free(c);
}
