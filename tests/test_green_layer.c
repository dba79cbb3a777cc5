/*
 * The compressible layer's surface responses (docs/model.md §4, "A compressible
 * layer"; sl_green_layer, sl_green_*_nu): the incompressible limit, the
 * half-space and thin-layer (Winkler) limits, and an independent solution of
 * the Navier equations mode by mode, written here.
 *
 * The independent solution.  For one mode, ux = U(t) sin(lambda x),
 * uz = W(t) cos(lambda x) (up), sigma_xz = mu X(t) sin(lambda x),
 * sigma_zz = mu Z(t) cos(lambda x), with t = lambda zeta the height above the
 * wafer in units of 1/lambda.  Hooke's law in plane strain and the two
 * equilibrium equations give the first-order system (ν = nu)
 *   U' = X + W
 *   W' = ((1 - 2 nu) Z - 2 nu U)/(2 (1 - nu))       (regular at nu = 1/2: W' = -U)
 *   X' = (2 U + nu Z)/(1 - nu)
 *   Z' = -X
 * (from sigma_xz = mu (U' - W), sigma_zz = lambda_L (U + W') + 2 mu W' and
 * d_x sigma_xx + d_z sigma_xz = 0, d_x sigma_xz + d_z sigma_zz = 0), which is
 * integrated from the wafer (U = W = 0) with GSL's rk8pd from the two starts
 * (X, Z) = (1, 0) and (0, 1); the surface loads (X, Z) = (S, -P) fix the
 * combination, and the surface (U, W) = (lambda (i k_s~ P + T~ S),
 * -lambda (k~ P + i k_s~ S)) in the normalisation of sl_green.h.
 */
#include <criterion/criterion.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>

#include "sl_field.h"
#include "sl_green.h"

static const double s0 = 2.385e-6;
static const double nus[] = {0.0, 0.3, 0.45, 0.49, 0.5};

static int navier(double t, const double y[], double f[], void *par)
{
  (void)t;
  double nu = *(const double *)par;
  f[0] = y[2] + y[1];
  f[1] = ((1.0 - 2.0 * nu) * y[3] - 2.0 * nu * y[0]) / (2.0 * (1.0 - nu));
  f[2] = (2.0 * y[0] + nu * y[3]) / (1.0 - nu);
  f[3] = -y[2];
  return GSL_SUCCESS;
}

/* lambda k~, lambda i k_s~ (from the pressure and, by reciprocity, from the
 * shear: both returned) and lambda T~ at q for nu, by shooting. */
static void shoot(double q, double nu, double *lk, double *liks_p, double *liks_s, double *lt)
{
  double ya[4] = {0, 0, 1, 0}, yb[4] = {0, 0, 0, 1};
  double *ys[2] = {ya, yb};
  for (int j = 0; j < 2; j++) {
    gsl_odeiv2_system sys = {navier, NULL, 4, &nu};
    gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_standard_new(&sys, gsl_odeiv2_step_rk8pd,
                                                                q * 1e-3, 0.0, 1e-14, 1.0, 1.0);
    double t = 0.0;
    cr_assert_eq(gsl_odeiv2_driver_apply(d, &t, q, ys[j]), GSL_SUCCESS, "q = %g", q);
    gsl_odeiv2_driver_free(d);
  }
  /* c = M^-1 (X, Z) for the two loads, M = [[Xa, Xb], [Za, Zb]] */
  double det = ya[2] * yb[3] - yb[2] * ya[3];
  double cp[2] = {(-yb[2] * -1.0) / det, (ya[2] * -1.0) / det}; /* (S, -P) = (0, -1) */
  double cs[2] = {yb[3] / det, -ya[3] / det};                   /* (S, -P) = (1, 0) */
  double Up = ya[0] * cp[0] + yb[0] * cp[1], Wp = ya[1] * cp[0] + yb[1] * cp[1];
  double Us = ya[0] * cs[0] + yb[0] * cs[1], Ws = ya[1] * cs[0] + yb[1] * cs[1];
  *lk = -Wp;
  *liks_p = Up;
  *liks_s = -Ws;
  *lt = Us;
}

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

