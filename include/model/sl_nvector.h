/*
 * sl_nvector.h - optimised kernels for SUNDIALS' serial N_Vector.
 *
 * Debian 12's libsundials (6.4.1) is compiled without optimisation (its
 * N_VLinearSum_Serial spills every variable to the stack: objdump shows it),
 * and a profile of the default deck put 35 % of the run in those vector
 * kernels.  SUNDIALS lets a program replace entries of a vector's operation
 * table, and clones inherit the table, so this module installs plain C loops
 * (compiled with the project's flags) for the operations CVODE and SPGMR
 * use.  The semantics are SUNDIALS' own, op by op; the tests compare every
 * replaced op against the library's.
 */
#ifndef SL_NVECTOR_H
#define SL_NVECTOR_H

#include <nvector/nvector_serial.h>

/* Replace the operations of serial vector v (and so of every clone made from
 * it afterwards).  Also enables the fused operations, with our kernels. */
void sl_nvector_optimize(N_Vector v);

#endif
