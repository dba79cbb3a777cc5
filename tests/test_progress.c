/*
 * test_progress.c - the progress line's arithmetic (src/solve/progress.h, an
 * internal header of driver.c: tested here directly rather than through a
 * terminal, since the line is only printed when stderr is one).
 */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "../src/solve/progress.h"

/* Log-spaced: each decade of 1 s .. 1e5 s is a fifth of the run. */
Test(progress, fraction_is_linear_in_log_t)
{
  const double lo = 1.0, hi = 1e5;
  cr_expect_float_eq(sl_progress_fraction(10.0, lo, hi), 0.2, 1e-14);
  cr_expect_float_eq(sl_progress_fraction(1e3, lo, hi), 0.6, 1e-14);
  cr_expect_float_eq(sl_progress_fraction(2.385e2, lo, hi), log10(2.385e2) / 5.0, 1e-14);
  /* the case: half the wall time of a log-spaced run is not 0.0 % */
  cr_expect_gt(sl_progress_fraction(31.6, lo, hi), 0.29);
  /* clamped: before lo, after hi, at t = 0 */
  cr_expect_eq(sl_progress_fraction(0.37, lo, hi), 0.0);
  cr_expect_eq(sl_progress_fraction(0.0, lo, hi), 0.0);
  cr_expect_eq(sl_progress_fraction(hi, lo, hi), 1.0);
  cr_expect_eq(sl_progress_fraction(3e5, lo, hi), 1.0);
  /* other decades give the same fractions: only ratios count */
  cr_expect_float_eq(sl_progress_fraction(2.385e-3, 2.385e-4, 2.385e1), 0.2, 1e-14);
}

/* No log span (lo unknown, or lo >= hi): linear in t, never NaN. */
Test(progress, degenerate_span_falls_back_to_linear)
{
  cr_expect_float_eq(sl_progress_fraction(25.0, 0.0, 100.0), 0.25, 1e-15);
  cr_expect_float_eq(sl_progress_fraction(25.0, 100.0, 100.0), 0.25, 1e-15);
  cr_expect_eq(sl_progress_fraction(25.0, 0.0, 0.0), 0.0);
  cr_expect(isnan(sl_progress_left(25.0, 0.0, 100.0, 3.0)));
  cr_expect(isnan(sl_progress_left(25.0, 100.0, 100.0, 3.0)));
}

/* The time left from the wall time per unit of ln t so far. */
Test(progress, time_left_from_the_rate_in_log_t)
{
  const double lo = 1.0, hi = 1e5;
  /* 2 decades took 4.2 s: 3 more take 6.3 s */
  cr_expect_float_eq(sl_progress_left(100.0, lo, hi, 4.2), 6.3, 1e-12);
  /* lo = 2.385e-9 s (a first step), hi = 2.385e3 s: 12 decades; 3 done in 1.5 s */
  cr_expect_float_eq(sl_progress_left(2.385e-6, 2.385e-9, 2.385e3, 1.5), 4.5, 1e-12);
  cr_expect_eq(sl_progress_left(hi, lo, hi, 7.0), 0.0);
  /* too little of the span covered for a rate */
  cr_expect(isnan(sl_progress_left(1.0 + 1e-6, lo, hi, 0.01)));
  cr_expect(isnan(sl_progress_left(0.5, lo, hi, 0.01)));
  cr_expect(isnan(sl_progress_left(100.0, lo, hi, NAN)));
}

Test(progress, durations_for_a_person)
{
  char b[32];
  sl_progress_duration(b, sizeof b, NAN);
  cr_expect_str_eq(b, "-");
  sl_progress_duration(b, sizeof b, -1.0);
  cr_expect_str_eq(b, "-");
  sl_progress_duration(b, sizeof b, 0.37);
  cr_expect_str_eq(b, "0.4 s");
  sl_progress_duration(b, sizeof b, 42.4);
  cr_expect_str_eq(b, "42 s");
  sl_progress_duration(b, sizeof b, 210.0);
  cr_expect_str_eq(b, "3.5 min");
  sl_progress_duration(b, sizeof b, 7560.0);
  cr_expect_str_eq(b, "2.1 h");
}
