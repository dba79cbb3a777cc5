/*
 * sweep_plan.c - a sweep's run set, in memory and on disk: the plan (every
 * run's effective deck, checked with its initial state before anything is
 * written, manifest.csv and jobs.txt), the sweep directory it fills (decks/,
 * runs/, logs/, sweep.ini, the manifest last), the checks made of that
 * directory before (its lock sweep.lock, empty or a sweep to resume, the
 * same sweep as this sweep file makes), and which runs are done (GNU
 * parallel's joblog, or each run's summary.json for Slurm).
 */
#define _GNU_SOURCE /* open_memstream is POSIX 2008; realpath */
#include "sweep_internal.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_fsio.h"
#include "sl_initial.h"
#include "sl_output.h"
#include "sl_params.h"
#include "sl_result.h"
#include "sl_text.h"
#include "sl_mem.h"

/* ---------------------------------------------------------- the plan */

void sweep_plan_free(plan *pl)
{
  for (long i = 0; pl->deck && i < pl->n; i++) free(pl->deck[i]);
  SL_FREE_ALL(pl->deck, pl->deck_len, pl->manifest, pl->jobs);
  memset(pl, 0, sizeof *pl);
}

void sweep_run_id(const plan *pl, long r, char *buf, size_t n)
{
  snprintf(buf, n, "%0*ld", pl->width, r + 1);
}

/* Every deck of the sweep (checked), the manifest and the job list. */
int sweep_plan_make(const sweep *s, const char *bin, plan *pl)
{
  memset(pl, 0, sizeof *pl);
  if (sweep_control_char(bin)) /* jobs.txt has one command a line */
    SL_ERROR(SL_ERR_USAGE, "the softlevel binary's path holds a control character, which "
                           "jobs.txt cannot carry; install softlevel elsewhere");
  long n = sweep_run_count(s);
  if (n > MAX_RUNS)
    SL_ERROR(SL_ERR_DECK, "%s: expected at most %ld runs, got more (mode = product)", s->file,
             MAX_RUNS);
  /* the base deck by its canonical path: the decks it makes (their paths,
   * their provenance) are the same however the sweep file was reached */
  char base[PATH_CAP * 2], canon[PATH_CAP];
  if (s->base[0] == '/')
    snprintf(base, sizeof base, "%s", s->base);
  else {
    char tmp[PATH_CAP];
    snprintf(tmp, sizeof tmp, "%s", s->file);
    snprintf(base, sizeof base, "%s/%s", dirname(tmp), s->base);
  }
  if (realpath(base, canon)) snprintf(base, sizeof base, "%s", canon); /* else: its error below */
  pl->n = n;
  pl->width = 4;
  for (long m = n; m >= 10000; m /= 10) pl->width++;
  pl->deck = calloc((size_t)n, sizeof *pl->deck);
  pl->deck_len = calloc((size_t)n, sizeof *pl->deck_len);
  FILE *man = open_memstream(&pl->manifest, &pl->manifest_len);
  FILE *jobs = open_memstream(&pl->jobs, &pl->jobs_len);
  sl_params p;
  int rc = SL_OK;
  char last_note[2048] = "";
  if (!pl->deck || !pl->deck_len || !man || !jobs) {
    SL_FAIL(rc, done, SL_ERR_NOMEM, "out of memory");
  }
  fprintf(man, "run");
  for (int i = 0; i < s->npar; i++) fprintf(man, ",%s", s->par[i].col);
  fprintf(man, ",deck,output\n");
  for (long r = 0; r < n && rc == SL_OK; r++) {
    const char *sets[MAX_PARAMS];
    char setbuf[MAX_PARAMS][400];
    char id[32], prov[PATH_CAP];
    sweep_run_id(pl, r, id, sizeof id);
    size_t pos = (size_t)snprintf(prov, sizeof prov, "%s", base);
    for (int i = 0; i < s->npar; i++) {
      const param *q = &s->par[i];
      snprintf(setbuf[i], sizeof setbuf[i], "%s.%s=%s", q->section, q->key,
               q->text[sweep_value_index(s, i, r)]);
      sets[i] = setbuf[i];
      if (pos < sizeof prov)
        pos += (size_t)snprintf(prov + pos, sizeof prov - pos, " --set %s", setbuf[i]);
    }
    char note[2048];
    if (sl_deck_load_set(base, sets, s->npar, &p, note, sizeof note) < 0) {
      char m[2048];
      snprintf(m, sizeof m, "%s", sl_error_message());
      rc = SL_SET(SL_ERR_DECK, "%s: run %s: %s", s->file, id, m);
      break;
    }
    if (note[0] && strcmp(note, last_note)) {
      fprintf(stderr, "softlevel sweep: run %s: %s", id, note);
      snprintf(last_note, sizeof last_note, "%s", note);
    }
    /* the initial state of every run, before any runs: a restart source of
     * another grid or physics, a profile the run's layer cannot start on */
    if (sl_initial_check(&p) < 0) {
      char m[2048];
      snprintf(m, sizeof m, "%s", sl_error_message());
      size_t bl = strlen(base);
      rc = SL_SET(SL_ERR_DECK, "%s: run %s (%s): %s", s->file, id,
                  strlen(prov) > bl ? prov + bl + 1 : "", m);
      break;
    }
    if (!s->linear && p.liquid == SL_LIQUID_STOKES) {
      rc = SL_SET(SL_ERR_DECK, "%s: run %s: [model] liquid = stokes needs command = linear",
                  s->file, id);
      break;
    }
    /* the deck records where it came from: base and the run's --set */
    p.deck_path = prov;
    FILE *d = open_memstream(&pl->deck[r], &pl->deck_len[r]);
    if (!d) {
      rc = SL_SET(SL_ERR_NOMEM, "out of memory");
      break;
    }
    rc = sl_deck_write(d, &p);
    if (fclose(d) && rc == SL_OK) rc = SL_SET(SL_ERR_NOMEM, "out of memory");
    fprintf(man, "%s", id);
    for (int i = 0; i < s->npar; i++) fprintf(man, ",%s", s->par[i].si[sweep_value_index(s, i, r)]);
    fprintf(man, ",decks/%s.ini,runs/%s\n", id, id);
    sweep_shell_quote(jobs, bin);
    fprintf(jobs, " %s decks/%s.ini -o runs/%s --force -q >logs/%s.log 2>&1\n",
            s->linear ? "linear" : "run", id, id, id);
  }
done:
  if (man && fclose(man) && rc == SL_OK) rc = SL_SET(SL_ERR_NOMEM, "out of memory");
  if (jobs && fclose(jobs) && rc == SL_OK) rc = SL_SET(SL_ERR_NOMEM, "out of memory");
  if (rc < 0) sweep_plan_free(pl);
  return rc;
}

