/*
 * output.c - the output directory and its four files (see sl_output.h for
 * the contract a reader relies on).
 *
 * Every file goes through the same life cycle: created under a unique name
 * NAME.XXXXXXXX.tmp with openat(dir, O_CREAT|O_EXCL|O_NOFOLLOW), written with
 * write(2), cut back to its last complete record, fsync'ed, closed and
 * renameat() into place within the directory, then an fsync of the directory.
 * The directory is opened once, so nothing a path component does later
 * (a rename, a symbolic link swapped in) can send a write elsewhere.
 * profiles.csv and series.csv stay open under their temporary names between
 * snapshots; each snapshot is one write per file, not fsync'ed (a disk round
 * trip per output time), and counted complete only when both writes are
 * whole, so a failed write leaves the earlier output times intact.
 * profiles.csv: every snapshot but the first starts with the block separator
 * SL_PROFILES_BLOCK_SEP (two empty lines, for gnuplot's `index`), written in
 * the same write as its rows: after every block except the last, "\n\n",
 * and a file cut back to its complete records never ends with one.
 *
 * Numbers are printed exactly as printf("%.17g") prints them, but by a faster
 * formatter (sl_output_format_g17): one profile row costs 6 conversions and a
 * 16384-cell snapshot about 10^5, which through snprintf takes ~18 ms.  The
 * fast path scales |v| by an exact power of ten in x87 long double (64-bit
 * significand), which leaves an absolute error below 2^-6 on the 17-digit
 * integer; when the fractional part lies within 1/32 of one half (or the
 * value is zero, subnormal, huge, tiny, NaN or Inf, or long double turns
 * out not to have 64 bits at run time, as under valgrind) it hands over to
 * snprintf, so every digit it prints is the correctly rounded one.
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
#include "sl_text.h"

#define PATH_CAP 4200
/* The longest %.17g text: "-1.2345678901234567e-308". */
#define NUM_CAP 32
#define SNAP_CHUNK 1024 /* profile rows per write() */

static const char PROFILES_HEADER[] = "t_s,x_m,h_m,delta_m,us_m,p_Pa\n";
static const char SERIES_HEADER[] =
    "t_s,w_m,x_dip_m,h_dip_m,x_bump_m,h_bump_m,delta_max_m,volume_m2,T_m4,tau,w_exponent,"
    "x_thin_dip_m,thickness_dip_m,x_thick_bump_m,thickness_bump_m,h_d_fixed_m\n";
#define SERIES_COLS 16

/* ---------------------------------------------------------------- %.17g */

/* 10^0 .. 10^27 are exact in a 64-bit significand (5^27 < 2^64). */
static const long double pow10_ld[28] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,
    1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L,
    1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};

/* a * 10^k with at most two roundings; |k| <= 54. */
static long double scale10(double a, int k)
{
  long double s = (long double)a;
  int m = k < 0 ? -k : k;
  if (k >= 0) {
    if (m > 27) {
      s *= pow10_ld[27];
      m -= 27;
    }
    s *= pow10_ld[m];
  } else {
    if (m > 27) {
      s /= pow10_ld[27];
      m -= 27;
    }
    s /= pow10_ld[m];
  }
  return s;
}

/* Does long double arithmetic really carry a 64-bit significand right now?
 * Checked at run time, on every call: valgrind emulates x87 with 53 bits, and
 * the x87 precision-control word can be lowered by other code. */
static int ld_is_64bit(void)
{
  if (LDBL_MANT_DIG < 64) return 0;
  volatile long double big = 9223372036854775808.0L; /* 2^63 */
  volatile long double sum = big + 1.0L;
  return sum - big == 1.0L;
}

