/*
 * sl_compare.h - compare the profiles of two output directories.
 *
 * Each directory is a result as sl_output.h writes it: summary.json (status,
 * scale_m, parameters.h2_m, grid.cells, output_times_s are read), profiles.csv
 * (header t_s,x_m,h_m,delta_m,us_m,p_Pa; one row per cell centre per output
 * time, the rows of one time together) and series.csv (its t_s column).
 * Used to check a run against another run or against the linear solution
 * written on the same grid.
 */
#ifndef SL_COMPARE_H
#define SL_COMPARE_H

#include <stdio.h>

typedef enum { SL_COMPARE_TABLE = 0, SL_COMPARE_CSV = 1 } sl_compare_format;

typedef struct {
  double tol;               /* allowed max |dh| and max |d delta|, in units of the scale, >= 0 */
  sl_compare_format format; /* SL_COMPARE_TABLE or SL_COMPARE_CSV */
  int allow_incomplete;     /* 1: accept a summary.json status other than "ok" */
  double scale_m;           /* > 0: the length (m) differences are measured in;
                               0: the runs' scale_m (summary.json), which A
                               and B must then share ("h2" when it is their h2) */
} sl_compare_opts;

/* Compare dir_a and dir_b at every output time both contain (equal t_s to
 * 1e-12 relative).  Prints to out (may be NULL) in o->format:
 *   SL_COMPARE_TABLE: a header comment, one row per shared time (t_s, max |dh|
 *     and rms dh in units of the scale and in m, the same for delta), then the
 *     verdict line "# N shared output times t > 0 (and t = 0); largest
 *     difference X h2: within|OVER (tolerance T h2)";
 *   SL_COMPARE_CSV: the header t_s,max_dh_h2,rms_dh_h2,max_ddelta_h2,rms_ddelta_h2
 *     ("_scale" for "_h2" when o->scale_m > 0), one row per shared time (t_s
 *     with %.17g, the differences with %.9e), nothing else.
 * Returns 0 when every max difference is <= o->tol, 1 when one is not, and a
 * negative sl_status with an SL_ERROR message naming the file when the
 * comparison cannot be made:
 *   SL_ERR_USAGE: a directory is not a whole result (sl_result_open: a file
 *     missing, unparsable or truncated, a NaN, profiles.csv, series.csv and
 *     summary.json disagreeing, status "running", or a status other than "ok"
 *     without o->allow_incomplete): the message plot, field and collect give
 *     for the same fault;
 *   SL_ERR_IO: a file that cannot be read, or out not written;
 *   SL_ERR_INVALID: the grids differ ("A has 2048 cells on [-2e-05, 2e-05] m,
 *     B has ..."), scale_m differs or is missing and o->scale_m is 0, no shared
 *     output time t > 0 (t = 0 is the initial condition and does not count),
 *     or a bad argument;
 *   SL_ERR_NOMEM.
 * A refusal prints nothing (a failed write may leave part of the output). */
int sl_compare_dirs(const char *dir_a, const char *dir_b, const sl_compare_opts *o, FILE *out);

/* The error of a run against a finer run of itself, by compare's one rule
 * (compare.c, restrict_finer): both results' h as cell averages (an order-4
 * result's point values turned back, by its summary.json grid.order), the
 * reference's r fine cells averaged on each of A's cells (r >= 1 whole, the
 * same domain, the grids nested).  Over every output time of A (t > 0, and
 * t = 0 too with with_t0), each of which the reference must hold: the max
 * and rms of |hA - href| in units of scale_m, where and when the max is. */
typedef struct {
  double max, rms; /* in units of scale_m */
  double t_at_max_s, x_at_max_m;
  long ntimes; /* output times compared */
  long ratio;  /* r: the reference's cells per cell of A */
} sl_compare_error;

/* SL_OK and *e; the errors of sl_compare_dirs (SL_ERR_USAGE: not a whole
 * result, sl_result's message), SL_ERR_INVALID (grids that do not nest, an
 * output time missing from the reference, a NaN, no output time), or
 * SL_ERR_NOMEM. */
int sl_compare_finer(const char *dir_a, const char *dir_ref, double scale_m, int with_t0,
                     sl_compare_error *e);

/* A length for --scale, read as a deck length is (sl_deck_parse_quantity: a
 * number and any UDUNITS-2 length unit that is a pure multiple of m, e.g.
 * "120nm", "0.12 micrometer", "1200 angstrom"), and > 0.  SL_OK and *m in
 * metres, or SL_ERR_USAGE with a message naming --scale and quoting text
 * (*m untouched); SL_ERR_LIB without the unit database, SL_ERR_NOMEM. */
int sl_compare_parse_length(const char *text, double *m);

#endif
