/*
 * test_plot.c - `softlevel plot` end to end, on small real runs: valid PNGs
 * (signature, IHDR size, not trivially small) for one and several results,
 * names gnuplot would read as commands, pipes, datablocks or line ends (each
 * drawn, nothing run), the refusals (exit 2) of an -o that is a directory and of
 * what is not a whole result, and gnuplot missing (exit 1).
 */
#include <criterion/criterion.h>
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "support.h"

static const char *bin(void) { return bin_path(); }

static char *out_text(const char *dir)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/out.txt", dir);
  FILE *f = fopen(path, "r");
  static char buf[1 << 14];
  size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
  buf[n] = '\0';
  if (f) fclose(f);
  return buf;
}

/* A fresh directory with two small runs (128 cells, 3 output times): res
 * (elastic, nonlinear) and "it's rigid" (a quote and a space in its name). */
static char *make_runs(void)
{
  char *d = make_tmpdir();
  char deck[4200];
  snprintf(deck, sizeof deck, "%s/small.deck", d);
  write_text(deck, "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
                   "[substrate]\ntype = elastic\nmu = 25 kPa\ns0 = 2 um\n"
                   "[grid]\nxmin = -20 um\nxmax = 20 um\ncells = 128\n"
                   "[time]\noutputs = 100 s, 1000 s, 1e4 s\n");
  cr_assert_eq(sh(d, "%s run %s -o %s/res -q", bin(), deck, d), 0, "%s", out_text(d));
  cr_assert_eq(
      sh(d, "%s run %s -o \"%s/it's rigid\" -q --set substrate.type=rigid", bin(), deck, d), 0,
      "%s", out_text(d));
  return d;
}

static void remove_tree(char *d) { rm_tmpdir(d); }

/* The PNG at path: signature, IHDR first with width x height; returns its
 * size in bytes. */
static long expect_png(const char *path, uint32_t width, uint32_t height)
{
  FILE *f = fopen(path, "rb");
  cr_assert(f, "no %s", path);
  unsigned char b[24];
  cr_assert_eq(fread(b, 1, 24, f), 24, "%s is too short", path);
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  fclose(f);
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  cr_expect(!memcmp(b, sig, 8), "%s: no PNG signature", path);
  cr_expect(!memcmp(b + 8, "\0\0\0\rIHDR", 8), "%s: IHDR is not the first chunk", path);
  uint32_t w = (uint32_t)b[16] << 24 | (uint32_t)b[17] << 16 | (uint32_t)b[18] << 8 | b[19];
  uint32_t h = (uint32_t)b[20] << 24 | (uint32_t)b[21] << 16 | (uint32_t)b[22] << 8 | b[23];
  cr_expect_eq(w, width, "%s: width %u", path, w);
  cr_expect_eq(h, height, "%s: height %u", path, h);
  /* six panels of curves and text: tens of kB; an empty canvas is ~10 kB */
  cr_expect_gt(size, 40000, "%s: %ld bytes", path, size);
  return size;
}

/* The names in dir, sorted, space separated. */
static char *listing(const char *dir)
{
  struct dirent **e;
  int n = scandir(dir, &e, NULL, alphasort);
  cr_assert(n >= 0);
  static char buf[4096];
  buf[0] = '\0';
  for (int i = 0; i < n; i++) {
    if (e[i]->d_name[0] != '.') {
      if (buf[0]) strcat(buf, " ");
      strncat(buf, e[i]->d_name, sizeof buf - strlen(buf) - 2);
    }
    free(e[i]);
  }
  free(e);
  return buf;
}

Test(plot, one_result_default_name, .timeout = 60)
{
  char *d = make_runs();
  cr_assert_eq(sh(d, "%s plot %s/res", bin(), d), 0, "%s", out_text(d));
  char png[4200];
  snprintf(png, sizeof png, "%s/res/plot.png", d);
  expect_png(png, 1500, 1500);
  cr_expect(strstr(out_text(d), "wrote ") && strstr(out_text(d), "plot.png"), "%s", out_text(d));
  /* nothing else left behind (the script, the data, the temporary PNG) */
  char res[4200];
  snprintf(res, sizeof res, "%s/res", d);
  cr_expect_str_eq(listing(res), "deck.ini plot.png profiles.csv series.csv summary.json");
  /* a readable file like any other, not mkstemp's 0600 */
  struct stat st;
  cr_assert_eq(stat(png, &st), 0);
  cr_expect_eq(st.st_mode & 0044, 0044, "mode %o", (unsigned)st.st_mode);
  remove_tree(d);
}

