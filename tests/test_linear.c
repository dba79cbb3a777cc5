/*
 * test_linear.c - the linear Fourier solution (src/linear/linear.c).
 *
 * Independent checks: the reference table of the Fig. 5 case (its own
 * quadrature), extended-precision values of the Stokes integral (mpmath, from
 * the paper's formulas as printed), the rigid similarity function F(U) of
 * docs/model.md §6, the long-wave and deep-liquid limits of Omega_2 and k2~,
 * and the relations p = -gamma h'', u_s~ = -ks~ p~/mu, delta~ = -k~ p~/mu
 * checked with a cosine series on a large periodic domain.
 */
#include <criterion/criterion.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sl_error.h"
#include "sl_green.h"
#include "sl_linear.h"
#include "support.h"

#define PI 3.14159265358979323846

static sl_params fig5(sl_liquid liquid, sl_substrate sub) { return fig5_case(liquid, sub, 0.0); }

static sl_linear *make(const sl_params *p)
{
  sl_linear *L = NULL;
  int rc = sl_linear_create(&L, p);
  cr_assert(rc == SL_OK, "sl_linear_create: %s", sl_error_message());
  return L;
}

static void eval1(sl_linear *L, double t, double x, double *h, double *d, double *u, double *pp)
{
  int rc = sl_linear_eval(L, t, 1, &x, h, d, u, pp);
  cr_assert(rc == SL_OK, "sl_linear_eval: %s", sl_error_message());
}

/* ------------------------------------------------------------ reference */

typedef struct {
  double t, x, h, d, hs, ds;
} ref_row;

static int load_reference(ref_row *rows, int cap)
{
  /* the tests run from the repository's top (make test) */
  FILE *f = fopen("tests/data/linear_fig5_reference.csv", "r");
  cr_assert(f != NULL, "tests/data/linear_fig5_reference.csv: %s", strerror(errno));
  char line[512];
  int n = 0, header = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    if (!header) {
      cr_assert(strncmp(line, "t_s,x_m,h_m,delta_m,h_stokes_m,delta_stokes_m", 45) == 0,
                "unexpected header %s", line);
      header = 1;
      continue;
    }
    double v[6];
    char *s = line, *end;
    for (int k = 0; k < 6; k++) {
      v[k] = strtod(s, &end);
      cr_assert(end != s, "bad number in reference row %d", n + 1);
      s = end + (*end == ',');
    }
    cr_assert(n < cap);
    rows[n++] = (ref_row){v[0], v[1], v[2], v[3], v[4], v[5]};
  }
  fclose(f);
  cr_assert(n >= 30, "reference table too short (%d rows)", n);
  return n;
}

Test(linear, lubrication_matches_reference)
{
  ref_row r[64];
  int n = load_reference(r, 64);
  sl_params p = fig5(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC);
  sl_linear *L = make(&p);
  for (int i = 0; i < n; i++) {
    double h, d;
    eval1(L, r[i].t, r[i].x, &h, &d, NULL, NULL);
    cr_expect(fabs(h - r[i].h) <= 1e-9 * p.h2, "h at t=%g x=%g: %.15e vs %.15e", r[i].t, r[i].x, h,
              r[i].h);
    cr_expect(fabs(d - r[i].d) <= 1e-9 * p.h2, "delta at t=%g x=%g: %.15e vs %.15e", r[i].t, r[i].x,
              d, r[i].d);
  }
  sl_linear_destroy(&L);
  cr_assert(L == NULL);
}

/* The table's Stokes rows at t = 1 s carry a smooth error of up to 2.4e-9 h2,
 * odd and linear in x (the signature of an unresolved low-wavenumber panel);
 * its Delta = h - h0 - delta agrees to 1e-14 h2 there.  Extended-precision
 * values (mpmath, 30 digits, the paper's k2~ and Omega_2 as printed, no
 * rescaling) agree with this code to 1e-15 h2; they are checked below. */
