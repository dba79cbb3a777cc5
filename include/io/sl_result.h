/*
 * sl_result.h - a result directory read back and checked as a whole: the one
 * reader of what sl_output.h writes (summary.json, profiles.csv and
 * series.csv), used by compare, plot, field, restart and collect, so that
 * one fault gets one message and one status whichever command meets it.
 * profiles.csv is read whole, or block by block in constant memory
 * (SL_RESULT_STREAM, for restart); summary.json's fields by name.
 *
 * A directory is a whole result when (the rules compare has always applied):
 *   - summary.json parses and has status, grid.cells, output_times_s
 *     (increasing, > 0), and t_start_s >= 0 and scale_m > 0 when present;
 *   - its status is "ok", or (with SL_RESULT_ALLOW_INCOMPLETE) "failed" or
 *     "interrupted", whose files hold the output times completed; "running"
 *     (a run still writing, or killed) is refused always: by the output
 *     contract its files are incomplete;
 *   - profiles.csv has the header t_s,x_m,h_m,delta_m,us_m,p_Pa, whole
 *     profiles of grid.cells rows at the same cell centres, times increasing,
 *     SL_PROFILES_BLOCK_SEP between two profiles and nowhere else (or no empty
 *     line at all, as softlevel 0.1.0 wrote it), every line complete, t_s,
 *     x_m, h_m and delta_m finite (and p_Pa with SL_RESULT_PRESSURE);
 *   - its times are t_start_s, then output_times_s after it: all of them when
 *     the status is ok, a leading part otherwise;
 *   - series.csv has a header starting "t_s,", every row complete (as many
 *     fields as the header, each a number or empty, t_s finite), a row at each
 *     block's time (one row per block, or more between them with [time]
 *     series_count).
 */
#ifndef SL_RESULT_H
#define SL_RESULT_H

#include <cJSON.h>

#include "sl_fsio.h"

enum {
  SL_RESULT_ALLOW_INCOMPLETE = 1, /* accept "failed" and "interrupted" */
  SL_RESULT_PRESSURE = 2,         /* keep (and check finite) the p_Pa column */
  SL_RESULT_STREAM = 4,           /* profiles.csv block by block (sl_result_next) */
  SL_RESULT_SUMMARY = 8           /* summary.json only, any status (its fields by name) */
};

/* One output time of profiles.csv (sl_result_next): n rows, the arrays
 * borrowed from the result until the next call. */
typedef struct sl_result_block {
  double t;                    /* s */
  long n;                      /* cells */
  const double *x, *h, *d, *p; /* m, m, m, Pa (p NULL without SL_RESULT_PRESSURE) */
  long line;                   /* the line of profiles.csv of its first row */
} sl_result_block;

typedef struct sl_result_stream sl_result_stream;

typedef struct sl_result {
  char *dir;         /* as given (malloc'ed copy) */
  int flags;         /* SL_RESULT_* as opened */
  cJSON *summary;    /* summary.json, parsed (read its other fields by name) */
  char status[32];   /* "ok", "failed", "interrupted" (cut to fit) */
  double scale;      /* m, scale_m; NaN when absent (results of older versions) */
  double h2;         /* m, parameters.h2_m; NaN when absent */
  long cells;        /* grid.cells */
  long series_count; /* parameters.series_count: series rows between the blocks (0: none) */
  long n_out;        /* output times after t_start */
  double *t_out;     /* s, n_out of them */
  double t_start;    /* s, the first block's time: 0, or where a restart began */
  /* profiles.csv: ntimes blocks of ncells rows (nrows = ntimes * ncells);
   * with SL_RESULT_STREAM, the blocks read so far (and no t, x, h, d, p) */
  long nrows, ncells, ntimes;
  double *block_t;       /* s, the ntimes blocks' times */
  long sep;              /* empty lines between two blocks: 2, or 0 (softlevel 0.1.0) */
  double *t, *x, *h, *d; /* one per row: t_s, x_m, h_m, delta_m */
  double *p;             /* p_Pa per row with SL_RESULT_PRESSURE, else NULL */
  /* series.csv: series_rows rows of series_cols columns, named as its header */
  long series_rows;
  int series_cols;
  char **series_names;
  double **series;          /* [column][row]; NaN where a field is empty */
  sl_result_stream *stream; /* SL_RESULT_STREAM: profiles.csv being read */
} sl_result;

/* Read and check the result in dir (the rules above; flags: SL_RESULT_*).
 * On success *r is a new sl_result (sl_result_close frees it).  Fails with
 * SL_ERR_USAGE when dir is not a whole result, with a message naming the file
 * (and line) and what is wrong, the same text for every command; SL_ERR_IO
 * when a file exists but cannot be read; SL_ERR_NOMEM.  *r is NULL then. */
int sl_result_open(sl_result **r, const char *dir, int flags);

/* With SL_RESULT_STREAM (open reads summary.json, checks its status and
 * profiles.csv's header): the next block of profiles.csv into *b, in
 * constant memory (the block being read and the first one's x), each block
 * checked as it is read.  Returns 1 with a block, 0 at the end once the
 * whole file and series.csv have passed the rules above (after a 0, r's
 * series columns and block_t are filled), or the error of sl_result_open
 * (the same text for the same fault).  With SL_RESULT_SUMMARY open reads
 * summary.json alone (any status; r->status says which): for a caller that
 * needs only its fields. */
int sl_result_next(sl_result *r, sl_result_block *b);

/* sl_result_open and sl_result_close: only the verdict. */
int sl_result_check(const char *dir, int flags);

/* Frees r; accepts NULL and sets *r to NULL. */
void sl_result_close(sl_result **r);

/* parameters.KEY of summary.json as a number, NaN when absent or not a
 * number. */
double sl_result_parameter(const sl_result *r, const char *key);

/* The series.csv column named column (the last of that name; series_rows
 * values, NaN where undefined; borrowed from r), or NULL when series.csv has
 * no such column. */
const double *sl_result_series(const sl_result *r, const char *column);

/* Top-level KEY of summary.json as a number (e.g. "wall_s", "t_reached_s"),
 * NaN when absent or not a number. */
double sl_result_number(const sl_result *r, const char *key);

/* Top-level KEY of summary.json as a string, NULL when absent or not a
 * string (borrowed from r). */
const char *sl_result_string(const sl_result *r, const char *key);

/* For run --resume (sl_writer_resume): copy into o, after the header it
 * holds, the rows of d's file name (profiles.csv or series.csv, opened
 * relative to d, never through a symbolic link) whose t_s is at most t_keep,
 * the block separators before a copied block with it, byte for byte; o->good
 * counts them.  *rows receives their number, *t_first and *t_last the first
 * and last t_s copied.  SL_ERR_DECK ("--resume: DIR/NAME:LINE: ...") when
 * the header is not header or a row is incomplete, SL_ERR_IO, SL_ERR_NOMEM. */
int sl_result_copy_rows(sl_fsio_file *o, const sl_outdir *d, const char *name, const char *header,
                        double t_keep, long *rows, double *t_first, double *t_last);

#endif
