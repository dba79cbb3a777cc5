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

/* n cells on [xmin, xmax], h, delta and the thickness zero, in one block. */
static prof prof_make(long n, double xmin, double xmax)
{
  prof p = {n, (xmax - xmin) / (double)n, calloc(4 * (size_t)n, sizeof(double)), NULL, NULL, NULL};
  cr_assert(p.x);
  p.h = p.x + n;
  p.delta = p.h + n;
  p.thick = p.delta + n;
  for (long i = 0; i < n; i++) p.x[i] = xmin + ((double)i + 0.5) * p.dx;
  return p;
}

static void prof_free(prof *p) { free(p->x); }

static const double PI = 3.14159265358979323846;
static const double H1 = 1.385e-6, H2 = 2.215e-6;
/* the step's scene: centre 0, far fields H1 and H1 + H2 */
static const sl_frame SC = {1, 0.0, 1.385e-6, 2.215e-6, 2.215e-6}; /* H1, H2 */

/* The observables of p, its h the thickness too, in the frame SC at t = 0. */
static sl_obs obs_of(const prof *p)
{
  sl_obs o;
  cr_assert_eq(sl_observables(2, p->n, p->x, p->dx, p->h, p->delta, p->h, &SC, 0.0, &o), SL_OK);
  return o;
}

/* The initial condition on 64 cells: h1 left of 0, h1 + h2 right; one jump segment. */
static prof sharp_step(void)
{
  prof p = prof_make(64, -1.0e-4, 1.0e-4);
  for (long i = 0; i < p.n; i++) p.h[i] = p.x[i] < 0 ? H1 : H1 + H2;
  return p;
}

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
  cr_assert_eq(sl_observables(2, p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, 12.5, &o), SL_OK);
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
    cr_assert_eq(sl_observables(2, n, p.x, p.dx, p.h, p.delta, p.h, &SC, 1.0, &o), SL_OK);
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
  cr_assert_eq(sl_observables(2, p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, 3.0, &o), SL_OK);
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
  sl_obs o = obs_of(&p);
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
  sl_obs o = obs_of(&p);
  cr_expect(isnan(o.w));
  prof_free(&p);
}

Test(observables, sharp_step_width)
{
  prof p = sharp_step();
  sl_obs o = obs_of(&p);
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
  cr_assert_eq(sl_observables(2, p.n, p.x, p.dx, p.thick, p.delta, p.thick, &SC, 0.0, &o), SL_OK);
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
  cr_assert_eq(sl_observables(2, n, p.x, p.dx, p.h, p.delta, p.thick,
                              &(sl_frame){1, 0.0, 0.0, 1.0, 1.0}, 0.0, &o),
               SL_OK);
  cr_expect_eq(o.volume, 1.0 + (double)(n - 1) * ldexp(1.0, -60), "volume %.17g", o.volume);
  prof_free(&p);
}

Test(observables, invalid_arguments)
{
  double x[2] = {0, 1}, h[2] = {1, 1};
  sl_obs o;
  cr_expect_eq(sl_observables(2, 2, x, 1.0, h, h, h, &SC, 0, &o), SL_ERR_INVALID);
  cr_expect_eq(sl_observables(2, 5, NULL, 1.0, h, h, h, &SC, 0, &o), SL_ERR_INVALID);
  cr_expect_eq(sl_observables(2, 2, x, 1.0, h, h, h, NULL, 0, &o), SL_ERR_INVALID);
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
  sl_frame sc = {0, xs, H1 + H2, -H2, H2};
  sl_obs o;
  cr_assert_eq(sl_observables(2, n, p.x, p.dx, p.h, p.delta, p.h, &sc, 0.0, &o), SL_OK);
  /* 0.4 and 0.6 of the way down: u = 0.2 - (-0.2), w = 0.4 * wid */
  cr_expect(fabs(o.w - 0.4 * wid) < 1e-9, "w %.17g", o.w);
  cr_expect(fabs(o.x_dip - (xs + 2 * wid)) < 0.05, "x_dip %g", o.x_dip);
  cr_expect(fabs(o.x_bump - (xs - 2 * wid)) < 0.05, "x_bump %g", o.x_bump);
  sl_frame flat = {0, xs, H1, 0.0, H2};
  cr_assert_eq(sl_observables(2, n, p.x, p.dx, p.h, p.delta, p.h, &flat, 0.0, &o), SL_OK);
  cr_expect(isnan(o.w));
  cr_expect(o.h_bump >= H1 + H2 && o.h_dip <= H1, "bump %g dip %g", o.h_bump, o.h_dip);
  prof_free(&p);
}

