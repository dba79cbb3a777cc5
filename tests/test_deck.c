/*
 * test_deck.c - the input deck: values in SI, unit spellings, both time forms,
 * the write -> load round trip, and every error path provoked on purpose
 * (each message must name the file, the line where there is one, and the
 * key).  Decks are written to mkstemp files in /tmp; the corpus of broken
 * decks lives in tests/decks/bad/.  Run from the repository root.
 */
#include <criterion/criterion.h>
#include <criterion/redirect.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sl_deck.h"
#include "sl_error.h"

#define FILM                                                                                       \
  "[film]\n"                                                                                       \
  "h1    = 120 nm   # thin side\n"                                                                 \
  "h2    = 120 nm\n"                                                                               \
  "gamma = 30 mN/m\n"                                                                              \
  "eta   = 2.5e6 Pa s\n"
#define SUB                                                                                        \
  "[substrate]\n"                                                                                  \
  "type  = elastic\n"                                                                              \
  "mu    = 25 kPa\n"                                                                               \
  "s0    = 2 um\n"
#define TIME                                                                                       \
  "[time]\n"                                                                                       \
  "outputs = 1 s, 10 s, 100 s\n"
/* FILM is lines 1-5, SUB 6-9, TIME 10-11: errors after them are on line 12+ */

static char tmp_path[64];

/* Write len bytes to a fresh /tmp file; returns its name (static). */
static const char *write_tmp_n(const char *text, size_t len)
{
  snprintf(tmp_path, sizeof tmp_path, "/tmp/sl_deck_test_XXXXXX");
  int fd = mkstemp(tmp_path);
  cr_assert(fd >= 0, "mkstemp failed");
  FILE *f = fdopen(fd, "wb");
  cr_assert(f);
  cr_assert_eq(fwrite(text, 1, len, f), len);
  cr_assert_eq(fclose(f), 0);
  return tmp_path;
}

static const char *write_tmp(const char *text) { return write_tmp_n(text, strlen(text)); }

static void rel_eq(double got, double want, double tol, const char *what)
{
  cr_assert(fabs(got - want) <= tol * fabs(want), "%s: got %.17g, want %.17g", what, got, want);
}

/* Load text and expect SL_ERR_DECK naming the file, ":line:" (line > 0; 0:
 * a whole-file message without a line; < 0: any) and every needle. */
static void expect_error(const char *text, size_t len, int line, const char *needle1,
                         const char *needle2)
{
  sl_params p = {0};
  const char *path = write_tmp_n(text, len);
  int rc = sl_deck_load(path, &p);
  const char *msg = sl_error_message();
  cr_expect_eq(rc, SL_ERR_DECK, "rc %d, message '%s'", rc, msg);
  char head[128];
  if (line > 0)
    snprintf(head, sizeof head, "%s:%d: ", path, line);
  else if (line < 0)
    snprintf(head, sizeof head, "%s:", path); /* any line */
  else
    snprintf(head, sizeof head, "%s: ", path);
  cr_expect(strncmp(msg, head, strlen(head)) == 0, "'%s' does not start with '%s'", msg, head);
  if (needle1) cr_expect(strstr(msg, needle1), "'%s' lacks '%s'", msg, needle1);
  if (needle2) cr_expect(strstr(msg, needle2), "'%s' lacks '%s'", msg, needle2);
  unlink(path);
}

#define EXPECT_ERROR(text, line, n1, n2) expect_error(text, strlen(text), line, n1, n2)

static void load_ok(const char *text, sl_params *p)
{
  const char *path = write_tmp(text);
  int rc = sl_deck_load(path, p);
  cr_assert_eq(rc, SL_OK, "load failed: %s", sl_error_message());
  unlink(path);
}

/* ------------------------------------------------------------- good decks */

Test(deck, default_deck_in_si)
{
  sl_params p = {0};
  int rc = sl_deck_load("inputs/paper_fig5.deck", &p);
  cr_assert_eq(rc, SL_OK, "%s", sl_error_message());
  cr_expect_str_eq(p.deck_path, "inputs/paper_fig5.deck");
  rel_eq(p.h1, 1.2e-7, 1e-15, "h1");
  rel_eq(p.h2, 1.2e-7, 1e-15, "h2");
  rel_eq(p.gamma, 0.03, 1e-15, "gamma");
  cr_expect_eq(p.eta, 2.5e6);
  cr_expect_eq(p.mu, 25e3);
  rel_eq(p.s0, 2e-6, 1e-15, "s0");
  cr_expect_eq(p.substrate, SL_SUBSTRATE_ELASTIC);
  cr_expect_eq(p.mobility, SL_MOBILITY_NONLINEAR);
  cr_expect_eq(p.drag, SL_DRAG_NONLINEAR);
  cr_expect_eq(p.liquid, SL_LIQUID_LUBRICATION);
  rel_eq(p.xmin, -20e-6, 1e-15, "xmin");
  rel_eq(p.xmax, 20e-6, 1e-15, "xmax");
  cr_expect_eq(p.cells, 2048);
  cr_assert_eq(p.n_outputs, 6);
  double t[6] = {1, 10, 100, 1000, 1e4, 1e5};
  for (int i = 0; i < 6; i++) cr_expect_eq(p.t_out[i], t[i]);
  /* rtol = auto: 3 C (dx/w1)^2 of order 4 (README: Accuracy), 1.8e-5 here */
  cr_expect_eq(p.rtol_auto, 1);
  cr_expect(p.rtol > 1.75e-5 && p.rtol < 1.85e-5, "auto rtol %g", p.rtol);
  rel_eq(p.atol, 1e-15, 1e-15, "atol");
  cr_expect_eq(p.maxl, 10);
  cr_expect_eq(p.epslin, 0.01);
  cr_expect_eq(p.prec_band, SL_INT_AUTO); /* auto: sl_precond_band */
  cr_expect_eq(p.max_steps, 100000);
  cr_expect_eq(p.inner_tol, 1e-12);
}

Test(deck, defaults_match_the_table)
{
  sl_params p = {0};
  sl_deck_defaults(&p);
  cr_expect(isnan(p.h1) && isnan(p.gamma) && isnan(p.eta));
  cr_expect_eq(p.xmin, -20e-6);
  cr_expect_eq(p.cells, 2048);
  cr_expect_eq(p.atol, 1e-15);
  cr_expect_eq(p.n_outputs, 0);
}

Test(deck, load_prints_nothing, .init = cr_redirect_stderr)
{
  sl_params p = {0};
  cr_assert_eq(sl_deck_load("inputs/paper_fig5.deck", &p), SL_OK);
  EXPECT_ERROR(FILM SUB TIME "[solver]\nrtol = 3 furlong\n", 13, "rtol", NULL);
  fflush(stderr);
  cr_assert_stderr_eq_str("");
}

Test(deck, E_form_gives_mu_E_over_3)
{
  sl_params p = {0};
  load_ok(FILM "[substrate]\nE = 71.55 kPa\ns0 = 2.385 um\n" TIME, &p);
  rel_eq(p.mu, 71550.0 / 3.0, 1e-15, "mu");
  rel_eq(p.s0, 2.385e-6, 1e-15, "s0");
}

Test(deck, unit_spellings)
{
  sl_params p = {0};
  load_ok("[film]\n"
          "h1 = 0.2385 um\n"
          "h2 = 0.1135 micrometer\n"
          "gamma = 0.0273 N/m\n"
          "eta = 1.85e6 Pa.s\n"
          "[substrate]\n"
          "mu = 0.0347 MPa\n"
          "s0 = 3150nm\n"
          "[grid]\n"
          "xmin = -0.0153 mm\n"
          "xmax = 17.5 um\n"
          "[time]\n"
          "outputs = 2.5 s, 1 min, 1.5 h\n"
          "[solver]\n"
          "atol = 2.385e-16 m\n",
          &p);
  rel_eq(p.h1, 2.385e-7, 1e-15, "um");
  rel_eq(p.h2, 1.135e-7, 1e-15, "micrometer");
  rel_eq(p.gamma, 0.0273, 1e-15, "N/m");
  rel_eq(p.eta, 1.85e6, 1e-15, "Pa.s");
  rel_eq(p.mu, 34700, 1e-15, "MPa");
  rel_eq(p.s0, 3.15e-6, 1e-15, "nm without a blank");
  rel_eq(p.xmin, -1.53e-5, 1e-15, "mm");
  rel_eq(p.xmax, 1.75e-5, 1e-15, "um");
  cr_assert_eq(p.n_outputs, 3);
  cr_expect_eq(p.t_out[0], 2.5);
  cr_expect_eq(p.t_out[1], 60.0);
  cr_expect_eq(p.t_out[2], 5400.0);
  rel_eq(p.atol, 2.385e-16, 1e-15, "atol");
  load_ok(FILM SUB "[time]\noutputs = 1 d\n", &p);
  cr_expect_eq(p.t_out[0], 86400.0);
}

