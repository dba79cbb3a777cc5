/*
 * sl_deck.h - the input deck: parsing (inih), units (UDUNITS-2), validation.
 *
 * One table of keys (section, key, kind, unit dimension, default, range, help)
 * drives parsing, validation, --help and the echo of the effective deck.
 * Defaults are set first; unknown sections or keys are errors; every number is
 * read with strtod and an end-pointer check; dimensional values must carry a
 * unit of the right dimension that is a pure multiple of the SI unit (no
 * offset, timestamp or logarithmic unit) and are converted to SI.
 *
 * Syntax: INI as read by inih.  '#' starts a comment anywhere on a line (no
 * value contains '#'), and so does ';' at the start of a line or after a
 * blank.  Lines are at most INI_MAX_LINE - 3 = 197 characters (inih would
 * split longer ones silently, so they are an error); an indented line without
 * '=' continues the value of the key above it (long output lists).  A value
 * is a number (strtod) followed by a UDUNITS-2 unit: '120 nm', '2.5e6 Pa.s',
 * '10 min'; output lists repeat the unit: 'outputs = 1 s, 10 s, 1 h'.
 * A path value ([initial] file, from) is the text as it is, or, when it
 * starts with '"', one or more double-quoted pieces separated by blanks
 * (continuation lines too) and joined, in which \xHH is the byte HH, \\ a
 * backslash and \" a quote: 'file = "proj\x231/scan.csv"' is proj#1/scan.csv.
 * No value may hold a control character (sl_text_find_control: a C0 control
 * but the tab, DEL, C1, separators, bidirectional controls), from the file
 * or from a --set.  Echoed values are shortened in messages (at most 80
 * bytes of them, then "... (N bytes)").
 */
#ifndef SL_DECK_H
#define SL_DECK_H

#include <stdio.h>

#include "sl_params.h"

/* Fill *p with the defaults of every optional key (required ones set to NaN/0). */
void sl_deck_defaults(sl_params *p);

/* Load and validate the deck at path into *p (p->deck_path is set too).
 * Besides each key's range, values whose combination the solvers cannot
 * represent or the model does not cover are refused: h0^3, gamma h0^3/eta,
 * l_e and gamma/(2 mu) must be finite normal doubles; with the lubrication
 * liquid the thick side h1 + h2 must be shorter than xmax - xmin; the last
 * output at most 1e6 relaxation times of the domain's longest mode.
 * Returns SL_OK, or SL_ERR_DECK with sl_error_message() of the form
 *   "FILE:LINE: [section] key: expected ..., got '...'"
 * (LINE omitted for whole-deck problems such as a missing section); the first
 * problem in file order is reported, and a file that cannot be opened is
 * SL_ERR_DECK too.  SL_ERR_NOMEM or SL_ERR_LIB (UDUNITS-2 database not found)
 * otherwise.  *p is written only on success.  Loads the UDUNITS-2 unit system
 * for the call and frees it; reads the file only; writes nothing, not even to
 * stderr.  p's output times and paths (deck_path a copy of path) point into
 * storage the deck module keeps until the process ends, shared read-only by
 * every copy of *p: nothing to free, and any number of loads may be alive at
 * once (sl_deck_release frees one early). */
int sl_deck_load(const char *path, sl_params *p);

/* Free the storage of the output times and paths that sl_deck_load gave p
 * (for a process that loads many decks, e.g. the fuzzer), and set p's
 * pointers to none (t_out NULL, n_outputs 0, paths "").  Every copy of *p
 * made before then points into freed memory: only the one who loaded,
 * when no copy is left, calls it.  A p whose times were not loaded by
 * sl_deck_load (sl_deck_defaults, set by hand) only gets its pointers reset.
 * Thread-safe. */
void sl_deck_release(sl_params *p);

/* The factor of a UDUNITS-2 unit (text, e.g. "um") to the SI unit si (e.g.
 * "m"), by the deck's own rules (a pure multiple: no offset, timestamp or
 * logarithmic unit), for a unit that stands alone (a CSV column's): it must
 * be one plain unit name, ASCII letters with an optional micro or angstrom
 * sign ("nm", "µm", "angstrom"), so "10 nm", "nm/rad" and "nm sr" are
 * refused although UDUNITS-2 converts them.  A value x in unit is
 * x * (*mul) / (*div) in si, the
 * division by an integer where that rounds once (120 nm -> 1.2e-7 m exactly
 * as a deck value).  Returns SL_OK; SL_ERR_INVALID with why (a phrase such as
 * "unknown unit 'furlongz'" or "'s' is not convertible to m") filled;
 * SL_ERR_LIB (no unit database) or SL_ERR_NOMEM.  Uses the unit system that
 * sl_deck_load keeps (sl_deck_finalize frees it). */
int sl_deck_unit_factor(const char *unit, const char *si, double *mul, double *div, char *why,
                        size_t nwhy);

