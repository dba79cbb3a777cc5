/*
 * cmd_run.c - the commands that load a deck: run (integrate the nonlinear
 * equation; --resume, --estimate, [solver] accuracy), linear (the paper's
 * linear solution) and check (the deck in SI and what the scene needs).
 * Their --help text and exit status are in main.c's table of commands.
 * DECK may be the name of a shipped example (find_deck).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#ifdef __GLIBC__ /* defined by the headers above */
#include <malloc.h>
#endif
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli_internal.h"
#include "sl_accuracy.h"
#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_initial.h"
#include "sl_output.h"
#include "sl_params.h"
#include "sl_restart.h"
#include "sl_scene.h"
#include "sl_text.h"

/* The deck a command line names: DECK itself when it is a file or a path;
 * else, for a bare name (no '/'), NAME.deck here, then NAME or NAME.deck among the
 * examples shipped beside the executable: EXE/../share/softlevel/inputs/
 * (make install) and EXE/../inputs/ (a build in the repository).  The path
 * goes to buf (cap bytes) and is returned, with a note on stderr when it
 * is a shipped one; NULL with the error set when there is none. */
static const char *find_deck(const char *deck, char *buf, size_t cap)
{
  struct stat st;
  /* a file, or a path: the deck module opens it (and says why not); a
   * directory of that name here (a result's) does not hide an example */
  if ((stat(deck, &st) == 0 && !S_ISDIR(st.st_mode)) || strchr(deck, '/') || !deck[0]) return deck;
  snprintf(buf, cap, "%s.deck", deck);
  if (stat(buf, &st) == 0 && S_ISREG(st.st_mode)) return buf;
  static char exe[4096];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  char *slash = n > 0 ? (exe[n] = '\0', strrchr(exe, '/')) : NULL;
  static const char *const where[] = {"/../share/softlevel/inputs", "/../inputs"};
  static const char *const ext[] = {"", ".deck"};
  if (slash) {
    *slash = '\0';
    for (int w = 0; w < 2; w++)
      for (int e = 0; e < 2; e++) {
        int k = snprintf(buf, cap, "%s%s/%s%s", exe, where[w], deck, ext[e]);
        if (k > 0 && (size_t)k < cap && stat(buf, &st) == 0 && S_ISREG(st.st_mode)) {
          char *real = realpath(buf, NULL); /* without the bin/.. */
          if (real && strlen(real) < cap) snprintf(buf, cap, "%s", real);
          free(real);
          static char shown[SL_TEXT_CAP(4200)];
          fprintf(stderr, "softlevel: %s: the shipped example %s\n", deck,
                  sl_text_printable(shown, sizeof shown, buf));
          return buf;
        }
      }
  }
  size_t len = strlen(deck);
  int has_ext = len > 5 && !strcmp(deck + len - 5, ".deck");
  SL_SET(SL_ERR_USAGE,
         "no deck '%s': not a file here%s%s%s, nor a shipped example in "
         "%s/../share/softlevel/inputs/ or %s/../inputs/",
         deck, has_ext ? "" : ", nor ", has_ext ? "" : deck, has_ext ? "" : ".deck",
         slash ? exe : "(the executable's directory)",
         slash ? exe : "(the executable's directory)");
  return NULL;
}

