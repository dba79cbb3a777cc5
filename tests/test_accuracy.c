/*
 * test_accuracy.c - [solver] rtol = auto, [solver] accuracy and the error
 * estimate (sl_accuracy.h):
 *   - deck errors: bad accuracy values, accuracy with cells, with a numeric
 *     rtol, with a restart; rtol = auto accepted, a misspelt word refused;
 *     --set solver.accuracy drops the deck's cells and rtol (a note);
 *   - the auto rule: an explicit rtol kept exactly, auto falling as the
 *     grid error law's order, its limits, the effective value in `check` and
 *     a deck.ini that reloads to the same rtol, and the measured
 *     facts (the default deck's grid error 4.8e-4 h2 at 2048 cells: the rule
 *     is at most 3x it; above 1e5 cells 1e-6 is too loose);
 *   - an accuracy run (in-process) on a short domain: the cells and rtol
 *     chosen, the estimate at every output time, and the estimate within a
 *     factor of 3 of the true error against a run on 8x the cells at rtol
 *     1e-10 (the fast version of tests/verify/accuracy.sh);
 *   - the CLI: the log line, summary.json's accuracy and error_estimate,
 *     run --estimate.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cJSON.h>

#include "sl_accuracy.h"
#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_grid_error.h"
#include "sl_stencil.h"
#include "support.h"

#define FILM "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
#define SUB "[substrate]\nmu = 25 kPa\ns0 = 2 um\n"
/* the paper's physics on a short domain (hard/short_domain's), few outputs */
#define SHORT FILM SUB "[grid]\nxmin = -5 um\nxmax = 5 um\n[time]\noutputs = 1 s, 100 s, 1e4 s\n"

static char *deck_file(const char *text)
{
  static char path[64];
  snprintf(path, sizeof path, "/tmp/sl_test_acc_XXXXXX");
  int fd = mkstemp(path);
  cr_assert(fd >= 0);
  FILE *f = fdopen(fd, "w");
  fputs(text, f);
  fclose(f);
  return path;
}

static int load(const char *text, sl_params *p, const char *const *sets, int nsets, char *note)
{
  char *path = deck_file(text);
  int rc = sl_deck_load_set(path, sets, nsets, p, note, note ? 1024 : 0);
  unlink(path);
  return rc;
}

#define EXPECT_DECK_ERROR(text, what1, what2)                                                      \
  do {                                                                                             \
    sl_params p_ = {0};                                                                            \
    int rc_ = load(text, &p_, NULL, 0, NULL);                                                      \
    cr_expect_eq(rc_, SL_ERR_DECK, "accepted: %s", text);                                          \
    cr_expect(strstr(sl_error_message(), what1) && strstr(sl_error_message(), what2),              \
              "message '%s' lacks '%s' or '%s'", sl_error_message(), what1, what2);                \
  } while (0)

Test(accuracy, deck_errors)
{
  EXPECT_DECK_ERROR(SHORT "[solver]\naccuracy = 0\n", "[solver] accuracy", "1e-09");
  EXPECT_DECK_ERROR(SHORT "[solver]\naccuracy = -1e-5\n", "[solver] accuracy", "1e-09");
  EXPECT_DECK_ERROR(SHORT "[solver]\naccuracy = 0.5\n", "[solver] accuracy", "0.1");
  EXPECT_DECK_ERROR(SHORT "[solver]\naccuracy = 1e-5 nm\n", "[solver] accuracy", "dimensionless");
  EXPECT_DECK_ERROR(SHORT "[solver]\naccuracy = high\n", "[solver] accuracy", "high");
  EXPECT_DECK_ERROR(SHORT "[solver]\naccuracy = auto\n", "[solver] accuracy", "auto");
  /* the deck states the resolution twice: the later line is named */
  EXPECT_DECK_ERROR(FILM SUB
                    "[grid]\ncells = 512\n[time]\noutputs = 1 s\n[solver]\naccuracy = 1e-4\n",
                    ":14: [solver] accuracy and [grid] cells", "got both");
  EXPECT_DECK_ERROR(SHORT "[solver]\nrtol = 1e-6\naccuracy = 1e-4\n", "[solver] accuracy and rtol",
                    "rtol = auto");
  EXPECT_DECK_ERROR(SHORT
                    "[initial]\nshape = restart\nfrom = somewhere\n[solver]\naccuracy = 1e-4\n",
                    "[solver] accuracy", "restart");
  EXPECT_DECK_ERROR(SHORT "[solver]\nrtol = Auto\n", "[solver] rtol", "'auto'");
  EXPECT_DECK_ERROR(SHORT "[solver]\nrtol = 0.5\n", "[solver] rtol", "0.1");
  sl_params p = {0};
  cr_expect_eq(load(SHORT "[solver]\nrtol = auto\naccuracy = 1e-4\n", &p, NULL, 0, NULL), SL_OK,
               "%s", sl_error_message());
  cr_expect_eq(p.accuracy, 1e-4);
  cr_expect(p.rtol_auto && !p.planned);
}

