/*
 * sl_sweep.h - parameter studies: a sweep file -> decks, a manifest, and runs
 * handed to an engine people already run (GNU parallel locally, a Slurm job
 * array on a cluster); `collect` joins the results into one table.
 *
 * A sweep file is INI with one section:
 *
 *   [sweep]
 *   base    = paper_fig5.deck         # required; relative to the sweep file
 *   mode    = product                 # product (default) | zip
 *   command = run                     # run (default) | linear
 *   name    = fig5_mu                 # default: the sweep file's name
 *   substrate.mu = 1 kPa, 10 kPa, 100 kPa
 *   film.h2      = log(60 nm, 240 nm, 3)
 *   grid.cells   = lin(256, 1024, 4)
 *
 * Every key with a '.' is a deck key (section.key) and a swept parameter:
 * a comma-separated list of values written as in a deck, or log(A, B, N)
 * (N values from A to B in geometric progression, both ends exact; A, B > 0)
 * or lin(A, B, N) (arithmetic), A and B with their units.  Integer keys get
 * the nearest integers.  product: every combination, the first parameter
 * varying slowest; zip: the i-th values together (lists of one value are
 * repeated).  [time] outputs cannot be swept (its value is a list).  A word
 * such as solver.rtol = auto is listed as it is (the manifest says "auto");
 * a range needs two numbers.  '#' starts a comment; a ';' is refused (inih
 * would drop the rest of the line) except at the start of a comment line;
 * every key once, base, mode, command and name too; one line per key (at
 * most 198 characters, no continuation lines: use a range for long lists).
 * Every run's deck and initial state (a profile, a restart source) are
 * checked before anything is written.
 *
 * The sweep directory DIR (default output/<name>/):
 *   sweep.ini     a copy of the sweep file
 *   decks/ID.ini  the effective deck of each run (base, by its canonical
 *                 path, + the run's --set); --resume compares what they say,
 *                 their comment lines aside
 *   manifest.csv  run,<swept keys in SI, units in the names>,deck,output
 *                 (paths relative to DIR)
 *   jobs.txt      one shell command per run (absolute softlevel path), run in DIR
 *   joblog        GNU parallel's --joblog
 *   runs/ID/      each run's ordinary output directory
 *   logs/ID.log   each run's stdout and stderr
 *   sweep.sbatch  the Slurm job array (--slurm): every value quoted for bash
 *                 and for sbatch's directives; a control character in the
 *                 directory or the sweep name, or a '%' or '\' in the
 *                 directory, is refused (SL_ERR_USAGE) before DIR is made
 *   sweep.csv     written by collect
 *   sweep.lock    flock'd while a sweep works on DIR (one at a time), held
 *                 by the sweep, its GNU parallel and every run until the
 *                 last of them ends
 */
#ifndef SL_SWEEP_H
#define SL_SWEEP_H

#include <stdio.h>

typedef struct sl_sweep_opts {
  const char *file; /* the sweep file */
  const char *dir;  /* the sweep directory; NULL: output/<name> */
  int jobs;         /* runs at once (parallel -j; Slurm's %cap); >= 1 */
  int resume;       /* continue the sweep already in dir */
  int slurm;        /* write sweep.sbatch instead of running */
  int dry_run;      /* write nothing; list what would run */
  const char *bin;  /* absolute path of the softlevel binary the jobs call */
} sl_sweep_opts;

/* Read and check the sweep file, make every deck (each checked by
 * sl_deck_load_set), then write the sweep directory and run the runs not
 * done yet through GNU parallel (or write the Slurm script).  Progress and
 * the final count go to out.  Returns SL_OK when every run is done;
 * SL_ERR_DECK for a bad sweep file or a combination that is no valid deck
 * ("FILE:LINE: ..." or "FILE: run ID (--set ...): ..."); SL_ERR_EXISTS when
 * dir holds something else, or a sweep without resume, or a sweep made from
 * a different sweep file; SL_ERR_IO when another sweep holds dir's lock
 * (checked first, so of two sweeps started together the second always gets
 * this); SL_ERR_SOLVER when some runs failed (the message counts them);
 * SL_ERR_INTERRUPTED when SIGINT, SIGTERM or SIGHUP stopped the sweep (GNU
 * parallel and the running runs are stopped with it; --resume continues);
 * SL_ERR_IO / SL_ERR_LIB (parallel not found) otherwise.  A dry run makes
 * the same checks of dir and writes nothing.  --jobs is capped at the runs
 * to do and at 4 per CPU (not --slurm), which out is told. */
int sl_sweep_run(const sl_sweep_opts *o, FILE *out);

/* Write dir/sweep.csv (atomically): run,<manifest's swept columns>,status,
 * wall_s, then every column of the runs' series.csv (one header for all;
 * none when no run wrote one), one row per run and output time; a run without
 * series rows gets one row with empty series columns.  status is summary.json's ("ok", "failed", "interrupted") or
 * "missing" when there is no summary.json.  Lists every run not ok on out.
 * Each run with a summary.json is checked whole first, by the rules compare
 * applies (sl_result_check, failed and interrupted runs allowed); one that
 * is not (a series.csv row cut short, ...) stops collect with that check's
 * message and SL_ERR_USAGE, sweep.csv untouched; a "running" run (still
 * going, or killed) is listed without its rows.
 * Returns SL_OK when all runs are ok, SL_ERR_SOLVER when the table was
 * written but some runs are not ok, SL_ERR_USAGE when dir is not a sweep
 * directory (no readable manifest.csv) or a run is damaged, SL_ERR_DECK (a
 * bad manifest, series headers that differ) or SL_ERR_IO otherwise.  What it
 * prints has every control character escaped (sl_text_printable). */
int sl_sweep_collect(const char *dir, FILE *out);

#endif
