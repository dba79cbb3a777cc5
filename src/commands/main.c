/*
 * main.c - the command line of softlevel (nothing else lives here): the
 * dispatch to the commands, the general --help, --version and CMD --help,
 * the exit status of an error, and the --set option that run, linear and
 * check share.  Each command parses its own options in cmd_run.c (run,
 * linear, check), cmd_results.c (compare, field, plot, collect) or
 * cmd_sweep.c (sweep), sharing cli_internal.h with this file.
 *
 *   softlevel run DECK [--set S.K=V]... [-o DIR] [--force | --resume] [--estimate] [-q]
 *                                                   integrate the nonlinear equation
 *   softlevel linear DECK [-o DIR] [--force] [-q]   the paper's linear Fourier solution
 *   softlevel check DECK [--json | --no-effects]    validate, print parameters in SI,
 *                                                   what the scene needs (sl_scene.h)
 *   softlevel compare DIR_A DIR_B [--tol X] [--csv] [--scale L] [--allow-incomplete]
 *                                                   differences of two result directories
 *   softlevel sweep FILE [-o DIR] [--jobs N] [--resume] [--slurm] [--dry-run]
 *                                                   a parameter study (sl_sweep.h)
 *   softlevel collect DIR                           its table DIR/sweep.csv
 *   softlevel field DIR [--time T | --all] [--nz N] [-o FILE] [--no-png]
 *                                                   displacement field inside the layer
 *   softlevel plot DIR [DIR ...] [-o FILE.png]      pictures of results (sl_plot.h)
 *   softlevel fit FIT [-o DIR] [--force] [--jobs N] [--profile] [-q]
 *                                                   deck parameters from scans (sl_fit.h)
 *   softlevel --help | --version | CMD --help   (CMD --help: that command alone)
 *   run, linear and check take --set section.key=value (repeatable).
 *
 * Exit status: 0 done; 1 an input/output or library failure; 2 bad deck or
 * bad command line (including a non-empty output directory without --force);
 * 3 the solver failed; 130 interrupted (SIGINT, SIGTERM, SIGHUP).  compare:
 * 0 within tolerance, 1 over, 2 the comparison cannot be made.  A failed
 * write to stdout (a full disk, a closed pipe) is an error too: exit 1 when
 * nothing else went wrong (for compare, 2: its 1 means "over tolerance").
 * Every message that names a path prints it through sl_text_printable.
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "cli_internal.h"
#include "sl_deck.h"
#include "sl_error.h"
#include "sl_fit_cmd.h"
#include "sl_params.h"
#include "sl_restart.h"
#include "sl_text.h"

/* One row per command: its synopsis (usage, --help) and its own help
 * (softlevel CMD --help). */
