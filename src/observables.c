/*
 * observables.c - width, dip, bump, largest displacement and volume of one
 * profile (docs/model.md §7; see sl_observables.h).
 *
 * Width: w = x(h1 + 0.6 h2) - x(h1 + 0.4 h2).  The crossings are searched on
 * the central monotone part: the run of cells around the cell nearest x = 0
 * over which h keeps the sense of its central slope (ties allowed, so an
 * initial sharp step is one monotone run).  Within that run the crossing
 * nearest x = 0 is taken, by linear interpolation between cell centres.
 *
 * Dip / bump: the extreme cell on x < 0 (min) or x > 0 (max), refined by the
 * vertex of the parabola through that cell and its two neighbours, uniform
 * spacing dx:  x* = x_i + dx (f- - f+) / (2 (f- - 2 f0 + f+)),
 *              h* = f0 - (f- - f+)^2 / (8 (f- - 2 f0 + f+)).
 * At a domain end, or when the three values are not strictly convex/concave
 * in the right sense, the cell value is kept.
 *
 * Volume: Neumaier-compensated sum of the liquid thickness times dx, so that
 * mass conservation can be checked to round-off.  Units: m, m^2.
 */
#include "sl_observables.h"

#include <math.h>
#include <stddef.h>

#include "sl_error.h"

/* Crossing of h = level nearest x = 0 among segments [i, i+1], lo <= i < hi;
 * NaN when there is none. */
static double crossing(const double *x, const double *h, long lo, long hi,
                       double level)
{
  double best = NAN;
  for (long i = lo; i <= hi; i++) {
    double a = h[i] - level, xc;
    if (a == 0.0) {
      xc = x[i];
    } else if (i < hi && ((a < 0.0 && h[i + 1] > level) ||
                          (a > 0.0 && h[i + 1] < level))) {
      xc = x[i] + (x[i + 1] - x[i]) * (level - h[i]) / (h[i + 1] - h[i]);
    } else {
      continue;
    }
    if (isnan(best) || fabs(xc) < fabs(best)) best = xc;
  }
  return best;
}

/* Parabolic refinement of the extreme cell i; sense = -1 for a minimum,
 * +1 for a maximum. */
static void refine(long n, const double *x, double dx, const double *h,
                   long i, int sense, double *xe, double *he)
{
  *xe = x[i];
  *he = h[i];
  if (i == 0 || i == n - 1) return;
  double fm = h[i - 1], f0 = h[i], fp = h[i + 1];
  double curv = fm - 2.0 * f0 + fp;
  /* A minimum needs curv > 0, a maximum curv < 0; otherwise keep the cell. */
  if (!(sense * curv < 0.0)) return;
  *xe = x[i] + 0.5 * dx * (fm - fp) / curv;
  *he = f0 - (fm - fp) * (fm - fp) / (8.0 * curv);
}

int sl_observables(long n, const double *x, double dx, const double *h,
                   const double *delta, const double *thick, double h1,
                   double h2, double t, sl_obs *o)
{
  if (n < 3 || !x || !h || !delta || !thick || !o)
    SL_ERROR(SL_ERR_INVALID, "observables need at least 3 cells and non-NULL arrays");

  o->t = t;

  /* Central monotone run around the cell nearest x = 0. */
  long c = 0;
  for (long i = 1; i < n; i++)
    if (fabs(x[i]) < fabs(x[c])) c = i;
  long cm = c > 0 ? c - 1 : c, cp = c < n - 1 ? c + 1 : c;
  double s = h[cp] - h[cm];
  long lo = 0, hi = n - 1;
  if (s != 0.0) {
    lo = cm;
    while (lo > 0 && s * (h[lo] - h[lo - 1]) >= 0.0) lo--;
    hi = cp;
    while (hi < n - 1 && s * (h[hi + 1] - h[hi]) >= 0.0) hi++;
  }
  double x6 = crossing(x, h, lo, hi, h1 + 0.6 * h2);
  double x4 = crossing(x, h, lo, hi, h1 + 0.4 * h2);
  o->w = (isnan(x6) || isnan(x4)) ? NAN : x6 - x4;

  long imin = -1, imax = -1;
  for (long i = 0; i < n; i++) {
    if (x[i] < 0.0 && (imin < 0 || h[i] < h[imin])) imin = i;
    if (x[i] > 0.0 && (imax < 0 || h[i] > h[imax])) imax = i;
  }
  o->x_dip = o->h_dip = o->x_bump = o->h_bump = NAN;
  if (imin >= 0) refine(n, x, dx, h, imin, -1, &o->x_dip, &o->h_dip);
  if (imax >= 0) refine(n, x, dx, h, imax, +1, &o->x_bump, &o->h_bump);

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
