/*
 * sl_field.h - the displacement field inside the elastic layer (docs/model.md
 * §4, "The field inside the layer"), from the surface loads of a result.
 *
 * Coordinates and signs: x along the film as everywhere; z is the DEPTH below
 * the undeformed solid surface, z = 0 at the surface, z = s0 at the wafer.
 * ux is positive along +x and uz positive UP (like delta_m), so at z = 0
 * (ux, uz) = (u_s, delta) and at z = s0 both vanish (bonded).  In these
 * coordinates incompressibility reads d ux/dx = d uz/dz (the divergence
 * d ux/dx + d uz/dZ with the upward Z = -z).
 *
 * Mode by mode, for a normal load P cos(lambda x) (a pressure, pushing down)
 * and a tangential traction S sin(lambda x) (on the solid, along +x):
 *   uz(x, z) = -(kzp P + kzs S)/mu  cos(lambda x)
 *   ux(x, z) = +(kxp P + kxs S)/mu  sin(lambda x)
 * with the four transfer functions of sl_field_transfer (m).  At z = 0 they
 * are k~, i k_s~, i k_s~, T~ of sl_green.h; at z = s0 all four are 0.
 * Units: SI.
 */
#ifndef SL_FIELD_H
#define SL_FIELD_H

#include <stdio.h>

#include "sl_grid.h"
#include "sl_params.h"

/* The transfer functions of one mode at one depth, m. */
typedef struct sl_field_tf {
  double kzp, kzs; /* uz per normal / tangential load */
  double kxp, kxs; /* ux per normal / tangential load */
} sl_field_tf;

/* Transfer functions of the mode lambda >= 0 (1/m) at depth z (0 <= z <= s0,
 * clamped) of a layer of thickness s0 > 0.  Overflow-safe for any finite
 * lambda s0 (every hyperbolic scaled by exp(-lambda s0)); lambda = 0 gives 0
 * (a uniform pressure does not deform an incompressible bonded layer, and
 * sin(0 x) carries no traction). */
sl_field_tf sl_field_transfer(double lambda, double s0, double z);

/* The same for a layer of Poisson's ratio nu in [0, 1/2] (docs/model.md §4,
 * "A compressible layer"): sl_field_transfer itself at nu == 0.5; for
 * nu < 1/2 the compressible solution, whose surface values are
 * sl_green_layer's and whose lambda = 0 mode is the Winkler column
 * kzp = (s0 - z)(1 - 2 nu)/(2 (1 - nu)) (a uniform pressure compresses it).
 * Not divergence-free for nu < 1/2: div u = (1 - 2 nu)(sigma_xx + sigma_zz)/(2 mu). */
sl_field_tf sl_field_transfer_nu(double lambda, double s0, double nu, double z);

typedef struct sl_field sl_field;

/* The field operator on grid g for the elastic substrate of p (mu, s0).
 * Fails with SL_ERR_USAGE on a rigid substrate (no field to compute),
 * SL_ERR_NOMEM, SL_ERR_LIB (FFTW). */
int sl_field_create(sl_field **F, const sl_params *p, const sl_grid *g);
void sl_field_destroy(sl_field **F);

/* Set the surface loads: p, the pressure at the N cell centres (Pa, pushing
 * down on the solid), expanded in the solver's cosine series (sl_elastic.h);
 * S, NULL (no tangential load, the paper's model) or the N sine coefficients
 * S_m (Pa) of the tangential traction tau(x) = 2 sum_{m>=1} S_m
 * sin(lambda_m (x - xmin)) (S[0] ignored). */
void sl_field_set_load(sl_field *F, const double *p, const double *S);

