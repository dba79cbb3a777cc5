/*
 * output.c - the writer of a result directory's four files, and the resume
 * of one (see sl_output.h for the contract a reader relies on).  The
 * directory, its lock and the atomic file are fsio's (sl_fsio.h), the
 * numbers sl_format's %.17g, summary.json's text summary's (sl_summary.h).
 *
 * profiles.csv and series.csv stay open under their temporary names between
 * snapshots; each snapshot is one write per file, not fsync'ed (a disk round
 * trip per output time), and counted complete only when both writes are
 * whole, so a failed write leaves the earlier output times intact.
 * profiles.csv: every snapshot but the first starts with the block separator
 * SL_PROFILES_BLOCK_SEP (two empty lines, for gnuplot's `index`), written in
 * the same write as its rows: after every block except the last, "\n\n",
 * and a file cut back to its complete records never ends with one.
 */
#include "sl_output.h"

#include <dirent.h>
#include <inttypes.h>
#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

#include <cJSON.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_format.h"
#include "sl_result.h"
#include "sl_text.h"

#define PATH_CAP 4200

static const char *shown(char *buf, size_t cap, const char *s)
{
  return sl_text_printable(buf, cap, s);
}
#define SNAP_CHUNK 1024 /* profile rows per write() */

static const char PROFILES_HEADER[] = SL_PROFILES_HEADER "\n";
static const char SERIES_HEADER[] = SL_SERIES_HEADER "\n";
#define SERIES_COLS 16

/* ---------------------------------------------------------------- writer */

static const char *const OUTPUTS[] = {"profiles.csv", "series.csv", "deck.ini"};

struct sl_writer {
  sl_outdir *d;
  const char *command;
  sl_fsio_file prof, series;
  sl_fsio_file reserve; /* the space of the final summary.json, taken at open */
  char *buf;            /* one formatted snapshot */
  size_t cap;
  long snapshots; /* complete output times in the files */
  double t_first; /* s, the first of them (t_start_s in summary.json) */
  double t_last;  /* s, the last of them */
  int broken;     /* a snapshot could not be written */
  char reason[2048];
  int finished;
  int resume;   /* sl_writer_resume: the previous result stays until finish */
  int new_deck; /* sl_writer_resume: deck.ini is rewritten at finish */
};

/* summary.json for a run that is still writing. */
static int summary_running(sl_writer *w, const sl_params *p, char **text_out)
{
  sl_run_info in;
  memset(&in, 0, sizeof in);
  in.command = w->command;
  in.status = "running";
  static char msg[160];
  snprintf(msg, sizeof msg,
           "softlevel (process %ld) is writing this directory: its files are incomplete "
           "until status is ok, failed or interrupted",
           (long)getpid());
  in.message = msg;
  in.t_reached_s = 0.0;
  char *text = sl_summary_text(p, &in);
  if (!text) return SL_ERR_LIB;
  *text_out = text;
  return SL_OK;
}

/* Remove temporary files of ours (nobody else holds the lock, so they are
 * stale: a process killed mid-run). */
static int remove_stale(sl_writer *w)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  int fd = dup(sl_outdir_fd(w->d));
  DIR *dp = fd >= 0 ? fdopendir(fd) : NULL;
  if (!dp) {
    if (fd >= 0) close(fd);
    SL_ERROR(SL_ERR_IO, "cannot read output directory '%s': %s",
             shown(sp, sizeof sp, sl_outdir_path(w->d)), strerror(errno));
  }
  rewinddir(dp);
  static const char *const ours[] = {"profiles.csv.", "series.csv.", "deck.ini.", "summary.json."};
  struct dirent *e;
  while ((e = readdir(dp)) != NULL) {
    size_t n = strlen(e->d_name);
    if (n < 5 || strcmp(e->d_name + n - 4, ".tmp")) continue;
    for (size_t i = 0; i < sizeof ours / sizeof *ours; i++) {
      size_t k = strlen(ours[i]);
      /* NAME.tmp (softlevel 0.1.0) or NAME.XXXXXXXX.tmp */
      if (strncmp(e->d_name, ours[i], k) || !(n == k + 3 || n == k + 12)) continue;
      struct stat st;
      if (fstatat(sl_outdir_fd(w->d), e->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 &&
          (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode)))
        unlinkat(sl_outdir_fd(w->d), e->d_name, 0);
    }
  }
  closedir(dp);
  return SL_OK;
}

