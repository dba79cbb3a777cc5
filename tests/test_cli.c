/*
 * test_cli.c - the command line as a user meets it: bin/softlevel is run with
 * posix_spawn (stdout and stderr into files), and its exit status, messages
 * and output directory are checked.
 *
 *   - every deck in tests/decks/bad/ (and tests/decks/fuzz/, crashers found
 *     by tests/fuzz) is refused by `run DECK -o DIR` with exit 2, a message
 *     naming the file, the line and the key, and no DIR created;
 *   - usage errors exit 2, --help/--version/check exit 0, `run` with the
 *     Stokes liquid exits 2 and says why;
 *   - an existing non-empty directory is never written without --force;
 *   - nothing lost: a solver failure (exit 3) and SIGINT/SIGTERM/SIGHUP (exit
 *     130) leave summary.json with the status and complete files for every
 *     output time reached, and no .tmp file;
 *   - the output directory contract (sl_output.h): a second run on a busy
 *     directory fails at once and touches nothing; kill -9 during a --force
 *     rerun leaves "running", never the old "ok" beside the new deck; a
 *     closed stdout pipe or a full stdout costs the table, not the results
 *     (exit 1); a file size limit keeps the completed output times and says
 *     "failed"; planted symbolic links are not followed; default directory
 *     names stay below output/; paths with control or non-UTF-8 bytes are
 *     printed escaped, and the deck.ini written for them loads again;
 *   - restart and resume (issue 21): a restart into its own source (by name,
 *     link or spelling) is refused and the source kept byte for byte; a cut
 *     source, a start with nothing after it and --estimate with a restart
 *     are refused, no directory left; --resume refuses another command's
 *     result, resumes an interrupted [solver] accuracy run and a restart
 *     whose source is gone, and takes the solver keys a failure suggests.
 *
 * Run from the repository root after `make` (make test builds bin/softlevel;
 * $SOFTLEVEL_BIN names another binary, e.g. the sanitized one).
 */
#include <criterion/criterion.h>
#include <criterion/logging.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "support.h"

extern char **environ;

/* ------------------------------------------------------------- helpers */

static int path_exists(const char *p)
{
  struct stat st;
  return stat(p, &st) == 0;
}

static long count_lines(const char *path)
{
  FILE *f = fopen(path, "rb");
  if (!f) return -1;
  long n = 0;
  int c;
  while ((c = getc(f)) != EOF)
    if (c == '\n') n++;
  fclose(f);
  return n;
}

static void write_file(const char *path, const char *text)
{
  FILE *f = fopen(path, "w");
  cr_assert(f, "cannot write %s", path);
  fputs(text, f);
  cr_assert_eq(fclose(f), 0);
}

/* Start bin/softlevel with args (NULL-terminated, without argv[0]), stdout
 * and stderr into files out and err.  Returns the pid. */
static pid_t spawn_bin(const char *out, const char *err, const char *const *args)
{
  const char *bin = bin_path();
  cr_assert(path_exists(bin), "%s not built (run `make test` from the repo root)", bin);
  const char *argv[32] = {bin};
  int k = 1;
  for (; args[k - 1]; k++) {
    cr_assert(k < 31);
    argv[k] = args[k - 1];
  }
  argv[k] = NULL;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid;
  int rc = posix_spawn(&pid, bin, &fa, NULL, (char *const *)argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  cr_assert_eq(rc, 0, "posix_spawn: %s", strerror(rc));
  return pid;
}

/* Exit status of pid: the code, or 128 + signal when killed. */
static int wait_bin(pid_t pid)
{
  int st;
  while (waitpid(pid, &st, 0) < 0) cr_assert_eq(errno, EINTR, "waitpid: %s", strerror(errno));
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

/* Run to completion; out_text and err_text (if not NULL) receive stdout and stderr. */
static int run_bin(const char *tmp, char **out_text, char **err_text, const char *const *args)
{
  char *out = join(tmp, "stdout.txt"), *err = join(tmp, "stderr.txt");
  int rc = wait_bin(spawn_bin(out, err, args));
  if (out_text) *out_text = slurp(out);
  if (err_text) *err_text = slurp(err);
  unlink(out);
  unlink(err);
  free(out);
  free(err);
  return rc;
}

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

/* A small valid deck: 256 cells, outputs as given (a [time] body). */
static void small_deck(const char *path, const char *time_and_solver)
{
  char text[2048];
  snprintf(text, sizeof text,
           "# test deck\n[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\n"
           "eta = 2.5e6 Pa s\n[substrate]\ntype = elastic\nmu = 25 kPa\ns0 = 2 um\n"
           "[grid]\ncells = 256\n%s",
           time_and_solver);
  write_file(path, text);
}

/* No NAME.tmp left in dir. */
static void expect_no_tmp(const char *dir)
{
  DIR *d = opendir(dir);
  cr_assert(d, "cannot open %s", dir);
  struct dirent *e;
  while ((e = readdir(d))) {
    size_t n = strlen(e->d_name);
    cr_expect(!(n > 4 && !strcmp(e->d_name + n - 4, ".tmp")), "%s/%s left behind", dir, e->d_name);
  }
  closedir(d);
}

/* The output times in dir/series.csv (after the header) and the rows of
 * profiles.csv: every time in series.csv has exactly ncells contiguous rows in
 * profiles.csv with the same t_s, in the same order, two empty lines before
 * every block but the first and none after the last.  Returns the number of
 * times. */
static long check_complete(const char *dir, long ncells)
{
  char *sp = join(dir, "series.csv"), *pp = join(dir, "profiles.csv");
  FILE *s = fopen(sp, "r"), *p = fopen(pp, "r");
  cr_assert(s && p, "%s or %s missing", sp, pp);
  static char sl[4096], pl[4096];
  cr_assert(fgets(sl, sizeof sl, s) && !strncmp(sl, "t_s,w_m", 7), "series header");
  cr_assert(fgets(pl, sizeof pl, p) && !strncmp(pl, "t_s,x_m", 7), "profiles header");
  long times = 0;
  while (fgets(sl, sizeof sl, s)) {
    cr_assert(strchr(sl, '\n'), "series.csv: a truncated row: '%s'", sl);
    double t = strtod(sl, NULL);
    for (int e = 0; times > 0 && e < 2; e++)
      cr_assert(fgets(pl, sizeof pl, p) && !strcmp(pl, "\n"),
                "profiles.csv: empty line %d before time %g is '%s'", e + 1, t, pl);
    for (long i = 0; i < ncells; i++) {
      cr_assert(fgets(pl, sizeof pl, p), "profiles.csv: time %g has only %ld of %ld rows", t, i,
                ncells);
      cr_assert(strchr(pl, '\n'), "profiles.csv: a truncated row");
      cr_assert_eq(strtod(pl, NULL), t, "profiles.csv: row %ld of time %g has t = %g", i, t,
                   strtod(pl, NULL));
      int commas = 0;
      for (const char *c = pl; *c; c++) commas += *c == ',';
      cr_assert_eq(commas, 5, "profiles.csv: a row with %d fields", commas + 1);
    }
    times++;
  }
  cr_expect(!fgets(pl, sizeof pl, p), "profiles.csv has rows beyond series.csv's times");
  fclose(s);
  fclose(p);
  free(sp);
  free(pp);
  return times;
}

/* The path of the temporary file of name in dir (DIR/NAME.XXXXXXXX.tmp,
 * malloc'ed), or NULL when there is none yet. */
static char *tmp_path(const char *dir, const char *name)
{
  DIR *d = opendir(dir);
  if (!d) return NULL;
  struct dirent *e;
  char *found = NULL;
  size_t k = strlen(name);
  while ((e = readdir(d)))
    if (!found && !strncmp(e->d_name, name, k) && e->d_name[k] == '.' &&
        strlen(e->d_name) == k + 13 && !strcmp(e->d_name + k + 9, ".tmp"))
      found = join(dir, e->d_name);
  closedir(d);
  return found;
}

/* Lines in the temporary file of name in dir (-1 when none). */
static long tmp_lines(const char *dir, const char *name)
{
  char *p = tmp_path(dir, name);
  long n = p ? count_lines(p) : -1;
  free(p);
  return n;
}

/* "status" of dir/summary.json: a static copy, "" when there is none. */
static const char *status_of(const char *dir)
{
  static char st[64];
  st[0] = '\0';
  char *sj = join(dir, "summary.json");
  char *s = slurp(sj);
  free(sj);
  if (!s) return st;
  const char *k = strstr(s, "\"status\":\t\"");
  if (k) sscanf(k + strlen("\"status\":\t\""), "%63[^\"]", st);
  free(s);
  return st;
}

/* Start bin/softlevel (absolute path) with fork + exec: in directory cwd
 * (NULL: here), stdout on fd out_fd (or the file out_path), stderr into
 * err_path, and with RLIMIT_FSIZE = fsize bytes when fsize > 0. */
static pid_t spawn_ex(const char *cwd, int out_fd, const char *out_path, const char *err_path,
                      long fsize, const char *const *args)
{
  static char bin[4096];
  cr_assert(realpath(bin_path(), bin), "%s not built", bin_path());
  const char *argv[32] = {bin};
  int k = 1;
  for (; args[k - 1]; k++) {
    cr_assert(k < 31);
    argv[k] = args[k - 1];
  }
  argv[k] = NULL;
  pid_t pid = fork();
  cr_assert(pid >= 0, "fork: %s", strerror(errno));
  if (pid == 0) {
    int o = out_fd >= 0 ? out_fd : open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int e = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || dup2(o, STDOUT_FILENO) < 0 || dup2(e, STDERR_FILENO) < 0) _exit(120);
    if (cwd && chdir(cwd) != 0) _exit(121);
    if (fsize > 0) {
      struct rlimit rl = {(rlim_t)fsize, (rlim_t)fsize};
      if (setrlimit(RLIMIT_FSIZE, &rl) != 0) _exit(122);
    }
    execv(bin, (char *const *)argv);
    _exit(123);
  }
  return pid;
}

/* ------------------------------------------------------------ bad decks */

/* What each broken deck's message must contain besides the file name: the
 * line (0: a whole-file problem, no line) and the key, or for text-level
 * problems (binary bytes, a line without '=') what is wrong. */
static const struct {
  const char *name;
  int line;
  const char *needle;
} bad[] = {
    {"01-missing-unit.deck", 3, "[film] h1"},
    {"02-wrong-dimension.deck", 5, "[film] gamma"},
    {"03-negative-thickness.deck", 3, "[film] h1"},
    {"04-zero-thickness.deck", 4, "[film] h2"},
    {"05-non-numeric.deck", 6, "[film] eta"},
    {"06-unknown-section.deck", 7, "[films]"},
    {"07-unknown-key.deck", 7, "[film] h3"},
    {"08-duplicate-key.deck", 7, "[film] h1"},
    {"09-mu-and-E.deck", 11, "[substrate] mu and E"},
    {"10-rigid-with-elastic-keys.deck", 8, "[substrate] mu"},
    {"11-too-few-cells.deck", 12, "[grid] cells"},
    {"12-xmin-not-below-xmax.deck", 13, "[grid] xmin, xmax"},
    {"13-step-outside-domain.deck", 13, "[initial] x_step"},
    {"14-outputs-not-increasing.deck", 12, "[time] outputs"},
    {"15-output-not-positive.deck", 12, "[time] outputs"},
    {"16-rtol-out-of-range.deck", 14, "[solver] rtol"},
    {"17-missing-section.deck", 0, "[time]"},
    {"18-missing-key.deck", 0, "[film] eta"},
    {"19-empty.deck", 0, "empty file"},
    {"20-long-line.deck", 12, "[time] outputs"},
    {"21-both-time-forms.deck", 13, "[time] outputs and first/last/count"},
    {"22-log-count-too-small.deck", 14, "[time] count"},
    {"23-unknown-unit.deck", 3, "[film] h1"},
    {"24-time-without-unit.deck", 12, "[time] outputs"},
    {"25-bad-choice.deck", 12, "[model] drag"},
    {"26-binary-nul.deck", 3, "binary file (NUL byte"},
    {"27-binary-utf8.deck", 3, "binary file (invalid byte"},
    {"28-key-outside-section.deck", 2, "h1: expected a [section] header"},
    {"29-no-equals.deck", 7, "expected 'key = value'"},
    {"30-only-comments.deck", 0, "empty file"},
    {"31-xmin-equals-xmax.deck", 15, "[grid] xmin, xmax"},
    {"32-rtol-too-small.deck", 14, "[solver] rtol"},
    {"33-outputs-equal.deck", 12, "[time] outputs"},
    {"34-output-negative.deck", 12, "[time] outputs"},
    {"35-rigid-with-E.deck", 9, "[substrate] E"},
    {"36-negative-modulus.deck", 9, "[substrate] mu"},
    {"37-cells-not-integer.deck", 14, "[grid] cells"},
    {"38-cells-with-unit.deck", 14, "[grid] cells"},
    {"39-s0-wrong-dimension.deck", 10, "[substrate] s0"},
    {"40-overflow.deck", 6, "[film] eta"},
    {"41-nan-value.deck", 3, "[film] h1"},
    {"42-inf-value.deck", 6, "[film] eta"},
    {"43-section-twice.deck", 14, "[film] h1"},
    {"44-negative-step.deck", 4, "[film] h2"},
    {"45-outputs-wrong-dimension.deck", 12, "[time] outputs"},
    {"46-outputs-trailing-comma.deck", 12, "[time] outputs"},
    {"47-hex-number.deck", 3, "[film] h1"},
    {"48-underflow.deck", 12, "[time] outputs"},
    {"49-subnormal-si-value.deck", 3, "[film] h1"},
    {"50-fuzz-unit-after-failed-unit.deck", 11, "[grid] xmax"},
    {"51-offset-unit.deck", 3, "[film] h1"},
    {"52-since-unit.deck", 4, "[film] h2"},
    {"53-from-unit.deck", 10, "[substrate] s0"},
    {"54-log-unit.deck", 3, "[film] h1"},
    {"55-offset-time.deck", 12, "[time] outputs"},
    {"56-thickness-overflows.deck", 6, "[film] h1, h2, gamma, eta"},
    {"57-output-after-levelling.deck", 12, "[time] outputs"},
    {"58-film-thicker-than-domain.deck", 15, "[film] h1, h2"},
    {"59-quoted-path-bad-escape.deck", 12, "[initial] file"},
    {"60-quoted-path-unclosed.deck", 12, "[initial] file"},
    {"61-control-character.deck", 3, "[film] h1"},
};

static void expect_refused(const char *tmp, const char *deck, int line, const char *needle)
{
  char *out = join(tmp, "out");
  char *err = NULL;
  int rc = run_bin(tmp, NULL, &err, ARGS("run", deck, "-o", out, "-q"));
  cr_assert(err);
  cr_expect_eq(rc, 2, "%s: exit %d, want 2 (stderr: %s)", deck, rc, err);
  char head[4200];
  if (line > 0)
    snprintf(head, sizeof head, "softlevel: %s:%d: ", deck, line);
  else
    snprintf(head, sizeof head, "softlevel: %s", deck);
  cr_expect(!strncmp(err, head, strlen(head)), "%s: stderr '%s' does not start with '%s'", deck,
            err, head);
  if (needle) cr_expect(strstr(err, needle), "%s: stderr '%s' lacks '%s'", deck, err, needle);
  cr_expect(!path_exists(out), "%s: the output directory was created", deck);
  rm_tree(out);
  free(err);
  free(out);
}

Test(cli, bad_decks_refused_with_file_line_key_and_no_dir)
{
  char *tmp = make_tmpdir();
  DIR *d = opendir("tests/decks/bad");
  cr_assert(d, "tests/decks/bad not found (run from the repository root)");
  struct dirent *e;
  int n = 0;
  while ((e = readdir(d))) {
    if (e->d_name[0] == '.') continue;
    size_t k = 0;
    while (k < sizeof bad / sizeof bad[0] && strcmp(bad[k].name, e->d_name)) k++;
    cr_expect(k < sizeof bad / sizeof bad[0],
              "tests/decks/bad/%s has no expectation in test_cli.c's table", e->d_name);
    char path[512];
    snprintf(path, sizeof path, "tests/decks/bad/%s", e->d_name);
    if (k < sizeof bad / sizeof bad[0]) expect_refused(tmp, path, bad[k].line, bad[k].needle);
    n++;
  }
  closedir(d);
  cr_expect_eq(n, (int)(sizeof bad / sizeof bad[0]), "%d decks for %zu table rows", n,
               sizeof bad / sizeof bad[0]);
  rm_tree(tmp);
  free(tmp);
}

/* Inputs found by the fuzzer (tests/fuzz): any exit but a crash is acceptable
 * for `check`; if refused, the message names the file. */
Test(cli, fuzz_corpus_does_not_crash)
{
  DIR *d = opendir("tests/decks/fuzz");
  if (!d) cr_skip_test("no tests/decks/fuzz");
  char *tmp = make_tmpdir();
  struct dirent *e;
  while ((e = readdir(d))) {
    if (e->d_name[0] == '.') continue;
    char path[512];
    snprintf(path, sizeof path, "tests/decks/fuzz/%s", e->d_name);
    char *err = NULL;
    int rc = run_bin(tmp, NULL, &err, ARGS("check", path));
    cr_expect(rc == 0 || rc == 2, "%s: check exited %d (stderr: %s)", path, rc, err);
    if (rc == 2) cr_expect(strstr(err, path), "%s: message '%s' lacks the file", path, err);
    free(err);
  }
  closedir(d);
  rm_tree(tmp);
  free(tmp);
}

/* ----------------------------------------------------------- usage */

Test(cli, usage_errors_exit_2)
{
  char *tmp = make_tmpdir();
  char *err = NULL;
  cr_expect_eq(run_bin(tmp, NULL, &err, ARGS("frobnicate")), 2);
  cr_expect(strstr(err, "unknown command 'frobnicate'"), "stderr: %s", err);
  free(err);
  cr_expect_eq(run_bin(tmp, NULL, &err, ARGS("run", "inputs/paper_fig5.deck", "--fast")), 2);
  cr_expect(strstr(err, "unknown option '--fast'"), "stderr: %s", err);
  free(err);
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("run")), 2);
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("run", "inputs/paper_fig5.deck", "-o")), 2);
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("check")), 2);
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("compare", "a")), 2);
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("compare", "a", "b", "--tol", "x")), 2);
  /* a deck that does not exist is a deck error: exit 2, named */
  cr_expect_eq(run_bin(tmp, NULL, &err, ARGS("check", "no/such.deck")), 2);
  cr_expect(strstr(err, "no/such.deck"), "stderr: %s", err);
  free(err);
  rm_tree(tmp);
  free(tmp);
}

