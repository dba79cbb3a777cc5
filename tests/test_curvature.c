/* [model] curvature = full (docs/model.md §15): the rigid pressure against
 * the exact cell averages of an analytic profile's curvature, the
 * small-slope limit and its coefficient, the soft layer's implicit surface
 * against its own equations (written here), J v against a central
 * difference, mass, and the order of whole runs on a steep profile. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sl_deck.h"
#include "sl_driver.h"
#include "sl_elastic.h"
#include "sl_error.h"
#include "sl_film.h"
#include "sl_green.h"
#include "sl_initial.h"
#include "sl_stencil.h"
#include "support.h"

/* The analytic profile w(x) = A tanh((x - x0)/L): its exact cell average
 * over [a, b] and its exact slope. */
#define X0 0.137e-6
static double tanh_avg(double A, double L, double a, double b)
{
  return A * L * (log(cosh((b - X0) / L)) - log(cosh((a - X0) / L))) / (b - a);
}
static double tanh_slope(double A, double L, double x)
{
  double c = cosh((x - X0) / L);
  return A / (L * c * c);
}

/* A rigid film of n cells of order ord on [-X, X] (X = 20 L). */
static sl_params rigid_case(long n, int ord, double L, sl_curvature c)
{
  sl_params p = film_case(1.13e-6, 0.87e-6, 0.0291, 2.3e4, 0, 0, -20 * L, 20 * L, n, ord, 0);
  p.curvature = c;
  return p;
}

static double *vec(long n) { return calloc((size_t)n + 1, sizeof(double)); }

/* max over cells of |p - exact cell average of p| for the profile of
 * amplitude A, width L on n cells; and max|exact|. */
static double rigid_pressure_error(long n, int ord, double A, double L, double *pmax)
{
  sl_params p = rigid_case(n, ord, L, SL_CURVATURE_FULL);
  sl_grid *g;
  sl_film *F = make_film(&p, &g);
  double *w = vec(n), *pr = vec(n), err = 0;
  for (long i = 0; i < n; i++)
    w[i] = tanh_avg(A, L, g->xmin + i * g->dx, g->xmin + (i + 1) * g->dx);
  sl_film_pressure(F, w, pr);
  *pmax = 0;
  for (long i = 0; i < n; i++) {
    /* the cell average of -gamma (s/sqrt(1 + s^2))' is the face difference
     * of its antiderivative, exactly */
    double sl = tanh_slope(A, L, g->xmin + i * g->dx),
           sr = tanh_slope(A, L, g->xmin + (i + 1) * g->dx);
    double ex = -p.gamma * (sr / sqrt(1 + sr * sr) - sl / sqrt(1 + sl * sl)) / g->dx;
    err = fmax(err, fabs(pr[i] - ex));
    *pmax = fmax(*pmax, fabs(ex));
  }
  free(w), free(pr);
  destroy_film(&F, &g);
  return err;
}

Test(curvature, rigid_pressure_is_the_exact_curvature_at_order_4)
{
  /* slope up to A/L = 1.7: far from small */
  double A = 0.6e-6, L = 0.35e-6, pm, e[3];
  long ns[3] = {200, 400, 800};
  for (int k = 0; k < 3; k++) e[k] = rigid_pressure_error(ns[k], 4, A, L, &pm);
  fprintf(stderr, "curvature: rigid pressure errors %.3g, %.3g, %.3g of max|p| (200, 400, 800)\n",
          e[0] / pm, e[1] / pm, e[2] / pm);
  for (int k = 0; k < 2; k++) {
    double q = log2(e[k] / e[k + 1]);
    cr_expect(q > 3.8 && q < 4.3, "order 4: observed %.3f (%g, %g)", q, e[k], e[k + 1]);
  }
  cr_expect(e[2] < 1e-4 * pm, "error %g against max|p| %g", e[2], pm);
  for (int k = 0; k < 2; k++) e[k] = rigid_pressure_error(ns[k + 1], 2, A, L, &pm);
  double q2 = log2(e[0] / e[1]);
  cr_expect(q2 > 1.9 && q2 < 2.2, "order 2: observed %.3f", q2);
}

