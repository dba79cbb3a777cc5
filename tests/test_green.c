/* Green's functions: the independent values and limits of docs/model.md §4. */
#include <criterion/criterion.h>
#include <math.h>

#include "sl_green.h"

static const double s0 = 2.385e-6;

Test(green, paper_values)
{
  const double q[] = {0.5, 1.0, 2.0};
  const double k2l[] = {0.057574, 0.240582, 0.641450};
  const double ks2l[] = {0.164307, 0.295762, 0.220336};
  for (int i = 0; i < 3; i++) {
    double lam = q[i] / s0;
    cr_assert(fabs(2 * lam * sl_green_k(lam, s0) - k2l[i]) < 6e-7, "k~ at q = %g", q[i]);
    cr_assert(fabs(2 * lam * sl_green_iks(lam, s0) - ks2l[i]) < 6e-7, "i k_s~ at q = %g", q[i]);
    /* the closed form quoted with the values */
    double c = cosh(q[i]);
    cr_assert(fabs(2 * lam * sl_green_iks(lam, s0) - q[i] * q[i] / (c * c + q[i] * q[i])) < 1e-14);
  }
}

Test(green, parity)
{
  for (double q = 1e-5; q < 1e5; q *= 7.3) {
    double l = q / s0;
    cr_assert_eq(sl_green_k(-l, s0), sl_green_k(l, s0));
    cr_assert_eq(sl_green_iks(-l, s0), -sl_green_iks(l, s0));
    cr_assert_eq(sl_green_t(-l, s0), sl_green_t(l, s0));
    cr_assert(sl_green_k(l, s0) > 0 && sl_green_t(l, s0) > 0);
    /* i k_s~ ~ q e^{-2q} underflows to 0 for q > ~370, never below */
    cr_assert(q > 300 ? sl_green_iks(l, s0) >= 0 : sl_green_iks(l, s0) > 0);
  }
  cr_assert_eq(sl_green_iks(0.0, s0), 0.0);
  cr_assert_eq(sl_green_k(0.0, s0), 0.0);
  cr_assert_eq(sl_green_t(0.0, s0), s0);
}

Test(green, half_space_limit_without_overflow)
{
  const double qs[] = {30.0, 710.5, 1e4, 1e6};
  for (int i = 0; i < 4; i++) {
    double l = qs[i] / s0;
    double k = sl_green_k(l, s0), t = sl_green_t(l, s0), iks = sl_green_iks(l, s0);
    cr_assert(isfinite(k) && isfinite(t) && isfinite(iks));
    cr_assert(fabs(2 * l * k - 1.0) < 1e-12, "q = %g: 2 lambda k = %.17g", qs[i], 2 * l * k);
    cr_assert(fabs(2 * l * t - 1.0) < 1e-12);
    cr_assert(iks >= 0 && 2 * l * iks < 1e-12);
  }
}

Test(green, thin_layer_limit)
{
  for (double q = 1e-6; q <= 1e-3; q *= 10) {
    double l = q / s0;
    double kt = l * l * s0 * s0 * s0 / 3.0;
    cr_assert(fabs(sl_green_k(l, s0) / kt - 1.0) < 2.0 * q * q, "q = %g", q);
    cr_assert(fabs(sl_green_iks(l, s0) / (l * s0 * s0 / 2.0) - 1.0) < 3.0 * q * q);
    cr_assert(fabs(sl_green_t(l, s0) / s0 - 1.0) < 2.0 * q * q);
  }
}

/* The series branch against the direct form in long double, where the
 * cancellation still leaves ~1e-14. */
Test(green, series_against_extended_precision)
{
  for (double q = 1.5e-3; q < 1e-2; q *= 1.37) {
    double l = q / s0;
    long double Q = q, c = coshl(Q), s = sinhl(Q);
    long double ref = (s * c - Q) / (c * c + Q * Q) / (2.0L * (long double)l);
    cr_assert(fabsl(sl_green_k(l, s0) / ref - 1.0L) < 1e-11L, "q = %g", q);
  }
}

Test(green, continuous_across_branches)
{
  const double qs[] = {1e-2, 1.0};
  for (int i = 0; i < 2; i++) {
    double lo = qs[i] * (1 - 1e-12) / s0, hi = qs[i] * (1 + 1e-12) / s0;
    cr_assert(fabs(sl_green_k(lo, s0) / sl_green_k(hi, s0) - 1.0) < 1e-10);
    cr_assert(fabs(sl_green_iks(lo, s0) / sl_green_iks(hi, s0) - 1.0) < 1e-10);
    cr_assert(fabs(sl_green_t(lo, s0) / sl_green_t(hi, s0) - 1.0) < 1e-10);
  }
}