Test(deck, log_spaced_times)
{
  sl_params p = {0};
  load_ok(FILM SUB "[time]\nfirst = 1 s\nlast = 1e5 s\ncount = 6\n", &p);
  cr_assert_eq(p.n_outputs, 6);
  cr_expect_eq(p.t_out[0], 1.0);
  cr_expect_eq(p.t_out[5], 1e5);
  for (int i = 1; i < 5; i++) rel_eq(p.t_out[i], pow(10.0, i), 1e-14, "log time");
  load_ok(FILM SUB "[time]\ncount = 7\nlast = 2 h\nfirst = 2.385 s\n", &p);
  cr_assert_eq(p.n_outputs, 7);
  cr_expect_eq(p.t_out[0], 2.385);
  cr_expect_eq(p.t_out[6], 7200.0);
  for (int i = 1; i < 7; i++) {
    cr_expect(p.t_out[i] > p.t_out[i - 1]);
    rel_eq(p.t_out[i] / p.t_out[i - 1], pow(7200.0 / 2.385, 1.0 / 6.0), 1e-13, "ratio");
  }
}

Test(deck, comments_continuations_and_choices)
{
  sl_params p = {0};
  load_ok("# leading comment\n"
          "[film]   # section comment\n"
          "  h1 = 120 nm ; inih comment\n"
          "h2 = 60 nm#glued\n"
          "gamma = 30 mN/m\r\n"
          "eta = 2.5e6 Pa s\n"
          "[substrate]\ntype = rigid\n"
          "[model]\nmobility = linear\ndrag = off\nliquid = stokes\n"
          "[time]\n"
          "outputs = 1 s, 2 s,   # continued below\n"
          "    3 s,\n"
          "\n"
          "    4 s\n",
          &p);
  cr_expect_eq(p.substrate, SL_SUBSTRATE_RIGID);
  cr_expect_eq(p.mu, 0.0);
  cr_expect_eq(p.s0, 0.0);
  cr_expect_eq(p.mobility, SL_MOBILITY_LINEAR);
  cr_expect_eq(p.drag, SL_DRAG_OFF);
  cr_expect_eq(p.liquid, SL_LIQUID_STOKES);
  rel_eq(p.h2, 6e-8, 1e-15, "h2");
  rel_eq(p.gamma, 0.03, 1e-15, "CRLF");
  cr_assert_eq(p.n_outputs, 4);
  for (int i = 0; i < 4; i++) cr_expect_eq(p.t_out[i], i + 1.0);
}

/* ------------------------------------------------------------- round trip */

static void assert_same(const sl_params *a, const sl_params *b)
{
  cr_expect_eq(a->h1, b->h1);
  cr_expect_eq(a->h2, b->h2);
  cr_expect_eq(a->gamma, b->gamma);
  cr_expect_eq(a->eta, b->eta);
  cr_expect_eq(a->substrate, b->substrate);
  cr_expect_eq(a->mu, b->mu);
  cr_expect_eq(a->s0, b->s0);
  cr_expect_eq(a->mobility, b->mobility);
  cr_expect_eq(a->drag, b->drag);
  cr_expect_eq(a->liquid, b->liquid);
  cr_expect_eq(a->xmin, b->xmin);
  cr_expect_eq(a->xmax, b->xmax);
  cr_expect_eq(a->cells, b->cells);
  cr_assert_eq(a->n_outputs, b->n_outputs);
  for (size_t i = 0; i < a->n_outputs; i++) cr_expect_eq(a->t_out[i], b->t_out[i], "t_out[%zu]", i);
  cr_expect_eq(a->rtol, b->rtol);
  cr_expect_eq(a->atol, b->atol);
  cr_expect_eq(a->maxl, b->maxl);
  cr_expect_eq(a->epslin, b->epslin);
  cr_expect_eq(a->prec_band, b->prec_band);
  cr_expect_eq(a->max_steps, b->max_steps);
  cr_expect_eq(a->inner_tol, b->inner_tol);
}

static void round_trip(const char *text)
{
  sl_params a = {0}, b = {0};
  load_ok(text, &a);
  char path[64];
  snprintf(path, sizeof path, "/tmp/sl_deck_rt_XXXXXX");
  int fd = mkstemp(path);
  cr_assert(fd >= 0);
  FILE *f = fdopen(fd, "w");
  cr_assert_eq(sl_deck_write(f, &a), SL_OK);
  cr_assert_eq(fclose(f), 0);
  int rc = sl_deck_load(path, &b);
  cr_assert_eq(rc, SL_OK, "reload of the written deck failed: %s", sl_error_message());
  assert_same(&a, &b);
  unlink(path);
}

Test(deck, write_load_round_trip)
{
  round_trip("[film]\nh1 = 123.85 nm\nh2 = 0.0771 um\ngamma = 27.3 mN/m\n"
             "eta = 1.234567e6 Pa s\n"
             "[substrate]\nE = 71.3 kPa\ns0 = 2.385 um\n"
             "[model]\nmobility = linear\ndrag = linear\nliquid = stokes\n"
             "[grid]\nxmin = -17.3 um\nxmax = 23.9 um\ncells = 1234\n"
             "[time]\nfirst = 1.7 s\nlast = 3.3 h\ncount = 57\n"
             "[solver]\nrtol = 3.7e-7\natol = 2.2e-6 nm\nmaxl = 17\n"
             "epslin = 0.037\nprec_band = 13\nmax_steps = 54321\n"
             "inner_tol = 3.3e-13\n");
  round_trip(FILM "[substrate]\ntype = rigid\n" TIME);
  sl_params p = {0};
  cr_assert_eq(sl_deck_load("inputs/paper_fig5.deck", &p), SL_OK);
  round_trip("[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\n"
             "eta = 2.5e6 Pa s\n" SUB "[time]\noutputs = 1 s, 10 s, 100 s, "
             "1000 s, 1e4 s, 1e5 s\n");
}

Test(deck, written_deck_is_si_with_units)
{
  sl_params p = {0};
  cr_assert_eq(sl_deck_load("inputs/paper_fig5.deck", &p), SL_OK);
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  cr_assert_eq(sl_deck_write(f, &p), SL_OK);
  fclose(f);
  cr_expect(strstr(buf, "inputs/paper_fig5.deck"), "%s", buf);
  cr_expect(strstr(buf, "h1        = 1.2e-07 m\n"), "%s", buf);
  cr_expect(strstr(buf, "eta       = 2500000 Pa s\n"), "%s", buf);
  cr_expect(strstr(buf, "gamma     = 0.03 N/m\n"), "%s", buf);
  cr_expect(strstr(buf, "mu        = 25000 Pa\n"), "%s", buf);
  cr_expect(strstr(buf, "outputs   = 1 s, 10 s, 100 s"), "%s", buf);
  free(buf);
}

/* ------------------------------------------------- help, check, warnings */

static char *capture(void (*fn)(FILE *, const sl_params *), const sl_params *p)
{
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  fn(f, p);
  fclose(f);
  return buf;
}

static void help_adapter(FILE *f, const sl_params *p)
{
  (void)p;
  sl_deck_print_help(f);
}

Test(deck, help_lists_every_key)
{
  char *h = capture(help_adapter, NULL);
  const char *k[] = {"h1",        "h2",        "gamma",     "eta",  "type", "mu",     "s0",
                     "mobility",  "drag",      "liquid",    "xmin", "xmax", "cells",  "outputs",
                     "first",     "last",      "count",     "rtol", "atol", "maxl",   "epslin",
                     "prec_band", "max_steps", "inner_tol", "Pa s", "N/m",  "-20 um", "required"};
  for (size_t i = 0; i < sizeof k / sizeof k[0]; i++)
    cr_expect(strstr(h, k[i]), "help lacks '%s'", k[i]);
  free(h);
}

