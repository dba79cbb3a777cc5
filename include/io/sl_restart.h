/*
 * sl_restart.h - the state of a finished result directory, to continue from:
 * the `restart` initial shape ([initial] from, from_time) and `run --resume`.
 *
 * A result directory (sl_output.h) holds the liquid surface h_m and the solid
 * surface delta_m of every output time in profiles.csv, both measured from
 * the undeformed solid; the liquid thickness is their difference
 * (docs/model.md §1, sl_film_fields: h = h0 + Delta + delta), so
 *
 *   Delta_i = (h_i - delta_i) - h0,   h0 = h1 + h2/2,
 *
 * from the %.17g text, which reads back to the very doubles that were
 * written.  The two subtractions round once each: |Delta - Delta_written| <=
 * 2 eps max|h|; measured 7.9e-23 m = 6.6e-16 h2 on the paper's film
 * (tests/test_restart.c).  The elastic fields are not read: they follow
 * from Delta (the solid responds at once).
 */
#ifndef SL_RESTART_H
#define SL_RESTART_H

#include <stddef.h>

#include "sl_params.h"

/* The state Delta (p->cells values, m, caller's array) of the result
 * directory dir at the output time from_time_s, or at its last complete
 * output time when from_time_s is NaN; *t0_s receives that time (the one in
 * the file).  A time matches when it is within 1e-12 relative of from_time_s
 * (an absolute 1e-300 s for t = 0).
 *
 * dir/summary.json must have status "ok", "failed" or "interrupted" (a
 * "running" or missing one means the files are incomplete) and the same grid
 * ([grid] xmin, xmax, cells) and physics ([film] h1, h2, gamma, eta;
 * [substrate] type, mu, s0; [model] mobility, drag, liquid) as p: lengths and
 * moduli equal to 1e-12 relative, the rest exactly.  profiles.csv must hold
 * whole blocks of p->cells rows, on p's cell centres, with finite values and
 * a positive thickness, and be, with series.csv, the whole of what
 * summary.json says was written (sl_result.h's rules: its t_start_s and output
 * times in order, all of them when the status is "ok"), read to its end
 * whatever from_time_s is: a result cut at a block boundary is refused, not
 * restarted from its last surviving block.
 *
 * Returns SL_OK; SL_ERR_USAGE (exit 2) when the directory is not a whole
 * result: missing, incomplete, malformed, cut, status "running" (sl_result's
 * rules and messages, the same text compare, field and plot give);
 * SL_ERR_DECK (exit 2) when the result does not fit the deck: another grid
 * or physics, off the deck's cell centres, a thickness <= 0, or the time is
 * not in it (the message names the file, and for a mismatch the key with
 * both values, e.g. "[grid] cells: the result has 512, the deck has 256");
 * SL_ERR_IO when a file cannot be read; SL_ERR_NOMEM.  Delta and *t0_s are written only on success.  Reads only. */
int sl_restart_state(const char *dir, double from_time_s, const sl_params *p, double *Delta,
                     double *t0_s);

/* The state a run of the restart deck p ([initial] shape = restart) into
 * the output directory outdir starts from: sl_restart_state of p's from and
 * from_time, read before outdir is touched (the caller hands it to the
 * driver as sl_driver_opts.Delta0).  SL_ERR_DECK, nothing read, when from
 * is outdir itself (the same device and inode: through a symbolic link or
 * another spelling too; a run there would clear it first); SL_ERR_DECK when
 * the deck has no output time after the start (nothing to compute); else as
 * sl_restart_state. */
int sl_restart_start(const sl_params *p, const char *outdir, double *Delta, double *t0_s);

/* The deck keys a --resume may change, all of [solver]: the fixes the
 * solver's failure messages suggest (driver.c: raise max_steps, loosen or
 * tighten rtol and atol, a larger prec_band or maxl), none of which changes
 * the equation or the grid; every other key must be the run's own.  The one
 * list (an X-macro), for the check and for the texts that name it. */
#define SL_RESUME_MAY_CHANGE(X) X(rtol) X(atol) X(max_steps) X(maxl) X(prec_band)
#define SL_RESUME_KEY_TEXT_(k) " " #k
/* "[solver] rtol atol max_steps maxl prec_band" */
#define SL_RESUME_MAY_CHANGE_TEXT "[solver]" SL_RESUME_MAY_CHANGE(SL_RESUME_KEY_TEXT_)

/* For `run DECK -o dir --resume`: is dir a run of the deck p that can be
 * continued?  Reads dir/summary.json and dir/deck.ini (the caller holds
 * dir's lock).  *done = 1 when the run is complete (status "ok": nothing to
 * do), else 0.  summary.json's command must be "run" (a `linear` result is
 * not continued by the nonlinear solver), and the deck the same in both
 * cases: dir/deck.ini is loaded with sl_deck_load and written back with
 * sl_deck_write beside p, and the two texts must agree line for line, their
 * comments aside (the deck's path, what [solver] accuracy chose), so every
 * key counts and equal means the same doubles; the keys of
 * SL_RESUME_MAY_CHANGE may differ, and changed (cap bytes, may be NULL)
 * receives them as "[solver] max_steps 10 -> 100000; ..." ("" when none).
 * Returns SL_OK, SL_ERR_USAGE (summary.json unreadable or malformed:
 * sl_result's message), SL_ERR_DECK (no result there, another command's,
 * status "running": a run killed or still writing, or the first differing key with
 * both values: "[grid] cells: DIR/deck.ini has 512, the deck has 256"),
 * SL_ERR_NOMEM or SL_ERR_IO. */
int sl_restart_resumable(const char *dir, const sl_params *p, int *done, char *changed, size_t cap);

#endif