/* %.17g; the fast path only when ld64 (ld_is_64bit() checked by the caller). */
static int format_g17(char *buf, double v, int ld64)
{
  if (!ld64 || !isfinite(v) || v == 0.0 || fabs(v) < DBL_MIN)
    return snprintf(buf, NUM_CAP, "%.17g", v);

  const uint64_t E16 = 10000000000000000ULL, E17 = 100000000000000000ULL;
  double a = fabs(v);
  int e2;
  (void)frexp(a, &e2);
  /* X is the decimal exponent of a rounded to 17 digits: the one for which
   * round(a 10^(16-X)) lies in [10^16, 10^17).  Start from the estimate
   * floor(log10(2^(e2-1))) and correct by one if needed. */
  int X = (int)floor((e2 - 1) * 0.30102999566398120);
  uint64_t D = 0;
  int found = 0;
  for (int iter = 0; iter < 4 && !found; iter++) {
    int k = 16 - X;
    if (k > 54 || k < -54) break;
    long double s = scale10(a, k);
    long double fl = floorl(s), fr = s - fl;
    /* Too close to a rounding tie to be sure of the last digit: the error
     * bound is 10^17 2^-64 < 0.0055 after one rounding, < 0.011 after two,
     * and the margin is about three times that. */
    if (fabsl(fr - 0.5L) < (k > 27 || k < -27 ? 0.03125L : 0.015625L)) break;
    D = (uint64_t)fl + (fr > 0.5L);
    if (D < E16)
      X--;
    else if (D >= E17)
      X++;
    else
      found = 1;
  }
  if (!found) return snprintf(buf, NUM_CAP, "%.17g", v);

  /* Digits two at a time, in 32-bit arithmetic: D = hi 10^8 + lo. */
  static const char pairs[201] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  char d[17];
  uint32_t hi = (uint32_t)(D / 100000000u), lo = (uint32_t)(D % 100000000u);
  for (int i = 15; i >= 9; i -= 2) {
    memcpy(d + i, pairs + 2 * (lo % 100), 2);
    lo /= 100;
  }
  for (int i = 7; i >= 1; i -= 2) {
    memcpy(d + i, pairs + 2 * (hi % 100), 2);
    hi /= 100;
  }
  d[0] = (char)('0' + hi);
  int nd = 17; /* %g drops trailing zeros */
  while (nd > 1 && d[nd - 1] == '0') nd--;

  char *q = buf;
  if (signbit(v)) *q++ = '-';
  if (X >= -4 && X < 17) {
    if (X >= 0) {
      memcpy(q, d, (size_t)X + 1);
      q += X + 1;
      if (nd > X + 1) {
        *q++ = '.';
        memcpy(q, d + X + 1, (size_t)(nd - X - 1));
        q += nd - X - 1;
      }
    } else {
      *q++ = '0';
      *q++ = '.';
      for (int i = 0; i < -X - 1; i++) *q++ = '0';
      memcpy(q, d, (size_t)nd);
      q += nd;
    }
  } else {
    *q++ = d[0];
    if (nd > 1) {
      *q++ = '.';
      memcpy(q, d + 1, (size_t)nd - 1);
      q += nd - 1;
    }
    *q++ = 'e';
    *q++ = X < 0 ? '-' : '+';
    int ax = X < 0 ? -X : X;
    if (ax >= 100) *q++ = (char)('0' + ax / 100);
    *q++ = (char)('0' + (ax / 10) % 10);
    *q++ = (char)('0' + ax % 10);
  }
  *q = '\0';
  return (int)(q - buf);
}

int sl_output_format_g17(char *buf, double v) { return format_g17(buf, v, ld_is_64bit()); }

int sl_output_g17_fast(void) { return ld_is_64bit(); }

/* ---------------------------------------------------------- directories */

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
      SL_ERROR(SL_ERR_IO, "'%s/" LOCK_NAME "' is not a regular file", shown(sp, sizeof sp, d->path));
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
    if (empty < 0) rc = empty;
    else if (!empty && !force)
      rc = sl_error_set(SL_ERR_EXISTS, __FILE__, __LINE__, __func__,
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

/* Make what was renamed into the directory durable. */
static int sync_dir(const sl_outdir *d)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  if (fsync(d->dfd) != 0 && errno != EINVAL)
    SL_ERROR(SL_ERR_IO, "cannot fsync directory '%s': %s", shown(sp, sizeof sp, d->path),
             strerror(errno));
  return SL_OK;
}

int sl_output_default_dir(char *out, size_t cap, const char *deck, const char *suffix)
{
  if (!out || !deck || !suffix) SL_ERROR(SL_ERR_INVALID, "sl_output_default_dir: NULL argument");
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
  int k = snprintf(out, cap, "output/%s%s", stem, suffix);
  if (k < 0 || (size_t)k >= cap)
    SL_ERROR(SL_ERR_INVALID, "sl_output_default_dir: %zu bytes are not enough", cap);
  return SL_OK;
}

/* ------------------------------------------------------ one output file */

/* A file being written under a unique temporary name in the directory. */
typedef struct outfile {
  const sl_outdir *d;
  char name[32]; /* final name, e.g. "profiles.csv" */
  char tmp[64];  /* NAME.XXXXXXXX.tmp */
  int fd;        /* open while being written, else -1 */
  off_t good;    /* bytes that make complete records */
  int created;   /* tmp exists and is ours */
  int renamed;   /* tmp has become name */
} outfile;

/* A message naming DIR/NAME in printable form. */
static const char *where(char *buf, size_t cap, const outfile *o, int tmp)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  snprintf(buf, cap, "%s/%s", shown(sp, sizeof sp, o->d->path), tmp ? o->tmp : o->name);
  return buf;
}
#define WHERE_CAP (SL_TEXT_CAP(PATH_CAP) + 64)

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
static int outfile_create(outfile *o, const sl_outdir *d, const char *name)
{
  memset(o, 0, sizeof *o);
  o->d = d;
  o->fd = -1;
  snprintf(o->name, sizeof o->name, "%s", name);
  char wb[WHERE_CAP];
  for (int k = 0; k < 100; k++) {
    snprintf(o->tmp, sizeof o->tmp, "%s.%08" PRIx32 ".tmp", name, random32());
    o->fd = openat(d->dfd, o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (o->fd >= 0) {
      o->created = 1;
      return SL_OK;
    }
    if (errno != EEXIST) break;
  }
  SL_ERROR(SL_ERR_IO, "cannot create '%s': %s", where(wb, sizeof wb, o, 1), strerror(errno));
}

/* All of text at the end of the file; the error names the final file. */
static int outfile_write(outfile *o, const char *text, size_t len)
{
  char wb[WHERE_CAP];
  while (len > 0) {
    ssize_t k = write(o->fd, text, len);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0)
      SL_ERROR(SL_ERR_IO, "cannot write %s: %s", where(wb, sizeof wb, o, 0),
               k < 0 ? strerror(errno) : "nothing written");
    text += k;
    len -= (size_t)k;
  }
  return SL_OK;
}

