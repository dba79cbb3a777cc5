/*
 * sl_err.c - benchmark helper: error of h in one result against a finer
 * reference result of the same problem, in units of h2.
 *
 *   sl_err A/profiles.csv REF/profiles.csv H2_M [--with-t0] [--a-points] [--ref-points]
 *
 * prints one line:  max_err_h2 rms_err_h2 t_at_max_s x_at_max_m n_times ratio
 *
 * A thin program around the library's one rule for "the error of a run
 * against a finer run of itself", the one `softlevel compare` applies
 * (sl_compare_finer, src/analysis/compare.c): both results read and checked
 * by sl_result (whole results of status ok), their h taken as cell averages
 * (an order-4 result's point values turned back, by its summary.json
 * grid.order), the reference's r fine cells averaged on each coarse cell,
 * every output time of A (t > 0 unless --with-t0) found in REF.  --a-points
 * and --ref-points (what A / REF holds, as bench.sh reads it from
 * summary.json) are checked against grid.order, the library's source of it.
 *
 * Exit status 0, or 1 with a message on stderr.
 */
#include <cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sl_compare.h"
#include "sl_error.h"
#include "sl_result.h"

static void die(const char *msg, const char *arg)
{
  fprintf(stderr, "sl_err: %s%s%s\n", msg, arg ? ": " : "", arg ? arg : "");
  exit(1);
}

/* The result directory of a DIR/profiles.csv argument (malloc'ed). */
static char *dir_of(const char *path)
{
  const char *slash = strrchr(path, '/');
  if (!slash || strcmp(slash + 1, "profiles.csv")) die("expected DIR/profiles.csv", path);
  char *d = strndup(path, (size_t)(slash - path));
  if (!d) die("out of memory", NULL);
  if (!*d) {
    free(d);
    d = strdup("/");
  }
  return d;
}

/* 1 when dir's summary.json says grid.order = 4 (point values). */
static int holds_points(const char *dir)
{
  sl_result *r = NULL;
  if (sl_result_open(&r, dir, SL_RESULT_SUMMARY) < 0) die(sl_error_message(), NULL);
  const cJSON *o = cJSON_GetObjectItemCaseSensitive(
      cJSON_GetObjectItemCaseSensitive(r->summary, "grid"), "order");
  int pts = cJSON_IsNumber(o) && o->valuedouble == 4.0;
  sl_result_close(&r);
  return pts;
}

int main(int argc, char **argv)
{
  const char *usage =
      "usage: sl_err A/profiles.csv REF/profiles.csv H2_M [--with-t0] [--a-points] [--ref-points]";
  if (argc < 4) die(usage, NULL);
  int with_t0 = 0, a_points = 0, ref_points = 0;
  for (int i = 4; i < argc; i++) {
    if (!strcmp(argv[i], "--with-t0"))
      with_t0 = 1;
    else if (!strcmp(argv[i], "--a-points"))
      a_points = 1;
    else if (!strcmp(argv[i], "--ref-points"))
      ref_points = 1;
    else
      die(usage, argv[i]);
  }
  char *e;
  double h2 = strtod(argv[3], &e);
  if (e == argv[3] || *e || !(h2 > 0)) die("H2_M must be a positive number (m)", argv[3]);
  char *a = dir_of(argv[1]), *ref = dir_of(argv[2]);
  if (holds_points(a) != a_points) die("--a-points disagrees with summary.json grid.order", a);
  if (holds_points(ref) != ref_points)
    die("--ref-points disagrees with summary.json grid.order", ref);
  sl_compare_error err;
  if (sl_compare_finer(a, ref, h2, with_t0, &err) < 0) die(sl_error_message(), NULL);
  printf("%.6e %.6e %.9g %.9g %ld %ld\n", err.max, err.rms, err.t_at_max_s, err.x_at_max_m,
         err.ntimes, err.ratio);
  free(a);
  free(ref);
  return 0;
}
