/*
 * fuzz_deck.c - libFuzzer harness for the deck parser (sl_deck_load).
 *
 * Each input is written to an anonymous memory file (memfd_create) and loaded
 * through its /proc/self/fd path, exactly as the command line loads a deck
 * from disk.  The only oracle is the sanitizers (ASan, UBSan) plus a few
 * contract checks: the status is one of the documented ones, a rejected deck
 * leaves a non-empty message, an accepted deck has finite, ordered
 * parameters, and its effective deck (sl_deck_write) loads again with the
 * same paths, cells and outputs.  Build and run with `make fuzz` (clang, -fsanitize=fuzzer).
 */
#define _GNU_SOURCE
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  sl_params P, Q;
  int fd = memfd_create("deck", 0);
  if (fd < 0) abort();
  size_t off = 0;
  while (off < size) {
    ssize_t k = write(fd, data + off, size - off);
    if (k <= 0) abort();
    off += (size_t)k;
  }
  char path[64];
  snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
  memset(&P, 0xA5, sizeof P); /* poison: a success must overwrite everything used */
  int rc = sl_deck_load(path, &P);
  close(fd);
  if (rc == SL_OK) {
    if (!(P.h1 > 0 && P.h2 > 0 && P.gamma > 0 && P.eta > 0)) abort();
    if (!(P.xmin < P.xmax) || P.cells < 16) abort();
    if ((P.initial == SL_INITIAL_STEP || P.initial == SL_INITIAL_SMOOTH_STEP) &&
        !(P.xmin < P.x_step && P.x_step < P.xmax))
      abort();
    if (P.initial == SL_INITIAL_SMOOTH_STEP && !(P.width > 0)) abort();
    if (P.n_outputs < 1 || P.n_outputs > SL_MAX_OUTPUTS) abort();
    for (size_t k = 0; k < P.n_outputs; k++)
      if (!isfinite(P.t_out[k]) || !(P.t_out[k] > 0) || (k && !(P.t_out[k] > P.t_out[k - 1])))
        abort();
    if (P.substrate == SL_SUBSTRATE_ELASTIC && !(P.mu > 0 && P.s0 > 0 && isfinite(P.mu))) abort();
    /* the echo must be writable too (sl_deck_write is run on every output dir),
     * and load again to the same paths (deck.ini of a result is a deck) */
    int fd2 = memfd_create("deck.ini", 0);
    FILE *f = fd2 >= 0 ? fdopen(fd2, "w") : NULL;
    if (f) {
      if (sl_deck_write(f, &P) != SL_OK) abort();
      fflush(f);
      snprintf(path, sizeof path, "/proc/self/fd/%d", fd2);
      int rc2 = sl_deck_load(path, &Q);
      if (rc2 != SL_OK && rc2 != SL_ERR_NOMEM) abort();
      if (rc2 == SL_OK &&
          (strcmp(P.initial_file, Q.initial_file) || strcmp(P.from_dir, Q.from_dir) ||
           P.cells != Q.cells || P.n_outputs != Q.n_outputs))
        abort();
      if (rc2 == SL_OK) sl_deck_release(&Q);
      fclose(f);
    }
    sl_deck_release(&P); /* millions of loads: the storage must not grow */
  } else if (rc == SL_ERR_DECK) {
    if (!sl_error_message()[0]) abort();
  } else if (rc != SL_ERR_NOMEM) {
    abort(); /* SL_ERR_LIB would mean the unit database went missing */
  }
  return 0;
}
