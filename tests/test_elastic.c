/* The discrete elastic operator against naive O(N^2) cosine/sine sums that
 * share no code with the FFTW path, and the exact identities of
 * docs/model.md §9. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>

#include "sl_elastic.h"
#include "sl_green.h"
#include "sl_stencil.h"
#include "support.h"

#define N 48

/* soft: the drag and filter terms are large */
static const sl_params P = {.h1 = 131e-9,
                            .h2 = 97e-9,
                            .gamma = 0.0317,
                            .eta = 1.3e6,
                            .mu = 4.1e3,
                            .s0 = 1.7e-6,
                            .poisson = 0.5,
                            .substrate = SL_SUBSTRATE_ELASTIC};
static sl_grid *G;
static sl_elastic *E;

/* A grid of n cells on [xmin, xmax] and the layer of P on it. */
static sl_elastic *layer(sl_grid **g, long n, double xmin, double xmax)
{
  sl_elastic *e;
  cr_assert_eq(sl_grid_create(g, n, xmin, xmax), 0);
  cr_assert_eq(sl_elastic_create(&e, &P, *g, NULL), 0);
  return e;
}

/* order 2: the symbols below are the second-order ones */
static void setup(void) { E = layer(&G, N, -3.1e-6, 2.3e-6); }

static void teardown(void)
{
  sl_elastic_destroy(&E);
  sl_grid_destroy(&G);
  cr_assert_null(E);
}

/* A reproducible, high-entropy profile. */
static void profile(double *v)
{
  for (int i = 0; i < N; i++) v[i] = 1e-8 * (sin(0.37 * i * i + 1.1) + 0.3 * cos(2.9 * i));
}

static double maxabs(const double *v, int n)
{
  double m = 0;
  for (int i = 0; i < n; i++) m = fmax(m, fabs(v[i]));
  return m;
}

/* Naive: coefficients c_m = (1/n) sum_i v_i cos(pi m (i+1/2)/n). */
static void naive_coeffs_n(const double *v, double *c, int n)
{
  for (int m = 0; m < n; m++) {
    double s = 0;
    for (int i = 0; i < n; i++) s += v[i] * cos(M_PI * m * (i + 0.5) / n);
    c[m] = s / n;
  }
}
static void naive_coeffs(const double *v, double *c) { naive_coeffs_n(v, c, N); }

static double lam(int m) { return M_PI * m / (G->xmax - G->xmin); }
static double sig2(int m)
{
  double s = 2.0 / G->dx * sin(M_PI * m / (2.0 * N));
  return s * s;
}

TestSuite(elastic, .init = setup, .fini = teardown);

Test(elastic, fields_match_naive_series)
{
  double D[N], hm[N], de[N], us[N], p[N], c[N];
  profile(D);
  sl_elastic_fields(E, D, hm, de, us, p);
  naive_coeffs(D, c);
  double hn[N], dn[N], un[N], pn[N];
  for (int i = 0; i < N; i++) {
    hn[i] = dn[i] = un[i] = pn[i] = 0;
    for (int m = 0; m < N; m++) {
      double w = m ? 2.0 : 1.0, x = G->x[i] - G->xmin;
      double k = m ? sl_green_k(lam(m), P.s0) : 0, iks = m ? sl_green_iks(lam(m), P.s0) : 0;
      double a = P.gamma * sig2(m) * k / P.mu;
      double hh = c[m] / (1 + a), pp = P.gamma * sig2(m) * hh;
      hn[i] += w * hh * cos(lam(m) * x);
      pn[i] += w * pp * cos(lam(m) * x);
      dn[i] += w * (-k / P.mu) * pp * cos(lam(m) * x);
      un[i] += w * (iks / P.mu) * pp * sin(lam(m) * x);
    }
  }
  for (int i = 0; i < N; i++) {
    cr_assert(fabs(hm[i] - hn[i]) < 1e-12 * maxabs(hn, N));
    cr_assert(fabs(de[i] - dn[i]) < 1e-12 * maxabs(dn, N));
    cr_assert(fabs(p[i] - pn[i]) < 1e-12 * maxabs(pn, N));
    cr_assert(fabs(us[i] - un[i]) < 1e-12 * maxabs(un, N), "u_s at %d: %g vs %g", i, us[i], un[i]);
  }
}

