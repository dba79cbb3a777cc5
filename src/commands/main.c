/*
 * main.c - the command line of softlevel (nothing else lives here).
 *
 *   softlevel run DECK [--set S.K=V]... [-o DIR] [--force | --resume] [--estimate] [-q]
 *                                                   integrate the nonlinear equation
 *   softlevel linear DECK [-o DIR] [--force] [-q]   the paper's linear Fourier solution
 *   softlevel check DECK [--json]                   validate, print parameters in SI,
 *                                                   what the scene needs (sl_scene.h)
 *   softlevel compare DIR_A DIR_B [--tol X] [--csv] [--scale L] [--allow-incomplete]
 *                                                   differences of two result directories
 *   softlevel sweep FILE [-o DIR] [--jobs N] [--resume] [--slurm] [--dry-run]
 *                                                   a parameter study (sl_sweep.h)
 *   softlevel collect DIR                           its table DIR/sweep.csv
 *   softlevel field DIR [--time T] [--nz N] [-o FILE] [--no-png]
 *                                                   displacement field inside the layer
 *   softlevel plot DIR [DIR ...] [-o FILE.png]      pictures of results (sl_plot.h)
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
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sl_accuracy.h"
#include "sl_compare.h"
#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_initial.h"
#include "sl_error.h"
#include "sl_field.h"
#include "sl_plot.h"
#include "sl_output.h"
#include "sl_params.h"
#include "sl_restart.h"
#include "sl_scene.h"
#include "sl_text.h"
#include "sl_sweep.h"

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2, EXIT_SOLVER = 3, EXIT_INTERRUPTED = 130 };

/* One row per command: its synopsis (usage, --help) and its own help
 * (softlevel CMD --help). */
