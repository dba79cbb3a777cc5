/*
 * test_output.c - the output directory and its files: the %.17g formatter
 * against snprintf, prepare_dir refusals, a whole writer cycle read back bit
 * for bit, the crash paths (destroy without finish) and JSON without NaN.
 */
#include <criterion/criterion.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cJSON.h>

#include "sl_error.h"
#include "sl_output.h"

/* ------------------------------------------------------------- helpers */

static char *make_tmpdir(void)
{
  char tmpl[] = "/tmp/sl_test_output_XXXXXX";
  char *d = mkdtemp(tmpl);
  cr_assert(d, "mkdtemp: %s", strerror(errno));
  return strdup(d);
}

static char *join(const char *dir, const char *name)
{
  size_t n = strlen(dir) + strlen(name) + 2;
  char *s = malloc(n);
  cr_assert(s);
  snprintf(s, n, "%s/%s", dir, name);
  return s;
}

static int exists(const char *dir, const char *name)
{
  char *p = join(dir, name);
  struct stat st;
  int r = stat(p, &st) == 0;
  free(p);
  return r;
}

static char *slurp(const char *dir, const char *name)
{
  char *p = join(dir, name);
  FILE *f = fopen(p, "rb");
  cr_assert(f, "cannot open %s", p);
  free(p);
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  rewind(f);
  char *s = malloc((size_t)n + 1);
  cr_assert(s);
  cr_assert_eq(fread(s, 1, (size_t)n, f), (size_t)n);
  s[n] = '\0';
  fclose(f);
  return s;
}

static void put(const char *dir, const char *name, const char *text)
{
  char *p = join(dir, name);
  FILE *f = fopen(p, "w");
  cr_assert(f);
  fputs(text, f);
  fclose(f);
  free(p);
}

/* Remove dir and the files in it (no subdirectories are made here). */
static void rm_dir(char *dir)
{
  const char *names[] = {"deck.ini", "deck.ini.tmp", "profiles.csv", "profiles.csv.tmp",
                         "series.csv", "series.csv.tmp", "summary.json",
                         "summary.json.tmp", "other.txt"};
  for (size_t i = 0; i < sizeof names / sizeof *names; i++) {
    char *p = join(dir, names[i]);
    unlink(p);
    free(p);
  }
  rmdir(dir);
  free(dir);
}

static sl_params test_params(void)
{
  sl_params p;
  memset(&p, 0, sizeof p);
  snprintf(p.deck_path, sizeof p.deck_path, "inputs/test.deck");
  p.h1 = 1.385e-6;
  p.h2 = 2.215e-6;
  p.gamma = 0.0317;
  p.eta = 1.1e4;
  p.substrate = SL_SUBSTRATE_ELASTIC;
  p.mu = 3.3e5;
  p.s0 = 2.2e-6;
  p.xmin = -2.5e-4;
  p.xmax = 3.5e-4;
  p.cells = 37;
  p.n_outputs = 3;
  p.t_out[0] = 1.5;
  p.t_out[1] = 15.0;
  p.t_out[2] = 150.0;
  p.rtol = 1e-7;
  p.atol = 1e-13;
  p.maxl = 30;
  p.epslin = 0.05;
  p.prec_band = 12;
  p.max_steps = 50000;
  p.inner_tol = 1e-10;
  return p;
}

static sl_run_info ok_info(void)
{
  sl_run_info in;
  memset(&in, 0, sizeof in);
  in.command = "run";
  in.status = "ok";
  in.t_reached_s = 150.0;
  in.wall_s = 1.25;
  in.cpu_s = 1.5;
  in.peak_rss_kb = 12345;
  in.has_stats = 1;
  in.stats.steps = 417;
  in.stats.newton_iters = 600;
  in.stats.krylov_iters = 1500;
  in.stats.last_order = 4;
  in.stats.first_step_s = 1.25e-9;
  in.stats.last_step_s = 3.5;
  return in;
}

/* Deterministic, high-entropy values for cell i of snapshot k, column c. */
static double val(long i, int k, int c)
{
  return (1.0 + 0.37 * c + 1e-3 * (double)k) * sin(0.713 * (double)i + 1.9 * c + k) *
         pow(10.0, -8 + c);
}

typedef struct {
  double *x, *h, *d, *us, *p;
} cols;

