/*
 * film.c - fluxes and right-hand side of the lubrication-elastic equation.
 *
 *   dDelta/dt + d/dx [ -(H^3/(3 eta)) dp/dx + H du_s/dt ] = 0,  H = h0 + Delta
 *
 * Finite volumes: cell i spans faces i and i+1.  Face j (1..N-1) joins cells
 * j-1 and j; the capillary flux there is -mob_j (p_j - p_{j-1})/dx with
 *   mob_j = (H_{j-1}^3 + H_j^3)/(6 eta)    (nonlinear; h0^3/(3 eta) if linear),
 * which is positive whenever both thicknesses are.  The end faces carry no
 * flux (dh/dx = d3h/dx3 = 0), so sum(dDelta/dt) dx = 0 up to round-off.
 * The drag term's face thickness is H_f = h0 + (Delta_{j-1} + Delta_j)/2.
 * Because u_s is an instantaneous linear function of Delta, the drag term
 * contains dDelta/dt and the system is M dDelta/dt = f; M is solved in
 * cosine space (sl_elastic_mass_solve).  With [model] wall_shear = nonlinear
 * the pressure is implicit (sl_elastic_shear_pressure) and M is solved by
 * sl_elastic_shear_mass_solve; J v is then the exact directional derivative
 * (docs/model.md §13).  That is [grid] order = 2.  Order 4 (docs/model.md
 * §9, sl_stencil.h) has the 4-point face gradient of p, the mobility
 * H_f^3/(3 eta) and drag thickness of the 4-point face value H_f, and the
 * 5-point Laplacian; the state stays cell averages, the outputs of
 * sl_film_fields are centre values; the wall shear's face values of Delta
 * and of the rates are 4-point too (docs/model.md §13).  With [model]
 * curvature = full the pressure is -gamma D phi(G w) of the surface
 * w = h - h0 (sl_curvature.h), implicit on a soft layer
 * (sl_elastic_curv_surface), the drag's rate a GMRES solve
 * (sl_elastic_curv_rate) and J v the exact directional derivative
 * (docs/model.md §15).  Units: SI.
 */
#include "film_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sl_curvature.h"
#include "sl_error.h"
#include "sl_stencil.h"
#include "sl_mem.h"

int sl_film_create(sl_film **F, const sl_params *p, const sl_grid *g)
{
  sl_film *f = calloc(1, sizeof *f);
  if (!f) SL_ERROR(SL_ERR_NOMEM, "out of memory for the film model");
  f->p = p;
  f->g = g;
  f->n = g->n;
  f->h0 = sl_params_h0(p);
  f->dx = g->dx;
  f->mob0 = f->h0 * f->h0 * f->h0 / (3.0 * p->eta);
  f->nonlinear_mob = p->mobility == SL_MOBILITY_NONLINEAR;
  f->ieta = 1.0 / p->eta;
  f->i2eta = 1.0 / (2.0 * p->eta);
  f->i3eta = 1.0 / (3.0 * p->eta);
  f->order = p->order == 4 ? 4 : 2;
  f->drag = p->substrate == SL_SUBSTRATE_RIGID ? SL_DRAG_OFF : p->drag;
  f->shear = p->substrate == SL_SUBSTRATE_RIGID ? SL_WALL_SHEAR_OFF : p->wall_shear;
  f->pc = calloc((size_t)f->n, sizeof(double));
  f->f = malloc((size_t)f->n * sizeof(double));
  f->dH = calloc((size_t)f->n + 1, sizeof(double));
  f->pv = f->pc; /* one array: the RHS and J v never overlap (film_internal.h) */
  double **faces[] = {&f->gp, &f->usdot, &f->gpr, &f->gpdj, &f->yfj,
                      &f->xs, &f->gps,   &f->gpv, &f->dHj};
  size_t nfaces = sizeof faces / sizeof faces[0];
  /* dHj last: only the wall shear's and the full curvature's J v keep it */
  if (f->shear != SL_WALL_SHEAR_NONLINEAR && p->curvature != SL_CURVATURE_FULL) nfaces--;
  int ok = f->pc && f->f && f->dH;
  for (size_t k = 0; k < nfaces; k++)
    ok = ok && (*faces[k] = calloc((size_t)f->n + 1, sizeof(double)));
  if (!ok) {
    sl_film_destroy(&f);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for the film model (%ld cells)", g->n);
  }
  if (f->shear == SL_WALL_SHEAR_NONLINEAR && f->drag != SL_DRAG_OFF) {
    f->shD = malloc((size_t)f->n * sizeof(double));
    f->shY = malloc((size_t)f->n * sizeof(double));
    if (!f->shD || !f->shY) {
      sl_film_destroy(&f);
      SL_ERROR(SL_ERR_NOMEM, "out of memory for the film model (%ld cells)", g->n);
    }
  }
  if (p->substrate == SL_SUBSTRATE_ELASTIC) {
    int rc = sl_elastic_create(&f->E, p, g, NULL);
    if (rc < 0) {
      sl_film_destroy(&f);
      return rc;
    }
  }
  f->curv = p->curvature == SL_CURVATURE_FULL;
  if (f->curv) {
    double **cf[] = {&f->cs, &f->csj, &f->cw, &f->czj, &f->cg, &f->cwv};
    for (size_t k = 0; k < sizeof cf / sizeof cf[0]; k++)
      if (!(*cf[k] = calloc((size_t)f->n + 1, sizeof(double)))) {
        sl_film_destroy(&f);
        SL_ERROR(SL_ERR_NOMEM, "out of memory for the full curvature (%ld cells)", g->n);
      }
  }
  *F = f;
  return SL_OK;
}