Test(deck, check_prints_derived_quantities)
{
  sl_params p = {0};
  cr_assert_eq(sl_deck_load("inputs/paper_fig5.deck", &p), SL_OK);
  char *c = capture(sl_deck_print_check, &p);
  /* l_e = (0.03 (2e-6)^3 / 75e3)^(1/4) = 1.33748e-6 m; gamma/(2 mu) = 6e-7 m */
  cr_expect(strstr(c, "1.33748e-06 m"), "%s", c);
  cr_expect(strstr(c, "6e-07 m"), "%s", c);
  cr_expect(strstr(c, "1.8e-07 m"), "%s", c);        /* h0 */
  cr_expect(strstr(c, "6.9984e-29 m^4/s"), "%s", c); /* gamma h0^3/eta */
  cr_expect(strstr(c, "6.9984e-05 um^4/s"), "%s", c);
  cr_expect(strstr(c, "1.95313e-08 m"), "%s", c); /* dx = 1.953125e-8 */
  cr_expect(strstr(c, "14.9535"), "%s", c);       /* half-length / l_e */
  free(c);
}

Test(deck, warnings)
{
  sl_params p = {0};
  char *buf = NULL;
  size_t len = 0;
  /* the paper's deck: 20 um is 14.95 l_e, no warning */
  cr_assert_eq(sl_deck_load("inputs/paper_fig5.deck", &p), SL_OK);
  FILE *f = open_memstream(&buf, &len);
  cr_expect_eq(sl_deck_warn(f, &p), 0);
  fclose(f);
  free(buf);
  /* +-13 um is 9.72 l_e: warned */
  load_ok(FILM SUB "[grid]\nxmin = -13 um\nxmax = 13 um\n" TIME, &p);
  f = open_memstream(&buf, &len);
  cr_expect_eq(sl_deck_warn(f, &p), 1);
  fclose(f);
  cr_expect(strncmp(buf, "warning:", 8) == 0, "%s", buf);
  cr_expect(strstr(buf, "elastic range"), "%s", buf);
  free(buf);
  /* rigid, domain +-20 um, t = 1e9 s: w = 0.53 (7e-29 1e9)^(1/4) = 24 um */
  load_ok(FILM "[substrate]\ntype = rigid\n[time]\noutputs = 1e9 s\n", &p);
  f = open_memstream(&buf, &len);
  cr_expect_eq(sl_deck_warn(f, &p), 1);
  fclose(f);
  cr_expect(strstr(buf, "warning:") == buf && strstr(buf, "levelling width"), "%s", buf);
  free(buf);
  /* both */
  load_ok(FILM SUB "[grid]\nxmin = -13 um\nxmax = 13 um\n[time]\noutputs = 1e9 s\n", &p);
  f = open_memstream(&buf, &len);
  cr_expect_eq(sl_deck_warn(f, &p), 2);
  fclose(f);
  free(buf);
  /* none: wide domain, short times, dx = 19.5 nm below w(1 s)/2 = 24 nm */
  load_ok(FILM SUB "[grid]\nxmin = -40 um\nxmax = 40 um\ncells = 4096\n" TIME, &p);
  f = open_memstream(&buf, &len);
  cr_expect_eq(sl_deck_warn(f, &p), 0);
  fclose(f);
  cr_expect_eq(len, 0);
  free(buf);
}

/* The number of warnings for deck text, their text into *buf (caller frees). */
static int warnings_of(const char *text, char **buf)
{
  sl_params p = {0};
  load_ok(text, &p);
  size_t len = 0;
  FILE *f = open_memstream(buf, &len);
  cr_assert(f);
  int n = sl_deck_warn(f, &p);
  fclose(f);
  return n;
}

/* Under-resolution is warned: 16 cells on +-1 km (dx = 125 m against
 * l_e = 1.34 um and w(1 s) = 48.5 nm), a first output at 1e-12 s (w =
 * 4.85e-11 m), and at the edge: dx = 0.7 l_e (thin layer), dx = 0.55 w. */
Test(deck, warnings_under_resolution)
{
  char *buf = NULL;
  cr_expect_eq(warnings_of(FILM SUB "[grid]\nxmin = -1 km\nxmax = 1 km\ncells = 16\n" TIME, &buf),
               2, "%s", buf);
  cr_expect(strstr(buf, "dx = (xmax - xmin)/cells = 125 m") && strstr(buf, "elastic ranges") &&
                strstr(buf, "levelling widths") && strstr(buf, "first output t = 1 s"),
            "%s", buf);
  cr_expect(!strstr(buf, "error"), "stress.sh takes 'error' on stderr for a failure: %s", buf);
  free(buf);
  cr_expect_eq(warnings_of(FILM SUB "[time]\noutputs = 1e-12 s, 1 s\n", &buf), 1, "%s", buf);
  cr_expect(strstr(buf, "4.85e-11 m at the first output t = 1e-12 s"), "%s", buf);
  free(buf);
  /* s0 = 10 nm: l_e = 25.1 nm (gamma s0^3/(3 mu) = 4e-31 m^4): dx = 19.5 nm is 0.78 l_e */
  cr_expect_eq(warnings_of(FILM "[substrate]\nmu = 25 kPa\ns0 = 10 nm\n" TIME, &buf), 1, "%s", buf);
  cr_expect(strstr(buf, "fewer than 2 cells per l_e"), "%s", buf);
  free(buf);
  /* 1792 cells on +-20 um: dx = 22.3 nm, w(1 s)/2 = 24.3 nm: none; 1536: 26 nm, warned */
  cr_expect_eq(warnings_of(FILM SUB "[grid]\ncells = 1792\n" TIME, &buf), 0, "%s", buf);
  free(buf);
  cr_expect_eq(warnings_of(FILM SUB "[grid]\ncells = 1536\n" TIME, &buf), 1, "%s", buf);
  free(buf);
  /* rigid: no elastic range, the width only */
  cr_expect_eq(warnings_of(FILM "[substrate]\ntype = rigid\n[grid]\ncells = 16\n" TIME, &buf), 1,
               "%s", buf);
  cr_expect(strstr(buf, "levelling widths") && !strstr(buf, "elastic"), "%s", buf);
  free(buf);
}

/* An atol of the order of h2 leaves Delta uncontrolled: warned. */
Test(deck, warnings_loose_atol)
{
  char *buf = NULL;
  cr_expect_eq(warnings_of(FILM SUB TIME "[solver]\natol = 1 m\n", &buf), 1, "%s", buf);
  cr_expect(strstr(buf, "[solver] atol = 1 m is 8.33e+06 h2"), "%s", buf);
  free(buf);
  cr_expect_eq(warnings_of(FILM SUB TIME "[solver]\natol = 0.1 nm\n", &buf), 0, "%s", buf);
  free(buf);
  cr_expect_eq(warnings_of(FILM SUB TIME "[solver]\natol = 0.13 nm\n", &buf), 1, "%s", buf);
  free(buf);
}

/* ------------------------------------------------------------ error paths */

/* Values each in range whose combination the solvers cannot represent or
 * the model does not cover: refused with the keys and the numbers. */
Test(deck, error_physical_bounds)
{
  /* h0^3 overflows: 1e300 m */
  EXPECT_ERROR("[film]\nh1 = 1e300 m\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n" SUB TIME, 5,
               "[film] h1, h2, gamma, eta", "h0^3 = inf m^3");
  /* gamma h0^3/eta overflows though h0^3 does not */
  EXPECT_ERROR("[film]\nh1 = 1e100 m\nh2 = 120 nm\ngamma = 30 mN/m\neta = 1e-300 Pa s\n" SUB TIME,
               5, "[film] h1, h2, gamma, eta", "gamma h0^3/eta = inf");
  /* h0^3 underflows: 1e-110 m */
  EXPECT_ERROR("[film]\nh1 = 1e-110 m\nh2 = 1e-110 m\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n" SUB TIME,
               5, "[film] h1, h2, gamma, eta", "normal size");
  /* a film 30 um thick on a 40 um domain is no lubrication film */
  EXPECT_ERROR("[film]\nh1 = 20 um\nh2 = 20 um\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n" SUB TIME, 3,
               "[film] h1, h2", "h1 + h2 = 4e-05 m on xmax - xmin = 4e-05 m");
  EXPECT_ERROR(FILM SUB "[grid]\nxmin = -50 nm\nxmax = 50 nm\n" TIME, 12, "[film] h1, h2",
               "liquid = stokes");
  /* ... but the Stokes model takes it (linear solution only) */
  sl_params p = {0};
  load_ok("[film]\nh1 = 20 um\nh2 = 20 um\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n" SUB
          "[model]\nliquid = stokes\n" TIME,
          &p);
  /* s0^3 overflows */
  EXPECT_ERROR(FILM "[substrate]\nmu = 25 kPa\ns0 = 1e200 m\n" TIME, 8, "[substrate] mu, s0",
               "l_e = inf m");
  /* 1e300 s: tau_L = 1.18e9 s on +-20 um; 1e15 s is 8.5e5 tau_L, accepted */
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 1 s, 1e300 s\n", 11, "[time] outputs",
               "tau_L ~ 3 eta (L/pi)^4/(gamma h0^3) = 1.18e+09 s");
  EXPECT_ERROR(FILM SUB "[time]\nfirst = 1 s\nlast = 1e16 s\ncount = 3\n", 12, "[time] last",
               "= 8.48e+06 tau_L");
  load_ok(FILM SUB "[time]\noutputs = 1 s, 1e15 s\n", &p);
}