/* The sharp step of t = 0 on a rigid substrate: the extreme cells have a
 * neighbour equal to them, so no parabola is drawn through the jump (it put
 * the bump h2/8 above the profile, the dip h2/8 below); the values are the
 * profile's own extremes.  And the thickness has no dip or bump. */
Test(observables, sharp_step_no_overshoot)
{
  prof p = sharp_step();
  sl_obs o = obs_of(&p);
  cr_expect_eq(o.h_bump, H1 + H2, "h_bump %.17g, profile max %.17g", o.h_bump, H1 + H2);
  cr_expect_eq(o.h_dip, H1, "h_dip %.17g, profile min %.17g", o.h_dip, H1);
  cr_expect(isnan(o.thickness_dip) && isnan(o.x_thin_dip), "thickness dip %g", o.thickness_dip);
  cr_expect(isnan(o.thickness_bump) && isnan(o.x_thick_bump));
  prof_free(&p);
}

/* A thickness with two dips on the thin side (the nearer one shallower than
 * the far one) and one bump on the thick side: the dip reported is the one
 * nearest the step, refined to its vertex (parabolic: exact); the surface h
 * (here without any dip: the thickness minus a bump of delta) keeps its own. */
Test(observables, thickness_extrema_nearest_the_step)
{
  prof p = prof_make(800, -8.0e-6, 8.0e-6);
  const double xn = -0.4137e-6, dn = 0.0341 * H2, xf = -3.91e-6, df = 0.08 * H2;
  const double xb = 0.3913e-6, db = 0.0219 * H2, s = 0.05e-6;
  for (long i = 0; i < p.n; i++) {
    double x = p.x[i], r = 0.5 * (1.0 + tanh(x / 0.02e-6));
    /* parabolic wells of half-width 2 s (5 cells), flat elsewhere */
    double q1 = (x - xn) / (2 * s), q2 = (x - xf) / (4 * s), q3 = (x - xb) / (2 * s);
    p.thick[i] = H1 + H2 * r - (fabs(q1) < 1 ? dn * (1 - q1 * q1) : 0.0) -
                 (fabs(q2) < 1 ? df * (1 - q2 * q2) : 0.0) +
                 (fabs(q3) < 1 ? db * (1 - q3 * q3) : 0.0);
    p.h[i] = H1 + H2 * r;
  }
  sl_obs o;
  cr_assert_eq(sl_observables(2, p.n, p.x, p.dx, p.h, p.delta, p.thick, &SC, 1.0, &o), SL_OK);
  /* the vertex of a sampled parabola is exact */
  cr_expect(fabs(o.x_thin_dip - xn) < 1e-6 * p.dx, "x_thin_dip %.9g, expected %.9g", o.x_thin_dip,
            xn);
  cr_expect(fabs(o.thickness_dip - (H1 - dn)) < 1e-12 * H1, "dip %.17g, expected %.17g",
            o.thickness_dip, H1 - dn);
  cr_expect(fabs(o.x_thick_bump - xb) < 1e-6 * p.dx, "x_thick_bump %.9g", o.x_thick_bump);
  cr_expect(fabs(o.thickness_bump - (H1 + H2 + db)) < 1e-12 * H1, "bump %.17g", o.thickness_bump);
  /* the surface (a plain tanh) has no interior extremum: its dip is the
   * thin side's lowest cell, not the thickness's */
  cr_expect(o.x_dip < -7e-6 || o.x_dip > -0.1e-6, "surface dip at %g", o.x_dip);
  prof_free(&p);
}

