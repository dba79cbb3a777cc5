/*
 * test_compare.c - sl_compare_dirs on small hand-made output directories
 * (summary.json, profiles.csv, series.csv and deck.ini as sl_output writes
 * them), every refusal provoked on purpose.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sl_compare.h"
#include "sl_error.h"
#include "support.h"

typedef struct {
  char path[64];
} tmpdir;

static void make_dir(tmpdir *d)
{
  strcpy(d->path, "/tmp/sl_compare_XXXXXX");
  cr_assert(mkdtemp(d->path) != NULL, "mkdtemp failed");
}

static void file_path(char *p, size_t n, const tmpdir *d, const char *name)
{
  snprintf(p, n, "%s/%s", d->path, name);
}

static void remove_dir(tmpdir *d) { rm_tree(d->path); }

static FILE *open_w(const tmpdir *d, const char *name, const char *mode)
{
  char p[128];
  file_path(p, sizeof p, d, name);
  FILE *f = fopen(p, mode);
  cr_assert(f, "cannot write %s", p);
  return f;
}

/* The output times of a fixture: t = 0 then outs[0..nout-1]. */
typedef struct {
  double h2; /* m */
  long cells;
  double L; /* half domain, m */
  int nout;
  double outs[4];
  const char *status;
  int written;  /* output times on disk (t = 0 included), <= 1 + nout */
  double bump;  /* m, added to h on the thick side at the last written time */
  double scale; /* m, summary.json's scale_m; 0: h2 (a step-like start) */
  int averages; /* 1: h is each cell's exact average of the tanh, not its centre value */
} fixture;

/* log cosh y without overflow. */
static double log_cosh(double y)
{
  double a = fabs(y);
  return a + log1p(exp(-2.0 * a)) - log(2.0);
}

static fixture std_fixture(void)
{
  fixture x = {1.2e-7, 16, 2e-5, 2, {0.5, 2.385}, "ok", 3, 0.0, 0.0, 0};
  return x;
}

/* summary.json with the fields compare reads (and a few it does not). */
static void write_summary(const tmpdir *d, const fixture *x)
{
  FILE *f = open_w(d, "summary.json", "w");
  fprintf(f,
          "{\n\t\"status\":\t\"%s\",\n\t\"message\":\tnull,\n\t\"t_reached_s\":\t%.17g,\n"
          "\t\"parameters\":\t{\n\t\t\"h1_m\":\t1.2e-07,\n\t\t\"h2_m\":\t%.17g\n\t},\n"
          "\t\"scale_m\":\t%.17g,\n"
          "\t\"grid\":\t{\n\t\t\"cells\":\t%ld,\n\t\t\"xmin_m\":\t%.17g,\n"
          "\t\t\"xmax_m\":\t%.17g\n\t},\n\t\"output_times_s\":\t[",
          x->status, x->written > 1 ? x->outs[x->written - 2] : 0.0, x->h2,
          x->scale > 0.0 ? x->scale : x->h2, x->cells, -x->L, x->L);
  for (int k = 0; k < x->nout; k++) fprintf(f, "%s%.17g", k ? ", " : "", x->outs[k]);
  fprintf(f, "]\n}\n");
  fclose(f);
  f = open_w(d, "deck.ini", "w");
  fprintf(f, "[film]\nh1 = 1.2e-07 m\nh2 = %.17g m\n", x->h2);
  fclose(f);
}

static double fx_time(const fixture *x, int k) { return k == 0 ? 0.0 : x->outs[k - 1]; }

static void write_profiles(const tmpdir *d, const fixture *x)
{
  FILE *f = open_w(d, "profiles.csv", "w");
  fprintf(f, "t_s,x_m,h_m,delta_m,us_m,p_Pa\n");
  for (int k = 0; k < x->written; k++)
    for (long i = 0; i < x->cells; i++) {
      if (k > 0 && i == 0) fputs("\n\n", f); /* the block separator */
      double xc = -x->L + (i + 0.5) * 2.0 * x->L / x->cells;
      double w = 1e-7 * (k + 1), dx = 2.0 * x->L / x->cells;
      double h = 1.2e-7 + 0.5 * x->h2 * (1.0 + tanh(xc / w));
      if (x->averages) /* the mean of tanh over the cell: w (log cosh) / dx */
        h = 1.2e-7 +
            0.5 * x->h2 *
                (1.0 + w * (log_cosh((xc + 0.5 * dx) / w) - log_cosh((xc - 0.5 * dx) / w)) / dx);
      if (k == x->written - 1 && xc > 0.0) h += x->bump;
      fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.6e,%.6e\n", fx_time(x, k), xc, h, -1e-9 * xc / x->L,
              0.0, 10.0 * xc / x->L);
    }
  fclose(f);
  f = open_w(d, "series.csv", "w");
  fprintf(f, "t_s,w_m,x_dip_m,h_dip_m,x_bump_m,h_bump_m,delta_max_m,volume_m2\n");
  for (int k = 0; k < x->written; k++)
    fprintf(f, "%.17g,1.4e-07,-3.9e-06,1.19e-07,3.9e-06,2.41e-07,4.6e-08,7.2e-12\n", fx_time(x, k));
  fclose(f);
}

