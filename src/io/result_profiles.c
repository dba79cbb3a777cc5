/*
 * result_profiles.c - profiles.csv read back (the rules are sl_result.h's):
 * block by block (sl_result_next, constant memory: the block being read and
 * the first one's x), whole (result_read_profiles: the stream appended), and
 * its rows up to one output time copied byte for byte for run --resume
 * (sl_result_copy_rows).  Every row is checked as it is read: six numbers,
 * complete lines, finite values, the block separator SL_PROFILES_BLOCK_SEP
 * at every change of t_s and nowhere else, every block on the first one's
 * cell centres, the times increasing; at the end the whole file against
 * summary.json and series.csv (result.c, result_check_whole).  The one C
 * file that parses profiles.csv.
 */
#include "result_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

#include "sl_error.h"
#include "sl_output.h"
#include "sl_text.h"
#include "sl_mem.h"

/* Six comma-separated numbers, nothing else.  Returns 0 or -(field number). */
static int parse_row(char *s, double *v)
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

static const char *const profile_column[] = {"t_s", "x_m", "h_m", "delta_m", "us_m", "p_Pa"};

/* profiles.csv read as a stream, one block (output time) at a time. */
struct sl_result_stream {
  FILE *f;
  char path[4096];
  char *line;
  size_t cap;
  long ln;        /* lines read */
  long rows;      /* data rows read */
  long blank;     /* empty lines just read */
  double pend[6]; /* the first row of the next block, read already */
  long pend_ln;
  int has_pend, eof, done;
  long n;                    /* cells per block: 0 until the first block is whole */
  long bcap;                 /* capacity of the block arrays */
  double *t, *x, *h, *d, *p; /* the block being read, and x of the first block */
  double *x0;
  long tcap; /* capacity of r->block_t */
};

static int grow_block(sl_result_stream *s, int pressure)
{
  long c2 = s->bcap ? 2 * s->bcap : 1024;
  double **arr[5] = {&s->t, &s->x, &s->h, &s->d, &s->p};
  for (int i = 0; i < 5; i++) {
    if (i == 4 && !pressure) break;
    double *q = realloc(*arr[i], (size_t)c2 * sizeof *q);
    if (!q) SL_ERROR(SL_ERR_NOMEM, "out of memory reading %s (%ld rows)", s->path, c2);
    *arr[i] = q;
  }
  s->bcap = c2;
  return SL_OK;
}

void result_stream_free(sl_result_stream **sp)
{
  sl_result_stream *s = *sp;
  if (!s) return;
  if (s->f) fclose(s->f);
  SL_FREE_ALL(s->line, s->t, s->x, s->h, s->d, s->p, s->x0, s);
  *sp = NULL;
}

int result_stream_open(sl_result *r)
{
  sl_result_stream *s = calloc(1, sizeof *s);
  if (!s) SL_ERROR(SL_ERR_NOMEM, "out of memory");
  r->stream = s;
  SL_TRY(result_join(s->path, sizeof s->path, r->dir, "profiles.csv"));
  if (!(s->f = fopen(s->path, "r"))) return result_cannot_open(r->dir, s->path, errno);
  r->sep = -1;
  if (getline(&s->line, &s->cap, s->f) == -1 ||
      (s->ln = 1, strcmp(result_trim(s->line), SL_PROFILES_HEADER) != 0))
    SL_ERROR(NOT_RESULT, "%s:1: header is not \"%s\"", s->path, SL_PROFILES_HEADER);
  return SL_OK;
}

/* Row v (read at line ln) into the block as its row k. */
static int put_block_row(sl_result *r, long k, const double *v, long ln)
{
  sl_result_stream *s = r->stream;
  int pressure = (r->flags & SL_RESULT_PRESSURE) != 0;
  if (k == s->bcap) SL_TRY(grow_block(s, pressure));
  if (s->n == 0) {
    if (k > 0 && !(v[1] > s->x[k - 1]))
      SL_ERROR(NOT_RESULT, "%s:%ld: x_m is not increasing within a profile", s->path, ln);
  } else {
    double dx = s->n > 1 ? (s->x0[s->n - 1] - s->x0[0]) / (double)(s->n - 1) : 0.0;
    if (k >= s->n || fabs(v[1] - s->x0[k]) > 1e-9 * fabs(dx))
      SL_ERROR(NOT_RESULT, "%s:%ld: row %ld breaks the %ld-cell profile of t = %g s", s->path, ln,
               s->rows, s->n, v[0]);
  }
  s->t[k] = v[0];
  s->x[k] = v[1];
  s->h[k] = v[2];
  s->d[k] = v[3];
  if (pressure) s->p[k] = v[5];
  return SL_OK;
}

