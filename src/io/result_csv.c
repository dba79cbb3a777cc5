/*
 * result_csv.c - the line-level reading of a result's CSV files, for
 * result.c (result_csv.h): a number with its end pointer, a profiles.csv row
 * of six numbers, the fields of a series.csv row (an empty one is an
 * undefined observable, NaN), and the byte-exact copy of the rows up to one
 * output time for run --resume (sl_result_copy_rows, sl_result.h).
 */
#include "result_csv.h"

#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sl_error.h"
#include "sl_result.h"
#include "sl_text.h"

/* strtod with the end pointer; an underflow (a subnormal or zero written as
 * such) is a number, an overflow is not. */
int result_number(const char *s, char **end, double *v)
{
  errno = 0;
  *v = strtod(s, end);
  if (*end == s) return -1;
  if (errno == ERANGE && fabs(*v) > DBL_MIN) return -1;
  return 0;
}

/* Six comma-separated numbers, nothing else.  Returns 0 or -(field number). */
int result_parse_row(char *s, double *v)
{
  for (int k = 0; k < 6; k++) {
    char *end;
    if (result_number(s, &end, &v[k]) < 0) return -1 - k;
    while (*end == ' ' || *end == '\t') end++;
    if (k < 5) {
      if (*end != ',') return -1 - k;
      s = end + 1;
    } else if (*end && *end != '\n' && *end != '\r') {
      return -6;
    }
  }
  return 0;
}

/* The number of fields of a CSV line (without its end of line). */
int result_count_fields(const char *s)
{
  int n = 1;
  for (; *s && *s != '\n' && *s != '\r'; s++) n += *s == ',';
  return n;
}

/* The ncol fields of line into v (an empty field, an undefined observable,
 * is NaN); 0, or the 1-based number of the first that is neither a number
 * nor empty. */
int result_series_fields(char *line, int ncol, double *v)
{
  char *s = line;
  for (int k = 0; k < ncol; k++) {
    char *end = s;
    v[k] = NAN;
    if (*s != ',' && *s != '\n' && *s != '\r' && *s && result_number(s, &end, &v[k]) < 0) return k + 1;
    if (k + 1 < ncol ? *end != ',' : (*end && *end != '\n' && *end != '\r')) return k + 1;
    s = end + 1;
  }
  return 0;
}

/* ------------------------------------------------- copying rows (resume)
 * Copy into o (after its header) the rows of DIR/name whose t_s, the first
 * field, is at most t_keep; *rows receives their number, *t_last the last
 * t_s copied.  The file is one softlevel wrote and renamed into place, so
 * every row in it is whole; a row without its '\n' is refused all the
 * same. */
int sl_result_copy_rows(sl_fsio_file *o, const sl_outdir *d, const char *name,
                        const char *header, double t_keep, long *rows, double *t_first,
                        double *t_last)
{
  char sp[SL_TEXT_CAP(4200)];
  int fd = openat(sl_outdir_fd(d), name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  FILE *f = fd >= 0 ? fdopen(fd, "r") : NULL;
  if (!f) {
    int err = errno;
    if (fd >= 0) close(fd);
    SL_ERROR(SL_ERR_DECK, "--resume: cannot read %s/%s: %s", sl_text_printable(sp, sizeof sp, sl_outdir_path(d)), name,
             strerror(err));
  }
  char *line = NULL, *buf = NULL;
  size_t cap = 0, used = 0;
  const size_t bufcap = (size_t)1 << 20; /* one write per MiB */
  int rc = SL_OK;
  long ln = 1;
  *rows = 0;
  *t_first = *t_last = NAN;
  buf = malloc(bufcap);
  if (!buf) rc = sl_error_set(SL_ERR_NOMEM, __FILE__, __LINE__, __func__, "out of memory");
  if (rc == SL_OK && (getline(&line, &cap, f) < 0 || strcmp(line, header)))
    rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                      "--resume: %s/%s:1: not the header softlevel writes",
                      sl_text_printable(sp, sizeof sp, sl_outdir_path(d)), name);
  ssize_t len;
  int blank = 0; /* empty lines (the block separator) not yet copied */
  while (rc == SL_OK && (len = getline(&line, &cap, f)) >= 0) {
    ln++;
    if (!strcmp(line, "\n")) { /* copied only with the block that follows it */
      blank++;
      continue;
    }
    char *end;
    double t = strtod(line, &end);
    if (end == line || *end != ',' || line[len - 1] != '\n') {
      rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                        "--resume: %s/%s:%ld: not a complete row", sl_text_printable(sp, sizeof sp, sl_outdir_path(d)),
                        name, ln);
      break;
    }
    if (t > t_keep) break;
    if (blank) {
      if (*rows == 0 || blank != 2) {
        rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                          "--resume: %s/%s:%ld: %d empty lines before this row (two separate "
                          "output times, nothing else does)",
                          sl_text_printable(sp, sizeof sp, sl_outdir_path(d)), name, ln, blank);
        break;
      }
      if (used + 2 > bufcap) {
        rc = sl_fsio_write(o, buf, used);
        used = 0;
        if (rc != SL_OK) break;
      }
      memcpy(buf + used, "\n\n", 2);
      used += 2;
      o->good += 2;
      blank = 0;
    }
    if (used + (size_t)len > bufcap) {
      rc = sl_fsio_write(o, buf, used);
      used = 0;
    }
    if (rc != SL_OK) break;
    if ((size_t)len > bufcap) {
      rc = sl_fsio_write(o, line, (size_t)len);
    } else {
      memcpy(buf + used, line, (size_t)len);
      used += (size_t)len;
    }
    o->good += (off_t)len;
    if (++*rows == 1) *t_first = t;
    *t_last = t;
  }
  if (rc == SL_OK && ferror(f))
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "cannot read %s/%s: %s",
                      sl_text_printable(sp, sizeof sp, sl_outdir_path(d)), name, strerror(errno));
  if (rc == SL_OK && used) rc = sl_fsio_write(o, buf, used);
  free(buf);
  free(line);
  fclose(f);
  return rc;
}