Test(plot, several_results_overlaid, .timeout = 60)
{
  char *d = make_runs();
  cr_assert_eq(sh(d, "mkdir '%s/pics' && %s plot '%s/res' \"%s/it's rigid\" -o '%s/pics/both.png'",
                  d, bin(), d, d, d),
               0, "%s", out_text(d));
  char png[4200], pics[4200];
  snprintf(png, sizeof png, "%s/pics/both.png", d);
  snprintf(pics, sizeof pics, "%s/pics", d);
  long both = expect_png(png, 1500, 1500);
  cr_expect_str_eq(listing(pics), "both.png");
  /* more curves than one result's (the same picture size) */
  cr_assert_eq(sh(d, "%s plot '%s/res' -o '%s/pics/one.png'", bin(), d, d), 0, "%s", out_text(d));
  snprintf(png, sizeof png, "%s/pics/one.png", d);
  long one = expect_png(png, 1500, 1500);
  cr_expect_neq(one, both);
  /* a second plot replaces the first */
  cr_assert_eq(sh(d, "%s plot \"%s/it's rigid\" '%s/res' -o '%s/pics/both.png'", bin(), d, d, d), 0,
               "%s", out_text(d));
  cr_expect_str_eq(listing(pics), "both.png one.png");
  remove_tree(d);
}

Test(plot, refuses_what_is_not_a_result, .timeout = 60)
{
  char *d = make_runs();
  /* no directory, a missing one, an empty one, one without profiles.csv */
  cr_expect_eq(sh(d, "%s plot", bin()), 2);
  cr_expect(strstr(out_text(d), "at least one result DIR"), "%s", out_text(d));
  cr_expect_eq(sh(d, "%s plot %s/nonexistent", bin(), d), 2);
  cr_expect(strstr(out_text(d), "not a result directory"), "%s", out_text(d));
  cr_expect_eq(sh(d, "mkdir %s/empty && %s plot %s/empty", d, bin(), d), 2);
  cr_expect(strstr(out_text(d), "summary.json"), "%s", out_text(d));
  cr_expect_eq(sh(d,
                  "mkdir %s/noprof && cp %s/res/summary.json %s/res/series.csv %s/noprof/ && "
                  "%s plot %s/noprof",
                  d, d, d, d, bin(), d),
               2);
  cr_expect(strstr(out_text(d), "profiles.csv"), "%s", out_text(d));
  /* profiles.csv cut inside a block, and at a block boundary (before the
   * separator of the last time: a whole number of profiles) */
  cr_expect_eq(sh(d,
                  "cp -r %s/res %s/cut && head -n 300 %s/res/profiles.csv > %s/cut/profiles.csv"
                  " && %s plot %s/cut",
                  d, d, d, d, bin(), d),
               2);
  cr_expect(strstr(out_text(d), "profiles.csv: 295 rows are not a whole number of 128-cell "
                                "profiles"),
            "%s", out_text(d));
  cr_expect_eq(sh(d, "head -n %d %s/res/profiles.csv > %s/cut/profiles.csv && %s plot %s/cut",
                  1 + 3 * 128 + 2 * 2, d, d, bin(), d),
               2);
  cr_expect(strstr(out_text(d), "holds 3 complete output times"), "%s", out_text(d));
  /* a picture not named .png; an unknown option */
  cr_expect_eq(sh(d, "%s plot %s/res -o %s/res/profiles.csv", bin(), d, d), 2);
  cr_expect(strstr(out_text(d), "must end in .png"), "%s", out_text(d));
  cr_expect_eq(sh(d, "%s plot %s/res --wide", bin(), d), 2);
  /* nothing was written anywhere */
  char res[4200], cut[4200];
  snprintf(res, sizeof res, "%s/res", d);
  snprintf(cut, sizeof cut, "%s/cut", d);
  cr_expect_str_eq(listing(res), "deck.ini profiles.csv series.csv summary.json");
  cr_expect_str_eq(listing(cut), "deck.ini profiles.csv series.csv summary.json");
  remove_tree(d);
}