/* p = -gamma D2 h with the 3-point Neumann Laplacian, delta = h - h0 - Delta,
 * and the pressure-only path equal to the full one. */
Test(elastic, discrete_filter_identity)
{
  double D[N], hm[N], de[N], p[N], p2[N];
  profile(D);
  sl_elastic_fields(E, D, hm, de, NULL, p);
  sl_elastic_pressure(E, D, p2);
  double c = -P.gamma / (G->dx * G->dx), pm = maxabs(p, N);
  for (int i = 0; i < N; i++) {
    double l = hm[i > 0 ? i - 1 : 0], r = hm[i < N - 1 ? i + 1 : N - 1];
    cr_assert(fabs(p[i] - c * (l - 2 * hm[i] + r)) < 1e-11 * pm, "cell %d", i);
    cr_assert(fabs(de[i] - (hm[i] - D[i])) < 1e-13 * maxabs(D, N));
    cr_assert(fabs(p2[i] - p[i]) < 1e-13 * pm);
  }
}

Test(elastic, transform_round_trip_and_mass)
{
  double v[N], w[N];
  profile(v);
  for (int i = 0; i < N; i++) w[i] = v[i];
  sl_elastic_apply_m0(E, w);
  double sv = 0, sw = 0;
  for (int i = 0; i < N; i++) {
    sv += v[i];
    sw += w[i];
  }
  cr_assert(fabs(sv - sw) < 1e-13 * maxabs(v, N) * N, "M0 keeps the mean");
  /* M0 (I + A) equals M0 then (I + A). */
  double a[N], b[N];
  for (int i = 0; i < N; i++) a[i] = b[i] = v[i];
  sl_elastic_apply_m0_one_plus_a(E, a);
  sl_elastic_apply_m0(E, b);
  sl_elastic_apply_one_plus_a(E, b);
  for (int i = 0; i < N; i++) cr_assert(fabs(a[i] - b[i]) < 1e-13 * maxabs(a, N));
}

/* M0 v = v + h0 D S v, built from the face sine series. */
Test(elastic, m0_is_identity_plus_h0_D_S)
{
  double v[N], w[N], uf[N + 1];
  profile(v);
  for (int i = 0; i < N; i++) w[i] = v[i];
  sl_elastic_apply_m0(E, w);
  sl_elastic_us_faces(E, v, uf);
  cr_assert_eq(uf[0], 0.0);
  cr_assert_eq(uf[N], 0.0);
  double h0 = sl_params_h0(&P), dm = 0;
  for (int i = 0; i < N; i++) dm = fmax(dm, fabs(w[i] - v[i]));
  cr_assert(dm > 1e-4 * maxabs(v, N), "the drag term must be visible on this soft layer");
  for (int i = 0; i < N; i++) {
    double ref = v[i] + h0 * (uf[i + 1] - uf[i]) / G->dx;
    cr_assert(fabs(w[i] - ref) < 1e-12 * maxabs(v, N), "cell %d", i);
  }
}

/* The nonlinear mass operator: y + D(H_f S y) = f after the solve. */
Test(elastic, mass_solve_residual)
{
  double f[N], y[N], uf[N + 1], dH[N + 1];
  profile(f);
  for (int j = 0; j <= N; j++) dH[j] = 0.4 * P.h2 * sin(0.7 * j + 0.2);
  int it = sl_elastic_mass_solve(E, f, dH, y, 1e-13, 100);
  cr_assert(it >= 2, "nonlinear drag needs iterations (%d)", it);
  sl_elastic_us_faces(E, y, uf);
  double h0 = sl_params_h0(&P);
  for (int i = 0; i < N; i++) {
    double fl = (h0 + dH[i]) * uf[i], fr = (h0 + dH[i + 1]) * uf[i + 1];
    double res = y[i] + (fr - fl) / G->dx - f[i];
    cr_assert(fabs(res) < 1e-11 * maxabs(f, N), "cell %d residual %g", i, res);
  }
  /* linear drag: one pass solves M0 y = f */
  cr_assert_eq(sl_elastic_mass_solve(E, f, NULL, y, 1e-13, 100), 1);
  sl_elastic_apply_m0(E, y);
  for (int i = 0; i < N; i++) cr_assert(fabs(y[i] - f[i]) < 1e-12 * maxabs(f, N));
  /* no convergence within 1 iteration must be reported */
  cr_assert_eq(sl_elastic_mass_solve(E, f, dH, y, 1e-15, 1), -1);
}

