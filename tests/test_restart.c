/*
 * test_restart.c - the state of a result directory (sl_restart_state) and
 * the checks of --resume (sl_restart_resumable), through the library API:
 *
 *   - the thickness h_m - delta_m read back from profiles.csv is the state
 *     that was written, to the rounding of two subtractions (measured);
 *   - a restart from a run's output at 100 s reproduces the uninterrupted
 *     run at 1000 s and 1e4 s to 1e-5 h2 (rtol 1e-6), and its first block
 *     is the 100 s state itself;
 *   - from_time matches to 1e-12 relative, NaN is the last time, 0 the step;
 *   - another grid or physics, an incomplete ("running") directory, a file
 *     cut inside a block (for any from_time: the whole file is checked), a
 *     missing time: exit-2 errors naming the key, both values or file:line;
 *   - resumable: "ok" is done, "interrupted" is not, another deck (any key
 *     but the solver keys a resume may change, which are listed) is refused
 *     with its [section] key and both values, so is another command's result.
 */
#include <criterion/criterion.h>
#include <criterion/logging.h>
#include <dirent.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sl_compare.h"
#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_film.h"
#include "sl_initial.h"
#include "sl_grid.h"
#include "sl_observables.h"
#include "sl_output.h"
#include "sl_restart.h"
#include "sl_result.h"
#include "support.h"

static void rm_dir(const char *dir) { rm_tree(dir); }

static void write_file(const char *path, const char *text)
{
  FILE *f = fopen(path, "w");
  cr_assert(f, "cannot write %s", path);
  fputs(text, f);
  cr_assert_eq(fclose(f), 0);
}

/* Replace the text old by new in file path (first occurrence). */
static void edit_file(const char *path, const char *old, const char *new)
{
  FILE *f = fopen(path, "rb");
  cr_assert(f);
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  rewind(f);
  char *s = malloc((size_t)n + 1);
  cr_assert(s && fread(s, 1, (size_t)n, f) == (size_t)n);
  s[n] = '\0';
  fclose(f);
  char *k = strstr(s, old);
  cr_assert(k, "'%s' not in %s", old, path);
  f = fopen(path, "wb");
  fwrite(s, 1, (size_t)(k - s), f);
  fputs(new, f);
  fputs(k + strlen(old), f);
  fclose(f);
  free(s);
}

/* The test deck: 512 cells on the paper's film and layer, rtol 1e-6. */
static void load_deck(const char *tmp, const char *extra, sl_params *p)
{
  char *deck = join(tmp, "r.deck");
  char text[1024];
  snprintf(text, sizeof text,
           "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
           "[substrate]\ntype = elastic\nmu = 25 kPa\ns0 = 2 um\n[grid]\ncells = 512\n"
           "[time]\noutputs = 1 s, 10 s, 100 s, 1000 s, 1e4 s\n[solver]\nrtol = 1e-6\n%s",
           extra);
  write_file(deck, text);
  cr_assert_eq(sl_deck_load(deck, p), SL_OK, "%s", sl_error_message());
  free(deck);
}

/* Run p into dir, optionally from (Delta0, t0). */
static void run_into(const sl_params *p, const char *dir, const double *Delta0, double t0)
{
  sl_outdir *od = NULL;
  cr_assert_eq(sl_outdir_open(&od, dir, 1), SL_OK, "%s", sl_error_message());
  sl_driver_opts o = {.outdir = od, .Delta0 = Delta0, .t0_s = t0};
  sl_run_info info;
  int rc = sl_driver_run(p, &o, &info);
  sl_outdir_close(&od);
  cr_assert_eq(rc, SL_OK, "%s", sl_error_message());
}

/* profiles.csv of dir: times (ntimes) and h, delta (ntimes x n). */
typedef struct {
  long ntimes, n;
  double t[16], *h, *delta;
} profiles;

