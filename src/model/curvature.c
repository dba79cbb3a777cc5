/*
 * curvature.c - the full curvature's local operators (sl_curvature.h,
 * docs/model.md §15): p = -gamma D phi(G w), in conservative form, so that
 * sum p dx = 0 exactly (the end faces carry phi(0) = 0), and its first two
 * derivatives.  Units: SI.
 */
#include "sl_curvature.h"

#include <math.h>

#include "sl_stencil.h"

/* The scheme's face gradient of v at face j (1..n-1). */
static inline double face_grad(int order, const double *v, long j, long n, double dx)
{
  return order == 4 ? sl_stencil_face_grad4(v, j, n, dx) : (v[j] - v[j - 1]) / dx;
}

void sl_curvature_slopes(int order, const double *w, long n, double dx, double *slope)
{
  slope[0] = slope[n] = 0.0;
  for (long j = 1; j < n; j++) slope[j] = face_grad(order, w, j, n, dx);
}

/* out_i <- -gamma (q_{i+1} - q_i)/dx for the face values q_j = face(j),
 * q_0 = q_n = 0. */
#define FACE_DIVERGENCE(out, n, dx, gamma, FACE)                                                   \
  do {                                                                                             \
    double c_ = -(gamma) / (dx), qprev_ = 0.0;                                                     \
    for (long j = 1; j < (n); j++) {                                                               \
      double q_ = (FACE);                                                                          \
      (out)[j - 1] = c_ * (q_ - qprev_);                                                           \
      qprev_ = q_;                                                                                 \
    }                                                                                              \
    (out)[(n)-1] = -c_ * qprev_;                                                                   \
  } while (0)

void sl_curvature_pressure(const double *slope, long n, double dx, double gamma, double *p)
{
  FACE_DIVERGENCE(p, n, dx, gamma, slope[j] / sqrt(1.0 + slope[j] * slope[j]));
}

void sl_curvature_dpressure(int order, const double *slope, const double *v, long n, double dx,
                            double gamma, double *pv)
{
  FACE_DIVERGENCE(pv, n, dx, gamma,
                  face_grad(order, v, j, n, dx) * pow(1.0 + slope[j] * slope[j], -1.5));
}

void sl_curvature_d2pressure(int order, const double *slope, const double *a, const double *b,
                             long n, double dx, double gamma, double *out)
{
  FACE_DIVERGENCE(out, n, dx, gamma,
                  -3.0 * slope[j] * pow(1.0 + slope[j] * slope[j], -2.5) *
                      face_grad(order, a, j, n, dx) * face_grad(order, b, j, n, dx));
}
