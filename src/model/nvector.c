/*
 * nvector.c - optimised serial N_Vector kernels (see sl_nvector.h).
 *
 * Each function mirrors the SUNDIALS 6.4 serial implementation of the same
 * op (nvector_serial.c), minus its special-casing, which only exists to save
 * flops that an optimising compiler saves anyway.
 */
#include "sl_nvector.h"

#include <math.h>

#define LEN(v) NV_LENGTH_S(v)
#define DAT(v) NV_DATA_S(v)

static void linearsum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)
{
  const realtype *xd = DAT(x), *yd = DAT(y);
  realtype *zd = DAT(z);
  sunindextype n = LEN(x);
  for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}

static void vconst(realtype c, N_Vector z)
{
  realtype *zd = DAT(z);
  sunindextype n = LEN(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z)
{
  const realtype *xd = DAT(x), *yd = DAT(y);
  realtype *zd = DAT(z);
  sunindextype n = LEN(x);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}

static void vdiv(N_Vector x, N_Vector y, N_Vector z)
{
  const realtype *xd = DAT(x), *yd = DAT(y);
  realtype *zd = DAT(z);
  sunindextype n = LEN(x);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}

static void scale(realtype c, N_Vector x, N_Vector z)
{
  const realtype *xd = DAT(x);
  realtype *zd = DAT(z);
  sunindextype n = LEN(x);
  for (sunindextype i = 0; i < n; i++) zd[i] = c * xd[i];
}

static void vabs(N_Vector x, N_Vector z)
{
  const realtype *xd = DAT(x);
  realtype *zd = DAT(z);
  sunindextype n = LEN(x);
  for (sunindextype i = 0; i < n; i++) zd[i] = fabs(xd[i]);
}

static void inv(N_Vector x, N_Vector z)
{
  const realtype *xd = DAT(x);
  realtype *zd = DAT(z);
  sunindextype n = LEN(x);
  for (sunindextype i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}

static void addconst(N_Vector x, realtype b, N_Vector z)
{
  const realtype *xd = DAT(x);
  realtype *zd = DAT(z);
  sunindextype n = LEN(x);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + b;
}

static realtype dotprod(N_Vector x, N_Vector y)
{
  const realtype *xd = DAT(x), *yd = DAT(y);
  sunindextype n = LEN(x);
  realtype s = 0.0;
  for (sunindextype i = 0; i < n; i++) s += xd[i] * yd[i];
  return s;
}

static realtype maxnorm(N_Vector x)
{
  const realtype *xd = DAT(x);
  sunindextype n = LEN(x);
  realtype m = 0.0;
  for (sunindextype i = 0; i < n; i++) m = fmax(m, fabs(xd[i]));
  return m;
}

static realtype wsqrsum(N_Vector x, N_Vector w)
{
  const realtype *xd = DAT(x), *wd = DAT(w);
  sunindextype n = LEN(x);
  realtype s = 0.0;
  for (sunindextype i = 0; i < n; i++) {
    realtype p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

static realtype wsqrsummask(N_Vector x, N_Vector w, N_Vector id)
{
  const realtype *xd = DAT(x), *wd = DAT(w), *idd = DAT(id);
  sunindextype n = LEN(x);
  realtype s = 0.0;
  for (sunindextype i = 0; i < n; i++) {
    realtype p = idd[i] > 0.0 ? xd[i] * wd[i] : 0.0;
    s += p * p;
  }
  return s;
}

static realtype wrmsnorm(N_Vector x, N_Vector w) { return sqrt(wsqrsum(x, w) / (realtype)LEN(x)); }

static realtype wrmsnormmask(N_Vector x, N_Vector w, N_Vector id)
{
  return sqrt(wsqrsummask(x, w, id) / (realtype)LEN(x));
}

static realtype wl2norm(N_Vector x, N_Vector w) { return sqrt(wsqrsum(x, w)); }

static realtype vmin(N_Vector x)
{
  const realtype *xd = DAT(x);
  sunindextype n = LEN(x);
  realtype m = xd[0];
  for (sunindextype i = 1; i < n; i++) m = fmin(m, xd[i]);
  return m;
}

static realtype l1norm(N_Vector x)
{
  const realtype *xd = DAT(x);
  sunindextype n = LEN(x);
  realtype s = 0.0;
  for (sunindextype i = 0; i < n; i++) s += fabs(xd[i]);
  return s;
}

static void compare(realtype c, N_Vector x, N_Vector z)
{
  const realtype *xd = DAT(x);
  realtype *zd = DAT(z);
  sunindextype n = LEN(x);
  for (sunindextype i = 0; i < n; i++) zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

static booleantype invtest(N_Vector x, N_Vector z)
{
  const realtype *xd = DAT(x);
  realtype *zd = DAT(z);
  sunindextype n = LEN(x);
  booleantype ok = SUNTRUE;
  for (sunindextype i = 0; i < n; i++) {
    if (xd[i] == 0.0)
      ok = SUNFALSE;
    else
      zd[i] = 1.0 / xd[i];
  }
  return ok;
}

static int linearcombination(int nv, realtype *c, N_Vector *X, N_Vector z)
{
  realtype *zd = DAT(z);
  sunindextype n = LEN(z);
  /* z may be X[0] (SUNDIALS allows it): accumulate in place from X[0]. */
  const realtype *x0 = DAT(X[0]);
  for (sunindextype i = 0; i < n; i++) zd[i] = c[0] * x0[i];
  for (int k = 1; k < nv; k++) {
    const realtype *xk = DAT(X[k]);
    realtype ck = c[k];
    for (sunindextype i = 0; i < n; i++) zd[i] += ck * xk[i];
  }
  return 0;
}

static int scaleaddmulti(int nv, realtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
  const realtype *xd = DAT(x);
  sunindextype n = LEN(x);
  for (int k = 0; k < nv; k++) {
    const realtype *yd = DAT(Y[k]);
    realtype *zd = DAT(Z[k]);
    realtype ak = a[k];
    for (sunindextype i = 0; i < n; i++) zd[i] = ak * xd[i] + yd[i];
  }
  return 0;
}

static int dotprodmulti(int nv, N_Vector x, N_Vector *Y, realtype *d)
{
  for (int k = 0; k < nv; k++) d[k] = dotprod(x, Y[k]);
  return 0;
}

void sl_nvector_optimize(N_Vector v)
{
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linearsum;
  o->nvconst = vconst;
  o->nvprod = prod;
  o->nvdiv = vdiv;
  o->nvscale = scale;
  o->nvabs = vabs;
  o->nvinv = inv;
  o->nvaddconst = addconst;
  o->nvdotprod = dotprod;
  o->nvmaxnorm = maxnorm;
  o->nvwrmsnorm = wrmsnorm;
  o->nvwrmsnormmask = wrmsnormmask;
  o->nvmin = vmin;
  o->nvwl2norm = wl2norm;
  o->nvl1norm = l1norm;
  o->nvcompare = compare;
  o->nvinvtest = invtest;
  o->nvlinearcombination = linearcombination;
  o->nvscaleaddmulti = scaleaddmulti;
  o->nvdotprodmulti = dotprodmulti;
  o->nvdotprodlocal = dotprod;
  o->nvmaxnormlocal = maxnorm;
  o->nvminlocal = vmin;
  o->nvl1normlocal = l1norm;
  o->nvinvtestlocal = invtest;
  o->nvwsqrsumlocal = wsqrsum;
  o->nvwsqrsummasklocal = wsqrsummask;
}