/* The block just read (k rows, first row at line ln0) is whole: its time
 * recorded, the first one fixes the grid; into b. */
static int end_block(sl_result *r, long k, long ln0, sl_result_block *b)
{
  sl_result_stream *s = r->stream;
  if (s->n == 0) {
    s->n = k;
    if (!(s->x0 = malloc((size_t)k * sizeof *s->x0)))
      SL_ERROR(SL_ERR_NOMEM, "out of memory reading %s", s->path);
    memcpy(s->x0, s->x, (size_t)k * sizeof *s->x0);
    r->ncells = k;
  } else if (k != s->n) {
    SL_ERROR(NOT_RESULT, "%s: %ld rows are not a whole number of %ld-cell profiles (truncated?)",
             s->path, s->rows, s->n);
  }
  if (r->ntimes > 0 && !(s->t[0] > r->block_t[r->ntimes - 1]))
    SL_ERROR(NOT_RESULT, "%s:%ld: output times are not increasing (%g s after %g s)", s->path, ln0,
             s->t[0], r->block_t[r->ntimes - 1]);
  if (r->ntimes == s->tcap) {
    long c2 = s->tcap ? 2 * s->tcap : 64;
    double *q = realloc(r->block_t, (size_t)c2 * sizeof *q);
    if (!q) SL_ERROR(SL_ERR_NOMEM, "out of memory reading %s", s->path);
    r->block_t = q;
    s->tcap = c2;
  }
  r->block_t[r->ntimes++] = s->t[0];
  b->t = s->t[0];
  b->n = k;
  b->x = s->x;
  b->h = s->h;
  b->d = s->d;
  b->p = s->p;
  b->line = ln0;
  return 1;
}

int sl_result_next(sl_result *r, sl_result_block *b)
{
  if (!r || !b || !r->stream) SL_ERROR(SL_ERR_INVALID, "sl_result_next: no stream open");
  sl_result_stream *s = r->stream;
  if (s->done) return 0;
  const long want_sep = (long)strlen(SL_PROFILES_BLOCK_SEP);
  const int nfinite = r->flags & SL_RESULT_PRESSURE ? 6 : 4;
  long k = 0, ln0 = 0;
  if (s->has_pend) {
    SL_TRY(put_block_row(r, 0, s->pend, s->pend_ln));
    ln0 = s->pend_ln;
    k = 1;
    s->has_pend = 0;
  }
  ssize_t got;
  while (!s->eof && (got = getline(&s->line, &s->cap, s->f)) != -1) {
    s->ln++;
    char *line = s->line;
    /* a last line without its newline is a file cut short, maybe inside a number */
    if (line[got - 1] != '\n')
      SL_ERROR(NOT_RESULT,
               "%s:%ld: the last line is cut short (no end of line): the file is truncated",
               s->path, s->ln);
    if (*result_trim(line) == '\0') {
      s->blank++;
      continue;
    }
    double v[6];
    int e = parse_row(line, v);
    if (e)
      SL_ERROR(NOT_RESULT, "%s:%ld: field %d is not a number followed by %s", s->path, s->ln, -e,
               -e < 6 ? "a comma" : "the end of the line");
    for (int c = 0; c < nfinite; c++)
      if (!isfinite(v[c]) && (c < 4 || c == 5))
        SL_ERROR(NOT_RESULT,
                 "%s:%ld: %s is %g, not a finite number: nothing can be compared with it", s->path,
                 s->ln, profile_column[c], v[c]);
    /* The block separator (SL_PROFILES_BLOCK_SEP): the first change of t_s
     * fixes r->sep (2, or 0 for a file of 0.1.0), and every later one must
     * have the same, so the block count stays exact. */
    int new_block = k > 0 && v[0] != s->t[0];
    if (s->blank && (k == 0 || !new_block || s->blank != want_sep))
      SL_ERROR(NOT_RESULT,
               "%s:%ld: %ld empty line%s before this row; the file has exactly %ld between two "
               "output times and nowhere else",
               s->path, s->ln, s->blank, s->blank == 1 ? "" : "s", want_sep);
    if (new_block) {
      if (r->sep < 0) r->sep = s->blank;
      if (s->blank != r->sep)
        SL_ERROR(NOT_RESULT,
                 "%s:%ld: %ld empty lines before this output time but %ld before the first "
                 "one: the file has %ld at every change of time (or none, as softlevel 0.1.0 "
                 "wrote it)",
                 s->path, s->ln, s->blank, r->sep, want_sep);
      s->blank = 0;
      memcpy(s->pend, v, sizeof v);
      s->pend_ln = s->ln;
      s->has_pend = 1;
      s->rows++;
      return end_block(r, k, ln0, b);
    }
    s->blank = 0;
    s->rows++;
    if (k == 0) ln0 = s->ln;
    SL_TRY(put_block_row(r, k++, v, s->ln));
  }
  s->eof = 1;
  if (ferror(s->f)) SL_ERROR(SL_ERR_IO, "cannot read %s", s->path);
  if (s->blank && s->rows > 0)
    SL_ERROR(NOT_RESULT,
             "%s:%ld: the file ends with an empty line: it was cut after a block separator "
             "(truncated)",
             s->path, s->ln);
  if (s->rows == 0) SL_ERROR(NOT_RESULT, "%s: no data rows", s->path);
  if (k > 0) return end_block(r, k, ln0, b);
  /* the end: the file is what summary.json and series.csv say was written */
  if (r->sep < 0) r->sep = want_sep; /* one block: no separator to see */
  r->nrows = s->rows;
  SL_TRY(result_check_whole(r));
  s->done = 1;
  return 0;
}

