/*
 * test_observables.c - sl_observables on profiles whose answers are known:
 * a linear ramp (width exact), an erf step (width from erfinv, second-order
 * interpolation error), parabolic dip and bump (vertex exact), a periodic
 * thickness (volume exact) and a sum that only compensated summation gets.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>

#include "sl_error.h"
#include "sl_observables.h"

typedef struct {
  long n;
  double dx, *x, *h, *delta, *thick;
} prof;

static prof prof_make(long n, double xmin, double xmax)
{
  prof p = {n, (xmax - xmin) / (double)n, NULL, NULL, NULL, NULL};
  p.x = malloc((size_t)n * sizeof *p.x);
  p.h = calloc((size_t)n, sizeof *p.h);
  p.delta = calloc((size_t)n, sizeof *p.delta);
  p.thick = calloc((size_t)n, sizeof *p.thick);
  cr_assert(p.x && p.h && p.delta && p.thick);
  for (long i = 0; i < n; i++) p.x[i] = xmin + ((double)i + 0.5) * p.dx;
  return p;
}

static void prof_free(prof *p)
{
  free(p->x);
  free(p->h);
  free(p->delta);
  free(p->thick);
}

static const double PI = 3.14159265358979323846;
static const double H1 = 1.385e-6, H2 = 2.215e-6;
/* the step's scene: centre 0, far fields H1 and H1 + H2 */
static const sl_scene SC = {1, 0.0, 1.385e-6, 2.215e-6, 2.215e-6}; /* H1, H2 */

Test(observables, linear_ramp_width_is_exact)
{
  const double a = 3.7e-5; /* ramp from -a to a: w = 0.2 * 2a */
  prof p = prof_make(801, -2.385e-4, 2.385e-4);
  for (long i = 0; i < p.n; i++) {
    double s = 0.5 + p.x[i] / (2.0 * a);
    s = s < 0.0 ? 0.0 : s > 1.0 ? 1.0 : s;
    p.h[i] = H1 + H2 * s;
  }
  sl_obs o;
  cr_assert_eq(sl_observables(p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, 12.5, &o), SL_OK);
  cr_expect_float_eq(o.w, 0.4 * a, 1e-12 * a, "w = %.17g, expected %.17g", o.w, 0.4 * a);
  cr_expect_eq(o.t, 12.5);
  prof_free(&p);
}

/* erf(z) = y by Newton. */
static double erfinv(double y)
{
  double z = 0.0;
  for (int k = 0; k < 50; k++) z -= (erf(z) - y) / (2.0 / sqrt(PI) * exp(-z * z));
  return z;
}

Test(observables, erf_step_width)
{
  const double L = 2.9e-5, w_exact = 2.0 * L * erfinv(0.2);
  double err[2];
  for (int r = 0; r < 2; r++) {
    long n = r == 0 ? 2000 : 4000;
    prof p = prof_make(n, -1.7e-3, 1.7e-3);
    for (long i = 0; i < n; i++) p.h[i] = H1 + H2 * 0.5 * (1.0 + erf(p.x[i] / L));
    sl_obs o;
    cr_assert_eq(sl_observables(n, p.x, p.dx, p.h, p.delta, p.h, &SC, 1.0, &o), SL_OK);
    err[r] = fabs(o.w - w_exact) / w_exact;
    /* Linear interpolation error <= max|h''| dx^2 / (8 h'), here ~ (dx/L)^2 / 4. */
    cr_expect_lt(err[r], 0.3 * (p.dx / L) * (p.dx / L), "rel. error %g at n = %ld", err[r], n);
    prof_free(&p);
  }
}

Test(observables, parabolic_dip_and_bump_are_exact)
{
  const double xd = -3.3137e-5, hd = 0.8712e-6, kd = 1.93e3;
  const double xb = 4.1071e-5, hb = 3.9188e-6, kb = 2.71e3;
  prof p = prof_make(400, -1.0e-4, 1.0e-4);
  for (long i = 0; i < p.n; i++) {
    double x = p.x[i];
    p.h[i] = x < 0 ? hd + kd * (x - xd) * (x - xd) : hb - kb * (x - xb) * (x - xb);
    p.delta[i] = 1e-8 * sin(1e5 * x) - (i == 123 ? 4.4e-8 : 0.0);
  }
  sl_obs o;
  cr_assert_eq(sl_observables(p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, 3.0, &o), SL_OK);
  cr_expect_float_eq(o.x_dip, xd, 1e-9 * p.dx, "x_dip %.17g", o.x_dip);
  cr_expect_float_eq(o.h_dip, hd, 1e-13 * hd, "h_dip %.17g", o.h_dip);
  cr_expect_float_eq(o.x_bump, xb, 1e-9 * p.dx, "x_bump %.17g", o.x_bump);
  cr_expect_float_eq(o.h_bump, hb, 1e-13 * hb, "h_bump %.17g", o.h_bump);
  cr_expect_eq(o.delta_max, fabs(p.delta[123]));
  prof_free(&p);
}

Test(observables, extreme_at_domain_end_keeps_cell_value)
{
  prof p = prof_make(50, -1.0e-4, 1.0e-4);
  for (long i = 0; i < p.n; i++) p.h[i] = H1 + 1e-3 * (p.x[i] + 1e-4); /* increasing */
  sl_obs o;
  cr_assert_eq(sl_observables(p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, 0.0, &o), SL_OK);
  cr_expect_eq(o.x_dip, p.x[0]);
  cr_expect_eq(o.h_dip, p.h[0]);
  cr_expect_eq(o.x_bump, p.x[p.n - 1]);
  cr_expect_eq(o.h_bump, p.h[p.n - 1]);
  prof_free(&p);
}

