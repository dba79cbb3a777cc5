/*
 * main.c - the command line of softlevel (nothing else lives here).
 *
 *   softlevel run DECK [-o DIR] [--force] [-q]      integrate the nonlinear equation
 *   softlevel linear DECK [-o DIR] [--force] [-q]   the paper's linear Fourier solution
 *   softlevel check DECK                            validate, print parameters in SI
 *   softlevel compare DIR_A DIR_B [--tol X] [--csv] differences of two result directories
 *   softlevel sweep FILE [-o DIR] [--jobs N] [--resume] [--slurm] [--dry-run]
 *                                                   a parameter study (sl_sweep.h)
 *   softlevel collect DIR                           its table DIR/sweep.csv
 *   softlevel --help | --version
 *
 * Exit status: 0 done; 1 an input/output or library failure; 2 bad deck or
 * bad command line (including a non-empty output directory without --force);
 * 3 the solver failed; 130 interrupted.
 */
#include <errno.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sl_compare.h"
#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_output.h"
#include "sl_params.h"
#include "sl_sweep.h"

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2, EXIT_SOLVER = 3, EXIT_INTERRUPTED = 130 };

static void usage(FILE *f)
{
  fprintf(f,
          "usage: softlevel run DECK [--set S.K=V]... [-o DIR] [--force] [-q]\n"
          "       softlevel linear DECK [--set S.K=V]... [-o DIR] [--force] [-q]\n"
          "       softlevel check DECK [--set S.K=V]...\n"
          "       softlevel compare DIR_A DIR_B [--tol X] [--csv]\n"
          "       softlevel sweep FILE [-o DIR] [--jobs N] [--resume] [--slurm] [--dry-run]\n"
          "       softlevel collect DIR\n"
          "       softlevel --help | --version\n");
}

static void help(void)
{
  printf("softlevel %s - elastocapillary levelling of a thin viscous film with a step,\n"
         "on a soft elastic layer bonded to a rigid wafer (Rivetti et al. 2017), solved in\n"
         "full nonlinear lubrication form with CVODE (BDF, Newton-Krylov, KLU preconditioner).\n\n",
         SL_VERSION);
  usage(stdout);
  printf("\ncommands:\n"
         "  run      integrate from the sharp step; writes profiles.csv, series.csv,\n"
         "           summary.json and deck.ini into DIR (default output/<deck name>/)\n"
         "  linear   the linear Fourier solution (lubrication, Stokes or rigid) on the\n"
         "           deck's grid and times, same files (default output/<deck name>_linear/)\n"
         "  check    validate a deck and print its parameters in SI with derived quantities\n"
         "  compare  max and RMS differences of h and delta between two result\n"
         "           directories at their common output times; exit 1 if any max\n"
         "           difference exceeds X (in units of h2, default 1e-4)\n"
         "  sweep    expand a sweep file into decks/, manifest.csv and the runs in DIR\n"
         "           (default output/<sweep name>/) and run them with GNU parallel\n"
         "           (--jobs N at once, default: the CPUs), or write a Slurm job array\n"
         "           (--slurm); --resume reruns what is missing or failed; --dry-run\n"
         "           lists what would run (README: sweep files)\n"
         "  collect  one table DIR/sweep.csv of a sweep: a row per run and output time\n\n"
         "options:\n"
         "  -o DIR   output directory\n"
         "  --force  write into a non-empty DIR (files are replaced atomically)\n"
         "  -q       no progress line and no table\n"
         "  --set section.key=value\n"
         "           override one deck key (repeatable), checked like a deck line;\n"
         "           substrate.type=rigid drops the deck's elastic keys\n\n"
         "exit status: 0 done, 1 I/O or library failure, 2 bad deck or command line,\n"
         "             3 the solver failed (outputs so far kept), 130 interrupted;\n"
         "             sweep and collect: 1 when some runs did not finish or are not ok\n\n"
         "deck keys (INI; every dimensional value needs a unit, e.g. 120 nm, 30 mN/m):\n");
  sl_deck_print_help(stdout);
}

static int exit_code(int rc)
{
  switch (rc) {
  case SL_OK: return EXIT_OK;
  case SL_ERR_DECK:
  case SL_ERR_USAGE:
  case SL_ERR_EXISTS: return EXIT_USAGE;
  case SL_ERR_SOLVER: return EXIT_SOLVER;
  case SL_ERR_INTERRUPTED: return EXIT_INTERRUPTED;
  default: return EXIT_FAIL;
  }
}

static int report(int rc)
{
  if (rc < 0) {
    const char *m = sl_error_message();
    fprintf(stderr, "softlevel: %s\n", m[0] ? m : sl_strerror(rc));
  }
  return exit_code(rc);
}

