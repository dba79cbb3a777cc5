/*
 * spectral.c - benchmark peer: the same equations as softlevel (docs/model.md
 * §3: nonlinear mobility (h0 + Delta)^3 and drag (h0 + Delta) du_s/dt, the
 * layer's Green's functions of §4) by a pseudo-spectral method of lines, the
 * method a user would otherwise pick, for bench/spectral.sh.
 *
 *   spectral DECK MODES RTOL REF/profiles.csv [--jac band|dense] [--bw B]
 *
 * prints one line:  max_err_h2 t_at_max_s cpu_s wall_s steps rhs_evals jac_evals
 * (cpu_s, wall_s: the set-up and the solve, without reading REF or the error)
 *
 * Unknowns: the cosine coefficients a_m of Delta on [xmin, xmax] (s = x -
 * xmin, lambda_m = m pi/L, m < MODES; zero flux at the ends, as softlevel's
 * walls).  Per mode (§4): (h - h0)_m = a_m/(1 + A_m), A_m = gamma lambda^2
 * k~/mu (0 on a rigid substrate), p_m = gamma lambda^2 (h - h0)_m, u_s =
 * sum_m (i k_s~/mu) p_m sin(lambda_m s).  The products H^3 dp/dx and
 * H du_s/dt are taken at 3 MODES/2 midpoints (FFTW DCT/DST types II and
 * III; the 2/3 rule), the flux's sine coefficients give da_m/dt = -lambda_m
 * q_m.  The drag makes the equation implicit in da/dt: it is solved by the
 * fixed point v = (1 + h0 lambda U)^-1 (f - d/ds((H - h0) S v)), whose
 * diagonal part is the linear drag exactly (the rest is smaller than 1e-2 on
 * the bench decks: a few iterations to 1e-14).  Time: CVODE BDF, Newton with
 * a banded (default, half-width --bw, default 8) or dense difference-quotient
 * Jacobian in modal space (SUNDIALS' own).
 *
 * The deck is read by the library (sl_deck_load): its film, substrate,
 * model choices and output times; only the sharp step at x_step, the
 * lubrication liquid and wall_shear = off are supported.  The error: at
 * every output time of REF (softlevel's result, point values at the centres
 * of its cells, grid.order 4), max over REF's centres of |h - h_ref|/h2,
 * h evaluated there exactly from the series (a zero-padded DCT-III).
 *
 * Exit status 0, or 1 with a message on stderr.
 */
#include <cvode/cvode.h>
#include <fftw3.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <time.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_green.h"

static void die(const char *msg, const char *arg)
{
  fprintf(stderr, "spectral: %s%s%s\n", msg, arg ? ": " : "", arg ? arg : "");
  exit(1);
}

typedef struct {
  const sl_params *p;
  long N, M; /* modes, midpoints (3N/2) */
  double L, h0;
  double *lam, *filt, *U; /* lambda_m; 1/(1 + A_m); u_s per unit Delta rate, sine mode m */
  double *cx, *sx, *H, *fcap, *v, *w, *tmp; /* M each */
  fftw_plan dct3, dct2, dst3, dst2;         /* in place on buf */
  double *buf;
} model;

/* cosine coefficients c[0..N) -> values at the M midpoints (into out) */
static void cos_eval(model *m, const double *c, double *out)
{
  m->buf[0] = c[0];
  for (long j = 1; j < m->M; j++) m->buf[j] = j < m->N ? 0.5 * c[j] : 0.0;
  fftw_execute(m->dct3);
  memcpy(out, m->buf, (size_t)m->M * sizeof *out);
}

/* sine coefficients b[1..N) (b[0] unused) -> values at the midpoints */
static void sin_eval(model *m, const double *b, double *out)
{
  for (long j = 0; j < m->M; j++) m->buf[j] = j + 1 < m->N ? 0.5 * b[j + 1] : 0.0;
  fftw_execute(m->dst3);
  memcpy(out, m->buf, (size_t)m->M * sizeof *out);
}

