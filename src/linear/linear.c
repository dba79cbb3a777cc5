/*
 * linear.c - the paper's linear Fourier solution for the levelling of a step
 * (docs/model.md §5, §6, §11; paper, supplementary "Stokes-elastic model").
 *
 * Initial condition Delta(x,0) = (h2/2) sign(x), h0 = h1 + h2/2.  Per mode
 * Delta~ decays as exp(-W t) and the surface is filtered by F = 1/(1 + a):
 *
 *   h - h0 = (h2/pi)     int_0^inf sin(l x)/l  E F        dl,  E = exp(-W t)
 *   delta  = (h2/pi)     int_0^inf sin(l x)/l  E (F - 1)  dl,  Delta = h - h0 - delta
 *   p      = (gamma h2/pi) int_0^inf l sin(l x) E F       dl   (p = -gamma h'')
 *   u_s    = -(gamma h2/(pi mu)) int_0^inf l (i ks~) cos(l x) E F dl
 *
 * (u_s: a pressure sin(l x) = cos(l(x - pi/(2l))) displaces the surface by
 * -(i ks~/mu) cos(l x), docs/model.md §4; the integrand is O(l^2) at l = 0.)
 *
 * Lubrication-elastic (paper):  W = (gamma l^4 h0^3/(3 eta)) /
 *     (1 + (gamma l^2/mu)(k~ + l h0 i ks~)),  a = gamma l^2 k~/mu;
 * with [model] wall_shear (linear or nonlinear, whose linearisation it is)
 * the pair k~, i ks~ is k_eff, i k_s,eff everywhere (docs/model.md §11).
 * Stokes already contains the wall shear: wall_shear is ignored there.
 * Stokes-elastic: with X = l h0, ch = cosh X, sh = sinh X, Bh = ch^2 + X^2,
 * r1 = X ch/Bh, r2 = (ch + X sh)/Bh (both O(X e^-X) for X >> 1) the paper's
 * kernels are, in terms of the lubrication ones (green.c, T~ of docs/model.md §11),
 *     k2~    = r1 (i ks~) + r2 k~,      i ks2~ = r1 T~ + r2 (i ks~),
 *     W2     = (gamma l/(2 eta)) (A/B) / (1 + (gamma l^2/mu) C/B),
 *     A/B    = (ch sh - X)/Bh,          C/B = r2 k2~ + r1 (i ks2~),
 * and a = gamma l^2 k2~/mu.  Every hyperbolic ratio is scaled by exp(-X) or
 * exp(-2X) for X >= 1 (green.c does the same in q = l s0), so nothing
 * overflows; ch sh - X uses its series for X < 1/2.  W2 -> gamma l/(2 eta).
 * Rigid: mu -> infinity, F = 1, delta = u_s = 0.
 * [substrate] response = viscous (Stokes, elastic; docs/model.md §14): E F,
 * E (F - 1) and the u_s factor are the per-mode solution (H, D, U) of
 * linear_viscous.c from the deck's [initial] layer, evaluated at every node.
 *
 * Quadrature.  For each time the lambda axis [0, L_end] is cut into panels,
 * each integrated by 16-point Gauss-Legendre.  A panel spans at most two
 * periods of sin(l |x|max), at most 15 units of W t, and otherwise grows
 * geometrically from half the smallest envelope scale (1/s0, 1/l_e, 2 mu/gamma,
 * 1/h0, the l where W t = 1).  L_end is where W t = 60 (the tail is below
 * e^-60), except where a closed form carries the tail:
 *  - Stokes, when W t is not yet large at the l where the liquid is deep
 *    (with response = viscous also while the layer's modes are alive at
 *    the l where W t = 60: their rates stay ~ mu/eta; else the end is the
 *    first l from there where H, D and U are all below e^-60)
 *    (X ~ 25-40, filter and W2 within 1e-15 of their deep limits): subtract
 *    S = exp(-c l), c = gamma t/(2 eta), whose integrals are exact:
 *    int sin(l x) S/l = atan(x/c), int l sin(l x) S = 2 c x/(c^2 + x^2)^2.
 *    At t = 0 (c = 0) this makes Delta the exact step.
 *  - lubrication-elastic at t = 0: beyond l s0 = 25, k~ = (1 - nu)/l to 1e-19
 *    (with the wall shear too: l h0 i ks~ < 1e-18 k~ there when nu = 1/2;
 *    for nu < 1/2 the range starts at l h0 = 200 too, where the screened
 *    shear's x i ks~ < 1e-7 k~) so
 *    F = 1/(1 + beta l), beta = gamma (1 - nu)/mu, and the tails are sine and
 *    cosine integrals (b = 1/beta, U = L + b, x > 0, odd in x):
 *    int_L^inf sin(l x)/(l(1 + beta l)) = pi/2 - Si(L x)
 *                 - cos(b x)(pi/2 - Si(U x)) - sin(b x) Ci(U x),
 *    int_L^inf l sin(l x)/(1 + beta l)  = (1/beta)[cos(L x)/x
 *                 - b (cos(b x)(pi/2 - Si(U x)) + sin(b x) Ci(U x))].
 *    Delta(x, 0) is the step; delta = h - h0 - Delta.  For nu < 1/2,
 *    l i ks~ -> -(1 - 2 nu)/2 there, and u_s gains
 *    int_L^inf cos(l x)/(1 + beta l) = (1/beta)[sin(b x)(pi/2 - Si(U x))
 *                 - cos(b x) Ci(U x)] times it (log-singular at x = 0).
 * [model] drag = off drops the drag term l h0 i ks~ from W, as in `run`.
 * The kernels are evaluated once per node per time and reused for all x; on
 * evenly spaced points sin(l x) and cos(l x) are advanced by a rotation
 * through l dx (restarted every BLK points), so the cost is a few flops per
 * node and point.  The number of nodes grows like max|x| L_end, i.e. like
 * max|x| t^(-1/3) (elastic), t^(-1/4) (rigid) for small t.
 * Units: SI throughout (m, s, Pa).
 */
