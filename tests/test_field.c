/*
 * test_field.c - the displacement field inside the elastic layer
 * (sl_field.h, docs/model.md §4 "The field inside the layer").
 *
 *   - per mode: the surface values are k~, i k_s~, T~ of sl_green.h; zero at
 *     the wafer; divergence-free (lambda kx + d kz/dz = 0, second-order
 *     convergence of a central difference); the surface shear traction is 0
 *     under a pressure and S under a tangential load; the two evaluation forms
 *     meet at t = 1; the half-space (Boussinesq/Flamant, nu = 1/2) and
 *     thin-layer limits; no overflow; a tangential load through the operator
 *     gives T~ and i k_s~ at the surface (the wall shear's entry point);
 *   - on a real small run made here, with [model] wall_shear = off, linear
 *     and nonlinear: field.csv at z = 0 equals delta_m and us_m to 1e-12 of
 *     max|delta|, is 0 at z = s0, and its depth derivative gives back ux
 *     through the solver's transforms to second order in dz; with the wall
 *     shear the pressure alone would miss the surface;
 *   - sl_field_set_state gives the operator's own surface for each wall
 *     shear (no files); a linear solution is loaded as linear.c loads it;
 *   - `softlevel field` refuses (exit 2) what is not a result, a --time that
 *     is not an output time, a rigid substrate and a wall-shear result
 *     without summary.json's command, and leaves no temporary file;
 *   - issue 21: names gnuplot would run or whose line breaks would end its
 *     command are drawn with nothing run and printed escaped; a cut result
 *     and a "running" one are refused with compare's very message; an edited
 *     deck.ini, the size guard, a file size limit (EFBIG, not SIGXFSZ) and an
 *     -o that is a directory are refused, nothing left behind.
 *
 * Run from the repository root after `make` (bin/softlevel, or $SOFTLEVEL_BIN).
 */
#include <criterion/criterion.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sl_deck.h"
#include "sl_elastic.h"
#include "sl_error.h"
#include "sl_field.h"
#include "sl_green.h"
#include "sl_grid.h"
#include "support.h"

static const double s0 = 2e-6;

static double rel(double a, double b, double scale) { return fabs(a - b) / scale; }

/* ------------------------------------------------------------ per mode */

Test(field, surface_values_are_the_green_functions)
{
  const double q[] = {1e-6, 1e-3, 0.05, 0.5, 0.999, 1.0, 2.0, 10.0, 50.0, 800.0};
  for (size_t i = 0; i < sizeof q / sizeof q[0]; i++) {
    double l = q[i] / s0;
    sl_field_tf k = sl_field_transfer(l, s0, 0.0);
    double gk = sl_green_k(l, s0), gs = sl_green_iks(l, s0), gt = sl_green_t(l, s0);
    /* scale: the largest of the pair, so that an underflowed i k_s~ (q = 800)
     * is compared absolutely */
    /* green.c's direct k~ for 1e-2 <= q < 1 loses ~1.5 eps/q^2 to the
     * cancellation sinh q cosh q - q (docs/model.md §4); ours does not */
    double tol_k = 2e-14 + (q[i] >= 1e-2 && q[i] < 1.0 ? 4e-16 / (q[i] * q[i]) : 0.0);
    cr_assert(rel(k.kzp, gk, gk) < tol_k, "kzp(0) %.17g vs k~ %.17g at q = %g", k.kzp, gk, q[i]);
    cr_assert(rel(k.kxp, gs, fmax(gs, 1e-300 + 1e-16 * gk)) < 2e-14, "kxp(0) at q = %g", q[i]);
    cr_assert(rel(k.kzs, gs, fmax(gs, 1e-300 + 1e-16 * gk)) < 2e-14, "kzs(0) at q = %g", q[i]);
    cr_assert(rel(k.kxs, gt, gt) < 2e-14, "kxs(0) %.17g vs T~ %.17g at q = %g", k.kxs, gt, q[i]);
    sl_field_tf w = sl_field_transfer(l, s0, s0);
    cr_assert(w.kzp == 0 && w.kxp == 0 && w.kzs == 0 && w.kxs == 0, "not 0 at the wafer, q = %g",
              q[i]);
  }
  sl_field_tf z = sl_field_transfer(0.0, s0, 0.3 * s0);
  cr_assert(z.kzp == 0 && z.kxp == 0 && z.kzs == 0 && z.kxs == 0, "lambda = 0 must give 0");
}

/* Central-difference residuals of the divergence, lambda kx + d kz/dz, and of
 * the surface shear traction, lambda kz - d kx/dz (one-sided, second order),
 * relative to the largest transfer function. */
static void residuals(double l, double z, double h, double *div_p, double *div_s)
{
  sl_field_tf a = sl_field_transfer(l, s0, z - h), b = sl_field_transfer(l, s0, z + h),
              c = sl_field_transfer(l, s0, z);
  double scale = fmax(fabs(c.kzp), fabs(c.kxs)) + fabs(c.kxp);
  *div_p = fabs(l * c.kxp + (b.kzp - a.kzp) / (2 * h)) / (l * scale);
  *div_s = fabs(l * c.kxs + (b.kzs - a.kzs) / (2 * h)) / (l * scale);
}

Test(field, divergence_free_per_mode_second_order)
{
  const double q[] = {0.01, 0.3, 1.0, 3.0, 30.0};
  const double zf[] = {0.1, 0.5, 0.9};
  for (size_t i = 0; i < sizeof q / sizeof q[0]; i++)
    for (size_t j = 0; j < 3; j++) {
      double l = q[i] / s0, z = zf[j] * s0;
      double hmax = 0.02 / l < 0.05 * s0 ? 0.02 / l : 0.05 * s0;
      double p1, s1, p2, s2;
      residuals(l, z, hmax, &p1, &s1);
      residuals(l, z, hmax / 4, &p2, &s2);
      /* second order: a factor 16 for h/4 (>= 12 allowing the next term),
       * unless already at round-off */
      cr_assert(p2 < 1e-10 || p1 / p2 > 12, "P: %g -> %g, q = %g, z = %g s0", p1, p2, q[i], zf[j]);
      cr_assert(s2 < 1e-10 || s1 / s2 > 12, "S: %g -> %g, q = %g, z = %g s0", s1, s2, q[i], zf[j]);
      cr_assert(p2 < 1e-4 && s2 < 1e-4, "q = %g z = %g s0: %g %g", q[i], zf[j], p2, s2);
    }
}

