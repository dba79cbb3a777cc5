/*
 * initial_warn.c - warnings about a measured start (sl_initial.h,
 * sl_initial_warn): a profile noisy at the scale of the grid.
 *
 * A levelling step, however measured, has a few local extrema on the grid
 * (the step's corners, the layer's dip and bump); scan noise resolved by the
 * cells makes one every few cells.  The t = 0 dip and bump of series.csv,
 * and the early ones, then sit on the noise (the AFM example's x_dip at
 * -11.85 um from a step at 0.5 um), and the noise levels first, at the grid's
 * own rate.  Counted on the thickness Delta of sl_initial_state, with
 * changes below 1e-9 of its range ignored (round-off and flat plateaus).
 */
#include "sl_initial.h"

#include <math.h>
#include <stdlib.h>

#include "sl_error.h"
#include "sl_text.h"

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int sl_initial_noise(const sl_params *p, long *extrema, double *jump_m)
{
  *extrema = 0;
  *jump_m = 0.0;
  if (p->initial != SL_INITIAL_PROFILE) return SL_OK;
  sl_grid *g = NULL;
  SL_TRY(sl_grid_create(&g, p->cells, p->xmin, p->xmax));
  long n = p->cells;
  double *D = malloc((size_t)n * sizeof *D), t0;
  int rc = D ? sl_initial_state(p, g, D, &t0, NULL) : SL_SET(SL_ERR_NOMEM, "out of memory");
  if (rc == SL_OK) {
    double lo = INFINITY, hi = -INFINITY;
    for (long i = 0; i < n; i++) lo = fmin(lo, D[i]), hi = fmax(hi, D[i]);
    double eps = 1e-9 * (hi - lo);
    int last = 0; /* the sign of the last change larger than eps */
    for (long i = 1; i < n; i++) {
      double d = D[i] - D[i - 1];
      if (fabs(d) <= eps) continue;
      int s = d > 0 ? 1 : -1;
      if (last && s != last) (*extrema)++;
      last = s;
    }
    /* the typical cell-to-cell roughness: the median |D_i - (D_i-1 + D_i+1)/2|
     * (the step's own few cells do not move a median) */
    long m = 0;
    for (long i = 1; i + 1 < n; i++) D[m++] = fabs(D[i] - 0.5 * (D[i - 1] + D[i + 1]));
    if (m > 0) {
      qsort(D, (size_t)m, sizeof *D, cmp_double);
      *jump_m = D[m / 2];
    }
  }
  free(D);
  sl_grid_destroy(&g);
  return rc;
}

int sl_initial_warn(FILE *f, const sl_params *p)
{
  long ext;
  double jump;
  if (sl_initial_noise(p, &ext, &jump) < 0) return 0; /* sl_initial_check reports it */
  if (ext <= SL_INITIAL_NOISY_EXTREMA) return 0;
  char file[SL_TEXT_CAP(SL_PATH_CAP)];
  sl_text_printable(file, sizeof file, p->initial_file);
  fprintf(f,
          "warning: [initial] file %s: the profile has %ld local extrema on the %ld cells (a "
          "levelling step has a few): it is noisy at the scale of the grid (typically %.3g nm "
          "from cell to cell), so the early dip and bump (series.csv) sit on the noise, which "
          "levels first; smooth the scan\n",
          file, ext, p->cells, jump * 1e9);
  return 1;
}