Test(accuracy, set_accuracy_drops_cells_and_rtol)
{
  sl_params p = {0};
  char note[1024];
  const char *sets[] = {"solver.accuracy=1e-4"};
  int rc = load(FILM SUB "[grid]\ncells = 512\n[time]\noutputs = 1 s\n[solver]\nrtol = 1e-7\n", &p,
                sets, 1, note);
  cr_assert_eq(rc, SL_OK, "%s", sl_error_message());
  cr_expect_eq(p.accuracy, 1e-4);
  cr_expect(p.rtol_auto, "the deck's rtol was kept");
  cr_expect(strstr(note, "[grid] cells (line 10)") && strstr(note, "[solver] rtol (line 14)"),
            "note: %s", note);
  /* and the reverse: a set cells drops the deck's accuracy */
  const char *sets2[] = {"grid.cells=1024"};
  rc = load(SHORT "[solver]\naccuracy = 1e-4\n", &p, sets2, 1, note);
  cr_assert_eq(rc, SL_OK, "%s", sl_error_message());
  cr_expect(isnan(p.accuracy) && p.cells == 1024);
  cr_expect(strstr(note, "[solver] accuracy"), "note: %s", note);
}

Test(accuracy, explicit_rtol_is_kept_exactly)
{
  sl_params p = {0};
  cr_assert_eq(load(SHORT "[solver]\nrtol = 3.7e-7\n", &p, NULL, 0, NULL), SL_OK);
  cr_expect_eq(p.rtol, 3.7e-7);
  cr_expect(!p.rtol_auto);
}

Test(accuracy, auto_rule_values)
{
  sl_params p = {0};
  /* the default deck's physics (inputs/paper_fig5.deck without its rtol), order 2 */
  const char *fig5 = FILM SUB "[grid]\norder = 2\n"
                              "[time]\noutputs = 1 s, 10 s, 100 s, 1000 s, 1e4 s, 1e5 s\n";
  cr_assert_eq(load(fig5, &p, NULL, 0, NULL), SL_OK, "%s", sl_error_message());
  cr_expect(p.rtol_auto && p.cells == 2048);
  /* the measurement: grid error 4.8e-4 h2 at 2048 cells, and rtol ~
   * 3x that balances it; the rule (the smallest constant of the bench decks)
   * is at most that and not far below */
  cr_expect(p.rtol <= 3.0 * 4.8e-4 && p.rtol >= 0.1 * 4.8e-4, "rtol %g", p.rtol);
  double q;
  double e = sl_grid_error(&p, &q);
  cr_expect(fabs(p.rtol - 3.0 * e) <= 1e-15 * p.rtol, "rtol %g, 3 E %g", p.rtol, 3.0 * e);
  /* it falls as the law's order: 2048 -> 8192 cells */
  sl_params p4 = {0};
  const char *s4[] = {"grid.cells=8192"};
  cr_assert_eq(load(fig5, &p4, s4, 1, NULL), SL_OK);
  cr_expect(fabs(p.rtol / p4.rtol - pow(4.0, q)) < 1e-9 * pow(4.0, q), "ratio %g, 4^q %g",
            p.rtol / p4.rtol, pow(4.0, q));
  cr_expect(q >= 2.0, "order %g", q);
  /* above ~1e5 cells 1e-6 is too loose (the issue) */
  const char *s5[] = {"grid.cells=131072"};
  cr_assert_eq(load(fig5, &p4, s5, 1, NULL), SL_OK);
  cr_expect(p4.rtol < 1e-6, "rtol %g at 131072 cells", p4.rtol);
  /* a first output the grid does not resolve: held at 1e-3 */
  const char *s6[] = {"grid.cells=16"};
  cr_assert_eq(load(fig5, &p4, s6, 1, NULL), SL_OK);
  cr_expect_eq(p4.rtol, 1e-3);
  /* recomputed for other cells: sl_grid_error_auto_rtol is the same rule */
  p4 = p;
  p4.cells = 8192;
  const char *s7[] = {"grid.cells=8192"};
  sl_params p8 = {0};
  cr_assert_eq(load(fig5, &p8, s7, 1, NULL), SL_OK);
  cr_expect_eq(sl_grid_error_auto_rtol(&p4), p8.rtol);
  /* order 4: its own law; the lead's measurement on the default deck, 1.4e-5
   * h2 at 2048 cells (commit "Default [grid] order = 4") */
  const char *s9[] = {"grid.order=4"};
  cr_assert_eq(load(fig5, &p8, s9, 1, NULL), SL_OK);
  cr_expect(p8.rtol <= 3.0 * 1.4e-5 && p8.rtol >= 0.1 * 1.4e-5, "order 4: rtol %g", p8.rtol);
  cr_expect(p8.rtol < p.rtol, "order 4's rtol %g not below order 2's %g", p8.rtol, p.rtol);
}