Test(field, surface_shear_traction_is_the_tangential_load)
{
  const double q[] = {0.05, 0.5, 2.0, 20.0};
  for (size_t i = 0; i < sizeof q / sizeof q[0]; i++) {
    double l = q[i] / s0;
    double tr_p[2], tr_s[2];
    for (int r = 0; r < 2; r++) {
      double h = (r ? 0.25 : 1.0) * fmin(0.01 / l, 0.01 * s0);
      sl_field_tf k0 = sl_field_transfer(l, s0, 0.0), k1 = sl_field_transfer(l, s0, h),
                  k2 = sl_field_transfer(l, s0, 2 * h);
      /* d/dz at z = 0, second order one-sided */
      double dkxp = (-3 * k0.kxp + 4 * k1.kxp - k2.kxp) / (2 * h);
      double dkxs = (-3 * k0.kxs + 4 * k1.kxs - k2.kxs) / (2 * h);
      tr_p[r] = l * k0.kzp - dkxp; /* sigma_xz / (P sin): must be 0 */
      tr_s[r] = l * k0.kzs - dkxs; /* sigma_xz / (S sin): must be 1 */
    }
    cr_assert(fabs(tr_p[1]) < 1e-5 && fabs(tr_s[1] - 1) < 1e-5, "q = %g: %g, %g", q[i], tr_p[1],
              tr_s[1]);
    cr_assert(fabs(tr_s[1] - 1) < fabs(tr_s[0] - 1) / 8 || fabs(tr_s[1] - 1) < 1e-10,
              "not converging at q = %g", q[i]);
  }
}

Test(field, the_two_forms_meet_at_t_equal_1)
{
  const double q[] = {1.5, 2.0, 10.0, 100.0, 300.0};
  for (size_t i = 0; i < sizeof q / sizeof q[0]; i++) {
    double l = q[i] / s0;
    double zb = (q[i] - 1.0) / l; /* t = 1 */
    /* four ulps of z either side: form B (t >= 1) and form A (t < 1); the
     * field itself changes there by up to ~2 (lambda z) 1e-15 relative
     * (1.6e-13 at q = 100); a wrong form would be off by O(1) */
    sl_field_tf a = sl_field_transfer(l, s0, zb * (1 - 4.5e-16)),
                b = sl_field_transfer(l, s0, zb * (1 + 4.5e-16));
    double sc = fabs(a.kzp) + fabs(a.kxs), tol = 1e-13 * (1 + q[i]);
    cr_assert(sc > 0, "underflow at q = %g", q[i]);
    cr_assert(rel(a.kzp, b.kzp, sc) < tol && rel(a.kxp, b.kxp, sc) < tol &&
                  rel(a.kzs, b.kzs, sc) < tol && rel(a.kxs, b.kxs, sc) < tol,
              "forms disagree at t = 1, q = %g: kzp %.17g %.17g", q[i], a.kzp, b.kzp);
  }
}

Test(field, half_space_limit)
{
  /* fixed lambda and depth, s0 -> inf: kzp -> (1 + u) e^-u/(2 lambda),
   * kxp -> u e^-u/(2 lambda), kzs -> -u e^-u/(2 lambda),
   * kxs -> (1 - u) e^-u/(2 lambda), u = lambda z (Boussinesq/Flamant, nu = 1/2) */
  const double l = 1e6;
  const double u[] = {0.0, 0.3, 1.0, 3.0};
  for (size_t j = 0; j < 4; j++) {
    double e = exp(-u[j]) / (2 * l), z = u[j] / l;
    double hs[4] = {(1 + u[j]) * e, u[j] * e, -u[j] * e, (1 - u[j]) * e};
    double prev = INFINITY;
    for (double q = 6.0; q <= 48.0; q *= 2) {
      sl_field_tf k = sl_field_transfer(l, q / l, z);
      double v[4] = {k.kzp, k.kxp, k.kzs, k.kxs}, err = 0;
      for (int c = 0; c < 4; c++) err = fmax(err, fabs(v[c] - hs[c]) * 2 * l);
      cr_assert(err < prev || err < 1e-15, "u = %g: error %g after %g at q = %g", u[j], err, prev,
                q);
      prev = err;
    }
    cr_assert(prev < 1e-14, "u = %g: half-space limit missed by %g", u[j], prev);
  }
  /* no overflow at a grid-scale wavenumber of a very thick layer */
  sl_field_tf k = sl_field_transfer(1e10, 1e-3, 1e-10);
  cr_assert(isfinite(k.kzp) && isfinite(k.kxs) && fabs(k.kzp * 2e10 - 2 * exp(-1)) < 1e-14);
}

Test(field, thin_layer_limit)
{
  /* q -> 0: ux = -(1/mu) dp/dx zeta (2 s0 - zeta)/2 (zeta = s0 - z), a
   * parabolic shear profile; kxp/lambda -> zeta (2 s0 - zeta)/2 */
  for (double zf = 0.0; zf <= 1.0; zf += 0.25) {
    double zeta = (1 - zf) * s0, expect = zeta * (2 * s0 - zeta) / 2, errs[2];
    for (int r = 0; r < 2; r++) {
      double q = r ? 1e-3 : 1e-2, l = q / s0;
      errs[r] = fabs(sl_field_transfer(l, s0, zf * s0).kxp / l - expect) / (s0 * s0);
    }
    cr_assert(errs[1] < 1e-6 && (errs[1] < 1e-14 || errs[0] / errs[1] > 90), "z = %g s0: %g, %g",
              zf, errs[0], errs[1]);
  }
}

/* ---------------------------------------------------- on a real result */

static const char *bin(void) { return bin_path(); }

/* The file's text; "" when it cannot be read. */
static char *slurp_text(const char *path)
{
  char *s = slurp(path);
  return s ? s : strdup("");
}

static const char deck_fmt[] =
    "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
    "[substrate]\n%s\n[grid]\nxmin = -20 um\nxmax = 20 um\ncells = 128\n"
    "[time]\noutputs = 100 s, 1000 s\n";

/* A small result of `softlevel cmd` (run or linear) of the Fig. 5
 * parameters on 128 cells, in a fresh directory (its res/). */
static char *make_result(const char *cmd, const char *substrate)
{
  char *d = make_tmpdir();
  char deck[512];
  snprintf(deck, sizeof deck, "%s/small.deck", d);
  FILE *f = fopen(deck, "w");
  cr_assert(f);
  fprintf(f, deck_fmt, substrate);
  fclose(f);
  int rc = sh(d, "%s %s %s -o %s/res -q", bin(), cmd, deck, d);
  char out[600];
  snprintf(out, sizeof out, "%s/out.txt", d);
  cr_assert_eq(rc, 0, "the run failed: %s", slurp_text(out));
  return d;
}

static char *make_run(const char *substrate) { return make_result("run", substrate); }

/* Remove a directory of make_run and free its name. */
static void remove_tree(char *d) { rm_tmpdir(d); }

/* Names in dir that are not among the expected ones (a temporary left
 * behind); 0 when none. */
static int strays(const char *dir, const char *const *ok, int nok)
{
  DIR *dp = opendir(dir);
  cr_assert(dp, "cannot list %s", dir);
  int bad = 0;
  struct dirent *e;
  while ((e = readdir(dp))) {
    if (e->d_name[0] == '.') continue;
    int found = 0;
    for (int i = 0; i < nok; i++) found |= !strcmp(e->d_name, ok[i]);
    if (!found) {
      cr_log_error("unexpected file %s/%s", dir, e->d_name);
      bad++;
    }
  }
  closedir(dp);
  return bad;
}

