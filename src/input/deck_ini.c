/*
 * deck_ini.c - step 2 of loading a deck: the inih glue.  inih reads the
 * cleaned lines of deck_text.c through our reader (which also counts lines,
 * since Debian's inih is built without INI_HANDLER_LINENO) and hands each
 * "key = value" to the handler, which appends (section, key, value, line) to
 * the entries, joining continuation lines to the value above.  The command
 * line's --set overrides become entries too (deck_add_sets).
 */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "deck_internal.h"
#include "sl_text.h"

/* --------------------------------------------------- step 2: inih pass */

static char *reader(char *str, int num, void *stream)
{
  ctx *c = stream;
  if (c->next >= c->nlines) return NULL;
  const char *l = c->lines[c->next++];
  /* lines are at most DECK_MAX_LINE characters, which inih's buffer holds */
  snprintf(str, (size_t)num, "%s\n", l);
  return str;
}

/* Append (section, key, value, line) to the entries; 1, or 0 out of memory. */
static int add_entry(ctx *c, const char *section, const char *name, const char *value, int line)
{
  if (c->nent == c->cap) {
    int cap = c->cap ? 2 * c->cap : 32;
    entry *e2 = realloc(c->ent, (size_t)cap * sizeof *e2);
    if (!e2) return c->nomem = 1, 0;
    c->ent = e2;
    c->cap = cap;
  }
  entry *e = &c->ent[c->nent];
  e->section = deck_dup_str(c, section);
  e->key = deck_dup_str(c, name);
  e->value = deck_dup_str(c, value);
  e->line = line;
  c->nent++;
  return c->nomem ? 0 : 1;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
  ctx *c = user;
  int line = c->next; /* the line inih is working on */
  if (c->cont[line - 1] && c->nent > 0) {
    entry *e = &c->ent[c->nent - 1];
    size_t a = strlen(e->value), b = strlen(value);
    char *v = realloc(e->value, a + b + 2);
    if (!v) return c->nomem = 1, 0;
    v[a] = ' ';
    memcpy(v + a + 1, value, b + 1);
    e->value = v;
    return 1;
  }
  return add_entry(c, section, name, value, line);
}

/* ------------------------------------- step 2b: command-line overrides */

/* Do keys a and b of one section state the same fact?  mu and E are one
 * modulus; outputs and first/last/count are one list of times. */
static int same_fact(const char *a, const char *b)
{
  if (!strcmp(a, b)) return 1;
  int am = !strcmp(a, "mu") || !strcmp(a, "E"), bm = !strcmp(b, "mu") || !strcmp(b, "E");
  if (am && bm) return 1;
  int at = !strcmp(a, "outputs"), bt = !strcmp(b, "outputs");
  int al = !strcmp(a, "first") || !strcmp(a, "last") || !strcmp(a, "count");
  int bl = !strcmp(b, "first") || !strcmp(b, "last") || !strcmp(b, "count");
  return (at && bl) || (al && bt);
}

/* Does the set [sec] key = val drop the deck's [esec] ekey?  Within a
 * section: the same fact (same_fact); across sections: [solver] accuracy
 * chooses [grid] cells and [solver] rtol, so each of them drops the others'
 * lines, except that rtol = auto, which accuracy allows, keeps accuracy. */
static int set_drops(const char *sec, const char *key, const char *val, const char *esec,
                     const char *ekey)
{
  if (!strcmp(sec, esec) && same_fact(key, ekey)) return 1;
  /* rtol = auto is what accuracy asks for (deck_cross_checks): both stay */
  if (!strcmp(sec, "solver") && !strcmp(key, "rtol") && !strcmp(val, "auto")) return 0;
  int a = !strcmp(sec, "solver") && !strcmp(key, "accuracy");
  int ea = !strcmp(esec, "solver") && !strcmp(ekey, "accuracy");
  int r = (!strcmp(sec, "grid") && !strcmp(key, "cells")) ||
          (!strcmp(sec, "solver") && !strcmp(key, "rtol"));
  int er = (!strcmp(esec, "grid") && !strcmp(ekey, "cells")) ||
           (!strcmp(esec, "solver") && !strcmp(ekey, "rtol"));
  return (a && er) || (r && ea);
}

/* The dropped items "[s] a (line 9), [s] b (line 10)" written as
 * "[s] a (line 9), b (line 10)" when all are of the set's section sec
 * (in place; returns d). */
