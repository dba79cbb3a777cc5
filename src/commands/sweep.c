/*
 * sweep.c - parameter studies (the file format and directory are described in
 * sl_sweep.h).  softlevel does not schedule anything itself: it makes decks,
 * writes one shell command per run, and hands the list to GNU parallel (its
 * --joblog and --resume-failed are the resume rule: a run is done when its
 * last joblog line has exit value 0) or to a Slurm job array (a task is done
 * when runs/ID/summary.json says "ok", which is what exit value 0 means).
 * `collect` joins manifest.csv, summary.json and series.csv into sweep.csv.
 *
 * This file runs a sweep (sl_sweep_run): GNU parallel under the sweep's
 * lock, the signals passed on to it, the --jobs cap, and the Slurm job-array
 * script with its quoting for bash and for sbatch.  The others, sharing
 * sweep_internal.h: sweep_file.c reads the sweep file, sweep_plan.c makes
 * the runs and the sweep directory, sweep_collect.c is `collect`.
 */
#define _GNU_SOURCE /* open_memstream is POSIX 2008; realpath */
#include "sl_sweep.h"
#include "sweep_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sl_error.h"
#include "sl_output.h"
#include "sl_text.h"

#define JOBS_PER_CPU 4 /* --jobs is capped at this many runs per CPU */
#define STR_(x) #x
#define STR(x) STR_(x)

/* ---------------------------------------------------------- the job lines */

/* The first control character (C0 or DEL) in t, or NULL: a newline would
 * end a line of jobs.txt or of sweep.sbatch, and no #SBATCH directive can
 * carry one. */
const char *sweep_control_char(const char *t)
{
  for (; *t; t++)
    if ((unsigned char)*t < 0x20 || *t == 0x7f) return t;
  return NULL;
}

/* 'text' for a shell, with ' as '\''. */
void sweep_shell_quote(FILE *f, const char *t)
{
  fputc('\'', f);
  for (; *t; t++)
    if (*t == '\'')
      fputs("'\\''", f);
    else
      fputc(*t, f);
  fputc('\'', f);
}

/* ---------------------------------------------------------- running */

/* The signal that asked the sweep to stop (SIGINT, SIGTERM, SIGHUP), and
 * GNU parallel's pid while it runs: the handler passes one SIGINT on. */
static volatile sig_atomic_t stop_signal = 0;
static volatile pid_t parallel_pid = 0;

static void on_stop(int sig)
{
  if (!stop_signal && parallel_pid > 0) kill(parallel_pid, SIGINT);
  stop_signal = sig;
}

/* Run GNU parallel on DIR/jobs.txt and wait for it.  It holds DIR's lock
 * (lock, inherited) and runs in a process group of its own, so a signal
 * meant for the sweep reaches the sweep alone: SIGINT, SIGTERM or SIGHUP
 * (also a Ctrl-C at the terminal) is passed to parallel as one SIGINT,
 * which makes it stop starting jobs and end the running ones (their process
 * groups get SIGTERM and, 2 s later (--termseq), SIGKILL; a run stopped by
 * SIGTERM writes "interrupted" and exits 130, which takes it well below 2 s).  SIGINT, not SIGTERM: parallel
 * 20221122 ignores SIGTERM until it has started its first jobs.  If the
 * sweep dies without a word (SIGKILL), the kernel sends parallel that SIGINT
 * (PR_SET_PDEATHSIG).  Either way the joblog keeps only whole lines of
 * finished jobs, which is what --resume-failed reads. */