static sl_snapshot snap(cols *cc, long n, int k, double t)
{
  double **a[5] = {&cc->x, &cc->h, &cc->d, &cc->us, &cc->p};
  for (int c = 0; c < 5; c++) {
    *a[c] = malloc((size_t)n * sizeof(double));
    cr_assert(*a[c]);
    for (long i = 0; i < n; i++) (*a[c])[i] = val(i, k, c);
  }
  cc->d[0] = 0.0;
  cc->d[1] = -0.0;
  sl_snapshot s = {t, n, cc->x, cc->h, cc->d, cc->us, cc->p};
  return s;
}

static void cols_free(cols *cc)
{
  free(cc->x);
  free(cc->h);
  free(cc->d);
  free(cc->us);
  free(cc->p);
}

static sl_obs obs_for(double t)
{
  sl_obs o = {t, 1.234e-5, -2.5e-5, 1.2e-6, 2.7e-5, 3.7e-6, 4.4e-8, 2.1e-9};
  return o;
}

/* --------------------------------------------------------------- %.17g */

static uint64_t rng = 0x9E3779B97F4A7C15ULL;
static uint64_t next(void)
{
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return rng;
}

static void check_fmt(double v)
{
  char a[64], b[64];
  int na = snprintf(a, sizeof a, "%.17g", v);
  int nb = sl_output_format_g17(b, v);
  cr_assert(na == nb && strcmp(a, b) == 0, "%%.17g of %a: snprintf '%s', ours '%s'", v, a, b);
}

Test(output, g17_special_values)
{
  double sp[] = {0.0,     -0.0,     1.0,      -1.0,    0.1,      0.5,     1e16,
                 1e16 + 2, 1e17,    1e-4,     9.9999999999999991e-5, 1e-5,
                 DBL_MAX, -DBL_MAX, DBL_MIN,  DBL_TRUE_MIN, 4.9e-324, 2.2250738585072009e-308,
                 INFINITY, -INFINITY, NAN,    123456789012345678.0, 0.30000000000000004,
                 99999999999999999.0, 9.9999999999999995e22, 1e23, 5e-324, 1e308};
  for (size_t i = 0; i < sizeof sp / sizeof *sp; i++) check_fmt(sp[i]);
  /* Every power of ten and its two neighbours, over the whole range. */
  for (int e = -323; e <= 308; e++) {
    double v = strtod((char[16]){0}, NULL);
    char s[16];
    snprintf(s, sizeof s, "1e%d", e);
    v = strtod(s, NULL);
    check_fmt(v);
    check_fmt(nextafter(v, 0.0));
    check_fmt(nextafter(v, INFINITY));
    check_fmt(-v);
  }
  /* Integers and halves, where the 17th digit is often a tie. */
  for (long i = 0; i < 200000; i++) {
    check_fmt((double)i);
    check_fmt((double)(next() >> (next() % 64)));
    check_fmt((double)(next() >> 10) + 0.5);
  }
}

Test(output, g17_matches_snprintf_on_random_doubles)
{
  /* 4 million: raw bit patterns (every exponent, subnormals, NaN payloads),
   * random signed values over 10^-30..10^30, and values in the ranges the
   * solver writes (m, Pa, s). */
  fprintf(stderr, "output: %%.17g fast path %s\n",
          sl_output_g17_fast() ? "active" : "OFF (everything via snprintf)");
  for (long i = 0; i < 4000000; i++) {
    uint64_t r = next();
    double v;
    switch (i % 4) {
    case 0: memcpy(&v, &r, sizeof v); break;
    case 1:
      v = ldexp((double)(r >> 11), -53) * pow(10.0, (double)(int)(next() % 61) - 30);
      if (r & 1) v = -v;
      break;
    case 2: v = ldexp((double)(r >> 11), -53) * 1e-6 * ((r & 1) ? -1.0 : 1.0); break;
    default: v = ldexp((double)(r >> 11), -53 + (int)(next() % 30)); break;
    }
    check_fmt(v);
  }
}