static void read_profiles(const char *dir, long n, profiles *r)
{
  char *path = join(dir, "profiles.csv");
  FILE *f = fopen(path, "r");
  cr_assert(f, "no %s", path);
  free(path);
  r->n = n;
  r->ntimes = 0;
  r->h = malloc(16 * (size_t)n * sizeof(double));
  r->delta = malloc(16 * (size_t)n * sizeof(double));
  cr_assert(r->h && r->delta);
  char line[512];
  cr_assert(fgets(line, sizeof line, f));
  long i = 0;
  while (fgets(line, sizeof line, f)) {
    if (!strcmp(line, "\n")) continue; /* the block separator */
    double v[6];
    cr_assert_eq(sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf", v, v + 1, v + 2, v + 3, v + 4, v + 5), 6);
    if (i % n == 0) {
      cr_assert(r->ntimes < 16);
      r->t[r->ntimes++] = v[0];
    }
    cr_assert_eq(v[0], r->t[r->ntimes - 1]);
    r->h[i] = v[2];
    r->delta[i] = v[3];
    i++;
  }
  fclose(f);
  cr_assert_eq(i, r->ntimes * n, "%ld rows", i);
}

/* Block of time t in r, or -1. */
static long block_of(const profiles *r, double t)
{
  for (long k = 0; k < r->ntimes; k++)
    if (r->t[k] == t) return k;
  return -1;
}

/* max |a - b| over block ka of A and kb of B, for h (which 0) or delta (1). */
static double max_diff(const profiles *A, long ka, const profiles *B, long kb, int which)
{
  const double *a = (which ? A->delta : A->h) + ka * A->n;
  const double *b = (which ? B->delta : B->h) + kb * B->n;
  double m = 0;
  for (long i = 0; i < A->n; i++) m = fmax(m, fabs(a[i] - b[i]));
  return m;
}

Test(restart, thickness_read_back_is_the_state_written_to_rounding)
{
  char *tmp = make_tmpdir(), *dir = join(tmp, "out");
  sl_params p = {0};
  load_deck(tmp, "", &p);
  long n = p.cells;
  sl_grid *g = NULL;
  sl_film *F = NULL;
  cr_assert_eq(sl_grid_create(&g, n, p.xmin, p.xmax), SL_OK);
  cr_assert_eq(sl_film_create(&F, &p, g), SL_OK, "%s", sl_error_message());
  double *D = malloc((size_t)n * sizeof *D), *R = malloc((size_t)n * sizeof *R);
  double *h = malloc((size_t)n * sizeof *h), *de = malloc((size_t)n * sizeof *de);
  double *us = malloc((size_t)n * sizeof *us), *pr = malloc((size_t)n * sizeof *pr);
  double *th = malloc((size_t)n * sizeof *th);
  cr_assert(D && R && h && de && us && pr && th);
  /* a high-entropy smooth state: a levelled step with ripples */
  for (long i = 0; i < n; i++) {
    double x = g->x[i];
    D[i] = 0.5 * p.h2 * tanh(x / 0.731e-6) + 0.0137 * p.h2 * sin(x / 0.2385e-6);
  }
  sl_outdir *od = NULL;
  sl_writer *W = NULL;
  cr_assert_eq(sl_outdir_open(&od, dir, 1), SL_OK, "%s", sl_error_message());
  cr_assert_eq(sl_writer_open(&W, od, &p, "run"), SL_OK, "%s", sl_error_message());
  const double times[2] = {0.0, 1.0}; /* t = 0 and the deck's first output time */
  for (int k = 0; k < 2; k++) {
    sl_film_fields(F, D, h, de, us, pr, th);
    sl_obs ob;
    const sl_frame sc = {1, p.x_step, p.h1, p.h2, p.h2};
    cr_assert_eq(sl_observables(p.order, n, g->x, g->dx, h, de, th, &sc, times[k], &ob), SL_OK);
    sl_snapshot s = {times[k], n, g->x, h, de, us, pr};
    cr_assert_eq(sl_writer_snapshot(W, &s, &ob), SL_OK);
  }
  sl_run_info info = {.command = "run", .status = "interrupted", .t_reached_s = 3.0};
  cr_assert_eq(sl_writer_finish(W, &p, &info), SL_OK);
  sl_writer_destroy(&W);
  sl_outdir_close(&od);

  double t0 = -1;
  cr_assert_eq(sl_restart_state(dir, 1.0, &p, R, &t0), SL_OK, "%s", sl_error_message());
  cr_expect_eq(t0, 1.0);
  /* bound: h - delta rounds once (ulp(h)/2), - h0 once more (ulp(H)/2) */
  double hmax = 0, err = 0;
  for (long i = 0; i < n; i++) {
    hmax = fmax(hmax, fabs(h[i]));
    err = fmax(err, fabs(R[i] - D[i]));
  }
  double bound = 2.0 * hmax * DBL_EPSILON;
  cr_log_info("restart read-back: max |Delta - Delta_written| = %.3g m = %.3g h2 (bound %.3g m)",
              err, err / p.h2, bound);
  cr_expect(err <= bound, "read-back error %.3g m > %.3g m", err, bound);

  free(D);
  free(R);
  free(h);
  free(de);
  free(us);
  free(pr);
  free(th);
  sl_film_destroy(&F);
  sl_grid_destroy(&g);
  rm_dir(dir);
  rm_dir(tmp);
  free(dir);
  free(tmp);
}

Test(restart, from_100s_reproduces_the_uninterrupted_run, .timeout = 60)
{
  char *tmp = make_tmpdir(), *a = join(tmp, "a"), *b = join(tmp, "b");
  sl_params p = {0};
  load_deck(tmp, "", &p);
  run_into(&p, a, NULL, 0.0);
  double *D = malloc((size_t)p.cells * sizeof *D);
  double t0 = -1;
  cr_assert_eq(sl_restart_state(a, 100.0, &p, D, &t0), SL_OK, "%s", sl_error_message());
  cr_assert_eq(t0, 100.0);
  run_into(&p, b, D, t0);

  profiles A, B;
  read_profiles(a, p.cells, &A);
  read_profiles(b, p.cells, &B);
  cr_assert_eq(A.ntimes, 6);
  cr_assert_eq(B.ntimes, 3, "the restart has the blocks 100 s, 1000 s, 1e4 s");
  cr_expect_eq(B.t[0], 100.0);
  /* the first block is the state restarted from */
  double d0 = max_diff(&A, block_of(&A, 100.0), &B, 0, 0);
  cr_expect(d0 <= 1e-14 * p.h2, "t0 block: h differs by %.3g h2", d0 / p.h2);
  for (int k = 1; k < 3; k++) {
    long ka = block_of(&A, B.t[k]);
    cr_assert(ka >= 0, "t = %g not in the uninterrupted run", B.t[k]);
    double dh = max_diff(&A, ka, &B, k, 0), dd = max_diff(&A, ka, &B, k, 1);
    cr_log_info("restart at 100 s: t = %g s: max |dh| = %.3g h2, max |ddelta| = %.3g h2", B.t[k],
                dh / p.h2, dd / p.h2);
    cr_expect(dh <= 1e-5 * p.h2 && dd <= 1e-5 * p.h2, "t = %g: dh %.3g h2, ddelta %.3g h2", B.t[k],
              dh / p.h2, dd / p.h2);
  }
  /* and it is not the same run by accident: the state changed since 100 s */
  cr_expect(max_diff(&A, block_of(&A, 100.0), &B, 2, 0) > 1e-3 * p.h2);
  /* the restart is a result directory of its own: summary.json says where it
   * starts, and compare takes it (100 s, 1000 s, 1e4 s shared) */
  char *sj = join(b, "summary.json");
  FILE *f = fopen(sj, "r");
  cr_assert(f);
  char text[65536];
  text[fread(text, 1, sizeof text - 1, f)] = '\0';
  fclose(f);
  free(sj);
  cr_expect(strstr(text, "\"t_start_s\":\t100,"), "%s", text);
  FILE *sink = tmpfile();
  sl_compare_opts co = {1e-5, SL_COMPARE_CSV, 0, 0.0};
  int crc = sl_compare_dirs(a, b, &co, sink);
  cr_expect_eq(crc, 0, "compare A B: %d (%s)", crc, sl_error_message());
  rewind(sink);
  char line[256];
  int rows = 0;
  while (fgets(line, sizeof line, sink)) rows++;
  fclose(sink);
  cr_expect_eq(rows, 1 + 3, "compare: the header and 3 shared times");
  /* a start that is not the first block is a directory of different runs */
  sj = join(b, "summary.json");
  edit_file(sj, "\"t_start_s\":\t100,", "\"t_start_s\":\t10,");
  free(sj);
  sink = tmpfile();
  crc = sl_compare_dirs(a, b, &co, sink);
  fclose(sink);
  cr_expect(crc == SL_ERR_USAGE && strstr(sl_error_message(), "different runs"), "%d %s", crc,
            sl_error_message());

  free(A.h);
  free(A.delta);
  free(B.h);
  free(B.delta);
  free(D);
  rm_dir(a);
  rm_dir(b);
  rm_dir(tmp);
  free(a);
  free(b);
  free(tmp);
}

/* A's result, made once per test that needs one (0.2 s). */
static char *result_dir(char *tmp, sl_params *p)
{
  load_deck(tmp, "", p);
  char *a = join(tmp, "a");
  run_into(p, a, NULL, 0.0);
  return a;
}

static void expect_refused_as(int want, const char *dir, double from, const sl_params *p,
                              const char *n1, const char *n2, const char *n3)
{
  double *D = malloc((size_t)p->cells * sizeof *D);
  double t0 = -7.0;
  int rc = sl_restart_state(dir, from, p, D, &t0);
  const char *m = sl_error_message();
  cr_expect_eq(rc, want, "rc %d: %s", rc, m);
  cr_expect_eq(t0, -7.0, "t0 written on failure");
  cr_expect(strstr(m, n1) && (!n2 || strstr(m, n2)) && (!n3 || strstr(m, n3)),
            "message lacks '%s' '%s' '%s': %s", n1, n2 ? n2 : "", n3 ? n3 : "", m);
  free(D);
}

/* A deck the result does not fit (SL_ERR_DECK). */
static void expect_refused(const char *dir, double from, const sl_params *p, const char *n1,
                           const char *n2, const char *n3)
{
  expect_refused_as(SL_ERR_DECK, dir, from, p, n1, n2, n3);
}

/* Not a whole result: sl_result's refusal, the same as compare's
 * (SL_ERR_USAGE). */
static void expect_not_result(const char *dir, double from, const sl_params *p, const char *n1,
                              const char *n2)
{
  expect_refused_as(SL_ERR_USAGE, dir, from, p, n1, n2, NULL);
}

Test(restart, other_grid_or_physics_is_refused_naming_key_and_values)
{
  char *tmp = make_tmpdir();
  sl_params p = {0}, q = {0};
  char *a = result_dir(tmp, &p);
  q = p;
  q.cells = 256;
  expect_refused(a, NAN, &q, "[grid] cells", "512", "256");
  q = p;
  q.xmin = -19e-6;
  expect_refused(a, NAN, &q, "[grid] xmin", "-2e-05 m", "-1.9e-05 m");
  q = p;
  q.xmax = 21e-6;
  expect_refused(a, NAN, &q, "[grid] xmax", "2e-05 m", "2.1e-05 m");
  q = p;
  q.h2 = 100e-9;
  expect_refused(a, NAN, &q, "[film] h2", "1.2e-07 m", "1e-07 m");
  q = p;
  q.eta = 2e6;
  expect_refused(a, NAN, &q, "[film] eta", "2500000", "2000000");
  q = p;
  q.mu = 30e3;
  expect_refused(a, NAN, &q, "[substrate] mu", "25000", "30000");
  q = p;
  q.substrate = SL_SUBSTRATE_RIGID;
  expect_refused(a, NAN, &q, "[substrate] type", "elastic", "rigid");
  q = p;
  q.drag = SL_DRAG_OFF;
  expect_refused(a, NAN, &q, "[model] drag", "nonlinear", "off");
  q = p;
  q.mobility = SL_MOBILITY_LINEAR;
  expect_refused(a, NAN, &q, "[model] mobility", "nonlinear", "linear");
  /* within 1e-12 relative is the same value (a deck in other units) */
  q = p;
  q.xmin = p.xmin * (1 + 4e-16);
  double *D = malloc((size_t)p.cells * sizeof *D), t0;
  cr_expect_eq(sl_restart_state(a, NAN, &q, D, &t0), SL_OK, "%s", sl_error_message());
  /* the solver keys may differ: a restart may tighten rtol */
  q = p;
  q.rtol = 1e-8;
  cr_expect_eq(sl_restart_state(a, NAN, &q, D, &t0), SL_OK, "%s", sl_error_message());
  free(D);
  rm_dir(a);
  rm_dir(tmp);
  free(a);
  free(tmp);
}

/* The wall shear's screening form is physics: a result of one form does not
 * restart a deck of another (nor one without the wall shear). */
Test(restart, other_shear_screening_is_refused, .timeout = 60)
{
  char *tmp = make_tmpdir();
  sl_params p = {0}, q;
  load_deck(tmp, "[model]\nwall_shear = linear\n", &p);
  char *a = join(tmp, "a");
  run_into(&p, a, NULL, 0.0);
  q = p;
  q.shear_screening = SL_SHEAR_SCREEN_STOKES;
  expect_refused(a, NAN, &q, "[model] shear_screening", "quartic", "stokes");
  q = p;
  q.wall_shear = SL_WALL_SHEAR_OFF;
  expect_refused(a, NAN, &q, "[model] wall_shear", "linear", "off");
  double *D = malloc((size_t)p.cells * sizeof *D), t0;
  cr_expect_eq(sl_restart_state(a, NAN, &p, D, &t0), SL_OK, "%s", sl_error_message());
  free(D);
  rm_dir(a);
  rm_dir(tmp);
  free(a);
  free(tmp);
}

Test(restart, from_time_matches_to_1e12_relative_nan_is_the_last)
{
  char *tmp = make_tmpdir();
  sl_params p = {0};
  char *a = result_dir(tmp, &p);
  long n = p.cells;
  double *D = malloc((size_t)n * sizeof *D), t0 = -1;
  cr_assert_eq(sl_restart_state(a, NAN, &p, D, &t0), SL_OK, "%s", sl_error_message());
  cr_expect_eq(t0, 1e4);
  cr_assert_eq(sl_restart_state(a, 100.0 * (1 + 5e-13), &p, D, &t0), SL_OK, "%s",
               sl_error_message());
  cr_expect_eq(t0, 100.0, "the time in the file, not the one asked for");
  expect_refused(a, 100.0 * (1 + 1e-10), &p, "no output time 100.00000001", "from 0 s",
                 "to 10000 s");
  expect_refused(a, 50.0, &p, "no output time 50 s", "it has 6", NULL);
  expect_refused(a, -1.0, &p, "from_time", NULL, NULL);
  /* t = 0 is the deck's step, up to the rounding of the read-back */
  cr_assert_eq(sl_restart_state(a, 0.0, &p, D, &t0), SL_OK, "%s", sl_error_message());
  cr_expect_eq(t0, 0.0);
  sl_grid *g = NULL;
  sl_film *F = NULL;
  cr_assert_eq(sl_grid_create(&g, n, p.xmin, p.xmax), SL_OK);
  cr_assert_eq(sl_film_create(&F, &p, g), SL_OK);
  double *S = malloc((size_t)n * sizeof *S), err = 0, t_init;
  cr_assert_eq(sl_initial_state(&p, g, S, &t_init, NULL), SL_OK, "%s", sl_error_message());
  for (long i = 0; i < n; i++) err = fmax(err, fabs(S[i] - D[i]));
  cr_expect(err <= 4 * DBL_EPSILON * (p.h1 + p.h2), "t = 0 read back: %.3g m from the step", err);
  sl_film_destroy(&F);
  sl_grid_destroy(&g);
  free(S);
  free(D);
  rm_dir(a);
  rm_dir(tmp);
  free(a);
  free(tmp);
}

Test(restart, incomplete_or_damaged_results_are_refused)
{
  char *tmp = make_tmpdir();
  sl_params p = {0};
  char *a = result_dir(tmp, &p);
  char *sj = join(a, "summary.json"), *pf = join(a, "profiles.csv");
  expect_not_result("/nonexistent/sl_restart", NAN, &p, "/nonexistent/sl_restart/summary.json",
                    "not a result directory");
  /* cut profiles.csv in the middle of the last block: the header, 5 blocks of
   * 512 rows with their separators (2 empty lines before every block but the
   * first), then 100 rows */
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "head -n %d '%s' > '%s.cut' && mv '%s.cut' '%s'",
           1 + 5 * 512 + 2 * 5 + 100, pf, pf, pf, pf);
  cr_assert_eq(system(cmd), 0);
  expect_not_result(a, NAN, &p, "profiles.csv: 2660 rows are not a whole number of 512-cell",
                    "truncated");
  /* an earlier time of a damaged result is not taken either (issue 21.11):
   * the whole file is read and checked */
  expect_not_result(a, 1000.0, &p, "profiles.csv: 2660 rows are not a whole number", NULL);
  /* a row off the grid; a thickness <= 0 */
  snprintf(cmd, sizeof cmd, "cp '%s' '%s.keep'", pf, pf);
  cr_assert_eq(system(cmd), 0);
  /* one row of t = 1000 s off the grid of the others: not a whole result */
  snprintf(cmd, sizeof cmd, "sed '0,/^1000,/s/^1000,[^,]*,/1000,-1e-5,/' '%s.keep' > '%s'", pf, pf);
  cr_assert_eq(system(cmd), 0);
  /* the first row of t = 1000 s: after 4 blocks and 4 separators */
  expect_not_result(a, 1000.0, &p, "profiles.csv:2058:", "breaks the 512-cell profile");
  /* the first cell of every time moved alike: a whole result, not on the
   * deck's grid (line 2: the first row of t = 0) */
  snprintf(cmd, sizeof cmd,
           "awk -F, -v OFS=, 'NR == 2 { x = $2 } NF && $2 == x { $2 = sprintf(\"%%.17g\", "
           "x * (1 + 1e-6)) } 1' '%s.keep' > '%s'",
           pf, pf);
  cr_assert_eq(system(cmd), 0);
  expect_refused(a, 1000.0, &p, "profiles.csv:2:", "is not the deck's cell centre", NULL);
  snprintf(cmd, sizeof cmd,
           "sed '0,/^1000,/s/^1000,\\([^,]*\\),[^,]*,/1000,\\1,-1e-9,/' '%s.keep' > '%s'", pf, pf);
  cr_assert_eq(system(cmd), 0);
  expect_refused(a, 1000.0, &p, "profiles.csv:2058:", "thickness", "not positive");
  /* status running: incomplete, whatever the files say */
  edit_file(sj, "\"status\":\t\"ok\"", "\"status\":\t\"running\"");
  expect_not_result(a, 10.0, &p, "status \"running\"", "incomplete");
  free(sj);
  free(pf);
  rm_dir(a);
  rm_dir(tmp);
  free(a);
  free(tmp);
}