/* values at the midpoints -> sine coefficients b[1..N) (b[0] = 0) */
static void sin_coef(model *m, const double *f, double *b)
{
  memcpy(m->buf, f, (size_t)m->M * sizeof *f);
  fftw_execute(m->dst2);
  b[0] = 0.0;
  for (long k = 1; k < m->N; k++) b[k] = m->buf[k - 1] / (double)m->M;
}

/* da/dt of q = flux at midpoints: -lambda_m times its sine coefficients */
static void div_flux(model *m, const double *q, double *dadt)
{
  sin_coef(m, q, m->tmp);
  dadt[0] = 0.0;
  for (long k = 1; k < m->N; k++) dadt[k] = -m->lam[k] * m->tmp[k];
}

static int rhs(sunrealtype t, N_Vector y, N_Vector yd, void *ud)
{
  (void)t;
  model *m = ud;
  const sl_params *p = m->p;
  const double *a = N_VGetArrayPointer(y);
  double *da = N_VGetArrayPointer(yd);
  long N = m->N, M = m->M;
  /* dp/dx's sine coefficients, Delta and H at the midpoints */
  double *b = m->w;
  b[0] = 0.0;
  for (long k = 1; k < N; k++)
    b[k] = -p->gamma * m->lam[k] * m->lam[k] * a[k] * m->filt[k] * m->lam[k];
  sin_eval(m, b, m->sx);
  cos_eval(m, a, m->cx);
  for (long j = 0; j < M; j++) {
    double H = m->h0 + m->cx[j];
    if (!(H > 0.0)) return 1; /* recoverable: CVODE retries a smaller step */
    double Hm = p->mobility == SL_MOBILITY_LINEAR ? m->h0 : H;
    m->fcap[j] = -(Hm * Hm * Hm / (3.0 * p->eta)) * m->sx[j];
    m->H[j] = p->drag == SL_DRAG_NONLINEAR ? H - m->h0 : 0.0; /* the drag's non-diagonal part */
  }
  div_flux(m, m->fcap, da); /* f: the capillary part */
  if (p->drag == SL_DRAG_OFF || p->substrate == SL_SUBSTRATE_RIGID) return 0;
  /* v = D^-1 (f - d/ds((H - h0) S v)), D = 1 + h0 lambda U (the linear drag) */
  double *f = m->v;
  memcpy(f, da, (size_t)N * sizeof *f);
  for (long k = 0; k < N; k++) da[k] = f[k] / (1.0 + m->h0 * m->lam[k] * m->U[k]);
  if (p->drag != SL_DRAG_NONLINEAR) return 0;
  for (int it = 0; it < 50; it++) {
    for (long k = 1; k < N; k++) b[k] = m->U[k] * da[k];
    sin_eval(m, b, m->sx); /* du_s/dt at the midpoints */
    for (long j = 0; j < M; j++) m->sx[j] *= m->H[j];
    div_flux(m, m->sx, m->tmp + N); /* tmp[N..2N): d/ds of the flux, negated */
    double dn = 0.0, nn = 0.0;
    for (long k = 0; k < N; k++) {
      double nv = (f[k] + m->tmp[N + k]) / (1.0 + m->h0 * m->lam[k] * m->U[k]);
      dn = fmax(dn, fabs(nv - da[k]));
      nn = fmax(nn, fabs(nv));
      da[k] = nv;
    }
    if (dn <= 1e-14 * nn) break;
  }
  return 0;
}