sl_film_counters sl_film_get_counters(const sl_film *F)
{
  return (sl_film_counters){F->inner_iters, F->inner_fails, F->recoverable};
}

sl_elastic *sl_film_elastic(const sl_film *F) { return F->E; }

sl_wall_shear sl_film_wall_shear(const sl_film *F) { return F->shear; }

void sl_film_set_time(sl_film *F, double t)
{
  if (F->shear == SL_WALL_SHEAR_NONLINEAR && F->E) sl_elastic_shear_set_time(F->E, t);
}

void sl_film_destroy(sl_film **F)
{
  if (!F || !*F) return;
  sl_elastic_destroy(&(*F)->E);
  SL_FREE_ALL((*F)->pc, (*F)->f, (*F)->dH, (*F)->gp, (*F)->usdot, (*F)->dHj, (*F)->gpr, (*F)->gpdj,
              (*F)->yfj, (*F)->xs, (*F)->gps, (*F)->gpv, (*F)->cs, (*F)->csj, (*F)->cw, (*F)->czj,
              (*F)->cg, (*F)->cwv, (*F)->shD, (*F)->shY, *F);
  *F = NULL;
}

void sl_film_set_mean(double *v, long n, double target)
{
  double d = target - sl_film_mean(v, n);
  for (long i = 0; i < n; i++) v[i] += d;
}

void sl_film_pressure_stencil(const sl_film *F, const double *v, double *p)
{
  long n = F->n;
  if (F->order == 4) {
    sl_stencil_laplacian(4, v, p, n, F->dx);
    for (long i = 0; i < n; i++) p[i] *= -F->p->gamma;
    return;
  }
  double c = -F->p->gamma / (F->dx * F->dx);
  p[0] = c * (v[1] - v[0]);
  for (long i = 1; i < n - 1; i++) p[i] = c * (v[i - 1] - 2.0 * v[i] + v[i + 1]);
  p[n - 1] = c * (v[n - 2] - v[n - 1]);
}

/* The face value of cell data v at face j (1..N-1) for the film's order
 * (sl_stencil.h). */
/* The full curvature's J v inner solves: relative tolerance (a looser one
 * makes J v nonlinear in v, as with the wall shear, docs/model.md §13). */
#define CURV_JV_TOL 1e-10

static inline double face_value(const sl_film *F, const double *v, long j)
{
  return F->order == 4 ? sl_stencil_face_value4(v, j, F->n) : 0.5 * (v[j - 1] + v[j]);
}

/* dH <- face thickness excess over h0 (face_value of Delta), faces 1..N-1. */
static void face_excess(const sl_film *F, const double *Delta, double *dH)
{
  for (long j = 1; j < F->n; j++) dH[j] = face_value(F, Delta, j);
}

