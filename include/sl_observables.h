/*
 * sl_observables.h - what the paper measures on a profile (docs/model.md §7).
 *
 * Width w = x(h = h1 + 0.6 h2) - x(h = h1 + 0.4 h2), the crossings taken on the
 * central (monotone) part of the profile, nearest to the step at x = 0, located
 * by linear interpolation between cell centres.  Dip: minimum of h on the thin
 * side (x < 0); bump: maximum of h on the thick side (x > 0), both refined by a
 * parabola through the extreme cell and its neighbours.  delta_max = max |delta|.
 * volume = sum over cells of (h0 + Delta) dx (liquid volume per unit length).
 */
#ifndef SL_OBSERVABLES_H
#define SL_OBSERVABLES_H

typedef struct sl_obs {
  double t;         /* s */
  double w;         /* m; NaN when a crossing is not found (series.csv: empty) */
  double x_dip, h_dip;   /* m */
  double x_bump, h_bump; /* m */
  double delta_max; /* m */
  double volume;    /* m^2 */
} sl_obs;

/* n cells with centres x (uniform spacing dx), surface height h (absolute, m),
 * substrate displacement delta (m) and liquid thickness thick = h0 + Delta (m).
 * Returns SL_OK or SL_ERR_INVALID (n < 3, NULL arrays). */
int sl_observables(long n, const double *x, double dx, const double *h,
                   const double *delta, const double *thick, double h1,
                   double h2, double t, sl_obs *o);

#endif
