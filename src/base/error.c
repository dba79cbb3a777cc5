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

/* Every message is one line a person reads: a control byte that reached it
 * through an argument (a file name, another program's text) is shown as
 * \xHH, as sl_text_printable shows it, so that no name can start a new line
 * of a message or drive the terminal. */
static void escape_controls(char *m, size_t cap)
{
  char out[sizeof message];
  size_t o = 0;
  for (const unsigned char *c = (const unsigned char *)m; *c && o + 5 < sizeof out; c++) {
    if (*c < 0x20 || *c == 0x7f)
      o += (size_t)snprintf(out + o, sizeof out - o, "\\x%02X", *c);
    else
      out[o++] = (char)*c;
  }
  out[o] = '\0';
  snprintf(m, cap, "%s", out);
}

int sl_error_set(int code, const char *file, int line, const char *func, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(message, sizeof message, fmt, ap);
  va_end(ap);
  escape_controls(message, sizeof message);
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
