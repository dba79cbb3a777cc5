/*
 * sl_csv.h - the one reader of the CSV files a user gives softlevel: a
 * start profile (`[initial] shape = profile`) and a fit's scans.
 *
 * The grammar: UTF-8 or ASCII text (a byte order mark is skipped), lines
 * ending in LF or CR LF; '#' lines and blank lines are skipped; the first
 * other line is the header, naming each column "name [unit]"; every later
 * line is a row of as many comma-separated fields as the header.  Fields
 * are trimmed of blanks.  Numbers are read in the deck's grammar
 * (sl_deck_number: decimal, finite, no underflow) and units by the deck's
 * rules (sl_deck_unit_factor), so a file and a deck agree on what "1e-3"
 * and "um" mean.  Which columns mean what is the caller's business.  Every
 * error is SL_ERR_DECK "FILE:LINE: what was expected, got what".
 */
#ifndef SL_CSV_H
#define SL_CSV_H

#define SL_CSV_MAX_COLS 64

typedef struct {
  const char *path; /* for messages (not owned) */
  char *text;       /* the file, split in place (owned) */
  char *next;       /* the first byte not yet read */
  long line;        /* the line last read */
  long header_line; /* the header's line */
  int ncol;         /* the header's columns */
  char *name[SL_CSV_MAX_COLS];
  char *unit[SL_CSV_MAX_COLS];      /* NULL: no brackets */
  char *field[SL_CSV_MAX_COLS + 1]; /* the row last read */
} sl_csv;

/* Read the file at path (what names it in messages: "profile", "data")
 * and its header.  example is a header shown when the file has none, e.g.
 * "x [um],h [nm]".  On error nothing is left to close. */
int sl_csv_open(sl_csv *c, const char *path, const char *what, const char *example);

/* The header's column called name (exact), or -1. */
int sl_csv_column(const sl_csv *c, const char *name);

/* The factor of column col's unit to the SI unit si ("m" or "s"): a value
 * v in the file is v * *mul / *div in si.  example_unit is shown when the
 * column has no unit. */
int sl_csv_unit(const sl_csv *c, int col, const char *si, const char *example_unit, double *mul,
                double *div);

/* The next row into c->field: 1, or 0 at the end of the file. */
int sl_csv_row(sl_csv *c);

/* Field col of the row last read as a number times mul / div (the unit
 * factor), into *out: finite, and zero or of normal size. */
int sl_csv_number(const sl_csv *c, int col, double mul, double div, double *out);

void sl_csv_close(sl_csv *c);

#endif