/* output/<basename of deck without extension><suffix> */
static void default_dir(const char *deck, const char *suffix, char *out, size_t len)
{
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s", deck);
  char *b = basename(tmp);
  char *dot = strrchr(b, '.');
  if (dot && dot != b) *dot = '\0';
  snprintf(out, len, "output/%s%s", b, suffix);
}

/* ---------------------------------------------------------- --set overrides
 * `--set section.key=value` (repeatable) for run, linear and check: the
 * strings go to sl_deck_load_set, which checks them like deck lines. */
#define MAX_SETS 256

typedef struct {
  const char *v[MAX_SETS];
  int n;
} set_list;

/* argv[*i] is "--set": take its argument.  SL_OK or SL_ERR_USAGE. */
static int take_set(int argc, char **argv, int *i, set_list *s)
{
  if (++*i >= argc)
    return sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "--set needs section.key=value (e.g. --set substrate.mu=10kPa)");
  if (s->n == MAX_SETS)
    return sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "--set: expected at most %d overrides, got more", MAX_SETS);
  s->v[s->n++] = argv[*i];
  return SL_OK;
}

/* Load deck with the overrides; their notes (keys dropped) go to stderr. */
static int load_deck(const char *deck, const set_list *s, sl_params *p)
{
  char note[2048];
  int rc = sl_deck_load_set(deck, s->v, s->n, p, note, sizeof note);
  if (rc == SL_OK && note[0]) fprintf(stderr, "softlevel: %s", note);
  return rc;
}

static int cmd_solve(int argc, char **argv, int linear)
{
  const char *deck = NULL, *dir = NULL;
  int force = 0, quiet = 0;
  set_list sets = {.n = 0};
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "--set")) {
      int rc = take_set(argc, argv, &i, &sets);
      if (rc < 0) return report(rc);
    } else if (!strcmp(argv[i], "-o")) {
      if (++i >= argc) return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                                                  "-o needs a directory"));
      dir = argv[i];
    } else if (!strcmp(argv[i], "--force")) {
      force = 1;
    } else if (!strcmp(argv[i], "-q")) {
      quiet = 1;
    } else if (argv[i][0] == '-' && argv[i][1]) {
      return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                                 "unknown option '%s' (see softlevel --help)", argv[i]));
    } else if (!deck) {
      deck = argv[i];
    } else {
      return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                                 "one deck only; unexpected '%s'", argv[i]));
    }
  }
  if (!deck)
    return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                               "%s needs a DECK (see softlevel --help)", linear ? "linear" : "run"));

  static sl_params p; /* large (the output-time table): keep it off the stack */
  int rc = load_deck(deck, &sets, &p);
  if (rc < 0) return report(rc);
  if (!linear && p.liquid == SL_LIQUID_STOKES)
    return report(sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                               "%s: [model] liquid = stokes: `run` integrates the lubrication "
                               "equation; the Stokes-elastic model is available as a linear "
                               "solution only (softlevel linear %s)",
                               deck, deck));
  sl_deck_warn(stderr, &p);

  char dbuf[4096];
  if (!dir) {
    default_dir(deck, linear ? "_linear" : "", dbuf, sizeof dbuf);
    dir = dbuf;
  }
  if ((rc = sl_output_prepare_dir(dir, force)) < 0) return report(rc);

  sl_driver_install_signals();
  sl_driver_opts o = {dir, !quiet && isatty(STDERR_FILENO), !quiet};
  sl_run_info info;
  rc = linear ? sl_driver_linear(&p, &o, &info) : sl_driver_run(&p, &o, &info);
  if (rc >= 0 && !quiet && !linear)
    printf("%ld steps, %.3f s wall, Krylov/Newton %.2f; results in %s/\n", info.stats.steps,
           info.wall_s,
           info.stats.newton_iters ? (double)info.stats.krylov_iters / (double)info.stats.newton_iters
                                   : 0.0,
           dir);
  return report(rc);
}

static int cmd_check(int argc, char **argv)
{
  const char *deck = NULL;
  set_list sets = {.n = 0};
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "--set")) {
      int rc = take_set(argc, argv, &i, &sets);
      if (rc < 0) return report(rc);
    } else if (deck || (argv[i][0] == '-' && argv[i][1])) {
      return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                                 "check takes exactly one DECK and --set options; "
                                 "unexpected '%s'", argv[i]));
    } else {
      deck = argv[i];
    }
  }
  if (!deck)
    return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                               "check takes exactly one DECK"));
  static sl_params p;
  int rc = load_deck(deck, &sets, &p);
  if (rc < 0) return report(rc);
  sl_deck_print_check(stdout, &p);
  sl_deck_warn(stdout, &p);
  return EXIT_OK;
}

