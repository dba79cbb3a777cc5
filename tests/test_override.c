/*
 * test_override.c - `--set section.key=value` (sl_deck_load_set and the
 * command line): an override gives the same parameters as the deck line it
 * replaces, bad overrides are refused with a message naming --set and the
 * key, keys stating the same fact are dropped (with a note), and the
 * effective value reaches deck.ini and summary.json of a run.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "params_same.h"
#include "sl_deck.h"
#include "sl_error.h"
#include "support.h"

/* A deck with every section, mu given, explicit outputs; line numbers
 * matter below (mu on line 7, s0 on line 8, outputs on line 10). */
static const char *base_deck = "[film]\n"                       /* 1 */
                               "h1 = 118.5 nm\n"                /* 2 */
                               "h2 = 93.25 nm\n"                /* 3 */
                               "gamma = 31.7 mN/m\n"            /* 4 */
                               "eta = 2.385e6 Pa s\n"           /* 5 */
                               "[substrate]\n"                  /* 6 */
                               "mu = 23.85 kPa\n"               /* 7 */
                               "s0 = 1.93 um\n"                 /* 8 */
                               "[time]\n"                       /* 9 */
                               "outputs = 1.5 s, 17 s, 230 s\n" /* 10 */
                               "[grid]\n"                       /* 11 */
                               "cells = 256\n";                 /* 12 */

static char deck_path[64];

static const char *write_deck(const char *text)
{
  snprintf(deck_path, sizeof deck_path, "/tmp/sl_test_override_XXXXXX");
  int fd = mkstemp(deck_path);
  cr_assert(fd >= 0);
  FILE *f = fdopen(fd, "w");
  cr_assert(f);
  fputs(text, f);
  cr_assert_eq(fclose(f), 0);
  return deck_path;
}

/* base_deck with line `from` replaced by `to` (both whole lines). */
static const char *deck_with(const char *from, const char *to)
{
  static char buf[2048];
  const char *at = strstr(base_deck, from);
  cr_assert(at, "no '%s' in the base deck", from);
  snprintf(buf, sizeof buf, "%.*s%s%s", (int)(at - base_deck), base_deck, to, at + strlen(from));
  return write_deck(buf);
}

static int load(sl_params *p, const char *path, const char *const *sets, int n, char *note,
                size_t len)
{
  return sl_deck_load_set(path, sets, n, p, note, len);
}

/* The parameters of two loads agree in every field but the deck path. */
static void same_params(const sl_params *a, const sl_params *b)
{
  cr_assert(params_same(a, b, 0), "the parameters differ");
}