/* B_ij = beta(|i-j|) + beta(i+j+1): columns of M0 (I + A) - I. */
Test(elastic, band_kernel_is_toeplitz_plus_hankel)
{
  double beta[N + 1];
  cr_assert_eq(sl_elastic_band_kernel(E, 1, beta), 0);
  const int cols[] = {0, 1, 7, N / 2, N - 2, N - 1};
  for (int c = 0; c < 6; c++) {
    int j = cols[c];
    double e[N];
    for (int i = 0; i < N; i++) e[i] = i == j;
    sl_elastic_apply_m0_one_plus_a(E, e);
    for (int i = 0; i < N; i++) {
      int k = (i + j + 1) % (2 * N);
      if (k > N) k = 2 * N - k;
      double b = beta[abs(i - j)] + beta[k];
      cr_assert(fabs(e[i] - (i == j) - b) < 1e-12, "B[%d][%d] = %g vs %g", i, j, e[i] - (i == j),
                b);
    }
  }
}

/* Odd and small sizes go through the same FFT-based transforms. */
Test(elastic, odd_sizes_match_naive_series)
{
  const int sizes[] = {37, 5, 101, 4};
  for (int k = 0; k < 4; k++) {
    int n = sizes[k];
    sl_grid *g;
    sl_elastic *e = layer(&g, n, -1.3e-6, 2.9e-6);
    double v[101], p[101], c[101], uf[102];
    for (int i = 0; i < n; i++) v[i] = 1e-8 * sin(0.61 * i * i + 0.3);
    sl_elastic_pressure(e, v, p);
    sl_elastic_us_faces(e, v, uf);
    naive_coeffs_n(v, c, n);
    double L = g->xmax - g->xmin, pm = 0, um = 0, pn[102], un[102]; /* i runs to n */
    for (int i = 0; i <= n; i++) {
      pn[i] = un[i] = 0;
      for (int m = 1; m < n; m++) {
        double lm = M_PI * m / L, s = 2.0 / g->dx * sin(M_PI * m / (2.0 * n));
        double a = P.gamma * s * s * sl_green_k(lm, P.s0) / P.mu;
        double pp = P.gamma * s * s * c[m] / (1 + a);
        if (i < n) pn[i] += 2 * pp * cos(lm * (g->x[i] - g->xmin));
        un[i] += 2 * (sl_green_iks(lm, P.s0) / P.mu) * pp * sin(lm * i * g->dx);
      }
      if (i < n) pm = fmax(pm, fabs(pn[i]));
      um = fmax(um, fabs(un[i]));
    }
    for (int i = 0; i < n; i++) cr_assert(fabs(p[i] - pn[i]) < 1e-12 * pm, "n = %d, cell %d", n, i);
    for (int i = 0; i <= n; i++)
      cr_assert(fabs(uf[i] - un[i]) < 1e-12 * um, "n = %d, face %d: %g vs %g", n, i, uf[i], un[i]);
    sl_elastic_destroy(&e);
    sl_grid_destroy(&g);
  }
}

/* The transforms exposed for mode-by-mode work (sl_field): against the naive
 * sums, and the cosine pair a round trip. */
