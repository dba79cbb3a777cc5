/*
 * linear_modal.c - the linearised equation solved exactly on the deck's
 * finite domain [xmin, xmax] with no-flux ends, mode by mode in the cosine
 * basis, for any initial excess thickness Delta0 (docs/model.md §4–§6, §11).
 *
 * Equation.  The linearised lubrication-elastic model (paper S4; Stokes-elastic
 * and rigid likewise) is translation invariant and linear, so every Fourier
 * mode evolves alone: Delta~ decays as E = exp(-W(l) t) and the solid and the
 * surface follow at once, h~ = F Delta~, delta~ = (F - 1) Delta~,
 * p~ = gamma l^2 h~, with the rate W and the filter F = 1/(1 + a) of linear_kernels.c
 * (sl_linear_omega, sl_linear_omega2, sl_linear_filter: lubrication-elastic,
 * Stokes-elastic or rigid).  A pressure cos(l x) moves the solid surface
 * sideways by +(i ks~/mu) sin(l x) (docs/model.md §4; i ks2~ for Stokes).
 *
 * response = viscous (docs/model.md §14): E_m F_m, E_m (F_m - 1) and the
 * u_s factor are the per-mode solution (H, D, U) of linear_viscous.c from the
 * deck's [initial] layer; a mode is kept while W t < 60 or the layer's part
 * |b| exp(-rate t) is above LAYER_CUT; sl_linear_modal_modes gives the
 * coefficients of Delta = H - D (a solution made from them starts the layer
 * as the deck's [initial] layer says, not where it was).
 *
 * Finite domain.  With xi = x - xmin, L = xmax - xmin and l_m = pi m / L, the
 * functions cos(l_m xi) satisfy every no-flux condition of the solver
 * (dh/dx = d3h/dx3 = 0 and no liquid flux at both ends) and are the modes of
 * the elastic layer's even extension (the solver's elastic operator, docs/model.md
 * §9); for Stokes they are the flows with symmetry planes at the ends.  So
 *
 *   Delta0(x) = a_0 + sum_{m>=1} a_m cos(l_m xi)
 *   h(x,t)    = h0 + sum_m a_m E_m F_m cos(l_m xi),     E_m = exp(-W(l_m) t)
 *   delta     =      sum_m a_m E_m (F_m - 1) cos(l_m xi)
 *   p         =      sum_m gamma l_m^2 a_m E_m F_m cos(l_m xi)
 *   u_s       =      sum_m (i ks~_m/mu) gamma l_m^2 a_m E_m F_m sin(l_m xi)
 *
 * is the exact solution of the continuous linearised problem (no domain-end
 * error: this is what the infinite-line step solution of linear.c lacks on a
 * short domain).  W(0) = 0 and F(0) = 1: the mean a_0 (the liquid's volume
 * over L) is conserved exactly and delta, p and u_s have no mean.
 * h0 = h1 + h2/2 (sl_params_h0) is the linearisation's base thickness.
 *
 * Coefficients.  Delta0 is piecewise linear through samples (x_k, d_k); two
 * samples at the same x make a jump (a sharp step).  On a segment with
 * centre c, half-width w, centre value d and slope s (in xi), exactly
 *   int_{c-w}^{c+w} (d + s (xi - c)) cos(l xi) dxi
 *       = 2w [ d cos(l c) S(l w) - s w sin(l c) G(l w) ],
 *   S(z) = sin(z)/z,   G(z) = (sin z - z cos z)/z^2   (series for z < 1/2),
 * a form without cancellation for any segment width; a_m = (2/L) sum over
 * segments (1/L for m = 0), segments clipped to [xmin, xmax].  cos(l_m c),
 * sin(l_m c), cos(l_m w), sin(l_m w) advance from mode to mode by rotation
 * (restarted from the library every RESTART modes: phase error < 1e-13).
 * Coefficients are computed as far as a call needs and kept.
 *
 * Truncation.  For t > 0 the sum stops at the first mode with W t >= 60: every
 * dropped term is below e^-60 |a_m| (p: gamma l^2 e^-60 |a_m|), i.e. far
 * below round-off for h and delta.  Stokes has W ~ gamma l/(2 eta): on
 * +-20 um about 1.3e5 modes at t = 1 s (no closed-form tail here, unlike
 * linear.c).  More than MAX_MODES modes is an error (t too small).
 *
 * t = 0.  Delta is returned as Delta0 itself (exact; the mean of the two
 * sides at a jump, as the cosine series).  The surface and the solid need the
 * filter, whose series converges slowly for a jump or a kink, so they are the
 * sums over T0_MODES modes, arranged to converge fastest: lubrication-elastic,
 * F_m a_m ~ 1/m^2 and h is summed, delta = h - h0 - Delta0; Stokes, F - 1 ~
 * exp(-l h0) and delta is summed, h = h0 + Delta0 + delta; rigid, h = h0 +
 * Delta0, delta = u_s = 0.  u_s converges fast (i ks~ ~ exp(-l s0)).  The
 * series of p does not converge at all for a jump (its terms tend to a
 * constant on an elastic substrate), so p at t = 0 is summed with the factor
 * exp(-36 (m/T0_MODES)^2) (Gaussian summation: the pressure of Delta0 smoothed
 * over ~L/T0_MODES, which converges to the true pressure away from jumps and
 * kinks, where it is singular: 1/x at an elastic jump, a Dirac at a rigid
 * kink); rigid: p = 0.  Measured against the infinite-line step's exact t = 0
 * (tests/test_linear_modal.c): h within 3.7e-7 h2 at 10 nm from the jump on
 * +-20 um (2.6e-8 h2 at 0.1 um), ten times more on +-200 um (the error goes
 * like L / T0_MODES); p within 8e-5 (+-20 um) and 9e-3 (+-200 um) relative
 * at 0.1 um from the jump.
 * A solution created from coefficients (sl_linear_modal_create_modes) has only
 * those modes and is exact at t = 0 as well.
 *
 * Sums.  For four points at a time, cos(m theta) and sin(m theta), theta = pi xi / L,
 * advance by rotation (restarted every RESTART modes): a few flops per mode and
 * point; cost n x (number of modes).
 * Units: SI throughout (m, s, Pa).
 */
