/*
 * stencil.c - the finite-volume stencils of each order (see sl_stencil.h).
 */
#include "sl_stencil.h"

#include <stdlib.h>
#include <string.h>

double sl_stencil_laplacian_symbol(int order, long m, long n, double dx)
{
  if (order == 4) {
    double th = M_PI * (double)m / (double)n;
    return (30.0 - 32.0 * cos(th) + 2.0 * cos(2.0 * th)) / (12.0 * dx * dx);
  }
  double s = (2.0 / dx) * sin(M_PI * (double)m / (2.0 * (double)n));
  return s * s;
}

void sl_stencil_laplacian(int order, const double *v, double *out, long n, double dx)
{
  if (order == 4) {
    double c = 1.0 / (12.0 * dx * dx);
    for (long i = 0; i < n; i++) {
      if (i >= 2 && i < n - 2) {
        out[i] = c * (-v[i - 2] + 16.0 * (v[i - 1] + v[i + 1]) - 30.0 * v[i] - v[i + 2]);
        continue;
      }
      double vm2 = v[sl_stencil_mirror(i - 2, n)], vm1 = v[sl_stencil_mirror(i - 1, n)];
      double vp1 = v[sl_stencil_mirror(i + 1, n)], vp2 = v[sl_stencil_mirror(i + 2, n)];
      out[i] = c * (-vm2 + 16.0 * (vm1 + vp1) - 30.0 * v[i] - vp2);
    }
    return;
  }
  double c = 1.0 / (dx * dx);
  out[0] = c * (v[1] - v[0]);
  for (long i = 1; i < n - 1; i++) out[i] = c * (v[i - 1] - 2.0 * v[i] + v[i + 1]);
  out[n - 1] = c * (v[n - 2] - v[n - 1]);
}

/* out_i = v_i + s (v_{i-1} - 2 v_i + v_{i+1}), mirror ends (odd: v_{-1} =
 * -v_0, v_n = -v_{n-1}), in place allowed. */
static void second_difference_add(const double *v, double *out, long n, double s, double sign)
{
  double prev = sign * v[0]; /* v_{-1} */
  for (long i = 0; i < n; i++) {
    double vi = v[i], next = i + 1 < n ? v[i + 1] : sign * v[n - 1];
    out[i] = vi + s * (prev - 2.0 * vi + next);
    prev = vi;
  }
}

void sl_stencil_to_points(int order, const double *avg, double *pt, long n)
{
  if (order == 4)
    second_difference_add(avg, pt, n, -1.0 / 24.0, 1.0);
  else if (pt != avg)
    memcpy(pt, avg, (size_t)n * sizeof(double));
}

void sl_stencil_to_points_odd(int order, const double *avg, double *pt, long n)
{
  if (order == 4)
    second_difference_add(avg, pt, n, -1.0 / 24.0, -1.0);
  else if (pt != avg)
    memcpy(pt, avg, (size_t)n * sizeof(double));
}

/* The exact inverse of sl_stencil_to_points at order 4: the tridiagonal
 * system (26 v_i - v_{i-1} - v_{i+1})/24 = pt_i (mirror ends: 25 on the
 * diagonal of the end rows), strictly diagonally dominant, by the Thomas
 * algorithm; c holds the eliminated super-diagonal. */
int sl_stencil_to_averages(int order, const double *pt, double *avg, long n)
{
  if (order != 4) {
    if (avg != pt) memcpy(avg, pt, (size_t)n * sizeof(double));
    return 0;
  }
  double *c = malloc((size_t)n * sizeof *c);
  if (!c) return -1;
  const double off = -1.0 / 24.0;
  double diag = 25.0 / 24.0;
  c[0] = off / diag;
  avg[0] = pt[0] / diag;
  for (long i = 1; i < n; i++) {
    double d = (i == n - 1 ? 25.0 / 24.0 : 26.0 / 24.0) - off * c[i - 1];
    c[i] = off / d;
    avg[i] = (pt[i] - off * avg[i - 1]) / d;
  }
  for (long i = n - 2; i >= 0; i--) avg[i] -= c[i] * avg[i + 1];
  free(c);
  return 0;
}
