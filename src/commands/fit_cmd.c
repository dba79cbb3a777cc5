/*
 * fit_cmd.c - `softlevel fit` (sl_fit_cmd.h): the arguments, the fit
 * (src/analysis/fit.c) and the picture DIR/fit.png.
 *
 * The picture: the data (points) and the model (lines) of every scan, h (nm)
 * against x (um), and below them the residuals (nm).  gnuplot runs in DIR
 * (fork, chdir, exec), so its script names only files this command made
 * there (fit.gp, fit.csv, fit.png.tmp): no name from the command line ever
 * reaches gnuplot's grammar.  draw_with_gnuplot is the one place that
 * launches it.
 */
#include "sl_fit_cmd.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_fit.h"
#include "sl_gnuplot.h"
#include "sl_output.h"
#include "sl_text.h"

#define PATH_CAP 4096

/* DIR/fit.png from DIR/fit.csv (written by sl_fit_solve), through the one
 * gnuplot driver (sl_gnuplot.h: fixed names in a private directory). */
static int draw(const char *dir, const double *t, int nscan)
{
  char csv[PATH_CAP + 32], png[PATH_CAP + 32], in[16];
  snprintf(csv, sizeof csv, "%s/fit.csv", dir);
  snprintf(png, sizeof png, "%s/fit.png", dir);
  sl_gnuplot *g = NULL;
  SL_TRY(sl_gnuplot_open(&g, png, 1000, 800));
  int rc = sl_gnuplot_input(g, csv, in);
  if (rc == SL_OK) {
    FILE *f = sl_gnuplot_script(g);
    fprintf(f,
            "# drawn by softlevel fit from fit.csv (scan,t_s,x_m,h_data_m,h_model_m,residual_m)\n"
            "set datafile separator ','\n"
            "set autoscale xfix\n"
            "set multiplot layout 2,1\n"
            "set size 1,0.62\nset origin 0,0.38\n"
            "set ylabel 'h (nm)'\nset xlabel ''\nset key left top\nset grid\n"
            "set title 'softlevel fit: data (points) and model (lines)'\n");
    fprintf(f, "plot ");
    for (int k = 0; k < nscan; k++)
      fprintf(f,
              "%s'%s' every ::1 using ($3*1e6):($1==%d?$4*1e9:1/0) with points pt 7 ps 0.4 "
              "lc %d title 't = %g s', "
              "'%s' every ::1 using ($3*1e6):($1==%d?$5*1e9:1/0) with lines lw 2 lc %d notitle",
              k ? ", " : "", in, k, k + 1, t[k], in, k, k + 1);
    fprintf(f, "\nset size 1,0.38\nset origin 0,0\nset title ''\n"
               "set ylabel 'residual (nm)'\nset xlabel 'x (um)'\nunset key\nplot ");
    for (int k = 0; k < nscan; k++)
      fprintf(f,
              "%s'%s' every ::1 using ($3*1e6):($1==%d?$6*1e9:1/0) with points pt 7 "
              "ps 0.3 lc %d",
              k ? ", " : "", in, k, k + 1);
    fprintf(f, ", 0 with lines lc 'black' notitle\nunset multiplot\n");
    rc = sl_gnuplot_draw(g);
  }
  sl_gnuplot_destroy(&g);
  return rc;
}

int sl_fit_command(int argc, char **argv)
{
  const char *file = NULL, *dir = NULL;
  int force = 0, png = 1;
  sl_fit_opts o = {0, 1, 0, 0};
  for (int i = 0; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "-o")) {
      if (++i >= argc) SL_ERROR(SL_ERR_USAGE, "-o needs a directory");
      dir = argv[i];
    } else if (!strcmp(a, "--jobs") || !strcmp(a, "-j")) {
      char *end = NULL;
      errno = 0;
      long j = ++i < argc ? strtol(argv[i], &end, 10) : 0;
      if (i >= argc || end == argv[i] || *end || errno || j < 1 || j > 256)
        SL_ERROR(SL_ERR_USAGE,
                 "--jobs: expected a number of forward runs at once in [1, 256], "
                 "got '%s'",
                 i < argc ? argv[i] : "");
      o.jobs = (int)j;
    } else if (!strcmp(a, "--force")) {
      force = 1;
    } else if (!strcmp(a, "--profile")) {
      o.profile = 1;
    } else if (!strcmp(a, "--no-png")) {
      png = 0;
    } else if (!strcmp(a, "-q")) {
      o.quiet = 1;
    } else if (a[0] == '-' && a[1]) {
      SL_ERROR(SL_ERR_USAGE, "unknown option '%s' (see softlevel fit --help)", a);
    } else if (!file) {
      file = a;
    } else {
      SL_ERROR(SL_ERR_USAGE, "fit takes one fit file; unexpected '%s'", a);
    }
  }
  if (!file) SL_ERROR(SL_ERR_USAGE, "fit needs a FIT file (see softlevel fit --help)");
  sl_fit *F = NULL;
  SL_TRY(sl_fit_load(&F, file)); /* every input checked: nothing written before this */
  char dbuf[PATH_CAP];
  int rc = SL_OK;
  if (!dir) {
    rc = sl_output_default_dir(dbuf, sizeof dbuf, file, "_fit");
    dir = dbuf;
  }
  sl_driver_install_signals();
  sl_fit_summary s;
  if (rc == SL_OK) rc = sl_fit_solve(F, dir, force, &o, &s);
  double t[SL_FIT_MAX_SCANS];
  int nscan = sl_fit_scans(F, t);
  sl_fit_destroy(&F);
  if ((rc == SL_OK || rc == SL_ERR_SOLVER) && png) {
    char keep[2048];
    snprintf(keep, sizeof keep, "%s", sl_error_message());
    int prc = draw(dir, t, nscan);
    if (rc == SL_OK)
      rc = prc;
    else
      SL_SET(rc, "%s", keep);
  }
  if (rc == SL_OK && !o.quiet) {
    char shown[SL_TEXT_CAP(PATH_CAP)];
    fprintf(stderr, "fit: %s: results in %s/ (fit.json, fit.csv, fit.png, best/)\n", s.verdict,
            sl_text_printable(shown, sizeof shown, dir));
  }
  return rc;
}