Test(deck, error_missing_unit)
{
  EXPECT_ERROR("[film]\nh1 = 120\n", 2, "[film] h1", "no unit");
  EXPECT_ERROR(FILM SUB TIME "[solver]\natol = 1e-15\n", 13, "atol", "no unit");
}

Test(deck, error_wrong_dimension)
{
  EXPECT_ERROR("[film]\nh1 = 120 s\n", 2, "[film] h1", "120 s");
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 1 s, 10 m\n", 11, "outputs", "10 m");
  EXPECT_ERROR(FILM "[substrate]\nmu = 25 mN/m\ns0 = 2 um\n" TIME, 7, "mu", "25 mN/m");
  EXPECT_ERROR(FILM SUB TIME "[solver]\nrtol = 1e-6 m\n", 13, "rtol", "unit");
  EXPECT_ERROR(FILM "[substrate]\nmu = 25 kPa\ns0 = 2 um\n[grid]\ncells = 100 m\n" TIME, 10,
               "cells", "100 m");
}

Test(deck, error_unknown_unit)
{
  EXPECT_ERROR("[film]\nh1 = 120 nmx\n", 2, "h1", "unknown unit 'nmx'");
}

/* UDUNITS-2 converts these to metres, but not by a scale: 120 nm @ 5 would
 * be 125 nm, nm since 2000 2.12 um, nm from 100 220 nm, log(re 1 nm) 1e111 m. */
Test(deck, error_unit_not_a_scale)
{
  EXPECT_ERROR("[film]\nh1 = 120 nm @ 5\n", 2, "[film] h1", "offset unit");
  EXPECT_ERROR("[film]\nh1 = 120 nm since 2000\n", 2, "[film] h1", "offset unit");
  EXPECT_ERROR("[film]\nh1 = 120 nm\nh2 = 120 nm from 100\n", 3, "[film] h2", "offset unit");
  EXPECT_ERROR("[film]\nh1 = 120 log(re 1 nm)\n", 2, "[film] h1", "logarithmic unit");
  EXPECT_ERROR("[film]\nh1 = 120 lg(re 1 nm)\n", 2, "multiple of m", "logarithmic");
  EXPECT_ERROR("[film]\nh1 = 120 -1 nm\n", 2, "[film] h1", "negative scale");
  EXPECT_ERROR(FILM "[substrate]\nmu = 25 kPa @ 3\ns0 = 2 um\n" TIME, 7, "[substrate] mu",
               "offset unit");
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 1 s, 10 s @ 3\n", 11, "[time] outputs",
               "timestamp unit");
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 1 s, 10 ln(re 1 s)\n", 11, "[time] outputs",
               "logarithmic unit");
  /* a zero offset is a scale: accepted, and exactly 120 nm */
  sl_params p = {0};
  load_ok("[film]\nh1 = 120 nm @ 0\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n" SUB TIME, &p);
  cr_expect_eq(p.h1, 1.2e-7);
}

Test(deck, error_nonpositive_thickness)
{
  EXPECT_ERROR("[film]\nh1 = -120 nm\n", 2, "[film] h1", "> 0");
  EXPECT_ERROR("[film]\nh1 = 120 nm\nh2 = 0 um\n", 3, "[film] h2", "> 0");
  EXPECT_ERROR(FILM "[substrate]\nmu = 25 kPa\ns0 = -1 um\n" TIME, 8, "s0", "> 0");
}

Test(deck, error_non_numeric)
{
  EXPECT_ERROR("[film]\nh1 = thick\n", 2, "[film] h1", "'thick'");
  EXPECT_ERROR("[film]\nh1 = nan nm\n", 2, "h1", "finite");
  EXPECT_ERROR("[film]\nh1 = inf nm\n", 2, "h1", "finite");
  EXPECT_ERROR("[film]\nh1 =\n", 2, "h1", "''");
  EXPECT_ERROR(FILM SUB "[grid]\ncells = 20.5\n" TIME, 11, "cells", "integer");
  EXPECT_ERROR(FILM SUB "[grid]\ncells = many\n" TIME, 11, "cells", "integer");
}

Test(deck, error_unknown_section)
{
  EXPECT_ERROR(FILM "[films]\n" SUB TIME, 6, "[films]", "unknown section");
}

Test(deck, error_unknown_key)
{
  EXPECT_ERROR(FILM "h3 = 1 nm\n" SUB TIME, 6, "[film] h3", "unknown key");
  EXPECT_ERROR(FILM "[substrate]\nmu = 25 kPa\nnu = 0.5\n", 8, "nu", "unknown");
}

Test(deck, error_key_outside_section)
{
  EXPECT_ERROR("h1 = 120 nm\n" FILM SUB TIME, 1, "h1", "section");
}

Test(deck, error_duplicated_key)
{
  EXPECT_ERROR(FILM "h1 = 100 nm\n" SUB TIME, 6, "[film] h1", "line 2");
  /* even in a second [film] block */
  EXPECT_ERROR(FILM SUB "[film]\ngamma = 1 N/m\n" TIME, 11, "gamma", "line 4");
}

Test(deck, error_mu_and_E)
{
  EXPECT_ERROR(FILM "[substrate]\nE = 75 kPa\ns0 = 2 um\nmu = 25 kPa\n" TIME, 9, "mu", "E");
}

Test(deck, error_elastic_key_with_rigid)
{
  /* mu before type: checked after parsing */
  EXPECT_ERROR(FILM "[substrate]\nmu = 25 kPa\ntype = rigid\n" TIME, 7, "[substrate] mu", "rigid");
  EXPECT_ERROR(FILM "[substrate]\ntype = rigid\ns0 = 2 um\n" TIME, 8, "[substrate] s0", "rigid");
  EXPECT_ERROR(FILM "[substrate]\ntype = rigid\nE = 2 kPa\n" TIME, 8, "[substrate] E", "rigid");
}

Test(deck, error_elastic_keys_missing)
{
  EXPECT_ERROR(FILM "[substrate]\ns0 = 2 um\n" TIME, 0, "mu", "E");
  EXPECT_ERROR(FILM "[substrate]\nmu = 2 kPa\n" TIME, 0, "s0", NULL);
}

Test(deck, error_bad_choice)
{
  EXPECT_ERROR(FILM "[substrate]\ntype = soft\n" TIME, 7, "type", "elastic|rigid");
  EXPECT_ERROR(FILM SUB "[model]\ndrag = Nonlinear\n" TIME, 11, "drag", "off");
}

Test(deck, error_cells_out_of_range)
{
  EXPECT_ERROR(FILM SUB "[grid]\ncells = 15\n" TIME, 11, "[grid] cells", "'15'");
  EXPECT_ERROR(FILM SUB "[grid]\ncells = 1048577\n" TIME, 11, "cells", "1048576");
}

Test(deck, error_xmin_not_below_xmax)
{
  EXPECT_ERROR(FILM SUB "[grid]\nxmin = 5 um\nxmax = 5 um\n" TIME, 12, "xmin", "xmax");
  EXPECT_ERROR(FILM SUB "[grid]\nxmin = -30 um\nxmax = -35 um\n" TIME, 12, "xmin < xmax", NULL);
}

/* The rule "the domain contains x = 0" became "x_step inside the domain" for
 * the step-like shapes: the default x_step = 0 outside [xmin, xmax] fails on
 * the later of the lines involved, a step moved inside passes. */
Test(deck, error_step_outside_domain)
{
  EXPECT_ERROR(FILM SUB "[grid]\nxmin = 1 um\n" TIME, 11, "[initial] x_step", "'1 um'");
  EXPECT_ERROR(FILM SUB "[grid]\nxmax = -1 um\nxmin = -30 um\n" TIME, 12, "x_step",
               "xmin < x_step < xmax");
  EXPECT_ERROR(FILM SUB "[grid]\nxmax = 0 um\n" TIME, 11, "x_step", "'0 um'");
  EXPECT_ERROR(FILM SUB "[initial]\nx_step = 20 um\n" TIME, 11, "x_step", "'20 um'");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = smooth_step\nwidth = 1 um\nx_step = -21 um\n"
                        "[grid]\nxmin = -20 um\n" TIME,
               15, "x_step", "'-21 um'");
  sl_params p = {0};
  load_ok(FILM SUB "[initial]\nx_step = 3.25 um\n[grid]\nxmin = 1 um\nxmax = 7 um\n" TIME, &p);
  rel_eq(p.x_step, 3.25e-6, 1e-15, "x_step");
  cr_expect_eq(p.initial, SL_INITIAL_STEP);
}

