/*
 * sl_params.h - the effective parameters of one run, in SI units.
 *
 * Filled by the deck module (sl_deck_load) and read by every module below it;
 * nothing downstream modifies it.  All lengths in m, times in s, pressures and
 * moduli in Pa, surface tension in N/m, viscosity in Pa s.
 */
#ifndef SL_PARAMS_H
#define SL_PARAMS_H

#include <math.h>
#include <stddef.h>

#define SL_MAX_OUTPUTS 1000
#define SL_VERSION "0.2.0"

typedef enum { SL_SUBSTRATE_ELASTIC = 0, SL_SUBSTRATE_RIGID = 1 } sl_substrate;
typedef enum { SL_MOBILITY_NONLINEAR = 0, SL_MOBILITY_LINEAR = 1 } sl_mobility;
typedef enum {
  SL_DRAG_NONLINEAR = 0, /* (h0 + Delta) du_s/dt */
  SL_DRAG_LINEAR = 1,    /* h0 du_s/dt */
  SL_DRAG_OFF = 2
} sl_drag;
typedef enum { SL_LIQUID_LUBRICATION = 0, SL_LIQUID_STOKES = 1 } sl_liquid;
/* [initial] shape, in the deck's order of choices */
typedef enum {
  SL_INITIAL_STEP = 0,        /* sharp step at x_step */
  SL_INITIAL_SMOOTH_STEP = 1, /* h1 + (h2/2)(1 + tanh((x - x_step)/width)) */
  SL_INITIAL_PROFILE = 2,     /* a CSV profile (sl_initial.h) */
  SL_INITIAL_RESTART = 3      /* a result directory's state */
} sl_initial_shape;

/* The liquid's shear traction on the solid (docs/model.md §11, §13). */
typedef enum {
  SL_WALL_SHEAR_OFF = 0,      /* the paper: the solid feels the pressure only */
  SL_WALL_SHEAR_LINEAR = 1,   /* tau = -h0 dp/dx */
  SL_WALL_SHEAR_NONLINEAR = 2 /* tau = -(h0 + Delta) dp/dx */
} sl_wall_shear;

typedef struct sl_params {
  char deck_path[4096]; /* the deck file as given on the command line */

  /* [film] */
  double h1;    /* m, liquid thickness on the thin side (x < x_step); with a profile
                   or a restart, the far fields the deck's checks and h0 use */
  double h2;    /* m, step height; thick side is h1 + h2 */
  double gamma; /* N/m, liquid-air surface tension */
  double eta;   /* Pa s, viscosity */

  /* [substrate] */
  sl_substrate substrate;
  double mu; /* Pa, shear modulus (E/3 when E was given); 0 when rigid */
  double s0; /* m, elastic layer thickness; 0 when rigid */

  /* [model] */
  sl_mobility mobility;
  sl_drag drag;
  sl_liquid liquid;
  sl_wall_shear wall_shear;

  /* [initial] (sl_initial.h) */
  sl_initial_shape initial;
  double x_step;          /* m, step position (step, smooth_step, restart's observables) */
  double width;           /* m, smooth_step's tanh width; NaN otherwise */
  char initial_file[4096];/* profile: the CSV, resolved against the deck's directory */
  char from_dir[4096];    /* restart: the result directory, resolved likewise */
  double from_time;       /* s, restart: the output time to continue from; NaN: the last
                             complete one */

  /* [grid] */
  double xmin, xmax; /* m */
  long cells;
  int order;         /* 2 or 4: the finite-volume scheme (sl_stencil.h) */
  int layer_refine;  /* order 4 from a step: the initial layer's refinement, 1 = none (driver.c) */

  /* [time] */
  size_t n_outputs;
  double t_out[SL_MAX_OUTPUTS]; /* s, strictly increasing, > 0 */
  /* series.csv-only times (no profile): series_count log-spaced times from
   * series_first to series_last (s, both included; sl_params_series_time);
   * series_count = 0 (series_first, series_last NaN): none */
  double series_first, series_last;
  long series_count;

  /* [solver] */
  double rtol;   /* relative tolerance: the deck's number, or with rtol_auto the
                    grid's (sl_deck_auto_rtol) */
  int rtol_auto; /* 1: [solver] rtol = auto (the default) */
  double accuracy; /* in units of h2: [solver] accuracy, the error the run must meet
                      (sl_accuracy.h chooses cells and rtol); NaN: none */
  int planned;     /* 1: cells and rtol were chosen for accuracy (sl_accuracy_plan);
                      the effective deck then lists them, and accuracy as a comment */
  double atol;   /* m, absolute tolerance on Delta */
  int maxl;      /* Krylov subspace size */
  double epslin; /* CVodeSetEpsLin: Krylov tolerance factor */
  int prec_band; /* half bandwidth of the elastic part of the preconditioner */
  long max_steps;/* CVODE steps allowed between two outputs */
  double inner_tol; /* relative tolerance of the drag mass-operator solve */
  int jtimes_dq;    /* 1: CVODE's difference-quotient J v; 0: sl_film_jtimes */

  /* [check] */
  double check_tol; /* in units of h2: `check` calls an effect below it droppable */
} sl_params;

/* Derived quantities. */
static inline double sl_params_h0(const sl_params *p) { return p->h1 + 0.5 * p->h2; }

/* The order of the spatial discretisation, [grid] order: 2 or 4. */
static inline int sl_params_order(const sl_params *p) { return p->order == 4 ? 4 : 2; }

/* The k-th (0 <= k < series_count) series.csv-only time, s. */
static inline double sl_params_series_time(const sl_params *p, long k)
{
  if (k <= 0) return p->series_first;
  if (k >= p->series_count - 1) return p->series_last;
  double la = log(p->series_first), lb = log(p->series_last);
  return exp(la + (lb - la) * (double)k / (double)(p->series_count - 1));
}

/* The elastic range l_e = (gamma s0^3 / (3 mu))^(1/4), m: the length over
 * which the layer spreads a point load (docs/model.md §4); 0 on a rigid substrate. */
static inline double sl_params_elastic_range(const sl_params *p)
{
  if (p->substrate == SL_SUBSTRATE_RIGID || !(p->mu > 0)) return 0.0;
  return pow(p->gamma * p->s0 * p->s0 * p->s0 / (3.0 * p->mu), 0.25);
}

#endif
