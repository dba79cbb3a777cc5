/*
 * test_hard.c - the quick numerical hard cases of inputs/hard/ run in-process
 * (sl_deck_load -> sl_outdir_open -> sl_driver_run into a mkdtemp
 * directory) and checked on the files written: status ok, every number
 * finite (w_m excepted: NaN by contract when a profile has no crossing),
 * liquid thickness h - delta > 0 everywhere, volume (series.csv volume_m2)
 * conserved to 1e-12 relative.  Case-specific checks: the stiff layer agrees
 * with the rigid substrate to 1e-4 h2 at t > 0, complete levelling ends flat
 * to 1e-6 h2, the short domain warns, and one case converges under grid
 * refinement.  The slow cases (65536 and 32768 cells, refinement of every
 * case) are in `make stress` (tests/stress/stress.sh).  Run from the
 * repository root.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_output.h"
#include "sl_params.h"
#include "support.h"

/* One run's results, read back from its files. */
typedef struct {
  long ncells, ntimes;
  double *t;         /* ntimes */
  double *h, *delta; /* ntimes * ncells */
  double *volume;    /* ntimes */
  long nonfinite;
} result;

static void result_free(result *r)
{
  free(r->t);
  free(r->h);
  free(r->delta);
  free(r->volume);
  memset(r, 0, sizeof *r);
}

/* Count non-finite fields of one CSV line (skip_field: 1-based column that
 * may be undefined, 0 none). */
static long nonfinite_fields(char *line, int skip_field)
{
  long bad = 0;
  int k = 1;
  for (char *s = strtok(line, ",\n"); s; s = strtok(NULL, ",\n"), k++)
    if (k != skip_field && !isfinite(strtod(s, NULL))) bad++;
  return bad;
}

/* The 8 fields of a series.csv row into v: an empty field (an undefined
 * observable, w of a flat profile) is NaN.  Returns the number of fields. */
static int series_fields(const char *line, double *v)
{
  int k = 0;
  for (const char *s = line; k < 8;) {
    char *end;
    v[k] = strtod(s, &end);
    if (end == s) v[k] = NAN;
    k++;
    if (*end != ',') break;
    s = end + 1;
  }
  return k;
}

static void read_result(const char *dir, long ncells, result *r)
{
  memset(r, 0, sizeof *r);
  r->ncells = ncells;
  static char line[4096];
  FILE *f = open_csv(dir, "series.csv");
  long cap = 0;
  while (fgets(line, sizeof line, f)) {
    if (r->ntimes == cap) {
      cap = cap ? 2 * cap : 16;
      r->t = realloc(r->t, (size_t)cap * sizeof(double));
      r->volume = realloc(r->volume, (size_t)cap * sizeof(double));
      cr_assert(r->t && r->volume);
    }
    double v[8];
    cr_assert_eq(series_fields(line, v), 8, "series.csv: '%s'", line);
    r->t[r->ntimes] = v[0];
    r->volume[r->ntimes] = v[7];
    for (int k = 0; k < 8; k++) r->nonfinite += k != 1 && !isfinite(v[k]); /* w may be empty */
    r->ntimes++;
  }
  fclose(f);
  f = open_csv(dir, "profiles.csv");
  size_t n = (size_t)(r->ntimes * ncells);
  r->h = malloc(n * sizeof(double));
  r->delta = malloc(n * sizeof(double));
  cr_assert(r->h && r->delta);
  size_t i = 0;
  while (fgets(line, sizeof line, f)) {
    if (!strcmp(line, "\n")) continue; /* the block separator (checked in test_cli) */
    cr_assert(i < n, "profiles.csv has more than %zu rows", n);
    double v[6];
    cr_assert_eq(sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]),
                 6);
    cr_assert_eq(v[0], r->t[i / (size_t)ncells], "row %zu: t = %g", i, v[0]);
    r->h[i] = v[2];
    r->delta[i] = v[3];
    r->nonfinite += nonfinite_fields(line, 0);
    i++;
  }
  fclose(f);
  cr_assert_eq(i, n, "profiles.csv: %zu rows, want %zu", i, n);
}

/* Load deck (cells overridden when > 0), run it into a fresh directory, read
 * the files back and apply the checks every hard case must pass. */