static double now_s(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Burn CPU for sec seconds, as the solver would between two output times. */
static void busy(double sec)
{
  volatile double acc = 0.0;
  double t0 = now_s();
  while (now_s() - t0 < sec) acc += 1.0;
}

/* Not a pass/fail test of speed (machines differ): prints what one
 * 16384-cell snapshot costs, back to back and with 40 ms of simulated solver
 * work between snapshots (cold caches, as in a run). */
Test(output, snapshot_cost_16384)
{
  sl_params p = test_params();
  p.cells = 16384;
  cols cc;
  sl_snapshot s = snap(&cc, p.cells, 0, 1.0);
  for (long i = 0; i < p.cells; i++) cc.h[i] = 1.385e-6 + 2.215e-6 * (double)i / 16384.0;
  sl_obs o = obs_for(1.0);
  for (int mode = 0; mode < 2; mode++) {
    char *dir = make_tmpdir();
    sl_writer *w = NULL;
    cr_assert_eq(sl_writer_open(&w, dir, &p), SL_OK, "%s", sl_error_message());
    double in_calls = 0.0, t0 = now_s();
    for (int k = 0; k < 6; k++) {
      if (mode == 1) busy(0.04);
      s.t = 1.7 * (k + 1);
      double a = now_s();
      cr_assert_eq(sl_writer_snapshot(w, &s, &o), SL_OK);
      in_calls += now_s() - a;
    }
    double t1 = now_s();
    sl_run_info in = ok_info();
    cr_assert_eq(sl_writer_finish(w, &p, &in), SL_OK, "%s", sl_error_message());
    double t2 = now_s();
    if (mode == 0)
      fprintf(stderr, "output: back to back, 6 x 16384-cell snapshots + finish: %.1f ms "
              "(%.2f ms per snapshot, finish incl. fsync %.1f ms)\n",
              (t2 - t0) * 1e3, (t2 - t0 - (t2 - t1)) / 6 * 1e3, (t2 - t1) * 1e3);
    else
      fprintf(stderr, "output: with solver work between, caller waits %.2f ms in 6 "
              "snapshot calls + %.1f ms in finish\n", in_calls * 1e3, (t2 - t1) * 1e3);
    sl_writer_destroy(&w);
    rm_dir(dir);
  }
  cols_free(&cc);
}

/* --------------------------------------------------------- prepare_dir */

Test(output, prepare_dir_accepts_missing_and_empty)
{
  char *base = make_tmpdir();
  cr_expect_eq(sl_output_prepare_dir(base, 0), SL_OK, "empty dir: %s", sl_error_message());
  char *a = join(base, "a"), *ab = join(a, "b"), *abc = join(ab, "c");
  cr_expect_eq(sl_output_prepare_dir(abc, 0), SL_OK, "missing dir: %s", sl_error_message());
  struct stat st;
  cr_expect(stat(abc, &st) == 0 && S_ISDIR(st.st_mode));
  char *slash = join(base, "d/");
  cr_expect_eq(sl_output_prepare_dir(slash, 0), SL_OK, "trailing slash: %s", sl_error_message());
  rmdir(slash);
  rmdir(abc);
  rmdir(ab);
  rmdir(a);
  free(slash);
  free(abc);
  free(ab);
  free(a);
  rm_dir(base);
}

Test(output, prepare_dir_refuses_non_empty_without_force)
{
  char *base = make_tmpdir();
  put(base, "other.txt", "keep me\n");
  sl_error_clear();
  cr_expect_eq(sl_output_prepare_dir(base, 0), SL_ERR_EXISTS);
  cr_expect(strstr(sl_error_message(), base) != NULL, "message: %s", sl_error_message());
  cr_expect(strstr(sl_error_message(), "--force") != NULL, "message: %s", sl_error_message());
  cr_expect_eq(sl_output_prepare_dir(base, 1), SL_OK);
  char *s = slurp(base, "other.txt");
  cr_expect_str_eq(s, "keep me\n");
  free(s);
  rm_dir(base);
}

Test(output, prepare_dir_refuses_regular_file_even_with_force)
{
  char *base = make_tmpdir();
  put(base, "other.txt", "x");
  char *f = join(base, "other.txt");
  /* a command-line problem (exit 2), not an I/O failure */
  cr_expect_eq(sl_output_prepare_dir(f, 0), SL_ERR_USAGE);
  cr_expect_eq(sl_output_prepare_dir(f, 1), SL_ERR_USAGE);
  cr_expect(strstr(sl_error_message(), f) != NULL, "message: %s", sl_error_message());
  cr_expect_eq(sl_output_prepare_dir("", 1), SL_ERR_USAGE);
  char *under = join(f, "sub");
  cr_expect_lt(sl_output_prepare_dir(under, 1), 0);
  free(under);
  free(f);
  rm_dir(base);
}

/* -------------------------------------------------------- writer cycle */

static void check_bits(const char *field, double expect, long row, int col)
{
  char *end;
  double v = strtod(field, &end);
  cr_assert(end != field, "row %ld col %d: '%s' does not parse", row, col, field);
  cr_assert(memcmp(&v, &expect, sizeof v) == 0, "row %ld col %d: read %.17g, wrote %.17g",
            row, col, v, expect);
}

Test(output, full_cycle_round_trips)
{
  char *dir = make_tmpdir();
  sl_params p = test_params();
  cr_assert_eq(sl_output_prepare_dir(dir, 0), SL_OK);
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, dir, &p), SL_OK, "%s", sl_error_message());
  cr_expect(exists(dir, "deck.ini") && !exists(dir, "deck.ini.tmp"));
  cr_expect(exists(dir, "profiles.csv.tmp") && !exists(dir, "profiles.csv"));

  for (int k = 0; k < 3; k++) {
    cols cc;
    sl_snapshot s = snap(&cc, p.cells, k, p.t_out[k]);
    sl_obs o = obs_for(p.t_out[k]);
    if (k == 1) o.w = NAN;
    cr_assert_eq(sl_writer_snapshot(w, &s, &o), SL_OK, "%s", sl_error_message());
    cols_free(&cc);
  }
  sl_run_info in = ok_info();
  cr_assert_eq(sl_writer_finish(w, &p, &in), SL_OK, "%s", sl_error_message());
  cr_expect_eq(sl_writer_finish(w, &p, &in), SL_ERR_INVALID);
  sl_writer_destroy(&w);
  cr_expect_null(w);

  const char *tmps[] = {"deck.ini.tmp", "profiles.csv.tmp", "series.csv.tmp",
                        "summary.json.tmp"};
  for (int i = 0; i < 4; i++) cr_expect(!exists(dir, tmps[i]), "%s left behind", tmps[i]);

  /* profiles.csv: header, cells x snapshots rows, every number bit-exact. */
  char *text = slurp(dir, "profiles.csv");
  char *save = NULL, *line = strtok_r(text, "\n", &save);
  cr_assert_str_eq(line, "t_s,x_m,h_m,delta_m,us_m,p_Pa");
  long row = 0;
  while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
    long k = row / p.cells, i = row % p.cells;
    cr_assert_lt(k, 3, "too many rows");
    char *s2 = NULL, *f = strtok_r(line, ",", &s2);
    int col = 0;
    for (; f; f = strtok_r(NULL, ",", &s2), col++) {
      cr_assert_lt(col, 6);
      double e = col == 0 ? p.t_out[k] : val(i, (int)k, col - 1);
      if (col == 3 && i == 0) e = 0.0;
      if (col == 3 && i == 1) e = -0.0;
      check_bits(f, e, row, col);
    }
    cr_assert_eq(col, 6, "row %ld has %d fields", row, col);
    row++;
  }
  cr_expect_eq(row, 3 * p.cells);
  free(text);

  text = slurp(dir, "series.csv");
  save = NULL;
  line = strtok_r(text, "\n", &save);
  cr_assert_str_eq(line, "t_s,w_m,x_dip_m,h_dip_m,x_bump_m,h_bump_m,delta_max_m,volume_m2");
  row = 0;
  while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
    sl_obs o = obs_for(p.t_out[row]);
    double e[8] = {o.t, o.w, o.x_dip, o.h_dip, o.x_bump, o.h_bump, o.delta_max, o.volume};
    /* fields split by hand: strtok_r would skip the empty one */
    char *f = line;
    int col = 0;
    for (char *c; f; f = c ? c + 1 : NULL, col++) {
      if ((c = strchr(f, ','))) *c = '\0';
      if (row == 1 && col == 1)
        cr_expect(f[0] == '\0', "an undefined (NaN) width written as '%s', not empty", f);
      else
        check_bits(f, e[col], row, col);
    }
    cr_expect_eq(col, 8, "series row %ld has %d fields", row, col);
    row++;
  }
  cr_expect_eq(row, 3);
  free(text);

  text = slurp(dir, "summary.json");
  cJSON *j = cJSON_Parse(text);
  cr_assert_not_null(j, "summary.json does not parse:\n%s", text);
  cr_expect_str_eq(cJSON_GetObjectItem(j, "status")->valuestring, "ok");
  cr_expect(cJSON_IsNull(cJSON_GetObjectItem(j, "message")));
  cr_expect_str_eq(cJSON_GetObjectItem(j, "version")->valuestring, SL_VERSION);
  cr_expect_str_eq(cJSON_GetObjectItem(j, "deck")->valuestring, "inputs/test.deck");
  cr_expect_null(cJSON_GetObjectItem(j, "cvode_flag"));
  cJSON *sol = cJSON_GetObjectItem(j, "solver");
  cr_assert_not_null(sol);
  cr_expect_eq(cJSON_GetObjectItem(sol, "steps")->valuedouble, 417.0);
  cr_expect_eq(cJSON_GetObjectItem(sol, "krylov_per_newton")->valuedouble, 2.5);
  cr_expect_eq(cJSON_GetObjectItem(sol, "first_step_s")->valuedouble, 1.25e-9);
  cJSON *par = cJSON_GetObjectItem(j, "parameters");
  cr_expect_eq(cJSON_GetObjectItem(par, "h1_m")->valuedouble, p.h1);
  cr_expect_eq(cJSON_GetObjectItem(par, "eta_Pa_s")->valuedouble, p.eta);
  cr_expect_eq(cJSON_GetObjectItem(par, "h0_m")->valuedouble, p.h1 + 0.5 * p.h2);
  cr_expect_str_eq(cJSON_GetObjectItem(par, "substrate")->valuestring, "elastic");
  cJSON *grid = cJSON_GetObjectItem(j, "grid");
  cr_expect_eq(cJSON_GetObjectItem(grid, "cells")->valuedouble, 37.0);
  cr_expect_eq(cJSON_GetObjectItem(grid, "dx_m")->valuedouble, (p.xmax - p.xmin) / 37.0);
  cJSON *times = cJSON_GetObjectItem(j, "output_times_s");
  cr_expect_eq(cJSON_GetArraySize(times), 3);
  cr_expect_eq(cJSON_GetArrayItem(times, 2)->valuedouble, 150.0);
  cr_expect_eq(cJSON_GetObjectItem(j, "peak_rss_kB")->valuedouble, 12345.0);
  cJSON_Delete(j);
  free(text);
  rm_dir(dir);
}

