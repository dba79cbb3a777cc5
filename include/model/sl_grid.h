/*
 * sl_grid.h - the finite-volume grid.
 *
 * N cells of width dx = (xmax - xmin)/N on [xmin, xmax]; cell i spans
 * [xmin + i dx, xmin + (i+1) dx] with centre x[i] = xmin + (i + 1/2) dx.
 * Faces j = 0..N, face j at xmin + j dx; the two end faces carry no flux.
 */
#ifndef SL_GRID_H
#define SL_GRID_H

typedef struct sl_grid {
  long n;                /* cells */
  double xmin, xmax, dx; /* m */
  double *x;             /* m, cell centres, n values (owned) */
} sl_grid;

/* Allocates *g.  Fails (SL_ERR_INVALID) unless n >= 2 and xmin < xmax. */
int sl_grid_create(sl_grid **g, long n, double xmin, double xmax);
/* x[i] <- the centre of cell i (n values): the values g->x holds. */
void sl_grid_centres(const sl_grid *g, double *x);
/* Frees g->x (then NULL) for an owner that forms the centres with
 * sl_grid_centres where it needs them (a run, between its output times). */
void sl_grid_drop_centres(sl_grid *g);
void sl_grid_destroy(sl_grid **g);

#endif