#include "sl_linear.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "linear_internal.h"
#include "sl_error.h"
#include "sl_green.h"
#include "sl_mem.h"

#define SL_PI 3.14159265358979323846
#define NGL 16             /* Gauss-Legendre nodes per panel */
#define CUT_WT 60.0        /* truncate where W t exceeds this */
#define PANEL_DWT 15.0     /* at most this much W t (and c l) across a panel */
#define MAX_NODES 4000000L /* 160 MB of node arrays; t >~ 1e-9 s on a 40 um grid */
#define BLK 64             /* points per block of the x loop */

struct sl_linear {
  sl_params p;
  double h0;
  int rigid, stokes;
  int viscous;               /* [substrate] response = viscous (Stokes, elastic): per-mode system */
  double glx[NGL], glw[NGL]; /* nodes and weights on [-1, 1] */
  /* per-time node arrays (grown, never shrunk) */
  long cap, m;
  double *lam, *gh, *gd, *gp, *gu;
};

/* ------------------------------------------------- kernels at the nodes */

/* The model's rate, filter and u_s kernel at one wavenumber l > 0. */
static void node_kernels(const sl_linear *L, double l, double *w, double *f, double *iks)
{
  const sl_params *p = &L->p;
  if (L->stokes) {
    *w = sl_linear_omega2(p, l);
    if (L->rigid) {
      *f = 1.0;
      *iks = 0.0;
    } else {
      stokes_k s = sl_linear_stokes_kernels(p, L->h0, l);
      *f = 1.0 / (1.0 + p->gamma * l * l * s.k2 / p->mu);
      *iks = s.iks2;
    }
  } else {
    *w = sl_linear_omega(p, l);
    if (L->rigid) {
      *f = 1.0;
      *iks = 0.0;
    } else {
      double k;
      sl_linear_lub_pair(p, l, &k, iks);
      *f = 1.0 / (1.0 + p->gamma * l * l * k / p->mu);
    }
  }
}

static double rate(const sl_linear *L, double l)
{
  return L->stokes ? sl_linear_omega2(&L->p, l) : sl_linear_omega(&L->p, l);
}

/* The l > 0 where rate(l) t = target (rate increases with l). */
static double solve_rate(const sl_linear *L, double t, double target)
{
  double hi = 1.0 / L->h0, lo;
  while (rate(L, hi) * t < target && hi < 1e300) hi *= 2.0;
  lo = hi;
  while (rate(L, lo) * t >= target && lo > 1e-300) lo *= 0.5;
  for (int i = 0; i < 60; i++) {
    double mid = sqrt(lo * hi);
    if (rate(L, mid) * t < target)
      lo = mid;
    else
      hi = mid;
  }
  return hi;
}

