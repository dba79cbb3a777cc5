/*
 * test_docs.c - the repository documents itself, inside itself.
 *
 *   - every `model.md` named in the code, tests, scripts, README, Makefile and
 *     docs is docs/model.md, and every `§N` cited anywhere is a section that
 *     docs/model.md has (the `§` sign is reserved for that page);
 *   - nothing names a path outside the repository (the sibling `shared`
 *     directory, the machine's /work or /home trees);
 *   - inputs/fig5_linearised.deck is inputs/paper_fig5.deck with only the
 *     mobility and the drag linearised, as the README says;
 *   - every command of the README and of docs/tutorial.md (the `$ ` lines of
 *     their ```console blocks; `make run` as the Makefile's recipe) runs, in
 *     order, from a directory that holds only the repository's inputs/ and
 *     bin/softlevel, and prints what the page shows: numbers to 1e-3 relative
 *     (or 1e-10 absolute), timings not at all (numbers on a line that says
 *     `wall` or `CPU`, and percentages);
 *   - docs/reference/cli.md shows each command's --help as it is (the same
 *     way);
 *   - the tutorial's verification recipe prints "within" and the largest
 *     difference the page quotes;
 *   - the README is one screen (at most 150 lines), its minimal deck is the
 *     default deck, its test command is the CI's, and the pages it and the
 *     manual link to exist;
 *   - README.md, CITATION.cff and CHANGELOG.md state SL_VERSION; docs/input.md
 *     shows the default deck as it is;
 *   - docs/reference/deck.md is what docs/reference/gen.sh writes from
 *     `softlevel --help`.
 *
 * Run from the repository root ($SOFTLEVEL_BIN names another binary, e.g. the
 * sanitized one).
 */
#include <criterion/criterion.h>
#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sl_deck.h"
#include "sl_params.h"
#include "support.h"

/* ------------------------------------------------------ the files scanned */

#define MAX_FILES 2048
static char *files[MAX_FILES];
static int nfiles;

static void collect(const char *dir)
{
  DIR *d = opendir(dir);
  cr_assert(d, "cannot open %s: %s", dir, strerror(errno));
  struct dirent *e;
  while ((e = readdir(d))) {
    if (e->d_name[0] == '.') continue;
    char p[PATH_MAX];
    snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
    struct stat st;
    if (lstat(p, &st) != 0) continue;
    if (S_ISDIR(st.st_mode)) {
      collect(p);
    } else if (S_ISREG(st.st_mode)) {
      cr_assert(nfiles < MAX_FILES, "more than %d files", MAX_FILES);
      files[nfiles++] = strdup(p);
    }
  }
  closedir(d);
}

/* Everything a reader of the repository reads: sources, headers, tests and
 * their data, scripts, decks, docs, README and Makefile. */
static void collect_all(void)
{
  nfiles = 0;
  const char *dirs[] = {"src", "include", "tests", "bench", "docs", "inputs"};
  for (size_t i = 0; i < sizeof dirs / sizeof dirs[0]; i++) collect(dirs[i]);
  const char *top[] = {"README.md", "Makefile", "CHANGELOG.md", "CITATION.cff", "LICENSE"};
  for (size_t i = 0; i < sizeof top / sizeof top[0]; i++) files[nfiles++] = strdup(top[i]);
}

static void free_all(void)
{
  for (int i = 0; i < nfiles; i++) free(files[i]);
  nfiles = 0;
}

static int line_of(const char *s, const char *at)
{
  int line = 1;
  for (const char *c = s; c < at; c++) line += *c == '\n';
  return line;
}

/* The section numbers docs/model.md has: headings "## §N ...". */
static int model_sections(int *have, int max)
{
  char *m = slurp_n("docs/model.md", NULL);
  cr_assert(m, "docs/model.md is missing");
  int count = 0;
  for (const char *c = m; (c = strstr(c, "\n## §")); c++) {
    int n = atoi(c + strlen("\n## §"));
    cr_assert(n > 0 && n < max, "docs/model.md:%d: bad heading", line_of(m, c + 1));
    cr_expect(!have[n], "docs/model.md: section §%d twice", n);
    have[n] = 1;
    count++;
  }
  free(m);
  return count;
}