Test(green_layer, against_the_navier_equations_solved_by_shooting)
{
  double worst[3] = {0, 0, 0};
  for (int n = 0; n < 5; n++) {
    double nu = nus[n];
    for (double q = 1e-3; q <= 30.0 * (1 + 1e-9); q *= pow(10.0, 0.125)) {
      double l = q / s0, lk, lp, ls, lt;
      shoot(q, nu, &lk, &lp, &ls, &lt);
      double k = sl_green_k_nu(l, s0, nu), iks = sl_green_iks_nu(l, s0, nu);
      double t = sl_green_t_nu(l, s0, nu);
      /* i k_s~ crosses zero for nu < 1/2 (sl_green.h), where no evaluation is
       * accurate relative to itself: it is measured against its bound
       * sqrt(k~ T~) (the compliance is positive definite) */
      double scale = sqrt(lk * lt);
      double e[3] = {rel(l * k, lk), fabs(l * iks - lp) / fmax(fabs(lp), scale), rel(l * t, lt)};
      for (int j = 0; j < 3; j++) worst[j] = fmax(worst[j], e[j]);
      cr_expect(e[0] <= 1e-10 && e[1] <= 1e-10 && e[2] <= 1e-10,
                "nu = %g, q = %g: k %.2e, iks %.2e, T %.2e", nu, q, e[0], e[1], e[2]);
      cr_expect(fabs(lp - ls) <= 1e-10 * scale, "reciprocity, nu = %g, q = %g", nu, q);
      cr_expect(lk * lt > lp * lp, "positive definite, nu = %g, q = %g", nu, q);
    }
  }
  cr_log_info("closed form vs shooting, q in [1e-3, 30], nu in {0, .3, .45, .49, .5}: "
              "k %.2e, iks %.2e, T %.2e (relative)",
              worst[0], worst[1], worst[2]);
}

/* The general forms at nu = 1/2 are the paper's kernels; the *_nu functions
 * at nu = 0.5 are them to the bit. */
Test(green_layer, incompressible_limit)
{
  double worst = 0;
  for (double q = 1e-6; q < 1e5; q *= 1.173) {
    double l = q / s0, k, iks, t;
    sl_green_layer(l, s0, 0.5, &k, &iks, &t);
    double e = fmax(rel(k, sl_green_k(l, s0)),
                    fmax(rel(iks, sl_green_iks(l, s0)), rel(t, sl_green_t(l, s0))));
    if (e > 1e-12 && q >= 1e-3 && q < 1e-2) {
      /* sl_green_k's own series (q < 1e-2) is truncated at q^4 (error ~q^6,
       * green.c): there the general form must be the closer to the direct
       * form in extended precision (docs/model.md §4) */
      long double Q = q, c = coshl(Q), s = sinhl(Q);
      long double ref = (s * c - Q) / (c * c + Q * Q) / (2.0L * (long double)l);
      cr_expect(fabsl(k / ref - 1.0L) < 1e-14L, "q = %g: %.3Lg", q, fabsl(k / ref - 1.0L));
      e = fmax(rel(iks, sl_green_iks(l, s0)), rel(t, sl_green_t(l, s0)));
    }
    if (q < 300) worst = fmax(worst, e); /* beyond, i k_s~ underflows */
    cr_expect(q > 300 || e <= 1e-12, "q = %g: %.3g", q, e);
    cr_assert_eq(sl_green_k_nu(l, s0, 0.5), sl_green_k(l, s0));
    cr_assert_eq(sl_green_iks_nu(-l, s0, 0.5), sl_green_iks(-l, s0));
    cr_assert_eq(sl_green_t_nu(l, s0, 0.5), sl_green_t(l, s0));
  }
  cr_log_info("general form at nu = 1/2 vs the incompressible kernels: %.2e relative", worst);
  /* and continuously: nu = 1/2 - eps moves k~ by O(eps) */
  double l = 0.7 / s0, k1 = sl_green_k(l, s0);
  double d1 = sl_green_k_nu(l, s0, 0.5 - 1e-6) - k1, d2 = sl_green_k_nu(l, s0, 0.5 - 2e-6) - k1;
  cr_expect(d1 > 0 && fabs(d2 / d1 - 2.0) < 1e-4, "linear in 1/2 - nu: %g", d2 / d1);
}

/* Half-space (q -> inf): lambda k~ -> 1 - nu, lambda T~ -> 1 - nu,
 * lambda i k_s~ -> -(1 - 2 nu)/2 (the surface moves toward a compressible
 * half-space's load: Boussinesq, Flamant), without overflow. */