static void write_result(const tmpdir *d, const fixture *x)
{
  write_summary(d, x);
  write_profiles(d, x);
}

/* Everything written to out by one comparison. */
typedef struct {
  int rc;
  char text[8192];
} result;

static result compare(const tmpdir *a, const tmpdir *b, const sl_compare_opts *o)
{
  result r;
  FILE *out = tmpfile();
  cr_assert(out);
  sl_error_clear();
  r.rc = sl_compare_dirs(a->path, b->path, o, out);
  rewind(out);
  size_t k = fread(r.text, 1, sizeof r.text - 1, out);
  r.text[k] = '\0';
  fclose(out);
  return r;
}

/* A refusal: the code, a message containing each needle, and nothing printed. */
static void expect_refused(const result *r, int code, const char *n1, const char *n2)
{
  cr_expect_eq(r->rc, code, "rc %d, want %d (%s)", r->rc, code, sl_error_message());
  cr_expect(strstr(sl_error_message(), n1), "message '%s' lacks '%s'", sl_error_message(), n1);
  if (n2)
    cr_expect(strstr(sl_error_message(), n2), "message '%s' lacks '%s'", sl_error_message(), n2);
  cr_expect_str_eq(r->text, "", "a refusal printed:\n%s", r->text);
}

static const sl_compare_opts strict = {1e-4, SL_COMPARE_TABLE, 0, 0.0};

/* Rewrite name keeping only its first `lines` lines (and `extra` bytes of the next). */
static void cut(const tmpdir *d, const char *name, long lines, long extra)
{
  char p[128];
  file_path(p, sizeof p, d, name);
  FILE *f = fopen(p, "rb");
  cr_assert(f);
  static char buf[1 << 20];
  size_t n = fread(buf, 1, sizeof buf, f);
  fclose(f);
  size_t k = 0;
  for (long l = 0; l < lines && k < n; k++)
    if (buf[k] == '\n') l++;
  k += (size_t)extra;
  cr_assert(k <= n);
  f = fopen(p, "wb");
  fwrite(buf, 1, k, f);
  fclose(f);
}

Test(compare, within_and_over_tolerance)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture();
  x.nout = 3;
  x.outs[2] = 7.0;
  x.written = 4;
  write_result(&a, &x);
  fixture y = std_fixture();
  write_result(&b, &y);
  sl_compare_opts o = {1e-12, SL_COMPARE_TABLE, 0, 0.0};
  cr_assert(compare(&a, &b, &o).rc == 0, "identical: %s", sl_error_message());
  /* a difference of 1.2e-15 m = 1e-8 h2 at the last shared time only */
  y.bump = 1.2e-15;
  write_result(&b, &y);
  o.tol = 2e-8;
  cr_assert(compare(&a, &b, &o).rc == 0, "%s", sl_error_message());
  o.tol = 5e-9;
  result r = compare(&a, &b, &o);
  cr_assert(r.rc == 1, "rc %d: %s", r.rc, sl_error_message());
  /* the table: t = 0 and two times t > 0, the difference reported in h2 and m */
  cr_expect(strstr(r.text, "# 2 shared output times t > 0 (and t = 0); largest difference "
                           "1.0000e-08 h2: OVER (tolerance 5e-09 h2)"),
            "table:\n%s", r.text);
  cr_expect(strstr(r.text, "1.2000e-15") != NULL, "no 1.2e-15 m in:\n%s", r.text);
  remove_dir(&a);
  remove_dir(&b);
}