static void run_case(const char *deck, long cells, result *r, sl_params *p_out)
{
  sl_params p = {0};
  int rc = sl_deck_load(deck, &p);
  cr_assert_eq(rc, SL_OK, "%s: %s", deck, sl_error_message());
  if (cells > 0) p.cells = cells;
  char *dir = make_tmpdir();
  sl_run_info info;
  run_params(&p, dir, 0, &info);
  cr_assert_str_eq(info.status, "ok");
  read_result(dir, p.cells, r);
  rm_tmpdir(dir);
  cr_expect_eq(r->ntimes, (long)p.n_outputs + 1, "%s: %ld times", deck, r->ntimes);
  cr_expect_eq(r->nonfinite, 0, "%s: %ld non-finite numbers", deck, r->nonfinite);
  double minth = INFINITY, mass = 0;
  for (long i = 0; i < r->ntimes * r->ncells; i++) minth = fmin(minth, r->h[i] - r->delta[i]);
  for (long k = 0; k < r->ntimes; k++)
    mass = fmax(mass, fabs(r->volume[k] - r->volume[0]) / r->volume[0]);
  cr_expect(minth > 0, "%s: liquid thickness reaches %g m", deck, minth);
  cr_expect(mass <= 1e-12, "%s: volume changes by %.3g relative", deck, mass);
  if (p_out) *p_out = p;
}

static void plain_case(const char *deck)
{
  result r;
  run_case(deck, 0, &r, NULL);
  result_free(&r);
}

Test(hard, very_soft) { plain_case("inputs/hard/very_soft.deck"); }
Test(hard, thick_layer) { plain_case("inputs/hard/thick_layer.deck"); }
Test(hard, thin_layer) { plain_case("inputs/hard/thin_layer.deck"); }
Test(hard, thin_residual) { plain_case("inputs/hard/thin_residual.deck"); }
Test(hard, tiny_step) { plain_case("inputs/hard/tiny_step.deck"); }
Test(hard, first_output_tiny) { plain_case("inputs/hard/first_output_tiny.deck"); }
Test(hard, asymmetric_odd) { plain_case("inputs/hard/asymmetric_odd.deck"); }

/* mu = 1 GPa against type = rigid, at every output time t > 0 (at t = 0 the
 * sharp step's grid-scale pressure deforms even this layer by ~gamma/(mu dx),
 * 4e-4 h2 here: the rigid limit is not uniform at t = 0). */
Test(hard, very_stiff_matches_rigid)
{
  result a, b;
  sl_params p;
  run_case("inputs/hard/very_stiff.deck", 0, &a, &p);
  run_case("inputs/hard/reference/very_stiff_rigid.deck", 0, &b, NULL);
  cr_assert_eq(a.ncells, b.ncells);
  cr_assert_eq(a.ntimes, b.ntimes);
  double worst = 0;
  for (long k = 1; k < a.ntimes; k++)
    for (long i = 0; i < a.ncells; i++) {
      long j = k * a.ncells + i;
      worst = fmax(worst, fabs(a.h[j] - b.h[j]) / p.h2);
      worst = fmax(worst, fabs(a.delta[j] - b.delta[j]) / p.h2);
    }
  cr_expect(worst <= 1e-4, "stiff vs rigid: %.3g h2", worst);
  cr_expect(worst > 0, "identical results: was the stiff layer elastic at all?");
  result_free(&a);
  result_free(&b);
}

Test(hard, complete_levelling_ends_flat)
{
  result r;
  sl_params p;
  run_case("inputs/hard/complete_levelling.deck", 0, &r, &p);
  cr_assert_geq(r.t[r.ntimes - 1], 1e11);
  const double *h = r.h + (r.ntimes - 1) * r.ncells;
  double lo = h[0], hi = h[0];
  for (long i = 1; i < r.ncells; i++) lo = fmin(lo, h[i]), hi = fmax(hi, h[i]);
  cr_expect((hi - lo) / p.h2 <= 1e-6, "not flat at t = %g s: %.3g h2", r.t[r.ntimes - 1],
            (hi - lo) / p.h2);
  /* and it levels to the mean thickness h0 (volume / length) */
  cr_expect(fabs(0.5 * (hi + lo) - sl_params_h0(&p)) <= 1e-6 * p.h2);
  result_free(&r);
}

Test(hard, short_domain_warns_and_runs)
{
  sl_params p = {0};
  cr_assert_eq(sl_deck_load("inputs/hard/short_domain.deck", &p), SL_OK);
  int n;
  char *buf = printed(sl_deck_warn, &p, &n);
  cr_expect_geq(n, 1);
  cr_expect(strstr(buf, "warning:") && strstr(buf, "elastic ranges"), "%s", buf);
  free(buf);
  plain_case("inputs/hard/short_domain.deck");
}

