/*
 * sl_deck.h - the input deck: parsing (inih), units (UDUNITS-2), validation.
 *
 * One table of keys (section, key, kind, unit dimension, default, range, help)
 * drives parsing, validation, --help and the echo of the effective deck.
 * Defaults are set first; unknown sections or keys are errors; every number is
 * read with strtod and an end-pointer check; dimensional values must carry a
 * unit of the right dimension and are converted to SI.
 */
#ifndef SL_DECK_H
#define SL_DECK_H

#include <stdio.h>

#include "sl_params.h"

/* Fill *p with the defaults of every optional key (required ones set to NaN/0). */
void sl_deck_defaults(sl_params *p);

/* Load and validate the deck at path into *p (p->deck_path is set too).
 * Returns SL_OK, or SL_ERR_DECK with sl_error_message() of the form
 *   "FILE:LINE: [section] key: expected ..., got '...'"
 * (LINE omitted for whole-deck problems such as a missing section).
 * Reads the file only; writes nothing. */
int sl_deck_load(const char *path, sl_params *p);

/* Write the effective deck, every value in SI with its unit, as INI text that
 * sl_deck_load accepts again.  Returns SL_OK or SL_ERR_IO. */
int sl_deck_write(FILE *f, const sl_params *p);

/* Print the key table (section, key, unit, default, range, help) for --help. */
void sl_deck_print_help(FILE *f);

/* Print the effective parameters in SI with derived quantities (h0, elastic
 * range l_e = (gamma s0^3/(3 mu))^(1/4), gamma h0^3/eta, ...), for `check`. */
void sl_deck_print_check(FILE *f, const sl_params *p);

/* Warnings about a valid but questionable deck (e.g. a domain shorter than
 * many elastic ranges), one line each to f; returns how many were printed. */
int sl_deck_warn(FILE *f, const sl_params *p);

#endif
