/*
 * observables.c - width, dip, bump, largest displacement and volume of one
 * profile (docs/model.md §7; see sl_observables.h).
 *
 * Levels and sides come from the scene of the start (sl_initial.h): centre
 * x_c, left far field h_left, rise dh (x_step, h1, h2 for a step).
 *
 * Width: w = x(h_left + 0.6 dh) - x(h_left + 0.4 dh), positive for a rise
 * either way (0.6 of the way from the left far field lies further right).  The
 * crossings are searched on the central monotone part: the run of cells around
 * the cell nearest x_c over which h keeps the sense of its central slope (ties
 * allowed, so an initial sharp step is one monotone run).  Within that run the
 * crossing nearest x_c is taken: its segment [x_i, x_i+1] by the sign change
 * of h - level, its place in the segment by the reconstruction of the order
 * (docs/model.md §7):
 *   order 2: the line through the two centre values (second order, as the
 *     cell averages are the centre values to O(dx^2));
 *   order 4: the cubic through the four centre values i-1 .. i+2 (mirror
 *     ends), in s = (x - x_i)/dx,
 *       p(s) = f0 + c1 s + c2 s^2 + c3 s^3,   c2 = (f- + f1)/2 - f0,
 *       c1 = -f-/3 - f0/2 + f1 - f2/6,        c3 = (f2 - f-)/6 + (f0 - f1)/2,
 *     its root of p(s) = level in [0, 1] by Brent's method (GSL; p - level
 *     changes sign there by the choice of the segment).  The h passed in are
 *     the scheme's fourth-order centre values (sl_stencil_to_points), so the
 *     crossing is O(dx^4), as the solution.
 *
 * Dip / bump: the extreme cell on the low side (min) or the high side (max) of
 * x_c (x < x_c is low when dh > 0; with dh = 0 the whole domain), refined by the
 * vertex of the reconstruction, uniform spacing dx:
 *   order 2: the parabola through that cell and its two neighbours,
 *              x* = x_i + dx (f- - f+) / (2 (f- - 2 f0 + f+)),
 *              h* = f0 - (f- - f+)^2 / (8 (f- - 2 f0 + f+));
 *   order 4: the quartic through the five centre values i-2 .. i+2 (mirror
 *     ends), its stationary point by Brent's method on its derivative in
 *     s in [-1, 1]; where that derivative does not change sign there (an
 *     extremum unresolved by five cells) the parabola's vertex.
 * At a domain end, or when the cell is not a strict extremum of the three
 * (a neighbour equal to it, as at the sharp step of t = 0, where the vertex
 * would lie h2/8 beyond every value of the profile), the cell value is kept:
 * a strict extremum has its vertex within half a cell of x_i; the parabola
 * through three samples of a smooth extremum is its second-order estimate,
 * the quartic through five its fourth-order one.
 *
 * Thickness dip / bump: walking out from x_c on the low (high) side, the first
 * strict interior local minimum (maximum) of H = h0 + Delta that lies below
 * (above) the far field on that side by more than 1e-9 |dh| (far-field
 * round-off is not a dip), refined as above.
 *
 * Rate of the width: see sl_observables_rate in the header.
 *
 * Value at a point (h_d_fixed): the same line (order 2) or cubic (order 4).
 *
 * Volume: Neumaier-compensated sum of the liquid thickness times dx, so that
 * mass conservation can be checked to round-off.  Units: m, m^2.
 */
#include "sl_observables.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stddef.h>

#include "sl_error.h"
#include "sl_stencil.h"

/* Cubic through the values f[0..3] at s = -1, 0, 1, 2: c[0..3] of s^0..s^3. */
static void cubic4(const double f[4], double c[4])
{
  c[0] = f[1];
  c[1] = -f[0] / 3.0 - f[1] / 2.0 + f[2] - f[3] / 6.0;
  c[2] = (f[0] + f[2]) / 2.0 - f[1];
  c[3] = (f[3] - f[0]) / 6.0 + (f[1] - f[2]) / 2.0;
}

/* Quartic through the values f[0..4] at s = -2 .. 2: c[0..4] of s^0..s^4. */
static void quartic5(const double f[5], double c[5])
{
  double e1 = f[3] + f[1], e2 = f[4] + f[0], o1 = f[3] - f[1], o2 = f[4] - f[0];
  c[0] = f[2];
  c[1] = (8.0 * o1 - o2) / 12.0;
  c[2] = (16.0 * e1 - e2 - 30.0 * f[2]) / 24.0;
  c[3] = (o2 - 2.0 * o1) / 12.0;
  c[4] = (e2 - 4.0 * e1 + 6.0 * f[2]) / 24.0;
}

