/*
 * progress.h - the arithmetic of the progress line (internal: included by
 * driver.c and tests/test_progress.c only, not part of the library's API).
 *
 * A levelling run is log-spaced: CVODE's step grows about like t, so the
 * steps (and the wall time) per decade of t are roughly constant, and a
 * percentage linear in t sits at 0 % for most of the run.  The progress is
 * therefore the fraction of log t covered between a lower time lo and the
 * last output time hi:
 *
 *     f(t) = ln(t/lo) / ln(hi/lo),   clamped to [0, 1],
 *
 * with lo about the end of the solver's first step (driver.c's
 * progress_start).  When ln(hi/lo) is not positive (lo >= hi, or
 * lo <= 0: not known yet) the fraction falls back to t/hi.
 *
 * The time left assumes the wall time per unit of ln t stays what it has
 * been since t passed lo:
 *
 *     left = wall_since_lo * ln(hi/t) / ln(t/lo),
 *
 * unknown (NaN) until f reaches SL_PROGRESS_MIN_FRACTION (a rate measured
 * over a sliver of log t is noise) or when the log span is degenerate.
 */
#ifndef SL_PROGRESS_H
#define SL_PROGRESS_H

#include <math.h>
#include <stdio.h>

#define SL_PROGRESS_MIN_FRACTION 1e-3

/* Fraction of the run done at time t (s), in [0, 1]. */
static inline double sl_progress_fraction(double t, double lo, double hi)
{
  if (!(hi > 0.0) || !(t > 0.0)) return 0.0;
  double f;
  if (lo > 0.0 && hi > lo)
    f = t <= lo ? 0.0 : log(t / lo) / log(hi / lo);
  else
    f = t / hi;
  return f < 0.0 ? 0.0 : f > 1.0 ? 1.0 : f;
}

/* Wall time left (s), from the wall time spent since t passed lo; NaN when
 * it cannot be estimated yet. */
static inline double sl_progress_left(double t, double lo, double hi, double wall_since_lo)
{
  if (!(lo > 0.0 && hi > lo) || !(wall_since_lo >= 0.0)) return NAN;
  double f = sl_progress_fraction(t, lo, hi);
  if (f < SL_PROGRESS_MIN_FRACTION) return NAN;
  if (f >= 1.0) return 0.0;
  return wall_since_lo * log(hi / t) / log(t / lo);
}

/* A duration for a person: "-" when unknown, else s, min or h with 2-3
 * significant digits ("0.4 s", "42 s", "3.5 min", "2.1 h").  Writes at most
 * cap bytes. */
static inline void sl_progress_duration(char *buf, size_t cap, double s)
{
  if (!isfinite(s) || s < 0.0)
    snprintf(buf, cap, "-");
  else if (s < 9.95)
    snprintf(buf, cap, "%.1f s", s);
  else if (s < 99.5)
    snprintf(buf, cap, "%.0f s", s);
  else if (s < 5940.0)
    snprintf(buf, cap, "%.1f min", s / 60.0);
  else
    snprintf(buf, cap, "%.1f h", s / 3600.0);
}

#endif