Test(output, failed_run_with_nan_stats_gives_valid_json)
{
  char *dir = make_tmpdir();
  sl_params p = test_params();
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, dir, &p), SL_OK, "%s", sl_error_message());
  sl_run_info in = ok_info();
  in.status = "failed";
  in.message = "CVODE failed at t = 3.2 s: \"convergence\"";
  in.cvode_flag = -4;
  in.cvode_flag_name = "CV_CONV_FAILURE";
  in.t_reached_s = NAN;
  in.wall_s = INFINITY;
  in.stats.first_step_s = NAN;
  in.stats.last_step_s = -INFINITY;
  in.stats.newton_iters = 0; /* krylov_per_newton undefined */
  cr_assert_eq(sl_writer_finish(w, &p, &in), SL_OK, "%s", sl_error_message());
  sl_writer_destroy(&w);
  char *text = slurp(dir, "summary.json");
  cr_expect(strstr(text, "nan") == NULL && strstr(text, "inf") == NULL, "%s", text);
  cJSON *j = cJSON_Parse(text);
  cr_assert_not_null(j, "summary.json does not parse:\n%s", text);
  cr_expect_str_eq(cJSON_GetObjectItem(j, "status")->valuestring, "failed");
  cr_expect_str_eq(cJSON_GetObjectItem(j, "message")->valuestring, in.message);
  cr_expect_eq(cJSON_GetObjectItem(j, "cvode_flag")->valuedouble, -4.0);
  cr_expect_str_eq(cJSON_GetObjectItem(j, "cvode_flag_name")->valuestring, "CV_CONV_FAILURE");
  cr_expect(cJSON_IsNull(cJSON_GetObjectItem(j, "t_reached_s")));
  cr_expect(cJSON_IsNull(cJSON_GetObjectItem(j, "wall_s")));
  cJSON *sol = cJSON_GetObjectItem(j, "solver");
  cr_expect(cJSON_IsNull(cJSON_GetObjectItem(sol, "first_step_s")));
  cr_expect(cJSON_IsNull(cJSON_GetObjectItem(sol, "last_step_s")));
  cr_expect(cJSON_IsNull(cJSON_GetObjectItem(sol, "krylov_per_newton")));
  cr_expect_eq(cJSON_GetObjectItem(sol, "steps")->valuedouble, 417.0);
  /* Header-only CSVs are still renamed into place. */
  char *prof = slurp(dir, "profiles.csv");
  cr_expect_str_eq(prof, "t_s,x_m,h_m,delta_m,us_m,p_Pa\n");
  free(prof);
  cJSON_Delete(j);
  free(text);
  rm_dir(dir);
}