/* Set the surface loads of a solver state as the solver forms them
 * (docs/model.md §13), for the operator's p->wall_shear:
 *   off:       the pressure p alone (sl_field_set_load(F, p, NULL));
 *   linear:    tau = -h0 G p_s, S_m = x(sigma_m h0) P_m (sl_green.h);
 *   nonlinear: tau = -(h0 + dH) G p_s with the pressure re-solved from the
 *              thickness excess Delta as the run solved it
 *              (sl_elastic_shear_pressure to the deck's [solver] inner_tol,
 *              at most 200 iterations; p is not read).
 * p: the pressure at the N cell centres (Pa); Delta: the thickness excess
 * h - delta - h0 (m, N values; read only for nonlinear, may be NULL
 * otherwise).  Fails with SL_ERR_SOLVER when the implicit pressure does not
 * converge, SL_ERR_INVALID on a missing argument. */
int sl_field_set_state(sl_field *F, const double *Delta, const double *p);

/* ux, uz (m) at the N cell centres at depth z (m), for the loads last set. */
void sl_field_at_depth(sl_field *F, double z, double *ux, double *uz);

/* modal = 1: the loads are those of a result of `softlevel linear` (the
 * wall shear's factor in lambda_m h0 rather than sigma_m h0). */
void sl_field_set_modal(sl_field *F, int modal);

/* What `softlevel field` does. */
typedef struct sl_field_opts {
  int has_time;         /* 1: only the output time time_s */
  double time_s;        /* s; must equal an output time to 1e-9 relative */
  long nz;              /* depth intervals: nz + 1 depths z_j = j s0/nz, >= 1 */
  const char *csv_path; /* NULL: DIR/field.csv */
  int png;              /* 1: also the map FILE.png (FILE without .csv) via gnuplot */
  int all;              /* 1: every output time; 0: the last (or time_s) only */
} sl_field_opts;

/* The size guard of sl_field_write: the CSV is refused before anything is
 * computed when (output times) x (nz + 1) x (cells) rows of at most
 * SL_FIELD_ROW_BYTES (five %.17g numbers of at most 24 bytes, their commas
 * and the newline) would exceed SL_FIELD_MAX_BYTES (4 GB; the two depth
 * arrays are then at most 4 GB x 16 / 125 = 512 MB). */
#define SL_FIELD_ROW_BYTES 125
#define SL_FIELD_MAX_BYTES 4e9

/* Read the result in dir: deck.ini, and the whole result as sl_result_open
 * checks it (the rules compare applies; "failed" and "interrupted" give the
 * output times completed, "running" is refused); deck.ini must agree with
 * summary.json (film, substrate, grid, the wall shear and liquid model,
 * inner_tol: an edited deck.ini is refused naming both values).  Then load
 * the surface with each output time's state (sl_field_set_state: the
 * pressure p_Pa and, with [model] wall_shear, the liquid's shear traction;
 * the thickness excess is h_m - delta_m - h0), write the field at every
 * output time (or at o->time_s) as CSV t_s,x_m,z_m,ux_m,uz_m (rows grouped by
 * time, then depth, then x; %.17g), and the PNG map (|u| in colour, arrows
 * (ux, uz)) of the time given, or of the last output time, through the
 * gnuplot module (sl_gnuplot.h: no name reaches gnuplot).  The CSV is written
 * under a unique temporary name (mkstemp) next to it and renamed into place
 * when complete; SIGXFSZ is ignored meanwhile, so a file size limit is a
 * write error (EFBIG) and the temporary is removed.  log (may be NULL)
 * receives one line per file written (control characters escaped).
 * Fails with SL_ERR_USAGE before anything is written when -o (or the map
 * next to it) is a directory, dir is not a whole result (sl_result_open's
 * message), deck.ini disagrees with summary.json or profiles.csv with the
 * deck's grid, the substrate is rigid, time_s is not an output time (the
 * message lists them), or the CSV would exceed the size guard; SL_ERR_DECK
 * when deck.ini does not load; SL_ERR_SOLVER when the implicit pressure of
 * the nonlinear wall shear does not converge; SL_ERR_IO when a file cannot be
 * written or gnuplot fails (the CSV is then already in place). */
int sl_field_write(const char *dir, const sl_field_opts *o, FILE *log);

#endif