/* field.csv (rows t, z, x grouped) into arrays: nt times x (nz+1) x n. */
typedef struct {
  long rows;
  double *t, *x, *z, *ux, *uz;
} fieldcsv;

static void read_field(const char *path, fieldcsv *c)
{
  FILE *f = fopen(path, "r");
  cr_assert(f, "no %s", path);
  char head[64];
  cr_assert(fgets(head, sizeof head, f) && !strcmp(head, "t_s,x_m,z_m,ux_m,uz_m\n"), "header of %s",
            path);
  long cap = 1 << 16;
  memset(c, 0, sizeof *c);
  double **a[5] = {&c->t, &c->x, &c->z, &c->ux, &c->uz};
  for (int k = 0; k < 5; k++) *a[k] = malloc((size_t)cap * sizeof(double));
  double v[5];
  while (fscanf(f, "%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4]) == 5) {
    if (c->rows == cap) {
      cap *= 2;
      for (int k = 0; k < 5; k++) *a[k] = realloc(*a[k], (size_t)cap * sizeof(double));
    }
    for (int k = 0; k < 5; k++) (*a[k])[c->rows] = v[k];
    c->rows++;
  }
  cr_assert(feof(f), "%s: a row is not five numbers", path);
  fclose(f);
}

static void free_field(fieldcsv *c)
{
  free(c->t);
  free(c->x);
  free(c->z);
  free(c->ux);
  free(c->uz);
}

/* profiles.csv columns delta_m, us_m and p_Pa (p may be NULL), t = 0 and
 * the two outputs. */
static void read_profiles(const char *path, long n, double *delta, double *us, double *p)
{
  FILE *f = fopen(path, "r");
  cr_assert(f);
  char head[64];
  cr_assert(fgets(head, sizeof head, f));
  double v[6];
  long r = 0;
  while (fscanf(f, "%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]) == 6) {
    cr_assert(r < 3 * n);
    delta[r] = v[3];
    us[r] = v[4];
    if (p) p[r] = v[5];
    r++;
  }
  fclose(f);
  cr_assert_eq(r, 3 * n);
}

/* `softlevel field` on a small run of the substrate (and [model]) given:
 * field.csv at z = 0 is delta_m and us_m to 1e-12 of max|delta| at every
 * output time, 0 at z = s0.  With a wall shear, also that the tangential
 * load matters here: the pressure alone misses delta_m or us_m by more than
 * 1e-3 max|delta| (so a field that dropped S could not pass). */
/* The default is the last output time only (the default deck's 7 times
 * made 43 MB); --all writes every one; --all with --time is refused. */
Test(field, the_last_time_by_default_every_time_with_all, .timeout = 60)
{
  char *d = make_run("mu = 25 kPa\ns0 = 2 um");
  const long n = 128;
  char path[4300];
  snprintf(path, sizeof path, "%s/f.csv", d);
  cr_assert_eq(sh(d, "%s field %s/res --nz 2 --no-png -o %s", bin(), d, path), 0);
  fieldcsv c;
  read_field(path, &c);
  cr_assert_eq(c.rows, 3 * n, "rows: %ld", c.rows);
  double tlast = c.t[0];
  for (long r = 0; r < c.rows; r++) cr_assert_eq(c.t[r], tlast);
  free_field(&c);
  cr_assert_eq(sh(d, "%s field %s/res --nz 2 --no-png --all -o %s", bin(), d, path), 0);
  read_field(path, &c);
  cr_assert_eq(c.rows, 3 * 3 * n, "rows: %ld", c.rows);
  cr_expect(c.t[0] < c.t[3 * n] && c.t[3 * n] < c.t[6 * n], "times not increasing");
  cr_expect_eq(c.t[c.rows - 1], tlast, "the default is not the last time");
  free_field(&c);
  cr_expect_eq(sh(d, "%s field %s/res --all --time 1000 --no-png -o %s/g.csv", bin(), d, d), 2);
  remove_tree(d);
}

static void surface_and_wafer(const char *substrate, int shear)
{
  char *d = make_run(substrate);
  const long n = 128, nz = 16;
  cr_assert_eq(sh(d, "%s field %s/res --all --nz %ld", bin(), d, nz), 0, "field failed");
  const char *ok[] = {"deck.ini",     "profiles.csv", "series.csv",
                      "summary.json", "field.csv",    "field.png"};
  char res[4200], path[4300];
  snprintf(res, sizeof res, "%s/res", d);
  cr_assert_eq(strays(res, ok, 6), 0);
  snprintf(path, sizeof path, "%s/field.png", res);
  char *png = slurp_text(path);
  cr_assert(!strncmp(png + 1, "PNG", 3), "field.png is not a PNG");
  free(png);
  snprintf(path, sizeof path, "%s/field.csv", res);
  fieldcsv c;
  read_field(path, &c);
  cr_assert_eq(c.rows, 3 * (nz + 1) * n, "rows: %ld", c.rows);
  double delta[3 * 128], us[3 * 128], pr[3 * 128];
  snprintf(path, sizeof path, "%s/profiles.csv", res);
  read_profiles(path, n, delta, us, pr);
  /* the pressure alone, through the operator */
  sl_params p = {0};
  sl_grid *g = NULL;
  sl_field *F = NULL;
  snprintf(path, sizeof path, "%s/deck.ini", res);
  cr_assert_eq(sl_deck_load(path, &p), 0);
  cr_assert_eq(sl_grid_create(&g, p.cells, p.xmin, p.xmax), 0);
  cr_assert_eq(sl_field_create(&F, &p, g), 0);
  for (int b = 0; b < 3; b++) {
    double md = 0, e_uz = 0, e_ux = 0, wafer = 0, e_p = 0, ux0[128], uz0[128];
    for (long i = 0; i < n; i++) md = fmax(md, fabs(delta[b * n + i]));
    for (long i = 0; i < n; i++) {
      long r0 = (b * (nz + 1)) * n + i, rw = (b * (nz + 1) + nz) * n + i;
      cr_assert(c.z[r0] == 0.0 && c.z[rw] == 2e-6, "depth columns");
      e_uz = fmax(e_uz, fabs(c.uz[r0] - delta[b * n + i]));
      e_ux = fmax(e_ux, fabs(c.ux[r0] - us[b * n + i]));
      wafer = fmax(wafer, fabs(c.ux[rw]) + fabs(c.uz[rw]));
    }
    sl_field_set_load(F, pr + b * n, NULL);
    sl_field_at_depth(F, 0.0, ux0, uz0);
    for (long i = 0; i < n; i++)
      e_p = fmax(e_p, fmax(fabs(uz0[i] - delta[b * n + i]), fabs(ux0[i] - us[b * n + i])));
    cr_log_info("%s, time %d: max|delta| %.3g m, surface |uz - delta| %.3g, |ux - us| %.3g, "
                "pressure alone %.3g (units of max|delta|)",
                substrate, b, md, e_uz / md, e_ux / md, e_p / md);
    cr_assert(md > 1e-9, "no deformation to test at time %d", b);
    cr_assert(e_uz <= 1e-12 * md, "uz(z=0) - delta_m = %g max|delta|", e_uz / md);
    cr_assert(e_ux <= 1e-12 * md, "ux(z=0) - us_m = %g max|delta|", e_ux / md);
    cr_assert(wafer == 0.0, "not zero at the wafer: %g m", wafer);
    if (shear)
      cr_assert(e_p > 1e-3 * md, "the wall shear changes nothing here (%g max|delta|)", e_p / md);
    else
      cr_assert(e_p <= 1e-12 * md, "the pressure alone: %g max|delta|", e_p / md);
  }
  sl_field_destroy(&F);
  sl_grid_destroy(&g);
  sl_deck_finalize();
  free_field(&c);
  remove_tree(d);
}

Test(field, surface_and_wafer_on_a_real_run)
{
  surface_and_wafer("type = elastic\nmu = 25 kPa\ns0 = 2 um", 0);
}

/* tau = -h0 G p_s: S_m = x(sigma_m h0) P_m (docs/model.md §13) */
Test(field, surface_and_wafer_with_the_linear_wall_shear)
{
  surface_and_wafer("type = elastic\nmu = 25 kPa\ns0 = 2 um\n[model]\nwall_shear = linear", 1);
}

/* tau = -(h0 + dH) G p_s, the implicit pressure re-solved from h - delta.
 * Measured: 2e-14 (uz) and 7e-14 (ux) of max|delta|, the run's own
 * inner_tol = 1e-12 (its delta_m takes the traction of the iterate before
 * its last pressure; 2e-15 with inner_tol = 1e-14). */
Test(field, surface_and_wafer_with_the_nonlinear_wall_shear)
{
  surface_and_wafer("type = elastic\nmu = 25 kPa\ns0 = 2 um\n[model]\nwall_shear = nonlinear", 1);
}

/* The divergence of the CSV field at z = s0/2: ux from d uz/dz (central
 * difference of the CSV rows) through the solver's transforms, the x
 * derivative done per mode (d ux/dx = d uz/dz, z the depth); relative to
 * max|ux|. */
static double csv_divergence(const char *res, long nz, sl_elastic *E, const sl_grid *g)
{
  char path[4300];
  snprintf(path, sizeof path, "%s/f%ld.csv", res, nz);
  fieldcsv c;
  read_field(path, &c);
  long n = g->n, j = nz / 2;
  cr_assert_eq(c.rows, (nz + 1) * n);
  double hz = 2e-6 / (double)nz;
  double dz[128], X[128], ux[128], umax = 0, err = 0;
  for (long i = 0; i < n; i++) dz[i] = (c.uz[(j + 1) * n + i] - c.uz[(j - 1) * n + i]) / (2 * hz);
  sl_elastic_cos_coefficients(E, dz, X);
  for (long m = 1; m < n; m++) X[m] /= M_PI * (double)m / (g->xmax - g->xmin);
  sl_elastic_sin_series(E, X, ux);
  for (long i = 0; i < n; i++) {
    umax = fmax(umax, fabs(c.ux[j * n + i]));
    err = fmax(err, fabs(ux[i] - c.ux[j * n + i]));
  }
  free_field(&c);
  return err / umax;
}

/* On a small run of the substrate given: the CSV field's divergence at
 * z = s0/2 falls at second order in dz (it is divergence-free per mode). */
static void csv_divergence_order(const char *substrate)
{
  char *d = make_run(substrate);
  char res[4200], deck[4300];
  snprintf(res, sizeof res, "%s/res", d);
  snprintf(deck, sizeof deck, "%s/deck.ini", res);
  sl_params p = {0};
  cr_assert_eq(sl_deck_load(deck, &p), 0);
  sl_grid *g = NULL;
  sl_elastic *E = NULL;
  cr_assert_eq(sl_grid_create(&g, p.cells, p.xmin, p.xmax), 0);
  cr_assert_eq(sl_elastic_create(&E, &p, g, NULL), 0);
  double e[4];
  for (int k = 0; k < 4; k++) {
    long nz = 8L << k;
    cr_assert_eq(
        sh(d, "%s field %s --time 1000 --nz %ld -o %s/f%ld.csv --no-png", bin(), res, nz, res, nz),
        0);
    e[k] = csv_divergence(res, nz, E, g);
    cr_log_info("%s, nz = %ld: divergence residual %.3e max|ux|", substrate, nz, e[k]);
  }
  for (int k = 1; k < 4; k++)
    cr_assert(e[k - 1] / e[k] > 3.5, "not second order: %g -> %g", e[k - 1], e[k]);
  cr_assert(e[3] < 1e-3, "residual %g at nz = 64", e[3]);
  sl_elastic_destroy(&E);
  sl_grid_destroy(&g);
  sl_deck_finalize();
  remove_tree(d);
}

Test(field, csv_divergence_converges_at_second_order)
{
  csv_divergence_order("type = elastic\nmu = 25 kPa\ns0 = 2 um");
}

/* the tangential load too: the two wall shears */
Test(field, csv_divergence_with_the_wall_shear)
{
  csv_divergence_order("type = elastic\nmu = 25 kPa\ns0 = 2 um\n[model]\nwall_shear = linear");
  csv_divergence_order("type = elastic\nmu = 25 kPa\ns0 = 2 um\n[model]\nwall_shear = nonlinear");
}

/* ------------------------------------------------------------ refusals */

Test(field, refuses_what_it_cannot_compute)
{
  char *d = make_run("type = elastic\nmu = 25 kPa\ns0 = 2 um");
  char res[4200], path[4300];
  snprintf(res, sizeof res, "%s/res", d);
  const char *ok[] = {"deck.ini", "profiles.csv", "series.csv", "summary.json"};

  /* not a result: an empty directory, a missing directory, the deck alone */
  cr_assert_eq(sh(d, "mkdir -p %s/empty && %s field %s/empty", d, bin(), d), 2);
  snprintf(path, sizeof path, "%s/out.txt", d);
  char *msg = slurp_text(path);
  cr_assert(strstr(msg, "not a result directory"), "message: %s", msg);
  free(msg);
  cr_assert_eq(sh(d, "%s field %s/nonexistent", bin(), d), 2);
  cr_assert_eq(sh(d, "mkdir -p %s/deckonly && cp %s/deck.ini %s/deckonly/ && %s field %s/deckonly",
                  d, res, d, bin(), d),
               2);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "not a result directory") && strstr(msg, "summary.json"), "message: %s",
            msg);
  free(msg);
  /* a profiles.csv cut inside a profile */
  cr_assert_eq(sh(d,
                  "mkdir -p %s/cut && cp %s/deck.ini %s/summary.json %s/series.csv %s/cut/ && "
                  "head -n 200 %s/profiles.csv > %s/cut/profiles.csv && %s field %s/cut",
                  d, res, res, res, d, res, d, bin(), d),
               2);
  /* cut just after a block separator (1 header + 128 rows + 2 empty lines),
   * a separator of one empty line, and one inside a profile */
  cr_assert_eq(sh(d, "head -n 131 %s/profiles.csv > %s/cut/profiles.csv && %s field %s/cut", res, d,
                  bin(), d),
               2);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "profiles.csv:131: the file ends with an empty line"), "message: %s", msg);
  free(msg);
  cr_assert_eq(
      sh(d, "sed 130d %s/profiles.csv > %s/cut/profiles.csv && %s field %s/cut", res, d, bin(), d),
      2);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "profiles.csv:131: 1 empty line before this row"), "message: %s", msg);
  free(msg);
  cr_assert_eq(sh(d, "sed '50s/$/\\n/' %s/profiles.csv > %s/cut/profiles.csv && %s field %s/cut",
                  res, d, bin(), d),
               2);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "profiles.csv:52: 1 empty line before this row"), "message: %s", msg);
  free(msg);
  /* and a file of softlevel 0.1.0 (no empty lines) is read */
  cr_assert_eq(sh(d,
                  "grep -v '^$' %s/profiles.csv > "
                  "%s/cut/profiles.csv && %s field %s/cut --no-png -o %s/old.csv",
                  res, d, bin(), d, d),
               0);

  /* a deck.ini edited after the run: a parameter, then the grid */
  cr_assert_eq(sh(d,
                  "rm -rf %s/ed && cp -r %s %s/ed && sed -i 's/^mu .*/mu = 26 kPa/' "
                  "%s/ed/deck.ini && %s field %s/ed --no-png",
                  d, res, d, d, bin(), d),
               2);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "disagree: [substrate] mu = 26000 in deck.ini, parameters.mu_Pa = 25000"),
            "message: %s", msg);
  free(msg);
  cr_assert_eq(sh(d,
                  "cp %s/deck.ini %s/ed/ && sed -i 's/^cells .*/cells = 64/' %s/ed/deck.ini && "
                  "%s field %s/ed --no-png",
                  res, d, d, bin(), d),
               2);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "disagree: [grid] cells = 64 in deck.ini, grid.cells = 128"), "message: %s",
            msg);
  free(msg);

  /* --time that is not an output time: the message lists them */
  cr_assert_eq(sh(d, "%s field %s --time 500", bin(), res), 2);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "not an output time") && strstr(msg, "0, 100, 1000"), "message: %s", msg);
  free(msg);
  cr_assert_eq(sh(d, "%s field %s --time abc", bin(), res), 2);
  /* -o must not replace the result's own files */
  cr_assert_eq(sh(d, "%s field %s -o %s/profiles.csv --no-png", bin(), res, res), 2);
  cr_assert_eq(sh(d, "%s field %s -o %s/series.csv", bin(), res, res), 2);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "would replace"), "message: %s", msg);
  free(msg);
  /* gnuplot missing: exit 1, the CSV in place, no temporary left */
  cr_assert_eq(sh(d, "PATH=/nonexistent %s field %s --time 100", bin(), res), 1);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "gnuplot"), "message: %s", msg);
  free(msg);
  const char *with_csv[] = {"deck.ini", "profiles.csv", "series.csv", "summary.json", "field.csv"};
  cr_assert_eq(strays(res, with_csv, 5), 0, "a failed map left a file");
  char csvp[4300];
  snprintf(csvp, sizeof csvp, "%s/field.csv", res);
  cr_assert_eq(unlink(csvp), 0);
  /* its own help: exit 0 */
  cr_assert_eq(sh(d, "%s field --help", bin()), 0);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "--nz N") && strstr(msg, "positive up"), "help: %s", msg);
  free(msg);
  cr_assert_eq(sh(d, "%s field %s --nz 0", bin(), res), 2);
  cr_assert_eq(strays(res, ok, 4), 0, "a refusal left a file");
  remove_tree(d);

  /* a rigid substrate: nothing to compute */
  d = make_run("type = rigid");
  snprintf(res, sizeof res, "%s/res", d);
  snprintf(path, sizeof path, "%s/out.txt", d);
  cr_assert_eq(sh(d, "%s field %s", bin(), res), 2);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "rigid"), "message: %s", msg);
  free(msg);
  cr_assert_eq(strays(res, ok, 4), 0, "a refusal left a file");
  remove_tree(d);

  /* a run with the wall shear is computed (its tangential load fed: the
   * surface_and_wafer tests), but needs summary.json's "command" to know
   * which command wrote it; without summary.json (not a result, like any
   * other), or without its "command", it is refused */
  d = make_run("mu = 25 kPa\ns0 = 2 um\n[model]\nwall_shear = linear");
  snprintf(res, sizeof res, "%s/res", d);
  snprintf(path, sizeof path, "%s/out.txt", d);
  cr_assert_eq(sh(d, "%s field %s --no-png", bin(), res), 0);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "wrote ") && strstr(msg, "field.csv"), "message: %s", msg);
  free(msg);
  snprintf(csvp, sizeof csvp, "%s/field.csv", res);
  cr_assert_eq(unlink(csvp), 0);
  cr_assert_eq(sh(d,
                  "mkdir -p %s/nosum && cp %s/deck.ini %s/profiles.csv %s/series.csv "
                  "%s/nosum/ && %s field %s/nosum",
                  d, res, res, res, d, bin(), d),
               2);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "not a result directory") && strstr(msg, "summary.json"), "message: %s",
            msg);
  free(msg);
  cr_assert_eq(sh(d,
                  "grep -v '\"command\"' %s/summary.json > %s/nosum/summary.json && "
                  "%s field %s/nosum",
                  res, d, bin(), d),
               2);
  msg = slurp_text(path);
  cr_assert(strstr(msg, "no \"command\""), "message: %s", msg);
  free(msg);
  const char *ok3[] = {"deck.ini", "profiles.csv", "series.csv", "summary.json"};
  snprintf(path, sizeof path, "%s/nosum", d);
  cr_assert_eq(strays(path, ok3, 4), 0, "a refusal left a file");
  cr_assert_eq(strays(res, ok, 4), 0, "a refusal left a file");
  remove_tree(d);
}