/* Fourth order: the face thickness H_f = h0 + face_value4(Delta), the
 * mobility H_f^3/(3 eta) (the point value at the face).  Its 4-point
 * interpolation has negative weights, so at an unresolved dip (a cell
 * thinner than 1/7 of its neighbours' mean) it could reach 0 or below and
 * the mobility would change sign; it is kept >= half the thinner
 * neighbour, a bound a resolved profile never reaches (there H_f is within
 * O(dx^2 H'') of the neighbours' mean).  fv: Delta's face value at face j;
 * *g: 0, or 1 (2) when the bound of the left (right) cell is used. */
static inline double guarded_thickness4(const sl_film *F, const double *Delta, long j, double fv,
                                        signed char *g)
{
  double Hl = F->h0 + Delta[j - 1], Hr = F->h0 + Delta[j];
  double H = F->h0 + fv;
  double lo = 0.5 * fmin(Hl, Hr);
  *g = 0;
  if (H < lo) {
    H = lo;
    *g = Hl <= Hr ? 1 : 2;
  }
  return H;
}

/* guarded_thickness4 with the face value formed here (flux4 has its own). */
static inline double face_thickness4(const sl_film *F, const double *Delta, long j, signed char *g)
{
  return guarded_thickness4(F, Delta, j, sl_stencil_face_value4(Delta, j, F->n), g);
}

/* Counts an inner solve that took it iterations (it < 0: it failed); 1 when
 * it failed, so that the caller returns CVODE's recoverable failure. */
static int inner_failed(sl_film *F, int it)
{
  if (it < 0) {
    F->inner_fails++;
    return 1;
  }
  F->inner_iters += it;
  return 0;
}

/* The state's pressure with the nonlinear wall shear (F->dH set from
 * Delta) and, if gps is not NULL, its screened gradient at the faces;
 * returns the solve's iterations or -1. */
static int shear_pressure(sl_film *F, const double *Delta, double *p, double *gps)
{
  face_excess(F, Delta, F->dH);
  int it = sl_elastic_shear_pressure(F->E, Delta, F->dH, NULL, p, gps, F->p->inner_tol, 200);
  if (it > 0) F->inner_iters += it;
  return it;
}

/* shear_pressure started from the last RHS's solution (sl_elastic_shear_pressure_warm):
 * for the RHS and the face coefficients, whose states are close. */
static int shear_pressure_warm(sl_film *F, const double *Delta, double *p, double *gps)
{
  face_excess(F, Delta, F->dH);
  int it = sl_elastic_shear_pressure_warm(F->E, Delta, F->dH, p, gps, F->p->inner_tol, 200);
  if (it > 0) F->inner_iters += it;
  return it;
}

/* The full curvature's pressure p of the state Delta (docs/model.md §15),
 * its face slopes into slope and, on a soft layer, the surface into F->cw;
 * returns the inner iterations (>= 1; 1 when rigid) or -1 if the surface's
 * Newton solve failed. */
static int curv_pressure(sl_film *F, const double *Delta, double *p, double *slope)
{
  if (!F->E) {
    sl_curvature_slopes(F->order, Delta, F->n, F->dx, slope);
    sl_curvature_pressure(slope, F->n, F->dx, F->p->gamma, p);
    return 1;
  }
  int it = sl_elastic_curv_surface(F->E, Delta, F->cw, slope, p, F->p->inner_tol, 50, 1);
  if (it > 0) F->inner_iters += it;
  return it;
}

void sl_film_pressure(sl_film *F, const double *Delta, double *p)
{
  if (F->curv) /* a failed solve leaves its last iterate */
    curv_pressure(F, Delta, p, F->cs);
  else if (F->shear == SL_WALL_SHEAR_NONLINEAR) /* a failed solve leaves its last iterate */
    shear_pressure(F, Delta, p, F->gps);
  else if (F->E)
    sl_elastic_pressure(F->E, Delta, p);
  else /* rigid: no transforms */
    sl_film_pressure_stencil(F, Delta, p);
}

/* sl_film_face_mob (film_internal.h), inlined into the flux divergence: by
 * the reciprocals of 3 eta and eta (2 eta at order 2), no divisions, so
 * that forming the coefficients in every J v costs little more than reading
 * them (the same values to 1 ulp). */
