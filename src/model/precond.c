/*
 * precond.c - banded KLU preconditioner that sees the elastic filter.
 *
 * See sl_precond.h for the algebra.  The local Jacobian J_loc (half bandwidth
 * lw = sl_stencil_half_width: 2 at order 2, 4 at order 4) is obtained by
 * probing the local operator with 2 lw + 1 interleaved combs of unit
 * vectors, so its entries come from the same code as the model's flux and
 * cannot drift from it.  The local operator, applied to v (order 2; order 4
 * has the 5-point Laplacian, the 4-point G and face thickness, sl_stencil.h):
 *   w   = -gamma D2 v                       (Neumann 3-point Laplacian)
 *   q_j = mob_j (w_j - w_{j-1})/dx + (dmob_j/dH_{j-1} v_{j-1} + dmob_j/dH_j v_j) Gp_j
 *   (J_f,loc v)_i = (q_{i+1} - q_i)/dx,     J_loc = -J_f,loc
 * with Gp_j = (p_j - p_{j-1})/dx the current pressure gradient.
 */
#include "sl_precond.h"

#include "film_internal.h"

#include <klu.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sl_error.h"
#include "sl_stencil.h"
#include "sl_mem.h"

struct sl_precond {
  sl_film *F;
  long n;
  int band, hb; /* elastic half bandwidth, matrix half bandwidth */
  int lw;       /* half bandwidth of J_loc (sl_stencil_half_width) */
  double *beta; /* band + 1: the cut kernel of B~ (NULL on a rigid substrate) */
  double shift; /* B~'s diagonal shift (see create) */
  double *y0;   /* n: the state of the last Jacobian (J_loc is probed again from it) */
  /* The setup's scratch, slices of work (see sl_precond_work_size): K~'s
   * values Ax and pattern Ap, Ai (KLU's int version: 4-byte indices), read
   * by KLU only inside klu_factor / klu_refactor, and the probe's result
   * out; the pattern is written again at each setup, so the owner of work
   * may use it between setups.  The probe vector and its pressure are the
   * film's RHS scratch pc and dH (assemble), which nothing reads across a
   * setup; on an elastic layer the probe's result out and Ap are the
   * layer's scratch (sl_elastic_scratch: assemble calls nothing of the
   * layer once sl_film_faces is done, nor KLU, and the layer's functions
   * keep nothing there), on a rigid one slices of work. */
  double *work, *own_work; /* own_work: allocated here when the caller gave none */
  double *out;
  const double *a; /* the elastic symbol a (NULL on a rigid substrate) */
  int with_m0;     /* the drag's M0 (sl_elastic_m0), or none without drag */
  double *corr;    /* n: the cosine-space correction of the last setup */
  double mob_ref;  /* mean face mobility at the last Jacobian evaluation */
  int *Ap, *Ai;
  double *Ax;
  klu_common common;
  klu_symbolic *sym;
  klu_numeric *num;
  long nfact;
};

static long lmin(long a, long b) { return a < b ? a : b; }
static long lmax(long a, long b) { return a > b ? a : b; }

/* The matrix half bandwidth for a film and a band (as create clamps them). */
static int half_bandwidth(const sl_film *F, int band, int *band_out, int *lw_out)
{
  long n = F->n;
  if (band < 0) band = 0;
  if (band > n - 1) band = (int)(n - 1);
  band = F->E ? band : 0;
  int lw = sl_stencil_half_width(F->order);
  if (lw > n - 1) lw = (int)(n - 1);
  if (band_out) *band_out = band;
  if (lw_out) *lw_out = lw;
  return band > lw ? band : lw;
}

/* work's layout: Ax (bw n), out (n, rigid substrate only), then Ai (bw n)
 * and Ap (n + 1, rigid substrate only) as ints. */
static size_t out_slice(const sl_film *F) { return F->E ? 0 : (size_t)F->n; }