static double clock_s(clockid_t c)
{
  struct timespec ts;
  clock_gettime(c, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
static double cpu_now(void) { return clock_s(CLOCK_PROCESS_CPUTIME_ID); }

/* The reference's h at every output time: its times, cells, values. */
typedef struct {
  long nt, n;
  double *t, *h; /* nt; nt x n */
} ref_t;

static void read_ref(const char *path, ref_t *r)
{
  FILE *f = fopen(path, "r");
  if (!f) die("cannot open", path);
  char line[1024];
  if (!fgets(line, sizeof line, f)) die("empty", path);
  size_t cap = 1 << 20, len = 0;
  double *t = malloc(cap * sizeof *t), *h = malloc(cap * sizeof *h);
  if (!t || !h) die("out of memory", NULL);
  while (fgets(line, sizeof line, f)) {
    double tt, x, hh;
    if (line[0] == '\n' || line[0] == '\r') continue; /* the blank line between blocks */
    if (sscanf(line, "%lf,%lf,%lf", &tt, &x, &hh) != 3) die("bad line in", path);
    if (len == cap) {
      cap *= 2;
      t = realloc(t, cap * sizeof *t);
      h = realloc(h, cap * sizeof *h);
      if (!t || !h) die("out of memory", NULL);
    }
    t[len] = tt;
    h[len++] = hh;
  }
  fclose(f);
  long n = 0;
  while ((size_t)n < len && t[n] == t[0]) n++;
  if (n == 0 || len % (size_t)n) die("blocks of unequal size in", path);
  r->n = n;
  r->nt = (long)(len / (size_t)n);
  r->t = malloc((size_t)r->nt * sizeof *r->t);
  if (!r->t) die("out of memory", NULL);
  for (long k = 0; k < r->nt; k++) r->t[k] = t[k * n];
  r->h = h;
  free(t);
}

int main(int argc, char **argv)
{
  const char *usage =
      "usage: spectral DECK MODES RTOL REF/profiles.csv [--jac band|dense] [--bw B]";
  if (argc < 5) die(usage, NULL);
  int dense = 0;
  long bw = 8;
  for (int i = 5; i < argc; i++) {
    if (!strcmp(argv[i], "--jac") && i + 1 < argc) {
      dense = !strcmp(argv[++i], "dense");
    } else if (!strcmp(argv[i], "--bw") && i + 1 < argc) {
      bw = atol(argv[++i]);
    } else
      die(usage, argv[i]);
  }
  sl_params p;
  if (sl_deck_load(argv[1], &p) < 0) die(sl_error_message(), NULL);
  if (p.initial != SL_INITIAL_STEP || p.liquid != SL_LIQUID_LUBRICATION ||
      p.wall_shear != SL_WALL_SHEAR_OFF)
    die("only the sharp step, liquid = lubrication and wall_shear = off", argv[1]);
  long N = atol(argv[2]);
  double rtol = atof(argv[3]);
  if (N < 16 || N % 2 || !(rtol > 0)) die("MODES: an even number >= 16; RTOL > 0", NULL);
  ref_t ref;
  read_ref(argv[4], &ref);
  if (ref.n < N) die("the reference has fewer cells than MODES", argv[4]);

  double c0 = cpu_now(), w0 = clock_s(CLOCK_MONOTONIC);
  model m = {0};
  m.p = &p;
  m.N = N;
  m.M = 3 * N / 2;
  m.L = p.xmax - p.xmin;
  m.h0 = p.h1 + 0.5 * p.h2;
  double **arr[] = {&m.lam, &m.filt, &m.U, &m.cx, &m.sx, &m.H, &m.fcap, &m.v, &m.w, &m.tmp, &m.buf};
  for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) {
    *arr[i] = fftw_malloc(2 * (size_t)m.M * sizeof(double));
    if (!*arr[i]) die("out of memory", NULL);
  }
  m.dct3 = fftw_plan_r2r_1d((int)m.M, m.buf, m.buf, FFTW_REDFT01, FFTW_ESTIMATE);
  m.dct2 = fftw_plan_r2r_1d((int)m.M, m.buf, m.buf, FFTW_REDFT10, FFTW_ESTIMATE);
  m.dst3 = fftw_plan_r2r_1d((int)m.M, m.buf, m.buf, FFTW_RODFT01, FFTW_ESTIMATE);
  m.dst2 = fftw_plan_r2r_1d((int)m.M, m.buf, m.buf, FFTW_RODFT10, FFTW_ESTIMATE);
  int rigid = p.substrate == SL_SUBSTRATE_RIGID || !(p.mu > 0);
  for (long k = 0; k < N; k++) {
    double l = (double)k * M_PI / m.L;
    m.lam[k] = l;
    double kk = k && !rigid ? sl_green_k(l, p.s0) : 0.0;
    double A = p.gamma * l * l * kk / (rigid ? 1.0 : p.mu);
    m.filt[k] = 1.0 / (1.0 + A);
    m.U[k] = k && !rigid ? sl_green_iks(l, p.s0) / p.mu * p.gamma * l * l * m.filt[k] : 0.0;
  }

  SUNContext ctx;
  if (SUNContext_Create(NULL, &ctx) < 0) die("SUNContext_Create", NULL);
  N_Vector y = N_VNew_Serial(N, ctx);
  double *a = N_VGetArrayPointer(y);
  /* the sharp step (h2/2) sign(x - x_step), exactly: a_m = (2/L) int Delta cos */
  double sstep = p.x_step - p.xmin;
  a[0] = 0.5 * p.h2 * (m.L - 2.0 * sstep) / m.L;
  for (long k = 1; k < N; k++) a[k] = -2.0 * p.h2 * sin(m.lam[k] * sstep) / (m.L * m.lam[k]);
  void *cv = CVodeCreate(CV_BDF, ctx);
  if (!cv || CVodeInit(cv, rhs, 0.0, y) || CVodeSStolerances(cv, rtol, p.atol) ||
      CVodeSetUserData(cv, &m) || CVodeSetMaxNumSteps(cv, 1000000))
    die("CVODE set-up", NULL);
  SUNMatrix A = dense ? SUNDenseMatrix(N, N, ctx) : SUNBandMatrix(N, bw, bw, ctx);
  SUNLinearSolver LS = dense ? SUNLinSol_Dense(y, A, ctx) : SUNLinSol_Band(y, A, ctx);
  if (!A || !LS || CVodeSetLinearSolver(cv, LS, A)) die("CVODE linear solver", NULL);

  /* the outputs: every time of the reference after 0, against the deck's */
  double *hc = malloc((size_t)N * sizeof *hc);
  double *pad = fftw_malloc((size_t)ref.n * sizeof *pad);
  fftw_plan pe = fftw_plan_r2r_1d((int)ref.n, pad, pad, FFTW_REDFT01, FFTW_ESTIMATE);
  if (!hc || !pad || !pe) die("out of memory", NULL);
  double emax = 0.0, tmax = NAN, t = 0.0, eval_s = 0.0, eval_w = 0.0; /* the error's own cost */
  for (long k = 0; k < ref.nt; k++) {
    double tout = ref.t[k];
    if (!(tout > 0.0)) continue;
    double tr = 0.0;
    for (size_t i = 0; i < p.n_outputs; i++)
      if (fabs(p.t_out[i] - tout) <= 1e-9 * tout) tr = 1.0;
    if (!tr) die("a reference time is not an output time of the deck", NULL);
    if (CVode(cv, tout, y, &t, CV_NORMAL) < 0) die("CVode failed", NULL);
    double c1 = cpu_now(), w1 = clock_s(CLOCK_MONOTONIC);
    for (long j = 0; j < N; j++) hc[j] = a[j] * m.filt[j];
    pad[0] = hc[0];
    for (long j = 1; j < ref.n; j++) pad[j] = j < N ? 0.5 * hc[j] : 0.0;
    fftw_execute(pe);
    double e = 0.0;
    for (long j = 0; j < ref.n; j++) e = fmax(e, fabs(m.h0 + pad[j] - ref.h[k * ref.n + j]));
    e /= p.h2;
    eval_s += cpu_now() - c1;
    eval_w += clock_s(CLOCK_MONOTONIC) - w1;
    if (e > emax) {
      emax = e;
      tmax = tout;
    }
  }
  double cpu = cpu_now() - c0 - eval_s, wall = clock_s(CLOCK_MONOTONIC) - w0 - eval_w;
  long steps = 0, nf = 0, nje = 0;
  CVodeGetNumSteps(cv, &steps);
  CVodeGetNumRhsEvals(cv, &nf);
  CVodeGetNumJacEvals(cv, &nje);
  printf("%.6e %.9g %.6f %.6f %ld %ld %ld\n", emax, tmax, cpu, wall, steps, nf, nje);
  return 0;
}