static inline double face_mob(const sl_film *F, long j, double *dml, double *dmr,
                              signed char *guard)
{
  *guard = 0;
  *dmr = 0.0;
  if (!F->nonlinear_mob) {
    *dml = 0.0;
    return F->mob0;
  }
  if (F->order == 4) {
    double H = face_thickness4(F, F->fs, j, guard);
    *dml = H * H * F->ieta;
    return H * H * H * F->i3eta;
  }
  double Hl = F->h0 + F->fs[j - 1], Hr = F->h0 + F->fs[j];
  *dml = Hl * Hl * F->i2eta;
  *dmr = Hr * Hr * F->i2eta;
  return sl_film_mob(Hl, Hr, F->p->eta);
}

double sl_film_face_mob(const sl_film *F, long j, double *dml, double *dmr, signed char *guard)
{
  return face_mob(F, j, dml, dmr, guard);
}

/* The 4-point face value and gradient at face j, mirrored at the ends (mir)
 * or, inside, without the mirror's index tests: the same arithmetic. */
static inline double fv4(const double *v, long j, long n, int mir)
{
  return mir ? sl_stencil_face_value4(v, j, n) : sl_stencil_face_value4_in(v, j);
}

static inline double fg4(const double *v, long j, long n, double dx, int mir)
{
  return mir ? sl_stencil_face_grad4(v, j, n, dx) : sl_stencil_face_diff4_in(v, j) / (12.0 * dx);
}

/* The order-4 flux of J v at face j (sl_film_flux_divergence), the
 * mobility, its derivative and the guard formed from F->fs as face_mob does;
 * dHo (or NULL) receives the state's face excess, as face_excess would. */
static inline double flux4(const sl_film *F, const double *v, const double *pv, const double *usdot,
                           long j, int mir, double *dHo)
{
  long n = F->n;
  double mob = F->mob0, dml = 0.0;
  signed char g = 0;
  if (F->nonlinear_mob || dHo) {
    const double *D = F->fs;
    double fs = fv4(D, j, n, mir);
    if (dHo) dHo[j] = fs;
    if (F->nonlinear_mob) {
      double H = guarded_thickness4(F, D, j, fs, &g);
      dml = H * H * F->ieta;
      mob = H * H * H * F->i3eta;
    }
  }
  double fvv = fv4(v, j, n, mir);
  double dHf = g ? 0.5 * v[g == 1 ? j - 1 : j] : fvv; /* H_f's weights, or the guard's 1/2 */
  double q = mob * fg4(pv, j, n, F->dx, mir) + dml * dHf * F->gp[j];
  if (usdot) q -= fvv * usdot[j];
  return q;
}

/* sl_film_flux_divergence, and at order 4 (dHo not NULL) the state's face
 * excess into dHo on the way. */
static void flux_divergence(const sl_film *F, const double *v, const double *pv,
                            const double *usdot, double *out, double *dHo)
{
  long n = F->n;
  double dx = F->dx, qprev = 0.0, dml, dmr;
  signed char g;
  if (F->order == 4) {
    for (long j = 1; j < n; j++) {
      double q = j < 2 || j > n - 2 ? flux4(F, v, pv, usdot, j, 1, dHo)
                                    : flux4(F, v, pv, usdot, j, 0, dHo);
      out[j - 1] = (q - qprev) / dx;
      qprev = q;
    }
    out[n - 1] = -qprev / dx;
    return;
  }
  for (long j = 1; j < n; j++) {
    double mob = face_mob(F, j, &dml, &dmr, &g);
    double q = mob * (pv[j] - pv[j - 1]) / dx + (dml * v[j - 1] + dmr * v[j]) * F->gp[j];
    if (usdot) q -= 0.5 * (v[j - 1] + v[j]) * usdot[j];
    out[j - 1] = (q - qprev) / dx;
    qprev = q;
  }
  out[n - 1] = -qprev / dx;
  if (dHo) face_excess(F, F->fs, dHo);
}

void sl_film_flux_divergence(const sl_film *F, const double *v, const double *pv,
                             const double *usdot, double *out)
{
  flux_divergence(F, v, pv, usdot, out, NULL);
}