/* ---------------------------------------------------------- the job log */

/* done[r] = 1 when the last joblog line of run r+1 has exit value 0 and no
 * signal (GNU parallel's --resume-failed rule).  A missing log: none done. */
int sweep_read_joblog(const char *path, long n, char *done)
{
  memset(done, 0, (size_t)n);
  FILE *f = fopen(path, "r");
  if (!f) {
    if (errno == ENOENT) return SL_OK;
    SL_ERROR(SL_ERR_IO, "cannot read %s: %s", path, strerror(errno));
  }
  char line[8192];
  int first = 1;
  while (fgets(line, sizeof line, f)) {
    if (first) { /* the header: Seq Host Starttime JobRuntime Send Receive Exitval Signal Command */
      first = 0;
      continue;
    }
    char *field[9] = {0}, *save = NULL, *t = strtok_r(line, "\t", &save);
    for (int i = 0; t && i < 9; i++, t = strtok_r(NULL, "\t", &save)) field[i] = t;
    if (!field[7]) continue;
    long seq = strtol(field[0], NULL, 10);
    if (seq < 1 || seq > n) continue;
    done[seq - 1] = strtol(field[6], NULL, 10) == 0 && strtol(field[7], NULL, 10) == 0;
  }
  fclose(f);
  return SL_OK;
}

/* done[r] = 1 when runs/ID/summary.json has "status": "ok" (the Slurm rule). */
void sweep_read_summaries(const char *dir, const plan *pl, char *done)
{
  for (long r = 0; r < pl->n; r++) {
    char id[32], path[PATH_CAP + 64];
    sweep_run_id(pl, r, id, sizeof id);
    snprintf(path, sizeof path, "%s/runs/%s", dir, id);
    sl_result *s = NULL; /* a missing or unreadable summary.json: not done */
    done[r] = sl_result_open(&s, path, SL_RESULT_SUMMARY) == SL_OK && !strcmp(s->status, "ok");
    sl_result_close(&s);
    sl_error_clear();
  }
}

/* ---------------------------------------------------------- the sweep directory */

static const char *next_line(const char *t, const char *end)
{
  const char *nl = memchr(t, '\n', (size_t)(end - t));
  return nl ? nl + 1 : end;
}