Test(cli, help_version_check_exit_0)
{
  char *tmp = make_tmpdir();
  char *out = NULL;
  cr_expect_eq(run_bin(tmp, &out, NULL, ARGS("--help")), 0);
  cr_expect(strstr(out, "usage: softlevel run") && strstr(out, "exit status"), "%s", out);
  free(out);
  cr_expect_eq(run_bin(tmp, &out, NULL, ARGS("--version")), 0);
  cr_expect(!strncmp(out, "softlevel ", 10), "%s", out);
  free(out);
  cr_expect_eq(run_bin(tmp, &out, NULL, ARGS("check", "inputs/paper_fig5.deck")), 0);
  cr_expect(strstr(out, "l_e"), "%s", out);
  free(out);
  rm_tree(tmp);
  free(tmp);
}

/* check --no-effects: the parameters and the deck's warnings, no scene
 * report (no solution run: a few ms against the report's ~2 runs); the
 * same parameter lines as the full check; with --json a usage error. */
Test(cli, check_no_effects)
{
  char *tmp = make_tmpdir();
  char *out = NULL, *full = NULL, *err = NULL;
  cr_expect_eq(run_bin(tmp, &out, NULL, ARGS("check", "inputs/paper_fig5.deck", "--no-effects")),
               0);
  cr_expect(strstr(out, "l_e"), "%s", out);
  cr_expect(!strstr(out, "scene:"), "an effects report with --no-effects: %s", out);
  cr_expect_eq(run_bin(tmp, &full, NULL, ARGS("check", "inputs/paper_fig5.deck")), 0);
  char *scene = strstr(full, "scene:");
  cr_assert(scene, "no effects report by default: %s", full);
  cr_expect(!strncmp(full, out, (size_t)(scene - full)) && strlen(out) == (size_t)(scene - full),
            "the parameter check differs from the full check's first part:\n%s\n---\n%s", out,
            full);
  cr_expect_eq(
      run_bin(tmp, NULL, &err, ARGS("check", "inputs/paper_fig5.deck", "--no-effects", "--json")),
      2);
  cr_expect(strstr(err, "--no-effects"), "%s", err);
  free(out);
  free(full);
  free(err);
  rm_tree(tmp);
  free(tmp);
}

/* --help shows the deck-key heading once; CMD --help is that command's help
 * (exit 0, nothing run or written, even after a deck argument). */
Test(cli, help_per_command)
{
  char *tmp = make_tmpdir();
  char *out = NULL, *err = NULL;
  cr_expect_eq(run_bin(tmp, &out, NULL, ARGS("--help")), 0);
  int n = 0;
  for (const char *c = out; (c = strstr(c, "eck keys")); c++) n++;
  cr_expect_eq(n, 1, "the deck-key heading %d times: %s", n, out);
  free(out);
  const char *cmds[] = {"run", "linear", "check", "compare"};
  for (int i = 0; i < 4; i++) {
    const char *flag = i % 2 ? "-h" : "--help";
    cr_expect_eq(run_bin(tmp, &out, &err, ARGS(cmds[i], flag)), 0, "%s %s: %s", cmds[i], flag, err);
    char head[64];
    snprintf(head, sizeof head, "usage: softlevel %s ", cmds[i]);
    cr_expect(!strncmp(out, head, strlen(head)) && strstr(out, "exit status"), "%s", out);
    cr_expect_eq(err[0], '\0', "%s --help wrote to stderr: %s", cmds[i], err);
    free(out);
    free(err);
  }
  char *o = join(tmp, "o");
  cr_expect_eq(run_bin(tmp, &out, NULL, ARGS("run", "inputs/paper_fig5.deck", "-o", o, "--help")),
               0);
  /* the help, not a run ("N steps, T s wall"); it names what a resume may
   * change (issue 21.13) */
  cr_expect(strstr(out, "-o DIR") && !strstr(out, " s wall"), "%s", out);
  cr_expect(strstr(out, "--resume") && strstr(out, "max_steps") && strstr(out, "rtol"), "%s", out);
  cr_expect(!path_exists(o), "run --help wrote an output directory");
  free(out);
  free(o);
  rm_tree(tmp);
  free(tmp);
}