Test(elastic, exposed_transforms_match_naive_sums)
{
  double v[N], X[N], back[N], c[N], s[N];
  profile(v);
  sl_elastic_cos_coefficients(E, v, X);
  naive_coeffs(v, c);
  for (int m = 0; m < N; m++) cr_assert(fabs(X[m] - c[m]) < 1e-14 * maxabs(v, N), "X_%d", m);
  sl_elastic_cos_series(E, X, back);
  for (int i = 0; i < N; i++) cr_assert(fabs(back[i] - v[i]) < 1e-14 * maxabs(v, N));
  sl_elastic_sin_series(E, X, s); /* X as sine coefficients; X[0] ignored */
  for (int i = 0; i < N; i++) {
    double xi = G->x[i] - G->xmin, sum = 0;
    for (int m = 1; m < N; m++) sum += 2 * X[m] * sin(lam(m) * xi);
    cr_assert(fabs(s[i] - sum) < 1e-14 * maxabs(v, N) * N, "sine series at cell %d", i);
  }
}

/* Makhoul's twiddles from the two small tables, at every k <= N/2 on odd,
 * even and large sizes: within 4 ulps of 2 cos and 2 sin evaluated here
 * directly (in long double, then rounded); k = 0 exactly 2 and 0. */
Test(elastic, twiddles_match_cos_sin)
{
  const long sizes[] = {4, 5, 12, 1023, 2048, 131075, 262144};
  for (int q = 0; q < 7; q++) {
    long n = sizes[q];
    sl_grid *g;
    sl_elastic *e = layer(&g, n, -20e-6, 20e-6);
    for (long k = 0; k <= n / 2; k++) {
      double c, s;
      sl_elastic_twiddle(e, k, &c, &s);
      long double th = (long double)M_PI * (long double)k / (2.0L * (long double)n);
      double rc = (double)(2.0L * cosl(th)), rs = (double)(2.0L * sinl(th));
      if (k == 0) {
        cr_assert(c == 2.0 && s == 0.0, "n = %ld: k = 0 gives %.17g, %.17g", n, c, s);
        continue;
      }
      double uc = nextafter(rc, INFINITY) - rc, us = nextafter(rs, INFINITY) - rs;
      cr_assert(fabs(c - rc) <= 4 * uc, "n = %ld, k = %ld: cos %.17g vs %.17g", n, k, c, rc);
      cr_assert(fabs(s - rs) <= 4 * us, "n = %ld, k = %ld: sin %.17g vs %.17g", n, k, s, rs);
    }
    sl_elastic_destroy(&e);
    sl_grid_destroy(&g);
  }
}

/* The sine series at the cell centres (u_s's) on odd and even sizes, in and
 * out of place (sl_elastic_dst3's reversal has a middle element for odd N;
 * 131075 runs the FFTs in place): against naive sums at a few cells. */
Test(elastic, sine_series_odd_and_even_sizes)
{
  const long sizes[] = {5, 12, 1023, 131075};
  for (int k = 0; k < 4; k++) {
    long n = sizes[k];
    sl_grid *g;
    sl_elastic *e = layer(&g, n, -20e-6, 20e-6);
    double *S = malloc(8 * n), *x = malloc(8 * n);
    cr_assert(S && x);
    for (long m = 0; m < n; m++) S[m] = 1e-8 * cos(0.37 * m + 0.2) / (1.0 + 0.01 * m);
    sl_elastic_sin_series(e, S, x);
    double sm = 0;
    for (long m = 1; m < n; m++) sm += fabs(S[m]);
    const long cells[] = {0, 1, n / 2, n - 2, n - 1};
    for (int q = 0; q < 5; q++) {
      long i = cells[q];
      long double sum = 0, xi = (i + 0.5L) / n;
      for (long m = 1; m < n; m++) sum += 2 * S[m] * sinl(M_PI * (long double)m * xi);
      cr_assert(fabs(x[i] - (double)sum) < 1e-14 * sm, "n = %ld, cell %ld: %g vs %g", n, i, x[i],
                (double)sum);
    }
    free(S), free(x);
    sl_elastic_destroy(&e);
    sl_grid_destroy(&g);
  }
}

