/*
 * cmd_sweep.c - `softlevel sweep FILE`: its options, and the absolute path
 * of this binary that the sweep's jobs call (sl_sweep.h runs the sweep).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_internal.h"
#include "sl_deck.h"
#include "sl_error.h"
#include "sl_sweep.h"

/* The absolute path of this binary, which a sweep's jobs call. */
static int self_path(char *buf, size_t len)
{
  ssize_t n = readlink("/proc/self/exe", buf, len - 1);
  if (n <= 0 || (size_t)n >= len - 1)
    return SL_SET(SL_ERR_IO, "cannot find the absolute path of softlevel (/proc/self/exe)");
  buf[n] = '\0';
  return SL_OK;
}

int cmd_sweep(int argc, char **argv)
{
  static char bin[4096];
  long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  sl_sweep_opts o = {.jobs = cpus > 0 ? (int)cpus : 1, .bin = bin};
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "-o")) {
      if (++i >= argc) return report(SL_SET(SL_ERR_USAGE, "-o needs a directory"));
      o.dir = argv[i];
    } else if (!strcmp(argv[i], "--jobs") || !strcmp(argv[i], "-j")) {
      char *end = NULL;
      errno = 0;
      long j = ++i < argc ? strtol(argv[i], &end, 10) : 0;
      if (i >= argc || end == argv[i] || *end || errno || j < 1 || j > 100000)
        return report(SL_SET(SL_ERR_USAGE,
                             "--jobs: expected a number of runs at once in [1, 100000], "
                             "got '%s'",
                             i < argc ? argv[i] : ""));
      o.jobs = (int)j;
    } else if (!strcmp(argv[i], "--resume")) {
      o.resume = 1;
    } else if (!strcmp(argv[i], "--slurm")) {
      o.slurm = 1;
    } else if (!strcmp(argv[i], "--dry-run")) {
      o.dry_run = 1;
    } else if (argv[i][0] == '-' && argv[i][1]) {
      return report(SL_SET(SL_ERR_USAGE, "unknown option '%s' (see softlevel --help)", argv[i]));
    } else if (!o.file) {
      o.file = argv[i];
    } else {
      return report(SL_SET(SL_ERR_USAGE, "one sweep file only; unexpected '%s'", argv[i]));
    }
  }
  if (!o.file) return report(SL_SET(SL_ERR_USAGE, "sweep needs a FILE (see softlevel --help)"));
  int rc = self_path(bin, sizeof bin);
  if (rc == SL_OK) rc = sl_sweep_run(&o, stdout);
  sl_deck_finalize();
  /* some runs failed: exit 1 (their own exit values are in DIR/joblog) */
  return rc == SL_ERR_SOLVER ? (report(rc), EXIT_FAIL) : report(rc);
}