/* Cut to the complete records, fsync, close, rename into place. */
static int outfile_commit(outfile *o)
{
  char wb[WHERE_CAP];
  if (ftruncate(o->fd, o->good) != 0)
    SL_ERROR(SL_ERR_IO, "cannot truncate %s: %s", where(wb, sizeof wb, o, 1), strerror(errno));
  if (fsync(o->fd) != 0)
    SL_ERROR(SL_ERR_IO, "cannot write %s: %s", where(wb, sizeof wb, o, 0), strerror(errno));
  int fd = o->fd;
  o->fd = -1;
  if (close(fd) != 0)
    SL_ERROR(SL_ERR_IO, "cannot write %s: %s", where(wb, sizeof wb, o, 0), strerror(errno));
  if (renameat(o->d->dfd, o->tmp, o->d->dfd, o->name) != 0)
    SL_ERROR(SL_ERR_IO, "cannot rename %s to %s: %s", where(wb, sizeof wb, o, 1), o->name,
             strerror(errno));
  o->renamed = 1;
  return SL_OK;
}

/* Close if open and remove the tmp file unless it became the final one. */
static void outfile_discard(outfile *o)
{
  if (o->fd >= 0) close(o->fd);
  o->fd = -1;
  if (o->created && !o->renamed) unlinkat(o->d->dfd, o->tmp, 0);
  o->created = 0;
}

/* The whole file name under a fresh temporary name, then into place. */
static int outfile_put(const sl_outdir *d, const char *name, const char *text, size_t len)
{
  outfile o;
  int rc = outfile_create(&o, d, name);
  if (rc == SL_OK) rc = outfile_write(&o, text, len);
  if (rc == SL_OK) {
    o.good = (off_t)len;
    rc = outfile_commit(&o);
  }
  outfile_discard(&o);
  return rc;
}

int sl_output_put_file(const char *path, const char *text, size_t len)
{
  if (!path || !*path || (!text && len)) SL_ERROR(SL_ERR_INVALID, "sl_output_put_file: bad argument");
  char sp[SL_TEXT_CAP(PATH_CAP)];
  size_t n = strlen(path);
  if (n + 64 >= PATH_CAP)
    SL_ERROR(SL_ERR_INVALID, "file name too long (%zu characters): %s", n,
             shown(sp, sizeof sp, path));
  const char *slash = strrchr(path, '/');
  const char *base = slash ? slash + 1 : path;
  if (!*base) SL_ERROR(SL_ERR_INVALID, "'%s' names a directory, not a file", shown(sp, sizeof sp, path));
  /* a directory handle without a lock: the caller owns the directory */
  sl_outdir d = {.dfd = -1, .lockfd = -1};
  if (!slash) snprintf(d.path, sizeof d.path, ".");
  else if (slash == path) snprintf(d.path, sizeof d.path, "/");
  else snprintf(d.path, sizeof d.path, "%.*s", (int)(slash - path), path);
  d.dfd = open(d.path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d.dfd < 0)
    SL_ERROR(SL_ERR_IO, "cannot open directory '%s': %s", shown(sp, sizeof sp, d.path),
             strerror(errno));
  int rc = outfile_put(&d, base, text ? text : "", len);
  close(d.dfd);
  return rc;
}

/* ----------------------------------------------------------- summary.json */

/* A number as JSON text.  JSON has no NaN or Inf: those become null.  The
 * text is our own %.17g, put in as a raw item, because cJSON's printer only
 * falls back from %1.15g to %1.17g when a tolerant comparison fails, which
 * does not round-trip every double. */
static cJSON *json_num(double v)
{
  if (!isfinite(v)) return cJSON_CreateNull();
  char text[NUM_CAP];
  sl_output_format_g17(text, v);
  return cJSON_CreateRaw(text);
}

static int add_num(cJSON *obj, const char *name, double v)
{
  cJSON *item = json_num(v);
  if (!item || !cJSON_AddItemToObject(obj, name, item)) {
    cJSON_Delete(item);
    return -1;
  }
  return 0;
}

static int add_str(cJSON *obj, const char *name, const char *s)
{
  cJSON *item = s ? cJSON_CreateString(s) : cJSON_CreateNull();
  if (!item || !cJSON_AddItemToObject(obj, name, item)) {
    cJSON_Delete(item);
    return -1;
  }
  return 0;
}

/* Every number below item as our own %.17g raw text (json_num): cJSON's
 * parser reads them exactly, its printer would not write them back so.
 * Returns -1 when out of memory. */