int sl_film_rhs(sl_film *F, const double *Delta, double *dDelta)
{
  long n = F->n;
  double h0 = F->h0, idx2 = 1.0 / (F->dx * F->dx), eta = F->p->eta;
  for (long i = 0; i < n; i++) {
    double H = h0 + Delta[i];
    if (!(H > 0.0) || !isfinite(H)) { /* NaN fails H > 0 too */
      F->recoverable++;
      return 1;
    }
  }
  double *p = F->pc;
  int shear = F->shear == SL_WALL_SHEAR_NONLINEAR;
  F->shear_ok = 0;
  if (shear) {
    if (shear_pressure_warm(F, Delta, p, F->gpr) < 0) {
      F->inner_fails++;
      F->recoverable++;
      return 1;
    }
  } else if (F->curv) {
    if (curv_pressure(F, Delta, p, F->cs) < 0) {
      F->inner_fails++;
      F->recoverable++;
      return 1;
    }
  } else
    sl_film_pressure(F, Delta, p);
  /* order 2: q_j = mob_j (p_j - p_{j-1}); f_i = (q_{i+1} - q_i)/dx^2.  f
   * is dDelta itself where the drag is off or its plain mass solve takes f
   * in place (it reads f once, before it writes dDelta); the wall shear's
   * and the full curvature's solves read f again, so they keep F->f. */
  double *f = F->drag == SL_DRAG_OFF || (!shear && !F->curv) ? dDelta : F->f;
  double qprev = 0.0;
  if (F->order == 4) { /* q_j = mob_j G4 p, as a flux (dx folded in below) */
    double idx = 1.0 / F->dx;
    for (long j = 1; j < n; j++) {
      double mob = F->mob0;
      if (F->nonlinear_mob) {
        signed char g;
        double H = face_thickness4(F, Delta, j, &g);
        mob = H * H * H / (3.0 * eta);
      }
      double q = mob * sl_stencil_face_grad4(p, j, n, F->dx);
      f[j - 1] = (q - qprev) * idx;
      qprev = q;
    }
    f[n - 1] = -qprev * idx;
  } else {
    for (long j = 1; j < n; j++) {
      double mob = F->nonlinear_mob ? sl_film_mob(h0 + Delta[j - 1], h0 + Delta[j], eta) : F->mob0;
      double q = mob * (p[j] - p[j - 1]);
      f[j - 1] = (q - qprev) * idx2;
      qprev = q;
    }
    f[n - 1] = -qprev * idx2;
  }

  if (F->drag != SL_DRAG_OFF) {
    const double *dH = NULL;
    if (F->drag == SL_DRAG_NONLINEAR) {
      face_excess(F, Delta, F->dH);
      dH = F->dH;
    }
    int it = shear     ? sl_elastic_shear_mass_solve_warm(F->E, f, dH, F->dH, F->gpr, dDelta,
                                                          F->p->inner_tol, 200)
             : F->curv ? sl_elastic_curv_rate(F->E, F->cs, dH, f, NULL, dDelta, NULL,
                                              F->p->inner_tol, 200)
                       : sl_elastic_mass_solve_warm(F->E, f, dH, dDelta, F->p->inner_tol, 200);
    if (inner_failed(F, it)) {
      F->recoverable++;
      return 1;
    }
  }
  for (long i = 0; i < n; i++)
    if (!isfinite(dDelta[i])) {
      F->recoverable++;
      return 1;
    }
  sl_film_set_mean(dDelta, n, 0.0); /* mass: see sl_film_set_mean */
  if (F->shD) {
    memcpy(F->shD, Delta, (size_t)n * sizeof(double));
    memcpy(F->shY, dDelta, (size_t)n * sizeof(double));
    F->shear_ok = 1;
  }
  return 0;
}

void sl_film_faces(sl_film *F, const double *Delta)
{
  long n = F->n;
  double dx = F->dx;
  double *p = F->pc;
  if (F->shear == SL_WALL_SHEAR_NONLINEAR && !F->curv)
    shear_pressure_warm(F, Delta, p, F->gps); /* a failed solve leaves its last iterate */
  else
    sl_film_pressure(F, Delta, p);
  F->fs = Delta; /* the mobility and its derivatives: sl_film_face_mob */
  if (F->order == 4) {
    for (long j = 1; j < n; j++) F->gp[j] = sl_stencil_face_grad4(p, j, n, dx);
    return;
  }
  for (long j = 1; j < n; j++) F->gp[j] = (p[j] - p[j - 1]) / dx;
}

