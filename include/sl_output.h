/*
 * sl_output.h - the output directory and its four files (a contract):
 *
 *   profiles.csv  t_s,x_m,h_m,delta_m,us_m,p_Pa   one row per cell per output time
 *   series.csv    t_s,w_m,x_dip_m,h_dip_m,x_bump_m,h_bump_m,delta_max_m,volume_m2
 *   summary.json  status, parameters (SI), grid, wall time, version, solver stats
 *   deck.ini      the effective deck, every value in SI
 *
 * Numbers are written with %.17g.  Each file is written under a temporary
 * name (NAME.tmp) and renamed into place when complete, so a crash never
 * leaves a half-written file where a good one was.  profiles.csv and
 * series.csv are flushed after every snapshot and renamed by
 * sl_writer_finish(), which is also called after a solver failure or an
 * interruption, so every completed output time survives.
 */
#ifndef SL_OUTPUT_H
#define SL_OUTPUT_H

#include "sl_observables.h"
#include "sl_params.h"

/* One output time: n cell values, all in SI (borrowed, not copied beyond the
 * call). */
typedef struct sl_snapshot {
  double t; /* s */
  long n;
  const double *x;     /* m, cell centres */
  const double *h;     /* m, absolute surface height above undeformed solid */
  const double *delta; /* m, vertical displacement of the solid surface */
  const double *us;    /* m, horizontal displacement of the solid surface */
  const double *p;     /* Pa, liquid pressure */
} sl_snapshot;

/* CVODE's counters and a few of ours, for summary.json. */
typedef struct sl_solver_stats {
  long steps, rhs_evals, newton_iters, krylov_iters, prec_setups, prec_solves,
      err_test_fails, newton_conv_fails, krylov_conv_fails, jtimes_evals,
      rhs_evals_jtimes, jac_evals;
  long inner_iters;  /* fixed-point iterations of the drag mass operator */
  long rhs_recoverable; /* RHS calls refused as recoverable (thickness <= 0, NaN) */
  int last_order;
  double last_step_s, first_step_s;
} sl_solver_stats;

typedef struct sl_run_info {
  const char *command;  /* "run" or "linear" */
  const char *status;   /* "ok", "failed" or "interrupted" */
  const char *message;  /* a sentence for a person, or NULL when ok */
  double t_reached_s;   /* last time the solution reached */
  int cvode_flag;       /* 0 when none */
  const char *cvode_flag_name; /* CVodeGetReturnFlagName, or NULL */
  double wall_s, cpu_s; /* whole run */
  long peak_rss_kb;     /* getrusage ru_maxrss */
  int has_stats;        /* 1 when stats below are meaningful (run) */
  sl_solver_stats stats;
} sl_run_info;

typedef struct sl_writer sl_writer;

/* Make sure dir can take the outputs: create it (and parents) if missing;
 * refuse with SL_ERR_EXISTS if it exists and is not empty, unless force.
 * A regular file at dir is refused even with force. */
int sl_output_prepare_dir(const char *dir, int force);

/* Start writing into dir (already prepared): writes deck.ini (atomically) and
 * opens profiles.csv.tmp and series.csv.tmp with their headers. */
int sl_writer_open(sl_writer **w, const char *dir, const sl_params *p);

/* Append one output time to both files and flush. */
int sl_writer_snapshot(sl_writer *w, const sl_snapshot *s, const sl_obs *o);

/* Close and rename profiles/series into place and write summary.json
 * (atomically) from p and info.  Call it on success, failure or interruption. */
int sl_writer_finish(sl_writer *w, const sl_params *p, const sl_run_info *info);

/* Frees w; removes the .tmp files if sl_writer_finish was never called.
 * Accepts NULL and sets *w to NULL. */
void sl_writer_destroy(sl_writer **w);

/* Write v into buf (at least 32 bytes) exactly as snprintf(buf, 32, "%.17g", v)
 * would, NUL-terminated, and return the length.  A faster path for finite
 * normal doubles (x87 long double arithmetic, round-to-nearest mode assumed),
 * falling back to snprintf wherever it could not be sure of the last digit. */
int sl_output_format_g17(char *buf, double v);

/* 1 when the fast path of sl_output_format_g17 is in use here (x87 long double
 * with 64 bits at run time; 0 e.g. under valgrind, where every number goes
 * through snprintf). */
int sl_output_g17_fast(void);

#endif