/* p_full - p_small against (gamma/2) D(s^3) - (3 gamma/8) D(s^5) (the Taylor
 * series of phi), s the exact slope: what is left is O(s^7), plus the grid's
 * O(dx^4) of the nonlinear part. */
Test(curvature, small_slope_limit_and_its_coefficient)
{
  long n = 1024;
  double L = 0.35e-6, amps[2] = {0.02 * L, 0.04 * L}, r3[2], r5[2];
  for (int k = 0; k < 2; k++) {
    double A = amps[k];
    sl_params pf = rigid_case(n, 4, L, SL_CURVATURE_FULL),
              ps = rigid_case(n, 4, L, SL_CURVATURE_SMALL_SLOPE);
    sl_grid *g, *g2;
    sl_film *Ff = make_film(&pf, &g), *Fs = make_film(&ps, &g2);
    double *w = vec(n), *a = vec(n), *b = vec(n);
    for (long i = 0; i < n; i++)
      w[i] = tanh_avg(A, L, g->xmin + i * g->dx, g->xmin + (i + 1) * g->dx);
    sl_film_pressure(Ff, w, a);
    sl_film_pressure(Fs, w, b);
    double m3 = 0, m5 = 0, e3 = 0, e5 = 0;
    for (long i = 0; i < n; i++) {
      double sl = tanh_slope(A, L, g->xmin + i * g->dx),
             sr = tanh_slope(A, L, g->xmin + (i + 1) * g->dx);
      double t3 = 0.5 * pf.gamma * (pow(sr, 3) - pow(sl, 3)) / g->dx;
      double t5 = -0.375 * pf.gamma * (pow(sr, 5) - pow(sl, 5)) / g->dx;
      double d = a[i] - b[i];
      m3 = fmax(m3, fabs(t3));
      m5 = fmax(m5, fabs(t5));
      e3 = fmax(e3, fabs(d - t3));
      e5 = fmax(e5, fabs(d - t3 - t5));
    }
    r3[k] = e3 / m3; /* O(s^2): the next term */
    r5[k] = e5 / m5; /* small: the next term's coefficient is -3/8 */
    cr_expect(r5[k] < 0.05, "A/L = %g: the s^5 coefficient leaves %g of it", A / L, r5[k]);
    free(w), free(a), free(b);
    destroy_film(&Ff, &g);
    destroy_film(&Fs, &g2);
  }
  double q = log2(r3[1] / r3[0]);
  cr_expect(fabs(q - 2.0) < 0.05, "the remainder is O(slope^2): exponent %.3f", q);
}

/* A soft layer's film with the full curvature (order ord, n cells). */
static sl_params soft_case(long n, int ord, sl_drag drag)
{
  sl_params p = film_case(1.13e-6, 0.87e-6, 0.0291, 2.3e4, 1.37e5, 2.1e-6, -7e-6, 7e-6, n, ord, 0);
  p.drag = drag;
  p.curvature = SL_CURVATURE_FULL;
  return p;
}

/* The soft layer's surface (order 2: the outputs are the cell values
 * themselves) against its equations, written here: p = -gamma D phi(G w)
 * by the three-point face differences, delta = -C^-1 (k~(lambda_m)/mu) C p
 * with the paper's kernel, h - h0 = Delta + delta. */
