/* tests/support.c - the helpers the test files share (support.h). */
#include "support.h"

#include <criterion/criterion.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_linear.h"
#include "sl_output.h"

char *slurp_n(const char *path, size_t *len)
{
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 1 << 16, n = 0, got;
  char *s = malloc(cap + 1);
  cr_assert(s);
  /* read to the end, not to a size taken first: a file may grow while read */
  while ((got = fread(s + n, 1, cap - n, f)) > 0) {
    n += got;
    if (n == cap) {
      cap *= 2;
      s = realloc(s, cap + 1);
      cr_assert(s);
    }
  }
  fclose(f);
  s[n] = '\0';
  if (len) *len = n;
  return s;
}

char *slurp(const char *path) { return slurp_n(path, NULL); }

char *join(const char *dir, const char *name)
{
  size_t n = strlen(dir) + strlen(name) + 2;
  char *s = malloc(n);
  cr_assert(s);
  snprintf(s, n, "%s/%s", dir, name);
  return s;
}

FILE *open_in(const char *dir, const char *name, const char *mode)
{
  char *p = join(dir, name);
  FILE *f = fopen(p, mode);
  cr_assert(f, "cannot open %s: %s", p, strerror(errno));
  free(p);
  return f;
}

FILE *open_csv(const char *dir, const char *name)
{
  FILE *f = open_in(dir, name, "r");
  int c;
  while ((c = getc(f)) != EOF && c != '\n') {
  }
  cr_assert_eq(c, '\n', "%s/%s: no header line", dir, name);
  return f;
}

char *make_tmpdir(void)
{
  char tmpl[] = "/tmp/sl_test_XXXXXX";
  char *d = mkdtemp(tmpl);
  cr_assert(d, "mkdtemp: %s", strerror(errno));
  d = strdup(d);
  cr_assert(d);
  return d;
}

void rm_tree(const char *dir)
{
  DIR *d = opendir(dir);
  if (d) {
    struct dirent *e;
    while ((e = readdir(d))) {
      if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
      char *p = join(dir, e->d_name);
      struct stat st;
      if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode))
        rm_tree(p);
      else
        unlink(p);
      free(p);
    }
    closedir(d);
  }
  rmdir(dir);
}

void rm_tmpdir(char *dir)
{
  rm_tree(dir);
  free(dir);
}

const char *bin_path(void)
{
  const char *b = getenv("SOFTLEVEL_BIN");
  return b && b[0] ? b : "bin/softlevel";
}

int sh(const char *dir, const char *fmt, ...)
{
  char cmd[8192], line[8000];
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  cr_assert(n >= 0 && (size_t)n < sizeof line, "command line too long: %.200s", line);
  /* braces: the redirection holds for every command of a list */
  n = snprintf(cmd, sizeof cmd, "{ %s\n} >'%s/out.txt' 2>&1", line, dir);
  cr_assert(n >= 0 && (size_t)n < sizeof cmd, "command line too long: %.200s", line);
  int st = system(cmd);
  cr_assert(WIFEXITED(st), "'%s' did not exit", line);
  return WEXITSTATUS(st);
}

void write_text(const char *path, const char *text)
{
  FILE *f = fopen(path, "w");
  cr_assert(f, "cannot write %s: %s", path, strerror(errno));
  fputs(text, f);
  cr_assert_eq(fclose(f), 0, "cannot write %s", path);
}

int load_text(const char *text, sl_params *p)
{
  char path[] = "/tmp/sl_test_deck_XXXXXX";
  int fd = mkstemp(path);
  cr_assert(fd >= 0, "mkstemp: %s", strerror(errno));
  close(fd);
  write_text(path, text);
  int rc = sl_deck_load(path, p);
  unlink(path);
  return rc;
}

void run_params(const sl_params *p, const char *dir, int linear, sl_run_info *info)
{
  sl_outdir *od = NULL;
  cr_assert_eq(sl_outdir_open(&od, dir, 1), SL_OK, "%s", sl_error_message());
  sl_driver_opts o = {.outdir = od};
  int rc = linear ? sl_driver_linear(p, &o, info) : sl_driver_run(p, &o, info);
  sl_outdir_close(&od);
  cr_assert_eq(rc, SL_OK, "%s: %s", dir, sl_error_message());
}

double *run_h(const sl_params *p)
{
  double *h = calloc(p->n_outputs * (size_t)p->cells, sizeof *h);
  cr_assert(h, "out of memory");
  sl_driver_opts o;
  memset(&o, 0, sizeof o);
  o.h_out = h;
  cr_assert_eq(sl_driver_run(p, &o, NULL), SL_OK, "%s", sl_error_message());
  return h;
}

char *printed(int (*fn)(FILE *, const sl_params *), const sl_params *p, int *ret)
{
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  cr_assert(f, "open_memstream: %s", strerror(errno));
  int rc = fn(f, p);
  cr_assert_eq(fclose(f), 0);
  if (ret) *ret = rc;
  return buf;
}

