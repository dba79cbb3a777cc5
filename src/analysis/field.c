/*
 * field.c - the displacement field inside the incompressible elastic layer
 * (docs/model.md §4, "The field inside the layer"; signs in sl_field.h), and
 * inside a compressible one (transfer_compressible below, "A compressible
 * layer").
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
#include "sl_gnuplot.h"
#include "sl_green.h"
#include "sl_output.h"
#include "sl_result.h"
#include "sl_stencil.h"
#include "sl_text.h"
#include "sl_mem.h"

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
    r.kzp = eu *
            ((1 + u) + (qt2 - 2 * q + u + 1) * E + (u - 1) * E2 + (-qt2 - 2 * q + u - 1) * e2t) /
            den;
    r.kxp = eu * (u + (qt2 + u) * E - u * E2 + (qt2 - u) * e2t) / den;
    r.kzs = eu * (-u + (qt2 - u) * E + u * E2 + (qt2 + u) * e2t) / den;
    r.kxs = eu *
            ((1 - u) + (qt2 + 2 * q - u + 1) * E + (-u - 1) * E2 + (-qt2 + 2 * q - u - 1) * e2t) /
            den;
  }
  return r;
}

/* The compressible layer (docs/model.md §4, "A compressible layer"; the
 * solution U, W of Navier's equations written there).  With the wafer's no
 * slip built in, U = P' (kappa sh + t ch) + M' t sh and
 * W = M' (kappa sh - t ch) - P' t sh (sh, ch of t = lambda (s0 - z)); the
 * surface tractions X = S, Z = -P give (P', M') through the matrix
 *   a11 = (kappa+1) C + 2q Sh,  a12 = -(kappa-1) Sh + 2q C,
 *   a21 = -(kappa-1) Sh - 2q C, a22 = (kappa+1) C - 2q Sh   (C, Sh of q)
 * of determinant D_nu (sl_green.h), so
 *   kxp = (a12 g1 - a11 g2)/(lambda D_nu),  kzp = (a11 g3 + a12 g2)/(lambda D_nu),
 *   kxs = (a22 g1 - a21 g2)/(lambda D_nu),  kzs = (a21 g3 + a22 g2)/(lambda D_nu),
 * g1 = kappa sh + t ch, g2 = t sh, g3 = (kappa - 1) sh + (sh - t ch).  The
 * q-functions are scaled by exp(-q), the t-functions by exp(-t), D_nu by
 * exp(-2q), the result by exp(-u), u = lambda z: nothing overflows.  This is
 * form A of the incompressible case (kappa = 1) for every depth: it loses
 * ~q t ulps to the cancellation of q-sized products near the surface of a
 * thick layer (measured in tests/test_green_layer.c against shooting).
 * lambda = 0: the Winkler column, kzp = (s0 - z)(1 - 2 nu)/(2 (1 - nu)). */
static sl_field_tf transfer_compressible(double lambda, double s0, double nu, double z)
{
  sl_field_tf r = {0.0, 0.0, 0.0, 0.0};
  double kap = 3.0 - 4.0 * nu;
  if (!(s0 > 0.0)) return r;
  if (z < 0.0) z = 0.0;
  if (z > s0) z = s0;
  if (!(lambda > 0.0)) {
    r.kzp = (s0 - z) * (kap - 1.0) / (kap + 1.0);
    return r;
  }
  double q = lambda * s0, u = lambda * z, t = q - u;
  if (t < 0.0) t = 0.0;
  double E = exp(-2.0 * q), cq = 0.5 * (1.0 + E), sq = 0.5 * (1.0 - E);
  double det = kap * (1.0 + E * E) + (1.0 + kap * kap + 4.0 * q * q) * E;
  double a11 = (kap + 1.0) * cq + 2.0 * q * sq, a12 = -(kap - 1.0) * sq + 2.0 * q * cq;
  double a21 = -(kap - 1.0) * sq - 2.0 * q * cq, a22 = (kap + 1.0) * cq - 2.0 * q * sq;
  double et = exp(-t), e2t = et * et, cht = 0.5 * (1.0 + e2t), sht = 0.5 * (1.0 - e2t);
  double f1 = t < 1.0 ? f1_series(t) * et : sht - t * cht; /* (sinh t - t cosh t) e^-t */
  double g1 = kap * sht + t * cht, g2 = t * sht, g3 = (kap - 1.0) * sht + f1;
  double sc = exp(-u) / (lambda * det);
  r.kxp = (a12 * g1 - a11 * g2) * sc;
  r.kzp = (a11 * g3 + a12 * g2) * sc;
  r.kxs = (a22 * g1 - a21 * g2) * sc;
  r.kzs = (a21 * g3 + a22 * g2) * sc;
  return r;
}

sl_field_tf sl_field_transfer_nu(double lambda, double s0, double nu, double z)
{
  if (nu == 0.5) return sl_field_transfer(lambda, s0, z);
  return transfer_compressible(lambda, s0, nu, z);
}

/* ------------------------------------------------------------ the operator */