/* [initial]: each shape's keys, the defaults, and the keys that do not go
 * with a shape; section-aware names ([initial] shape never reads as another
 * section's key, and a [substrate] key named like an [initial] one is unknown). */
Test(deck, initial_shapes_and_keys)
{
  sl_params p = {0};
  load_ok(FILM SUB TIME, &p);
  cr_expect_eq(p.initial, SL_INITIAL_STEP);
  cr_expect_eq(p.x_step, 0.0);
  cr_expect(isnan(p.width) && !p.initial_file[0] && !p.from_dir[0] && isnan(p.from_time));
  load_ok(FILM SUB "[initial]\nshape = smooth_step\nwidth = 52.5 nm\nx_step = -1.5 um\n" TIME, &p);
  cr_expect_eq(p.initial, SL_INITIAL_SMOOTH_STEP);
  rel_eq(p.width, 52.5e-9, 1e-15, "width");
  rel_eq(p.x_step, -1.5e-6, 1e-15, "x_step");
  load_ok(FILM SUB "[initial]\nshape = profile\nfile = scans/a b.csv\n" TIME, &p);
  cr_expect_eq(p.initial, SL_INITIAL_PROFILE);
  /* relative to the deck's directory (/tmp), made absolute */
  cr_expect_str_eq(p.initial_file, "/tmp/scans/a b.csv");
  load_ok(FILM SUB "[initial]\nshape = restart\nfrom = /data/run1\nfrom_time = 100 s\n" TIME, &p);
  cr_expect_eq(p.initial, SL_INITIAL_RESTART);
  cr_expect_str_eq(p.from_dir, "/data/run1");
  cr_expect_eq(p.from_time, 100.0);

  EXPECT_ERROR(FILM SUB "[initial]\nshape = smooth\n" TIME, 11, "[initial] shape",
               "step|smooth_step|profile|restart");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = smooth_step\n" TIME, 11, "[initial] width",
               "with shape = smooth_step, got none");
  EXPECT_ERROR(FILM SUB "[initial]\nwidth = 50 nm\n" TIME, 11, "[initial] width",
               "only with shape = smooth_step, got it with shape = step (the default)");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = smooth_step\nwidth = 0 nm\n" TIME, 12, "width", "> 0");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = smooth_step\nwidth = 5 s\n" TIME, 12, "width",
               "a length");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = profile\n" TIME, 11, "[initial] file", "none");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = profile\nfile = a.csv\nx_step = 1 um\n" TIME, 13,
               "[initial] x_step", "got it with shape = profile");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = step\nfile = a.csv\n" TIME, 12, "[initial] file",
               "only with shape = profile");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = restart\n" TIME, 11, "[initial] from", "none");
  EXPECT_ERROR(FILM SUB "[initial]\nfrom_time = 1 s\n" TIME, 11, "[initial] from_time",
               "only with shape = restart");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = restart\nfrom = r\nfrom_time = 1 um\n" TIME, 13,
               "from_time", "a time");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = restart\nfrom = r\nfrom_time = -1 s\n" TIME, 13,
               "from_time", "'-1 s'");
  EXPECT_ERROR(FILM SUB "[initial]\ntype = rigid\n" TIME, 11, "[initial] type", "unknown key");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = restart\nfrom =\n" TIME, 12, "[initial] from", "empty");
  EXPECT_ERROR(FILM "[substrate]\ntype = rigid\nshape = step\n" TIME, 8, "[substrate] shape",
               "unknown key");
}

/* The effective deck of every shape loads again to the same parameters. */
Test(deck, initial_write_round_trip)
{
  const char *decks[] = {FILM SUB
                         "[initial]\nshape = smooth_step\nwidth = 52.5 nm\nx_step = -1.5 um\n" TIME,
                         FILM SUB "[initial]\nshape = profile\nfile = x.csv\n" TIME,
                         FILM SUB "[initial]\nshape = restart\nfrom = r1\nfrom_time = 1e2 s\n" TIME,
                         FILM SUB "[initial]\nshape = restart\nfrom = r1\n" TIME};
  for (size_t i = 0; i < sizeof decks / sizeof decks[0]; i++) {
    sl_params p = {0}, q = {0};
    load_ok(decks[i], &p);
    char path[] = "/tmp/sl_deck_rt_XXXXXX";
    int fd = mkstemp(path);
    cr_assert(fd >= 0);
    FILE *f = fdopen(fd, "w");
    cr_assert_eq(sl_deck_write(f, &p), SL_OK);
    fclose(f);
    cr_assert_eq(sl_deck_load(path, &q), SL_OK, "%s", sl_error_message());
    unlink(path);
    cr_expect_eq(q.initial, p.initial);
    cr_expect(q.x_step == p.x_step);
    cr_expect(q.width == p.width || (isnan(q.width) && isnan(p.width)));
    cr_expect_str_eq(q.initial_file, p.initial_file);
    cr_expect_str_eq(q.from_dir, p.from_dir);
    cr_expect(q.from_time == p.from_time || (isnan(q.from_time) && isnan(p.from_time)));
  }
}

/* The unit factor that the profile reader uses: the deck's arithmetic and
 * refusals. */
Test(deck, unit_factor)
{
  double mul, div;
  char why[200];
  cr_assert_eq(sl_deck_unit_factor("nm", "m", &mul, &div, why, sizeof why), SL_OK, "%s", why);
  cr_expect(120.0 * mul / div == 1.2e-7, "120 nm -> %.17g", 120.0 * mul / div);
  cr_assert_eq(sl_deck_unit_factor(" um ", "m", &mul, &div, why, sizeof why), SL_OK);
  cr_expect(2.5 * mul / div == 2.5e-6);
  cr_assert_eq(sl_deck_unit_factor("angstrom", "m", &mul, &div, why, sizeof why), SL_OK);
  cr_expect(fabs(3.0 * mul / div - 3e-10) < 1e-25);
  cr_expect_eq(sl_deck_unit_factor("furlongz", "m", &mul, &div, why, sizeof why), SL_ERR_INVALID);
  cr_expect(strstr(why, "unknown unit 'furlongz'"), "%s", why);
  cr_expect_eq(sl_deck_unit_factor("s", "m", &mul, &div, why, sizeof why), SL_ERR_INVALID);
  cr_expect(strstr(why, "not convertible to m"), "%s", why);
  cr_expect_eq(sl_deck_unit_factor("nm @ 5", "m", &mul, &div, why, sizeof why), SL_ERR_INVALID);
  cr_expect(strstr(why, "offset"), "%s", why);
}

/* One quantity outside a deck (compare --scale): the rules of a deck value,
 * to the bit, and its refusals. */