/* The l from which the Stokes filter and W2 equal their deep-liquid limits
 * to ~1e-15 (and l i ks2~ is negligible): there exp(-c l) replaces E F. */
static double stokes_deep(const sl_linear *L)
{
  const sl_params *p = &L->p;
  double l = 25.0 / L->h0;
  if (L->rigid) return l;
  double sc = 1.0 + p->gamma / (p->mu * L->h0);
  for (int i = 0; i < 400; i++, l *= 1.05) {
    stokes_k s = sl_linear_stokes_kernels(p, L->h0, l);
    double a = p->gamma * l * l * s.k2 / p->mu;
    double u = sc * l * fabs(s.iks2);
    double d = 1.0 - s.aob;
    if (a < 1e-16 && u < 1e-16 && d < 1e-17) break;
  }
  return l;
}

/* The viscous layer's mode (H, D, U) at l and t per unit Delta0~
 * (docs/model.md §14). */
static void viscous_mode(const sl_linear *L, double l, double t, double y[3])
{
  sl_linear_viscous_sys s;
  double r[3], y0[3];
  sl_linear_viscous_system(&L->p, l, 1.0, &s);
  sl_linear_viscous_rates(&s, r);
  sl_linear_viscous_start(&s, L->p.layer, y0);
  sl_linear_viscous_evolve(&s, r, t, y0, y);
}

/* The first l from l0 on (by factors of 1.1) where the viscous mode has
 * decayed below e^-CUT_WT in H, D and U (each per unit Delta0~, as the
 * integrands weigh them), or INFINITY when that is beyond ld.  (From lcut
 * on, H has decayed; the layer's part ~ b exp(-rate t) decreases with l
 * there: b falls like X^2 e^-X and the rates stay ~ mu/eta or grow.) */
static double viscous_end(const sl_linear *L, double t, double l0, double ld)
{
  const double dead = exp(-CUT_WT);
  for (double l = l0; l <= ld; l *= 1.1) {
    double y[3];
    viscous_mode(L, l, t, y);
    if (fabs(y[0]) < dead && fabs(y[1]) < dead && fabs(y[2]) < dead) return l;
  }
  return INFINITY;
}

/* The panel [a, a + w] shortened until none of the viscous system's three
 * rates times t, clamped at CUT_WT + PANEL_DWT (beyond, the mode has
 * decayed), changes by more than PANEL_DWT across it; va: the clamped rates
 * times t at a (updated to those at the panel's end; at l = 0 the layer's
 * two are infinite: the clamp). */
static double viscous_panel(const sl_linear *L, double t, double a, double w, double va[3])
{
  for (;;) {
    sl_linear_viscous_sys s;
    double r[3];
    sl_linear_viscous_system(&L->p, a + w, 1.0, &s);
    sl_linear_viscous_rates(&s, r);
    int ok = 1;
    for (int k = 0; k < 3; k++)
      if (fabs(fmin(r[k] * t, CUT_WT + PANEL_DWT) - va[k]) > PANEL_DWT) ok = 0;
    if (ok || w < 1e-9 * (a + w)) {
      for (int k = 0; k < 3; k++) va[k] = fmin(r[k] * t, CUT_WT + PANEL_DWT);
      return w;
    }
    w *= 0.5;
  }
}

/* ------------------------------------------------------ sine/cosine integrals */

/* Ci(z) and pi/2 - Si(z) for z > 0 (series for z <= 2, else the continued
 * fraction of E1(i z), Numerical Recipes' cisi). */
static void cisi(double z, double *ci, double *si_c)
{
  const double euler = 0.57721566490153286061;
  if (z <= 2.0) {
    double z2 = z * z, ts = z, tc = 1.0, ss = z, sc = 0.0;
    for (int k = 1; k < 40; k++) {
      tc *= -z2 / ((2.0 * k - 1.0) * (2.0 * k));
      ts *= -z2 / ((2.0 * k) * (2.0 * k + 1.0));
      sc += tc / (2.0 * k);
      ss += ts / (2.0 * k + 1.0);
      if (fabs(tc) < 1e-18 && fabs(ts) < 1e-18) break;
    }
    *ci = euler + log(z) + sc;
    *si_c = (0.5 * SL_PI) - ss;
    return;
  }
  double complex b = 1.0 + I * z, c = 1.0 / DBL_MIN, d = 1.0 / b, h = d;
  for (int i = 2; i < 1000; i++) {
    double a = -(double)(i - 1) * (i - 1);
    b += 2.0;
    d = 1.0 / (a * d + b);
    c = b + a / c;
    double complex del = c * d;
    h *= del;
    if (fabs(creal(del) - 1.0) + fabs(cimag(del)) < 1e-16) break;
  }
  h *= cos(z) - I * sin(z);
  *ci = -creal(h);
  *si_c = -cimag(h);
}