Test(restart, resumable_needs_the_same_deck_and_an_unfinished_run)
{
  char *tmp = make_tmpdir();
  sl_params p = {0}, q = {0};
  char *a = result_dir(tmp, &p);
  int done = -1;
  cr_expect_eq(sl_restart_resumable(a, &p, &done, NULL, 0), SL_OK, "%s", sl_error_message());
  cr_expect_eq(done, 1, "status ok: nothing to do");
  char *sj = join(a, "summary.json");
  edit_file(sj, "\"status\":\t\"ok\"", "\"status\":\t\"interrupted\"");
  cr_expect_eq(sl_restart_resumable(a, &p, &done, NULL, 0), SL_OK, "%s", sl_error_message());
  cr_expect_eq(done, 0);
  /* any key counts, the solver's too, and its values are named ... */
  char *sub = join(tmp, "b");
  cr_assert_eq(mkdir(sub, 0755), 0);
  load_deck(sub, "", &q);
  q.epslin = 0.0385;
  int rc = sl_restart_resumable(a, &q, &done, NULL, 0);
  cr_expect_eq(rc, SL_ERR_DECK);
  const char *m = sl_error_message();
  cr_expect(strstr(m, "[solver] epslin") && strstr(m, "0.01") && strstr(m, "0.0385") &&
                strstr(m, SL_RESUME_MAY_CHANGE_TEXT),
            "%s", m);
  /* ... but those of SL_RESUME_MAY_CHANGE, which are listed (issue 21.13) */
  load_deck(sub, "", &q);
  q.rtol = 1e-7;
  q.max_steps = 2385;
  char changed[256] = "x";
  cr_expect_eq(sl_restart_resumable(a, &q, &done, changed, sizeof changed), SL_OK, "%s",
               sl_error_message());
  cr_expect_str_eq(changed, "[solver] rtol 1e-06 -> 1e-07; [solver] max_steps 100000 -> 2385");
  /* another command's result is not resumed (issue 21.7) */
  edit_file(sj, "\"command\":\t\"run\"", "\"command\":\t\"linear\"");
  rc = sl_restart_resumable(a, &p, &done, changed, sizeof changed);
  cr_expect(rc == SL_ERR_DECK && strstr(sl_error_message(), "command \"linear\""), "%s",
            sl_error_message());
  cr_expect_str_eq(changed, "");
  edit_file(sj, "\"command\":\t\"linear\"", "\"command\":\t\"run\"");
  q = p;
  double later[SL_MAX_OUTPUTS];
  memcpy(later, p.t_out, p.n_outputs * sizeof later[0]);
  later[4] = 2e4;
  q.t_out = later;
  rc = sl_restart_resumable(a, &q, &done, NULL, 0);
  m = sl_error_message();
  cr_expect(rc == SL_ERR_DECK && strstr(m, "[time] outputs") && strstr(m, "20000 s"), "%s", m);
  /* the deck at another path is the same deck */
  load_deck(sub, "", &q);
  cr_expect_eq(sl_restart_resumable(a, &q, &done, NULL, 0), SL_OK, "%s", sl_error_message());
  edit_file(sj, "\"status\":\t\"interrupted\"", "\"status\":\t\"running\"");
  rc = sl_restart_resumable(a, &p, &done, NULL, 0);
  cr_expect(rc == SL_ERR_DECK && strstr(sl_error_message(), "--force"), "%s", sl_error_message());
  unlink(sj);
  rc = sl_restart_resumable(a, &p, &done, NULL, 0);
  cr_expect(rc == SL_ERR_DECK && strstr(sl_error_message(), "nothing to resume"), "%s",
            sl_error_message());
  char *r = join(sub, "r.deck");
  unlink(r);
  free(r);
  rmdir(sub);
  free(sub);
  free(sj);
  rm_dir(a);
  rm_dir(tmp);
  free(a);
  free(tmp);
}