static double poly(const double *c, int deg, double s)
{
  double v = c[deg];
  for (int k = deg - 1; k >= 0; k--) v = v * s + c[k];
  return v;
}

static double dpoly(const double *c, int deg, double s)
{
  double v = deg * c[deg];
  for (int k = deg - 1; k >= 1; k--) v = v * s + k * c[k];
  return v;
}

/* The values of f at the cells i + k, k = k0 .. k0 + m - 1, mirror ends. */
static void gather(const double *f, long n, long i, long k0, int m, double *out, long *cells)
{
  for (int k = 0; k < m; k++) {
    long j = sl_stencil_mirror(i + k0 + k, n);
    out[k] = f[j];
    if (cells) cells[k] = j;
  }
}

typedef struct {
  const double *c; /* polynomial coefficients */
  int deg;
  double level; /* root of p - level (deg 3) or of p' (deg 4, level unused) */
} root_fn;

static double root_f(double s, void *arg)
{
  const root_fn *r = arg;
  return r->deg == 3 ? poly(r->c, 3, s) - r->level : dpoly(r->c, 4, s);
}

/* Root of fn in [a, b], where fn(a) and fn(b) differ in sign (or one is 0),
 * by GSL's Brent solver to 1e-14 of the interval; NaN when GSL fails. */
static double brent(root_fn *rf, double a, double b)
{
  double fa = root_f(a, rf), fb = root_f(b, rf);
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  if ((fa < 0.0) == (fb < 0.0)) return NAN;
  gsl_function F = {root_f, rf};
  gsl_root_fsolver *S = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!S) return NAN;
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  double r = NAN;
  if (gsl_root_fsolver_set(S, &F, a, b) == GSL_SUCCESS) {
    for (int it = 0; it < 200; it++) {
      if (gsl_root_fsolver_iterate(S) != GSL_SUCCESS) break;
      double lo = gsl_root_fsolver_x_lower(S), hi = gsl_root_fsolver_x_upper(S);
      r = gsl_root_fsolver_root(S);
      if (gsl_root_test_interval(lo, hi, 1e-14 * (b - a), 0.0) == GSL_SUCCESS) break;
    }
  }
  gsl_set_error_handler(old);
  gsl_root_fsolver_free(S);
  return r;
}

/* Crossing of h = level nearest x = xc among segments [i, i+1], lo <= i < hi;
 * NaN when there is none.  *seg, *frac: the segment's first cell and the
 * fraction of the way to the next (-1, NaN when none; a crossing on the last
 * cell hi is the end of segment hi - 1). */
static double crossing(const double *x, const double *h, long lo, long hi, double level, double xc0,
                       long *seg, double *frac)
{
  double best = NAN;
  *seg = -1;
  *frac = NAN;
  for (long i = lo; i <= hi; i++) {
    double a = h[i] - level, xc, f;
    if (a == 0.0) {
      xc = x[i];
      f = 0.0;
    } else if (i < hi && ((a < 0.0 && h[i + 1] > level) || (a > 0.0 && h[i + 1] < level))) {
      f = (level - h[i]) / (h[i + 1] - h[i]);
      xc = x[i] + (x[i + 1] - x[i]) * (level - h[i]) / (h[i + 1] - h[i]);
    } else {
      continue;
    }
    if (isnan(best) || fabs(xc - xc0) < fabs(best - xc0)) {
      best = xc;
      *seg = i;
      *frac = f;
      if (i == hi && i > lo) { /* the node at the end of the run */
        *seg = i - 1;
        *frac = 1.0;
      }
    }
  }
  return best;
}

/* The crossing of level found by crossing() at *seg, *frac, refined at
 * order 4 by the cubic through the cells seg-1 .. seg+2 (o->cells*: those
 * cells, mirrored); returns its x (NaN kept). */
static double refine_crossing(int order, long n, const double *x, double dx, const double *h,
                              double level, double xc, long seg, double *frac, long *cells)
{
  cells[0] = cells[1] = cells[2] = cells[3] = -1;
  if (seg < 0) return xc;
  if (order != 4) {
    cells[0] = seg;
    cells[1] = seg + 1;
    return xc;
  }
  double f[4], c[4];
  gather(h, n, seg, -1, 4, f, cells);
  cubic4(f, c);
  root_fn rf = {c, 3, level};
  double s = brent(&rf, 0.0, 1.0);
  if (isnan(s)) return xc; /* not reached: h - level changes sign on the segment */
  *frac = s;
  return x[seg] + dx * s;
}

