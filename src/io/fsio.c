/*
 * fsio.c - the output directory, its lock and the atomic file (sl_fsio.h).
 *
 * Every result file goes through the same life cycle: created under a
 * unique name NAME.XXXXXXXX.tmp with openat(dir, O_CREAT|O_EXCL|O_NOFOLLOW),
 * written, cut back to its last complete record, fsync'ed, closed and
 * renameat() into place within the directory, then an fsync of the
 * directory (sl_fsio_rename, the one rename of src/).  The directory is
 * opened once, so nothing a path component does later (a rename, a
 * symbolic link swapped in) can send a write elsewhere.  The lock is fcntl's
 * on DIR/.lock, removed by its holder while held (take_lock checks the
 * inode after locking).
 */
#include "sl_fsio.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

#include "sl_error.h"
#include "sl_text.h"

#define PATH_CAP 4200

#define LOCK_NAME ".lock"

struct sl_outdir {
  char path[PATH_CAP]; /* as given */
  int dfd;             /* the directory, opened once */
  int lockfd;          /* DIR/.lock, locked while open */
  size_t made_top;     /* path[0, made_top) is the first directory sl_outdir_open
                          created (0: none): removed again if left empty */
};

static const char *shown(char *buf, size_t cap, const char *s)
{
  return sl_text_printable(buf, cap, s);
}

/* mkdir -p: create each missing component in turn.  *top receives the
 * length of the first component this call created (0: none). */
static int make_dirs(const char *dir, size_t *top)
{
  *top = 0;
  char path[PATH_CAP];
  struct stat st;
  size_t len = strlen(dir);
  if (len >= sizeof path)
    SL_ERROR(SL_ERR_INVALID, "output directory name too long (%zu characters)", len);
  memcpy(path, dir, len + 1);
  for (size_t i = 1; i <= len; i++) {
    if (path[i] != '/' && path[i] != '\0') continue;
    char saved = path[i];
    path[i] = '\0';
    if (mkdir(path, 0777) != 0) {
      int err = errno;
      if (err != EEXIST || stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
        SL_ERROR(SL_ERR_IO, "cannot create directory '%s': %s", path,
                 err == EEXIST ? "exists and is not a directory" : strerror(err));
    } else if (*top == 0) {
      *top = i;
    }
    path[i] = saved;
  }
  return SL_OK;
}

/* Lock DIR/.lock.  The holder removes the file when it ends (while still
 * holding it), so a lock taken on a file that is no longer the one at
 * DIR/.lock is worthless: check the inode after locking and start again.
 * *made: 1 when this call created the file. */
static int take_lock(sl_outdir *d, int *made)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  for (int attempt = 0; attempt < 1000; attempt++) {
    *made = 1;
    int fd = openat(d->dfd, LOCK_NAME, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno == EEXIST) {
      *made = 0;
      fd = openat(d->dfd, LOCK_NAME, O_RDWR | O_NOFOLLOW | O_CLOEXEC);
      if (fd < 0 && errno == ENOENT) continue; /* removed meanwhile */
    }
    if (fd < 0)
      SL_ERROR(SL_ERR_IO, "cannot open the lock file '%s/" LOCK_NAME "': %s",
               shown(sp, sizeof sp, d->path),
               errno == ELOOP ? "it is a symbolic link" : strerror(errno));
    struct stat a, b;
    if (fstat(fd, &a) != 0 || !S_ISREG(a.st_mode)) {
      close(fd);
      SL_ERROR(SL_ERR_IO, "'%s/" LOCK_NAME "' is not a regular file",
               shown(sp, sizeof sp, d->path));
    }
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    if (fcntl(fd, F_SETLK, &fl) != 0) {
      int err = errno;
      if (err != EACCES && err != EAGAIN) {
        close(fd);
        SL_ERROR(SL_ERR_IO, "cannot lock '%s/" LOCK_NAME "': %s", shown(sp, sizeof sp, d->path),
                 strerror(err));
      }
      struct flock q;
      memset(&q, 0, sizeof q);
      q.l_type = F_WRLCK;
      q.l_whence = SEEK_SET;
      long pid = fcntl(fd, F_GETLK, &q) == 0 && q.l_type != F_UNLCK ? (long)q.l_pid : 0;
      close(fd);
      if (pid > 0)
        SL_ERROR(SL_ERR_IO,
                 "%s is in use by process %ld (another softlevel run writes it); wait for "
                 "it to end or choose another -o DIR",
                 shown(sp, sizeof sp, d->path), pid);
      SL_ERROR(SL_ERR_IO,
               "%s is in use by another process; wait for it to end or choose another -o DIR",
               shown(sp, sizeof sp, d->path));
    }
    if (fstatat(d->dfd, LOCK_NAME, &b, AT_SYMLINK_NOFOLLOW) != 0 || a.st_ino != b.st_ino ||
        a.st_dev != b.st_dev) {
      close(fd);
      continue;
    }
    d->lockfd = fd;
    /* for a person who looks: who holds it */
    char text[32];
    int n = snprintf(text, sizeof text, "%ld\n", (long)getpid());
    if (ftruncate(fd, 0) == 0 && pwrite(fd, text, (size_t)n, 0) != n) {
      /* the pid in the file is informative only; the lock is what counts */
    }
    return SL_OK;
  }
  SL_ERROR(SL_ERR_IO, "cannot lock '%s/" LOCK_NAME "': it keeps being replaced",
           shown(sp, sizeof sp, d->path));
}

