/*
 * sl_fit_cmd.h - `softlevel fit FIT [-o DIR] [--force] [--jobs N] [--profile] [-q]`:
 * the command line of the fit (sl_fit.h) and its picture DIR/fit.png (gnuplot).
 */
#ifndef SL_FIT_CMD_H
#define SL_FIT_CMD_H

/* Run the command with its arguments (after "fit").  Returns SL_OK (a fit
 * that converged, whatever its verdict), SL_ERR_USAGE / SL_ERR_DECK (bad
 * command line or input: nothing written), SL_ERR_EXISTS (DIR not empty
 * without --force), SL_ERR_SOLVER (not converged: DIR/fit.json says so),
 * SL_ERR_IO (a file or gnuplot), SL_ERR_INTERRUPTED, SL_ERR_NOMEM; the
 * message is recorded (sl_error_message). */
int sl_fit_command(int argc, char **argv);

#endif
