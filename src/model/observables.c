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
 * crossing nearest x_c is taken, by linear interpolation between cell centres.
 *
 * Dip / bump: the extreme cell on the low side (min) or the high side (max) of
 * x_c (x < x_c is low when dh > 0; with dh = 0 the whole domain), refined by the
 * vertex of the parabola through that cell and its two neighbours, uniform
 * spacing dx:  x* = x_i + dx (f- - f+) / (2 (f- - 2 f0 + f+)),
 *              h* = f0 - (f- - f+)^2 / (8 (f- - 2 f0 + f+)).
 * At a domain end, or when the cell is not a strict extremum of the three
 * (a neighbour equal to it, as at the sharp step of t = 0, where the vertex
 * would lie h2/8 beyond every value of the profile), the cell value is kept:
 * a strict extremum has its vertex within half a cell of x_i and the parabola
 * through three samples of a smooth extremum is its second-order estimate.
 *
 * Thickness dip / bump: walking out from x_c on the low (high) side, the first
 * strict interior local minimum (maximum) of H = h0 + Delta that lies below
 * (above) the far field on that side by more than 1e-9 |dh| (far-field
 * round-off is not a dip), refined as above.
 *
 * Rate of the width: see sl_observables_rate in the header.
 *
 * Volume: Neumaier-compensated sum of the liquid thickness times dx, so that
 * mass conservation can be checked to round-off.  Units: m, m^2.
 */
#include "sl_observables.h"

#include <math.h>
#include <stddef.h>

#include "sl_error.h"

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

/* Parabolic refinement of the extreme cell i; sense = -1 for a minimum,
 * +1 for a maximum. */
static void refine(long n, const double *x, double dx, const double *h, long i, int sense,
                   double *xe, double *he)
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
}

int sl_observables(long n, const double *x, double dx, const double *h, const double *delta,
                   const double *thick, const sl_frame *scene, double t, sl_obs *o)
{
  if (n < 3 || !x || !h || !delta || !thick || !scene || !o)
    SL_ERROR(SL_ERR_INVALID, "observables need at least 3 cells and non-NULL arrays");

  o->t = t;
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
  if (imin >= 0) refine(n, x, dx, h, imin, -1, &o->x_dip, &o->h_dip);
  if (imax >= 0) refine(n, x, dx, h, imax, +1, &o->x_bump, &o->h_bump);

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
            refine(n, x, dx, thick, i, -1, &o->x_thin_dip, &o->thickness_dip);
          else
            refine(n, x, dx, thick, i, +1, &o->x_thick_bump, &o->thickness_bump);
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
  double frac[2] = {o->s6, o->s4}, rate[2];
  for (int k = 0; k < 2; k++) {
    long i = seg[k];
    double s = frac[k], dh = h[i + 1] - h[i];
    if (dh == 0.0) return; /* a flat segment: no slope to move the crossing */
    rate[k] = -(x[i + 1] - x[i]) * ((1.0 - s) * hdot[i] + s * hdot[i + 1]) / dh;
  }
  o->w_exponent = o->t * (rate[0] - rate[1]) / o->w;
}

double sl_observables_at(long n, const double *x, const double *f, double xq)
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
  return (1.0 - s) * f[a] + s * f[b];
}