Test(plot, gnuplot_missing_is_exit_1, .timeout = 60)
{
  char *d = make_runs();
  /* softlevel by its absolute path, gnuplot nowhere on PATH */
  char abs[4200];
  cr_assert(realpath(bin(), abs), "no %s", bin());
  cr_expect_eq(sh(d, "PATH=%s/nobin %s plot %s/res", d, abs, d), 1);
  cr_expect(strstr(out_text(d), "gnuplot is not on PATH"), "%s", out_text(d));
  char res[4200];
  snprintf(res, sizeof res, "%s/res", d);
  cr_expect_str_eq(listing(res), "deck.ini profiles.csv series.csv summary.json");
  remove_tree(d);
}

/* A w_exponent column in series.csv (a later softlevel writes one) is what
 * the exponent panel draws: the same result with the column, at a value the
 * finite difference does not give, is another picture; without it, the same. */
Test(plot, exponent_column_is_used_when_present, .timeout = 60)
{
  char *d = make_runs();
  cr_assert_eq(sh(d,
                  "cp -r %s/res %s/col && cp -r %s/res %s/same && "
                  "awk 'NR == 1 { print $0 \",w_exponent\"; next } { print $0 \",0.2385\" }' "
                  "%s/res/series.csv > %s/col/series.csv && true",
                  d, d, d, d, d, d),
               0, "%s", out_text(d));
  cr_assert_eq(
      sh(d, "%s plot %s/res && %s plot %s/col && %s plot %s/same", bin(), d, bin(), d, bin(), d), 0,
      "%s", out_text(d));
  cr_expect_neq(sh(d, "cmp -s %s/res/plot.png %s/col/plot.png", d, d), 0,
                "the w_exponent column made no difference");
  cr_expect_eq(sh(d, "cmp -s %s/res/plot.png %s/same/plot.png", d, d), 0,
               "two plots of one result differ");
  remove_tree(d);
}

/* The step position: [initial] x_step of deck.ini (read by the deck module)
 * when summary.json has no parameters.x_step_m (the close-ups are drawn
 * around it); a deck.ini the deck module refuses is ignored (the step at 0,
 * the picture unchanged). */
/* The close-up's centre is the run's own frame (summary.json centre_m: a
 * profile's crossing, or x_step); a result without it (older) takes the
 * deck's x_step, and a malformed one is not used. */
Test(plot, step_position_from_the_scene_or_the_deck, .timeout = 60)
{
  char *d = make_runs();
  cr_assert_eq(sh(d,
                  "grep -q '\"centre_m\"' %s/res/summary.json && "
                  "cp -r %s/res %s/moved && cp -r %s/res %s/old && cp -r %s/res %s/bad && "
                  "sed -i 's/\"centre_m\":[^,]*/\"centre_m\": 2.385e-06/' %s/moved/summary.json && "
                  "grep -q '\"centre_m\": 2.385e-06' %s/moved/summary.json && "
                  "sed -i '/\"centre_m\"/d' %s/old/summary.json %s/bad/summary.json && "
                  "sed -i 's/^x_step *= .*/x_step = 2.385e-06 m/' %s/old/deck.ini && "
                  "sed -i 's/^x_step *= .*/x_step = 2.385e-06 furlong/' %s/bad/deck.ini && "
                  "grep -q '^x_step = 2.385e-06 m' %s/old/deck.ini",
                  d, d, d, d, d, d, d, d, d, d, d, d, d, d),
               0, "%s", out_text(d));
  cr_assert_eq(sh(d, "%s plot %s/res && %s plot %s/moved && %s plot %s/old && %s plot %s/bad",
                  bin(), d, bin(), d, bin(), d, bin(), d),
               0, "%s", out_text(d));
  cr_expect_neq(sh(d, "cmp -s %s/res/plot.png %s/moved/plot.png", d, d), 0,
                "centre_m made no difference");
  cr_expect_eq(sh(d, "cmp -s %s/moved/plot.png %s/old/plot.png", d, d), 0,
               "without centre_m the deck's x_step was not used");
  cr_expect_eq(sh(d, "cmp -s %s/res/plot.png %s/bad/plot.png", d, d), 0,
               "a malformed x_step was used");
  remove_tree(d);
}

/* No file X anywhere below d, no private directory of the gnuplot module
 * left; the command that would have made X is named in the message. */
static void expect_nothing_ran(const char *d, const char *what)
{
  cr_expect_eq(sh(d, "test -z \"$(find '%s' -name X)\"", d), 0, "%s ran a command: X exists", what);
  cr_expect_eq(sh(d, "test -z \"$(find '%s' -name '.softlevel-gnuplot-*')\"", d), 0,
               "%s left its gnuplot directory", what);
  cr_expect_neq(access("X", F_OK), 0, "%s made X in the test's directory", what);
}