sl_film *make_film(const sl_params *p, sl_grid **g)
{
  sl_film *F = NULL;
  cr_assert_eq(sl_grid_create(g, p->cells, p->xmin, p->xmax), 0);
  cr_assert_eq(sl_film_create(&F, p, *g), 0, "%s", sl_error_message());
  return F;
}

void destroy_film(sl_film **F, sl_grid **g)
{
  sl_film_destroy(F);
  sl_grid_destroy(g);
}

double jtimes_vs_central_difference(sl_film *F, const double *D, const double *v, long n,
                                    double eps)
{
  double *y = malloc((size_t)n * sizeof *y), *yp = malloc((size_t)n * sizeof *yp),
         *ym = malloc((size_t)n * sizeof *ym), *Dp = malloc((size_t)n * sizeof *Dp),
         *Jv = malloc((size_t)n * sizeof *Jv);
  cr_assert(y && yp && ym && Dp && Jv, "out of memory");
  cr_assert_eq(sl_film_rhs(F, D, y), 0);
  sl_film_jtsetup(F, D, y);
  cr_assert_eq(sl_film_jtimes(F, v, Jv), 0);
  for (long i = 0; i < n; i++) Dp[i] = D[i] + eps * v[i];
  cr_assert_eq(sl_film_rhs(F, Dp, yp), 0);
  for (long i = 0; i < n; i++) Dp[i] = D[i] - eps * v[i];
  cr_assert_eq(sl_film_rhs(F, Dp, ym), 0);
  double num = 0, den = 0;
  for (long i = 0; i < n; i++) {
    double fd = (yp[i] - ym[i]) / (2 * eps);
    num += (fd - Jv[i]) * (fd - Jv[i]);
    den += fd * fd;
  }
  free(y), free(yp), free(ym), free(Dp), free(Jv);
  return sqrt(num / den);
}

sl_params case_params(param_case c)
{
  sl_params p;
  sl_deck_defaults(&p);
  p.h1 = c.h1;
  p.h2 = c.h2;
  p.gamma = c.gamma;
  p.eta = c.eta;
  p.substrate = c.mu > 0 ? SL_SUBSTRATE_ELASTIC : SL_SUBSTRATE_RIGID;
  p.mu = c.mu;
  p.s0 = c.s0;
  p.mobility = c.mobility;
  p.drag = c.drag;
  p.liquid = c.liquid;
  p.wall_shear = c.wall_shear;
  if (c.xmin != 0 || c.xmax != 0) {
    p.xmin = c.xmin;
    p.xmax = c.xmax;
  }
  if (c.cells) p.cells = c.cells;
  if (c.order) p.order = c.order;
  if (c.inner_tol > 0) p.inner_tol = c.inner_tol;
  return p;
}

sl_params film_case(double h1, double h2, double gamma, double eta, double mu, double s0,
                    double xmin, double xmax, long cells, int order, double inner_tol)
{
  return case_params((param_case){.h1 = h1,
                                  .h2 = h2,
                                  .gamma = gamma,
                                  .eta = eta,
                                  .mu = mu,
                                  .s0 = s0,
                                  .xmin = xmin,
                                  .xmax = xmax,
                                  .cells = cells,
                                  .order = order,
                                  .inner_tol = inner_tol});
}

sl_params fig5_case(sl_liquid liquid, sl_substrate sub, double X)
{
  int rigid = sub == SL_SUBSTRATE_RIGID;
  return case_params((param_case){.h1 = 120e-9,
                                  .h2 = 120e-9,
                                  .gamma = 0.03,
                                  .eta = 2.5e6,
                                  .mu = rigid ? 0.0 : 25e3,
                                  .s0 = rigid ? 0.0 : 2e-6,
                                  .liquid = liquid,
                                  .xmin = -X,
                                  .xmax = X});
}

double linear_max_diff_h2(const sl_params *p, const sl_params *a, const sl_params *b)
{
  sl_linear *A = NULL, *B = NULL;
  cr_assert(sl_linear_create(&A, a) == SL_OK && sl_linear_create(&B, b) == SL_OK, "%s",
            sl_error_message());
  long n = p->cells;
  double *x = malloc(n * sizeof *x), *ha = malloc(n * sizeof *ha), *hb = malloc(n * sizeof *hb);
  cr_assert(x && ha && hb);
  double dx = (p->xmax - p->xmin) / (double)n, m = 0.0;
  for (long i = 0; i < n; i++) x[i] = p->xmin + ((double)i + 0.5) * dx - p->x_step;
  for (size_t k = 0; k < p->n_outputs; k++) {
    cr_assert(sl_linear_eval(A, p->t_out[k], n, x, ha, NULL, NULL, NULL) == SL_OK);
    cr_assert(sl_linear_eval(B, p->t_out[k], n, x, hb, NULL, NULL, NULL) == SL_OK);
    for (long i = 0; i < n; i++) m = fmax(m, fabs(ha[i] - hb[i]) / p->h2);
  }
  free(x);
  free(ha);
  free(hb);
  sl_linear_destroy(&A);
  sl_linear_destroy(&B);
  return m;
}
