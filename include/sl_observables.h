/*
 * sl_observables.h - what the paper measures on a profile (docs/model.md §7),
 * relative to the scene of the start (sl_initial.h: the centre x_c, the left
 * far field h_left and the rise dh to the right one; for a step x_step, h1, h2).
 *
 * Width w = x(h = h_left + 0.6 dh) - x(h = h_left + 0.4 dh) (positive for a
 * monotone rise or fall, the levels being fractions of the way from the left
 * far field; NaN for dh = 0), the crossings taken on the
 * central (monotone) part of the profile, nearest to x_c, located by linear
 * interpolation between cell centres.  Dip: minimum of h on the low side (x < x_c
 * when dh > 0, x > x_c when dh < 0); bump: maximum of h on the high side; with
 * dh = 0 (no sides) the minimum and maximum over the domain.  Both refined by a
 * parabola through the extreme cell and its neighbours.  delta_max = max |delta|.
 * volume = sum over cells of (h0 + Delta) dx (liquid volume per unit length).
 */
#ifndef SL_OBSERVABLES_H
#define SL_OBSERVABLES_H

#include "sl_initial.h"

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
 * Returns SL_OK or SL_ERR_INVALID (n < 3, NULL arrays or scene). */
int sl_observables(long n, const double *x, double dx, const double *h,
                   const double *delta, const double *thick, const sl_scene *scene,
                   double t, sl_obs *o);

#endif
