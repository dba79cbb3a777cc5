/*
 * sl_error.h - one status enum and one error-recording macro for all of softlevel.
 *
 * Every fallible function returns an int: SL_OK (0) on success, a negative
 * sl_status on failure.  Before returning an error it records a message with
 * SL_ERROR(), which keeps file, line, function and a formatted sentence in a
 * thread-local buffer; the command line prints sl_error_message() once.
 */
#ifndef SL_ERROR_H
#define SL_ERROR_H

#include <stdarg.h>

typedef enum {
  SL_OK = 0,
  SL_ERR_DECK = -1,        /* bad input deck: the message names file, line, key */
  SL_ERR_USAGE = -2,       /* bad command line */
  SL_ERR_NOMEM = -3,       /* allocation failed */
  SL_ERR_IO = -4,          /* a file could not be read or written */
  SL_ERR_SOLVER = -5,      /* CVODE (or an inner solve) failed */
  SL_ERR_LIB = -6,         /* FFTW, KLU, UDUNITS or cJSON failed */
  SL_ERR_INTERRUPTED = -7, /* SIGINT or SIGTERM received */
  SL_ERR_INVALID = -8,     /* a programming error: bad argument to a function */
  SL_ERR_EXISTS = -9       /* output directory exists and is not empty */
} sl_status;

/* A short constant description of a status code ("bad input deck", ...). */
const char *sl_strerror(int status);

/* Record an error; printf-style.  Returns code so that it can be returned. */
int sl_error_set(int code, const char *file, int line, const char *func, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

/* The last recorded message (a person's sentence, without file/line of the C
 * source), or "" when none.  Valid until the next sl_error_set() call. */
const char *sl_error_message(void);

/* Where the last error was raised in the C source ("src/input/deck.c:123 (fn)"). */
const char *sl_error_origin(void);

/* Forget the last error. */
void sl_error_clear(void);

/* Record: an expression worth code, for `rc = SL_SET(...)` and conditions. */
#define SL_SET(code, ...) sl_error_set((code), __FILE__, __LINE__, __func__, __VA_ARGS__)

/* Record and return. */
#define SL_ERROR(code, ...) return SL_SET((code), __VA_ARGS__)

/* The goto forms, for functions that own resources and release them at one
 * label (GSL's GSL_ERROR_VAL, PETSc's PetscCheck/PetscCall with a cleanup):
 *   SL_FAIL(rc, label, code, fmt, ...)  record, rc = code, goto label;
 *   SL_CHECK(rc, label, expr)           rc = expr (a status); on < 0 goto label
 *                                       (the message is already recorded);
 *   SL_LIBCALL(rc, label, expr, what)   a library call returning < 0 on failure
 *                                       (SUNDIALS, KLU's status, ...): on failure
 *                                       record SL_ERR_LIB "WHAT failed (flag F)"
 *                                       and goto label. */
#define SL_FAIL(rc, label, code, ...)                                                              \
  do {                                                                                             \
    (rc) = SL_SET((code), __VA_ARGS__);                                                            \
    goto label;                                                                                    \
  } while (0)

#define SL_CHECK(rc, label, expr)                                                                  \
  do {                                                                                             \
    (rc) = (expr);                                                                                 \
    if ((rc) < 0) goto label;                                                                      \
  } while (0)

#define SL_LIBCALL(rc, label, expr, what)                                                          \
  do {                                                                                             \
    int sl_lib_flag_ = (expr);                                                                     \
    if (sl_lib_flag_ < 0)                                                                          \
      SL_FAIL(rc, label, SL_ERR_LIB, "%s failed (flag %d)", (what), sl_lib_flag_);                 \
  } while (0)

/* Propagate a negative status (the message is already recorded). */
#define SL_TRY(expr)                                                                               \
  do {                                                                                             \
    int sl_try_rc_ = (expr);                                                                       \
    if (sl_try_rc_ < 0) return sl_try_rc_;                                                         \
  } while (0)

#endif
