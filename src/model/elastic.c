/*
 * elastic.c - the elastic layer through cosine/sine transforms (see sl_elastic.h).
 *
 * Normalisation: for cell data x, X = REDFT10(x)/(2N) are the coefficients of
 *   x_i = X_0 + 2 sum_{m>=1} X_m cos(pi m (i + 1/2)/N),  i.e. x = REDFT01(X).
 * A cosine mode 2 X_m cos(lambda_m (x - xmin)) of the pressure gives the sine
 * mode 2 X_m (i k_s~/mu) sin(lambda_m (x - xmin)) of u_s.  At the faces
 * (x - xmin = j dx, j = 1..N-1) that is RODFT00 of size N-1 (input index m-1);
 * at the cell centres it is RODFT01 of size N with the m = N input set to 0
 * (through the DCT-III: sl_elastic_dst3).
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
 * FFTW_ESTIMATE (FFTW_MEASURE costs 0.1-0.3 s, more than a whole run, and
 * 4-8 s at 262144 points; its choice depends on timings, so the output would
 * not be reproducible).  From FFT_INPLACE_MIN points on the r2c/c2r pair
 * works in place (fV overlays fv): FFTW_ESTIMATE's out-of-place plans for
 * large sizes stride through memory badly; measured (r2c + c2r, medians,
 * loaded 2-core machine) in-place/out-of-place time 1.3-1.5 at 131072
 * points and 0.5 at 262144, but 0.8-1.2 at 2048-65536.
 *
 * Fused spectral passes.  The half-complex spectrum V of the reordered data
 * holds the DCT-II coefficients in pairs: V_k gives X_k = tc_k Re V_k +
 * ts_k Im V_k and X_{N-k} = tc_{N-k} Re V_k - ts_{N-k} Im V_k (tc_k = 2 cos(k theta),
 * ts_k = 2 sin(k theta) = tc_{N-k}, theta = pi/(2N), both formed per k by angle
 * addition from tables of about 2 sqrt(N/2) entries, TW_LOOP), and the DCT-III
 * of coefficients Y needs exactly V'_k = (Y_k tc_k + Y_{N-k} ts_k,
 * Y_k ts_k - Y_{N-k} tc_k)/2 (with Y_N = 0 for k = 0; for even N, k = N/2
 * pairs with itself).  So an operation that is diagonal in cosine space
 * (a symbol product, the drag iteration's update) is done in one pass over
 * V, in place, between the r2c and the c2r (MODE_PASS below): no
 * coefficient array is written and read back, and dct2's post-processing
 * and dct3's pre-processing cost nothing extra.  The arithmetic per
 * coefficient is the same as dct2, the diagonal operation, dct3 in turn
 * (same operands, same order), so the results are the same to the bit (the
 * drag iteration's convergence sums alone run in pair order, which can move
 * its stopping decision by one iteration where it is borderline).
 * Likewise the even/odd reordering is folded into the real-space loops that
 * produce the transform's input or consume its output (load(), store(),
 * the drag iteration's face pass).
 */
#include "sl_elastic.h"

#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "elastic_internal.h"
#include "sl_error.h"
#include "sl_green.h"
#include "sl_stencil.h"

const sl_kernel sl_kernel_paper = {sl_green_k_nu, sl_green_iks_nu};

#define FFT_INPLACE_MIN 131072

/* The twiddles of one block of modes k = a twb + b, b < NB, into TK, TQ
 * (2 cos, 2 sin), from the coarse angle's C1, S1 and the fine tables CB, SB:
 * a loop of its own, which the compiler vectorises. */
#define TW_BLOCK(C1, S1, CB, SB, TK, TQ, NB)                                                       \
  for (long b_ = 0; b_ < (NB); b_++) {                                                             \
    (TK)[b_] = (C1) * (CB)[b_] - (S1) * (SB)[b_];                                                  \
    (TQ)[b_] = (S1) * (CB)[b_] + (C1) * (SB)[b_];                                                  \
  }

/* For K = K0..K1 (0 <= K0, K1 <= N/2), BODY with C = 2 cos(K theta) and
 * S = 2 sin(K theta), theta = pi/(2N), by angle addition from tw (see
 * elastic_internal.h): the coarse angle a twb theta held per block of twb
 * modes, the fine one b theta read in turn.  BODY has no top-level comma. */
