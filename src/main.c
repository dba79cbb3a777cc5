/*
 * main.c - the command line of softlevel (nothing else lives here).
 *
 *   softlevel run DECK [-o DIR] [--force] [-q]      integrate the nonlinear equation
 *   softlevel linear DECK [-o DIR] [--force] [-q]   the paper's linear Fourier solution
 *   softlevel check DECK                            validate, print parameters in SI
 *   softlevel compare DIR_A DIR_B [--tol X] [--csv] [--scale L] [--allow-incomplete]
 *                                                   differences of two result directories
 *   softlevel field DIR [--time T] [--nz N] [-o FILE] [--no-png]
 *                                                   displacement field inside the layer
 *   softlevel --help | --version | CMD --help   (CMD --help: that command alone)
 *
 * Exit status: 0 done; 1 an input/output or library failure; 2 bad deck or
 * bad command line (including a non-empty output directory without --force);
 * 3 the solver failed; 130 interrupted.  compare: 0 within tolerance, 1 over,
 * 2 the comparison cannot be made.
 */
#include <errno.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sl_compare.h"
#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_field.h"
#include "sl_output.h"
#include "sl_params.h"

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2, EXIT_SOLVER = 3, EXIT_INTERRUPTED = 130 };

/* One row per command: its synopsis (usage, --help) and its own help
 * (softlevel CMD --help). */
static const struct {
  const char *name, *synopsis, *help;
  const char *exits; /* NULL: exit_text */
} commands[] = {
    {"run", "softlevel run DECK [-o DIR] [--force] [-q]",
     "Integrate the nonlinear equation from the sharp step with CVODE and write\n"
     "profiles.csv, series.csv, summary.json and deck.ini into DIR.\n\n"
     "  -o DIR   output directory (default output/<deck name>/, relative to the\n"
     "           current directory)\n"
     "  --force  write into a non-empty DIR (files are replaced atomically)\n"
     "  -q       no progress line and no table\n",
     NULL},
    {"linear", "softlevel linear DECK [-o DIR] [--force] [-q]",
     "Evaluate the paper's linear Fourier solution (lubrication, Stokes with\n"
     "[model] liquid = stokes, or rigid) on the deck's grid and output times and\n"
     "write the same four files as run.\n\n"
     "  -o DIR   output directory (default output/<deck name>_linear/)\n"
     "  --force  write into a non-empty DIR\n"
     "  -q       no table\n",
     NULL},
    {"check", "softlevel check DECK",
     "Validate a deck and print its parameters in SI with derived quantities\n"
     "(h0, l_e, dx, ...) and any warnings; writes nothing.  The deck keys are\n"
     "listed by softlevel --help.\n",
     "exit status: 0 a valid deck (warnings do not count), 2 a bad deck or command line\n"},
    {"compare", "softlevel compare DIR_A DIR_B [--tol X] [--csv] [--scale L] [--allow-incomplete]",
     "Max and RMS differences of h and delta between two result directories at\n"
     "their common output times t > 0, in units of h2 (A and B must have the same\n"
     "h2) and in metres.\n\n"
     "  --tol X             largest max difference allowed, in units of h2 or of\n"
     "                      --scale (default 1e-4)\n"
     "  --csv               machine-readable rows t_s,max_dh_h2,rms_dh_h2,\n"
     "                      max_ddelta_h2,rms_ddelta_h2 instead of the table\n"
     "  --scale L           measure differences in units of the length L (120nm,\n"
     "                      0.5um) instead of h2; needed when the h2 differ\n"
     "  --allow-incomplete  accept a summary.json status other than ok and compare\n"
     "                      the output times that were completed\n",
     "exit status: 0 every max difference within X, 1 a difference over X,\n"
     "             2 the comparison cannot be made (command line, a file missing,\n"
     "             unparsable or truncated, a NaN, different grids or h2, an\n"
     "             incomplete run, no shared output time t > 0): the message says\n"
     "             which file and why\n"},
    {"field", "softlevel field DIR [--time T] [--nz N] [-o FILE] [--no-png]",
     "The displacement field inside the elastic layer of a result (docs/model.md\n"
     "§4), from its surface pressure at every output time: DIR/field.csv with\n"
     "t_s,x_m,z_m,ux_m,uz_m (z the depth: 0 at the surface, s0 at the wafer; ux\n"
     "along +x, uz positive up like delta_m) and the map DIR/field.png (|u| and\n"
     "arrows) of the last output time, or of --time.\n\n"
     "  --time T   only the output time T (seconds; must be one of DIR's output\n"
     "             times to 1e-9 relative, the message lists them)\n"
     "  --nz N     N depth intervals, N + 1 depths (default 32)\n"
     "  -o FILE    the CSV path (default DIR/field.csv); the PNG is FILE with .png\n"
     "  --no-png   no map (gnuplot not needed)\n",
     "exit status: 0 done, 1 a file could not be written or gnuplot failed,\n"
     "             2 bad command line, DIR not a result, a rigid substrate, or T\n"
     "             not an output time\n"},
};

#define NCOMMANDS (sizeof commands / sizeof commands[0])

static const char exit_text[] =
    "exit status: 0 done, 1 I/O or library failure, 2 bad deck or command line,\n"
    "             3 the solver failed (outputs so far kept), 130 interrupted\n";


static void usage(FILE *f)
{
  for (size_t i = 0; i < NCOMMANDS; i++)
    fprintf(f, "%s %s\n", i ? "      " : "usage:", commands[i].synopsis);
  fprintf(f, "       softlevel --help | --version | CMD --help\n");
}

