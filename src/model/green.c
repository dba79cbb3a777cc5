/*
 * green.c - overflow-safe Green's functions of the bonded incompressible layer.
 *
 * See sl_green.h for the formulas.  cosh q overflows for q > 710, which a
 * grid-scale wavenumber reaches on a thick layer, so for q >= 1 numerator and
 * denominator are multiplied by e = exp(-2q).  For q < 1e-2 the direct form of
 * k~ loses digits to the cancellation sinh q cosh q - q ~ 2q^3/3, so a series
 * is used there (error ~ q^6 ~ 1e-12 at the switch).
 */
#include "sl_green.h"
#include "sl_params.h"

#include <math.h>

double sl_green_k(double lambda, double s0)
{
  double l = fabs(lambda);
  double q = l * s0;
  if (q < 1e-2) {
    double q2 = q * q;
    return (l * l * s0 * s0 * s0 / 3.0) * (1.0 - 1.8 * q2 + (23.0 / 7.0) * q2 * q2);
  }
  if (q < 1.0) {
    double c = cosh(q), s = sinh(q);
    return (s * c - q) / (c * c + q * q) / (2.0 * l);
  }
  double e = exp(-2.0 * q);
  double num = 0.25 * (1.0 - e * e) - q * e;
  double den = 0.25 * (1.0 + e) * (1.0 + e) + q * q * e;
  return num / den / (2.0 * l);
}

double sl_green_iks(double lambda, double s0)
{
  double l = fabs(lambda);
  double q = l * s0;
  double r;
  if (q < 1.0) {
    double c = cosh(q);
    r = l * s0 * s0 / (2.0 * (c * c + q * q));
  } else {
    double e = exp(-2.0 * q);
    r = l * s0 * s0 * e / (2.0 * (0.25 * (1.0 + e) * (1.0 + e) + q * q * e));
  }
  return lambda < 0.0 ? -r : r;
}

double sl_green_t(double lambda, double s0)
{
  double l = fabs(lambda);
  double q = l * s0;
  if (q < 1e-4) /* no cancellation above; this only avoids 0/0 at lambda = 0 */
    return s0 * (1.0 - (5.0 / 3.0) * q * q);
  if (q < 1.0) {
    double num = sinh(2.0 * q) + 2.0 * q;
    double den = cosh(2.0 * q) + 2.0 * q * q + 1.0;
    return num / (2.0 * l * den);
  }
  double e = exp(-2.0 * q);
  double num = 0.5 * (1.0 - e * e) + 2.0 * q * e;
  double den = 0.5 * (1.0 + e * e) + (2.0 * q * q + 1.0) * e;
  return num / (2.0 * l * den);
}

double sl_green_shear_amplitude(double X) { return X / (1.0 + X * X * X * X); }

/* (sinh 2q - 2q)/q, without the cancellation of the direct form below q = 1/2
 * (the series' terms fall by (2q)^2/((2n+2)(2n+3)) <= 1/20). */
static double sinh2_minus_over(double q)
{
  if (q >= 0.5) return (sinh(2.0 * q) - 2.0 * q) / q;
  double x2 = 4.0 * q * q, term = 2.0 * x2 / 6.0, sum = 0.0; /* (2q)^3/(3! q) */
  for (int n = 1; n < 30 && term > 1e-18 * sum; n++) {
    sum += term;
    term *= x2 / ((2.0 * n + 2.0) * (2.0 * n + 3.0));
  }
  return sum;
}

/* The compressible layer's three responses (sl_green.h).  For q < 1 the forms
 * are divided through by q so that lambda = 0 is regular, and the numerator
 * of k~ is split as (kappa - 1) sinh 2q + (sinh 2q - 2q): both terms >= 0, so
 * nothing cancels however close nu is to 1/2.  For q >= 1 numerators and D
 * are multiplied by e = exp(-2q), as the incompressible forms are
 * (sinh 2q e = (1 - e^2)/2, cosh 2q e = (1 + e^2)/2, sinh^2 q e = (1 - e)^2/4).
 * i k_s~ changes sign at one q when nu < 1/2; near that zero its relative
 * error is that of the two terms (~eps times their size), as for any form. */
void sl_green_layer(double lambda, double s0, double nu, double *k, double *iks, double *t)
{
  double l = fabs(lambda), q = l * s0, kap = 3.0 - 4.0 * nu, r;
  if (q < 1.0) {
    double sh = sinh(q), shq = q > 0.0 ? sh / q : 1.0; /* sinh q / q */
    double sh2q = q > 0.0 ? sinh(2.0 * q) / q : 2.0;   /* sinh 2q / q */
    double den = 2.0 * kap * cosh(2.0 * q) + 1.0 + kap * kap + 4.0 * q * q;
    *k = s0 * (kap + 1.0) * ((kap - 1.0) * sh2q + sinh2_minus_over(q)) / (2.0 * den);
    *t = s0 * (kap + 1.0) * (kap * sh2q + 2.0) / (2.0 * den);
    r = s0 * (2.0 * q - kap * (kap - 1.0) * sh * shq) / den;
  } else {
    double e = exp(-2.0 * q);
    double den = kap * (1.0 + e * e) + (1.0 + kap * kap + 4.0 * q * q) * e;
    double a = 0.5 * kap * (1.0 - e * e), b = 2.0 * q * e;
    *k = (kap + 1.0) * (a - b) / (2.0 * l * den);
    *t = (kap + 1.0) * (a + b) / (2.0 * l * den);
    r = (2.0 * q * q * e - 0.25 * kap * (kap - 1.0) * (1.0 - e) * (1.0 - e)) / (l * den);
  }
  *iks = lambda < 0.0 ? -r : r;
}

double sl_green_k_nu(double lambda, double s0, double nu)
{
  if (nu == 0.5) return sl_green_k(lambda, s0);
  double k, iks, t;
  sl_green_layer(lambda, s0, nu, &k, &iks, &t);
  return k;
}

double sl_green_iks_nu(double lambda, double s0, double nu)
{
  if (nu == 0.5) return sl_green_iks(lambda, s0);
  double k, iks, t;
  sl_green_layer(lambda, s0, nu, &k, &iks, &t);
  return iks;
}

double sl_green_t_nu(double lambda, double s0, double nu)
{
  if (nu == 0.5) return sl_green_t(lambda, s0);
  double k, iks, t;
  sl_green_layer(lambda, s0, nu, &k, &iks, &t);
  return t;
}

double sl_green_shear_screened(double X, int form)
{
  if (form == SL_SHEAR_SCREEN_QUADRATIC) return X / (1.0 + X * X);
  if (form == SL_SHEAR_SCREEN_STOKES) { /* X / (cosh X + X^2/cosh X): 0 once cosh X overflows */
    double c = cosh(X);
    return X / (c + X * X / c);
  }
  return sl_green_shear_amplitude(X);
}