#include "sl_linear.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sl_error.h"
#include "sl_green.h"
#include "sl_mem.h"

#define SL_PI 3.14159265358979323846
#define CUT_WT 60.0          /* truncate where W t exceeds this */
#define RESTART 64           /* modes between two exact restarts of a rotation */
#define MAX_MODES (1L << 20) /* 40 MB of mode arrays */
#define T0_MODES (1L << 17)  /* modes summed at t = 0 (see banner) */
#define T0_SIGMA (36.0 / ((double)T0_MODES * T0_MODES)) /* e^-36 at T0_MODES */

struct sl_linear_modal {
  sl_params p;
  double h0, xmin, len;
  int rigid, stokes;
  int viscous;     /* [substrate] response = viscous (Stokes, elastic): docs/model.md §14 */
  long ns;         /* samples of Delta0 (0: made from coefficients) */
  double *xs, *ds; /* the samples */
  long na, acap;   /* coefficients a_m known for m < na */
  double *a;
  int fixed; /* made from coefficients: a_m = 0 for m >= na */
  long gcap; /* per-call mode arrays */
  double *gh, *gd, *gp, *gu;
};

/* ---------------------------------------------------------------- kernels */

static double rate(const sl_linear_modal *M, double l)
{
  return M->stokes ? sl_linear_omega2(&M->p, l) : sl_linear_omega(&M->p, l);
}

/* The model's u_s kernel at l >= 0 (sl_linear_iks); 0 on a rigid substrate. */
static double iks(const sl_linear_modal *M, double l)
{
  if (M->rigid) return 0.0;
  return sl_linear_iks(&M->p, l);
}

/* The viscous layer's mode (H, D, U) at l and t per unit Delta0~
 * (docs/model.md §14); *alive: 1 while the layer's part, |b| exp(-rate t)
 * with the slowest rate, is above LAYER_CUT. */
#define LAYER_CUT 1e-13
static void viscous_mode(const sl_linear_modal *M, double l, double t, double y[3], int *alive)
{
  sl_linear_viscous_sys s;
  double r[3], y0[3];
  sl_linear_viscous_system(&M->p, l, 1.0, &s);
  sl_linear_viscous_rates(&s, r);
  if (alive) *alive = (fabs(s.b[0]) + fabs(s.b[1])) * exp(-r[0] * t) > LAYER_CUT;
  if (!y) return;
  sl_linear_viscous_start(&s, M->p.layer, y0);
  sl_linear_viscous_evolve(&s, r, t, y0, y);
}

/* Is mode l still needed at t: W t < CUT_WT, or (viscous) the layer's part
 * alive (its rates tend to a constant of order mu/eta, so it outlives W t = 60
 * where the layer's response b is not yet negligible: lambda h0 < ~40). */