#define TW_LOOP(e, K, C, S, K0, K1, BODY)                                                          \
  do {                                                                                             \
    const long tb_ = (e)->twb, k0_ = (K0), k1_ = (K1);                                             \
    const double *restrict ca_ = (e)->tw, *restrict sa_ = ca_ + tb_;                               \
    const double *restrict cb_ = sa_ + tb_, *restrict sb_ = cb_ + tb_;                             \
    double *restrict tk_ = (e)->tw + 4 * tb_, *restrict tq_ = tk_ + tb_;                           \
    for (long a_ = k0_ / tb_; a_ * tb_ <= k1_; a_++) {                                             \
      const double c1_ = ca_[a_], s1_ = sa_[a_];                                                   \
      const long o_ = a_ * tb_;                                                                    \
      const long lo_ = k0_ > o_ ? k0_ : o_, hi_ = o_ + tb_ - 1 < k1_ ? o_ + tb_ - 1 : k1_;         \
      TW_BLOCK(c1_, s1_, cb_, sb_, tk_, tq_, hi_ - o_ + 1);                                        \
      for (long K = lo_; K <= hi_; K++) {                                                          \
        const double C = tk_[K - o_];                                                              \
        const double S = tq_[K - o_];                                                              \
        BODY;                                                                                      \
      }                                                                                            \
    }                                                                                              \
  } while (0)

void sl_elastic_twiddle(const sl_elastic *e, long k, double *c, double *s)
{
  long tb = e->twb, a = k / tb, b = k - a * tb;
  const double *ca = e->tw, *sa = ca + tb, *cb = sa + tb, *sb = cb + tb;
  *c = ca[a] * cb[b] - sa[a] * sb[b];
  *s = sa[a] * cb[b] + ca[a] * sb[b];
}

/* out = REDFT10(in) = 2 sum_j in_j cos(pi (2j+1) k/(2N)).  in may equal out.
 * Local restrict pointers let the compiler keep everything in registers. */
static void dct2(sl_elastic *e, const double *in, double *out)
{
  long n = e->n, h = n / 2;
  double *restrict v = e->fv;
  const double *restrict V = (const double *)e->fV; /* re, im interleaved */
  for (long j = 0; 2 * j < n; j++) v[j] = in[2 * j];
  for (long j = 0; 2 * j + 1 < n; j++) v[n - 1 - j] = in[2 * j + 1];
  fftw_execute(e->r2c);
  /* out_k for k <= N/2 and out_{N-q} for 1 <= q < N - N/2, with
   * 2 cos((N - q) theta) = 2 sin(q theta) */
  TW_LOOP(e, k, c, s, 0, h, {
    out[k] = c * V[2 * k] + s * V[2 * k + 1];
    if (k >= 1 && k < n - h) out[n - k] = s * V[2 * k] - c * V[2 * k + 1];
  });
}

/* out = REDFT01(in) = in_0 + 2 sum_{m>=1} in_m cos(pi m (2k+1)/(2N)). */
void sl_elastic_dct3(sl_elastic *e, const double *in, double *out)
{
  long n = e->n, h = n / 2;
  double *restrict V = (double *)e->fV;
  /* the twiddles are 2 cos, 2 sin (the DCT-II's factor 2): halve them here */
  V[0] = 0.5 * in[0] * 2.0;
  V[1] = 0.5 * in[0] * 0.0;
  TW_LOOP(e, k, c, s, 1, h, {
    double a = in[k];
    double b = in[n - k];
    V[2 * k] = 0.5 * (a * c + b * s);
    V[2 * k + 1] = 0.5 * (a * s - b * c);
  });
  fftw_execute(e->c2r);
  const double *restrict v = e->fv;
  for (long j = 0; 2 * j < n; j++) out[2 * j] = v[j];
  for (long j = 0; 2 * j + 1 < n; j++) out[2 * j + 1] = v[n - 1 - j];
}

/* out = RODFT01(in) = (-1)^k in_{N-1} + 2 sum_{j<N-1} in_j sin(pi (j+1)(2k+1)/(2N)),
 * by RODFT01(x)_k = (-1)^k REDFT01(x reversed)_k (j -> N-1-j turns each sine
 * into (-1)^k times a cosine): one more use of dct3's real FFT, rather than
 * a plan of its own, with its own twiddles and execution buffers.
 * in (n values) is reversed in place. */
void sl_elastic_dst3(sl_elastic *e, double *in, double *out)
{
  long n = e->n;
  for (long j = 0; j < n - 1 - j; j++) {
    double t = in[j];
    in[j] = in[n - 1 - j];
    in[n - 1 - j] = t;
  }
  sl_elastic_dct3(e, in, out);
  for (long k = 1; k < n; k += 2) out[k] = -out[k];
}

/* fV <- the r2c of the reordered x: dct2's first half. */
static void load(sl_elastic *e, const double *x)
{
  long n = e->n, j;
  double *restrict v = e->fv;
  for (j = 0; 2 * j + 1 < n; j++) { /* one pass over x */
    v[j] = x[2 * j];
    v[n - 1 - j] = x[2 * j + 1];
  }
  if (2 * j < n) v[j] = x[2 * j]; /* odd n: the last even cell */
  fftw_execute(e->r2c);
}