/* The full curvature's jtsetup (docs/model.md §15): the state's slopes and,
 * with a drag, its surface rate z = T^-1 dDelta, pdot = F'(w) z and (nonlinear
 * drag) the u_s rate S pdot at the faces. */
static void curv_jtsetup(sl_film *F, const double *Delta, const double *dDelta)
{
  long n = F->n;
  memcpy(F->csj, F->cs, ((size_t)n + 1) * sizeof(double)); /* sl_film_faces' pressure */
  if (!F->E || F->drag == SL_DRAG_OFF) return;
  int it = sl_elastic_curv_tangent(F->E, F->csj, dDelta, F->czj, CURV_JV_TOL, 200);
  if (it > 0) F->inner_iters += it; /* a failure only makes J v less exact */
  if (F->drag == SL_DRAG_NONLINEAR) {
    face_excess(F, Delta, F->dHj);
    sl_curvature_dpressure(F->order, F->csj, F->czj, n, F->dx, F->p->gamma, F->cg);
    sl_elastic_curv_us(F->E, F->cg, NULL, F->usdot);
  }
}

/* J v with the full curvature: the exact directional derivative (docs/model.md
 * §15), its inner solves to CURV_JV_TOL. */
static int curv_jtimes(sl_film *F, const double *v, double *Jv)
{
  long n = F->n;
  int nl_drag = F->drag == SL_DRAG_NONLINEAR;
  const double *wv = v;
  if (F->E) { /* w_v = T^-1 v */
    int it = sl_elastic_curv_tangent(F->E, F->csj, v, F->cwv, CURV_JV_TOL, 200);
    if (inner_failed(F, it)) return 1;
    wv = F->cwv;
  }
  sl_curvature_dpressure(F->order, F->csj, wv, n, F->dx, F->p->gamma, F->pv);
  sl_film_flux_divergence(F, v, F->pv, nl_drag && F->E ? F->usdot : NULL, Jv);
  if (F->E && F->drag != SL_DRAG_OFF) {
    sl_curvature_d2pressure(F->order, F->csj, wv, F->czj, n, F->dx, F->p->gamma, F->cg);
    int it = sl_elastic_curv_rate(F->E, F->csj, nl_drag ? F->dHj : NULL, Jv, F->cg, Jv, NULL,
                                  CURV_JV_TOL, 200);
    if (inner_failed(F, it)) return 1;
  }
  sl_film_set_mean(Jv, n, 0.0);
  return 0;
}

void sl_film_jtsetup(sl_film *F, const double *Delta, const double *dDelta)
{
  sl_film_faces(F, Delta);
  if (F->curv) {
    curv_jtsetup(F, Delta, dDelta);
    return;
  }
  if (F->shear == SL_WALL_SHEAR_NONLINEAR) face_excess(F, Delta, F->dHj);
  /* without the wall shear J v forms the face excess from F->fs itself */
  if (F->drag != SL_DRAG_OFF && F->shear == SL_WALL_SHEAR_NONLINEAR) {
    /* The rates at the state that J v needs: u_s and the pressure's (its
     * screened gradient), and dDelta/dt at the faces.  F->gps: the state's
     * screened pressure gradient, from sl_film_faces. */
    size_t sz = (size_t)F->n * sizeof(double);
    if (F->shear_ok && !memcmp(Delta, F->shD, sz) && !memcmp(dDelta, F->shY, sz))
      /* the RHS at this state: its mass solve found the pressure rate */
      sl_elastic_shear_us_rate_from_mass(F->E, dDelta, F->dHj, F->gps, F->usdot, F->gpdj);
    else {
      int it = sl_elastic_shear_us_rate(F->E, dDelta, F->dHj, F->gps, F->usdot, F->gpdj, 1e-8, 200);
      if (it > 0) F->inner_iters += it; /* a failure only makes J v less exact */
    }
    face_excess(F, dDelta, F->yfj);
  } else if (F->drag == SL_DRAG_NONLINEAR)
    sl_elastic_us_faces(F->E, dDelta, F->usdot);
}