size_t sl_precond_work_size(const sl_film *F, int band)
{
  size_t n = (size_t)F->n, bw = 2 * (size_t)half_bandwidth(F, band, NULL, NULL) + 1;
  size_t ints = bw * n + (F->E ? 0 : n + 1);
  return bw * n + out_slice(F) + (ints * sizeof(int) + sizeof(double) - 1) / sizeof(double);
}

/* The fixed band pattern, in compressed columns, into Ap, Ai. */
static void fill_pattern(sl_precond *P)
{
  long n = P->n;
  int nz = 0; /* bw n <= 129 x 1048576 cells (deck_keys.c's limits) fits an int */
  for (long j = 0; j < n; j++) {
    P->Ap[j] = nz;
    for (long i = lmax(0, j - P->hb); i <= lmin(n - 1, j + P->hb); i++) P->Ai[nz++] = (int)i;
  }
  P->Ap[n] = nz;
}

/* out = J_f,loc v (see the banner): the film's own linearised flux with the
 * local (rigid-stencil) pressure; w is scratch. */
static void local_jac_apply(const sl_precond *P, const double *v, double *out, double *w)
{
  sl_film_pressure_stencil(P->F, v, w);
  sl_film_flux_divergence(P->F, v, w, NULL, out);
}

/* The symbol of the cut kernel beta[0..band] at mode m (without the shift). */
static double cut_symbol(const sl_precond *P, long m)
{
  double bt = P->beta[0];
  for (int k = 1; k <= P->band; k++)
    bt += 2.0 * P->beta[k] * cos(M_PI * (double)m * k / (double)P->n);
  return bt;
}

int sl_precond_create(sl_precond **PP, sl_film *F, int band, double *work)
{
  long n = F->n;
  sl_precond *P = calloc(1, sizeof *P);
  if (!P) SL_ERROR(SL_ERR_NOMEM, "out of memory for the preconditioner");
  P->F = F;
  P->n = n;
  P->hb = half_bandwidth(F, band, &P->band, &P->lw);
  long bw = 2 * P->hb + 1;
  P->y0 = calloc((size_t)n, sizeof(double));
  if (!work) work = P->own_work = malloc(sl_precond_work_size(F, band) * sizeof(double));
  if (!P->y0 || !work) {
    sl_precond_destroy(&P);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the preconditioner (%ld cells)", n);
  }
  P->work = work;
  P->Ax = work;
  P->out = F->E ? sl_elastic_scratch(F->E, 0) : P->Ax + bw * n;
  P->Ai = (int *)(P->Ax + bw * n + out_slice(F));
  P->Ap = F->E ? (int *)sl_elastic_scratch(F->E, 1) : P->Ai + bw * n;
  fill_pattern(P);

  /* B~: the kernel of M0 (I + A) - I cut at the band (kept as its band + 1
   * values, bt_entry); its symbol b~ (cut_symbol) and the exact one b, for
   * the correction, are formed at each setup. */
  if (F->E) {
    P->corr = malloc((size_t)n * sizeof(double));
    P->beta = malloc((size_t)(P->band + 1) * sizeof(double));
    double *beta = malloc((size_t)(n + 1) * sizeof(double));
    int rc = P->corr && P->beta && beta ? SL_OK : SL_ERR_NOMEM;
    if (rc == SL_OK) rc = sl_elastic_band_kernel(F->E, F->drag != SL_DRAG_OFF, beta);
    if (rc < 0) {
      free(beta);
      sl_precond_destroy(&P);
      if (rc == SL_ERR_NOMEM) SL_ERROR(rc, "out of memory for the preconditioner symbols");
      return rc;
    }
    P->a = sl_elastic_symbol_a(F->E);
    P->with_m0 = F->drag != SL_DRAG_OFF;
    memcpy(P->beta, beta, (size_t)(P->band + 1) * sizeof(double));
    free(beta);
    /* The cut kernel's symbol can dip below 0 (b >= 0 exactly), most on thin
     * layers, whose kernel oscillates; 1 + b~ + g s then nearly vanishes for
     * some g and K~ is close to singular (seen: band 2 or 4 on a 20 nm layer
     * stalled CVODE).  A diagonal shift keeps b~ >= 0 and stays exactly
     * cosine-diagonal, so the correction still accounts for it. */
    double shift = 0.0;
    for (long m = 0; m < n; m++) shift = fmax(shift, -cut_symbol(P, m));
    P->shift = shift;
  }

  klu_defaults(&P->common);
  /* A band matrix is its own best ordering: natural order keeps L and U in
   * the band, and it is irreducible, so the BTF search is wasted. */
  P->common.btf = 0;
  /* K~ = I + B~ + g J_loc: rows of one scale (the identity's), so KLU's row
   * scaling buys nothing and would keep n more doubles (Rs). */
  P->common.scale = 0;
  P->sym = klu_analyze_given((int)n, P->Ap, P->Ai, NULL, NULL, &P->common);
  if (!P->sym) {
    int status = P->common.status;
    sl_precond_destroy(&P);
    SL_ERROR(SL_ERR_LIB, "KLU could not analyse the %ld x %ld preconditioner (status %d)", n, n,
             status);
  }
  *PP = P;
  return SL_OK;
}