static int numbers_raw(cJSON *item)
{
  for (cJSON *c = item->child; c; c = c->next) {
    if (cJSON_IsNumber(c)) {
      cJSON *r = json_num(c->valuedouble);
      /* the member's name moves to the replacement (ViaPointer keeps none) */
      if (r && c->string && !(r->string = strdup(c->string))) {
        cJSON_Delete(r);
        return -1;
      }
      if (!r || !cJSON_ReplaceItemViaPointer(item, c, r)) {
        cJSON_Delete(r);
        return -1;
      }
      c = r;
    } else if (numbers_raw(c) < 0) {
      return -1;
    }
  }
  return 0;
}

/* Build the summary; NULL when cJSON runs out of memory. */
static cJSON *summary_build(const sl_params *p, const sl_run_info *info)
{
  cJSON *root = cJSON_CreateObject();
  if (!root) return NULL;
  int bad = 0;
  const char *status = info->status ? info->status : "failed";
  bad |= add_str(root, "status", status);
  bad |= add_str(root, "message", info->message);
  bad |= add_str(root, "command", info->command);
  bad |= add_str(root, "version", SL_VERSION);
  /* valid UTF-8 whatever the path's bytes: those that are not UTF-8 become
   * U+FFFD, and then deck_hex holds the exact bytes */
  static char deck_utf8[SL_TEXT_CAP(SL_PATH_CAP)];
  if (sl_text_utf8(deck_utf8, sizeof deck_utf8, p->deck_path)) {
    bad |= add_str(root, "deck", p->deck_path);
  } else {
    static char hex[2 * SL_PATH_CAP + 1];
    size_t n = strlen(p->deck_path);
    for (size_t i = 0; i < n; i++)
      snprintf(hex + 2 * i, 3, "%02x", (unsigned)(unsigned char)p->deck_path[i]);
    hex[2 * n] = '\0';
    bad |= add_str(root, "deck", deck_utf8);
    bad |= add_str(root, "deck_hex", hex);
  }
  if (!strcmp(status, "running")) bad |= add_num(root, "pid", (double)getpid());
  bad |= add_num(root, "t_reached_s", info->t_reached_s);
  bad |= add_num(root, "t_start_s", info->t_start_s);
  if ((strcmp(status, "ok") != 0 && strcmp(status, "running") != 0) || info->cvode_flag != 0) {
    bad |= add_num(root, "cvode_flag", info->cvode_flag);
    bad |= add_str(root, "cvode_flag_name", info->cvode_flag_name);
  }
  bad |= add_num(root, "wall_s", info->wall_s);
  bad |= add_num(root, "cpu_s", info->cpu_s);
  bad |= add_num(root, "peak_rss_kB", (double)info->peak_rss_kb);

  cJSON *par = cJSON_AddObjectToObject(root, "parameters");
  if (!par) bad = 1;
  else {
    bad |= add_num(par, "h1_m", p->h1);
    bad |= add_num(par, "h2_m", p->h2);
    bad |= add_num(par, "h0_m", sl_params_h0(p));
    bad |= add_num(par, "gamma_N_per_m", p->gamma);
    bad |= add_num(par, "eta_Pa_s", p->eta);
    bad |= add_str(par, "substrate", sl_deck_choice_name("substrate", "type", (int)p->substrate));
    bad |= add_num(par, "mu_Pa", p->mu);
    bad |= add_num(par, "s0_m", p->s0);
    /* `linear` solves the linearised equation whatever the deck says: the
     * mobility h0^3/(3 eta) and the drag h0 du_s/dt (docs/model.md §5) */
    int lin = info->command && !strcmp(info->command, "linear");
    bad |= add_str(par, "mobility",
                   lin ? "linear" : sl_deck_choice_name("model", "mobility", (int)p->mobility));
    bad |= add_str(par, "drag",
                   lin ? "linear" : sl_deck_choice_name("model", "drag", (int)p->drag));
    bad |= add_str(par, "liquid", sl_deck_choice_name("model", "liquid", (int)p->liquid));
    bad |= add_str(par, "wall_shear", sl_deck_choice_name("model", "wall_shear", (int)p->wall_shear));
    bad |= add_num(par, "rtol", p->rtol);
    bad |= add_num(par, "atol_m", p->atol);
    bad |= add_num(par, "maxl", p->maxl);
    bad |= add_num(par, "epslin", p->epslin);
    bad |= add_num(par, "prec_band", p->prec_band);
    bad |= add_num(par, "max_steps", (double)p->max_steps);
    bad |= add_num(par, "inner_tol", p->inner_tol);
    /* [time] series: series.csv rows between the profiles (compare, plot) */
    bad |= add_num(par, "series_count", (double)p->series_count);
    bad |= add_num(par, "series_first_s", p->series_count > 0 ? p->series_first : NAN);
    bad |= add_num(par, "series_last_s", p->series_count > 0 ? p->series_last : NAN);
  }

  /* the scale of the start (h2, or a profile's height range): what compare
   * measures differences in; absent while it is not known */
  if (info->scale_m > 0.0) bad |= add_num(root, "scale_m", info->scale_m);

  cJSON *grid = cJSON_AddObjectToObject(root, "grid");
  if (!grid) bad = 1;
  else {
    bad |= add_num(grid, "cells", (double)p->cells);
    bad |= add_num(grid, "order", (double)(p->order == 4 ? 4 : 2));
    bad |= add_num(grid, "xmin_m", p->xmin);
    bad |= add_num(grid, "xmax_m", p->xmax);
    bad |= add_num(grid, "dx_m", p->cells > 0 ? (p->xmax - p->xmin) / (double)p->cells : NAN);
  }

  cJSON *times = cJSON_AddArrayToObject(root, "output_times_s");
  if (!times) bad = 1;
  size_t nt = p->n_outputs < SL_MAX_OUTPUTS ? p->n_outputs : SL_MAX_OUTPUTS;
  for (size_t i = 0; times && i < nt; i++) {
    cJSON *item = json_num(p->t_out[i]);
    if (!item || !cJSON_AddItemToArray(times, item)) {
      cJSON_Delete(item);
      bad = 1;
    }
  }

  if (info->has_stats) {
    const sl_solver_stats *s = &info->stats;
    cJSON *sol = cJSON_AddObjectToObject(root, "solver");
    if (!sol) bad = 1;
    else {
      bad |= add_num(sol, "steps", (double)s->steps);
      bad |= add_num(sol, "rhs_evals", (double)s->rhs_evals);
      bad |= add_num(sol, "newton_iters", (double)s->newton_iters);
      bad |= add_num(sol, "krylov_iters", (double)s->krylov_iters);
      bad |= add_num(sol, "prec_setups", (double)s->prec_setups);
      bad |= add_num(sol, "prec_solves", (double)s->prec_solves);
      bad |= add_num(sol, "err_test_fails", (double)s->err_test_fails);
      bad |= add_num(sol, "newton_conv_fails", (double)s->newton_conv_fails);
      bad |= add_num(sol, "krylov_conv_fails", (double)s->krylov_conv_fails);
      bad |= add_num(sol, "jtimes_evals", (double)s->jtimes_evals);
      bad |= add_num(sol, "rhs_evals_jtimes", (double)s->rhs_evals_jtimes);
      bad |= add_num(sol, "jac_evals", (double)s->jac_evals);
      bad |= add_num(sol, "inner_iters", (double)s->inner_iters);
      bad |= add_num(sol, "rhs_recoverable", (double)s->rhs_recoverable);
      bad |= add_num(sol, "last_order", s->last_order);
      bad |= add_num(sol, "first_step_s", s->first_step_s);
      bad |= add_num(sol, "last_step_s", s->last_step_s);
      bad |= add_num(sol, "krylov_per_newton",
                     s->newton_iters > 0 ? (double)s->krylov_iters / (double)s->newton_iters
                                         : NAN);
    }
  }
  if (info->layer_cells > 0) { /* the initial layer of the fourth-order scheme (driver.c) */
    const sl_solver_stats *s = &info->layer;
    cJSON *ly = cJSON_AddObjectToObject(root, "initial_layer");
    if (!ly) bad = 1;
    else {
      bad |= add_num(ly, "cells", (double)info->layer_cells);
      bad |= add_num(ly, "t_end_s", info->layer_t_s);
      bad |= add_num(ly, "steps", (double)s->steps);
      bad |= add_num(ly, "rhs_evals", (double)s->rhs_evals);
      bad |= add_num(ly, "newton_iters", (double)s->newton_iters);
      bad |= add_num(ly, "krylov_iters", (double)s->krylov_iters);
      bad |= add_num(ly, "prec_setups", (double)s->prec_setups);
      bad |= add_num(ly, "err_test_fails", (double)s->err_test_fails);
      bad |= add_num(ly, "newton_conv_fails", (double)s->newton_conv_fails);
      bad |= add_num(ly, "wall_s", info->layer_wall_s);
    }
  }
  if (info->extra_json) {
    /* members made by another module (sl_accuracy), moved over whole */
    cJSON *x = cJSON_Parse(info->extra_json);
    if (!x || numbers_raw(x) < 0) bad = 1;
    while (x && x->child) {
      cJSON *m = cJSON_DetachItemViaPointer(x, x->child);
      if (!cJSON_AddItemToObject(root, m->string, m)) {
        cJSON_Delete(m);
        bad = 1;
        break;
      }
    }
    cJSON_Delete(x);
  }
  if (bad) {
    cJSON_Delete(root);
    return NULL;
  }
  return root;
}

