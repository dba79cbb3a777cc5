/*
 * elastic.c - the elastic layer through cosine/sine transforms (see sl_elastic.h).
 *
 * Normalisation: for cell data x, X = REDFT10(x)/(2N) are the coefficients of
 *   x_i = X_0 + 2 sum_{m>=1} X_m cos(pi m (i + 1/2)/N),  i.e. x = REDFT01(X).
 * A cosine mode 2 X_m cos(lambda_m (x - xmin)) of the pressure gives the sine
 * mode 2 X_m (i k_s~/mu) sin(lambda_m (x - xmin)) of u_s.  At the faces
 * (x - xmin = j dx, j = 1..N-1) that is RODFT00 of size N-1 (input index m-1);
 * at the cell centres it is RODFT01 of size N with the m = N input set to 0.
 * The face-to-cell difference of a face sine series with coefficients c_m is
 * the cosine series with coefficients sigma_m c_m, which makes M0 diagonal.
 *
 * FFTW plans are made once with FFTW_ESTIMATE (FFTW_MEASURE costs 0.1-0.3 s
 * here, more than a whole run) on fftw_malloc'ed work arrays; callers' arrays
 * are copied in and out, which costs far less than a transform.
 */
#include "sl_elastic.h"

#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sl_error.h"
#include "sl_green.h"

const sl_kernel sl_kernel_paper = {sl_green_k, sl_green_iks};

struct sl_elastic {
  long n;
  double dx, h0;
  double *a;     /* a_m */
  double *m0;    /* M0 symbol */
  double *to_p;  /* Delta coefficient (raw REDFT10) -> p coefficient, with 1/(2N) */
  double *to_h;  /* Delta coefficient (raw) -> (h - h0) coefficient, with 1/(2N) */
  double *to_us; /* Delta coefficient (normalised) -> u_s sine coefficient */
  double *chat, *yhat; /* coefficient scratch, n each */
  double *w0, *w1, *w2; /* transform buffers, n + 1 each */
  fftw_plan dct, idct, dst_face, dst_cell;
};

static double *fftw_array(long n) { return fftw_malloc((size_t)n * sizeof(double)); }

int sl_elastic_create(sl_elastic **E, const sl_params *p, const sl_grid *g,
                      const sl_kernel *kernel)
{
  if (!E || !p || !g || g->n < 4 || !(p->mu > 0) || !(p->s0 > 0))
    SL_ERROR(SL_ERR_INVALID, "elastic operator needs an elastic substrate and >= 4 cells");
  if (!kernel) kernel = &sl_kernel_paper;
  long n = g->n;
  sl_elastic *e = calloc(1, sizeof *e);
  if (!e) SL_ERROR(SL_ERR_NOMEM, "out of memory for the elastic operator");
  e->n = n;
  e->dx = g->dx;
  e->h0 = sl_params_h0(p);
  double **arrs[] = {&e->a, &e->m0, &e->to_p, &e->to_h, &e->to_us, &e->chat,
                     &e->yhat, &e->w0, &e->w1, &e->w2};
  for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) {
    *arrs[k] = fftw_array(n + 1);
    if (!*arrs[k]) {
      sl_elastic_destroy(&e);
      SL_ERROR(SL_ERR_NOMEM, "out of memory for elastic symbols (%ld modes)", n);
    }
  }
  /* Plan before filling anything: planning may overwrite the arrays. */
  int nn = (int)n, nm1 = (int)(n - 1);
  e->dct = fftw_plan_r2r_1d(nn, e->w0, e->w1, FFTW_REDFT10, FFTW_ESTIMATE);
  e->idct = fftw_plan_r2r_1d(nn, e->w1, e->w0, FFTW_REDFT01, FFTW_ESTIMATE);
  e->dst_face = fftw_plan_r2r_1d(nm1, e->w1, e->w2, FFTW_RODFT00, FFTW_ESTIMATE);
  e->dst_cell = fftw_plan_r2r_1d(nn, e->w1, e->w2, FFTW_RODFT01, FFTW_ESTIMATE);
  if (!e->dct || !e->idct || !e->dst_face || !e->dst_cell) {
    sl_elastic_destroy(&e);
    SL_ERROR(SL_ERR_LIB, "FFTW could not make a plan for %ld points", n);
  }

  double L = g->xmax - g->xmin, gam = p->gamma, mu = p->mu, s0 = p->s0;
  double inv2n = 1.0 / (2.0 * (double)n);
  for (long m = 0; m < n; m++) {
    double lam = M_PI * (double)m / L;
    double s = (2.0 / g->dx) * sin(M_PI * (double)m / (2.0 * (double)n));
    double s2 = s * s;
    double k = m ? kernel->k(lam, s0) : 0.0;
    double iks = m ? kernel->iks(lam, s0) : 0.0;
    double a = gam * s2 * k / mu;
    double us = (iks / mu) * gam * s2 / (1.0 + a);
    e->a[m] = a;
    e->to_h[m] = inv2n / (1.0 + a);
    e->to_p[m] = gam * s2 * e->to_h[m];
    e->to_us[m] = us;
    e->m0[m] = 1.0 + e->h0 * s * us;
  }
  *E = e;
  return SL_OK;
}