/* ------------------------------------------- one fault, one message (issue 17)
 * A result that is not whole is refused by every command that reads one with
 * the same text and the same exit code: compare, run with [initial] shape =
 * restart, field and plot all go through sl_result.  Each fault is made in a
 * copy of a small result of the CLI, each command's stderr is taken without
 * the deck's warnings, and all four must equal compare's. */

static const char *cli_bin(void)
{
  const char *b = getenv("SOFTLEVEL_BIN");
  return b && *b ? b : "bin/softlevel";
}

#define FAULT_DECK "inputs/paper_fig5.deck -q --set grid.cells=256"

/* Run cmd (a shell line), its stderr less the "warning:" lines into out
 * (malloc'ed); returns its exit status. */
static int fault_run(const char *tmp, const char *cmd, char **out)
{
  char line[8192], err[4096];
  snprintf(err, sizeof err, "%s/stderr", tmp);
  snprintf(line, sizeof line, "%s >/dev/null 2>'%s'", cmd, err);
  int st = system(line);
  int rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  FILE *f = fopen(err, "r");
  size_t cap = 0, len = 0;
  char *text = calloc(1, 1), *l = NULL;
  ssize_t got;
  while (f && (got = getline(&l, &cap, f)) >= 0) {
    if (!strncmp(l, "warning:", 8)) continue;
    char *q = realloc(text, len + (size_t)got + 1);
    if (!q) break;
    text = q;
    memcpy(text + len, l, (size_t)got + 1);
    len += (size_t)got;
  }
  free(l);
  if (f) fclose(f);
  *out = text;
  return rc;
}

