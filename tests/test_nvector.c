/* Every replaced N_Vector operation against SUNDIALS' own serial one. */
#include <criterion/criterion.h>
#include <math.h>
#include <sundials/sundials_context.h>

#include "sl_nvector.h"

#define N 1013

static SUNContext ctx;
static N_Vector xa, ya, za, wa, xb, yb, zb, wb; /* a: library ops, b: ours */

static void fill(N_Vector v, double seed)
{
  double *d = N_VGetArrayPointer(v);
  for (int i = 0; i < N; i++) d[i] = sin(seed * (i + 1) * (i + 3)) * (1 + 0.01 * i);
}

static void setup(void)
{
  cr_assert_eq(SUNContext_Create(NULL, &ctx), 0);
  N_Vector base = N_VNew_Serial(N, ctx);
  sl_nvector_optimize(base);
  xb = N_VClone(base);
  yb = N_VClone(base);
  zb = N_VClone(base);
  wb = N_VClone(base);
  N_VDestroy(base);
  xa = N_VNew_Serial(N, ctx);
  ya = N_VClone(xa);
  za = N_VClone(xa);
  wa = N_VClone(xa);
  fill(xa, 0.37);
  fill(xb, 0.37);
  fill(ya, 1.91);
  fill(yb, 1.91);
  fill(wa, 2.63);
  fill(wb, 2.63);
  cr_assert(xa->ops->nvlinearsum != xb->ops->nvlinearsum, "clones must inherit the replaced table");
}

static void teardown(void)
{
  N_Vector v[] = {xa, ya, za, wa, xb, yb, zb, wb};
  for (int i = 0; i < 8; i++) N_VDestroy(v[i]);
  SUNContext_Free(&ctx);
}

static void same(N_Vector a, N_Vector b, const char *op)
{
  double *p = N_VGetArrayPointer(a), *q = N_VGetArrayPointer(b);
  for (int i = 0; i < N; i++)
    cr_assert(p[i] == q[i] || fabs(p[i] - q[i]) <= 1e-15 * fabs(p[i]), "%s at %d: %.17g vs %.17g",
              op, i, p[i], q[i]);
}

static void close_to(double a, double b, const char *op)
{
  cr_assert(fabs(a - b) <= 1e-13 * fabs(a), "%s: %.17g vs %.17g", op, a, b);
}

TestSuite(nvector, .init = setup, .fini = teardown);

Test(nvector, elementwise_ops)
{
  N_VLinearSum(0.37, xa, -2.1, ya, za);
  N_VLinearSum(0.37, xb, -2.1, yb, zb);
  same(za, zb, "linearsum");
  N_VLinearSum(1.0, xa, -1.0, ya, za);
  N_VLinearSum(1.0, xb, -1.0, yb, zb);
  same(za, zb, "linearsum(1,-1)");
  N_VProd(xa, ya, za);
  N_VProd(xb, yb, zb);
  same(za, zb, "prod");
  N_VDiv(xa, ya, za);
  N_VDiv(xb, yb, zb);
  same(za, zb, "div");
  N_VScale(-3.3, xa, za);
  N_VScale(-3.3, xb, zb);
  same(za, zb, "scale");
  N_VAbs(xa, za);
  N_VAbs(xb, zb);
  same(za, zb, "abs");
  N_VInv(xa, za);
  N_VInv(xb, zb);
  same(za, zb, "inv");
  N_VAddConst(xa, 0.77, za);
  N_VAddConst(xb, 0.77, zb);
  same(za, zb, "addconst");
  N_VConst(4.25, za);
  N_VConst(4.25, zb);
  same(za, zb, "const");
  N_VCompare(0.5, xa, za);
  N_VCompare(0.5, xb, zb);
  same(za, zb, "compare");
  cr_assert_eq(N_VInvTest(xa, za), N_VInvTest(xb, zb));
  same(za, zb, "invtest");
  N_VGetArrayPointer(xa)[7] = N_VGetArrayPointer(xb)[7] = 0.0;
  cr_assert_eq(N_VInvTest(xa, za), SUNFALSE);
  cr_assert_eq(N_VInvTest(xb, zb), SUNFALSE);
}

Test(nvector, reductions)
{
  close_to(N_VDotProd(xa, ya), N_VDotProd(xb, yb), "dotprod");
  close_to(N_VMaxNorm(xa), N_VMaxNorm(xb), "maxnorm");
  close_to(N_VWrmsNorm(xa, wa), N_VWrmsNorm(xb, wb), "wrmsnorm");
  close_to(N_VWrmsNormMask(xa, wa, ya), N_VWrmsNormMask(xb, wb, yb), "wrmsnormmask");
  close_to(N_VMin(xa), N_VMin(xb), "min");
  close_to(N_VWL2Norm(xa, wa), N_VWL2Norm(xb, wb), "wl2norm");
  close_to(N_VL1Norm(xa), N_VL1Norm(xb), "l1norm");
  close_to(N_VDotProdLocal(xa, ya), N_VDotProdLocal(xb, yb), "dotprodlocal");
  close_to(N_VWSqrSumLocal(xa, wa), N_VWSqrSumLocal(xb, wb), "wsqrsumlocal");
  close_to(N_VWSqrSumMaskLocal(xa, wa, ya), N_VWSqrSumMaskLocal(xb, wb, yb), "wsqrsummasklocal");
}

Test(nvector, fused_ops)
{
  realtype c[3] = {0.3, -1.7, 2.2}, da[3], db[3];
  N_Vector Xa[3] = {xa, ya, wa}, Xb[3] = {xb, yb, wb};
  N_VEnableFusedOps_Serial(xa, SUNTRUE); /* the library's fused kernels */
  N_VEnableFusedOps_Serial(za, SUNTRUE);
  cr_assert_eq(N_VLinearCombination(3, c, Xa, za), 0);
  cr_assert_eq(N_VLinearCombination(3, c, Xb, zb), 0);
  same(za, zb, "linearcombination");
  cr_assert_eq(N_VDotProdMulti(3, xa, Xa, da), 0);
  cr_assert_eq(N_VDotProdMulti(3, xb, Xb, db), 0);
  for (int k = 0; k < 3; k++) close_to(da[k], db[k], "dotprodmulti");
  /* z = X[0] in place, as SUNDIALS allows */
  N_VScale(1.0, xa, za);
  N_VScale(1.0, xb, zb);
  N_Vector Za[2] = {za, ya}, Zb[2] = {zb, yb};
  cr_assert_eq(N_VLinearCombination(2, c, Za, za), 0);
  cr_assert_eq(N_VLinearCombination(2, c, Zb, zb), 0);
  same(za, zb, "linearcombination in place");
  N_Vector Ya[2] = {ya, wa}, Yb[2] = {yb, wb};
  N_Vector Wa[2] = {za, wa}, Wb[2] = {zb, wb};
  cr_assert_eq(N_VScaleAddMulti(2, c, xa, Ya, Wa), 0);
  cr_assert_eq(N_VScaleAddMulti(2, c, xb, Yb, Wb), 0);
  same(za, zb, "scaleaddmulti");
  same(wa, wb, "scaleaddmulti");
}