static int run_parallel(const char *dir, const char *file, int jobs, int lock, FILE *out)
{
  char jarg[32], sp[SL_TEXT_CAP(PATH_CAP)], sf[SL_TEXT_CAP(PATH_CAP)];
  snprintf(jarg, sizeof jarg, "%d", jobs);
  fflush(out);
  fflush(stderr);
  struct sigaction sa = {.sa_handler = on_stop}, old[3];
  const int sigs[3] = {SIGINT, SIGTERM, SIGHUP};
  sigset_t block, saved;
  sigemptyset(&sa.sa_mask);
  sigemptyset(&block);
  for (int i = 0; i < 3; i++) sigaddset(&block, sigs[i]), sigaddset(&sa.sa_mask, sigs[i]);
  stop_signal = 0;
  parallel_pid = 0;
  for (int i = 0; i < 3; i++) sigaction(sigs[i], &sa, &old[i]);
  /* blocked until parallel_pid is set: a signal in between is passed on too */
  sigprocmask(SIG_BLOCK, &block, &saved);
  pid_t me = getpid(), pid = fork();
  if (pid == 0) {
    struct sigaction dfl = {.sa_handler = SIG_DFL};
    sigemptyset(&dfl.sa_mask);
    for (int i = 0; i < 3; i++) sigaction(sigs[i], &dfl, NULL);
    sigprocmask(SIG_SETMASK, &saved, NULL);
    setpgid(0, 0);
    if (prctl(PR_SET_PDEATHSIG, SIGINT) != 0 || getppid() != me) _exit(126);
    int null = open("/dev/null", O_RDONLY);
    if (null < 0 || dup2(null, STDIN_FILENO) < 0 || chdir(dir) != 0) _exit(126);
    if (fcntl(lock, F_SETFD, 0) != 0) _exit(126); /* parallel and its jobs hold it */
    execlp("parallel", "parallel", "--will-cite", "--jobs", jarg, "--joblog", "joblog",
           "--resume-failed", "--termseq", "TERM,2000,KILL,25", "--arg-file", "jobs.txt",
           (char *)NULL);
    _exit(127);
  }
  int fork_err = errno;
  if (pid > 0) {
    parallel_pid = pid;
    if (stop_signal) kill(pid, SIGINT);
  }
  sigprocmask(SIG_SETMASK, &saved, NULL);
  int status = 0;
  pid_t waited = -1;
  while (pid > 0 && (waited = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
  }
  int wait_err = errno;
  parallel_pid = 0;
  for (int i = 0; i < 3; i++) sigaction(sigs[i], &old[i], NULL);
  if (pid < 0 || waited < 0)
    SL_ERROR(SL_ERR_IO, "cannot %s GNU parallel: %s", pid < 0 ? "start" : "wait for",
             strerror(pid < 0 ? fork_err : wait_err));
  sl_text_printable(sp, sizeof sp, dir);
  sl_text_printable(sf, sizeof sf, file);
  if (stop_signal)
    SL_ERROR(SL_ERR_INTERRUPTED,
             "the sweep %s was stopped by %s (GNU parallel and its runs "
             "too); softlevel sweep %s --resume continues it",
             sp,
             stop_signal == SIGINT   ? "SIGINT"
             : stop_signal == SIGHUP ? "SIGHUP"
                                     : "SIGTERM",
             sf);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    SL_ERROR(SL_ERR_LIB, "GNU parallel not found: install Debian's 'parallel' (make deps)");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 126)
    SL_ERROR(SL_ERR_IO, "cannot start GNU parallel in %s", sp);
  if (WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) >= 255))
    SL_ERROR(SL_ERR_INTERRUPTED,
             "the sweep %s was interrupted; softlevel sweep %s "
             "--resume continues it",
             sp, sf);
  return SL_OK; /* parallel's exit value counts failed jobs: the joblog says which */
}

/* Refuse text (what names it: "the sweep directory") with a control
 * character for the job script, and a directory (dir) with a '%' or a '\\':
 * Slurm makes the task's log name (--output) from the working directory
 * and reads '%' there as a pattern and '\\' as "no patterns" (and drops
 * it), so the log would go elsewhere or nowhere.  SL_ERR_USAGE. */
static int sbatch_safe(const char *what, const char *text, int dir)
{
  char sp[SL_TEXT_CAP(PATH_CAP)];
  const char *c = sweep_control_char(text);
  if (c)
    SL_ERROR(SL_ERR_USAGE,
             "--slurm: %s '%s' holds the control character \\x%02X, which a "
             "job script cannot carry; rename it",
             what, sl_text_printable(sp, sizeof sp, text), (unsigned)(unsigned char)*c);
  if (dir && (c = strpbrk(text, "%\\")))
    SL_ERROR(SL_ERR_USAGE,
             "--slurm: %s '%s' holds a '%c', which Slurm reads as a pattern in "
             "the tasks' log names (logs/slurm-%%A_%%a.out below it); rename it",
             what, sl_text_printable(sp, sizeof sp, text), *c);
  return SL_OK;
}

/* t as one #SBATCH directive value: in double quotes (sbatch splits on
 * whitespace outside quotes), with \, ", ' and # escaped by a backslash, as
 * sbatch's directive parser reads them (older Slurm versions end the value
 * at a '#' even inside quotes, but not at an escaped one).  t holds no
 * control character (sbatch_safe): no directive can carry a newline. */
static void sbatch_quote(FILE *f, const char *t)
{
  fputc('"', f);
  for (; *t; t++) {
    if (strchr("\\\"'#", *t)) fputc('\\', f);
    fputc(*t, f);
  }
  fputc('"', f);
}