Test(docs, model_references_resolve)
{
  int have[100] = {0};
  cr_assert_geq(model_sections(have, 100), 10, "docs/model.md has too few sections");
  collect_all();
  int refs = 0;
  for (int i = 0; i < nfiles; i++) {
    char *s = slurp_n(files[i], NULL);
    cr_assert(s, "cannot read %s", files[i]);
    if (!strcmp(files[i], "tests/test_docs.c")) { /* this file speaks of the sign itself */
      free(s);
      continue;
    }
    int in_docs = !strncmp(files[i], "docs/", 5);
    for (const char *c = s; (c = strstr(c, "model.md")); c++) {
      int qualified = c - s >= 5 && !strncmp(c - 5, "docs/", 5);
      cr_expect(qualified || in_docs,
                "%s:%d: `model.md` without `docs/`: not a file of this "
                "repository",
                files[i], line_of(s, c));
    }
    for (const char *c = s; (c = strstr(c, "§")); c++) {
      const char *d = c + strlen("§");
      int n = atoi(d);
      if (c - s >= 3 && !strncmp(c - 3, "## ", 3)) continue; /* docs/model.md's own heading */
      cr_expect(n > 0 && n < 100 && have[n], "%s:%d: `§%.3s` is not a section of docs/model.md",
                files[i], line_of(s, c), d);
      refs++;
    }
    free(s);
  }
  free_all();
  cr_expect_geq(refs, 20, "only %d references found: is the scan looking at the sources?", refs);
}

Test(docs, no_path_outside_the_repository)
{
  /* Built at run time so that this file does not name them itself. */
  char up_shared[16], work[16], home[16];
  snprintf(up_shared, sizeof up_shared, "../%s", "shared");
  snprintf(work, sizeof work, "/%s/", "work");
  snprintf(home, sizeof home, "/%s/", "home");
  const char *bad[] = {up_shared, work, home};
  collect_all();
  for (int i = 0; i < nfiles; i++) {
    size_t len;
    char *s = slurp_n(files[i], &len);
    cr_assert(s, "cannot read %s", files[i]);
    if (strlen(s) < len) { /* a NUL inside: binary (a plot), not read by people */
      free(s);
      continue;
    }
    for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++) {
      const char *c = strstr(s, bad[b]);
      cr_expect(!c, "%s:%d: names `%s`, a path outside the repository", files[i],
                c ? line_of(s, c) : 0, bad[b]);
    }
    free(s);
  }
  free_all();
}

/* ----------------------------------------------------- the recipe's deck */

Test(docs, linearised_deck_is_the_default_deck_linearised)
{
  sl_params a, b;
  cr_assert_eq(sl_deck_load("inputs/paper_fig5.deck", &a), 0);
  cr_assert_eq(sl_deck_load("inputs/fig5_linearised.deck", &b), 0);
  cr_expect_eq(a.mobility, SL_MOBILITY_NONLINEAR);
  cr_expect_eq(a.drag, SL_DRAG_NONLINEAR);
  cr_expect_eq(b.mobility, SL_MOBILITY_LINEAR);
  cr_expect_eq(b.drag, SL_DRAG_LINEAR);
  cr_expect(a.h1 == b.h1 && a.h2 == b.h2 && a.gamma == b.gamma && a.eta == b.eta, "[film]");
  cr_expect(a.substrate == b.substrate && a.mu == b.mu && a.s0 == b.s0, "[substrate]");
  cr_expect_eq(a.liquid, b.liquid);
  cr_expect(a.xmin == b.xmin && a.xmax == b.xmax && a.cells == b.cells, "[grid]");
  cr_assert_eq(a.n_outputs, b.n_outputs, "[time]");
  for (size_t k = 0; k < a.n_outputs; k++) cr_expect(a.t_out[k] == b.t_out[k], "output %zu", k);
  cr_expect(a.rtol == b.rtol && a.atol == b.atol && a.maxl == b.maxl && a.epslin == b.epslin &&
                a.prec_band == b.prec_band && a.max_steps == b.max_steps &&
                a.inner_tol == b.inner_tol && a.jtimes_dq == b.jtimes_dq,
            "[solver]");
}