Test(linear, stokes_matches_reference)
{
  ref_row r[64];
  int n = load_reference(r, 64);
  sl_params p = fig5(SL_LIQUID_STOKES, SL_SUBSTRATE_ELASTIC);
  sl_linear *L = make(&p);
  double h0 = sl_params_h0(&p);
  for (int i = 0; i < n; i++) {
    double h, d;
    eval1(L, r[i].t, r[i].x, &h, &d, NULL, NULL);
    double tol = r[i].t < 10.0 ? 3e-9 : 1e-9;
    cr_expect(fabs(h - r[i].hs) <= tol * p.h2, "h at t=%g x=%g: %.15e vs %.15e", r[i].t, r[i].x, h,
              r[i].hs);
    cr_expect(fabs(d - r[i].ds) <= tol * p.h2, "delta at t=%g x=%g: %.15e vs %.15e", r[i].t, r[i].x,
              d, r[i].ds);
    double big = (h - h0 - d) - (r[i].hs - h0 - r[i].ds);
    cr_expect(fabs(big) <= 1e-9 * p.h2, "Delta at t=%g x=%g off by %.3e h2", r[i].t, r[i].x,
              big / p.h2);
  }
  sl_linear_destroy(&L);
}

Test(linear, stokes_matches_extended_precision)
{
  const double xs[] = {5e-8, 1e-7, 3e-7, 1e-6, 2e-6, 4e-6};
  const double ds[] = {-3.7559900690533942e-8, -4.5722726134789449e-8, -3.0001093652904635e-8,
                       -1.2169865661007867e-8, -2.7173958930814555e-9, 8.4535572962822461e-10};
  sl_params p = fig5(SL_LIQUID_STOKES, SL_SUBSTRATE_ELASTIC);
  sl_linear *L = make(&p);
  for (int i = 0; i < 6; i++) {
    for (int s = -1; s <= 1; s += 2) {
      double d;
      eval1(L, 1.0, s * xs[i], NULL, &d, NULL, NULL);
      cr_expect(fabs(d - s * ds[i]) <= 1e-12 * p.h2, "delta(t=1, x=%g) = %.16e, want %.16e",
                s * xs[i], d, s * ds[i]);
    }
  }
  sl_linear_destroy(&L);
}

/* ------------------------------------------------------------ rigid */

/* x = U (gamma h0^3 t / (3 eta))^(1/4): the rigid similarity variable's scale, m. */
static double similarity_scale(const sl_params *p, double t)
{
  return pow(sl_params_levelling_T(p, t) / 3.0, 0.25);
}

Test(linear, rigid_similarity_function)
{
  sl_params p = fig5(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_RIGID);
  sl_linear *L = make(&p);
  double t = 2385.0, scale = similarity_scale(&p, t);
  const double U[] = {0.5, 1.0, 2.0, 3.0};
  const double F[] = {0.642246, 0.772851, 0.964511, 1.045427};
  for (int i = 0; i < 4; i++) {
    double h, d, u, pp;
    eval1(L, t, U[i] * scale, &h, &d, &u, &pp);
    double f = (h - p.h1) / p.h2;
    cr_expect(fabs(f - F[i]) <= 1e-6, "F(%g) = %.7f, want %.6f", U[i], f, F[i]);
    cr_expect(d == 0.0 && u == 0.0, "rigid substrate moved: delta %g, us %g", d, u);
    eval1(L, t, -U[i] * scale, &h, NULL, NULL, NULL);
    cr_expect(fabs((h - p.h1) / p.h2 - (1.0 - F[i])) <= 1e-6, "F(-%g)", U[i]);
  }
  /* bump: +5.2209 % at U = 3.453464, and a maximum there; the dip mirrors it */
  double hb, hl, hr, hd;
  eval1(L, t, 3.453464 * scale, &hb, NULL, NULL, NULL);
  eval1(L, t, 3.443464 * scale, &hl, NULL, NULL, NULL);
  eval1(L, t, 3.463464 * scale, &hr, NULL, NULL, NULL);
  eval1(L, t, -3.453464 * scale, &hd, NULL, NULL, NULL);
  double over = (hb - p.h1 - p.h2) / p.h2;
  cr_expect(fabs(over - 0.052209) <= 1e-6, "bump %.8f, want 0.052209", over);
  cr_expect(hb > hl && hb > hr, "U = 3.453464 is not the maximum");
  cr_expect(fabs((hd - p.h1) / p.h2 + 0.052209) <= 1e-6, "dip %.8f", (hd - p.h1) / p.h2);
  sl_linear_destroy(&L);
}