static int cmd_compare(int argc, char **argv)
{
  const char *a = NULL, *b = NULL;
  double tol = 1e-4;
  sl_compare_format fmt = SL_COMPARE_TABLE;
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "--csv")) {
      fmt = SL_COMPARE_CSV;
    } else if (!strcmp(argv[i], "--tol")) {
      char *end = NULL;
      if (++i >= argc) return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                                                  "--tol needs a number (in units of h2)"));
      errno = 0;
      tol = strtod(argv[i], &end);
      if (end == argv[i] || *end || errno || !(tol >= 0))
        return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                                   "--tol: expected a non-negative number (units of h2), got '%s'",
                                   argv[i]));
    } else if (!a) {
      a = argv[i];
    } else if (!b) {
      b = argv[i];
    } else {
      return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                                 "compare takes two directories; unexpected '%s'", argv[i]));
    }
  }
  if (!a || !b)
    return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                               "compare needs DIR_A and DIR_B"));
  int rc = sl_compare_dirs_fmt(a, b, tol, fmt, stdout);
  if (rc < 0) return report(rc);
  return rc; /* 0 within tolerance, 1 not */
}

/* ---------------------------------------------------------- sweep, collect */

/* The absolute path of this binary, which a sweep's jobs call. */
static int self_path(char *buf, size_t len)
{
  ssize_t n = readlink("/proc/self/exe", buf, len - 1);
  if (n <= 0 || (size_t)n >= len - 1)
    return sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__,
                        "cannot find the absolute path of softlevel (/proc/self/exe)");
  buf[n] = '\0';
  return SL_OK;
}

static int cmd_sweep(int argc, char **argv)
{
  static char bin[4096];
  long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  sl_sweep_opts o = {.jobs = cpus > 0 ? (int)cpus : 1, .bin = bin};
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "-o")) {
      if (++i >= argc) return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                                                  "-o needs a directory"));
      o.dir = argv[i];
    } else if (!strcmp(argv[i], "--jobs") || !strcmp(argv[i], "-j")) {
      char *end = NULL;
      errno = 0;
      long j = ++i < argc ? strtol(argv[i], &end, 10) : 0;
      if (i >= argc || end == argv[i] || *end || errno || j < 1 || j > 100000)
        return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                                   "--jobs: expected a number of runs at once in [1, 100000], "
                                   "got '%s'", i < argc ? argv[i] : ""));
      o.jobs = (int)j;
    } else if (!strcmp(argv[i], "--resume")) {
      o.resume = 1;
    } else if (!strcmp(argv[i], "--slurm")) {
      o.slurm = 1;
    } else if (!strcmp(argv[i], "--dry-run")) {
      o.dry_run = 1;
    } else if (argv[i][0] == '-' && argv[i][1]) {
      return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                                 "unknown option '%s' (see softlevel --help)", argv[i]));
    } else if (!o.file) {
      o.file = argv[i];
    } else {
      return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                                 "one sweep file only; unexpected '%s'", argv[i]));
    }
  }
  if (!o.file)
    return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                               "sweep needs a FILE (see softlevel --help)"));
  int rc = self_path(bin, sizeof bin);
  if (rc == SL_OK) rc = sl_sweep_run(&o, stdout);
  sl_deck_finalize();
  /* some runs failed: exit 1 (their own exit values are in DIR/joblog) */
  return rc == SL_ERR_SOLVER ? (report(rc), EXIT_FAIL) : report(rc);
}

static int cmd_collect(int argc, char **argv)
{
  if (argc != 1)
    return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                               "collect takes exactly one sweep DIR"));
  int rc = sl_sweep_collect(argv[0], stdout);
  return rc == SL_ERR_SOLVER ? (report(rc), EXIT_FAIL) : report(rc);
}

int main(int argc, char **argv)
{
  if (argc < 2) {
    usage(stderr);
    return EXIT_USAGE;
  }
  const char *cmd = argv[1];
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
    help();
    return EXIT_OK;
  }
  if (!strcmp(cmd, "--version")) {
    printf("softlevel %s\n", SL_VERSION);
    return EXIT_OK;
  }
  int rc;
  if (!strcmp(cmd, "run") || !strcmp(cmd, "linear") || !strcmp(cmd, "check")) {
    if (!strcmp(cmd, "check"))
      rc = cmd_check(argc - 2, argv + 2);
    else
      rc = cmd_solve(argc - 2, argv + 2, !strcmp(cmd, "linear"));
    sl_deck_finalize();
    return rc;
  }
  if (!strcmp(cmd, "compare")) return cmd_compare(argc - 2, argv + 2);
  if (!strcmp(cmd, "sweep")) return cmd_sweep(argc - 2, argv + 2);
  if (!strcmp(cmd, "collect")) return cmd_collect(argc - 2, argv + 2);
  fprintf(stderr, "softlevel: unknown command '%s'\n", cmd);
  usage(stderr);
  return EXIT_USAGE;
}