/* ------------------------------------------ the commands of the pages */

static int rm_entry(const char *p, const struct stat *st, int flag, struct FTW *ftw)
{
  (void)st;
  (void)flag;
  (void)ftw;
  return remove(p);
}

/* A scratch directory with only what the pages may use: inputs/ and
 * bin/softlevel (links into the repository). */
static char *scratch(char *tmpl)
{
  char *dir = mkdtemp(tmpl);
  cr_assert(dir, "mkdtemp: %s", strerror(errno));
  char inputs[PATH_MAX], path[PATH_MAX], binabs[PATH_MAX];
  const char *bin = getenv("SOFTLEVEL_BIN");
  if (!bin || !bin[0]) bin = "bin/softlevel";
  cr_assert(realpath(bin, binabs), "%s not built (run `make test` from the repo root)", bin);
  cr_assert(realpath("inputs", inputs));
  snprintf(path, sizeof path, "%s/inputs", dir);
  cr_assert_eq(symlink(inputs, path), 0);
  snprintf(path, sizeof path, "%s/bin", dir);
  cr_assert_eq(mkdir(path, 0755), 0);
  snprintf(path, sizeof path, "%s/bin/softlevel", dir);
  cr_assert_eq(symlink(binabs, path), 0);
  return dir;
}

/* Run cmd with /bin/sh in dir, stdout into out (stderr discarded unless the
 * command redirects it); sh's exit status, or -1. */