/* ---------------------------------------------------------------- writer */

static const char *const OUTPUTS[] = {"profiles.csv", "series.csv", "deck.ini"};

struct sl_writer {
  sl_outdir *d;
  const char *command;
  outfile prof, series;
  outfile reserve; /* the space of the final summary.json, taken at open */
  char *buf;       /* one formatted snapshot */
  size_t cap;
  long snapshots;  /* complete output times in the files */
  double t_first;  /* s, the first of them (t_start_s in summary.json) */
  double t_last;   /* s, the last of them */
  int broken;      /* a snapshot could not be written */
  char reason[2048];
  int finished;
  int resume;      /* sl_writer_resume: the previous result stays until finish */
  int new_deck;    /* sl_writer_resume: deck.ini is rewritten at finish */
};

/* summary.json text for info (malloc'ed, cJSON_free), or NULL with the
 * error recorded. */
static char *summary_text(const sl_params *p, const sl_run_info *info)
{
  cJSON *root = summary_build(p, info);
  if (!root) {
    sl_error_set(SL_ERR_LIB, __FILE__, __LINE__, __func__,
                 "cJSON could not build summary.json (out of memory)");
    return NULL;
  }
  char *text = cJSON_Print(root);
  cJSON_Delete(root);
  if (!text)
    sl_error_set(SL_ERR_LIB, __FILE__, __LINE__, __func__,
                 "cJSON could not print summary.json (out of memory)");
  return text;
}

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
  char *text = summary_text(p, &in);
  if (!text) return SL_ERR_LIB;
  *text_out = text;
  return SL_OK;
}

