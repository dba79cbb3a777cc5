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

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sl_elastic.h"
#include "sl_error.h"
#include "sl_green.h"
#include "sl_stencil.h"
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

void sl_field_set_modal(sl_field *f, int modal) { f->modal = modal; }
