/*
 * result_csv.h - private to result.c and result_csv.c: the line-level
 * readers of profiles.csv and series.csv.
 */
#ifndef RESULT_CSV_H
#define RESULT_CSV_H

/* strtod with the end pointer; an underflow (a subnormal or zero written as
 * such) is a number, an overflow is not.  0, or -1 when s holds no number. */
int result_number(const char *s, char **end, double *v);

/* Six comma-separated numbers into v, nothing else.  Returns 0 or -(field
 * number). */
int result_parse_row(char *s, double *v);

/* The number of fields of a CSV line (without its end of line). */
int result_count_fields(const char *s);

/* The ncol fields of line into v (an empty field is NaN); 0, or the 1-based
 * number of the first that is neither a number nor empty. */
int result_series_fields(char *line, int ncol, double *v);

#endif