/* Remove temporary files of ours (nobody else holds the lock, so they are
 * stale: a process killed mid-run). */
static int remove_stale(sl_writer *w)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  int fd = dup(w->d->dfd);
  DIR *dp = fd >= 0 ? fdopendir(fd) : NULL;
  if (!dp) {
    if (fd >= 0) close(fd);
    SL_ERROR(SL_ERR_IO, "cannot read output directory '%s': %s", shown(sp, sizeof sp, w->d->path),
             strerror(errno));
  }
  rewinddir(dp);
  static const char *const ours[] = {"profiles.csv.", "series.csv.", "deck.ini.",
                                     "summary.json."};
  struct dirent *e;
  while ((e = readdir(dp)) != NULL) {
    size_t n = strlen(e->d_name);
    if (n < 5 || strcmp(e->d_name + n - 4, ".tmp")) continue;
    for (size_t i = 0; i < sizeof ours / sizeof *ours; i++) {
      size_t k = strlen(ours[i]);
      /* NAME.tmp (softlevel 0.1.0) or NAME.XXXXXXXX.tmp */
      if (strncmp(e->d_name, ours[i], k) || !(n == k + 3 || n == k + 12)) continue;
      struct stat st;
      if (fstatat(w->d->dfd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 &&
          (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode)))
        unlinkat(w->d->dfd, e->d_name, 0);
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
    if (unlinkat(w->d->dfd, OUTPUTS[i], 0) != 0 && errno != ENOENT)
      SL_ERROR(SL_ERR_IO, "cannot remove the previous %s/%s: %s",
               shown(sp, sizeof sp, w->d->path), OUTPUTS[i], strerror(errno));
  return remove_stale(w);
}

/* Reserve len bytes for the final summary.json: on a full disk the run can
 * still say why it stopped. */
static int reserve_summary(sl_writer *w, size_t len)
{
  SL_TRY(outfile_create(&w->reserve, w->d, "summary.json"));
  int err = posix_fallocate(w->reserve.fd, 0, (off_t)len);
  if (err == EOPNOTSUPP || err == EINVAL) { /* no fallocate here: write it */
    char zero[4096] = {0};
    for (size_t at = 0; at < len; at += sizeof zero) {
      size_t k = len - at < sizeof zero ? len - at : sizeof zero;
      SL_TRY(outfile_write(&w->reserve, zero, k));
    }
    err = 0;
  }
  char wb[WHERE_CAP];
  if (err)
    SL_ERROR(SL_ERR_IO, "cannot reserve %zu bytes for %s: %s", len,
             where(wb, sizeof wb, &w->reserve, 0), strerror(err));
  return SL_OK;
}

/* The final summary.json into the reserved file (overwriting its blocks
 * needs no new space), then into place. */
static int write_summary(sl_writer *w, const sl_params *p, const sl_run_info *info)
{
  char *text = summary_text(p, info);
  if (!text) return SL_ERR_LIB;
  size_t len = strlen(text);
  outfile *o = &w->reserve;
  int rc = SL_OK;
  if (o->fd < 0) rc = outfile_create(o, w->d, "summary.json");
  char wb[WHERE_CAP];
  size_t done = 0;
  while (rc == SL_OK && done < len) {
    ssize_t k = pwrite(o->fd, text + done, len - done, (off_t)done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0)
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "cannot write %s: %s",
                        where(wb, sizeof wb, o, 0), k < 0 ? strerror(errno) : "nothing written");
    else
      done += (size_t)k;
  }
  if (rc == SL_OK && pwrite(o->fd, "\n", 1, (off_t)len) != 1)
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "cannot write %s: %s",
                      where(wb, sizeof wb, o, 0), strerror(errno));
  cJSON_free(text);
  if (rc == SL_OK) {
    o->good = (off_t)len + 1;
    rc = outfile_commit(o);
  }
  outfile_discard(o);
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
  (void)sync_dir(w->d);
  sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "%s", saved);
}