Test(cli, run_with_stokes_liquid_exits_2_and_says_why)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "stokes.deck"), *out = join(tmp, "out");
  small_deck(deck, "[model]\nliquid = stokes\n[time]\noutputs = 1 s\n");
  char *err = NULL;
  cr_expect_eq(run_bin(tmp, NULL, &err, ARGS("run", deck, "-o", out)), 2);
  cr_expect(strstr(err, deck) && strstr(err, "stokes") && strstr(err, "linear"), "stderr: %s", err);
  cr_expect(!path_exists(out), "an output directory was created");
  free(err);
  /* the linear Stokes solution is the way offered: it runs */
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("linear", deck, "-o", out, "-q")), 0);
  rm_tree(tmp);
  free(deck);
  free(out);
  free(tmp);
}

/* ------------------------------------------------ never overwrite silently */

Test(cli, nonempty_dir_needs_force_and_is_untouched)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "small.deck"), *out = join(tmp, "out");
  small_deck(deck, "[time]\noutputs = 1 s, 10 s\n");
  cr_assert_eq(mkdir(out, 0755), 0);
  char *keep = join(out, "keep.txt"), *prof = join(out, "profiles.csv");
  write_file(keep, "precious 2.385\n");
  write_file(prof, "an old result\n");
  char *err = NULL;
  cr_expect_eq(run_bin(tmp, NULL, &err, ARGS("run", deck, "-o", out)), 2);
  cr_expect(strstr(err, out) && strstr(err, "--force"), "stderr: %s", err);
  free(err);
  char *a = slurp(keep), *b = slurp(prof);
  cr_expect_str_eq(a, "precious 2.385\n");
  cr_expect_str_eq(b, "an old result\n");
  free(a);
  free(b);
  /* only the two files: nothing was added */
  DIR *d = opendir(out);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d))) n += e->d_name[0] != '.';
  closedir(d);
  cr_expect_eq(n, 2, "%d entries in the refused directory", n);

  /* --force: the run replaces its own files, leaves the others */
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", out, "--force", "-q")), 0);
  cr_expect_eq(check_complete(out, 256), 3);
  a = slurp(keep);
  cr_expect_str_eq(a, "precious 2.385\n");
  free(a);
  expect_no_tmp(out);

  /* a finished run's directory is non-empty too: a second run is refused */
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", out, "-q")), 2);
  /* a regular file where the directory should be: refused even with --force */
  cr_expect_neq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", keep, "--force", "-q")), 0);
  a = slurp(keep);
  cr_expect_str_eq(a, "precious 2.385\n");
  free(a);
  rm_tree(tmp);
  free(keep);
  free(prof);
  free(deck);
  free(out);
  free(tmp);
}

/* ------------------------------------------------------- nothing lost */

/* rtol = 1e-12 with max_steps = 10: the first outputs (1e-3 .. 1 s) are
 * reached, then CVODE gives up (CV_TOO_MUCH_WORK) before 10 s. */
Test(cli, solver_failure_exits_3_and_keeps_completed_outputs)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "fail.deck"), *out = join(tmp, "out");
  small_deck(deck, "[time]\nfirst = 1e-3 s\nlast = 1e5 s\ncount = 9\n"
                   "[solver]\nrtol = 1e-12\nmax_steps = 10\n");
  char *err = NULL;
  cr_assert_eq(run_bin(tmp, NULL, &err, ARGS("run", deck, "-o", out, "-q")), 3, "stderr: %s", err);
  cr_expect(strstr(err, "max_steps"), "stderr: %s", err);
  free(err);
  char *sj = join(out, "summary.json");
  char *s = slurp(sj);
  cr_assert(s, "no summary.json");
  cr_expect(strstr(s, "\"status\":\t\"failed\""), "%s", s);
  cr_expect(strstr(s, "\"cvode_flag_name\":\t\"CV_TOO_MUCH_WORK\""), "%s", s);
  cr_expect(strstr(s, "\"cvode_flag\":\t-1"), "%s", s);
  cr_expect(strstr(s, "raise [solver] max_steps"), "no sentence: %s", s);
  cr_expect(strstr(s, "the solver failed at t = ") && strstr(s, "on the way to the output time"),
            "the message does not say when: %s", s);
  const char *tr = strstr(s, "\"t_reached_s\":");
  cr_assert(tr, "no t_reached_s");
  double t_fail = strtod(tr + strlen("\"t_reached_s\":"), NULL);
  long times = check_complete(out, 256);
  /* t = 0 plus the outputs 1e-3, 1e-2, ... below the failure time */
  long want = 1;
  for (double t = 1e-3; t <= t_fail * (1 + 1e-12); t *= 10) want++;
  cr_expect(times >= 2, "only %ld times on disk", times);
  cr_expect_eq(times, want, "%ld times on disk, %ld outputs reached before t = %g s", times, want,
               t_fail);
  expect_no_tmp(out);
  free(s);
  free(sj);
  rm_tree(tmp);
  free(deck);
  free(out);
  free(tmp);
}

/* +-1 um: the film is flat by 1e5 s and h crosses neither h1 + 0.4 h2 nor
 * h1 + 0.6 h2, so w is undefined: an empty field in series.csv and "-" in
 * the table (it was "nan" in both, undocumented); the short domain is warned. */
Test(cli, undefined_width_is_empty_and_short_domain_warned)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "um.deck"), *out = join(tmp, "out");
  small_deck(deck, "xmin = -1 um\nxmax = 1 um\n[time]\noutputs = 1 s, 1e5 s\n");
  char *so = NULL, *err = NULL;
  cr_assert_eq(run_bin(tmp, &so, &err, ARGS("run", deck, "-o", out)), 0, "stderr: %s", err);
  cr_expect(strstr(err, "warning:") && strstr(err, "elastic ranges"), "stderr: %s", err);
  cr_expect(!strstr(so, "nan"), "stdout: %s", so);
  const char *last = strstr(so, "1e+05");
  cr_assert(last, "no row at 1e5 s: %s", so);
  cr_expect(!strncmp(last + 5, "            -", 13), "w at 1e5 s not '-': %s", so);
  char *sp = join(out, "series.csv");
  char *s = slurp(sp);
  cr_assert(s);
  cr_expect(!strstr(s, "nan"), "%s", s);
  cr_expect(strstr(s, "\n100000,,"), "w at 1e5 s not an empty field: %s", s);
  cr_expect_eq(check_complete(out, 256), 3);
  free(s);
  free(sp);
  free(so);
  free(err);
  /* 16 cells on +-1 km run, but not silently */
  char *deck2 = join(tmp, "km.deck"), *out2 = join(tmp, "out2");
  write_file(deck2, "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
                    "[substrate]\nmu = 25 kPa\ns0 = 2 um\n[grid]\nxmin = -1 km\nxmax = 1 km\n"
                    "cells = 16\n[time]\noutputs = 1 s\n");
  cr_expect_eq(run_bin(tmp, NULL, &err, ARGS("run", deck2, "-o", out2, "-q")), 0, "%s", err);
  cr_expect(strstr(err, "dx = (xmax - xmin)/cells = 125 m") && strstr(err, "not resolved"),
            "stderr: %s", err);
  free(err);
  rm_tree(tmp);
  free(deck);
  free(out);
  free(deck2);
  free(out2);
  free(tmp);
}

/* atol = 1 m: CVODE accepts garbage (a thickness of -7.6 h1) until the
 * right-hand side refuses its trial states.  It is no rupture and must not
 * be called one ("film thickness reached zero" was printed); the message
 * says what CVODE reported and to lower atol. */
Test(cli, loose_atol_failure_is_not_called_a_rupture)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "atol.deck"), *out = join(tmp, "out");
  small_deck(deck, "[time]\noutputs = 1 s, 10 s, 100 s, 1000 s\n[solver]\natol = 1 m\n");
  char *err = NULL;
  cr_assert_eq(run_bin(tmp, NULL, &err, ARGS("run", deck, "-o", out, "-q")), 3, "stderr: %s", err);
  cr_expect(strstr(err, "warning:") && strstr(err, "[solver] atol = 1 m"), "no warning: %s", err);
  cr_expect(strstr(err, "right-hand side refused CVODE's trial states repeatedly"), "%s", err);
  cr_expect(strstr(err, "not a rupture") && strstr(err, "lower it"), "%s", err);
  cr_expect(!strstr(err, "rupturing") && !strstr(err, "reached zero"), "%s", err);
  free(err);
  char *sj = join(out, "summary.json");
  char *s = slurp(sj);
  cr_assert(s, "no summary.json");
  cr_expect(strstr(s, "\"status\":\t\"failed\"") && strstr(s, "not a rupture"), "%s", s);
  cr_expect(check_complete(out, 256) >= 2, "the outputs before the failure are lost");
  free(s);
  free(sj);
  rm_tree(tmp);
  free(deck);
  free(out);
  free(tmp);
}

/* `linear` on a deck `check` passes but whose first output (1e-12 s) the
 * quadrature cannot reach: exit 3 with the usual record, t = 0 kept (it
 * was exit 1, no summary, nothing kept). */
Test(cli, linear_failure_exits_3_and_keeps_t0)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "tiny.deck"), *out = join(tmp, "out");
  small_deck(deck, "[time]\noutputs = 1e-12 s, 1 s\n");
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("check", deck)), 0);
  char *err = NULL;
  cr_assert_eq(run_bin(tmp, NULL, &err, ARGS("linear", deck, "-o", out, "-q")), 3, "stderr: %s",
               err);
  cr_expect(strstr(err, "output time 1e-12 s") && strstr(err, "start the outputs later"),
            "stderr: %s", err);
  free(err);
  char *sj = join(out, "summary.json");
  char *s = slurp(sj);
  cr_assert(s, "no summary.json");
  cr_expect(strstr(s, "\"status\":\t\"failed\""), "%s", s);
  cr_expect(strstr(s, "\"command\":\t\"linear\""), "%s", s);
  cr_expect(strstr(s, "\"t_reached_s\":\t0,"), "%s", s);
  cr_expect_eq(check_complete(out, 256), 1, "t = 0 not kept alone");
  expect_no_tmp(out);
  free(s);
  free(sj);
  rm_tree(tmp);
  free(deck);
  free(out);
  free(tmp);
}

