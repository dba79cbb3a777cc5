/*
 * deck_store.c - the storage that a loaded sl_params points into: its output
 * times and its three paths (sl_params.h), one block per successful load.
 *
 * sl_params holds only read-only pointers to these, so that copies of it
 * (q = *p, made freely to change a field for one run) share them and no copy
 * needs freeing.  The blocks are kept in one list for the process, under a
 * mutex (loads may run in several threads), so they stay reachable until the
 * process ends; sl_deck_release frees one early.  The list is the only state
 * here; the deck's other files do not touch it.
 */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "deck_internal.h"
#include "sl_deck.h"

typedef struct block {
  struct block *prev, *next;
  double t_out[]; /* n_outputs times, then the three paths, NUL-terminated */
} block;

static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static block *blocks;

int deck_store_params(sl_params *p)
{
  const char *paths[3] = {p->deck_path, p->initial_file, p->from_dir};
  size_t len[3], total = p->n_outputs * sizeof p->t_out[0];
  for (int i = 0; i < 3; i++) total += (len[i] = strlen(paths[i]) + 1);
  block *b = malloc(sizeof *b + total);
  if (!b) return -1;
  if (p->n_outputs) memcpy(b->t_out, p->t_out, p->n_outputs * sizeof p->t_out[0]);
  char *s = (char *)(b->t_out + p->n_outputs);
  const char *copy[3];
  for (int i = 0; i < 3; i++) {
    memcpy(s, paths[i], len[i]);
    copy[i] = s;
    s += len[i];
  }
  pthread_mutex_lock(&lock);
  b->prev = NULL;
  b->next = blocks;
  if (blocks) blocks->prev = b;
  blocks = b;
  pthread_mutex_unlock(&lock);
  p->t_out = b->t_out; /* also when n_outputs is 0: it names the block */
  p->deck_path = copy[0];
  p->initial_file = copy[1];
  p->from_dir = copy[2];
  return 0;
}

void sl_deck_release(sl_params *p)
{
  if (!p) return;
  block *found = NULL;
  pthread_mutex_lock(&lock);
  for (block *b = blocks; b && p->t_out; b = b->next)
    if (b->t_out == p->t_out) {
      if (b->prev)
        b->prev->next = b->next;
      else
        blocks = b->next;
      if (b->next) b->next->prev = b->prev;
      found = b;
      break;
    }
  pthread_mutex_unlock(&lock);
  free(found);
  p->t_out = NULL;
  p->n_outputs = 0;
  p->deck_path = p->initial_file = p->from_dir = "";
}
