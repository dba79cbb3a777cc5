/*
 * deck_ctx.c - the load context that every step of the deck module shares
 * (deck_internal.h: ctx): the first error in file order (deck_fail), the
 * shortened echo of a value in a message (deck_shown), copies that record
 * running out of memory (deck_dup_str), and freeing the context.
 *
 * The bottom of the deck module: the step files (deck_text.c, deck_ini.c,
 * deck_units.c, deck_check.c) and deck.c call it, and it calls none of them
 * (only the key table's size, deck_keys.c), so no step calls back into deck.c.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "deck_internal.h"
#include "sl_text.h"

/* Remember an error at line (DECK_NO_LINE for the whole file) unless one at an
 * earlier line is already known.  The message gets "FILE:LINE: " in front. */
void deck_fail(ctx *c, int line, const char *fmt, ...)
{
  if (line >= c->err_line && c->err_line != 0) return;
  char body[1536];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(body, sizeof body, fmt, ap);
  va_end(ap);
  if (line == DECK_NO_LINE)
    snprintf(c->msg, sizeof c->msg, "%s: %s", c->path, body);
  else if (c->nsets && line > c->nlines) {
    char set[DECK_SHOWN + 48];
    snprintf(c->msg, sizeof c->msg, "--set %s: %s",
             deck_shown(c->sets[line - c->nlines - 1], set, sizeof set), body);
  } else
    snprintf(c->msg, sizeof c->msg, "%s:%d: %s", c->path, line, body);
  c->err_line = line;
}

const char *deck_shown(const char *s, char *buf, size_t n)
{
  return sl_text_shortened(buf, n, s, DECK_SHOWN);
}

char *deck_dup_str(ctx *c, const char *s)
{
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (!d)
    c->nomem = 1;
  else
    memcpy(d, s, n);
  return d;
}

void deck_ctx_free(ctx *c)
{
  for (int i = 0; i < c->nlines; i++) free(c->lines[i]);
  free(c->lines);
  free(c->cont);
  for (int i = 0; i < c->nent; i++) {
    free(c->ent[i].section);
    free(c->ent[i].key);
    free(c->ent[i].value);
  }
  free(c->ent);
  for (int i = 0; i < c->nhdr; i++) free(c->hdr[i].name);
  free(c->hdr);
  for (size_t k = 0; k < deck_nkeys; k++) free(c->pathv[k]);
  /* c->units is the process-wide system (deck_units_system()): not freed here */
}
