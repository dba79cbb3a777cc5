/*
 * test_output.c - the output directory and its files: the %.17g formatter
 * against snprintf, sl_outdir_open refusals and its lock (a second process
 * is refused and touches nothing), a whole writer cycle read back bit for
 * bit, the contract of sl_output.h (summary.json "running" before anything
 * else, previous results removed, no write through a symbolic link, a
 * failed write or rename ends in "failed" with the completed output times
 * kept), the crash paths (destroy without finish), JSON without NaN and
 * valid UTF-8 for any path, default directory names and printable paths.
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

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_output.h"
#include "sl_text.h"
#include "support.h"

/* ------------------------------------------------------------- helpers */

static int exists(const char *dir, const char *name)
{
  char *p = join(dir, name);
  struct stat st;
  int r = stat(p, &st) == 0;
  free(p);
  return r;
}

/* This file's slurp(dir, name): the file name in dir, which must exist. */
static char *slurp_in(const char *dir, const char *name)
{
  char *p = join(dir, name);
  char *s = slurp(p);
  cr_assert(s, "cannot open %s", p);
  free(p);
  return s;
}
#define slurp(dir, name) slurp_in(dir, name)

static void put(const char *dir, const char *name, const char *text)
{
  char *p = join(dir, name);
  FILE *f = fopen(p, "w");
  cr_assert(f);
  fputs(text, f);
  fclose(f);
  free(p);
}

/* Remove dir and everything in it, then free the name. */
static void rm_dir(char *dir) { rm_tmpdir(dir); }

/* The names in dir, sorted, one string "a b c" (no "." and ".."). */
static char *listing(const char *dir)
{
  char names[64][256];
  int n = 0;
  DIR *d = opendir(dir);
  cr_assert(d, "cannot open %s", dir);
  struct dirent *e;
  while ((e = readdir(d)) && n < 64)
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
      snprintf(names[n++], sizeof names[0], "%s", e->d_name);
  closedir(d);
  qsort(names, (size_t)n, sizeof names[0], (int (*)(const void *, const void *))strcmp);
  char *out = calloc(1, 64 * 257 + 1);
  cr_assert(out);
  for (int i = 0; i < n; i++) {
    if (i) strcat(out, " ");
    strcat(out, names[i]);
  }
  return out;
}

/* The temporary file of name in dir ("NAME.XXXXXXXX.tmp", malloc'ed), or
 * NULL when there is none. */
static char *tmp_of(const char *dir, const char *name)
{
  DIR *d = opendir(dir);
  cr_assert(d);
  struct dirent *e;
  char *found = NULL;
  size_t k = strlen(name);
  while ((e = readdir(d)))
    if (!strncmp(e->d_name, name, k) && e->d_name[k] == '.' && strlen(e->d_name) == k + 13 &&
        !strcmp(e->d_name + k + 9, ".tmp"))
      found = strdup(e->d_name);
  closedir(d);
  return found;
}

/* No temporary file of any kind in dir. */
static void expect_no_tmp(const char *dir)
{
  DIR *d = opendir(dir);
  cr_assert(d);
  struct dirent *e;
  while ((e = readdir(d))) {
    size_t n = strlen(e->d_name);
    cr_expect(!(n > 4 && !strcmp(e->d_name + n - 4, ".tmp")), "%s/%s left behind", dir, e->d_name);
  }
  closedir(d);
}

/* Open dir as an output directory (cr_assert on failure). */
static sl_outdir *od_open(const char *dir, int force)
{
  sl_outdir *d = NULL;
  cr_assert_eq(sl_outdir_open(&d, dir, force), SL_OK, "%s", sl_error_message());
  return d;
}

/* The "status" of dir/summary.json (a static copy), or "" when none. */
static const char *status_of(const char *dir)
{
  static char st[64];
  st[0] = '\0';
  if (!exists(dir, "summary.json")) return st;
  char *text = slurp(dir, "summary.json");
  cJSON *j = cJSON_Parse(text);
  cr_assert_not_null(j, "summary.json does not parse:\n%s", text);
  cJSON *s = cJSON_GetObjectItem(j, "status");
  cr_assert(cJSON_IsString(s), "%s", text);
  snprintf(st, sizeof st, "%s", s->valuestring);
  cJSON_Delete(j);
  free(text);
  return st;
}

static const double test_times[] = {1.5, 15.0, 150.0};

static sl_params test_params(void)
{
  sl_params p;
  memset(&p, 0, sizeof p);
  p.deck_path = "inputs/test.deck";
  p.initial_file = p.from_dir = "";
  p.h1 = 1.385e-6;
  p.h2 = 2.215e-6;
  p.gamma = 0.0317;
  p.eta = 1.1e4;
  p.substrate = SL_SUBSTRATE_ELASTIC;
  p.mu = 3.3e5;
  p.s0 = 2.2e-6;
  p.poisson = 0.5;
  p.xmin = -2.5e-4;
  p.xmax = 3.5e-4;
  p.cells = 37;
  p.n_outputs = 3;
  p.t_out = test_times;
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
  sl_obs o = {.t = t,
              .w = 1.234e-5,
              .x_dip = -2.5e-5,
              .h_dip = 1.2e-6,
              .x_bump = 2.7e-5,
              .h_bump = 3.7e-6,
              .delta_max = 4.4e-8,
              .volume = 2.1e-9,
              .x_thin_dip = -1.17e-7,
              .thickness_dip = 1.1613e-7,
              .x_thick_bump = NAN,
              .thickness_bump = 2.4417e-7,
              .w_exponent = 0.1837,
              .T_m4 = 6.9984e-29 * t,
              .tau = 0.03 * t,
              .h_d_fixed = 1.1931e-7};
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
  int nb = sl_format_g17(b, v);
  cr_assert(na == nb && strcmp(a, b) == 0, "%%.17g of %a: snprintf '%s', ours '%s'", v, a, b);
}