/* The t = 0 lubrication-elastic tails beyond lambda = lc (see banner), for
 * x > 0: th for h (times h2/pi), tp for p (times gamma h2/pi). */
static void tails_t0(double lc, double beta, double x, double *th, double *tp)
{
  double b = 1.0 / beta, u = lc + b;
  double ci1, sc1, ciu, scu;
  cisi(lc * x, &ci1, &sc1);
  cisi(u * x, &ciu, &scu);
  double j = cos(b * x) * scu + sin(b * x) * ciu; /* int_L sin(l x)/(l + b) */
  (void)ci1;
  *th = sc1 - j;
  *tp = (cos(lc * x) / x - b * j) / beta;
}

/* The t = 0 tail int_L^inf cos(l x)/(1 + beta l) dl for x > 0 (b = 1/beta,
 * U = L + b): (1/beta)[sin(b x)(pi/2 - Si(U x)) - cos(b x) Ci(U x)].  The u_s
 * of a compressible layer carries it: l i ks~ tends to a constant. */
static double tail_cos_t0(double lc, double beta, double x)
{
  double b = 1.0 / beta, ciu, scu;
  cisi((lc + b) * x, &ciu, &scu);
  return (sin(b * x) * scu - cos(b * x) * ciu) / beta;
}

/* ------------------------------------------------------------- lifecycle */