/* Round-off in the far field is not a dip: a thickness that only wiggles by
 * 1e-20 m below h1 has none; a wiggle of 1e-13 m (1e-6 h2) is one. */
Test(observables, thickness_dip_threshold)
{
  prof p = prof_make(256, -1.0e-5, 1.0e-5);
  for (int k = 0; k < 2; k++) {
    double a = k ? 1e-13 : 1e-20;
    for (long i = 0; i < p.n; i++) {
      double x = p.x[i];
      p.h[i] = p.thick[i] = (x < 0 ? H1 : H1 + H2) - (x < 0 ? a * (1 + sin(3.1e6 * x)) : 0.0);
    }
    sl_obs o;
    cr_assert_eq(sl_observables(2, p.n, p.x, p.dx, p.h, p.delta, p.thick, &SC, 1.0, &o), SL_OK);
    if (k)
      cr_expect(o.thickness_dip < H1, "a 1e-13 m dip not found");
    else
      cr_expect(isnan(o.thickness_dip), "round-off taken for a dip: %.17g", o.thickness_dip);
  }
  prof_free(&p);
}

/* The width's rate: on an erf step of width L(t) = L0 (t/t1)^0.3125 the
 * exponent of the discrete w (the interpolated crossings) is the one of
 * sl_observables_rate, exactly: against a centred difference in t of
 * sl_observables' own w (step 1e-4 relative: error ~1e-8). */
Test(observables, width_rate_is_the_derivative_of_the_discrete_width)
{
  const double L0 = 0.731e-6, t1 = 3.7, a = 0.3125, t = 11.3, e = 1e-4;
  prof p = prof_make(301, -4e-6, 4e-6);
  double *hd = malloc((size_t)p.n * sizeof *hd);
  cr_assert(hd);
  for (int order = 2; order <= 4; order += 2) {
    double w[2];
    for (int k = 0; k < 3; k++) {
      double tk = k == 0 ? t : t * (k == 1 ? 1 + e : 1 - e), L = L0 * pow(tk / t1, a);
      for (long i = 0; i < p.n; i++) {
        double z = p.x[i] / L;
        p.h[i] = H1 + H2 * 0.5 * (1.0 + erf(z));
        /* dh/dt = dh/dL dL/dt = -H2 z exp(-z^2)/sqrt(pi) (a / t) */
        hd[i] = -H2 * z * exp(-z * z) / sqrt(PI) * a / tk;
      }
      sl_obs o;
      cr_assert_eq(sl_observables(order, p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, tk, &o), SL_OK);
      if (k == 0) {
        sl_observables_rate(p.x, p.h, hd, &o);
        w[0] = o.w_exponent;
        /* 23 cells across L: the line's O(dx^2) is 0.02, the cubic's O(dx^4) 1e-4 */
        cr_expect(fabs(o.w_exponent - a) < (order == 4 ? 1e-4 : 0.02),
                  "order %d: exponent %g, continuum %g", order, o.w_exponent, a);
        sl_observables_rate(p.x, p.h, NULL, &o);
        cr_expect(isnan(o.w_exponent));
      } else {
        w[1] = k == 1 ? o.w : w[1];
        if (k == 2) {
          double fd = (log(w[1]) - log(o.w)) / (log(1 + e) - log(1 - e));
          cr_expect(fabs(fd - w[0]) < 1e-7, "order %d: rate %.12g vs difference %.12g", order, w[0],
                    fd);
        }
      }
    }
  }
  free(hd);
  prof_free(&p);
}