/* d/deck.ini: p's effective deck (sl_deck_write), put into place whole. */
static int put_deck(const sl_outdir *d, const sl_params *p)
{
  outfile deck;
  char wb[WHERE_CAP];
  int rc = outfile_create(&deck, d, "deck.ini");
  if (rc != SL_OK) return rc;
  int fd2 = dup(deck.fd);
  FILE *f = fd2 >= 0 ? fdopen(fd2, "w") : NULL;
  if (!f) {
    if (fd2 >= 0) close(fd2);
    rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "cannot write %s: %s",
                      where(wb, sizeof wb, &deck, 0), strerror(errno));
  } else {
    rc = sl_deck_write(f, p);
    int cerr = fclose(f) != 0 ? errno : 0;
    if (rc == SL_OK && cerr)
      rc = sl_error_set(SL_ERR_IO, __FILE__, __LINE__, __func__, "cannot write %s: %s",
                        where(wb, sizeof wb, &deck, 0), strerror(cerr));
  }
  if (rc == SL_OK) {
    struct stat st;
    deck.good = fstat(deck.fd, &st) == 0 ? st.st_size : 0;
    rc = outfile_commit(&deck);
  }
  outfile_discard(&deck);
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
  if (rc == SL_OK) rc = outfile_put(d, "summary.json", text, running_len);
  cJSON_free(text);
  if (rc != SL_OK) {
    sl_writer_destroy(&w);
    return rc;
  }
  rc = remove_previous(w);
  if (rc == SL_OK) rc = sync_dir(d);
  if (rc == SL_OK) rc = put_deck(d, p);
  if (rc == SL_OK) rc = outfile_create(&w->prof, d, "profiles.csv");
  if (rc == SL_OK) rc = outfile_write(&w->prof, PROFILES_HEADER, sizeof PROFILES_HEADER - 1);
  if (rc == SL_OK) rc = outfile_create(&w->series, d, "series.csv");
  if (rc == SL_OK) rc = outfile_write(&w->series, SERIES_HEADER, sizeof SERIES_HEADER - 1);
  w->prof.good = sizeof PROFILES_HEADER - 1;
  w->series.good = sizeof SERIES_HEADER - 1;
  /* the final summary adds the message, the solver counters and times:
   * a few kB beyond the running one */
  if (rc == SL_OK) rc = reserve_summary(w, 2 * running_len + 16384);
  if (rc == SL_OK) rc = sync_dir(d);
  if (rc != SL_OK) {
    outfile_discard(&w->prof);
    outfile_discard(&w->series);
    summary_failed(w, p);
    rc = SL_ERR_IO;
    sl_writer_destroy(&w);
    return rc;
  }
  *wp = w;
  return SL_OK;
}

/* Copy into o (after its header) the rows of DIR/name whose t_s, the first
 * field, is at most t_keep; *rows receives their number, *t_last the last
 * t_s copied.  The file is one softlevel wrote and renamed into place, so
 * every row in it is whole; a row without its '\n' is refused all the
 * same. */
static int copy_rows(outfile *o, const sl_outdir *d, const char *name, const char *header,
                     double t_keep, long *rows, double *t_first, double *t_last)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  int fd = openat(d->dfd, name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  FILE *f = fd >= 0 ? fdopen(fd, "r") : NULL;
  if (!f) {
    int err = errno;
    if (fd >= 0) close(fd);
    SL_ERROR(SL_ERR_DECK, "--resume: cannot read %s/%s: %s", shown(sp, sizeof sp, d->path), name,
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
                      shown(sp, sizeof sp, d->path), name);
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
                        "--resume: %s/%s:%ld: not a complete row", shown(sp, sizeof sp, d->path),
                        name, ln);
      break;
    }
    if (t > t_keep) break;
    if (blank) {
      if (*rows == 0 || blank != 2) {
        rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                          "--resume: %s/%s:%ld: %d empty lines before this row (two separate "
                          "output times, nothing else does)",
                          shown(sp, sizeof sp, d->path), name, ln, blank);
        break;
      }
      if (used + 2 > bufcap) {
        rc = outfile_write(o, buf, used);
        used = 0;
        if (rc != SL_OK) break;
      }
      memcpy(buf + used, "\n\n", 2);
      used += 2;
      o->good += 2;
      blank = 0;
    }
    if (used + (size_t)len > bufcap) {
      rc = outfile_write(o, buf, used);
      used = 0;
    }
    if (rc != SL_OK) break;
    if ((size_t)len > bufcap) {
      rc = outfile_write(o, line, (size_t)len);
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
                      shown(sp, sizeof sp, d->path), name, strerror(errno));
  if (rc == SL_OK && used) rc = outfile_write(o, buf, used);
  free(buf);
  free(line);
  fclose(f);
  return rc;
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
  if (rc == SL_OK) rc = outfile_create(&w->prof, d, "profiles.csv");
  if (rc == SL_OK) rc = outfile_write(&w->prof, PROFILES_HEADER, sizeof PROFILES_HEADER - 1);
  w->prof.good = sizeof PROFILES_HEADER - 1;
  if (rc == SL_OK) rc = copy_rows(&w->prof, d, "profiles.csv", PROFILES_HEADER, t_keep_s, &prow, &t_first, &pt);
  if (rc == SL_OK) rc = outfile_create(&w->series, d, "series.csv");
  if (rc == SL_OK) rc = outfile_write(&w->series, SERIES_HEADER, sizeof SERIES_HEADER - 1);
  w->series.good = sizeof SERIES_HEADER - 1;
  if (rc == SL_OK) rc = copy_rows(&w->series, d, "series.csv", SERIES_HEADER, t_keep_s, &srow, &st0, &st);
  /* both files end at t_keep, with one block of cells rows per series row
   * (with a dense series, [time] series_count, at least as many series rows
   * as blocks) */
  long blocks = p->cells > 0 ? prow / p->cells : 0;
  if (rc == SL_OK &&
      (pt != t_keep_s || st != t_keep_s || st0 != t_first || prow != blocks * p->cells ||
       (p->series_count > 0 ? srow < blocks : srow != blocks)))
    rc = sl_error_set(SL_ERR_DECK, __FILE__, __LINE__, __func__,
                      "--resume: %s/profiles.csv (%ld rows up to t = %.17g s) and series.csv "
                      "(%ld rows up to t = %.17g s) do not hold the same output times of %ld "
                      "cells each, up to %.17g s",
                      shown(sp, sizeof sp, d->path), prow, pt, srow, st, p->cells, t_keep_s);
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
    q += format_g17(q, v[j], ld64);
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
    if (isfinite(v[j])) q += format_g17(q, v[j], ld64);
    *q++ = j + 1 < k ? ',' : '\n';
  }
  return q;
}

