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
 * the cosine series with coefficients sigma_m c_m, which makes M0 diagonal;
 * conversely the face values are dx times the running sum of that cosine
 * series over the cells (u_s = 0 on face 0), which is how they are computed:
 * one cosine transform instead of a DST-I of the awkward size N-1.
 *
 * The DCT-II and DCT-III (FFTW's REDFT10/REDFT01 conventions) are computed
 * through one real FFT of size N each, by Makhoul's even/odd reordering
 * (IEEE Trans. ASSP 28, 1980): FFTW's own REDFT10 measured 3-5 times slower
 * than its r2c of the same size here.  Plans are made once with
 * FFTW_ESTIMATE (FFTW_MEASURE costs 0.1-0.3 s, more than a whole run).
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
  double *sig;   /* sigma_m */
  double *chat, *yhat; /* coefficient scratch, n each */
  double *w0, *w1, *w2; /* work, n + 1 each */
  double *fv, *tc, *ts; /* Makhoul: reordered real data, twiddles 2 cos/sin(pi k/(2N)) */
  fftw_complex *fV;     /* n/2 + 1 */
  fftw_plan r2c, c2r, dst_cell;
};

/* out = REDFT10(in) = 2 sum_j in_j cos(pi (2j+1) k/(2N)).  in may equal out.
 * Local restrict pointers let the compiler keep everything in registers. */
static void dct2(sl_elastic *e, const double *in, double *out)
{
  long n = e->n, h = n / 2;
  double *restrict v = e->fv;
  const double *restrict tc = e->tc, *restrict ts = e->ts;
  const double *restrict V = (const double *)e->fV; /* re, im interleaved */
  for (long j = 0; 2 * j < n; j++) v[j] = in[2 * j];
  for (long j = 0; 2 * j + 1 < n; j++) v[n - 1 - j] = in[2 * j + 1];
  fftw_execute(e->r2c);
  for (long k = 0; k <= h; k++) out[k] = tc[k] * V[2 * k] + ts[k] * V[2 * k + 1];
  for (long k = h + 1; k < n; k++) out[k] = tc[k] * V[2 * (n - k)] - ts[k] * V[2 * (n - k) + 1];
}

/* out = REDFT01(in) = in_0 + 2 sum_{m>=1} in_m cos(pi m (2k+1)/(2N)). */
static void dct3(sl_elastic *e, const double *in, double *out)
{
  long n = e->n, h = n / 2;
  double *restrict V = (double *)e->fV;
  const double *restrict tc = e->tc, *restrict ts = e->ts;
  /* tc, ts hold 2 cos, 2 sin (the DCT-II's factor 2): halve them here. */
  V[0] = 0.5 * in[0] * tc[0];
  V[1] = 0.5 * in[0] * ts[0];
  for (long k = 1; k <= h; k++) {
    double a = in[k], b = in[n - k];
    V[2 * k] = 0.5 * (a * tc[k] + b * ts[k]);
    V[2 * k + 1] = 0.5 * (a * ts[k] - b * tc[k]);
  }
  fftw_execute(e->c2r);
  const double *restrict v = e->fv;
  for (long j = 0; 2 * j < n; j++) out[2 * j] = v[j];
  for (long j = 0; 2 * j + 1 < n; j++) out[2 * j + 1] = v[n - 1 - j];
}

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
  double **arrs[] = {&e->a, &e->m0, &e->to_p, &e->to_h, &e->to_us, &e->sig, &e->chat,
                     &e->yhat, &e->w0, &e->w1, &e->w2, &e->fv, &e->tc, &e->ts};
  for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) {
    *arrs[k] = fftw_array(n + 1);
    if (!*arrs[k]) {
      sl_elastic_destroy(&e);
      SL_ERROR(SL_ERR_NOMEM, "out of memory for elastic symbols (%ld modes)", n);
    }
  }
  e->fV = fftw_malloc((size_t)(n / 2 + 1) * sizeof(fftw_complex));
  if (!e->fV) {
    sl_elastic_destroy(&e);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the FFT buffer (%ld points)", n);
  }
  /* Plan before filling anything: planning may overwrite the arrays. */
  int nn = (int)n;
  e->r2c = fftw_plan_dft_r2c_1d(nn, e->fv, e->fV, FFTW_ESTIMATE);
  e->c2r = fftw_plan_dft_c2r_1d(nn, e->fV, e->fv, FFTW_ESTIMATE);
  e->dst_cell = fftw_plan_r2r_1d(nn, e->w1, e->w2, FFTW_RODFT01, FFTW_ESTIMATE);
  if (!e->r2c || !e->c2r || !e->dst_cell) {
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
    e->sig[m] = s;
    e->tc[m] = 2.0 * cos(M_PI * (double)m / (2.0 * (double)n));
    e->ts[m] = 2.0 * sin(M_PI * (double)m / (2.0 * (double)n));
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
  if (e->r2c) fftw_destroy_plan(e->r2c);
  if (e->c2r) fftw_destroy_plan(e->c2r);
  if (e->dst_cell) fftw_destroy_plan(e->dst_cell);
  double *arrs[] = {e->a, e->m0, e->to_p, e->to_h, e->to_us, e->sig, e->chat, e->yhat,
                    e->w0, e->w1, e->w2, e->fv, e->tc, e->ts};
  for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) fftw_free(arrs[k]);
  fftw_free(e->fV);
  free(e);
  *E = NULL;
}