/* y <- the c2r of fV, reordered back: dct3's second half. */
static void store(sl_elastic *e, double *y)
{
  long n = e->n;
  fftw_execute(e->c2r);
  const double *restrict v = e->fv;
  long j;
  for (j = 0; 2 * j + 1 < n; j++) { /* one pass over y */
    y[2 * j] = v[j];
    y[2 * j + 1] = v[n - 1 - j];
  }
  if (2 * j < n) y[2 * j] = v[j];
}

/* One pass over the spectrum fV (see the banner): for every mode M (an
 * index-valued name declared here) with raw DCT-II coefficient X (the value
 * dct2 would give), BODY sets Y, the coefficient the following DCT-III
 * takes; fV then holds that DCT-III's spectrum.  BODY runs for M = 0, then
 * for the pairs (k, N - k) in turn, then for M = N/2 if N is even. */
#define MODE_PASS(e, M, X, Y, BODY)                                                                \
  do {                                                                                             \
    long n_ = (e)->n;                                                                              \
    double *restrict V_ = (double *)(e)->fV;                                                       \
    const long tb_ = (e)->twb, k1_ = (n_ - 1) / 2; /* the pairs: 1 <= k < N/2 */                   \
    const double *restrict ca_ = (e)->tw, *restrict sa_ = ca_ + tb_;                               \
    const double *restrict cb_ = sa_ + tb_, *restrict sb_ = cb_ + tb_;                             \
    double *restrict tkb_ = (e)->tw + 4 * tb_, *restrict tqb_ = tkb_ + tb_;                        \
    {                                                                                              \
      const long M = 0;                                                                            \
      const double X = 2.0 * V_[0] + 0.0 * V_[1];                                                  \
      double Y;                                                                                    \
      BODY;                                                                                        \
      V_[0] = 0.5 * Y * 2.0;                                                                       \
      V_[1] = 0.5 * Y * 0.0;                                                                       \
    }                                                                                              \
    for (long a_ = 0; a_ * tb_ <= k1_; a_++) {                                                     \
      const double c1_ = ca_[a_], s1_ = sa_[a_];                                                   \
      const long o_ = a_ * tb_;                                                                    \
      const long lo_ = o_ > 1 ? o_ : 1, hi_ = o_ + tb_ - 1 < k1_ ? o_ + tb_ - 1 : k1_;             \
      TW_BLOCK(c1_, s1_, cb_, sb_, tkb_, tqb_, hi_ - o_ + 1);                                      \
      for (long k_ = lo_; k_ <= hi_; k_++) {                                                       \
        long q_ = n_ - k_;                                                                         \
        const double tk_ = tkb_[k_ - o_]; /* 2 cos(k theta) */                                     \
        const double tq_ = tqb_[k_ - o_]; /* 2 sin = 2 cos(q theta) */                             \
        double re_ = V_[2 * k_], im_ = V_[2 * k_ + 1], ya_, yb_;                                   \
        {                                                                                          \
          const long M = k_;                                                                       \
          const double X = tk_ * re_ + tq_ * im_;                                                  \
          double Y;                                                                                \
          BODY;                                                                                    \
          ya_ = Y;                                                                                 \
        }                                                                                          \
        {                                                                                          \
          const long M = q_;                                                                       \
          const double X = tq_ * re_ - tk_ * im_;                                                  \
          double Y;                                                                                \
          BODY;                                                                                    \
          yb_ = Y;                                                                                 \
        }                                                                                          \
        V_[2 * k_] = 0.5 * (ya_ * tk_ + yb_ * tq_);                                                \
        V_[2 * k_ + 1] = 0.5 * (ya_ * tq_ - yb_ * tk_);                                            \
      }                                                                                            \
    }                                                                                              \
    if (n_ % 2 == 0) {                                                                             \
      const long M = n_ / 2;                                                                       \
      double tk_, tq_;                                                                             \
      sl_elastic_twiddle(e, M, &tk_, &tq_);                                                        \
      const double X = tk_ * V_[2 * M] + tq_ * V_[2 * M + 1];                                      \
      double Y;                                                                                    \
      BODY;                                                                                        \
      V_[2 * M] = 0.5 * (Y * tk_ + Y * tq_);                                                       \
      V_[2 * M + 1] = 0.5 * (Y * tq_ - Y * tk_);                                                   \
    }                                                                                              \
  } while (0)

/* The symbols of mode m (the header's; create keeps some of them, the
 * fields form u_s's from here again rather than keep it). */