/* 1 when the directory holds nothing but its lock file, 0 when it holds
 * more, < 0 on error. */
static int dir_is_empty(sl_outdir *d)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  int fd = dup(d->dfd);
  DIR *dp = fd >= 0 ? fdopendir(fd) : NULL;
  if (!dp) {
    if (fd >= 0) close(fd);
    SL_ERROR(SL_ERR_IO, "cannot read output directory '%s': %s", shown(sp, sizeof sp, d->path),
             strerror(errno));
  }
  rewinddir(dp);
  int empty = 1;
  struct dirent *e;
  errno = 0;
  while ((e = readdir(dp)) != NULL) {
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") && strcmp(e->d_name, LOCK_NAME)) {
      empty = 0;
      break;
    }
  }
  int rerr = errno;
  closedir(dp);
  if (empty && rerr != 0)
    SL_ERROR(SL_ERR_IO, "cannot read output directory '%s': %s", shown(sp, sizeof sp, d->path),
             strerror(rerr));
  return empty;
}

/* The directories sl_outdir_open created for d, removed from the deepest
 * up while empty (rmdir refuses any other): a run refused after the open
 * leaves nothing behind; one that wrote a file keeps them all. */
static void remove_made(const sl_outdir *d)
{
  char path[PATH_CAP];
  snprintf(path, sizeof path, "%s", d->path);
  for (;;) {
    if (rmdir(path) != 0) return;
    size_t n = strlen(path);
    while (n > 0 && path[n - 1] == '/') n--; /* "a/b/" */
    while (n > 0 && path[n - 1] != '/') n--;
    while (n > 0 && path[n - 1] == '/') n--;
    if (n < d->made_top) return;
    path[n] = '\0';
  }
}