/* Refinement of the extreme cell i; sense = -1 for a minimum, +1 for a
 * maximum; the parabola (order 2) or the quartic (order 4). */
static void refine(int order, long n, const double *x, double dx, const double *h, long i,
                   int sense, double *xe, double *he)
{
  *xe = x[i];
  *he = h[i];
  if (i == 0 || i == n - 1) return;
  double fm = h[i - 1], f0 = h[i], fp = h[i + 1];
  double curv = fm - 2.0 * f0 + fp;
  /* only a strict extremum: both neighbours strictly beyond the cell */
  if (!(sense * (f0 - fm) > 0.0 && sense * (f0 - fp) > 0.0)) return;
  *xe = x[i] + 0.5 * dx * (fm - fp) / curv;
  *he = f0 - (fm - fp) * (fm - fp) / (8.0 * curv);
  if (order != 4) return;
  double f[5], c[5];
  gather(h, n, i, -2, 5, f, NULL);
  quartic5(f, c);
  root_fn rf = {c, 4, 0.0};
  double s = brent(&rf, -1.0, 1.0);
  if (isnan(s)) return; /* no stationary point within a cell: the parabola's */
  *xe = x[i] + dx * s;
  *he = poly(c, 4, s);
}

int sl_observables(int order, long n, const double *x, double dx, const double *h,
                   const double *delta, const double *thick, const sl_frame *scene, double t,
                   sl_obs *o)
{
  if (n < 3 || !x || !h || !delta || !thick || !scene || !o)
    SL_ERROR(SL_ERR_INVALID, "observables need at least 3 cells and non-NULL arrays");
  if (order != 2 && order != 4)
    SL_ERROR(SL_ERR_INVALID, "observables: order %d (2 or 4 expected)", order);

  o->t = t;
  o->order = order;
  o->npts = order == 4 ? 4 : 2;
  double xc = scene->x_c, h1 = scene->h_left, h2 = scene->dh;

  /* Central monotone run around the cell nearest x_c. */
  long c = 0;
  for (long i = 1; i < n; i++)
    if (fabs(x[i] - xc) < fabs(x[c] - xc)) c = i;
  long cm = c > 0 ? c - 1 : c, cp = c < n - 1 ? c + 1 : c;
  double s = h[cp] - h[cm];
  long lo = 0, hi = n - 1;
  if (s != 0.0) {
    lo = cm;
    while (lo > 0 && s * (h[lo] - h[lo - 1]) >= 0.0) lo--;
    hi = cp;
    while (hi < n - 1 && s * (h[hi + 1] - h[hi]) >= 0.0) hi++;
  }
  double x6 = crossing(x, h, lo, hi, h1 + 0.6 * h2, xc, &o->seg6, &o->s6);
  double x4 = crossing(x, h, lo, hi, h1 + 0.4 * h2, xc, &o->seg4, &o->s4);
  x6 = refine_crossing(order, n, x, dx, h, h1 + 0.6 * h2, x6, o->seg6, &o->s6, o->cells6);
  x4 = refine_crossing(order, n, x, dx, h, h1 + 0.4 * h2, x4, o->seg4, &o->s4, o->cells4);
  o->w = (isnan(x6) || isnan(x4) || h2 == 0.0) ? NAN : x6 - x4;
  o->w_exponent = o->T_m4 = o->tau = o->h_d_fixed = NAN;

  /* low side: sense -1 (x < xc), +1 (x > xc), 0 (everywhere) */
  int low = h2 > 0.0 ? -1 : h2 < 0.0 ? 1 : 0;
  long imin = -1, imax = -1;
  for (long i = 0; i < n; i++) {
    int side = x[i] < xc ? -1 : x[i] > xc ? 1 : 2; /* a centre on x_c is on no side */
    int on_low = low == 0 || side == low, on_high = low == 0 || side == -low;
    if (on_low && (imin < 0 || h[i] < h[imin])) imin = i;
    if (on_high && (imax < 0 || h[i] > h[imax])) imax = i;
  }
  o->x_dip = o->h_dip = o->x_bump = o->h_bump = NAN;
  if (imin >= 0) refine(order, n, x, dx, h, imin, -1, &o->x_dip, &o->h_dip);
  if (imax >= 0) refine(order, n, x, dx, h, imax, +1, &o->x_bump, &o->h_bump);

  /* the thickness's extrema nearest the step; c is the cell nearest x_c */
  o->x_thin_dip = o->thickness_dip = o->x_thick_bump = o->thickness_bump = NAN;
  if (low != 0) {
    double tol = 1e-9 * fabs(h2), far_lo = fmin(h1, h1 + h2), far_hi = fmax(h1, h1 + h2);
    for (int sense = -1; sense <= 1; sense += 2) { /* -1: the dip on the low side */
      int dir = sense < 0 ? low : -low;            /* walking direction in i */
      double far = sense < 0 ? far_lo : far_hi;
      long i = c;
      /* the first cell strictly on that side */
      while (i >= 0 && i < n && !(dir < 0 ? x[i] < xc : x[i] > xc)) i += dir;
      for (; i > 0 && i < n - 1; i += dir) {
        double f0 = thick[i];
        if (sense * (f0 - thick[i - 1]) > 0.0 && sense * (f0 - thick[i + 1]) > 0.0 &&
            sense * (f0 - far) > tol) {
          if (sense < 0)
            refine(order, n, x, dx, thick, i, -1, &o->x_thin_dip, &o->thickness_dip);
          else
            refine(order, n, x, dx, thick, i, +1, &o->x_thick_bump, &o->thickness_bump);
          break;
        }
      }
    }
  }

  double dmax = 0.0;
  for (long i = 0; i < n; i++)
    if (fabs(delta[i]) > dmax) dmax = fabs(delta[i]);
  o->delta_max = dmax;

  /* Neumaier: the compensation keeps the low-order bits that a plain running
   * sum drops when the terms are much smaller than the total. */
  double sum = 0.0, comp = 0.0;
  for (long i = 0; i < n; i++) {
    double v = thick[i], tsum = sum + v;
    if (fabs(sum) >= fabs(v))
      comp += (sum - tsum) + v;
    else
      comp += (v - tsum) + sum;
    sum = tsum;
  }
  o->volume = (sum + comp) * dx;
  return SL_OK;
}