typedef struct {
  double s2, sf, sd, k, iks, iks0, t, phi, a, us;
} mode_symbols;

static void symbols_at(const sl_elastic *e, long m, mode_symbols *ms)
{
  long n = e->n;
  double gam = e->gam, mu = e->mu, s0 = e->s0, nu = e->nu;
  double lam = M_PI * (double)m / e->L;
  double s = (2.0 / e->dx) * sin(M_PI * (double)m / (2.0 * (double)n));
  /* s2: the scheme's -Laplacian (sl_stencil.h); sf: the factor from
   * u_s's Delta coefficient to the cosine coefficient of D u_s at the
   * faces, the face difference of the face point values (order 2: sigma;
   * order 4: the faces carry point values, the sine coefficient of the
   * cell averages divided by sinc(theta/2), and sigma/sinc(theta/2) =
   * lambda exactly). */
  double s2 = sl_stencil_laplacian_symbol(e->order, m, n, e->dx);
  double sf = e->order == 4 ? lam : s;
  /* The linear wall shear tau = -h0 p' of a pressure mode P has the
   * amplitude S = X P (docs/model.md §13): X = sigma h0 at order 2, so
   * that the discrete tau = -h0 G p holds; lambda h0 at order 4, the
   * exact derivative of the mode (the linear part is applied per mode,
   * no face stencil enters it).  sd: the factor s2/sf from the cosine
   * coefficient c of D tau1 (cell averages of tau1') to the pressure it
   * moves, tau1's sine coefficient being c/sf. */
  double sx = e->order == 4 ? lam : s;
  double sd = e->order == 4 && m ? s2 / sf : s;
  double k = m ? e->kernel.k(lam, s0, nu) : 0.0;
  double iks = m ? e->kernel.iks(lam, s0, nu) : 0.0;
  double t = 0.0, iks0 = iks, phi = 1.0;    /* phi = 1 at m = 0 */
  if (e->shear != SL_WALL_SHEAR_OFF && m) { /* tau = -h0 G p: S = sigma h0 P */
    t = sl_green_t_nu(lam, s0, nu);
    double x = sl_green_shear_screened(e->h0 * sx, e->screen); /* screened X, §13 */
    sl_green_shear_pair(x, k, iks0, t, &k, &iks);
    phi = x / (e->h0 * sx);
  }
  double a = gam * s2 * k / mu;
  *ms = (mode_symbols){s2, sf, sd, k, iks, iks0, t, phi, a, (iks / mu) * gam * s2 / (1.0 + a)};
}

static double *fftw_array(long n) { return fftw_malloc((size_t)n * sizeof(double)); }