static char *shorter(char *d, const char *sec)
{
  char tag[80];
  snprintf(tag, sizeof tag, "[%s] ", sec);
  size_t lt = strlen(tag);
  for (const char *q = d; (q = strchr(q, '[')); q++)
    if (strncmp(q, tag, lt)) return d; /* another section: keep every tag */
  char *w = d + lt;                    /* keep the first tag */
  for (const char *r = d + lt; *r;) {
    if (!strncmp(r, tag, lt))
      r += lt;
    else
      *w++ = *r++;
  }
  *w = '\0';
  return d;
}

/* Enter each "section.key=value" of c->sets as the deck line "key = value" of
 * [section] would be entered (then converted and checked like it), at the
 * pseudo line nlines + 1 + i.  A set replaces the deck's line of its key and
 * of keys stating the same fact (same_fact); substrate.type=rigid also drops
 * the deck's other [substrate] keys, which a rigid substrate does not allow.
 * A set that drops keys other than its own appends one "note: ..." line to
 * note (if not NULL). */
void deck_add_sets(ctx *c, char *note, size_t note_len)
{
  for (int i = 0; i < c->nsets; i++) {
    int line = c->nlines + 1 + i;
    const char *s = c->sets[i];
    const char *eq = strchr(s, '=');
    const char *dot = eq ? memchr(s, '.', (size_t)(eq - s)) : NULL;
    char sec[64], key[64], val[DECK_MAX_LINE + 1], shown[DECK_SHOWN + 48];
    if (dot && (sl_text_trim_into(s, (size_t)(dot - s), sec, sizeof sec) ||
                sl_text_trim_into(dot + 1, (size_t)(eq - dot - 1), key, sizeof key))) {
      deck_fail(c, line,
                "expected section.key=value with a section and a key of at most %zu "
                "bytes each, got '%s'",
                sizeof sec - 1, deck_shown(s, shown, sizeof shown));
      return;
    }
    if (!dot || !sec[0] || !key[0]) {
      deck_fail(c, line, "expected section.key=value (e.g. substrate.mu=10 kPa), got '%s'",
                deck_shown(s, shown, sizeof shown));
      return;
    }
    if (sl_text_trim_into(eq + 1, strlen(eq + 1), val, sizeof val)) {
      deck_fail(c, line, "[%s] %s: expected a value of at most %d bytes, got %zu", sec, key,
                DECK_MAX_LINE, strlen(eq + 1));
      return;
    }
    if (deck_section_index(sec) < 0) {
      char known[128];
      deck_sections_text(known, sizeof known);
      deck_fail(c, line, "[%s]: expected one of the sections %s, got unknown section '[%s]'", sec,
                known, sec);
      return;
    }
    for (int j = 0; j < c->nent; j++)
      if (c->ent[j].line > c->nlines && !strcmp(c->ent[j].section, sec) &&
          !strcmp(c->ent[j].key, key)) {
        deck_fail(c, line, "[%s] %s: expected each key once, got it again (--set %s)", sec, key,
                  deck_shown(c->sets[c->ent[j].line - c->nlines - 1], shown, sizeof shown));
        return;
      }
    int rigid = !strcmp(sec, "substrate") && !strcmp(key, "type") && !strcmp(val, "rigid");
    char dropped[256] = "";
    for (int j = 0; j < c->nent;) {
      entry *e = &c->ent[j];
      int same_sec = !strcmp(e->section, sec);
      if (e->line > c->nlines || !(set_drops(sec, key, val, e->section, e->key) ||
                                   (same_sec && rigid && strcmp(e->key, "type")))) {
        j++;
        continue;
      }
      /* every item names its section: "[grid] cells (line 17)" */
      if (!same_sec || strcmp(e->key, key))
        snprintf(dropped + strlen(dropped), sizeof dropped - strlen(dropped), "%s[%s] %s (line %d)",
                 dropped[0] ? ", " : "", e->section, e->key, e->line);
      free(e->section);
      free(e->key);
      free(e->value);
      memmove(e, e + 1, (size_t)(c->nent - j - 1) * sizeof *e);
      c->nent--;
    }
    if (dropped[0] && note)
      snprintf(note + strlen(note), note_len - strlen(note),
               "note: --set %s: dropped the deck's %s\n", deck_shown(s, shown, sizeof shown),
               shorter(dropped, sec));
    if (!add_entry(c, sec, key, val, line)) return;
  }
}

void deck_ini_parse(ctx *c)
{
  int syntax = ini_parse_stream(reader, c, handler, c);
  if (c->nomem) return;
  if (syntax > 0)
    deck_fail(c, syntax, "expected 'key = value', '[section]' or a comment, got '%s'",
              c->lines[syntax - 1]);
}