/* max over x of |field(z = 0) - (delta_m, us_m)| at the last output time of
 * the result res, in units of max|delta|. */
static double surface_gap(const char *d, const char *res)
{
  const long n = 128;
  cr_assert_eq(sh(d, "%s field %s --time 1000 --nz 2 --no-png -o %s/f.csv", bin(), res, d), 0);
  char path[4300];
  snprintf(path, sizeof path, "%s/f.csv", d);
  fieldcsv c;
  read_field(path, &c);
  cr_assert_eq(c.rows, 3 * n);
  double delta[3 * 128], us[3 * 128], md = 0, e = 0;
  snprintf(path, sizeof path, "%s/profiles.csv", res);
  read_profiles(path, n, delta, us, NULL);
  for (long i = 0; i < n; i++) md = fmax(md, fabs(delta[2 * n + i]));
  for (long i = 0; i < n; i++)
    e = fmax(e, fmax(fabs(c.uz[i] - delta[2 * n + i]), fabs(c.ux[i] - us[2 * n + i])));
  free_field(&c);
  return e / md;
}

/* A result of `softlevel linear` with a wall shear is loaded as linear.c
 * loads it: the linearised tau = -h0 dp/dx with x(lambda h0), whatever
 * wall_shear says.  Its surface is then the linear solution's up to the
 * grid's sampling (measured 2.6e-4 max|delta| at t = 1000 s, as with
 * wall_shear = off: 2.3e-4); loaded as a run's (summary.json edited to say
 * "run"), the nonlinear traction misses it by 9.6e-2. */