Test(curvature, soft_surface_solves_its_equations)
{
  long n = 256;
  sl_params p = soft_case(n, 2, SL_DRAG_NONLINEAR);
  sl_grid *g;
  sl_film *F = make_film(&p, &g);
  double *D = vec(n), *h = vec(n), *dl = vec(n), *pr = vec(n), *P = vec(n), *kd = vec(n);
  for (long i = 0; i < n; i++) D[i] = 0.45e-6 * tanh((g->x[i] - X0) / 0.3e-6);
  sl_film_set_mean(D, n, 0.0);
  sl_film_fields(F, D, h, dl, NULL, pr, NULL);
  double h0 = sl_params_h0(&p), ep = 0, pm = 0, ed = 0, dm = 0, eh = 0, smax = 0;
  for (long i = 0; i < n; i++) {
    double wl = i > 0 ? h[i - 1] : h[0], wr = i < n - 1 ? h[i + 1] : h[n - 1];
    double sl = (h[i] - wl) / g->dx, sr = (wr - h[i]) / g->dx;
    double ex = -p.gamma * (sr / sqrt(1 + sr * sr) - sl / sqrt(1 + sl * sl)) / g->dx;
    ep = fmax(ep, fabs(pr[i] - ex));
    pm = fmax(pm, fabs(ex));
    eh = fmax(eh, fabs(h[i] - h0 - D[i] - dl[i]));
    smax = fmax(smax, fabs(sr));
  }
  cr_expect(smax > 0.5, "a steep surface: max slope %g", smax);
  sl_elastic *E = sl_film_elastic(F);
  sl_elastic_cos_coefficients(E, pr, P);
  P[0] = 0;
  for (long m = 1; m < n; m++) P[m] *= -sl_green_k(M_PI * m / (p.xmax - p.xmin), p.s0) / p.mu;
  sl_elastic_cos_series(E, P, kd);
  for (long i = 0; i < n; i++) {
    ed = fmax(ed, fabs(dl[i] - kd[i]));
    dm = fmax(dm, fabs(dl[i]));
  }
  cr_expect(dm > 0.05 * p.h2, "the layer deforms: max|delta| %g", dm);
  cr_expect(ep < 1e-9 * pm, "p = -gamma (phi(h'))': %g against %g", ep, pm);
  cr_expect(ed < 1e-9 * dm, "delta = -k p/mu: %g against %g", ed, dm);
  cr_expect(eh < 1e-12 * p.h2, "h - h0 = Delta + delta: %g", eh);
  free(D), free(h), free(dl), free(pr), free(P), free(kd);
  destroy_film(&F, &g);
}

/* The rigid limit of the soft solve: a very stiff layer gives the rigid
 * pressure. */
Test(curvature, stiff_layer_is_the_rigid_limit)
{
  long n = 256;
  sl_params ps = soft_case(n, 4, SL_DRAG_OFF), pr = ps;
  ps.mu = 1e13;
  pr.substrate = SL_SUBSTRATE_RIGID;
  pr.mu = pr.s0 = 0;
  sl_grid *g, *g2;
  sl_film *Fs = make_film(&ps, &g), *Fr = make_film(&pr, &g2);
  double *D = vec(n), *a = vec(n), *b = vec(n), e = 0, m = 0;
  for (long i = 0; i < n; i++) D[i] = 0.45e-6 * tanh((g->x[i] - X0) / 0.3e-6);
  sl_film_pressure(Fs, D, a);
  sl_film_pressure(Fr, D, b);
  for (long i = 0; i < n; i++) {
    e = fmax(e, fabs(a[i] - b[i]));
    m = fmax(m, fabs(b[i]));
  }
  cr_expect(e < 1e-6 * m, "stiff vs rigid: %g against %g", e, m);
  free(D), free(a), free(b);
  destroy_film(&Fs, &g);
  destroy_film(&Fr, &g2);
}

/* J v against a central difference of the right-hand side, rigid and soft,
 * every drag, both orders. */
Test(curvature, jtimes_matches_central_difference)
{
  const sl_drag drags[] = {SL_DRAG_NONLINEAR, SL_DRAG_LINEAR, SL_DRAG_OFF};
  for (int ord = 2; ord <= 4; ord += 2)
    for (int k = 0; k < 4; k++) {
      long n = 128;
      sl_params p = soft_case(n, ord, k < 3 ? drags[k] : SL_DRAG_OFF);
      if (k == 3) {
        p.substrate = SL_SUBSTRATE_RIGID;
        p.mu = p.s0 = 0;
      }
      sl_grid *g;
      sl_film *F = make_film(&p, &g);
      double *D = vec(n), *v = vec(n);
      for (long i = 0; i < n; i++) {
        D[i] = 0.45e-6 * tanh((g->x[i] - X0) / 0.4e-6);
        v[i] = 1e-8 * exp(-pow((g->x[i] + 0.2e-6) / 0.5e-6, 2));
      }
      sl_film_set_mean(D, n, 0.0);
      sl_film_set_mean(v, n, 0.0);
      double e = jtimes_vs_central_difference(F, D, v, n, 1e-3);
      cr_expect(e < 1e-6, "order %d case %d: |Jv - dq| = %.3g relative", ord, k, e);
      free(D), free(v);
      destroy_film(&F, &g);
    }
}