/* Remove what an earlier run left: its outputs (now disowned by the
 * "running" summary) and its stale temporary files. */
static int remove_previous(sl_writer *w)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  for (size_t i = 0; i < sizeof OUTPUTS / sizeof *OUTPUTS; i++)
    if (unlinkat(sl_outdir_fd(w->d), OUTPUTS[i], 0) != 0 && errno != ENOENT)
      SL_ERROR(SL_ERR_IO, "cannot remove the previous %s/%s: %s",
               shown(sp, sizeof sp, sl_outdir_path(w->d)), OUTPUTS[i], strerror(errno));
  return remove_stale(w);
}

/* Reserve len bytes for the final summary.json: on a full disk the run can
 * still say why it stopped. */
static int reserve_summary(sl_writer *w, size_t len)
{
  SL_TRY(sl_fsio_create(&w->reserve, w->d, "summary.json"));
  int err = posix_fallocate(w->reserve.fd, 0, (off_t)len);
  if (err == EOPNOTSUPP || err == EINVAL) { /* no fallocate here: write it */
    char zero[4096] = {0};
    for (size_t at = 0; at < len; at += sizeof zero) {
      size_t k = len - at < sizeof zero ? len - at : sizeof zero;
      SL_TRY(sl_fsio_write(&w->reserve, zero, k));
    }
    err = 0;
  }
  char wb[SL_FSIO_WHERE_CAP];
  if (err)
    SL_ERROR(SL_ERR_IO, "cannot reserve %zu bytes for %s: %s", len,
             sl_fsio_where(wb, sizeof wb, &w->reserve, 0), strerror(err));
  return SL_OK;
}

/* The final summary.json into the reserved file (overwriting its blocks
 * needs no new space), then into place. */
static int write_summary(sl_writer *w, const sl_params *p, const sl_run_info *info)
{
  char *text = sl_summary_text(p, info);
  if (!text) return SL_ERR_LIB;
  size_t len = strlen(text);
  sl_fsio_file *o = &w->reserve;
  int rc = SL_OK;
  if (o->fd < 0) rc = sl_fsio_create(o, w->d, "summary.json");
  char wb[SL_FSIO_WHERE_CAP];
  size_t done = 0;
  while (rc == SL_OK && done < len) {
    ssize_t k = pwrite(o->fd, text + done, len - done, (off_t)done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0)
      rc = SL_SET(SL_ERR_IO, "cannot write %s: %s", sl_fsio_where(wb, sizeof wb, o, 0),
                  k < 0 ? strerror(errno) : "nothing written");
    else
      done += (size_t)k;
  }
  if (rc == SL_OK && pwrite(o->fd, "\n", 1, (off_t)len) != 1)
    rc = SL_SET(SL_ERR_IO, "cannot write %s: %s", sl_fsio_where(wb, sizeof wb, o, 0),
                strerror(errno));
  cJSON_free(text);
  if (rc == SL_OK) {
    o->good = (off_t)len + 1;
    rc = sl_fsio_commit(o);
  }
  sl_fsio_discard(o);
  return rc;
}

/* After a failure once summary.json says "running": leave "failed" and the
 * reason if at all possible.  Keeps the recorded error. */
static void summary_failed(sl_writer *w, const sl_params *p)
{
  static char saved[2048];
  snprintf(saved, sizeof saved, "%s", sl_error_message());
  sl_run_info in;
  memset(&in, 0, sizeof in);
  in.command = w->command;
  in.status = "failed";
  in.message = saved;
  (void)write_summary(w, p, &in);
  (void)sl_outdir_sync(w->d);
  SL_SET(SL_ERR_IO, "%s", saved);
}