/* A deck that runs for several seconds: 65536 cells. */
static void interrupt_test(int sig)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "long.deck"), *out = join(tmp, "out");
  write_file(deck, "# long run for the signal tests\n[film]\nh1 = 120 nm\nh2 = 120 nm\n"
                   "gamma = 30 mN/m\neta = 2.5e6 Pa s\n[substrate]\ntype = elastic\n"
                   "mu = 25 kPa\ns0 = 2 um\n[grid]\ncells = 65536\n[time]\n"
                   "first = 1e-3 s\nlast = 1e5 s\ncount = 9\n");
  char *so = join(tmp, "long_stdout.txt"), *se = join(tmp, "long_stderr.txt");
  pid_t pid = spawn_bin(so, se, ARGS("run", deck, "-o", out, "-q"));
  /* wait for two output times (t = 0 and 1e-3 s) to be on disk */
  struct timespec pause = {0, 20 * 1000 * 1000};
  int ready = 0;
  for (int i = 0; i < 6000 && !ready; i++) {
    ready = tmp_lines(out, "series.csv") >= 3;
    if (!ready) nanosleep(&pause, NULL);
    int st;
    cr_assert_eq(waitpid(pid, &st, WNOHANG), 0, "the run ended before it was interrupted");
  }
  cr_assert(ready, "no output after 120 s");
  cr_expect_str_eq(status_of(out), "running");

  /* reproduction 1 of issue 8: a second run on the busy directory, with and
   * without --force, fails at once with the holder's pid and touches
   * nothing */
  char *small = join(tmp, "small.deck");
  small_deck(small, "[time]\noutputs = 1 s\n");
  char *sj0 = join(out, "summary.json"), *before_summary = slurp(sj0);
  char *deck_ini = join(out, "deck.ini"), *before_deck = slurp(deck_ini);
  char want[64];
  snprintf(want, sizeof want, "is in use by process %ld", (long)pid);
  for (int force = 0; force < 2; force++) {
    char *err2 = NULL;
    int rc2 = force ? run_bin(tmp, NULL, &err2, ARGS("run", small, "-o", out, "--force", "-q"))
                    : run_bin(tmp, NULL, &err2, ARGS("run", small, "-o", out, "-q"));
    cr_expect_eq(rc2, 1, "second run (force %d): exit %d (stderr: %s)", force, rc2, err2);
    cr_expect(strstr(err2, want) && strstr(err2, out), "stderr: %s", err2);
    free(err2);
  }
  char *after_summary = slurp(sj0), *after_deck = slurp(deck_ini);
  cr_expect_str_eq(after_summary, before_summary);
  cr_expect_str_eq(after_deck, before_deck);
  cr_expect(strstr(after_deck, "cells     = 65536"), "%s", after_deck);
  free(before_summary);
  free(after_summary);
  free(before_deck);
  free(after_deck);
  free(sj0);
  free(deck_ini);
  free(small);

  cr_assert_eq(kill(pid, sig), 0);
  int rc = wait_bin(pid);
  char *err = slurp(se);
  cr_expect_eq(rc, 130, "exit %d after signal %d (stderr: %s)", rc, sig, err);
  cr_expect(strstr(err, "interrupted"), "stderr: %s", err);
  char *sj = join(out, "summary.json");
  char *s = slurp(sj);
  cr_assert(s, "no summary.json");
  cr_expect(strstr(s, "\"status\":\t\"interrupted\""), "%s", s);
  long times = check_complete(out, 65536);
  cr_expect(times >= 2, "%ld output times kept", times);
  expect_no_tmp(out);
  /* the interrupted directory is not overwritten by a later run without --force */
  char *prof = join(out, "profiles.csv");
  struct stat before, after;
  cr_assert_eq(stat(prof, &before), 0);
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", out, "-q")), 2);
  cr_assert_eq(stat(prof, &after), 0);
  cr_expect(before.st_size == after.st_size && before.st_mtime == after.st_mtime &&
                before.st_ino == after.st_ino,
            "profiles.csv changed");
  free(prof);
  free(s);
  free(sj);
  free(err);
  free(so);
  free(se);
  rm_tree(tmp);
  free(deck);
  free(out);
  free(tmp);
}

Test(cli, sigint_exits_130_and_keeps_completed_outputs, .timeout = 240) { interrupt_test(SIGINT); }

Test(cli, sigterm_exits_130_and_keeps_completed_outputs, .timeout = 240)
{
  interrupt_test(SIGTERM);
}

/* ------------------------------------------------------------- compare */

/* dst/NAME = src/NAME for the four files of a result, dst created. */
static void copy_result(const char *src, const char *dst)
{
  cr_assert_eq(mkdir(dst, 0755), 0, "mkdir %s: %s", dst, strerror(errno));
  const char *names[] = {"profiles.csv", "series.csv", "summary.json", "deck.ini"};
  for (int i = 0; i < 4; i++) {
    char *s = join(src, names[i]), *d = join(dst, names[i]);
    char *text = slurp(s);
    cr_assert(text, "cannot read %s", s);
    write_file(d, text);
    free(text);
    free(s);
    free(d);
  }
}

/* compare's exit status, stdout and stderr. */
static int compare_bin(const char *tmp, char **out, char **err, const char *const *args)
{
  char *o = NULL, *e = NULL;
  int rc = run_bin(tmp, &o, &e, args);
  cr_assert(o && e);
  if (out)
    *out = o;
  else
    free(o);
  if (err)
    *err = e;
  else
    free(e);
  return rc;
}

/* Exit 2 and a message containing needle (and dir when not NULL); nothing on stdout. */
static void expect_cannot_compare(const char *tmp, const char *needle, const char *dir,
                                  const char *const *args)
{
  char *out = NULL, *err = NULL;
  int rc = compare_bin(tmp, &out, &err, args);
  cr_expect_eq(rc, 2, "exit %d, want 2 (stderr: %s, stdout: %s)", rc, err, out);
  cr_expect(strstr(err, needle), "stderr '%s' lacks '%s'", err, needle);
  if (dir) cr_expect(strstr(err, dir), "stderr '%s' does not name %s", err, dir);
  cr_expect_str_eq(out, "", "stdout of a refusal: %s", out);
  free(out);
  free(err);
}

/* Every finding of issue 8 section 3 with real runs of a 256-cell deck: exit 0
 * within tolerance, 1 over, 2 whenever the comparison cannot be made. */
Test(cli, compare_exit_codes_and_refusals, .timeout = 120)
{
  char *tmp = make_tmpdir();
  char *da = join(tmp, "a.deck"), *db = join(tmp, "b.deck"), *dh = join(tmp, "h.deck"),
       *df = join(tmp, "f.deck");
  char *A = join(tmp, "A"), *B = join(tmp, "B"), *H = join(tmp, "H"), *F = join(tmp, "F"),
       *T = join(tmp, "T"), *N = join(tmp, "N");
  small_deck(da, "[time]\noutputs = 1 s, 10 s\n");
  small_deck(db, "[time]\noutputs = 2 s, 20 s\n");
  /* interrupted at t = 0: the solver gives up before the first output */
  small_deck(df, "[time]\noutputs = 1 s, 10 s\n[solver]\nmax_steps = 1\n");
  write_file(dh, "[film]\nh1 = 120 nm\nh2 = 60 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
                 "[substrate]\ntype = elastic\nmu = 25 kPa\ns0 = 2 um\n[grid]\ncells = 256\n"
                 "[time]\noutputs = 1 s, 10 s\n");
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", da, "-o", A, "-q")), 0);
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", db, "-o", B, "-q")), 0);
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", dh, "-o", H, "-q")), 0);
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", df, "-o", F, "-q")), 3);
  cr_assert_eq(check_complete(F, 256), 1, "F should hold t = 0 only");

  /* 0: within */
  char *out = NULL;
  cr_expect_eq(compare_bin(tmp, &out, NULL, ARGS("compare", A, A)), 0);
  cr_expect(strstr(out, "# 2 shared output times t > 0 (and t = 0); largest difference "
                        "0.0000e+00 h2: within"),
            "%s", out);
  free(out);

  /* complete against interrupted at t = 0: refused twice over */
  expect_cannot_compare(tmp, "status \"failed\", not \"ok\"", F, ARGS("compare", A, F));
  expect_cannot_compare(tmp, "no output time t > 0 in common", F,
                        ARGS("compare", A, F, "--allow-incomplete"));
  expect_cannot_compare(tmp, "no output time t > 0 in common", NULL,
                        ARGS("compare", F, A, "--allow-incomplete", "--csv"));
  /* no output time t > 0 shared */
  expect_cannot_compare(tmp, "no output time t > 0 in common", B, ARGS("compare", A, B));

  /* h2 of both: refused without a scale; over (1) and within (0) with one.
   * The thick sides differ by 60 nm, half of 120 nm. */
  expect_cannot_compare(tmp, "the normalising scales differ", H, ARGS("compare", A, H));
  expect_cannot_compare(tmp, "the normalising scales differ", A, ARGS("compare", H, A, "--csv"));
  cr_expect_eq(compare_bin(tmp, &out, NULL, ARGS("compare", A, H, "--scale", "120nm")), 1);
  cr_expect(strstr(out, "largest difference 5.0") && strstr(out, "scale: OVER"), "%s", out);
  free(out);
  cr_expect_eq(
      compare_bin(tmp, NULL, NULL, ARGS("compare", H, A, "--scale", "0.12 um", "--tol", "0.6")), 0);

  /* profiles.csv cut at a block boundary (t = 0 and 1 s of three times) */
  copy_result(A, T);
  char *tp = join(T, "profiles.csv");
  char *text = slurp(tp);
  char *c = text;
  for (int l = 0; l < 1 + 2 * 256 + 2; l++) c = strchr(c, '\n') + 1; /* + the separator */
  *c = '\0';
  write_file(tp, text);
  expect_cannot_compare(tmp, "profiles.csv holds 2 complete output times", T,
                        ARGS("compare", A, T));
  /* ... and inside a number of the last line */
  c[-40] = '\0';
  write_file(tp, text);
  expect_cannot_compare(tmp, "the last line is cut short", T, ARGS("compare", T, A));
  free(text);

  /* a NaN in h at t = 10 s: refused, no verdict printed */
  copy_result(A, N);
  char *np = join(N, "profiles.csv");
  text = slurp(np);
  c = text;
  for (int l = 0; l < 1 + 2 * 256 + 100; l++) c = strchr(c, '\n') + 1;
  char *h = strchr(strchr(c, ',') + 1, ',') + 1; /* the h_m field */
  char *end = strchr(h, ',');
  FILE *f = fopen(np, "w");
  cr_assert(f);
  fwrite(text, 1, (size_t)(h - text), f);
  fprintf(f, "nan%s", end);
  cr_assert_eq(fclose(f), 0);
  free(text);
  expect_cannot_compare(tmp, "profiles.csv:614: h_m is nan", N,
                        ARGS("compare", A, N, "--tol", "1e300"));

  /* errors are 2, not 1: the command line, a missing directory */
  expect_cannot_compare(tmp, "--tol", NULL, ARGS("compare", A, A, "--tol", "-1"));
  expect_cannot_compare(tmp, "--scale", NULL, ARGS("compare", A, A, "--scale"));
  expect_cannot_compare(tmp, "--scale", NULL, ARGS("compare", A, A, "--scale", "120"));
  expect_cannot_compare(tmp, "unknown option '--tolerance'", NULL,
                        ARGS("compare", A, A, "--tolerance", "1"));
  expect_cannot_compare(tmp, "needs DIR_A and DIR_B", NULL, ARGS("compare", A));
  expect_cannot_compare(tmp, "no/such/dir/summary.json", NULL, ARGS("compare", A, "no/such/dir"));

  /* --help says all of it */
  cr_expect_eq(compare_bin(tmp, &out, NULL, ARGS("--help")), 0);
  cr_expect(strstr(out, "[--scale L]") && strstr(out, "[--allow-incomplete]") &&
                strstr(out, "compare: 0 within, 1 over tolerance, 2 cannot compare"),
            "%s", out);
  free(out);
  cr_expect_eq(compare_bin(tmp, &out, NULL, ARGS("compare", "--help")), 0);
  cr_expect(strstr(out, "--scale L") && strstr(out, "--allow-incomplete") &&
                strstr(out, "2 the comparison cannot be made") &&
                strstr(out, "shared output time t > 0"),
            "%s", out);
  free(out);

  /* stdout that cannot be written: not a verdict either */
  char *se = join(tmp, "stderr.txt");
  int rc = wait_bin(spawn_bin("/dev/full", se, ARGS("compare", A, A)));
  char *err = slurp(se);
  cr_expect_eq(rc, 2, "exit %d with stdout on /dev/full (stderr: %s)", rc, err);
  cr_expect(strstr(err, "cannot write the comparison"), "stderr: %s", err);
  free(err);
  free(se);

  free(tp);
  free(np);
  free(da), free(db), free(dh), free(df);
  free(A), free(B), free(H), free(F), free(T), free(N);
  rm_tree(tmp);
  free(tmp);
}
/* SIGHUP (the terminal went away) is an interruption like SIGTERM. */
Test(cli, sighup_exits_130_and_keeps_completed_outputs, .timeout = 240) { interrupt_test(SIGHUP); }