int sl_outdir_open(sl_outdir **out, const char *path, int force)
{
  if (!out) SL_ERROR(SL_ERR_INVALID, "sl_outdir_open: NULL argument");
  *out = NULL;
  if (!path || !*path)
    SL_ERROR(SL_ERR_USAGE, "-o: expected an output directory, got an empty name");
  char sp[SL_TEXT_CAP(PATH_CAP)];
  size_t len = strlen(path);
  if (len + 64 >= PATH_CAP)
    SL_ERROR(SL_ERR_INVALID, "output directory name too long (%zu characters)", len);
  struct stat st;
  size_t made_top = 0;
  if (stat(path, &st) == 0) {
    if (!S_ISDIR(st.st_mode))
      SL_ERROR(SL_ERR_USAGE, "output path '%s' exists and is not a directory",
               shown(sp, sizeof sp, path));
  } else if (errno == ENOENT) {
    SL_TRY(make_dirs(path, &made_top));
  } else {
    SL_ERROR(SL_ERR_IO, "cannot examine output directory '%s': %s", shown(sp, sizeof sp, path),
             strerror(errno));
  }
  sl_outdir *d = calloc(1, sizeof *d);
  if (!d) SL_ERROR(SL_ERR_NOMEM, "out of memory for the output directory");
  memcpy(d->path, path, len + 1);
  d->lockfd = -1;
  d->made_top = made_top;
  d->dfd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d->dfd < 0) {
    int err = errno;
    free(d);
    if (err == ENOTDIR)
      SL_ERROR(SL_ERR_USAGE, "output path '%s' exists and is not a directory",
               shown(sp, sizeof sp, path));
    SL_ERROR(SL_ERR_IO, "cannot open output directory '%s': %s", shown(sp, sizeof sp, path),
             strerror(err));
  }
  int made = 0;
  int rc = take_lock(d, &made);
  if (rc == SL_OK) {
    int empty = dir_is_empty(d);
    if (empty < 0)
      rc = empty;
    else if (!empty && !force)
      rc = SL_SET(SL_ERR_EXISTS,
                  "output directory '%s' exists and is not empty; use --force to "
                  "write into it (its previous results are removed first)",
                  shown(sp, sizeof sp, path));
  }
  if (rc != SL_OK) {
    if (d->lockfd >= 0) {
      if (made) unlinkat(d->dfd, LOCK_NAME, 0); /* leave it as found */
      close(d->lockfd);
    }
    close(d->dfd);
    if (d->made_top) remove_made(d);
    free(d);
    return rc;
  }
  *out = d;
  return SL_OK;
}

const char *sl_outdir_path(const sl_outdir *d) { return d ? d->path : ""; }

int sl_outdir_fd(const sl_outdir *d) { return d ? d->dfd : -1; }

int sl_outdir_open_unlocked(sl_outdir **out, const char *path)
{
  if (!out || !path) SL_ERROR(SL_ERR_INVALID, "sl_outdir_open_unlocked: NULL argument");
  *out = NULL;
  char sp[SL_TEXT_CAP(PATH_CAP)];
  size_t len = strlen(path);
  if (len + 64 >= PATH_CAP)
    SL_ERROR(SL_ERR_INVALID, "directory name too long (%zu characters)", len);
  sl_outdir *d = calloc(1, sizeof *d);
  if (!d) SL_ERROR(SL_ERR_NOMEM, "out of memory for a directory handle");
  memcpy(d->path, path, len + 1);
  d->lockfd = -1;
  d->dfd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d->dfd < 0) {
    int err = errno;
    free(d);
    SL_ERROR(SL_ERR_IO, "cannot open directory '%s': %s", shown(sp, sizeof sp, path),
             strerror(err));
  }
  *out = d;
  return SL_OK;
}

void sl_outdir_close(sl_outdir **d)
{
  if (!d || !*d) return;
  sl_outdir *q = *d;
  if (q->lockfd >= 0) {
    /* removed while held: a process waiting on the old file sees the inode
     * change and locks afresh (take_lock) */
    unlinkat(q->dfd, LOCK_NAME, 0);
    close(q->lockfd);
  }
  if (q->dfd >= 0) close(q->dfd);
  free(q);
  *d = NULL;
}

void sl_outdir_close_unused(sl_outdir **d)
{
  if (!d || !*d) return;
  sl_outdir q = **d; /* the path and what open made, for after the close */
  sl_outdir_close(d);
  if (q.made_top) remove_made(&q); /* rmdir: only while empty */
}

int sl_outdir_sync(const sl_outdir *d)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  if (fsync(d->dfd) != 0 && errno != EINVAL)
    SL_ERROR(SL_ERR_IO, "cannot fsync directory '%s': %s", shown(sp, sizeof sp, d->path),
             strerror(errno));
  return SL_OK;
}

int sl_output_default_dir(char *out, size_t cap, const char *deck, const char *suffix)
{
  return sl_output_default_dir_set(out, cap, deck, suffix, NULL, 0);
}

/* One override "section.key=value" as "key=value" in [A-Za-z0-9._=-]:
 * blanks dropped, any other character (a whole UTF-8 sequence, or one
 * byte) one '_'.  Appended to t (at most cap - 1 bytes in all). */