Test(deck, parse_quantity)
{
  const struct {
    const char *text, *si;
    const char *section, *key; /* a deck key of that unit: the same text there */
  } good[] = {{"0.12 micrometer", "m", "film", "h1"}, {"1200 angstrom", "m", "film", "h2"},
              {"2.385 kPa", "Pa", "substrate", "mu"}, {"10 min", "s", "initial", "from_time"},
              {"2.5e6 Pa.s", "Pa s", "film", "eta"},  {"30 mN/m", "N/m", "film", "gamma"},
              {"0.0123", "", "solver", "epslin"}};
  for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
    double v = 0.0, w = 0.0;
    const char *unit;
    int integer;
    cr_assert_eq(sl_deck_parse_quantity("here", good[i].text, good[i].si, &v), SL_OK, "'%s': %s",
                 good[i].text, sl_error_message());
    cr_assert_eq(
        sl_deck_value("here", good[i].section, good[i].key, good[i].text, &w, &unit, &integer),
        SL_OK, "%s", sl_error_message());
    cr_expect(v == w, "'%s': %.17g, as a deck value %.17g", good[i].text, v, w);
  }
  double v = 0.0;
  cr_assert_eq(sl_deck_parse_quantity("here", "1200 angstrom", "m", &v), SL_OK);
  cr_expect(fabs(v - 1.2e-7) <= 1e-22, "%.17g", v);
  cr_assert_eq(sl_deck_parse_quantity("here", "0.12 micrometer", "m", &v), SL_OK);
  cr_expect(fabs(v - 1.2e-7) <= 1e-22, "%.17g", v);
  const struct {
    const char *text, *why;
  } bad[] = {{"120 s", "convertible to m"},
             {"120 nm @ 5", "offset"},
             {"120 nm since 2000", "offset"},
             {"0x10 nm", "hexadecimal"},
             {"1e-320 m", "underflows"},
             {"1e-300 fm", "normal range"},
             {"nan nm", "finite"},
             {"1e400 nm", "finite"},
             {"120", "no unit"},
             {"nm", "a number and a unit"},
             {"120 furlongz", "unknown unit"},
             {"", "a number"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    double m = 2.385;
    cr_expect_eq(sl_deck_parse_quantity("--x", bad[i].text, "m", &m), SL_ERR_DECK, "'%s' accepted",
                 bad[i].text);
    const char *msg = sl_error_message();
    char quoted[64];
    snprintf(quoted, sizeof quoted, "got '%s'", bad[i].text);
    cr_expect(!strncmp(msg, "--x: expected ", 14) && strstr(msg, quoted) && strstr(msg, bad[i].why),
              "'%s': %s", bad[i].text, msg);
    cr_expect_eq(m, 2.385, "'%s' wrote *si", bad[i].text);
  }
  cr_expect_eq(sl_deck_parse_quantity("here", "10 s @ 3", "s", &v), SL_ERR_DECK);
  cr_expect(strstr(sl_error_message(), "timestamp"), "%s", sl_error_message());
  cr_expect_eq(sl_deck_parse_quantity("here", "0.0123 m", "", &v), SL_ERR_DECK);
  cr_expect(strstr(sl_error_message(), "without a unit"), "%s", sl_error_message());
  cr_expect_eq(sl_deck_parse_quantity("here", "1 kg", "kg", &v), SL_ERR_INVALID);
  cr_expect_eq(sl_deck_parse_quantity("here", NULL, "m", &v), SL_ERR_INVALID);
}

Test(deck, error_outputs_not_increasing)
{
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 1 s, 10 min, 100 s\n", 11, "[time] outputs", "'100 s'");
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 1 s, 1 s\n", 11, "outputs", "increasing");
}

Test(deck, error_output_not_positive)
{
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 0 s, 1 s\n", 11, "outputs", "'0 s'");
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 1 s, -2 s\n", 11, "outputs", "'-2 s'");
}

Test(deck, error_output_list_syntax)
{
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 1, 10 s\n", 11, "outputs", "'1'");
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 1 s, , 10 s\n", 11, "outputs", "empty");
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 1 s 10 s\n", 11, "outputs", "1 s 10 s");
}

Test(deck, error_too_many_outputs)
{
  char *t = malloc(200000);
  strcpy(t, FILM SUB "[time]\noutputs = 1 s");
  for (int i = 2; i <= SL_MAX_OUTPUTS + 1; i++)
    sprintf(t + strlen(t), ",%s%d s", i % 10 ? " " : "\n    ", i);
  strcat(t, "\n");
  EXPECT_ERROR(t, 11, "outputs", "at most");
  free(t);
}

Test(deck, error_rtol_out_of_range)
{
  EXPECT_ERROR(FILM SUB TIME "[solver]\nrtol = 0.2\n", 13, "[solver] rtol", "0.1");
  EXPECT_ERROR(FILM SUB TIME "[solver]\nrtol = 1e-13\n", 13, "rtol", "1e-12");
  EXPECT_ERROR(FILM SUB TIME "[solver]\nepslin = 0\n", 13, "epslin", "(0, 1]");
  EXPECT_ERROR(FILM SUB TIME "[solver]\nmaxl = 101\n", 13, "maxl", NULL);
  EXPECT_ERROR(FILM SUB TIME "[solver]\nprec_band = -1\n", 13, "prec_band", NULL);
  EXPECT_ERROR(FILM SUB TIME "[solver]\nmax_steps = 0\n", 13, "max_steps", NULL);
  EXPECT_ERROR(FILM SUB TIME "[solver]\ninner_tol = 1e-2\n", 13, "inner_tol", NULL);
}

/* [solver] prec_band: an integer in [0, 64] or the word auto (SL_INT_AUTO,
 * which no number gives: -1 is out of range), auto also as one value of a
 * sweep (NaN, like rtol's), and auto survives the effective deck. */
Test(deck, prec_band_takes_an_integer_or_auto)
{
  sl_params p = {0};
  load_ok(FILM SUB TIME "[solver]\nprec_band = auto\n", &p);
  cr_expect_eq(p.prec_band, SL_INT_AUTO);
  load_ok(FILM SUB TIME "[solver]\nprec_band =  8 \n", &p);
  cr_expect_eq(p.prec_band, 8);
  EXPECT_ERROR(FILM SUB TIME "[solver]\nprec_band = wide\n", 13, "prec_band",
               "an integer or 'auto'");
  EXPECT_ERROR(FILM SUB TIME "[solver]\nprec_band = 65\n", 13, "prec_band", NULL);
  double v = 0.0;
  const char *unit;
  int integer = 0;
  cr_assert_eq(sl_deck_value("here", "solver", "prec_band", "auto", &v, &unit, &integer), SL_OK,
               "%s", sl_error_message());
  cr_expect(isnan(v) && integer, "%g %d", v, integer);
  cr_assert_eq(sl_deck_value("here", "solver", "prec_band", "12", &v, &unit, &integer), SL_OK);
  cr_expect(v == 12.0 && integer);
  round_trip(FILM SUB TIME "[solver]\nprec_band = auto\n");
  round_trip(FILM SUB TIME "[solver]\nprec_band = 0\n");
}

Test(deck, error_missing_section)
{
  EXPECT_ERROR(FILM SUB, 0, "[time]", "section");
  EXPECT_ERROR(FILM TIME, 0, "[substrate]", "section");
  EXPECT_ERROR(SUB TIME, 0, "[film]", "section");
}

Test(deck, error_missing_key)
{
  EXPECT_ERROR("[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\n" SUB TIME, 0, "[film] eta",
               "none");
  EXPECT_ERROR(FILM SUB "[time]\n", 0, "[time] outputs", "first");
  EXPECT_ERROR(FILM SUB "[time]\nfirst = 1 s\ncount = 5\n", 0, "[time] last", NULL);
}

Test(deck, error_log_form)
{
  EXPECT_ERROR(FILM SUB "[time]\nfirst = 1 h\nlast = 10 min\ncount = 5\n", 12, "first", "last");
  EXPECT_ERROR(FILM SUB "[time]\nfirst = 1 s\nlast = 1 h\ncount = 1\n", 13, "count", NULL);
  EXPECT_ERROR(FILM SUB "[time]\nfirst = 1 s\nlast = 1 h\ncount = 3 s\n", 13, "count", "integer");
}

Test(deck, error_empty_file)
{
  EXPECT_ERROR("", 0, "empty", NULL);
  EXPECT_ERROR("\n  \n# only a comment\n", 0, "empty", NULL);
}

Test(deck, error_binary_file)
{
  const char nul[] = "[film]\nh1 = 1\0 nm\n";
  expect_error(nul, sizeof nul - 1, 2, "binary", "NUL");
  const char bad[] = "[film]\n\nh1 = 120 \xC3\x28 nm\n";
  expect_error(bad, sizeof bad - 1, 3, "binary", "UTF-8");
  const char surrogate[] = "[film]\nh1 = \xED\xA0\x80\n";
  expect_error(surrogate, sizeof surrogate - 1, 2, "binary", NULL);
  unsigned char junk[512];
  for (size_t i = 0; i < sizeof junk; i++) junk[i] = (unsigned char)(i * 37 + 11);
  expect_error((const char *)junk, sizeof junk, -1, "binary", NULL);
}

Test(deck, error_over_long_line)
{
  char t[4096] = FILM SUB "[time]\noutputs = 1 s";
  for (int i = 2; i <= 40; i++) sprintf(t + strlen(t), ", %d s", i);
  strcat(t, "\n");
  EXPECT_ERROR(t, 11, "[time] outputs", "bytes");
  /* a long comment line is over-long too, but a 197-character line is fine */
  char ok[512] = FILM SUB TIME "# ";
  size_t n = strlen(ok);
  memset(ok + n, 'x', 195);
  ok[n + 195] = '\n';
  ok[n + 196] = '\0';
  sl_params p = {0};
  load_ok(ok, &p);
  ok[n + 195] = 'x';
  ok[n + 196] = '\n';
  ok[n + 197] = '\0';
  EXPECT_ERROR(ok, 12, "198 bytes", NULL);
  /* an over-long comment that contains '=' names no key (it used to give
   * "[film] # a (mu: ..." from the text before the '=') */
  char c[512] = FILM "# a comment (mu = E/3) ";
  n = strlen(c);
  memset(c + n, 'x', 200);
  strcpy(c + n + 200, "\n" SUB TIME);
  expect_error(c, strlen(c), 6, "bytes", NULL);
  cr_expect(!strstr(sl_error_message(), "] "), "'%s' names a key", sl_error_message());
}