static int needed(const sl_linear_modal *M, double l, double t)
{
  if (rate(M, l) * t < CUT_WT) return 1;
  int alive = 0;
  if (M->viscous) viscous_mode(M, l, t, NULL, &alive);
  return alive;
}

/* The number of modes needed at t (W increases with l, the layer's b
 * decreases), or MAX_MODES + 1 when that is more than MAX_MODES. */
static long modes_for(const sl_linear_modal *M, double t)
{
  const double dl = SL_PI / M->len;
  long hi = 1;
  while (needed(M, dl * (double)hi, t)) {
    if (hi > MAX_MODES) return MAX_MODES + 1;
    hi *= 2;
  }
  long lo = hi / 2; /* needed at l_lo (lo = 0: always), not at l_hi */
  while (hi - lo > 1) {
    long mid = lo + (hi - lo) / 2;
    if (needed(M, dl * (double)mid, t))
      lo = mid;
    else
      hi = mid;
  }
  return hi;
}

/* ------------------------------------------------------------ coefficients */

/* G(z) = (sin z - z cos z)/z^2 without cancellation: its series below 1/2
 * (next term z^11/...: < 1e-17 relative there). */
static double g_small(double z)
{
  double z2 = z * z;
  return z * (1.0 / 3.0 -
              z2 * (1.0 / 30.0 - z2 * (1.0 / 840.0 - z2 * (1.0 / 45360.0 - z2 / 3991680.0))));
}

/* Add the contribution of the segment [u, v] (xi, u < v) with end values
 * du, dv to a_m for m0 <= m < m1 (unscaled: the integral over the segment). */
static void add_segment(const sl_linear_modal *M, double u, double v, double du, double dv, long m0,
                        long m1, double *a)
{
  const double c = 0.5 * (u + v), w = 0.5 * (v - u), d = 0.5 * (du + dv);
  const double s = (dv - du) / (v - u), dl = SL_PI / M->len;
  const double rc_c = cos(dl * c), rs_c = sin(dl * c), rc_w = cos(dl * w), rs_w = sin(dl * w);
  double cc = 0.0, sc = 0.0, cw = 0.0, sw = 0.0;
  for (long m = m0; m < m1; m++) {
    double l = dl * (double)m;
    if (m == m0 || (m - m0) % RESTART == 0) {
      cc = cos(l * c);
      sc = sin(l * c);
      cw = cos(l * w);
      sw = sin(l * w);
    }
    double z = l * w, S, G;
    if (z == 0.0) {
      S = 1.0;
      G = 0.0;
    } else {
      S = sw / z;
      G = z < 0.5 ? g_small(z) : (sw - z * cw) / (z * z);
    }
    a[m] += 2.0 * w * (d * cc * S - s * w * sc * G);
    double t1 = cc * rc_c - sc * rs_c;
    sc = sc * rc_c + cc * rs_c;
    cc = t1;
    t1 = cw * rc_w - sw * rs_w;
    sw = sw * rc_w + cw * rs_w;
    cw = t1;
  }
}

/* Make a_m known for m < need (need <= MAX_MODES). */
static int coefficients(sl_linear_modal *M, long need)
{
  if (need <= M->na || M->fixed) return SL_OK; /* fixed: a_m = 0 beyond na */
  if (need > M->acap) {
    long cap = M->acap ? M->acap : 1024;
    while (cap < need) cap *= 2;
    double *q = realloc(M->a, (size_t)cap * sizeof *q);
    if (!q) SL_ERROR(SL_ERR_NOMEM, "out of memory for %ld cosine coefficients", cap);
    M->a = q;
    M->acap = cap;
  }
  const long m0 = M->na;
  for (long m = m0; m < need; m++) M->a[m] = 0.0;
  const double xmax = M->xmin + M->len;
  for (long k = 0; k + 1 < M->ns; k++) {
    double x0 = M->xs[k], x1 = M->xs[k + 1];
    double u = fmax(x0, M->xmin), v = fmin(x1, xmax);
    if (!(v > u)) continue; /* a jump, or outside the domain */
    double sl = (M->ds[k + 1] - M->ds[k]) / (x1 - x0);
    double du = M->ds[k] + sl * (u - x0), dv = M->ds[k] + sl * (v - x0);
    add_segment(M, u - M->xmin, v - M->xmin, du, dv, m0, need, M->a);
  }
  for (long m = m0; m < need; m++) M->a[m] *= (m == 0 ? 1.0 : 2.0) / M->len;
  M->na = need;
  return SL_OK;
}