Test(output, g17_special_values)
{
  double sp[] = {0.0,
                 -0.0,
                 1.0,
                 -1.0,
                 0.1,
                 0.5,
                 1e16,
                 1e16 + 2,
                 1e17,
                 1e-4,
                 9.9999999999999991e-5,
                 1e-5,
                 DBL_MAX,
                 -DBL_MAX,
                 DBL_MIN,
                 DBL_TRUE_MIN,
                 4.9e-324,
                 2.2250738585072009e-308,
                 INFINITY,
                 -INFINITY,
                 NAN,
                 123456789012345678.0,
                 0.30000000000000004,
                 99999999999999999.0,
                 9.9999999999999995e22,
                 1e23,
                 5e-324,
                 1e308};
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
          sl_format_g17_fast() ? "active" : "OFF (everything via snprintf)");
  for (long i = 0; i < 4000000; i++) {
    uint64_t r = next();
    double v;
    switch (i % 4) {
    case 0:
      memcpy(&v, &r, sizeof v);
      break;
    case 1:
      v = ldexp((double)(r >> 11), -53) * pow(10.0, (double)(int)(next() % 61) - 30);
      if (r & 1) v = -v;
      break;
    case 2:
      v = ldexp((double)(r >> 11), -53) * 1e-6 * ((r & 1) ? -1.0 : 1.0);
      break;
    default:
      v = ldexp((double)(r >> 11), -53 + (int)(next() % 30));
      break;
    }
    check_fmt(v);
  }
}

/* The significant digits of a %g text (sign, point and exponent left out). */
static int sig_digits(const char *t)
{
  int n = 0, lead = 1;
  for (const char *c = t; *c && *c != 'e'; c++) {
    if (*c < '0' || *c > '9') continue;
    if (lead && *c == '0') continue;
    lead = 0;
    n++;
  }
  return n;
}

/* The text reads back as v (the sign of zero too), has at most 17 digits,
 * and no precision below it (down to 15) would have read back. */
static void check_shortest(double v)
{
  char t[SL_FORMAT_SHORT_CAP];
  int n = sl_format_shortest(t, v);
  cr_assert(n > 0 && (size_t)n == strlen(t), "length %d of '%s'", n, t);
  double back = strtod(t, NULL);
  cr_assert(back == v && signbit(back) == signbit(v), "'%s' reads back as %a, not %a", t, back,
            v);
  int d = sig_digits(t);
  cr_assert(d <= 17, "'%s': %d digits", t, d);
  for (int prec = 15; prec < d; prec++) {
    char s[40];
    snprintf(s, sizeof s, "%.*g", prec, v);
    cr_assert(strtod(s, NULL) != v, "'%s' (%d digits) also reads back as %a, ours is '%s'", s,
              prec, v, t);
  }
}

Test(output, shortest_round_trips_hostile_values)
{
  static const struct {
    double v;
    const char *want;
  } c[] = {
      {6e-08, "6e-08"},   /* the manifest's 5.9999999999999995e-08 */
      {0.1 + 0.2, "0.30000000000000004"},
      {1e300, "1e+300"},
      {-0.0, "-0"},
      {0.0, "0"},
      {2500000.0, "2500000"},
      {1.2e-07, "1.2e-07"},
      {1e-6 / 1e9, "9.999999999999999e-16"}, /* atol = 1e-6 nm: a double below 1e-15 */
      {DBL_MAX, "1.7976931348623157e+308"},
      {INFINITY, "inf"},
      {-INFINITY, "-inf"},
  };
  for (size_t i = 0; i < sizeof c / sizeof *c; i++) {
    char t[SL_FORMAT_SHORT_CAP];
    sl_format_shortest(t, c[i].v);
    cr_expect_str_eq(t, c[i].want, "%a", c[i].v);
    if (isfinite(c[i].v)) check_shortest(c[i].v);
  }
  char t[SL_FORMAT_SHORT_CAP];
  sl_format_shortest(t, NAN);
  cr_expect(strstr(t, "nan") != NULL, "NaN as '%s'", t);
  /* denormals, the smallest normal and their neighbours */
  double sub[] = {DBL_TRUE_MIN, 2 * DBL_TRUE_MIN, DBL_MIN, nextafter(DBL_MIN, 0.0),
                  2.2250738585072009e-308, 1e-310, -3.7e-320};
  for (size_t i = 0; i < sizeof sub / sizeof *sub; i++) check_shortest(sub[i]);
  for (int e = -323; e <= 308; e++) {
    char s[16];
    snprintf(s, sizeof s, "1e%d", e);
    double v = strtod(s, NULL);
    check_shortest(v);
    check_shortest(nextafter(v, 0.0));
    check_shortest(-nextafter(v, INFINITY));
  }
  for (long i = 0; i < 200000; i++) {
    uint64_t r = next();
    double v;
    memcpy(&v, &r, sizeof v);
    if (isfinite(v)) check_shortest(v);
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
    sl_outdir *od = od_open(dir, 0);
    sl_writer *w = NULL;
    cr_assert_eq(sl_writer_open(&w, od, &p, "run"), SL_OK, "%s", sl_error_message());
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
      fprintf(stderr,
              "output: back to back, 6 x 16384-cell snapshots + finish: %.1f ms "
              "(%.2f ms per snapshot, finish incl. fsync %.1f ms)\n",
              (t2 - t0) * 1e3, (t2 - t0 - (t2 - t1)) / 6 * 1e3, (t2 - t1) * 1e3);
    else
      fprintf(stderr,
              "output: with solver work between, caller waits %.2f ms in 6 "
              "snapshot calls + %.1f ms in finish\n",
              in_calls * 1e3, (t2 - t1) * 1e3);
    sl_writer_destroy(&w);
    sl_outdir_close(&od);
    rm_dir(dir);
  }
  cols_free(&cc);
}

/* ------------------------------------------------------ the directory */

/* sl_outdir_open must succeed; then close it (the lock file goes too). */
static void open_close(const char *dir, int force)
{
  sl_outdir *d = NULL;
  cr_expect_eq(sl_outdir_open(&d, dir, force), SL_OK, "%s: %s", dir, sl_error_message());
  sl_outdir_close(&d);
  cr_expect_null(d);
}

