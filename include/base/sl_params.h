/*
 * sl_params.h - the effective parameters of one run, in SI units.
 *
 * Filled by the deck module (sl_deck_load) and read by every module below it;
 * nothing downstream modifies it.  All lengths in m, times in s, pressures and
 * moduli in Pa, surface tension in N/m, viscosity in Pa s.
 *
 * A few hundred bytes of scalars: the output times and the three paths are
 * read-only pointers into storage someone else owns, so a copy (q = *p, the
 * usual way to change a field for one run) shares them safely and nothing
 * needs freeing.  sl_deck_load points them into storage the deck module keeps
 * for the process (sl_deck.h: sl_deck_release); a caller filling an sl_params
 * by hand points them at its own arrays or string literals, which must
 * outlive every copy.
 */
#ifndef SL_PARAMS_H
#define SL_PARAMS_H

#include <math.h>
#include <stddef.h>

#define SL_MAX_OUTPUTS 1000
/* The bytes of a path (deck_path, initial_file, from_dir), its NUL included:
 * the deck refuses longer ones. */
#define SL_PATH_CAP ((size_t)4096)
/* An integer deck key given as "auto" ([solver] prec_band). */
#define SL_INT_AUTO (-1)
#define SL_VERSION "0.3.3"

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

/* The layer's response time (docs/model.md §14): [substrate] response and
 * [initial] layer, in the deck's order of choices. */
typedef enum {
  SL_RESPONSE_INSTANTANEOUS = 0, /* the paper: the layer follows the pressure at once */
  SL_RESPONSE_VISCOUS = 1        /* the liquid's viscous stresses on the moving solid kept */
} sl_response;
typedef enum {
  SL_LAYER_RELAXED = 0,   /* at t = 0 in equilibrium with the initial pressure */
  SL_LAYER_UNDEFORMED = 1 /* delta = u_s = 0 at t = 0 (response = viscous only) */
} sl_layer_start;
/* The screening x(X), X = sigma h0, of the linear wall shear's amplitude (docs/model.md §13,
 * sl_green_shear_screened): the default, and two forms to compare it with. */
typedef enum {
  SL_SHEAR_SCREEN_QUARTIC = 0,   /* X/(1 + X^4) */
  SL_SHEAR_SCREEN_QUADRATIC = 1, /* X/(1 + X^2) */
  SL_SHEAR_SCREEN_STOKES = 2     /* r1 = X cosh X/(cosh^2 X + X^2), the Stokes factor */
} sl_shear_screening;
/* The capillary pressure's curvature (docs/model.md §15). */
typedef enum {
  SL_CURVATURE_SMALL_SLOPE = 0, /* the paper: p = -gamma h'' */
  SL_CURVATURE_FULL = 1         /* p = -gamma (h'/sqrt(1 + h'^2))' */
} sl_curvature;