Test(linear, rigid_stokes_is_self_similar_at_long_times)
{
  /* at late times the profile is long-wave: Stokes -> lubrication F(U); at
   * t = 1e13 s the levelling width is ~700 h0, Omega_2/Omega - 1 ~ 1e-6 */
  sl_params p = fig5(SL_LIQUID_STOKES, SL_SUBSTRATE_RIGID);
  sl_linear *L = make(&p);
  double t = 1e13, scale = similarity_scale(&p, t);
  double h;
  eval1(L, t, 1.0 * scale, &h, NULL, NULL, NULL);
  cr_expect(fabs((h - p.h1) / p.h2 - 0.772851) <= 1e-6, "F(1) = %.7f", (h - p.h1) / p.h2);
  sl_linear_destroy(&L);
}

/* ------------------------------------------------------------ rates, kernels */

Test(linear, stokes_equals_lubrication_long_wave_rigid)
{
  sl_params p = fig5(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_RIGID);
  double h0 = sl_params_h0(&p);
  const double X[] = {1e-7, 1e-6, 1e-5, 1e-4, 5e-4, 7e-4};
  for (int i = 0; i < 6; i++) {
    double l = X[i] / h0;
    double w1 = sl_linear_omega(&p, l), w2 = sl_linear_omega2(&p, l);
    cr_expect(fabs(w2 / w1 - 1.0) <= 1e-6, "X = %g: Omega2/Omega - 1 = %.3e", X[i], w2 / w1 - 1.0);
  }
  /* and the first correction is -(9/5) X^2 */
  for (double x = 1e-3; x <= 1.1e-2; x *= 10.0) {
    double r = sl_linear_omega2(&p, x / h0) / sl_linear_omega(&p, x / h0) - 1.0;
    cr_expect(fabs(r / (-1.8 * x * x) - 1.0) <= 1e-3, "X = %g: %.6e", x, r);
  }
}

Test(linear, stokes_wall_shear_long_wave_elastic)
{
  /* docs/model.md §11: k2~/k~ -> 1 + 3 h0/(2 s0), ks2~/ks~ -> 1 + 2 h0/s0 */
  sl_params p = fig5(SL_LIQUID_STOKES, SL_SUBSTRATE_ELASTIC);
  double h0 = sl_params_h0(&p), s0 = p.s0;
  double l = 1e-4 / h0;
  double rk = sl_linear_k2(&p, l) / sl_green_k(l, s0);
  double rs = sl_linear_iks2(&p, l) / sl_green_iks(l, s0);
  cr_expect(fabs(rk - (1.0 + 1.5 * h0 / s0)) <= 1e-6, "k2/k = %.9f", rk);
  cr_expect(fabs(rs - (1.0 + 2.0 * h0 / s0)) <= 1e-6, "ks2/ks = %.9f", rs);
  cr_expect(fabs(sl_linear_iks2(&p, -l) + sl_linear_iks2(&p, l)) == 0.0, "ks2 not odd");
  /* So on an elastic layer Omega_2 and Omega differ at long waves by more
   * than O(X^2): writing Omega = Omega_rigid/D, D2 - D1 -> (gamma l^4/mu)
   * (h0 s0^2/2 + h0^2 s0) (the elastic term of Omega_2 is k~ + 2 l h0 i ks~
   * + (l h0)^2 T~, long-wave s0^3/3 + h0 s0^2 + h0^2 s0). */
  sl_params r = p;
  r.substrate = SL_SUBSTRATE_RIGID;
  sl_params pl = p, rl = r;
  pl.liquid = rl.liquid = SL_LIQUID_LUBRICATION;
  const double X[] = {1.2e-3, 4e-4};
  for (int i = 0; i < 2; i++) {
    double lam = X[i] / h0;
    double d1 = sl_linear_omega(&rl, lam) / sl_linear_omega(&pl, lam) - 1.0;
    double d2 = sl_linear_omega2(&r, lam) / sl_linear_omega2(&p, lam) - 1.0;
    double pred = p.gamma * pow(lam, 4) / p.mu * (h0 * s0 * s0 / 2 + h0 * h0 * s0);
    cr_expect(fabs((d2 - d1) / pred - 1.0) <= 2e-3, "X = %g: (D2 - D1)/pred = %.6f", X[i],
              (d2 - d1) / pred);
  }
}