static const struct {
  const char *name, *synopsis, *help;
  const char *exits; /* NULL: exit_text */
} commands[] = {
    {"run", "softlevel run DECK [--set S.K=V]... [-o DIR] [--force | --resume] [--estimate] [-q]",
     "Integrate the nonlinear equation from the sharp step with CVODE and write\n"
     "profiles.csv, series.csv, summary.json and deck.ini into DIR.\n\n"
     "  DECK     a deck file, or the name of a shipped example when there is no\n"
     "           such file here: NAME.deck here, then NAME or NAME.deck in\n"
     "           EXE/../share/softlevel/inputs/ (make install) or EXE/../inputs/\n"
     "           (the repository's bin/), e.g. softlevel run paper_fig5; the same\n"
     "           for linear and check\n"
     "  -o DIR   output directory (default output/<deck name>/, relative to the\n"
     "           current directory; with --set, output/<deck name>.KEY=VALUE...,\n"
     "           a directory of its own: blanks dropped, any character but\n"
     "           A-Z a-z 0-9 . _ = - made '_', a long name cut and ended by a hash)\n"
     "  --force  write into a non-empty DIR (its previous results are removed first)\n"
     "  --resume continue the interrupted or failed run in DIR from its last\n"
     "           complete output time, from DIR's own files (a restart's source\n"
     "           is not needed); same deck, --set included, except that\n"
     "           " SL_RESUME_MAY_CHANGE_TEXT " may change (the fixes\n"
     "           a solver failure suggests; deck.ini then follows); a complete\n"
     "           run is left as it is, another command's result is refused\n"
     "  --estimate  also run cells/8, cells/4 and cells/2 at rtol/10 and write an\n"
     "           a-posteriori error estimate per output time into summary.json\n"
     "           (error_estimate; cells divisible by 16, >= 128; not with a restart)\n"
     "  [initial] shape = restart: the start is read before DIR is touched;\n"
     "           from = DIR itself is refused, and so is a start at or after\n"
     "           the last output time (nothing to compute)\n"
     "  -q       no progress line and no table\n"
     "  --set S.K=V  override deck key K of section S (repeatable), checked like\n"
     "           a deck line; substrate.type=rigid drops the deck's elastic keys\n\n"
     "Accuracy (docs/accuracy.md):\n"
     "  [solver] rtol = auto (the default) is 3 x the grid error expected from the\n"
     "           law E = C (dx/w1)^q measured on the bench decks (w1 the levelling\n"
     "           width at the first output), held in [1e-10, 1e-3]; check prints it.\n"
     "  [solver] accuracy = X (in h2, e.g. 1e-5) chooses the cells and rtol: pilot\n"
     "           runs on three coarse grids (Richardson: observed order and error\n"
     "           constant, and the time error per rtol), then the cheapest N and rtol\n"
     "           meeting X; the choice is printed and goes to summary.json (accuracy),\n"
     "           with the estimate of --estimate.  Not with [grid] cells or a\n"
     "           numeric rtol (an error; --set solver.accuracy=X drops them).\n",
     NULL},
    {"linear", "softlevel linear DECK [--set S.K=V]... [-o DIR] [--force] [-q]",
     "Evaluate the paper's linear Fourier solution (lubrication, Stokes with\n"
     "[model] liquid = stokes, or rigid) on the deck's grid and output times and\n"
     "write the same four files as run.\n\n"
     "  -o DIR   output directory (default output/<deck name>_linear/; with --set,\n"
     "           output/<deck name>_linear.KEY=VALUE..., as for run)\n"
     "  --force  write into a non-empty DIR\n"
     "  -q       no table\n"
     "  --set S.K=V  override deck key K of section S (repeatable), checked like\n"
     "           a deck line; substrate.type=rigid drops the deck's elastic keys\n",
     NULL},
    {"check", "softlevel check DECK [--json | --no-effects] [--set S.K=V]...",
     "Validate a deck and print its parameters in SI with derived quantities\n"
     "(h0, l_e, dx, ...) and any warnings, then what the scene needs: the size\n"
     "of each effect (elasticity, drag, nonlinear drag and mobility, wall shear,\n"
     "Stokes, domain ends, grid error) in h2 and nm, which switches can be\n"
     "dropped at [check] tolerance (default 1e-3 h2) and what each saves; writes\n"
     "nothing.  The deck keys are listed by softlevel --help.\n\n"
     "  --json       print the scene report only, as one JSON object\n"
     "  --no-effects the parameters and the deck's warnings only (no solutions are run)\n"
     "  --set S.K=V  override deck key K of section S (repeatable), checked like\n"
     "           a deck line; substrate.type=rigid drops the deck's elastic keys\n",

     "exit status: 0 a valid deck (warnings do not count), 2 a bad deck or command line\n"},
    {"compare", "softlevel compare DIR_A DIR_B [--tol X] [--csv] [--scale L] [--allow-incomplete]",
     "Max and RMS differences of h and delta between two result directories at\n"
     "their common output times t > 0, in units of h2 (A and B must have the same\n"
     "h2) and in metres.  The grids must be the same, or B's a multiple of A's on\n"
     "the same domain (a finer run): both are then taken as cell averages and each\n"
     "of A's cells is given the mean of B's cells in it, so the difference is A's\n"
     "grid error (bench's sl_err applies the same rule).  The t = 0 row is shown,\n"
     "not judged.\n\n"
     "  --tol X             largest max difference allowed, in units of h2 or of\n"
     "                      --scale (default 1e-4)\n"
     "  --csv               machine-readable rows t_s,max_dh_h2,rms_dh_h2,\n"
     "                      max_ddelta_h2,rms_ddelta_h2 instead of the table\n"
     "  --scale L           measure differences in units of the length L (120nm,\n"
     "                      0.5um, any UDUNITS-2 length as in a deck) instead of\n"
     "                      h2; needed when the h2 differ\n"
     "  --allow-incomplete  accept a summary.json status other than ok and compare\n"
     "                      the output times that were completed\n",
     "exit status: 0 every max difference within X, 1 a difference over X,\n"
     "             2 the comparison cannot be made (command line, a file missing,\n"
     "             unparsable or truncated, a NaN, different grids or h2, an\n"
     "             incomplete run, no shared output time t > 0): the message says\n"
     "             which file and why\n"},
    {"sweep", "softlevel sweep FILE [-o DIR] [--jobs N] [--resume] [--slurm] [--dry-run]",
     "Expand a sweep file (INI: [sweep] base = DECK, section.key = values, mode =\n"
     "product | zip) into DIR/decks/, DIR/manifest.csv and the runs in DIR/runs/\n"
     "(DIR default output/<sweep name>/), and run them with GNU parallel.\n\n"
     "  -o DIR      sweep directory\n"
     "  --jobs N    runs at once (default: the CPUs)\n"
     "  --resume    rerun only what is missing or failed (a finished sweep: nothing)\n"
     "  --slurm     write an sbatch job-array script instead of running\n"
     "  --dry-run   list what would run; write nothing\n",
     "exit status: 0 every run ok, 1 some runs did not finish or are not ok (their\n"
     "             own exit values are in DIR/joblog) or DIR is in use by another\n"
     "             sweep, 2 a bad sweep file or command line, 130 stopped by SIGINT,\n"
     "             SIGTERM or SIGHUP (with its runs; --resume continues)\n"},
    {"collect", "softlevel collect DIR",
     "Join a sweep's runs into DIR/sweep.csv: a row per run and output time, the\n"
     "swept parameters (SI) and every series.csv column, status and wall time;\n"
     "failed or missing runs are listed, never dropped.\n",
     "exit status: 0 every run ok, 1 some runs failed or are missing, 2 not a sweep,\n"
     "             or a run that is not a whole result (as compare checks one)\n"},
    {"field", "softlevel field DIR [--time T | --all] [--nz N] [-o FILE] [--no-png]",
     "The displacement field inside the elastic layer of a result (docs/model.md\n"
     "§4), from its surface loads (the pressure, and the wall shear's traction\n"
     "when [model] wall_shear is set) at the last output time (--time: another,\n"
     "--all: every one): DIR/field.csv with t_s,x_m,z_m,ux_m,uz_m (z the depth:\n"
     "0 at the surface, s0 at the wafer; ux along +x, uz positive up like\n"
     "delta_m) and the map DIR/field.png (|u| and arrows) of that time (with\n"
     "--all: the last).\n\n"
     "  --time T   the output time T instead of the last (seconds; must be one of\n"
     "             DIR's output times to 1e-9 relative, the message lists them)\n"
     "  --all      every output time in the CSV (the default deck: 7 times, 43 MB)\n"
     "  --nz N     N depth intervals, N + 1 depths (default 32)\n"
     "  -o FILE    the CSV path (default DIR/field.csv); the PNG is FILE with .png\n"
     "  --no-png   no map (gnuplot not needed)\n\n"
     "DIR must be a whole result, as compare checks one (a failed or interrupted\n"
     "run gives the output times it completed), with the deck.ini of its\n"
     "summary.json. The CSV is refused up front when it would exceed 4 GB\n"
     "(output times x (N + 1) x cells rows of up to 125 bytes).\n",
     "exit status: 0 done, 1 a file could not be written or gnuplot failed,\n"
     "             2 bad command line, DIR not a whole result, a deck.ini edited\n"
     "             since the run, -o a directory, a rigid substrate, T not an output\n"
     "             time, or over 4 GB, 3 the wall shear's implicit pressure did not\n"
     "             converge\n"},
    {"plot", "softlevel plot DIR [DIR ...] [-o FILE.png]",
     "One PNG of six panels (docs/reference/cli.md, plot): h and delta at the\n"
     "output times, the close-ups of the dip and the bump, the width against\n"
     "gamma h0^3 t/eta (log-log, slopes 1/4 and 1/6) and the local exponent\n"
     "d ln w/d ln t against t. Several DIRs are overlaid, a colour each, their\n"
     "names in the legends. Drawn by gnuplot.\n\n"
     "  -o FILE.png  the picture (default: the first DIR's plot.png)\n",
     "exit status: 0 done, 1 gnuplot missing or failed, or the file could not be\n"
     "             written, 2 bad command line, -o a directory, or a DIR that is not a\n"
     "             whole result (as compare checks one)\n"},
    {"fit", "softlevel fit FIT [-o DIR] [--force] [--jobs N] [--profile] [--no-png] [-q]",
     "Fit deck keys to measured profiles (docs/fit.md): the fit file FIT (INI,\n"
     "[fit] base = DECK, data = CSV (t, x, h with units), free = section.key, ...,\n"
     "the bounds 'section.key = LO .. HI' of each, nuisance = x_offset, h_offset,\n"
     "t_offset, noise = 0.5 nm, start = ..., initial = first_scan) by least\n"
     "squares (GSL, Levenberg-Marquardt), every model evaluation a forward run of\n"
     "the deck.  Writes DIR/fit.json (best values, standard errors, correlations,\n"
     "chi-square, verdict), DIR/fit.csv, DIR/best/ (a result of the best fit) and\n"
     "DIR/fit.png.\n\n"
     "  -o DIR     output directory (default output/<fit name>_fit/)\n"
     "  --force    write into a non-empty DIR\n"
     "  --jobs N   forward runs of the Jacobian at once (forked; default 1)\n"
     "  --profile  also the chi-square profile along each free key (DIR/profile.csv)\n"
     "  --no-png   no fit.png (gnuplot not needed)\n"
     "  -q         no progress on stderr\n",
     "exit status: 0 the fit converged (verdict converged, at a bound or not\n"
     "             identifiable: fit.json says which), 1 I/O or gnuplot failure,\n"
     "             2 bad fit file, deck, data or command line (file and line named;\n"
     "             nothing written), 3 not converged (fit.json keeps the last iterate),\n"
     "             130 interrupted\n"},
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
         "           summary.json and deck.ini into DIR (default output/<deck name>/);\n"
         "           DECK may name a shipped example: softlevel run paper_fig5\n"
         "  linear   the linear Fourier solution (lubrication, Stokes or rigid) on the\n"
         "           deck's grid and times, same files (default output/<deck name>_linear/)\n"
         "  check    validate a deck and print its parameters in SI with derived quantities\n"
         "  compare  max and RMS differences of h and delta between two result\n"
         "           directories at their common output times t > 0, in units of h2\n"
         "  sweep    expand a sweep file into decks/, manifest.csv and the runs in DIR\n"
         "           (default output/<sweep name>/) and run them with GNU parallel, or\n"
         "           write a Slurm job array (docs/hpc.md)\n"
         "  collect  one table DIR/sweep.csv of a sweep: a row per run and output time\n"
         "  field    the displacement field inside the elastic layer of a result (CSV, PNG)\n"
         "  plot     profiles, dip and bump, width and local exponent of results (PNG)\n"
         "  fit      deck values (eta, mu, ...) with standard errors from measured scans\n\n"
         "options:\n"
         "  -o DIR   output directory\n"
         "  --force  write into a non-empty DIR (its previous results are removed first)\n"
         "  --resume (run) continue the interrupted or failed run in DIR (same deck;\n"
         "           " SL_RESUME_MAY_CHANGE_TEXT " may change)\n"
         "  -q       no progress line and no table\n"
         "  --set section.key=value\n"
         "           override one deck key (repeatable), checked like a deck line;\n"
         "           substrate.type=rigid drops the deck's elastic keys\n\n"
         "%s             compare: 0 within, 1 over tolerance, 2 cannot compare;\n"
         "             sweep and collect: 1 when some runs did not finish or are not ok\n\n",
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
  case SL_OK:
    return EXIT_OK;
  case SL_ERR_DECK:
  case SL_ERR_USAGE:
  case SL_ERR_EXISTS:
    return EXIT_USAGE;
  case SL_ERR_SOLVER:
    return EXIT_SOLVER;
  case SL_ERR_INTERRUPTED:
    return EXIT_INTERRUPTED;
  default:
    return EXIT_FAIL;
  }
}