void sl_precond_destroy(sl_precond **PP)
{
  if (!PP || !*PP) return;
  sl_precond *P = *PP;
  if (P->num) klu_free_numeric(&P->num, &P->common);
  if (P->sym) klu_free_symbolic(&P->sym, &P->common);
  SL_FREE_ALL(P->beta, P->y0, P->own_work, P->corr, P);
  *PP = NULL;
}

/* Entry (i, j) of B~: the cut kernel at |i - j| plus its mirror image at
 * the ends (i + j + 1, folded into 0..n), and the shift on the diagonal; 0
 * outside the band (and on a rigid substrate). */
static inline double bt_entry(const sl_precond *P, long i, long j)
{
  if (!P->beta || labs(i - j) > P->band) return 0.0;
  long n = P->n, k = (i + j + 1) % (2 * n);
  if (k > n) k = 2 * n - k;
  return P->beta[labs(i - j)] + (k <= P->band ? P->beta[k] : 0.0) + (i == j ? P->shift : 0.0);
}

/* Ax <- I + B~ + g J_loc in the band pattern, J_loc probed at state Delta
 * (face coefficients from the film: sl_film_faces, which the Jacobian-times-
 * vector setup that CVODE calls before the next product redoes at its own
 * state).  J_loc is not kept: a setup that reuses the Jacobian (jok) probes
 * it again from the same state, which gives the same entries, so only the
 * state is stored (n doubles instead of the (2 lw + 1) n of the band). */
static void assemble(sl_precond *P, const double *Delta, double g)
{
  sl_film *F = P->F;
  long n = P->n, nz = 0;
  sl_film_faces(F, Delta);
  /* the pattern after sl_film_faces, whose layer solves may use the layer's
   * scratch (Ap's on an elastic layer); the owner of work may have used it
   * since the last setup */
  fill_pattern(P);
  for (long j = 0; j < n; j++)
    for (long i = lmax(0, j - P->hb); i <= lmin(n - 1, j + P->hb); i++)
      P->Ax[nz++] = (i == j ? 1.0 : 0.0) + bt_entry(P, i, j);
  /* Probe with combs e_c + e_{c+nb} + ...: columns nb = 2 lw + 1 apart do
   * not overlap in a matrix of half bandwidth lw. */
  int lw = P->lw, nb = 2 * lw + 1;
  double *v = F->pc, *w = F->dH; /* film scratch: free once sl_film_faces has used pc */
  for (int c = 0; c < nb; c++) {
    memset(v, 0, (size_t)n * sizeof(double));
    for (long j = c; j < n; j += nb) v[j] = 1.0;
    local_jac_apply(P, v, P->out, w);
    for (long j = c; j < n; j += nb) {
      long i0 = lmax(0, j - P->hb);
      for (long i = lmax(0, j - lw); i <= lmin(n - 1, j + lw); i++)
        P->Ax[P->Ap[j] + (i - i0)] += g * -P->out[i]; /* J_loc = -J_f,loc */
    }
  }
}