/* Reproduction 2 of issue 8: kill -9 during a --force rerun over a complete
 * older result.  Whatever the moment, the directory must not hold the new
 * deck.ini beside the old profiles under the old "ok": here it is killed
 * after two output times, and summary.json says "running", the old
 * profiles and series are gone, deck.ini is the new one.  A later --force
 * run cleans the stale temporary files up. */
Test(cli, kill9_during_force_rerun_leaves_no_mixed_result, .timeout = 240)
{
  char *tmp = make_tmpdir();
  char *old = join(tmp, "old.deck"), *deck = join(tmp, "long.deck"), *out = join(tmp, "out");
  small_deck(old, "[time]\noutputs = 1 s, 10 s\n");
  write_file(deck, "[film]\nh1 = 60 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
                   "[substrate]\ntype = elastic\nmu = 25 kPa\ns0 = 2 um\n[grid]\n"
                   "cells = 65536\n[time]\nfirst = 1e-3 s\nlast = 1e5 s\ncount = 9\n");
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", old, "-o", out, "-q")), 0);
  cr_assert_str_eq(status_of(out), "ok");
  char *so = join(tmp, "so.txt"), *se = join(tmp, "se.txt");
  pid_t pid = spawn_bin(so, se, ARGS("run", deck, "-o", out, "--force", "-q"));
  struct timespec pause = {0, 20 * 1000 * 1000};
  int ready = 0;
  for (int i = 0; i < 6000 && !ready; i++) {
    ready = tmp_lines(out, "series.csv") >= 3;
    if (!ready) nanosleep(&pause, NULL);
  }
  cr_assert(ready, "no output after 120 s");
  cr_assert_eq(kill(pid, SIGKILL), 0);
  cr_expect_eq(wait_bin(pid), 128 + SIGKILL);
  cr_expect_str_eq(status_of(out), "running");
  char *prof = join(out, "profiles.csv"), *ser = join(out, "series.csv");
  char *ini = join(out, "deck.ini");
  cr_expect(!path_exists(prof) && !path_exists(ser), "the old results sit beside the new deck");
  char *d = slurp(ini);
  cr_expect(d && strstr(d, "h1        = 6e-08 m"), "deck.ini: %s", d);
  free(d);
  /* a new run on it: needs --force, cleans up, ends complete */
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("run", old, "-o", out, "-q")), 2);
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("run", old, "-o", out, "--force", "-q")), 0);
  cr_expect_str_eq(status_of(out), "ok");
  cr_expect_eq(check_complete(out, 256), 3);
  expect_no_tmp(out);
  free(prof);
  free(ser);
  free(ini);
  free(so);
  free(se);
  rm_tree(tmp);
  free(old);
  free(deck);
  free(out);
  free(tmp);
}

/* Reproduction 5: `softlevel run D | head -2`.  Here stdout is a pipe whose
 * reader is gone before the first row: every table write fails (EPIPE,
 * SIGPIPE ignored), the run still completes every output time, and the
 * lost table is an error at the end: exit 1 and a message. */
Test(cli, closed_stdout_pipe_keeps_results_and_exits_1)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "d.deck"), *out = join(tmp, "out"), *se = join(tmp, "se.txt");
  small_deck(deck, "[time]\noutputs = 1 s, 10 s, 100 s\n");
  int fds[2];
  cr_assert_eq(pipe(fds), 0);
  close(fds[0]);
  pid_t pid = spawn_ex(NULL, fds[1], NULL, se, 0, ARGS("run", deck, "-o", out));
  close(fds[1]);
  int rc = wait_bin(pid);
  char *err = slurp(se);
  cr_expect_eq(rc, 1, "exit %d (stderr: %s)", rc, err);
  cr_expect(strstr(err, "cannot write to standard output"), "stderr: %s", err);
  cr_expect_str_eq(status_of(out), "ok");
  cr_expect_eq(check_complete(out, 256), 4);
  expect_no_tmp(out);
  free(err);
  rm_tree(tmp);
  free(deck);
  free(out);
  free(se);
  free(tmp);
}

/* Reproduction 4, without root: RLIMIT_FSIZE makes profiles.csv unable to
 * grow past 3.5 snapshots (as a full disk would; SIGXFSZ is ignored by
 * softlevel, so the write fails with EFBIG).  Exit 1; the 3 complete output
 * times are kept; summary.json says "failed" and why.  (A real full tmpfs:
 * tests/stress/output.sh.) */
Test(cli, file_size_limit_keeps_completed_outputs_and_says_failed)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "d.deck"), *out = join(tmp, "out"), *ref = join(tmp, "ref");
  char *so = join(tmp, "so.txt"), *se = join(tmp, "se.txt");
  /* rtol given (auto is 1e-3 on 256 cells): the resumed run agrees to it */
  small_deck(deck, "[time]\nfirst = 1 s\nlast = 1e5 s\ncount = 6\n[solver]\nrtol = 1e-6\n");
  /* the size of one snapshot, from a complete run */
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", ref, "-q")), 0);
  char *rp = join(ref, "profiles.csv");
  struct stat st;
  cr_assert_eq(stat(rp, &st), 0);
  long per = (st.st_size - 30) / 7;
  pid_t pid = spawn_ex(NULL, -1, so, se, 30 + (long)(3.5 * (double)per),
                       ARGS("run", deck, "-o", out, "-q"));
  int rc = wait_bin(pid);
  char *err = slurp(se);
  cr_expect_eq(rc, 1, "exit %d (stderr: %s)", rc, err);
  cr_expect(strstr(err, "profiles.csv") && strstr(err, "File too large"), "stderr: %s", err);
  cr_expect_str_eq(status_of(out), "failed");
  char *sj = join(out, "summary.json"), *s = slurp(sj);
  cr_expect(s && strstr(s, "File too large") && strstr(s, "the 3 output times"), "%s", s);
  cr_expect_eq(check_complete(out, 256), 3);
  expect_no_tmp(out);
  /* issue 9: a failed run is resumed once the limit is gone */
  char *o = NULL, *e = NULL;
  rc = run_bin(tmp, &o, &e, ARGS("run", deck, "-o", out, "--resume"));
  cr_expect_eq(rc, 0, "resume: exit %d (stderr: %s)", rc, e);
  cr_expect(strstr(o, "resuming") && strstr(o, "from t = 10 s"), "stdout: %s", o);
  free(o);
  free(e);
  cr_expect_str_eq(status_of(out), "ok");
  cr_expect_eq(check_complete(out, 256), 7);
  expect_no_tmp(out);
  rc = compare_bin(tmp, &o, &e, ARGS("compare", ref, out, "--tol", "1e-5"));
  cr_expect_eq(rc, 0, "exit %d: %s%s", rc, o, e);
  free(o);
  free(e);
  free(s);
  free(sj);
  free(err);
  free(rp);
  rm_tree(tmp);
  free(deck);
  free(out);
  free(ref);
  free(so);
  free(se);
  free(tmp);
}

/* Reproduction 3: links planted in DIR where 0.1.0 put its temporary files,
 * one to a file outside, one dangling: neither is written through. */
Test(cli, planted_symbolic_links_are_not_followed)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "d.deck"), *out = join(tmp, "out"), *victim = join(tmp, "victim");
  char *nowhere = join(tmp, "nowhere");
  small_deck(deck, "[time]\noutputs = 1 s\n");
  cr_assert_eq(mkdir(out, 0755), 0);
  write_file(victim, "precious 2.385\n");
  char *l1 = join(out, "profiles.csv.tmp"), *l2 = join(out, "series.csv.tmp");
  cr_assert_eq(symlink(victim, l1), 0);
  cr_assert_eq(symlink(nowhere, l2), 0);
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", out, "--force", "-q")), 0);
  char *v = slurp(victim);
  cr_expect_str_eq(v, "precious 2.385\n");
  free(v);
  cr_expect(!path_exists(nowhere), "a file was created through a dangling link");
  char *prof = join(out, "profiles.csv");
  struct stat st;
  cr_expect(lstat(prof, &st) == 0 && S_ISREG(st.st_mode), "profiles.csv is not a regular file");
  cr_expect_eq(check_complete(out, 256), 2);
  free(prof);
  free(l1);
  free(l2);
  rm_tree(tmp);
  free(deck);
  free(out);
  free(victim);
  free(nowhere);
  free(tmp);
}

/* Reproduction 6: decks named ..deck, ...deck and .deck, run without -o in a
 * fresh directory, write into new subdirectories of output/, never into
 * output/ itself or the current directory. */
Test(cli, default_output_names_stay_below_output)
{
  char *tmp = make_tmpdir();
  const char *names[] = {"..deck", "...deck", ".deck"};
  const char *dirs[] = {"output/_", "output/__", "output/_deck"};
  for (int i = 0; i < 3; i++) {
    char *deck = join(tmp, names[i]);
    small_deck(deck, "[time]\noutputs = 1 s\n");
    free(deck);
    char *so = join(tmp, "so.txt"), *se = join(tmp, "se.txt");
    int rc = wait_bin(spawn_ex(tmp, -1, so, se, 0, ARGS("run", names[i], "--force", "-q")));
    char *err = slurp(se);
    cr_expect_eq(rc, 0, "%s: exit %d (stderr: %s)", names[i], rc, err);
    free(err);
    unlink(so);
    unlink(se);
    free(so);
    free(se);
    char *d = join(tmp, dirs[i]);
    cr_expect_str_eq(status_of(d), "ok", "%s: no result in %s", names[i], dirs[i]);
    free(d);
  }
  /* output/ holds the three directories only; the current directory no result file */
  char *o = join(tmp, "output");
  DIR *dp = opendir(o);
  cr_assert(dp);
  struct dirent *e;
  int n = 0;
  while ((e = readdir(dp))) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    char *p = join(o, e->d_name);
    struct stat st;
    cr_expect(lstat(p, &st) == 0 && S_ISDIR(st.st_mode), "output/%s is not a directory", e->d_name);
    free(p);
    n++;
  }
  closedir(dp);
  cr_expect_eq(n, 3);
  char *here = join(tmp, "profiles.csv"), *here2 = join(o, "profiles.csv");
  cr_expect(!path_exists(here) && !path_exists(here2));
  free(here);
  free(here2);
  free(o);
  rm_tree(tmp);
  free(tmp);
}