Test(compare, csv_format)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture();
  x.h2 = 2.385e-7;
  write_result(&a, &x);
  x.bump = 2.385e-10; /* 1e-3 h2 on the 8 cells of the thick side */
  write_result(&b, &x);
  sl_compare_opts o = {2e-3, SL_COMPARE_CSV, 0, 0.0};
  result r = compare(&a, &b, &o);
  cr_assert(r.rc == 0, "rc %d: %s", r.rc, sl_error_message());
  const char *lines[4];
  char *save = NULL, *s = r.text;
  int nl = 0;
  for (char *tok; nl < 4 && (tok = strtok_r(s, "\n", &save)); s = NULL) lines[nl++] = tok;
  cr_assert(nl == 4 && strtok_r(NULL, "\n", &save) == NULL, "four lines expected:\n%s", r.text);
  cr_assert_str_eq(lines[0], "t_s,max_dh_h2,rms_dh_h2,max_ddelta_h2,rms_ddelta_h2");
  double v[5];
  cr_assert(sscanf(lines[1], "%lf,%lf,%lf,%lf,%lf", v, v + 1, v + 2, v + 3, v + 4) == 5);
  cr_assert(v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0 && v[3] == 0.0 && v[4] == 0.0, "t = 0: %s",
            lines[1]);
  cr_assert(sscanf(lines[3], "%lf,%lf,%lf,%lf,%lf", v, v + 1, v + 2, v + 3, v + 4) == 5);
  cr_assert(v[0] == 2.385, "%s", lines[3]);
  /* half the cells off by e: max e, rms e/sqrt(2); delta untouched */
  cr_assert(fabs(v[1] - 1e-3) < 1e-9 && fabs(v[2] - 1e-3 / sqrt(2.0)) < 1e-9, "h: %s", lines[3]);
  cr_assert(v[3] == 0.0 && v[4] == 0.0, "delta: %s", lines[3]);
  /* the verdict is the return value only */
  o.tol = 5e-4;
  r = compare(&a, &b, &o);
  cr_assert(r.rc == 1, "over tolerance: rc %d", r.rc);
  cr_assert(!strstr(r.text, "OVER") && !strstr(r.text, "#"), "%s", r.text);
  o.format = (sl_compare_format)7;
  cr_assert(compare(&a, &b, &o).rc == SL_ERR_INVALID);
  remove_dir(&a);
  remove_dir(&b);
}

Test(compare, refuses_different_grids)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture(), y = std_fixture();
  write_result(&a, &x);
  y.cells = 8;
  write_result(&b, &y);
  result r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_INVALID, "A has 16 cells on [-2e-05, 2e-05] m, B has 8 cells", NULL);
  y.cells = 16; /* same count, shifted cells */
  y.L = 2.1e-5;
  write_result(&b, &y);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_INVALID, "differ by up to", NULL);
  remove_dir(&a);
  remove_dir(&b);
}

Test(compare, missing_and_malformed_files)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture();
  write_result(&a, &x);
  write_result(&b, &x);
  char p[128];
  /* each of the three files missing */
  const char *need[] = {"summary.json", "profiles.csv", "series.csv"};
  for (int i = 0; i < 3; i++) {
    file_path(p, sizeof p, &b, need[i]);
    remove(p);
    result r = compare(&a, &b, &strict);
    char want[160];
    snprintf(want, sizeof want, "cannot open %s", p);
    expect_refused(&r, SL_ERR_USAGE, want, NULL);
    write_result(&b, &x);
  }
  result r;
  r = compare(&(tmpdir){"/nonexistent/sl_dir"}, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "/nonexistent/sl_dir/summary.json", NULL);
  /* a bad number on line 54, after the 53 lines of 3 blocks and 2 separators */
  FILE *f = open_w(&b, "profiles.csv", "a");
  fprintf(f, "2.385,1e-6,1.8e-7x,0,0,0\n");
  fclose(f);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv:54: field 3", NULL);
  /* a wrong header */
  f = open_w(&b, "profiles.csv", "w");
  fprintf(f, "t,x,h\n0,0,0\n");
  fclose(f);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv:1: header", NULL);
  write_result(&b, &x);
  /* summary.json: cut short, or without a scale */
  cut(&b, "summary.json", 5, 3);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "summary.json: not valid JSON", NULL);
  f = open_w(&b, "summary.json", "w");
  fprintf(f, "{\"status\": \"ok\", \"parameters\": {\"h2_m\": 1.2e-7}, \"grid\": {\"cells\": 16},"
             " \"output_times_s\": [0.5, 2.385]}\n");
  fclose(f);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_INVALID, "summary.json has no \"scale_m\"", "--scale");
  cr_expect(strstr(sl_error_message(), b.path), "%s", sl_error_message());
  /* the scale written as null (how summary.json writes a NaN) */
  f = open_w(&b, "summary.json", "w");
  fprintf(f, "{\"status\": \"ok\", \"scale_m\": null, \"grid\": {\"cells\": 16},"
             " \"output_times_s\": [0.5, 2.385]}\n");
  fclose(f);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "summary.json: \"scale_m\" is not a positive number", NULL);
  /* a series.csv row without its t_s */
  write_result(&b, &x);
  f = open_w(&b, "series.csv", "a");
  fprintf(f, ",1,2\n");
  fclose(f);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "series.csv:5: t_s is not a finite number", NULL);
  remove_dir(&a);
  remove_dir(&b);
}

/* A NaN (or an infinity) is a refusal, not a verdict: the old code printed
 * "largest difference 0.0000e+00 h2: OVER". */