/* Issue 21 item 1: names gnuplot would read as commands, pipes or
 * datablocks, or whose line break would end its command.  None reaches
 * gnuplot (fixed names in a private directory), so each is drawn, under its
 * own name, and nothing is executed. */
Test(plot, hostile_names_are_drawn_and_nothing_runs, .timeout = 120)
{
  char *d = make_runs();
  char abs[4200], path[4400];
  cr_assert(realpath(bin(), abs), "no %s", bin());
  /* a directory named '<touch X;cat r', drawn to a.png */
  cr_assert_eq(
      sh(d, "cd '%s' && cp -r res '<touch X;cat r' && %s plot '<touch X;cat r' -o a.png", d, abs),
      0, "%s", out_text(d));
  snprintf(path, sizeof path, "%s/a.png", d);
  expect_png(path, 1500, 1500);
  expect_nothing_ran(d, "plot '<touch X;cat r'");
  /* a directory named '|touch X;cat >x': its default plot.png */
  cr_assert_eq(sh(d, "cd '%s' && cp -r res '|touch X;cat >x' && %s plot '|touch X;cat >x'", d, abs),
               0, "%s", out_text(d));
  snprintf(path, sizeof path, "%s/|touch X;cat >x/plot.png", d);
  expect_png(path, 1500, 1500);
  expect_nothing_ran(d, "plot '|touch X;cat >x'");
  /* outputs named as a pipe and as a command */
  cr_assert_eq(sh(d, "cd '%s' && %s plot res -o '|touch X;cat >y.png'", d, abs), 0, "%s",
               out_text(d));
  snprintf(path, sizeof path, "%s/|touch X;cat >y.png", d);
  expect_png(path, 1500, 1500);
  expect_nothing_ran(d, "plot res -o '|touch X;cat >y.png'");
  cr_assert_eq(sh(d, "cd '%s' && %s plot res -o '<touch X;true y.png'", d, abs), 0, "%s",
               out_text(d));
  snprintf(path, sizeof path, "%s/<touch X;true y.png", d);
  expect_png(path, 1500, 1500);
  expect_nothing_ran(d, "plot res -o '<touch X;true y.png'");
  /* datablock names, a backslash and a quote, and a line break followed by
   * a gnuplot command; several at once, so their names are legend titles */
  cr_assert_eq(sh(d,
                  "cd '%s' && cp -r res '$data' && cp -r res 'b\\a'\\''ck' && "
                  "n=$(printf 'nl\\nsystem(\"touch X\")\\n') && cp -r res \"$n\" && "
                  "%s plot '$data' 'b\\a'\\''ck' \"$n\" '<touch X;cat r' -o '$out.png' && "
                  "%s plot \"$n\"",
                  d, abs, abs),
               0, "%s", out_text(d));
  /* what plot printed names the line break escaped, on one line */
  cr_expect(strstr(out_text(d), "wrote nl\\x0Asystem(\"touch X\")/plot.png\n"), "%s", out_text(d));
  snprintf(path, sizeof path, "%s/$out.png", d);
  expect_png(path, 1500, 1500);
  snprintf(path, sizeof path, "%s/nl\nsystem(\"touch X\")/plot.png", d);
  expect_png(path, 1500, 1500);
  expect_nothing_ran(d, "plot '$data' ... -o '$out.png'");
  remove_tree(d);
}

/* Issue 21 item 21: -o naming an existing directory is refused before
 * anything is read or drawn (exit 2), and nothing is written into it. */
Test(plot, output_that_is_a_directory_is_refused_up_front, .timeout = 60)
{
  char *d = make_runs();
  cr_assert_eq(sh(d, "mkdir '%s/pics.png'", d), 0);
  cr_expect_eq(sh(d, "%s plot %s/res -o %s/pics.png", bin(), d, d), 2);
  cr_expect(strstr(out_text(d), "pics.png' is a directory"), "%s", out_text(d));
  cr_expect_eq(sh(d, "%s plot %s/res -o %s/res/", bin(), d, d), 2);
  cr_expect(strstr(out_text(d), "is a directory"), "%s", out_text(d));
  /* up front: even before the results are read (this one is not one) */
  cr_expect_eq(sh(d, "%s plot %s/nonexistent -o %s/pics.png", bin(), d, d), 2);
  cr_expect(strstr(out_text(d), "is a directory"), "%s", out_text(d));
  char pics[4200], res[4200];
  snprintf(pics, sizeof pics, "%s/pics.png", d);
  snprintf(res, sizeof res, "%s/res", d);
  cr_expect_str_eq(listing(pics), "");
  cr_expect_eq(sh(d, "test -z \"$(ls -A '%s')\"", pics), 0, "something was written into it");
  cr_expect_str_eq(listing(res), "deck.ini profiles.csv series.csv summary.json");
  remove_tree(d);
}