static int write_sbatch(const char *dir, const sweep *s, const plan *pl, const char *done, int jobs,
                        const char *bin)
{
  char absdir[PATH_CAP];
  if (!realpath(dir, absdir)) SL_ERROR(SL_ERR_IO, "%s: %s", dir, strerror(errno));
  SL_TRY(sbatch_safe("the sweep directory", absdir, 1));
  SL_TRY(sbatch_safe("the sweep name (the job name)", s->name, 0));
  char *text = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&text, &len);
  if (!f) SL_ERROR(SL_ERR_NOMEM, "out of memory");
  /* the comments hold no control character, so nothing ends them early */
  fprintf(f,
          "#!/bin/bash\n"
          "# Slurm job array of the sweep %s, written by softlevel sweep --slurm:\n"
          "# one task per run not done yet, at most %d at once.  Submit with\n"
          "#   sbatch ",
          s->name, jobs);
  sweep_shell_quote(f, absdir);
  fprintf(f, "/sweep.sbatch\n"
             "# (sbatch options on the command line, e.g. --partition or --time,\n"
             "# override the ones below).  A task whose runs/ID/summary.json says\n"
             "# \"ok\" is done and exits at once; softlevel sweep FILE --slurm --resume\n"
             "# writes the array again with only the runs that are not done.\n");
  fprintf(f, "#SBATCH --job-name=");
  sbatch_quote(f, s->name);
  fprintf(f, "\n#SBATCH --chdir=");
  sbatch_quote(f, absdir);
  fprintf(f, "\n#SBATCH --output=logs/slurm-%%A_%%a.out\n#SBATCH --ntasks=1\n"
             "#SBATCH --cpus-per-task=1\n#SBATCH --array=");
  int first = 1;
  for (long r = 0; r < pl->n; r++) {
    if (done[r]) continue;
    long e = r;
    while (e + 1 < pl->n && !done[e + 1]) e++;
    if (e > r)
      fprintf(f, "%s%ld-%ld", first ? "" : ",", r + 1, e + 1);
    else
      fprintf(f, "%s%ld", first ? "" : ",", r + 1);
    first = 0;
    r = e;
  }
  fprintf(f, "%%%d\n", jobs);
  fprintf(f,
          "set -u\ncase ${SLURM_ARRAY_TASK_ID:-} in\n"
          "  '' | *[!0-9]*) echo \"expected SLURM_ARRAY_TASK_ID, a task number\" >&2; exit 2 ;;\n"
          "esac\nid=$(printf '%%0%dd' \"$SLURM_ARRAY_TASK_ID\")\n",
          pl->width);
  fprintf(f, "if grep -q '\"status\":[[:space:]]*\"ok\"' \"runs/$id/summary.json\" "
             "2>/dev/null; then\n  echo \"run $id: done\"\n  exit 0\nfi\nexec ");
  sweep_shell_quote(f, bin);
  fprintf(f, " %s \"decks/$id.ini\" -o \"runs/$id\" --force -q >\"logs/$id.log\" 2>&1\n",
          s->linear ? "linear" : "run");
  int bad = ferror(f);
  if (fclose(f) || bad) {
    free(text);
    SL_ERROR(SL_ERR_NOMEM, "out of memory");
  }
  char path[PATH_CAP + 32];
  snprintf(path, sizeof path, "%s/sweep.sbatch", dir);
  int rc = sl_output_put_file(path, text, len);
  free(text);
  if (rc == SL_OK) chmod(path, 0755);
  return rc;
}

/* ---------------------------------------------------------- sl_sweep_run */