/* The deck's rtol = auto is the grid error module's rule (sl_grid_error.h),
 * which is its law E = C (dx/w1)^q times the factor, held in its limits: on
 * the shipped decks of both orders and where the limits hold it. */
Test(accuracy, auto_rtol_is_the_grid_error_module)
{
  const char *decks[] = {"inputs/paper_fig5.deck", "inputs/hard/very_soft.deck",
                         "inputs/hard/short_domain.deck", "inputs/hard/first_output_tiny.deck",
                         "inputs/hard/fine_grid.deck"};
  const char *sets[][2] = {{"grid.order=2", "solver.rtol=auto"},
                           {"grid.order=4", "solver.rtol=auto"}};
  int clamped = 0;
  for (size_t d = 0; d < sizeof decks / sizeof decks[0]; d++)
    for (int o = 0; o < 2; o++) {
      sl_params p;
      cr_assert_eq(sl_deck_load_set(decks[d], sets[o], 2, &p, NULL, 0), SL_OK, "%s: %s", decks[d],
                   sl_error_message());
      cr_expect(p.rtol_auto, "%s", decks[d]);
      cr_expect_eq(p.rtol, sl_grid_error_auto_rtol(&p), "%s order %d: rtol %.17g, module %.17g",
                   decks[d], p.order, p.rtol, sl_grid_error_auto_rtol(&p));
      const sl_grid_error_law *law = sl_grid_error_law_of(p.order);
      cr_expect_eq(law->order, p.order);
      double q, e = sl_grid_error(&p, &q);
      double dx = (p.xmax - p.xmin) / (double)p.cells,
             w1 = sl_params_levelling_width(&p, p.t_out[0]);
      cr_expect_eq(q, law->q);
      cr_expect(fabs(e - law->C * pow(dx / w1, law->q)) <= 1e-14 * e, "%s: E %g", decks[d], e);
      double want = fmin(SL_RTOL_AUTO_MAX, fmax(SL_RTOL_AUTO_MIN, SL_RTOL_AUTO_FACTOR * e));
      cr_expect(fabs(p.rtol - want) <= 1e-14 * want, "%s: rtol %g, rule %g", decks[d], p.rtol,
                want);
      clamped += p.rtol == SL_RTOL_AUTO_MAX || p.rtol == SL_RTOL_AUTO_MIN;
    }
  cr_expect(clamped >= 1, "no deck reached a limit of the rule"); /* first_output_tiny: 1e-3 */
  /* and the planner's law: order 4's error below order 2's on the same grid */
  cr_expect(sl_grid_error_law_of(4)->C < sl_grid_error_law_of(2)->C);
  cr_expect_eq(sl_grid_error_law_of(3), sl_grid_error_law_of(2));
}

/* The film's derived scales (sl_params.h), against the numbers of the default
 * physics: h0 = 180 nm, gamma h0^3/eta = 0.03 (1.8e-7)^3/2.5e6 m^4/s, and the
 * levelling width 48.5 nm at 1 s (docs/accuracy.md). */