Test(output, linear_command_has_no_solver_object)
{
  char *dir = make_tmpdir();
  sl_params p = test_params();
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, dir, &p), SL_OK, "%s", sl_error_message());
  sl_run_info in = ok_info();
  in.command = "linear";
  in.has_stats = 0;
  cr_assert_eq(sl_writer_finish(w, &p, &in), SL_OK, "%s", sl_error_message());
  sl_writer_destroy(&w);
  char *text = slurp(dir, "summary.json");
  cJSON *j = cJSON_Parse(text);
  cr_assert_not_null(j);
  cr_expect_null(cJSON_GetObjectItem(j, "solver"));
  cr_expect_str_eq(cJSON_GetObjectItem(j, "command")->valuestring, "linear");
  cJSON_Delete(j);
  free(text);
  rm_dir(dir);
}

Test(output, destroy_without_finish_leaves_no_csv)
{
  char *dir = make_tmpdir();
  sl_params p = test_params();
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, dir, &p), SL_OK, "%s", sl_error_message());
  cols cc;
  sl_snapshot s = snap(&cc, p.cells, 0, 1.5);
  sl_obs o = obs_for(1.5);
  cr_assert_eq(sl_writer_snapshot(w, &s, &o), SL_OK);
  cols_free(&cc);
  sl_writer_destroy(&w);
  cr_expect_null(w);
  sl_writer_destroy(&w); /* NULL is accepted */
  cr_expect(!exists(dir, "profiles.csv") && !exists(dir, "profiles.csv.tmp"));
  cr_expect(!exists(dir, "series.csv") && !exists(dir, "series.csv.tmp"));
  cr_expect(!exists(dir, "summary.json") && !exists(dir, "summary.json.tmp"));
  rm_dir(dir);
}

