/*
 * deck_text.c - step 1 of loading a deck: the file's bytes and lines.
 *
 * The whole file is read (at most MAX_FILE bytes) and must be text: no NUL
 * byte, valid UTF-8 (sl_text_utf8_len), lines of at most DECK_MAX_LINE bytes
 * (inih would split longer ones silently), something besides blanks and
 * comments.  The lines are then cleaned for inih: '#' comments and trailing
 * blanks removed, key and section lines un-indented, and an indented line
 * without '=' marked as continuing the value above (ctx.cont).
 */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "deck_internal.h"
#include "sl_text.h"

#define MAX_FILE (1L << 20)

/* ------------------------------------------------ step 1: text and lines */

/* The section and key a raw line is about, for messages ("[time] outputs: "),
 * or "" when the line has no '=' before any comment (an over-long comment
 * line has no key: "# a = b" or "; a = b" must not name one). */
static void line_topic(const char *raw, size_t len, const char *section, char *buf, size_t n)
{
  const char *hash = memchr(raw, '#', len);
  if (hash) len = (size_t)(hash - raw);
  const char *eq = memchr(raw, '=', len);
  buf[0] = '\0';
  if (!eq) return;
  const char *a = raw, *b = eq;
  while (a < b && isspace((unsigned char)*a)) a++;
  if (a < b && *a == ';') return;
  while (b > a && isspace((unsigned char)b[-1])) b--;
  int klen = (int)(b - a) > 64 ? 64 : (int)(b - a);
  snprintf(buf, n, "[%s] %.*s: ", section, klen, a);
}

int deck_read_file(ctx *c, char **text, size_t *len)
{
  *text = sl_text_read_file(c->path, MAX_FILE, len);
  if (*text) return 0;
  if (errno == ENOMEM)
    c->nomem = 1;
  else if (errno == EFBIG)
    deck_fail(c, DECK_NO_LINE, "expected a deck of at most %ld bytes, got a larger file", MAX_FILE);
  else if (errno == EIO)
    deck_fail(c, DECK_NO_LINE, "cannot read the deck");
  else
    deck_fail(c, DECK_NO_LINE, "cannot open the deck: %s", strerror(errno));
  return -1;
}

/* Split the text into cleaned lines: comments after '#' removed, trailing
 * blanks removed, indented key lines and section lines un-indented (so that
 * inih's multi-line rule applies only to real continuation lines). */
int deck_check_text(ctx *c, const char *text, size_t len)
{
  int lineno = 1, col = 1;
  for (size_t i = 0; i < len;) {
    if (text[i] == '\0') {
      deck_fail(c, lineno, "expected a text deck, got a binary file (NUL byte in column %d)", col);
      return -1;
    }
    int l = sl_text_utf8_len((const unsigned char *)text + i, len - i);
    if (!l) {
      deck_fail(c, lineno,
                "expected a UTF-8 text deck, got a binary file (invalid byte 0x%02X "
                "in column %d)",
                (unsigned)(unsigned char)text[i], col);
      return -1;
    }
    if (text[i] == '\n') lineno++, col = 0;
    i += (size_t)l;
    col++;
  }
  return 0;
}

int deck_split_lines(ctx *c, const char *text, size_t len)
{
  size_t pos = 0;
  /* A UTF-8 byte order mark is allowed, as inih allows it. */
  if (len >= 3 && !memcmp(text, "\xEF\xBB\xBF", 3)) pos = 3;
  int cap = 64, lineno = 0, content = 0;
  char section[64] = "";
  c->lines = malloc((size_t)cap * sizeof *c->lines);
  c->cont = malloc((size_t)cap);
  if (!c->lines || !c->cont) return c->nomem = 1, -1;
  while (pos < len) {
    const char *raw = text + pos;
    const char *nl = memchr(raw, '\n', len - pos);
    size_t rlen = nl ? (size_t)(nl - raw) : len - pos;
    pos += rlen + (nl ? 1 : 0);
    lineno++;
    size_t clen = rlen;
    if (clen && raw[clen - 1] == '\r') clen--;
    char *line = malloc(DECK_MAX_LINE + 2);
    if (!line) return c->nomem = 1, -1;
    if (c->nlines == cap) {
      cap *= 2;
      char **l2 = realloc(c->lines, (size_t)cap * sizeof *l2);
      if (l2) c->lines = l2;
      char *c2 = realloc(c->cont, (size_t)cap);
      if (c2) c->cont = c2;
      if (!l2 || !c2) {
        free(line);
        return c->nomem = 1, -1;
      }
    }
    c->lines[c->nlines] = line;
    c->cont[c->nlines] = 0;
    c->nlines++;
    line[0] = '\0';
    if (clen > DECK_MAX_LINE) {
      char topic[96];
      line_topic(raw, clen, section, topic, sizeof topic);
      deck_fail(c, lineno,
                "%sexpected a line of at most %d bytes, got %zu bytes "
                "(split a long value over indented continuation lines)",
                topic, DECK_MAX_LINE, clen);
      continue; /* parse the rest; the first error in file order wins */
    }
    memcpy(line, raw, clen);
    line[clen] = '\0';
    char *hash = strchr(line, '#');
    if (hash) *hash = '\0';
    size_t e = strlen(line);
    while (e && isspace((unsigned char)line[e - 1])) line[--e] = '\0';
    size_t s = 0;
    while (isspace((unsigned char)line[s])) s++;
    if (!line[s]) continue;
    if (line[s] == ';') continue; /* inih's own comment character */
    content = 1;
    if (line[s] == '[' || strchr(line + s, '=') || strchr(line + s, ':')) {
      memmove(line, line + s, e - s + 1);
      if (line[0] == '[') {
        const char *close = strchr(line, ']');
        size_t nlen = close ? (size_t)(close - line - 1) : strlen(line) - 1;
        if (nlen >= sizeof section) nlen = sizeof section - 1;
        memcpy(section, line + 1, nlen);
        section[nlen] = '\0';
        header *h2 = realloc(c->hdr, (size_t)(c->nhdr + 1) * sizeof *h2);
        if (!h2) return c->nomem = 1, -1;
        c->hdr = h2;
        c->hdr[c->nhdr].name = deck_dup_str(c, section);
        c->hdr[c->nhdr].line = lineno;
        c->nhdr++;
        if (c->nomem) return -1;
        if (!close) deck_fail(c, lineno, "expected a section header '[name]', got '%s'", line);
      }
    } else if (s > 0) {
      c->cont[c->nlines - 1] = 1;
    }
  }
  if (!content) {
    deck_fail(c, DECK_NO_LINE,
              "expected a deck with [film], [substrate] and [time] sections, got "
              "an empty file (only blanks and comments)");
    return -1;
  }
  return 0;
}
