/*
 * sl_initial.h - the state at the start of a run: every [initial] shape of
 * the deck (step, smooth_step, profile, restart), as the excess liquid
 * thickness Delta = H - h0 in cell averages, and the frame the observables
 * measure from (src/solve/initial.c; docs/input.md, [initial]).
 *
 * The driver asks this module for Delta; nothing below it (film, observables,
 * output) knows which shape the run started from.
 */
#ifndef SL_INITIAL_H
#define SL_INITIAL_H

#include <stdio.h>

#include "sl_grid.h"
#include "sl_observables.h"
#include "sl_params.h"

/* The starting state of p on grid g (g->n cells of [p->xmin, p->xmax]):
 * Delta (n values, m, cell averages relative to h0 = sl_params_h0(p)), the
 * starting time *t0_s (0, except for a restart) and the frame of the observables (may be NULL).
 *   step         Delta = (h2/2) sign(x - x_step), exact cell averages; at
 *                [grid] order = 4 the cell averages of its cosine series cut
 *                at the grid's modes (no aliases: src/solve/initial.c, step_modes);
 *   smooth_step  Delta = (h2/2) tanh((x - x_step)/width), exact cell averages
 *                (the integral of tanh is log cosh, taken in an overflow-safe form);
 *   profile      the CSV p->initial_file, piecewise linear between its samples,
 *                averaged exactly over each cell; a surface height column h is
 *                turned into the thickness Delta = (1 + a)(h - h0) in the cosine
 *                basis (src/model/elastic.c; a = 0 on a rigid substrate);
 *   restart      sl_restart_state (sl_restart.h): the state of a result directory.
 * The film must be thicker than zero in every cell.  Returns SL_OK;
 * SL_ERR_DECK for a bad profile, with the message "FILE:LINE: what was
 * expected, got what" (no LINE for whole-file problems); whatever
 * sl_restart_state returns; SL_ERR_NOMEM, SL_ERR_LIB (FFTW, UDUNITS-2). */
int sl_initial_state(const sl_params *p, const sl_grid *g, double *Delta, double *t0_s,
                     sl_frame *frame);

/* The scene of sl_initial_state alone: for the step-like shapes (step,
 * smooth_step, restart) from the deck, reading nothing (a resumed run of a
 * restart needs no restart source); for a profile from its file, as
 * sl_initial_state.  Returns as sl_initial_state. */
int sl_initial_frame(const sl_params *p, const sl_grid *g, sl_frame *scene);

/* A measured profile noisy at the scale of the grid (src/solve/initial_warn.c):
 * sl_initial_noise counts the local extrema of the start's thickness on p's
 * grid (*extrema) and its typical (median) cell-to-cell roughness
 * |D_i - (D_i-1 + D_i+1)/2| (*jump_m, m); both 0 for the step-like shapes.  Returns as
 * sl_initial_state.  sl_initial_warn prints one warning line to f when a
 * profile has more than SL_INITIAL_NOISY_EXTREMA extrema, and returns how
 * many lines it printed (errors are left to sl_initial_check). */
#define SL_INITIAL_NOISY_EXTREMA 16
int sl_initial_noise(const sl_params *p, long *extrema, double *jump_m);
int sl_initial_warn(FILE *f, const sl_params *p);

/* The checks of sl_initial_state without a caller's grid (it makes one):
 * `check`, and `run` and `linear` before they touch the output directory. */
int sl_initial_check(const sl_params *p);

/* A profile CSV is parsed once per process: sl_initial_state keeps the last
 * one parsed and uses it again while the file at that path has the same
 * device, inode, size and times (stat), so the check before a run, the
 * run and `check`'s scene runs read it once.  sl_initial_finalize frees it
 * (accepts being called when nothing is kept); sl_initial_profile_parses
 * says how many profiles the process has parsed (for the tests). */
void sl_initial_finalize(void);
long sl_initial_profile_parses(void);

#endif