void sl_elastic_destroy(sl_elastic **E)
{
  if (!E || !*E) return;
  sl_elastic *e = *E;
  if (e->dct) fftw_destroy_plan(e->dct);
  if (e->idct) fftw_destroy_plan(e->idct);
  if (e->dst_face) fftw_destroy_plan(e->dst_face);
  if (e->dst_cell) fftw_destroy_plan(e->dst_cell);
  double *arrs[] = {e->a, e->m0, e->to_p, e->to_h, e->to_us, e->chat, e->yhat,
                    e->w0, e->w1, e->w2};
  for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) fftw_free(arrs[k]);
  free(e);
  *E = NULL;
}

/* w1 <- raw REDFT10 coefficients of x. */
static void forward(sl_elastic *e, const double *x)
{
  memcpy(e->w0, x, (size_t)e->n * sizeof(double));
  fftw_execute(e->dct);
}

/* y <- REDFT01(w1). */
static void backward(sl_elastic *e, double *y)
{
  fftw_execute(e->idct);
  memcpy(y, e->w0, (size_t)e->n * sizeof(double));
}

/* v <- C^-1 diag(sym) C v, with sym the plain symbol (normalisation added). */
static void apply_symbol(sl_elastic *e, double *v, const double *s1, const double *s2)
{
  double inv2n = 1.0 / (2.0 * (double)e->n);
  forward(e, v);
  for (long m = 0; m < e->n; m++) {
    double f = inv2n;
    if (s1) f *= s1[m];
    if (s2) f *= s2[m];
    e->w1[m] *= f;
  }
  backward(e, v);
}

void sl_elastic_pressure(sl_elastic *e, const double *Delta, double *p)
{
  forward(e, Delta);
  for (long m = 0; m < e->n; m++) e->w1[m] *= e->to_p[m];
  backward(e, p);
}

void sl_elastic_fields(sl_elastic *e, const double *Delta, double *hmh0,
                       double *delta, double *us, double *p)
{
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n);
  forward(e, Delta);
  memcpy(e->chat, e->w1, (size_t)n * sizeof(double));
  if (hmh0) {
    for (long m = 0; m < n; m++) e->w1[m] = e->chat[m] * e->to_h[m];
    backward(e, hmh0);
  }
  if (delta) {
    /* delta^ = (h - h0)^ - Delta^ = -a/(1+a) Delta^: no cancellation. */
    for (long m = 0; m < n; m++) e->w1[m] = -e->chat[m] * e->a[m] * e->to_h[m];
    backward(e, delta);
  }
  if (p) {
    for (long m = 0; m < n; m++) e->w1[m] = e->chat[m] * e->to_p[m];
    backward(e, p);
  }
  if (us) {
    for (long m = 1; m < n; m++) e->w1[m - 1] = e->to_us[m] * e->chat[m] * inv2n;
    e->w1[n - 1] = 0.0; /* no m = N mode in a DCT-II of size N */
    fftw_execute(e->dst_cell);
    memcpy(us, e->w2, (size_t)n * sizeof(double));
  }
}

