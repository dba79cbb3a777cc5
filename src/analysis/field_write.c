/*
 * field_write.c - `softlevel field`: the displacement inside the layer of a
 * written result, read back (sl_result), computed by the operator of
 * field.c at each output time and written as field.csv and field.png.
 */
#include "sl_field.h"

#include <cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_gnuplot.h"
#include "sl_output.h"
#include "sl_result.h"
#include "sl_text.h"
#include "sl_mem.h"

/* ------------------------------------------------- reading a result back
 * sl_result_open reads and checks the whole result (the rules compare
 * applies); what is left here is the deck's side: deck.ini agreeing with
 * summary.json, profiles.csv on the deck's grid. */

static int join(char *buf, size_t len, const char *dir, const char *name)
{
  int k = snprintf(buf, len, "%s/%s", dir, name);
  if (k < 0 || (size_t)k >= len) SL_ERROR(SL_ERR_USAGE, "path too long: %s/%s", dir, name);
  return SL_OK;
}

/* ------------------------------------------------------- writing files */

/* The CSV csv through fsio's atomic file (sl_fsio.h): its directory opened
 * once, unlocked (the caller's -o), the file under a unique temporary name
 * beside csv, a stdio stream over it. */
static int out_open(sl_outdir **od, sl_fsio_file *o, FILE **f, const char *csv)
{
  char dir[4096];
  const char *slash = strrchr(csv, '/');
  if (!slash)
    snprintf(dir, sizeof dir, ".");
  else if (slash == csv)
    snprintf(dir, sizeof dir, "/");
  else if ((size_t)(slash - csv) < sizeof dir)
    snprintf(dir, sizeof dir, "%.*s", (int)(slash - csv), csv);
  else
    SL_ERROR(SL_ERR_USAGE, "path too long: %s", csv);
  SL_TRY(sl_outdir_open_unlocked(od, dir));
  SL_TRY(sl_fsio_create(o, *od, slash ? slash + 1 : csv));
  if (!(*f = sl_fsio_stream(o))) return SL_ERR_IO;
  return SL_OK;
}

static void put_row(FILE *f, const double *v, int k)
{
  char buf[5 * 40];
  int len = 0;
  for (int c = 0; c < k; c++) {
    if (c) buf[len++] = ',';
    len += sl_format_g17(buf + len, v[c]);
  }
  buf[len++] = '\n';
  fwrite(buf, 1, (size_t)len, f);
}

/* The map of one time: ux, uz (m) on nz + 1 depths x n cells, into png. */
/* The fewest depth intervals of the map (field.png). */
#define PNG_NZ 128

/* The map of one time: ux, uz (m) on nz + 1 depths x n cells, into png,
 * through the gnuplot module (no name of ours reaches gnuplot). */