static void gauss_legendre(int n, double *x, double *w)
{
  for (int i = 0; i < n; i++) {
    double z = cos(SL_PI * (i + 0.75) / (n + 0.5)), pp = 0.0;
    for (int it = 0; it < 100; it++) {
      double p1 = 1.0, p2 = 0.0;
      for (int j = 1; j <= n; j++) {
        double p3 = p2;
        p2 = p1;
        p1 = ((2.0 * j - 1.0) * z * p2 - (j - 1.0) * p3) / j;
      }
      pp = n * (z * p1 - p2) / (z * z - 1.0);
      double dz = p1 / pp;
      z -= dz;
      if (fabs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2.0 / ((1.0 - z * z) * pp * pp);
  }
}

int sl_linear_create(sl_linear **L, const sl_params *p)
{
  if (!L || !p) SL_ERROR(SL_ERR_INVALID, "sl_linear_create: NULL argument");
  *L = NULL;
  double h0 = sl_params_h0(p);
  if (!(p->h1 >= 0.0) || !(h0 > 0.0) || !isfinite(p->h2) || !(p->gamma > 0.0) || !(p->eta > 0.0) ||
      !isfinite(h0) || !isfinite(p->gamma) || !isfinite(p->eta))
    SL_ERROR(SL_ERR_INVALID,
             "linear solution needs h1 >= 0, h0 = h1 + h2/2 > 0, gamma > 0, eta > 0 "
             "(got h1 = %g m, h2 = %g m, gamma = %g N/m, eta = %g Pa s)",
             p->h1, p->h2, p->gamma, p->eta);
  if (p->substrate == SL_SUBSTRATE_ELASTIC &&
      !(p->mu > 0.0 && p->s0 > 0.0 && isfinite(p->mu) && isfinite(p->s0)))
    SL_ERROR(SL_ERR_INVALID,
             "elastic substrate needs mu > 0 and s0 > 0 (got mu = %g Pa, s0 = %g m)", p->mu, p->s0);
  if (p->substrate == SL_SUBSTRATE_ELASTIC && p->liquid == SL_LIQUID_LUBRICATION &&
      p->poisson < 0.5 && p->drag != SL_DRAG_OFF)
    SL_ERROR(SL_ERR_INVALID,
             "the lubrication drag is ill-posed on a compressible layer (poisson = %g < 0.5: "
             "the modes with lambda h0 beyond about 2 (1 - nu)/(1 - 2 nu) grow, docs/model.md "
             "§4): drag = off, or liquid = stokes",
             p->poisson);
  sl_linear *l = calloc(1, sizeof *l);
  if (!l) SL_ERROR(SL_ERR_NOMEM, "out of memory for the linear solution");
  l->p = *p;
  l->h0 = h0;
  l->rigid = p->substrate == SL_SUBSTRATE_RIGID;
  l->stokes = p->liquid == SL_LIQUID_STOKES;
  l->viscous = l->stokes && !l->rigid && p->response == SL_RESPONSE_VISCOUS;
  gauss_legendre(NGL, l->glx, l->glw);
  *L = l;
  return SL_OK;
}

void sl_linear_destroy(sl_linear **L)
{
  if (!L || !*L) return;
  sl_linear *l = *L;
  SL_FREE_ALL(l->lam, l->gh, l->gd, l->gp, l->gu, l);
  *L = NULL;
}

static int grow(sl_linear *L, long need)
{
  if (need <= L->cap) return SL_OK;
  if (need > MAX_NODES)
    SL_ERROR(SL_ERR_INVALID,
             "linear solution: more than %ld quadrature nodes needed (t too small "
             "or |x| too large)",
             MAX_NODES);
  long cap = L->cap ? L->cap : 4096;
  while (cap < need) cap *= 2;
  double **arr[5] = {&L->lam, &L->gh, &L->gd, &L->gp, &L->gu};
  for (int i = 0; i < 5; i++) {
    double *q = realloc(*arr[i], (size_t)cap * sizeof **arr[i]);
    if (!q) SL_ERROR(SL_ERR_NOMEM, "out of memory for %ld quadrature nodes", cap);
    *arr[i] = q;
  }
  L->cap = cap;
  return SL_OK;
}

/* ---------------------------------------------------------------- nodes */

typedef struct {
  double lend; /* end of the quadrature range */
  double c;    /* Stokes subtraction exp(-c l) when sub; else unused */
  int sub;     /* Stokes: subtract exp(-c l), add its exact integrals */
  int tail0;   /* lubrication-elastic t = 0: closed-form tails beyond lend */
  int none;    /* rigid lubrication at t = 0: the sharp step, no integrals */
} plan;

static int build_nodes(sl_linear *L, double t, double xmax, plan *pl)
{
  const sl_params *p = &L->p;
  memset(pl, 0, sizeof *pl);
  L->m = 0;
  double lcut = t > 0.0 ? solve_rate(L, t, CUT_WT) : INFINITY;
  double sig = INFINITY; /* envelope scale */
  if (t > 0.0) sig = fmin(sig, solve_rate(L, t, 1.0));
  if (!L->rigid) {
    double le = sl_params_elastic_range(p);
    sig = fmin(sig, fmin(1.0 / p->s0, fmin(1.0 / le, 2.0 * p->mu / p->gamma)));
  }
  if (L->stokes) {
    double ld = stokes_deep(L);
    sig = fmin(sig, 1.0 / L->h0);
    /* viscous: the layer's modes outlive W t = 60 (their rates tend to ~mu/eta) */
    double lv = L->viscous && t > 0.0 && lcut <= ld ? viscous_end(L, t, lcut, ld) : lcut;
    if (lv > ld) {
      pl->sub = 1;
      pl->c = p->gamma * t / (2.0 * p->eta);
      pl->lend = ld;
      if (pl->c > 0.0) sig = fmin(sig, 1.0 / pl->c);
    } else {
      pl->lend = lv;
    }
  } else if (t > 0.0) {
    pl->lend = lcut;
  } else if (L->rigid) {
    pl->none = 1;
    return SL_OK;
  } else {
    pl->tail0 = 1;
    pl->lend = 25.0 / p->s0;
    if (p->poisson < 0.5 && p->wall_shear != SL_WALL_SHEAR_OFF)
      pl->lend = fmax(pl->lend, 200.0 / L->h0);
  }
  if (!isfinite(sig)) sig = pl->lend;
  sig *= 0.5;
  double wosc = xmax > 0.0 ? 4.0 * SL_PI / xmax : INFINITY;
  double a = 0.0, ga = 0.0, va[3] = {0.0, CUT_WT + PANEL_DWT, CUT_WT + PANEL_DWT};
  while (a < pl->lend) {
    double w = fmin(wosc, fmax(sig, 0.25 * a));
    if (a + w > pl->lend) w = pl->lend - a;
    if (t > 0.0) {
      double gb;
      while ((gb = rate(L, a + w) * t) - ga > PANEL_DWT || (pl->sub && pl->c * w > PANEL_DWT))
        w *= 0.5;
      ga = gb;
      if (L->viscous) w = viscous_panel(L, t, a, w, va);
    }
    int grc = grow(L, L->m + NGL);
    if (grc == SL_ERR_INVALID)
      SL_ERROR(SL_ERR_INVALID,
               "at t = %.3g s the quadrature needs more than %ld nodes for |x| up to %.3g m "
               "(their number grows like max|x| t^(-1/3) as t -> 0); start the outputs later, "
               "shorten the domain, or use `softlevel run`, which has no such limit",
               t, MAX_NODES, xmax);
    if (grc < 0) return grc;
    double mid = a + 0.5 * w, half = 0.5 * w;
    for (int i = 0; i < NGL; i++) {
      double l = mid + half * L->glx[i], wt = half * L->glw[i];
      double s = pl->sub ? exp(-pl->c * l) : 0.0;
      long j = L->m + i;
      L->lam[j] = l;
      if (L->viscous) {
        double y[3];
        viscous_mode(L, l, t, y);
        L->gh[j] = wt * (y[0] - s) / l;
        L->gd[j] = wt * y[1] / l;
        L->gp[j] = wt * l * (y[0] - s);
        L->gu[j] = wt * y[2] * p->mu / (p->gamma * l); /* u_s = -(h2/pi) int U/l cos */
        continue;
      }
      double om, f, iks;
      node_kernels(L, l, &om, &f, &iks);
      double e = t > 0.0 ? exp(-om * t) : 1.0;
      L->gh[j] = wt * (e * f - s) / l;
      L->gd[j] = wt * e * (f - 1.0) / l;
      L->gp[j] = wt * l * (e * f - s);
      L->gu[j] = wt * l * iks * e * f;
    }
    L->m += NGL;
    a += w;
  }
  return SL_OK;
}

/* The node sums for len points x (a block of at most BLK): ah, ad, ap take
 * sin(l x) against gh, gd, gp and au takes cos(l x) against gu.  When the
 * block is evenly spaced (the usual cell grid) sin and cos are advanced from
 * point to point by a rotation through l dx, restarted at every block, which
 * keeps the phase error below ~1e-14 and costs a few flops instead of two
 * library calls; otherwise they are called directly. */
static void block_sums(const sl_linear *L, const double *x, long len, int want_u, double *ah,
                       double *ad, double *ap, double *au)
{
  const long m = L->m;
  const double *lam = L->lam, *gh = L->gh, *gd = L->gd, *gp = L->gp, *gu = L->gu;
  for (long k = 0; k < len; k++) ah[k] = ad[k] = ap[k] = au[k] = 0.0;
  /* evenly spaced up to the rounding of the points themselves; the phase
   * error this admits is below lambda_max * 1e-14 |x| */
  int even = len >= 2;
  double dx = even ? (x[len - 1] - x[0]) / (double)(len - 1) : 0.0;
  double tol = 1e-12 * fabs(dx) + 1e-14 * fmax(fabs(x[0]), fabs(x[len - 1]));
  for (long k = 1; k < len && even; k++)
    if (fabs(x[k] - (x[0] + k * dx)) > tol) even = 0;
  if (even && dx != 0.0) {
    /* four nodes at a time: four independent rotation chains hide the
     * latency of the recurrence (m is a multiple of NGL, hence of 4) */
    for (long j = 0; j < m; j += 4) {
      double s[4], c[4], rs[4], rc[4], g1[4], g2[4], g3[4], g4[4];
      for (int r = 0; r < 4; r++) {
        double l = lam[j + r];
        s[r] = sin(l * x[0]);
        c[r] = cos(l * x[0]);
        rs[r] = sin(l * dx);
        rc[r] = cos(l * dx);
        g1[r] = gh[j + r];
        g2[r] = gd[j + r];
        g3[r] = gp[j + r];
        g4[r] = want_u ? gu[j + r] : 0.0;
      }
      for (long k = 0; k < len; k++) {
        double a1 = 0.0, a2 = 0.0, a3 = 0.0, a4 = 0.0;
        for (int r = 0; r < 4; r++) {
          a1 += g1[r] * s[r];
          a2 += g2[r] * s[r];
          a3 += g3[r] * s[r];
          a4 += g4[r] * c[r];
          double s1 = s[r] * rc[r] + c[r] * rs[r];
          c[r] = c[r] * rc[r] - s[r] * rs[r];
          s[r] = s1;
        }
        ah[k] += a1;
        ad[k] += a2;
        ap[k] += a3;
        au[k] += a4;
      }
    }
    return;
  }
  for (long k = 0; k < len; k++) {
    double xk = x[k];
    for (long j = 0; j < m; j++) {
      double s = sin(lam[j] * xk);
      ah[k] += gh[j] * s;
      ad[k] += gd[j] * s;
      ap[k] += gp[j] * s;
      if (want_u) au[k] += gu[j] * cos(lam[j] * xk);
    }
  }
}

/* ---------------------------------------------------------------- eval */

int sl_linear_eval(sl_linear *L, double t, long n, const double *x, double *h, double *delta,
                   double *us, double *p_Pa)
{
  if (!L) SL_ERROR(SL_ERR_INVALID, "sl_linear_eval: NULL solution");
  if (!(t >= 0.0) || !isfinite(t))
    SL_ERROR(SL_ERR_INVALID, "sl_linear_eval: time must be finite and >= 0 (got %g s)", t);
  if (n < 0 || (n > 0 && !x)) SL_ERROR(SL_ERR_INVALID, "sl_linear_eval: bad points");
  const sl_params *p = &L->p;
  double xmax = 0.0;
  for (long i = 0; i < n; i++) {
    if (!isfinite(x[i])) SL_ERROR(SL_ERR_INVALID, "sl_linear_eval: x[%ld] is not finite", i);
    xmax = fmax(xmax, fabs(x[i]));
  }
  plan pl;
  SL_TRY(build_nodes(L, t, xmax, &pl));
  const double k_h = p->h2 / SL_PI, k_p = p->gamma * p->h2 / SL_PI;
  const double k_u = L->rigid ? 0.0 : -p->gamma * p->h2 / (SL_PI * p->mu);
  /* k~ -> (1 - nu)/l beyond l s0 = 25 (1/(2 l) at nu = 1/2: the same bits) */
  const double beta = L->rigid ? 0.0 : p->gamma * (1.0 - p->poisson) / p->mu;
  /* l i ks~ -> -(1 - 2 nu)/2 there (0 when incompressible): its u_s tail */
  const double ius = L->rigid ? 0.0 : -0.5 * (1.0 - 2.0 * p->poisson);
  const int want_p = p_Pa != NULL, want_u = us != NULL && !L->rigid;
  double ah[BLK], ad[BLK], ap[BLK], au[BLK];
  for (long b = 0; b < n; b += BLK) {
    long len = n - b < BLK ? n - b : BLK;
    if (pl.none) {
      for (long k = 0; k < len; k++) ah[k] = ad[k] = ap[k] = au[k] = 0.0;
    } else {
      block_sums(L, x + b, len, want_u, ah, ad, ap, au);
    }
    for (long k = 0; k < len; k++) {
      long i = b + k;
      double xi = x[i], sgn = xi > 0.0 ? 1.0 : (xi < 0.0 ? -1.0 : 0.0);
      double sh = ah[k], sd = ad[k], sp = ap[k], su = au[k];
      if (pl.sub) {
        sh += atan2(xi, pl.c);
        double r = pl.c * pl.c + xi * xi;
        if (r > 0.0) sp += 2.0 * pl.c * xi / (r * r);
      }
      double step = 0.5 * p->h2 * sgn, hh, dd;
      if (pl.none) {
        hh = step;
        dd = 0.0;
        sp = 0.0;
      } else if (pl.tail0) {
        if (xi != 0.0) {
          double th, tp;
          tails_t0(pl.lend, beta, fabs(xi), &th, &tp);
          sh += sgn * th;
          sp += sgn * tp;
          if (ius != 0.0) su += ius * tail_cos_t0(pl.lend, beta, fabs(xi));
        }
        hh = k_h * sh;
        dd = hh - step;
      } else {
        hh = k_h * sh;
        dd = L->rigid ? 0.0 : k_h * sd;
      }
      if (h) h[i] = L->h0 + hh;
      if (delta) delta[i] = dd;
      if (want_p) p_Pa[i] = k_p * sp;
      if (us) us[i] = k_u * su;
    }
  }
  return SL_OK;
}