/* The gnuplot module's failures, the same for plot and field: a gnuplot that
 * exits 3, one that exits 0 but writes no PNG; the picture already there is
 * left as it was, nothing is left behind.  A gnuplot that records its
 * script shows that no name from the command line reaches it (hostile names
 * drawn through fixed names only). */
Test(plot, gnuplot_failures_are_one_message_for_plot_and_field, .timeout = 120)
{
  char *d = make_runs();
  char abs[4200], res[4200];
  cr_assert(realpath(bin(), abs), "no %s", bin());
  snprintf(res, sizeof res, "%s/res", d);
  cr_assert_eq(sh(d,
                  "mkdir %s/fail %s/empty %s/spy && "
                  "printf '#!/bin/sh\\nexit 3\\n' > %s/fail/gnuplot && "
                  "printf '#!/bin/sh\\nexit 0\\n' > %s/empty/gnuplot && "
                  "printf '#!/bin/sh\\ncp \"$1\" %s/script.gp; pwd > %s/cwd; exit 1\\n' > "
                  "%s/spy/gnuplot && chmod +x %s/fail/gnuplot %s/empty/gnuplot %s/spy/gnuplot && "
                  "echo old > %s/res/plot.png && echo old > %s/res/field.png && true",
                  d, d, d, d, d, d, d, d, d, d, d, d, d),
               0, "%s", out_text(d));
  const char *cmd[2] = {"plot", "field"};
  const char *png[2] = {"plot.png", "field.png"};
  for (int k = 0; k < 2; k++) {
    cr_expect_eq(sh(d, "PATH=%s/fail:$PATH %s %s %s", d, abs, cmd[k], res), 1);
    char want[4400];
    snprintf(want, sizeof want, "softlevel: gnuplot failed (exit status 3) drawing '%s/%s'\n", res,
             png[k]);
    cr_expect(strstr(out_text(d), want), "%s: %s", cmd[k], out_text(d));
    cr_expect_eq(sh(d, "PATH=%s/empty:$PATH %s %s %s", d, abs, cmd[k], res), 1);
    snprintf(want, sizeof want, "softlevel: gnuplot wrote no PNG drawing '%s/%s'\n", res, png[k]);
    cr_expect(strstr(out_text(d), want), "%s: %s", cmd[k], out_text(d));
    cr_expect_eq(sh(d, "PATH=%s/nobin %s %s %s", d, abs, cmd[k], res), 1);
    snprintf(want, sizeof want, "softlevel: gnuplot is not on PATH: it draws '%s/%s'", res, png[k]);
    cr_expect(strstr(out_text(d), want), "%s: %s", cmd[k], out_text(d));
    cr_expect_eq(sh(d, "grep -qx old %s/%s", res, png[k]), 0, "%s replaced %s", cmd[k], png[k]);
  }
  cr_expect_eq(sh(d, "test -z \"$(find '%s' -name '.softlevel-gnuplot-*')\"", d), 0,
               "a gnuplot directory was left");
  /* what gnuplot is given: fixed names, run in the private directory */
  cr_assert_eq(sh(d,
                  "cd '%s' && cp -r res '<touch X;cat r' && PATH=%s/spy:$PATH %s plot "
                  "'<touch X;cat r' -o '|touch X;cat >y.png' 2>/dev/null; test -s %s/script.gp",
                  d, d, abs, d),
               0, "%s", out_text(d));
  cr_expect_eq(sh(d,
                  "grep -q \"^set output 'out.png'$\" %s/script.gp && "
                  "grep -q \"^plot 'in1' skip 1 index 0 \" %s/script.gp",
                  d, d),
               0, "the script does not use the fixed names");
  /* the directory's name is there only as the legend title of panels 5, 6 */
  cr_expect_eq(sh(d, "test \"$(grep -c 'touch X' %s/script.gp)\" = 0", d), 0,
               "a name reached the script");
  cr_expect_eq(sh(d, "grep -q '/.softlevel-gnuplot-' %s/cwd", d), 0, "gnuplot's cwd");
  remove_tree(d);
}