Test(field, a_linear_solution_is_loaded_as_linear_c_loads_it)
{
  char *d = make_result("linear", "type = elastic\nmu = 25 kPa\ns0 = 2 um\n"
                                  "[model]\nwall_shear = nonlinear");
  char res[4200];
  snprintf(res, sizeof res, "%s/res", d);
  double as_linear = surface_gap(d, res);
  cr_assert_eq(sh(d,
                  "sed -i 's/\"command\":\\t\"linear\"/\"command\":\\t\"run\"/' %s/summary.json && "
                  "grep -q '\"command\":.\"run\"' %s/summary.json",
                  res, res),
               0, "could not edit summary.json");
  double as_run = surface_gap(d, res);
  cr_log_info("linear solution, wall_shear = nonlinear: surface gap %.3g max|delta| loaded as "
              "linear.c does, %.3g as a run",
              as_linear, as_run);
  cr_assert(as_linear < 1e-3, "surface gap %g max|delta|", as_linear);
  cr_assert(as_run > 1e-2, "the load of a run would do as well (%g)", as_run);
  remove_tree(d);
}

/* The tangential load through the operator (S = 0 in the paper's model, the
 * wall shear's entry point): at z = 0, ux = 2 sum T~ S_m/mu sin and
 * uz = -2 sum i k_s~ S_m/mu cos (docs/model.md §11), against naive sums;
 * with a pressure too, the responses add. */