Test(output, force_keeps_old_files_until_replaced)
{
  char *dir = make_tmpdir();
  put(dir, "profiles.csv", "OLD PROFILES\n");
  put(dir, "summary.json", "{\"status\": \"old\"}\n");
  cr_expect_eq(sl_output_prepare_dir(dir, 0), SL_ERR_EXISTS);
  cr_assert_eq(sl_output_prepare_dir(dir, 1), SL_OK);
  sl_params p = test_params();
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, dir, &p), SL_OK, "%s", sl_error_message());
  cols cc;
  sl_snapshot s = snap(&cc, p.cells, 0, 1.5);
  sl_obs o = obs_for(1.5);
  cr_assert_eq(sl_writer_snapshot(w, &s, &o), SL_OK);
  cols_free(&cc);
  sl_writer_destroy(&w);
  char *t = slurp(dir, "profiles.csv");
  cr_expect_str_eq(t, "OLD PROFILES\n");
  free(t);
  t = slurp(dir, "summary.json");
  cr_expect_str_eq(t, "{\"status\": \"old\"}\n");
  free(t);
  cr_expect(!exists(dir, "profiles.csv.tmp"));
  rm_dir(dir);
}

Test(output, misuse_is_refused)
{
  char *dir = make_tmpdir();
  sl_params p = test_params();
  sl_writer *w = NULL;
  cr_expect_eq(sl_writer_open(&w, NULL, &p), SL_ERR_INVALID);
  char *missing = join(dir, "no/such/dir");
  cr_expect_eq(sl_writer_open(&w, missing, &p), SL_ERR_IO);
  cr_expect(strstr(sl_error_message(), missing) != NULL, "message: %s", sl_error_message());
  cr_expect_null(w);
  free(missing);
  cr_assert_eq(sl_writer_open(&w, dir, &p), SL_OK);
  sl_run_info in = ok_info();
  cr_assert_eq(sl_writer_finish(w, &p, &in), SL_OK);
  cols cc;
  sl_snapshot s = snap(&cc, p.cells, 0, 1.5);
  sl_obs o = obs_for(1.5);
  cr_expect_eq(sl_writer_snapshot(w, &s, &o), SL_ERR_INVALID);
  cols_free(&cc);
  sl_writer_destroy(&w);
  rm_dir(dir);
}