void sl_observables_rate(const double *x, const double *h, const double *hdot, sl_obs *o)
{
  o->w_exponent = NAN;
  if (!x || !h || !hdot || !(o->t > 0.0) || !isfinite(o->w) || o->seg6 < 0 || o->seg4 < 0) return;
  long seg[2] = {o->seg6, o->seg4};
  const long *cells[2] = {o->cells6, o->cells4};
  double frac[2] = {o->s6, o->s4}, rate[2];
  for (int k = 0; k < 2; k++) {
    long i = seg[k];
    double s = frac[k];
    if (o->order == 4) {
      /* x = x_i + dx s with p(s; h) = level: dx/dt = -dx p(s; hdot)/p'(s; h) */
      double f[4], g[4], c[4], cd[4];
      for (int j = 0; j < 4; j++) {
        f[j] = h[cells[k][j]];
        g[j] = hdot[cells[k][j]];
      }
      cubic4(f, c);
      cubic4(g, cd);
      double slope = dpoly(c, 3, s);
      if (slope == 0.0) return;
      rate[k] = -(x[i + 1] - x[i]) * poly(cd, 3, s) / slope;
      continue;
    }
    double dh = h[i + 1] - h[i];
    if (dh == 0.0) return; /* a flat segment: no slope to move the crossing */
    rate[k] = -(x[i + 1] - x[i]) * ((1.0 - s) * hdot[i] + s * hdot[i + 1]) / dh;
  }
  o->w_exponent = o->t * (rate[0] - rate[1]) / o->w;
}

double sl_observables_at(int order, long n, const double *x, const double *f, double xq)
{
  if (n < 1 || !x || !f || !isfinite(xq) || xq < x[0] || xq > x[n - 1]) return NAN;
  if (n == 1) return f[0];
  /* uniform or not: bisection for the segment [x_i, x_i+1] holding xq */
  long a = 0, b = n - 1;
  while (b - a > 1) {
    long m = a + (b - a) / 2;
    if (x[m] <= xq)
      a = m;
    else
      b = m;
  }
  double s = (xq - x[a]) / (x[b] - x[a]);
  if (order == 4 && n >= 4) { /* the cubic through a-1 .. a+2 (mirror ends; uniform x) */
    double v[4], c[4];
    gather(f, n, a, -1, 4, v, NULL);
    cubic4(v, c);
    return poly(c, 3, s);
  }
  return (1.0 - s) * f[a] + s * f[b];
}
