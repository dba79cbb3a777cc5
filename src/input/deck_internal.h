/*
 * deck_internal.h - what the files of the deck module share.  Private: only
 * src/input/deck*.c include it; the module's API is include/input/sl_deck.h.  deck.c says
 * which file does which job.
 */
#ifndef SL_DECK_INTERNAL_H
#define SL_DECK_INTERNAL_H

#include <ctype.h>
#include <limits.h>
#include <stddef.h>

#include <ini.h>
#include <udunits2.h>

#include "sl_params.h"

/* inih needs room for '\r', '\n' and '\0' in its INI_MAX_LINE buffer. */
#define DECK_MAX_LINE (INI_MAX_LINE - 3)
#define DECK_NO_LINE INT_MAX /* a whole-file problem */
/* At least the number of keys in the table (checked there): the load
 * context keeps one slot per key. */
#define DECK_MAX_KEYS 64
#define DECK_MAX_SECTIONS 16 /* the same for the sections */

/* ---------------------------------------------------------------- the table */

typedef enum {
  K_LENGTH,    /* m */
  K_TENSION,   /* N/m */
  K_VISCOSITY, /* Pa s */
  K_PRESSURE,  /* Pa */
  K_TIME,      /* s */
  K_TIMES,     /* comma-separated list of times */
  K_REAL,      /* dimensionless real */
  K_REAL_AUTO, /* dimensionless real, or the word "auto" (stored as NaN) */
  K_INT,       /* integer, no unit */
  K_INT_AUTO,  /* integer, or the word "auto" (stored as SL_INT_AUTO) */
  K_CHOICE,    /* one word of a list */
  K_PATH       /* a file or directory, relative to the deck's directory or absolute */
} kind;

typedef enum {
  REQ_NO,      /* has a default */
  REQ_YES,     /* must be given */
  REQ_ELASTIC, /* must be given when type = elastic (mu/E: one of the two) */
  REQ_TIME,    /* outputs, or first + last + count */
  REQ_SHAPE    /* [initial]: required by one shape, not allowed with the others */
} req;

typedef enum { ST_NONE, ST_DOUBLE, ST_INT, ST_LONG, ST_PATH } store;

typedef struct {
  const char *section, *key;
  kind kind;
  const char *unit; /* SI unit written by sl_deck_write, "" if none */
  req req;
  double def;           /* SI default (or choice index) when req == REQ_NO */
  const char *def_text; /* default as a person writes it */
  double lo, hi;        /* allowed range (NAN lo: none) */
  int lo_open, hi_open; /* 1: bound excluded */
  const char *choices;  /* K_CHOICE: "a|b|c", first is index 0 */
  store store;
  size_t off; /* offsetof(sl_params, field) when store != ST_NONE */
  const char *help;
} key_def;

/* ------------------------------------------------------------ load context */

typedef struct {
  char *section, *key, *value;
  int line;
} entry;

typedef struct {
  char *name;
  int line;
} header;

typedef struct {
  const char *path;
  /* the cleaned text, one line after another, and the reader's position */
  char **lines;
  int nlines, next;
  char *cont; /* cont[i]: line i+1 continues the value above */
  entry *ent;
  int nent, cap;
  header *hdr;
  int nhdr;
  int nomem;
  /* the first error in file order */
  int err_line;
  char msg[2048];
  /* per key: where it was seen (0: not given) and its converted value */
  int seen[DECK_MAX_KEYS];
  const char *given[DECK_MAX_KEYS]; /* the value text, for messages */
  char *pathv[DECK_MAX_KEYS];       /* K_PATH: the path resolved against the deck's directory */
  double val[DECK_MAX_KEYS];
  long ival[DECK_MAX_KEYS];
  int choice[DECK_MAX_KEYS];
  double times[SL_MAX_OUTPUTS];
  size_t ntimes;
  ut_system *units;
  /* --set overrides (deck_add_sets): sets[i] is entered at the pseudo line
   * nlines + 1 + i, past the file's last line, so it is checked after the
   * file's entries and deck_fail() names it instead of a file line */
  const char *const *sets;
  int nsets;
} ctx;

/* the bytes of a K_PATH value, its NUL included */
#define DECK_PATH_CAP ((size_t)SL_PATH_CAP)

/* The table index of [section] key: the section is part of the name, so a key
 * of one section never stands for a same-named key of another ([initial] shape,
 * [substrate] type).  Every name used is in the table; a misspelt one is a
 * programming error caught by the tests (index -1 would be out of bounds). */
#define K(section, name) deck_key_index(section, name)

static inline const char *deck_skip_blank(const char *s)
{
  while (isspace((unsigned char)*s)) s++;
  return s;
}

/* ------------------------------------------- deck_keys.c: the table itself */

typedef struct {
  const char *name;
  int required;
} deck_section;

/* Which [initial] keys go with which shape: each key of a shape-bound key is
 * refused with the other shapes; required ones are an error when missing. */
typedef struct {
  const char *key;
  unsigned shapes; /* bit s: allowed with shape s (sl_initial_shape) */
  int required;    /* 1: required with those shapes */
} deck_shape_key;

extern const key_def deck_keys[];
extern const size_t deck_nkeys;
extern const deck_section deck_sections[]; /* in the order deck.ini and --help list them */
extern const size_t deck_nsections;
extern const deck_shape_key deck_shape_keys[];
extern const size_t deck_nshape_keys;

/* The table index of [section] key, or -1. */
int deck_key_index(const char *section, const char *key);
/* The index of section in deck_sections, or -1. */
int deck_section_index(const char *section);

