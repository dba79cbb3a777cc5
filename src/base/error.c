/*
 * error.c - the thread-local "last error" record behind SL_ERROR().
 */
#include "sl_error.h"

#include <stdio.h>
#include <string.h>

static _Thread_local char message[2048];
static _Thread_local char origin[256];

const char *sl_strerror(int status)
{
  switch (status) {
  case SL_OK:
    return "success";
  case SL_ERR_DECK:
    return "bad input deck";
  case SL_ERR_USAGE:
    return "bad command line";
  case SL_ERR_NOMEM:
    return "out of memory";
  case SL_ERR_IO:
    return "input/output error";
  case SL_ERR_SOLVER:
    return "solver failure";
  case SL_ERR_LIB:
    return "library failure";
  case SL_ERR_INTERRUPTED:
    return "interrupted";
  case SL_ERR_INVALID:
    return "invalid argument";
  case SL_ERR_EXISTS:
    return "output directory not empty";
  default:
    return "unknown error";
  }
}

int sl_error_set(int code, const char *file, int line, const char *func, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(message, sizeof message, fmt, ap);
  va_end(ap);
  snprintf(origin, sizeof origin, "%s:%d (%s)", file, line, func);
  return code;
}

const char *sl_error_message(void) { return message; }

const char *sl_error_origin(void) { return origin; }

void sl_error_clear(void)
{
  message[0] = '\0';
  origin[0] = '\0';
}