Test(green_layer, half_space_limit)
{
  const double qs[] = {30.0, 710.5, 1e4, 1e6};
  for (int n = 0; n < 5; n++)
    for (int i = 0; i < 4; i++) {
      double nu = nus[n], l = qs[i] / s0;
      double k = sl_green_k_nu(l, s0, nu), iks = sl_green_iks_nu(l, s0, nu);
      double t = sl_green_t_nu(l, s0, nu);
      cr_assert(isfinite(k) && isfinite(iks) && isfinite(t));
      cr_expect(fabs(l * k - (1 - nu)) < 1e-12, "nu = %g q = %g: %.17g", nu, qs[i], l * k);
      cr_expect(fabs(l * t - (1 - nu)) < 1e-12, "nu = %g q = %g", nu, qs[i]);
      cr_expect(fabs(l * iks + (1 - 2 * nu) / 2) < 1e-12, "nu = %g q = %g", nu, qs[i]);
    }
}

/* Thin layer (q -> 0), nu < 1/2: k~ -> s0 (1 - 2 nu)/(2 (1 - nu)), the
 * uniaxial compliance s0/(lambda_L + 2 mu) times mu (a Winkler foundation);
 * i k_s~ -> lambda s0^2 (4 nu - 1)/(4 (1 - nu)) and T~ -> s0; all to O(q^2). */
Test(green_layer, thin_layer_winkler_limit)
{
  for (int n = 0; n < 4; n++)
    for (double q = 1e-6; q <= 1e-3; q *= 10) {
      double nu = nus[n], l = q / s0;
      double kw = s0 * (1 - 2 * nu) / (2 * (1 - nu));
      double iw = l * s0 * s0 * (4 * nu - 1) / (4 * (1 - nu));
      cr_expect(rel(sl_green_k_nu(l, s0, nu), kw) < 20 * q * q, "nu = %g q = %g", nu, q);
      cr_expect(fabs(sl_green_iks_nu(l, s0, nu) - iw) < 20 * q * q * l * s0 * s0, "nu = %g", nu);
      cr_expect(rel(sl_green_t_nu(l, s0, nu), s0) < 20 * q * q, "nu = %g q = %g", nu, q);
    }
}

Test(green_layer, parity_and_continuity)
{
  for (int n = 0; n < 4; n++) {
    double nu = nus[n];
    for (double q = 1e-5; q < 1e5; q *= 7.3) {
      double l = q / s0;
      cr_assert_eq(sl_green_k_nu(-l, s0, nu), sl_green_k_nu(l, s0, nu));
      cr_assert_eq(sl_green_iks_nu(-l, s0, nu), -sl_green_iks_nu(l, s0, nu));
      cr_assert_eq(sl_green_t_nu(-l, s0, nu), sl_green_t_nu(l, s0, nu));
      cr_assert(sl_green_k_nu(l, s0, nu) > 0 && sl_green_t_nu(l, s0, nu) > 0);
    }
    double lo = (1 - 1e-12) / s0, hi = (1 + 1e-12) / s0;
    cr_expect(rel(sl_green_k_nu(lo, s0, nu), sl_green_k_nu(hi, s0, nu)) < 1e-10);
    /* i k_s~ against sqrt(k~ T~): for nu = 0.3 it crosses zero near q = 1 */
    double sc = sqrt(sl_green_k_nu(hi, s0, nu) * sl_green_t_nu(hi, s0, nu));
    cr_expect(fabs(sl_green_iks_nu(lo, s0, nu) - sl_green_iks_nu(hi, s0, nu)) < 1e-10 * sc);
    cr_expect(rel(sl_green_t_nu(lo, s0, nu), sl_green_t_nu(hi, s0, nu)) < 1e-10);
    lo = 0.5 * (1 - 1e-12) / s0, hi = 0.5 * (1 + 1e-12) / s0; /* the series' switch */
    cr_expect(rel(sl_green_k_nu(lo, s0, nu), sl_green_k_nu(hi, s0, nu)) < 1e-10);
    cr_expect(sl_green_k_nu(0.0, s0, nu) == s0 * (1 - 2 * nu) / (2 * (1 - nu)) ||
                  rel(sl_green_k_nu(0.0, s0, nu), s0 * (1 - 2 * nu) / (2 * (1 - nu))) < 1e-15,
              "lambda = 0 is regular");
    cr_expect_eq(sl_green_iks_nu(0.0, s0, nu), 0.0);
  }
}

/* The field inside the compressible layer (sl_field_transfer_nu,
 * docs/model.md §4) against the same shooting, continued from the wafer to
 * the height t = lambda (s0 - z) with the combination the surface loads fix:
 * every depth, q from 1e-3 to 30, nu in {0, 0.3, 0.45, 0.49}; measured against
 * the mode's surface scale sqrt(k~ T~).  At the surface sl_green_layer's
 * values, at the wafer 0; lambda = 0 the Winkler column. */
