/*
 * test_sweep.c - `softlevel sweep` and `softlevel collect` end to end: runs
 * the scripts in tests/sweep/ (e2e.sh: bad sweep files, a 2 x 2 sweep on two
 * jobs through GNU parallel with one run interrupted mid-way and resumed,
 * sweep.csv against the same runs made one by one, a missing run listed;
 * kill.sh: a sweep killed or stopped; sbatch.sh: the Slurm script under
 * hostile names; input.sh: what a sweep refuses, records and prints).  Each script says what failed on stderr.  Run from the repository root; $SOFTLEVEL_BIN names
 * another binary (made absolute here: a sweep's jobs call an absolute path).
 */
#include <criterion/criterion.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>

/* Run tests/sweep/SCRIPT with the absolute path of the binary; 0 when it
 * passed.  No .timeout: Criterion 2.4 leaks a timer record (48 bytes,
 * LeakSanitizer in make sanitize) when two tests with timeouts overlap;
 * timeout(1) bounds the script instead. */
static int run_script(const char *script)
{
  const char *b = getenv("SOFTLEVEL_BIN");
  char bin[PATH_MAX];
  cr_assert(realpath(b && b[0] ? b : "bin/softlevel", bin),
            "bin/softlevel not built (run `make test` from the repo root)");
  char cmd[PATH_MAX + 128];
  snprintf(cmd, sizeof cmd, "timeout 240 bash tests/sweep/%s '%s'", script, bin);
  int st = system(cmd);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

Test(sweep, end_to_end_with_an_interrupted_run_resumed)
{
  int st = run_script("e2e.sh");
  cr_assert_eq(st, 0, "tests/sweep/e2e.sh failed (status %d)", st);
}

/* tests/sweep/kill.sh: kill -9 of the sweep (alone, and with its GNU
 * parallel) and SIGTERM, SIGINT, SIGHUP to it; the lock lives as long as
 * the runs, a stopped sweep exits 130 and --resume completes it. */
Test(sweep, killed_or_stopped_sweep_takes_its_runs_and_lock_along)
{
  int st = run_script("kill.sh");
  cr_assert_eq(st, 0, "tests/sweep/kill.sh failed (status %d)", st);
}

/* tests/sweep/sbatch.sh: sweep.sbatch with hostile directory and file names
 * (quoted for bash and for sbatch's directives, control characters
 * refused), run as a Slurm task: nothing planted runs. */
Test(sweep, sbatch_script_quotes_hostile_names)
{
  int st = run_script("sbatch.sh");
  cr_assert_eq(st, 0, "tests/sweep/sbatch.sh failed (status %d)", st);
}

/* tests/sweep/input.sh: sweep file syntax (';', repeated keys, a
 * directory), rtol = auto, every run's initial state checked first, --resume
 * by any spelling of the sweep file's path, collect's exit status, dry runs
 * checked like real ones, --jobs capped, control characters escaped. */
Test(sweep, sweep_files_initial_states_paths_and_messages)
{
  int st = run_script("input.sh");
  cr_assert_eq(st, 0, "tests/sweep/input.sh failed (status %d)", st);
}

/* make install puts the binary under $(DESTDIR)$(PREFIX)/bin, and a sweep
 * made by the installed binary has jobs calling that absolute path. */
Test(sweep, make_install_and_jobs_call_the_installed_binary)
{
  char tmpl[] = "/tmp/sl_test_install_XXXXXX";
  cr_assert(mkdtemp(tmpl));
  char cmd[1024];
  snprintf(cmd, sizeof cmd,
           "MAKEFLAGS= MFLAGS= make -s install DESTDIR=%s PREFIX=/opt/sl-test >/dev/null", tmpl);
  cr_assert_eq(system(cmd), 0, "%s", cmd);
  snprintf(cmd, sizeof cmd,
           "set -e; cd %s; b=$PWD/opt/sl-test/bin/softlevel; test -x $b;"
           " sed 's/^cells *=.*/cells = 64/' \"$OLDPWD/inputs/paper_fig5.deck\" > d.deck;"
           " printf '[sweep]\\nbase = d.deck\\nsubstrate.mu = 4.1 kPa\\n' > s.ini;"
           " $b sweep s.ini --dry-run > out.txt;"
           " grep -qF \"  '$b' run decks/0001.ini -o runs/0001 --force -q\" out.txt",
           tmpl);
  int st = system(cmd);
  cr_assert(WIFEXITED(st) && WEXITSTATUS(st) == 0, "installed binary / dry run: %d", st);
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmpl);
  cr_assert_eq(system(cmd), 0);
}