/* Whether the film thickness h0 + Delta differs from that of the last
 * Jacobian's state y0 by more than a factor SL_PRECOND_REFRESH in some cell
 * (the mobility, ~ H^3, by more than its cube there). */
static int state_moved(const sl_precond *P, const double *Delta)
{
  double h0 = P->F->h0, r = SL_PRECOND_REFRESH;
  for (long i = 0; i < P->n; i++) {
    double a = h0 + Delta[i], b = h0 + P->y0[i];
    if (a > r * b || b > r * a) return 1;
  }
  return 0;
}

int sl_precond_setup(sl_precond *P, const double *Delta, double g, int jok, int *jcur)
{
  long n = P->n;
  /* CVODE offers to reuse the Jacobian (jok) for up to 50 steps; when the
   * thickness has moved too far since, J_loc is probed at the current state
   * instead (docs/model.md §10: a mobility varying by orders of magnitude). */
  if (jok && state_moved(P, Delta)) jok = 0;
  if (!jok) memcpy(P->y0, Delta, (size_t)n * sizeof(double));
  assemble(P, P->y0, g);
  if (!jok) {
    double s = 0.0;
    for (long j = 1; j < n; j++) {
      double dml, dmr;
      signed char guard;
      s += sl_film_face_mob(P->F, j, &dml, &dmr, &guard); /* at y0: assemble's sl_film_faces */
    }
    P->mob_ref = s / (double)(n - 1);
  }
  if (jcur) *jcur = !jok;
  if (P->corr) {
    const sl_film *F = P->F;
    for (long m = 0; m < n; m++) {
      /* the symbols per mode, formed here rather than kept (n doubles each):
       * s4 = gamma s2^2 of J_loc at a frozen mobility (order 2 as s s s s:
       * the same round-off as before order 4 existed), b = m0 (1 + a) - 1
       * and the shifted cut symbol b~ */
      double s2 = sl_stencil_laplacian_symbol(F->order, m, n, F->dx), s = sqrt(s2);
      double s4 = F->order == 4 ? F->p->gamma * s2 * s2 : F->p->gamma * s * s * s * s;
      double bs = (P->with_m0 ? sl_elastic_m0(F->E, m) : 1.0) * (1.0 + P->a[m]) - 1.0;
      double bts = cut_symbol(P, m) + P->shift;
      double gs = g * P->mob_ref * s4;
      P->corr[m] = 1.0 / (1.0 + bs + gs) - 1.0 / (1.0 + bts + gs);
    }
  }
  if (P->num) {
    if (klu_refactor(P->Ap, P->Ai, P->Ax, P->sym, P->num, &P->common) &&
        P->common.status == KLU_OK) {
      P->nfact++;
      return 0;
    }
    klu_free_numeric(&P->num, &P->common);
  }
  P->num = klu_factor(P->Ap, P->Ai, P->Ax, P->sym, &P->common);
  P->nfact++;
  if (!P->num) return 1; /* singular: let CVODE retry with a smaller step */
  return 0;
}

static int klu_solve_cb(void *ctx, double *y)
{
  sl_precond *P = ctx;
  return klu_solve(P->sym, P->num, (int)P->n, 1, y, &P->common) ? 0 : 1;
}

int sl_precond_solve(sl_precond *P, const double *r, double *z)
{
  sl_film *F = P->F;
  long n = P->n;
  if (!P->num) return 1;
  double rmean = sl_film_mean(r, n); /* P keeps the mean exactly: enforce it */
  int rc;
  if (F->E) {
    rc = sl_elastic_prec_apply(F->E, r, z, P->with_m0, P->corr, klu_solve_cb, P);
  } else {
    if (z != r) memcpy(z, r, (size_t)n * sizeof(double));
    rc = klu_solve_cb(P, z);
  }
  if (rc == 0) sl_film_set_mean(z, n, rmean);
  return rc;
}

long sl_precond_factorizations(const sl_precond *P) { return P->nfact; }
