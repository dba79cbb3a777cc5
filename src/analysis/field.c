/*
 * field.c - the displacement field inside the incompressible elastic layer
 * (docs/model.md §4, "The field inside the layer"; signs in sl_field.h).
 *
 * Derivation (one mode; Z = -z is the upward coordinate, zeta = s0 - z the
 * height above the wafer).  Incompressibility lets the displacement derive
 * from a stream function, ux = d psi/dZ, uz = -d psi/dx; with
 * psi = Psi(zeta) sin(lambda x):  ux = Psi' sin, uz = -lambda Psi cos.
 * Equilibrium mu lap u = grad Pi (Pi the solid's pressure) gives, by its
 * curl, the biharmonic equation for psi; in t = lambda zeta, Psi = F(t),
 *   F'''' - 2 F'' + F = 0.
 * No slip on the wafer (F(0) = F'(0) = 0) leaves F = b f1 + d f2 with
 *   f1 = sinh t - t cosh t,   f2 = t sinh t.
 * The tractions at the surface t = q = lambda s0 follow from
 *   sigma_xz = mu (Psi'' + lambda^2 Psi) sin,
 *   sigma_zz = -Pi + 2 mu duz/dZ = mu (Psi''' - 3 lambda^2 Psi')/lambda cos
 * (Pi from the x momentum balance, lambda Pi^ = -mu (Psi''' - lambda^2 Psi')):
 *   sigma_zz = -P cos, sigma_xz = S sin give, with C = cosh q, Sh = sinh q,
 *   D = C^2 + q^2 and hats meaning /(2 mu lambda^2),
 *     b = (P^ (C + q Sh) - S^ q C)/D,   d = (P^ q C + S^ (C - q Sh))/D.
 * Then uz = -lambda F(t) cos, ux = lambda F'(t) sin, i.e. (sl_field.h)
 *   kzp = [(C + q Sh) f1 + q C f2]/(2 lambda D)
 *   kxp = [(C + q Sh) f1' + q C f2']/(2 lambda D)
 *   kzs = [-q C f1 + (C - q Sh) f2]/(2 lambda D)
 *   kxs = [-q C f1' + (C - q Sh) f2']/(2 lambda D)
 * with f1' = -t sinh t, f2' = sinh t + t cosh t.  At t = q these reduce to
 * k~, i k_s~ (twice: reciprocity) and T~ of green.c; at t = 0 to 0.
 *
 * Two evaluations, both with every hyperbolic scaled by exp(-q):
 * - form A, t < 1 (near the wafer): the products above, f1 by its series
 *   -sum_{n>=1} 2n t^(2n+1)/(2n+1)! (no cancellation);
 * - form B, t >= 1: with u = lambda z = q - t and E = exp(-2q), expanding in
 *   exponentials gives 4 e^(-2q) num = e^(-u) [A0 + A1 E + A2 E e^(-2t) + A3 e^(-2t)],
 *     kzp: A0 = 1 + u, A1 = 2qt - 2q + u + 1, A2 = u - 1, A3 = -2qt - 2q + u - 1
 *     kxp: A0 = u,     A1 = 2qt + u,          A2 = -u,    A3 = 2qt - u
 *     kzs: A0 = -u,    A1 = 2qt - u,          A2 = u,     A3 = 2qt + u
 *     kxs: A0 = 1 - u, A1 = 2qt + 2q - u + 1, A2 = -u - 1, A3 = -2qt + 2q - u - 1
 *   and 4 e^(-2q) D = (1 + E)^2 + 4 q^2 E.  A0 e^(-u) is the half-space field
 *   (q -> inf at fixed z); form A would lose ~q t digits there to the
 *   cancellation of its q-sized products, form B loses ~1/t^2 near the wafer.
 * The switch at t = 1 keeps both within a few ulps (tests/test_field.c).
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
#include "sl_elastic.h"
#include "sl_error.h"
#include "sl_text.h"
#include "sl_green.h"
#include "sl_output.h"

/* sinh t - t cosh t for 0 <= t < 1 by its series (the direct form loses
 * ~2/t^2 ulps to the cancellation). */
static double f1_series(double t)
{
  double t2 = t * t, term = t * t2 / 6.0, sum = 0.0; /* term = t^(2n+1)/(2n+1)! */
  for (int n = 1; n < 30; n++) {
    double add = 2.0 * n * term;
    sum += add;
    if (add < 1e-18 * sum) break;
    term *= t2 / ((2.0 * n + 2.0) * (2.0 * n + 3.0));
  }
  return -sum;
}