Test(output, outdir_accepts_missing_and_empty)
{
  char *base = make_tmpdir();
  open_close(base, 0);
  cr_expect(!exists(base, ".lock"), "the lock file stays after close");
  char *a = join(base, "a"), *ab = join(a, "b"), *abc = join(ab, "c");
  open_close(abc, 0);
  struct stat st;
  cr_expect(stat(abc, &st) == 0 && S_ISDIR(st.st_mode));
  char *slash = join(base, "d/");
  open_close(slash, 0);
  /* a lock file left by a process killed with -9 is not "content" */
  char *lk = join(abc, ".lock");
  put(abc, ".lock", "12345\n");
  open_close(abc, 0);
  rmdir(slash);
  rmdir(abc);
  rmdir(ab);
  rmdir(a);
  free(lk);
  free(slash);
  free(abc);
  free(ab);
  free(a);
  sl_outdir_close(NULL);
  rm_dir(base);
}

/* Issue 21.14: sl_outdir_close_unused removes what open created (a, a/b,
 * a/b/c) while it is empty; the base, a directory that was there, and one
 * that got a file stay. */
Test(output, outdir_close_unused_removes_only_empty_created_directories)
{
  char *base = make_tmpdir();
  char *a = join(base, "a"), *ab = join(a, "b"), *abc = join(ab, "c"), *slash = join(base, "d/");
  sl_outdir *d = NULL;
  struct stat st;
  cr_assert_eq(sl_outdir_open(&d, abc, 0), SL_OK, "%s", sl_error_message());
  sl_outdir_close_unused(&d);
  cr_expect_null(d);
  cr_expect(stat(a, &st) != 0 && errno == ENOENT, "an empty created directory stays");
  cr_expect(stat(base, &st) == 0 && S_ISDIR(st.st_mode));
  cr_assert_eq(sl_outdir_open(&d, slash, 0), SL_OK, "%s", sl_error_message());
  sl_outdir_close_unused(&d);
  cr_expect(!exists(base, "d"), "an empty created d/ stays");
  cr_assert_eq(mkdir(a, 0755), 0);
  cr_assert_eq(sl_outdir_open(&d, abc, 0), SL_OK, "%s", sl_error_message());
  sl_outdir_close_unused(&d);
  cr_expect(stat(a, &st) == 0 && stat(ab, &st) != 0, "a/ was there, a/b was created");
  cr_assert_eq(sl_outdir_open(&d, abc, 0), SL_OK, "%s", sl_error_message());
  put(abc, "kept.txt", "x\n");
  sl_outdir_close_unused(&d);
  cr_expect(exists(abc, "kept.txt") && !exists(abc, ".lock"));
  sl_outdir_close_unused(NULL);
  char *kept = join(abc, "kept.txt");
  unlink(kept);
  rmdir(abc);
  rmdir(ab);
  rmdir(a);
  free(kept);
  free(slash);
  free(abc);
  free(ab);
  free(a);
  rm_dir(base);
}

Test(output, outdir_refuses_non_empty_without_force)
{
  char *base = make_tmpdir();
  put(base, "other.txt", "keep me\n");
  sl_error_clear();
  sl_outdir *d = NULL;
  cr_expect_eq(sl_outdir_open(&d, base, 0), SL_ERR_EXISTS);
  cr_expect_null(d);
  cr_expect(strstr(sl_error_message(), base) != NULL, "message: %s", sl_error_message());
  cr_expect(strstr(sl_error_message(), "--force") != NULL, "message: %s", sl_error_message());
  char *l = listing(base);
  cr_expect_str_eq(l, "other.txt", "the refused directory was touched: %s", l);
  free(l);
  open_close(base, 1);
  char *s = slurp(base, "other.txt");
  cr_expect_str_eq(s, "keep me\n");
  free(s);
  rm_dir(base);
}

Test(output, outdir_refuses_regular_file_even_with_force)
{
  char *base = make_tmpdir();
  put(base, "other.txt", "x");
  char *f = join(base, "other.txt");
  sl_outdir *d = NULL;
  /* a command-line problem (exit 2), not an I/O failure */
  cr_expect_eq(sl_outdir_open(&d, f, 0), SL_ERR_USAGE);
  cr_expect_eq(sl_outdir_open(&d, f, 1), SL_ERR_USAGE);
  cr_expect(strstr(sl_error_message(), f) != NULL, "message: %s", sl_error_message());
  cr_expect_eq(sl_outdir_open(&d, "", 1), SL_ERR_USAGE);
  char *under = join(f, "sub");
  cr_expect_lt(sl_outdir_open(&d, under, 1), 0);
  cr_expect_null(d);
  free(under);
  free(f);
  rm_dir(base);
}

/* A second process that opens a locked directory fails at once, names the
 * holder's pid, and leaves the directory as it was (fcntl locks belong to a
 * process, so the second opener must be another one: a child). */
Test(output, outdir_lock_refuses_a_second_process)
{
  char *base = make_tmpdir();
  put(base, "summary.json", "{\"status\": \"ok\"}\n");
  sl_outdir *d = od_open(base, 1);
  char *before = listing(base);
  cr_expect_str_eq(before, ".lock summary.json");
  int fds[2];
  cr_assert_eq(pipe(fds), 0);
  pid_t pid = fork();
  cr_assert(pid >= 0);
  if (pid == 0) {
    close(fds[0]);
    sl_outdir *d2 = NULL;
    int rc = sl_outdir_open(&d2, base, 1);
    const char *m = sl_error_message();
    if (write(fds[1], m, strlen(m)) < 0) _exit(99);
    _exit(rc == SL_ERR_IO && d2 == NULL ? 0 : 1);
  }
  close(fds[1]);
  char msg[2048] = {0};
  ssize_t got = read(fds[0], msg, sizeof msg - 1);
  close(fds[0]);
  int st;
  cr_assert_eq(waitpid(pid, &st, 0), pid);
  cr_expect(WIFEXITED(st) && WEXITSTATUS(st) == 0, "second open did not fail with SL_ERR_IO: %s",
            msg);
  char want[64];
  snprintf(want, sizeof want, "is in use by process %ld", (long)getpid());
  cr_expect(got > 0 && strstr(msg, want) && strstr(msg, base), "message: %s", msg);
  char *after = listing(base);
  cr_expect_str_eq(after, before);
  char *t = slurp(base, "summary.json");
  cr_expect_str_eq(t, "{\"status\": \"ok\"}\n");
  free(t);
  /* released: the next process gets it */
  sl_outdir_close(&d);
  pid = fork();
  cr_assert(pid >= 0);
  if (pid == 0) {
    sl_outdir *d2 = NULL;
    int rc = sl_outdir_open(&d2, base, 1);
    sl_outdir_close(&d2);
    _exit(rc == SL_OK ? 0 : 1);
  }
  cr_assert_eq(waitpid(pid, &st, 0), pid);
  cr_expect(WIFEXITED(st) && WEXITSTATUS(st) == 0, "the released directory stays locked");
  free(before);
  free(after);
  rm_dir(base);
}