static int write_png(const char *png, const sl_grid *g, double s0, double t, long nz,
                     const double *ux, const double *uz, const sl_params *p)
{
  /* nz: the picture's depth intervals (PNG_NZ or more: no banding) */
  long n = g->n;
  /* window: where |u| (largest over depth) exceeds 3% of its maximum, widened */
  double umax = 0.0;
  for (long k = 0; k < (nz + 1) * n; k++) umax = fmax(umax, hypot(ux[k], uz[k]));
  long ia = n - 1, ib = 0;
  for (long j = 0; j <= nz; j++)
    for (long i = 0; i < n; i++)
      if (hypot(ux[j * n + i], uz[j * n + i]) >= 3e-2 * umax) {
        if (i < ia) ia = i;
        if (i > ib) ib = i;
      }
  if (!(umax > 0.0)) ia = 0, ib = n - 1;
  long pad = (ib - ia) / 5 + 2;
  ia = ia > pad ? ia - pad : 0;
  ib = ib + pad < n ? ib + pad : n - 1;
  double wx = (g->x[ib] - g->x[ia]) * 1e6, wz = s0 * 1e6;
  /* arrows: true direction on a plot area about 2.6 times wider than high,
   * the longest 1/25 of the width */
  const double aspect = 2.6;
  double sx = umax > 0 ? wx / (25.0 * umax) : 0.0, sz = sx * wz / wx * aspect;
  long ix = (ib - ia) / 36 + 1, iz = nz / 8 + 1;

  sl_gnuplot *gp = NULL;
  FILE *dat = NULL;
  char data[16];
  SL_TRY(sl_gnuplot_open(&gp, png, 1300, 520));
  int rc = sl_gnuplot_data(gp, &dat, data);
  if (rc < 0) {
    sl_gnuplot_destroy(&gp);
    return rc;
  }
  /* x (um), height above the wafer s0 - z (um), |u| (nm), arrow dx, dy
   * (um); one block per depth */
  for (long j = 0; j <= nz; j++) {
    for (long i = ia; i <= ib; i++) {
      double a = ux[j * n + i], b = uz[j * n + i];
      fprintf(dat, "%.9g %.9g %.9g %.9g %.9g\n", g->x[i] * 1e6, (1.0 - (double)j / nz) * s0 * 1e6,
              hypot(a, b) * 1e9, a * sx, b * sz);
    }
    fputc('\n', dat);
  }
  FILE *f = sl_gnuplot_script(gp);
  fprintf(f,
          "set encoding utf8\nset title \"displacement in the elastic layer at t = %g s "
          "(µ = %g kPa, s0 = %g µm): colour |u|, arrows (ux, uz) in true direction, "
          "longest %.3g nm\" noenhanced\n",
          t, p->mu * 1e-3, s0 * 1e6, umax * 1e9);
  /* the frame a little beyond the layer (the longest arrow, 1/25 of the
   * width, fits in the margin: none is clipped), grey outside the layer
   * (the white arrows stay visible there), its surface and wafer drawn */
  double mx = wx / 20.0, mz = 0.12 * wz;
  fprintf(f,
          "set xlabel 'x (µm)'\nset ylabel 'height above the wafer, s0 - z (µm)'\n"
          "set cblabel '|u| (nm)'\nset xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\n"
          "set arrow 1 from graph 0, first 0 to graph 1, first 0 nohead lc rgb '#555555'\n"
          "set arrow 2 from graph 0, first %.9g to graph 1, first %.9g nohead lc rgb '#555555'\n"
          "set object 1 rectangle from graph 0, graph 0 to graph 1, graph 1 behind "
          "fc rgb '#9a9a9a' fs solid noborder\n"
          "set palette rgb 33,13,10\nunset key\n",
          g->x[ia] * 1e6 - mx, g->x[ib] * 1e6 + mx, -mz, wz + mz, wz, wz);
  fprintf(f,
          "plot '%s' using 1:2:3 with image, '' every %ld:%ld using 1:2:4:5 with vectors "
          "head filled size screen 0.006,20 lc rgb 'white' lw 1.2\n",
          data, ix, iz);
  rc = sl_gnuplot_draw(gp);
  sl_gnuplot_destroy(&gp);
  return rc;
}

/* ------------------------------------------------------------ the command */

/* *linear = 1 when summary.json says the result was written by
 * `softlevel linear` ("command": "linear"), 0 for `run`.  Only a wall shear
 * asks: the linear solution loads the surface with x(lambda h0) P (linear.c,
 * docs/model.md §13), a run with x(sigma_m h0) P (sigma_m - lambda_m is
 * O(dx^2) but not small at the grid scale: on the tests' 128 cells it moves
 * ux(z = 0) by 3e-2 max|delta| at t = 100 s); and with wall_shear =
 * nonlinear the linear solution is the linearisation, tau = -h0 dp/dx,
 * while a run's surface carries tau = -(h0 + Delta) dp/dx. */
static int made_by_linear(const sl_result *res, int *linear)
{
  const char *cmd = sl_result_string(res, "command");
  int known = cmd && (!strcmp(cmd, "run") || !strcmp(cmd, "linear"));
  if (!known)
    SL_ERROR(SL_ERR_USAGE,
             "%s/summary.json: no \"command\": \"run\" or \"linear\" (not a "
             "softlevel result, or cut): with a [model] wall_shear the field needs to know "
             "which command wrote the result",
             res->dir);
  *linear = !strcmp(cmd, "linear");
  return SL_OK;
}

/* SL_OK, or SL_ERR_USAGE (set) when deck.ini's value v of deck ("[grid] cells")
 * and summary.json's s at object.key differ beyond round-off. */
static int disagree(const sl_result *res, const char *deck, double v, const char *object,
                    const char *key, double s)
{
  if (fabs(s - v) <= 1e-12 * fmax(fabs(s), fabs(v))) return SL_OK;
  SL_ERROR(SL_ERR_USAGE,
           "%s/deck.ini and %s/summary.json disagree: %s = %.17g in deck.ini, %s.%s = %.17g "
           "in summary.json (deck.ini edited after the run?): the field would not be this "
           "result's",
           res->dir, res->dir, deck, v, object, key, s);
}

/* deck.ini is the run's deck: every parameter the field uses as summary.json
 * recorded it (an edited deck.ini would give another layer's field). */