Test(accuracy, derived_scales_of_the_film)
{
  sl_params p;
  sl_deck_defaults(&p);
  p.h1 = p.h2 = 120e-9;
  p.gamma = 30e-3;
  p.eta = 2.5e6;
  double rate = 0.03 * 1.8e-7 * 1.8e-7 * 1.8e-7 / 2.5e6;
  cr_expect(fabs(sl_params_capillary_rate(&p) - rate) <= 1e-14 * rate, "rate %.17g",
            sl_params_capillary_rate(&p));
  double t = 2.385e3;
  cr_expect(fabs(sl_params_levelling_T(&p, t) - rate * t) <= 1e-14 * rate * t);
  cr_expect(fabs(sl_params_levelling_width(&p, 1.0) - 48.5e-9) <= 0.05e-9, "w(1 s) = %g m",
            sl_params_levelling_width(&p, 1.0));
  /* w ~ t^(1/4): 16x the time, twice the width */
  cr_expect(fabs(sl_params_levelling_width(&p, 16.0 * t) / sl_params_levelling_width(&p, t) -
                 2.0) <= 1e-14);
}

Test(accuracy, auto_rtol_in_check_and_deck_ini)
{
  sl_params p = {0}, q = {0};
  cr_assert_eq(load(SHORT, &p, NULL, 0, NULL), SL_OK);
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  cr_assert(f);
  sl_deck_print_check(f, &p);
  fclose(f);
  char want[64];
  snprintf(want, sizeof want, "rtol      = auto  # %.3g for 2048 cells", p.rtol);
  cr_expect(strstr(buf, want), "check lacks '%s':\n%s", want, buf);
  free(buf);
  /* deck.ini: auto again, the same value on reload */
  char path[] = "/tmp/sl_test_acc_ini_XXXXXX";
  int fd = mkstemp(path);
  f = fdopen(fd, "w");
  cr_assert_eq(sl_deck_write(f, &p), SL_OK);
  fclose(f);
  cr_assert_eq(sl_deck_load(path, &q), SL_OK, "%s", sl_error_message());
  unlink(path);
  cr_expect(q.rtol_auto);
  cr_expect_eq(q.rtol, p.rtol);
}

/* max over the coarse cells of |h - R^r href| / h2 at output k (href has r n cells) */
static double true_error(const double *h, long n, const double *href, long r, size_t k, double h2)
{
  double m = 0.0;
  const double *a = h + k * (size_t)n, *b = href + k * (size_t)(n * r);
  for (long i = 0; i < n; i++) {
    double s = 0.0;
    for (long j = 0; j < r; j++) s += b[i * r + j];
    m = fmax(m, fabs(a[i] - s / (double)r));
  }
  return m / h2;
}

/* The fast factor-of-3 check: the accuracy run of a short domain with the
 * scheme of order `order`, planned and run in-process, against a reference
 * on 8x its cells at rtol 1e-10 (compared as cell averages: order 4 writes
 * point values, turned back by sl_stencil_to_averages). */
