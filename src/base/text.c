/*
 * text.c - UTF-8 validation and the printable form of a path (sl_text.h).
 */
#include "sl_text.h"

#include <errno.h>
#include <stdint.h>
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sl_text_utf8_len(const unsigned char *s, size_t n)
{
  unsigned char b = s[0];
  int len;
  uint32_t cp;
  if (b < 0x80) return 1;
  if (b >= 0xC2 && b <= 0xDF)
    len = 2, cp = b & 0x1F;
  else if (b >= 0xE0 && b <= 0xEF)
    len = 3, cp = b & 0x0F;
  else if (b >= 0xF0 && b <= 0xF4)
    len = 4, cp = b & 0x07;
  else
    return 0;
  if ((size_t)len > n) return 0;
  for (int i = 1; i < len; i++) {
    if ((s[i] & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (s[i] & 0x3F);
  }
  if ((len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) || cp > 0x10FFFF ||
      (cp >= 0xD800 && cp <= 0xDFFF))
    return 0;
  return len;
}

/* The code point of a valid sequence of len bytes. */
static uint32_t code_point(const unsigned char *s, int len)
{
  static const unsigned char lead_mask[5] = {0, 0x7F, 0x1F, 0x0F, 0x07};
  uint32_t cp = s[0] & lead_mask[len];
  for (int i = 1; i < len; i++) cp = (cp << 6) | (s[i] & 0x3F);
  return cp;
}

/* Append piece (k bytes) if it fits with the NUL; 0 when it does not. */
static int put(char *out, size_t cap, size_t *at, const char *piece, size_t k)
{
  if (*at + k + 1 > cap) return 0;
  memcpy(out + *at, piece, k);
  *at += k;
  return 1;
}

/* The controls a terminal acts on, beyond C0 and DEL: C1, the line and
 * paragraph separators and the bidirectional embeddings, overrides and
 * isolates (which reorder what follows them on screen). */
static int is_format_control(uint32_t cp)
{
  return (cp >= 0x80 && cp <= 0x9F) || (cp >= 0x2028 && cp <= 0x202E) ||
         (cp >= 0x2066 && cp <= 0x2069);
}

int sl_text_plain_len(const char *s, size_t n)
{
  const unsigned char *u = (const unsigned char *)s;
  int l = sl_text_utf8_len(u, n);
  if (l == 1) return u[0] < 0x20 || u[0] == 0x7F ? 0 : 1;
  if (l > 1 && is_format_control(code_point(u, l))) return 0;
  return l;
}

char *sl_text_printable(char *out, size_t cap, const char *s)
{
  const unsigned char *u = (const unsigned char *)s;
  size_t n = strlen(s), at = 0;
  char esc[8];
  for (size_t i = 0; i < n;) {
    int l = sl_text_plain_len(s + i, n - i);
    int ok;
    if (l > 0) {
      ok = put(out, cap, &at, s + i, (size_t)l);
    } else {
      l = sl_text_utf8_len(u + i, n - i);
      if (l > 1) {
        snprintf(esc, sizeof esc, "\\u%04X", (unsigned)code_point(u + i, l));
        ok = put(out, cap, &at, esc, 6);
      } else {
        snprintf(esc, sizeof esc, "\\x%02X", (unsigned)u[i]);
        ok = put(out, cap, &at, esc, 4);
        l = 1;
      }
    }
    if (!ok) break;
    i += (size_t)l;
  }
  out[at] = '\0';
  return out;
}

const char *sl_text_find_control(const char *s)
{
  size_t n = strlen(s);
  for (size_t i = 0; i < n;) {
    const unsigned char *u = (const unsigned char *)s + i;
    int l = sl_text_utf8_len(u, n - i);
    if (!l) { /* not UTF-8: not a control character */
      i++;
      continue;
    }
    if (u[0] != '\t' && !sl_text_plain_len(s + i, n - i)) return s + i;
    i += (size_t)l;
  }
  return NULL;
}

char *sl_text_shortened(char *out, size_t cap, const char *s, size_t max)
{
  size_t n = strlen(s);
  if (n <= max && n < cap) {
    memcpy(out, s, n + 1);
    return out;
  }
  char tail[48];
  snprintf(tail, sizeof tail, "... (%zu bytes)", n);
  size_t room = cap > strlen(tail) ? cap - strlen(tail) - 1 : 0;
  size_t k = max < room ? max : room;
  if (k > n) k = n;
  /* back to the start of a UTF-8 sequence: never cut one */
  while (k > 0 && k < n && ((unsigned char)s[k] & 0xC0) == 0x80) k--;
  memcpy(out, s, k);
  snprintf(out + k, cap - k, "%s", tail);
  return out;
}

int sl_text_utf8(char *out, size_t cap, const char *s)
{
  static const char replacement[] = "\xEF\xBF\xBD"; /* U+FFFD */
  const unsigned char *u = (const unsigned char *)s;
  size_t n = strlen(s), at = 0;
  int valid = 1;
  for (size_t i = 0; i < n;) {
    int l = sl_text_utf8_len(u + i, n - i);
    int ok;
    if (l == 0) {
      valid = 0;
      ok = put(out, cap, &at, replacement, 3);
      l = 1;
    } else {
      ok = put(out, cap, &at, s + i, (size_t)l);
    }
    if (!ok) break;
    i += (size_t)l;
  }
  out[at] = '\0';
  return valid;
}

char *sl_text_read_file(const char *path, size_t max, size_t *len)
{
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap + 1);
  int err = buf ? 0 : ENOMEM;
  while (!err) {
    if (n == cap) {
      if (cap > max) break; /* more than max bytes read: too large */
      char *b2 = realloc(buf, 2 * cap + 1);
      if (!b2) {
        err = ENOMEM;
        break;
      }
      buf = b2;
      cap *= 2;
    }
    size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (got == 0) break;
  }
  if (!err && ferror(f)) err = EIO;
  fclose(f);
  if (!err && n > max) err = EFBIG;
  if (err) {
    free(buf);
    errno = err;
    return NULL;
  }
  buf[n] = '\0';
  if (len) *len = n;
  return buf;
}

void sl_text_gnuplot_quoted(FILE *f, const char *s)
{
  fputc('\'', f);
  for (; *s; s++) {
    if (*s == '\'') fputc('\'', f);
    fputc(*s, f);
  }
  fputc('\'', f);
}

int sl_text_trim_into(const char *s, size_t n, char *buf, size_t len)
{
  while (n && isspace((unsigned char)*s)) s++, n--;
  while (n && isspace((unsigned char)s[n - 1])) n--;
  if (n >= len) return -1;
  memcpy(buf, s, n);
  buf[n] = '\0';
  return 0;
}

char *sl_text_ini_line(char *str, int num, FILE *f, int *cut)
{
  *cut = 0;
  if (!fgets(str, num, f)) return NULL;
  size_t n = strlen(str);
  if (n + 1 == (size_t)num && str[n - 1] != '\n') {
    *cut = 1;
    int c;
    while ((c = fgetc(f)) != EOF && c != '\n') {
    }
  }
  char *hash = strchr(str, '#');
  if (hash) {
    hash[0] = '\n';
    hash[1] = '\0';
  }
  return str;
}