typedef struct sl_params {
  const char *deck_path; /* the deck file as given on the command line ("" if none) */

  /* [film] */
  double h1;    /* m, liquid thickness on the thin side (x < x_step); with a profile
                   or a restart, the far fields the deck's checks and h0 use */
  double h2;    /* m, step height; thick side is h1 + h2 */
  double gamma; /* N/m, liquid-air surface tension */
  double eta;   /* Pa s, viscosity */

  /* [substrate] */
  sl_substrate substrate;
  double mu;      /* Pa, shear modulus (E/3 when E was given); 0 when rigid */
  double s0;      /* m, elastic layer thickness; 0 when rigid */
  double poisson; /* Poisson's ratio nu of the layer, [0, 1/2]; 1/2 (the default):
                     incompressible, the paper (docs/model.md §4) */

  /* [model] */
  sl_mobility mobility;
  sl_drag drag;
  sl_liquid liquid;
  sl_wall_shear wall_shear;
  sl_shear_screening shear_screening; /* the wall shear's screening (with wall_shear only) */
  sl_curvature curvature; /* [model] curvature */

  /* [initial] (sl_initial.h) */
  sl_initial_shape initial;
  double x_step;            /* m, step position (step, smooth_step, restart's observables) */
  double width;             /* m, smooth_step's tanh width; NaN otherwise */
  const char *initial_file; /* profile: the CSV, resolved against the deck's directory;
                               "" otherwise */
  const char *from_dir;     /* restart: the result directory, resolved likewise; "" otherwise */
  double from_time;         /* s, restart: the output time to continue from; NaN: the last
                             complete one */

  /* [grid] */
  double xmin, xmax; /* m */
  long cells;
  int order;        /* 2 or 4: the finite-volume scheme (sl_stencil.h) */
  int layer_refine; /* order 4 from a step: the initial layer's refinement, 1 = none (driver.c) */

  /* [time] */
  size_t n_outputs;    /* at most SL_MAX_OUTPUTS */
  const double *t_out; /* n_outputs times, s, strictly increasing, > 0 (NULL if none) */
  /* series.csv-only times (no profile): series_count log-spaced times from
   * series_first to series_last (s, both included; sl_params_series_time);
   * series_count = 0 (series_first, series_last NaN): none */
  double series_first, series_last;
  long series_count;

  /* [solver] */
  double rtol;      /* relative tolerance: the deck's number, or with rtol_auto the
                    grid's (sl_grid_error_auto_rtol) */
  int rtol_auto;    /* 1: [solver] rtol = auto (the default) */
  double accuracy;  /* in units of h2: [solver] accuracy, the error the run must meet
                      (sl_accuracy.h chooses cells and rtol); NaN: none */
  int planned;      /* 1: cells and rtol were chosen for accuracy (sl_accuracy_plan);
                      the effective deck then lists them, and accuracy as a comment */
  double atol;      /* m, absolute tolerance on Delta */
  int maxl;         /* Krylov subspace size */
  double epslin;    /* CVodeSetEpsLin: Krylov tolerance factor */
  int prec_band;    /* half bandwidth of the elastic part of the preconditioner, or
                      SL_INT_AUTO: chosen for the grid (sl_precond_band) */
  long max_steps;   /* CVODE steps allowed between two outputs */
  double inner_tol; /* relative tolerance of the drag mass-operator solve */
  int jtimes_dq;    /* 1: CVODE's difference-quotient J v; 0: sl_film_jtimes */

  /* [check] */
  double check_tol; /* in units of h2: `check` calls an effect below it droppable */

  /* the layer's response time (docs/model.md §14; linear Stokes only) */
  sl_response response; /* [substrate] response */
  sl_layer_start layer; /* [initial] layer: the deck's default is undeformed with viscous */
} sl_params;

/* Derived quantities. */
static inline double sl_params_h0(const sl_params *p) { return p->h1 + 0.5 * p->h2; }

/* The derived scales of the film, one owner each.  The products keep the order
 * in which the sites that used to spell them out wrote them (floating point:
 * a change of order changes the last bit, and with it rtol = auto and the
 * series), so the levelling width is 0.53 (T)^(1/4), not built on the rate. */

/* The capillary rate gamma h0^3/eta, m^4/s: the film's levelling speed. */
static inline double sl_params_capillary_rate(const sl_params *p)
{
  double h0 = sl_params_h0(p);
  return p->gamma * h0 * h0 * h0 / p->eta;
}

/* The levelling scale T = gamma h0^3 t/eta at time t (s), m^4: series.csv's
 * T_m4, the variable the rigid-substrate step levels in (w ~ T^(1/4)). */
static inline double sl_params_levelling_T(const sl_params *p, double t)
{
  double h0 = sl_params_h0(p);
  return p->gamma * h0 * h0 * h0 * t / p->eta;
}

/* The levelling width at time t (s), w = 0.53 (gamma h0^3 t/eta)^(1/4), m:
 * the self-similar width of a levelling step on a rigid substrate
 * (docs/model.md §6).  On an elastic one the substrate slows the short waves,
 * so the excess thickness Delta is no wider than this at early times.  The
 * deck's warnings, rtol = auto (sl_grid_error.h) and the accuracy planner
 * measure the cells by it. */
static inline double sl_params_levelling_width(const sl_params *p, double t)
{
  return 0.53 * pow(sl_params_levelling_T(p, t), 0.25);
}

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

/* The shear modulus mu = E/(2 (1 + nu)) of a layer of Young's modulus E (Pa)
 * and Poisson's ratio nu: E/3 for the incompressible layer (2 (1 + 0.5) = 3
 * exactly, so the value is E/3's to the bit). */
static inline double sl_params_shear_modulus(double E, double nu) { return E / (2.0 * (1.0 + nu)); }

/* The elastic range l_e = (gamma s0^3 / (3 mu))^(1/4), m: the length over
 * which the layer spreads a point load (docs/model.md §4); 0 on a rigid substrate. */
static inline double sl_params_elastic_range(const sl_params *p)
{
  if (p->substrate == SL_SUBSTRATE_RIGID || !(p->mu > 0)) return 0.0;
  return pow(p->gamma * p->s0 * p->s0 * p->s0 / (3.0 * p->mu), 0.25);
}

#endif