Test(linear, stokes_deep_liquid_limit)
{
  for (int s = 0; s < 2; s++) {
    sl_params p = fig5(SL_LIQUID_STOKES, s ? SL_SUBSTRATE_RIGID : SL_SUBSTRATE_ELASTIC);
    double h0 = sl_params_h0(&p);
    const double X[] = {50.0, 300.0, 1e4, 1e6};
    for (int i = 0; i < 4; i++) {
      double l = X[i] / h0, w = sl_linear_omega2(&p, l), ref = p.gamma * l / (2.0 * p.eta);
      cr_expect(fabs(w / ref - 1.0) <= 1e-6, "X = %g: Omega2 / (gamma l/2 eta) = %.9f", X[i],
                w / ref);
    }
  }
}

Test(linear, kernels_finite_everywhere)
{
  /* lambda s0 and lambda h0 from 1e-8 to 1e6, thin and thick layers */
  const double s0s[] = {2e-6, 1e-8, 1e-3};
  const double h1s[] = {120e-9, 1e-9, 1e-5};
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      for (int liq = 0; liq < 2; liq++) {
        sl_params p = fig5(liq, SL_SUBSTRATE_ELASTIC);
        p.s0 = s0s[a];
        p.h1 = p.h2 = h1s[b];
        double h0 = sl_params_h0(&p), lmin = 1e-8 / fmax(h0, p.s0), lmax = 1e6 / fmin(h0, p.s0);
        for (double l = lmin; l <= lmax; l *= 1.37) {
          double v[6] = {sl_linear_omega(&p, l), sl_linear_omega2(&p, l), sl_linear_k2(&p, l),
                         sl_linear_iks2(&p, l),  sl_linear_filter(&p, l), sl_linear_filter(&p, -l)};
          for (int k = 0; k < 6; k++)
            cr_assert(isfinite(v[k]) && v[k] >= 0.0, "kernel %d = %g at l = %g (s0 = %g, h0 = %g)",
                      k, v[k], l, p.s0, h0);
          cr_assert(v[4] > 0.0 && v[4] <= 1.0, "filter %g", v[4]);
        }
      }
}

/* ------------------------------------------------------------ real space */

Test(linear, initial_state_is_the_step)
{
  for (int m = 0; m < 4; m++) {
    sl_params p = fig5(m & 1 ? SL_LIQUID_STOKES : SL_LIQUID_LUBRICATION,
                       m & 2 ? SL_SUBSTRATE_RIGID : SL_SUBSTRATE_ELASTIC);
    sl_linear *L = make(&p);
    double h0 = sl_params_h0(&p);
    const double xs[] = {-7.3e-6, -2.385e-7, -1e-9, 0.0, 3e-9, 4.1e-8, 1.7e-6};
    double h[7], d[7];
    cr_assert(sl_linear_eval(L, 0.0, 7, xs, h, d, NULL, NULL) == SL_OK);
    for (int i = 0; i < 7; i++) {
      double step = xs[i] > 0.0 ? 0.5 * p.h2 : (xs[i] < 0.0 ? -0.5 * p.h2 : 0.0);
      cr_expect(fabs(h[i] - h0 - d[i] - step) <= 1e-14 * p.h2, "model %d x=%g: Delta(x,0) = %.16e",
                m, xs[i], h[i] - h0 - d[i]);
    }
    /* t = 0 is the limit t -> 0+ (the elastic filter's sine-integral tail);
     * h(x, t) - h(x, 0) is O(t): about 1e-11 h2 at t = 1e-8 s (lubrication),
     * (h2/pi) gamma t/(2 eta |x|) for Stokes, so 2e-12 h2 at 1e-10 s */
    double h2[7];
    double te = m & 1 ? 1e-10 : 1e-8;
    cr_assert(sl_linear_eval(L, te, 7, xs, h2, NULL, NULL, NULL) == SL_OK);
    for (int i = 0; i < 7; i++)
      if (fabs(xs[i]) > 1e-8)
        cr_expect(fabs(h2[i] - h[i]) <= 5e-11 * p.h2, "model %d x=%g: h(0+) - h(0) = %.3e h2", m,
                  xs[i], (h2[i] - h[i]) / p.h2);
    sl_linear_destroy(&L);
  }
}

