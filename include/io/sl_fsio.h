/*
 * sl_fsio.h - the file system side of a result: the output directory and its
 * one lock, the one atomic file, the one rename into place.
 *
 *   - sl_outdir: a directory opened once (every file below is made relative
 *     to that descriptor, so nothing a path component does later can send a
 *     write elsewhere), locked with fcntl on DIR/.lock while a run writes it;
 *   - sl_fsio_file: a file written under a unique temporary name
 *     NAME.XXXXXXXX.tmp created with openat(O_CREAT|O_EXCL|O_NOFOLLOW) beside
 *     NAME, written with write(2) (or through a stdio stream), cut back to
 *     its complete records, fsync'ed, closed and renamed into place
 *     (sl_fsio_rename), or removed; a failure leaves the old NAME as it was;
 *   - sl_fsio_rename: the one rename into place: renameat, then an fsync of
 *     the directory, so what was renamed is durable;
 *   - sl_fsio_flock: the same lock in the kind child processes inherit, for a
 *     directory that other programs work on after the locker is gone (a
 *     sweep's GNU parallel and its runs).
 * Every message names the file in printable form (sl_text_printable).
 */
#ifndef SL_FSIO_H
#define SL_FSIO_H

#include <stddef.h>
#include <stdio.h>
#include <sys/types.h>

#include "sl_text.h"

typedef struct sl_outdir sl_outdir;

/* Open the output directory path for one run: create it (and its parents)
 * if missing, open it once (every file below is made relative to that
 * descriptor), take its lock, and refuse with SL_ERR_EXISTS if it holds
 * anything but its lock file, unless force.  SL_ERR_USAGE: an empty name, or
 * a path that exists and is not a directory (even with force).  SL_ERR_IO:
 * it cannot be created or read, its .lock is not a regular file, or it is
 * locked: "output directory 'DIR' is in use by process N", and then nothing
 * in it was touched.  *d is NULL on failure (and the directories it created
 * are gone again). */
int sl_outdir_open(sl_outdir **d, const char *path, int force);

/* The path as given to sl_outdir_open (raw bytes; print it with
 * sl_text_printable). */
const char *sl_outdir_path(const sl_outdir *d);

/* Release the lock (its file is removed) and close.  Accepts NULL, sets *d
 * to NULL.  Close the writers first. */
void sl_outdir_close(sl_outdir **d);

/* sl_outdir_close, and then the directories sl_outdir_open created are
 * removed again, from the deepest up, while nothing was written into them:
 * for `run`, so that a run refused after the open (a pilot that fails, a
 * plan that needs too many cells) leaves no empty directory behind. */
void sl_outdir_close_unused(sl_outdir **d);

/* Write the whole file path (len bytes of text) the way the result files are
 * written: under a unique temporary name created with O_EXCL|O_NOFOLLOW in
 * the file's directory, renamed into place when complete (never through a
 * symbolic link; a failure leaves no temporary file and the old file, if
 * any, as it was).  No lock is taken: the caller owns the directory.
 * SL_OK, SL_ERR_IO or SL_ERR_INVALID. */
int sl_output_put_file(const char *path, const char *text, size_t len);

/* A directory handle without the lock, for a caller that owns the directory
 * otherwise (field's -o, sl_output_put_file): opened once, every file below
 * made relative to it.  SL_ERR_IO when it cannot be opened; *d NULL then.
 * sl_outdir_close closes it (and removes no lock). */
int sl_outdir_open_unlocked(sl_outdir **d, const char *path);

/* An exclusive flock(2) on dir/name, the lock of a directory whose work goes
 * on in child processes: a flock belongs to the open file description, which
 * children inherit (clear FD_CLOEXEC on *fd before exec), so it is held until
 * the last of them ends, also when the locker is killed.  sl_outdir's lock is
 * a fcntl lock instead: it is not inherited across fork, but F_GETLK names
 * the holder's pid, which "in use by process N" reports; Linux's inheritable
 * open-file-description locks (F_OFD_SETLK) report no pid.
 * create: make the file if missing (*made = 1 then); else a missing file is
 * no lock (*fd = -1, SL_OK).  Returns SL_OK with *fd locked (O_CLOEXEC),
 * 1 when another holder has it (nothing recorded: the caller says who), or
 * SL_ERR_IO (the message names the file; a symbolic link is refused). */
int sl_fsio_flock(const char *dir, const char *name, int create, int *fd, int *made);

/* fsync d's directory: what was renamed into it is durable.  SL_ERR_IO. */
int sl_outdir_sync(const sl_outdir *d);

/* The descriptor of d's directory (borrowed; valid until sl_outdir_close). */
int sl_outdir_fd(const sl_outdir *d);