/* Max over t > 0 and coarse cells of |h_c - (h_f(2i) + h_f(2i+1))/2| / h2. */
static double restriction_error(const result *c, const result *f, double h2)
{
  cr_assert_eq(f->ncells, 2 * c->ncells);
  cr_assert_eq(c->ntimes, f->ntimes);
  double e = 0;
  for (long k = 1; k < c->ntimes; k++)
    for (long i = 0; i < c->ncells; i++) {
      double hc = c->h[k * c->ncells + i];
      const double *hf = f->h + k * f->ncells + 2 * i;
      e = fmax(e, fabs(hc - 0.5 * (hf[0] + hf[1])));
    }
  return e / h2;
}

/* The short-domain case at 256, 512, 1024 cells: the difference to the next
 * finer grid must fall, roughly fourfold (second order). */
Test(hard, refinement_converges)
{
  result r[3];
  sl_params p;
  long n0 = 256;
  for (int k = 0; k < 3; k++) run_case("inputs/hard/short_domain.deck", n0 << k, &r[k], &p);
  double e1 = restriction_error(&r[0], &r[1], p.h2), e2 = restriction_error(&r[1], &r[2], p.h2);
  cr_expect(e2 < e1 / 2.5, "refinement: e(256 vs 512) = %.3g h2, e(512 vs 1024) = %.3g h2", e1, e2);
  cr_expect(e2 > 0);
  for (int k = 0; k < 3; k++) result_free(&r[k]);
}

/* The solver's counts of a run of the deck text, without output. */
static sl_solver_stats run_stats(const char *text)
{
  sl_params p = {0};
  cr_assert_eq(load_text(text, &p), SL_OK, "%s", sl_error_message());
  sl_driver_opts o = {0};
  sl_run_info info;
  cr_assert_eq(sl_driver_run(&p, &o, &info), SL_OK, "%s", sl_error_message());
  cr_assert(info.has_stats);
  return info.stats;
}

/* The preconditioner on a mobility varying by 1e4 (inputs/hard/thin_residual.deck's
 * physics on +-5 um, 256 cells): its local Jacobian is probed again at the
 * current state once the thickness has moved by more than SL_PRECOND_REFRESH
 * in some cell (docs/model.md §10).  Reusing the Jacobian of up to 50 steps
 * back took 3.48 Krylov iterations per Newton iteration here, with 13 Krylov
 * convergence failures; the refreshed one 1.84 and none.  The counts are
 * deterministic. */
Test(hard, thin_residual_krylov_per_newton)
{
  sl_solver_stats st =
      run_stats("[film]\nh1 = 20 nm\nh2 = 400 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
                "[substrate]\ntype = elastic\nmu = 25 kPa\ns0 = 2 um\n"
                "[grid]\nxmin = -5 um\nxmax = 5 um\ncells = 256\n"
                "[time]\nfirst = 1 s\nlast = 1e5 s\ncount = 3\n");
  const sl_solver_stats *s = &st;
  double kn = (double)s->krylov_iters / (double)s->newton_iters;
  cr_expect(kn <= 2.5, "Krylov/Newton %.3f (%ld / %ld)", kn, s->krylov_iters, s->newton_iters);
  cr_expect_eq(s->krylov_conv_fails, 0, "%ld Krylov convergence failures", s->krylov_conv_fails);
}

/* inputs/hard/thin_layer.deck (s0 = 20 nm) at 8192 cells, where s0 spans 4.1
 * cells: the band of 4 cuts through the kernel's structure at |x| ~ s0 and
 * took 2.67 Krylov iterations per Newton iteration; prec_band = auto's 8
 * (docs/model.md §10) 1.99, in fewer steps.  The counts are deterministic. */
static double thin_layer_krylov_per_newton(const char *band, long *steps)
{
  char text[512];
  snprintf(text, sizeof text,
           "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
           "[substrate]\ntype = elastic\nmu = 25 kPa\ns0 = 20 nm\n"
           "[grid]\nxmin = -20 um\nxmax = 20 um\ncells = 8192\n"
           "[time]\nfirst = 1 s\nlast = 1e5 s\ncount = 6\n"
           "[solver]\nrtol = 1e-10\nprec_band = %s\n",
           band);
  sl_solver_stats s = run_stats(text);
  *steps = s.steps;
  return (double)s.krylov_iters / (double)s.newton_iters;
}

Test(hard, thin_layer_auto_band_covers_the_layer, .timeout = 120)
{
  long s4, sa;
  double k4 = thin_layer_krylov_per_newton("4", &s4);
  double ka = thin_layer_krylov_per_newton("auto", &sa);
  cr_expect(ka <= 2.3, "auto: Krylov/Newton %.3f (%ld steps)", ka, sa);
  cr_expect(k4 >= 2.5, "band 4: Krylov/Newton %.3f (%ld steps): no longer the case auto mends", k4,
            s4);
  cr_expect(sa < s4, "auto %ld steps, band 4 %ld", sa, s4);
}
