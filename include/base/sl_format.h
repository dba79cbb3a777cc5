/*
 * sl_format.h - a double as the shortest exact text: printf("%.17g"),
 * faster.  Every number in profiles.csv, series.csv and summary.json goes
 * through it (one formatter, so the files are byte-identical whatever
 * writes them).
 */
#ifndef SL_FORMAT_H
#define SL_FORMAT_H

/* The longest %.17g text and its NUL: "-1.2345678901234567e-308". */
#define SL_FORMAT_G17_CAP 32

/* Write v into buf (at least SL_FORMAT_G17_CAP bytes) exactly as
 * snprintf(buf, 32, "%.17g", v) would, NUL-terminated, and return the
 * length.  A faster path for finite normal doubles (x87 long double
 * arithmetic, round-to-nearest mode assumed), falling back to snprintf
 * wherever it could not be sure of the last digit. */
int sl_format_g17(char *buf, double v);

/* 1 when the fast path of sl_format_g17 is in use here (x87 long double
 * with 64 bits at run time, checked on every call: 0 e.g. under valgrind,
 * where every number goes through snprintf, or when other code lowered the
 * x87 precision control). */
int sl_format_g17_fast(void);

/* sl_format_g17 with the check of sl_format_g17_fast done once by the
 * caller for many numbers (fast: its result; 0 always takes snprintf). */
int sl_format_g17_with(char *buf, double v, int fast);

/* The longest shortest text (sl_format_shortest) and its NUL. */
#define SL_FORMAT_SHORT_CAP 32

/* Write v into buf (at least SL_FORMAT_SHORT_CAP bytes) as the shortest of
 * "%.15g", "%.16g", "%.17g" that strtod reads back as exactly v (the sign of
 * -0 kept; "nan", "inf", "-inf" as printf writes them), NUL-terminated, and
 * return the length.  For the numbers a person reads or a deck re-reads
 * (deck.ini, check, manifest.csv, summary.json): 6e-08, not the
 * 5.9999999999999995e-08 of %.17g.  profiles.csv and series.csv keep
 * sl_format_g17. */
int sl_format_shortest(char *buf, double v);

#endif
