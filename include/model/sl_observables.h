/*
 * sl_observables.h - what the paper measures on a profile (docs/model.md §7),
 * relative to the frame of the start (sl_frame below, set by sl_initial.h: the centre x_c, the left
 * far field h_left and the rise dh to the right one; for a step x_step, h1, h2).
 *
 * Width w = x(h = h_left + 0.6 dh) - x(h = h_left + 0.4 dh) (positive for a
 * monotone rise or fall, the levels being fractions of the way from the left
 * far field; NaN for dh = 0), the crossings taken on the
 * central (monotone) part of the profile, nearest to x_c, located between
 * the cell centres by the reconstruction of the scheme's order: the line
 * through the two centre values (order 2) or the cubic through the four
 * nearest (order 4; fourth order, as the solution).  Dip: minimum of h on the
 * low side (x < x_c when dh > 0, x > x_c when dh < 0); bump: maximum of h on
 * the high side; with dh = 0 (no sides) the minimum and maximum over the
 * domain.  Both refined by the stationary point of the parabola through the
 * extreme cell and its neighbours (order 2) or of the quartic through it and
 * two neighbours on each side (order 4), only when that cell is a strict
 * interior extremum (both neighbours strictly above for a minimum, below for a
 * maximum): a tie (the sharp step at t = 0) keeps the cell value.  These are
 * the surface's dip and bump, what an AFM sees.
 * Thickness dip / bump: the local extrema of the liquid thickness H = h0 + Delta
 * nearest x_c on the low side (a strict local minimum below the low far field
 * by more than 1e-9 |dh|) and on the high side (a strict local maximum above
 * the high far field by as much), refined the same way; NaN where there is none
 * (t = 0, dh = 0).  On a soft layer the surface may have no dip next to the
 * step while the thickness has one (the layer's deformation fills it in).
 * delta_max = max |delta|.
 * volume = sum over cells of (h0 + Delta) dx (liquid volume per unit length).
 */
#ifndef SL_OBSERVABLES_H
#define SL_OBSERVABLES_H

/* What the observables measure from, set by the start (sl_initial.h).  Step-like starts
 * (step, smooth_step, restart) take the deck's far fields h1 (left) and
 * h1 + h2 (right), the centre x_step and the scale h2; a profile takes the
 * surface heights of its first and last cell as far fields, the crossing of
 * their mean nearest the domain's centre as the centre, and its height range
 * (max h - min h at t = 0) as the scale. */
typedef struct sl_frame {
  int step_like; /* 1: from the deck's h1, h2, x_step; 0: from a profile */
  double x_c;    /* m, the centre: sides, crossings and runs are found from it */
  double h_left; /* m, far-field surface height on the left */
  double dh;     /* m, right far field minus left (h2 for a step; any sign) */
  double scale;  /* m, > 0: the length differences are normalised by */
} sl_frame;

typedef struct sl_obs {
  double t;                            /* s */
  double w;                            /* m; NaN when a crossing is not found (series.csv: empty) */
  double x_dip, h_dip;                 /* m */
  double x_bump, h_bump;               /* m */
  double delta_max;                    /* m */
  double volume;                       /* m^2 */
  double x_thin_dip, thickness_dip;    /* m; NaN when there is none */
  double x_thick_bump, thickness_bump; /* m; NaN when there is none */
  /* The crossings of the width: the first cell i of the segment [i, i+1]
   * of the h_left + 0.6 dh and h_left + 0.4 dh crossings (-1: none) and the
   * fraction s of the way to i+1 at which each lies. */
  long seg6, seg4;
  double s6, s4;
  /* Set by sl_observables_rate (NaN before): d ln w / d ln t. */
  double w_exponent;
  /* Set by the caller from the parameters (NaN by sl_observables):
   * T_m4 = gamma h0^3 t / eta (m^4), tau = E t / eta with E = 3 mu
   * (dimensionless; NaN on a rigid substrate), h_d_fixed = h at the fixed
   * rescaled dip position (m, sl_observables_at). */
  double T_m4, tau, h_d_fixed;
  /* The reconstruction's order (2 or 4) and the npts cells (2: i, i+1; 4:
   * i-1 .. i+2, mirrored at the ends) that each crossing's position depends
   * on (valid when seg6, seg4 >= 0). */
  int order, npts;
  long cells6[4], cells4[4];
} sl_obs;

/* n cells with centres x (uniform spacing dx), surface height h (absolute, m),
 * substrate displacement delta (m) and liquid thickness thick = h0 + Delta (m),
 * all centre values (at order 4 the point values, sl_stencil_to_points), with
 * the reconstruction of order 2 or 4 ([grid] order).  Returns SL_OK or
 * SL_ERR_INVALID (n < 3, NULL arrays or scene, another order). */
int sl_observables(int order, long n, const double *x, double dx, const double *h,
                   const double *delta, const double *thick, const sl_frame *frame, double t,
                   sl_obs *o);

/* The local exponent of the width, o->w_exponent = (t / w) dw/dt, from the
 * time derivative hdot (m/s) of h at the cells o->cells6, o->cells4 of the
 * crossings found by sl_observables (the other values of hdot are not read).
 * Each crossing x = x_i + dx s solves p(s; h) = L for the reconstruction p
 * (line or cubic) of the order, so its exact time derivative is
 *   dx/dt = -dx p(s; hdot) / p'(s; h),
 * (order 2: -dx ((1 - s) hdot_i + s hdot_i+1) / (h_i+1 - h_i)), and the
 * exponent is that of the discrete w itself, however sparse the output
 * times.  NaN when t <= 0, w is undefined or hdot is NULL. */
void sl_observables_rate(const double *x, const double *h, const double *hdot, sl_obs *o);

/* f at xq by the reconstruction of the order between the n cell centres x
 * (increasing): the line through the two neighbours (order 2, any spacing)
 * or the cubic through the four nearest (order 4, uniform spacing, mirror
 * ends; n >= 4, else the line); NaN outside [x[0], x[n-1]] or when xq is
 * not finite. */
double sl_observables_at(int order, long n, const double *x, const double *f, double xq);

#endif
