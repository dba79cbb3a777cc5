/*
 * cmd_results.c - the commands that read result directories: compare (two
 * results; exit 0, 1 or 2 of its own), field (the displacement inside the
 * layer), plot (the picture) and collect (a sweep's table).  Their --help
 * text and exit status are in main.c's table of commands.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_internal.h"
#include "sl_compare.h"
#include "sl_error.h"
#include "sl_field.h"
#include "sl_plot.h"
#include "sl_sweep.h"

/* compare has its own exit codes: 0 within tolerance, 1 over, 2 when the
 * comparison cannot be made (any error, the command line included). */
int cmd_compare(int argc, char **argv)
{
  const char *a = NULL, *b = NULL;
  sl_compare_opts o = {1e-4, SL_COMPARE_TABLE, 0, 0.0};
  int rc = SL_OK;
  for (int i = 0; i < argc && rc == SL_OK; i++) {
    if (!strcmp(argv[i], "--csv")) {
      o.format = SL_COMPARE_CSV;
    } else if (!strcmp(argv[i], "--allow-incomplete")) {
      o.allow_incomplete = 1;
    } else if (!strcmp(argv[i], "--scale")) {
      if (++i >= argc)
        rc = SL_SET(SL_ERR_USAGE, "--scale needs a length with its unit, e.g. --scale 120nm");
      else
        rc = sl_compare_parse_length(argv[i], &o.scale_m);
    } else if (!strcmp(argv[i], "--tol")) {
      char *end = NULL;
      if (++i >= argc) {
        rc = SL_SET(SL_ERR_USAGE, "--tol needs a number (in units of h2, or of --scale)");
        break;
      }
      errno = 0;
      o.tol = strtod(argv[i], &end);
      if (end == argv[i] || *end || errno || !(o.tol >= 0) || !isfinite(o.tol))
        rc = SL_SET(SL_ERR_USAGE,
                    "--tol: expected a non-negative number (units of h2, or of "
                    "--scale), got '%s'",
                    argv[i]);
    } else if (argv[i][0] == '-' && argv[i][1]) {
      rc = SL_SET(SL_ERR_USAGE, "unknown option '%s' (see softlevel --help)", argv[i]);
    } else if (!a) {
      a = argv[i];
    } else if (!b) {
      b = argv[i];
    } else {
      rc = SL_SET(SL_ERR_USAGE, "compare takes two directories; unexpected '%s'", argv[i]);
    }
  }
  if (rc == SL_OK && (!a || !b)) rc = SL_SET(SL_ERR_USAGE, "compare needs DIR_A and DIR_B");
  if (rc == SL_OK) rc = sl_compare_dirs(a, b, &o, stdout);
  if (rc < 0) {
    report(rc);
    return EXIT_USAGE;
  }
  return rc; /* 0 within tolerance, 1 not */
}

/* softlevel field DIR [--time T | --all] [--nz N] [-o FILE] [--no-png] */
int cmd_field(int argc, char **argv)
{
  sl_field_opts o = {0, 0.0, 32, NULL, 1, 0};
  const char *dir = NULL;
  int rc = SL_OK;
  for (int i = 0; i < argc && rc == SL_OK; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--no-png")) {
      o.png = 0;
    } else if (!strcmp(a, "--all")) {
      o.all = 1;
    } else if (!strcmp(a, "--time") || !strcmp(a, "--nz") || !strcmp(a, "-o")) {
      if (++i >= argc) {
        rc = SL_SET(SL_ERR_USAGE, "%s needs a value", a);
        break;
      }
      char *end = NULL;
      errno = 0;
      if (!strcmp(a, "-o")) {
        o.csv_path = argv[i];
      } else if (!strcmp(a, "--time")) {
        o.has_time = 1;
        o.time_s = strtod(argv[i], &end);
        if (end && !strcmp(end, "s")) end++; /* "100s" */
        if (end == argv[i] || *end || errno || !(o.time_s >= 0) || !isfinite(o.time_s))
          rc = SL_SET(SL_ERR_USAGE, "--time: expected a time >= 0 in seconds, got '%s'", argv[i]);
      } else {
        long v = strtol(argv[i], &end, 10);
        if (end == argv[i] || *end || errno || v < 1 || v > 100000)
          rc = SL_SET(SL_ERR_USAGE,
                      "--nz: expected a whole number of depth intervals from 1 to "
                      "100000, got '%s'",
                      argv[i]);
        o.nz = v;
      }
    } else if (a[0] == '-' && a[1]) {
      rc = SL_SET(SL_ERR_USAGE, "unknown option '%s' (see softlevel field --help)", a);
    } else if (!dir) {
      dir = a;
    } else {
      rc = SL_SET(SL_ERR_USAGE, "field takes one result directory; unexpected '%s'", a);
    }
  }
  if (rc == SL_OK && !dir)
    rc = SL_SET(SL_ERR_USAGE, "field needs a result DIR (see softlevel field --help)");
  if (rc == SL_OK && o.all && o.has_time)
    rc = SL_SET(SL_ERR_USAGE, "field: --time T is one output time, --all every one: choose one");
  if (rc == SL_OK) rc = sl_field_write(dir, &o, stdout);
  return report(rc);
}

/* softlevel plot DIR [DIR ...] [-o FILE.png] */
int cmd_plot(int argc, char **argv)
{
  const char *out = NULL;
  int nd = 0, rc = SL_OK;
  const char **dirs = calloc((size_t)argc + 1, sizeof *dirs);
  if (!dirs) return report(SL_SET(SL_ERR_NOMEM, "out of memory"));
  for (int i = 0; i < argc && rc == SL_OK; i++) {
    if (!strcmp(argv[i], "-o")) {
      if (++i >= argc || out)
        rc = SL_SET(SL_ERR_USAGE, out ? "-o given twice" : "-o needs a FILE.png");
      else
        out = argv[i];
    } else if (argv[i][0] == '-' && argv[i][1]) {
      rc = SL_SET(SL_ERR_USAGE, "unknown option '%s' (see softlevel plot --help)", argv[i]);
    } else {
      dirs[nd++] = argv[i];
    }
  }
  if (rc == SL_OK && nd == 0)
    rc = SL_SET(SL_ERR_USAGE, "plot needs at least one result DIR (see softlevel plot --help)");
  if (rc == SL_OK) rc = sl_plot_write(dirs, nd, out, stdout);
  free(dirs);
  return report(rc);
}

int cmd_collect(int argc, char **argv)
{
  if (argc != 1) return report(SL_SET(SL_ERR_USAGE, "collect takes exactly one sweep DIR"));
  int rc = sl_sweep_collect(argv[0], stdout);
  return rc == SL_ERR_SOLVER ? (report(rc), EXIT_FAIL) : report(rc);
}