int sl_elastic_create(sl_elastic **E, const sl_params *p, const sl_grid *g, const sl_kernel *kernel)
{
  if (!E || !p || !g || g->n < 4 || !(p->mu > 0) || !(p->s0 > 0))
    SL_ERROR(SL_ERR_INVALID, "elastic operator needs an elastic substrate and >= 4 cells");
  if (!kernel) kernel = &sl_kernel_paper;
  long n = g->n;
  int rc;
  sl_elastic *e = calloc(1, sizeof *e);
  if (!e) SL_ERROR(SL_ERR_NOMEM, "out of memory for the elastic operator");
  e->n = n;
  e->dx = g->dx;
  e->h0 = sl_params_h0(p);
  e->mu = p->mu;
  e->shear = p->wall_shear;
  e->screen = p->shear_screening;
  e->order = p->order == 4 ? 4 : 2;
  e->L = g->xmax - g->xmin;
  e->gam = p->gamma;
  e->s0 = p->s0;
  e->nu = p->poisson;
  e->kernel = *kernel;
  /* sigf: kept where it is not lambda_m (order 2) and where the wall shear's
   * and the full curvature's solves read it */
  int keep_sigf =
      e->order != 4 || e->shear == SL_WALL_SHEAR_NONLINEAR || p->curvature == SL_CURVATURE_FULL;
  double *no_sigf = NULL;
  double **arrs[] = {&e->a,    &e->to_p, &e->fus,  &e->w0,
                     &e->w1,   &e->w2,   &e->warm, keep_sigf ? &e->sigf : &no_sigf,
                     &e->iks0, &e->tt,   &e->rr,   &e->pc,
                     &e->cc,   &e->p0,   &e->xr,   &e->xq,
                     &e->kf,   &e->ikf,  &e->phi};
  size_t narr = sizeof arrs / sizeof arrs[0];
  if (e->shear != SL_WALL_SHEAR_NONLINEAR) narr -= 11; /* the nonlinear-shear arrays */
  for (size_t k = 0; k < narr; k++) {
    if (arrs[k] == &no_sigf) continue;
    *arrs[k] = fftw_array(n + 1);
    if (!*arrs[k]) {
      sl_elastic_destroy(&e);
      SL_ERROR(SL_ERR_NOMEM, "out of memory for elastic symbols (%ld modes)", n);
    }
  }
  /* fv: n reals, or the n/2 + 1 complex values over it when in place */
  int inplace = n >= FFT_INPLACE_MIN;
  e->fv = fftw_array(2 * (n / 2 + 1));
  /* the twiddles' tables: twb^2 > N/2, so k = a twb + b has a < twb */
  long twb = 1;
  while (twb * twb <= n / 2) twb++;
  e->twb = twb;
  e->tw = malloc(6 * (size_t)twb * sizeof(double)); /* tables, then one block's */
  if (e->tw)
    for (long b = 0; b < twb; b++) {
      double ta = M_PI * (double)(b * twb) / (2.0 * (double)n);
      double tf = M_PI * (double)b / (2.0 * (double)n);
      e->tw[b] = 2.0 * cos(ta);
      e->tw[twb + b] = 2.0 * sin(ta);
      e->tw[2 * twb + b] = cos(tf);
      e->tw[3 * twb + b] = sin(tf);
    }
  e->fV = inplace ? (fftw_complex *)e->fv : fftw_malloc((size_t)(n / 2 + 1) * sizeof(fftw_complex));
  if (e->shear == SL_WALL_SHEAR_NONLINEAR) {
    size_t n2 = 2 * (size_t)n;
    e->kb = malloc(n2 * sizeof(double));
    e->kz = malloc(n2 * sizeof(double));
    e->kwarm = malloc(n2 * sizeof(double));
    e->pwarm = malloc((size_t)n * sizeof(double));
    e->kq = malloc((size_t)n * sizeof(double));
    e->ikc = calloc((size_t)n, sizeof(double));
    e->ph.len = (int)n;
    e->kh.len = (int)n2;
    for (int k = 0; k < SHEAR_HIST; k++) {
      e->ph.c[k] = malloc((size_t)n * sizeof(double));
      e->kh.c[k] = malloc(n2 * sizeof(double));
    }
  }
  e->t_now = NAN;
  if (!e->fv || !e->fV || !e->tw ||
      (e->shear == SL_WALL_SHEAR_NONLINEAR &&
       !(e->kb && e->kz && e->kwarm && e->pwarm && e->kq && e->ikc && e->ph.c[0] && e->ph.c[1] &&
         e->ph.c[2] && e->kh.c[0] && e->kh.c[1] && e->kh.c[2]))) {
    sl_elastic_destroy(&e);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the FFT buffer (%ld points)", n);
  }
  if (p->curvature == SL_CURVATURE_FULL && (rc = sl_elastic_curv_create(e, p->gamma)) != SL_OK) {
    sl_elastic_destroy(&e);
    SL_ERROR(rc, "no memory or SPGMR for the full curvature's solves (%ld modes)", n);
  }
  if (e->shear == SL_WALL_SHEAR_NONLINEAR && sl_elastic_shear_krylov_create(e) != SL_OK) {
    sl_elastic_destroy(&e);
    SL_ERROR(SL_ERR_LIB, "SUNDIALS could not make the wall shear's SPGMR (%ld modes)", n);
  }
  /* Plan before filling anything: planning may overwrite the arrays. */
  int nn = (int)n;
  e->r2c = fftw_plan_dft_r2c_1d(nn, e->fv, e->fV, FFTW_ESTIMATE);
  e->c2r = fftw_plan_dft_c2r_1d(nn, e->fV, e->fv, FFTW_ESTIMATE);
  if (!e->r2c || !e->c2r) {
    sl_elastic_destroy(&e);
    SL_ERROR(SL_ERR_LIB, "FFTW could not make a plan for %ld points", n);
  }

  double inv2n = 1.0 / (2.0 * (double)n), gam = p->gamma;
  for (long m = 0; m < n; m++) {
    mode_symbols ms;
    symbols_at(e, m, &ms);
    if (e->sigf) e->sigf[m] = ms.sf;
    e->a[m] = ms.a;
    e->to_p[m] = gam * ms.s2 * (inv2n / (1.0 + ms.a)); /* gamma s2 times to_h */
    e->fus[m] = ms.sf * ms.us;
    if (e->kmu) { /* the full curvature's compliances (elastic_curv.c) */
      e->kmu[m] = ms.k / e->mu;
      e->ikmu[m] = ms.iks / e->mu;
    }
    if (e->shear == SL_WALL_SHEAR_NONLINEAR) {
      e->phi[m] = ms.phi;
      e->iks0[m] = ms.iks0;
      e->tt[m] = ms.t;
      e->rr[m] = gam * ms.sd * ms.iks0 / (e->mu * (1.0 + ms.a));
      e->kf[m] = ms.k / e->mu;
      e->ikf[m] = ms.iks / e->mu;
      if (m) e->ikc[m] = ms.iks0 / (e->mu * ms.sf);
    }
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
  double *arrs[] = {e->a,  e->to_p, e->fus, e->w0, e->w1, e->w2, e->warm, e->iks0, e->tt,  e->rr,
                    e->pc, e->cc,   e->p0,  e->xr, e->xq, e->kf, e->ikf,  e->phi,  e->sigf};
  for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) fftw_free(arrs[k]);
  free(e->tw);
  if ((void *)e->fV != (void *)e->fv) fftw_free(e->fV);
  fftw_free(e->fv);
  sl_elastic_curv_free(e);
  if (e->ls) SUNLinSolFree(e->ls);
  if (e->vb) N_VDestroy(e->vb);
  if (e->vz) N_VDestroy(e->vz);
  if (e->sunctx) SUNContext_Free(&e->sunctx);
  free(e->kb);
  free(e->kz);
  free(e->kwarm);
  free(e->pwarm);
  free(e->kq);
  free(e->ikc);
  for (int k = 0; k < SHEAR_HIST; k++) {
    free(e->ph.c[k]);
    free(e->kh.c[k]);
  }
  free(e);
  *E = NULL;
}

