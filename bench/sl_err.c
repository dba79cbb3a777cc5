/*
 * sl_err.c - benchmark helper: error of h in one profiles.csv against a
 * reference profiles.csv, in units of h2.
 *
 *   sl_err A/profiles.csv REF/profiles.csv H2_M [--with-t0] [--a-points] [--ref-points]
 *
 * prints one line:  max_err_h2 rms_err_h2 t_at_max_s x_at_max_m n_times ratio
 *
 * Both files have the softlevel layout t_s,x_m,h_m,... with one row per cell per
 * output time, rows of one time contiguous and ordered by x (two empty lines
 * between two times are skipped; older files have none).  For every output
 * time of A (t > 0 unless --with-t0; t = 0 is the initial condition, not an
 * output time) the same time must be present in REF.  When REF has r times as
 * many cells as A (r a positive integer; the grids of softlevel nest when the
 * counts differ by a power of two on the same domain), the REF values are
 * restricted to A's grid by averaging the r fine cells that make up each
 * coarse cell.  The state is the cell average of the thickness (src/solve/initial.c:
 * finite volumes, for the second- as for the fourth-order scheme; a file of
 * point values is turned back into averages first, see below), so the mean
 * of the r fine averages is the average over the coarse cell itself: the
 * restriction adds no error of its own, at any order of the schemes compared
 * (a point value at the centre would differ from it by O(dx^2)).  The fine
 * cells' mean x must equal the coarse cell centre (checked) or the grids do
 * not nest and we fail.
 *
 * Point values.  A run with [grid] order = 4 writes values at the cell centres,
 * not its state (summary.json grid.order says which; include/model/sl_stencil.h):
 *     pt_i = v_i - (v_{i-1} - 2 v_i + v_{i+1})/24,   mirror ends (v_{-1} = v_0,
 *     v_N = v_{N-1}),
 * which is linear and diagonal in the cosine basis, so it maps the cell
 * averages of h to the written h exactly as it maps those of Delta.  --a-points
 * / --ref-points say that file A / REF holds such values: its h is turned back
 * into cell averages by the exact inverse, the tridiagonal system
 * (26 v_i - v_{i-1} - v_{i+1})/24 = pt_i (25 on the diagonal of the two end
 * rows), solved per output time by the Thomas algorithm, before the
 * restriction.  So every error is one of cell averages, whatever the scheme:
 * comparing a point value with an average would add a difference of
 * dx^2 h''/24, second order, to a fourth-order scheme's error.
 *
 * Exit status 0, or 1 with a message on stderr.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  double t;
  long first, n; /* rows [first, first + n) */
} block;

typedef struct {
  double *t, *x, *h;
  long rows, cap;
  block *b;
  long nb;
} table;

static void die(const char *msg, const char *arg)
{
  fprintf(stderr, "sl_err: %s%s%s\n", msg, arg ? ": " : "", arg ? arg : "");
  exit(1);
}

static void load(const char *path, table *tb)
{
  FILE *f = fopen(path, "r");
  if (!f) die("cannot open", path);
  char line[1024];
  if (!fgets(line, sizeof line, f) || strncmp(line, "t_s,x_m,h_m", 11)) die("not a profiles.csv", path);
  memset(tb, 0, sizeof *tb);
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '\n') continue; /* the two empty lines between two time blocks */
    char *p = line, *e;
    double t = strtod(p, &e);
    if (e == p || *e != ',') die("bad row in", path);
    p = e + 1;
    double x = strtod(p, &e);
    if (e == p || *e != ',') die("bad row in", path);
    p = e + 1;
    double h = strtod(p, &e);
    if (e == p) die("bad row in", path);
    if (tb->rows == tb->cap) {
      tb->cap = tb->cap ? 2 * tb->cap : 65536;
      tb->t = realloc(tb->t, (size_t)tb->cap * sizeof(double));
      tb->x = realloc(tb->x, (size_t)tb->cap * sizeof(double));
      tb->h = realloc(tb->h, (size_t)tb->cap * sizeof(double));
      if (!tb->t || !tb->x || !tb->h) die("out of memory", NULL);
    }
    tb->t[tb->rows] = t;
    tb->x[tb->rows] = x;
    tb->h[tb->rows] = h;
    tb->rows++;
  }
  fclose(f);
  if (!tb->rows) die("no data in", path);
  /* blocks of equal t */
  tb->b = malloc((size_t)tb->rows * sizeof(block));
  if (!tb->b) die("out of memory", NULL);
  for (long i = 0; i < tb->rows; i++) {
    if (tb->nb && tb->b[tb->nb - 1].t == tb->t[i]) {
      tb->b[tb->nb - 1].n++;
    } else {
      tb->b[tb->nb].t = tb->t[i];
      tb->b[tb->nb].first = i;
      tb->b[tb->nb].n = 1;
      tb->nb++;
    }
  }
}