static void estimate_check(int order)
{
  sl_params p = {0}, q = {0};
  const double X = 1e-4;
  char text[512];
  snprintf(text, sizeof text, SHORT "[grid]\norder = %d\n[solver]\naccuracy = %g\n", order, X);
  cr_assert_eq(load(text, &p, NULL, 0, NULL), SL_OK, "%s", sl_error_message());
  sl_accuracy *a = NULL;
  cr_assert_eq(sl_accuracy_plan(&a, &p, &q), SL_OK, "%s", sl_error_message());
  /* every grid of the plan even: cells/8 (the run on 4 N0 cells, N0 even)
   * or cells/16 (8 N0, or 16 x smooth) a whole number */
  cr_expect(q.planned && !q.rtol_auto && q.cells % 8 == 0 && q.cells >= 128, "cells %ld", q.cells);
  cr_expect(q.rtol > 0 && q.rtol <= X, "rtol %g", q.rtol);
  /* FFT-friendly: cells has no prime factor above 7 */
  long m = q.cells;
  for (long f = 2; f <= 7; f++)
    while (m % f == 0) m /= f;
  cr_expect_eq(m, 1, "cells %ld has a prime factor above 7", q.cells);
  cr_expect(strstr(sl_accuracy_line(a), "cells and rtol"), "%s", sl_accuracy_line(a));
  sl_driver_opts o;
  memset(&o, 0, sizeof o);
  sl_accuracy_driver_opts(a, &o);
  double *h = o.h_out; /* after the run: cell averages (sl_accuracy_driver_opts) */
  sl_run_info info;
  cr_assert_eq(sl_driver_run(&q, &o, &info), SL_OK, "%s", sl_error_message());
  cr_assert(info.extra_json);
  cJSON *j = cJSON_Parse(info.extra_json);
  cr_assert(j);
  const cJSON *acc = cJSON_GetObjectItem(j, "accuracy"),
              *es = cJSON_GetObjectItem(j, "error_estimate");
  cr_assert(acc && es);
  cr_expect_eq(cJSON_GetObjectItem(acc, "cells")->valuedouble, (double)q.cells);
  cr_expect_eq(cJSON_GetObjectItem(acc, "requested_h2")->valuedouble, X);
  const cJSON *outs = cJSON_GetObjectItem(es, "outputs");
  cr_assert_eq(cJSON_GetArraySize(outs), (int)q.n_outputs);
  /* the estimate's grids nest: cells/8, /4, /2 or, on the finest pilot's
   * grid, cells/4, /2 and cells itself */
  const cJSON *ec = cJSON_GetObjectItem(es, "cells");
  cr_assert_eq(cJSON_GetArraySize(ec), 4);
  double c2 = cJSON_GetArrayItem(ec, 2)->valuedouble, c3 = cJSON_GetArrayItem(ec, 3)->valuedouble;
  int same = c2 == c3;
  cr_expect_eq(c3, (double)q.cells);
  cr_expect(c2 == q.cells / (same ? 1 : 2) && cJSON_GetArrayItem(ec, 1)->valuedouble == c2 / 2 &&
                cJSON_GetArrayItem(ec, 0)->valuedouble == c2 / 4,
            "estimate cells %g %g %g %g", cJSON_GetArrayItem(ec, 0)->valuedouble,
            cJSON_GetArrayItem(ec, 1)->valuedouble, c2, c3);
  cr_expect(!same || strstr(sl_accuracy_line(a), "finest pilot's grid"), "%s", sl_accuracy_line(a));
  /* this deck covers both plans: order 4's pilots meet X on their finest
   * grid, order 2's ask for more cells */
  cr_expect_eq(same, order == 4, "order %d: the run %s the finest pilot's grid", order,
               same ? "on" : "not on");

  /* the reference */
  sl_params r = {0};
  r = q;
  const long R = 8;
  r.cells = q.cells * R;
  r.rtol = 1e-10;
  double *href = malloc(q.n_outputs * (size_t)r.cells * sizeof *href);
  cr_assert(href);
  sl_driver_opts ro;
  memset(&ro, 0, sizeof ro);
  ro.h_out = href;
  cr_assert_eq(sl_driver_run(&r, &ro, NULL), SL_OK, "%s", sl_error_message());
  for (size_t k = 0; k < q.n_outputs; k++) {
    cr_assert_eq(sl_stencil_to_averages(r.order, href + k * (size_t)r.cells,
                                        href + k * (size_t)r.cells, r.cells),
                 0);
    const cJSON *o1 = cJSON_GetArrayItem(outs, (int)k);
    double est = cJSON_GetObjectItem(o1, "error_h2")->valuedouble;
    double em = cJSON_GetObjectItem(o1, "error_m")->valuedouble;
    double tru = true_error(h, q.cells, href, R, k, q.h2);
    cr_expect(fabs(em - est * q.h2) <= 1e-5 * em, "error_m %g, error_h2 %g", em, est);
    /* the first output, where the error is largest, is in the asymptotic
     * range; later ones may not be (order 4 at 1e4 s: grid errors below the
     * time error, the observed order is noise, and the flag says so) */
    if (k == 0)
      cr_expect(cJSON_IsTrue(cJSON_GetObjectItem(o1, "asymptotic")), "t = %g s: not asymptotic",
                q.t_out[k]);
    cr_expect(tru <= X, "t = %g s: true error %g h2 over the requested %g", q.t_out[k], tru, X);
    cr_expect(est >= tru / 3.0 && est <= 3.0 * tru,
              "t = %g s: estimate %g h2, true %g h2 (ratio %.2f)", q.t_out[k], est, tru, est / tru);
  }
  cJSON_Delete(j);
  free(href);
  sl_accuracy_destroy(&a);
}

Test(accuracy, estimate_within_3x_of_the_true_error, .timeout = 240) { estimate_check(2); }

Test(accuracy, estimate_within_3x_of_the_true_error_order4, .timeout = 240) { estimate_check(4); }