/* Large sizes, even and odd, where elastic.c runs its FFTs in place
 * (FFT_INPLACE_MIN): a few cosine coefficients against naive sums, the
 * round trip, p = -gamma D2 (h - h0), and the nonlinear mass solve's
 * residual.  O(N) checks only: the naive series would be O(N^2). */
Test(elastic, large_in_place_sizes)
{
  const long sizes[] = {131072, 131075};
  for (int k = 0; k < 2; k++) {
    long n = sizes[k];
    sl_grid *g;
    sl_elastic *e = layer(&g, n, -20e-6, 20e-6);
    double *v = malloc(8 * n), *X = malloc(8 * n), *w = malloc(8 * n), *hm = malloc(8 * n),
           *p = malloc(8 * n), *y = malloc(8 * n), *uf = malloc(8 * (n + 1)),
           *dH = malloc(8 * (n + 1));
    cr_assert(v && X && w && hm && p && y && uf && dH);
    for (long i = 0; i < n; i++)
      v[i] = 1e-8 * (tanh((g->x[i] - 1e-6) / 3e-7) + 0.1 * sin(0.37 * i));
    double vm = maxabs(v, (int)n);
    sl_elastic_cos_coefficients(e, v, X);
    const long modes[] = {0, 1, 2, 777, n / 2, n - 2, n - 1};
    for (int q = 0; q < 7; q++) {
      long m = modes[q];
      long double s = 0;
      for (long i = 0; i < n; i++) s += v[i] * cosl(M_PI * (long double)m * (i + 0.5L) / n);
      cr_assert(fabs(X[m] - (double)(s / n)) < 1e-13 * vm, "n = %ld, X_%ld", n, m);
    }
    sl_elastic_cos_series(e, X, w);
    for (long i = 0; i < n; i++)
      cr_assert(fabs(w[i] - v[i]) < 1e-13 * vm, "n = %ld, cell %ld", n, i);
    sl_elastic_fields(e, v, hm, NULL, NULL, NULL);
    sl_elastic_pressure(e, v, p);
    /* the stencil amplifies the round-off of h - h0 by 4 |c| */
    double c = -P.gamma / (g->dx * g->dx), tol = 1e-13 * 4 * fabs(c) * maxabs(hm, (int)n);
    cr_assert(tol < 1e-5 * maxabs(p, (int)n));
    for (long i = 0; i < n; i++) {
      double l = hm[i > 0 ? i - 1 : 0], r = hm[i < n - 1 ? i + 1 : n - 1];
      cr_assert(fabs(p[i] - c * (l - 2 * hm[i] + r)) < tol, "n = %ld, cell %ld", n, i);
    }
    for (long j = 0; j <= n; j++) dH[j] = 0.4 * P.h2 * sin(1e-4 * j + 0.2);
    int it = sl_elastic_mass_solve(e, v, dH, y, 1e-13, 100);
    cr_assert(it >= 2, "n = %ld: %d iterations", n, it);
    sl_elastic_us_faces(e, y, uf);
    double h0 = sl_params_h0(&P);
    for (long i = 0; i < n; i++) {
      double fl = (h0 + dH[i]) * uf[i], fr = (h0 + dH[i + 1]) * uf[i + 1];
      double res = y[i] + (fr - fl) / g->dx - v[i];
      cr_assert(fabs(res) < 1e-10 * vm, "n = %ld, cell %ld residual %g", n, i, res);
    }
    free(v), free(X), free(w), free(hm), free(p), free(y), free(uf), free(dH);
    sl_elastic_destroy(&e);
    sl_grid_destroy(&g);
  }
}

/* The warm mass solve: the same solution as the cold one within the
 * tolerance, and fewer iterations for a right-hand side close to the last. */