static void shoot_field(double q, double nu, double tz, double out[4])
{
  double ya[4] = {0, 0, 1, 0}, yb[4] = {0, 0, 0, 1}, za[4] = {0, 0, 1, 0}, zb[4] = {0, 0, 0, 1};
  double *ys[4] = {ya, yb, za, zb};
  double ends[4] = {q, q, tz, tz};
  for (int j = 0; j < 4; j++) {
    if (ends[j] <= 0) continue;
    gsl_odeiv2_system sys = {navier, NULL, 4, &nu};
    gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_standard_new(
        &sys, gsl_odeiv2_step_rk8pd, ends[j] * 1e-3, 0.0, 1e-14, 1.0, 1.0);
    double t = 0.0;
    cr_assert_eq(gsl_odeiv2_driver_apply(d, &t, ends[j], ys[j]), GSL_SUCCESS);
    gsl_odeiv2_driver_free(d);
  }
  double det = ya[2] * yb[3] - yb[2] * ya[3];
  double cp[2] = {yb[2] / det, -ya[2] / det}, cs[2] = {yb[3] / det, -ya[3] / det};
  out[0] = -(za[1] * cp[0] + zb[1] * cp[1]); /* lambda kzp */
  out[1] = za[0] * cp[0] + zb[0] * cp[1];    /* lambda kxp */
  out[2] = -(za[1] * cs[0] + zb[1] * cs[1]); /* lambda kzs */
  out[3] = za[0] * cs[0] + zb[0] * cs[1];    /* lambda kxs */
}

Test(green_layer, field_inside_against_shooting)
{
  double worst = 0;
  for (int n = 0; n < 4; n++) {
    double nu = nus[n];
    for (double q = 1e-3; q <= 30.0 * (1 + 1e-9); q *= pow(10.0, 0.25)) {
      double l = q / s0, k, iks, t;
      sl_green_layer(l, s0, nu, &k, &iks, &t);
      double scale = l * sqrt(k * t);
      for (int j = 0; j <= 8; j++) {
        double z = s0 * j / 8.0, ref[4];
        shoot_field(q, nu, q * (1.0 - j / 8.0), ref);
        sl_field_tf f = sl_field_transfer_nu(l, s0, nu, z);
        double got[4] = {l * f.kzp, l * f.kxp, l * f.kzs, l * f.kxs};
        for (int c = 0; c < 4; c++) {
          double e = fabs(got[c] - ref[c]) / scale;
          worst = fmax(worst, e);
          cr_expect(e <= 1e-10, "nu %g q %g z/s0 %g component %d: %.3g", nu, q, z / s0, c, e);
        }
        if (j == 0) {
          cr_expect(fabs(f.kzp - k) <= 1e-13 * k && fabs(f.kxs - t) <= 1e-13 * t);
          cr_expect(fabs(f.kxp - iks) <= 1e-13 * scale / l &&
                    fabs(f.kzs - iks) <= 1e-13 * scale / l);
        }
        if (j == 8) cr_expect(f.kzp == 0 && f.kxp == 0 && f.kzs == 0 && f.kxs == 0);
      }
    }
    /* thick layers: finite, and the surface still sl_green_layer's */
    const double qb[] = {300.0, 710.5, 1e4, 1e6};
    for (int i = 0; i < 4; i++) {
      double l = qb[i] / s0, k, iks, t;
      sl_green_layer(l, s0, nu, &k, &iks, &t);
      sl_field_tf a = sl_field_transfer_nu(l, s0, nu, 0.0),
                  b = sl_field_transfer_nu(l, s0, nu, 1e-3 * s0);
      cr_expect(isfinite(a.kzp + a.kxp + a.kzs + a.kxs + b.kzp + b.kxp + b.kzs + b.kxs), "q %g",
                qb[i]);
      cr_expect(fabs(a.kzp / k - 1) < 1e-15 * qb[i] * qb[i] + 1e-14, "q %g: %g", qb[i],
                a.kzp / k - 1);
    }
    sl_field_tf w = sl_field_transfer_nu(0.0, s0, nu, 0.25 * s0);
    cr_expect(fabs(w.kzp - 0.75 * s0 * (1 - 2 * nu) / (2 * (1 - nu))) <= 1e-15 * s0);
  }
  cr_log_info("field inside the compressible layer vs shooting: %.2e of sqrt(k T)", worst);
}