int sl_film_jtimes(sl_film *F, const double *v, double *Jv)
{
  if (F->curv) return curv_jtimes(F, v, Jv);
  long n = F->n;
  int nl_drag = F->drag == SL_DRAG_NONLINEAR, shear = F->shear == SL_WALL_SHEAR_NONLINEAR;
  if (shear) {           /* the linearised implicit pressure: src = v_f (G p_s)_state */
    double *src = F->dH; /* free here: the RHS refills it */
    for (long j = 1; j < n; j++) src[j] = face_value(F, v, j) * F->gps[j];
    int it = sl_elastic_shear_pressure(F->E, v, F->dHj, src, F->pv, F->gpv, 1e-6, 200);
    if (inner_failed(F, it)) return 1;
  } else
    sl_film_pressure(F, v, F->pv);
  /* the jtsetup state's face excess: the wall shear's kept copy, else F->dH
   * (free in this J v: the RHS refills it) formed from that state by the
   * flux divergence on its way */
  double *dHo = shear || !nl_drag ? NULL : F->dH;
  const double *dHj = dHo ? dHo : F->dHj;
  flux_divergence(F, v, F->pv, nl_drag ? F->usdot : NULL, Jv, dHo);
  if (F->drag != SL_DRAG_OFF) {
    double *xs = NULL;
    if (shear) { /* the tau1 rate's own derivative: y_f G pv_s + v_f G pdot_s */
      xs = F->xs;
      for (long j = 1; j < n; j++) xs[j] = F->yfj[j] * F->gpv[j] + face_value(F, v, j) * F->gpdj[j];
    }
    int it = shear ? sl_elastic_shear_mass_solve(F->E, Jv, nl_drag ? F->dHj : NULL, F->dHj, F->gps,
                                                 xs, Jv, 1e-6, 200)
                   : sl_elastic_mass_solve(F->E, Jv, nl_drag ? dHj : NULL, Jv, 1e-2, 200);
    if (inner_failed(F, it)) return 1;
  }
  sl_film_set_mean(Jv, n, 0.0);
  return 0;
}

void sl_film_fields(sl_film *F, const double *Delta, double *h, double *delta, double *us,
                    double *p, double *thick)
{
  long n = F->n;
  double h0 = F->h0;
  if (F->curv) { /* converged by the RHS at this state */
    double *pp = p ? p : F->pv;
    curv_pressure(F, Delta, pp, F->cs);
    for (long i = 0; i < n; i++) {
      double w = F->E ? F->cw[i] : Delta[i];
      if (h) h[i] = h0 + w;
      if (delta) delta[i] = w - Delta[i];
    }
    if (us && F->E)
      sl_elastic_curv_us(F->E, pp, us, NULL);
    else if (us)
      for (long i = 0; i < n; i++) us[i] = 0.0;
  } else if (F->shear == SL_WALL_SHEAR_NONLINEAR) {
    double *pp = p ? p : F->pv;
    shear_pressure(F, Delta, pp, NULL); /* converged by the RHS at this state */
    sl_elastic_shear_fields(F->E, Delta, h, delta, us, NULL);
    if (h)
      for (long i = 0; i < n; i++) h[i] += h0;
  } else if (F->E) {
    sl_elastic_fields(F->E, Delta, h, delta, us, p);
    if (h)
      for (long i = 0; i < n; i++) h[i] += h0;
  } else {
    if (h)
      for (long i = 0; i < n; i++) h[i] = h0 + Delta[i];
    for (long i = 0; i < n; i++) {
      if (delta) delta[i] = 0.0;
      if (us) us[i] = 0.0;
    }
    if (p) sl_film_pressure(F, Delta, p);
  }
  if (thick)
    for (long i = 0; i < n; i++) thick[i] = h0 + Delta[i];
  /* The state is cell averages; the outputs are values at the centres
   * (u_s, a sine series, with odd mirrors). */
  double *out[] = {h, delta, p, thick};
  for (size_t k = 0; k < sizeof out / sizeof out[0]; k++)
    if (out[k]) sl_stencil_to_points(F->order, out[k], out[k], n);
  if (us) sl_stencil_to_points_odd(F->order, us, us, n);
}