Test(compare, nan_is_refused)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture();
  write_result(&a, &x);
  x.bump = NAN;
  write_result(&b, &x);
  result r = compare(&a, &b, &(sl_compare_opts){1e300, SL_COMPARE_TABLE, 0, 0.0});
  char want[160];
  snprintf(want, sizeof want, "%s/profiles.csv:46: h_m is nan", b.path);
  expect_refused(&r, SL_ERR_USAGE, want, "not a finite number");
  /* in A, and in delta_m, and an infinity */
  x = std_fixture();
  write_result(&b, &x);
  char p[128];
  file_path(p, sizeof p, &a, "profiles.csv");
  const char *bad[] = {"0.5,-1.9e-05,1.2e-07,nan,0,0", "0.5,-1.9e-05,inf,0,0,0",
                       "0.5,-1.9e-05,1.2e-07,-inf,0,0"};
  for (int i = 0; i < 3; i++) {
    write_result(&a, &x);
    /* replace row 2 of the t = 0.5 s block (line 21: header, 16 rows, 2 empty lines) */
    char *text = NULL;
    size_t len = 0;
    FILE *in = fopen(p, "r");
    FILE *mem = open_memstream(&text, &len);
    char line[512];
    for (int ln = 1; fgets(line, sizeof line, in); ln++)
      if (ln == 21)
        fprintf(mem, "%s\n", bad[i]);
      else
        fputs(line, mem);
    fclose(in);
    fclose(mem);
    FILE *f = fopen(p, "w");
    fputs(text, f);
    fclose(f);
    free(text);
    r = compare(&a, &b, &strict);
    snprintf(want, sizeof want, "%s/profiles.csv:21: %s", a.path, i == 1 ? "h_m" : "delta_m");
    expect_refused(&r, SL_ERR_USAGE, want, "not a finite number");
  }
  remove_dir(&a);
  remove_dir(&b);
}

/* A complete run against one interrupted at t = 0: only the initial condition
 * is shared (the old code said "1 shared times ... within" and returned 0). */
Test(compare, interrupted_at_t0_is_refused)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture();
  write_result(&a, &x);
  x.status = "interrupted";
  x.written = 1;
  write_result(&b, &x);
  result r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "summary.json: status \"interrupted\", not \"ok\"",
                 "--allow-incomplete");
  cr_expect(strstr(sl_error_message(), b.path), "%s", sl_error_message());
  sl_compare_opts o = strict;
  o.allow_incomplete = 1;
  r = compare(&a, &b, &o);
  expect_refused(&r, SL_ERR_INVALID, "no output time t > 0 in common",
                 "t = 0 only, the initial condition");
  /* interrupted after the first output: that one is compared */
  x.written = 2;
  write_result(&b, &x);
  r = compare(&a, &b, &o);
  cr_expect_eq(r.rc, 0, "rc %d: %s", r.rc, sl_error_message());
  cr_expect(strstr(r.text, "# 1 shared output times t > 0 (and t = 0)"), "%s", r.text);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "status \"interrupted\"", NULL);
  remove_dir(&a);
  remove_dir(&b);
}

Test(compare, no_shared_time_above_zero_is_refused)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture(), y = std_fixture();
  write_result(&a, &x);
  y.outs[0] = 1.0;
  y.outs[1] = 3.0;
  write_result(&b, &y);
  result r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_INVALID,
                 "no output time t > 0 in common (3 and 3 output times, 1 "
                 "shared, t = 0 only",
                 NULL);
  /* CSV too: not even the t = 0 row is printed */
  sl_compare_opts o = strict;
  o.format = SL_COMPARE_CSV;
  r = compare(&a, &b, &o);
  expect_refused(&r, SL_ERR_INVALID, "no output time t > 0", NULL);
  /* one time in common (2.385 s) is enough */
  y.outs[1] = 2.385;
  write_result(&b, &y);
  r = compare(&a, &b, &strict);
  cr_expect_eq(r.rc, 0, "rc %d: %s", r.rc, sl_error_message());
  cr_expect(strstr(r.text, "# 1 shared output times t > 0 (and t = 0)"), "%s", r.text);
  remove_dir(&a);
  remove_dir(&b);
}

/* profiles.csv (1 header + 3 blocks of 16 rows, 2 empty lines between two)
 * cut at a block boundary: a whole number of profiles, which the old code
 * took as complete. */
