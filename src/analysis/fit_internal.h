/*
 * fit_internal.h - what the three files of the fit share (src/analysis/fit.c
 * says what is computed; fit_input.c reads the fit file and the data,
 * fit_output.c writes fit.json, fit.csv, best/ and profile.csv and judges).
 * Private to src/analysis/.
 */
#ifndef FIT_INTERNAL_H
#define FIT_INTERNAL_H

#include <gsl/gsl_vector.h>

#include "sl_fit.h"
#include "sl_params.h"

#define PATH_CAP 4096
#define FD_STEP 1e-5    /* forward-difference step in ln v (and x t_0 in T) */
#define RCOND_MIN 1e-10 /* of the unit-column Jacobian: below, J^T J is singular */
#define CORR_MAX 0.99
#define XS 1e-7 /* m per unit of u: x offsets */
#define HS 1e-9 /* m per unit of u: h offsets */

typedef struct {
  char section[32], key[64], unit[32]; /* unit: the key's SI unit ("" dimensionless) */
  double lo, hi, start;                /* SI */
  int line, bounds_line, has_start;
} free_key;

typedef struct {
  double t;      /* s, the data's time */
  long first, n; /* its points: first .. first + n - 1 */
  int file;      /* index into files */
} scan;

struct sl_fit {
  char path[PATH_CAP], base[PATH_CAP];
  int base_line, data_line, free_line, nuis_line, start_line, noise_line, maxiter_line;
  int maxiter;                     /* [fit] maxiter (0: the default) */
  int first_scan, initial_line;    /* [fit] initial = first_scan: the first scan is the start */
  double t_shift;                  /* s: its time (the model's t = 0), else 0 */
  char initial_tmp[PATH_CAP];      /* the profile CSV made of it (removed by sl_fit_destroy) */
  char initial_set[PATH_CAP + 32]; /* "initial.file=..." */
  char files[SL_FIT_MAX_SCANS][PATH_CAP];
  int nfiles;
  int nfree;
  free_key fk[SL_FIT_MAX_FREE];
  int xoff, hoff, toff;
  double noise; /* m; NaN: estimated */
  int nscan;
  scan sc[SL_FIT_MAX_SCANS];
  long npt, cap; /* points, and room for them */
  double *x, *h; /* m */
  long *line;    /* file line of each point */
  int *sk;       /* its scan */
  /* the parameter layout */
  int np, i_t, i_x, i_h; /* np parameters; first index of T, X_k, H_k (-1: none) */
  /* deck state */
  sl_params *p; /* work deck (the last evaluation's) */
  long cells;
  double xmin, xmax, dx;
  double *hout;  /* nscan x cells */
  double *t_out; /* nscan: the work deck's output times (p->t_out points here) */
  /* the cache of the last evaluation */
  double *cq, *cm, *cs; /* q, model, slope dm/dx */
  int cvalid;
  double *jq; /* n x np: dm/dq at jq_q */
  double *jq_q;
  int jvalid;
  double *tmp;
  long runs;
  int jobs;
  int rc; /* the error of a failed evaluation inside GSL's callbacks */
  int quiet;
  double run_cpu_s; /* the mean CPU time of one forward run (the serial ones) */
  double run_cpu_sum;
  long run_cpu_n;
};

#define SIG_DEFAULT 1e-9 /* m: the residuals' unit when no noise is given */

typedef struct {
  sl_fit *F;
  double sig; /* m: the residuals' unit */
  const sl_fit_opts *o;
  int fixed; /* profile: the index of a free key held at fixed_q (-1: none) */
  double fixed_q;
  double *q, *dqdu, *ufull; /* np each */
} problem;

typedef struct {
  double *cov, *corr; /* np x np */
  double rcond;
  int singular, zero_col;
} errors;

typedef struct {
  const char *verdict, *reason, *stop;
  int converged;
  long iterations;
  double rss, s2, chi2, noise, cpu_s, wall_s; /* cpu_s, wall_s: everything, best/ included */
  long fit_runs;    /* the runs of the fit itself (minimisation and its last Jacobian) */
  double fit_cpu_s; /* and their CPU time */
  long dof;
  errors E;
  char reason_buf[1024], reason_full[1600];
  int explains; /* chi-square within dof + 5 sqrt(2 dof): 1; above: 0; no noise given: -1 */
} outcome;

/* fit.c */
/* The --set strings of q's free keys into sets (buf: their text), and with
 * initial = first_scan the two that start the run from it; their count. */
int fit_make_sets(const sl_fit *F, const double *q, char (*buf)[128], const char **sets);
int fit_deck_at(const sl_fit *F, const double *q, sl_params *p);
int fit_eval_cached(sl_fit *F, const double *q);
double fit_rss(const sl_fit *F);
int fit_minimise(problem *P, double *q, int maxiter, long *iters, int *conv, const char **why);

/* fit_output.c */
int fit_write_json(const sl_fit *F, const char *dir, const double *q, const outcome *R);
int fit_write_csv(const sl_fit *F, const char *dir);
int fit_write_best(sl_fit *F, const char *dir, const double *q);
int fit_write_profile(sl_fit *F, const char *dir, const double *qbest, const outcome *R,
                      const sl_fit_opts *o);
void fit_judge(const sl_fit *F, const double *q, outcome *R);

/* fit_input.c and fit_data.c: the fit file's reader (raw texts kept until
 * the free list decides what they mean) and the helpers both use. */
typedef struct {
  sl_fit *F;
  FILE *f;
  int line;
  int err;
  char msg[2048];
  /* raw texts kept until the end (the free list decides what they mean) */
  char data[8192];
  char start[2048];
  struct {
    char name[96], text[512];
    int line;
  } bounds[SL_FIT_MAX_FREE * 2];
  int nbounds;
} reader;

void fit_rfail(reader *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
char *fit_trim(char *s);                   /* blanks off both ends, in place */
int fit_split(char *s, char **f, int max); /* at commas, trimmed; max + 1: more */
int fit_resolve(char *out, size_t cap, const char *ref, const char *path); /* against ref's dir */
int fit_read_all_data(sl_fit *F, reader *r); /* fit_data.c: every scan */

/* fit_model.c: the Jacobian dm/dq at q (n points x np, row-major) by
 * forward (central: central) differences of relative step step, its columns
 * forked F->jobs at a time; SL_OK or the error of a run. */
int fit_jacobian_q(sl_fit *F, const double *q, int central, double step, double *J);

#endif