/* `softlevel run` with accuracy: the log line, summary.json, deck.ini. */
Test(accuracy, cli_log_line_and_summary, .timeout = 120)
{
  char *dir = make_tmpdir();
  char *deck = deck_file(SHORT "[solver]\naccuracy = 1e-3\n");
  char cmd[512];
  snprintf(cmd, sizeof cmd, "%s run %s -o %s/r --force > %s/out 2> %s/err", bin_path(), deck, dir,
           dir, dir);
  cr_assert_eq(system(cmd), 0, "%s", cmd);
  char path[256];
  snprintf(path, sizeof path, "%s/out", dir);
  char *out = slurp(path);
  cr_assert(out);
  cr_expect(strstr(out, "accuracy 0.001 h2: ") && strstr(out, "cells and rtol") &&
                strstr(out, "estimated error: "),
            "stdout: %s", out);
  snprintf(path, sizeof path, "%s/r/summary.json", dir);
  char *js = slurp(path);
  cJSON *j = js ? cJSON_Parse(js) : NULL;
  cr_assert(j, "summary.json");
  const cJSON *acc = cJSON_GetObjectItem(j, "accuracy"),
              *es = cJSON_GetObjectItem(j, "error_estimate");
  cr_assert(acc && es, "no accuracy/error_estimate in %s", js);
  double cells = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "grid"), "cells")->valuedouble;
  cr_expect_eq(cJSON_GetObjectItem(acc, "cells")->valuedouble, cells);
  cr_expect_eq(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "parameters"), "rtol")->valuedouble,
               cJSON_GetObjectItem(acc, "rtol")->valuedouble);
  cr_expect(cJSON_IsString(cJSON_GetObjectItem(acc, "why")));
  const cJSON *outs = cJSON_GetObjectItem(es, "outputs");
  cr_expect_eq(cJSON_GetArraySize(outs), 3);
  for (int k = 0; k < cJSON_GetArraySize(outs); k++) {
    const cJSON *o = cJSON_GetArrayItem(outs, k);
    double e = cJSON_GetObjectItem(o, "error_h2")->valuedouble;
    double g = cJSON_GetObjectItem(o, "grid_h2")->valuedouble;
    double q = cJSON_GetObjectItem(o, "order")->valuedouble;
    cr_expect(e > 0 && e < 1e-2 && isfinite(g) && g >= 0, "output %d: %g, grid %g", k, e, g);
    /* the raw observed order; outside [1, order + 2] (noise where the time
     * error dominates) the output is flagged as not asymptotic */
    cr_expect(isfinite(q), "order %g", q);
    if (!(q >= 1.0 && q <= 6.0))
      cr_expect(!cJSON_IsTrue(cJSON_GetObjectItem(o, "asymptotic")), "order %g flagged asymptotic",
                q);
  }
  /* deck.ini: the chosen cells and rtol, accuracy as a comment */
  snprintf(path, sizeof path, "%s/r/deck.ini", dir);
  char *ini = slurp(path);
  cr_assert(ini);
  char want[64];
  snprintf(want, sizeof want, "cells     = %.0f  # chosen for [solver] accuracy", cells);
  cr_expect(strstr(ini, want) && strstr(ini, "# accuracy  = 0.001"), "deck.ini: %s", ini);
  sl_params back = {0};
  cr_expect_eq(sl_deck_load(path, &back), SL_OK, "%s", sl_error_message());
  cr_expect(isnan(back.accuracy) && back.cells == (long)cells && !back.rtol_auto);
  free(ini);
  free(js);
  cJSON_Delete(j);
  free(out);
  unlink(deck);
  rm_tmpdir(dir);
}