static const struct {
  const char *name, *synopsis, *help;
  const char *exits; /* NULL: exit_text */
} commands[] = {
    {"run", "softlevel run DECK [--set S.K=V]... [-o DIR] [--force | --resume] [--estimate] [-q]",
     "Integrate the nonlinear equation from the sharp step with CVODE and write\n"
     "profiles.csv, series.csv, summary.json and deck.ini into DIR.\n\n"
     "  -o DIR   output directory (default output/<deck name>/, relative to the\n"
     "           current directory)\n"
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
     "Accuracy (README: Accuracy):\n"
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
     "  -o DIR   output directory (default output/<deck name>_linear/)\n"
     "  --force  write into a non-empty DIR\n"
     "  -q       no table\n"
     "  --set S.K=V  override deck key K of section S (repeatable), checked like\n"
     "           a deck line; substrate.type=rigid drops the deck's elastic keys\n",
     NULL},
    {"check", "softlevel check DECK [--json] [--set S.K=V]...",
     "Validate a deck and print its parameters in SI with derived quantities\n"
     "(h0, l_e, dx, ...) and any warnings, then what the scene needs: the size\n"
     "of each effect (elasticity, drag, nonlinear drag and mobility, wall shear,\n"
     "Stokes, domain ends, grid error) in h2 and nm, which switches can be\n"
     "dropped at [check] tolerance (default 1e-3 h2) and what each saves; writes\n"
     "nothing.  The deck keys are listed by softlevel --help.\n\n"
     "  --json       print the scene report only, as one JSON object\n"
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
     "             own exit values are in DIR/joblog), 2 a bad sweep file or command line\n"},
    {"collect", "softlevel collect DIR",
     "Join a sweep's runs into DIR/sweep.csv: a row per run and output time, the\n"
     "swept parameters (SI) and every series.csv column, status and wall time;\n"
     "failed or missing runs are listed, never dropped.\n",
     "exit status: 0 every run ok, 1 some runs failed or are missing, 2 not a sweep,\n"
     "             or a run that is not a whole result (as compare checks one)\n"},
    {"field", "softlevel field DIR [--time T] [--nz N] [-o FILE] [--no-png]",
     "The displacement field inside the elastic layer of a result (docs/model.md\n"
     "§4), from its surface loads (the pressure, and the wall shear's traction\n"
     "when [model] wall_shear is set) at every output time: DIR/field.csv with\n"
     "t_s,x_m,z_m,ux_m,uz_m (z the depth: 0 at the surface, s0 at the wafer; ux\n"
     "along +x, uz positive up like delta_m) and the map DIR/field.png (|u| and\n"
     "arrows) of the last output time, or of --time.\n\n"
     "  --time T   only the output time T (seconds; must be one of DIR's output\n"
     "             times to 1e-9 relative, the message lists them)\n"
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
     "One PNG of six panels (README: Pictures): h and delta at the output times, the\n"
     "close-ups of the dip and the bump, the width against gamma h0^3 t/eta (log-log,\n"
     "slopes 1/4 and 1/6) and the local exponent d ln w/d ln t against t. Several\n"
     "DIRs are overlaid, a colour each, their names in the legends. Drawn by gnuplot.\n\n"
     "  -o FILE.png  the picture (default: the first DIR's plot.png)\n",
     "exit status: 0 done, 1 gnuplot missing or failed, or the file could not be\n"
     "             written, 2 bad command line, -o a directory, or a DIR that is not a\n"
     "             whole result (as compare checks one)\n"},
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
         "  sweep    expand a sweep file into decks/, manifest.csv and the runs in DIR\n"
         "           (default output/<sweep name>/) and run them with GNU parallel, or\n"
         "           write a Slurm job array (README: Parameter studies)\n"
         "  collect  one table DIR/sweep.csv of a sweep: a row per run and output time\n"
         "  field    the displacement field inside the elastic layer of a result (CSV, PNG)\n"
         "  plot     profiles, dip and bump, width and local exponent of results (PNG)\n\n"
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
  int force = 0, quiet = 0, resume = 0, estimate = 0;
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
    } else if (!strcmp(argv[i], "--resume") && !linear) {
      resume = 1;
    } else if (!strcmp(argv[i], "--estimate") && !linear) {
      estimate = 1;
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
  if (resume && force)
    return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                               "--resume continues the run in DIR, --force replaces it: "
                               "choose one"));

  static sl_params p; /* large (the output-time table): keep it off the stack */
  int rc = load_deck(deck, &sets, &p);
  if (rc < 0) return report(rc);
  if (!linear && p.liquid == SL_LIQUID_STOKES)
    return report(sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                               "%s: [model] liquid = stokes: `run` integrates the lubrication "
                               "equation; the Stokes-elastic model is available as a linear "
                               "solution only (softlevel linear %s)",
                               deck, deck));
  /* a bad profile is a bad deck: refused before the output directory is
   * touched; a restart is read below, once, and a resume needs none */
  int restart = p.initial == SL_INITIAL_RESTART;
  if (!restart && (rc = sl_initial_check(&p)) < 0) return report(rc);
  int accuracy = !linear && !isnan(p.accuracy);
  if (!accuracy) sl_deck_warn(stderr, &p); /* with accuracy: once the cells are chosen */

  if (estimate && !accuracy && (rc = sl_accuracy_can_estimate(&p)) < 0) return report(rc);

  char dbuf[4096];
  if (!dir) {
    if ((rc = sl_output_default_dir(dbuf, sizeof dbuf, deck, linear ? "_linear" : "")) < 0)
      return report(rc);
    dir = dbuf;
  }
  static char shown[SL_TEXT_CAP(sizeof dbuf)];
  sl_text_printable(shown, sizeof shown, dir);
  struct stat st;
  if (resume && (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)))
    return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                               "--resume: nothing to resume: %s is not a directory", shown));
  /* a restart's state, read before DIR is touched (and refused when DIR is
   * its source); the driver does not read the source again.  --resume
   * starts from DIR's own files instead (below). */
  double *Delta0 = NULL, t0_s = 0.0;
  if (restart && !resume) {
    if (!(Delta0 = malloc((size_t)p.cells * sizeof *Delta0)))
      return report(sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory"));
    if ((rc = sl_restart_start(&p, dir, Delta0, &t0_s)) < 0) {
      free(Delta0);
      return report(rc);
    }
  }
  sl_outdir *od = NULL;
  if ((rc = sl_outdir_open(&od, dir, force || resume)) < 0) {
    free(Delta0);
    return report(rc);
  }

  sl_driver_install_signals();
  sl_driver_opts o = {od, !quiet && isatty(STDERR_FILENO), !quiet, Delta0, t0_s, 0, NULL, NULL,
                      NULL, NULL, 0};
  /* [solver] accuracy: the pilots choose the cells and rtol, and p becomes
   * the final run's deck (sl_accuracy.h); --estimate: the estimate's runs */
  sl_accuracy *acc = NULL;
  if (accuracy || estimate) {
    if (!quiet && accuracy)
      fprintf(stderr, "softlevel: [solver] accuracy = %.3g h2: pilot runs...\n", p.accuracy);
    rc = accuracy ? sl_accuracy_plan(&acc, &p, &p) : sl_accuracy_prepare(&acc, &p);
    if (rc < 0) {
      free(Delta0);
      sl_outdir_close_unused(&od);
      return report(rc);
    }
    if (!quiet) printf("%s\n", sl_accuracy_line(acc));
    if (accuracy) sl_deck_warn(stderr, &p);
    sl_accuracy_driver_opts(acc, &o);
  }
  /* --resume: checked and read under DIR's lock */
  if (resume) {
    int done = 0;
    static char changed[2048];
    rc = sl_restart_resumable(dir, &p, &done, changed, sizeof changed);
    if (rc == SL_OK && done) {
      sl_accuracy_destroy(&acc);
      sl_outdir_close_unused(&od);
      if (!quiet)
        printf("%s/ holds a complete run of this deck (status ok%s): nothing to resume\n", shown,
               changed[0] ? "; with other [solver] settings" : "");
      return EXIT_OK;
    }
    if (rc == SL_OK && !(Delta0 = malloc((size_t)p.cells * sizeof *Delta0)))
      rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
    if (rc == SL_OK) rc = sl_restart_state(dir, NAN, &p, Delta0, &o.t0_s);
    if (rc < 0) {
      free(Delta0);
      sl_accuracy_destroy(&acc);
      sl_outdir_close_unused(&od);
      return report(rc);
    }
    o.Delta0 = Delta0;
    o.resume = 1;
    if (!quiet) printf("resuming %s/ from t = %.6g s\n", shown, o.t0_s);
    if (changed[0]) {
      /* the keys a resume may change (sl_restart.h): said, and deck.ini
       * follows when the run ends */
      static char cs[SL_TEXT_CAP(sizeof changed)];
      fprintf(stderr, "softlevel: --resume with changed %s (deck.ini is rewritten)\n",
              sl_text_printable(cs, sizeof cs, changed));
      o.resume_deck = 1;
    }
  }
  sl_run_info info;
  rc = linear ? sl_driver_linear(&p, &o, &info) : sl_driver_run(&p, &o, &info);
  free(Delta0);
  sl_outdir_close_unused(&od);
  if (rc >= 0 && !quiet && !linear)
    printf("%ld steps, %.3f s wall, Krylov/Newton %.2f; results in %s/\n", info.stats.steps,
           info.wall_s,
           info.stats.newton_iters ? (double)info.stats.krylov_iters / (double)info.stats.newton_iters
                                   : 0.0,
           shown);
  if (rc >= 0 && !quiet && acc && isfinite(sl_accuracy_max_estimate(acc)))
    printf("estimated error: %.3g h2 = %.3g m at most (summary.json error_estimate)\n",
           sl_accuracy_max_estimate(acc), sl_accuracy_max_estimate(acc) * p.h2);
  sl_accuracy_destroy(&acc);
  return report(rc);
}