/* strtod reads more than a deck should mean: hex floats, and numbers whose
 * SI value is subnormal (> 0, but zero to the solver). */
Test(deck, error_hex_underflow_subnormal)
{
  EXPECT_ERROR("[film]\nh1 = 0x10 nm\n", 2, "[film] h1", "hexadecimal");
  EXPECT_ERROR("[film]\nh1 = -0X1.8p3 nm\n", 2, "[film] h1", "hexadecimal");
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 1 s, 1e-400 s\n", 11, "[time] outputs", "underflows");
  EXPECT_ERROR(FILM SUB "[time]\noutputs = 1e-320 s\n", 11, "[time] outputs", "underflows");
  /* 1e-300 fm is a normal double, but 1e-315 m is not */
  EXPECT_ERROR("[film]\nh1 = 1e-300 fm\n", 2, "[film] h1", "normal range");
  /* the smallest normal SI value is still accepted (then refused by range or not) */
  sl_params p = {0};
  load_ok("[film]\nh1 = 3e-308 m\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n" SUB TIME, &p);
  rel_eq(p.h1, 3e-308, 1e-15, "h1");
}

Test(deck, error_both_time_forms)
{
  EXPECT_ERROR(FILM SUB TIME "first = 1 s\nlast = 1e5 s\ncount = 6\n", 12, "outputs", "first");
}

Test(deck, error_not_key_value)
{
  EXPECT_ERROR(FILM "h2 120 nm\n" SUB TIME, 6, "h2 120 nm", NULL);
  EXPECT_ERROR(FILM "[substrate\n" TIME, 6, "[substrate", NULL);
}

Test(deck, first_error_in_file_order)
{
  /* line 3 (bad unit) comes before line 6 (unknown key) and the missing [time] */
  EXPECT_ERROR("[film]\nh1 = 120 nm\nh2 = 120 s\ngamma = 30 mN/m\neta = 1 Pa s\n"
               "h9 = 1\n",
               3, "h2", NULL);
  /* the over-long line 2 comes before the unit error on line 3 */
  char t[1024] = "[film]\n# ";
  memset(t + strlen(t), 'y', 300);
  strcat(t, "\nh1 = 1 s\n");
  EXPECT_ERROR(t, 2, "302 bytes", NULL);
}

Test(deck, error_missing_file)
{
  sl_params p = {0};
  cr_assert_eq(sl_deck_load("/tmp/no/such/deck.deck", &p), SL_ERR_DECK);
  cr_expect(strstr(sl_error_message(), "/tmp/no/such/deck.deck"));
}

/* Every deck in the corpus is rejected, and the message names its file. */
Test(deck, bad_corpus_is_rejected)
{
  DIR *d = opendir("tests/decks/bad");
  cr_assert(d, "tests/decks/bad not found (run from the repository root)");
  struct dirent *e;
  int n = 0;
  sl_params p = {0};
  while ((e = readdir(d))) {
    size_t l = strlen(e->d_name);
    if (l < 6 || strcmp(e->d_name + l - 5, ".deck")) continue;
    char path[512];
    snprintf(path, sizeof path, "tests/decks/bad/%s", e->d_name);
    int rc = sl_deck_load(path, &p);
    cr_expect_eq(rc, SL_ERR_DECK, "%s accepted", path);
    cr_expect(strncmp(sl_error_message(), path, strlen(path)) == 0, "%s: message '%s'", path,
              sl_error_message());
    n++;
  }
  closedir(d);
  cr_expect(n >= 25, "only %d decks in tests/decks/bad", n);
}

/* sl_params is small (the output times and paths are pointers into the deck's
 * storage): any number of loads are alive at once, each with its own times
 * and paths, a copy shares them, and sl_deck_release frees one load's. */
Test(deck, loads_live_side_by_side_and_copies_share_them)
{
  cr_expect(sizeof(sl_params) < 1024, "sl_params is %zu bytes", sizeof(sl_params));
  sl_params a = {0}, b = {0};
  cr_assert_eq(sl_deck_load("inputs/paper_fig5.deck", &a), SL_OK, "%s", sl_error_message());
  size_t na = a.n_outputs;
  double first = a.t_out[0], last = a.t_out[na - 1];
  cr_assert_eq(sl_deck_load("inputs/afm_example.deck", &b), SL_OK, "%s", sl_error_message());
  cr_expect(a.t_out != b.t_out && a.deck_path != b.deck_path);
  cr_expect(a.n_outputs == na && a.t_out[0] == first && a.t_out[na - 1] == last,
            "the second load changed the first's times");
  cr_expect_str_eq(a.deck_path, "inputs/paper_fig5.deck");
  cr_expect_str_eq(b.deck_path, "inputs/afm_example.deck");
  cr_expect_str_eq(a.initial_file, "");
  cr_expect(strstr(b.initial_file, "/inputs/afm_example.csv") != NULL, "%s", b.initial_file);
  /* the deck path is a copy: the caller's buffer may go */
  char path[] = "inputs/paper_fig5.deck";
  sl_params c = {0};
  cr_assert_eq(sl_deck_load(path, &c), SL_OK);
  memset(path, 'x', sizeof path - 1);
  cr_expect_str_eq(c.deck_path, "inputs/paper_fig5.deck");
  /* a copy shares the storage; releasing resets the pointers */
  sl_params d = a;
  cr_expect(d.t_out == a.t_out && d.deck_path == a.deck_path);
  sl_deck_release(&c);
  cr_expect(c.t_out == NULL && c.n_outputs == 0 && !c.deck_path[0] && !c.initial_file[0] &&
            !c.from_dir[0]);
  cr_expect(a.t_out[0] == first && b.t_out[0] > 0, "releasing one load freed another's");
  sl_deck_release(&c); /* twice, or on a never-loaded sl_params: nothing to free */
  sl_params e;
  sl_deck_defaults(&e);
  sl_deck_release(&e);
  cr_expect(e.t_out == NULL && !e.deck_path[0]);
  sl_deck_release(&b);
  sl_deck_release(&a);
}

Test(deck, failed_load_leaves_params_alone)
{
  sl_params p = {0}, q = {0};
  cr_assert_eq(sl_deck_load("inputs/paper_fig5.deck", &p), SL_OK);
  memcpy(&q, &p, sizeof q);
  cr_assert_eq(sl_deck_load("tests/decks/bad/09-mu-and-E.deck", &p), SL_ERR_DECK);
  cr_expect(memcmp(&p, &q, sizeof p) == 0);
}

Test(deck, written_header_survives_odd_paths)
{
  sl_params a = {0}, b = {0};
  cr_assert_eq(sl_deck_load("inputs/paper_fig5.deck", &a), SL_OK);
  /* a path far longer than a deck line, with a newline in it */
  char long_path[1001];
  memset(long_path, 'p', 1000);
  long_path[500] = '\n';
  long_path[1000] = '\0';
  a.deck_path = long_path;
  char path[64];
  snprintf(path, sizeof path, "/tmp/sl_deck_rt_XXXXXX");
  int fd = mkstemp(path);
  cr_assert(fd >= 0);
  FILE *f = fdopen(fd, "w");
  cr_assert_eq(sl_deck_write(f, &a), SL_OK);
  cr_assert_eq(fclose(f), 0);
  cr_assert_eq(sl_deck_load(path, &b), SL_OK, "%s", sl_error_message());
  assert_same(&a, &b);
  unlink(path);
}

