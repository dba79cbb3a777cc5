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
#include "sl_output.h"
#include "sl_text.h"

#define PATH_CAP 4096

/* Run `gnuplot fit.gp` in dir; SL_OK when it exits 0. */
static int draw_with_gnuplot(const char *dir)
{
  fflush(NULL);
  pid_t pid = fork();
  if (pid < 0) SL_ERROR(SL_ERR_IO, "cannot start gnuplot: %s", strerror(errno));
  if (pid == 0) {
    if (chdir(dir) != 0) _exit(126);
    execlp("gnuplot", "gnuplot", "fit.gp", (char *)NULL);
    _exit(127);
  }
  int st;
  while (waitpid(pid, &st, 0) < 0)
    if (errno != EINTR) SL_ERROR(SL_ERR_IO, "waiting for gnuplot: %s", strerror(errno));
  if (WIFEXITED(st) && WEXITSTATUS(st) == 127)
    SL_ERROR(SL_ERR_IO, "gnuplot is not on PATH: it draws fit.png (Debian: apt-get install "
                        "gnuplot-nox, or make deps)");
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
    SL_ERROR(SL_ERR_IO, "gnuplot failed (%s %d) drawing fit.png",
             WIFEXITED(st) ? "exit status" : "signal",
             WIFEXITED(st) ? WEXITSTATUS(st) : WTERMSIG(st));
  return SL_OK;
}

/* DIR/fit.png from DIR/fit.csv (written by sl_fit_solve). */
static int draw(const char *dir, const double *t, int nscan)
{
  char path[PATH_CAP + 32], png[PATH_CAP + 32], tmp[PATH_CAP + 32];
  snprintf(path, sizeof path, "%s/fit.gp", dir);
  snprintf(png, sizeof png, "%s/fit.png", dir);
  snprintf(tmp, sizeof tmp, "%s/fit.png.tmp", dir);
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f) SL_ERROR(SL_ERR_NOMEM, "out of memory for the gnuplot script");
  fprintf(f, "# drawn by softlevel fit from fit.csv (scan,t_s,x_m,h_data_m,h_model_m,residual_m)\n"
             "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
             "  set terminal pngcairo size 1000,800 font ',10'\n"
             "} else {\n"
             "  set terminal png size 1000,800\n"
             "}\n"
             "set output 'fit.png.tmp'\n"
             "set datafile separator ','\n"
             "set autoscale xfix\n"
             "set multiplot layout 2,1\n"
             "set size 1,0.62\nset origin 0,0.38\n"
             "set ylabel 'h (nm)'\nset xlabel ''\nset key left top\nset grid\n"
             "set title 'softlevel fit: data (points) and model (lines)'\n");
  fprintf(f, "plot ");
  for (int k = 0; k < nscan; k++)
    fprintf(f,
            "%s'fit.csv' every ::1 using ($3*1e6):($1==%d?$4*1e9:1/0) with points pt 7 ps 0.4 "
            "lc %d title 't = %g s', "
            "'fit.csv' every ::1 using ($3*1e6):($1==%d?$5*1e9:1/0) with lines lw 2 lc %d notitle",
            k ? ", " : "", k, k + 1, t[k], k, k + 1);
  fprintf(f, "\nset size 1,0.38\nset origin 0,0\nset title ''\n"
             "set ylabel 'residual (nm)'\nset xlabel 'x (um)'\nunset key\nplot ");
  for (int k = 0; k < nscan; k++)
    fprintf(f,
            "%s'fit.csv' every ::1 using ($3*1e6):($1==%d?$6*1e9:1/0) with points pt 7 "
            "ps 0.3 lc %d",
            k ? ", " : "", k, k + 1);
  fprintf(f, ", 0 with lines lc 'black' notitle\nunset multiplot\nset output\n");
  if (fclose(f) != 0) {
    free(buf);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the gnuplot script");
  }
  int rc = sl_output_put_file(path, buf, len);
  free(buf);
  if (rc == SL_OK) rc = draw_with_gnuplot(dir);
  unlink(path);
  if (rc == SL_OK) {
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    unsigned char head[8];
    int fd = open(tmp, O_RDONLY | O_NOFOLLOW);
    int ok = fd >= 0 && read(fd, head, 8) == 8 && !memcmp(head, sig, 8);
    if (fd >= 0) close(fd);
    if (!ok)
      rc = SL_SET(SL_ERR_IO, "gnuplot wrote no PNG drawing fit.png");
    else if (rename(tmp, png) != 0)
      rc = SL_SET(SL_ERR_IO, "cannot rename fit.png.tmp: %s", strerror(errno));
  }
  if (rc < 0) unlink(tmp);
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