/* "[film], [substrate], ..." from the section table, for messages (buf of n
 * bytes, NUL-terminated; 128 bytes suffice). */
void deck_sections_text(char *buf, size_t n);
/* For messages: "a length"; an example value "120 nm" ("" for no unit). */
const char *deck_kind_noun(kind k);
const char *deck_kind_example(kind k);
/* For --help: "length". */
const char *deck_kind_word(kind k);
/* "> 0", "in [1e-12, 0.1]", ">= 1", "" (no range). */
void deck_range_text(const key_def *d, char *buf, size_t n);
/* 1 if v is in d's range. */
int deck_in_range(const key_def *d, double v);
/* The first key whose value is one quantity (not a list, word, integer or
 * path) in the SI unit si ("m", "" for dimensionless), or NULL: what a
 * quantity in si is called in messages. */
const key_def *deck_key_of_unit(const char *si);
/* The word number i of "a|b|c" into buf ("?" for none). */
void deck_choice_word(const char *choices, int i, char *buf, size_t n);

/* ------------------------------------------------ deck_ctx.c: the context */
/* Below every step: the step files and deck.c call these, and nothing here
 * calls a step or deck.c. */

/* Remember an error at line (DECK_NO_LINE for the whole file) unless one at an
 * earlier line is already known.  The message gets "FILE:LINE: " in front
 * ("--set S.K=V: " for an override's pseudo line). */
void deck_fail(ctx *c, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* s as echoed in a message: at most DECK_SHOWN bytes of it and "... (N
 * bytes)" (sl_text_shortened), into buf of n >= DECK_SHOWN + 48 bytes, so
 * that a long --set or value never pushes the reason out of c->msg. */
#define DECK_SHOWN 80
const char *deck_shown(const char *s, char *buf, size_t n);
/* A copy of s, or NULL with c->nomem set. */
char *deck_dup_str(ctx *c, const char *s);
/* Free what c holds (lines, entries, headers, resolved paths), not c itself
 * nor c->units (the process-wide unit system). */
void deck_ctx_free(ctx *c);

/* ---------------------------------------------------- deck_units.c: units */

/* The process-wide UDUNITS-2 unit system (read on first use, freed by
 * sl_deck_finalize), or NULL if the database cannot be read (ut_get_status).
 * The caller silences UDUNITS' messages (ut_set_error_message_handler). */
ut_system *deck_units_system(void);

/* Read "<number> <unit>" into SI by the deck's rules for one value: a decimal
 * number (strtod, not hexadecimal) that neither overflows nor underflows,
 * then, unless si is "" (dimensionless: no unit allowed), a UDUNITS-2 unit
 * convertible to si whose conversion is a pure scale, and a result that is
 * finite and zero or of normal size.  subject names the value in the message
 * ("[film] h1", "--scale"), noun and example say what is expected ("a
 * length", "120 nm").  Returns 0 with *out set; -1 with the message
 * "SUBJECT: expected ..., got 'ITEM'..." in msg (nmsg bytes); -2 out of memory
 * (or si does not parse). */
int deck_quantity(ut_system *sys, const char *subject, const char *noun, const char *example,
                  const char *si, const char *item, double *out, char *msg, size_t nmsg);

/* ----------------------------------------- deck_text.c: step 1, the text */

/* The whole file c->path into a new buffer *text (*len bytes); 0, or -1 with
 * the error recorded (or c->nomem). */
int deck_read_file(ctx *c, char **text, size_t *len);
/* No NUL byte and valid UTF-8; 0, or -1 with the error at its line. */
int deck_check_text(ctx *c, const char *text, size_t len);
/* The cleaned lines into c->lines, c->cont and the section headers into
 * c->hdr; 0, or -1 (empty deck, out of memory).  Over-long lines are errors
 * but do not stop the split. */
int deck_split_lines(ctx *c, const char *text, size_t len);

/* ------------------------------------------ deck_ini.c: step 2, the entries */

/* Run inih over c->lines, appending the entries to c->ent; a line inih cannot
 * read is an error at that line. */
void deck_ini_parse(ctx *c);
/* Enter c->sets as entries past the file's last line (sl_deck_load_set),
 * with notes of dropped deck keys appended to note (may be NULL). */
void deck_add_sets(ctx *c, char *note, size_t note_len);

/* ------------------------------- deck_check.c: steps 4 and 5, and applying */

/* The rules over several keys, on the converted values in c. */
void deck_cross_checks(ctx *c);
/* Copy every given value of c into p (which holds the defaults); p's output
 * times and paths then point into c (deck_store_params moves them out). */
void deck_apply(const ctx *c, sl_params *p);

/* Key k's field of p set from the value of its kind: d (ST_DOUBLE), i
 * (ST_INT, ST_LONG), path (ST_PATH); nothing for ST_NONE.  The one place a
 * key's value reaches sl_params (deck_keys.c), for the defaults and the deck. */
void deck_store(sl_params *p, size_t k, double d, long i, const char *path);
/* Combinations of valid values in p (applied from c) that leave the model or
 * double precision; errors at the lines of c. */
void deck_physical_checks(ctx *c, const sl_params *p);

/* ---------------------------------- deck_store.c: the storage of loaded decks */

/* Copy p's output times and paths into a new block of the process's deck
 * storage and point p at the copies (sl_deck_release frees a block).
 * Returns 0, or -1 out of memory (p unchanged). */
int deck_store_params(sl_params *p);

#endif