static int deck_matches_summary(const sl_result *res, const sl_params *p)
{
  const struct {
    const char *key, *deck;
    double v;
  } num[] = {{"h1_m", "[film] h1", p->h1},
             {"h2_m", "[film] h2", p->h2},
             {"gamma_N_per_m", "[film] gamma", p->gamma},
             {"eta_Pa_s", "[film] eta", p->eta},
             {"mu_Pa", "[substrate] mu", p->mu},
             {"s0_m", "[substrate] s0", p->s0},
             {"poisson", "[substrate] poisson", p->poisson},
             {"inner_tol", "[solver] inner_tol", p->inner_tol}};
  for (size_t k = 0; k < sizeof num / sizeof num[0]; k++) {
    double s = sl_result_parameter(res, num[k].key);
    if (!isfinite(s) || !isfinite(num[k].v)) continue; /* absent (older results), or rigid */
    int rc = disagree(res, num[k].deck, num[k].v, "parameters", num[k].key, s);
    if (rc < 0) return rc;
  }
  const cJSON *grid = cJSON_GetObjectItemCaseSensitive(res->summary, "grid");
  const struct {
    const char *key, *deck;
    double v;
  } gr[] = {{"cells", "[grid] cells", (double)p->cells},
            {"xmin_m", "[grid] xmin", p->xmin},
            {"xmax_m", "[grid] xmax", p->xmax}};
  for (size_t k = 0; k < sizeof gr / sizeof gr[0]; k++) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(grid, gr[k].key);
    if (!cJSON_IsNumber(v)) continue;
    double s = v->valuedouble;
    int rc = disagree(res, gr[k].deck, gr[k].v, "grid", gr[k].key, s);
    if (rc < 0) return rc;
  }
  const struct {
    const char *key, *section, *name;
    int v;
  } ch[] = {{"substrate", "substrate", "type", (int)p->substrate},
            {"liquid", "model", "liquid", (int)p->liquid},
            {"wall_shear", "model", "wall_shear", (int)p->wall_shear}};
  const cJSON *par = cJSON_GetObjectItemCaseSensitive(res->summary, "parameters");
  for (size_t k = 0; k < sizeof ch / sizeof ch[0]; k++) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(par, ch[k].key);
    const char *deck = sl_deck_choice_name(ch[k].section, ch[k].name, ch[k].v);
    if (!cJSON_IsString(v) || !deck) continue;
    if (strcmp(v->valuestring, deck))
      SL_ERROR(SL_ERR_USAGE,
               "%s/deck.ini and %s/summary.json disagree: [%s] %s = %s in "
               "deck.ini, parameters.%s = \"%s\" in summary.json (deck.ini edited after the "
               "run?): the field would not be this result's",
               res->dir, res->dir, ch[k].section, ch[k].name, deck, ch[k].key, v->valuestring);
  }
  return SL_OK;
}

/* A file name for -o: not a directory (refused before anything is written). */
static int check_file_target(const char *path)
{
  struct stat st;
  size_t n = strlen(path);
  if (n == 0 || path[n - 1] == '/' || (stat(path, &st) == 0 && S_ISDIR(st.st_mode))) {
    char sp[SL_TEXT_CAP(512)], cut[512];
    snprintf(cut, sizeof cut, "%s", path);
    SL_ERROR(SL_ERR_USAGE,
             "-o '%s' is a directory: the field needs a file name (e.g. "
             "'%s%sfield.csv')",
             sl_text_printable(sp, sizeof sp, cut), sp, n && path[n - 1] == '/' ? "" : "/");
  }
  return SL_OK;
}