Test(accuracy, cli_estimate_flag, .timeout = 120)
{
  char *dir = make_tmpdir();
  char *deck = deck_file(SHORT "[grid]\ncells = 1000\n");
  char cmd[512];
  /* 1000 cells: not divisible by 16, refused before anything is written */
  snprintf(cmd, sizeof cmd, "%s run %s -o %s/r -q --estimate 2> %s/err", bin_path(), deck, dir,
           dir);
  int st = system(cmd);
  cr_expect(WIFEXITED(st) && WEXITSTATUS(st) == 2, "status %d", st);
  char path[256];
  snprintf(path, sizeof path, "%s/err", dir);
  char *err = slurp(path);
  cr_expect(err && strstr(err, "--estimate needs [grid] cells divisible by 16"), "%s", err);
  free(err);
  snprintf(path, sizeof path, "%s/r", dir);
  cr_expect(access(path, F_OK) != 0, "the output directory was made");
  snprintf(cmd, sizeof cmd,
           "%s run %s --set grid.cells=1024 -o %s/r -q --force --estimate 2>/dev/null", bin_path(),
           deck, dir);
  cr_assert_eq(system(cmd), 0, "%s", cmd);
  snprintf(path, sizeof path, "%s/r/summary.json", dir);
  char *js = slurp(path);
  cJSON *j = js ? cJSON_Parse(js) : NULL;
  cr_assert(j);
  cr_expect(!cJSON_GetObjectItem(j, "accuracy"));
  const cJSON *es = cJSON_GetObjectItem(j, "error_estimate");
  cr_assert(es);
  cr_expect_eq(cJSON_GetArraySize(cJSON_GetObjectItem(es, "outputs")), 3);
  cr_expect_eq(cJSON_GetArrayItem(cJSON_GetObjectItem(es, "cells"), 0)->valuedouble, 128.0);
  cJSON_Delete(j);
  free(js);
  unlink(deck);
  rm_tmpdir(dir);
}

/* rtol = auto says in summary.json which law set rtol, and CVODE's own
 * estimate of its time error at each output time; against the time error
 * measured by the same grid at rtol 1e-11, the last step's local error is
 * below it and local x steps (no decay) above it. */
Test(accuracy, time_error_in_summary_brackets_the_measured_one, .timeout = 120)
{
  sl_params p = {0};
  cr_assert_eq(load(SHORT "[grid]\ncells = 256\n", &p, NULL, 0, NULL), SL_OK, "%s",
               sl_error_message());
  cr_assert(p.rtol_auto);
  char *dir = make_tmpdir();
  char *res = join(dir, "r");
  run_params(&p, res, 0, NULL);
  char *path = join(res, "summary.json");
  char *js = slurp(path);
  cJSON *j = js ? cJSON_Parse(js) : NULL;
  cr_assert(j, "summary.json");
  const cJSON *te = cJSON_GetObjectItem(j, "time_error");
  cr_assert(te, "no time_error in %s", js);
  cr_expect_str_eq(cJSON_GetStringValue(cJSON_GetObjectItem(te, "rtol_rule")), "auto");
  cr_expect_eq(cJSON_GetObjectItem(te, "rtol")->valuedouble, p.rtol);
  cr_expect(fabs(cJSON_GetObjectItem(te, "law_grid_error_h2")->valuedouble -
                 sl_grid_error(&p, NULL)) <= 1e-12 * sl_grid_error(&p, NULL));
  const cJSON *outs = cJSON_GetObjectItem(te, "outputs");
  cr_assert_eq(cJSON_GetArraySize(outs), (int)p.n_outputs);

  double *h = run_h(&p);
  sl_params t = p;
  t.rtol = 1e-11;
  t.rtol_auto = 0;
  double *ht = run_h(&t);
  for (size_t k = 0; k < p.n_outputs; k++) {
    double m = 0.0;
    for (long i = 0; i < p.cells; i++)
      m = fmax(m, fabs(h[k * (size_t)p.cells + (size_t)i] - ht[k * (size_t)p.cells + (size_t)i]));
    double tru = m / p.h2;
    const cJSON *o = cJSON_GetArrayItem(outs, (int)k);
    double loc = cJSON_GetObjectItem(o, "local_error_h2")->valuedouble;
    double bound = cJSON_GetObjectItem(o, "local_x_steps_h2")->valuedouble;
    double steps = cJSON_GetObjectItem(o, "steps")->valuedouble;
    double wrms = cJSON_GetObjectItem(o, "wrms")->valuedouble;
    cr_expect(steps >= 1 && wrms > 0 && wrms <= 1.0, "t = %g s: steps %g, wrms %g", p.t_out[k],
              steps, wrms);
    cr_expect(loc > 0 && loc <= tru && tru <= bound,
              "t = %g s: local %g h2, measured time error %g h2, local x steps %g h2", p.t_out[k],
              loc, tru, bound);
  }
  free(h);
  free(ht);
  cJSON_Delete(j);
  free(js);
  free(path);
  free(res);
  rm_tmpdir(dir);
}