sl_field_tf sl_field_transfer(double lambda, double s0, double z)
{
  sl_field_tf r = {0.0, 0.0, 0.0, 0.0};
  if (!(lambda > 0.0) || !(s0 > 0.0)) return r;
  if (z < 0.0) z = 0.0;
  if (z > s0) z = s0;
  double q = lambda * s0, u = lambda * z, t = q - u;
  if (t < 0.0) t = 0.0;
  double E = exp(-2.0 * q);
  double den = 2.0 * lambda * ((1.0 + E) * (1.0 + E) + 4.0 * q * q * E);
  if (t < 1.0) {
    double e1 = exp(-q);
    double cq = 0.5 * (1.0 + E), sq = 0.5 * (1.0 - E); /* cosh q, sinh q times e^-q */
    double sht = sinh(t), cht = cosh(t);
    double a1 = f1_series(t) * e1, a2 = t * sht * e1;
    double a1p = -t * sht * e1, a2p = (sht + t * cht) * e1;
    double cp = cq + q * sq, cm = cq - q * sq;
    r.kzp = 4.0 * (cp * a1 + q * cq * a2) / den;
    r.kxp = 4.0 * (cp * a1p + q * cq * a2p) / den;
    r.kzs = 4.0 * (-q * cq * a1 + cm * a2) / den;
    r.kxs = 4.0 * (-q * cq * a1p + cm * a2p) / den;
  } else {
    double eu = exp(-u), e2t = exp(-2.0 * t), qt2 = 2.0 * q * t;
    double E2 = E * e2t;
    r.kzp = eu * ((1 + u) + (qt2 - 2 * q + u + 1) * E + (u - 1) * E2 +
                  (-qt2 - 2 * q + u - 1) * e2t) / den;
    r.kxp = eu * (u + (qt2 + u) * E - u * E2 + (qt2 - u) * e2t) / den;
    r.kzs = eu * (-u + (qt2 - u) * E + u * E2 + (qt2 + u) * e2t) / den;
    r.kxs = eu * ((1 - u) + (qt2 + 2 * q - u + 1) * E + (-u - 1) * E2 +
                  (-qt2 + 2 * q - u - 1) * e2t) / den;
  }
  return r;
}

/* ------------------------------------------------------------ the operator */

struct sl_field {
  long n;
  double mu, s0, L, dx, h0, tol; /* tol: [solver] inner_tol */
  sl_wall_shear shear; /* how the result's liquid loaded the surface tangentially */
  int modal;           /* 1: a result of `softlevel linear`: x(lambda_m h0), not x(sigma_m h0) */
  sl_elastic *E;       /* the solver's operator: transforms, sigma_m, the implicit pressure */
  const double *sig;   /* sigma_m of E */
  double *P, *S;       /* load coefficients, n each */
  double *cz, *cx;     /* coefficient scratch, n each */
  double *pr, *dH, *gps; /* wall_shear = nonlinear: pressure (n), face excess, G p_s (n + 1) */
};

int sl_field_create(sl_field **F, const sl_params *p, const sl_grid *g)
{
  if (!F || !p || !g) SL_ERROR(SL_ERR_INVALID, "sl_field_create: NULL argument");
  if (p->substrate == SL_SUBSTRATE_RIGID || !(p->mu > 0) || !(p->s0 > 0))
    SL_ERROR(SL_ERR_USAGE, "the substrate is rigid: there is no displacement field to compute");
  sl_field *f = calloc(1, sizeof *f);
  if (!f) SL_ERROR(SL_ERR_NOMEM, "out of memory for the field operator");
  f->n = g->n;
  f->mu = p->mu;
  f->s0 = p->s0;
  f->L = g->xmax - g->xmin;
  f->dx = g->dx;
  f->h0 = sl_params_h0(p);
  f->tol = p->inner_tol;
  f->shear = p->wall_shear;
  int rc = sl_elastic_create(&f->E, p, g, NULL);
  if (rc < 0) {
    free(f);
    return rc;
  }
  f->sig = sl_elastic_symbol_sigma(f->E);
  double **arrs[] = {&f->P, &f->S, &f->cz, &f->cx, &f->pr, &f->dH, &f->gps};
  for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++)
    if (!(*arrs[k] = calloc((size_t)g->n + 1, sizeof(double)))) {
      sl_field_destroy(&f);
      SL_ERROR(SL_ERR_NOMEM, "out of memory for the field of %ld cells", g->n);
    }
  *F = f;
  return SL_OK;
}

