/*
 * sl_accuracy.h - runs that meet a requested accuracy, and the a-posteriori
 * error estimate of a run (docs/accuracy.md).
 *
 * [solver] accuracy = X (units of h2): sl_accuracy_plan runs pilots of the
 * deck's physics on three coarse grids in-process, measures the observed
 * order and the error constant by Richardson extrapolation and the time
 * error per unit rtol, and chooses the cells N and the rtol that meet X at
 * the least cost; it also runs the N/8, N/4 and N/2 grids at rtol/10 that
 * the estimate of the final run needs (or the pilots are those).  The final
 * run itself is the caller's (sl_driver_run with sl_accuracy_driver_opts),
 * whose finish hook puts the estimate into summary.json.
 *
 * Without accuracy, sl_accuracy_prepare gives any run of N cells (N
 * divisible by 16) the same estimate (`softlevel run --estimate`).
 */
#ifndef SL_ACCURACY_H
#define SL_ACCURACY_H

#include "sl_driver.h"
#include "sl_params.h"

typedef struct sl_accuracy sl_accuracy;

/* p has accuracy set (p->accuracy > 0) and its cells not chosen yet.  Runs
 * the pilots and the estimate's coarse runs, and writes the final run's
 * parameters into *q (p with cells and rtol chosen, rtol_auto 0, planned 1).
 * SL_ERR_DECK when X needs more cells than [grid] cells allows;
 * SL_ERR_SOLVER when a pilot fails (the message says which and why);
 * SL_ERR_INTERRUPTED, SL_ERR_NOMEM. */
int sl_accuracy_plan(sl_accuracy **a, const sl_params *p, sl_params *q);

/* SL_OK when a run of p can have the estimate (sl_accuracy_prepare), else
 * SL_ERR_USAGE with the reason: for checking before anything is written. */
int sl_accuracy_can_estimate(const sl_params *p);

/* The estimate's coarse runs (N/8, N/4, N/2 at rtol/10) for a
 * run of p as it is: p->cells must be divisible by 16 and at least 128
 * (SL_ERR_USAGE otherwise).  Errors as sl_accuracy_plan. */
int sl_accuracy_prepare(sl_accuracy **a, const sl_params *p);

/* One line for a person: what was chosen and why, or what the estimate
 * runs were ("" when there is nothing to say). */
const char *sl_accuracy_line(const sl_accuracy *a);

/* o with the final run's hooks: its h goes to a's buffer o->h_out (after
 * the run: as cell averages, sl_stencil_to_averages of order 4's point
 * values), and the estimate is put into info->extra_json before
 * summary.json is written. */
void sl_accuracy_driver_opts(sl_accuracy *a, sl_driver_opts *o);

/* The largest estimated error over the output times, in h2 (NaN before the
 * final run or when none could be made). */
double sl_accuracy_max_estimate(const sl_accuracy *a);

void sl_accuracy_destroy(sl_accuracy **a);

#endif
