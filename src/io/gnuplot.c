/*
 * gnuplot.c - the one gnuplot driver (sl_gnuplot.h says what it promises).
 *
 * Files: the private directory is made with mkdtemp next to the PNG (the
 * same file system, so the final rename is atomic) and opened once; every
 * file in it is created relative to that descriptor with
 * O_CREAT|O_EXCL|O_NOFOLLOW under a fixed name, and gnuplot is started with
 * it as its working directory (posix_spawn_file_actions_addfchdir_np, glibc
 * 2.29, musl 1.1.24, FreeBSD 13.1, macOS 10.15).  fsio's atomic file
 * (sl_fsio_file, NAME.XXXXXXXX.tmp beside NAME, written by us) cannot serve
 * here: its temporary names are made from the final name, which is exactly
 * what gnuplot must not be given, and the PNG is written by another
 * process.  What is kept from it: a directory opened once, O_EXCL and
 * O_NOFOLLOW, the fsync of the file, and its rename into place
 * (sl_fsio_rename: renameat, then the fsync of the directory).
 *
 * Removal: only the names this module created are unlinked, then the
 * directory is removed; a file that something else put there (which nothing
 * should) keeps the directory, rather than being deleted unseen.
 */
#define _GNU_SOURCE /* posix_spawn_file_actions_addfchdir_np (glibc declares it under _GNU_SOURCE) */
#include "sl_gnuplot.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sl_error.h"
#include "sl_fsio.h"
#include "sl_text.h"

extern char **environ;

#define PATH_CAP 4096
#define MAX_FILES 64
#define SCRIPT "script.gp"
#define OUT "out.png"
#define PRIVATE ".softlevel-gnuplot-XXXXXX"

struct sl_gnuplot {
  char png[PATH_CAP];                /* as given */
  char shown[SL_TEXT_CAP(PATH_CAP)]; /* png for messages */
  char base[NAME_MAX + 1];           /* its last component */
  char priv[sizeof PRIVATE];         /* the private directory's name in dfd */
  int dfd, pfd;                      /* png's directory, the private one */
  FILE *script;
  FILE *data[MAX_FILES];
  int ndata, ninput;
  char made[2 * MAX_FILES + 2][16]; /* names created in pfd */
  int nmade;
};

int sl_gnuplot_check_target(const char *png, const char *what)
{
  char sp[SL_TEXT_CAP(512)], cut[512];
  snprintf(cut, sizeof cut, "%s", png ? png : "");
  sl_text_printable(sp, sizeof sp, cut);
  if (!png || !*png) SL_ERROR(SL_ERR_USAGE, "%s: an empty name cannot be drawn", what);
  struct stat st;
  size_t n = strlen(png);
  if (png[n - 1] == '/' || (stat(png, &st) == 0 && S_ISDIR(st.st_mode)))
    SL_ERROR(SL_ERR_USAGE,
             "%s '%s' is a directory: the picture needs a file name (e.g. "
             "'%s%splot.png')",
             what, sp, sp, png[n - 1] == '/' ? "" : "/");
  if (n >= PATH_CAP - 64) SL_ERROR(SL_ERR_USAGE, "%s: path too long (%zu bytes)", what, n);
  return SL_OK;
}

void sl_gnuplot_quote(FILE *f, const char *s)
{
  char cut[512], shown[SL_TEXT_CAP(512)];
  snprintf(cut, sizeof cut, "%s", s);
  sl_text_gnuplot_quoted(f, sl_text_printable(shown, sizeof shown, cut));
}

/* A new file name in the private directory, opened for writing. */
static int create(sl_gnuplot *g, const char *name, FILE **f)
{
  if (g->nmade == (int)(sizeof g->made / sizeof g->made[0]))
    SL_ERROR(SL_ERR_INVALID, "sl_gnuplot: more than %d files", MAX_FILES);
  int fd = openat(g->pfd, name, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0)
    SL_ERROR(SL_ERR_IO, "cannot create the gnuplot files next to '%s': %s", g->shown,
             strerror(errno));
  snprintf(g->made[g->nmade++], sizeof g->made[0], "%s", name);
  if (!(*f = fdopen(fd, "w"))) {
    close(fd);
    SL_ERROR(SL_ERR_NOMEM, "out of memory");
  }
  return SL_OK;
}