Test(output, outdir_lock_file_never_follows_a_link)
{
  char *base = make_tmpdir();
  char *out = join(base, "out"), *victim = join(base, "victim");
  cr_assert_eq(mkdir(out, 0755), 0);
  put(base, "victim", "precious\n");
  char *lk = join(out, ".lock");
  cr_assert_eq(symlink(victim, lk), 0);
  sl_outdir *d = NULL;
  cr_expect_eq(sl_outdir_open(&d, out, 1), SL_ERR_IO);
  cr_expect(strstr(sl_error_message(), "symbolic link"), "message: %s", sl_error_message());
  char *t = slurp(base, "victim");
  cr_expect_str_eq(t, "precious\n");
  free(t);
  unlink(lk);
  free(lk);
  free(victim);
  free(out);
  rm_dir(base);
}

/* -------------------------------------------------------- writer cycle */

static void check_bits(const char *field, double expect, long row, int col)
{
  char *end;
  double v = strtod(field, &end);
  cr_assert(end != field, "row %ld col %d: '%s' does not parse", row, col, field);
  cr_assert(memcmp(&v, &expect, sizeof v) == 0, "row %ld col %d: read %.17g, wrote %.17g", row, col,
            v, expect);
}

Test(output, full_cycle_round_trips)
{
  char *dir = make_tmpdir();
  sl_params p = test_params();
  sl_outdir *od = od_open(dir, 0);
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, od, &p, "run"), SL_OK, "%s", sl_error_message());
  cr_expect(exists(dir, "deck.ini"));
  char *t1 = tmp_of(dir, "profiles.csv"), *t2 = tmp_of(dir, "profiles.csv");
  cr_expect(t1 && !exists(dir, "profiles.csv"));
  free(t1);
  free(t2);
  t1 = tmp_of(dir, "deck.ini");
  cr_expect_null(t1, "deck.ini's temporary file %s left", t1);
  free(t1);
  cr_expect_str_eq(status_of(dir), "running");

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
  sl_outdir_close(&od);
  char *l = listing(dir);
  cr_expect_str_eq(l, "deck.ini profiles.csv series.csv summary.json");
  free(l);

  /* profiles.csv: header, cells x snapshots rows, every number bit-exact;
   * the blocks apart by exactly two empty lines ("\n\n\n" twice, never
   * four newlines), nothing after the last. */
  char *text = slurp(dir, "profiles.csv");
  long seps = 0;
  for (const char *c = text; (c = strstr(c, "\n\n\n")); c++) seps++;
  cr_expect_eq(seps, 2, "%ld block separators", seps);
  cr_expect_null(strstr(text, "\n\n\n\n"));
  cr_expect(text[strlen(text) - 1] == '\n' && text[strlen(text) - 2] != '\n');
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
  cr_assert_str_eq(line, "t_s,w_m,x_dip_m,h_dip_m,x_bump_m,h_bump_m,delta_max_m,volume_m2,"
                         "T_m4,tau,w_exponent,x_thin_dip_m,thickness_dip_m,x_thick_bump_m,"
                         "thickness_bump_m,h_d_fixed_m");
  row = 0;
  while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
    sl_obs o = obs_for(p.t_out[row]);
    double e[16] = {o.t,          o.w,          o.x_dip,         o.h_dip,        o.x_bump,
                    o.h_bump,     o.delta_max,  o.volume,        o.T_m4,         o.tau,
                    o.w_exponent, o.x_thin_dip, o.thickness_dip, o.x_thick_bump, o.thickness_bump,
                    o.h_d_fixed};
    /* fields split by hand: strtok_r would skip the empty one */
    char *f = line;
    int col = 0;
    for (char *c; f; f = c ? c + 1 : NULL, col++) {
      if ((c = strchr(f, ','))) *c = '\0';
      if ((row == 1 && col == 1) || col == 13)
        cr_expect(f[0] == '\0', "an undefined (NaN) value written as '%s', not empty", f);
      else
        check_bits(f, e[col], row, col);
    }
    cr_expect_eq(col, 16, "series row %ld has %d fields", row, col);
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
  sl_outdir *od = od_open(dir, 0);
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, od, &p, "run"), SL_OK, "%s", sl_error_message());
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
  sl_outdir_close(&od);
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
  sl_outdir *od = od_open(dir, 0);
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, od, &p, "linear"), SL_OK, "%s", sl_error_message());
  sl_run_info in = ok_info();
  in.command = "linear";
  in.has_stats = 0;
  cr_assert_eq(sl_writer_finish(w, &p, &in), SL_OK, "%s", sl_error_message());
  sl_writer_destroy(&w);
  sl_outdir_close(&od);
  char *text = slurp(dir, "summary.json");
  cJSON *j = cJSON_Parse(text);
  cr_assert_not_null(j);
  cr_expect_null(cJSON_GetObjectItem(j, "solver"));
  cr_expect_str_eq(cJSON_GetObjectItem(j, "command")->valuestring, "linear");
  cJSON_Delete(j);
  free(text);
  rm_dir(dir);
}