/* ---------------------------------------------------------------- runs */

/* A steep smooth step (max slope h2/(2 width) = 1.1) with the full
 * curvature, run to two times; the cell averages of h at both into h. */
static sl_params steep_run_case(long n, int soft)
{
  sl_params p =
      soft ? soft_case(n, 4, SL_DRAG_NONLINEAR) : rigid_case(n, 4, 0.4e-6, SL_CURVATURE_FULL);
  p.xmin = -8e-6;
  p.xmax = 8e-6;
  p.initial = SL_INITIAL_SMOOTH_STEP;
  p.width = 0.4e-6;
  p.x_step = X0;
  static const double t[2] = {0.05, 0.2};
  p.t_out = t;
  p.n_outputs = 2;
  p.rtol = 1e-10;
  p.rtol_auto = 0;
  p.atol = 1e-19;
  return p;
}

static void steep_run(const sl_params *p, double *h)
{
  sl_driver_opts o;
  memset(&o, 0, sizeof o);
  o.h_out = h;
  cr_assert_eq(sl_driver_run(p, &o, NULL), SL_OK, "%s", sl_error_message());
  for (size_t k = 0; k < p->n_outputs; k++) /* centre values back to averages */
    cr_assert_eq(sl_stencil_to_averages(4, h + k * p->cells, h + k * p->cells, p->cells), 0);
}

/* max over coarse cells and times of |R fine - coarse| (R: pair averages,
 * the exact coarse average of fine averages). */
static double restricted(const double *fine, const double *coarse, long nc, size_t nt)
{
  double m = 0;
  for (size_t k = 0; k < nt; k++)
    for (long i = 0; i < nc; i++)
      m = fmax(m, fabs(0.5 * (fine[k * 2 * nc + 2 * i] + fine[k * 2 * nc + 2 * i + 1]) -
                       coarse[k * nc + i]));
  return m;
}

static void run_order(int soft)
{
  long ns[3] = {128, 256, 512};
  double *h[3];
  for (int k = 0; k < 3; k++) {
    sl_params p = steep_run_case(ns[k], soft);
    h[k] = calloc(2 * ns[k], sizeof(double));
    steep_run(&p, h[k]);
  }
  double d1 = restricted(h[1], h[0], ns[0], 2), d2 = restricted(h[2], h[1], ns[1], 2);
  double q = log2(d1 / d2), h2 = steep_run_case(ns[0], soft).h2;
  fprintf(stderr, "curvature: %s run, |R h_2N - h_N| = %.3g, %.3g h2 (N = %ld, %ld): order %.2f\n",
          soft ? "soft" : "rigid", d1 / h2, d2 / h2, ns[0], ns[1], q);
  cr_expect(q > 3.5 && q < 4.6, "%s: observed order %.3f (%g, %g h2)", soft ? "soft" : "rigid", q,
            d1 / h2, d2 / h2);
  /* the run is not the small-slope one: the curvature changes h by far more
   * than the grid error */
  sl_params s = steep_run_case(ns[1], soft);
  s.curvature = SL_CURVATURE_SMALL_SLOPE;
  double *hs = calloc(2 * ns[1], sizeof(double)), dmax = 0;
  steep_run(&s, hs);
  for (long i = 0; i < 2 * ns[1]; i++) dmax = fmax(dmax, fabs(hs[i] - h[1][i]));
  fprintf(stderr, "curvature: %s run, full vs small_slope %.3g h2\n", soft ? "soft" : "rigid",
          dmax / h2);
  cr_expect(dmax > 1e3 * d2, "full vs small_slope %g h2, grid %g h2", dmax / h2, d2 / h2);
  for (int k = 0; k < 3; k++) free(h[k]);
  free(hs);
}

Test(curvature, rigid_run_converges_at_order_4, .timeout = 120) { run_order(0); }

Test(curvature, soft_run_converges_at_order_4, .timeout = 240) { run_order(1); }