Test(compare, truncated_at_block_boundary_is_refused)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture();
  write_result(&a, &x);
  write_result(&b, &x);
  cut(&b, "profiles.csv", 1 + 2 * 16 + 2, 0);
  result r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv holds 2 complete output times",
                 "summary.json says the run finished (status ok) with 3");
  /* series.csv cut the same way: summary.json still says 3 */
  cut(&b, "series.csv", 1 + 2, 0);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv holds 2 complete output times", "with 3");
  /* an incomplete run (status failed) whose files agree: compared when allowed */
  x.status = "failed";
  x.written = 2;
  write_summary(&b, &x);
  sl_compare_opts o = strict;
  o.allow_incomplete = 1;
  r = compare(&a, &b, &o);
  cr_expect_eq(r.rc, 0, "rc %d: %s", r.rc, sl_error_message());
  /* ... but not when profiles.csv lost a block that series.csv has */
  write_profiles(&b, &(fixture){.h2 = 1.2e-7,
                                .cells = 16,
                                .L = 2e-5,
                                .nout = 2,
                                .outs = {0.5, 2.385},
                                .status = "failed",
                                .written = 3});
  cut(&b, "profiles.csv", 1 + 2 * 16 + 2, 0);
  r = compare(&a, &b, &o);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv holds 2 complete output times but",
                 "series.csv has 3 rows");
  /* or series.csv has a time profiles.csv does not */
  x = std_fixture();
  write_result(&b, &x);
  FILE *f = open_w(&b, "series.csv", "w");
  fprintf(f, "t_s,w_m\n0,1\n0.5,1\n2.3849,1\n");
  fclose(f);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "series.csv:4: t = 2.3849", NULL);
  /* or profiles.csv has times summary.json does not list (another run) */
  x.nout = 1;
  write_summary(&b, &x);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv holds 3 output times", "lists only 2");
  x = std_fixture();
  x.outs[1] = 3.0;
  write_summary(&b, &x);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "output time 2 is t = 2.3849999999999998 s", "lists 3 s");
  remove_dir(&a);
  remove_dir(&b);
}

Test(compare, truncated_inside_a_block_is_refused)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture();
  write_result(&a, &x);
  write_result(&b, &x);
  /* inside a number of the last line: it still parses, but has no newline */
  cut(&b, "profiles.csv", 1 + 3 * 16 + 2 * 2 - 1, 30);
  result r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv:53: the last line is cut short", NULL);
  /* after a whole line inside the last block */
  cut(&b, "profiles.csv", 1 + 2 * 16 + 2 * 2 + 5, 0);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "37 rows are not a whole number of 16-cell profiles", NULL);
  /* inside the first block: one short profile, which grid.cells exposes */
  cut(&b, "profiles.csv", 1 + 5, 0);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv has 5 cells per output time but",
                 "summary.json says 16");
  /* series.csv cut inside its last line */
  write_result(&b, &x);
  cut(&b, "series.csv", 3, 4);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "series.csv:4: the last line is cut short", NULL);
  remove_dir(&a);
  remove_dir(&b);
}

/* h2 of both directories matters: the old code used A's alone. */
Test(compare, different_h2_needs_a_scale)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture(), y = std_fixture();
  write_result(&a, &x);
  y.h2 = 2.4e-7;
  write_result(&b, &y);
  result r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_INVALID, "scale_m = 1.2e-07 m", "scale_m = 2.4e-07 m");
  cr_expect(strstr(sl_error_message(), "--scale"), "%s", sl_error_message());
  cr_expect(strstr(sl_error_message(), b.path), "%s", sl_error_message());
  /* B against A: the same refusal (the old code measured in B's h2 then) */
  r = compare(&b, &a, &strict);
  expect_refused(&r, SL_ERR_INVALID, "the normalising scales differ", NULL);
  /* with a scale: measured in it, in both orders.  On the thick side h differs by
   * (2.4e-7 - 1.2e-7) m (1 + tanh(x/3e-7))/2, largest at the last cell
   * (x = 1.875e-5 m, tanh = 1 to round-off): 1.2e-7 m = 0.5 of 2.4e-7 m */
  sl_compare_opts o = {0.6, SL_COMPARE_TABLE, 0, 2.4e-7};
  r = compare(&a, &b, &o);
  cr_expect_eq(r.rc, 0, "rc %d: %s", r.rc, sl_error_message());
  cr_expect(strstr(r.text, "scale = 2.4e-07 m (--scale; scale_m = 1.2e-07 m in A, 2.4e-07 m in B)"),
            "%s", r.text);
  cr_expect(strstr(r.text, "largest difference 5.0000e-01 scale: within (tolerance 0.6 scale)"),
            "%s", r.text);
  o.tol = 0.4;
  r = compare(&b, &a, &o);
  cr_expect_eq(r.rc, 1, "rc %d: %s", r.rc, sl_error_message());
  cr_expect(strstr(r.text, "largest difference 5.0000e-01 scale: OVER"), "%s", r.text);
  o.format = SL_COMPARE_CSV;
  r = compare(&a, &b, &o);
  cr_expect(
      !strncmp(r.text, "t_s,max_dh_scale,rms_dh_scale,max_ddelta_scale,rms_ddelta_scale\n", 64),
      "%s", r.text);
  /* h2 differing beyond round-off is refused without a scale */
  y = x;
  y.h2 = 1.2e-7 * (1 + 1e-9);
  write_result(&b, &y);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_INVALID, "the normalising scales differ", NULL);
  /* a scale with equal h2: a bump of 2.4e-15 m is 1e-8 of 2.4e-7 m */
  y = x;
  y.bump = 2.4e-15;
  write_result(&b, &y);
  o = (sl_compare_opts){1.5e-8, SL_COMPARE_TABLE, 0, 2.4e-7};
  r = compare(&a, &b, &o);
  cr_expect_eq(r.rc, 0, "rc %d: %s", r.rc, sl_error_message());
  cr_expect(strstr(r.text, "largest difference 1.0000e-08 scale: within"), "%s", r.text);
  o.tol = 0.5e-8;
  cr_expect_eq(compare(&b, &a, &o).rc, 1);
  /* equal to round-off (1e-12 relative) is the same h2 */
  y.h2 = 1.2e-7 * (1 + 1e-14);
  write_result(&b, &y);
  cr_expect_eq(compare(&a, &b, &strict).rc, 0, "%s", sl_error_message());
  remove_dir(&a);
  remove_dir(&b);
}

