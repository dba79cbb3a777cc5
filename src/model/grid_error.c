/*
 * grid_error.c - the scheme's own error law and the rtol = auto rule
 * (sl_grid_error.h): the one owner of both, and of their constants.
 *
 * The rule.  On the bench decks the grid error of h (max over x and over the
 * output times, in units of h2, against a 16384-cell run at rtol 1e-10) is
 * largest at the first output time t1, where the levelling width
 * w1 = 0.53 (gamma h0^3 t1/eta)^(1/4) is smallest, and falls as
 *     E_grid = C (dx/w1)^q,   dx = (xmax - xmin)/cells,
 * with the observed order q = 2.25 of the second-order scheme (2.17, 2.25,
 * 2.25 from 512 to 4096 cells on inputs/paper_fig5.deck).  C at 4096 cells
 * (in the asymptotic range), with q = 2.25: paper_fig5 3.7e-3,
 * hard/short_domain 3.5e-3, hard/very_stiff 8.0e-3, hard/very_soft 5.1e-4;
 * the rule takes the smallest, so that on every one of them the rule's
 * rtol is at most 3 x its grid error.  Order 4 (same runs, point values
 * compared at the centres): from the sharp step it converges at about
 * order 2 on the hard decks from 1024 to 4096 cells (short_domain 1.99,
 * 1.85; very_soft 1.53, 2.10; very_stiff 2.13, 1.96; paper_fig5 4.16,
 * 3.25), so its law has q = 2, and C at 4096 cells: paper_fig5 3.7e-5,
 * short_domain 4.3e-5, very_soft 3.9e-5, very_stiff 8.9e-4; the smallest
 * again.  CVODE's error at the output times is 0.01 to 0.5 rtol on
 * paper_fig5, short_domain and very_soft and up to 1.8 rtol on very_stiff
 * (against rtol 1e-11 on the same grid, 2048 and 8192 cells, rtol 1e-3 to
 * 1e-8), so rtol = 3 E_grid keeps the time error at or below the grid
 * error on each (very_stiff: its C is 16 x the rule's, 3 x 1.8/16 = 0.34)
 * error (paper_fig5 at 2048 cells: rtol 2.0e-4, E_grid 4.8e-4; the issue's
 * 1e-3 there took 0.068 s against 0.140 s at 1e-6 for the same total
 * error).  The result is held in [SL_RTOL_AUTO_MIN, SL_RTOL_AUTO_MAX]: below
 * 1e-10 CVODE's own round-off dominates, and above 1e-3 (a first output the
 * grid does not resolve, dx > w1) the later, resolved outputs would carry a
 * time error of up to 5e-4 h2.  The measurements: tests/verify/grid_law.sh
 * (docs/accuracy.md has its tables).
 */
#include "sl_grid_error.h"

#include <math.h>
#include <stddef.h>

static const sl_grid_error_law grid_error_laws[] = {
    {2, 2.25, 5.1e-4},
    {4, 2.0, 3.7e-5},
};

const sl_grid_error_law *sl_grid_error_law_of(int order)
{
  const sl_grid_error_law *g = &grid_error_laws[0];
  for (size_t i = 0; i < sizeof grid_error_laws / sizeof grid_error_laws[0]; i++)
    if (grid_error_laws[i].order == order) g = &grid_error_laws[i];
  return g;
}

double sl_grid_error(const sl_params *p, double *q_out)
{
  const sl_grid_error_law *g = sl_grid_error_law_of(sl_params_order(p));
  if (q_out) *q_out = g->q;
  if (!(p->n_outputs > 0)) return NAN;
  double dx = (p->xmax - p->xmin) / (double)p->cells;
  double w1 = sl_params_levelling_width(p, p->t_out[0]);
  return g->C * pow(dx / w1, g->q);
}

double sl_grid_error_auto_rtol(const sl_params *p)
{
  double e = sl_grid_error(p, NULL);
  if (!isfinite(e)) return NAN;
  return fmin(SL_RTOL_AUTO_MAX, fmax(SL_RTOL_AUTO_MIN, SL_RTOL_AUTO_FACTOR * e));
}