Test(field, tangential_load_through_the_operator)
{
  sl_params p = {0};
  p.substrate = SL_SUBSTRATE_ELASTIC;
  p.poisson = 0.5;
  p.mu = 4.1e3;
  p.s0 = 1.7e-6;
  p.gamma = 0.03;
  p.h1 = p.h2 = 1e-7;
  enum { n = 40 };
  sl_grid *g = NULL;
  sl_field *F = NULL;
  cr_assert_eq(sl_grid_create(&g, n, -3.1e-6, 2.3e-6), 0);
  cr_assert_eq(sl_field_create(&F, &p, g), 0);
  double S[n], pr[n], ux[n], uz[n], L = g->xmax - g->xmin;
  for (int m = 0; m < n; m++) S[m] = m ? 7.0 * sin(0.7 * m * m) / (1 + m) : 99.0; /* S[0] ignored */
  for (int i = 0; i < n; i++) pr[i] = 30.0 * cos(2.1 * i) + 5.0;
  double P[n]; /* the pressure's cosine coefficients, naive */
  for (int m = 0; m < n; m++) {
    P[m] = 0;
    for (int i = 0; i < n; i++) P[m] += pr[i] * cos(M_PI * m * (i + 0.5) / n) / n;
  }
  sl_field_set_load(F, pr, S);
  sl_field_at_depth(F, 0.0, ux, uz);
  double sc = 0, err = 0;
  for (int i = 0; i < n; i++) {
    double xi = g->x[i] - g->xmin, ex = 0, ez = 0;
    for (int m = 1; m < n; m++) {
      double l = M_PI * m / L, c = cos(l * xi), s = sin(l * xi);
      ex += 2 * (sl_green_iks(l, p.s0) * P[m] + sl_green_t(l, p.s0) * S[m]) / p.mu * s;
      ez -= 2 * (sl_green_k(l, p.s0) * P[m] + sl_green_iks(l, p.s0) * S[m]) / p.mu * c;
    }
    sc = fmax(sc, fmax(fabs(ex), fabs(ez)));
    err = fmax(err, fmax(fabs(ux[i] - ex), fabs(uz[i] - ez)));
  }
  cr_assert(sc > 0 && err < 1e-13 * sc, "surface response off by %g of %g m", err, sc);
  sl_field_at_depth(F, p.s0, ux, uz);
  for (int i = 0; i < n; i++) cr_assert(ux[i] == 0 && uz[i] == 0, "not 0 at the wafer");
  sl_field_destroy(&F);
  cr_assert_null(F);
  sl_grid_destroy(&g);
  /* a rigid substrate has no field */
  p.substrate = SL_SUBSTRATE_RIGID;
  p.mu = p.s0 = 0;
  cr_assert_eq(sl_grid_create(&g, n, -3.1e-6, 2.3e-6), 0);
  cr_assert_eq(sl_field_create(&F, &p, g), SL_ERR_USAGE);
  sl_grid_destroy(&g);
}

/* sl_field_set_state against the solver's operator, no files: on a smooth,
 * asymmetric Delta, the field at z = 0 is the operator's delta and u_s to
 * 1e-14 of max|delta| - off and linear through sl_elastic_fields, nonlinear
 * through sl_elastic_shear_pressure (to 1e-14) and sl_elastic_shear_fields;
 * and the pressure passed is ignored for nonlinear (re-solved from Delta). */