Test(output, destroy_without_finish_leaves_no_csv_and_says_running)
{
  char *dir = make_tmpdir();
  sl_params p = test_params();
  sl_outdir *od = od_open(dir, 0);
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, od, &p, "run"), SL_OK, "%s", sl_error_message());
  cols cc;
  sl_snapshot s = snap(&cc, p.cells, 0, 1.5);
  sl_obs o = obs_for(1.5);
  cr_assert_eq(sl_writer_snapshot(w, &s, &o), SL_OK);
  cols_free(&cc);
  sl_writer_destroy(&w);
  cr_expect_null(w);
  sl_writer_destroy(&w); /* NULL is accepted */
  sl_outdir_close(&od);
  cr_expect(!exists(dir, "profiles.csv") && !exists(dir, "series.csv"));
  expect_no_tmp(dir);
  /* what a reader finds: incomplete, and said so */
  cr_expect_str_eq(status_of(dir), "running");
  char *l = listing(dir);
  cr_expect_str_eq(l, "deck.ini summary.json");
  free(l);
  rm_dir(dir);
}

/* An old complete result in the directory: the moment the writer opens,
 * summary.json no longer says "ok" and the old profiles, series and deck are
 * gone (a reader never sees the new deck beside the old data), other files
 * stay; the "running" summary already has the new parameters. */
Test(output, force_invalidates_previous_result_first)
{
  char *dir = make_tmpdir();
  put(dir, "profiles.csv", "OLD PROFILES\n");
  put(dir, "series.csv", "OLD SERIES\n");
  put(dir, "deck.ini", "OLD DECK\n");
  put(dir, "summary.json", "{\"status\": \"ok\"}\n");
  put(dir, "other.txt", "keep me\n");
  put(dir, "profiles.csv.tmp", "a stale temporary file of 0.1.0\n");
  put(dir, "series.csv.0123abcd.tmp", "a stale temporary file\n");
  sl_outdir *od = NULL;
  cr_expect_eq(sl_outdir_open(&od, dir, 0), SL_ERR_EXISTS);
  od = od_open(dir, 1);
  sl_params p = test_params();
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, od, &p, "run"), SL_OK, "%s", sl_error_message());
  char *text = slurp(dir, "summary.json");
  cJSON *j = cJSON_Parse(text);
  cr_assert_not_null(j, "%s", text);
  cr_expect_str_eq(cJSON_GetObjectItem(j, "status")->valuestring, "running");
  cr_expect_eq(cJSON_GetObjectItem(j, "pid")->valuedouble, (double)getpid());
  cr_expect_eq(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "parameters"), "h1_m")->valuedouble,
               p.h1);
  cJSON_Delete(j);
  free(text);
  cr_expect(!exists(dir, "profiles.csv") && !exists(dir, "series.csv"));
  cr_expect(!exists(dir, "profiles.csv.tmp") && !exists(dir, "series.csv.0123abcd.tmp"));
  char *deck = slurp(dir, "deck.ini");
  cr_expect(strstr(deck, "1.385e-06 m"), "deck.ini is not the new deck:\n%s", deck);
  free(deck);
  char *t = slurp(dir, "other.txt");
  cr_expect_str_eq(t, "keep me\n");
  free(t);
  sl_writer_destroy(&w);
  sl_outdir_close(&od);
  rm_dir(dir);
}

/* Planted links (where the temporary names of 0.1.0 were, and at a final
 * name, one dangling): nothing is written through them, nothing outside
 * the directory appears, and the results are regular files. */
Test(output, symbolic_links_are_never_followed)
{
  char *base = make_tmpdir();
  char *dir = join(base, "out"), *victim = join(base, "victim"), *nowhere = join(base, "nowhere");
  cr_assert_eq(mkdir(dir, 0755), 0);
  put(base, "victim", "precious\n");
  const char *links[] = {"profiles.csv.tmp", "series.csv.tmp", "summary.json.tmp", "deck.ini"};
  for (int i = 0; i < 4; i++) {
    char *l = join(dir, links[i]);
    cr_assert_eq(symlink(i == 1 ? nowhere : victim, l), 0);
    free(l);
  }
  char *sj = join(dir, "summary.json");
  cr_assert_eq(symlink(victim, sj), 0);
  sl_outdir *od = od_open(dir, 1);
  sl_params p = test_params();
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, od, &p, "run"), SL_OK, "%s", sl_error_message());
  cols cc;
  sl_snapshot s = snap(&cc, p.cells, 0, 1.5);
  sl_obs o = obs_for(1.5);
  cr_assert_eq(sl_writer_snapshot(w, &s, &o), SL_OK);
  cols_free(&cc);
  sl_run_info in = ok_info();
  cr_assert_eq(sl_writer_finish(w, &p, &in), SL_OK, "%s", sl_error_message());
  sl_writer_destroy(&w);
  sl_outdir_close(&od);
  char *t = slurp(base, "victim");
  cr_expect_str_eq(t, "precious\n");
  free(t);
  cr_expect(!exists(base, "nowhere"), "a file was created through a dangling link");
  const char *fin[] = {"profiles.csv", "series.csv", "summary.json", "deck.ini"};
  for (int i = 0; i < 4; i++) {
    char *f = join(dir, fin[i]);
    struct stat st;
    cr_expect(lstat(f, &st) == 0 && S_ISREG(st.st_mode), "%s is not a regular file", f);
    free(f);
  }
  cr_expect_str_eq(status_of(dir), "ok");
  free(sj);
  free(nowhere);
  free(victim);
  free(dir);
  rm_dir(base);
}

/* A rename that fails at the end (a directory sits where profiles.csv goes):
 * summary.json says "failed" and why, never "ok". */