int cmd_solve(int argc, char **argv, int linear)
{
  const char *deck = NULL, *dir = NULL;
  int force = 0, quiet = 0, resume = 0, estimate = 0;
  set_list sets = {.n = 0};
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "--set")) {
      int rc = take_set(argc, argv, &i, &sets);
      if (rc < 0) return report(rc);
    } else if (!strcmp(argv[i], "-o")) {
      if (++i >= argc) return report(SL_SET(SL_ERR_USAGE, "-o needs a directory"));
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
      return report(SL_SET(SL_ERR_USAGE, "unknown option '%s' (see softlevel --help)", argv[i]));
    } else if (!deck) {
      deck = argv[i];
    } else {
      return report(SL_SET(SL_ERR_USAGE, "one deck only; unexpected '%s'", argv[i]));
    }
  }
  if (!deck)
    return report(
        SL_SET(SL_ERR_USAGE, "%s needs a DECK (see softlevel --help)", linear ? "linear" : "run"));
  if (resume && force)
    return report(SL_SET(SL_ERR_USAGE, "--resume continues the run in DIR, --force replaces it: "
                                       "choose one"));

  static char found[4200];
  if (!(deck = find_deck(deck, found, sizeof found))) return report(SL_ERR_USAGE);
  sl_params p;
  int rc = load_deck(deck, &sets, &p);
  if (rc < 0) return report(rc);
  if (!linear && p.liquid == SL_LIQUID_STOKES)
    return report(SL_SET(SL_ERR_DECK,
                         "%s: [model] liquid = stokes: `run` integrates the lubrication "
                         "equation; the Stokes-elastic model is available as a linear "
                         "solution only (softlevel linear %s)",
                         deck, deck));
  /* a bad profile is a bad deck: refused before the output directory is
   * touched; a restart is read below, once, and a resume needs none */
  int restart = p.initial == SL_INITIAL_RESTART;
  if (!restart && (rc = sl_initial_check(&p)) < 0) return report(rc);
  int accuracy = !linear && !isnan(p.accuracy);
  if (!accuracy) { /* with accuracy: once the cells are chosen */
    sl_deck_warn(stderr, &p);
    sl_initial_warn(stderr, &p);
  }

  if (estimate && !accuracy && (rc = sl_accuracy_can_estimate(&p)) < 0) return report(rc);

  char dbuf[4096];
  if (!dir) {
    /* with --set: a directory of its own, beside the deck's result */
    if ((rc = sl_output_default_dir_set(dbuf, sizeof dbuf, deck, linear ? "_linear" : "", sets.v,
                                        sets.n)) < 0)
      return report(rc);
    dir = dbuf;
  }
  static char shown[SL_TEXT_CAP(sizeof dbuf)];
  sl_text_printable(shown, sizeof shown, dir);
  struct stat st;
  if (resume && (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)))
    return report(
        SL_SET(SL_ERR_USAGE, "--resume: nothing to resume: %s is not a directory", shown));
  /* a restart's state, read before DIR is touched (and refused when DIR is
   * its source); the driver does not read the source again.  --resume
   * starts from DIR's own files instead (below). */
  double *Delta0 = NULL, t0_s = 0.0;
  if (restart && !resume) {
    if (!(Delta0 = malloc((size_t)p.cells * sizeof *Delta0)))
      return report(SL_SET(SL_ERR_NOMEM, "out of memory"));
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
  sl_driver_opts o = {
      od, !quiet && isatty(STDERR_FILENO), !quiet, Delta0, t0_s, 0, NULL, NULL, NULL, NULL, 0};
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
    if (accuracy) {
      sl_deck_warn(stderr, &p);
      sl_initial_warn(stderr, &p);
    }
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
      rc = SL_SET(SL_ERR_NOMEM, "out of memory");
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
  /* the deck is read: the UDUNITS-2 database's heap (read again on demand)
   * goes back to the system before the run's arrays are made */
  sl_deck_finalize();
#ifdef __GLIBC__
  malloc_trim(0);
#endif
  sl_run_info info;
  rc = linear ? sl_driver_linear(&p, &o, &info) : sl_driver_run(&p, &o, &info);
  free(Delta0);
  sl_outdir_close_unused(&od);
  if (rc >= 0 && !quiet && !linear)
    printf("%ld steps, %.3f s wall, Krylov/Newton %.2f; results in %s/\n", info.stats.steps,
           info.wall_s,
           info.stats.newton_iters
               ? (double)info.stats.krylov_iters / (double)info.stats.newton_iters
               : 0.0,
           shown);
  if (rc >= 0 && !quiet && acc && isfinite(sl_accuracy_max_estimate(acc)))
    printf("estimated error: %.3g h2 = %.3g m at most (summary.json error_estimate)\n",
           sl_accuracy_max_estimate(acc), sl_accuracy_max_estimate(acc) * p.h2);
  sl_accuracy_destroy(&acc);
  return report(rc);
}

int cmd_check(int argc, char **argv)
{
  const char *deck = NULL;
  set_list sets = {.n = 0};
  int json = 0, effects = 1;
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "--set")) {
      int rc = take_set(argc, argv, &i, &sets);
      if (rc < 0) return report(rc);
    } else if (!strcmp(argv[i], "--json")) {
      json = 1;
    } else if (!strcmp(argv[i], "--no-effects")) {
      effects = 0;
    } else if (deck || (argv[i][0] == '-' && argv[i][1])) {
      return report(SL_SET(SL_ERR_USAGE,
                           "check takes exactly one DECK, --json, --no-effects and --set "
                           "options; unexpected '%s'",
                           argv[i]));
    } else {
      deck = argv[i];
    }
  }
  if (!deck) return report(SL_SET(SL_ERR_USAGE, "check takes exactly one DECK"));
  if (json && !effects)
    return report(SL_SET(SL_ERR_USAGE, "check --json prints the effects report: not with "
                                       "--no-effects"));
  static char found[4200];
  if (!(deck = find_deck(deck, found, sizeof found))) return report(SL_ERR_USAGE);
  sl_params p;
  int rc = load_deck(deck, &sets, &p);
  if (rc < 0) return report(rc);
  if ((rc = sl_initial_check(&p)) < 0) return report(rc);
  if (!json) {
    sl_deck_print_check(stdout, &p);
    sl_deck_warn(stdout, &p);
    sl_initial_warn(stdout, &p);
    fflush(stdout);
  }
  if (!effects) return EXIT_OK; /* the parameter check alone */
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