void sl_field_destroy(sl_field **F)
{
  if (!F || !*F) return;
  sl_field *f = *F;
  sl_elastic_destroy(&f->E);
  free(f->P);
  free(f->S);
  free(f->cz);
  free(f->cx);
  free(f->pr);
  free(f->dH);
  free(f->gps);
  free(f);
  *F = NULL;
}

void sl_field_set_load(sl_field *f, const double *p, const double *S)
{
  sl_elastic_cos_coefficients(f->E, p, f->P);
  if (S)
    memcpy(f->S, S, (size_t)f->n * sizeof(double));
  else
    memset(f->S, 0, (size_t)f->n * sizeof(double));
  f->S[0] = 0.0;
}

/* The tangential load of a solver state (docs/model.md §13).  tau lives at
 * the faces; a face sine series with coefficients S_m has the face-to-cell
 * difference D tau with cosine coefficients sigma_m S_m, so S_m = c_m/sigma_m
 * for the cosine coefficients c_m of D tau (c_0 = 0: tau vanishes at both end
 * faces).
 * - linear, tau = -h0 G p_s: a pressure mode P_m has G p with sine
 *   coefficient -sigma_m P_m, and the screening turns sigma_m h0 into
 *   x(sigma_m h0) (sl_green_shear_amplitude), so S_m = x(sigma_m h0) P_m:
 *   the k_eff, i k_s,eff of the solver's symbols;
 * - nonlinear, tau = -(h0 + dH) G p_s: the linear part as above with the
 *   pressure of the implicit solve, plus tau1 = -dH G p_s, whose G p_s the
 *   solve returns (screened by elastic.c, not here): S1_m = c_m/sigma_m, the
 *   c/sigma that sl_elastic_shear_fields loads the surface with.
 * dH is the face thickness excess of §9, (Delta_{j-1} + Delta_j)/2, as
 * film.c forms it for the solve.  The solve is re-run from Delta exactly as
 * the run's sl_film_fields ran it (same start, same inner_tol, same limit of
 * 200 iterations), so it repeats the run's iterates and converges wherever
 * the run's did.  A tighter tolerance here would not bring the field closer
 * to the file: the run's delta_m, u_s are formed from its last iterate P and
 * the c of the one before (sl_elastic_shear_fields), the field from P and
 * c(P), so they differ by the contraction times the last change, below
 * inner_tol.  Measured on the tests' 128-cell run (Fig. 5 parameters):
 * 6e-14 max|delta| with the default inner_tol = 1e-12, whatever tolerance
 * the field uses (1e-10 to 1e-14); 2e-15 for a run with inner_tol = 1e-14. */
int sl_field_set_state(sl_field *f, const double *Delta, const double *p)
{
  long n = f->n;
  if (f->shear == SL_WALL_SHEAR_NONLINEAR) {
    if (!Delta) SL_ERROR(SL_ERR_INVALID, "sl_field_set_state: the nonlinear wall shear needs Delta");
    f->dH[0] = f->dH[n] = 0.0;
    for (long j = 1; j < n; j++) f->dH[j] = 0.5 * (Delta[j - 1] + Delta[j]);
    int it = sl_elastic_shear_pressure(f->E, Delta, f->dH, NULL, f->pr, f->gps,
                                       f->tol, 200);
    if (it < 0)
      SL_ERROR(SL_ERR_SOLVER, "the implicit pressure of the nonlinear wall shear did not "
               "converge to inner_tol = %g in 200 iterations (docs/model.md §13)", f->tol);
    p = f->pr;
  }
  if (!p) SL_ERROR(SL_ERR_INVALID, "sl_field_set_state: NULL pressure");
  sl_field_set_load(f, p, NULL);
  if (f->shear == SL_WALL_SHEAR_OFF) return SL_OK;
  double *c = f->cz; /* the cosine coefficients of D tau1 */
  memset(c, 0, (size_t)n * sizeof(double));
  if (f->shear == SL_WALL_SHEAR_NONLINEAR) {
    double tprev = 0.0, *r = f->cx;
    for (long j = 1; j <= n; j++) {
      double t = j < n ? -f->dH[j] * f->gps[j] : 0.0;
      r[j - 1] = (t - tprev) / f->dx;
      tprev = t;
    }
    sl_elastic_cos_coefficients(f->E, r, c);
  }
  for (long m = 1; m < n; m++) {
    double X = f->h0 * (f->modal ? M_PI * (double)m / f->L : f->sig[m]);
    f->S[m] = sl_green_shear_amplitude(X) * f->P[m] + c[m] / f->sig[m];
  }
  return SL_OK;
}