Test(output, failed_rename_leaves_failed_summary)
{
  char *dir = make_tmpdir();
  sl_params p = test_params();
  sl_outdir *od = od_open(dir, 0);
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, od, &p, "run"), SL_OK, "%s", sl_error_message());
  cols cc;
  sl_snapshot s = snap(&cc, p.cells, 0, 1.5);
  sl_obs o = obs_for(1.5);
  cr_assert_eq(sl_writer_snapshot(w, &s, &o), SL_OK);
  cols_free(&cc);
  char *blocker = join(dir, "profiles.csv");
  cr_assert_eq(mkdir(blocker, 0755), 0);
  put(blocker, "x", "x");
  sl_run_info in = ok_info();
  cr_expect_eq(sl_writer_finish(w, &p, &in), SL_ERR_IO);
  cr_expect(strstr(sl_error_message(), "rename"), "message: %s", sl_error_message());
  sl_writer_destroy(&w);
  sl_outdir_close(&od);
  char *text = slurp(dir, "summary.json");
  cJSON *j = cJSON_Parse(text);
  cr_assert_not_null(j, "%s", text);
  cr_expect_str_eq(cJSON_GetObjectItem(j, "status")->valuestring, "failed");
  cr_expect(strstr(cJSON_GetObjectItem(j, "message")->valuestring, "profiles.csv"), "%s", text);
  cJSON_Delete(j);
  free(text);
  expect_no_tmp(dir);
  free(blocker);
  rm_dir(dir);
}

/* A file that cannot grow (RLIMIT_FSIZE in a child, as a full disk would
 * do): the snapshot fails with SL_ERR_IO, finish keeps the complete output
 * times (the partial one is cut off) and summary.json says "failed" with the
 * reason.  47 cells make about 5.5 kB a snapshot; the limit lets 3 through. */
Test(output, write_failure_keeps_completed_times_and_says_failed)
{
  char *dir = make_tmpdir();
  sl_params p = test_params();
  p.cells = 47;
  long limit = 0;
  pid_t pid = fork();
  cr_assert(pid >= 0);
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    sl_outdir *od = NULL;
    if (sl_outdir_open(&od, dir, 0) != SL_OK) _exit(10);
    sl_writer *w = NULL;
    if (sl_writer_open(&w, od, &p, "run") != SL_OK) _exit(11);
    cols cc;
    sl_snapshot s = snap(&cc, p.cells, 0, 1.5);
    /* the size of one profiles.csv snapshot, measured on the first */
    char *tn = tmp_of(dir, "profiles.csv"), *tp = join(dir, tn);
    struct stat st0, st1;
    if (stat(tp, &st0) != 0) _exit(12);
    sl_obs o = obs_for(1.5);
    if (sl_writer_snapshot(w, &s, &o) != SL_OK) _exit(13);
    if (stat(tp, &st1) != 0) _exit(14);
    limit = (long)(st0.st_size + 3.5 * (double)(st1.st_size - st0.st_size));
    struct rlimit rl = {(rlim_t)limit, (rlim_t)limit};
    if (setrlimit(RLIMIT_FSIZE, &rl) != 0) _exit(15);
    int k = 1, rc = SL_OK;
    for (; k < 10 && (rc = sl_writer_snapshot(w, &s, &o)) == SL_OK; k++) s.t = 1.5 + k;
    if (rc != SL_ERR_IO || k != 3) _exit(16);
    if (!strstr(sl_error_message(), "profiles.csv")) _exit(17);
    sl_run_info in = ok_info();
    if (sl_writer_finish(w, &p, &in) != SL_OK) _exit(18);
    sl_writer_destroy(&w);
    sl_outdir_close(&od);
    cols_free(&cc);
    _exit(0);
  }
  int st;
  cr_assert_eq(waitpid(pid, &st, 0), pid);
  cr_assert(WIFEXITED(st), "the child died of signal %d", WTERMSIG(st));
  cr_assert_eq(WEXITSTATUS(st), 0, "the child failed at step %d", WEXITSTATUS(st));
  char *text = slurp(dir, "summary.json");
  cJSON *j = cJSON_Parse(text);
  cr_assert_not_null(j, "%s", text);
  cr_expect_str_eq(cJSON_GetObjectItem(j, "status")->valuestring, "failed");
  const char *m = cJSON_GetObjectItem(j, "message")->valuestring;
  cr_expect(strstr(m, "File too large") && strstr(m, "3 output times"), "message: %s", m);
  cJSON_Delete(j);
  free(text);
  /* exactly 3 complete snapshots: header + 3 x 47 rows + 2 separators of 2
   * empty lines, 3 series rows */
  char *prof = slurp(dir, "profiles.csv"), *ser = slurp(dir, "series.csv");
  long nl = 0, ns = 0;
  for (char *c = prof; *c; c++) nl += *c == '\n';
  for (char *c = ser; *c; c++) ns += *c == '\n';
  cr_expect_eq(nl, 1 + 3 * 47 + 2 * 2);
  cr_expect(strlen(prof) > 2 && strcmp(prof + strlen(prof) - 2, "\n\n"), "ends with a separator");
  cr_expect_eq(ns, 1 + 3);
  cr_expect(prof[strlen(prof) - 1] == '\n');
  free(prof);
  free(ser);
  expect_no_tmp(dir);
  rm_dir(dir);
}

Test(output, misuse_is_refused)
{
  char *dir = make_tmpdir();
  sl_params p = test_params();
  sl_writer *w = NULL;
  cr_expect_eq(sl_writer_open(&w, NULL, &p, "run"), SL_ERR_INVALID);
  sl_outdir *od = od_open(dir, 0);
  cr_expect_eq(sl_writer_open(&w, od, &p, NULL), SL_ERR_INVALID);
  cr_expect_null(w);
  cr_assert_eq(sl_writer_open(&w, od, &p, "run"), SL_OK);
  sl_run_info in = ok_info();
  cr_assert_eq(sl_writer_finish(w, &p, &in), SL_OK);
  cols cc;
  sl_snapshot s = snap(&cc, p.cells, 0, 1.5);
  sl_obs o = obs_for(1.5);
  cr_expect_eq(sl_writer_snapshot(w, &s, &o), SL_ERR_INVALID);
  cols_free(&cc);
  sl_writer_destroy(&w);
  sl_outdir_close(&od);
  rm_dir(dir);
}

