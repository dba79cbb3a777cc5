/*
 * sl_scene.h - what a scene needs: the size of each effect the model can
 * switch (or leaves out) at the deck's output times, which switches the deck
 * can drop at [check] tolerance, what each saves, and where the model's
 * assumptions fail (`softlevel check`, src/analysis/scene.c; docs/checks.md).
 *
 * Each effect is the largest change of the surface height h over the output
 * times t > 0, in units of h2, between the scene with and without the term:
 *   elasticity          linear elastic vs linear rigid
 *   drag                coarse nonlinear runs, drag = linear vs off
 *   drag_nonlinear      coarse runs, drag = nonlinear vs linear
 *   mobility_nonlinear  coarse runs, mobility = nonlinear vs linear
 *   wall_shear          linear, wall_shear = linear vs off
 *   stokes              linear, liquid = stokes vs lubrication (deck's wall shear)
 *   curvature           coarse runs, curvature = full vs small_slope (docs/model.md §15)
 *   domain              the finite-domain (modal) linear solution vs the
 *                       infinite line (the domain's ends)
 *   grid                the deck's grid error, Richardson from three runs
 *   response_time       linear Stokes, [substrate] response = viscous (the deck's
 *                       start, else undeformed) vs instantaneous (docs/model.md §14)
 */
#ifndef SL_SCENE_H
#define SL_SCENE_H

#include <stdio.h>

#include "sl_params.h"

typedef enum {
  SL_EFFECT_ELASTICITY = 0,
  SL_EFFECT_DRAG,
  SL_EFFECT_DRAG_NONLINEAR,
  SL_EFFECT_MOBILITY_NONLINEAR,
  SL_EFFECT_WALL_SHEAR,
  SL_EFFECT_STOKES,
  SL_EFFECT_CURVATURE, /* [model] curvature */
  SL_EFFECT_DOMAIN,
  SL_EFFECT_GRID,
  /* the compressible layer against an incompressible one of the same mu;
   * reported only when [substrate] poisson < 0.5 (sl_scene_effect_shown) */
  SL_EFFECT_COMPRESSIBILITY,
  SL_EFFECT_RESPONSE_TIME, /* the layer's response time */
  SL_EFFECT_COUNT
} sl_effect_id;

typedef struct sl_effect {
  const char *name; /* JSON key: "elasticity", "drag", ... */
  double max_h2;    /* largest |change of h| over the output times t > 0, units of h2;
                       NaN: not estimated (how says why) */
  double t_s;       /* the output time of max_h2 (NaN with it) */
  int in_deck;      /* 1: the deck's model has the term (grid, domain: 1) */
  int droppable;    /* 1: max_h2 <= tolerance (grid: the deck's grid error is) */
  double saves;     /* fraction of the run's CPU time the switch saves, measured on
                       the coarse runs; NaN when none is measured (saves_how says) */
  char how[160];    /* how max_h2 was estimated */
  char saves_how[160];
} sl_effect;

#define SL_SCENE_MAX_WARN 8

typedef struct sl_scene_report {
  double tol_h2; /* p->check_tol */
  sl_effect e[SL_EFFECT_COUNT];
  long coarse_cells[3]; /* the grid's three runs (0: not run) */
  long pair_cells;      /* the grid of the nonlinear terms' run pairs */
  double wall_s, cpu_s; /* wall and CPU time of the whole assessment, s */
  int nwarn;
  char warn[SL_SCENE_MAX_WARN][480]; /* each a sentence, without "warning: " */
} sl_scene_report;

/* 1 if effect k belongs in p's report (the printers skip the others):
 * every effect, except compressibility when p->poisson is 0.5. */
int sl_scene_effect_shown(const sl_params *p, int k);

/* Assess the scene of the deck p (loaded and checked, sl_initial_check).
 * Runs the linear solutions (a sharp-step start only: other starts get NaN
 * and a sentence for the linear effects) and up to seven short coarse runs
 * in-process (no files).  Returns SL_OK, or SL_ERR_NOMEM / SL_ERR_INTERRUPTED;
 * a solution that fails makes its effect NaN with the reason in how. */
int sl_scene_assess(const sl_params *p, sl_scene_report *r);

/* The report as a table for a person, with its warnings ("warning: ..."). */
void sl_scene_print(FILE *f, const sl_params *p, const sl_scene_report *r);

/* The report as one JSON object: {"deck", "tolerance_h2", "h2_m", "wall_s", "cpu_s",
 * "grid_cells", "pair_cells", "effects": {name: {"max_h2", "nm", "t_s", "in_deck",
 * "droppable", "saves", "saves_how", "how"}}, "warnings": [...]}; numbers that
 * were not estimated are null.  Returns SL_OK or SL_ERR_NOMEM / SL_ERR_IO. */
int sl_scene_print_json(FILE *f, const sl_params *p, const sl_scene_report *r);

#endif