/* w1 <- raw REDFT10 coefficients of x. */
void sl_elastic_forward(sl_elastic *e, const double *x) { dct2(e, x, e->w1); }

/* y <- REDFT01(w1). */
void sl_elastic_backward(sl_elastic *e, double *y) { sl_elastic_dct3(e, e->w1, y); }

/* u[0..N] <- the face values of the sine series whose face-to-cell
 * difference has the cosine coefficients in w1 (w1[0] = 0). */
void sl_elastic_faces_from_w1(sl_elastic *e, double *u)
{
  long n = e->n;
  sl_elastic_dct3(e, e->w1, e->w2);
  u[0] = 0.0;
  for (long j = 1; j < n; j++) u[j] = u[j - 1] + e->dx * e->w2[j - 1];
  u[n] = 0.0; /* exactly; the running sum reaches it up to round-off */
}

/* u[0..N] <- the running sum of the c2r of fV, as faces_from_w1 does it
 * (fV holding the DCT-III spectrum of that face series' difference). */
static void faces_from_spectrum(sl_elastic *e, double *u)
{
  long n = e->n;
  double dx = e->dx;
  fftw_execute(e->c2r);
  const double *restrict v = e->fv; /* cell 2j at v[j], cell 2j+1 at v[n-1-j] */
  double acc = 0.0;
  u[0] = 0.0;
  for (long j = 0; 2 * j + 1 < n; j++) { /* u[i+1] = u[i] + dx w_i, i = 0..n-2 */
    acc = acc + dx * v[j];
    u[2 * j + 1] = acc;
    if (2 * j + 2 < n) {
      acc = acc + dx * v[n - 1 - j];
      u[2 * j + 2] = acc;
    }
  }
  u[n] = 0.0; /* exactly; the running sum reaches it up to round-off */
}

void sl_elastic_pressure(sl_elastic *e, const double *Delta, double *p)
{
  const double *restrict to_p = e->to_p;
  load(e, Delta);
  MODE_PASS(e, m, x, y, y = x * to_p[m]);
  store(e, p);
}

/* Delta coefficient (raw) -> (h - h0) coefficient, with 1/(2N): formed
 * per mode (the same expression as in create), not kept. */
static inline double to_h(const sl_elastic *e, long m)
{
  return (1.0 / (2.0 * (double)e->n)) / (1.0 + e->a[m]);
}

/* Each field by its own fused pass (load, MODE_PASS, store: the same bits
 * as dct2, the symbol product and dct3 in turn, see the banner) from the
 * transform of Delta, rather than from one stored coefficient array: an
 * array of n fewer, three more r2c at an output time. */
