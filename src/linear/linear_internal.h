/*
 * linear_internal.h - what the files of src/linear/ share and nobody else
 * needs: the Stokes layer's hyperbolic ratios (linear_kernels.c owns them), which
 * linear.c and linear_viscous.c use, and the lubrication kernel pair.
 */
#ifndef LINEAR_INTERNAL_H
#define LINEAR_INTERNAL_H

#include "sl_params.h"

/* The Stokes-elastic kernels at one wavenumber (docs/model.md §5, §14), with
 * X = |lambda| h0, Bh = cosh^2 X + X^2, each ratio in its overflow-safe form:
 * k2~, i ks2~ (m; i ks2~ odd in lambda, both 0 on a rigid substrate), A/B =
 * c1 = (ch sh - X)/Bh, C/B (m), r1 = X ch/Bh, r2 = (ch + X sh)/Bh,
 * c2 = X^2/Bh, c3 = (ch sh + X)/Bh (the last five even, dimensionless). */
typedef struct {
  double k2, iks2, aob, cob, r1, r2, c2, c3;
} stokes_k;

stokes_k sl_linear_stokes_kernels(const sl_params *p, double h0, double lambda);

/* The lubrication model's kernel pair k~, i ks~ (m) at l >= 0 (1/m), or with
 * the wall shear k_eff, i k_s,eff (docs/model.md §11, §13). */
void sl_linear_lub_pair(const sl_params *p, double l, double *k, double *iks);

#endif
