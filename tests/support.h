/*
 * tests/support.h - what the test files share: reading a file whole, a
 * temporary directory and paths in it, the binary under test and a shell to
 * run it, and a parameter fixture that starts from the deck's defaults.
 *
 * Every function asserts (Criterion) where a test could not go on, so a
 * caller needs no error path: an allocation or mkdtemp that fails ends the
 * test.  The tests run from the repository root.
 */
#ifndef SL_TESTS_SUPPORT_H
#define SL_TESTS_SUPPORT_H

#include <stdio.h>

#include "sl_film.h"
#include "sl_grid.h"
#include "sl_output.h"
#include "sl_params.h"

/* The whole file as a NUL-terminated string the caller frees; NULL if it
 * cannot be opened.  slurp_n: its length into *len too (NUL bytes inside
 * included). */
char *slurp(const char *path);
char *slurp_n(const char *path, size_t *len);

/* "dir/name", allocated; the caller frees. */
char *join(const char *dir, const char *name);

/* fopen of dir/name with mode (asserted). */
FILE *open_in(const char *dir, const char *name, const char *mode);

/* dir/name opened for reading past its header line (asserted: it has one). */
FILE *open_csv(const char *dir, const char *name);

/* A new empty directory /tmp/sl_test_XXXXXX (mkdtemp), its name allocated;
 * remove it with rm_tree and free the name. */
char *make_tmpdir(void);

/* rm -rf dir: its files, links and subdirectories (links are not followed),
 * then dir itself.  A missing dir is no error. */
void rm_tree(const char *dir);

/* rm_tree(dir), then free the name (of make_tmpdir). */
void rm_tmpdir(char *dir);

/* The binary under test: $SOFTLEVEL_BIN (make sanitize points it at the
 * sanitized build) or bin/softlevel. */
const char *bin_path(void);

/* The shell command line printf(fmt, ...) (one command or a list) run by
 * system(), the stdout and stderr of all of it into dir/out.txt; returns its
 * exit status (asserts it exited). */
int sh(const char *dir, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Write text to path (created or truncated); asserts it was written. */
void write_text(const char *path, const char *text);

/* sl_deck_load of a deck given as text (in a temporary file, removed
 * after); returns its status (the message in sl_error_message()). */
int load_text(const char *text, sl_params *p);

/* Run p (linear: the linear solution, sl_driver_linear) into the result
 * directory dir (made, or emptied: force); asserts the run succeeded.  info
 * (may be NULL) receives the run's sl_run_info. */
void run_params(const sl_params *p, const char *dir, int linear, sl_run_info *info);

/* Run p in-process, no files: h (m) at every output time, n_outputs x cells
 * (h[k cells + i]), malloc'ed for the caller; asserts the run succeeded. */
double *run_h(const sl_params *p);

/* What fn(f, p) prints (sl_deck_write, sl_deck_warn), as a string the caller
 * frees; fn's return value into *ret when ret is not NULL. */
char *printed(int (*fn)(FILE *, const sl_params *), const sl_params *p, int *ret);

/* A grid of p->cells cells on [p->xmin, p->xmax] into *g and the film of p
 * on it (asserted; the film keeps p, which must outlive it).  Destroy both. */
sl_film *make_film(const sl_params *p, sl_grid **g);

/* sl_film_destroy and sl_grid_destroy of make_film's pair. */
void destroy_film(sl_film **F, sl_grid **g);

/* J v of film F at state D (n cells, sl_film_jtsetup at D) against the
 * central difference (f(D + eps v) - f(D - eps v))/(2 eps) of its right-hand
 * side: the relative 2-norm |J v - dq|/|dq| (the calls asserted). */
double jtimes_vs_central_difference(sl_film *F, const double *D, const double *v, long n,
                                    double eps);

/* What a test sets of the parameters.  The [film] and [substrate] values and
 * the [model] choices are always taken (a choice's 0 is the deck's default);
 * mu = 0 (with s0 = 0) is a rigid substrate, as the deck makes it, otherwise
 * elastic.  The [grid] fields and inner_tol left 0 keep the deck's defaults
 * (sl_deck_defaults: -20 um to 20 um, 2048 cells, order 4, 1e-12), as do
 * all the fields not named here. */
typedef struct {
  double h1, h2, gamma, eta; /* [film]: m, m, N/m, Pa s (required, no default) */
  double mu, s0;             /* [substrate]: Pa, m */
  sl_mobility mobility;
  sl_drag drag;
  sl_liquid liquid;
  sl_wall_shear wall_shear;
  double xmin, xmax; /* [grid]: m */
  long cells;
  int order;        /* 2 or 4; 0: the default, 4 */
  double inner_tol; /* [solver] inner_tol */
} param_case;

/* sl_deck_defaults with the values of c. */
sl_params case_params(param_case c);

/* case_params of a film h1, h2 (m), gamma (N/m), eta (Pa s) on a layer mu
 * (Pa), s0 (m), on cells cells of [xmin, xmax] (m), with order (0: the
 * default) and inner_tol (0: the default): the fixtures' common part, in
 * one line each. */
sl_params film_case(double h1, double h2, double gamma, double eta, double mu, double s0,
                    double xmin, double xmax, long cells, int order, double inner_tol);

/* The Fig. 5 case (inputs/paper_fig5.deck's film and layer) with liquid,
 * on a rigid substrate when sub says so, on [-X, X] (X = 0: the deck's
 * default domain). */
sl_params fig5_case(sl_liquid liquid, sl_substrate sub, double X);

/* max over p's output times and cells of |h_a - h_b| / h2, the infinite-line
 * linear solutions of a and b (sl_linear) evaluated at every cell centre of
 * p's grid (relative to p's x_step). */
double linear_max_diff_h2(const sl_params *p, const sl_params *a, const sl_params *b);

#endif
