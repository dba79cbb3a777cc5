/*
 * test_compare.c - sl_compare_dirs on small hand-made output directories.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sl_compare.h"
#include "sl_error.h"

typedef struct {
  char path[64];
} tmpdir;

static void make_dir(tmpdir *d)
{
  strcpy(d->path, "/tmp/sl_compare_XXXXXX");
  cr_assert(mkdtemp(d->path) != NULL, "mkdtemp failed");
}

static void remove_dir(tmpdir *d)
{
  char p[128];
  snprintf(p, sizeof p, "%s/profiles.csv", d->path);
  remove(p);
  snprintf(p, sizeof p, "%s/deck.ini", d->path);
  remove(p);
  rmdir(d->path);
}

static void write_deck(const tmpdir *d, double h2)
{
  char p[128];
  snprintf(p, sizeof p, "%s/deck.ini", d->path);
  FILE *f = fopen(p, "w");
  cr_assert(f);
  fprintf(f, "# effective deck\n[film]\nh1 = 1.2e-07 m\nh2 = %.17g m ; step\n"
             "gamma = 0.03 N/m\n[grid]\ncells = 8\n",
          h2);
  fclose(f);
}

/* n cells on [-L, L], times 0.5, 2.385 (and 7 when three), the h of the
 * thick side shifted by bump (m) at the last time. */
static void write_profiles(const tmpdir *d, long n, double L, int three, double bump)
{
  char p[128];
  snprintf(p, sizeof p, "%s/profiles.csv", d->path);
  FILE *f = fopen(p, "w");
  cr_assert(f);
  fprintf(f, "t_s,x_m,h_m,delta_m,us_m,p_Pa\n");
  const double ts[] = {0.5, 2.385, 7.0};
  int nt = three ? 3 : 2;
  for (int k = 0; k < nt; k++)
    for (long i = 0; i < n; i++) {
      double x = -L + (i + 0.5) * 2.0 * L / n;
      double h = 1.8e-7 + 6e-8 * tanh(x / (1e-7 * (k + 1)));
      if (k == nt - 1 && x > 0.0) h += bump;
      fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.6e,%.6e\n", ts[k], x, h, -1e-9 * x / L, 0.0,
              10.0 * x / L);
    }
  fclose(f);
}

Test(compare, within_and_over_tolerance)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  write_deck(&a, 1.2e-7);
  write_profiles(&a, 16, 2e-5, 1, 0.0);
  write_profiles(&b, 16, 2e-5, 0, 0.0);
  FILE *out = tmpfile();
  cr_assert(sl_compare_dirs(a.path, b.path, 1e-12, out) == 0, "identical: %s",
            sl_error_message());
  /* a difference of 1.2e-15 m = 1e-8 h2 at the shared times only */
  write_profiles(&b, 16, 2e-5, 0, 1.2e-15);
  cr_assert(sl_compare_dirs(a.path, b.path, 2e-8, out) == 0);
  cr_assert(sl_compare_dirs(a.path, b.path, 5e-9, out) == 1);
  /* the table: two shared times, the difference reported in h2 and m */
  rewind(out);
  char buf[4096];
  size_t k = fread(buf, 1, sizeof buf - 1, out);
  buf[k] = '\0';
  cr_expect(strstr(buf, "2 shared times") != NULL, "table:\n%s", buf);
  cr_expect(strstr(buf, "1.0000e-08") != NULL, "no 1e-8 h2 in:\n%s", buf);
  cr_expect(strstr(buf, "1.2000e-15") != NULL, "no 1.2e-15 m in:\n%s", buf);
  fclose(out);
  remove_dir(&a);
  remove_dir(&b);
}

Test(compare, refuses_different_grids)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  write_deck(&a, 1.2e-7);
  write_profiles(&a, 16, 2e-5, 0, 0.0);
  write_profiles(&b, 8, 2e-5, 0, 0.0);
  int rc = sl_compare_dirs(a.path, b.path, 1.0, NULL);
  cr_expect(rc == SL_ERR_INVALID, "rc %d", rc);
  cr_expect(strstr(sl_error_message(), "A has 16 cells on [-2e-05, 2e-05] m, B has 8 cells") !=
                NULL,
            "message: %s", sl_error_message());
  write_profiles(&b, 16, 2.1e-5, 0, 0.0); /* same count, shifted cells */
  rc = sl_compare_dirs(a.path, b.path, 1.0, NULL);
  cr_expect(rc == SL_ERR_INVALID, "rc %d", rc);
  cr_expect(strstr(sl_error_message(), "differ by up to") != NULL, "message: %s",
            sl_error_message());
  remove_dir(&a);
  remove_dir(&b);
}

Test(compare, missing_and_malformed_files)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  write_profiles(&a, 8, 1e-5, 0, 0.0);
  write_profiles(&b, 8, 1e-5, 0, 0.0);
  cr_expect(sl_compare_dirs(a.path, b.path, 1.0, NULL) == SL_ERR_IO, "no deck.ini");
  cr_expect(strstr(sl_error_message(), "deck.ini") != NULL, "%s", sl_error_message());
  write_deck(&a, 1.2e-7);
  cr_expect(sl_compare_dirs(a.path, "/nonexistent/sl_dir", 1.0, NULL) == SL_ERR_IO);
  cr_expect(strstr(sl_error_message(), "/nonexistent/sl_dir/profiles.csv") != NULL, "%s",
            sl_error_message());
  /* a bad number on line 18 */
  char p[128];
  snprintf(p, sizeof p, "%s/profiles.csv", b.path);
  FILE *f = fopen(p, "a");
  fprintf(f, "2.385,1e-6,1.8e-7x,0,0,0\n");
  fclose(f);
  cr_expect(sl_compare_dirs(a.path, b.path, 1.0, NULL) == SL_ERR_IO);
  cr_expect(strstr(sl_error_message(), "profiles.csv:18: field 3") != NULL, "%s",
            sl_error_message());
  /* a wrong header */
  f = fopen(p, "w");
  fprintf(f, "t,x,h\n0,0,0\n");
  fclose(f);
  cr_expect(sl_compare_dirs(a.path, b.path, 1.0, NULL) == SL_ERR_IO);
  cr_expect(strstr(sl_error_message(), "header") != NULL, "%s", sl_error_message());
  /* h2 in another unit */
  snprintf(p, sizeof p, "%s/deck.ini", a.path);
  f = fopen(p, "w");
  fprintf(f, "[film]\nh2 = 120 nm\n");
  fclose(f);
  cr_expect(sl_compare_dirs(a.path, a.path, 1.0, NULL) == SL_ERR_IO);
  cr_expect(strstr(sl_error_message(), "unit") != NULL, "%s", sl_error_message());
  remove_dir(&a);
  remove_dir(&b);
}

Test(compare, nan_is_over_tolerance)
{
  tmpdir a, b;
  make_dir(&a);
  make_dir(&b);
  write_deck(&a, 1.2e-7);
  write_profiles(&a, 8, 1e-5, 0, 0.0);
  write_profiles(&b, 8, 1e-5, 0, NAN);
  cr_expect(sl_compare_dirs(a.path, b.path, 1e300, NULL) == 1);
  remove_dir(&a);
  remove_dir(&b);
}