Test(linear, point_symmetry)
{
  const double ts[] = {0.0, 1.0, 238.5, 1e5};
  for (int m = 0; m < 4; m++) {
    sl_params p = fig5(m & 1 ? SL_LIQUID_STOKES : SL_LIQUID_LUBRICATION,
                       m & 2 ? SL_SUBSTRATE_RIGID : SL_SUBSTRATE_ELASTIC);
    sl_linear *L = make(&p);
    double h0 = sl_params_h0(&p);
    for (int k = 0; k < 4; k++) {
      double x[10], h[10], d[10], u[10], pp[10];
      for (int i = 0; i < 5; i++) {
        x[i] = 1.37e-7 * (1.0 + 3.1 * i * i);
        x[9 - i] = -x[i];
      }
      cr_assert(sl_linear_eval(L, ts[k], 10, x, h, d, u, pp) == SL_OK);
      for (int i = 0; i < 5; i++) {
        int j = 9 - i;
        cr_expect(fabs((h[i] - h0) + (h[j] - h0)) <= 1e-14 * p.h2, "h not odd");
        cr_expect(fabs(d[i] + d[j]) <= 1e-14 * p.h2, "delta not odd");
        cr_expect(fabs(u[i] - u[j]) <= 1e-14 * fabs(u[i]) + 1e-30, "us not even");
        cr_expect(fabs(pp[i] + pp[j]) <= 1e-14 * fabs(pp[i]) + 1e-20, "p not odd");
      }
    }
    sl_linear_destroy(&L);
  }
}

Test(linear, grid_and_single_point_agree)
{
  /* the evenly spaced fast path (sin/cos by rotation, nodes for the whole
   * grid) against one point at a time (direct sin/cos, its own nodes) */
  for (int m = 0; m < 2; m++) {
    sl_params p = fig5(m ? SL_LIQUID_STOKES : SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC);
    sl_linear *L = make(&p);
    long n = 2048;
    double *x = malloc(4 * n * sizeof *x);
    double *h = x + n, *d = x + 2 * n, *u = x + 3 * n;
    for (long i = 0; i < n; i++) x[i] = -2e-5 + (i + 0.5) * 4e-5 / n;
    const double ts[] = {0.0, 1.0, 1e4};
    for (int k = 0; k < 3; k++) {
      cr_assert(sl_linear_eval(L, ts[k], n, x, h, d, u, NULL) == SL_OK);
      for (long i = 5; i < n; i += 97) {
        double h1, d1, u1;
        eval1(L, ts[k], x[i], &h1, &d1, &u1, NULL);
        cr_expect(fabs(h1 - h[i]) <= 1e-12 * p.h2, "h at t=%g x=%g", ts[k], x[i]);
        cr_expect(fabs(d1 - d[i]) <= 1e-12 * p.h2, "delta at t=%g x=%g", ts[k], x[i]);
        cr_expect(fabs(u1 - u[i]) <= 1e-12 * p.h2, "us at t=%g x=%g", ts[k], x[i]);
      }
    }
    free(x);
    sl_linear_destroy(&L);
  }
}