void sl_elastic_us_faces(sl_elastic *e, const double *Delta, double *us_f)
{
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n);
  forward(e, Delta);
  for (long m = 1; m < n; m++) e->w1[m - 1] = e->to_us[m] * e->w1[m] * inv2n;
  fftw_execute(e->dst_face);
  us_f[0] = 0.0;
  memcpy(us_f + 1, e->w2, (size_t)(n - 1) * sizeof(double));
  us_f[n] = 0.0;
}

int sl_elastic_mass_solve(sl_elastic *e, const double *f, const double *dH,
                          double *ydot, double tol, int maxit)
{
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n), idx = 1.0 / e->dx;
  double *fh = e->chat, *yh = e->yhat;
  forward(e, f);
  for (long m = 0; m < n; m++) yh[m] = fh[m] = e->w1[m] * inv2n / e->m0[m];
  int it = 1;
  if (dH) {
    int converged = 0;
    for (it = 1; it <= maxit && !converged; it++) {
      /* u_s at faces 1..N-1 from the current estimate of ydot. */
      for (long m = 1; m < n; m++) e->w1[m - 1] = e->to_us[m] * yh[m];
      fftw_execute(e->dst_face);
      /* r = D (dH u_s), with u_s = 0 on the end faces. */
      const double *u = e->w2;
      e->w0[0] = dH[1] * u[0] * idx;
      for (long i = 1; i < n - 1; i++) e->w0[i] = (dH[i + 1] * u[i] - dH[i] * u[i - 1]) * idx;
      e->w0[n - 1] = -dH[n - 1] * u[n - 2] * idx;
      fftw_execute(e->dct);
      double num = 0.0, den = 0.0;
      for (long m = 0; m < n; m++) {
        double y = fh[m] - e->w1[m] * inv2n / e->m0[m];
        double d = y - yh[m];
        num += d * d;
        den += y * y;
        yh[m] = y;
      }
      converged = num <= tol * tol * den;
    }
    it--;
    if (!converged) return -1;
  }
  memcpy(e->w1, yh, (size_t)n * sizeof(double));
  backward(e, ydot);
  return it;
}

void sl_elastic_apply_m0(sl_elastic *e, double *v) { apply_symbol(e, v, e->m0, NULL); }

void sl_elastic_apply_one_plus_a(sl_elastic *e, double *v)
{
  /* 1 + a = 1/(2N to_h): use a local symbol without allocating. */
  double inv2n = 1.0 / (2.0 * (double)e->n);
  forward(e, v);
  for (long m = 0; m < e->n; m++) e->w1[m] *= (1.0 + e->a[m]) * inv2n;
  backward(e, v);
}

void sl_elastic_apply_m0_one_plus_a(sl_elastic *e, double *v)
{
  double inv2n = 1.0 / (2.0 * (double)e->n);
  forward(e, v);
  for (long m = 0; m < e->n; m++) e->w1[m] *= e->m0[m] * (1.0 + e->a[m]) * inv2n;
  backward(e, v);
}

int sl_elastic_band_kernel(const sl_elastic *e, int with_m0, double *beta)
{
  long n = e->n;
  double *in = fftw_array(n + 1), *out = fftw_array(n + 1);
  fftw_plan plan = NULL;
  if (in && out) plan = fftw_plan_r2r_1d((int)(n + 1), in, out, FFTW_REDFT00, FFTW_ESTIMATE);
  if (!plan) {
    fftw_free(in);
    fftw_free(out);
    SL_ERROR(SL_ERR_LIB, "could not plan the %ld-point DCT-I of the band kernel", n + 1);
  }
  for (long m = 0; m < n; m++) in[m] = (with_m0 ? e->m0[m] : 1.0) * (1.0 + e->a[m]) - 1.0;
  in[n] = 0.0;
  fftw_execute(plan);
  for (long k = 0; k <= n; k++) beta[k] = out[k] / (2.0 * (double)n);
  fftw_destroy_plan(plan);
  fftw_free(in);
  fftw_free(out);
  return SL_OK;
}

const double *sl_elastic_symbol_a(const sl_elastic *e) { return e->a; }

const double *sl_elastic_symbol_m0(const sl_elastic *e) { return e->m0; }
