/*
 * sl_compare.h - compare the profiles of two output directories.
 *
 * Each directory holds profiles.csv (header t_s,x_m,h_m,delta_m,us_m,p_Pa;
 * one row per cell centre per output time, the rows of one time together)
 * and deck.ini (the effective deck; h2 is read from its [film] section,
 * "h2 = <number> m").  Used to check a run against another run or against
 * the linear solution written on the same grid.
 */
#ifndef SL_COMPARE_H
#define SL_COMPARE_H

#include <stdio.h>

/* Compare dir_a and dir_b at every output time both contain (equal t_s to
 * 1e-12 relative).  Prints to out (may be NULL) one table row per shared
 * time: t_s, max |dh| and rms dh in units of h2 (h2 from dir_a/deck.ini) and
 * in m, and the same for delta; then a verdict line.
 * Returns 0 when every max |dh| and max |d delta| is <= tol_h2 (in units of
 * h2), 1 when one is not (or is NaN), and a negative sl_status with an
 * SL_ERROR message when a directory or file is missing or malformed
 * (SL_ERR_IO), when the grids differ or no time is shared (SL_ERR_INVALID;
 * the message says how: "A has 2048 cells on [-2e-05, 2e-05] m, B has ..."),
 * or on allocation failure. */
int sl_compare_dirs(const char *dir_a, const char *dir_b, double tol_h2, FILE *out);

typedef enum { SL_COMPARE_TABLE = 0, SL_COMPARE_CSV = 1 } sl_compare_format;

/* As sl_compare_dirs, with the output format chosen: SL_COMPARE_TABLE is the
 * table above; SL_COMPARE_CSV prints the header
 *   t_s,max_dh_h2,rms_dh_h2,max_ddelta_h2,rms_ddelta_h2
 * then one row per shared time (t_s with %.17g, the differences in units of
 * h2 with %.9e) and no comment or verdict line, so that a script can read it
 * as it is.  Same return values; SL_ERR_INVALID for an unknown format. */
int sl_compare_dirs_fmt(const char *dir_a, const char *dir_b, double tol_h2,
                        sl_compare_format fmt, FILE *out);

#endif