static void set_tag(char *t, size_t cap, const char *set)
{
  const char *eq = strchr(set, '=');
  const char *key = set;
  for (const char *c = set; *c && (!eq || c < eq); c++)
    if (*c == '.') key = c + 1;
  size_t at = strlen(t), n = strlen(key);
  for (size_t i = 0; i < n && at + 1 < cap;) {
    unsigned char c = (unsigned char)key[i];
    int step = 1;
    if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
        c == '_' || c == '=' || c == '-') {
      t[at++] = (char)c;
    } else if (c != ' ' && c != '\t') {
      int l = sl_text_utf8_len((const unsigned char *)key + i, n - i);
      step = l > 0 ? l : 1;
      t[at++] = '_';
    }
    i += (size_t)step;
  }
  t[at] = '\0';
}

/* FNV-1a, 64 bits, of n bytes, continuing from h. */
static uint64_t fnv1a(uint64_t h, const void *p, size_t n)
{
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 1099511628211ULL;
  return h;
}

int sl_output_default_dir_set(char *out, size_t cap, const char *deck, const char *suffix,
                              const char *const *sets, int nsets)
{
  if (!out || !deck || !suffix || (nsets > 0 && !sets))
    SL_ERROR(SL_ERR_INVALID, "sl_output_default_dir: NULL argument");
  /* the file name: after the last '/' (a trailing '/' cannot name a deck) */
  const char *b = strrchr(deck, '/');
  b = b ? b + 1 : deck;
  size_t n = strlen(b);
  const char *dot = strrchr(b, '.');
  if (dot && dot != b) n = (size_t)(dot - b);
  char stem[256];
  size_t at = 0;
  for (size_t i = 0; i < n;) {
    int l = sl_text_plain_len(b + i, n - i);
    if (l > 0 && at + (size_t)l <= 200) {
      memcpy(stem + at, b + i, (size_t)l);
      at += (size_t)l;
    } else if (at < 200) {
      stem[at++] = '_';
    } else {
      break;
    }
    /* an escaped character counts its whole UTF-8 sequence, or one byte */
    int step = l > 0 ? l : sl_text_utf8_len((const unsigned char *)b + i, n - i);
    i += step > 0 ? (size_t)step : 1;
  }
  stem[at] = '\0';
  /* "." and ".." are not new directories, and a hidden one would surprise */
  for (size_t i = 0; i < at && stem[i] == '.'; i++) stem[i] = '_';
  if (at == 0) snprintf(stem, sizeof stem, "deck");
  char name[SL_OUTPUT_NAME_MAX + 512];
  snprintf(name, sizeof name, "%s%s", stem, suffix);
  if (nsets > 0) {
    for (int i = 0; i < nsets; i++) {
      size_t l = strlen(name);
      if (l + 2 >= sizeof name) break;
      name[l] = '.';
      name[l + 1] = '\0';
      set_tag(name, sizeof name, sets[i]);
    }
    /* too long: cut (not inside a character) and told apart by a hash of
     * the whole name and the overrides as given */
    size_t l = strlen(name);
    if (l > SL_OUTPUT_NAME_MAX) {
      uint64_t h = fnv1a(14695981039346656037ULL, name, l);
      for (int i = 0; i < nsets; i++) h = fnv1a(h, sets[i], strlen(sets[i]) + 1);
      size_t keep = SL_OUTPUT_NAME_MAX - 17;
      while (keep > 0 && ((unsigned char)name[keep] & 0xC0) == 0x80) keep--;
      snprintf(name + keep, sizeof name - keep, "-%016" PRIx64, h);
    }
  }
  int k = snprintf(out, cap, "output/%s", name);
  if (k < 0 || (size_t)k >= cap)
    SL_ERROR(SL_ERR_INVALID, "sl_output_default_dir: %zu bytes are not enough", cap);
  return SL_OK;
}

/* ------------------------------------------------------ the atomic file */

/* A message naming DIR/NAME in printable form. */
const char *sl_fsio_where(char *buf, size_t cap, const sl_fsio_file *o, int tmp)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  snprintf(buf, cap, "%s/%s", shown(sp, sizeof sp, o->d->path), tmp ? o->tmp : o->name);
  return buf;
}