/* d/deck.ini: p's effective deck (sl_deck_write), put into place whole. */
static int put_deck(const sl_outdir *d, const sl_params *p)
{
  sl_fsio_file deck;
  char wb[SL_FSIO_WHERE_CAP];
  int rc = sl_fsio_create(&deck, d, "deck.ini");
  if (rc != SL_OK) return rc;
  int fd2 = dup(deck.fd);
  FILE *f = fd2 >= 0 ? fdopen(fd2, "w") : NULL;
  if (!f) {
    if (fd2 >= 0) close(fd2);
    rc = SL_SET(SL_ERR_IO, "cannot write %s: %s", sl_fsio_where(wb, sizeof wb, &deck, 0),
                strerror(errno));
  } else {
    rc = sl_deck_write(f, p);
    int cerr = fclose(f) != 0 ? errno : 0;
    if (rc == SL_OK && cerr)
      rc = SL_SET(SL_ERR_IO, "cannot write %s: %s", sl_fsio_where(wb, sizeof wb, &deck, 0),
                  strerror(cerr));
  }
  if (rc == SL_OK) {
    struct stat st;
    deck.good = fstat(deck.fd, &st) == 0 ? st.st_size : 0;
    rc = sl_fsio_commit(&deck);
  }
  sl_fsio_discard(&deck);
  return rc;
}

int sl_writer_open(sl_writer **wp, sl_outdir *d, const sl_params *p, const char *command)
{
  if (!wp || !d || !p || !command) SL_ERROR(SL_ERR_INVALID, "sl_writer_open: NULL argument");
  *wp = NULL;
  sl_writer *w = calloc(1, sizeof *w);
  if (!w) SL_ERROR(SL_ERR_NOMEM, "out of memory for the output writer");
  w->d = d;
  w->command = command;
  w->prof.fd = w->series.fd = w->reserve.fd = -1;
  w->prof.d = w->series.d = w->reserve.d = d;

  /* 1. the previous result is disowned before anything of this run is
   * written: summary.json says "running" (atomically: its content is
   * fsynced before the rename), 2. at once its files go, 3. one fsync of
   * the directory makes both durable.  No fsync between 1 and 2: that left
   * a window of the directory fsync's length (ms on a busy disk) in which a
   * kill -9 left "running" beside the previous run's files (2 of 20 kills
   * in tests/stress/output.sh); now it is two unlink calls.  A journalling
   * filesystem commits the rename no later than the unlinks that follow it,
   * so a crash cannot keep the unlinks without the rename.  4. this run's
   * deck and open files. */
  char *text = NULL;
  int rc = summary_running(w, p, &text);
  size_t running_len = text ? strlen(text) : 0;
  if (rc == SL_OK) rc = sl_fsio_put(d, "summary.json", text, running_len);
  cJSON_free(text);
  if (rc != SL_OK) {
    sl_writer_destroy(&w);
    return rc;
  }
  rc = remove_previous(w);
  if (rc == SL_OK) rc = sl_outdir_sync(d);
  if (rc == SL_OK) rc = put_deck(d, p);
  if (rc == SL_OK) rc = sl_fsio_create(&w->prof, d, "profiles.csv");
  if (rc == SL_OK) rc = sl_fsio_write(&w->prof, PROFILES_HEADER, sizeof PROFILES_HEADER - 1);
  if (rc == SL_OK) rc = sl_fsio_create(&w->series, d, "series.csv");
  if (rc == SL_OK) rc = sl_fsio_write(&w->series, SERIES_HEADER, sizeof SERIES_HEADER - 1);
  w->prof.good = sizeof PROFILES_HEADER - 1;
  w->series.good = sizeof SERIES_HEADER - 1;
  /* the final summary adds the message, the solver counters and times:
   * a few kB beyond the running one */
  if (rc == SL_OK) rc = reserve_summary(w, 2 * running_len + 16384);
  if (rc == SL_OK) rc = sl_outdir_sync(d);
  if (rc != SL_OK) {
    sl_fsio_discard(&w->prof);
    sl_fsio_discard(&w->series);
    summary_failed(w, p);
    rc = SL_ERR_IO;
    sl_writer_destroy(&w);
    return rc;
  }
  *wp = w;
  return SL_OK;
}