/* profiles.csv whole into r's arrays, through the stream. */
int result_read_profiles(sl_result *r)
{
  SL_TRY(result_stream_open(r));
  long cap = 0, at = 0;
  int pressure = (r->flags & SL_RESULT_PRESSURE) != 0;
  sl_result_block b;
  int rc;
  while ((rc = sl_result_next(r, &b)) == 1) {
    if (at + b.n > cap) {
      long c2 = cap ? 2 * cap : 4096;
      while (c2 < at + b.n) c2 *= 2;
      double **arr[5] = {&r->t, &r->x, &r->h, &r->d, &r->p};
      for (int i = 0; i < 5; i++) {
        if (i == 4 && !pressure) break;
        double *q = realloc(*arr[i], (size_t)c2 * sizeof *q);
        if (!q) SL_ERROR(SL_ERR_NOMEM, "out of memory reading profiles (%ld rows)", c2);
        *arr[i] = q;
      }
      cap = c2;
    }
    for (long i = 0; i < b.n; i++) r->t[at + i] = b.t;
    memcpy(r->x + at, b.x, (size_t)b.n * sizeof *b.x);
    memcpy(r->h + at, b.h, (size_t)b.n * sizeof *b.h);
    memcpy(r->d + at, b.d, (size_t)b.n * sizeof *b.d);
    if (pressure) memcpy(r->p + at, b.p, (size_t)b.n * sizeof *b.p);
    at += b.n;
  }
  return rc;
}

/* ------------------------------------------------- copying rows (resume) */

/* Copy into o (after its header) the rows of DIR/name whose t_s, the first
 * field, is at most t_keep; *rows receives their number, *t_last the last
 * t_s copied.  The file is one softlevel wrote and renamed into place, so
 * every row in it is whole; a row without its '\n' is refused all the
 * same. */
int sl_result_copy_rows(sl_fsio_file *o, const sl_outdir *d, const char *name, const char *header,
                        double t_keep, long *rows, double *t_first, double *t_last)
{
  char sp[SL_TEXT_CAP(4200)];
  int fd = openat(sl_outdir_fd(d), name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  FILE *f = fd >= 0 ? fdopen(fd, "r") : NULL;
  if (!f) {
    int err = errno;
    if (fd >= 0) close(fd);
    SL_ERROR(SL_ERR_DECK, "--resume: cannot read %s/%s: %s",
             sl_text_printable(sp, sizeof sp, sl_outdir_path(d)), name, strerror(err));
  }
  char *line = NULL, *buf = NULL;
  size_t cap = 0, used = 0;
  const size_t bufcap = (size_t)1 << 20; /* one write per MiB */
  int rc = SL_OK;
  long ln = 1;
  *rows = 0;
  *t_first = *t_last = NAN;
  buf = malloc(bufcap);
  if (!buf) rc = SL_SET(SL_ERR_NOMEM, "out of memory");
  if (rc == SL_OK && (getline(&line, &cap, f) < 0 || strcmp(line, header)))
    rc = SL_SET(SL_ERR_DECK, "--resume: %s/%s:1: not the header softlevel writes",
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
      rc = SL_SET(SL_ERR_DECK, "--resume: %s/%s:%ld: not a complete row",
                  sl_text_printable(sp, sizeof sp, sl_outdir_path(d)), name, ln);
      break;
    }
    if (t > t_keep) break;
    if (blank) {
      if (*rows == 0 || blank != 2) {
        rc = SL_SET(SL_ERR_DECK,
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
    rc = SL_SET(SL_ERR_IO, "cannot read %s/%s: %s",
                sl_text_printable(sp, sizeof sp, sl_outdir_path(d)), name, strerror(errno));
  if (rc == SL_OK && used) rc = sl_fsio_write(o, buf, used);
  free(buf);
  free(line);
  fclose(f);
  return rc;
}
