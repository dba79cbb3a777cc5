/*
 * sl_driver.h - the integrator driver: owns the time loop of `run` (CVODE)
 * and of `linear` (the Fourier solution), and hands every snapshot to the
 * writers.
 */
#ifndef SL_DRIVER_H
#define SL_DRIVER_H

#include "sl_output.h"
#include "sl_params.h"

typedef struct sl_driver_opts {
  sl_outdir *outdir; /* opened and locked by the caller (sl_outdir_open); NULL for
                         sl_driver_run: no files (with h_out, an in-process run) */
  int progress;      /* 1: progress line on stderr */
  int table;         /* 1: short table (t, w, max |delta|) on stdout */
  /* Where the run starts.  Delta0 NULL: the deck's initial state at t = 0.
   * Otherwise the state Delta0 (p->cells values, m, borrowed) at t0_s >= 0
   * (sl_restart_state), and only the output times after t0_s are computed;
   * no restart source is read then (the scene comes from sl_initial_frame),
   * so a caller reads a restart before it opens the output directory.
   * sl_driver_linear takes Delta0 and t0_s too (resume is run's only).
   * resume 0: a new result whose first block is the t0_s state; 1: the
   * result in outdir up to t0_s is kept and continued (sl_writer_resume),
   * the t0_s block not written again. */
  const double *Delta0;
  double t0_s;
  int resume;
  /* sl_driver_run: when not NULL, the surface height h (m) at output time k
   * goes to h_out[k * cells .. (k + 1) * cells) for k < n_outputs (rows of
   * times before the start are left alone); delta_out likewise (may be NULL). */
  double *h_out, *delta_out;
  /* When not NULL: called once the last output time is done (not after a
   * failure or an interruption), before summary.json is written, to add to
   * info (sl_accuracy's estimate, info->extra_json); its error is the run's. */
  int (*finish_hook)(void *ud, const sl_params *p, sl_run_info *info);
  void *hook_ud;
  /* With resume: 1 when p differs from outdir's deck.ini in keys a resume
   * may change (sl_restart_resumable): deck.ini is rewritten from p when
   * the run ends (sl_writer_resume). */
  int resume_deck;
} sl_driver_opts;

/* Install SIGINT/SIGTERM/SIGHUP handlers that make a run stop at its next
 * step, and ignore SIGPIPE and SIGXFSZ: a closed pipe on stdout or a file
 * size limit becomes a failed write (the table is then no longer printed;
 * a file that cannot grow ends the run with "failed"), not a lost run. */
void sl_driver_install_signals(void);

/* Integrate the deck p from its starting state (sl_initial_state: the step,
 * a smooth step, a profile or a restart, whose time t0 the integration starts
 * at), or from o's start (--resume), output times up to t0 skipped, and
 * write the outputs.  Returns
 * SL_OK, SL_ERR_SOLVER (the outputs so far are complete on disk and
 * summary.json says "failed"), SL_ERR_INTERRUPTED ("interrupted"), SL_ERR_IO
 * (a write failed: the output times before it are kept, and summary.json
 * says "failed" with the reason when it could still be written) or another
 * negative status (summary.json "failed" when the writer had been opened).
 * info (may be NULL) receives the summary. */
int sl_driver_run(const sl_params *p, const sl_driver_opts *o, sl_run_info *info);

/* Evaluate the linear Fourier solution at the deck's times and cells and
 * write the same four files: for the sharp step the infinite-line solution
 * (sl_linear_eval, at x - x_step), for any other start the finite-domain
 * cosine-series solution (sl_linear_modal) of the cell averages that `run`
 * starts from.  Returns as sl_driver_run: SL_ERR_SOLVER when
 * the solution cannot be evaluated at an output time (e.g. the quadrature
 * node limit of sl_linear_eval), the times before it (t = 0 at least) kept
 * and summary.json "failed" with the reason. */
int sl_driver_linear(const sl_params *p, const sl_driver_opts *o, sl_run_info *info);

#endif
