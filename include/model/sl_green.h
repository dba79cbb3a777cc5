/*
 * sl_green.h - Fourier transforms of the elastic layer's Green's functions.
 *
 * Convention (docs/model.md §4): f~(lambda) = (1/sqrt(2 pi)) int f(x) e^{i lambda x} dx,
 * delta~ = -k~ p~ / mu and u_s~ = -k_s~ p~ / mu for an incompressible layer of
 * thickness s0 bonded to a rigid wafer, with a shear-free top surface.
 * With q = lambda s0:
 *   k~(lambda)     = (1/(2 lambda)) (sinh q cosh q - q) / (cosh^2 q + q^2)   (even, > 0)
 *   i k_s~(lambda) = lambda s0^2 / (2 (cosh^2 q + q^2))                      (odd, real)
 *   T~(lambda)     = (sinh 2q + 2q) / (2 lambda (cosh 2q + 2 q^2 + 1))      (even, > 0)
 * (T~: tangential displacement under a tangential line load, docs/model.md §11.)
 * All are evaluated at |q| in overflow-safe forms (exp(-2q) scaling for q >= 1,
 * series for small q) and the parity restored.  Units: m (k~, T~) and m (i k_s~).
 * Valid for any finite lambda (including 0) and s0 > 0.
 */
#ifndef SL_GREEN_H
#define SL_GREEN_H

double sl_green_k(double lambda, double s0);
double sl_green_iks(double lambda, double s0);
double sl_green_t(double lambda, double s0);

/* The compressible layer (docs/model.md §4, "A compressible layer"): the same
 * three responses of a layer of Poisson's ratio nu in [0, 1/2], plane strain,
 * bonded to the rigid wafer, normalised by mu as above.  With
 * kappa = 3 - 4 nu, q = lambda s0 and D = 2 kappa cosh 2q + 1 + kappa^2 + 4 q^2:
 *   lambda k~     = (kappa + 1)(kappa sinh 2q - 2q)/(2 D)    (even, > 0)
 *   lambda i k_s~ = (2 q^2 - kappa (kappa - 1) sinh^2 q)/D   (odd; < 0 at large q for nu < 1/2)
 *   lambda T~     = (kappa + 1)(kappa sinh 2q + 2q)/(2 D)    (even, > 0)
 * sl_green_layer evaluates these forms for every nu (nu = 1/2 included), in
 * the overflow-safe way of green.c; the *_nu functions are the ones the code
 * uses: at nu == 0.5 exactly they return sl_green_k, _iks, _t (the paper's,
 * to the bit), otherwise sl_green_layer's.  Any finite lambda, s0 > 0; nu
 * outside [0, 1/2] is the caller's error (the deck refuses it). */
void sl_green_layer(double lambda, double s0, double nu, double *k, double *iks, double *t);
double sl_green_k_nu(double lambda, double s0, double nu);
double sl_green_iks_nu(double lambda, double s0, double nu);
double sl_green_t_nu(double lambda, double s0, double nu);

/* The screened amplitude of the linear wall shear, S = x P for a pressure
 * mode P (docs/model.md §13): x(X) = X/(1 + X^4), X = lambda h0 (odd).  The
 * lubrication wall shear is S = X P; it holds for X << 1 (x = X to O(X^5))
 * and grows without bound beyond, where lubrication itself fails (a deep
 * liquid screens the solid: the Stokes amplitude decays like 2 X e^-X).
 * Unscreened, the t = 0 step's u_s diverges like h0 h2/dx. */
double sl_green_shear_amplitude(double X);

/* The same amplitude with the screening form ([model] shear_screening, sl_params.h):
 * SL_SHEAR_SCREEN_QUARTIC is sl_green_shear_amplitude; QUADRATIC X/(1 + X^2) (x = X to
 * O(X^3)); STOKES the Stokes solution's r1(X) = X cosh X/(cosh^2 X + X^2) (X to O(X^3)). */
double sl_green_shear_screened(double X, int form);

/* The pair a pressure mode sees when the liquid's linear wall shear
 * S = x P loads the surface too (docs/model.md §11, §13): with the shear
 * amplitude x (signed; lambda h0 in the lubrication limit, screened as
 * sl_green_shear_amplitude(lambda h0) by the code) and the shear-free k~, i k_s~, T~ at lambda,
 *   k_eff = k~ + x (i k_s~),   i k_s,eff = i k_s~ + x T~
 * (even and odd in lambda, as k~ and i k_s~). */
static inline void sl_green_shear_pair(double x, double k, double iks, double t, double *keff,
                                       double *iks_eff)
{
  *keff = k + x * iks;
  *iks_eff = iks + x * t;
}

#endif