void sl_elastic_fields(sl_elastic *e, const double *Delta, double *hmh0, double *delta, double *us,
                       double *p)
{
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n);
  const double *restrict a = e->a, *restrict to_p = e->to_p;
  if (hmh0) {
    load(e, Delta);
    MODE_PASS(e, m, x, y, y = x * to_h(e, m));
    store(e, hmh0);
  }
  if (delta) {
    /* delta^ = (h - h0)^ - Delta^ = -a/(1+a) Delta^: no cancellation. */
    load(e, Delta);
    MODE_PASS(e, m, x, y, y = -x * a[m] * to_h(e, m));
    store(e, delta);
  }
  if (p) {
    load(e, Delta);
    MODE_PASS(e, m, x, y, y = x * to_p[m]);
    store(e, p);
  }
  if (us) {
    double *restrict w1 = e->w1;
    load(e, Delta);
    MODE_PASS(e, m, x, y, {
      if (m) { /* u_s's symbol formed again (an output time), not kept */
        mode_symbols ms;
        symbols_at(e, m, &ms);
        w1[m - 1] = ms.us * x * inv2n;
      }
      y = 0.0; /* the spectrum is not transformed back */
    });
    w1[n - 1] = 0.0; /* no m = N mode in a DCT-II of size N */
    sl_elastic_dst3(e, w1, us);
  }
}

void sl_elastic_us_faces(sl_elastic *e, const double *Delta, double *us_f)
{
  double inv2n = 1.0 / (2.0 * (double)e->n);
  const double *restrict fus = e->fus;
  load(e, Delta); /* the face series of C Delta / 2N */
  MODE_PASS(e, m, x, y, y = m ? fus[m] * (x * inv2n) : 0.0);
  faces_from_spectrum(e, us_f);
}

/* One drag iteration's real-space part, in place on the c2r output fv: the
 * face u_s rate u (running sum of the series, u_0 = u_N = 0) and the cell
 * values r_i = (dH_{i+1} u_{i+1} - dH_i u_i)/dx, written where the r2c input
 * of cell i goes, which is where the c2r put cell i's value. */
static void drag_faces_pass(sl_elastic *e, const double *dH)
{
  long n = e->n;
  double dx = e->dx, idx = 1.0 / e->dx, u = 0.0;
  double *restrict v = e->fv; /* cell 2j at v[j], cell 2j+1 at v[n-1-j] */
  for (long j = 0; 2 * j < n; j++) {
    long i = 2 * j;
    double un = i + 1 < n ? u + dx * v[j] : 0.0; /* u_N = 0 exactly */
    v[j] = (dH[i + 1] * un - dH[i] * u) * idx;
    u = un;
    if (++i < n) {
      un = i + 1 < n ? u + dx * v[n - 1 - j] : 0.0;
      v[n - 1 - j] = (dH[i + 1] * un - dH[i] * u) * idx;
      u = un;
    }
  }
}

/* The fixed-point iteration below, per pass (see the banner):
 *   r2c -> MODE_PASS [y = fh - C(r)/(2N m0), the convergence sums, the next
 *   series fus y] -> c2r -> drag_faces_pass -> r2c ...
 * i.e. two FFTW calls and two passes over memory per iteration. */
static int mass_solve(sl_elastic *e, const double *f, const double *dH, double *ydot, double tol,
                      int maxit, int warm)
{
  double inv2n = 1.0 / (2.0 * (double)e->n);
  /* fh, yh: the coefficient scratch w1, w2 (nothing here calls what else uses them) */
  double *restrict fh = e->w1, *restrict yh = e->w2, *restrict wc = e->warm;
  const double *restrict fus = e->fus;
  double h0 = e->h0;
  load(e, f);
  if (!dH) { /* M = M0: exact in one pass */
    MODE_PASS(e, m, x, y, y = x * inv2n / m0_of(h0, fus, m));
    store(e, ydot);
    return 1;
  }
  int from_warm = warm && e->warm_ok;
  MODE_PASS(e, m, x, y, {
    fh[m] = x * inv2n / m0_of(h0, fus, m);
    yh[m] = from_warm ? fh[m] - wc[m] : fh[m];
    y = m ? fus[m] * yh[m] : 0.0; /* the face series of yh */
  });
  int it, converged = 0;
  for (it = 1; it <= maxit && !converged; it++) {
    fftw_execute(e->c2r);
    drag_faces_pass(e, dH); /* u_s rate at the faces for the current ydot, and D(dH u) */
    fftw_execute(e->r2c);
    double num = 0.0, den = 0.0;
    MODE_PASS(e, m, x, y, {
      double yn = fh[m] - x * inv2n / m0_of(h0, fus, m);
      double d = yn - yh[m];
      num += d * d;
      den += yn * yn;
      yh[m] = yn;
      y = m ? fus[m] * yn : 0.0;
    });
    converged = num <= tol * tol * den;
  }
  it--;
  if (warm) e->warm_ok = converged;
  if (!converged) return -1;
  if (warm)
    for (long m = 0; m < e->n; m++) wc[m] = fh[m] - yh[m];
  sl_elastic_dct3(e, yh, ydot); /* fV held the next iteration's series: ydot is yh's */
  return it;
}

int sl_elastic_mass_solve(sl_elastic *e, const double *f, const double *dH, double *ydot,
                          double tol, int maxit)
{
  return mass_solve(e, f, dH, ydot, tol, maxit, 0);
}