/* Reproduction 7: a deck path with an escape sequence, a newline and a byte
 * that is not UTF-8.  Printed (check, warnings, errors) it is escaped: no
 * raw control byte reaches the terminal and no line is forged;
 * summary.json is valid UTF-8 JSON; the deck.ini written loads again. */
Test(cli, odd_path_bytes_are_escaped_and_deck_ini_reloads)
{
  char *tmp = make_tmpdir();
  char *sub = join(tmp, "d\x1b[31m\nstatus: ok\xff");
  cr_assert_eq(mkdir(sub, 0755), 0);
  char *deck = join(sub, "s.deck"), *out = join(tmp, "out"), *out2 = join(tmp, "out2");
  /* a short domain: the run warns, naming the deck */
  write_file(deck, "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
                   "[substrate]\ntype = elastic\nmu = 25 kPa\ns0 = 2 um\n[grid]\n"
                   "xmin = -5 um\nxmax = 5 um\ncells = 128\n[time]\noutputs = 1 s\n");
  char *o = NULL, *e = NULL;
  cr_expect_eq(run_bin(tmp, &o, &e, ARGS("check", deck)), 0, "stderr: %s", e);
  char want[4400];
  snprintf(want, sizeof want, "deck %s/d\\x1B[31m\\x0Astatus: ok\\xFF/s.deck: effective", tmp);
  cr_expect(!strncmp(o, want, strlen(want)), "check's first line: %s", o);
  cr_expect(!strchr(o, '\x1b') && !strchr(o, '\xff'), "raw bytes in check's output");
  free(o);
  free(e);
  cr_expect_eq(run_bin(tmp, NULL, &e, ARGS("run", deck, "-o", out, "-q")), 0, "stderr: %s", e);
  cr_expect(strstr(e, "warning:") && !strchr(e, '\x1b') && !strchr(e, '\xff'), "stderr: %s", e);
  for (const char *c = e; *c; c++)
    if (*c == '\n') cr_expect(!strncmp(c + 1, "warning:", 8) || !c[1], "a forged line: %s", e);
  free(e);
  char *sj = join(out, "summary.json"), *s = slurp(sj);
  cr_assert(s);
  /* only ASCII, and U+FFFD (EF BF BD) where the 0xFF byte was; ESC and the
   * newline are JSON escapes */
  for (size_t i = 0; s[i]; i++) {
    unsigned char b = (unsigned char)s[i];
    if (b >= 0x80) {
      cr_assert(!memcmp(s + i, "\xef\xbf\xbd", 3), "byte 0x%02X at %zu in summary.json", b, i);
      i += 2;
    } else {
      cr_assert(b >= 0x20 || b == '\t' || b == '\n', "raw control 0x%02X in summary.json", b);
    }
  }
  cr_expect(strstr(s, "\\u001b[31m\\nstatus: ok\xef\xbf\xbd/s.deck"), "%s", s);
  cr_expect(strstr(s, "\"deck_hex\":"), "%s", s);
  free(s);
  free(sj);
  /* run DIR/deck.ini works */
  char *ini = join(out, "deck.ini");
  cr_expect_eq(run_bin(tmp, NULL, &e, ARGS("run", ini, "-o", out2, "-q")), 0, "stderr: %s", e);
  free(e);
  /* an error naming such a path */
  char *bad = join(tmp, "\x1b[2Jnope.deck");
  cr_expect_eq(run_bin(tmp, NULL, &e, ARGS("check", bad)), 2);
  cr_expect(strstr(e, "\\x1B[2Jnope.deck") && !strchr(e, '\x1b'), "stderr: %s", e);
  free(e);
  free(bad);
  free(ini);
  rm_tree(tmp);
  free(sub);
  free(deck);
  free(out);
  free(out2);
  free(tmp);
}

/* Reproduction 8: stdout on /dev/full.  check, run (its table) and --help
 * exit 1, compare 2 (its 1 is "over tolerance"); run's results are complete
 * all the same; run -q writes nothing to stdout and is fine. */
Test(cli, full_stdout_is_an_error)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "d.deck"), *a = join(tmp, "a"), *b = join(tmp, "b");
  char *se = join(tmp, "se.txt");
  small_deck(deck, "[time]\noutputs = 1 s\n");
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", a, "-q")), 0);
  struct {
    int want;
    const char *const *args;
  } c[] = {
      {1, ARGS("check", deck)},   {1, ARGS("run", deck, "-o", b)},
      {2, ARGS("compare", a, b)}, {1, ARGS("--help")},
      {1, ARGS("--version")},     {0, ARGS("run", deck, "-o", b, "--force", "-q")},
  };
  for (size_t i = 0; i < sizeof c / sizeof *c; i++) {
    int rc = wait_bin(spawn_ex(NULL, -1, "/dev/full", se, 0, c[i].args));
    char *err = slurp(se);
    cr_expect_eq(rc, c[i].want, "%s %s: exit %d, want %d (stderr: %s)", c[i].args[0],
                 c[i].args[1] ? c[i].args[1] : "", rc, c[i].want, err);
    if (c[i].want) cr_expect(strstr(err, "cannot write to standard output"), "stderr: %s", err);
    free(err);
    if (i == 1) {
      cr_expect_str_eq(status_of(b), "ok");
      cr_expect_eq(check_complete(b, 256), 2);
    }
  }
  rm_tree(tmp);
  free(deck);
  free(a);
  free(b);
  free(se);
  free(tmp);
}

/* ------------------------------------------------------------- --resume */

/* The deck of the resume tests: 4096 cells, outputs 1e-3 s .. 1e4 s (under
 * a second here), rtol 1e-6. */
static void resume_deck(const char *path)
{
  write_file(path, "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
                   "[substrate]\ntype = elastic\nmu = 25 kPa\ns0 = 2 um\n[grid]\n"
                   "cells = 4096\n[time]\nfirst = 1e-3 s\nlast = 1e4 s\ncount = 8\n"
                   "[solver]\nrtol = 1e-6\n");
}

/* Wait until the temporary series.csv of dir has at least lines lines
 * (header included), the process pid still running. */
static void wait_tmp_series(const char *dir, long lines, pid_t pid)
{
  struct timespec pause = {0, 5 * 1000 * 1000};
  for (int i = 0; i < 24000; i++) {
    if (tmp_lines(dir, "series.csv") >= lines) return;
    int st;
    cr_assert_eq(waitpid(pid, &st, WNOHANG), 0, "the run ended before it could be stopped");
    nanosleep(&pause, NULL);
  }
  cr_assert(0, "no output after 120 s");
}

/* Issue 9: SIGINT after the second output time, then a resume killed with
 * kill -9 (the interrupted result stays whole, beside stale temporary
 * files), then a resume to the end: the same files as an uninterrupted run
 * (compare to 1e-5 h2), the kept output times byte for byte, no duplicated
 * row, deck.ini untouched; a resume of the finished run does nothing. */
Test(cli, resume_after_sigint_and_kill9_matches_the_uninterrupted_run, .timeout = 240)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "r.deck"), *ref = join(tmp, "ref"), *out = join(tmp, "out");
  resume_deck(deck);
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", ref, "-q")), 0);
  char *so = join(tmp, "so.txt"), *se = join(tmp, "se.txt");
  pid_t pid = spawn_bin(so, se, ARGS("run", deck, "-o", out, "-q"));
  wait_tmp_series(out, 3, pid); /* t = 0 and 1e-3 s */
  cr_assert_eq(kill(pid, SIGINT), 0);
  cr_assert_eq(wait_bin(pid), 130);
  cr_assert_str_eq(status_of(out), "interrupted");
  long kept = check_complete(out, 4096);
  cr_assert(kept >= 2 && kept < 9, "%ld output times kept", kept);
  cr_log_info("resume test: %ld output times kept after SIGINT", kept);
  char *pf = join(out, "profiles.csv"), *sf = join(out, "series.csv"), *di = join(out, "deck.ini");
  char *sj = join(out, "summary.json");
  char *prof0 = slurp(pf), *ser0 = slurp(sf), *deck0 = slurp(di), *sum0 = slurp(sj);
  cr_assert(prof0 && ser0 && deck0 && sum0);

  /* kill -9 in the middle of a resume: the interrupted result stands */
  if (kept < 8) {
    pid = spawn_bin(so, se, ARGS("run", deck, "-o", out, "--resume", "-q"));
    wait_tmp_series(out, kept + 2, pid); /* the copy and one new output time */
    cr_log_info("resume test: kill -9 with %ld series lines in the resume's file",
                tmp_lines(out, "series.csv"));
    cr_assert_eq(kill(pid, SIGKILL), 0);
    cr_expect_eq(wait_bin(pid), 128 + SIGKILL);
    char *p1 = slurp(pf), *s1 = slurp(sf), *j1 = slurp(sj);
    cr_expect_str_eq(status_of(out), "interrupted");
    cr_expect(p1 && !strcmp(p1, prof0), "profiles.csv changed by a killed resume");
    cr_expect(s1 && !strcmp(s1, ser0), "series.csv changed by a killed resume");
    cr_expect(j1 && !strcmp(j1, sum0), "summary.json changed by a killed resume");
    cr_expect_eq(check_complete(out, 4096), kept);
    free(p1);
    free(s1);
    free(j1);
  }

  char *o = NULL, *e = NULL;
  int rc = run_bin(tmp, &o, &e, ARGS("run", deck, "-o", out, "--resume"));
  cr_expect_eq(rc, 0, "resume: exit %d (stderr: %s)", rc, e);
  cr_expect(strstr(o, "resuming") && strstr(o, out), "stdout: %s", o);
  free(o);
  free(e);
  cr_expect_str_eq(status_of(out), "ok");
  cr_expect_eq(check_complete(out, 4096), 9, "every output time once");
  char *rpf = join(ref, "profiles.csv");
  cr_expect_eq(count_lines(pf), count_lines(rpf));
  free(rpf);
  expect_no_tmp(out);
  char *prof1 = slurp(pf), *ser1 = slurp(sf), *deck1 = slurp(di);
  cr_expect(!strncmp(prof1, prof0, strlen(prof0)), "the kept output times were rewritten");
  cr_expect(!strncmp(ser1, ser0, strlen(ser0)), "the kept series rows were rewritten");
  cr_expect_str_eq(deck1, deck0);
  char *co = NULL, *ce = NULL;
  rc = compare_bin(tmp, &co, &ce, ARGS("compare", ref, out, "--tol", "1e-5"));
  cr_expect_eq(rc, 0, "resumed vs uninterrupted: exit %d\n%s%s", rc, co, ce);
  free(co);
  free(ce);

  /* nothing left to do: said, exit 0, nothing touched */
  struct stat a, b;
  cr_assert_eq(stat(pf, &a), 0);
  rc = run_bin(tmp, &o, NULL, ARGS("run", deck, "-o", out, "--resume"));
  cr_expect_eq(rc, 0);
  cr_expect(strstr(o, "nothing to resume"), "stdout: %s", o);
  free(o);
  cr_assert_eq(stat(pf, &b), 0);
  cr_expect(a.st_ino == b.st_ino && a.st_mtime == b.st_mtime, "profiles.csv rewritten");

  free(prof0);
  free(ser0);
  free(deck0);
  free(sum0);
  free(prof1);
  free(ser1);
  free(deck1);
  free(pf);
  free(sf);
  free(di);
  free(sj);
  free(so);
  free(se);
  rm_tree(tmp);
  free(deck);
  free(ref);
  free(out);
  free(tmp);
}

