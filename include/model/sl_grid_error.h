/*
 * sl_grid_error.h - the scheme's own error law and the rule of [solver]
 * rtol = auto: the grid error a run of a deck is expected to have, from the
 * law E = C (dx/w1)^q measured on the bench decks (src/model/grid_error.c
 * has the derivation and the constants; docs/accuracy.md the tables), and
 * the relative tolerance that balances CVODE's error against it.
 *
 * One owner: the deck applies the rule (rtol = auto), the accuracy planner
 * (sl_accuracy.h) sizes its pilots by the law; neither writes the constants.
 * E is in units of h2, dx = (xmax - xmin)/cells, w1 the levelling width at
 * the first output time (sl_params_levelling_width).
 */
#ifndef SL_GRID_ERROR_H
#define SL_GRID_ERROR_H

#include "sl_params.h"

/* rtol = auto is SL_RTOL_AUTO_FACTOR x the law's grid error, held in
 * [SL_RTOL_AUTO_MIN, SL_RTOL_AUTO_MAX] (grid_error.c says why). */
#define SL_RTOL_AUTO_FACTOR 3.0
#define SL_RTOL_AUTO_MIN 1e-10
#define SL_RTOL_AUTO_MAX 1e-3

/* The law of one [grid] order: E = C (dx/w1)^q. */
typedef struct {
  int order; /* [grid] order */
  double q;  /* observed order of the grid error */
  double C;  /* in h2 */
} sl_grid_error_law;

/* The law of [grid] order (2 or 4); any other order gets order 2's.  Points
 * to a static constant table: not freed, never NULL. */
const sl_grid_error_law *sl_grid_error_law_of(int order);

/* The grid error p's run is expected to have, in units of h2, with the law of
 * sl_params_order(p); its observed order q into *q (may be NULL).  NaN
 * without outputs. */
double sl_grid_error(const sl_params *p, double *q);

/* [solver] rtol = auto: SL_RTOL_AUTO_FACTOR x sl_grid_error(p), held in
 * [SL_RTOL_AUTO_MIN, SL_RTOL_AUTO_MAX] (docs/accuracy.md).  Deck loading
 * applies it; whoever changes the cells of a loaded deck with rtol_auto set
 * calls it again.  NaN without outputs. */
double sl_grid_error_auto_rtol(const sl_params *p);

#endif