int sl_elastic_mass_solve_warm(sl_elastic *e, const double *f, const double *dH, double *ydot,
                               double tol, int maxit)
{
  return mass_solve(e, f, dH, ydot, tol, maxit, 1);
}

/* v <- C^-1 diag(m0) C v. */
void sl_elastic_apply_m0(sl_elastic *e, double *v)
{
  double inv2n = 1.0 / (2.0 * (double)e->n);
  load(e, v);
  MODE_PASS(e, m, x, y, y = x * (inv2n * elastic_m0(e, m)));
  store(e, v);
}

void sl_elastic_apply_one_plus_a(sl_elastic *e, double *v)
{
  /* 1 + a = 1/(2N to_h): use a local symbol without allocating. */
  double inv2n = 1.0 / (2.0 * (double)e->n);
  sl_elastic_forward(e, v);
  for (long m = 0; m < e->n; m++) e->w1[m] *= (1.0 + e->a[m]) * inv2n;
  sl_elastic_backward(e, v);
}

void sl_elastic_apply_m0_one_plus_a(sl_elastic *e, double *v)
{
  double inv2n = 1.0 / (2.0 * (double)e->n);
  sl_elastic_forward(e, v);
  for (long m = 0; m < e->n; m++) e->w1[m] *= elastic_m0(e, m) * (1.0 + e->a[m]) * inv2n;
  sl_elastic_backward(e, v);
}

int sl_elastic_prec_apply(sl_elastic *e, const double *r, double *z, int with_m0, const double *c,
                          int (*solve)(void *ctx, double *y), void *ctx)
{
  long n = e->n;
  double inv2n = 1.0 / (2.0 * (double)n);
  double *restrict y0 = e->w1; /* normalised coefficients of y = M0 r (solve: KLU only) */
  const double *restrict fus = e->fus, *restrict a = e->a;
  double h0 = e->h0;
  load(e, r);
  if (with_m0) {
    MODE_PASS(e, m, x, y, y = y0[m] = x * inv2n * m0_of(h0, fus, m));
    store(e, z);
  } else {
    MODE_PASS(e, m, x, y, y = y0[m] = x * inv2n * 1.0); /* fV is not used after this */
    if (z != r) memcpy(z, r, (size_t)n * sizeof(double));
  }
  int rc = solve(ctx, z);
  if (rc) return rc;
  load(e, z);
  MODE_PASS(e, m, x, y, y = (1.0 + a[m]) * (x * inv2n + c[m] * y0[m]));
  store(e, z);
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
  for (long m = 0; m < n; m++) in[m] = (with_m0 ? elastic_m0(e, m) : 1.0) * (1.0 + e->a[m]) - 1.0;
  in[n] = 0.0;
  fftw_execute(plan);
  for (long k = 0; k <= n; k++) beta[k] = out[k] / (2.0 * (double)n);
  fftw_destroy_plan(plan);
  fftw_free(in);
  fftw_free(out);
  return SL_OK;
}

/* w2, w1: scratch inside the calls only (mass_solve, faces_from_w1, the
 * transforms' coefficients, the preconditioner's apply, the wall shear's
 * and the full curvature's solves). */
double *sl_elastic_scratch(sl_elastic *e, int k) { return k ? e->w1 : e->w2; }

const double *sl_elastic_symbol_a(const sl_elastic *e) { return e->a; }

double sl_elastic_m0(const sl_elastic *e, long m) { return elastic_m0(e, m); }

/* sigma_m is sigf at order 2 (at order 4 sigf is lambda_m, kept only for
 * the wall shear's and the full curvature's solves; the caller asks for
 * sigma_m only at order 2, sl_elastic.h). */
const double *sl_elastic_symbol_sigma(const sl_elastic *e) { return e->sigf; }

void sl_elastic_cos_coefficients(sl_elastic *e, const double *x, double *X)
{
  double inv2n = 1.0 / (2.0 * (double)e->n);
  sl_elastic_forward(e, x);
  for (long m = 0; m < e->n; m++) X[m] = e->w1[m] * inv2n;
}

void sl_elastic_cos_series(sl_elastic *e, const double *X, double *x)
{
  memcpy(e->w1, X, (size_t)e->n * sizeof(double));
  sl_elastic_backward(e, x);
}

void sl_elastic_sin_series(sl_elastic *e, const double *S, double *x)
{
  long n = e->n;
  for (long m = 1; m < n; m++) e->w1[m - 1] = S[m];
  e->w1[n - 1] = 0.0; /* as in sl_elastic_fields: no m = N mode */
  sl_elastic_dst3(e, e->w1, x);
}
