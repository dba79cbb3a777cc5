/*
 * sl_plot.h - `softlevel plot`: one PNG of one or several results, drawn by
 * gnuplot (pngcairo when it has it, else png).
 *
 * Six panels (3 rows x 2):
 *   1. h (nm) against x (um) at every output time of every result;
 *   2. delta (nm) against x (um), the same;
 *   3. close-up of the dip: the thin side, between the dips and the step;
 *   4. close-up of the bump: the thick side, between the step and the bumps;
 *   5. the width w (um) against T = gamma h0^3 t/eta (um^4), log-log, with
 *      guide lines of slope 1/4 and 1/6;
 *   6. the local exponent d ln w / d ln t against t (s), log t, with the
 *      levels 1/4 and 1/6: the series.csv column w_exponent when the result
 *      has one, else a centred finite difference in ln t of the output times
 *      (one-sided at the ends):
 *          n_i = (ln w_{i+1} - ln w_{i-1}) / (ln t_{i+1} - ln t_{i-1}).
 * One result: a colour per output time, the times in the legend.  Several:
 *   a colour per result (its directory name in the legend), every time of it
 *   drawn in that colour.
 * h0 is summary.json's parameters.h0_m (else h1_m + h2_m/2); the step
 * position x_step is parameters.x_step_m of summary.json, else
 * [initial] x_step of deck.ini (a number in m, as deck.ini writes values),
 * else 0.
 */
#ifndef SL_PLOT_H
#define SL_PLOT_H

#include <stdio.h>

/* Draw the results dirs[0..ndirs-1] into png (NULL: dirs[0]/plot.png).
 * png is checked first (not a directory, a name ending in ".png"), then
 * every directory as a whole result (sl_result_open, the rules compare
 * applies; a status "failed" or "interrupted" is drawn with the times it
 * completed).  The drawing goes through the gnuplot module (sl_gnuplot.h):
 * no name given here reaches gnuplot's grammar, so any directory or file
 * name is drawn as it is; the PNG is put into place only when gnuplot
 * exited 0 and wrote a PNG, and nothing else is left behind.  log (may be
 * NULL) receives one line naming the file written (control characters
 * escaped).
 * Fails with SL_ERR_USAGE when png is a directory or does not end in
 * ".png", or a directory is not a whole result (sl_result_open's message);
 * SL_ERR_IO when gnuplot is not on PATH, fails, or a file cannot be written;
 * SL_ERR_NOMEM. */
int sl_plot_write(const char *const *dirs, int ndirs, const char *png, FILE *log);

#endif