Test(elastic, warm_mass_solve)
{
  double f[N], y[N], yw[N], dH[N + 1];
  profile(f);
  for (int j = 0; j <= N; j++) dH[j] = 0.4 * P.h2 * sin(0.7 * j + 0.2);
  int cold = sl_elastic_mass_solve(E, f, dH, y, 1e-13, 100);
  cr_assert_eq(sl_elastic_mass_solve_warm(E, f, dH, yw, 1e-13, 100), cold,
               "first call: no history");
  for (int i = 0; i < N; i++) f[i] *= 1.0 + 1e-6 * cos(0.3 * i); /* a nearby rate */
  for (int j = 0; j <= N; j++) dH[j] *= 1.0 + 1e-6;
  cold = sl_elastic_mass_solve(E, f, dH, y, 1e-13, 100);
  int warm = sl_elastic_mass_solve_warm(E, f, dH, yw, 1e-13, 100);
  cr_assert(warm >= 1 && warm < cold, "warm %d, cold %d iterations", warm, cold);
  for (int i = 0; i < N; i++) cr_assert(fabs(yw[i] - y[i]) < 1e-12 * maxabs(y, N), "cell %d", i);
}

/* Order 4, where the operator keeps neither lambda_m nor u_s's symbol (it
 * forms them per mode): u_s at the cell centres (sl_elastic_fields) and at
 * the faces (sl_elastic_us_faces) against the naive sine series of the
 * header, sum_m w (i k_s~/mu) p^_m sin(lambda_m (x - xmin)) with p^_m =
 * gamma s2_m C_m/(1 + a_m) and s2_m the fourth-order Laplacian's symbol
 * (at the faces, point values: divided by sinc(theta_m/2)); and M0 v = v + h0 D u_s(v) at the faces, as at order 2. */
Test(elastic, order_4_us_from_formed_symbols)
{
  sl_params q = P;
  q.order = 4;
  sl_elastic *e;
  cr_assert_eq(sl_elastic_create(&e, &q, G, NULL), 0);
  cr_assert_null(sl_elastic_symbol_sigma(e), "order 4 keeps no sigma/lambda array here");
  double D[N], us[N], uf[N + 1], w[N], c[N], un[N], ufn[N + 1];
  profile(D);
  sl_elastic_fields(e, D, NULL, NULL, us, NULL);
  sl_elastic_us_faces(e, D, uf);
  naive_coeffs(D, c);
  for (int i = 0; i <= N; i++) {
    double xc = G->x[i < N ? i : 0] - G->xmin, xf = i * G->dx;
    double su = 0, sf = 0;
    for (int m = 1; m < N; m++) {
      double k = sl_green_k(lam(m), P.s0), iks = sl_green_iks(lam(m), P.s0);
      double s2 = sl_stencil_laplacian_symbol(4, m, N, G->dx);
      double pp = P.gamma * s2 * c[m] / (1 + P.gamma * s2 * k / P.mu);
      su += 2.0 * (iks / P.mu) * pp * sin(lam(m) * xc);
      /* the faces carry point values: the series of the cell averages'
       * sine coefficient over sinc(theta/2) = sigma/lambda */
      sf += 2.0 * (iks / P.mu) * pp * (lam(m) / sqrt(sig2(m))) * sin(lam(m) * xf);
    }
    if (i < N) un[i] = su;
    ufn[i] = sf;
  }
  for (int i = 0; i < N; i++)
    cr_expect(fabs(us[i] - un[i]) < 1e-12 * maxabs(un, N), "u_s at %d: %g vs %g", i, us[i], un[i]);
  for (int i = 0; i <= N; i++)
    cr_expect(fabs(uf[i] - ufn[i]) < 1e-12 * maxabs(ufn, N + 1), "face %d: %g vs %g", i, uf[i],
              ufn[i]);
  for (int i = 0; i < N; i++) w[i] = D[i];
  sl_elastic_apply_m0(e, w);
  double h0 = sl_params_h0(&q);
  for (int i = 0; i < N; i++) {
    double ref = D[i] + h0 * (uf[i + 1] - uf[i]) / G->dx;
    cr_expect(fabs(w[i] - ref) < 1e-12 * maxabs(D, N), "M0 at cell %d", i);
  }
  sl_elastic_destroy(&e);
}
