/*
 * scene_internal.h - what scene.c and scene_linear.c share (sl_scene.h is
 * the module's interface; scene.c's banner says how each effect is sized).
 */
#ifndef SCENE_INTERNAL_H
#define SCENE_INTERNAL_H

#include "sl_params.h"
#include "sl_scene.h"

/* assumption thresholds (docs/checks.md) */
#define LUB_LIMIT 0.3   /* h0 / w(t1) */
#define DELTA_LIMIT 0.3 /* max|delta| / h1 */
#define SLOPE_LIMIT 0.3 /* max|dh/dx| at t1 */

/* One warning sentence; fmt takes exactly three doubles. */
void scene_warn(sl_scene_report *r, const char *fmt, double a, double b, double c);

/* e is not estimated, for the reason why. */
void scene_not_estimated(sl_effect *e, const char *why);

/* max over p's output times and the n points of |a - b| / h2 (a and b hold
 * n values per output time), and in *t its time. */
double scene_max_diff(const sl_params *p, long n, const double *a, const double *b, double *t);

/* The grid row's runs on a cut of the deck's domain around the step
 * (scene.c's banner: "Grid"): in: quanta, the cells of the coarsest grid run
 * over the deck's domain (0: no cut asked); out: lo and hi of those cells
 * off the left and right ends (0 and 0: no cut), moved_h2 how much the cut
 * moves h (the linear solutions; NaN without a cut). */
typedef struct {
  long quanta, lo, hi;
  double moved_h2;
} scene_cut;

/* The rows that linear solutions size (elasticity, wall shear, Stokes, the
 * response time, the domain's ends), the warnings of the deck's own linear
 * solution and the grid runs' cut (scene_linear.c). */
int scene_assess_linear(const sl_params *p, sl_scene_report *r, scene_cut *cut);

#endif