Test(restart, every_command_gives_one_message_per_fault, .timeout = 120)
{
  char *tmp = make_tmpdir();
  char cmd[8192];
  snprintf(cmd, sizeof cmd, "%s run " FAULT_DECK " -o '%s/good' >/dev/null 2>&1", cli_bin(), tmp);
  cr_assert_eq(system(cmd), 0, "the small run failed");
  static const struct {
    const char *what, *spoil; /* a shell line that spoils the copy bad */
  } fault[] = {
      {"a missing profiles.csv", "rm bad/profiles.csv"},
      {"a profiles.csv cut inside its last line", "truncate -s -7 bad/profiles.csv"},
      {"a cut profiles.csv (whole rows)", "sed -i '$d' bad/profiles.csv"},
      {"a bad header", "sed -i '1s/.*/t_s,x_m,h_m/' bad/profiles.csv"},
      {"a result still running",
       "sed -i 's/\"status\":\t\"ok\"/\"status\":\t\"running\"/' bad/summary.json"},
  };
  for (size_t k = 0; k < sizeof fault / sizeof *fault; k++) {
    snprintf(cmd, sizeof cmd, "cd '%s' && rm -rf bad out x.csv x.png && cp -r good bad && %s", tmp,
             fault[k].spoil);
    cr_assert_eq(system(cmd), 0, "%s: could not make the fault", fault[k].what);
    char c[4][4096];
    snprintf(c[0], sizeof c[0], "%s compare '%s/bad' '%s/good'", cli_bin(), tmp, tmp);
    snprintf(c[1], sizeof c[1],
             "%s run " FAULT_DECK " --set initial.shape=restart --set 'initial.from=%s/bad' "
             "-o '%s/out'",
             cli_bin(), tmp, tmp);
    snprintf(c[2], sizeof c[2], "%s field '%s/bad' --no-png -o '%s/x.csv'", cli_bin(), tmp, tmp);
    snprintf(c[3], sizeof c[3], "%s plot '%s/bad' -o '%s/x.png'", cli_bin(), tmp, tmp);
    static const char *const name[] = {"compare", "run (restart)", "field", "plot"};
    char *msg[4];
    int rc[4];
    for (int i = 0; i < 4; i++) rc[i] = fault_run(tmp, c[i], &msg[i]);
    cr_expect_eq(rc[0], 2, "%s: compare exits %d: %s", fault[k].what, rc[0], msg[0]);
    cr_expect(strstr(msg[0], "/bad"), "%s: compare's message names no file: %s", fault[k].what,
              msg[0]);
    for (int i = 1; i < 4; i++) {
      cr_expect_eq(rc[i], rc[0], "%s: %s exits %d, compare %d", fault[k].what, name[i], rc[i],
                   rc[0]);
      cr_expect_str_eq(msg[i], msg[0], "%s: %s says\n%s, compare\n%s", fault[k].what, name[i],
                       msg[i], msg[0]);
    }
    for (int i = 0; i < 4; i++) free(msg[i]);
  }
  rm_dir(tmp);
  free(tmp);
}

