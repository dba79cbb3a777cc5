/*
 * sweep_internal.h - what the files of `softlevel sweep` and `collect`
 * share.  Private: only src/commands/sweep*.c include it; the API is
 * include/commands/sl_sweep.h.  sweep.c says which file does which job.
 */
#ifndef SL_SWEEP_INTERNAL_H
#define SL_SWEEP_INTERNAL_H

#include <stddef.h>
#include <stdio.h>

#define MAX_PARAMS 32
#define MAX_VALUES 10000
#define MAX_RUNS 100000L
#define PATH_CAP 4096

typedef struct {
  char section[64], key[64];
  char col[128]; /* manifest column: key_unit ("mu_Pa", "eta_Pa_s", "cells") */
  int line;
  int n;
  char **text; /* the value as handed to --set */
  char **si;   /* the value in SI for the manifest ("%.17g", or the word) */
} param;

typedef struct {
  const char *file;
  int line; /* the reader's line */
  char base[PATH_CAP];
  int base_line, mode_line, command_line, name_line; /* where each was set, 0: not */
  int zip, linear;
  char name[256];
  param par[MAX_PARAMS];
  int npar;
  int nomem;
  int err;
  char msg[2048];
} sweep;

/* ---------------------------------------------------------- sweep_file.c */

/* Parse file into *s.  SL_OK or SL_ERR_DECK/NOMEM with the message set. */
int sweep_read(const char *file, sweep *s);
void sweep_free(sweep *s); /* what sweep_read allocated */
/* The number of runs (MAX_RUNS + 1 when there are more). */
long sweep_run_count(const sweep *s);
/* The value index of parameter i in run r (0-based): product with the first
 * parameter varying slowest, or zip. */
int sweep_value_index(const sweep *s, int i, long r);

/* ---------------------------------------------------------- sweep_plan.c */

typedef struct {
  long n;
  int width;
  char *manifest; /* manifest.csv */
  size_t manifest_len;
  char **deck; /* decks/ID.ini text */
  size_t *deck_len;
  char *jobs; /* jobs.txt */
  size_t jobs_len;
} plan;

/* Every deck of the sweep (checked), the manifest and the job list; bin is
 * the softlevel the jobs call.  SL_OK, or an error with *pl empty. */
int sweep_plan_make(const sweep *s, const char *bin, plan *pl);
void sweep_plan_free(plan *pl);
void sweep_run_id(const plan *pl, long r, char *buf, size_t n); /* "0001" for r = 0 */

/* What DIR holds, for a sweep: nothing (or no DIR), a sweep (manifest.csv:
 * written last, so it marks a whole sweep directory), or something else.
 * The lock files (sweep.lock, and an output directory's .lock) count as
 * nothing. */
enum { DIR_EMPTY, DIR_SWEEP, DIR_OTHER };

/* The checks a sweep makes of DIR before it writes anything (sweep_plan.c
 * says which): SL_OK with *lock the descriptor of DIR/sweep.lock (-1: none)
 * and *state, or SL_ERR_IO (locked), SL_ERR_EXISTS. */
int sweep_claim_dir(const char *dir, int resume, int dry_run, int *lock, int *state);
/* Does dir hold the files of plan pl?  SL_OK or SL_ERR_EXISTS. */
int sweep_same(const char *dir, const plan *pl);
/* Fill the empty, locked sweep directory dir. */
int sweep_write_dir(const char *dir, const sweep *s, const plan *pl);
/* done[r] = 1 for the runs done by GNU parallel's joblog at path (n runs). */
int sweep_read_joblog(const char *path, long n, char *done);
/* done[r] = 1 for the runs whose runs/ID/summary.json says "ok" (Slurm). */
void sweep_read_summaries(const char *dir, const plan *pl, char *done);

/* ---------------------------------------------------------- sweep.c */

/* The first control character (C0 or DEL) in t, or NULL. */
const char *sweep_control_char(const char *t);
/* 'text' for a shell, with ' as '\''. */
void sweep_shell_quote(FILE *f, const char *t);

#endif
