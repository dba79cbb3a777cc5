/*
 * driver_internal.h - what the driver's three files share (internal: not part
 * of the library's API): driver.c (signals, the progress line, CVODE and
 * sl_driver_run), driver_output.c (the observables, the table, the writers'
 * snapshots, the run's start and end records) and driver_linear.c
 * (sl_driver_linear).  sl_driver.h documents the behaviour.
 */
#ifndef SL_DRIVER_INTERNAL_H
#define SL_DRIVER_INTERNAL_H

#include <nvector/nvector_serial.h>
#include <signal.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <time.h>

#include "sl_driver.h"
#include "sl_film.h"
#include "sl_grid.h"
#include "sl_observables.h"
#include "sl_precond.h"

/* Everything one run owns. */
typedef struct run {
  const sl_params *p;
  const sl_driver_opts *o;
  sl_grid *g;
  sl_film *F;
  sl_precond *P;
  sl_writer *W;
  SUNContext ctx;
  void *cv;
  N_Vector y, ydot; /* ydot: CVodeGetDky's dDelta/dt */
  SUNLinearSolver LS;
  /* The output fields, n each, the data of ydot, ele, ewt and the cell
   * centres at an output (driver_centres): slices of one block, work, that
   * the preconditioner borrows for its setups (sl_precond_create): they
   * hold a snapshot from the end of one CVode call until the next, nothing
   * longer. */
  double *work;
  double *h, *delta, *us, *pr, *thick; /* output fields, n each */
  double *hdot;                        /* n: dh/dt, m/s */
  double xd_ref, t_ref;                /* m, s: h_d_fixed's dip position and time */
  sl_frame scene;                      /* what the observables measure from */
  long rhs_calls;
  double t_last_progress, wall0;
  double prog_lo, prog_wall_lo; /* s: lower end of the log-time progress, wall clock there */
  char cv_msg[512];             /* CVODE's last error message */
  int finished;                 /* the writers' last step is done */
  /* CVODE's local error at the output times (time_error_at in driver.c) */
  N_Vector ele, ewt;
  double *loc_m, *loc_wrms, *loc_steps; /* n_outputs each */
  long steps_prev;
} run;

/* driver.c */
extern volatile sig_atomic_t driver_interrupted; /* set by SIGINT, SIGTERM, SIGHUP */
double driver_now_s(clockid_t clk);              /* s on clock clk */
/* The output fields, n each, and the data of ydot, ele, ewt, in one block
 * of at least `work` doubles (r->work). */
int driver_alloc_fields(run *r, long n, size_t work);
/* The cell centres: r->g->x, or once the run has dropped them
 * (sl_grid_drop_centres) a slice of r->work filled with them, valid until
 * the next CVode call (driver.c). */
const double *driver_centres(run *r);
void driver_free_run(run *r); /* everything r owns */
int driver_finish_failed(run *r, sl_run_info *info, double cpu0, int rc, sl_run_info *info_out);

/* driver_output.c */
/* The map of h - h0 = F Delta applied to a change dDelta of the state, into
 * r->hdot (n values, m); NULL when it is not linear (nonlinear wall shear). */
const double *driver_surface_map(run *r, const double *dDelta);
void driver_table_header(const sl_driver_opts *o);
int driver_observe(run *r, double t, sl_obs *ob);
int driver_emit(run *r, const sl_obs *ob, int profile);
int driver_snapshot(run *r, double t_rep, const double *Delta, const double *dDelta, int profile);
int driver_dip_reference(run *r);
double driver_next_series_time(const sl_params *p, long *ks, double lo, double hi);
double driver_begin(run *r, const sl_params *p, const sl_driver_opts *o, sl_run_info *info,
                    const char *command);
int driver_finish(run *r, sl_run_info *info, double cpu0, int rc, sl_run_info *info_out);

#endif