int report(int rc)
{
  if (rc < 0) {
    /* the message names paths and quotes deck text: no control character
     * of theirs reaches the terminal */
    static char shown[SL_TEXT_CAP(2048)];
    const char *m = sl_error_message();
    fprintf(stderr, "softlevel: %s\n",
            m[0] ? sl_text_printable(shown, sizeof shown, m) : sl_strerror(rc));
  }
  return exit_code(rc);
}

/* ---------------------------------------------------------- --set overrides
 * (set_list: cli_internal.h) */

/* argv[*i] is "--set": take its argument.  SL_OK or SL_ERR_USAGE. */
int take_set(int argc, char **argv, int *i, set_list *s)
{
  if (++*i >= argc)
    return SL_SET(SL_ERR_USAGE, "--set needs section.key=value (e.g. --set substrate.mu=10kPa)");
  if (s->n == MAX_SETS)
    return SL_SET(SL_ERR_USAGE, "--set: expected at most %d overrides, got more", MAX_SETS);
  s->v[s->n++] = argv[*i];
  return SL_OK;
}

/* Load deck with the overrides; their notes (keys dropped) go to stderr. */
int load_deck(const char *deck, const set_list *s, sl_params *p)
{
  char note[2048];
  int rc = sl_deck_load_set(deck, s->v, s->n, p, note, sizeof note);
  if (rc == SL_OK && note[0]) fprintf(stderr, "softlevel: %s", note);
  return rc;
}