Test(compare, parse_length)
{
  const struct {
    const char *text;
    double m;
  } good[] = {{"120nm", 1.2e-7},
              {"120 nm", 1.2e-7},
              {"0.12um", 1.2e-7},
              {"0.12 \xc2\xb5m", 1.2e-7},
              {"2.385e-3 mm", 2.385e-6},
              {"1 m", 1.0},
              {"7pm", 7e-12},
              {"0.12 micrometer", 1.2e-7},
              {"1200 angstrom", 1.2e-7},
              {"1.2e-4 mm", 1.2e-7}};
  for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
    double m = 0.0;
    cr_expect_eq(sl_compare_parse_length(good[i].text, &m), SL_OK, "'%s': %s", good[i].text,
                 sl_error_message());
    cr_expect(fabs(m - good[i].m) <= 1e-15 * good[i].m, "'%s' -> %g m", good[i].text, m);
  }
  const char *bad[] = {"120",      "nm",      "-1nm",  "0 nm",       "1 furlongz",
                       "1e400nm",  "120 nmx", "",      "nan nm",     "1 s",
                       "1e-320 m", " nm",     "120 s", "120 nm @ 5", "0x10 nm"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    double m = 2.385;
    cr_expect_eq(sl_compare_parse_length(bad[i], &m), SL_ERR_USAGE, "'%s' accepted", bad[i]);
    cr_expect(strstr(sl_error_message(), "--scale") && strstr(sl_error_message(), bad[i]), "%s",
              sl_error_message());
    cr_expect_eq(m, 2.385, "'%s' wrote *m", bad[i]);
  }
}

/* --scale takes any UDUNITS-2 length a deck takes, and says why it refuses
 * a time or a length with a shifted zero. */
Test(compare, scale_is_read_as_a_deck_length)
{
  double a = 0.0, b = 0.0;
  cr_assert_eq(sl_compare_parse_length("0.12 micrometer", &a), SL_OK, "%s", sl_error_message());
  cr_assert_eq(sl_compare_parse_length("1200 angstrom", &b), SL_OK, "%s", sl_error_message());
  cr_expect(a == b && fabs(a - 1.2e-7) <= 1e-22, "%.17g m, %.17g m", a, b);
  /* a unit the old table of m, mm, um, nm, pm did not have; UDUNITS-2 defines
   * it as 660 US survey feet of 1200/3937 m, a product of inexact factors */
  cr_assert_eq(sl_compare_parse_length("1 furlong", &a), SL_OK, "%s", sl_error_message());
  cr_expect(fabs(a - 660.0 * 1200.0 / 3937.0) <= 1e-12 * a, "%.17g m", a);
  cr_expect_eq(sl_compare_parse_length("120 s", &a), SL_ERR_USAGE);
  cr_expect(strstr(sl_error_message(), "--scale: expected a length") &&
                strstr(sl_error_message(), "'120 s'") &&
                strstr(sl_error_message(), "convertible to m"),
            "%s", sl_error_message());
  cr_expect_eq(sl_compare_parse_length("120 nm @ 5", &a), SL_ERR_USAGE);
  cr_expect(strstr(sl_error_message(), "'120 nm @ 5'") && strstr(sl_error_message(), "offset"),
            "%s", sl_error_message());
  cr_expect_eq(sl_compare_parse_length("-0.12 micrometer", &a), SL_ERR_USAGE);
  cr_expect(strstr(sl_error_message(), "positive"), "%s", sl_error_message());
}