/* w1 <- raw REDFT10 coefficients of x. */
static void forward(sl_elastic *e, const double *x) { dct2(e, x, e->w1); }

/* y <- REDFT01(w1). */
static void backward(sl_elastic *e, double *y) { dct3(e, e->w1, y); }

/* u[0..N] <- u_s at the faces from normalised Delta coefficients c: the
 * running sum of the cosine series with coefficients sigma_m to_us_m c_m. */
static void faces_from(sl_elastic *e, const double *c, double *u)
{
  long n = e->n;
  e->w1[0] = 0.0;
  for (long m = 1; m < n; m++) e->w1[m] = e->sig[m] * e->to_us[m] * c[m];
  dct3(e, e->w1, e->w2);
  u[0] = 0.0;
  for (long j = 1; j < n; j++) u[j] = u[j - 1] + e->dx * e->w2[j - 1];
  u[n] = 0.0; /* exactly; the running sum reaches it up to round-off */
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
  for (long m = 0; m < n; m++) e->chat[m] = e->w1[m] * inv2n;
  faces_from(e, e->chat, us_f);
}

int sl_elastic_mass_solve(sl_elastic *e, const double *f, const double *dH,
                          double *ydot, double tol, int maxit)
{
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n), idx = 1.0 / e->dx;
  double *fh = e->chat, *yh = e->yhat, *u = e->w0, *r = e->w2;
  forward(e, f);
  for (long m = 0; m < n; m++) yh[m] = fh[m] = e->w1[m] * inv2n / e->m0[m];
  int it = 1;
  if (dH) {
    int converged = 0;
    for (it = 1; it <= maxit && !converged; it++) {
      faces_from(e, yh, u); /* u_s rate at the faces for the current ydot */
      for (long i = 0; i < n; i++) r[i] = (dH[i + 1] * u[i + 1] - dH[i] * u[i]) * idx;
      forward(e, r);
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

int sl_elastic_prec_apply(sl_elastic *e, const double *r, double *z, int with_m0,
                          const double *c, int (*solve)(void *ctx, double *y), void *ctx)
{
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n);
  double *y0 = e->yhat; /* normalised coefficients of y = M0 r */
  forward(e, r);
  for (long m = 0; m < n; m++) y0[m] = e->w1[m] * inv2n * (with_m0 ? e->m0[m] : 1.0);
  if (with_m0)
    dct3(e, y0, z);
  else if (z != r)
    memcpy(z, r, (size_t)n * sizeof(double));
  int rc = solve(ctx, z);
  if (rc) return rc;
  forward(e, z);
  for (long m = 0; m < n; m++) e->w1[m] = (1.0 + e->a[m]) * (e->w1[m] * inv2n + c[m] * y0[m]);
  backward(e, z);
  return 0;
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

void sl_elastic_cos_coefficients(sl_elastic *e, const double *x, double *X)
{
  double inv2n = 1.0 / (2.0 * (double)e->n);
  forward(e, x);
  for (long m = 0; m < e->n; m++) X[m] = e->w1[m] * inv2n;
}

void sl_elastic_cos_series(sl_elastic *e, const double *X, double *x)
{
  memcpy(e->w1, X, (size_t)e->n * sizeof(double));
  backward(e, x);
}

void sl_elastic_sin_series(sl_elastic *e, const double *S, double *x)
{
  long n = e->n;
  for (long m = 1; m < n; m++) e->w1[m - 1] = S[m];
  e->w1[n - 1] = 0.0; /* as in sl_elastic_fields: no m = N mode */
  fftw_execute(e->dst_cell);
  memcpy(x, e->w2, (size_t)n * sizeof(double));
}
