/*
 * sl_mem.h - freeing a struct's arrays in one statement.
 *
 *   SL_FREE_ALL(a, b, c);   is   free(a); free(b); free(c);
 *
 * (each may be NULL), for the destroy functions, which release a handful of
 * work arrays each (style.md: create/destroy pairs).
 */
#ifndef SL_MEM_H
#define SL_MEM_H

#include <stddef.h>
#include <stdlib.h>

static inline void sl_free_each(void *const *p, size_t n)
{
  for (size_t i = 0; i < n; i++) free(p[i]);
}

#define SL_FREE_ALL(...)                                                                           \
  sl_free_each((void *const[]){__VA_ARGS__}, sizeof((void *[]){__VA_ARGS__}) / sizeof(void *))

#endif