Test(field, set_state_is_the_operator_surface)
{
  sl_params p = {0};
  p.substrate = SL_SUBSTRATE_ELASTIC;
  p.poisson = 0.5;
  p.mu = 7.3e3;
  p.s0 = 1.3e-6;
  p.gamma = 0.031;
  p.h1 = 1.7e-7;
  p.h2 = 2.1e-7;
  enum { n = 96 };
  sl_grid *g = NULL;
  cr_assert_eq(sl_grid_create(&g, n, -4.3e-6, 5.1e-6), 0);
  double Delta[n], dH[n + 1], pr[n], delta[n], us[n], ux[n], uz[n], junk[n];
  for (int i = 0; i < n; i++) {
    double x = g->x[i];
    Delta[i] = 0.5 * p.h2 * tanh(x / 0.41e-6) + 1.3e-8 * sin(2.385e6 * x) - 1.1e-8;
    junk[i] = 1e9 * cos(0.3 * i);
  }
  dH[0] = dH[n] = 0;
  for (int j = 1; j < n; j++) dH[j] = 0.5 * (Delta[j - 1] + Delta[j]);
  sl_wall_shear modes[] = {SL_WALL_SHEAR_OFF, SL_WALL_SHEAR_LINEAR, SL_WALL_SHEAR_NONLINEAR};
  double shear_effect[3];
  for (int k = 0; k < 3; k++) {
    p.wall_shear = modes[k];
    p.inner_tol = 1e-14;
    sl_elastic *E = NULL;
    sl_field *F = NULL;
    cr_assert_eq(sl_elastic_create(&E, &p, g, NULL), 0);
    cr_assert_eq(sl_field_create(&F, &p, g), 0);
    if (modes[k] == SL_WALL_SHEAR_NONLINEAR) {
      cr_assert(sl_elastic_shear_pressure(E, Delta, dH, NULL, pr, NULL, 1e-14, 200) > 0);
      sl_elastic_shear_fields(E, Delta, NULL, delta, us, NULL);
      cr_assert_eq(sl_field_set_state(F, Delta, junk), 0);
    } else {
      sl_elastic_fields(E, Delta, NULL, delta, us, pr);
      cr_assert_eq(sl_field_set_state(F, NULL, pr), 0);
    }
    sl_field_at_depth(F, 0.0, ux, uz);
    double md = 0, e = 0;
    for (int i = 0; i < n; i++) {
      md = fmax(md, fabs(delta[i]));
      e = fmax(e, fmax(fabs(uz[i] - delta[i]), fabs(ux[i] - us[i])));
    }
    /* the same pressure without its tangential load */
    sl_field_set_load(F, pr, NULL);
    sl_field_at_depth(F, 0.0, ux, uz);
    shear_effect[k] = 0;
    for (int i = 0; i < n; i++)
      shear_effect[k] = fmax(shear_effect[k], fmax(fabs(uz[i] - delta[i]), fabs(ux[i] - us[i])));
    shear_effect[k] /= md;
    cr_log_info("wall_shear %d: surface gap %.3g max|delta|, without S %.3g", k, e / md,
                shear_effect[k]);
    cr_assert(md > 1e-9);
    cr_assert(e <= 1e-14 * md, "wall_shear %d: surface gap %g max|delta|", k, e / md);
    sl_field_at_depth(F, p.s0, ux, uz);
    for (int i = 0; i < n; i++) cr_assert(ux[i] == 0 && uz[i] == 0, "not 0 at the wafer");
    sl_field_destroy(&F);
    sl_elastic_destroy(&E);
  }
  cr_assert(shear_effect[0] <= 1e-13, "off: %g", shear_effect[0]);
  cr_assert(shear_effect[1] > 1e-2 && shear_effect[2] > 1e-2, "the shear does nothing here");
  /* the nonlinear load needs Delta */
  p.wall_shear = SL_WALL_SHEAR_NONLINEAR;
  sl_field *F = NULL;
  cr_assert_eq(sl_field_create(&F, &p, g), 0);
  cr_assert_eq(sl_field_set_state(F, NULL, pr), SL_ERR_INVALID);
  sl_field_destroy(&F);
  sl_grid_destroy(&g);
}

/* ------------------------------------------------------ issue 21 */

/* No file X anywhere below d and no private directory of the gnuplot
 * module left. */
static void expect_nothing_ran(const char *d, const char *what)
{
  cr_expect_eq(sh(d, "test -z \"$(find '%s' -name X)\"", d), 0, "%s ran a command: X exists", what);
  cr_expect_eq(sh(d, "test -z \"$(find '%s' -name '.softlevel-gnuplot-*')\"", d), 0,
               "%s left its gnuplot directory", what);
}

/* Item 1: a result directory named as a gnuplot command ('<' runs it) and
 * one whose name holds line breaks around a gnuplot command: the field and
 * its map are drawn, nothing runs; item 17: what field prints shows the
 * line breaks escaped. */
Test(field, hostile_names_are_drawn_and_nothing_runs, .timeout = 120)
{
  char *d = make_run("type = elastic\nmu = 25 kPa\ns0 = 2 um");
  char abs[4200], path[4400];
  cr_assert(realpath(bin(), abs), "no %s", bin());
  cr_assert_eq(
      sh(d, "cd %s && cp -r res '<touch X;true x' && %s field '<touch X;true x' --nz 4", d, abs), 0,
      "field '<touch X;true x' failed");
  snprintf(path, sizeof path, "%s/<touch X;true x/field.png", d);
  char *png = slurp_text(path);
  cr_expect(!strncmp(png + 1, "PNG", 3), "no map %s", path);
  free(png);
  expect_nothing_ran(d, "field '<touch X;true x'");
  cr_assert_eq(sh(d,
                  "cd %s && n=$(printf 'a\\nsystem(\"touch X\")\\nb') && cp -r res \"$n\" && "
                  "%s field \"$n\" --nz 4",
                  d, abs),
               0, "field on a name with line breaks failed");
  snprintf(path, sizeof path, "%s/out.txt", d);
  char *msg = slurp_text(path);
  cr_expect(strstr(msg, "wrote a\\x0Asystem(\"touch X\")\\x0Ab/field.csv (") &&
                strstr(msg, "wrote a\\x0Asystem(\"touch X\")\\x0Ab/field.png ("),
            "stdout: %s", msg);
  free(msg);
  snprintf(path, sizeof path, "%s/a\nsystem(\"touch X\")\nb/field.png", d);
  png = slurp_text(path);
  cr_expect(!strncmp(png + 1, "PNG", 3), "no map %s", path);
  free(png);
  expect_nothing_ran(d, "field on a\\nsystem(\"touch X\")\\nb");
  remove_tree(d);
}

/* The stderr of the last sh() (out.txt), its "softlevel: " line. */
static char *message(const char *d)
{
  char path[4300];
  snprintf(path, sizeof path, "%s/out.txt", d);
  return slurp_text(path);
}

/* Item 11: what compare refuses, field refuses with the same message and
 * exit status (a profiles.csv cut at a block boundary, status "running"); an
 * edited deck.ini; the size guard; a file size limit (no SIGXFSZ death, no
 * temporary left); -o a directory refused before anything is written. */