Test(compare, failed_write_is_an_error)
{
  tmpdir a;
  make_dir(&a);
  fixture x = std_fixture();
  write_result(&a, &x);
  FILE *full = fopen("/dev/full", "w");
  if (!full) cr_skip_test("no /dev/full");
  int rc = sl_compare_dirs(a.path, a.path, &strict, full);
  fclose(full);
  cr_expect_eq(rc, SL_ERR_IO, "rc %d", rc);
  cr_expect(strstr(sl_error_message(), "cannot write the comparison"), "%s", sl_error_message());
  remove_dir(&a);
}

/* The unit is the runs' scale_m: named h2 when it is their h2, "scale" when
 * it is not (a profile's height range), and the differences are divided by it. */
Test(compare, unit_is_summary_scale)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture();
  x.scale = 4.77e-7; /* four times h2 */
  write_result(&a, &x);
  x.bump = 2.385e-10; /* 5e-4 of the scale */
  write_result(&b, &x);
  sl_compare_opts o = {1e-3, SL_COMPARE_CSV, 0, 0.0};
  result r = compare(&a, &b, &o);
  cr_assert_eq(r.rc, 0, "rc %d: %s", r.rc, sl_error_message());
  cr_expect(
      !strncmp(r.text, "t_s,max_dh_scale,rms_dh_scale,max_ddelta_scale,rms_ddelta_scale\n", 64),
      "%s", r.text);
  o.format = SL_COMPARE_TABLE;
  r = compare(&a, &b, &o);
  cr_expect(strstr(r.text, "scale = 4.77e-07 m (scale_m)"), "%s", r.text);
  cr_expect(strstr(r.text, "largest difference 5.0000e-04 scale: within"), "%s", r.text);
  remove_dir(&a);
  remove_dir(&b);
}

/* A profiles.csv rewritten with its blank lines (the block separator, two
 * empty lines) changed; result b of fixture x, rows as write_profiles writes
 * them.  sep[k] empty lines go before block k + 1; tail after the last. */
static void write_separated(const tmpdir *d, const fixture *x, const int *sep, int tail)
{
  write_result(d, x);
  char p[128];
  file_path(p, sizeof p, d, "profiles.csv");
  FILE *in = fopen(p, "r");
  char *text = NULL;
  size_t len = 0;
  FILE *mem = open_memstream(&text, &len);
  char line[512];
  long row = 0;
  cr_assert(fgets(line, sizeof line, in));
  fputs(line, mem);
  while (fgets(line, sizeof line, in)) {
    if (!strcmp(line, "\n")) continue;
    if (row > 0 && row % x->cells == 0)
      for (int e = 0; e < sep[row / x->cells - 1]; e++) fputs("\n", mem);
    fputs(line, mem);
    row++;
  }
  for (int e = 0; e < tail; e++) fputs("\n", mem);
  fclose(in);
  fclose(mem);
  FILE *f = fopen(p, "w");
  fputs(text, f);
  fclose(f);
  free(text);
}

/* The block separator is exact: two empty lines at every change of time and
 * nowhere else; a file of softlevel 0.1.0 (none at all) is still read; a
 * file cut just after a separator (which the writer never leaves) is
 * refused. */
Test(compare, block_separator_is_exact)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture();
  write_result(&a, &x);
  /* 0.1.0: no separator anywhere */
  write_separated(&b, &x, (int[]){0, 0}, 0);
  result r = compare(&a, &b, &strict);
  cr_expect_eq(r.rc, 0, "rc %d: %s", r.rc, sl_error_message());
  /* one of the two separators missing */
  write_separated(&b, &x, (int[]){2, 0}, 0);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv:36: 0 empty lines before this output time but 2",
                 NULL);
  write_separated(&b, &x, (int[]){0, 2}, 0);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv:36: 2 empty lines before this output time but 0",
                 NULL);
  /* one empty line, or three */
  write_separated(&b, &x, (int[]){2, 1}, 0);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv:37: 1 empty line before this row", NULL);
  write_separated(&b, &x, (int[]){3, 2}, 0);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv:21: 3 empty lines before this row", NULL);
  /* cut after the separator of the last block */
  write_separated(&b, &x, (int[]){2, 2}, 2);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv:55: the file ends with an empty line", NULL);
  /* an empty line inside a block */
  write_result(&b, &x);
  char p[128];
  file_path(p, sizeof p, &b, "profiles.csv");
  cut(&b, "profiles.csv", 5, 0);
  FILE *f = fopen(p, "a");
  fputs("\n\n0,1e-6,1.8e-7,0,0,0\n", f);
  fclose(f);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "profiles.csv:8: 2 empty lines before this row", NULL);
  remove_dir(&a);
  remove_dir(&b);
}

