/*
 * sl_summary.h - summary.json: what a run was (status, message, command,
 * version, the deck's path), its parameters in SI, its grid, its times and
 * its solver's counters.  Written by the writer (sl_output.h) through
 * sl_summary_text; read back by sl_result.h.
 */
#ifndef SL_SUMMARY_H
#define SL_SUMMARY_H

#include "sl_params.h"

/* CVODE's counters and a few of ours, for summary.json. */
typedef struct sl_solver_stats {
  long steps, rhs_evals, newton_iters, krylov_iters, prec_setups, prec_solves, err_test_fails,
      newton_conv_fails, krylov_conv_fails, jtimes_evals, rhs_evals_jtimes, jac_evals;
  long inner_iters;     /* fixed-point iterations of the drag mass operator */
  long rhs_recoverable; /* RHS calls refused as recoverable (thickness <= 0, NaN) */
  int last_order;
  double last_step_s, first_step_s;
} sl_solver_stats;

typedef struct sl_run_info {
  const char *command;         /* "run" or "linear" */
  const char *status;          /* "ok", "failed" or "interrupted" */
  const char *message;         /* a sentence for a person, or NULL when ok */
  double t_reached_s;          /* last time the solution reached */
  double scale_m;              /* m, the length the observables are normalised by
                           (sl_frame.scale: h2, or a profile's height range);
                           0 before the initial state is known */
  double centre_m;             /* m, sl_frame.x_c: where the observables measure from
                           (x_step, or a profile's crossing); with scale_m */
  double t_start_s;            /* the first output block's time: 0, or a restart's start
                         * (sl_writer_finish sets it from what was written) */
  int cvode_flag;              /* 0 when none */
  const char *cvode_flag_name; /* CVodeGetReturnFlagName, or NULL */
  double wall_s, cpu_s;        /* whole run */
  long peak_rss_kb;            /* getrusage ru_maxrss */
  const char *extra_json;      /* a JSON object whose members are added to summary.json
                             (sl_accuracy: "accuracy", "error_estimate"), or NULL */
  int has_stats;               /* 1 when stats below are meaningful (run) */
  sl_solver_stats stats;
  long layer_cells;      /* the initial layer's fine grid (driver.c), 0: none */
  double layer_t_s;      /* s, its end */
  double layer_wall_s;   /* s, its wall time */
  sl_solver_stats layer; /* its solver's counters */
  /* CVODE's own time error at the output times (driver.c), n_time_error of
   * them (the deck's outputs), or 0 when not measured: the estimated local
   * error of its last step before output k (CVodeGetEstLocalErrors) mapped
   * to h, max over x in m (NaN: not reached), its weighted RMS norm in units
   * of the tolerance (CVodeGetErrWeights) and the steps since the previous
   * output (NaN: not measured). */
  size_t n_time_error;
  const double *local_error_m, *local_error_wrms, *steps_between;
} sl_run_info;

/* summary.json's text for p and info (malloc'ed; free it with cJSON_free),
 * or NULL with SL_ERR_LIB recorded (cJSON out of memory). */
char *sl_summary_text(const sl_params *p, const sl_run_info *info);

#endif