/* Mass: the volume of a soft, steep run, every series row, to round-off. */
Test(curvature, run_conserves_mass, .timeout = 120)
{
  sl_params p = steep_run_case(256, 1);
  char *dir = make_tmpdir();
  run_params(&p, dir, 0, NULL);
  FILE *f = open_csv(dir, "series.csv");
  char line[4096];
  double v0 = NAN, e = 0;
  int rows = 0;
  while (fgets(line, sizeof line, f)) {
    char *c = line;
    for (int k = 0; k < 7; k++) c = strchr(c, ',') + 1; /* volume_m2: the 8th column */
    double v = strtod(c, NULL);
    if (rows++ == 0) v0 = v;
    e = fmax(e, fabs(v - v0));
  }
  fclose(f);
  cr_expect(rows == 3, "rows %d", rows);
  cr_expect(e < 1e-14 * v0, "volume drift %g of %g", e, v0);
  rm_tmpdir(dir);
}

/* The soft small-slope limit: to leading order the full curvature adds
 * N(w) = (gamma/2) D((G w)^3) to the small-slope pressure, and the layer
 * filters it, p_full - p_small = (I + A)^-1 N(w_small) + O(slope^4) (A: the
 * filter, symbol a_m = gamma sigma_m^2 k~(lambda_m)/mu at order 2; written
 * here from the paper's kernel).  The remainder is O(slope^2) relative. */
Test(curvature, soft_small_slope_limit_and_its_coefficient)
{
  long n = 256;
  double amps[2] = {0.02e-6, 0.04e-6}, rem[2];
  for (int k = 0; k < 2; k++) {
    sl_params pf = soft_case(n, 2, SL_DRAG_OFF), ps = pf;
    ps.curvature = SL_CURVATURE_SMALL_SLOPE;
    sl_grid *g, *g2;
    sl_film *Ff = make_film(&pf, &g), *Fs = make_film(&ps, &g2);
    double *D = vec(n), *pfv = vec(n), *psv = vec(n), *hs = vec(n), *N3 = vec(n), *C = vec(n);
    for (long i = 0; i < n; i++) D[i] = amps[k] * tanh((g->x[i] - X0) / 0.3e-6);
    sl_film_set_mean(D, n, 0.0);
    sl_film_fields(Ff, D, NULL, NULL, NULL, pfv, NULL);
    sl_film_fields(Fs, D, hs, NULL, NULL, psv, NULL);
    double qprev = 0;
    for (long j = 1; j <= n; j++) { /* N3 = (gamma/2) D (G w)^3, three-point */
      double s = j < n ? (hs[j] - hs[j - 1]) / g->dx : 0, q = 0.5 * pf.gamma * s * s * s;
      N3[j - 1] = (q - qprev) / g->dx;
      qprev = q;
    }
    sl_elastic *E = sl_film_elastic(Ff);
    sl_elastic_cos_coefficients(E, N3, C);
    for (long m = 1; m < n; m++) {
      double sg = 2 / g->dx * sin(M_PI * m / (2.0 * n)), lam = M_PI * m / (pf.xmax - pf.xmin);
      C[m] /= 1 + pf.gamma * sg * sg * sl_green_k(lam, pf.s0) / pf.mu;
    }
    sl_elastic_cos_series(E, C, N3);
    double e = 0, m = 0;
    for (long i = 0; i < n; i++) {
      e = fmax(e, fabs(pfv[i] - psv[i] - N3[i]));
      m = fmax(m, fabs(N3[i]));
    }
    rem[k] = e / m;
    cr_expect(rem[k] < 0.02, "amplitude %g: remainder %g of the leading term", amps[k], rem[k]);
    free(D), free(pfv), free(psv), free(hs), free(N3), free(C);
    destroy_film(&Ff, &g);
    destroy_film(&Fs, &g2);
  }
  double q = log2(rem[1] / rem[0]);
  fprintf(stderr, "curvature: soft small-slope remainder %.3g, %.3g: exponent %.2f\n", rem[0],
          rem[1], q);
  cr_expect(fabs(q - 2) < 0.1, "the remainder is O(slope^2): exponent %.3f", q);
}

/* A start from a surface height column on a soft layer: the thickness is
 * w + K F(w), so the surface of the run's first state is the column's (its
 * cell averages, which a rigid substrate's start takes as they are). */
