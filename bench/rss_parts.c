/*
 * bench/rss_parts.c - the peak memory by part (docs/performance.md, "Peak memory by part"): an
 * LD_PRELOAD wrapper of malloc, calloc, realloc, free, posix_memalign, memalign and
 * aligned_alloc that records every block of at least 256 KiB with its call chain and, when the
 * block is freed or reallocated, prints its size, its resident bytes (mincore: pages never
 * written are not resident) and the chain.  A measurement tool, not part of softlevel.
 *
 *   cc -O1 -g -shared -fPIC -o /tmp/rss_parts.so bench/rss_parts.c -ldl
 *   GLIBC_TUNABLES=glibc.malloc.mmap_threshold=131072 RSS_PARTS_OUT=/tmp/parts.txt \
 *     LD_PRELOAD=/tmp/rss_parts.so bin/softlevel run inputs/paper_fig5.deck \
 *     --set grid.cells=262144 --set "time.outputs=1 s, 1e5 s" --set solver.rtol=1e-6 -o /tmp/r
 *   python3 bench/rss_parts.py bin/softlevel 262144 < /tmp/parts.txt
 *
 * The tunable makes each large block its own mapping, so that its pages are its own.  A block
 * that realloc shrinks in place (KLU's first LU block) is printed at the realloc and again, as
 * the new block, at its free: count it once.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <execinfo.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>
#include <stdint.h>
#define BIG (256 * 1024)
#define MAXB 4096
typedef struct {
  void *p;
  size_t sz;
  void *bt[8];
  int nbt;
} blk;
static blk tab[MAXB];
static __thread int busy;
static void *(*rmalloc)(size_t), *(*rcalloc)(size_t, size_t), *(*rrealloc)(void *, size_t);
static void (*rfree)(void *);
static int (*rpm)(void **, size_t, size_t);
static FILE *out;
static char cbuf[1 << 16];
static size_t cused;
static int initing;
static void init(void)
{
  if (rmalloc || initing) return;
  initing = 1;
  rcalloc = dlsym(RTLD_NEXT, "calloc");
  rmalloc = dlsym(RTLD_NEXT, "malloc");
  rfree = dlsym(RTLD_NEXT, "free");
  rrealloc = dlsym(RTLD_NEXT, "realloc");
  rpm = dlsym(RTLD_NEXT, "posix_memalign");
}
static size_t resident(void *p, size_t sz)
{
  long pg = sysconf(_SC_PAGESIZE);
  uintptr_t a = (uintptr_t)p & ~(uintptr_t)(pg - 1), e = (uintptr_t)p + sz;
  size_t np = (e - a + pg - 1) / pg;
  unsigned char v[np > 0 ? np : 1];
  if (mincore((void *)a, np * pg, v)) return (size_t)-1;
  size_t r = 0;
  for (size_t i = 0; i < np; i++) r += v[i] & 1;
  return r * pg;
}
static void record(void *p, size_t sz)
{
  if (!p || sz < BIG || busy) return;
  busy = 1;
  for (int i = 0; i < MAXB; i++)
    if (!tab[i].p) {
      tab[i].p = p;
      tab[i].sz = sz;
      tab[i].nbt = backtrace(tab[i].bt, 8);
      break;
    }
  busy = 0;
}
static void report(void *p, const char *why)
{
  if (!p || busy) return;
  for (int i = 0; i < MAXB; i++)
    if (tab[i].p == p) {
      busy = 1;
      if (!out) {
        const char *f = getenv("RSS_PARTS_OUT");
        out = fopen(f ? f : "/tmp/rss_parts.txt", "w");
      }
      fprintf(out, "%s size %zu resident %zu :", why, tab[i].sz, resident(p, tab[i].sz));
      for (int k = 1; k < tab[i].nbt; k++) {
        Dl_info d;
        if (dladdr(tab[i].bt[k], &d) && d.dli_sname)
          fprintf(out, " %s+%lx", d.dli_sname,
                  (unsigned long)((char *)tab[i].bt[k] - (char *)d.dli_saddr));
        else
          fprintf(out, " 0x%lx@%s", (unsigned long)((char *)tab[i].bt[k] - (char *)d.dli_fbase),
                  d.dli_fname ? strrchr(d.dli_fname, 0x2f) + 1 : "?");
      }
      fprintf(out, "\n");
      fflush(out);
      tab[i].p = NULL;
      busy = 0;
      return;
    }
}
void *malloc(size_t n)
{
  init();
  if (!rmalloc) {
    void *p = cbuf + cused;
    cused += (n + 15) & ~15UL;
    return p;
  }
  void *p = rmalloc(n);
  record(p, n);
  return p;
}
void *calloc(size_t a, size_t b)
{
  init();
  if (!rcalloc) {
    if (cused + a * b > sizeof cbuf) return NULL;
    void *p = cbuf + cused;
    cused += (a * b + 15) & ~15UL;
    return p;
  }
  void *p = rcalloc(a, b);
  record(p, a * b);
  return p;
}
void free(void *p)
{
  init();
  if ((char *)p >= cbuf && (char *)p < cbuf + sizeof cbuf) return;
  report(p, "free");
  rfree(p);
}
void *realloc(void *p, size_t n)
{
  init();
  report(p, "realloc");
  void *q = rrealloc(p, n);
  record(q, n);
  return q;
}
int posix_memalign(void **m, size_t al, size_t n)
{
  init();
  int r = rpm(m, al, n);
  if (!r) record(*m, n);
  return r;
}
static void *(*rmemalign)(size_t, size_t), *(*raligned)(size_t, size_t);
void *memalign(size_t al, size_t n)
{
  init();
  if (!rmemalign) rmemalign = dlsym(RTLD_NEXT, "memalign");
  void *p = rmemalign(al, n);
  record(p, n);
  return p;
}
void *aligned_alloc(size_t al, size_t n)
{
  init();
  if (!raligned) raligned = dlsym(RTLD_NEXT, "aligned_alloc");
  void *p = raligned(al, n);
  record(p, n);
  return p;
}