Test(linear, pressure_is_minus_gamma_curvature)
{
  for (int m = 0; m < 3; m++) {
    sl_params p = fig5(m == 1 ? SL_LIQUID_STOKES : SL_LIQUID_LUBRICATION,
                       m == 2 ? SL_SUBSTRATE_RIGID : SL_SUBSTRATE_ELASTIC);
    sl_linear *L = make(&p);
    const double ts[] = {0.0, 100.0, 1e4};
    for (int k = 0; k < 3; k++) {
      if (k == 0 && m == 2) continue; /* rigid: h(x, 0) is the sharp step */
      const double xs[] = {-1.3e-6, 2.1e-7, 7.7e-7, 3.2e-6};
      for (int i = 0; i < 4; i++) {
        double e = 2e-9, xx[5], h[5], pp;
        for (int j = 0; j < 5; j++) xx[j] = xs[i] + (j - 2) * e;
        cr_assert(sl_linear_eval(L, ts[k], 5, xx, h, NULL, NULL, NULL) == SL_OK);
        eval1(L, ts[k], xs[i], NULL, NULL, NULL, &pp);
        double d2 = (-h[0] + 16 * h[1] - 30 * h[2] + 16 * h[3] - h[4]) / (12 * e * e);
        double ref = -p.gamma * d2;
        cr_expect(fabs(pp - ref) <= 1e-4 * fabs(pp) + 1e-3,
                  "model %d t=%g x=%g: p = %.9g Pa, -gamma h'' = %.9g Pa", m, ts[k], xs[i], pp,
                  ref);
      }
    }
    sl_linear_destroy(&L);
  }
}

/* u_s and delta from p through the mode-by-mode relations of docs/model.md §4,
 * on a periodic domain 2(xmax - xmin) long (cosine series of cell-centred
 * data): p = sum p_m cos(l_m (x - xmin)) gives
 * delta = -sum (k~/mu) p_m cos(.), u_s = +sum (i ks~/mu) p_m sin(.). */
static void check_by_cosine_series(sl_liquid liq, double t)
{
  sl_params p = fig5(liq, SL_SUBSTRATE_ELASTIC);
  sl_linear *L = make(&p);
  long n = 4096;
  double xmin = -4e-5, xmax = 4e-5, dx = (xmax - xmin) / n, len = xmax - xmin;
  double *x = malloc(2 * n * sizeof *x), *pp = x + n;
  for (long i = 0; i < n; i++) x[i] = xmin + (i + 0.5) * dx;
  cr_assert(sl_linear_eval(L, t, n, x, NULL, NULL, NULL, pp) == SL_OK);
  long nm = 1200; /* l up to 4.7e7 1/m: p's spectrum is e^-60 below there */
  double *pm = malloc(nm * sizeof *pm);
  for (long m = 0; m < nm; m++) {
    double lm = PI * m / len, s = 0.0;
    for (long i = 0; i < n; i++) s += pp[i] * cos(lm * (x[i] - xmin));
    pm[m] = (m ? 2.0 : 1.0) * s / n;
  }
  const double xs[] = {-3.3e-6, -8e-7, -1e-7, 0.0, 2.5e-7, 1.1e-6, 4.4e-6};
  double umax = 0.0, dmax = 0.0, ue = 0.0, de = 0.0;
  for (int k = 0; k < 7; k++) {
    double u, d, us = 0.0, ds = 0.0;
    eval1(L, t, xs[k], NULL, &d, &u, NULL);
    for (long m = 1; m < nm; m++) {
      double lm = PI * m / len, ph = lm * (xs[k] - xmin);
      double kk = liq == SL_LIQUID_STOKES ? sl_linear_k2(&p, lm) : sl_green_k(lm, p.s0);
      double ks = liq == SL_LIQUID_STOKES ? sl_linear_iks2(&p, lm) : sl_green_iks(lm, p.s0);
      us += ks / p.mu * pm[m] * sin(ph);
      ds += -kk / p.mu * pm[m] * cos(ph);
    }
    umax = fmax(umax, fabs(u));
    dmax = fmax(dmax, fabs(d));
    ue = fmax(ue, fabs(u - us));
    de = fmax(de, fabs(d - ds));
  }
  cr_expect(umax > 1e-10, "u_s is zero?");
  cr_expect(ue <= 1e-10 * umax, "liquid %d t=%g: u_s off by %.3e of max %.3e m", liq, t, ue / umax,
            umax);
  cr_expect(de <= 1e-10 * dmax, "liquid %d t=%g: delta off by %.3e of max %.3e m", liq, t,
            de / dmax, dmax);
  free(pm);
  free(x);
  sl_linear_destroy(&L);
}