static int cmd_check(int argc, char **argv)
{
  const char *deck = NULL;
  set_list sets = {.n = 0};
  int json = 0;
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "--set")) {
      int rc = take_set(argc, argv, &i, &sets);
      if (rc < 0) return report(rc);
    } else if (!strcmp(argv[i], "--json")) {
      json = 1;
    } else if (deck || (argv[i][0] == '-' && argv[i][1])) {
      return report(sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                                 "check takes exactly one DECK, --json and --set options; "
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
  if ((rc = sl_initial_check(&p)) < 0) return report(rc);
  if (!json) {
    sl_deck_print_check(stdout, &p);
    sl_deck_warn(stdout, &p);
    fflush(stdout);
  }
  /* what the scene needs (sl_scene.h): after the deck's own report */
  static sl_scene_report sr;
  sl_driver_install_signals();
  if ((rc = sl_scene_assess(&p, &sr)) < 0) return report(rc);
  if (json) {
    if ((rc = sl_scene_print_json(stdout, &p, &sr)) < 0) return report(rc);
  } else {
    sl_scene_print(stdout, &p, &sr);
  }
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


/* softlevel plot DIR [DIR ...] [-o FILE.png] */
static int cmd_plot(int argc, char **argv)
{
  const char *out = NULL;
  int nd = 0, rc = SL_OK;
  const char **dirs = calloc((size_t)argc + 1, sizeof *dirs);
  if (!dirs) return report(sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory"));
  for (int i = 0; i < argc && rc == SL_OK; i++) {
    if (!strcmp(argv[i], "-o")) {
      if (++i >= argc || out)
        rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                          out ? "-o given twice" : "-o needs a FILE.png");
      else
        out = argv[i];
    } else if (argv[i][0] == '-' && argv[i][1]) {
      rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "unknown option '%s' (see softlevel plot --help)", argv[i]);
    } else {
      dirs[nd++] = argv[i];
    }
  }
  if (rc == SL_OK && nd == 0)
    rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                      "plot needs at least one result DIR (see softlevel plot --help)");
  if (rc == SL_OK) rc = sl_plot_write(dirs, nd, out, stdout);
  free(dirs);
  return report(rc);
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
  if (!strcmp(cmd, "sweep")) return cmd_sweep(argc - 2, argv + 2);
  if (!strcmp(cmd, "collect")) return cmd_collect(argc - 2, argv + 2);
  if (!strcmp(cmd, "field")) {
    rc = cmd_field(argc - 2, argv + 2);
    sl_deck_finalize();
    return rc;
  }
  if (!strcmp(cmd, "plot")) return cmd_plot(argc - 2, argv + 2);
  fprintf(stderr, "softlevel: unknown command '%s'\n", cmd);
  usage(stderr);
  return EXIT_USAGE;
}

int main(int argc, char **argv)
{
  int rc = dispatch(argc, argv);
  return stdout_checked(rc, argc >= 2 && !strcmp(argv[1], "compare") ? EXIT_USAGE : EXIT_FAIL);
}