/* sl_result's stream (SL_RESULT_STREAM, what restart reads through): the
 * same blocks as the whole read, one at a time, nothing accumulated but the
 * blocks' times, and the end only once the whole result has passed. */
Test(restart, result_stream_gives_the_blocks_of_the_whole_read)
{
  char *tmp = make_tmpdir();
  sl_params p;
  char *a = result_dir(tmp, &p);
  sl_result *w = NULL, *s = NULL;
  cr_assert_eq(sl_result_open(&w, a, 0), SL_OK, "%s", sl_error_message());
  cr_assert_eq(sl_result_open(&s, a, SL_RESULT_STREAM), SL_OK, "%s", sl_error_message());
  long n = w->ncells, k = 0;
  sl_result_block b;
  int rc;
  while ((rc = sl_result_next(s, &b)) == 1) {
    cr_assert_lt(k, w->ntimes);
    cr_expect_eq(b.n, n);
    cr_expect_eq(b.t, w->t[k * n], "block %ld", k);
    cr_expect_eq(b.line, 2 + k * (n + 2), "block %ld starts at line %ld", k, b.line);
    int same = 1;
    for (long i = 0; i < n; i++)
      same &= b.x[i] == w->x[k * n + i] && b.h[i] == w->h[k * n + i] && b.d[i] == w->d[k * n + i];
    cr_expect(same, "block %ld differs from the whole read", k);
    cr_expect(s->t == NULL && s->h == NULL, "the stream keeps the rows");
    k++;
  }
  cr_expect_eq(rc, 0, "%s", sl_error_message());
  cr_expect_eq(k, w->ntimes);
  cr_expect_eq(s->ntimes, w->ntimes);
  cr_expect_eq(sl_result_next(s, &b), 0, "the end is the end");
  sl_result_close(&w);
  sl_result_close(&s);
  /* a series.csv that disagrees is found at the end of the stream */
  char *sc = join(a, "series.csv");
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "sed -i '$d' '%s'", sc);
  cr_assert_eq(system(cmd), 0);
  cr_assert_eq(sl_result_open(&s, a, SL_RESULT_STREAM), SL_OK, "%s", sl_error_message());
  while ((rc = sl_result_next(s, &b)) == 1) continue;
  cr_expect_eq(rc, SL_ERR_USAGE, "rc %d", rc);
  cr_expect(strstr(sl_error_message(), "series.csv"), "%s", sl_error_message());
  sl_result_close(&s);
  free(sc);
  rm_dir(a);
  rm_dir(tmp);
  free(a);
  free(tmp);
}