Test(observables, missing_crossing_gives_nan_width)
{
  prof p = prof_make(64, -1.0e-4, 1.0e-4);
  for (long i = 0; i < p.n; i++) p.h[i] = H1 + 0.5 * H2 + 1e-9 * sin(3e4 * p.x[i]);
  sl_obs o;
  cr_assert_eq(sl_observables(p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, 0.0, &o), SL_OK);
  cr_expect(isnan(o.w));
  prof_free(&p);
}

Test(observables, sharp_step_width)
{
  /* The initial condition: h1 left of 0, h1 + h2 right; one jump segment. */
  prof p = prof_make(64, -1.0e-4, 1.0e-4);
  for (long i = 0; i < p.n; i++) p.h[i] = p.x[i] < 0 ? H1 : H1 + H2;
  sl_obs o;
  cr_assert_eq(sl_observables(p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, 0.0, &o), SL_OK);
  cr_expect_float_eq(o.w, 0.2 * p.dx, 1e-12 * p.dx);
  prof_free(&p);
}

Test(observables, volume_of_periodic_profile)
{
  const double h0 = 2.4925e-6, xmin = -3.1e-4, xmax = 4.7e-4;
  prof p = prof_make(1000, xmin, xmax);
  for (long i = 0; i < p.n; i++)
    p.thick[i] = h0 + 0.7e-6 * sin(2.0 * PI * 3.0 * (p.x[i] - xmin) / (xmax - xmin));
  sl_obs o;
  cr_assert_eq(sl_observables(p.n, p.x, p.dx, p.thick, p.delta, p.thick, &SC, 0.0, &o),
               SL_OK);
  double v = h0 * (xmax - xmin);
  cr_expect_float_eq(o.volume, v, 4e-15 * v, "volume %.17g vs %.17g", o.volume, v);
  prof_free(&p);
}

Test(observables, volume_is_compensated)
{
  /* 1 + (n-1) * 2^-60: a plain running sum never leaves 1. */
  long n = 4096;
  prof p = prof_make(n, 0.0, (double)n);
  for (long i = 0; i < n; i++) p.thick[i] = i == 0 ? 1.0 : ldexp(1.0, -60);
  for (long i = 0; i < n; i++) p.h[i] = 1.0;
  sl_obs o;
  cr_assert_eq(sl_observables(n, p.x, p.dx, p.h, p.delta, p.thick, &(sl_scene){1, 0.0, 0.0, 1.0, 1.0}, 0.0, &o), SL_OK);
  cr_expect_eq(o.volume, 1.0 + (double)(n - 1) * ldexp(1.0, -60), "volume %.17g", o.volume);
  prof_free(&p);
}

Test(observables, invalid_arguments)
{
  double x[2] = {0, 1}, h[2] = {1, 1};
  sl_obs o;
  cr_expect_eq(sl_observables(2, x, 1.0, h, h, h, &SC, 0, &o), SL_ERR_INVALID);
  cr_expect_eq(sl_observables(5, NULL, 1.0, h, h, h, &SC, 0, &o), SL_ERR_INVALID);
  cr_expect_eq(sl_observables(2, x, 1.0, h, h, h, NULL, 0, &o), SL_ERR_INVALID);
}

/* The scene moves the centre and the sides: the erf-like ramp of
 * linear_ramp_width_is_exact, shifted by 3.1 and mirrored (thick side on the
 * left), has the same width, its dip and bump on the mirrored sides; with no
 * rise (dh = 0) the width is undefined and dip/bump are the global extremes. */
Test(observables, scene_centre_and_sides)
{
  long n = 401;
  prof p = prof_make(n, -10.0, 10.0);
  double xs = 3.1, wid = 2.0;
  for (long i = 0; i < n; i++) {
    double u = (p.x[i] - xs) / wid;
    /* thick on the left: H1 + H2 for u < -1, a ramp, H1 for u > 1, a dip at
     * u = 2 on the thin (right) side and a bump at u = -2 on the thick side */
    double r = u < -1 ? 1.0 : u > 1 ? 0.0 : 0.5 * (1.0 - u);
    p.h[i] = H1 + H2 * r - 0.01 * H2 * exp(-10 * (u - 2) * (u - 2)) +
             0.02 * H2 * exp(-10 * (u + 2) * (u + 2));
    p.delta[i] = 0.0;
  }
  sl_scene sc = {0, xs, H1 + H2, -H2, H2};
  sl_obs o;
  cr_assert_eq(sl_observables(n, p.x, p.dx, p.h, p.delta, p.h, &sc, 0.0, &o), SL_OK);
  /* 0.4 and 0.6 of the way down: u = 0.2 - (-0.2), w = 0.4 * wid */
  cr_expect(fabs(o.w - 0.4 * wid) < 1e-9, "w %.17g", o.w);
  cr_expect(fabs(o.x_dip - (xs + 2 * wid)) < 0.05, "x_dip %g", o.x_dip);
  cr_expect(fabs(o.x_bump - (xs - 2 * wid)) < 0.05, "x_bump %g", o.x_bump);
  sl_scene flat = {0, xs, H1, 0.0, H2};
  cr_assert_eq(sl_observables(n, p.x, p.dx, p.h, p.delta, p.h, &flat, 0.0, &o), SL_OK);
  cr_expect(isnan(o.w));
  cr_expect(o.h_bump >= H1 + H2 && o.h_dip <= H1, "bump %g dip %g", o.h_bump, o.h_dip);
  prof_free(&p);
}