/* h of every time block of tb: written point values -> cell averages (see top). */
static void to_averages(table *tb)
{
  for (long k = 0; k < tb->nb; k++) {
    double *v = tb->h + tb->b[k].first;
    long n = tb->b[k].n;
    if (n < 2) continue; /* one cell: its point value is its average */
    double *c = malloc((size_t)n * sizeof *c);
    if (!c) die("out of memory", NULL);
    const double off = -1.0 / 24.0;
    double d = 25.0 / 24.0;
    c[0] = off / d;
    v[0] = v[0] / d;
    for (long i = 1; i < n; i++) {
      d = (i == n - 1 ? 25.0 / 24.0 : 26.0 / 24.0) - off * c[i - 1];
      c[i] = off / d;
      v[i] = (v[i] - off * v[i - 1]) / d;
    }
    for (long i = n - 2; i >= 0; i--) v[i] -= c[i] * v[i + 1];
    free(c);
  }
}

static const block *find(const table *tb, double t)
{
  for (long k = 0; k < tb->nb; k++)
    if (fabs(tb->b[k].t - t) <= 1e-12 * fabs(t) + 1e-300) return &tb->b[k];
  return NULL;
}

int main(int argc, char **argv)
{
  const char *usage = "usage: sl_err A/profiles.csv REF/profiles.csv H2_M [--with-t0] [--a-points] [--ref-points]";
  if (argc < 4) die(usage, NULL);
  int with_t0 = 0, a_points = 0, ref_points = 0;
  for (int i = 4; i < argc; i++) {
    if (!strcmp(argv[i], "--with-t0")) with_t0 = 1;
    else if (!strcmp(argv[i], "--a-points")) a_points = 1;
    else if (!strcmp(argv[i], "--ref-points")) ref_points = 1;
    else die(usage, argv[i]);
  }
  char *e;
  double h2 = strtod(argv[3], &e);
  if (e == argv[3] || *e || !(h2 > 0)) die("H2_M must be a positive number (m)", argv[3]);
  table a, r;
  load(argv[1], &a);
  load(argv[2], &r);
  if (a_points) to_averages(&a);
  if (ref_points) to_averages(&r);
  double emax = -1.0, tmax = 0.0, xmax = 0.0, ssq = 0.0;
  long cnt = 0, ntimes = 0, ratio = 0;
  for (long k = 0; k < a.nb; k++) {
    const block *ba = &a.b[k];
    if (ba->t == 0.0 && !with_t0) continue;
    const block *br = find(&r, ba->t);
    if (!br) {
      char buf[64];
      snprintf(buf, sizeof buf, "t = %g s", ba->t);
      die("reference lacks output time", buf);
    }
    if (br->n % ba->n) die("reference cell count is not a multiple of the coarse one", NULL);
    long q = br->n / ba->n;
    if (ratio && q != ratio) die("cell counts change between output times", NULL);
    ratio = q;
    double dx = (a.x[ba->first + ba->n - 1] - a.x[ba->first]) / (double)(ba->n > 1 ? ba->n - 1 : 1);
    for (long i = 0; i < ba->n; i++) {
      double hs = 0.0, xs = 0.0;
      for (long j = 0; j < q; j++) {
        hs += r.h[br->first + i * q + j];
        xs += r.x[br->first + i * q + j];
      }
      hs /= (double)q;
      xs /= (double)q;
      double xa = a.x[ba->first + i];
      if (fabs(xs - xa) > 1e-6 * dx) die("grids do not nest (coarse centre != mean of fine centres)", NULL);
      double d = fabs(a.h[ba->first + i] - hs) / h2;
      if (!(d == d)) die("NaN in the data", NULL);
      if (d > emax) {
        emax = d;
        tmax = ba->t;
        xmax = xa;
      }
      ssq += d * d;
      cnt++;
    }
    ntimes++;
  }
  if (!ntimes) die("no output times to compare", NULL);
  printf("%.6e %.6e %.9g %.9g %ld %ld\n", emax, sqrt(ssq / (double)cnt), tmax, xmax, ntimes, ratio);
  return 0;
}