/* [grid] order: 2 or 4 only, the default 4 with the wall shear too. */
Test(deck, grid_order)
{
  sl_params p = {0};
  load_ok(FILM SUB TIME, &p);
  cr_expect_eq(p.order, 4, "default order %d", p.order);
  load_ok(FILM SUB TIME "[grid]\norder = 2\n", &p);
  cr_expect_eq(p.order, 2);
  load_ok(FILM SUB TIME "[model]\nwall_shear = linear\n", &p);
  cr_expect_eq(p.order, 4, "the wall shear keeps the default order: %d", p.order);
  load_ok(FILM SUB TIME "[model]\nwall_shear = nonlinear\n[grid]\norder = 2\n", &p);
  cr_expect_eq(p.order, 2);
  EXPECT_ERROR(FILM SUB TIME "[grid]\norder = 3\n", 13, "[grid] order", "2 or 4");
  EXPECT_ERROR(FILM SUB TIME "[grid]\norder = 6\n", 13, "[grid] order", NULL);
  load_ok(FILM SUB TIME "[model]\nwall_shear = nonlinear\n[grid]\norder = 4\n", &p);
  cr_expect_eq(p.order, 4);
  /* the initial layer: order 4 from a step only */
  load_ok(FILM SUB TIME "[grid]\norder = 4\ninitial_layer = 4\n", &p);
  cr_expect_eq(p.layer_refine, 4);
  EXPECT_ERROR(FILM SUB TIME "[grid]\norder = 2\ninitial_layer = 4\n", 14, "initial_layer",
               "order = 4");
  EXPECT_ERROR(FILM SUB TIME "[initial]\nshape = smooth_step\nwidth = 1 um\n"
                             "[grid]\norder = 4\ninitial_layer = 2\n",
               17, "initial_layer", "shape = step");
  EXPECT_ERROR(FILM SUB TIME "[grid]\norder = 4\ninitial_layer = 0\n", 14, "initial_layer", NULL);
}

/* ------------------------------------------------ issue 21: paths, controls */

/* Write p with sl_deck_write and load it again into q; returns the text. */
static char *write_and_load(const sl_params *p, sl_params *q)
{
  char path[] = "/tmp/sl_deck_rt_XXXXXX";
  int fd = mkstemp(path);
  cr_assert(fd >= 0);
  FILE *f = fdopen(fd, "w+");
  cr_assert_eq(sl_deck_write(f, p), SL_OK);
  long n = ftell(f);
  rewind(f);
  char *text = calloc(1, (size_t)n + 1);
  cr_assert(text && fread(text, 1, (size_t)n, f) == (size_t)n);
  cr_assert_eq(fclose(f), 0);
  int rc = sl_deck_load(path, q);
  cr_expect_eq(rc, SL_OK, "deck.ini of path '%s' does not load: %s\n%s", p->initial_file,
               sl_error_message(), text);
  unlink(path);
  return text;
}

/* deck.ini reproduces every path value, whatever it holds: '#' (a comment
 * to the deck), ';' after a blank (inih's inline comment), quotes, blanks at
 * the ends, a newline followed by deck lines (which must not become keys),
 * a tab, a backslash, bytes that are not UTF-8, and a path far longer than a
 * deck line. */
Test(deck, path_values_round_trip_through_deck_ini)
{
  sl_params p = {0}, q = {0};
  load_ok(FILM SUB "[initial]\nshape = profile\nfile = x.csv\n" TIME "[grid]\ncells = 256\n", &p);
  static char odd[10][4000];
  const char *tails[] = {"proj#1/scan.csv",
                         "a ;b/scan.csv",
                         "it's \"q\"/scan.csv",
                         "  two  blanks  ",
                         "x.csv\n[grid]\ncells = 300",
                         "tab\there\\back\\x41",
                         "\xff\xfe not utf8 \xc3(",
                         "\"starts with a quote"};
  size_t n = sizeof tails / sizeof tails[0];
  for (size_t i = 0; i < n; i++) snprintf(odd[i], sizeof odd[i], "/tmp/d/%s", tails[i]);
  /* long: 2100 bytes of '#', '=', ':', brackets and two-byte characters */
  strcpy(odd[n], "/tmp/");
  for (int i = 0; i < 600; i++) strcat(odd[n], i % 2 ? "\xc3\xa9#" : "=:[]");
  n++;
  for (size_t i = 0; i < n; i++) {
    cr_assert(strlen(odd[i]) < SL_PATH_CAP);
    p.initial_file = odd[i];
    char *text = write_and_load(&p, &q);
    cr_expect_str_eq(q.initial_file, p.initial_file, "path %zu:\n%s", i, text);
    cr_expect_eq(q.cells, 256, "path %zu: cells %ld", i, q.cells);
    for (const char *l = text; l; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : NULL) {
      size_t len = strchr(l, '\n') ? (size_t)(strchr(l, '\n') - l) : strlen(l);
      cr_expect(len <= 197, "path %zu: a line of %zu bytes", i, len);
    }
    free(text);
  }
  /* the restart's directory, the other path key */
  load_ok(FILM SUB "[initial]\nshape = restart\nfrom = r1\n" TIME, &p);
  p.from_dir = "/tmp/proj#1; x/run 'a'";
  free(write_and_load(&p, &q));
  cr_expect_str_eq(q.from_dir, p.from_dir);
}

/* The quoted form of a path value as a person writes it, and its errors. */
Test(deck, quoted_path_values)
{
  sl_params p = {0};
  load_ok(FILM SUB "[initial]\nshape = profile\nfile = \"/tmp/proj\\x231/a\\\\b\\\"c.csv\"\n" TIME,
          &p);
  cr_expect_str_eq(p.initial_file, "/tmp/proj#1/a\\b\"c.csv");
  load_ok(FILM SUB
          "[initial]\nshape = profile\nfile = \"/tmp/long \"\n   \"part\\x3Btwo\"  \n" TIME,
          &p);
  cr_expect_str_eq(p.initial_file, "/tmp/long part;two");
  /* a plain path keeps its backslashes: only a leading quote starts the quoted form */
  load_ok(FILM SUB "[initial]\nshape = profile\nfile = /tmp/a\\x23b\n" TIME, &p);
  cr_expect_str_eq(p.initial_file, "/tmp/a\\x23b");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = profile\nfile = \"/tmp/a\\q\"\n" TIME, 12,
               "[initial] file: expected a path, plain or in double quotes", "an escape other");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = profile\nfile = \"/tmp/a\n" TIME, 12,
               "[initial] file:", "no closing quote");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = profile\nfile = \"/tmp/a\" b\n" TIME, 12,
               "[initial] file:", "text after a closing quote");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = profile\nfile = \"/tmp/\\x00\"\n" TIME, 12,
               "[initial] file:", "\\x00");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = profile\nfile = \"\"\n" TIME, 12, "[initial] file",
               "empty");
}

/* A control character in a value (here ESC and a CR inside a line) is
 * refused at its line, naming the key. */
Test(deck, control_characters_in_values)
{
  EXPECT_ERROR("[film]\nh1 = 120\x1b[31m nm\n", 2, "[film] h1: expected a value without control",
               "0x1B");
  EXPECT_ERROR(FILM SUB "[initial]\nshape = profile\nfile = a\rb.csv\n" TIME, 12,
               "[initial] file: expected a value without control", "0x0D");
  /* a tab is a blank */
  sl_params p = {0};
  load_ok("[film]\nh1 =\t120\tnm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n" SUB TIME, &p);
  cr_expect_eq(p.h1, 1.2e-7);
}

/* A unit standing alone (a CSV column's) is one plain unit name: UDUNITS-2
 * converts '10 nm', 'nm/rad' and 'nm sr' to m, but they are not the length
 * the column names. */
Test(deck, unit_factor_plain_names_only)
{
  double mul, div;
  char why[200];
  const char *bad[] = {"10 nm", "nm/rad", "nm sr", "nm.rad", "nm^1", "1e-9 m", "nm\xc2\xb7rad"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    cr_expect_eq(sl_deck_unit_factor(bad[i], "m", &mul, &div, why, sizeof why), SL_ERR_INVALID,
                 "'%s' accepted", bad[i]);
    cr_expect(strstr(why, "not one plain unit name"), "%s: %s", bad[i], why);
  }
  const char *good[] = {"nm", "\xc2\xb5m", "\xce\xbcm", "\xc3\x85", "angstrom", "micrometer"};
  for (size_t i = 0; i < sizeof good / sizeof good[0]; i++)
    cr_expect_eq(sl_deck_unit_factor(good[i], "m", &mul, &div, why, sizeof why), SL_OK, "'%s': %s",
                 good[i], why);
}

/* The deck's number grammar, public for the CSVs. */
Test(deck, number_grammar)
{
  double x = 0;
  const char *end, *why;
  cr_expect_eq(sl_deck_number(" 2.385e-3 nm", &x, &end, &why), 0);
  cr_expect_eq(x, 2.385e-3);
  cr_expect_str_eq(end, " nm");
  const struct {
    const char *text, *why;
  } bad[] = {{"0x1p7", "hexadecimal"}, {"-0X10", "hexadecimal"}, {"1e-400", "underflows"},
             {"nan", "not finite"},    {"inf", "not finite"},    {"1e400", "not finite"},
             {"abc", "not a number"},  {"", "not a number"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    cr_expect_eq(sl_deck_number(bad[i].text, &x, &end, &why), -1, "'%s'", bad[i].text);
    cr_expect(strstr(why, bad[i].why), "'%s': %s", bad[i].text, why);
  }
}
