/*
 * sl_text.h - bytes from outside (paths, deck text) shown to a person or put
 * into a UTF-8 file.  One owner for "is this UTF-8" and "how is a path
 * printed", used by every message, table and file that names a path.
 *
 * A path is any byte string but NUL.  Printed raw, a control character in it
 * would move the cursor, recolour the terminal or forge a line of output;
 * bytes that are not UTF-8 would make a JSON or deck file invalid.
 */
#ifndef SL_TEXT_H
#define SL_TEXT_H

#include <stddef.h>
#include <stdio.h>

/* Length (1..4) of the valid UTF-8 sequence at s (n bytes available, n >= 1),
 * or 0 when s[0] does not start one: overlong forms, surrogates and code
 * points above U+10FFFF are invalid. */
int sl_text_utf8_len(const unsigned char *s, size_t n);

/* Length (1..4) of the character at s (n >= 1 bytes) when sl_text_printable
 * copies it as it is, 0 when it would be escaped (see below). */
int sl_text_plain_len(const char *s, size_t n);

/* s for a terminal or a text file: valid UTF-8 is copied, except that
 *   - C0 controls (U+0000..U+001F) and DEL are written \xNN (newline \x0A),
 *   - C1 controls (U+0080..U+009F) and the bidirectional and line/paragraph
 *     separator controls (U+2028..U+202E, U+2066..U+2069) are written \uNNNN,
 *   - every byte that is not part of valid UTF-8 is written \xNN,
 * so the result is printable UTF-8 on one line.  A backslash is copied as it
 * is (the text is for reading, not for parsing back).  Writes at most cap - 1
 * bytes and a NUL (cap >= 1), never cutting an escape or a UTF-8 sequence,
 * and returns out.  SL_TEXT_CAP(n) bytes always suffice for n input bytes. */
char *sl_text_printable(char *out, size_t cap, const char *s);
#define SL_TEXT_CAP(n) (6 * (n) + 1)

/* The first character of s that sl_text_printable would escape although it
 * is valid UTF-8 (a C0 control other than the tab, DEL, a C1 control, a line
 * or paragraph separator or a bidirectional control), or NULL when there is
 * none: what a value that goes into a line-based file (deck.ini) must not
 * hold.  Bytes that are not UTF-8 are not controls and are skipped. */
const char *sl_text_find_control(const char *s);

/* s for an echo in a message: s itself when it has at most max bytes, else
 * its first max bytes (cut between UTF-8 sequences) and "... (N bytes)",
 * so that a long value does not push the reason out of a message buffer.
 * Writes at most cap - 1 bytes and a NUL (cap >= 32: the tail always fits)
 * and returns out. */
char *sl_text_shortened(char *out, size_t cap, const char *s, size_t max);

/* s as valid UTF-8 for a JSON string: valid UTF-8 is copied unchanged (the
 * JSON printer escapes the controls), every byte that is not part of valid
 * UTF-8 becomes U+FFFD.  Returns 1 when s was valid UTF-8 (out == s), 0 when
 * something was replaced.  Same cap rules as sl_text_printable;
 * SL_TEXT_CAP(n) bytes suffice. */
int sl_text_utf8(char *out, size_t cap, const char *s);

/* The whole file at path, malloc'ed and NUL-terminated (*len bytes before
 * the NUL; len may be NULL), or NULL with errno set: fopen's errno, EFBIG
 * when the file holds more than max bytes, ENOMEM, or EIO for a read error.
 * The one reader of whole files (decks, profiles, summaries, manifests). */
char *sl_text_read_file(const char *path, size_t max, size_t *len);

/* s as a gnuplot single-quoted string ('' stands for '), written to f. */
void sl_text_gnuplot_quoted(FILE *f, const char *s);

/* s[0..n) without its surrounding blanks (isspace) into buf (len bytes,
 * NUL-terminated): 0, or -1 when it does not fit. */
int sl_text_trim_into(const char *s, size_t n, char *buf, size_t len);

/* A line reader for inih's ini_parse_stream (its fgets): the next line of f
 * into str (num bytes), *cut = 1 when it was longer than num - 2 characters
 * (its rest is skipped), and everything from a '#' on dropped (a comment).
 * NULL at the end of f. */
char *sl_text_ini_line(char *str, int num, FILE *f, int *cut);

#endif
