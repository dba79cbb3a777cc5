/*
 * test_collect.c - `softlevel collect` applies the completeness rules of
 * compare (sl_result; issue 21 item 8): a series.csv whose last row was cut
 * to 13 of its fields is refused with compare's very message and exit
 * status 2, and sweep.csv is left as it was; a run still "running" (or
 * killed) is listed, not collected.  A hand-made sweep directory of two
 * small real runs (128 cells, 2 outputs).
 */
#include <criterion/criterion.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "support.h"

static char *text_of(const char *dir, const char *name)
{
  char path[8400];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "r");
  if (!f) return strdup("");
  static char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  return strdup(buf);
}

Test(collect, uses_the_completeness_rules_of_compare, .timeout = 120)
{
  char tmpl[] = "/tmp/sl_test_collect_XXXXXX";
  char *d = mkdtemp(tmpl);
  cr_assert(d);
  char deck[4200];
  snprintf(deck, sizeof deck, "%s/small.deck", d);
  write_text(deck, "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
                   "[substrate]\ntype = elastic\nmu = 25 kPa\ns0 = 2 um\n"
                   "[grid]\nxmin = -20 um\nxmax = 20 um\ncells = 128\n"
                   "[time]\noutputs = 100 s, 1000 s\n");
  cr_assert_eq(sh(d,
                  "mkdir -p %s/sw/runs && %s run %s -o %s/sw/runs/0001 -q && "
                  "%s run %s -o %s/sw/runs/0002 -q --set substrate.mu=2.385kPa",
                  d, bin_path(), deck, d, bin_path(), deck, d),
               0, "%s", text_of(d, "out.txt"));
  char man[4300];
  snprintf(man, sizeof man, "%s/sw/manifest.csv", d);
  write_text(man, "run,substrate.mu_Pa,deck,output\n0001,25000,decks/0001.ini,runs/0001\n"
                  "0002,2385,decks/0002.ini,runs/0002\n");
  cr_assert_eq(sh(d, "%s collect %s/sw", bin_path(), d), 0, "%s", text_of(d, "out.txt"));
  char sw[4300];
  snprintf(sw, sizeof sw, "%s/sw", d);
  char *whole = text_of(sw, "sweep.csv");
  cr_assert(strstr(whole, "0002,2385,ok,"), "%s", whole);

  /* the last series.csv row of run 0002 cut to its first 13 fields */
  cr_assert_eq(sh(d,
                  "cd %s/sw/runs/0002 && head -n 3 series.csv > s && tail -n 1 series.csv | "
                  "cut -d, -f1-13 >> s && mv s series.csv && true",
                  d),
               0);
  cr_expect_eq(sh(d, "%s compare %s/sw/runs/0001 %s/sw/runs/0002 --scale 1nm", bin_path(), d, d),
               2);
  char *by_compare = text_of(d, "out.txt");
  cr_expect(strstr(by_compare, "series.csv:4: 13 fields, but the header has"), "%s", by_compare);
  cr_expect_eq(sh(d, "%s collect %s/sw", bin_path(), d), 2);
  char *by_collect = text_of(d, "out.txt");
  cr_expect_str_eq(by_collect, by_compare, "collect and compare differ");
  char *after = text_of(sw, "sweep.csv");
  cr_expect_str_eq(after, whole, "sweep.csv changed");
  free(by_compare);
  free(by_collect);
  free(after);

  /* "running": listed (exit 1), without series rows */
  cr_assert_eq(sh(d,
                  "cp %s/sw/runs/0001/series.csv %s/sw/runs/0002/ && sed -i "
                  "'s/\"status\":\\t\"ok\"/\"status\":\\t\"running\"/' %s/sw/runs/0002/summary.json"
                  " && grep -q running %s/sw/runs/0002/summary.json",
                  d, d, d, d),
               0);
  cr_expect_eq(sh(d, "%s collect %s/sw", bin_path(), d), 1);
  char *msg = text_of(d, "out.txt");
  cr_expect(strstr(msg, "run 0002: running (0 output times"), "%s", msg);
  free(msg);
  after = text_of(sw, "sweep.csv");
  cr_expect(strstr(after, "\n0002,2385,running,") && !strstr(after, "0002,2385,running,,0,"), "%s",
            after);
  free(after);
  free(whole);
  char cmd[4300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", d);
  cr_expect_eq(system(cmd), 0);
}