int sl_writer_resume(sl_writer **wp, sl_outdir *d, const sl_params *p, const char *command,
                     double t_keep_s, int new_deck)
{
  if (!wp || !d || !p || !command) SL_ERROR(SL_ERR_INVALID, "sl_writer_resume: NULL argument");
  *wp = NULL;
  sl_writer *w = calloc(1, sizeof *w);
  if (!w) SL_ERROR(SL_ERR_NOMEM, "out of memory for the output writer");
  w->d = d;
  w->command = command;
  w->resume = 1;
  w->new_deck = new_deck;
  w->prof.fd = w->series.fd = w->reserve.fd = -1;
  w->prof.d = w->series.d = w->reserve.d = d;
  char sp[SL_TEXT_CAP(PATH_CAP)];
  long prow = 0, srow = 0;
  double pt = NAN, st = NAN, t_first = NAN, st0 = NAN;
  int rc = remove_stale(w);
  if (rc == SL_OK) rc = sl_fsio_create(&w->prof, d, "profiles.csv");
  if (rc == SL_OK) rc = sl_fsio_write(&w->prof, PROFILES_HEADER, sizeof PROFILES_HEADER - 1);
  w->prof.good = sizeof PROFILES_HEADER - 1;
  if (rc == SL_OK)
    rc = sl_result_copy_rows(&w->prof, d, "profiles.csv", PROFILES_HEADER, t_keep_s, &prow,
                             &t_first, &pt);
  if (rc == SL_OK) rc = sl_fsio_create(&w->series, d, "series.csv");
  if (rc == SL_OK) rc = sl_fsio_write(&w->series, SERIES_HEADER, sizeof SERIES_HEADER - 1);
  w->series.good = sizeof SERIES_HEADER - 1;
  if (rc == SL_OK)
    rc =
        sl_result_copy_rows(&w->series, d, "series.csv", SERIES_HEADER, t_keep_s, &srow, &st0, &st);
  /* both files end at t_keep, with one block of cells rows per series row
   * (with a dense series, [time] series_count, at least as many series rows
   * as blocks) */
  long blocks = p->cells > 0 ? prow / p->cells : 0;
  if (rc == SL_OK &&
      (pt != t_keep_s || st != t_keep_s || st0 != t_first || prow != blocks * p->cells ||
       (p->series_count > 0 ? srow < blocks : srow != blocks)))
    rc = SL_SET(SL_ERR_DECK,
                "--resume: %s/profiles.csv (%ld rows up to t = %.17g s) and series.csv "
                "(%ld rows up to t = %.17g s) do not hold the same output times of %ld "
                "cells each, up to %.17g s",
                shown(sp, sizeof sp, sl_outdir_path(d)), prow, pt, srow, st, p->cells, t_keep_s);
  char *text = NULL;
  if (rc == SL_OK) rc = summary_running(w, p, &text);
  if (rc == SL_OK) rc = reserve_summary(w, 2 * strlen(text) + 16384);
  cJSON_free(text);
  if (rc != SL_OK) { /* nothing was put in place: the previous result stands */
    sl_writer_destroy(&w);
    return rc;
  }
  w->snapshots = blocks;
  w->t_first = t_first;
  w->t_last = t_keep_s;
  *wp = w;
  return SL_OK;
}

/* Append text for each of the k numbers, comma separated, then '\n'. */
static char *put_row(char *q, const double *v, int k, int ld64)
{
  for (int j = 0; j < k; j++) {
    q += sl_format_g17_with(q, v[j], ld64);
    *q++ = j + 1 < k ? ',' : '\n';
  }
  return q;
}