/* The exit status after a command whose output went to stdout: a write
 * that failed there (checked once, at the end, so that a run's results are
 * written whatever happens to its table) turns success into fail_code. */
static int stdout_checked(int code, int fail_code)
{
  errno = 0;
  int flushed = fflush(stdout) == 0;
  if (flushed && !ferror(stdout)) return code;
  fprintf(stderr, "softlevel: cannot write to standard output%s%s\n", flushed ? "" : ": ",
          flushed ? " (a write failed earlier)" : strerror(errno));
  return code == EXIT_OK ? fail_code : code;
}

/* The command; its exit status. */
static int dispatch(int argc, char **argv)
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
    if ((!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) && command_help(cmd)) return EXIT_OK;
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
  if (!strcmp(cmd, "field")) {
    rc = cmd_field(argc - 2, argv + 2);
    sl_deck_finalize();
    return rc;
  }
  if (!strcmp(cmd, "plot")) return cmd_plot(argc - 2, argv + 2);
  if (!strcmp(cmd, "fit")) {
    rc = report(sl_fit_command(argc - 2, argv + 2));
    sl_deck_finalize();
    return rc;
  }
  fprintf(stderr, "softlevel: unknown command '%s'\n", cmd);
  usage(stderr);
  return EXIT_USAGE;
}

int main(int argc, char **argv)
{
#ifdef __GLIBC__
  /* Every block of 128 KiB or more its own mapping, returned to the system
   * when freed: glibc's default raises that threshold to the size of each
   * such block freed (a run's transient start-up arrays), after which the
   * run's large arrays come from the heap, where the freed ones stay
   * resident (bench/memory_parts.md). */
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
#endif
  int rc = dispatch(argc, argv);
  return stdout_checked(rc, argc >= 2 && !strcmp(argv[1], "compare") ? EXIT_USAGE : EXIT_FAIL);
}