/* Do the deck texts a and b (sl_deck_write's) say the same, their comment
 * lines aside?  Those name where the base deck was found, not what it says;
 * every value is on a line of its own, written exactly (the same doubles
 * give the same text). */
static int same_deck(const char *a, size_t na, const char *b, size_t nb)
{
  const char *ea = a + na, *eb = b + nb;
  for (;;) {
    while (a < ea && *a == '#') a = next_line(a, ea);
    while (b < eb && *b == '#') b = next_line(b, eb);
    if (a == ea || b == eb) return a == ea && b == eb;
    const char *la = next_line(a, ea), *lb = next_line(b, eb);
    if (la - a != lb - b || memcmp(a, b, (size_t)(la - a))) return 0;
    a = la;
    b = lb;
  }
}

/* Does dir hold the files of plan pl (a sweep made from the same sweep
 * file: the same manifest and commands byte for byte, decks that say the
 * same)?  SL_OK or SL_ERR_EXISTS. */
int sweep_same(const char *dir, const plan *pl)
{
  char path[PATH_CAP + 64];
  const char *names[2] = {"manifest.csv", "jobs.txt"};
  const char *texts[2] = {pl->manifest, pl->jobs};
  size_t lens[2] = {pl->manifest_len, pl->jobs_len};
  for (long r = -2; r < pl->n; r++) {
    char id[32];
    const char *want;
    size_t wlen;
    if (r < 0) {
      snprintf(path, sizeof path, "%s/%s", dir, names[r + 2]);
      want = texts[r + 2], wlen = lens[r + 2];
    } else {
      sweep_run_id(pl, r, id, sizeof id);
      snprintf(path, sizeof path, "%s/decks/%s.ini", dir, id);
      want = pl->deck[r], wlen = pl->deck_len[r];
    }
    size_t len = 0;
    char *have = sl_text_read_file(path, SIZE_MAX, &len);
    int same = have &&
               (r < 0 ? len == wlen && !memcmp(have, want, len) : same_deck(have, len, want, wlen));
    free(have);
    if (!same)
      SL_ERROR(SL_ERR_EXISTS,
               "%s: not the sweep this sweep file makes (%s differs: the sweep "
               "file, the base deck or the softlevel binary changed); start a new one with "
               "-o DIR",
               dir, path + strlen(dir) + 1);
  }
  return SL_OK;
}

/* DIR/sweep.lock, flock'ed (exclusive) while a sweep works on DIR: two
 * sweeps never work on one directory at once.  It is taken before DIR is
 * looked at, so that of two sweeps started together the second always fails
 * here (exit 1), whatever the first has written by then.  It is fsio's
 * inheritable lock (sl_fsio_flock says why a run's directory lock is not):
 * it must live as long as GNU parallel and its jobs, also when the sweep
 * itself is killed (kill -9), or a --resume would start a second parallel
 * beside the orphaned one; run_parallel passes the descriptor on.
 * create: make the file if missing (*made = 1 then); else a missing file is
 * no lock (*fd = -1: nobody works on DIR, and a dry run writes nothing).
 * SL_OK, or SL_ERR_IO when another sweep holds it. */
static int lock_dir(const char *dir, int create, int *fd, int *made)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  int rc = sl_fsio_flock(dir, "sweep.lock", create, fd, made);
  if (rc == 1)
    SL_ERROR(SL_ERR_IO,
             "%s is in use by another softlevel sweep (%s is locked by it, its GNU "
             "parallel or its runs); wait for it to end",
             sl_text_printable(sp, sizeof sp, dir), "sweep.lock");
  return rc;
}

/* What DIR holds (DIR_EMPTY, DIR_SWEEP, DIR_OTHER: sweep_internal.h). */
static int dir_state(const char *dir, int *state)
{
  char sp[SL_TEXT_CAP(PATH_CAP)], path[PATH_CAP + 32];
  struct stat st;
  *state = DIR_EMPTY;
  if (stat(dir, &st) != 0) {
    if (errno == ENOENT) return SL_OK;
    SL_ERROR(SL_ERR_IO, "cannot examine %s: %s", sl_text_printable(sp, sizeof sp, dir),
             strerror(errno));
  }
  if (!S_ISDIR(st.st_mode))
    SL_ERROR(SL_ERR_EXISTS, "%s exists and is not a directory; choose another -o DIR",
             sl_text_printable(sp, sizeof sp, dir));
  snprintf(path, sizeof path, "%s/manifest.csv", dir);
  if (access(path, F_OK) == 0) return *state = DIR_SWEEP, SL_OK;
  DIR *d = opendir(dir);
  if (!d)
    SL_ERROR(SL_ERR_IO, "cannot read %s: %s", sl_text_printable(sp, sizeof sp, dir),
             strerror(errno));
  struct dirent *e;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") && strcmp(e->d_name, "sweep.lock") &&
        strcmp(e->d_name, ".lock")) {
      *state = DIR_OTHER;
      break;
    }
  closedir(d);
  return SL_OK;
}