static uint32_t random32(void)
{
  uint32_t r;
  if (getrandom(&r, sizeof r, GRND_NONBLOCK) == (ssize_t)sizeof r) return r;
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  static uint32_t counter;
  return (uint32_t)ts.tv_nsec ^ ((uint32_t)getpid() << 16) ^ (++counter * 2654435761u);
}

/* Create the temporary file: O_EXCL never opens an existing file nor
 * follows a symbolic link, dangling or not; a name taken is tried again. */
int sl_fsio_create(sl_fsio_file *o, const sl_outdir *d, const char *name)
{
  memset(o, 0, sizeof *o);
  o->d = d;
  o->fd = -1;
  if (strlen(name) >= sizeof o->name)
    SL_ERROR(SL_ERR_INVALID, "file name too long (%zu bytes)", strlen(name));
  snprintf(o->name, sizeof o->name, "%s", name);
  char wb[SL_FSIO_WHERE_CAP];
  for (int k = 0; k < 100; k++) {
    snprintf(o->tmp, sizeof o->tmp, "%s.%08" PRIx32 ".tmp", name, random32());
    o->fd = openat(d->dfd, o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (o->fd >= 0) {
      o->created = 1;
      return SL_OK;
    }
    if (errno != EEXIST) break;
  }
  SL_ERROR(SL_ERR_IO, "cannot create '%s': %s", sl_fsio_where(wb, sizeof wb, o, 1),
           strerror(errno));
}

/* All of text at the end of the file; the error names the final file. */
int sl_fsio_write(sl_fsio_file *o, const void *data, size_t len)
{
  const char *text = data;
  char wb[SL_FSIO_WHERE_CAP];
  while (len > 0) {
    ssize_t k = write(o->fd, text, len);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0)
      SL_ERROR(SL_ERR_IO, "cannot write %s: %s", sl_fsio_where(wb, sizeof wb, o, 0),
               k < 0 ? strerror(errno) : "nothing written");
    text += k;
    len -= (size_t)k;
  }
  return SL_OK;
}

FILE *sl_fsio_stream(sl_fsio_file *o)
{
  char wb[SL_FSIO_WHERE_CAP];
  if (!o->f && !(o->f = fdopen(o->fd, "w"))) {
    SL_SET(SL_ERR_IO, "cannot write %s: %s", sl_fsio_where(wb, sizeof wb, o, 0), strerror(errno));
    return NULL;
  }
  o->good = -1;
  return o->f;
}

int sl_fsio_rename(int from_dfd, const char *from, int to_dfd, const char *to, const char *shown)
{
  if (renameat(from_dfd, from, to_dfd, to) != 0)
    SL_ERROR(SL_ERR_IO, "cannot rename %s into place: %s", shown, strerror(errno));
  if (fsync(to_dfd) != 0 && errno != EINVAL)
    SL_ERROR(SL_ERR_IO, "cannot fsync the directory of %s: %s", shown, strerror(errno));
  return SL_OK;
}

/* Cut to the complete records, fsync, close, rename into place. */
int sl_fsio_commit(sl_fsio_file *o)
{
  char wb[SL_FSIO_WHERE_CAP];
  if (o->f) {
    /* a failed write leaves the stream in error and errno at its cause
     * (ENOSPC, EFBIG), which the fflush of the rest repeats */
    errno = 0;
    int bad = ferror(o->f);
    bad |= fflush(o->f) != 0;
    int err = errno;
    if (bad)
      SL_ERROR(SL_ERR_IO, "cannot write %s: %s; removed, the file there before is left as it was",
               sl_fsio_where(wb, sizeof wb, o, 0), err ? strerror(err) : "write error");
  }
  if (o->good >= 0 && ftruncate(o->fd, o->good) != 0)
    SL_ERROR(SL_ERR_IO, "cannot truncate %s: %s", sl_fsio_where(wb, sizeof wb, o, 1),
             strerror(errno));
  if (fsync(o->fd) != 0)
    SL_ERROR(SL_ERR_IO, "cannot write %s: %s", sl_fsio_where(wb, sizeof wb, o, 0), strerror(errno));
  int fd = o->fd, bad;
  FILE *f = o->f;
  o->fd = -1;
  o->f = NULL;
  bad = f ? fclose(f) != 0 : close(fd) != 0;
  if (bad)
    SL_ERROR(SL_ERR_IO, "cannot write %s: %s", sl_fsio_where(wb, sizeof wb, o, 0), strerror(errno));
  SL_TRY(sl_fsio_rename(o->d->dfd, o->tmp, o->d->dfd, o->name, sl_fsio_where(wb, sizeof wb, o, 0)));
  o->renamed = 1;
  return SL_OK;
}