/* The default output directory of a run of deck: "output/STEM" + suffix,
 * with STEM the deck's file name without its extension, made safe: a leading
 * '.' becomes '_' (so "..deck", "...deck" and ".deck" give "output/_",
 * "output/__" and "output/_deck", never output/ itself or its parent),
 * control characters, bytes that are not UTF-8 and anything that is not a
 * printable character become '_', an empty stem is "deck", and the name is cut
 * to 200 bytes.  Always one new component below output/.  Returns SL_OK or
 * SL_ERR_INVALID when cap is too small. */
int sl_output_default_dir(char *out, size_t cap, const char *deck, const char *suffix);

/* The longest name below output/ that sl_output_default_dir_set makes with
 * overrides (bytes). */
#define SL_OUTPUT_NAME_MAX 200

/* sl_output_default_dir for a run with the nsets overrides sets[]
 * ("section.key=value", as --set gives them): "output/STEM" + suffix, then
 * ".key=value" for each, in order, with blanks dropped and every other
 * character outside [A-Za-z0-9._=-] (a whole UTF-8 sequence, or one byte)
 * made '_' (so --set substrate.mu=10kPa --set film.h2='60 nm' gives
 * output/paper_fig5.mu=10kPa.h2=60nm).  A name over SL_OUTPUT_NAME_MAX bytes
 * is cut (not inside a character) to SL_OUTPUT_NAME_MAX - 17 bytes and ends
 * in '-' and 16 hex digits of a hash (FNV-1a) of the whole name and the
 * overrides as given.  nsets = 0 is sl_output_default_dir.  Returns SL_OK or
 * SL_ERR_INVALID when cap is too small. */
int sl_output_default_dir_set(char *out, size_t cap, const char *deck, const char *suffix,
                              const char *const *sets, int nsets);

/* A file being written atomically into a directory.  The fields are the
 * writer's to read (fd for pwrite and posix_fallocate, good to count its
 * complete records); create, write, commit and discard manage them. */
typedef struct sl_fsio_file {
  const sl_outdir *d; /* borrowed; NULL: never created */
  char name[256];     /* final name, e.g. "profiles.csv" */
  char tmp[288];      /* NAME.XXXXXXXX.tmp */
  int fd;             /* open while being written, else -1 */
  FILE *f;            /* sl_fsio_stream's stream over fd, or NULL */
  off_t good;         /* bytes that make complete records; < 0: all written */
  int created;        /* tmp exists and is ours */
  int renamed;        /* tmp has become name */
} sl_fsio_file;

/* Room for "DIR/NAME" in messages (sl_fsio_where). */
#define SL_FSIO_WHERE_CAP (SL_TEXT_CAP(4200) + 128)

/* Create name's temporary file in d (O_EXCL: never an existing file, never
 * through a symbolic link; a random name taken is tried again).  good starts
 * at 0: the writer counts its complete records; set it to -1 to keep all.
 * SL_ERR_IO naming the file. */
int sl_fsio_create(sl_fsio_file *o, const sl_outdir *d, const char *name);

/* All of text at the end of the file (write(2), EINTR retried); SL_ERR_IO
 * naming the final file. */
int sl_fsio_write(sl_fsio_file *o, const void *text, size_t len);

/* A stdio stream over the file for a writer that prints (borrowed: closed by
 * commit or discard; use no sl_fsio_write beside it).  good becomes -1: the
 * whole stream is the file.  NULL with SL_ERR_IO recorded. */
FILE *sl_fsio_stream(sl_fsio_file *o);

/* Cut to good bytes (unless < 0), flush, fsync, close, sl_fsio_rename into
 * place.  SL_ERR_IO naming the file (then call sl_fsio_discard). */
int sl_fsio_commit(sl_fsio_file *o);

/* Close if open and remove the temporary file unless it became the final
 * one.  Safe on a file never created (o->d NULL) and twice. */
void sl_fsio_discard(sl_fsio_file *o);

/* The whole file name of d (len bytes of text) through create, write and
 * commit. */
int sl_fsio_put(const sl_outdir *d, const char *name, const char *text, size_t len);

/* "DIR/NAME" (tmp: the temporary name) in printable form into buf. */
const char *sl_fsio_where(char *buf, size_t cap, const sl_fsio_file *o, int tmp);

/* The one rename into place: from (in directory from_dfd) becomes to (in
 * to_dfd, the same file system), then to_dfd is fsync'ed.  The file itself
 * must be fsync'ed by the caller before.  shown names the final file in
 * messages.  SL_ERR_IO "cannot rename SHOWN into place: why". */
int sl_fsio_rename(int from_dfd, const char *from, int to_dfd, const char *to, const char *shown);

#endif