int sl_gnuplot_open(sl_gnuplot **out, const char *png, int width, int height)
{
  if (!out || !png) SL_ERROR(SL_ERR_INVALID, "sl_gnuplot_open: NULL argument");
  *out = NULL;
  SL_TRY(sl_gnuplot_check_target(png, "the picture"));
  sl_gnuplot *g = calloc(1, sizeof *g);
  if (!g) SL_ERROR(SL_ERR_NOMEM, "out of memory");
  g->dfd = g->pfd = -1;
  snprintf(g->png, sizeof g->png, "%s", png);
  sl_text_printable(g->shown, sizeof g->shown, png);
  const char *slash = strrchr(png, '/');
  const char *base = slash ? slash + 1 : png;
  char dir[PATH_CAP], tmpl[PATH_CAP + sizeof PRIVATE + 1];
  int rc = SL_OK;
  if (strlen(base) > NAME_MAX) {
    SL_FAIL(rc, fail, SL_ERR_USAGE, "'%s': the file name is longer than %d bytes", g->shown,
            NAME_MAX);
  }
  snprintf(g->base, sizeof g->base, "%s", base);
  if (!slash)
    snprintf(dir, sizeof dir, ".");
  else if (slash == png)
    snprintf(dir, sizeof dir, "/");
  else
    snprintf(dir, sizeof dir, "%.*s", (int)(slash - png), png);
  g->dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  snprintf(tmpl, sizeof tmpl, "%s/%s", dir, PRIVATE);
  if (g->dfd < 0 || !mkdtemp(tmpl)) {
    SL_FAIL(rc, fail, SL_ERR_IO, "cannot create a directory next to '%s' for gnuplot: %s", g->shown,
            strerror(errno));
  }
  snprintf(g->priv, sizeof g->priv, "%s", strrchr(tmpl, '/') + 1);
  g->pfd = openat(g->dfd, g->priv, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (g->pfd < 0) {
    SL_FAIL(rc, fail, SL_ERR_IO, "cannot open '%s/%s': %s", dir, g->priv, strerror(errno));
  }
  if ((rc = create(g, SCRIPT, &g->script)) < 0) goto fail;
  fprintf(g->script,
          "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
          "  set terminal pngcairo size %d,%d font ',11'\n"
          "} else {\n  set terminal png size %d,%d\n}\n"
          "set output '" OUT "'\n",
          width, height, width, height);
  *out = g;
  return SL_OK;
fail:
  sl_gnuplot_destroy(&g);
  return rc;
}

int sl_gnuplot_input(sl_gnuplot *g, const char *path, char *name)
{
  char *abs = realpath(path, NULL);
  if (!abs) {
    char sp[SL_TEXT_CAP(PATH_CAP)], cut[PATH_CAP];
    snprintf(cut, sizeof cut, "%s", path);
    SL_ERROR(SL_ERR_IO, "cannot resolve '%s': %s", sl_text_printable(sp, sizeof sp, cut),
             strerror(errno));
  }
  if (g->nmade == (int)(sizeof g->made / sizeof g->made[0])) {
    free(abs);
    SL_ERROR(SL_ERR_INVALID, "sl_gnuplot: more than %d files", MAX_FILES);
  }
  snprintf(name, 16, "in%d", ++g->ninput);
  int bad = symlinkat(abs, g->pfd, name) != 0;
  int err = errno;
  free(abs);
  if (bad)
    SL_ERROR(SL_ERR_IO, "cannot create the gnuplot files next to '%s': %s", g->shown,
             strerror(err));
  snprintf(g->made[g->nmade++], sizeof g->made[0], "%s", name);
  return SL_OK;
}

int sl_gnuplot_data(sl_gnuplot *g, FILE **f, char *name)
{
  if (g->ndata == MAX_FILES) SL_ERROR(SL_ERR_INVALID, "sl_gnuplot: more than %d files", MAX_FILES);
  snprintf(name, 16, "data%d", g->ndata + 1);
  SL_TRY(create(g, name, f));
  g->data[g->ndata++] = *f;
  return SL_OK;
}

FILE *sl_gnuplot_script(sl_gnuplot *g) { return g->script; }

/* Close f (an error of any write to it included); 0 when all went well. */
static int close_checked(FILE **f)
{
  if (!*f) return 0;
  int bad = ferror(*f);
  bad |= fclose(*f) != 0;
  *f = NULL;
  return bad;
}

static int not_on_path(const sl_gnuplot *g)
{
  SL_ERROR(SL_ERR_IO,
           "gnuplot is not on PATH: it draws '%s' (Debian: apt-get install "
           "gnuplot-nox, or make deps)",
           g->shown);
}

/* `gnuplot script.gp` in the private directory; SL_OK when it exits 0. */
static int run(sl_gnuplot *g)
{
  posix_spawn_file_actions_t fa;
  posix_spawnattr_t at;
  sigset_t def, none;
  sigemptyset(&def);
  sigaddset(&def, SIGPIPE);
  sigaddset(&def, SIGXFSZ);
  sigemptyset(&none);
  if (posix_spawn_file_actions_init(&fa) != 0) SL_ERROR(SL_ERR_NOMEM, "out of memory");
  if (posix_spawnattr_init(&at) != 0) {
    posix_spawn_file_actions_destroy(&fa);
    SL_ERROR(SL_ERR_NOMEM, "out of memory");
  }
  int err = posix_spawn_file_actions_addfchdir_np(&fa, g->pfd);
  if (!err) err = posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  if (!err) err = posix_spawnattr_setsigdefault(&at, &def);
  if (!err) err = posix_spawnattr_setsigmask(&at, &none);
  if (!err) err = posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  char *argv[] = {"gnuplot", SCRIPT, NULL};
  pid_t pid;
  if (!err) err = posix_spawnp(&pid, "gnuplot", &fa, &at, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&at);
  if (err == ENOENT) return not_on_path(g);
  if (err) SL_ERROR(SL_ERR_IO, "cannot start gnuplot: %s", strerror(err));
  int st;
  while (waitpid(pid, &st, 0) < 0)
    if (errno != EINTR) SL_ERROR(SL_ERR_IO, "waiting for gnuplot: %s", strerror(errno));
  if (WIFEXITED(st) && WEXITSTATUS(st) == 0) return SL_OK;
  if (WIFEXITED(st) && WEXITSTATUS(st) == 127) return not_on_path(g);
  SL_ERROR(SL_ERR_IO, "gnuplot failed (%s %d) drawing '%s'",
           WIFEXITED(st) ? "exit status" : "signal", WIFEXITED(st) ? WEXITSTATUS(st) : WTERMSIG(st),
           g->shown);
}

int sl_gnuplot_draw(sl_gnuplot *g)
{
  int bad = close_checked(&g->script);
  for (int k = 0; k < g->ndata; k++) bad |= close_checked(&g->data[k]);
  if (bad)
    SL_ERROR(SL_ERR_IO, "cannot write the gnuplot script or data next to '%s': %s", g->shown,
             strerror(errno));
  snprintf(g->made[g->nmade++], sizeof g->made[0], "%s", OUT);
  SL_TRY(run(g));
  /* a PNG, and durable before it replaces anything */
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  unsigned char head[8];
  struct stat st;
  int fd = openat(g->pfd, OUT, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  int ok = fd >= 0 && fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && read(fd, head, 8) == 8 &&
           !memcmp(head, sig, 8);
  int synced = ok && fsync(fd) == 0;
  int err = errno;
  if (fd >= 0) close(fd);
  if (!ok) SL_ERROR(SL_ERR_IO, "gnuplot wrote no PNG drawing '%s'", g->shown);
  if (!synced) SL_ERROR(SL_ERR_IO, "cannot write '%s': %s", g->shown, strerror(err));
  char q[sizeof g->shown + 2];
  snprintf(q, sizeof q, "'%s'", g->shown);
  /* on a failure destroy unlinks out.png in the private directory: gone
   * already if only the directory's fsync failed */
  SL_TRY(sl_fsio_rename(g->pfd, OUT, g->dfd, g->base, q));
  g->nmade--; /* out.png is the picture now */
  return SL_OK;
}

void sl_gnuplot_destroy(sl_gnuplot **gp)
{
  if (!gp || !*gp) return;
  sl_gnuplot *g = *gp;
  close_checked(&g->script);
  for (int k = 0; k < g->ndata; k++) close_checked(&g->data[k]);
  if (g->pfd >= 0) {
    for (int k = 0; k < g->nmade; k++) unlinkat(g->pfd, g->made[k], 0);
    close(g->pfd);
  }
  if (g->dfd >= 0) {
    if (g->priv[0]) unlinkat(g->dfd, g->priv, AT_REMOVEDIR);
    close(g->dfd);
  }
  free(g);
  *gp = NULL;
}