static void help(void)
{
  printf("softlevel %s - elastocapillary levelling of a thin viscous film with a step,\n"
         "on a soft elastic layer bonded to a rigid wafer (Rivetti et al. 2017), solved in\n"
         "full nonlinear lubrication form with CVODE (BDF, Newton-Krylov, KLU preconditioner).\n\n",
         SL_VERSION);
  usage(stdout);
  printf("\ncommands (softlevel CMD --help for one):\n"
         "  run      integrate from the sharp step; writes profiles.csv, series.csv,\n"
         "           summary.json and deck.ini into DIR (default output/<deck name>/)\n"
         "  linear   the linear Fourier solution (lubrication, Stokes or rigid) on the\n"
         "           deck's grid and times, same files (default output/<deck name>_linear/)\n"
         "  check    validate a deck and print its parameters in SI with derived quantities\n"
         "  compare  max and RMS differences of h and delta between two result\n"
         "           directories at their common output times t > 0, in units of h2\n"
         "  field    the displacement field inside the elastic layer of a result (CSV, PNG)\n\n"
         "options:\n"
         "  -o DIR   output directory\n"
         "  --force  write into a non-empty DIR (files are replaced atomically)\n"
         "  -q       no progress line and no table\n\n"
         "%s             compare: 0 within, 1 over tolerance, 2 cannot compare\n\n",
         exit_text);
  sl_deck_print_help(stdout);
}

/* softlevel CMD --help: 1 if CMD is a command (its help printed), else 0. */
static int command_help(const char *cmd)
{
  for (size_t i = 0; i < NCOMMANDS; i++)
    if (!strcmp(cmd, commands[i].name)) {
      printf("usage: %s\n\n%s\n%s", commands[i].synopsis, commands[i].help,
             commands[i].exits ? commands[i].exits : exit_text);
      return 1;
    }
  return 0;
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

static int cmd_solve(int argc, char **argv, int linear)
{
  const char *deck = NULL, *dir = NULL;
  int force = 0, quiet = 0;
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "-o")) {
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
  int rc = sl_deck_load(deck, &p);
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
  if (argc != 1)
    return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                               "check takes exactly one DECK"));
  static sl_params p;
  int rc = sl_deck_load(argv[0], &p);
  if (rc < 0) return report(rc);
  sl_deck_print_check(stdout, &p);
  sl_deck_warn(stdout, &p);
  return EXIT_OK;
}

/* compare has its own exit codes: 0 within tolerance, 1 over, 2 when the
 * comparison cannot be made (any error, the command line included). */
static int cmd_compare(int argc, char **argv)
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
        rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                          "--scale needs a length with its unit, e.g. --scale 120nm");
      else
        rc = sl_compare_parse_length(argv[i], &o.scale_m);
    } else if (!strcmp(argv[i], "--tol")) {
      char *end = NULL;
      if (++i >= argc) {
        rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                          "--tol needs a number (in units of h2, or of --scale)");
        break;
      }
      errno = 0;
      o.tol = strtod(argv[i], &end);
      if (end == argv[i] || *end || errno || !(o.tol >= 0) || !isfinite(o.tol))
        rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                          "--tol: expected a non-negative number (units of h2, or of "
                          "--scale), got '%s'",
                          argv[i]);
    } else if (argv[i][0] == '-' && argv[i][1]) {
      rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "unknown option '%s' (see softlevel --help)", argv[i]);
    } else if (!a) {
      a = argv[i];
    } else if (!b) {
      b = argv[i];
    } else {
      rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "compare takes two directories; unexpected '%s'", argv[i]);
    }
  }
  if (rc == SL_OK && (!a || !b))
    rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                      "compare needs DIR_A and DIR_B");
  if (rc == SL_OK) rc = sl_compare_dirs(a, b, &o, stdout);
  if (rc < 0) {
    report(rc);
    return EXIT_USAGE;
  }
  return rc; /* 0 within tolerance, 1 not */
}

/* softlevel field DIR [--time T] [--nz N] [-o FILE] [--no-png] */
static int cmd_field(int argc, char **argv)
{
  sl_field_opts o = {0, 0.0, 32, NULL, 1};
  const char *dir = NULL;
  int rc = SL_OK;
  for (int i = 0; i < argc && rc == SL_OK; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--no-png")) {
      o.png = 0;
    } else if (!strcmp(a, "--time") || !strcmp(a, "--nz") || !strcmp(a, "-o")) {
      if (++i >= argc) {
        rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__, "%s needs a value", a);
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
          rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                            "--time: expected a time >= 0 in seconds, got '%s'", argv[i]);
      } else {
        long v = strtol(argv[i], &end, 10);
        if (end == argv[i] || *end || errno || v < 1 || v > 100000)
          rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                            "--nz: expected a whole number of depth intervals from 1 to "
                            "100000, got '%s'",
                            argv[i]);
        o.nz = v;
      }
    } else if (a[0] == '-' && a[1]) {
      rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "unknown option '%s' (see softlevel field --help)", a);
    } else if (!dir) {
      dir = a;
    } else {
      rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "field takes one result directory; unexpected '%s'", a);
    }
  }
  if (rc == SL_OK && !dir)
    rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                      "field needs a result DIR (see softlevel field --help)");
  if (rc == SL_OK) rc = sl_field_write(dir, &o, stdout);
  return report(rc);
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
  for (int i = 2; i < argc; i++)
    if ((!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) && command_help(cmd))
      return EXIT_OK;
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
  if (!strcmp(cmd, "field")) {
    rc = cmd_field(argc - 2, argv + 2);
    sl_deck_finalize();
    return rc;
  }
  fprintf(stderr, "softlevel: unknown command '%s'\n", cmd);
  usage(stderr);
  return EXIT_USAGE;
}