Test(observables, value_at_a_point)
{
  double x[4] = {-1.5, 0.25, 2.0, 7.75}, f[4] = {3.0, -1.0, 4.5, 2.0};
  cr_expect_float_eq(sl_observables_at(2, 4, x, f, 1.125), -1.0 + 5.5 * 0.5, 1e-15);
  cr_expect_eq(sl_observables_at(2, 4, x, f, -1.5), 3.0);
  cr_expect_eq(sl_observables_at(2, 4, x, f, 7.75), 2.0);
  cr_expect(isnan(sl_observables_at(2, 4, x, f, 7.76)));
  cr_expect(isnan(sl_observables_at(2, 4, x, f, NAN)));
}

/* ------------------------------------------------------------ order 4 */

/* A cubic in x is reproduced by the cubic through four centres, so its
 * crossings are exact at order 4 (and not at order 2). */
Test(observables, order4_crossing_of_a_cubic_is_exact)
{
  const double a = 2.385e-6,
               c = 0.3137; /* h = H1 + H2 (1/2 + 0.75 q - 0.25 q^3 + c q^2 (q - 1)... ) */
  prof p = prof_make(257, -a, a);
  /* h(q) = H1 + H2 (1/2 + 3 q/4 - q^3/4) + H2 c q^2 (1 - q)/8, q = x/a, increasing on [-1, 1] */
  for (long i = 0; i < p.n; i++) {
    double q = p.x[i] / a;
    p.h[i] = H1 + H2 * (0.5 + 0.75 * q - 0.25 * q * q * q) + H2 * c * q * q * (1 - q) / 8.0;
  }
  double xr[2];
  for (int k = 0; k < 2; k++) { /* the exact crossings by bisection on the formula */
    double level = k ? 0.4 : 0.6, lo = -1.0, hi = 1.0;
    for (int it = 0; it < 200; it++) {
      double m = 0.5 * (lo + hi),
             f = 0.5 + 0.75 * m - 0.25 * m * m * m + c * m * m * (1 - m) / 8.0 - level;
      if (f < 0)
        lo = m;
      else
        hi = m;
    }
    xr[k] = a * 0.5 * (lo + hi);
  }
  sl_obs o2, o4;
  cr_assert_eq(sl_observables(2, p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, 1.0, &o2), SL_OK);
  cr_assert_eq(sl_observables(4, p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, 1.0, &o4), SL_OK);
  double w = xr[0] - xr[1];
  cr_expect(fabs(o4.w - w) < 1e-12 * w, "order 4: w %.17g, exact %.17g", o4.w, w);
  cr_expect(fabs(o2.w - w) > 1e-8 * w, "order 2 exact on a cubic? %.17g", o2.w);
  cr_expect_eq(o4.order, 4);
  cr_expect_eq(o4.npts, 4);
  cr_expect_eq(o4.cells6[1], o4.seg6);
  cr_expect_eq(o4.cells6[0], o4.seg6 - 1);
  cr_expect_eq(o4.cells4[3], o4.seg4 + 2);
  prof_free(&p);
}

/* The erf step of erf_step_width at order 4: error O(dx^4), measured order
 * above 3.7 from 2000 to 4000 cells, and far below order 2's. */
Test(observables, order4_erf_step_width_converges_at_fourth_order)
{
  const double L = 2.9e-5, w_exact = 2.0 * L * erfinv(0.2);
  double err[2], err2 = 0.0;
  for (int r = 0; r < 2; r++) {
    long n = r == 0 ? 2000 : 4000;
    prof p = prof_make(n, -1.7e-3, 1.7e-3);
    for (long i = 0; i < n; i++) p.h[i] = H1 + H2 * 0.5 * (1.0 + erf(p.x[i] / L));
    sl_obs o;
    cr_assert_eq(sl_observables(4, n, p.x, p.dx, p.h, p.delta, p.h, &SC, 1.0, &o), SL_OK);
    err[r] = fabs(o.w - w_exact) / w_exact;
    if (r == 0) {
      sl_obs o2;
      cr_assert_eq(sl_observables(2, n, p.x, p.dx, p.h, p.delta, p.h, &SC, 1.0, &o2), SL_OK);
      err2 = fabs(o2.w - w_exact) / w_exact;
    }
    prof_free(&p);
  }
  double q = log(err[0] / err[1]) / log(2.0);
  cr_expect_gt(q, 3.7, "order %.3f (errors %.3g, %.3g)", q, err[0], err[1]);
  cr_expect_lt(err[0], 1e-2 * err2, "order 4 %.3g, order 2 %.3g", err[0], err2);
}