/* ------------------------------------------------- names and printing */

Test(output, default_dir_is_a_safe_subdirectory)
{
  static const struct {
    const char *deck, *suffix, *want;
  } c[] = {
      {"inputs/paper_fig5.deck", "", "output/paper_fig5"},
      {"inputs/paper_fig5.deck", "_linear", "output/paper_fig5_linear"},
      {"..deck", "", "output/_"},
      {"...deck", "", "output/__"},
      {".deck", "", "output/_deck"},
      {"a/b/.hidden.deck", "", "output/_hidden"},
      {"dir/x.y.deck", "", "output/x.y"},
      {"noext", "", "output/noext"},
      {"..", "", "output/_"},
      {"d/..deck", "_linear", "output/__linear"},
      {"e\x1b[2J\n.deck", "", "output/e_[2J_"},
      {"bad\xff\xfe.deck", "", "output/bad__"},
      {"caf\xc3\xa9.deck", "", "output/caf\xc3\xa9"},
      {"\xe2\x80\xae"
       "evil.deck",
       "", "output/_evil"},
      {"dir/.deck", "", "output/_deck"},
  };
  for (size_t i = 0; i < sizeof c / sizeof *c; i++) {
    char out[512];
    cr_expect_eq(sl_output_default_dir(out, sizeof out, c[i].deck, c[i].suffix), SL_OK);
    cr_expect_str_eq(out, c[i].want, "deck '%s'", c[i].deck);
  }
  /* a long name is cut to 200 bytes, not inside a character */
  char longname[600] = "";
  for (int i = 0; i < 150; i++) strcat(longname, "\xc3\xa9");
  strcat(longname, ".deck");
  char out[512];
  cr_expect_eq(sl_output_default_dir(out, sizeof out, longname, "_linear"), SL_OK);
  cr_expect_eq(strlen(out), strlen("output/") + 200 + strlen("_linear"), "%zu", strlen(out));
  char tiny[8];
  cr_expect_eq(sl_output_default_dir(tiny, sizeof tiny, "abcdef.deck", ""), SL_ERR_INVALID);
}

/* A run with --set has a directory of its own: ".key=value" per override,
 * every character outside [A-Za-z0-9._=-] one '_' (blanks dropped), never a
 * '/' or a control byte; a long name cut to SL_OUTPUT_NAME_MAX with a hash. */
Test(output, default_dir_with_sets_is_one_safe_name)
{
  static const struct {
    const char *suffix, *set[3], *want;
  } c[] = {
      {"", {"substrate.mu=10kPa", "film.h2=60 nm"}, "output/paper_fig5.mu=10kPa.h2=60nm"},
      {"_linear", {"substrate.mu=10kPa"}, "output/paper_fig5_linear.mu=10kPa"},
      {"", {"initial.file=../../etc/passwd"}, "output/paper_fig5.file=.._.._etc_passwd"},
      {"", {"film.h2=60 \xc2\xb5m"}, "output/paper_fig5.h2=60_m"},
      {"", {"x.y=\x1b[2J\n"}, "output/paper_fig5.y=__2J_"},
      {"", {"a.b=$(rm -rf ~)", "c.d=`id`;x"}, "output/paper_fig5.b=__rm-rf__.d=_id__x"},
      {"", {"s.k=\xff\xfe", "nodot"}, "output/paper_fig5.k=__.nodot"},
      {"", {"solver.rtol=1.5e-3", " grid.cells = 384 "}, "output/paper_fig5.rtol=1.5e-3.cells=384"},
  };
  for (size_t i = 0; i < sizeof c / sizeof *c; i++) {
    int n = 0;
    while (n < 3 && c[i].set[n]) n++;
    char out[512];
    cr_expect_eq(sl_output_default_dir_set(out, sizeof out, "inputs/paper_fig5.deck", c[i].suffix,
                                           c[i].set, n),
                 SL_OK);
    cr_expect_str_eq(out, c[i].want, "case %zu", i);
  }
  /* no overrides: the deck's own name */
  char out[512];
  cr_expect_eq(sl_output_default_dir_set(out, sizeof out, "a/x.deck", "", NULL, 0), SL_OK);
  cr_expect_str_eq(out, "output/x");

  /* 60 overrides: cut to SL_OUTPUT_NAME_MAX, a hash at the end, the
   * same name for the same overrides and another for one changed late */
  static char vals[60][40];
  const char *sets[60];
  for (int i = 0; i < 60; i++) {
    snprintf(vals[i], sizeof vals[i], "film.h2=%d.25 nm", 100 + i);
    sets[i] = vals[i];
  }
  char a[512], b[512], d[512];
  cr_assert_eq(sl_output_default_dir_set(a, sizeof a, "p.deck", "", sets, 60), SL_OK);
  cr_assert_eq(sl_output_default_dir_set(b, sizeof b, "p.deck", "", sets, 60), SL_OK);
  cr_expect_str_eq(a, b);
  cr_expect_eq(strlen(a), strlen("output/") + SL_OUTPUT_NAME_MAX, "%zu: %s", strlen(a), a);
  const char *h = a + strlen(a) - 17;
  cr_expect(h[0] == '-' && strspn(h + 1, "0123456789abcdef") == 16, "%s", a);
  cr_expect(!strncmp(a, "output/p.h2=100.25nm.h2=101.25nm", 32), "%s", a);
  snprintf(vals[59], sizeof vals[59], "film.h2=7 nm");
  cr_assert_eq(sl_output_default_dir_set(d, sizeof d, "p.deck", "", sets, 60), SL_OK);
  cr_expect_str_neq(a, d, "a change past the cut must change the hash");
  for (const char *q = a + strlen("output/"); *q; q++)
    cr_expect(strchr("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._=-", *q),
              "'%c' in %s", *q, a);
  /* a long UTF-8 stem: cut between characters */
  char longname[600] = "";
  for (int i = 0; i < 150; i++) strcat(longname, "\xc3\xa9");
  strcat(longname, ".deck");
  const char *one[1] = {"substrate.mu=10kPa"};
  cr_assert_eq(sl_output_default_dir_set(d, sizeof d, longname, "", one, 1), SL_OK);
  cr_expect_leq(strlen(d), strlen("output/") + SL_OUTPUT_NAME_MAX, "%zu", strlen(d));
  size_t cut = strlen(d) - 17;
  cr_expect(((unsigned char)d[cut - 1] & 0xC0) == 0x80 && ((unsigned char)d[cut - 2] == 0xC3),
            "cut inside a character: %s", d);
}