Test(field, refuses_as_compare_does_and_before_writing, .timeout = 120)
{
  char *d = make_run("type = elastic\nmu = 25 kPa\ns0 = 2 um");
  char res[4200], cut[4300];
  snprintf(res, sizeof res, "%s/res", d);
  snprintf(cut, sizeof cut, "%s/cut", d);
  const char *ok[] = {"deck.ini", "profiles.csv", "series.csv", "summary.json"};
  /* cut at a block boundary: 2 of the 3 profiles whole, the file ending
   * with the second one's last row */
  cr_assert_eq(sh(d, "cp -r %s %s && head -n %d %s/profiles.csv > %s/profiles.csv && true", res,
                  cut, 1 + 2 * 128 + 2, res, cut),
               0);
  const char *faults[] = {"cut at a block boundary", "running"};
  for (int k = 0; k < 2; k++) {
    if (k == 1)
      cr_assert_eq(sh(d,
                      "cp %s/profiles.csv %s/ && sed -i 's/\"status\":\\t\"ok\"/\"status\":\\t"
                      "\"running\"/' %s/summary.json && grep -q running %s/summary.json",
                      res, cut, cut, cut),
                   0);
    cr_expect_eq(sh(d, "%s compare %s %s --allow-incomplete", bin(), res, cut), 2, "%s", faults[k]);
    char *by_compare = message(d);
    cr_expect_eq(sh(d, "%s field %s", bin(), cut), 2, "%s", faults[k]);
    char *by_field = message(d);
    cr_expect_str_eq(by_field, by_compare, "%s: field and compare differ", faults[k]);
    cr_expect(strstr(by_field, k ? "status \"running\"" : "holds 2 complete output times"), "%s",
              by_field);
    free(by_compare);
    free(by_field);
    cr_expect_eq(strays(cut, ok, 4), 0, "a refusal left a file");
  }
  /* an edited mu */
  cr_assert_eq(sh(d,
                  "rm -rf %s && cp -r %s %s && sed -i 's/^mu *= 25000 Pa/mu = 30000 Pa/' "
                  "%s/deck.ini && grep -q '^mu = 30000 Pa' %s/deck.ini",
                  cut, res, cut, cut, cut),
               0);
  cr_expect_eq(sh(d, "%s field %s", bin(), cut), 2);
  char *msg = message(d);
  cr_expect(strstr(msg, "[substrate] mu = 30000 in deck.ini, parameters.mu_Pa = 25000 in "
                        "summary.json"),
            "%s", msg);
  free(msg);
  cr_expect_eq(strays(cut, ok, 4), 0, "a refusal left a file");
  /* the size guard: 3 x 100001 x 128 rows, about 4.8 GB */
  cr_expect_eq(sh(d, "%s field %s --all --nz 100000", bin(), res), 2);
  msg = message(d);
  cr_expect(strstr(msg, "would be about 4.8 GB") && strstr(msg, "over the limit of 4 GB"), "%s",
            msg);
  free(msg);
  cr_expect_eq(strays(res, ok, 4), 0, "a refusal left a file");
  /* a file size limit of 64 blocks (32 or 64 kB; the CSV is ~1.4 MB) */
  cr_expect_eq(sh(d, "ulimit -f 64 && exec %s field %s --no-png", bin(), res), 1);
  msg = message(d);
  cr_expect(strstr(msg, "File too large") && strstr(msg, "removed"), "%s", msg);
  free(msg);
  cr_expect_eq(strays(res, ok, 4), 0, "the temporary CSV was left");
  /* -o a directory, or a map name that is one: refused up front */
  cr_assert_eq(sh(d, "mkdir %s/out %s/m.png", d, d), 0);
  cr_expect_eq(sh(d, "%s field %s -o %s/out", bin(), res, d), 2);
  msg = message(d);
  cr_expect(strstr(msg, "out' is a directory"), "%s", msg);
  free(msg);
  cr_expect_eq(sh(d, "%s field %s -o %s/m.csv", bin(), res, d), 2);
  msg = message(d);
  cr_expect(strstr(msg, "m.png' is a directory"), "%s", msg);
  free(msg);
  cr_expect_eq(sh(d, "test -z \"$(ls -A %s/out)$(ls -A %s/m.png)\" && test ! -e %s/m.csv", d, d, d),
               0, "something was written");
  cr_expect_eq(sh(d, "test -z \"$(find %s -name '*.csv.*')\"", d), 0, "a temporary was left");
  remove_tree(d);
}

/* The map (field.png) as gnuplot is given it (a spy gnuplot on PATH keeps
 * the script and the data): the height above the wafer s0 - z from 0 to s0
 * in µm, at least 129 computed depths whatever --nz (the CSV's 9 here: no
 * bands), the frame beyond the layer on every side so that no arrow is
 * clipped, and the CSV still at --nz. */
Test(field, the_map_has_no_bands_and_room_for_its_arrows, .timeout = 60)
{
  char *d = make_run("mu = 25 kPa\ns0 = 2 um");
  cr_assert_eq(sh(d,
                  "mkdir %s/spy && printf '#!/bin/sh\\ncp \"$1\" %s/script.gp; cp data1 %s/data; "
                  "exit 1\\n' > %s/spy/gnuplot && chmod +x %s/spy/gnuplot",
                  d, d, d, d, d),
               0);
  cr_expect_eq(sh(d, "PATH=%s/spy:$PATH %s field %s/res --nz 8", d, bin(), d), 1);
  char path[4300];
  snprintf(path, sizeof path, "%s/script.gp", d);
  char *s = slurp_text(path);
  cr_expect(strstr(s, "set ylabel 'height above the wafer, s0 - z (µm)'") &&
                strstr(s, "set xlabel 'x (µm)'") && !strstr(s, "(um"),
            "%s", s);
  double x0, x1, y0, y1;
  const char *xr = strstr(s, "set xrange ["), *yr = strstr(s, "set yrange [");
  cr_assert(xr && yr && sscanf(xr, "set xrange [%lf:%lf]", &x0, &x1) == 2 &&
                sscanf(yr, "set yrange [%lf:%lf]", &y0, &y1) == 2,
            "%s", s);
  /* the data: blocks of one depth each, y = s0 - z */
  snprintf(path, sizeof path, "%s/data", d);
  FILE *f = fopen(path, "r");
  cr_assert(f, "no data");
  char line[256];
  long blocks = 0, rows = 0;
  double ymin = INFINITY, ymax = -INFINITY, xmin = INFINITY, xmax = -INFINITY, reach = 0;
  int inblock = 0;
  while (fgets(line, sizeof line, f)) {
    double v[5];
    if (sscanf(line, "%lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3], &v[4]) != 5) {
      inblock = 0;
      continue;
    }
    if (!inblock) blocks++;
    inblock = 1;
    rows++;
    ymin = fmin(ymin, v[1]), ymax = fmax(ymax, v[1]);
    xmin = fmin(xmin, v[0]), xmax = fmax(xmax, v[0]);
    /* every arrow's tip inside the frame */
    cr_expect(v[0] + v[3] > x0 && v[0] + v[3] < x1 && v[1] + v[4] > y0 && v[1] + v[4] < y1,
              "an arrow leaves the frame at (%g, %g)", v[0], v[1]);
    reach = fmax(reach, fabs(v[4]));
  }
  fclose(f);
  cr_expect_geq(blocks, 129, "%ld depths in the map", blocks);
  cr_expect(fabs(ymin) < 1e-9 && fabs(ymax - 2.0) < 1e-9, "heights %g .. %g um", ymin, ymax);
  cr_expect(x0 < xmin && x1 > xmax && y0 < 0 && y1 > 2.0, "the frame is the layer's edge");
  cr_expect_gt(reach, 0.0, "no arrow");
  free(s);
  /* the CSV keeps its 9 depths */
  cr_assert_eq(sh(d, "test $(wc -l < %s/res/field.csv) = %d", d, 1 + 9 * 128), 0);
  remove_tree(d);
}
