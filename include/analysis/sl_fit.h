/*
 * sl_fit.h - physical parameters from measured profiles: `softlevel fit`
 * (docs/fit.md).
 *
 * A fit file (INI, one section [fit]) names a base deck (the model: its
 * physics switches, grid and solver), the data (surface heights h(x, t) at a
 * few times), the deck keys to fit with their bounds, and nuisance
 * parameters per scan (an x offset, an h offset; one t offset for all scans).
 * The free keys are fitted in log space inside their bounds by GSL's
 * gsl_multifit_nlinear (trust-region Levenberg-Marquardt with geodesic
 * acceleration); every model evaluation is one in-process forward run of the
 * deck (sl_driver_run, no files) whose point values at the cell centres are
 * brought to the data's x by the 4-point (cubic) rule of compare.c.  The
 * Jacobian of the free keys is by forward differences of forward runs
 * (optionally forked in parallel), that of the offsets analytic.
 *
 *   [fit]
 *   base     = model.deck                 # relative to the fit file's directory
 *   data     = scans.csv                  # long format: t [unit], x [unit], h [unit]
 *   # or     = scan_600.csv @ 600 s, scan_3600.csv @ 3600 s   (x, h per file)
 *   free     = film.eta, substrate.mu     # numeric deck keys, fitted in log space
 *   film.eta = 1e6 Pa s .. 1e8 Pa s       # bounds of each free key (> 0, with units)
 *   substrate.mu = 5 kPa .. 500 kPa
 *   start    = 2e6 Pa s, 20 kPa           # optional, in the order of free (default:
 *                                         #   the geometric mean of the bounds)
 *   nuisance = x_offset, h_offset, t_offset   # any of them (optional)
 *   noise    = 0.5 nm                     # optional: the data's noise (else estimated)
 *   maxiter  = 50                         # optional: iterations allowed
 *   initial  = first_scan                 # optional: the first scan is the start (its
 *                                         #   time the model's t = 0), not data; default deck
 */
#ifndef SL_FIT_H
#define SL_FIT_H

#include <stddef.h>

#define SL_FIT_MAX_FREE 8
#define SL_FIT_MAX_SCANS 64

typedef struct sl_fit sl_fit;

/* Read and check the fit file at path: its keys, the base deck (loaded once
 * with the start values), the data files (every row, every unit), and the
 * combination (each scan inside the domain with more points than free
 * parameters, times increasing, two free rate parameters need two scans).
 * Reads only; writes nothing.  SL_OK, or SL_ERR_DECK with the message
 * "FILE:LINE: what was expected, got what" (FILE the fit file or a data file;
 * no LINE for whole-file problems), SL_ERR_NOMEM, SL_ERR_LIB.  *F is NULL on
 * failure; free with sl_fit_destroy (NULL-safe, sets *F to NULL). */
int sl_fit_load(sl_fit **F, const char *path);
void sl_fit_destroy(sl_fit **F);

typedef struct sl_fit_opts {
  int quiet;   /* 1: no progress on stderr */
  int jobs;    /* forward runs at once for the Jacobian (fork), >= 1 */
  int profile; /* 1: also the chi-square profile along each free key (profile.csv) */
  int maxiter; /* iterations allowed (0: the fit file's maxiter, else 50) */
} sl_fit_opts;

/* What sl_fit_solve found (also in fit.json). */
typedef struct sl_fit_summary {
  const char *verdict; /* "converged", "at a bound", "not identifiable", "not converged" */
  int explains_data;   /* chi-square consistent with the given noise: 1; not: 0; no noise
                            given: -1 (docs/fit.md) */
  int nfree;
  double value[SL_FIT_MAX_FREE];      /* best values, SI */
  double stderr_[SL_FIT_MAX_FREE];    /* standard errors, SI (value x the error of ln value) */
  double log_stderr[SL_FIT_MAX_FREE]; /* standard errors of ln value */
  double chi2, rms_m;
  long dof, iterations, runs; /* runs: forward runs of the fit (without best/, profile) */
  double cpu_s, run_cpu_s;    /* the fit (without best/ and the profile); the mean of one
                            * forward run (run equivalents: cpu_s / run_cpu_s) */
} sl_fit_summary;

/* Fit F, then write into the directory dir (created if missing; must be empty
 * unless force; then a previous fit.json, fit.csv, fit.png and profile.csv
 * are removed first): with initial = first_scan first_scan.csv (the start the
 * runs name), fit.json, fit.csv (scan, t_s, x_m, h_data_m, h_model_m,
 * residual_m), best/ (a whole result of the best parameters at the scans'
 * times, written by the normal writer) and, with o->profile, profile.csv.
 * fit.png is drawn by the command (src/commands/fit_cmd.c).  s (may be NULL)
 * receives the summary.  Returns SL_OK for a fit that converged (whatever its
 * verdict: converged, at a bound, not identifiable), SL_ERR_SOLVER when it
 * did not converge or a forward run failed (fit.json says so and keeps the
 * last iterate), SL_ERR_EXISTS / SL_ERR_USAGE / SL_ERR_IO for the directory
 * (then nothing is written), SL_ERR_INTERRUPTED, SL_ERR_NOMEM. */
int sl_fit_solve(sl_fit *F, const char *dir, int force, const sl_fit_opts *o, sl_fit_summary *s);

/* For tests and docs.  The number of model values (data points) and of
 * fitted parameters (free keys first, then t_offset, the x offsets, the h
 * offsets); the parameter vector q in its physical form: ln of each free
 * value, then t_offset (s), x offsets (m), h offsets (m). */
long sl_fit_points(const sl_fit *F);
/* The forked difference runs of sl_fit_jacobian at once (1..256; sl_fit_solve
 * sets it from its options). */
void sl_fit_set_jobs(sl_fit *F, int jobs);
int sl_fit_params(const sl_fit *F);
/* The scans: their count, and their times (s) into t (may be NULL; at most
 * SL_FIT_MAX_SCANS values). */
int sl_fit_scans(const sl_fit *F, double *t);
/* The start q (params values) of the fit. */
void sl_fit_start(const sl_fit *F, double *q);
/* The model at q: h (m) at every data point (npoints values).  One forward
 * run.  SL_OK or the run's error. */
int sl_fit_model(sl_fit *F, const double *q, double *h);
/* The Jacobian d h_model / d q (npoints x nparams, row-major) at q as the fit
 * computes it (central = 0: forward differences of forward runs for the free
 * keys and t_offset, analytic for the offsets), or by central differences
 * with step dq (central = 1, step dq in ln value for the free keys, dq x the
 * first scan time for t_offset; the offsets stay analytic). */
int sl_fit_jacobian(sl_fit *F, const double *q, int central, double dq, double *J);

#endif