/* A series.csv row: an undefined observable (NaN, e.g. w when h has no
 * crossing of h1 + 0.4 h2 or h1 + 0.6 h2) is an empty field, which CSV
 * readers take as missing, never the text "nan". */
static char *put_series_row(char *q, const double *v, int k, int ld64)
{
  for (int j = 0; j < k; j++) {
    if (isfinite(v[j])) q += sl_format_g17_with(q, v[j], ld64);
    *q++ = j + 1 < k ? ',' : '\n';
  }
  return q;
}

/* The series.csv row of o, in SERIES_HEADER's order; returns its end. */
static char *series_line(char *line, const sl_obs *o, int ld64)
{
  double r[SERIES_COLS] = {
      o->t,          o->w,          o->x_dip,         o->h_dip,        o->x_bump,
      o->h_bump,     o->delta_max,  o->volume,        o->T_m4,         o->tau,
      o->w_exponent, o->x_thin_dip, o->thickness_dip, o->x_thick_bump, o->thickness_bump,
      o->h_d_fixed};
  return put_series_row(line, r, SERIES_COLS, ld64);
}

int sl_writer_series(sl_writer *w, const sl_obs *o)
{
  if (!w || !o) SL_ERROR(SL_ERR_INVALID, "sl_writer_series: NULL argument");
  if (w->finished || w->series.fd < 0)
    SL_ERROR(SL_ERR_INVALID, "sl_writer_series: the writer is already finished");
  if (w->broken)
    SL_ERROR(SL_ERR_INVALID, "sl_writer_series: an earlier snapshot failed: %s", w->reason);
  char line[SERIES_COLS * SL_FORMAT_G17_CAP + 1];
  char *e = series_line(line, o, sl_format_g17_fast());
  size_t slen = (size_t)(e - line);
  int rc = sl_fsio_write(&w->series, line, slen);
  if (rc != SL_OK) {
    w->broken = 1;
    snprintf(w->reason, sizeof w->reason, "%s; the %ld output times before t = %.6g s are kept",
             sl_error_message(), w->snapshots, o->t);
    return SL_SET(rc, "%s", w->reason);
  }
  w->series.good += (off_t)slen;
  return SL_OK;
}

int sl_writer_snapshot(sl_writer *w, const sl_snapshot *s, const sl_obs *o)
{
  if (!w || !s || !o || s->n < 1 || !s->x || !s->h || !s->delta || !s->us || !s->p)
    SL_ERROR(SL_ERR_INVALID, "sl_writer_snapshot: NULL argument or no cells");
  if (w->finished || w->prof.fd < 0 || w->series.fd < 0)
    SL_ERROR(SL_ERR_INVALID, "sl_writer_snapshot: the writer is already finished");
  if (w->broken)
    SL_ERROR(SL_ERR_INVALID, "sl_writer_snapshot: an earlier snapshot failed: %s", w->reason);

  /* The block goes out in pieces of SNAP_CHUNK rows through one buffer (a
   * whole-block buffer was about 190 bytes per cell, the largest single
   * allocation of a run); prof.good moves past the block only when all of
   * it is written, so a failure in the middle is cut off by finish as
   * before.  Each row holds at most 6 numbers of SL_FORMAT_G17_CAP - 1 characters +
   * separators; then the block separator and a NUL. */
  size_t need = (size_t)SNAP_CHUNK * (6 * SL_FORMAT_G17_CAP) + sizeof SL_PROFILES_BLOCK_SEP;
  if (need > w->cap) {
    char *nb = realloc(w->buf, need);
    if (!nb) SL_ERROR(SL_ERR_NOMEM, "out of memory for a %ld-cell snapshot", s->n);
    w->buf = nb;
    w->cap = need;
  }
  const int ld64 = sl_format_g17_fast(); /* once per snapshot, not per number */
  char tb[SL_FORMAT_G17_CAP];
  size_t tl = (size_t)sl_format_g17_with(tb, s->t, ld64);
  char *q = w->buf;
  if (w->snapshots > 0) {
    memcpy(q, SL_PROFILES_BLOCK_SEP, sizeof SL_PROFILES_BLOCK_SEP - 1);
    q += sizeof SL_PROFILES_BLOCK_SEP - 1;
  }
  size_t plen = 0;
  int rc = SL_OK;
  for (long i = 0; i < s->n && rc == SL_OK; i++) {
    memcpy(q, tb, tl);
    q += tl;
    *q++ = ',';
    double v[5] = {s->x[i], s->h[i], s->delta[i], s->us[i], s->p[i]};
    q = put_row(q, v, 5, ld64);
    if ((i + 1) % SNAP_CHUNK == 0 || i + 1 == s->n) {
      size_t len = (size_t)(q - w->buf);
      rc = sl_fsio_write(&w->prof, w->buf, len);
      plen += len;
      q = w->buf;
    }
  }
  char line[SERIES_COLS * SL_FORMAT_G17_CAP + 1];
  char *e = series_line(line, o, ld64);
  size_t slen = (size_t)(e - line);
  if (rc == SL_OK) rc = sl_fsio_write(&w->series, line, slen);
  if (rc != SL_OK) {
    /* the files end at the last complete output time (finish cuts them) */
    w->broken = 1;
    snprintf(w->reason, sizeof w->reason, "%s; the %ld output times before t = %.6g s are kept",
             sl_error_message(), w->snapshots, s->t);
    return SL_SET(rc, "%s", w->reason);
  }
  w->prof.good += (off_t)plen;
  w->series.good += (off_t)slen;
  if (w->snapshots == 0) w->t_first = s->t;
  w->snapshots++;
  w->t_last = s->t;
  return SL_OK;
}