void sl_field_at_depth(sl_field *f, double z, double *ux, double *uz)
{
  for (long m = 0; m < f->n; m++) {
    sl_field_tf k = sl_field_transfer(M_PI * (double)m / f->L, f->s0, z);
    f->cz[m] = -(k.kzp * f->P[m] + k.kzs * f->S[m]) / f->mu;
    f->cx[m] = (k.kxp * f->P[m] + k.kxs * f->S[m]) / f->mu;
  }
  sl_elastic_cos_series(f->E, f->cz, uz);
  sl_elastic_sin_series(f->E, f->cx, ux);
}

/* ------------------------------------------------- reading a result back */

#define PROFILE_HEADER "t_s,x_m,h_m,delta_m,us_m,p_Pa"

/* The surface state of every output time of a result. */
typedef struct {
  long n, ntimes, cap; /* cells; output times; capacity of t (times) */
  double *t;           /* s, ntimes */
  double *p;           /* Pa, ntimes * n, the rows of one time together */
  double *Delta;       /* m, likewise: the thickness excess h_m - delta_m - h0 */
} loads;

static void loads_free(loads *l)
{
  free(l->t);
  free(l->p);
  free(l->Delta);
  memset(l, 0, sizeof *l);
}

static int join(char *buf, size_t len, const char *dir, const char *name)
{
  int k = snprintf(buf, len, "%s/%s", dir, name);
  if (k < 0 || (size_t)k >= len) SL_ERROR(SL_ERR_USAGE, "path too long: %s/%s", dir, name);
  return SL_OK;
}

/* Six comma-separated numbers and the end of the line; 0, or the 1-based
 * number of the first bad field. */
static int parse_row(const char *s, double *v)
{
  for (int k = 0; k < 6; k++) {
    char *end;
    errno = 0;
    v[k] = strtod(s, &end);
    if (end == s || !isfinite(v[k])) return k + 1;
    while (*end == ' ' || *end == '\t') end++;
    if (k < 5 && *end != ',') return k + 1;
    if (k == 5 && *end && *end != '\n' && *end != '\r') return 6;
    s = end + 1;
  }
  return 0;
}

/* profiles.csv of dir, checked against grid g: whole profiles of g->n rows
 * at the cell centres, increasing times, the block separator
 * (SL_PROFILES_BLOCK_SEP, two empty lines) between two profiles and nowhere
 * else - or no empty line at all (softlevel 0.1.0). */
