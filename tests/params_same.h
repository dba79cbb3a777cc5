/*
 * params_same.h - do two sl_params agree in every field?  The output times
 * and the paths are pointers (sl_params.h), so they are compared by what they
 * point to, every other byte as it is.  For the tests that load one deck two
 * ways (a --set against the deck line it replaces, deck.ini read back).
 */
#ifndef PARAMS_SAME_H
#define PARAMS_SAME_H

#include <string.h>

#include "sl_params.h"

/* 1 if a and b agree; deck_path is compared only with with_deck_path. */
static inline int params_same(const sl_params *a, const sl_params *b, int with_deck_path)
{
  if (a->n_outputs != b->n_outputs) return 0;
  if (a->n_outputs && memcmp(a->t_out, b->t_out, a->n_outputs * sizeof *a->t_out)) return 0;
  if (strcmp(a->initial_file, b->initial_file) || strcmp(a->from_dir, b->from_dir)) return 0;
  if (with_deck_path && strcmp(a->deck_path, b->deck_path)) return 0;
  sl_params x = *a, y = *b;
  x.t_out = y.t_out = NULL;
  x.deck_path = y.deck_path = x.initial_file = y.initial_file = x.from_dir = y.from_dir = NULL;
  return !memcmp(&x, &y, sizeof x);
}

#endif