struct sl_field {
  long n;
  double mu, s0, L, dx, h0, tol; /* tol: [solver] inner_tol */
  double nu;                     /* [substrate] poisson */
  sl_wall_shear shear;           /* how the result's liquid loaded the surface tangentially */
  int screen;                    /* its screening form (sl_shear_screening) */
  int modal;             /* 1: a result of `softlevel linear`: x(lambda_m h0), not x(sigma_m h0) */
  int order;             /* [grid] order: 4 has x(lambda_m h0), S1 = c/lambda_m, 4-point dH */
  sl_elastic *E;         /* the solver's operator: transforms, sigma_m, the implicit pressure */
  const double *sig;     /* sigma_m of E */
  double *P, *S;         /* load coefficients, n each */
  double *cz, *cx;       /* coefficient scratch, n each */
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
  f->nu = p->poisson;
  f->L = g->xmax - g->xmin;
  f->dx = g->dx;
  f->h0 = sl_params_h0(p);
  f->tol = p->inner_tol;
  f->shear = p->wall_shear;
  f->screen = (int)p->shear_screening;
  f->order = p->order == 4 ? 4 : 2;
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
  SL_FREE_ALL(f->P, f->S, f->cz, f->cx, f->pr, f->dH, f->gps, f);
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
 *   x(sigma_m h0) (sl_green_shear_screened, the deck's screening), so S_m = x(sigma_m h0) P_m:
 *   the k_eff, i k_s,eff of the solver's symbols;
 * - nonlinear, tau = -(h0 + dH) G p_s: the linear part as above with the
 *   pressure of the implicit solve, plus tau1 = -dH G p_s, whose G p_s the
 *   solve returns (screened by elastic.c, not here): S1_m = c_m/sigma_m, the
 *   c/sigma that sl_elastic_shear_fields loads the surface with.
 * dH is the face thickness excess of §9, (Delta_{j-1} + Delta_j)/2 (order
 * 2) or the 4-point face value (order 4), as film.c forms it for the solve;
 * at order 4 X = lambda_m h0 and S1_m = c_m/lambda_m (docs/model.md §13).  The solve is re-run from Delta exactly as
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
    if (!Delta)
      SL_ERROR(SL_ERR_INVALID, "sl_field_set_state: the nonlinear wall shear needs Delta");
    if (f->order == 4) { /* the run's state: cell averages (its file has point values) */
      if (sl_stencil_to_averages(4, Delta, f->cx, n) < 0)
        SL_ERROR(SL_ERR_NOMEM, "out of memory for the field of %ld cells", n);
      Delta = f->cx;
    }
    f->dH[0] = f->dH[n] = 0.0;
    for (long j = 1; j < n; j++)
      f->dH[j] =
          f->order == 4 ? sl_stencil_face_value4(Delta, j, n) : 0.5 * (Delta[j - 1] + Delta[j]);
    int it = sl_elastic_shear_pressure(f->E, Delta, f->dH, NULL, f->pr, f->gps, f->tol, 200);
    if (it < 0)
      SL_ERROR(SL_ERR_SOLVER,
               "the implicit pressure of the nonlinear wall shear did not "
               "converge to inner_tol = %g in 200 iterations (docs/model.md §13)",
               f->tol);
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
    double lam = M_PI * (double)m / f->L, sf = f->order == 4 ? lam : f->sig[m];
    double X = f->h0 * (f->modal ? lam : sf);
    f->S[m] = sl_green_shear_screened(X, f->screen) * f->P[m] + c[m] / sf;
  }
  if (f->shear == SL_WALL_SHEAR_NONLINEAR && f->order == 4)
    for (long m = 0; m < n; m++) { /* the load of the averages -> point values, as the file's */
      double sn = sin(M_PI * (double)m / (2.0 * (double)n));
      double t = 1.0 + sn * sn / 6.0; /* sl_stencil_to_points' symbol (both parities) */
      f->P[m] *= t;
      f->S[m] *= t;
    }
  return SL_OK;
}

void sl_field_at_depth(sl_field *f, double z, double *ux, double *uz)
{
  for (long m = 0; m < f->n; m++) {
    sl_field_tf k = sl_field_transfer_nu(M_PI * (double)m / f->L, f->s0, f->nu, z);
    f->cz[m] = -(k.kzp * f->P[m] + k.kzs * f->S[m]) / f->mu;
    f->cx[m] = (k.kxp * f->P[m] + k.kxs * f->S[m]) / f->mu;
  }
  sl_elastic_cos_series(f->E, f->cz, uz);
  sl_elastic_sin_series(f->E, f->cx, ux);
}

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
    if (!(fabs(s - num[k].v) <= 1e-12 * fmax(fabs(s), fabs(num[k].v))))
      SL_ERROR(SL_ERR_USAGE,
               "%s/deck.ini and %s/summary.json disagree: %s = %.17g in "
               "deck.ini, parameters.%s = %.17g in summary.json (deck.ini edited after the "
               "run?): the field would not be this result's",
               res->dir, res->dir, num[k].deck, num[k].v, num[k].key, s);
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
    if (!(fabs(s - gr[k].v) <= 1e-12 * fmax(fabs(s), fabs(gr[k].v))))
      SL_ERROR(SL_ERR_USAGE,
               "%s/deck.ini and %s/summary.json disagree: %s = %.17g in "
               "deck.ini, grid.%s = %.17g in summary.json (deck.ini edited after the run?): "
               "the field would not be this result's",
               res->dir, res->dir, gr[k].deck, gr[k].v, gr[k].key, s);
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
  F->modal = modal;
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
