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
 *   - the README's verification recipe runs as written (from a directory that
 *     holds only the repository's inputs/ and bin/softlevel) and prints the
 *     largest difference the README quotes.
 *
 * Run from the repository root ($SOFTLEVEL_BIN names another binary, e.g. the
 * sanitized one).
 */
#include <criterion/criterion.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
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
  files[nfiles++] = strdup("README.md");
  files[nfiles++] = strdup("Makefile");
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
  char *m = slurp("docs/model.md");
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
    char *s = slurp(files[i]);
    cr_assert(s, "cannot read %s", files[i]);
    if (!strcmp(files[i], "tests/test_docs.c")) { /* this file speaks of the sign itself */
      free(s);
      continue;
    }
    int in_docs = !strncmp(files[i], "docs/", 5);
    for (const char *c = s; (c = strstr(c, "model.md")); c++) {
      int qualified = c - s >= 5 && !strncmp(c - 5, "docs/", 5);
      cr_expect(qualified || in_docs, "%s:%d: `model.md` without `docs/`: not a file of this "
                "repository", files[i], line_of(s, c));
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
  sl_params a = {0}, b = {0};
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

/* ------------------------------------------------------ the README recipe */

/* Run argv (split from line at spaces) in dir with stdout into out; the
 * exit status, or -1 if it did not exit normally. */
static int run_in(const char *dir, char *line, const char *bin, const char *out)
{
  char *argv[32];
  int argc = 0;
  for (char *t = strtok(line, " "); t; t = strtok(NULL, " ")) {
    cr_assert(argc < 31);
    argv[argc++] = t;
  }
  argv[argc] = NULL;
  cr_assert(argc >= 2 && !strcmp(argv[0], "bin/softlevel"), "not a softlevel command");
  fflush(NULL);
  pid_t pid = fork();
  cr_assert(pid >= 0, "fork: %s", strerror(errno));
  if (pid == 0) {
    int fd = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int null = open("/dev/null", O_WRONLY);
    if (fd < 0 || null < 0 || chdir(dir) != 0) _exit(126);
    dup2(fd, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execv(bin, argv);
    _exit(127);
  }
  int status;
  cr_assert_eq(waitpid(pid, &status, 0), pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* The number after "largest difference " in s (NaN if absent). */
static double largest(const char *s)
{
  const char *c = strstr(s, "largest difference ");
  return c ? strtod(c + strlen("largest difference "), NULL) : NAN;
}

Test(docs, readme_recipe_runs_as_written, .timeout = 60)
{
  char *readme = slurp("README.md");
  cr_assert(readme);
  const char *sec = strstr(readme, "### Checking the solver");
  cr_assert(sec, "README: no section \"Checking the solver\"");
  const char *end = strstr(sec + 1, "\n#");
  if (!end) end = sec + strlen(sec);

  /* A directory with only what the recipe may use: inputs/ and bin/softlevel. */
  char *dir = make_tmpdir();
  char inputs[PATH_MAX], bindir[PATH_MAX], link[PATH_MAX], binabs[PATH_MAX], out[PATH_MAX];
  cr_assert(realpath(bin_path(), binabs), "%s not built (run `make test` from the repo root)",
            bin_path());
  cr_assert(realpath("inputs", inputs));
  snprintf(link, sizeof link, "%s/inputs", dir);
  cr_assert_eq(symlink(inputs, link), 0);
  snprintf(bindir, sizeof bindir, "%s/bin", dir);
  cr_assert_eq(mkdir(bindir, 0755), 0);
  snprintf(link, sizeof link, "%s/bin/softlevel", dir);
  cr_assert_eq(symlink(binabs, link), 0);
  snprintf(out, sizeof out, "%s/stdout", dir);

  /* Every indented `bin/softlevel` line of the section, in order. */
  int ncmd = 0;
  char *last_out = NULL;
  for (const char *c = sec; c < end && (c = strstr(c, "\n    bin/softlevel ")) && c < end; c++) {
    const char *b = c + 5, *e = strchr(b, '\n');
    char line[512];
    size_t n = (size_t)(e ? e - b : (long)strlen(b));
    cr_assert(n < sizeof line);
    memcpy(line, b, n);
    line[n] = '\0';
    char shown[512];
    snprintf(shown, sizeof shown, "%s", line);
    int rc = run_in(dir, line, link, out);
    cr_expect_eq(rc, 0, "README recipe: `%s` exits %d", shown, rc);
    free(last_out);
    last_out = slurp(out);
    ncmd++;
  }
  cr_assert_geq(ncmd, 3, "README recipe: %d commands found", ncmd);

  /* The figure the README quotes is the one the last command prints. */
  double quoted = largest(sec), printed = last_out ? largest(last_out) : NAN;
  cr_expect(strstr(last_out ? last_out : "", "within") != NULL, "compare says:\n%s", last_out);
  cr_expect(isfinite(quoted) && fabs(printed / quoted - 1.0) <= 1e-2,
            "README quotes largest difference %g h2, compare printed %g h2", quoted, printed);
  free(last_out);
  free(readme);
  rm_tmpdir(dir);
}