int sl_sweep_run(const sl_sweep_opts *o, FILE *out)
{
  if (!o || !o->file || !o->bin || o->bin[0] != '/' || o->jobs < 1)
    SL_ERROR(SL_ERR_INVALID, "sl_sweep_run: bad options");
  static sweep s;
  SL_TRY(sweep_read(o->file, &s));
  plan pl;
  int rc = sweep_plan_make(&s, o->bin, &pl);
  if (rc < 0) {
    sweep_free(&s);
    return rc;
  }
  char dbuf[PATH_CAP];
  const char *dir = o->dir;
  if (!dir) {
    snprintf(dbuf, sizeof dbuf, "output/%s", s.name);
    dir = dbuf;
  }
  char path[PATH_CAP + 64], sd[SL_TEXT_CAP(PATH_CAP)];
  sl_text_printable(sd, sizeof sd, dir);
  int lock = -1, state = DIR_EMPTY;
  char *done = calloc((size_t)pl.n, 1);
  if (!done) {
    SL_FAIL(rc, cleanup, SL_ERR_NOMEM, "out of memory");
  }
  if (o->slurm) { /* before DIR is made: what the job script will name */
    char cwd[PATH_CAP] = "";
    if ((rc = sbatch_safe("the sweep name (the job name)", s.name, 0)) < 0 ||
        (rc = sbatch_safe("the sweep directory", dir, 1)) < 0 ||
        (dir[0] != '/' && getcwd(cwd, sizeof cwd) &&
         (rc = sbatch_safe("the working directory", cwd, 1)) < 0))
      goto cleanup;
  }
  /* the same checks for a dry run: locked, empty, or a sweep to resume */
  if ((rc = sweep_claim_dir(dir, o->resume, o->dry_run, &lock, &state)) < 0) goto cleanup;
  if (state == DIR_SWEEP) {
    if ((rc = sweep_same(dir, &pl)) < 0) goto cleanup;
    snprintf(path, sizeof path, "%s/joblog", dir);
    if (o->slurm)
      sweep_read_summaries(dir, &pl, done);
    else if ((rc = sweep_read_joblog(path, pl.n, done)) < 0)
      goto cleanup;
  } else if (!o->dry_run) {
    if ((rc = sweep_write_dir(dir, &s, &pl)) < 0) goto cleanup;
  }
  long pending = 0;
  for (long r = 0; r < pl.n; r++) pending += !done[r];
  fprintf(out, "sweep %s: %ld runs (%s), %ld done, %ld to run%s\n", sd, pl.n,
          s.zip ? "zip" : "product", pl.n - pending, pending,
          o->dry_run ? " (dry run: nothing written)" : "");
  /* locally at most one process per run to do, and a few per CPU: more
   * only compete for the CPUs and for file handles (a Slurm array's %cap
   * is the cluster's business) */
  long cpus = sysconf(_SC_NPROCESSORS_ONLN), cap = pending;
  if (cpus > 0 && cap > JOBS_PER_CPU * cpus) cap = JOBS_PER_CPU * cpus;
  int jobs = o->jobs;
  if (!o->slurm && pending > 0 && jobs > cap) {
    jobs = (int)cap;
    if (o->jobs > cpus) /* not the default, the CPUs */
      fprintf(out, "sweep %s: --jobs %d: %d at once (%s)\n", sd, o->jobs, jobs,
              cap == pending ? "the runs to do" : "at most " STR(JOBS_PER_CPU) " per CPU");
  }
  if (o->dry_run) {
    /* the manifest's rows of the runs to do, then their commands */
    const char *line = pl.manifest;
    for (long r = -1; r < pl.n && line; r++) {
      const char *nl = strchr(line, '\n');
      if (r < 0 || !done[r]) fprintf(out, "  %.*s\n", (int)(nl - line), line);
      line = nl ? nl + 1 : NULL;
    }
    fprintf(out, "commands (run in %s):\n", sd);
    line = pl.jobs;
    for (long r = 0; r < pl.n && line; r++) {
      const char *nl = strchr(line, '\n');
      if (!done[r]) fprintf(out, "  %.*s\n", (int)(nl - line), line);
      line = nl ? nl + 1 : NULL;
    }
    goto cleanup;
  }
  if (o->slurm) {
    if (pending == 0) {
      fprintf(out, "sweep %s: every run is done; no job array written\n", sd);
      goto cleanup;
    }
    if ((rc = write_sbatch(dir, &s, &pl, done, jobs, o->bin)) < 0) goto cleanup;
    fprintf(out,
            "wrote %s/sweep.sbatch (%ld tasks, at most %d at once); submit it with\n"
            "  sbatch %s/sweep.sbatch\nthen softlevel collect %s\n",
            sd, pending, jobs, sd, sd);
    goto cleanup;
  }
  if (pending == 0) {
    fprintf(out, "sweep %s: every run is done; nothing to run\n", sd);
    goto cleanup;
  }
  rc = run_parallel(dir, o->file, jobs, lock, out);
  snprintf(path, sizeof path, "%s/joblog", dir);
  if (rc == SL_OK && access(path, F_OK) != 0) {
    rc = SL_SET(SL_ERR_LIB,
                "%s: parallel wrote no joblog: is `parallel` GNU parallel (Debian's "
                "package 'parallel'; moreutils has another program of that name)?",
                sd);
    goto cleanup;
  }
  int rj = sweep_read_joblog(path, pl.n, done);
  if (rc == SL_OK) rc = rj;
  if (rc < 0) goto cleanup;
  long bad = 0;
  char sf[SL_TEXT_CAP(PATH_CAP)];
  for (long r = 0; r < pl.n; r++) bad += !done[r];
  fprintf(out, "sweep %s: %ld of %ld runs done\n", sd, pl.n - bad, pl.n);
  if (bad)
    rc = SL_SET(SL_ERR_SOLVER,
                "%s: %ld of %ld runs did not finish (their logs are in %s/logs/, exit "
                "values in %s/joblog); softlevel sweep %s --resume reruns them",
                sd, bad, pl.n, sd, sd, sl_text_printable(sf, sizeof sf, o->file));
cleanup:
  if (lock >= 0) close(lock);
  free(done);
  sweep_plan_free(&pl);
  sweep_free(&s);
  return rc;
}