int sl_writer_finish(sl_writer *w, const sl_params *p, const sl_run_info *info)
{
  if (!w || !p || !info) SL_ERROR(SL_ERR_INVALID, "sl_writer_finish: NULL argument");
  if (w->finished) SL_ERROR(SL_ERR_INVALID, "sl_writer_finish called twice");
  w->finished = 1; /* no more snapshots, whatever happens below */
  int rc = SL_OK;
  if (w->resume) {
    /* the previous result stood until now; from here the files are this
     * run's: disown them first, as sl_writer_open does */
    char *text = NULL;
    rc = summary_running(w, p, &text);
    if (rc == SL_OK) rc = sl_fsio_put(w->d, "summary.json", text, strlen(text));
    cJSON_free(text);
    if (rc == SL_OK) rc = sl_outdir_sync(w->d);
    if (rc != SL_OK) return rc; /* the previous result still stands */
    if (w->new_deck && (rc = put_deck(w->d, p)) != SL_OK) {
      sl_fsio_discard(&w->prof);
      sl_fsio_discard(&w->series);
      summary_failed(w, p);
      return rc;
    }
  }
  rc = sl_fsio_commit(&w->prof);
  if (rc == SL_OK) rc = sl_fsio_commit(&w->series);
  if (rc != SL_OK) {
    /* a file could not be put into place: the directory is incomplete,
     * and summary.json says so rather than "ok" */
    sl_fsio_discard(&w->prof);
    sl_fsio_discard(&w->series);
    summary_failed(w, p);
    return SL_ERR_IO;
  }
  sl_run_info in = *info;
  in.t_start_s = w->t_first;
  if (w->broken && in.status && !strcmp(in.status, "ok")) {
    in.status = "failed";
    in.message = w->reason;
  }
  SL_TRY(write_summary(w, p, &in));
  return sl_outdir_sync(w->d);
}

void sl_writer_destroy(sl_writer **w)
{
  if (!w || !*w) return;
  sl_writer *q = *w;
  if (q->prof.d) sl_fsio_discard(&q->prof);
  if (q->series.d) sl_fsio_discard(&q->series);
  if (q->reserve.d) sl_fsio_discard(&q->reserve);
  free(q->buf);
  free(q);
  *w = NULL;
}