static int read_loads(const char *dir, const sl_grid *g, double h0, loads *l)
{
  char path[4096];
  SL_TRY(join(path, sizeof path, dir, "profiles.csv"));
  memset(l, 0, sizeof *l);
  FILE *f = fopen(path, "r");
  if (!f)
    SL_ERROR(SL_ERR_USAGE, "'%s' is not a result directory: cannot open %s: %s", dir, path,
             strerror(errno));
  long n = g->n, row = 0, ln = 1;
  char *line = NULL;
  size_t cap = 0;
  ssize_t got = getline(&line, &cap, f);
  int rc = SL_OK;
  if (got < 0 || strncmp(line, PROFILE_HEADER, strlen(PROFILE_HEADER)) != 0 ||
      strspn(line + strlen(PROFILE_HEADER), "\r\n") != strlen(line + strlen(PROFILE_HEADER))) {
    rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                      "%s:1: header is not \"%s\": not a softlevel result", path,
                      PROFILE_HEADER);
    goto done;
  }
  const long want_sep = (long)strlen(SL_PROFILES_BLOCK_SEP);
  long blank = 0, sep = -1; /* sep: fixed at the first block boundary */
  while ((got = getline(&line, &cap, f)) != -1) {
    ln++;
    if (line[got - 1] != '\n') {
      rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "%s:%ld: the last line has no end of line: the file is truncated",
                        path, ln);
      goto done;
    }
    if (strspn(line, "\r\n") == (size_t)got) {
      blank++;
      continue;
    }
    if (row > 0 && row % n == 0 && sep < 0 && (blank == 0 || blank == want_sep)) sep = blank;
    if (blank != (row > 0 && row % n == 0 ? sep : 0)) {
      rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "%s:%ld: %ld empty line%s before this row, but the file has %ld "
                        "between two %ld-cell profiles and none elsewhere (cut, or not the "
                        "deck's grid)",
                        path, ln, blank, blank == 1 ? "" : "s", want_sep, n);
      goto done;
    }
    blank = 0;
    double v[6];
    int bad = parse_row(line, v);
    if (bad) {
      rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "%s:%ld: field %d is not a finite number followed by %s", path, ln,
                        bad, bad < 6 ? "a comma" : "the end of the line");
      goto done;
    }
    long i = row % n, b = row / n;
    if (i == 0) {
      if (b == l->cap) {
        long c2 = l->cap ? 2 * l->cap : 8;
        double *t2 = realloc(l->t, (size_t)c2 * sizeof *t2);
        double *p2 = t2 ? realloc(l->p, (size_t)(c2 * n) * sizeof *p2) : NULL;
        if (t2) l->t = t2;
        if (p2) l->p = p2;
        double *d2 = p2 ? realloc(l->Delta, (size_t)(c2 * n) * sizeof *d2) : NULL;
        if (!d2) {
          rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__,
                            "out of memory reading %s (%ld output times)", path, c2);
          goto done;
        }
        l->Delta = d2;
        l->cap = c2;
      }
      if (b > 0 && !(v[0] > l->t[b - 1])) {
        rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                          "%s:%ld: output times are not increasing (%.17g s after %.17g s)",
                          path, ln, v[0], l->t[b - 1]);
        goto done;
      }
      l->t[b] = v[0];
    } else if (v[0] != l->t[b]) {
      rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "%s:%ld: t_s = %.17g s inside the %ld-cell profile of t = %.17g s "
                        "(the deck has %ld cells)",
                        path, ln, v[0], n, l->t[b], n);
      goto done;
    }
    if (fabs(v[1] - g->x[i]) > 1e-9 * g->dx) {
      rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "%s:%ld: x_m = %.17g m, but cell %ld of the deck's grid (deck.ini) is "
                        "at %.17g m",
                        path, ln, v[1], i, g->x[i]);
      goto done;
    }
    l->p[b * n + i] = v[5];
    l->Delta[b * n + i] = v[2] - v[3] - h0;
    row++;
  }
  if (ferror(f)) {
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "cannot read %s", path);
    goto done;
  }
  if (blank) {
    rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                      "%s:%ld: the file ends with an empty line: it was cut (truncated)", path,
                      ln);
    goto done;
  }
  if (row == 0 || row % n) {
    rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                      "%s: %ld data rows are not a whole number of %ld-cell profiles",
                      path, row, n);
    goto done;
  }
  l->n = n;
  l->ntimes = row / n;
done:
  free(line);
  fclose(f);
  if (rc < 0) loads_free(l);
  return rc;
}

/* ------------------------------------------------------- writing files */

/* A file written under a unique temporary name next to its final name. */
typedef struct {
  char tmp[4200], fin[4096];
  FILE *f;
} atomic_file;

static int tmp_open(atomic_file *o, const char *fin)
{
  int k = snprintf(o->fin, sizeof o->fin, "%s", fin);
  int k2 = snprintf(o->tmp, sizeof o->tmp, "%s.XXXXXX", fin);
  if (k < 0 || (size_t)k >= sizeof o->fin || k2 < 0 || (size_t)k2 >= sizeof o->tmp)
    SL_ERROR(SL_ERR_USAGE, "path too long: %s", fin);
  int fd = mkstemp(o->tmp);
  if (fd < 0) SL_ERROR(SL_ERR_IO, "cannot create a file next to '%s': %s", fin, strerror(errno));
  mode_t um = umask(0);
  umask(um);
  if (fchmod(fd, 0666 & ~um) != 0 || !(o->f = fdopen(fd, "w"))) {
    int err = errno;
    close(fd);
    unlink(o->tmp);
    SL_ERROR(SL_ERR_IO, "cannot open '%s': %s", o->tmp, strerror(err));
  }
  return SL_OK;
}

/* Remove the temporary file (after a failure). */
static void tmp_abandon(atomic_file *o)
{
  if (o->f) fclose(o->f);
  o->f = NULL;
  unlink(o->tmp);
}

static int sync_parent(const char *path)
{
  char d[4096];
  snprintf(d, sizeof d, "%s", path);
  char *slash = strrchr(d, '/');
  if (slash)
    slash[slash == d ? 1 : 0] = '\0';
  else
    strcpy(d, ".");
  int fd = open(d, O_RDONLY);
  if (fd < 0) SL_ERROR(SL_ERR_IO, "cannot open directory '%s': %s", d, strerror(errno));
  int bad = fsync(fd) != 0 && errno != EINVAL;
  close(fd);
  if (bad) SL_ERROR(SL_ERR_IO, "cannot fsync directory '%s'", d);
  return SL_OK;
}