/* The picture says what it shows: a title line per result with its deck's
 * name and key parameters (a hostile deck name only inside a quoted label,
 * its line break escaped: nothing runs), the times' legend in panel 1 only,
 * a dash type per time, µm, and the keys of panels 5 and 6 below the axes
 * (not over the data or the 1/4 guide).  The script is taken from a spy
 * gnuplot on PATH. */
Test(plot, the_figure_names_its_decks_and_keeps_keys_off_the_data, .timeout = 120)
{
  char *d = make_runs();
  char abs[4200];
  cr_assert(realpath(bin(), abs), "no %s", bin());
  cr_assert_eq(sh(d,
                  "cd '%s' && n=$(printf \"ev'il\\nset output '|touch X'\") && "
                  "cp small.deck \"$n.deck\" && %s run \"$n.deck\" -o hostile -q && "
                  "mkdir spy && printf '#!/bin/sh\\ncp \"$1\" %s/script.gp; exit 1\\n' > "
                  "spy/gnuplot && chmod +x spy/gnuplot",
                  d, abs, d),
               0, "%s", out_text(d));
  /* one result */
  cr_expect_eq(sh(d, "cd '%s' && PATH=%s/spy:$PATH %s plot res -o one.png", d, d, abs), 1);
  char path[4300];
  snprintf(path, sizeof path, "%s/script.gp", d);
  char *s = slurp(path);
  cr_assert(s, "no script");
  cr_expect(strstr(s, "set label 1 'small.deck (softlevel run " SL_VERSION
                      "): h1 = 120 nm, h2 = 120 nm, γ = 30 mN/m, η = 2.5e+06 Pa s, "
                      "µ = 25 kPa, s0 = 2 µm' at screen"),
            "no title line naming the deck:\n%s", s);
  int times = 0, dashes = 0;
  for (const char *c = strstr(s, "title 't = "); c; c = strstr(c + 1, "title 't = ")) times++;
  cr_expect_eq(times, 4, "%d time legends: not panel 1's 4 alone", times);
  for (int k = 1; k <= 4; k++) {
    char dt[16];
    snprintf(dt, sizeof dt, " dt %d", k);
    dashes += strstr(s, dt) != NULL;
  }
  cr_expect_eq(dashes, 4, "not a dash type per time");
  cr_expect(!strstr(s, "(um") && !strstr(s, "um)") && strstr(s, "x (µm)"), "um for µm");
  int below = 0;
  for (const char *c = strstr(s, "set key below"); c; c = strstr(c + 1, "set key below")) below++;
  cr_expect_eq(below, 2, "keys of panels 5 and 6 not below");
  free(s);
  /* three results, one of them rigid and one with the hostile deck name */
  cr_expect_eq(sh(d, "cd '%s' && PATH=%s/spy:$PATH %s plot res \"it's rigid\" hostile -o all.png",
                  d, d, abs),
               1);
  s = slurp(path);
  cr_assert(s, "no script");
  cr_expect(strstr(s, "set label 2 'small.deck (softlevel run " SL_VERSION
                      "): h1 = 120 nm, h2 = 120 nm, γ = 30 mN/m, η = 2.5e+06 Pa s, "
                      "rigid substrate' at screen"),
            "no title line of the rigid run:\n%s", s);
  cr_expect(strstr(s, "set label 3 'ev''il\\x0Aset output ''|touch X''.deck (softlevel run"),
            "the hostile deck name is not one quoted label:\n%s", s);
  int outputs = 0;
  for (const char *c = strstr(s, "set output"); c; c = strstr(c + 1, "set output")) outputs++;
  cr_expect_eq(outputs, 2, "set output: %d (the fixed one and the quoted name)", outputs);
  cr_expect(strstr(s, "\nset output 'out.png'\n"), "%s", s);
  free(s);
  /* drawn for real: a PNG, nothing run */
  cr_expect_eq(sh(d, "cd '%s' && %s plot res \"it's rigid\" hostile -o all.png", d, abs), 0, "%s",
               out_text(d));
  snprintf(path, sizeof path, "%s/all.png", d);
  expect_png(path, 1500, 1500);
  expect_nothing_ran(d, "plot of a hostile deck name");
  remove_tree(d);
}