/* Close if open and remove the tmp file unless it became the final one. */
void sl_fsio_discard(sl_fsio_file *o)
{
  if (!o->d) return;
  if (o->f)
    fclose(o->f);
  else if (o->fd >= 0)
    close(o->fd);
  o->f = NULL;
  o->fd = -1;
  if (o->created && !o->renamed) unlinkat(o->d->dfd, o->tmp, 0);
  o->created = 0;
}

/* The whole file name under a fresh temporary name, then into place. */
int sl_fsio_put(const sl_outdir *d, const char *name, const char *text, size_t len)
{
  sl_fsio_file o;
  int rc = sl_fsio_create(&o, d, name);
  if (rc == SL_OK) rc = sl_fsio_write(&o, text, len);
  if (rc == SL_OK) {
    o.good = (off_t)len;
    rc = sl_fsio_commit(&o);
  }
  sl_fsio_discard(&o);
  return rc;
}

int sl_output_put_file(const char *path, const char *text, size_t len)
{
  if (!path || !*path || (!text && len))
    SL_ERROR(SL_ERR_INVALID, "sl_output_put_file: bad argument");
  char sp[SL_TEXT_CAP(PATH_CAP)];
  size_t n = strlen(path);
  if (n + 64 >= PATH_CAP)
    SL_ERROR(SL_ERR_INVALID, "file name too long (%zu characters): %s", n,
             shown(sp, sizeof sp, path));
  const char *slash = strrchr(path, '/');
  const char *base = slash ? slash + 1 : path;
  if (!*base)
    SL_ERROR(SL_ERR_INVALID, "'%s' names a directory, not a file", shown(sp, sizeof sp, path));
  /* a directory handle without a lock: the caller owns the directory */
  sl_outdir d = {.dfd = -1, .lockfd = -1};
  if (!slash)
    snprintf(d.path, sizeof d.path, ".");
  else if (slash == path)
    snprintf(d.path, sizeof d.path, "/");
  else
    snprintf(d.path, sizeof d.path, "%.*s", (int)(slash - path), path);
  d.dfd = open(d.path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d.dfd < 0)
    SL_ERROR(SL_ERR_IO, "cannot open directory '%s': %s", shown(sp, sizeof sp, d.path),
             strerror(errno));
  int rc = sl_fsio_put(&d, base, text ? text : "", len);
  close(d.dfd);
  return rc;
}

int sl_fsio_flock(const char *dir, const char *name, int create, int *fd, int *made)
{
  char path[PATH_CAP + 64], sp[SL_TEXT_CAP(PATH_CAP + 64)];
  if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, name) >= sizeof path)
    SL_ERROR(SL_ERR_IO, "lock file name too long: %s/%s", dir, name);
  *made = 0;
  *fd = create ? open(path, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644) : -1;
  if (*fd >= 0)
    *made = 1;
  else if (!create || errno == EEXIST)
    *fd = open(path, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (*fd < 0) {
    if (!create && errno == ENOENT) return SL_OK;
    SL_ERROR(SL_ERR_IO, "cannot open %s: %s", sl_text_printable(sp, sizeof sp, path),
             errno == ELOOP ? "it is a symbolic link" : strerror(errno));
  }
  if (flock(*fd, LOCK_EX | LOCK_NB) != 0) {
    int e = errno;
    close(*fd);
    *fd = -1;
    if (e == EWOULDBLOCK) return 1;
    SL_ERROR(SL_ERR_IO, "cannot lock %s: %s", sl_text_printable(sp, sizeof sp, path), strerror(e));
  }
  return SL_OK;
}