/* One quantity "<number> <unit>" (text, e.g. "0.12 micrometer", "1200
 * angstrom") in SI by the rules of a deck value: a decimal number, then a
 * UDUNITS-2 unit convertible to si_unit whose conversion is a pure multiple
 * (no offset, timestamp or logarithmic unit: "120 nm @ 5" is refused), and a
 * result that is finite and zero or of normal size; no range (the caller
 * checks its own, e.g. > 0).  si_unit is the SI unit of a deck quantity:
 * "m", "N/m", "Pa s", "Pa", "s", or "" for a dimensionless number.  On
 * success *si is the value in si_unit; SL_ERR_DECK with the message
 * "WHERE: expected a length ..., got 'TEXT' (...)" for a bad text (*si
 * untouched); SL_ERR_INVALID (NULL argument, si_unit of no deck quantity),
 * SL_ERR_LIB (no unit database) or SL_ERR_NOMEM.  Uses the unit system that
 * sl_deck_load keeps (sl_deck_finalize frees it). */
int sl_deck_parse_quantity(const char *where, const char *text, const char *si_unit, double *si);

/* One number by the grammar of deck values: what strtod reads after blanks,
 * but decimal only (no C99 hexadecimal "0x1p-3"), finite (no "inf", "nan",
 * no overflow) and not an underflow ("1e-400").  On success returns 0 with
 * *x set; -1 with *why a phrase ("not a number", "hexadecimal", "it
 * underflows double precision", "not finite").  *end (may be NULL) points
 * past the number either way (at text when there is none); why may be NULL.
 * For the files the deck names (profile CSVs): one grammar for both. */
int sl_deck_number(const char *text, double *x, const char **end, const char **why);

/* sl_deck_load with overrides: sets[0..nsets) are "section.key=value"
 * strings (the command line's --set), each entered as the line "key = value"
 * of [section] would be, after the file's lines, and converted and checked
 * exactly like it; an error in one is reported as
 *   "--set section.key=value: [section] key: expected ..., got '...'"
 * (after any error of the file itself).  A set replaces the deck's line of
 * the same key, and of the key stating the same fact (mu for E and E for mu;
 * outputs for first/last/count and the reverse); substrate.type=rigid also
 * drops the deck's other [substrate] keys.  For every set that dropped keys
 * other than its own, one line "note: --set ...: dropped the deck's [section]
 * key (line N), ..." is appended to note (note_len bytes, NUL-terminated;
 * note may be NULL); nothing is printed.  Otherwise as sl_deck_load. */
int sl_deck_load_set(const char *path, const char *const *sets, int nsets, sl_params *p, char *note,
                     size_t note_len);

/* The word of choice index of the choice key [section] key, from the key
 * table (e.g. ("model", "drag", SL_DRAG_OFF) is "off"): the one owner of the
 * names that deck.ini, summary.json and the restart check use.  "?" for an
 * unknown key or index.  The string is constant for the process. */
const char *sl_deck_choice_name(const char *section, const char *key, int index);

/* One value text of the deck key [section] key, read as a deck line would be
 * (number, unit of the key's dimension, range; a word of a choice key), for
 * tools that make decks (the sweep).  On success *si is the value in SI (NAN
 * for a choice key), *unit the SI unit ("" when dimensionless; NULL for a
 * choice key) and *integer 1 for an integer key.  SL_ERR_DECK, with the
 * message "WHERE: [section] key: expected ..., got '...'", for a bad value,
 * an unknown key, or the list [time] outputs. */
int sl_deck_value(const char *where, const char *section, const char *key, const char *text,
                  double *si, const char **unit, int *integer);

/* Free the UDUNITS-2 unit system that sl_deck_load reads once per process
 * and keeps; sl_deck_load reads it again if called afterwards. */
void sl_deck_finalize(void);

/* Write the effective deck, every value in SI with its unit, as INI text that
 * sl_deck_load accepts again and that reproduces *p exactly (each number is
 * the shortest of %.1g..%.17g that reads back to the same double; E is
 * written as mu, first/last/count as the explicit list; a path as it is when
 * it reads back so and fits on the line, else quoted with every byte that is
 * not a plain character and each of # ; " \ = : [ ] as \xHH, in pieces of at
 * most 120 bytes on continuation lines).  Returns SL_OK or
 * SL_ERR_IO (checked with ferror/fflush). */
int sl_deck_write(FILE *f, const sl_params *p);

/* Print the key table (section, key, unit, default, range, help) for --help. */
void sl_deck_print_help(FILE *f);

/* Print the effective parameters in SI with derived quantities (h0, elastic
 * range l_e = (gamma s0^3/(3 mu))^(1/4), gamma h0^3/eta, ...), for `check`. */
void sl_deck_print_check(FILE *f, const sl_params *p);

/* Warnings about a valid but questionable deck, one line each to f starting
 * "warning:" (never containing "error"): elastic and the half-length
 * min(x_step - xmin, xmax - x_step) ((xmax - xmin)/2 for a profile) < 10 l_e
 * (end effects); that half-length < 5 w(t_last), with w(t) = 0.53 (gamma
 * h0^3 t/eta)^(1/4) the levelling width; under-resolution: dx > l_e/2
 * (elastic) or dx > w(t_first)/2; atol > 1e-3 h2.  Returns how many were
 * printed. */
int sl_deck_warn(FILE *f, const sl_params *p);

#endif