Test(override, set_equals_the_deck_line_it_replaces)
{
  sl_params p, q;
  const struct {
    const char *set, *from, *to;
  } cases[] = {
      {"substrate.mu=7.31 kPa", "mu = 23.85 kPa\n", "mu = 7.31 kPa\n"},
      {" film.h2 = 61.7 nm ", "h2 = 93.25 nm\n", "h2 = 61.7 nm\n"},
      {"grid.cells=384", "cells = 256\n", "cells = 384\n"},
      {"time.outputs=2 s, 3 min", "outputs = 1.5 s, 17 s, 230 s\n", "outputs = 2 s, 3 min\n"},
      {"model.drag=off", "[grid]\n", "[model]\ndrag = off\n[grid]\n"},
      {"solver.rtol=3.7e-7", "[grid]\n", "[solver]\nrtol = 3.7e-7\n[grid]\n"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    const char *sets[] = {cases[i].set};
    char note[256] = "x";
    cr_assert_eq(load(&p, write_deck(base_deck), sets, 1, note, sizeof note), SL_OK, "%s: %s",
                 cases[i].set, sl_error_message());
    unlink(deck_path);
    cr_assert_str_empty(note, "%s: nothing dropped, but note '%s'", cases[i].set, note);
    cr_assert_eq(sl_deck_load(deck_with(cases[i].from, cases[i].to), &q), SL_OK, "%s",
                 sl_error_message());
    unlink(deck_path);
    same_params(&p, &q);
  }
  sl_deck_finalize();
}

Test(override, bad_sets_name_set_and_the_key)
{
  sl_params p;
  const struct {
    const char *set, *want;
  } cases[] = {
      {"substrate.mu=10", "[substrate] mu: expected a modulus (pressure) with a unit"},
      {"substrate.mu=3.2 nm", "[substrate] mu: expected a modulus (pressure) (a unit convertible"},
      {"substrate.mu=-4.1 kPa", "[substrate] mu: expected a modulus (pressure) > 0"},
      {"film.h1=", "[film] h1: expected a length"},
      {"film.thickness=1 nm", "[film] thickness: expected a key of [film]"},
      {"surface.h1=1 nm", "[surface]: expected one of the sections"},
      {"film", "expected section.key=value"},
      {"=3 nm", "expected section.key=value"},
      {".h1=3 nm", "expected section.key=value"},
      {"film.=3 nm", "expected section.key=value"},
      {"model.drag=sometimes", "[model] drag: expected one of nonlinear|linear|off"},
      {"grid.cells=300.5", "[grid] cells: expected an integer"},
      {"grid.xmin=25 um", "[grid] xmin, xmax: expected xmin < xmax"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    const char *sets[] = {"film.h2=77 nm", cases[i].set};
    cr_assert_eq(load(&p, write_deck(base_deck), sets, 2, NULL, 0), SL_ERR_DECK, "%s accepted",
                 cases[i].set);
    unlink(deck_path);
    const char *m = sl_error_message();
    char head[256];
    snprintf(head, sizeof head, "--set %s: ", cases[i].set);
    cr_assert(strstr(m, head) == m, "%s: expected '%s...', got '%s'", cases[i].set, head, m);
    cr_assert(strstr(m, cases[i].want), "%s: expected '%s' in '%s'", cases[i].set, cases[i].want,
              m);
  }
  sl_deck_finalize();
}

Test(override, a_key_set_twice_is_refused)
{
  sl_params p;
  const char *sets[] = {"film.h1=101 nm", "film.h1=102 nm"};
  cr_assert_eq(load(&p, write_deck(base_deck), sets, 2, NULL, 0), SL_ERR_DECK);
  unlink(deck_path);
  cr_assert(strstr(sl_error_message(), "--set film.h1=102 nm: [film] h1: expected each key once"),
            "%s", sl_error_message());
  sl_deck_finalize();
}

Test(override, the_deck_errors_come_first)
{
  sl_params p;
  const char *sets[] = {"substrate.mu=oops"};
  cr_assert_eq(load(&p, deck_with("h2 = 93.25 nm\n", "h2 = 93.25\n"), sets, 1, NULL, 0),
               SL_ERR_DECK);
  unlink(deck_path);
  char head[128];
  snprintf(head, sizeof head, "%s:3: [film] h2:", deck_path);
  cr_assert(strstr(sl_error_message(), head) == sl_error_message(), "%s", sl_error_message());
  sl_deck_finalize();
}

Test(override, rigid_drops_the_elastic_keys_with_a_note)
{
  sl_params p, q;
  const char *sets[] = {"substrate.type=rigid"};
  char note[256];
  cr_assert_eq(load(&p, write_deck(base_deck), sets, 1, note, sizeof note), SL_OK, "%s",
               sl_error_message());
  unlink(deck_path);
  cr_assert_eq(p.substrate, SL_SUBSTRATE_RIGID);
  cr_assert(p.mu == 0.0 && p.s0 == 0.0);
  cr_assert_str_eq(note, "note: --set substrate.type=rigid: dropped the deck's [substrate] "
                         "mu (line 7), s0 (line 8)\n");
  /* one line, as the deck would say it */
  cr_assert_eq(sl_deck_load(deck_with("mu = 23.85 kPa\ns0 = 1.93 um\n", "type = rigid\n"), &q),
               SL_OK, "%s", sl_error_message());
  unlink(deck_path);
  same_params(&p, &q);

  /* an elastic key given with the override is still not allowed */
  const char *both[] = {"substrate.type=rigid", "substrate.s0=2.2 um"};
  cr_assert_eq(load(&p, write_deck(base_deck), both, 2, note, sizeof note), SL_ERR_DECK);
  unlink(deck_path);
  cr_assert_str_eq(sl_error_message(), "--set substrate.s0=2.2 um: [substrate] s0: not allowed "
                                       "with type = rigid (--set substrate.type=rigid), got "
                                       "'s0 = 2.2 um'");
  /* mu and E both given by --set: the message names the two sets */
  const char *me[] = {"substrate.mu=3 kPa", "substrate.E=9 kPa"};
  cr_assert_eq(load(&p, write_deck(base_deck), me, 2, NULL, 0), SL_ERR_DECK);
  unlink(deck_path);
  cr_assert(strstr(sl_error_message(), "got both (--set substrate.mu=3 kPa and --set "
                                       "substrate.E=9 kPa)"),
            "%s", sl_error_message());
  sl_deck_finalize();
}

Test(override, one_fact_one_key)
{
  sl_params p;
  char note[256];
  const char *e[] = {"substrate.E=61.5 kPa"};
  cr_assert_eq(load(&p, write_deck(base_deck), e, 1, note, sizeof note), SL_OK, "%s",
               sl_error_message());
  unlink(deck_path);
  cr_assert_float_eq(p.mu, 61.5e3 / 3.0, 1e-12 * 61.5e3);
  cr_assert_str_eq(note, "note: --set substrate.E=61.5 kPa: dropped the deck's [substrate] "
                         "mu (line 7)\n");

  const char *t[] = {"time.first=0.5 s", "time.last=500 s", "time.count=4"};
  cr_assert_eq(load(&p, write_deck(base_deck), t, 3, note, sizeof note), SL_OK, "%s",
               sl_error_message());
  unlink(deck_path);
  cr_assert_eq(p.n_outputs, 4);
  cr_assert(p.t_out[0] == 0.5 && p.t_out[3] == 500.0);
  cr_assert(strstr(note, "dropped the deck's [time] outputs (line 10)"), "%s", note);
  sl_deck_finalize();
}

Test(override, sl_deck_value_reads_one_value_like_a_deck_line)
{
  double v;
  const char *u;
  int integer;
  cr_assert_eq(sl_deck_value("s.ini:4", "film", "h2", "61.7 nm", &v, &u, &integer), SL_OK);
  cr_assert(v == 61.7e-9 && !strcmp(u, "m") && !integer);
  cr_assert_eq(sl_deck_value("s.ini:4", "grid", "cells", "384", &v, &u, &integer), SL_OK);
  cr_assert(v == 384 && !strcmp(u, "") && integer);
  cr_assert_eq(sl_deck_value("s.ini:4", "model", "drag", "off", &v, &u, &integer), SL_OK);
  cr_assert(isnan(v) && u == NULL);
  cr_assert_eq(sl_deck_value("s.ini:5", "substrate", "mu", "4 s", &v, &u, &integer), SL_ERR_DECK);
  cr_assert(strstr(sl_error_message(), "s.ini:5: [substrate] mu: expected a modulus") ==
                sl_error_message(),
            "%s", sl_error_message());
  cr_assert_eq(sl_deck_value("s.ini:6", "time", "outputs", "1 s", &v, &u, &integer), SL_ERR_DECK);
  cr_assert_eq(sl_deck_value("s.ini:7", "film", "hh", "1 nm", &v, &u, &integer), SL_ERR_DECK);
  cr_assert(strstr(sl_error_message(), "unknown key 'film.hh'"), "%s", sl_error_message());
  sl_deck_finalize();
}

/* A newline (any control character) in a value is refused, naming the
 * --set: written into deck.ini it would start deck lines of its own; the
 * message shows it as \x0A (no message carries a raw control byte). */
Test(override, control_characters_are_refused)
{
  sl_params p;
  const char *sets[] = {"initial.shape=profile", "initial.file=scan.csv\n[grid]\ncells = 300"};
  cr_assert_eq(load(&p, write_deck(base_deck), sets, 2, NULL, 0), SL_ERR_DECK);
  unlink(deck_path);
  const char *m = sl_error_message();
  cr_assert(strstr(m, "--set initial.file=scan.csv\\x0A[grid]") == m, "%s", m);
  cr_assert(!strchr(m, '\n'), "%s", m);
  cr_assert(strstr(m, "[initial] file: expected a value without control characters"), "%s", m);
  const char *esc[] = {"film.h1=120\x1b[2J nm"};
  cr_assert_eq(load(&p, write_deck(base_deck), esc, 1, NULL, 0), SL_ERR_DECK);
  unlink(deck_path);
  cr_assert(strstr(sl_error_message(), "[film] h1: expected a value without control"), "%s",
            sl_error_message());
  cr_assert(!strchr(sl_error_message(), '\x1b'), "%s", sl_error_message());
  sl_deck_finalize();
}

/* A key missing because of a --set is blamed on that --set, not on the
 * deck file. */
Test(override, missing_keys_name_the_set_that_asks_for_them)
{
  sl_params p;
  const char *rigid = "[film]\nh1 = 118.5 nm\nh2 = 93.25 nm\ngamma = 31.7 mN/m\n"
                      "eta = 2.385e6 Pa s\n[substrate]\ntype = rigid\n[time]\noutputs = 1.5 s\n";
  const char *el[] = {"substrate.type=elastic"};
  cr_assert_eq(load(&p, write_deck(rigid), el, 1, NULL, 0), SL_ERR_DECK);
  unlink(deck_path);
  const char *m = sl_error_message();
  cr_assert(strstr(m, "--set substrate.type=elastic: [substrate] mu or E: expected") == m, "%s", m);
  const char *first[] = {"time.first=0.5 s"};
  cr_assert_eq(load(&p, write_deck(base_deck), first, 1, NULL, 0), SL_ERR_DECK);
  unlink(deck_path);
  m = sl_error_message();
  cr_assert(strstr(m, "--set time.first=0.5 s: [time] last: expected first, last and count") == m,
            "%s", m);
  const char *series[] = {"time.series_first=2 s"};
  cr_assert_eq(load(&p, write_deck(base_deck), series, 1, NULL, 0), SL_ERR_DECK);
  unlink(deck_path);
  m = sl_error_message();
  cr_assert(strstr(m, "--set time.series_first=2 s: [time] series_last: expected") == m, "%s", m);
  sl_deck_finalize();
}

/* A 5000-character value is echoed shortened, so the reason is in the
 * message (it was cut off after the echo). */
Test(override, long_values_are_shortened_in_messages)
{
  sl_params p;
  static char set[5100], key[2600];
  snprintf(set, sizeof set, "film.h1=");
  memset(set + 8, '7', 5000);
  strcpy(set + 5008, " nm");
  snprintf(key, sizeof key, "film.h");
  memset(key + 6, '1', 2500);
  strcpy(key + 2506, "=1 nm");
  const char *cases[][2] = {{set, "[film] h1: expected a value of at most 197 bytes, got 5003"},
                            {key, "expected section.key=value with a section and a key of at "
                                  "most 63 bytes"}};
  for (int i = 0; i < 2; i++) {
    const char *sets[] = {cases[i][0]};
    cr_assert_eq(load(&p, write_deck(base_deck), sets, 1, NULL, 0), SL_ERR_DECK);
    unlink(deck_path);
    const char *m = sl_error_message();
    cr_assert(strstr(m, cases[i][1]), "case %d: no reason in '%s'", i, m);
    cr_assert(strlen(m) < 600, "case %d: %zu bytes", i, strlen(m));
    cr_assert(strstr(m, "bytes)"), "case %d: not marked as shortened: %s", i, m);
  }
  sl_deck_finalize();
}

/* rtol = auto is what [solver] accuracy allows: the set keeps the deck's
 * accuracy (an rtol number still replaces it, with a note). */
Test(override, rtol_auto_keeps_the_decks_accuracy)
{
  sl_params p;
  const char *acc = "[film]\nh1 = 118.5 nm\nh2 = 93.25 nm\ngamma = 31.7 mN/m\n"
                    "eta = 2.385e6 Pa s\n[substrate]\nmu = 23.85 kPa\ns0 = 1.93 um\n"
                    "[time]\noutputs = 1.5 s, 17 s\n[solver]\naccuracy = 3.7e-3\n";
  char note[256] = "x";
  const char *aut[] = {"solver.rtol=auto"};
  cr_assert_eq(load(&p, write_deck(acc), aut, 1, note, sizeof note), SL_OK, "%s",
               sl_error_message());
  unlink(deck_path);
  cr_expect_eq(p.accuracy, 3.7e-3, "accuracy %g", p.accuracy);
  cr_expect(p.rtol_auto);
  cr_expect_str_empty(note, "%s", note);
  const char *num[] = {"solver.rtol=1e-6"};
  cr_assert_eq(load(&p, write_deck(acc), num, 1, note, sizeof note), SL_OK, "%s",
               sl_error_message());
  unlink(deck_path);
  cr_expect(isnan(p.accuracy));
  cr_expect(strstr(note, "dropped the deck's [solver] accuracy (line 12)"), "%s", note);
  sl_deck_finalize();
}

/* ------------------------------------------------------ the command line */

Test(override_cli, effective_value_in_deck_ini_and_summary_json, .timeout = 60)
{
  const char *deck = write_deck(base_deck);
  char *dir = make_tmpdir();
  char cmd[1024];
  snprintf(cmd, sizeof cmd,
           "%s run %s --set 'substrate.mu=7.31 kPa' --set substrate.type=elastic -o %s/out -q "
           ">%s/stdout 2>%s/stderr",
           bin_path(), deck, dir, dir, dir);
  cr_assert_eq(system(cmd), 0, "%s", cmd);
  char path[256];
  snprintf(path, sizeof path, "%s/out/deck.ini", dir);
  char *ini = slurp(path);
  cr_assert(ini && strstr(ini, "\nmu        = 7310 Pa\n"), "%s", ini ? ini : "no deck.ini");
  snprintf(path, sizeof path, "%s/out/summary.json", dir);
  char *js = slurp(path);
  cr_assert(js && strstr(js, "\"mu_Pa\":\t7310,"), "%s", js ? js : "no summary.json");

  /* bad override: exit 2, the message on stderr names --set and the key, no output */
  snprintf(cmd, sizeof cmd, "%s run %s --set substrate.mu=7.31 -o %s/bad -q 2>%s/stderr",
           bin_path(), deck, dir, dir);
  int st = system(cmd);
  cr_assert(WIFEXITED(st) && WEXITSTATUS(st) == 2, "%s: status %d", cmd, st);
  snprintf(path, sizeof path, "%s/stderr", dir);
  char *err = slurp(path);
  cr_assert(err && strstr(err, "--set substrate.mu=7.31: [substrate] mu: expected"), "%s", err);
  snprintf(path, sizeof path, "%s/bad", dir);
  cr_assert(access(path, F_OK) != 0, "%s was created", path);

  /* check: the rigid note on stderr, one line */
  snprintf(cmd, sizeof cmd, "%s check %s --set substrate.type=rigid >%s/stdout 2>%s/stderr",
           bin_path(), deck, dir, dir);
  cr_assert_eq(system(cmd), 0, "%s", cmd);
  snprintf(path, sizeof path, "%s/stderr", dir);
  free(err);
  err = slurp(path);
  cr_assert(err);
  cr_assert_str_eq(err, "softlevel: note: --set substrate.type=rigid: dropped the deck's "
                        "[substrate] mu (line 7), s0 (line 8)\n");
  free(err);
  free(js);
  free(ini);
  rm_tmpdir(dir);
  unlink(deck);
}

/* A result in a directory whose name holds '#', ';' and blanks: deck.ini
 * loads again (check), the run resumes from its own deck (nothing to do),
 * and a --set with a newline is refused before anything is written. */
Test(override_cli, odd_directory_names_round_trip_through_deck_ini, .timeout = 90)
{
  char *dir = make_tmpdir();
  char proj[256], path[512], cmd[2048];
  snprintf(proj, sizeof proj, "%s/proj#1; a  b", dir);
  cr_assert_eq(mkdir(proj, 0755), 0);
  snprintf(path, sizeof path, "%s/scan.csv", proj);
  write_text(path, "x [um],h [nm]\n-21,140\n-1,141\n1,232\n21,234\n");
  snprintf(path, sizeof path, "%s/a.deck", proj);
  write_text(path, "[film]\nh1 = 118.5 nm\nh2 = 93.25 nm\ngamma = 31.7 mN/m\neta = 2.385e6 Pa s\n"
                   "[substrate]\nmu = 23.85 kPa\ns0 = 1.93 um\n[initial]\nshape = profile\n"
                   "file = scan.csv\n[grid]\ncells = 256\n[time]\noutputs = 1.5 s\n");
  snprintf(cmd, sizeof cmd, "%s run '%s' -o '%s/out' -q 2>/dev/null", bin_path(), path, dir);
  cr_assert_eq(system(cmd), 0, "%s", cmd);
  snprintf(cmd, sizeof cmd, "%s check '%s/out/deck.ini' >/dev/null 2>&1", bin_path(), dir);
  cr_expect_eq(system(cmd), 0, "deck.ini does not load: %s", cmd);
  snprintf(cmd, sizeof cmd, "%s run '%s' -o '%s/out' --resume -q >/dev/null 2>&1", bin_path(), path,
           dir);
  int st = system(cmd);
  cr_expect(WIFEXITED(st) && WEXITSTATUS(st) == 0, "cannot resume: %s: status %d", cmd, st);
  /* the newline: exit 2, no output directory */
  snprintf(cmd, sizeof cmd,
           "%s run '%s' -o '%s/nl' -q --set \"$(printf 'initial.file=scan.csv"
           "\\n[grid]\\ncells = 300')\" 2>/dev/null",
           bin_path(), path, dir);
  st = system(cmd);
  cr_expect(WIFEXITED(st) && WEXITSTATUS(st) == 2, "%s: status %d", cmd, st);
  snprintf(path, sizeof path, "%s/nl", dir);
  cr_expect(access(path, F_OK) != 0, "%s was created", path);
  rm_tmpdir(dir);
}

/* The README's override after `make run`: a run with --set and no -o goes to
 * a directory of its own beside the deck's result (no --force needed, the
 * base result untouched), a second such run is refused (exit 2, never an
 * overwrite), and a hostile value makes no path outside output/. */
Test(override_cli, a_set_run_has_its_own_default_directory, .timeout = 90)
{
  char *dir = make_tmpdir();
  char path[512], exe[4096];
  cr_assert(realpath(bin_path(), exe), "%s not built", bin_path());
  snprintf(path, sizeof path, "%s/base.deck", dir);
  write_text(path, base_deck);
  cr_assert_eq(sh(dir, "cd '%s' && %s run base.deck -q", dir, exe), 0);
  cr_assert_eq(sh(dir, "cd '%s' && cp output/base/profiles.csv keep.csv", dir), 0);
  cr_assert_eq(sh(dir, "cd '%s' && %s run base.deck -q --set 'substrate.mu=10 kPa' --set film.h2=60nm",
                  dir, exe),
               0);
  snprintf(path, sizeof path, "%s/output/base.mu=10kPa.h2=60nm/summary.json", dir);
  char *js = slurp(path);
  cr_assert(js && strstr(js, "\"mu_Pa\":\t10000,") && strstr(js, "\"h2_m\":\t6e-08,"), "%s",
            js ? js : "no summary.json");
  free(js);
  cr_expect_eq(sh(dir, "cd '%s' && cmp keep.csv output/base/profiles.csv", dir), 0,
               "the base result changed");
  int st = sh(dir, "cd '%s' && %s run base.deck -q --set 'substrate.mu=10 kPa' --set film.h2=60nm",
              dir, exe);
  cr_expect_eq(st, 2, "a second run into the same directory: status %d", st);
  /* linear with --set: its own name too */
  cr_expect_eq(sh(dir, "cd '%s' && %s linear base.deck -q --set substrate.mu=10kPa", dir, exe),
               0);
  snprintf(path, sizeof path, "%s/output/base_linear.mu=10kPa/profiles.csv", dir);
  cr_expect(access(path, F_OK) == 0, "no %s", path);
  /* a restart from a path: slashes and dots become one name below output/ */
  cr_expect_eq(sh(dir,
                  "cd '%s' && %s run base.deck -q --set initial.shape=restart "
                  "--set 'initial.from=%s/output/base' --set initial.from_time=17s",
                  dir, exe, dir),
               0);
  cr_expect_eq(sh(dir, "cd '%s' && ls output | grep -c . | grep -qx 4 && "
                       "ls -d output/base.shape=restart.from=_tmp_sl_test_*_output_base.from_time=17s",
                  dir),
               0, "the directories of output/ are not the four expected");
  rm_tmpdir(dir);
}