/* An asymmetric quartic dip and bump (u = x - x_e):
 * h = h_e + k u^2 + k3 u^3 + k4 u^4 has its extremum at u = 0 exactly; the
 * quartic through five centres reproduces it (order 4), the parabola
 * through three does not (order 2: off by ~ k3 dx^2/k). */
Test(observables, order4_quartic_dip_and_bump_are_exact)
{
  const double xd = -3.3137e-5, hd = 0.8712e-6, kd = 1.93e3, kd3 = 2.1e7, kd4 = 4.4e11;
  const double xb = 4.1071e-5, hb = 3.9188e-6, kb = 2.71e3, kb3 = -1.7e7, kb4 = 3.0e11;
  prof p = prof_make(400, -1.0e-4, 1.0e-4);
  for (long i = 0; i < p.n; i++) {
    double x = p.x[i], u = x < 0 ? x - xd : x - xb;
    p.h[i] = x < 0 ? hd + kd * u * u + kd3 * u * u * u + kd4 * u * u * u * u
                   : hb - kb * u * u + kb3 * u * u * u - kb4 * u * u * u * u;
  }
  sl_obs o, o2;
  cr_assert_eq(sl_observables(4, p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, 3.0, &o), SL_OK);
  cr_assert_eq(sl_observables(2, p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, 3.0, &o2), SL_OK);
  cr_expect(fabs(o.x_dip - xd) < 1e-8 * p.dx, "x_dip %.17g, exact %.17g", o.x_dip, xd);
  cr_expect(fabs(o.h_dip - hd) < 1e-13 * hd, "h_dip %.17g, exact %.17g", o.h_dip, hd);
  cr_expect(fabs(o.x_bump - xb) < 1e-8 * p.dx, "x_bump %.17g, exact %.17g", o.x_bump, xb);
  cr_expect(fabs(o.h_bump - hb) < 1e-13 * hb, "h_bump %.17g, exact %.17g", o.h_bump, hb);
  cr_expect(fabs(o2.x_dip - xd) > 1e-4 * p.dx, "order 2 exact on a quartic? %.17g", o2.x_dip);
  prof_free(&p);
}

/* The value at a point at order 4: exact on a cubic away from the ends
 * (the mirror of the ends is not a cubic's). */
Test(observables, order4_value_at_a_point)
{
  prof p = prof_make(40, -2.0, 2.0);
  for (long i = 0; i < p.n; i++) {
    double x = p.x[i];
    p.h[i] = 1.7 - 0.31 * x + 0.77 * x * x - 0.093 * x * x * x;
  }
  for (double xq = -1.63; xq < 1.7; xq += 0.2385) {
    double want = 1.7 - 0.31 * xq + 0.77 * xq * xq - 0.093 * xq * xq * xq;
    cr_expect(fabs(sl_observables_at(4, p.n, p.x, p.h, xq) - want) < 1e-13, "at %g", xq);
    if (fabs(xq - p.x[20]) > 1e-3) /* not on a centre */
      cr_expect(fabs(sl_observables_at(2, p.n, p.x, p.h, xq) - want) > 1e-6, "order 2 at %g", xq);
  }
  prof_free(&p);
}

Test(observables, order_other_than_2_or_4_is_refused)
{
  prof p = sharp_step();
  sl_obs o;
  cr_expect_eq(sl_observables(3, p.n, p.x, p.dx, p.h, p.delta, p.h, &SC, 0.0, &o), SL_ERR_INVALID);
  prof_free(&p);
}
