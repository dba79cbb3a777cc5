/*
 * test_fit.c - `softlevel fit` (sl_fit.h): parameters recovered from
 * synthetic scans made by another method than the fit's model, the
 * Jacobian against central differences, the verdict on a parameter the data
 * do not determine, and the refusals of bad input (exit 2, file and line,
 * nothing written) and of a fit that does not converge (exit 3).
 *
 * The scans.  Linear: the finite-domain cosine-series solution of the
 * linearised deck (sl_linear_modal, exact in time and space) at the data
 * points, while the fit integrates the same deck with CVODE on its grid.
 * Nonlinear: a run of the default physics on 4x the fit's cells.  Both with
 * seeded Gaussian noise of 0.5 nm and an x offset per scan uniform in
 * +-50 nm, at 4 times.  `make test` runs 3 seeds on 256 cells; `make
 * verify-fit` runs the study of issue 19 (SL_FIT_SEEDS=20, SL_FIT_CELLS=512):
 * at least 19 of 20 seeds within 3 standard errors for eta and mu, the mean
 * reported standard error within a factor 1.5 of the spread over the seeds
 * (written to SL_FIT_REPORT when set).
 */
#include <criterion/criterion.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_fit.h"
#include "sl_grid_error.h"
#include "sl_linear.h"
#include "sl_params.h"

#include "support.h"

#define ETA 2.5e6
#define MU 25e3
#define NT 4
static const double times[NT] = {300, 1000, 3000, 10000};

static int env_int(const char *name, int def)
{
  const char *v = getenv(name);
  return v && atoi(v) > 0 ? atoi(v) : def;
}

static char *text_of(const char *path)
{
  FILE *f = fopen(path, "r");
  static char buf[1 << 16];
  size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
  buf[n] = '\0';
  if (f) fclose(f);
  return buf;
}

static char *out_text(const char *dir)
{
  char p[4200];
  snprintf(p, sizeof p, "%s/out.txt", dir);
  return text_of(p);
}

static void put(const char *dir, const char *name, const char *fmt, ...)
{
  char p[8400];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  FILE *f = fopen(p, "w");
  cr_assert(f, "%s", p);
  va_list ap;
  va_start(ap, fmt);
  vfprintf(f, fmt, ap);
  va_end(ap);
  cr_assert_eq(fclose(f), 0);
}

static int exists(const char *dir, const char *name)
{
  char p[8400];
  struct stat st;
  snprintf(p, sizeof p, "%s/%s", dir, name);
  return stat(p, &st) == 0;
}

