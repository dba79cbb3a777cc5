/*
 * sl_stencil.h - the finite-volume stencils of each order ([grid] order),
 * their symbols and their width: the one owner of these facts.
 *
 * The unknowns are cell averages v_i (cell i = [x_i - dx/2, x_i + dx/2]).
 * The flux is a point value at a face, so the scheme is conservative for
 * any order: d/dt v_i = -(q_{i+1/2} - q_{i-1/2})/dx exactly.  The ends are
 * mirrors (no flux, v_{-1-k} = v_k, v_{N+k} = v_{N-1-k}), which makes every
 * operator below diagonal in the cosine basis of the even extension (mode
 * m: lambda_m = pi m/(xmax - xmin), theta = pi m/N = lambda_m dx).
 *
 * Order 2: face value (v_{j-1} + v_j)/2, face gradient (v_j - v_{j-1})/dx,
 *   Laplacian (v_{i-1} - 2 v_i + v_{i+1})/dx^2; symbol of -Laplacian
 *   (4/dx^2) sin^2(theta/2) = lambda^2 (1 - theta^2/12 + ...).
 * Order 4 (derivation: a smooth f with cell averages fbar; Taylor series
 *   about the face give, for the face value and the face derivative,
 *   f(x_j) = (-fbar_{j-2} + 7 fbar_{j-1} + 7 fbar_j - fbar_{j+1})/12 + O(dx^4),
 *   f'(x_j) = (fbar_{j-2} - 15 fbar_{j-1} + 15 fbar_j - fbar_{j+1})/(12 dx) + O(dx^4),
 *   with face j between cells j-1 and j.  The face-to-cell difference D of
 *   the face derivative is the exact cell average of f'' up to O(dx^4):
 *   (-fbar_{i-2} + 16 fbar_{i-1} - 30 fbar_i + 16 fbar_{i+1} - fbar_{i+2})/(12 dx^2),
 *   symbol of -Laplacian (30 - 32 cos theta + 2 cos 2 theta)/(12 dx^2)
 *   = lambda^2 (1 - theta^4/90 + ...).
 *   Point values at the centres: f(x_i) = fbar_i - (fbar_{i-1} - 2 fbar_i +
 *   fbar_{i+1})/24 + O(dx^4), and back, fbar_i = f_i + (f_{i-1} - 2 f_i +
 *   f_{i+1})/24 + O(dx^4).  Cell averages of a cosine mode are its point
 *   values times sinc(theta/2) = sin(theta/2)/(theta/2).
 *
 * The linearised film operator D mob G (Laplacian) reaches cells i - w .. i + w
 * with w = sl_stencil_half_width(order): 2 (order 2), 4 (order 4: the
 * 4-point gradient of the 5-point Laplacian).
 */
#ifndef SL_STENCIL_H
#define SL_STENCIL_H

#include <math.h>

/* Half bandwidth of the linearised local film operator. */
static inline int sl_stencil_half_width(int order) { return order == 4 ? 4 : 2; }

/* Mirror index of i into 0..n-1 (for |i| < n beyond the ends). */
static inline long sl_stencil_mirror(long i, long n)
{
  return i < 0 ? -1 - i : i >= n ? 2 * n - 1 - i : i;
}

/* Fourth-order face value and face derivative at face j (1..n-1) between
 * cells j-1 and j, mirror ends. */
static inline double sl_stencil_face_value4(const double *v, long j, long n)
{
  return (-v[sl_stencil_mirror(j - 2, n)] + 7.0 * (v[j - 1] + v[j]) -
          v[sl_stencil_mirror(j + 1, n)]) /
         12.0;
}
static inline double sl_stencil_face_grad4(const double *v, long j, long n, double dx)
{
  return (v[sl_stencil_mirror(j - 2, n)] - v[sl_stencil_mirror(j + 1, n)] +
          15.0 * (v[j] - v[j - 1])) /
         (12.0 * dx);
}

/* The same arithmetic inside, 2 <= j <= n - 2 (no mirror, no index tests:
 * for loops over the interior faces): the face value, and the face
 * derivative's numerator, 12 dx times sl_stencil_face_grad4. */
static inline double sl_stencil_face_value4_in(const double *v, long j)
{
  return (-v[j - 2] + 7.0 * (v[j - 1] + v[j]) - v[j + 1]) / 12.0;
}
static inline double sl_stencil_face_diff4_in(const double *v, long j)
{
  return v[j - 2] - v[j + 1] + 15.0 * (v[j] - v[j - 1]);
}

/* The symbol of -Laplacian for mode m of n cells of width dx (1/m^2). */
double sl_stencil_laplacian_symbol(int order, long m, long n, double dx);

/* out = Laplacian of v (1/m^2 times v's unit), mirror ends; out != v. */
void sl_stencil_laplacian(int order, const double *v, double *out, long n, double dx);

/* Cell averages -> point values at the centres (order 4; order 2 copies:
 * its averages and point values agree to its order), and back: the exact
 * inverse (a tridiagonal solve, so a restart continues from the very state
 * that was written, up to round-off).  In place allowed.  Both keep the sum
 * exactly (the mirror second differences sum to 0), so mass is unchanged.
 * to_averages returns 0, or -1 when out of memory (order 4 needs n doubles
 * of scratch). */
void sl_stencil_to_points(int order, const double *avg, double *pt, long n);
/* The same for a field that is odd about both ends (u_s, a sine series
 * vanishing at the end faces): odd mirrors.  It keeps no sum. */
void sl_stencil_to_points_odd(int order, const double *avg, double *pt, long n);
int sl_stencil_to_averages(int order, const double *pt, double *avg, long n);

#endif