Test(linear, displacements_from_pressure_lubrication)
{
  check_by_cosine_series(SL_LIQUID_LUBRICATION, 1e4);
}

Test(linear, displacements_from_pressure_stokes) { check_by_cosine_series(SL_LIQUID_STOKES, 1e4); }

/* The Fig. 5 grid at six times, on the fast (evenly spaced) path: every
 * field finite and h - h0, delta odd in x, so their means over the symmetric
 * grid vanish (the volume is conserved).  No wall-time check: timing is for
 * `make bench`, and a loaded machine made this fail (0.77 s against 0.5 s). */
Test(linear, fig5_grid_six_times)
{
  sl_params p = fig5(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC);
  sl_linear *L = make(&p);
  long n = 2048;
  double *x = malloc(5 * n * sizeof *x);
  cr_assert(x);
  for (long i = 0; i < n; i++) x[i] = -2e-5 + (i + 0.5) * 4e-5 / n;
  const double ts[] = {1.0, 10.0, 100.0, 1e3, 1e4, 1e5};
  double *h = x + n, *d = x + 2 * n, *us = x + 3 * n, *pr = x + 4 * n;
  double h0 = sl_params_h0(&p);
  for (int k = 0; k < 6; k++) {
    cr_assert(sl_linear_eval(L, ts[k], n, x, h, d, us, pr) == SL_OK, "%s", sl_error_message());
    double sh = 0.0, sd = 0.0;
    for (long i = 0; i < n; i++) {
      cr_assert(isfinite(h[i]) && isfinite(d[i]) && isfinite(us[i]) && isfinite(pr[i]),
                "t = %g s, x = %g m: not finite", ts[k], x[i]);
      sh += h[i] - h0;
      sd += d[i];
    }
    cr_expect(fabs(sh / n) <= 1e-12 * p.h2, "t = %g s: mean h - h0 = %.3g h2", ts[k],
              sh / n / p.h2);
    cr_expect(fabs(sd / n) <= 1e-12 * p.h2, "t = %g s: mean delta = %.3g h2", ts[k], sd / n / p.h2);
    /* the far field is still h1 and h1 + h2 at the ends until ~1e4 s */
    if (ts[k] <= 100.0)
      cr_expect(fabs(h[0] - p.h1) <= 1e-3 * p.h2 && fabs(h[n - 1] - p.h1 - p.h2) <= 1e-3 * p.h2,
                "t = %g s: ends %.6g, %.6g m", ts[k], h[0], h[n - 1]);
  }
  free(x);
  sl_linear_destroy(&L);
}

Test(linear, errors_are_reported)
{
  sl_linear *L = (sl_linear *)&L;
  sl_params p = fig5(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC);
  p.s0 = 0.0;
  cr_expect(sl_linear_create(&L, &p) == SL_ERR_INVALID);
  cr_expect(L == NULL);
  cr_expect(strstr(sl_error_message(), "s0") != NULL, "message: %s", sl_error_message());
  p = fig5(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC);
  p.eta = -1.0;
  cr_expect(sl_linear_create(&L, &p) == SL_ERR_INVALID);
  p = fig5(SL_LIQUID_LUBRICATION, SL_SUBSTRATE_ELASTIC);
  L = make(&p);
  double x = 1e-6, h;
  cr_expect(sl_linear_eval(L, -1.0, 1, &x, &h, NULL, NULL, NULL) == SL_ERR_INVALID);
  cr_expect(sl_linear_eval(L, NAN, 1, &x, &h, NULL, NULL, NULL) == SL_ERR_INVALID);
  x = INFINITY;
  cr_expect(sl_linear_eval(L, 1.0, 1, &x, &h, NULL, NULL, NULL) == SL_ERR_INVALID);
  sl_linear_destroy(&L);
  sl_linear_destroy(&L); /* NULL is fine */
}