/* Flush, fsync, close and rename into place; the temporary is removed on
 * any failure. */
static int tmp_commit(atomic_file *o)
{
  int bad = ferror(o->f) || fflush(o->f) != 0 || fsync(fileno(o->f)) != 0;
  bad |= fclose(o->f) != 0;
  o->f = NULL;
  if (bad) {
    unlink(o->tmp);
    SL_ERROR(SL_ERR_IO, "cannot write '%s' (disk full?); '%s' left as it was", o->tmp, o->fin);
  }
  if (rename(o->tmp, o->fin) != 0) {
    int err = errno;
    unlink(o->tmp);
    SL_ERROR(SL_ERR_IO, "cannot rename '%s' to '%s': %s", o->tmp, o->fin, strerror(err));
  }
  return sync_parent(o->fin);
}

static void put_row(FILE *f, const double *v, int k)
{
  char buf[5 * 40];
  int len = 0;
  for (int c = 0; c < k; c++) {
    if (c) buf[len++] = ',';
    len += sl_output_format_g17(buf + len, v[c]);
  }
  buf[len++] = '\n';
  fwrite(buf, 1, (size_t)len, f);
}


/* The map of one time: ux, uz (m) on nz + 1 depths x n cells, into png. */
static int write_png(const char *png, const sl_grid *g, double s0, double t, long nz,
                     const double *ux, const double *uz, const sl_params *p)
{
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

  char datname[4200];
  atomic_file dat, img;
  memset(&dat, 0, sizeof dat);
  memset(&img, 0, sizeof img);
  SL_TRY(tmp_open(&img, png));
  int k = snprintf(datname, sizeof datname, "%s.dat", img.tmp);
  int rc = (k < 0 || (size_t)k >= sizeof datname)
               ? sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__, "path too long: %s", png)
               : tmp_open(&dat, datname);
  if (rc < 0) {
    tmp_abandon(&img);
    return rc;
  }
  /* x (um), -z (um), |u| (nm), arrow dx, dy (um); one block per depth */
  for (long j = 0; j <= nz; j++) {
    for (long i = ia; i <= ib; i++) {
      double a = ux[j * n + i], b = uz[j * n + i];
      fprintf(dat.f, "%.9g %.9g %.9g %.9g %.9g\n", g->x[i] * 1e6, -(double)j * s0 / nz * 1e6,
              hypot(a, b) * 1e9, a * sx, b * sz);
    }
    fputc('\n', dat.f);
  }
  int bad = ferror(dat.f) || fclose(dat.f) != 0;
  dat.f = NULL;
  fclose(img.f); /* gnuplot writes it */
  img.f = NULL;
  if (bad) {
    unlink(dat.tmp);
    unlink(img.tmp);
    SL_ERROR(SL_ERR_IO, "cannot write the plot data '%s'", dat.tmp);
  }
  /* a gnuplot that is missing or dies closes the pipe: that must be a
   * write error here, not a SIGPIPE that kills softlevel */
  struct sigaction ign, old_pipe;
  memset(&ign, 0, sizeof ign);
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  sigaction(SIGPIPE, &ign, &old_pipe);
  FILE *gp = popen("gnuplot", "w");
  if (!gp) {
    sigaction(SIGPIPE, &old_pipe, NULL);
    unlink(dat.tmp);
    unlink(img.tmp);
    SL_ERROR(SL_ERR_IO, "cannot start gnuplot: %s", strerror(errno));
  }
  fprintf(gp, "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
              "  set terminal pngcairo size 1300,520 font ',11'\n"
              "} else {\n  set terminal png size 1300,520\n}\n");
  fputs("set output ", gp);
  sl_text_gnuplot_quoted(gp, img.tmp);
  fprintf(gp, "\nset title \"displacement in the elastic layer at t = %g s "
              "(mu = %g kPa, s0 = %g um): colour |u|, arrows (ux, uz) in true direction, "
              "longest %.3g nm\" noenhanced\n",
          t, p->mu * 1e-3, s0 * 1e6, umax * 1e9);
  fprintf(gp, "set xlabel 'x (um)'\nset ylabel 'height above the wafer - s0 = -z (um)'\n"
              "set cblabel '|u| (nm)'\nset xrange [%.9g:%.9g]\nset yrange [%.9g:0]\n"
              "set palette rgb 33,13,10\nunset key\n",
          g->x[ia] * 1e6, g->x[ib] * 1e6, -wz);
  fputs("plot ", gp);
  sl_text_gnuplot_quoted(gp, dat.tmp);
  fprintf(gp, " using 1:2:3 with image, '' every %ld:%ld using 1:2:4:5 with vectors "
              "head filled size screen 0.006,20 lc rgb 'white' lw 1.2\n",
          ix, iz);
  fflush(gp);
  int st = pclose(gp);
  sigaction(SIGPIPE, &old_pipe, NULL);
  unlink(dat.tmp);
  struct stat sb;
  if (st != 0 || stat(img.tmp, &sb) != 0 || sb.st_size == 0) {
    unlink(img.tmp);
    SL_ERROR(SL_ERR_IO, "gnuplot failed (status %d) drawing '%s'; is gnuplot installed?", st,
             png);
  }
  /* make the image durable, then rename it into place */
  int fd = open(img.tmp, O_RDONLY);
  if (fd < 0 || fsync(fd) != 0) {
    if (fd >= 0) close(fd);
    unlink(img.tmp);
    SL_ERROR(SL_ERR_IO, "cannot fsync '%s'", img.tmp);
  }
  close(fd);
  if (rename(img.tmp, png) != 0) {
    int err = errno;
    unlink(img.tmp);
    SL_ERROR(SL_ERR_IO, "cannot rename '%s' to '%s': %s", img.tmp, png, strerror(err));
  }
  return sync_parent(png);
}