/* Create dir (and its parents) or accept it empty: SL_OK, SL_ERR_EXISTS when
 * it holds something, or the error of sl_outdir_open. */
static int make_empty_dir(const char *dir)
{
  sl_outdir *od = NULL;
  int rc = sl_outdir_open(&od, dir, 0);
  sl_outdir_close(&od);
  return rc;
}

/* The checks a sweep makes of DIR before it writes anything, the same for a
 * dry run (which creates nothing and takes the lock only if sweep.lock
 * exists): DIR is locked first (*lock, -1 when none), then it must be empty
 * (*state DIR_EMPTY) or, with resume, hold a sweep (DIR_SWEEP).  A real
 * sweep creates DIR if missing.  SL_OK, SL_ERR_IO (locked), SL_ERR_EXISTS. */
int sweep_claim_dir(const char *dir, int resume, int dry_run, int *lock, int *state)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  struct stat st;
  int made = 0, rc;
  *lock = -1;
  if (!dry_run && stat(dir, &st) != 0 && errno == ENOENT) SL_TRY(make_empty_dir(dir));
  SL_TRY(dir_state(dir, state));
  /* a directory that is neither ours nor being made by a sweep (a sweep
   * makes sweep.lock before anything else): refused without a lock file */
  char path[PATH_CAP + 32];
  snprintf(path, sizeof path, "%s/sweep.lock", dir);
  if (*state == DIR_OTHER && access(path, F_OK) != 0) goto other;
  if (*state != DIR_EMPTY || access(path, F_OK) == 0 || !dry_run)
    SL_TRY(lock_dir(dir, !dry_run, lock, &made));
  if ((rc = dir_state(dir, state)) < 0) goto fail;
  if (*state == DIR_OTHER) goto other;
  if (*state == DIR_SWEEP && !resume) {
    SL_FAIL(rc, fail, SL_ERR_EXISTS,
            "%s holds a sweep already: --resume continues it (runs missing or "
            "failed), or choose another -o DIR",
            sl_text_printable(sp, sizeof sp, dir));
  }
  return SL_OK;
other: /* no --force here: a sweep never writes into other files */
  rc = SL_SET(SL_ERR_EXISTS,
              "%s exists, is not empty and holds no sweep (no manifest.csv); choose "
              "another -o DIR",
              sl_text_printable(sp, sizeof sp, dir));
fail:
  if (made) unlink(path); /* leave DIR as it was found */
  if (*lock >= 0) close(*lock);
  *lock = -1;
  return rc;
}

/* Fill the empty, locked sweep directory dir. */
int sweep_write_dir(const char *dir, const sweep *s, const plan *pl)
{
  char path[PATH_CAP + 64];
  const char *sub[3] = {"decks", "runs", "logs"};
  for (int i = 0; i < 3; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, sub[i]);
    SL_TRY(make_empty_dir(path));
  }
  size_t len = 0;
  char *src = sl_text_read_file(s->file, SIZE_MAX, &len);
  if (!src) SL_ERROR(SL_ERR_IO, "cannot read %s: %s", s->file, strerror(errno));
  snprintf(path, sizeof path, "%s/sweep.ini", dir);
  int rc = sl_output_put_file(path, src, len);
  free(src);
  SL_TRY(rc);
  for (long r = 0; r < pl->n; r++) {
    char id[32];
    sweep_run_id(pl, r, id, sizeof id);
    snprintf(path, sizeof path, "%s/decks/%s.ini", dir, id);
    SL_TRY(sl_output_put_file(path, pl->deck[r], pl->deck_len[r]));
  }
  snprintf(path, sizeof path, "%s/jobs.txt", dir);
  SL_TRY(sl_output_put_file(path, pl->jobs, pl->jobs_len));
  /* the manifest last: its presence marks a complete sweep directory */
  snprintf(path, sizeof path, "%s/manifest.csv", dir);
  return sl_output_put_file(path, pl->manifest, pl->manifest_len);
}