Test(output, printable_escapes_controls_and_bad_bytes)
{
  char out[256];
  cr_expect_str_eq(sl_text_printable(out, sizeof out, "plain/caf\xc3\xa9 1.deck"),
                   "plain/caf\xc3\xa9 1.deck");
  cr_expect_str_eq(sl_text_printable(out, sizeof out, "a\x1b[31mb\nc\td\x7f"),
                   "a\\x1B[31mb\\x0Ac\\x09d\\x7F");
  /* C1 (U+009B, the one-byte CSI), a bidi override, a lone continuation
   * byte, a truncated sequence, an overlong '/' and a surrogate */
  cr_expect_str_eq(sl_text_printable(out, sizeof out,
                                     "\xc2\x9b|\xe2\x80\xae|\x80|\xe2\x80|"
                                     "\xc0\xaf|\xed\xa0\x80"),
                   "\\u009B|\\u202E|\\x80|\\xE2\\x80|\\xC0\\xAF|\\xED\\xA0\\x80");
  /* never cut inside an escape or a character */
  char small[6];
  cr_expect_str_eq(sl_text_printable(small, sizeof small, "ab\n"), "ab");
  cr_expect_str_eq(sl_text_printable(small, sizeof small, "abcd\xc3\xa9"), "abcd");
  cr_expect_str_eq(sl_text_printable(small, 1, "abc"), "");
  cr_expect_eq(sl_text_utf8(out, sizeof out, "ok\xc3\xa9"), 1);
  cr_expect_eq(sl_text_utf8(out, sizeof out, "x\xffy\n"), 0);
  cr_expect_str_eq(out, "x\xef\xbf\xbdy\n");
}

/* summary.json is valid UTF-8 JSON whatever the deck path's bytes: the
 * bytes that are not UTF-8 become U+FFFD in "deck" and deck_hex has them
 * all; a valid path is kept exactly and has no deck_hex. */
Test(output, summary_is_valid_utf8_for_any_path)
{
  char *dir = make_tmpdir();
  sl_params p = test_params();
  p.deck_path = "x\x1b[31m\n\xff\xc3(.deck";
  sl_outdir *od = od_open(dir, 0);
  sl_writer *w = NULL;
  cr_assert_eq(sl_writer_open(&w, od, &p, "run"), SL_OK, "%s", sl_error_message());
  sl_run_info in = ok_info();
  cr_assert_eq(sl_writer_finish(w, &p, &in), SL_OK, "%s", sl_error_message());
  sl_writer_destroy(&w);
  sl_outdir_close(&od);
  char *text = slurp(dir, "summary.json");
  /* every byte: ASCII or part of a valid UTF-8 sequence, no raw control but
   * the printer's tabs and newlines */
  for (size_t i = 0; text[i];) {
    unsigned char b = (unsigned char)text[i];
    cr_assert(b >= 0x20 || b == '\t' || b == '\n', "raw control 0x%02X at %zu", b, i);
    int l = sl_text_utf8_len((const unsigned char *)text + i, strlen(text + i));
    cr_assert_gt(l, 0, "invalid UTF-8 at byte %zu:\n%s", i, text);
    i += (size_t)l;
  }
  cJSON *j = cJSON_Parse(text);
  cr_assert_not_null(j, "%s", text);
  cr_expect_str_eq(cJSON_GetObjectItem(j, "deck")->valuestring,
                   "x\x1b[31m\n\xef\xbf\xbd\xef\xbf\xbd(.deck");
  cr_expect_str_eq(cJSON_GetObjectItem(j, "deck_hex")->valuestring,
                   "781b5b33316d0affc3282e6465636b");
  cJSON_Delete(j);
  free(text);
  rm_dir(dir);
}

/* `run DIR/deck.ini` works whatever bytes the deck's path had: control
 * characters, bytes that are not UTF-8, and a long path of two-byte
 * characters (the comment is cut into lines between characters, never
 * inside one, which would make both lines invalid UTF-8). */
Test(output, deck_ini_loads_again_for_any_path)
{
  sl_params p = {0}, q = {0};
  cr_assert_eq(sl_deck_load("inputs/paper_fig5.deck", &p), SL_OK, "%s", sl_error_message());
  char odd[3][1200];
  snprintf(odd[0], sizeof odd[0], "x\x1b[31m\nforged: ok\xff\xfe\x7f.deck");
  snprintf(odd[1], sizeof odd[1], "x"); /* then byte 120 is inside an e-acute */
  for (int i = 0; i < 100; i++) strcat(odd[1], "\xc3\xa9");
  strcat(odd[1], ".deck");
  odd[2][0] = '\0';
  for (int i = 0; i < 300; i++) strcat(odd[2], "\xc3\xa9\xff");
  for (int k = 0; k < 3; k++) {
    p.deck_path = odd[k];
    char *dir = make_tmpdir();
    sl_outdir *od = od_open(dir, 0);
    sl_writer *w = NULL;
    cr_assert_eq(sl_writer_open(&w, od, &p, "run"), SL_OK, "%s", sl_error_message());
    sl_writer_destroy(&w);
    sl_outdir_close(&od);
    char *ini = join(dir, "deck.ini");
    cr_expect_eq(sl_deck_load(ini, &q), SL_OK, "path %d: %s", k, sl_error_message());
    cr_expect_eq(q.h1, p.h1);
    cr_expect_eq(q.n_outputs, p.n_outputs);
    free(ini);
    rm_dir(dir);
  }
  sl_deck_finalize();
}