int sl_field_write(const char *dir, const sl_field_opts *o, FILE *log)
{
  if (!dir || !o || o->nz < 1) SL_ERROR(SL_ERR_USAGE, "field: needs DIR and --nz >= 1");
  char path[4096], csv[4096], png[4200];
  char shown[SL_TEXT_CAP(4200)];
  struct stat sb;
  if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
    SL_ERROR(SL_ERR_USAGE, "'%s' is not a result directory: no such directory",
             sl_text_printable(shown, sizeof shown, dir));
  if (o->csv_path)
    snprintf(csv, sizeof csv, "%s", o->csv_path);
  else
    SL_TRY(join(csv, sizeof csv, dir, "field.csv"));
  size_t lc = strlen(csv);
  if (lc > 4 && !strcmp(csv + lc - 4, ".csv"))
    snprintf(png, sizeof png, "%.*s.png", (int)(lc - 4), csv);
  else
    snprintf(png, sizeof png, "%s.png", csv);
  /* the targets first: nothing is read or written for a name that cannot be one */
  SL_TRY(check_file_target(csv));
  if (o->png) SL_TRY(sl_gnuplot_check_target(png, "the map"));

  SL_TRY(join(path, sizeof path, dir, "deck.ini"));
  if (access(path, R_OK) != 0)
    SL_ERROR(SL_ERR_USAGE, "'%s' is not a result directory: no readable deck.ini (%s)",
             sl_text_printable(shown, sizeof shown, dir), strerror(errno));
  sl_params p;
  SL_TRY(sl_deck_load(path, &p));
  if (p.substrate == SL_SUBSTRATE_RIGID)
    SL_ERROR(SL_ERR_USAGE,
             "%s: the substrate is rigid: there is no displacement field to "
             "compute",
             path);

  /* never replace the result itself (-o DIR/profiles.csv) */
  static const char *const own[] = {"profiles.csv", "series.csv", "summary.json", "deck.ini"};
  for (size_t k = 0; k < sizeof own / sizeof own[0]; k++) {
    struct stat a, b;
    SL_TRY(join(path, sizeof path, dir, own[k]));
    if (stat(path, &a) != 0) continue;
    if ((stat(csv, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) ||
        (stat(png, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino))
      SL_ERROR(SL_ERR_USAGE, "-o %s would replace the result's own %s", csv, path);
  }

  /* the whole result, by the rules compare applies (a status "failed" or
   * "interrupted" gives the field of the output times it completed) */
  sl_result *res = NULL;
  SL_TRY(sl_result_open(&res, dir, SL_RESULT_ALLOW_INCOMPLETE | SL_RESULT_PRESSURE));
  sl_grid *g = NULL;
  sl_field *F = NULL;
  double *ux = NULL, *uz = NULL, *Delta = NULL;
  sl_outdir *od = NULL;
  sl_fsio_file out;
  memset(&out, 0, sizeof out);
  out.fd = -1;
  FILE *of = NULL;
  struct sigaction ign, old_xfsz;
  int xfsz_set = 0;
  int rc = deck_matches_summary(res, &p);
  if (rc < 0) goto cleanup;

  /* the wall shear that loaded the surface: with liquid = stokes the key has
   * no effect (the Stokes kernels hold the liquid's traction, which the
   * field is not given: pressure only, docs/model.md §4); a linear solution
   * loads it as linear.c does */
  int modal = 0;
  if (p.liquid == SL_LIQUID_STOKES) p.wall_shear = SL_WALL_SHEAR_OFF;
  if (p.wall_shear != SL_WALL_SHEAR_OFF && (rc = made_by_linear(res, &modal)) < 0) goto cleanup;
  if (modal) p.wall_shear = SL_WALL_SHEAR_LINEAR;

  if ((rc = sl_grid_create(&g, p.cells, p.xmin, p.xmax)) < 0) goto cleanup;
  long n = g->n;
  /* profiles.csv on the deck's grid (summary.json's cells agree with the
   * deck, and the file with summary.json) */
  for (long i = 0; i < n; i++)
    if (fabs(res->x[i] - g->x[i]) > 1e-9 * g->dx) {
      SL_FAIL(rc, cleanup, SL_ERR_USAGE,
              "%s/profiles.csv:%ld: x_m = %.17g m, but cell %ld of the deck's grid "
              "(deck.ini) is at %.17g m",
              dir, i + 2, res->x[i], i, g->x[i]);
    }
  long ntimes = res->ntimes;
  long first = o->all ? 0 : ntimes - 1, last = ntimes - 1;
  if (o->has_time) {
    long k = 0;
    while (k < ntimes &&
           !(fabs(res->t[k * n] - o->time_s) <= 1e-9 * fmax(fabs(res->t[k * n]), fabs(o->time_s))))
      k++;
    if (k == ntimes) {
      char list[1024];
      int len = 0;
      for (long j = 0; j < ntimes && len < 900; j++)
        len +=
            snprintf(list + len, sizeof list - (size_t)len, "%s%.9g", j ? ", " : "", res->t[j * n]);
      rc = SL_SET(SL_ERR_USAGE, "--time %.9g s is not an output time of '%s'; it has %s s%s",
                  o->time_s, sl_text_printable(shown, sizeof shown, dir), list,
                  len >= 900 ? ", ..." : "");
      goto cleanup;
    }
    first = last = k;
  }
  long nz = o->nz;
  /* the size guard: every row at most SL_FIELD_ROW_BYTES */
  double rows = (double)(last - first + 1) * (double)(nz + 1) * (double)n;
  double bytes = rows * SL_FIELD_ROW_BYTES;
  if (bytes > SL_FIELD_MAX_BYTES) {
    SL_FAIL(rc, cleanup, SL_ERR_USAGE,
            "the field would be about %.3g GB (%ld output time%s x %ld depths x %ld "
            "cells = %.4g rows of up to %d bytes), over the limit of %.3g GB: choose "
            "a smaller --nz or one --time instead of --all",
            bytes * 1e-9, last - first + 1, last > first ? "s" : "", nz + 1, n, rows,
            SL_FIELD_ROW_BYTES, SL_FIELD_MAX_BYTES * 1e-9);
  }
  ux = malloc((size_t)((nz + 1) * n) * sizeof *ux);
  uz = malloc((size_t)((nz + 1) * n) * sizeof *uz);
  Delta = malloc((size_t)n * sizeof *Delta);
  if (!ux || !uz || !Delta) {
    SL_FAIL(rc, cleanup, SL_ERR_NOMEM, "out of memory for the field (%ld depths x %ld cells)",
            nz + 1, n);
  }
  if ((rc = sl_field_create(&F, &p, g)) < 0) goto cleanup;
  sl_field_set_modal(F, modal);
  /* a file over the size limit (ulimit -f) must be a write error, EFBIG,
   * that removes the temporary file, not a SIGXFSZ that kills softlevel */
  memset(&ign, 0, sizeof ign);
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  xfsz_set = sigaction(SIGXFSZ, &ign, &old_xfsz) == 0;
  if ((rc = out_open(&od, &out, &of, csv)) < 0) goto cleanup;
  fputs("t_s,x_m,z_m,ux_m,uz_m\n", of);
  double h0 = sl_params_h0(&p);
  for (long b = first; b <= last && !ferror(of); b++) {
    /* the thickness excess h_m - delta_m - h0 */
    for (long i = 0; i < n; i++) Delta[i] = res->h[b * n + i] - res->d[b * n + i] - h0;
    if ((rc = sl_field_set_state(F, Delta, res->p + b * n)) < 0) goto cleanup;
    for (long j = 0; j <= nz && !ferror(of); j++) {
      double z = j == nz ? p.s0 : (double)j * p.s0 / (double)nz;
      sl_field_at_depth(F, z, ux + j * n, uz + j * n);
      for (long i = 0; i < n; i++) {
        double v[5] = {res->t[b * n], g->x[i], z, ux[j * n + i], uz[j * n + i]};
        put_row(of, v, 5);
      }
    }
  }
  if ((rc = sl_fsio_commit(&out)) < 0) goto cleanup;
  if (log)
    fprintf(log, "wrote %s (%ld output times, %ld depths, %ld cells)\n",
            sl_text_printable(shown, sizeof shown, csv), last - first + 1, nz + 1, n);
  if (o->png) {
    /* the loads of the last time written are still set: the map on at
     * least PNG_NZ depth intervals, computed (not interpolated), so that
     * the 33 depths of the default CSV show no bands */
    long nzp = nz >= PNG_NZ ? nz : PNG_NZ;
    double *px = nzp == nz ? ux : malloc((size_t)((nzp + 1) * n) * sizeof *px);
    double *pz = nzp == nz ? uz : malloc((size_t)((nzp + 1) * n) * sizeof *pz);
    if (!px || !pz) {
      if (px != ux) free(px);
      if (pz != uz) free(pz);
      SL_FAIL(rc, cleanup, SL_ERR_NOMEM, "out of memory for the map (%ld depths)", nzp + 1);
    }
    for (long j = 0; j <= nzp && nzp != nz; j++)
      sl_field_at_depth(F, j == nzp ? p.s0 : (double)j * p.s0 / (double)nzp, px + j * n,
                        pz + j * n);
    rc = write_png(png, g, p.s0, res->t[last * n], nzp, px, pz, &p);
    if (px != ux) free(px);
    if (pz != uz) free(pz);
    if (rc >= 0 && log)
      fprintf(log, "wrote %s (t = %g s)\n", sl_text_printable(shown, sizeof shown, png),
              res->t[last * n]);
  }
cleanup:
  sl_fsio_discard(&out);
  sl_outdir_close(&od);
  if (xfsz_set) sigaction(SIGXFSZ, &old_xfsz, NULL);
  free(ux);
  free(uz);
  free(Delta);
  sl_field_destroy(&F);
  sl_grid_destroy(&g);
  sl_result_close(&res);
  return rc;
}