/* --resume refuses, with exit 2 and nothing touched: another deck (the
 * first differing key named with both values), --force beside it, a
 * directory that does not exist (not created), a killed run ("running"),
 * and `linear`. */
Test(cli, resume_refusals_exit_2_and_touch_nothing)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "s.deck"), *other = join(tmp, "o.deck"), *out = join(tmp, "out");
  small_deck(deck, "[time]\noutputs = 1 s, 10 s\n[solver]\nrtol = 1e-6\n");
  /* epslin: a resume may change rtol and max_steps (issue 21.13), not it */
  small_deck(other, "[time]\noutputs = 1 s, 10 s\n[solver]\nrtol = 1e-6\nepslin = 0.05\n");
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", out, "-q")), 0);
  char *sj = join(out, "summary.json"), *pf = join(out, "profiles.csv");
  char *s0 = slurp(sj), *p0 = slurp(pf);
  char *e = NULL;
  /* a finished run of another deck is not "nothing to do" */
  cr_expect_eq(run_bin(tmp, NULL, &e, ARGS("run", other, "-o", out, "--resume", "-q")), 2);
  cr_expect(strstr(e, "[solver] epslin") && strstr(e, "0.01") && strstr(e, "0.05") &&
                strstr(e, out),
            "stderr: %s", e);
  free(e);
  /* an interrupted one: the same */
  char *text = slurp(sj);
  char *k = strstr(text, "\"status\":\t\"ok\"");
  cr_assert(k);
  char *edited = malloc(strlen(text) + 16);
  sprintf(edited, "%.*s\"status\":\t\"interrupted\"%s", (int)(k - text), text,
          k + strlen("\"status\":\t\"ok\""));
  write_file(sj, edited);
  free(s0);
  s0 = slurp(sj);
  cr_expect_eq(run_bin(tmp, NULL, &e, ARGS("run", other, "-o", out, "--resume", "-q")), 2);
  cr_expect(strstr(e, "[solver] epslin"), "stderr: %s", e);
  free(e);
  cr_expect_eq(run_bin(tmp, NULL, &e, ARGS("run", deck, "-o", out, "--resume", "--force")), 2);
  cr_expect(strstr(e, "choose one"), "stderr: %s", e);
  free(e);
  char *none = join(tmp, "none");
  cr_expect_eq(run_bin(tmp, NULL, &e, ARGS("run", deck, "-o", none, "--resume")), 2);
  cr_expect(strstr(e, "nothing to resume"), "stderr: %s", e);
  cr_expect(!path_exists(none), "--resume created %s", none);
  free(e);
  cr_expect_eq(run_bin(tmp, NULL, &e, ARGS("linear", deck, "-o", out, "--resume")), 2);
  cr_expect(strstr(e, "unknown option '--resume'"), "stderr: %s", e);
  free(e);
  char *s1 = slurp(sj), *p1 = slurp(pf);
  cr_expect_str_eq(s1, s0);
  cr_expect_str_eq(p1, p0);
  free(s1);
  free(p1);
  /* a killed run: nothing complete to resume from */
  k = strstr(text, "\"status\":\t\"ok\"");
  sprintf(edited, "%.*s\"status\":\t\"running\"%s", (int)(k - text), text,
          k + strlen("\"status\":\t\"ok\""));
  write_file(sj, edited);
  cr_expect_eq(run_bin(tmp, NULL, &e, ARGS("run", deck, "-o", out, "--resume")), 2);
  cr_expect(strstr(e, "running") && strstr(e, "--force"), "stderr: %s", e);
  free(e);
  p1 = slurp(pf);
  cr_expect_str_eq(p1, p0);
  free(p1);
  free(text);
  free(edited);
  free(none);
  free(s0);
  free(p0);
  free(sj);
  free(pf);
  rm_tree(tmp);
  free(deck);
  free(other);
  free(out);
  free(tmp);
}

/* ------------------------------------------ issue 21: restart and resume */

/* The four files of a result, concatenated (malloc'ed; NULL if one is missing). */
static char *result_files(const char *dir)
{
  const char *names[] = {"profiles.csv", "series.csv", "summary.json", "deck.ini"};
  size_t len = 0;
  char *all = NULL;
  for (int i = 0; i < 4; i++) {
    char *p = join(dir, names[i]), *t = slurp(p);
    free(p);
    if (!t) {
      free(all);
      return NULL;
    }
    size_t k = strlen(t);
    all = realloc(all, len + k + 1);
    cr_assert(all);
    memcpy(all + len, t, k + 1);
    len += k;
    free(t);
  }
  return all;
}

/* Make dir look like a run stopped after its first keep output times (t = 0
 * included): profiles.csv and series.csv cut at that block boundary (no dense
 * series), summary.json's status replaced by status. */
static void cut_result(const char *dir, long cells, long keep, const char *status)
{
  char *pf = join(dir, "profiles.csv"), *sf = join(dir, "series.csv"),
       *sj = join(dir, "summary.json");
  char *p = slurp(pf), *s = slurp(sf), *j = slurp(sj);
  cr_assert(p && s && j);
  /* the header, then keep blocks of cells rows, two empty lines between */
  char *q = strchr(p, '\n') + 1;
  for (long b = 0; b < keep; b++) {
    if (b) q += 2;
    for (long i = 0; i < cells; i++) q = strchr(q, '\n') + 1;
  }
  *q = '\0';
  write_file(pf, p);
  q = s;
  for (long b = 0; b <= keep; b++) q = strchr(q, '\n') + 1;
  *q = '\0';
  write_file(sf, s);
  if (status) {
    char *k = strstr(j, "\"status\":\t\"ok\"");
    cr_assert(k, "%s: not ok", sj);
    char *e = malloc(strlen(j) + 32);
    sprintf(e, "%.*s\"status\":\t\"%s\"%s", (int)(k - j), j, status,
            k + strlen("\"status\":\t\"ok\""));
    write_file(sj, e);
    free(e);
  }
  free(p);
  free(s);
  free(j);
  free(pf);
  free(sf);
  free(sj);
}

/* small_deck plus an [initial] restart from from (a [time] and [solver] body first). */
static void restart_deck(const char *path, const char *time_and_solver, const char *from,
                         const char *from_time)
{
  char body[1536];
  snprintf(body, sizeof body, "%s[initial]\nshape = restart\nfrom = %s\n%s%s%s", time_and_solver,
           from, from_time ? "from_time = " : "", from_time ? from_time : "",
           from_time ? "\n" : "");
  small_deck(path, body);
}

#define T3 "[time]\noutputs = 1 s, 10 s, 100 s\n[solver]\nrtol = 1e-6\n"
#define T4 "[time]\noutputs = 1 s, 10 s, 100 s, 1000 s\n[solver]\nrtol = 1e-6\n"

/* Issue 21.2: `run DECK -o self --force` with [initial] from = self used to
 * clear self before reading it and then fail.  Refused with exit 2 before
 * anything is touched: by the same name, through a symbolic link, and by
 * another spelling; self stays byte for byte.  A restart into another
 * directory still works. */
Test(cli, restart_into_its_own_source_is_refused_and_the_source_kept, .timeout = 120)
{
  char *tmp = make_tmpdir();
  char *base = join(tmp, "b.deck"), *self = join(tmp, "self"), *link = join(tmp, "link");
  char *deck = join(tmp, "r.deck"), *other = join(tmp, "other");
  small_deck(base, T3);
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", base, "-o", self, "-q")), 0);
  cr_assert_eq(symlink(self, link), 0);
  char *before = result_files(self);
  cr_assert(before);
  char spelled[4200];
  snprintf(spelled, sizeof spelled, "%s/./", self);
  const char *froms[] = {self, link, spelled};
  const char *outs[] = {self, self, link};
  for (int i = 0; i < 3; i++) {
    restart_deck(deck, T4, froms[i], NULL);
    char *e = NULL;
    int rc = run_bin(tmp, NULL, &e, ARGS("run", deck, "-o", outs[i], "--force", "-q"));
    cr_expect_eq(rc, 2, "from %s -o %s: exit %d (stderr: %s)", froms[i], outs[i], rc, e);
    cr_expect(strstr(e, "output directory") && strstr(e, "[initial] from"), "stderr: %s", e);
    free(e);
    char *after = result_files(self);
    cr_expect(after && !strcmp(after, before), "from %s -o %s: the source was changed", froms[i],
              outs[i]);
    free(after);
    cr_expect_str_eq(status_of(self), "ok");
  }
  /* linear reads its start the same way */
  restart_deck(deck, T4, self, NULL);
  cr_expect_eq(run_bin(tmp, NULL, NULL, ARGS("linear", deck, "-o", self, "--force", "-q")), 2);
  char *after = result_files(self);
  cr_expect(after && !strcmp(after, before), "linear: the source was changed");
  free(after);
  char *e = NULL;
  int rc = run_bin(tmp, NULL, &e, ARGS("run", deck, "-o", other, "-q"));
  cr_expect_eq(rc, 0, "a restart into another directory: exit %d (%s)", rc, e);
  free(e);
  cr_expect_str_eq(status_of(other), "ok");
  cr_expect_eq(check_complete(other, 256), 2, "the 100 s start and 1000 s");
  free(before);
  rm_tree(tmp);
  free(base);
  free(self);
  free(link);
  free(deck);
  free(other);
  free(tmp);
}

/* Issue 21.7: a failed `linear` result is not continued by `run --resume`
 * (it was, with the nonlinear solver, and labelled "ok"): exit 2, the
 * command named, nothing touched. */
Test(cli, resume_refuses_a_result_of_another_command)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "l.deck"), *out = join(tmp, "out");
  /* the linear model's physics, so that only the command tells them apart */
  small_deck(deck, T3 "[model]\nmobility = linear\ndrag = linear\n");
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("linear", deck, "-o", out, "-q")), 0);
  cut_result(out, 256, 2, "failed");
  char *before = result_files(out);
  char *e = NULL;
  int rc = run_bin(tmp, NULL, &e, ARGS("run", deck, "-o", out, "--resume", "-q"));
  cr_expect_eq(rc, 2, "exit %d (stderr: %s)", rc, e);
  cr_expect(strstr(e, "linear") && strstr(e, "run"), "stderr: %s", e);
  free(e);
  char *after = result_files(out);
  cr_expect(after && !strcmp(after, before), "the linear result was changed");
  cr_expect_str_eq(status_of(out), "failed");
  expect_no_tmp(out);
  free(after);
  free(before);
  rm_tree(tmp);
  free(deck);
  free(out);
  free(tmp);
}