/* A finer B on the same domain (cells a multiple of A's) is brought to A's
 * cells by the one rule for the error against a finer run (sl_compare_finer,
 * bench's sl_err): the mean of the r fine cell averages is the coarse cell's
 * average.  The tanh profiles of the fixture (widths 100-300 nm) written as
 * exact cell averages at 1024 cells against 4096 and 3072 (even and odd
 * ratios) then agree to round-off (measured 1e-13 h2); the same profiles
 * written as centre values differ by dx^2 h''/24 (5.7e-4 h2 at t = 0.5 s):
 * the restriction does not pretend a point value is an average.  A
 * different domain or a count that is not a multiple is refused. */
Test(compare, finer_reference_is_restricted_by_cell_averages)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture(), y = std_fixture();
  x.cells = 1024;
  x.averages = y.averages = 1;
  write_result(&a, &x);
  const long fine[] = {4096, 3072};
  for (int c = 0; c < 2; c++) {
    y.cells = fine[c];
    write_result(&b, &y);
    result r = compare(&a, &b, &strict);
    cr_assert(strstr(r.text, "cells brought to A's 1024 cells (cell averages"), "%s", r.text);
    sl_compare_opts o = {1e-12, SL_COMPARE_TABLE, 0, 0.0};
    r = compare(&a, &b, &o);
    const char *l = strstr(r.text, "largest difference");
    cr_log_info("ratio %ld: %.40s", fine[c] / 1024, l ? l : "?");
    cr_expect_eq(r.rc, 0, "ratio %ld: %s", fine[c] / 1024, r.text);
  }
  /* centre values taken for averages: their dx^2 h''/24 shows */
  x.averages = y.averages = 0;
  y.cells = 4096;
  write_result(&a, &x);
  write_result(&b, &y);
  sl_compare_opts o = {1e-4, SL_COMPARE_TABLE, 0, 0.0};
  result rc = compare(&a, &b, &o);
  cr_expect_eq(rc.rc, 1, "centre values within 1e-4 h2 of their averages: %s", rc.text);
  write_result(&a, &x);
  y.cells = 1536; /* not a multiple of 1024 */
  write_result(&b, &y);
  result r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_INVALID, "A has 1024 cells", "B has 1536 cells");
  y.cells = 4096;
  y.L = 2.1e-5; /* finer, but another domain */
  write_result(&b, &y);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_INVALID, "must span the same domain", NULL);
  remove_dir(&a);
  remove_dir(&b);
}

/* The rules of sl_result (issue 21 items 8 and 11): a series.csv row with
 * fewer fields than its header (cut inside the row, at a comma: t_s is
 * still a number), a field that is not a number, and a "running" status,
 * refused even with allow_incomplete (its files are incomplete by the output
 * contract). */
Test(compare, series_rows_complete_and_running_refused)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  fixture x = std_fixture();
  write_result(&a, &x);
  write_result(&b, &x);
  /* the last row cut after its fourth field */
  cut(&b, "series.csv", 3, 0);
  FILE *f = open_w(&b, "series.csv", "a");
  fprintf(f, "2.385,1.4e-07,-3.9e-06,1.19e-07\n");
  fclose(f);
  result r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "series.csv:4: 4 fields, but the header has 8", NULL);
  write_result(&b, &x);
  cut(&b, "series.csv", 3, 0);
  f = open_w(&b, "series.csv", "a");
  fprintf(f, "2.385,1.4e-07,-3.9e-06,1.19e-07,x,2.41e-07,4.6e-08,7.2e-12\n");
  fclose(f);
  r = compare(&a, &b, &strict);
  expect_refused(&r, SL_ERR_USAGE, "series.csv:4: field 5 is neither a number nor empty", NULL);
  /* an empty field (an undefined observable) is a value */
  write_result(&b, &x);
  cut(&b, "series.csv", 3, 0);
  f = open_w(&b, "series.csv", "a");
  fprintf(f, "2.385,,-3.9e-06,1.19e-07,3.9e-06,2.41e-07,4.6e-08,\n");
  fclose(f);
  r = compare(&a, &b, &strict);
  cr_expect_eq(r.rc, 0, "rc %d: %s", r.rc, sl_error_message());
  /* running */
  x.status = "running";
  write_result(&b, &x);
  sl_compare_opts o = strict;
  o.allow_incomplete = 1;
  r = compare(&a, &b, &o);
  expect_refused(&r, SL_ERR_USAGE, "status \"running\"", "incomplete");
  remove_dir(&a);
  remove_dir(&b);
}
