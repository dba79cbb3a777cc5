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

double sl_green_shear_screened(double X, int form)
{
  if (form == SL_SHEAR_SCREEN_QUADRATIC) return X / (1.0 + X * X);
  if (form == SL_SHEAR_SCREEN_STOKES) { /* X / (cosh X + X^2/cosh X): 0 once cosh X overflows */
    double c = cosh(X);
    return X / (c + X * X / c);
  }
  return sl_green_shear_amplitude(X);
}
