/*
 * sl_curvature.h - the full curvature's local operators on the grid
 * (docs/model.md §15), for cell averages w of the surface h - h0:
 *
 *   F(w)          = -gamma D phi(G w),              phi(s) = s/sqrt(1 + s^2)
 *   F'(w) v       = -gamma D (phi'(G w) G v),       phi'(s) = (1 + s^2)^(-3/2)
 *   F''(w)[a, b]  = -gamma D (phi''(G w) G a G b),  phi''(s) = -3 s (1 + s^2)^(-5/2)
 *
 * G is the scheme's face gradient (order 2: (v_j - v_{j-1})/dx; order 4 the
 * 4-point face derivative, sl_stencil.h), D the face-to-cell difference
 * (v_{j+1} - v_j)/dx, the end faces 0 (mirror ends).  For small slopes F is
 * -gamma times the scheme's Laplacian.  Units: w in m, p in Pa, gamma in N/m.
 */
#ifndef SL_CURVATURE_H
#define SL_CURVATURE_H

/* slope[0..n] <- G w at the faces (slope[0] = slope[n] = 0). */
void sl_curvature_slopes(int order, const double *w, long n, double dx, double *slope);

/* p <- F(w) from the slopes of w (sl_curvature_slopes). */
void sl_curvature_pressure(const double *slope, long n, double dx, double gamma, double *p);

/* pv <- F'(w) v, w given by its slopes; pv != v. */
void sl_curvature_dpressure(int order, const double *slope, const double *v, long n, double dx,
                            double gamma, double *pv);

/* out <- F''(w)[a, b], w given by its slopes; out differs from a and b. */
void sl_curvature_d2pressure(int order, const double *slope, const double *a, const double *b,
                             long n, double dx, double gamma, double *out);

#endif