Test(curvature, profile_start_keeps_the_surface)
{
  long n = 256;
  char *dir = make_tmpdir(), *csv = join(dir, "h.csv");
  FILE *f = fopen(csv, "w");
  cr_assert(f);
  fprintf(f, "x [um],h [um]\n");
  for (int i = 0; i <= 2800; i++) {
    double x = -7.0 + 0.005 * i;
    fprintf(f, "%.17g,%.17g\n", x, 1.565 + 0.435 * tanh((x - 0.137) / 0.3));
  }
  fclose(f);
  sl_params ps = soft_case(n, 2, SL_DRAG_OFF), pr = ps;
  ps.initial = pr.initial = SL_INITIAL_PROFILE;
  ps.initial_file = pr.initial_file = csv;
  pr.substrate = SL_SUBSTRATE_RIGID;
  pr.mu = pr.s0 = 0;
  sl_grid *g;
  cr_assert_eq(sl_grid_create(&g, n, ps.xmin, ps.xmax), 0);
  double *Ds = vec(n), *Dr = vec(n), *h = vec(n), t0;
  cr_assert_eq(sl_initial_state(&ps, g, Ds, &t0, NULL), SL_OK, "%s", sl_error_message());
  cr_assert_eq(sl_initial_state(&pr, g, Dr, &t0, NULL), SL_OK, "%s", sl_error_message());
  sl_grid *g2;
  sl_film *F = make_film(&ps, &g2);
  sl_film_fields(F, Ds, h, NULL, NULL, NULL, NULL);
  double e = 0, d = 0, h0 = sl_params_h0(&ps);
  for (long i = 0; i < n; i++) {
    e = fmax(e, fabs(h[i] - h0 - Dr[i]));
    d = fmax(d, fabs(Ds[i] - Dr[i]));
  }
  cr_expect(d > 1e-3 * ps.h2, "the layer deforms: thickness and surface differ by %g", d);
  cr_expect(e < 1e-9 * ps.h2, "surface of the start against the column: %g", e);
  free(Ds), free(Dr), free(h);
  destroy_film(&F, &g2);
  sl_grid_destroy(&g);
  free(csv);
  rm_tmpdir(dir);
}

/* A restart needs the same curvature; a result from before the key is
 * small_slope's. */
Test(curvature, restart_needs_the_same_curvature, .timeout = 60)
{
  char *dir = make_tmpdir();
  sl_params p = steep_run_case(64, 0);
  char *res = join(dir, "a");
  run_params(&p, res, 0, NULL);
  char *deck = join(dir, "r.deck");
  char text[2048];
  snprintf(text, sizeof text,
           "[film]\nh1 = 1.13 um\nh2 = 0.87 um\ngamma = 29.1 mN/m\neta = 2.3e4 Pa s\n"
           "[substrate]\ntype = rigid\n[model]\ncurvature = small_slope\n"
           "[initial]\nshape = restart\nfrom = %s\n[grid]\nxmin = -8 um\nxmax = 8 um\n"
           "cells = 64\n[time]\noutputs = 1 s\n",
           res);
  write_text(deck, text);
  int rc = sh(dir, "%s run %s -o %s/b -q", bin_path(), deck, dir);
  char *out = join(dir, "out.txt"), *msg = slurp(out);
  cr_expect_neq(rc, 0);
  cr_expect(msg && strstr(msg, "[model] curvature differs: the result has full"), "%s", msg);
  free(out), free(msg), free(deck), free(res);
  rm_tmpdir(dir);
}

/* The deck's warning for a sharp step on a layer with the full curvature
 * (docs/model.md §15), and none from a smooth step or the small slope. */
Test(curvature, sharp_step_on_a_layer_warns)
{
  sl_params p = soft_case(256, 4, SL_DRAG_NONLINEAR);
  static const double t[1] = {1.0};
  p.t_out = t;
  p.n_outputs = 1;
  p.deck_path = "x.deck";
  const char *what = "curvature = full from a sharp step";
  char *s = printed(sl_deck_warn, &p, NULL);
  cr_expect(strstr(s, what), "%s", s);
  free(s);
  sl_params q = p;
  q.initial = SL_INITIAL_SMOOTH_STEP;
  q.width = 0.3e-6;
  s = printed(sl_deck_warn, &q, NULL);
  cr_expect(!strstr(s, what), "%s", s);
  free(s);
  q = p;
  q.curvature = SL_CURVATURE_SMALL_SLOPE;
  s = printed(sl_deck_warn, &q, NULL);
  cr_expect(!strstr(s, what), "%s", s);
  free(s);
}