/* Issue 21.6: an interrupted [solver] accuracy run resumes with its own deck
 * (the comparison tripped over deck.ini's "# chosen for [solver] accuracy"
 * comment: "cells differs: 930 ... 930"), and ends as the uninterrupted run. */
Test(cli, resume_of_an_interrupted_accuracy_run, .timeout = 120)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "a.deck"), *ref = join(tmp, "ref"), *out = join(tmp, "out");
  write_file(deck, "[film]\nh1 = 120 nm\nh2 = 120 nm\ngamma = 30 mN/m\neta = 2.5e6 Pa s\n"
                   "[substrate]\ntype = elastic\nmu = 25 kPa\ns0 = 2 um\n"
                   "[grid]\nxmin = -10 um\nxmax = 10 um\n"
                   "[time]\noutputs = 10 s, 100 s, 1000 s\n[solver]\naccuracy = 1e-2\n");
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", ref, "-q")), 0);
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", out, "-q")), 0);
  char *sj = join(ref, "summary.json"), *s = slurp(sj);
  const char *c = strstr(s, "\"cells\":\t");
  cr_assert(c, "%s", s);
  long cells = strtol(c + strlen("\"cells\":\t"), NULL, 10);
  cut_result(out, cells, 2, "interrupted");
  char *o = NULL, *e = NULL;
  int rc = run_bin(tmp, &o, &e, ARGS("run", deck, "-o", out, "--resume"));
  cr_expect_eq(rc, 0, "resume: exit %d (stderr: %s)", rc, e);
  cr_expect(strstr(o, "resuming") && strstr(o, "from t = 10 s"), "stdout: %s", o);
  free(o);
  free(e);
  cr_expect_str_eq(status_of(out), "ok");
  cr_expect_eq(check_complete(out, cells), 4);
  /* a resume restarts CVODE at 10 s: they differ by the time error, within
   * its share of the accuracy asked for (the plan's budget: 1.5e-3 of 1e-2 h2) */
  rc = compare_bin(tmp, &o, &e, ARGS("compare", ref, out, "--tol", "1e-3"));
  cr_expect_eq(rc, 0, "resumed vs uninterrupted: exit %d\n%s%s", rc, o, e);
  free(o);
  free(e);
  free(s);
  free(sj);
  rm_tree(tmp);
  free(deck);
  free(ref);
  free(out);
  free(tmp);
}

/* Issue 21.13: --resume after a solver failure takes the fix its message
 * suggests (a larger max_steps, another rtol), says which keys changed and
 * writes them to deck.ini; any other change is still refused; the message
 * of the failure says so. */
Test(cli, resume_after_a_failure_takes_max_steps_and_rtol, .timeout = 120)
{
  char *tmp = make_tmpdir();
  char *deck = join(tmp, "f.deck"), *out = join(tmp, "out"), *ref = join(tmp, "ref");
  small_deck(deck, "[time]\nfirst = 1e-3 s\nlast = 1e3 s\ncount = 7\n"
                   "[solver]\nrtol = 1e-7\nmax_steps = 10\n");
  char *e = NULL;
  cr_assert_eq(run_bin(tmp, NULL, &e, ARGS("run", deck, "-o", out, "-q")), 3, "%s", e);
  cr_expect(strstr(e, "--resume") && strstr(e, "max_steps"), "stderr: %s", e);
  free(e);
  char *before = result_files(out);
  /* another key: refused as before, and the message names what may change */
  int rc = run_bin(tmp, NULL, &e,
                   ARGS("run", deck, "-o", out, "--resume", "-q", "--set",
                        "solver.max_steps=100000", "--set", "solver.epslin=0.05"));
  cr_expect_eq(rc, 2, "exit %d (%s)", rc, e);
  cr_expect(strstr(e, "[solver] epslin") && strstr(e, "max_steps") && strstr(e, "rtol"),
            "stderr: %s", e);
  free(e);
  char *after = result_files(out);
  cr_expect(after && !strcmp(after, before), "a refused resume changed the result");
  free(after);
  char *o = NULL;
  rc = run_bin(tmp, &o, &e,
               ARGS("run", deck, "-o", out, "--resume", "--set", "solver.max_steps=100000", "--set",
                    "solver.rtol=1e-6"));
  cr_expect_eq(rc, 0, "exit %d (%s)", rc, e);
  cr_expect(strstr(e, "max_steps") && strstr(e, "rtol"), "the change is not said: %s", e);
  free(o);
  free(e);
  cr_expect_str_eq(status_of(out), "ok");
  cr_expect_eq(check_complete(out, 256), 8);
  char *di = join(out, "deck.ini"), *d = slurp(di);
  cr_expect(d && strstr(d, "max_steps = 100000") && strstr(d, "rtol      = 1e-06"), "%s", d);
  free(d);
  /* and the result is that deck's: resuming it again is nothing to do */
  rc = run_bin(tmp, &o, &e,
               ARGS("run", deck, "-o", out, "--resume", "--set", "solver.max_steps=100000", "--set",
                    "solver.rtol=1e-6"));
  cr_expect_eq(rc, 0, "exit %d (%s)", rc, e);
  cr_expect(strstr(o, "nothing to resume"), "stdout: %s", o);
  free(o);
  free(e);
  free(di);
  free(before);
  rm_tree(tmp);
  free(deck);
  free(out);
  free(ref);
  free(tmp);
}

/* Issue 21.13: a resumed run of a restart continues from its own files; its
 * restart source may be gone. */
Test(cli, resume_of_a_restart_needs_no_source, .timeout = 120)
{
  char *tmp = make_tmpdir();
  char *base = join(tmp, "b.deck"), *src = join(tmp, "src"), *deck = join(tmp, "r.deck");
  char *ref = join(tmp, "ref"), *out = join(tmp, "out");
  small_deck(base, "[time]\noutputs = 1 s, 10 s\n[solver]\nrtol = 1e-6\n");
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", base, "-o", src, "-q")), 0);
  restart_deck(deck, T4, src, NULL);
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", ref, "-q")), 0);
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", deck, "-o", out, "-q")), 0);
  cut_result(out, 256, 2, "interrupted"); /* 10 s and 100 s */
  rm_tree(src);
  char *o = NULL, *e = NULL;
  int rc = run_bin(tmp, &o, &e, ARGS("run", deck, "-o", out, "--resume"));
  cr_expect_eq(rc, 0, "exit %d (stderr: %s)", rc, e);
  cr_expect(strstr(o, "from t = 100 s"), "stdout: %s", o);
  free(o);
  free(e);
  cr_expect_str_eq(status_of(out), "ok");
  cr_expect_eq(check_complete(out, 256), 3, "10 s (the start), 100 s and 1000 s");
  rc = compare_bin(tmp, &o, &e, ARGS("compare", ref, out, "--tol", "1e-5"));
  cr_expect_eq(rc, 0, "resumed vs uninterrupted: exit %d\n%s%s", rc, o, e);
  free(o);
  free(e);
  rm_tree(tmp);
  free(base);
  free(src);
  free(deck);
  free(ref);
  free(out);
  free(tmp);
}

/* Issue 21.11: a restart source that is not whole (profiles.csv and
 * series.csv cut at a block boundary while summary.json says ok, up to
 * 100 s) is refused by the rules of compare, not started at its last
 * surviving block; so is a from_time it lacks. */
Test(cli, restart_from_a_cut_result_is_refused, .timeout = 120)
{
  char *tmp = make_tmpdir();
  char *base = join(tmp, "b.deck"), *src = join(tmp, "src"), *deck = join(tmp, "r.deck");
  char *out = join(tmp, "out");
  small_deck(base, T3);
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", base, "-o", src, "-q")), 0);
  cut_result(src, 256, 3, NULL); /* t = 0, 1 s, 10 s; summary.json: ok */
  const char *times[] = {NULL, "100 s", "10 s"};
  for (int i = 0; i < 3; i++) {
    restart_deck(deck, T4, src, times[i]);
    char *e = NULL;
    int rc = run_bin(tmp, NULL, &e, ARGS("run", deck, "-o", out, "-q"));
    cr_expect_eq(rc, 2, "from_time %s: exit %d (stderr: %s)", times[i] ? times[i] : "(last)", rc,
                 e);
    cr_expect(strstr(e, "summary.json") && strstr(e, "profiles.csv"), "stderr: %s", e);
    free(e);
    cr_expect(!path_exists(out), "a refused restart created %s", out);
  }
  rm_tree(tmp);
  free(base);
  free(src);
  free(deck);
  free(out);
  free(tmp);
}

/* Issue 21.14: a restart at or after the deck's last output time computes
 * nothing: refused (exit 2, said); --estimate with a restart is refused with
 * the deck's own cell count (it named a pilot's) and no directory left. */
Test(cli, restart_with_nothing_to_compute_or_estimate_is_refused, .timeout = 120)
{
  char *tmp = make_tmpdir();
  char *base = join(tmp, "b.deck"), *src = join(tmp, "src"), *deck = join(tmp, "r.deck");
  char *out = join(tmp, "new/out"), *parent = join(tmp, "new");
  small_deck(base, T3);
  cr_assert_eq(run_bin(tmp, NULL, NULL, ARGS("run", base, "-o", src, "-q")), 0);
  char *e = NULL;
  restart_deck(deck, T3, src, NULL);
  int rc = run_bin(tmp, NULL, &e, ARGS("run", deck, "-o", out, "-q"));
  cr_expect_eq(rc, 2, "exit %d (stderr: %s)", rc, e);
  cr_expect(strstr(e, "nothing to compute") && strstr(e, "100 s"), "stderr: %s", e);
  free(e);
  cr_expect(!path_exists(parent), "a refused restart created %s", parent);
  restart_deck(deck, T4, src, NULL);
  rc = run_bin(tmp, NULL, &e, ARGS("run", deck, "-o", out, "--estimate", "-q"));
  cr_expect_eq(rc, 2, "exit %d (stderr: %s)", rc, e);
  cr_expect(strstr(e, "--estimate") && strstr(e, "restart") && strstr(e, "(256 cells)") &&
                !strstr(e, "has 32"),
            "stderr: %s", e);
  free(e);
  cr_expect(!path_exists(parent), "a refused --estimate left %s", parent);
  rm_tree(tmp);
  free(base);
  free(src);
  free(deck);
  free(out);
  free(parent);
  free(tmp);
}

/* make install: the binary, the examples with their data, the man page;
 * `softlevel run NAME` from another directory; `man -l` renders the page
 * (tests/install/install.sh). */
Test(cli, make_install_ships_examples_and_a_man_page, .timeout = 180)
{
  int st = system("sh tests/install/install.sh");
  cr_assert(WIFEXITED(st) && WEXITSTATUS(st) == 0, "tests/install/install.sh failed (status %d)",
            st);
}