/* xorshift64* and Box-Muller: the same noise on every machine */
static uint64_t rng_s;
static double uniform(void)
{
  rng_s ^= rng_s >> 12;
  rng_s ^= rng_s << 25;
  rng_s ^= rng_s >> 27;
  return (double)((rng_s * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
}
static double gauss(void)
{
  double u = uniform(), v = uniform();
  return sqrt(-2 * log(u > 0 ? u : 1e-300)) * cos(2 * M_PI * v);
}

/* The model deck: the Fig. 5 film on +-12 um; linear: the linearised model;
 * mu_Pa the layer. */
static void write_deck(const char *dir, const char *name, int linear, long cells, double mu_Pa)
{
  put(dir, name,
      "# test deck of test_fit.c\n[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\n"
      "eta = 2.5e6 Pa s\n[substrate]\ntype = elastic\nmu = %.17g Pa\ns0 = 2 um\n"
      "[model]\nmobility = %s\ndrag = %s\n[grid]\nxmin = -12 um\nxmax = 12 um\ncells = %ld\n"
      "[time]\noutputs = 300 s, 1000 s, 3000 s, 10000 s\n",
      mu_Pa, linear ? "linear" : "nonlinear", linear ? "linear" : "nonlinear", cells);
}

/* Synthetic scans into dir/scans.csv: truth h at x in [-6, 6] um every
 * 100 nm, shifted by an x offset per scan (uniform +-50 nm) and noisy
 * (0.5 nm), from the deck dir/truth.deck: the linear modal solution
 * (linear = 1) or a run on its own cells (the fine reference). */
static void synth(const char *dir, uint64_t seed, int linear)
{
  char deck[4200];
  snprintf(deck, sizeof deck, "%s/truth.deck", dir);
  sl_params p;
  cr_assert_eq(sl_deck_load(deck, &p), SL_OK, "%s", sl_error_message());
  rng_s = 0x9E3779B97F4A7C15ULL ^ (seed * 0xD1B54A32D192ED03ULL);
  for (int i = 0; i < 8; i++) uniform();
  enum { NP = 121 };
  double x[NP], h[NP];
  char path[4200];
  snprintf(path, sizeof path, "%s/scans.csv", dir);
  FILE *f = fopen(path, "w");
  cr_assert(f);
  fprintf(f, "# synthetic scans (test_fit.c, seed %llu)\nt [s],x [um],h [nm]\n",
          (unsigned long long)seed);
  double *hf = NULL;
  if (!linear) {
    p.n_outputs = NT;
    p.t_out = times;
    p.rtol = sl_grid_error_auto_rtol(&p);
    hf = malloc((size_t)NT * (size_t)p.cells * sizeof *hf);
    cr_assert(hf);
    sl_driver_opts o;
    memset(&o, 0, sizeof o);
    o.h_out = hf;
    cr_assert_eq(sl_driver_run(&p, &o, NULL), SL_OK, "%s", sl_error_message());
  }
  sl_linear_modal *M = NULL;
  if (linear) {
    double xs[4] = {p.xmin, 0, 0, p.xmax}, d0[4] = {-p.h2 / 2, -p.h2 / 2, p.h2 / 2, p.h2 / 2};
    cr_assert_eq(sl_linear_modal_create(&M, &p, 4, xs, d0), SL_OK, "%s", sl_error_message());
  }
  double dxf = (p.xmax - p.xmin) / (double)p.cells;
  for (int k = 0; k < NT; k++) {
    double off = 100e-9 * (uniform() - 0.5); /* +-50 nm */
    for (int i = 0; i < NP; i++) {
      if (linear) {
        x[i] = -6e-6 + 1e-7 * i; /* the truth's point; the data's x is x - off */
      } else {                   /* a fine cell centre near the same place */
        long j = lround((-6e-6 + 1e-7 * i - p.xmin) / dxf - 0.5);
        x[i] = p.xmin + (j + 0.5) * dxf;
        h[i] = hf[(size_t)k * (size_t)p.cells + (size_t)j];
      }
    }
    if (linear)
      cr_assert_eq(sl_linear_modal_eval(M, times[k], NP, x, h, NULL, NULL, NULL), SL_OK, "%s",
                   sl_error_message());
    for (int i = 0; i < NP; i++)
      fprintf(f, "%.17g,%.17g,%.17g\n", times[k], (x[i] - off) * 1e6,
              (h[i] + 0.5e-9 * gauss()) * 1e9);
  }
  sl_linear_modal_destroy(&M);
  free(hf);
  cr_assert_eq(fclose(f), 0);
}

static void write_fit(const char *dir, const char *extra)
{
  put(dir, "scans.fit",
      "# the fit of test_fit.c\n[fit]\nbase = model.deck\ndata = scans.csv\n"
      "free = film.eta, substrate.mu\nfilm.eta = 1e6 Pa s .. 1e7 Pa s\n"
      "substrate.mu = 5 kPa .. 200 kPa\nnuisance = x_offset, h_offset\nnoise = 0.5 nm\n%s",
      extra ? extra : "");
}

static int fit_api(const char *dir, sl_fit_summary *s)
{
  char path[4200], out[4200];
  snprintf(path, sizeof path, "%s/scans.fit", dir);
  snprintf(out, sizeof out, "%s/out", dir);
  sl_fit *F = NULL;
  cr_assert_eq(sl_fit_load(&F, path), SL_OK, "%s", sl_error_message());
  sl_fit_opts o = {!getenv("SL_FIT_VERBOSE"), 1, 0, 0};
  int rc = sl_fit_solve(F, out, 1, &o, s);
  sl_fit_destroy(&F);
  return rc;
}

/* The seeds study (see the banner): within 3 standard errors; and, with 10
 * seeds or more, the spread against the reported error. */
static void study(int linear)
{
  int seeds = env_int("SL_FIT_SEEDS", 3);
  long cells = env_int("SL_FIT_CELLS", 256);
  char *d = make_tmpdir();
  write_deck(d, "model.deck", linear, cells, 12345.0); /* its mu, eta: overridden */
  write_deck(d, "truth.deck", linear, linear ? cells : 4 * cells, MU);
  write_fit(d, NULL);
  double truth[2] = {ETA, MU};
  int within[2] = {0, 0};
  double sum[2] = {0}, sum2[2] = {0}, se_sum[2] = {0}, worst_eq = 0;
  for (int s = 1; s <= seeds; s++) {
    synth(d, (uint64_t)s, linear);
    sl_fit_summary r;
    cr_assert_eq(fit_api(d, &r), SL_OK, "seed %d: %s", s, sl_error_message());
    cr_expect_str_eq(r.verdict, "converged", "seed %d", s);
    cr_expect_eq(r.explains_data, 1, "seed %d: chi2 %g for %ld dof", s, r.chi2, r.dof);
    for (int j = 0; j < 2; j++) {
      double z = (log(r.value[j]) - log(truth[j])) / r.log_stderr[j];
      within[j] += fabs(z) <= 3;
      sum[j] += log(r.value[j]);
      sum2[j] += log(r.value[j]) * log(r.value[j]);
      se_sum[j] += r.log_stderr[j];
    }
    double eq = r.cpu_s / r.run_cpu_s;
    if (eq > worst_eq) worst_eq = eq;
    printf("fit %s seed %2d: eta %.6g +- %.3g, mu %.6g +- %.3g, chi2 %.1f/%ld, %ld it, %ld runs, "
           "%.1f run equivalents\n",
           linear ? "linear" : "nonlinear", s, r.value[0], r.stderr_[0], r.value[1], r.stderr_[1],
           r.chi2, r.dof, r.iterations, r.runs, eq);
  }
  char line[1024];
  int n =
      snprintf(line, sizeof line,
               "fit %s study, %d seeds, %ld cells:", linear ? "linear" : "nonlinear", seeds, cells);
  for (int j = 0; j < 2; j++) {
    double mean = sum[j] / seeds,
           spread =
               seeds > 1 ? sqrt(fmax(sum2[j] / seeds - mean * mean, 0) * seeds / (seeds - 1)) : NAN;
    double se = se_sum[j] / seeds;
    n +=
        snprintf(line + n, sizeof line - (size_t)n,
                 " %s within 3 se in %d/%d, mean se(ln) %.4g, spread(ln) %.4g (ratio %.3f), "
                 "bias(ln) %.3g;",
                 j ? "mu" : "eta", within[j], seeds, se, spread, se / spread, mean - log(truth[j]));
    if (seeds >= 10) {
      cr_expect_geq(within[j] * 20, 19 * seeds, "%s", line);
      cr_expect(se / spread <= 1.5 && spread / se <= 1.5, "%s", line);
    } else {
      cr_expect_eq(within[j], seeds, "%s", line);
    }
  }
  snprintf(line + n, sizeof line - (size_t)n, " worst %.1f run equivalents\n", worst_eq);
  printf("%s", line);
  const char *rep = getenv("SL_FIT_REPORT");
  if (rep && rep[0]) {
    FILE *f = fopen(rep, "a");
    if (f) {
      fputs(line, f);
      fclose(f);
    }
  }
  if (!linear) cr_expect_leq(worst_eq, 60.0, "%s", line);
  rm_tmpdir(d);
}

Test(fit, linear_synthetic_recovered, .timeout = 240) { study(1); }

Test(fit, nonlinear_synthetic_recovered, .timeout = 240) { study(0); }

/* The fit's Jacobian (forward differences, step 1e-5 in ln v, 1e-5 t_0 in
 * the time offset) against central differences (step 1e-3: error ~1e-6),
 * column by column; the forked columns (jobs 2) equal the serial ones; an x
 * offset's analytic column against central differences of the model. */
Test(fit, jacobian_central, .timeout = 120)
{
  char *d = make_tmpdir();
  write_deck(d, "model.deck", 1, 256, 12345.0);
  write_deck(d, "truth.deck", 1, 256, MU);
  put(d, "scans.fit",
      "[fit]\nbase = model.deck\ndata = scans.csv\nfree = film.eta, substrate.mu\n"
      "film.eta = 1e6 Pa s .. 1e7 Pa s\nsubstrate.mu = 5 kPa .. 200 kPa\n"
      "nuisance = x_offset, h_offset, t_offset\n");
  synth(d, 7, 1);
  char path[4200];
  snprintf(path, sizeof path, "%s/scans.fit", d);
  sl_fit *F = NULL;
  cr_assert_eq(sl_fit_load(&F, path), SL_OK, "%s", sl_error_message());
  long n = sl_fit_points(F);
  int np = sl_fit_params(F);
  cr_assert_eq(np, 3 + 2 * NT); /* eta, mu, T, the x offsets, the h offsets */
  double *q = calloc((size_t)np, sizeof *q), *Jf = malloc((size_t)(n * np) * sizeof *Jf),
         *Jc = malloc((size_t)(n * np) * sizeof *Jc), *Jp = malloc((size_t)(n * np) * sizeof *Jp);
  cr_assert(q && Jf && Jc && Jp);
  q[0] = log(2.1e6); /* not the truth: the x offsets move the profile */
  q[1] = log(31e3);
  q[2] = 7.3; /* s */
  for (int k = 0; k < NT; k++) q[3 + k] = 17e-9 * (k - 1.4);
  cr_assert_eq(sl_fit_jacobian(F, q, 0, 0, Jf), SL_OK, "%s", sl_error_message());
  cr_assert_eq(sl_fit_jacobian(F, q, 1, 1e-3, Jc), SL_OK, "%s", sl_error_message());
  sl_fit_set_jobs(F, 2);
  cr_assert_eq(sl_fit_jacobian(F, q, 0, 0, Jp), SL_OK, "%s", sl_error_message());
  for (int j = 0; j < np; j++) {
    double dd = 0, cc = 0;
    for (long i = 0; i < n; i++) {
      dd += pow(Jf[i * np + j] - Jc[i * np + j], 2);
      cc += pow(Jc[i * np + j], 2);
      cr_assert_eq(Jf[i * np + j], Jp[i * np + j], "forked column %d row %ld", j, i);
    }
    cr_assert(cc > 0, "column %d is zero", j);
    cr_expect_leq(sqrt(dd / cc), 1e-4, "column %d: forward vs central %.3g relative", j,
                  sqrt(dd / cc));
    if (j < 3)
      printf("fit jacobian column %d: forward vs central %.3g relative\n", j, sqrt(dd / cc));
  }
  /* the offsets' analytic columns against central differences of the model */
  double *m1 = malloc((size_t)n * sizeof *m1), *m2 = malloc((size_t)n * sizeof *m2);
  cr_assert(m1 && m2);
  int jx = 3 + 1;
  double hstep = 1e-9;
  q[jx] += hstep;
  cr_assert_eq(sl_fit_model(F, q, m1), SL_OK);
  q[jx] -= 2 * hstep;
  cr_assert_eq(sl_fit_model(F, q, m2), SL_OK);
  q[jx] += hstep;
  double dd = 0, cc = 0;
  for (long i = 0; i < n; i++) {
    double c = (m1[i] - m2[i]) / (2 * hstep);
    dd += pow(Jf[i * np + jx] - c, 2);
    cc += c * c;
  }
  cr_expect(cc > 0 && sqrt(dd / cc) <= 1e-4, "x offset column: %.3g relative", sqrt(dd / cc));
  free(m1);
  free(m2);
  free(q);
  free(Jf);
  free(Jc);
  free(Jp);
  sl_fit_destroy(&F);
  rm_tmpdir(d);
}

/* A layer too stiff to matter (mu ~ 10 GPa): mu free is not identifiable,
 * exit 0, eta still fitted; through the command line, with a directory
 * name that gnuplot must not read (it never sees it: it runs inside DIR). */
Test(fit, stiff_layer_not_identifiable, .timeout = 120)
{
  char *d = make_tmpdir();
  write_deck(d, "model.deck", 1, 256, 12345.0);
  write_deck(d, "truth.deck", 1, 256, 1e10);
  put(d, "scans.fit",
      "[fit]\nbase = model.deck\ndata = scans.csv\nfree = film.eta, substrate.mu\n"
      "film.eta = 1e6 Pa s .. 1e7 Pa s\nsubstrate.mu = 1 GPa .. 100 GPa\n"
      "nuisance = x_offset, h_offset\n");
  synth(d, 3, 1);
  const char *dir = "o'; system('touch PWNED') #\"";
  char exe[4200], cwd[4096];
  cr_assert(getcwd(cwd, sizeof cwd));
  snprintf(exe, sizeof exe, "%s%s%s", bin_path()[0] == '/' ? "" : cwd,
           bin_path()[0] == '/' ? "" : "/", bin_path());
  cr_assert_eq(
      sh(d, "cd '%s' && %s fit scans.fit -o \"o'; system('touch PWNED') #\\\"\" -q", d, exe), 0,
      "%s", out_text(d));
  char p[4200];
  snprintf(p, sizeof p, "%s/%s/fit.json", d, dir);
  const char *js = text_of(p);
  cr_assert(strstr(js, "\"verdict\":\t\"not identifiable\""), "%s", js);
  cr_expect(strstr(js, "substrate.mu"), "%s", js);
  char sub[4200];
  snprintf(sub, sizeof sub, "%s/fit.png", dir);
  cr_expect(exists(d, sub), "no fit.png");
  snprintf(sub, sizeof sub, "%s/best/profiles.csv", dir);
  cr_expect(exists(d, sub), "no best/");
  snprintf(sub, sizeof sub, "%s/PWNED", dir);
  cr_expect(!exists(d, "PWNED") && !exists(d, sub), "gnuplot ran a name as a command");
  /* eta: the first parameter's value and stderr, within 3 of the truth */
  const char *v = strstr(js, "\"value\":"), *e = strstr(js, "\"stderr\":");
  cr_assert(v && e);
  double val = strtod(v + 8, NULL), se = strtod(e + 9, NULL);
  cr_expect(fabs(val - ETA) <= 3 * se && se < 0.1 * ETA, "eta %g +- %g", val, se);
  rm_tmpdir(d);
}

/* Bad input: exit 2, the file and line named, nothing written. */
static void refused(const char *fit, const char *scans, const char *expect)
{
  char *d = make_tmpdir();
  write_deck(d, "model.deck", 1, 128, 25e3);
  put(d, "rigid.deck",
      "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
      "[substrate]\ntype = rigid\n[grid]\nxmin = -12 um\nxmax = 12 um\n"
      "cells = 128\n[time]\noutputs = 300 s\n");
  put(d, "bad.fit", "%s", fit);
  put(d, "scans.csv", "%s", scans);
  int rc = sh(d, "%s fit %s/bad.fit -o %s/never -q", bin_path(), d, d);
  const char *out = out_text(d);
  cr_expect_eq(rc, 2, "exit %d: %s", rc, out);
  cr_expect(strstr(out, expect), "expected '%s' in: %s", expect, out);
  cr_expect(!exists(d, "never"), "something was written");
  rm_tmpdir(d);
}

#define FIT_HEAD "[fit]\nbase = model.deck\ndata = scans.csv\n"
#define FIT_FREE                                                                                   \
  "free = film.eta, substrate.mu\nfilm.eta = 1e6 Pa s .. 1e7 Pa s\n"                               \
  "substrate.mu = 5 kPa .. 200 kPa\n"
#define SCANS_HEAD "t [s],x [um],h [nm]\n"
#define SCAN_OK(t) #t ",-1,120\n" #t ",-0.5,125\n" #t ",0,180\n" #t ",0.5,235\n" #t ",1,240\n"

Test(fit, bad_outside_domain)
{
  refused(FIT_HEAD FIT_FREE, SCANS_HEAD SCAN_OK(300) "1000,-1,120\n1000,15,240\n1000,0,180\n",
          "scans.csv:8: expected x inside");
}
Test(fit, bad_one_scan_two_rates)
{
  refused(FIT_HEAD FIT_FREE, SCANS_HEAD SCAN_OK(300), "bad.fit:4: free: one scan only");
}
Test(fit, bad_key_not_numeric)
{
  refused(FIT_HEAD "free = model.drag\nmodel.drag = 1 .. 2\n", SCANS_HEAD SCAN_OK(300),
          "bad.fit:4: free key model.drag: expected a numeric deck key");
}
Test(fit, bad_key_unknown)
{
  refused(FIT_HEAD "free = film.viscosity\nfilm.viscosity = 1 Pa s .. 2 Pa s\n",
          SCANS_HEAD SCAN_OK(300), "unknown key 'film.viscosity'");
}
Test(fit, bad_key_not_in_deck)
{
  refused("[fit]\nbase = rigid.deck\ndata = scans.csv\nfree = substrate.mu\n"
          "substrate.mu = 5 kPa .. 200 kPa\n",
          SCANS_HEAD SCAN_OK(300), "bad.fit:4: the base deck (line 2) at the start values");
}
Test(fit, bad_bounds_no_unit)
{
  refused(FIT_HEAD "free = film.eta\nfilm.eta = 1e6 .. 1e7\n", SCANS_HEAD SCAN_OK(300),
          "bad.fit:5: film.eta lower bound");
}
Test(fit, bad_bounds_reversed)
{
  refused(FIT_HEAD "free = film.eta\nfilm.eta = 1e7 Pa s .. 1e6 Pa s\n", SCANS_HEAD SCAN_OK(300),
          "bad.fit:5: film.eta: expected bounds LO .. HI with LO < HI");
}
Test(fit, bad_times_not_increasing)
{
  refused(FIT_HEAD "free = film.eta\nfilm.eta = 1e6 Pa s .. 1e7 Pa s\n",
          SCANS_HEAD SCAN_OK(1000) SCAN_OK(300),
          "scans.csv:7: expected the scans' times increasing");
}
Test(fit, bad_nan_row)
{
  refused(FIT_HEAD "free = film.eta\nfilm.eta = 1e6 Pa s .. 1e7 Pa s\n",
          SCANS_HEAD SCAN_OK(300) "1000,0,nan\n", "scans.csv:7: column 'h': expected a finite");
}
Test(fit, bad_too_few_points)
{
  refused(FIT_HEAD FIT_FREE "nuisance = x_offset, h_offset\n",
          SCANS_HEAD SCAN_OK(300) "1000,0,180\n1000,1,240\n",
          "scans.csv:7: the scan at t = 1000 s "
          "has 2 points");
}
Test(fit, bad_data_unit)
{
  refused(FIT_HEAD "free = film.eta\nfilm.eta = 1e6 Pa s .. 1e7 Pa s\n",
          "t [s],x [um],h [kg]\n" SCAN_OK(300), "scans.csv:1: column 'h [kg]': expected a length");
}

/* The scans are read by the start profile's reader (sl_csv.h): the same
 * grammar, so what a profile refuses a scan refuses (strtod alone took
 * "0x78" as 120 and a CR-only file as one long line). */
Test(fit, data_in_the_profile_grammar)
{
  refused(FIT_HEAD "free = film.eta\nfilm.eta = 1e6 Pa s .. 1e7 Pa s\n",
          SCANS_HEAD SCAN_OK(300) "1000,0,0x78\n",
          "scans.csv:7: column 'h': expected a decimal number, got '0x78' (hexadecimal)");
  refused(FIT_HEAD "free = film.eta\nfilm.eta = 1e6 Pa s .. 1e7 Pa s\n",
          "t [s],x [um],h [nm]\r300,-1,120\r300,0,180\r",
          "scans.csv:1: expected lines that end in LF or CR LF");
  refused(FIT_HEAD "free = film.eta\nfilm.eta = 1e6 Pa s .. 1e7 Pa s\n",
          "t [s]\tx [um]\th [nm]\n300\t-1\t120\n",
          "scans.csv:1: expected comma-separated columns, got a tab");
}

/* Not converged: exit 3, fit.json says so with the last iterate. */
Test(fit, not_converged_exit_3, .timeout = 120)
{
  char *d = make_tmpdir();
  write_deck(d, "model.deck", 1, 256, 12345.0);
  write_deck(d, "truth.deck", 1, 256, MU);
  write_fit(d, "maxiter = 1\n");
  synth(d, 5, 1);
  int rc = sh(d, "%s fit %s/scans.fit -o %s/out -q --no-png", bin_path(), d, d);
  cr_expect_eq(rc, 3, "exit %d: %s", rc, out_text(d));
  char p[4200];
  snprintf(p, sizeof p, "%s/out/fit.json", d);
  const char *js = text_of(p);
  cr_expect(strstr(js, "\"verdict\":\t\"not converged\""), "%s", js);
  cr_expect(strstr(js, "\"iterations\":\t1"), "%s", js);
  rm_tmpdir(d);
}

/* Bounds that exclude the truth (eta = 2.5e6 Pa s below 3e6 Pa s): the fit
 * ends at the bound and says so (exit 0). */
Test(fit, at_a_bound, .timeout = 120)
{
  char *d = make_tmpdir();
  write_deck(d, "model.deck", 1, 256, 12345.0);
  write_deck(d, "truth.deck", 1, 256, MU);
  put(d, "scans.fit",
      "[fit]\nbase = model.deck\ndata = scans.csv\nfree = film.eta, substrate.mu\n"
      "film.eta = 3e6 Pa s .. 1e7 Pa s\nsubstrate.mu = 5 kPa .. 200 kPa\n"
      "nuisance = x_offset, h_offset\nnoise = 0.5 nm\n");
  synth(d, 11, 1);
  sl_fit_summary r;
  cr_assert_eq(fit_api(d, &r), SL_OK, "%s", sl_error_message());
  cr_expect_str_eq(r.verdict, "at a bound");

  cr_expect(fabs(r.value[0] / 3e6 - 1) < 1e-3, "eta %g", r.value[0]);
  rm_tmpdir(d);
}

/* The same scans as one file per time ("scan_k.csv @ T s", columns x and h
 * only) make the same points and the same model. */
Test(fit, per_file_data, .timeout = 120)
{
  char *d = make_tmpdir();
  write_deck(d, "model.deck", 1, 256, 12345.0);
  write_deck(d, "truth.deck", 1, 256, MU);
  write_fit(d, NULL);
  synth(d, 13, 1);
  char path[4200], line[512];
  snprintf(path, sizeof path, "%s/scans.csv", d);
  FILE *in = fopen(path, "r"), *out[NT] = {NULL};
  cr_assert(in);
  for (int k = 0; k < NT; k++) {
    snprintf(path, sizeof path, "%s/scan_%d.csv", d, k);
    out[k] = fopen(path, "w");
    cr_assert(out[k]);
    fprintf(out[k], "# scan %d\nh [nm], x [um]\n", k);
  }
  while (fgets(line, sizeof line, in)) {
    double t, x, h;
    if (sscanf(line, "%lf,%lf,%lf", &t, &x, &h) != 3) continue;
    for (int k = 0; k < NT; k++)
      if (t == times[k]) fprintf(out[k], "%.17g,%.17g\n", h, x);
  }
  fclose(in);
  for (int k = 0; k < NT; k++) cr_assert_eq(fclose(out[k]), 0);
  put(d, "files.fit",
      "[fit]\nbase = model.deck\ndata = scan_0.csv @ 300 s, scan_1.csv @ 1000 s, "
      "scan_2.csv @ 50 min, scan_3.csv @ 10000 s\nfree = film.eta, substrate.mu\n"
      "film.eta = 1e6 Pa s .. 1e7 Pa s\nsubstrate.mu = 5 kPa .. 200 kPa\n"
      "nuisance = x_offset, h_offset\nnoise = 0.5 nm\n");
  sl_fit *A = NULL, *B = NULL;
  snprintf(path, sizeof path, "%s/scans.fit", d);
  cr_assert_eq(sl_fit_load(&A, path), SL_OK, "%s", sl_error_message());
  snprintf(path, sizeof path, "%s/files.fit", d);
  cr_assert_eq(sl_fit_load(&B, path), SL_OK, "%s", sl_error_message());
  long n = sl_fit_points(A);
  cr_assert_eq(sl_fit_points(B), n);
  cr_assert_eq(sl_fit_params(B), sl_fit_params(A));
  double ta[NT], tb[NT];
  cr_assert_eq(sl_fit_scans(A, ta), NT);
  cr_assert_eq(sl_fit_scans(B, tb), NT);
  for (int k = 0; k < NT; k++) cr_expect_eq(ta[k], tb[k]);
  double q[2 + 2 * NT] = {log(2.2e6), log(21e3), 0};
  double *ma = malloc((size_t)n * sizeof *ma), *mb = malloc((size_t)n * sizeof *mb);
  cr_assert(ma && mb);
  cr_assert_eq(sl_fit_model(A, q, ma), SL_OK);
  cr_assert_eq(sl_fit_model(B, q, mb), SL_OK);
  for (long i = 0; i < n; i++) cr_expect_eq(ma[i], mb[i], "point %ld", i);
  free(ma);
  free(mb);
  sl_fit_destroy(&A);
  sl_fit_destroy(&B);
  rm_tmpdir(d);
}

/* A model that cannot explain the data (a rigid substrate's model for a soft
 * layer's scans, eta free): it converges, but chi-square says the model does
 * not explain the data to their noise. */
Test(fit, misfit_reported, .timeout = 120)
{
  char *d = make_tmpdir();
  put(d, "model.deck",
      "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
      "[substrate]\ntype = rigid\n[model]\nmobility = linear\n"
      "[grid]\nxmin = -12 um\nxmax = 12 um\ncells = 256\n"
      "[time]\noutputs = 300 s\n");
  write_deck(d, "truth.deck", 1, 256, MU);
  put(d, "scans.fit",
      "[fit]\nbase = model.deck\ndata = scans.csv\nfree = film.eta\n"
      "film.eta = 1e5 Pa s .. 1e8 Pa s\nnuisance = x_offset, h_offset\nnoise = 0.5 nm\n");
  synth(d, 17, 1);
  sl_fit_summary r;
  cr_assert_eq(fit_api(d, &r), SL_OK, "%s", sl_error_message());
  cr_expect_str_eq(r.verdict, "converged");
  cr_expect_eq(r.explains_data, 0, "chi2 %g for %ld dof", r.chi2, r.dof);
  cr_expect_gt(r.chi2, 10.0 * (double)r.dof);
  rm_tmpdir(d);
}

/* The same with the nonlinear physics and a start 4x off in eta (the
 * geometric mean of 1e6 .. 1e8 Pa s): the step along the unidentifiable mu
 * must not run away (with More's scaling of the steps by J's column norms
 * it did: 50 iterations, not converged, eta 3x off), and eta is fitted. */
Test(fit, stiff_layer_nonlinear_eta_still_fitted, .timeout = 180)
{
  char *d = make_tmpdir();
  write_deck(d, "model.deck", 0, 256, 12345.0);
  write_deck(d, "truth.deck", 0, 1024, 1e10);
  put(d, "scans.fit",
      "[fit]\nbase = model.deck\ndata = scans.csv\nfree = film.eta, substrate.mu\n"
      "film.eta = 1e6 Pa s .. 1e8 Pa s\nsubstrate.mu = 1 GPa .. 100 GPa\n"
      "nuisance = x_offset, h_offset\nnoise = 0.5 nm\n");
  synth(d, 19, 0);
  sl_fit_summary r;
  int rc = fit_api(d, &r);
  cr_assert_eq(rc, SL_OK, "%s", sl_error_message());
  cr_expect_str_eq(r.verdict, "not identifiable");
  cr_expect(fabs(log(r.value[0] / ETA)) <= 3 * r.log_stderr[0] && r.log_stderr[0] < 0.05,
            "eta %g +- %g", r.value[0], r.stderr_[0]);
  rm_tmpdir(d);
}

/* The model at a data point is the run's own point value at a cell centre
 * there, and between centres the cubic through the four nearest: at a
 * midpoint compare.c's (-1, 9, 9, -1)/16 (not the mean of two centres); the
 * mirror ends included. */
Test(fit, model_is_the_runs_cubic, .timeout = 60)
{
  char *d = make_tmpdir();
  write_deck(d, "model.deck", 0, 128, 25e3);
  char path[4200];
  snprintf(path, sizeof path, "%s/model.deck", d);
  sl_params p;
  cr_assert_eq(sl_deck_load(path, &p), SL_OK, "%s", sl_error_message());
  static const double two[2] = {300, 3000};
  p.n_outputs = 2;
  p.t_out = two;
  p.rtol = sl_grid_error_auto_rtol(&p);
  long n = p.cells;
  double dx = (p.xmax - p.xmin) / (double)n, *h = malloc(2 * (size_t)n * sizeof *h);
  cr_assert(h);
  sl_driver_opts o;
  memset(&o, 0, sizeof o);
  o.h_out = h;
  cr_assert_eq(sl_driver_run(&p, &o, NULL), SL_OK, "%s", sl_error_message());
  /* data: at centres 0, 1, 60 and n - 1, at the midpoints 60 | 61 and 0 | 1, and
   * at the left end (between the mirror image of centre 0 and centre 0) */
  const long ic[] = {0, 1, 60, 127};
  snprintf(path, sizeof path, "%s/scans.csv", d);
  FILE *f = fopen(path, "w");
  cr_assert(f);
  fprintf(f, "t [s],x [m],h [m]\n");
  for (int k = 0; k < 2; k++) {
    for (int j = 0; j < 4; j++)
      fprintf(f, "%g,%.17g,1e-7\n", p.t_out[k], p.xmin + (ic[j] + 0.5) * dx);
    fprintf(f, "%g,%.17g,1e-7\n%g,%.17g,1e-7\n%g,%.17g,1e-7\n", p.t_out[k], p.xmin + 61 * dx,
            p.t_out[k], p.xmin + dx, p.t_out[k], p.xmin);
  }
  cr_assert_eq(fclose(f), 0);
  put(d, "scans.fit",
      "[fit]\nbase = model.deck\ndata = scans.csv\nfree = film.eta\n"
      "film.eta = 2.5e6 Pa s .. 2.6e6 Pa s\nstart = 2.5e6 Pa s\n");
  snprintf(path, sizeof path, "%s/scans.fit", d);
  sl_fit *F = NULL;
  cr_assert_eq(sl_fit_load(&F, path), SL_OK, "%s", sl_error_message());
  cr_assert_eq(sl_fit_points(F), 14);
  double q[1], m[14];
  sl_fit_start(F, q);
  cr_assert_eq(q[0], log(2.5e6));
  cr_assert_eq(sl_fit_model(F, q, m), SL_OK, "%s", sl_error_message());
  for (int k = 0; k < 2; k++) {
    const double *hk = h + k * n, *mk = m + 7 * k;
    double tol = 1e-12 * hk[0];
    for (int j = 0; j < 4; j++)
      cr_expect(fabs(mk[j] - hk[ic[j]]) <= tol, "t %g centre %ld: %.17g vs %.17g", p.t_out[k],
                ic[j], mk[j], hk[ic[j]]);
    double mid = (-hk[59] + 9 * (hk[60] + hk[61]) - hk[62]) / 16;
    cr_expect(fabs(mk[4] - mid) <= tol, "midpoint 60|61: %.17g vs %.17g", mk[4], mid);
    cr_expect(fabs(mk[4] - 0.5 * (hk[60] + hk[61])) > 1e3 * tol, "the mean, not the cubic");
    double mid0 = (-hk[0] + 9 * (hk[0] + hk[1]) - hk[2]) / 16; /* mirror: centre -1 is 0 */
    cr_expect(fabs(mk[5] - mid0) <= tol, "midpoint 0|1: %.17g vs %.17g", mk[5], mid0);
    double end = (-hk[1] + 9 * (hk[0] + hk[0]) - hk[1]) / 16;
    cr_expect(fabs(mk[6] - end) <= tol, "left end: %.17g vs %.17g", mk[6], end);
  }
  free(h);
  sl_fit_destroy(&F);
  rm_tmpdir(d);
}

/* initial = first_scan: the first scan (here dense, over the whole domain, at
 * t = 1000 s) is the start, and the later ones are fitted from it; eta and
 * mu come back.  Its time is the model's t = 0 (best/ starts there). */
Test(fit, first_scan_as_start, .timeout = 120)
{
  char *d = make_tmpdir();
  write_deck(d, "model.deck", 1, 512, 12345.0);
  write_deck(d, "truth.deck", 1, 512, MU);
  char path[4200];
  snprintf(path, sizeof path, "%s/truth.deck", d);
  sl_params p;
  cr_assert_eq(sl_deck_load(path, &p), SL_OK, "%s", sl_error_message());
  sl_linear_modal *M = NULL;
  double xs[4] = {p.xmin, 0, 0, p.xmax}, d0[4] = {-p.h2 / 2, -p.h2 / 2, p.h2 / 2, p.h2 / 2};
  cr_assert_eq(sl_linear_modal_create(&M, &p, 4, xs, d0), SL_OK, "%s", sl_error_message());
  rng_s = 0x2545F4914F6CDD1DULL;
  snprintf(path, sizeof path, "%s/scans.csv", d);
  FILE *f = fopen(path, "w");
  cr_assert(f);
  fprintf(f, "t [s],x [um],h [nm]\n");
  enum { N0 = 1201, N = 121 };
  static double x[N0], h[N0];
  for (int i = 0; i < N0; i++) x[i] = -12e-6 + 20e-9 * i;
  cr_assert_eq(sl_linear_modal_eval(M, 1000, N0, x, h, NULL, NULL, NULL), SL_OK);
  for (int i = 0; i < N0; i++)
    fprintf(f, "1000,%.17g,%.17g\n", x[i] * 1e6, (h[i] + 0.5e-9 * gauss()) * 1e9);
  const double tl[3] = {3000, 10000, 30000};
  for (int k = 0; k < 3; k++) {
    double off = 100e-9 * (uniform() - 0.5);
    for (int i = 0; i < N; i++) x[i] = -6e-6 + 1e-7 * i;
    cr_assert_eq(sl_linear_modal_eval(M, tl[k], N, x, h, NULL, NULL, NULL), SL_OK);
    for (int i = 0; i < N; i++)
      fprintf(f, "%g,%.17g,%.17g\n", tl[k], (x[i] - off) * 1e6, (h[i] + 0.5e-9 * gauss()) * 1e9);
  }
  cr_assert_eq(fclose(f), 0);
  sl_linear_modal_destroy(&M);
  write_fit(d, "initial = first_scan\n");
  sl_fit_summary r;
  cr_assert_eq(fit_api(d, &r), SL_OK, "%s", sl_error_message());
  cr_expect_str_eq(r.verdict, "converged");
  cr_expect_eq(r.dof, 3 * N - 2 - 2 * 3, "the first scan is the start, not data");
  double truth[2] = {ETA, MU};
  for (int j = 0; j < 2; j++)
    cr_expect(fabs(log(r.value[j] / truth[j])) <= 3 * r.log_stderr[j], "%s %g +- %g",
              j ? "mu" : "eta", r.value[j], r.stderr_[j]);
  printf("fit first scan as start: eta %.6g +- %.3g, mu %.6g +- %.3g, chi2 %.1f/%ld\n", r.value[0],
         r.stderr_[0], r.value[1], r.stderr_[1], r.chi2, r.dof);
  snprintf(path, sizeof path, "%s/out/fit.json", d);
  cr_expect(strstr(text_of(path), "\"from\":\t\"first scan\""), "%s", text_of(path));
  /* the start stays with the result: best/deck.ini names DIR/first_scan.csv */
  cr_expect(exists(d, "out/first_scan.csv"));
  snprintf(path, sizeof path, "%s/out/best/deck.ini", d);
  cr_expect(strstr(text_of(path), "out/first_scan.csv"), "%s", text_of(path));
  rm_tmpdir(d);
}

Test(fit, bad_first_scan_alone)
{
  refused(FIT_HEAD "free = film.eta\nfilm.eta = 1e6 Pa s .. 1e7 Pa s\ninitial = first_scan\n",
          SCANS_HEAD SCAN_OK(300), "bad.fit:6: initial = first_scan: expected at least two scans");
}
