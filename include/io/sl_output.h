/*
 * sl_output.h - the output directory and its four files (a contract):
 *
 *   profiles.csv  t_s,x_m,h_m,delta_m,us_m,p_Pa   one row per cell per output time;
 *                 after every time block except the last, two empty lines
 *                 (SL_PROFILES_BLOCK_SEP), so gnuplot's `index k` is block k
 *   series.csv    t_s,w_m,x_dip_m,h_dip_m,x_bump_m,h_bump_m,delta_max_m,volume_m2,
 *                 T_m4,tau,w_exponent,x_thin_dip_m,thickness_dip_m,x_thick_bump_m,
 *                 thickness_bump_m,h_d_fixed_m (sl_obs; docs/reference/outputs.md): one row per
 *                 output time, and one per [time] series time (sl_writer_series);
 *                 the profiles' times are summary.json's output_times_s
 *   summary.json  status, parameters (SI), grid, wall time, version, solver stats
 *   deck.ini      the effective deck, every value in SI
 *
 * The rule a reader relies on: the files of DIR belong to the run summary.json
 * describes, and they are complete (every output time in them whole) exactly
 * when its "status" is "ok", "failed" or "interrupted"; "running" (or no
 * summary.json) means incomplete.  To keep it whatever stops the process:
 *   - one run per directory: DIR/.lock is locked (fcntl, exclusive) from
 *     sl_outdir_open to sl_outdir_close; a second run fails at once;
 *   - sl_writer_open first replaces summary.json by a "running" one, then
 *     removes the previous profiles.csv, series.csv and deck.ini, and only
 *     then writes anything new, so two runs never share a directory;
 *   - every file is written under a unique temporary name NAME.XXXXXXXX.tmp
 *     created with O_CREAT|O_EXCL|O_NOFOLLOW relative to the directory opened
 *     once (never through a symbolic link, never outside DIR) and renamed
 *     into place within DIR when complete; summary.json is renamed last;
 *   - a resumed run (sl_writer_resume) leaves the previous result whole
 *     until its end, and then goes through "running" like any other;
 *   - an I/O failure in a snapshot keeps the output times completed before
 *     it, and summary.json says "failed" with the reason (its space is
 *     reserved when the writer opens, so a full disk still leaves it).
 * Numbers are written with %.17g.
 */
#ifndef SL_OUTPUT_H
#define SL_OUTPUT_H

#include "sl_format.h"
#include "sl_fsio.h"
#include "sl_observables.h"
#include "sl_params.h"
#include "sl_summary.h"

/* What profiles.csv holds between two time blocks: two empty lines.  The
 * file never ends with it (the last block ends with its row's newline), so
 * a file ending in an empty line was cut; readers (compare, field, restart)
 * check the pair at every change of t_s.  softlevel 0.1.0 wrote none. */
#define SL_PROFILES_BLOCK_SEP "\n\n"

/* The first lines of profiles.csv and series.csv (without their '\n'): the
 * one definition, for the writer and for the reader (sl_result.h). */
#define SL_PROFILES_HEADER "t_s,x_m,h_m,delta_m,us_m,p_Pa"
#define SL_SERIES_HEADER                                                                           \
  "t_s,w_m,x_dip_m,h_dip_m,x_bump_m,h_bump_m,delta_max_m,volume_m2,T_m4,tau,w_exponent,"           \
  "x_thin_dip_m,thickness_dip_m,x_thick_bump_m,thickness_bump_m,h_d_fixed_m"

/* One output time: n cell values, all in SI (borrowed, not copied beyond the
 * call). */
typedef struct sl_snapshot {
  double t; /* s */
  long n;
  const double *x;     /* m, cell centres */
  const double *h;     /* m, absolute surface height above undeformed solid */
  const double *delta; /* m, vertical displacement of the solid surface */
  const double *us;    /* m, horizontal displacement of the solid surface */
  const double *p;     /* Pa, liquid pressure */
} sl_snapshot;

typedef struct sl_writer sl_writer;

/* Start writing into d (borrowed: it must outlive the writer): summary.json
 * "running" (for command, with p's parameters), the previous outputs
 * removed, deck.ini written, profiles and series opened under temporary
 * names with their headers.  On a failure after summary.json was replaced it
 * tries to leave a "failed" one with the reason. */
int sl_writer_open(sl_writer **w, sl_outdir *d, const sl_params *p, const char *command);

/* Continue the result in d (for `run --resume`; the caller has checked
 * that it is a run of p, sl_restart_resumable): profiles.csv and series.csv
 * are copied into new temporary files up to their output time t_keep_s
 * (rows with t_s <= t_keep_s, which must end both files' copies at that very
 * time, with p->cells profile rows per series row, or, with p->series_count,
 * at least one series row per block), and later snapshots are
 * appended to them.  Unlike sl_writer_open, nothing in d changes until
 * sl_writer_finish: the previous result (summary.json "interrupted" or
 * "failed", its deck.ini, which stays) stands whole while the run goes on,
 * and a kill leaves it so, with stale temporary files the next writer
 * removes.  sl_writer_finish then writes summary.json "running", renames the
 * two files into place and writes the final summary; with new_deck (p
 * differs from d's deck.ini in keys a resume may change, sl_restart.h) it
 * also rewrites deck.ini from p, after "running" and before the files.
 * SL_ERR_DECK when the files are not what softlevel writes, SL_ERR_IO,
 * SL_ERR_NOMEM; on failure nothing in d has changed (but stale temporary
 * files are gone). */
int sl_writer_resume(sl_writer **w, sl_outdir *d, const sl_params *p, const char *command,
                     double t_keep_s, int new_deck);

/* Append one output time to both files.  On a write error (disk full, file
 * too large) returns SL_ERR_IO; the output times before this one stay
 * complete and sl_writer_finish keeps them. */
int sl_writer_snapshot(sl_writer *w, const sl_snapshot *s, const sl_obs *o);

/* Append one series.csv row only (a [time] series time between the output
 * times: no profile).  Errors as sl_writer_snapshot. */
int sl_writer_series(sl_writer *w, const sl_obs *o);

/* Put profiles.csv and series.csv into place (cut back to their last
 * complete output time) and then write summary.json from p and info.  Call
 * it on success, failure or interruption.  If putting a file into place
 * fails, summary.json says "failed" with the reason (when it can still be
 * written) and the error is returned. */
int sl_writer_finish(sl_writer *w, const sl_params *p, const sl_run_info *info);

/* Frees w; removes its temporary files.  A writer destroyed without
 * sl_writer_finish leaves summary.json "running": incomplete.  Accepts NULL
 * and sets *w to NULL. */
void sl_writer_destroy(sl_writer **w);

#endif