/* ------------------------------------------------------------ the command */

/* *linear = 1 when dir/summary.json says the result was written by
 * `softlevel linear` ("command": "linear"), 0 for `run`.  Only a wall shear
 * asks: the linear solution loads the surface with x(lambda h0) P (linear.c,
 * docs/model.md §13), a run with x(sigma_m h0) P (sigma_m - lambda_m is
 * O(dx^2) but not small at the grid scale: on the tests' 128 cells it moves
 * ux(z = 0) by 3e-2 max|delta| at t = 100 s); and with wall_shear =
 * nonlinear the linear solution is the linearisation, tau = -h0 dp/dx,
 * while a run's surface carries tau = -(h0 + Delta) dp/dx. */
static int made_by_linear(const char *dir, int *linear)
{
  char path[4096];
  SL_TRY(join(path, sizeof path, dir, "summary.json"));
  FILE *f = fopen(path, "rb");
  if (!f)
    SL_ERROR(SL_ERR_USAGE, "'%s' has a [model] wall_shear but no readable %s (%s): it is "
             "needed to tell a run from a linear solution, which load the surface "
             "differently", dir, path, strerror(errno));
  static char text[1 << 16]; /* summary.json is a few kB */
  size_t len = fread(text, 1, sizeof text - 1, f);
  int bad = ferror(f) || len == sizeof text - 1;
  fclose(f);
  text[len] = '\0';
  cJSON *root = bad ? NULL : cJSON_Parse(text);
  const cJSON *cmd = root ? cJSON_GetObjectItemCaseSensitive(root, "command") : NULL;
  int known = cJSON_IsString(cmd) && (!strcmp(cmd->valuestring, "run") ||
                                      !strcmp(cmd->valuestring, "linear"));
  if (known) *linear = !strcmp(cmd->valuestring, "linear");
  cJSON_Delete(root);
  if (!known)
    SL_ERROR(SL_ERR_USAGE, "%s: no \"command\": \"run\" or \"linear\" (not a softlevel "
             "result, or cut): with a [model] wall_shear the field needs to know which "
             "command wrote the result", path);
  return SL_OK;
}