/* Delta0 at x (xs[0] <= x <= xs[ns-1] after clamping); at a jump, the mean of
 * its two sides. */
static double delta0_at(const sl_linear_modal *M, double x)
{
  const double *xs = M->xs, *ds = M->ds;
  long n = M->ns;
  if (x <= xs[0]) x = xs[0];
  if (x >= xs[n - 1]) x = xs[n - 1];
  long lo = 0, hi = n; /* first index with xs >= x */
  while (lo < hi) {
    long mid = lo + (hi - lo) / 2;
    if (xs[mid] < x)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (xs[lo] == x) return lo + 1 < n && xs[lo + 1] == x ? 0.5 * (ds[lo] + ds[lo + 1]) : ds[lo];
  double f = (x - xs[lo - 1]) / (xs[lo] - xs[lo - 1]);
  return ds[lo - 1] + f * (ds[lo] - ds[lo - 1]);
}

/* ------------------------------------------------------------- lifecycle */

/* The common part of both constructors: the parameters are checked by
 * sl_linear_create (one owner of what the linear solutions need). */
static int make(sl_linear_modal **M, const sl_params *p)
{
  if (!M || !p) SL_ERROR(SL_ERR_INVALID, "sl_linear_modal_create: NULL argument");
  *M = NULL;
  sl_linear *L = NULL;
  SL_TRY(sl_linear_create(&L, p));
  sl_linear_destroy(&L);
  if (!(isfinite(p->xmin) && isfinite(p->xmax) && p->xmax > p->xmin))
    SL_ERROR(SL_ERR_INVALID,
             "modal linear solution needs a finite domain xmin < xmax (got %g m, %g m)", p->xmin,
             p->xmax);
  sl_linear_modal *m = calloc(1, sizeof *m);
  if (!m) SL_ERROR(SL_ERR_NOMEM, "out of memory for the modal linear solution");
  m->p = *p;
  m->h0 = sl_params_h0(p);
  m->xmin = p->xmin;
  m->len = p->xmax - p->xmin;
  m->rigid = p->substrate == SL_SUBSTRATE_RIGID;
  m->stokes = p->liquid == SL_LIQUID_STOKES;
  m->viscous = m->stokes && !m->rigid && p->response == SL_RESPONSE_VISCOUS;
  *M = m;
  return SL_OK;
}

int sl_linear_modal_create(sl_linear_modal **M, const sl_params *p, long n, const double *x,
                           const double *delta0)
{
  SL_TRY(make(M, p));
  sl_linear_modal *m = *M;
  int rc = SL_OK;
  if (n < 2 || !x || !delta0) {
    SL_FAIL(rc, fail, SL_ERR_INVALID, "initial profile: at least 2 samples needed (got %ld)", n);
  }
  for (long k = 0; k < n; k++) {
    if (!isfinite(x[k]) || !isfinite(delta0[k])) {
      SL_FAIL(rc, fail, SL_ERR_INVALID,
              "initial profile: sample %ld is not finite (x = %g m, Delta = %g m)", k, x[k],
              delta0[k]);
    }
    if (k > 0 && x[k] < x[k - 1]) {
      SL_FAIL(rc, fail, SL_ERR_INVALID,
              "initial profile: x decreases at sample %ld (%g m after %g m)", k, x[k], x[k - 1]);
    }
    if (k > 1 && x[k] == x[k - 2]) {
      SL_FAIL(rc, fail, SL_ERR_INVALID,
              "initial profile: three samples at x = %g m (a jump takes two)", x[k]);
    }
  }
  if (x[0] > p->xmin || x[n - 1] < p->xmax) {
    SL_FAIL(rc, fail, SL_ERR_INVALID,
            "initial profile: samples span [%g, %g] m, not the domain [%g, %g] m", x[0], x[n - 1],
            p->xmin, p->xmax);
  }
  m->xs = malloc((size_t)n * sizeof *m->xs);
  m->ds = malloc((size_t)n * sizeof *m->ds);
  if (!m->xs || !m->ds) {
    SL_FAIL(rc, fail, SL_ERR_NOMEM, "out of memory for %ld profile samples", n);
  }
  memcpy(m->xs, x, (size_t)n * sizeof *x);
  memcpy(m->ds, delta0, (size_t)n * sizeof *delta0);
  m->ns = n;
  return SL_OK;
fail:
  sl_linear_modal_destroy(M);
  return rc;
}

int sl_linear_modal_create_modes(sl_linear_modal **M, const sl_params *p, long n, const double *a)
{
  SL_TRY(make(M, p));
  sl_linear_modal *m = *M;
  int rc = SL_OK;
  if (n < 1 || n > MAX_MODES || !a) {
    SL_FAIL(rc, fail, SL_ERR_INVALID, "cosine coefficients: between 1 and %ld needed (got %ld)",
            MAX_MODES, n);
  }
  for (long k = 0; k < n; k++)
    if (!isfinite(a[k])) {
      SL_FAIL(rc, fail, SL_ERR_INVALID, "cosine coefficient %ld is not finite", k);
    }
  m->a = malloc((size_t)n * sizeof *m->a);
  if (!m->a) {
    SL_FAIL(rc, fail, SL_ERR_NOMEM, "out of memory for %ld cosine coefficients", n);
  }
  memcpy(m->a, a, (size_t)n * sizeof *a);
  m->na = m->acap = n;
  m->fixed = 1;
  return SL_OK;
fail:
  sl_linear_modal_destroy(M);
  return rc;
}

void sl_linear_modal_destroy(sl_linear_modal **M)
{
  if (!M || !*M) return;
  sl_linear_modal *m = *M;
  SL_FREE_ALL(m->xs, m->ds, m->a, m->gh, m->gd, m->gp, m->gu, m);
  *M = NULL;
}

/* ---------------------------------------------------------------- eval */

/* The number of modes a call at t sums (see banner), or an error. */
static int modes_needed(const sl_linear_modal *M, double t, long *nm)
{
  long k = t > 0.0 ? modes_for(M, t) : (M->fixed ? M->na : T0_MODES);
  if (M->fixed && k > M->na) k = M->na;
  if (k > MAX_MODES)
    SL_ERROR(SL_ERR_INVALID,
             "modal linear solution: more than %ld modes needed at t = %g s (t too small "
             "for a %g m domain)",
             MAX_MODES, t, M->len);
  *nm = k;
  return SL_OK;
}

int sl_linear_modal_modes(sl_linear_modal *M, double t, long n, double *a)
{
  if (!M || (n > 0 && !a) || n < 0 || n > MAX_MODES)
    SL_ERROR(SL_ERR_INVALID, "sl_linear_modal_modes: bad arguments (n = %ld)", n);
  if (!(t >= 0.0) || !isfinite(t))
    SL_ERROR(SL_ERR_INVALID, "sl_linear_modal_modes: time must be finite and >= 0 (got %g s)", t);
  SL_TRY(coefficients(M, n));
  const double dl = SL_PI / M->len;
  for (long m = 0; m < n; m++) {
    double am = m < M->na ? M->a[m] : 0.0;
    if (M->viscous && m > 0 && t > 0.0) { /* Delta = H - D */
      double y[3];
      viscous_mode(M, dl * (double)m, t, y, NULL);
      a[m] = am * (y[0] - y[1]);
      continue;
    }
    a[m] = m == 0 || t == 0.0 ? am : am * exp(-rate(M, dl * (double)m) * t);
  }
  return SL_OK;
}

static int grow(sl_linear_modal *M, long need)
{
  if (need <= M->gcap) return SL_OK;
  long cap = M->gcap ? M->gcap : 1024;
  while (cap < need) cap *= 2;
  double **arr[4] = {&M->gh, &M->gd, &M->gp, &M->gu};
  for (int i = 0; i < 4; i++) {
    double *q = realloc(*arr[i], (size_t)cap * sizeof *q);
    if (!q) SL_ERROR(SL_ERR_NOMEM, "out of memory for %ld modes", cap);
    *arr[i] = q;
  }
  M->gcap = cap;
  return SL_OK;
}

/* The four sums (h, delta, p: cosines; u_s: sines) over the modes m < nm at
 * four angles th at once: four independent rotation chains hide the latency
 * of the recurrence, restarted from the library every RESTART modes. */
static void mode_sums(const sl_linear_modal *M, long nm, const double th[4], double sums[4][4])
{
  const double *gh = M->gh, *gd = M->gd, *gp = M->gp, *gu = M->gu;
  double rc[4], rs[4], c[4], s[4], a[4][4] = {{0.0}};
  for (int r = 0; r < 4; r++) {
    rc[r] = cos(th[r]);
    rs[r] = sin(th[r]);
  }
  for (long m0 = 0; m0 < nm; m0 += RESTART) {
    long m1 = m0 + RESTART < nm ? m0 + RESTART : nm;
    for (int r = 0; r < 4; r++) {
      c[r] = cos(th[r] * (double)m0);
      s[r] = sin(th[r] * (double)m0);
    }
    for (long m = m0; m < m1; m++) {
      for (int r = 0; r < 4; r++) {
        a[r][0] += gh[m] * c[r];
        a[r][1] += gd[m] * c[r];
        a[r][2] += gp[m] * c[r];
        a[r][3] += gu[m] * s[r];
        double c1 = c[r] * rc[r] - s[r] * rs[r];
        s[r] = s[r] * rc[r] + c[r] * rs[r];
        c[r] = c1;
      }
    }
  }
  memcpy(sums, a, sizeof a);
}

int sl_linear_modal_eval(sl_linear_modal *M, double t, long n, const double *x, double *h,
                         double *delta, double *us, double *p_Pa)
{
  if (!M) SL_ERROR(SL_ERR_INVALID, "sl_linear_modal_eval: NULL solution");
  if (!(t >= 0.0) || !isfinite(t))
    SL_ERROR(SL_ERR_INVALID, "sl_linear_modal_eval: time must be finite and >= 0 (got %g s)", t);
  if (n < 0 || (n > 0 && !x)) SL_ERROR(SL_ERR_INVALID, "sl_linear_modal_eval: bad points");
  const double tol = 1e-12 * M->len, xmax = M->xmin + M->len;
  for (long i = 0; i < n; i++)
    if (!(x[i] >= M->xmin - tol && x[i] <= xmax + tol))
      SL_ERROR(SL_ERR_INVALID,
               "sl_linear_modal_eval: x[%ld] = %g m is outside the domain [%g, %g] m", i, x[i],
               M->xmin, xmax);
  long nm;
  SL_TRY(modes_needed(M, t, &nm));
  SL_TRY(coefficients(M, nm));
  SL_TRY(grow(M, nm));
  const sl_params *p = &M->p;
  const double dl = SL_PI / M->len;
  for (long m = 0; m < nm; m++) {
    double l = dl * (double)m, am = M->a[m];
    if (m == 0) {
      M->gh[0] = am;
      M->gd[0] = M->gp[0] = M->gu[0] = 0.0;
      continue;
    }
    if (M->viscous) {
      double y[3];
      viscous_mode(M, l, t, y, NULL);
      double pv = p->gamma * l * l * am * y[0];
      if (t == 0.0 && !M->fixed) pv *= exp(-(double)m * m * T0_SIGMA); /* see banner */
      M->gh[m] = am * y[0];
      M->gd[m] = am * y[1];
      M->gp[m] = pv;
      M->gu[m] = am * y[2];
      continue;
    }
    double f = sl_linear_filter(p, l);
    double e = t > 0.0 ? exp(-rate(M, l) * t) : 1.0;
    double ah = am * e * f, pp = p->gamma * l * l * ah;
    if (t == 0.0 && !M->fixed) pp *= exp(-(double)m * m * T0_SIGMA); /* see banner */
    M->gh[m] = ah;
    M->gd[m] = M->rigid ? 0.0 : am * e * (f - 1.0);
    M->gp[m] = pp;
    M->gu[m] = M->rigid ? 0.0 : iks(M, l) / p->mu * p->gamma * l * l * ah;
  }
  const int t0 = t == 0.0 && !M->fixed; /* Delta0 exact, see banner */
  for (long b = 0; b < n; b += 4) {
    double th[4], sums[4][4];
    for (int r = 0; r < 4; r++) th[r] = SL_PI * (x[b + r < n ? b + r : b] - M->xmin) / M->len;
    mode_sums(M, nm, th, sums);
    for (int r = 0; r < 4 && b + r < n; r++) {
      long i = b + r;
      double sh = sums[r][0], sd = sums[r][1], sp = sums[r][2], su = sums[r][3];
      double hh = M->h0 + sh, dd = sd;
      if (t0) {
        double d0 = delta0_at(M, x[i]);
        if (M->rigid) {
          hh = M->h0 + d0;
          dd = sp = su = 0.0;
        } else if (M->viscous && p->layer == SL_LAYER_UNDEFORMED) {
          hh = M->h0 + d0;
          dd = su = 0.0;
        } else if (M->stokes) {
          hh = M->h0 + d0 + dd;
        } else {
          dd = hh - M->h0 - d0;
        }
      }
      if (h) h[i] = hh;
      if (delta) delta[i] = dd;
      if (p_Pa) p_Pa[i] = sp;
      if (us) us[i] = su;
    }
  }
  return SL_OK;
}
