/*
 * grid.c - cell-centred finite-volume grid (see sl_grid.h).
 */
#include "sl_grid.h"

#include <stdlib.h>

#include "sl_error.h"

int sl_grid_create(sl_grid **g, long n, double xmin, double xmax)
{
  if (!g || n < 2 || !(xmin < xmax))
    SL_ERROR(SL_ERR_INVALID, "grid needs at least 2 cells and xmin < xmax");
  sl_grid *q = calloc(1, sizeof *q);
  if (!q) SL_ERROR(SL_ERR_NOMEM, "out of memory for the grid");
  q->x = malloc((size_t)n * sizeof *q->x);
  if (!q->x) {
    free(q);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for %ld cell centres", n);
  }
  q->n = n;
  q->xmin = xmin;
  q->xmax = xmax;
  q->dx = (xmax - xmin) / (double)n;
  sl_grid_centres(q, q->x);
  *g = q;
  return SL_OK;
}

void sl_grid_centres(const sl_grid *g, double *x)
{
  for (long i = 0; i < g->n; i++) x[i] = g->xmin + ((double)i + 0.5) * g->dx;
}

void sl_grid_drop_centres(sl_grid *g)
{
  free(g->x);
  g->x = NULL;
}

void sl_grid_destroy(sl_grid **g)
{
  if (!g || !*g) return;
  free((*g)->x);
  free(*g);
  *g = NULL;
}