int sl_field_write(const char *dir, const sl_field_opts *o, FILE *log)
{
  if (!dir || !o || o->nz < 1) SL_ERROR(SL_ERR_USAGE, "field: needs DIR and --nz >= 1");
  char path[4096], csv[4096], png[4200];
  struct stat sb;
  if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
    SL_ERROR(SL_ERR_USAGE, "'%s' is not a result directory: no such directory", dir);
  SL_TRY(join(path, sizeof path, dir, "deck.ini"));
  if (access(path, R_OK) != 0)
    SL_ERROR(SL_ERR_USAGE, "'%s' is not a result directory: no readable deck.ini (%s)", dir,
             strerror(errno));
  sl_params p;
  SL_TRY(sl_deck_load(path, &p));
  if (p.substrate == SL_SUBSTRATE_RIGID)
    SL_ERROR(SL_ERR_USAGE, "%s: the substrate is rigid: there is no displacement field to "
             "compute", path);
  if (o->csv_path)
    snprintf(csv, sizeof csv, "%s", o->csv_path);
  else
    SL_TRY(join(csv, sizeof csv, dir, "field.csv"));
  size_t lc = strlen(csv);
  if (lc > 4 && !strcmp(csv + lc - 4, ".csv"))
    snprintf(png, sizeof png, "%.*s.png", (int)(lc - 4), csv);
  else
    snprintf(png, sizeof png, "%s.png", csv);

  /* the wall shear that loaded the surface: with liquid = stokes the key has
   * no effect (the Stokes kernels hold the liquid's traction, which the
   * field is not given: pressure only, docs/model.md §4); a linear solution
   * loads it as linear.c does */
  int modal = 0;
  if (p.liquid == SL_LIQUID_STOKES) p.wall_shear = SL_WALL_SHEAR_OFF;
  if (p.wall_shear != SL_WALL_SHEAR_OFF) SL_TRY(made_by_linear(dir, &modal));
  if (modal) p.wall_shear = SL_WALL_SHEAR_LINEAR;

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

  sl_grid *g = NULL;
  sl_field *F = NULL;
  loads L = {0};
  double *ux = NULL, *uz = NULL;
  atomic_file out;
  memset(&out, 0, sizeof out);
  int rc = sl_grid_create(&g, p.cells, p.xmin, p.xmax);
  if (rc >= 0) rc = read_loads(dir, g, sl_params_h0(&p), &L);
  if (rc < 0) goto cleanup;
  long first = 0, last = L.ntimes - 1;
  if (o->has_time) {
    long k = 0;
    while (k < L.ntimes && !(fabs(L.t[k] - o->time_s) <=
                             1e-9 * fmax(fabs(L.t[k]), fabs(o->time_s))))
      k++;
    if (k == L.ntimes) {
      char list[1024];
      int len = 0;
      for (long j = 0; j < L.ntimes && len < 900; j++)
        len += snprintf(list + len, sizeof list - (size_t)len, "%s%.9g", j ? ", " : "", L.t[j]);
      rc = sl_error_set(SL_ERR_USAGE, __FILE__, __LINE__, __func__,
                        "--time %.9g s is not an output time of '%s'; it has %s s%s",
                        o->time_s, dir, list, len >= 900 ? ", ..." : "");
      goto cleanup;
    }
    first = last = k;
  }
  long n = g->n, nz = o->nz;
  ux = malloc((size_t)((nz + 1) * n) * sizeof *ux);
  uz = malloc((size_t)((nz + 1) * n) * sizeof *uz);
  if (!ux || !uz) {
    rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__,
                      "out of memory for the field (%ld depths x %ld cells)", nz + 1, n);
    goto cleanup;
  }
  if ((rc = sl_field_create(&F, &p, g)) < 0) goto cleanup;
  F->modal = modal;
  if ((rc = tmp_open(&out, csv)) < 0) goto cleanup;
  fputs("t_s,x_m,z_m,ux_m,uz_m\n", out.f);
  for (long b = first; b <= last; b++) {
    if ((rc = sl_field_set_state(F, L.Delta + b * n, L.p + b * n)) < 0) goto cleanup;
    for (long j = 0; j <= nz; j++) {
      double z = j == nz ? p.s0 : (double)j * p.s0 / (double)nz;
      sl_field_at_depth(F, z, ux + j * n, uz + j * n);
      for (long i = 0; i < n; i++) {
        double v[5] = {L.t[b], g->x[i], z, ux[j * n + i], uz[j * n + i]};
        put_row(out.f, v, 5);
      }
    }
  }
  if ((rc = tmp_commit(&out)) < 0) goto cleanup;
  if (log) fprintf(log, "wrote %s (%ld output times, %ld depths, %ld cells)\n", csv,
                   last - first + 1, nz + 1, n);
  if (o->png) {
    /* ux, uz still hold the last time written */
    rc = write_png(png, g, p.s0, L.t[last], nz, ux, uz, &p);
    if (rc >= 0 && log) fprintf(log, "wrote %s (t = %g s)\n", png, L.t[last]);
  }
cleanup:
  if (out.f) tmp_abandon(&out);
  free(ux);
  free(uz);
  sl_field_destroy(&F);
  loads_free(&L);
  sl_grid_destroy(&g);
  return rc;
}