/* The sharp step's surface on a fine grid (docs/model.md §15, the sharp
 * step): thin_residual's film and layer (h1 = 20 nm, h2 = 400 nm, mu =
 * 25 kPa, s0 = 2 um, gamma = 30 mN/m) with dx = 1.2 nm, where the cliff's
 * face slopes reach ~100 and a whole Newton step overshoots (the solve
 * failed there before its steps were halved).  The surface against its
 * equations written here, as in soft_surface_solves_its_equations; and the
 * continuum limit's direction: the layer's share of the jump, int |delta|,
 * falls as the grid is refined (the continuum start has delta = 0). */
static double sharp_step_surface(long n, double *smax)
{
  sl_params p = film_case(20e-9, 400e-9, 0.030, 2.5e6, 2.5e4, 2e-6, -2.5e-6, 2.5e-6, n, 2, 1e-12);
  p.curvature = SL_CURVATURE_FULL;
  p.drag = SL_DRAG_OFF;
  sl_grid *g;
  sl_film *F = make_film(&p, &g);
  sl_elastic *E = sl_film_elastic(F);
  double *D = vec(n), *w = vec(n), *s = vec(n + 1), *pr = vec(n), *P = vec(n), *kd = vec(n);
  double dx = g->dx;
  for (long i = 0; i < n; i++) { /* exact cell averages of a step at X0 */
    double a = g->xmin + i * dx, b = a + dx;
    D[i] = b <= X0 ? -0.2e-6 : a >= X0 ? 0.2e-6 : 0.2e-6 * (a + b - 2 * X0) / dx;
  }
  int it = sl_elastic_curv_surface(E, D, w, s, pr, p.inner_tol, 50, 0);
  cr_assert(it > 0, "the surface solve converged on %ld cells", n);
  /* p = -gamma D phi(G w) and w = Delta - K p, K the paper's kernel */
  double ep = 0, pm = 0, er = 0, l1 = 0;
  *smax = 0;
  for (long i = 0; i < n; i++) {
    double sl = i > 0 ? (w[i] - w[i - 1]) / dx : 0, sr = i < n - 1 ? (w[i + 1] - w[i]) / dx : 0;
    double ex = -p.gamma * (sr / sqrt(1 + sr * sr) - sl / sqrt(1 + sl * sl)) / dx;
    ep = fmax(ep, fabs(pr[i] - ex));
    pm = fmax(pm, fabs(ex));
    *smax = fmax(*smax, fabs(sr));
  }
  sl_elastic_cos_coefficients(E, pr, P);
  P[0] = 0;
  for (long m = 1; m < n; m++) P[m] *= -sl_green_k(M_PI * m / (p.xmax - p.xmin), p.s0) / p.mu;
  sl_elastic_cos_series(E, P, kd); /* delta = -K p */
  for (long i = 0; i < n; i++) {
    er = fmax(er, fabs(w[i] - D[i] - kd[i]));
    l1 += fabs(kd[i]) * dx;
  }
  cr_expect(ep < 1e-9 * pm, "%ld cells: p = -gamma (phi(h'))': %g against %g", n, ep, pm);
  cr_expect(er < 1e-9 * p.h2, "%ld cells: w = Delta - K p to %g m", n, er);
  free(D), free(w), free(s), free(pr), free(P), free(kd);
  destroy_film(&F, &g);
  return l1;
}

Test(curvature, sharp_step_surface_on_a_fine_grid)
{
  double s1, s2, l1 = sharp_step_surface(2048, &s1), l2 = sharp_step_surface(4096, &s2);
  fprintf(stderr, "curvature: sharp step, max slope %.3g, %.3g; int|delta| %.4g, %.4g nm um\n", s1,
          s2, l1 * 1e15, l2 * 1e15);
  cr_expect(s2 > 50, "a grid-scale cliff: max slope %g", s2);
  cr_expect(l2 < l1, "the layer's share falls under refinement: %g, %g", l1, l2);
}