static int sh_in(const char *dir, const char *cmd, const char *out)
{
  fflush(NULL);
  pid_t pid = fork();
  cr_assert(pid >= 0, "fork: %s", strerror(errno));
  if (pid == 0) {
    int fd = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int null = open("/dev/null", O_RDWR);
    if (fd < 0 || null < 0 || chdir(dir) != 0) _exit(126);
    dup2(null, STDIN_FILENO);
    dup2(fd, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
    _exit(127);
  }
  int status;
  cr_assert_eq(waitpid(pid, &status, 0), pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* Where a number starts at c (not inside a word such as `h2` or `fig5`). */
static int number_at(const char *c, const char *line)
{
  if (c > line && (isalnum((unsigned char)c[-1]) || c[-1] == '_' || c[-1] == '.')) return 0;
  if (isdigit((unsigned char)c[0])) return 1;
  return (c[0] == '-' || c[0] == '+' || c[0] == '.') && isdigit((unsigned char)c[1]);
}

/* One line the page shows against the line printed: blanks collapse, numbers
 * agree to 1e-3 relative or 1e-10 absolute, and timings (numbers on a line
 * with `wall` or `CPU`, and numbers followed by `%`) are not compared. */
static int line_matches(const char *want, const char *got)
{
  int timing = strstr(want, "wall") || strstr(want, "CPU");
  const char *a = want, *b = got;
  while (*a || *b) {
    if (isblank((unsigned char)*a) || isblank((unsigned char)*b)) {
      if (!isblank((unsigned char)*a) || !isblank((unsigned char)*b)) return 0;
      while (isblank((unsigned char)*a)) a++;
      while (isblank((unsigned char)*b)) b++;
      continue;
    }
    if (number_at(a, want) && number_at(b, got)) {
      char *ea, *eb;
      double x = strtod(a, &ea), y = strtod(b, &eb);
      const char *pa = ea;
      while (*pa == ' ') pa++;
      int skip = timing || *pa == '%';
      if (!skip && !(fabs(x - y) <= 1e-3 * fmax(fabs(x), fabs(y)) || fabs(x - y) <= 1e-10))
        return 0;
      a = ea;
      b = eb;
      continue;
    }
    if (*a != *b) return 0;
    a++;
    b++;
  }
  return 1;
}

/* The recipe of the Makefile's target (its first command line), or NULL. */
static char *make_recipe(const char *target)
{
  char *mk = slurp_n("Makefile", NULL);
  cr_assert(mk);
  char head[64];
  snprintf(head, sizeof head, "\n%s:", target);
  char *c = strstr(mk, head), *r = NULL;
  if (c && (c = strstr(c, "\n\t"))) {
    c += 2;
    size_t n = strcspn(c, "\n");
    r = strndup(c, n);
    /* the Makefile's default BIN, as a newcomer's `make run` has it */
    char *v = strstr(r, "$(BIN)");
    if (v) memmove(v + 3, v + 6, strlen(v + 6) + 1), memcpy(v, "bin", 3);
  }
  free(mk);
  return r;
}

/* Runs every `$ ` line of the ```console blocks of page, in order, in one
 * scratch directory, and checks what each prints against the lines after it.
 * `$ make run` runs the Makefile's recipe (make echoes it first); `$ make
 * test` is this suite. The number of commands run. */
static int run_page(const char *page)
{
  char *text = slurp_n(page, NULL);
  cr_assert(text, "cannot read %s", page);
  char tmpl[] = "/tmp/sl_test_docs_XXXXXX";
  char *dir = scratch(tmpl);
  char out[PATH_MAX];
  snprintf(out, sizeof out, "%s/stdout.txt", dir);
  int ncmd = 0;
  for (char *c = text; (c = strstr(c, "```console\n"));) {
    c += strlen("```console\n");
    char *end = strstr(c, "\n```");
    cr_assert(end, "%s:%d: a console block without its end", page, line_of(text, c));
    while (c < end) {
      cr_assert(!strncmp(c, "$ ", 2), "%s:%d: a console block starts with a command `$ `", page,
                line_of(text, c));
      int at = line_of(text, c);
      char *eol = strchr(c, '\n');
      char *cmd = strndup(c + 2, (size_t)(eol - c - 2));
      /* the lines the page shows, up to the next command */
      char *want = eol + 1, *wend = want;
      while (wend < end + 1 && strncmp(wend, "$ ", 2)) wend = strchr(wend, '\n') + 1;
      if (wend > end + 1) wend = end + 1;
      c = wend;
      if (!strcmp(cmd, "make test")) {
        char *ci = slurp_n(".ci/run", NULL), *recipe = make_recipe("test");
        cr_expect(ci && strstr(ci, "\nmake test\n"),
                  "%s:%d: the CI's test command is not `make "
                  "test`",
                  page, at);
        cr_expect(recipe != NULL, "Makefile: no test target");
        free(ci);
        free(recipe);
        free(cmd);
        continue;
      }
      char *run = cmd;
      if (!strcmp(cmd, "make run")) {
        run = make_recipe("run");
        cr_assert(run, "Makefile: no run target");
        size_t n = strcspn(want, "\n");
        cr_expect(n == strlen(run) && !strncmp(want, run, n),
                  "%s:%d: `make run` echoes `%s`, the page shows `%.*s`", page, at, run, (int)n,
                  want);
        want += n + 1;
      }
      int rc = sh_in(dir, run, out);
      cr_expect_eq(rc, 0, "%s:%d: `%s` exits %d", page, at, run, rc);
      char *got = slurp_n(out, NULL);
      cr_assert(got);
      /* line by line */
      const char *w = want, *g = got;
      int line = 0;
      while (w < wend || *g) {
        size_t nw = w < wend ? strcspn(w, "\n") : 0, ng = strcspn(g, "\n");
        char *lw = strndup(w, nw), *lg = strndup(g, ng);
        int have_w = w < wend, have_g = *g != '\0';
        cr_expect(have_w && have_g && line_matches(lw, lg),
                  "%s:%d: `%s`, output line %d: the page shows\n  %s\nthe command printed\n  %s",
                  page, at, run, line + 1, have_w ? lw : "(nothing)", have_g ? lg : "(nothing)");
        free(lw);
        free(lg);
        if (!(have_w && have_g)) break;
        w += nw + 1;
        g += ng + (g[ng] == '\n');
        line++;
      }
      free(got);
      if (run != cmd) free(run);
      free(cmd);
      ncmd++;
    }
  }
  free(text);
  nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
  return ncmd;
}

Test(docs, readme_commands_print_what_it_shows, .timeout = 60)
{
  cr_expect_geq(run_page("README.md"), 1, "README: no command run");
}

Test(docs, tutorial_commands_print_what_it_shows, .timeout = 120)
{
  cr_expect_geq(run_page("docs/tutorial.md"), 20, "docs/tutorial.md: too few commands run");
}

Test(docs, cli_reference_shows_each_commands_help, .timeout = 60)
{
  cr_expect_geq(run_page("docs/reference/cli.md"), 8, "docs/reference/cli.md: a --help missing");
}

/* The help texts (softlevel --help, each CMD --help) and a run's deck.ini
 * send the reader to pages that exist: no "README: Section" of the old
 * README, and every docs/....md they name is a file of the repository. */
Test(docs, help_points_at_pages_that_exist, .timeout = 60)
{
  char tmpl[] = "/tmp/sl_docs_help_XXXXXX";
  char *dir = scratch(tmpl);
  char out[PATH_MAX + 16];
  snprintf(out, sizeof out, "%s/help.txt", dir);
  cr_assert_eq(sh_in(dir,
                     "{ bin/softlevel --help; for c in run linear check compare sweep collect "
                     "field plot fit; do bin/softlevel $c --help; done; "
                     "bin/softlevel check inputs/paper_fig5.deck; }",
                     out),
               0);
  char *t = slurp_n(out, NULL);
  cr_assert(t && strlen(t) > 10000, "no help text");
  cr_expect(!strstr(t, "README"), "the help names the README: ...%.80s", strstr(t, "README"));
  int pages = 0;
  for (const char *c = strstr(t, "docs/"); c; c = strstr(c + 1, "docs/")) {
    size_t n = strspn(c, "abcdefghijklmnopqrstuvwxyz_/.");
    while (n > 0 && c[n - 1] == '.') n--; /* a full stop after the name */
    if (n < 8 || strncmp(c + n - 3, ".md", 3)) continue;
    char page[256];
    snprintf(page, sizeof page, "%.*s", (int)n, c);
    cr_expect_eq(access(page, R_OK), 0, "the help names %s, which does not exist", page);
    pages++;
  }
  cr_expect_geq(pages, 4, "the help names %d docs/ pages", pages);
  free(t);
  nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* The number after "largest difference " in s (NaN if absent). */
static double largest(const char *s)
{
  const char *c = strstr(s, "largest difference ");
  return c ? strtod(c + strlen("largest difference "), NULL) : NAN;
}

/* The verification recipe (the tutorial's linear comparison): the default
 * scheme against the linear solution, within the tolerance the page states. */
Test(docs, tutorial_recipe_is_within_its_tolerance)
{
  char *page = slurp_n("docs/tutorial.md", NULL);
  cr_assert(page);
  const char *sec = strstr(page, "## 6. The linear comparison");
  cr_assert(sec, "docs/tutorial.md: no section \"The linear comparison\"");
  const char *end = strstr(sec + 1, "\n## ");
  cr_assert(end);
  const char *cmp = strstr(sec, "$ bin/softlevel compare ");
  cr_assert(cmp && cmp < end, "the section has no compare command");
  const char *tol = strstr(cmp, "--tol ");
  cr_assert(tol && tol < end);
  double quoted = largest(sec), limit = strtod(tol + strlen("--tol "), NULL);
  cr_expect(isfinite(quoted) && quoted <= limit,
            "the page's largest difference %g against "
            "its tolerance %g",
            quoted, limit);
  const char *within = strstr(sec, ": within (tolerance");
  cr_expect(within && within < end, "the page's compare does not say `within`");
  free(page);
}

/* ------------------------------------------------------ the README itself */

Test(docs, readme_is_one_screen)
{
  char *readme = slurp_n("README.md", NULL);
  cr_assert(readme);
  int lines = 0;
  for (const char *c = readme; *c; c++) lines += *c == '\n';
  cr_expect_leq(lines, 150, "README.md has %d lines (at most 150: the rest goes to docs/)", lines);
  free(readme);
}

Test(docs, readme_minimal_deck_is_the_default_deck)
{
  char *readme = slurp_n("README.md", NULL);
  cr_assert(readme);
  const char *b = strstr(readme, "```ini\n");
  cr_assert(b, "README: no ```ini deck");
  b += strlen("```ini\n");
  const char *e = strstr(b, "```");
  cr_assert(e);
  char path[] = "/tmp/sl_test_docs_deck_XXXXXX";
  int fd = mkstemp(path);
  cr_assert(fd >= 0);
  cr_assert_eq(write(fd, b, (size_t)(e - b)), (ssize_t)(e - b));
  close(fd);
  sl_params a, m;
  cr_assert_eq(sl_deck_load("inputs/paper_fig5.deck", &a), 0);
  cr_assert_eq(sl_deck_load(path, &m), 0, "README's minimal deck does not load");
  unlink(path);
  cr_expect(a.h1 == m.h1 && a.h2 == m.h2 && a.gamma == m.gamma && a.eta == m.eta, "[film]");
  cr_expect(a.substrate == m.substrate && a.mu == m.mu && a.s0 == m.s0, "[substrate]");
  cr_expect(a.mobility == m.mobility && a.drag == m.drag && a.liquid == m.liquid &&
                a.wall_shear == m.wall_shear,
            "[model]");
  cr_expect(a.xmin == m.xmin && a.xmax == m.xmax && a.cells == m.cells && a.order == m.order,
            "[grid]");
  cr_assert_eq(a.n_outputs, m.n_outputs, "[time]");
  for (size_t k = 0; k < a.n_outputs; k++) cr_expect(a.t_out[k] == m.t_out[k], "output %zu", k);
  /* the deck's `atol = 1e-6 nm` goes through UDUNITS-2 (9.999999999999999e-16 m), the
   * default is 1e-15 m: the same tolerance to round-off */
  cr_expect(a.rtol == m.rtol && fabs(a.atol - m.atol) <= 1e-12 * m.atol &&
                a.max_steps == m.max_steps,
            "[solver]");
  free(readme);
}

/* docs/input.md shows the default deck as it is (all but its first comment
 * line, indented by four blanks). */
Test(docs, input_page_shows_the_default_deck)
{
  char *deck = slurp_n("inputs/paper_fig5.deck", NULL), *page = slurp_n("docs/input.md", NULL);
  cr_assert(deck && page);
  char *want = malloc(2 * strlen(deck) + 8), *w = want;
  cr_assert(want);
  for (const char *c = strchr(deck, '\n') + 1; *c;) {
    size_t n = strcspn(c, "\n");
    w += sprintf(w, "    %.*s\n", (int)n, c);
    c += n + (c[n] == '\n');
  }
  cr_expect(strstr(page, want), "docs/input.md does not show inputs/paper_fig5.deck as it is");
  free(want);
  free(deck);
  free(page);
}

/* The version is SL_VERSION's everywhere it is stated for people. */
Test(docs, version_is_stated_as_the_program_has_it)
{
  char want[64];
  char *readme = slurp_n("README.md", NULL), *cff = slurp_n("CITATION.cff", NULL),
       *log = slurp_n("CHANGELOG.md", NULL);
  cr_assert(readme && cff && log, "README.md, CITATION.cff or CHANGELOG.md missing");
  snprintf(want, sizeof want, "softlevel %s", SL_VERSION);
  cr_expect(strstr(readme, want), "README does not cite `%s`", want);
  snprintf(want, sizeof want, "\nversion: %s\n", SL_VERSION);
  cr_expect(strstr(cff, want), "CITATION.cff's version is not %s", SL_VERSION);
  snprintf(want, sizeof want, "\n## %s ", SL_VERSION);
  cr_expect(strstr(log, want), "CHANGELOG.md has no entry for %s", SL_VERSION);
  free(readme);
  free(cff);
  free(log);
}

/* Every relative link of the README and of the manual's pages names a file
 * of the repository (docs/fit.md, issue 19's page, is the lead's to add). */
Test(docs, links_resolve)
{
  const char *pages[] = {"README.md",
                         "docs/tutorial.md",
                         "docs/reference/cli.md",
                         "docs/reference/deck.md",
                         "docs/reference/outputs.md",
                         "docs/checks.md",
                         "docs/hpc.md",
                         "docs/development.md",
                         "docs/input.md",
                         "docs/method.md",
                         "CHANGELOG.md"};
  int links = 0;
  for (size_t i = 0; i < sizeof pages / sizeof pages[0]; i++) {
    char *s = slurp_n(pages[i], NULL);
    cr_assert(s, "cannot read %s", pages[i]);
    char base[PATH_MAX];
    snprintf(base, sizeof base, "%s", pages[i]);
    char *slash = strrchr(base, '/');
    if (slash)
      slash[1] = '\0';
    else
      base[0] = '\0';
    for (const char *c = s; (c = strstr(c, "](")); c++) {
      const char *t = c + 2;
      size_t n = strcspn(t, ")#");
      if (n == 0 || !strncmp(t, "http", 4)) continue;
      char target[PATH_MAX];
      snprintf(target, sizeof target, "%s%.*s", base, (int)n, t);
      if (strstr(target, "fit.md")) continue;
      struct stat st;
      cr_expect(stat(target, &st) == 0, "%s:%d: link to %.*s: no such file", pages[i],
                line_of(s, c), (int)n, t);
      links++;
    }
    free(s);
  }
  cr_expect_geq(links, 30, "only %d links found", links);
}

/* docs/reference/deck.md is what docs/reference/gen.sh writes (`make docs`). */
Test(docs, deck_reference_is_generated)
{
  const char *bin = getenv("SOFTLEVEL_BIN");
  if (!bin || !bin[0]) bin = "bin/softlevel";
  char out[] = "/tmp/sl_test_docs_gen_XXXXXX";
  int fd = mkstemp(out);
  cr_assert(fd >= 0);
  close(fd);
  char cmd[PATH_MAX + 64];
  snprintf(cmd, sizeof cmd, "sh docs/reference/gen.sh '%s'", bin);
  char cwd[PATH_MAX];
  cr_assert(getcwd(cwd, sizeof cwd));
  cr_assert_eq(sh_in(cwd, cmd, out), 0, "docs/reference/gen.sh failed");
  size_t ng, nc;
  char *gen = slurp_n(out, &ng), *page = slurp_n("docs/reference/deck.md", &nc);
  unlink(out);
  cr_assert(gen && page, "docs/reference/deck.md is missing");
  cr_expect(ng > 1000 && strstr(gen, "| film | `h1` |"), "gen.sh wrote no key table");
  cr_expect(ng == nc && !memcmp(gen, page, ng),
            "docs/reference/deck.md differs from what docs/reference/gen.sh writes: run `make "
            "docs` and commit the page");
  free(gen);
  free(page);
}