/* The series.csv row of o, in SERIES_HEADER's order; returns its end. */
static char *series_line(char *line, const sl_obs *o, int ld64)
{
  double r[SERIES_COLS] = {o->t,          o->w,          o->x_dip,          o->h_dip,
                           o->x_bump,     o->h_bump,     o->delta_max,      o->volume,
                           o->T_m4,       o->tau,        o->w_exponent,     o->x_thin_dip,
                           o->thickness_dip, o->x_thick_bump, o->thickness_bump, o->h_d_fixed};
  return put_series_row(line, r, SERIES_COLS, ld64);
}

int sl_writer_series(sl_writer *w, const sl_obs *o)
{
  if (!w || !o) SL_ERROR(SL_ERR_INVALID, "sl_writer_series: NULL argument");
  if (w->finished || w->series.fd < 0)
    SL_ERROR(SL_ERR_INVALID, "sl_writer_series: the writer is already finished");
  if (w->broken)
    SL_ERROR(SL_ERR_INVALID, "sl_writer_series: an earlier snapshot failed: %s", w->reason);
  char line[SERIES_COLS * NUM_CAP + 1];
  char *e = series_line(line, o, ld_is_64bit());
  size_t slen = (size_t)(e - line);
  int rc = outfile_write(&w->series, line, slen);
  if (rc != SL_OK) {
    w->broken = 1;
    snprintf(w->reason, sizeof w->reason,
             "%s; the %ld output times before t = %.6g s are kept", sl_error_message(),
             w->snapshots, o->t);
    return sl_error_set(rc, __FILE__, __LINE__, __func__, "%s", w->reason);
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
   * before.  Each row holds at most 6 numbers of NUM_CAP - 1 characters +
   * separators; then the block separator and a NUL. */
  size_t need = (size_t)SNAP_CHUNK * (6 * NUM_CAP) + sizeof SL_PROFILES_BLOCK_SEP;
  if (need > w->cap) {
    char *nb = realloc(w->buf, need);
    if (!nb) SL_ERROR(SL_ERR_NOMEM, "out of memory for a %ld-cell snapshot", s->n);
    w->buf = nb;
    w->cap = need;
  }
  const int ld64 = ld_is_64bit(); /* once per snapshot, not per number */
  char tb[NUM_CAP];
  size_t tl = (size_t)format_g17(tb, s->t, ld64);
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
      rc = outfile_write(&w->prof, w->buf, len);
      plen += len;
      q = w->buf;
    }
  }
  char line[SERIES_COLS * NUM_CAP + 1];
  char *e = series_line(line, o, ld64);
  size_t slen = (size_t)(e - line);
  if (rc == SL_OK) rc = outfile_write(&w->series, line, slen);
  if (rc != SL_OK) {
    /* the files end at the last complete output time (finish cuts them) */
    w->broken = 1;
    snprintf(w->reason, sizeof w->reason,
             "%s; the %ld output times before t = %.6g s are kept", sl_error_message(),
             w->snapshots, s->t);
    return sl_error_set(rc, __FILE__, __LINE__, __func__, "%s", w->reason);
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
    if (rc == SL_OK) rc = outfile_put(w->d, "summary.json", text, strlen(text));
    cJSON_free(text);
    if (rc == SL_OK) rc = sync_dir(w->d);
    if (rc != SL_OK) return rc; /* the previous result still stands */
    if (w->new_deck && (rc = put_deck(w->d, p)) != SL_OK) {
      outfile_discard(&w->prof);
      outfile_discard(&w->series);
      summary_failed(w, p);
      return rc;
    }
  }
  rc = outfile_commit(&w->prof);
  if (rc == SL_OK) rc = outfile_commit(&w->series);
  if (rc != SL_OK) {
    /* a file could not be put into place: the directory is incomplete,
     * and summary.json says so rather than "ok" */
    outfile_discard(&w->prof);
    outfile_discard(&w->series);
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
  return sync_dir(w->d);
}

void sl_writer_destroy(sl_writer **w)
{
  if (!w || !*w) return;
  sl_writer *q = *w;
  if (q->prof.d) outfile_discard(&q->prof);
  if (q->series.d) outfile_discard(&q->series);
  if (q->reserve.d) outfile_discard(&q->reserve);
  free(q->buf);
  free(q);
  *w = NULL;
}
